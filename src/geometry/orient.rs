//! Which end of a block contour is the leading edge.
//!
//! **Convention** (README "Conventions"): x runs along the block length; the
//! leading edge is the side face that the counter surface reaches first, so
//! surface material enters the contact there; the FE counter surface moves
//! from the leading towards the trailing side. Our photos usually show the
//! leading edge at min x; the paper's figures show it at max x (Sec. 3.3.1,
//! Fig. 18: "leading edge (23 mm < x < 25 mm)"), and photos from other labs
//! may show either.
//!
//! **Cue** (Sec. 2.2, Fig. 2): after pre-conditioning the bottom is
//! "S-shaped", the leading edge being worn stronger than the trailing edge:
//! the leading corner is rounded with a larger radius and the bottom near it
//! is lifted. [`detect`] measures this lift at both ends:
//!
//! 1. the lower and upper envelopes y_lo(x), y_hi(x) of the contour on `samples`
//!    equally spaced vertical lines across its x extent (exact intersections
//!    with the polygon edges);
//! 2. the glued top as the least-squares line through y_hi over the central
//!    80 % of the length; the contour is turned so that this line is
//!    horizontal and step 1 repeated, so a slightly rotated photo does not
//!    read as wear;
//! 3. the thickness t(x) = top(x) − y_lo(x) and the lift
//!    l(x) = t_ref − t(x), t_ref the 95th percentile of t;
//! 4. the mean lift over an end band of `band_fraction` × the bottom's
//!    length at each end; the bottom is where t ≥ t_ref / 2, so the few
//!    sampling lines beyond its ends that only meet a side face (a tilted
//!    photo, a side leaning inwards) are left out.
//!
//! The difference of the two band means does not depend on t_ref; the
//! relative asymmetry |l_min − l_max| / (|l_min| + |l_max|) ∈ [0, 1] is the
//! confidence. A side is chosen only when both the difference and the
//! asymmetry are clear (`min_lift_difference_mm`, `min_asymmetry`); an unworn
//! rectangle (no lift at either end) is undecided, and [`choose`] falls back to
//! min x with a note. On the generator's pre-conditioned and worn outlines of
//! the ten benchmark cases the difference is 0.23-0.43 mm and the asymmetry
//! 0.76-0.95 (printed by the tests below); the defaults (0.02 mm, 0.3) are
//! ten and two and a half times below that.
//!
//! Written by hand: a few hundred line-polygon intersections and a straight
//! line fit; no crate does this particular measurement.

use super::{Contour, GeometryError};
use serde::Serialize;

/// A side of the block along x.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Side {
    /// The side at min x.
    MinX,
    /// The side at max x.
    MaxX,
}

impl Side {
    /// The other side.
    pub fn opposite(self) -> Side {
        match self {
            Side::MinX => Side::MaxX,
            Side::MaxX => Side::MinX,
        }
    }
    /// `min-x` / `max-x`.
    pub fn name(self) -> &'static str {
        match self {
            Side::MinX => "min-x",
            Side::MaxX => "max-x",
        }
    }
}

impl std::fmt::Display for Side {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// The user's choice of the leading edge (`--leading auto|min-x|max-x`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum LeadingOption {
    /// Detect from the contour ([`detect`]), min x when undecided.
    #[default]
    Auto,
    /// The leading edge is at min x.
    MinX,
    /// The leading edge is at max x.
    MaxX,
}

impl std::str::FromStr for LeadingOption {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "auto" => Ok(LeadingOption::Auto),
            "min-x" => Ok(LeadingOption::MinX),
            "max-x" => Ok(LeadingOption::MaxX),
            _ => Err(format!(
                "'{s}': expected auto (detect from the contour), min-x or max-x"
            )),
        }
    }
}

/// Parameters of [`detect`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OrientParams {
    /// Width of each end band as a fraction of the contour's x extent.
    pub band_fraction: f64,
    /// Smallest difference of the two band-mean lifts for a decision (mm).
    pub min_lift_difference_mm: f64,
    /// Smallest relative asymmetry |l_a − l_b| / (|l_a| + |l_b|) for a decision.
    pub min_asymmetry: f64,
    /// Vertical sampling lines across the x extent.
    pub samples: usize,
}

impl Default for OrientParams {
    fn default() -> Self {
        OrientParams {
            band_fraction: 0.2,
            min_lift_difference_mm: 0.02,
            min_asymmetry: 0.3,
            samples: 600,
        }
    }
}

/// What [`detect`] measured.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Orientation {
    /// The more worn (leading) side, `None` when the contour is not clearly asymmetric.
    pub leading: Option<Side>,
    /// Mean lift of the bottom over the min-x end band (mm).
    pub lift_min_x_mm: f64,
    /// Mean lift of the bottom over the max-x end band (mm).
    pub lift_max_x_mm: f64,
    /// Width of each end band (mm).
    pub band_mm: f64,
    /// Relative asymmetry |l_min − l_max| / (|l_min| + |l_max|), 0..1.
    pub confidence: f64,
}

/// Measure which end of `contour` is lifted (worn) more; see the module doc.
pub fn detect(contour: &Contour, params: &OrientParams) -> Result<Orientation, GeometryError> {
    let pts = &contour.points;
    if pts.len() < 3 {
        return Err(GeometryError::TooFewPoints {
            n: pts.len(),
            min: 3,
        });
    }
    if let Some((index, p)) = pts
        .iter()
        .enumerate()
        .find(|(_, p)| !(p[0].is_finite() && p[1].is_finite()))
    {
        return Err(GeometryError::NonFinite {
            index,
            x: p[0],
            y: p[1],
        });
    }
    if !(params.band_fraction > 0.0 && params.band_fraction <= 0.5) {
        return Err(GeometryError::Param {
            name: "band_fraction",
            value: params.band_fraction.to_string(),
            reason: "must be in (0, 0.5]".into(),
        });
    }
    if params.samples < 20 {
        return Err(GeometryError::Param {
            name: "samples",
            value: params.samples.to_string(),
            reason: "need at least 20 sampling lines".into(),
        });
    }
    let b = contour.bbox();
    if (b[2] - b[0]).is_nan() || b[2] - b[0] <= 0.0 {
        return Err(GeometryError::Param {
            name: "contour",
            value: format!("x extent {} mm", b[2] - b[0]),
            reason: "the contour has no length along x".into(),
        });
    }
    // Pass 1 finds the top line; the contour is turned so that the glued top
    // is horizontal (a tilted photo), and pass 2 measures on the turned contour.
    let (_, _, (_, slope)) = envelopes(pts, params.samples);
    let (sn, cs) = (-slope.atan()).sin_cos();
    let turned: Vec<[f64; 2]> = pts
        .iter()
        .map(|p| [cs * p[0] - sn * p[1], sn * p[0] + cs * p[1]])
        .collect();
    let (xs, lo, (c0, c1)) = envelopes(&turned, params.samples);
    let thick: Vec<f64> = xs.iter().zip(&lo).map(|(&x, &y)| c0 + c1 * x - y).collect();
    let mut sorted = thick.clone();
    sorted.sort_by(|a, b| a.total_cmp(b));
    let t_ref = sorted[((sorted.len() - 1) as f64 * 0.95).round() as usize];
    // The bottom's extent: samples where the lower envelope is on the bottom
    // (thickness at least half of t_ref), not on a side face that a tilted
    // photo or an inward-leaning side shows beyond the bottom's ends.
    let on_bottom = |t: f64| t >= 0.5 * t_ref;
    let (xa, xb) = xs
        .iter()
        .zip(&thick)
        .filter(|(_, &t)| on_bottom(t))
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), (&x, _)| {
            (a.min(x), b.max(x))
        });
    let band = params.band_fraction * (xb - xa);
    let band_mean = |inside: &dyn Fn(f64) -> bool| {
        let (s, m) = xs
            .iter()
            .zip(&thick)
            .filter(|(&x, &t)| inside(x) && on_bottom(t))
            .fold((0.0, 0usize), |(s, m), (_, &t)| (s + t_ref - t, m + 1));
        s / m.max(1) as f64
    };
    let lift_min = band_mean(&|x| x <= xa + band);
    let lift_max = band_mean(&|x| x >= xb - band);
    let diff = lift_min - lift_max;
    let denom = lift_min.abs() + lift_max.abs();
    let confidence = if denom > 0.0 { diff.abs() / denom } else { 0.0 };
    let leading =
        if diff.abs() >= params.min_lift_difference_mm && confidence >= params.min_asymmetry {
            Some(if diff > 0.0 { Side::MinX } else { Side::MaxX })
        } else {
            None
        };
    Ok(Orientation {
        leading,
        lift_min_x_mm: lift_min,
        lift_max_x_mm: lift_max,
        band_mm: band,
        confidence,
    })
}

/// Lower envelope on `samples` vertical lines across the x extent of the
/// closed polygon `pts` (exact edge intersections), and the least-squares
/// line (intercept, slope) through the upper envelope over the central 80 %.
/// Returns (x of the lines that meet the polygon, lower envelope, line).
#[allow(clippy::type_complexity)]
fn envelopes(pts: &[[f64; 2]], samples: usize) -> (Vec<f64>, Vec<f64>, (f64, f64)) {
    let (x0, x1) = pts
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
            (a.min(p[0]), b.max(p[0]))
        });
    let len = x1 - x0;
    let n = pts.len();
    let mut xs = Vec::with_capacity(samples);
    let mut lo = Vec::with_capacity(samples);
    let (mut s1, mut sx, mut sy, mut sxx, mut sxy) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for k in 0..samples {
        let x = x0 + len * (k as f64 + 0.5) / samples as f64;
        let (mut ymin, mut ymax) = (f64::INFINITY, f64::NEG_INFINITY);
        for i in 0..n {
            let (p, q) = (pts[i], pts[(i + 1) % n]);
            let (a, c) = (p[0].min(q[0]), p[0].max(q[0]));
            if p[0] != q[0] && a <= x && x <= c {
                let y = p[1] + (x - p[0]) / (q[0] - p[0]) * (q[1] - p[1]);
                ymin = ymin.min(y);
                ymax = ymax.max(y);
            }
        }
        if !ymin.is_finite() {
            continue;
        }
        xs.push(x);
        lo.push(ymin);
        if x > x0 + 0.1 * len && x < x1 - 0.1 * len {
            s1 += 1.0;
            sx += x;
            sy += ymax;
            sxx += x * x;
            sxy += x * ymax;
        }
    }
    let det = s1 * sxx - sx * sx;
    let line = if s1 >= 2.0 && det > 1e-12 * s1 * sxx {
        ((sxx * sy - sx * sxy) / det, (s1 * sxy - sx * sy) / det)
    } else {
        (sy / s1.max(1.0), 0.0)
    };
    (xs, lo, line)
}

/// The chosen leading side and why.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LeadingChoice {
    /// Side of the leading edge.
    pub side: Side,
    /// The option that was given.
    pub option: LeadingOption,
    /// One line: which side and why (printed by the commands).
    pub reason: String,
    /// The measurement, when one was made.
    pub detection: Option<Orientation>,
}

/// Resolve `option` with the measurement `detection` (made when the option
/// is `auto`, or to report a disagreement with an explicit choice).
pub fn choose(option: LeadingOption, detection: Option<&Orientation>) -> LeadingChoice {
    let figures = |d: &Orientation| {
        format!(
            "bottom lift over the end {:.2} mm: {:.3} mm at min x, {:.3} mm at max x, asymmetry {:.2}",
            d.band_mm, d.lift_min_x_mm, d.lift_max_x_mm, d.confidence
        )
    };
    let (side, reason) = match (option, detection) {
        (LeadingOption::MinX | LeadingOption::MaxX, d) => {
            let side = if option == LeadingOption::MinX {
                Side::MinX
            } else {
                Side::MaxX
            };
            let mut r = format!("leading edge at {side} (given by --leading {side})");
            if let Some(d) = d {
                match d.leading {
                    Some(s) if s != side => r.push_str(&format!(
                        "; note: the contour looks more worn at {s} ({})",
                        figures(d)
                    )),
                    _ => {}
                }
            }
            (side, r)
        }
        (LeadingOption::Auto, Some(d)) => match d.leading {
            Some(s) => (
                s,
                format!(
                    "leading edge at {s} (detected: the more worn end, {})",
                    figures(d)
                ),
            ),
            None => (
                Side::MinX,
                format!(
                    "leading edge at min-x (default: the contour is not clearly asymmetric, {}; give --leading max-x if the counter surface reached the max-x side first)",
                    figures(d)
                ),
            ),
        },
        (LeadingOption::Auto, None) => (
            Side::MinX,
            "leading edge at min-x (default: nothing to detect from; give --leading max-x if the counter surface reached the max-x side first)".to_string(),
        ),
    };
    LeadingChoice {
        side,
        option,
        reason,
        detection: detection.copied(),
    }
}

/// Decide the leading edge of the block with outline `contour`: the one
/// place where the sliding direction is decided. `auto` measures the contour
/// ([`detect`]) and takes the more worn end (min x when undecided); an
/// explicit side is kept, measured only to note a disagreement (a contour
/// that cannot be measured is then no error).
pub fn decide(contour: &Contour, option: LeadingOption) -> Result<LeadingChoice, GeometryError> {
    let d = detect(contour, &OrientParams::default());
    let d = match option {
        LeadingOption::Auto => Some(d?),
        _ => d.ok(),
    };
    Ok(choose(option, d.as_ref()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::synth::shape::{block_shapes, ShapeParams};

    /// The generator's pre-conditioned outline of the paper's block (seed 1).
    fn preconditioned() -> Contour {
        let shapes = block_shapes(&ShapeParams {
            length_mm: 30.0,
            height_mm: 11.245,
            wear_depth_mm: 0.0,
            particles: 0,
            seed: 1,
        })
        .unwrap();
        Contour::new(shapes.before_poly)
    }

    fn mirrored(c: &Contour) -> Contour {
        let b = c.bbox();
        Contour::new(
            c.points
                .iter()
                .map(|p| [b[0] + b[2] - p[0], p[1]])
                .collect(),
        )
    }

    fn rotated(c: &Contour, deg: f64) -> Contour {
        let (s, co) = deg.to_radians().sin_cos();
        Contour::new(
            c.points
                .iter()
                .map(|p| [co * p[0] - s * p[1], s * p[0] + co * p[1]])
                .collect(),
        )
    }

    /// Goal: on the generator's pre-conditioned and worn outlines of every
    /// benchmark case (leading edge at min x by construction, Sec. 2.2) the
    /// detection says min x, and on their mirror images max x, with the
    /// same lift figures swapped (mirror symmetry of the measurement to
    /// 1e-9 mm). Reference: the generator's construction.
    #[test]
    fn generated_outlines_lead_at_min_x_and_mirrors_at_max_x() {
        let p = OrientParams::default();
        for case in crate::synth::bench_cases() {
            let shapes = block_shapes(&ShapeParams {
                length_mm: case.block_length_mm,
                height_mm: case.block_height_mm,
                wear_depth_mm: case.wear_depth_mm,
                particles: 0,
                seed: case.seed,
            })
            .unwrap();
            for (which, poly) in [
                ("before", &shapes.before_poly),
                ("after", &shapes.after_poly),
            ] {
                let c = Contour::new(poly.clone());
                let d = detect(&c, &p).unwrap();
                println!(
                    "{:<18} {which:<6} lift {:.3} / {:.3} mm, asymmetry {:.2}",
                    case.name, d.lift_min_x_mm, d.lift_max_x_mm, d.confidence
                );
                assert_eq!(d.leading, Some(Side::MinX), "{} {which}: {d:?}", case.name);
                assert!(
                    d.lift_min_x_mm - d.lift_max_x_mm > 0.1,
                    "{} {which}: {d:?}",
                    case.name
                );
                let m = detect(&mirrored(&c), &p).unwrap();
                assert_eq!(
                    m.leading,
                    Some(Side::MaxX),
                    "{} {which} mirrored: {m:?}",
                    case.name
                );
                assert!((m.lift_min_x_mm - d.lift_max_x_mm).abs() < 1e-9);
                assert!((m.lift_max_x_mm - d.lift_min_x_mm).abs() < 1e-9);
                assert_eq!(choose(LeadingOption::Auto, Some(&m)).side, Side::MaxX);
            }
        }
    }

    /// A photo rotated by ±1 deg does not change the decision: the glued
    /// top line is fitted, so a tilt does not read as wear.
    #[test]
    fn a_tilted_photo_keeps_the_decision() {
        let c = preconditioned();
        let d0 = detect(&c, &OrientParams::default()).unwrap();
        for deg in [-1.0, 1.0] {
            for (c, side) in [(c.clone(), Side::MinX), (mirrored(&c), Side::MaxX)] {
                let d = detect(&rotated(&c, deg), &OrientParams::default()).unwrap();
                assert_eq!(d.leading, Some(side), "{deg} deg: {d:?}");
                // the difference of the band lifts changes by less than 0.005 mm
                let diff0 = (d0.lift_min_x_mm - d0.lift_max_x_mm).abs();
                let diff = (d.lift_min_x_mm - d.lift_max_x_mm).abs();
                assert!((diff - diff0).abs() < 0.005, "{deg} deg: {diff} vs {diff0}");
            }
        }
    }

    /// An unworn rectangle has no lift at either end: undecided, and `auto`
    /// falls back to min x with a note; an explicit choice is kept.
    #[test]
    fn symmetric_rectangle_is_undecided_and_falls_back_to_min_x() {
        let r = Contour::new(vec![
            [0.0, 0.0],
            [0.0, -11.245],
            [30.0, -11.245],
            [30.0, 0.0],
        ]);
        let d = detect(&r, &OrientParams::default()).unwrap();
        assert_eq!(d.leading, None);
        assert!(d.lift_min_x_mm.abs() < 1e-12 && d.lift_max_x_mm.abs() < 1e-12);
        assert_eq!(d.confidence, 0.0);
        let c = choose(LeadingOption::Auto, Some(&d));
        assert_eq!(c.side, Side::MinX);
        assert!(c.reason.contains("default") && c.reason.contains("--leading max-x"));
        assert_eq!(choose(LeadingOption::MaxX, Some(&d)).side, Side::MaxX);
        // A symmetric trapezoid (both corners equally chamfered) is undecided too.
        let t = Contour::new(vec![
            [0.0, 0.0],
            [0.0, -10.0],
            [1.0, -11.0],
            [29.0, -11.0],
            [30.0, -10.0],
            [30.0, 0.0],
        ]);
        let d = detect(&t, &OrientParams::default()).unwrap();
        assert_eq!(d.leading, None, "{d:?}");
        assert!(d.confidence < 1e-9);
    }

    /// An explicit --leading that contradicts the contour is kept, with a note.
    #[test]
    fn explicit_choice_against_the_contour_is_kept_with_a_note() {
        let d = detect(&preconditioned(), &OrientParams::default()).unwrap();
        let c = choose(LeadingOption::MaxX, Some(&d));
        assert_eq!(c.side, Side::MaxX);
        assert!(
            c.reason.contains("note") && c.reason.contains("min-x"),
            "{}",
            c.reason
        );
        assert_eq!("max-x".parse::<LeadingOption>(), Ok(LeadingOption::MaxX));
        assert!("left"
            .parse::<LeadingOption>()
            .unwrap_err()
            .contains("left"));
    }

    #[test]
    fn bad_input_is_an_error() {
        let c = Contour {
            points: vec![[0.0, 0.0], [1.0, f64::NAN], [1.0, 1.0]],
        };
        assert!(matches!(
            detect(&c, &OrientParams::default()),
            Err(GeometryError::NonFinite { index: 1, .. })
        ));
        let c = Contour {
            points: vec![[0.0, 0.0], [1.0, 0.0]],
        };
        assert!(detect(&c, &OrientParams::default()).is_err());
    }
}
