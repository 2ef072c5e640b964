//! Minimal SVG line/marker plots with linear or logarithmic axes and a
//! legend (Figs. 5 and 6 style).
//!
//! Written here instead of using a plotting crate: the figures need only
//! axes, ticks, polylines, markers and a legend, and plain SVG text needs
//! no font or system library.

use std::fmt::Write;

/// Axis scale.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Scale {
    /// Linear axis.
    Linear,
    /// Base-10 logarithmic axis (values must be > 0; others are skipped).
    Log,
}

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Style {
    /// Solid polyline.
    Line,
    /// Dashed polyline.
    Dashed,
    /// Circle markers.
    Markers,
}

/// One data series.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Legend text.
    pub label: String,
    /// (x, y) points.
    pub points: Vec<(f64, f64)>,
    /// Drawing style.
    pub style: Style,
    /// SVG colour, e.g. `#1f77b4`.
    pub color: String,
}

/// A plot: title, axis labels and scales, series.
#[derive(Debug, Clone, PartialEq)]
pub struct Plot {
    /// Title above the frame.
    pub title: String,
    /// x-axis label.
    pub x_label: String,
    /// y-axis label.
    pub y_label: String,
    /// x scale.
    pub x_scale: Scale,
    /// y scale.
    pub y_scale: Scale,
    /// Series in drawing order.
    pub series: Vec<Series>,
}

/// A categorical colour palette.
pub const PALETTE: [&str; 6] = [
    "#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b",
];

fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

struct Axis {
    scale: Scale,
    lo: f64,
    hi: f64,
}

impl Axis {
    fn fwd(&self, v: f64) -> f64 {
        match self.scale {
            Scale::Linear => v,
            Scale::Log => v.log10(),
        }
    }
    /// Fraction 0..1 of the axis.
    fn frac(&self, v: f64) -> f64 {
        (self.fwd(v) - self.lo) / (self.hi - self.lo)
    }
    fn new(scale: Scale, vals: impl Iterator<Item = f64>) -> Axis {
        let t: Vec<f64> = vals
            .filter(|v| v.is_finite() && (scale == Scale::Linear || *v > 0.0))
            .map(|v| if scale == Scale::Log { v.log10() } else { v })
            .collect();
        let (mut lo, mut hi) = t
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
                (a.min(v), b.max(v))
            });
        if !lo.is_finite() {
            lo = 0.0;
            hi = 1.0;
        }
        if hi - lo < 1e-12 {
            lo -= 0.5;
            hi += 0.5;
        }
        match scale {
            Scale::Log => Axis {
                scale,
                lo: lo.floor(),
                hi: hi.ceil().max(lo.floor() + 1.0),
            },
            Scale::Linear => {
                let step = nice_step((hi - lo) / 5.0);
                Axis {
                    scale,
                    lo: (lo / step).floor() * step,
                    hi: (hi / step).ceil() * step,
                }
            }
        }
    }
    /// Tick positions in data units and labels.
    fn ticks(&self) -> Vec<(f64, String)> {
        match self.scale {
            Scale::Log => {
                let n = (self.hi - self.lo).round() as i64;
                let every = ((n as f64) / 10.0).ceil().max(1.0) as i64;
                (0..=n)
                    .filter(|i| i % every == 0)
                    .map(|i| {
                        let e = self.lo as i64 + i;
                        (10f64.powi(e as i32), format!("1e{e}"))
                    })
                    .collect()
            }
            Scale::Linear => {
                let step = nice_step((self.hi - self.lo) / 5.0);
                let mut v = self.lo;
                let mut out = Vec::new();
                while v <= self.hi + 1e-9 * step {
                    let label = format!("{}", (v / step).round() * step);
                    let label = if label.len() > 8 {
                        format!("{v:.3}")
                    } else {
                        label
                    };
                    out.push((v, label));
                    v += step;
                }
                out
            }
        }
    }
}

fn nice_step(raw: f64) -> f64 {
    let p = 10f64.powf(raw.log10().floor());
    let m = raw / p;
    let f = if m <= 1.0 {
        1.0
    } else if m <= 2.0 {
        2.0
    } else if m <= 5.0 {
        5.0
    } else {
        10.0
    };
    f * p
}

impl Plot {
    /// The legend, top-left inside the frame whose top-left corner is
    /// `(ml, mt)`.
    fn legend(&self, s: &mut String, ml: f64, mt: f64) {
        let lh = 16.0;
        let lw = 12.0
            + 7.0
                * self
                    .series
                    .iter()
                    .map(|s| s.label.chars().count())
                    .max()
                    .unwrap_or(0) as f64
            + 30.0;
        let _ = writeln!(
            s,
            r##"<rect x="{:.2}" y="{:.2}" width="{lw:.2}" height="{:.2}" fill="white" fill-opacity="0.85" stroke="#999"/>"##,
            ml + 8.0,
            mt + 8.0,
            lh * self.series.len() as f64 + 8.0
        );
        for (i, ser) in self.series.iter().enumerate() {
            let y = mt + 8.0 + 4.0 + lh * (i as f64 + 0.5);
            let x0 = ml + 14.0;
            match ser.style {
                Style::Markers => {
                    let _ = writeln!(
                        s,
                        r#"<circle cx="{:.2}" cy="{y:.2}" r="3" fill="none" stroke="{}" stroke-width="1.3"/>"#,
                        x0 + 10.0,
                        ser.color
                    );
                }
                _ => {
                    let dash = if ser.style == Style::Dashed {
                        r#" stroke-dasharray="6 4""#
                    } else {
                        ""
                    };
                    let _ = writeln!(
                        s,
                        r#"<line x1="{x0:.2}" y1="{y:.2}" x2="{:.2}" y2="{y:.2}" stroke="{}" stroke-width="1.8"{dash}/>"#,
                        x0 + 20.0,
                        ser.color
                    );
                }
            }
            let _ = writeln!(
                s,
                r#"<text x="{:.2}" y="{:.2}">{}</text>"#,
                x0 + 26.0,
                y + 4.0,
                esc(&ser.label)
            );
        }
    }

    /// Render as an SVG document of `width` x `height` pixels.
    pub fn to_svg(&self, width: f64, height: f64) -> String {
        let (ml, mr, mt, mb) = (70.0, 20.0, 40.0, 55.0);
        let (pw, ph) = (width - ml - mr, height - mt - mb);
        let xa = Axis::new(
            self.x_scale,
            self.series
                .iter()
                .flat_map(|s| s.points.iter().map(|p| p.0)),
        );
        let ya = Axis::new(
            self.y_scale,
            self.series
                .iter()
                .flat_map(|s| s.points.iter().map(|p| p.1)),
        );
        let px = |v: f64| ml + xa.frac(v) * pw;
        let py = |v: f64| mt + (1.0 - ya.frac(v)) * ph;
        let mut s = String::new();
        let _ = writeln!(
            s,
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" viewBox="0 0 {width} {height}" font-family="sans-serif" font-size="12">"#
        );
        let _ = writeln!(
            s,
            r#"<rect width="{width}" height="{height}" fill="white"/>"#
        );
        let _ = writeln!(
            s,
            r#"<text x="{}" y="22" text-anchor="middle" font-size="14">{}</text>"#,
            ml + pw / 2.0,
            esc(&self.title)
        );
        for (v, label) in xa.ticks() {
            let x = px(v);
            let _ = writeln!(
                s,
                r##"<line x1="{x:.2}" y1="{mt}" x2="{x:.2}" y2="{:.2}" stroke="#ddd"/>"##,
                mt + ph
            );
            let _ = writeln!(
                s,
                r#"<text x="{x:.2}" y="{:.2}" text-anchor="middle">{}</text>"#,
                mt + ph + 16.0,
                esc(&label)
            );
        }
        for (v, label) in ya.ticks() {
            let y = py(v);
            let _ = writeln!(
                s,
                r##"<line x1="{ml}" y1="{y:.2}" x2="{:.2}" y2="{y:.2}" stroke="#ddd"/>"##,
                ml + pw
            );
            let _ = writeln!(
                s,
                r#"<text x="{:.2}" y="{:.2}" text-anchor="end">{}</text>"#,
                ml - 6.0,
                y + 4.0,
                esc(&label)
            );
        }
        let _ = writeln!(
            s,
            r#"<rect x="{ml}" y="{mt}" width="{pw}" height="{ph}" fill="none" stroke="black"/>"#
        );
        let _ = writeln!(
            s,
            r#"<text x="{:.2}" y="{:.2}" text-anchor="middle">{}</text>"#,
            ml + pw / 2.0,
            height - 12.0,
            esc(&self.x_label)
        );
        let _ = writeln!(
            s,
            r#"<text x="16" y="{:.2}" text-anchor="middle" transform="rotate(-90 16 {:.2})">{}</text>"#,
            mt + ph / 2.0,
            mt + ph / 2.0,
            esc(&self.y_label)
        );
        let ok = |p: &(f64, f64)| {
            p.0.is_finite()
                && p.1.is_finite()
                && (self.x_scale == Scale::Linear || p.0 > 0.0)
                && (self.y_scale == Scale::Linear || p.1 > 0.0)
        };
        for ser in &self.series {
            let pts: Vec<(f64, f64)> = ser
                .points
                .iter()
                .filter(|p| ok(p))
                .map(|p| (px(p.0), py(p.1)))
                .collect();
            match ser.style {
                Style::Line | Style::Dashed => {
                    let d: Vec<String> =
                        pts.iter().map(|(x, y)| format!("{x:.2},{y:.2}")).collect();
                    let dash = if ser.style == Style::Dashed {
                        r#" stroke-dasharray="6 4""#
                    } else {
                        ""
                    };
                    let _ = writeln!(
                        s,
                        r#"<polyline points="{}" fill="none" stroke="{}" stroke-width="1.8"{dash}/>"#,
                        d.join(" "),
                        ser.color
                    );
                }
                Style::Markers => {
                    for (x, y) in pts {
                        let _ = writeln!(
                            s,
                            r#"<circle cx="{x:.2}" cy="{y:.2}" r="3" fill="none" stroke="{}" stroke-width="1.3"/>"#,
                            ser.color
                        );
                    }
                }
            }
        }
        self.legend(&mut s, ml, mt);
        s.push_str("</svg>\n");
        s
    }
}

/// Several plots side by side in one SVG document (like the panels (a),
/// (b), (c) of Fig. 5), each `width` x `height`.
pub fn panels(plots: &[Plot], width: f64, height: f64) -> String {
    let total = width * plots.len().max(1) as f64;
    let mut s = format!(
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{total}" height="{height}" viewBox="0 0 {total} {height}">"#
    );
    s.push('\n');
    for (i, p) in plots.iter().enumerate() {
        let inner = p.to_svg(width, height);
        // Nested <svg> placed at its panel offset.
        let inner = inner.replacen(
            "<svg ",
            &format!(r#"<svg x="{}" y="0" "#, width * i as f64),
            1,
        );
        s.push_str(&inner);
    }
    s.push_str("</svg>\n");
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn log_axis_maps_decades_and_svg_is_well_formed() {
        let p = Plot {
            title: "t <1>".into(),
            x_label: "f".into(),
            y_label: "E".into(),
            x_scale: Scale::Log,
            y_scale: Scale::Linear,
            series: vec![Series {
                label: "a".into(),
                points: vec![(1e-3, 0.0), (1e6, 10.0), (-1.0, 5.0)],
                style: Style::Markers,
                color: PALETTE[0].into(),
            }],
        };
        let svg = p.to_svg(600.0, 400.0);
        assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"));
        assert!(svg.contains("t &lt;1&gt;"));
        assert!(svg.contains(">1e-3<") && svg.contains(">1e6<"));
        // Two valid markers plus the legend marker; the x <= 0 point is skipped.
        assert_eq!(svg.matches("<circle").count(), 3);
        let two = panels(&[p.clone(), p.clone()], 300.0, 200.0);
        assert_eq!(two.matches("<svg").count(), 3);
        assert!(two.contains(r#"<svg x="300" y="0""#));
        let ax = Axis::new(Scale::Log, [1e-3, 1e6].into_iter());
        assert!((ax.frac(1e-3) - 0.0).abs() < 1e-12 && (ax.frac(1e6) - 1.0).abs() < 1e-12);
        assert!((ax.frac(10f64.powf(1.5)) - 4.5 / 9.0).abs() < 1e-12);
    }
}
