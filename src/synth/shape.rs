//! Analytic side profiles of the pre-conditioned and the worn block.
//!
//! The block frame is the frame of the truth (and of the whole scene, since
//! only the camera moves between the photos): x in mm from the before block's
//! leftmost point along the length, y up, y = 0 at the top (glued) surface,
//! block at y < 0. The leading edge, worn stronger (Section 2.2), is at
//! min x; the FE counter surface moves from the leading towards the trailing
//! side, i.e. in +x here (README "Conventions").
//!
//! Both outlines are built from exact pieces, in counter-clockwise order:
//! the leading fillet (circular arc of radius ~1.5 mm, tangent to the leading
//! side and to the bottom), the bottom curve `y = g(x)`, the trailing fillet,
//! the trailing side, the top (glued) edge and the leading side. Sides lean a
//! fraction of a degree outwards towards the bottom (blocks bulge a little
//! under the glue), so the leftmost point lies on the leading fillet and
//! moves right when wear lifts that fillet.
//!
//! The pre-conditioned bottom is the "S-shaped" form of Fig. 2 (Section 2.2:
//! the leading edge is worn stronger than the trailing edge):
//!   g0(x) = -H + A_s (1 - tanh((x - x_s)/w_s))/2 + A_l exp(-x/l_l)
//!           + A_w (1 + sin(2 pi x / lambda_w + phi_w))/2,
//! a step of a few tenths of a mm from the leading half to the trailing half,
//! an extra lift at the leading edge and a gentle waviness.
//! The worn bottom lifts it by the wear height
//!   h(x) = d (a + b exp(-x/L_w) + c sin(2 pi x / lambda + phi)),  a > c,
//! so more material goes at the leading edge (Fig. 17b, 18: the frictional
//! energy peaks there); d is `CaseSpec::wear_depth_mm`, and with
//! a = 0.7, b = 1.6, L_w = 4-7 mm the mean of h over the length is about d.
//! The leading fillet radius grows with the wear at the leading edge.
//!
//! Areas are exact (Green's theorem on the pieces: closed forms for lines and
//! arcs, 5-point Gauss-Legendre on 400 sub-intervals for the smooth bottom),
//! not polygon areas; the dense polylines of the truth are samples of the same
//! pieces with vertices at the extreme points.

use crate::error::{Error, Result};
use crate::rng::Rng;
use std::f64::consts::{PI, TAU};

/// The bottom curve `y = g(x)` (raw frame; `Piece::Curve` adds the x offset).
#[derive(Debug, Clone, Copy)]
pub struct Bottom {
    /// Nominal block height H, mm.
    pub height: f64,
    /// S-step amplitude A_s, position x_s and width w_s, mm.
    pub step: f64,
    pub step_at: f64,
    pub step_width: f64,
    /// Leading-edge lift A_l and its decay length l_l, mm.
    pub lead: f64,
    pub lead_len: f64,
    /// Waviness amplitude A_w, wavelength and phase.
    pub wave: f64,
    pub wave_len: f64,
    pub wave_phase: f64,
    /// Wear scale d (0 for the pre-conditioned block), mm, and the shape
    /// constants a, b, L_w, c, lambda, phi of h(x).
    pub wear_d: f64,
    pub wear_a: f64,
    pub wear_b: f64,
    pub wear_len: f64,
    pub wear_c: f64,
    pub wear_lambda: f64,
    pub wear_phase: f64,
}

impl Bottom {
    /// Wear height h(x) >= 0, mm.
    pub fn wear(&self, x: f64) -> f64 {
        self.wear_d
            * (self.wear_a
                + self.wear_b * (-x / self.wear_len).exp()
                + self.wear_c * (TAU * x / self.wear_lambda + self.wear_phase).sin())
    }

    fn dwear(&self, x: f64) -> f64 {
        self.wear_d
            * (-self.wear_b / self.wear_len * (-x / self.wear_len).exp()
                + self.wear_c * TAU / self.wear_lambda
                    * (TAU * x / self.wear_lambda + self.wear_phase).cos())
    }

    /// g(x), mm.
    pub fn y(&self, x: f64) -> f64 {
        let t = ((x - self.step_at) / self.step_width).tanh();
        -self.height
            + self.step * 0.5 * (1.0 - t)
            + self.lead * (-x / self.lead_len).exp()
            + self.wave * 0.5 * (1.0 + (TAU * x / self.wave_len + self.wave_phase).sin())
            + self.wear(x)
    }

    /// g'(x).
    pub fn dy(&self, x: f64) -> f64 {
        let t = ((x - self.step_at) / self.step_width).tanh();
        -self.step * 0.5 * (1.0 - t * t) / self.step_width
            - self.lead / self.lead_len * (-x / self.lead_len).exp()
            + self.wave * 0.5 * TAU / self.wave_len
                * (TAU * x / self.wave_len + self.wave_phase).cos()
            + self.dwear(x)
    }

    /// Unit normal pointing up, into the block.
    fn normal_in(&self, x: f64) -> [f64; 2] {
        let s = self.dy(x);
        let n = (1.0 + s * s).sqrt();
        [-s / n, 1.0 / n]
    }
}

/// One exact piece of an outline, traversed counter-clockwise.
#[derive(Debug, Clone, Copy)]
pub enum Piece {
    /// Straight segment from `a` to `b`.
    Line { a: [f64; 2], b: [f64; 2] },
    /// Circular arc, centre `c`, radius `r`, angle from `t0` to `t1` > `t0`.
    Arc {
        c: [f64; 2],
        r: f64,
        t0: f64,
        t1: f64,
    },
    /// Bottom curve (x + dx, g(x)) for x from `x0` to `x1` > `x0`.
    Curve {
        bottom: Bottom,
        x0: f64,
        x1: f64,
        dx: f64,
    },
}

impl Piece {
    /// Contribution 1/2 * integral of (x dy - y dx) (Green's theorem).
    fn green(&self) -> f64 {
        match *self {
            Piece::Line { a, b } => 0.5 * (a[0] * b[1] - b[0] * a[1]),
            Piece::Arc { c, r, t0, t1 } => {
                0.5 * (r * c[0] * (t1.sin() - t0.sin()) - r * c[1] * (t1.cos() - t0.cos())
                    + r * r * (t1 - t0))
            }
            Piece::Curve { bottom, x0, x1, dx } => {
                // 5-point Gauss-Legendre nodes and weights on [-1, 1]
                const XI: [f64; 5] = [
                    0.0,
                    -0.538_469_310_105_683_1,
                    0.538_469_310_105_683_1,
                    -0.906_179_845_938_664,
                    0.906_179_845_938_664,
                ];
                const WI: [f64; 5] = [
                    0.568_888_888_888_888_9,
                    0.478_628_670_499_366_5,
                    0.478_628_670_499_366_5,
                    0.236_926_885_056_189_1,
                    0.236_926_885_056_189_1,
                ];
                let n = 400;
                let h = (x1 - x0) / n as f64;
                let mut s = 0.0;
                for k in 0..n {
                    let m = x0 + (k as f64 + 0.5) * h;
                    for (xi, wi) in XI.iter().zip(WI) {
                        let x = m + 0.5 * h * xi;
                        s += wi * 0.5 * h * ((x + dx) * bottom.dy(x) - bottom.y(x));
                    }
                }
                0.5 * s
            }
        }
    }

    /// Append samples from the start (included) to the end (excluded),
    /// spacing at most `ds` mm (`ds_arc` on arcs); arcs get an extra vertex
    /// at angle 0 or pi, their horizontal extremes.
    fn sample(&self, ds: f64, ds_arc: f64, out: &mut Vec<[f64; 2]>) {
        match *self {
            Piece::Line { a, b } => {
                let len = ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2)).sqrt();
                let n = ((len / ds).ceil() as usize).max(1);
                for k in 0..n {
                    let t = k as f64 / n as f64;
                    out.push([a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])]);
                }
            }
            Piece::Arc { c, r, t0, t1 } => {
                let mut cuts = vec![t0];
                let mut e = (t0 / PI).floor() * PI + PI;
                while e < t1 - 1e-12 {
                    if e > t0 + 1e-12 {
                        cuts.push(e);
                    }
                    e += PI;
                }
                cuts.push(t1);
                for w in cuts.windows(2) {
                    let n = ((r * (w[1] - w[0]) / ds_arc).ceil() as usize).max(1);
                    for k in 0..n {
                        let t = w[0] + (w[1] - w[0]) * k as f64 / n as f64;
                        out.push([c[0] + r * t.cos(), c[1] + r * t.sin()]);
                    }
                }
            }
            Piece::Curve { bottom, x0, x1, dx } => {
                let n = (((x1 - x0) / ds).ceil() as usize).max(1);
                for k in 0..n {
                    let x = x0 + (x1 - x0) * k as f64 / n as f64;
                    out.push([x + dx, bottom.y(x)]);
                }
            }
        }
    }

    fn shifted(&self, d: f64) -> Piece {
        match *self {
            Piece::Line { a, b } => Piece::Line {
                a: [a[0] + d, a[1]],
                b: [b[0] + d, b[1]],
            },
            Piece::Arc { c, r, t0, t1 } => Piece::Arc {
                c: [c[0] + d, c[1]],
                r,
                t0,
                t1,
            },
            Piece::Curve { bottom, x0, x1, dx } => Piece::Curve {
                bottom,
                x0,
                x1,
                dx: dx + d,
            },
        }
    }
}

/// A closed outline made of exact pieces (counter-clockwise).
#[derive(Debug, Clone)]
pub struct Outline {
    /// The pieces in order.
    pub pieces: Vec<Piece>,
    /// Top corners (leading, trailing) in the same frame.
    pub top_corners: [[f64; 2]; 2],
}

impl Outline {
    /// Exact enclosed area, mm^2.
    pub fn area(&self) -> f64 {
        self.pieces.iter().map(Piece::green).sum()
    }

    /// Dense closed polyline (first point not repeated), vertices rounded
    /// to 1e-6 mm so that what is written to `truth.json` is exactly what
    /// was rendered.
    pub fn polyline(&self, ds: f64, ds_arc: f64) -> Vec<[f64; 2]> {
        let mut out = Vec::new();
        for p in &self.pieces {
            p.sample(ds, ds_arc, &mut out);
        }
        for p in &mut out {
            p[0] = (p[0] * 1e6).round() / 1e6;
            p[1] = (p[1] * 1e6).round() / 1e6;
        }
        out
    }

    /// Horizontal extremes [min x, max x] (exact: arc extremes included).
    pub fn x_range(&self) -> [f64; 2] {
        let pts = self.polyline(0.05, 0.01);
        let mut r = [f64::INFINITY, f64::NEG_INFINITY];
        for p in pts {
            r[0] = r[0].min(p[0]);
            r[1] = r[1].max(p[0]);
        }
        r
    }

    fn shifted(&self, d: f64) -> Outline {
        Outline {
            pieces: self.pieces.iter().map(|p| p.shifted(d)).collect(),
            top_corners: self.top_corners.map(|c| [c[0] + d, c[1]]),
        }
    }
}

fn bisect(mut lo: f64, mut hi: f64, f: impl Fn(f64) -> f64) -> f64 {
    let flo = f(lo);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if (f(mid) < 0.0) == (flo < 0.0) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// Side lines and fillet radii of one outline (raw frame).
#[derive(Debug, Clone, Copy)]
struct Sides {
    x_lead_top: f64,
    x_trail_top: f64,
    lean_lead: f64,
    lean_trail: f64,
    r_lead: f64,
    r_trail: f64,
}

fn build(b: &Bottom, s: &Sides) -> Outline {
    // Leading side through P = (x_lead_top, 0), direction down
    // (-sin a, -cos a); interior normal m = (cos a, -sin a).
    let (sa, ca) = s.lean_lead.sin_cos();
    let pl = [s.x_lead_top, 0.0];
    let ml = [ca, -sa];
    let r1 = s.r_lead;
    let centre = |t: f64, r: f64| {
        let n = b.normal_in(t);
        [t + r * n[0], b.y(t) + r * n[1]]
    };
    let tl = bisect(pl[0] - 3.0, pl[0] + 3.0 + 3.0 * r1, |t| {
        let c = centre(t, r1);
        (c[0] - pl[0]) * ml[0] + (c[1] - pl[1]) * ml[1] - r1
    });
    let cl = centre(tl, r1);
    let side_l = [cl[0] - r1 * ml[0], cl[1] - r1 * ml[1]];
    let ta = (side_l[1] - cl[1]).atan2(side_l[0] - cl[0]);
    let mut tb = (b.y(tl) - cl[1]).atan2(tl - cl[0]);
    while tb <= ta {
        tb += TAU;
    }
    // Trailing side through Q = (x_trail_top, 0), direction down
    // (sin b, -cos b); interior normal m = (-cos b, -sin b).
    let (sb, cb) = s.lean_trail.sin_cos();
    let pr = [s.x_trail_top, 0.0];
    let mr = [-cb, -sb];
    let r2 = s.r_trail;
    let tr = bisect(pr[0] - 3.0 - 3.0 * r2, pr[0] + 3.0, |t| {
        let c = centre(t, r2);
        (c[0] - pr[0]) * mr[0] + (c[1] - pr[1]) * mr[1] - r2
    });
    let cr = centre(tr, r2);
    let side_r = [cr[0] - r2 * mr[0], cr[1] - r2 * mr[1]];
    let ua = (b.y(tr) - cr[1]).atan2(tr - cr[0]);
    let mut ub = (side_r[1] - cr[1]).atan2(side_r[0] - cr[0]);
    while ub <= ua {
        ub += TAU;
    }
    Outline {
        pieces: vec![
            Piece::Arc {
                c: cl,
                r: r1,
                t0: ta,
                t1: tb,
            },
            Piece::Curve {
                bottom: *b,
                x0: tl,
                x1: tr,
                dx: 0.0,
            },
            Piece::Arc {
                c: cr,
                r: r2,
                t0: ua,
                t1: ub,
            },
            Piece::Line { a: side_r, b: pr },
            Piece::Line { a: pr, b: pl },
            Piece::Line { a: pl, b: side_l },
        ],
        top_corners: [pl, pr],
    }
}

/// A rubber crumb stuck to the worn bottom (not part of the true contour).
#[derive(Debug, Clone)]
pub struct Particle {
    /// Centre (x, y) in the block frame, mm.
    pub centre: [f64; 2],
    /// Mean radius, mm.
    pub radius: f64,
    /// Irregular outline (counter-clockwise), mm.
    pub polygon: Vec<[f64; 2]>,
}

/// Both outlines, their polylines and the stuck particles of one case.
#[derive(Debug, Clone)]
pub struct BlockShapes {
    /// Pre-conditioned block (block frame).
    pub before: Outline,
    /// Worn block (block frame).
    pub after: Outline,
    /// Dense polylines of the outlines (block frame, mm).
    pub before_poly: Vec<[f64; 2]>,
    pub after_poly: Vec<[f64; 2]>,
    /// Exact areas, mm^2.
    pub before_area: f64,
    pub after_area: f64,
    /// Max horizontal extent of the before block, mm.
    pub length_mm: f64,
    /// Crumbs stuck to the worn bottom.
    pub particles: Vec<Particle>,
    /// The worn bottom curve (block frame via `dx`), for shadows.
    pub after_bottom: (Bottom, f64),
    pub before_bottom: (Bottom, f64),
}

/// Vertex spacing of the truth polylines along straight and gently curved
/// pieces, mm (1.2 px at 60 px/mm; the chord error of the bottom is < 1e-6 mm).
pub const POLY_DS_MM: f64 = 0.02;
/// Vertex spacing on the fillet arcs, mm (chord error < 2e-5 mm at r = 0.4 mm).
pub const POLY_DS_ARC_MM: f64 = 0.008;

/// Parameters that shape the block, drawn from the case seed.
#[derive(Debug, Clone, Copy)]
pub struct ShapeParams {
    /// Target max horizontal extent of the before block, mm.
    pub length_mm: f64,
    /// Nominal height, mm.
    pub height_mm: f64,
    /// Wear scale d, mm.
    pub wear_depth_mm: f64,
    /// Number of stuck particles.
    pub particles: usize,
    /// Seed.
    pub seed: u64,
}

/// Build the before and after outlines for a case.
pub fn block_shapes(p: &ShapeParams) -> Result<BlockShapes> {
    let bad = |name: &str, v: f64, why: &str| Error::Argument {
        name: name.into(),
        value: format!("{v}"),
        reason: why.into(),
    };
    if !(p.length_mm >= 10.0 && p.length_mm <= 100.0) {
        return Err(bad("block_length_mm", p.length_mm, "must be in 10..100 mm"));
    }
    if !(p.height_mm >= 3.0 && p.height_mm <= 30.0) {
        return Err(bad("block_height_mm", p.height_mm, "must be in 3..30 mm"));
    }
    if !(p.wear_depth_mm >= 0.0 && p.wear_depth_mm <= 1.0) {
        return Err(bad("wear_depth_mm", p.wear_depth_mm, "must be in 0..1 mm"));
    }
    let mut rng = Rng::derive(p.seed, 1);
    let l = p.length_mm;
    let before_b = Bottom {
        height: p.height_mm,
        step: 0.16 * rng.range(0.8, 1.2),
        step_at: 0.35 * l * rng.range(0.85, 1.15),
        step_width: 4.0 * rng.range(0.8, 1.25),
        lead: 0.10 * rng.range(0.7, 1.3),
        lead_len: 2.0 * rng.range(0.8, 1.25),
        wave: 0.04 * rng.range(0.5, 1.5),
        wave_len: l * rng.range(0.6, 0.9),
        wave_phase: rng.range(0.0, TAU),
        wear_d: 0.0,
        wear_a: 0.7,
        wear_b: 1.6,
        wear_len: rng.range(4.0, 7.0),
        wear_c: 0.08,
        wear_lambda: rng.range(12.0, 20.0),
        wear_phase: rng.range(0.0, TAU),
    };
    let after_b = Bottom {
        wear_d: p.wear_depth_mm,
        ..before_b
    };
    let mut sides = Sides {
        x_lead_top: 0.0,
        x_trail_top: l,
        lean_lead: rng.range(0.4, 1.0).to_radians(),
        lean_trail: rng.range(0.2, 0.6).to_radians(),
        r_lead: rng.range(1.2, 1.8),
        r_trail: rng.range(0.4, 0.7),
    };
    // place the trailing side so that the before block's extent is exactly l
    let mut before = build(&before_b, &sides);
    for _ in 0..4 {
        let r = before.x_range();
        sides.x_trail_top += l - (r[1] - r[0]);
        before = build(&before_b, &sides);
    }
    let r = before.x_range();
    let shift = -r[0];
    let worn_sides = Sides {
        r_lead: sides.r_lead + 1.5 * after_b.wear(0.0),
        r_trail: sides.r_trail + 0.5 * after_b.wear(l),
        ..sides
    };
    let after = build(&after_b, &worn_sides).shifted(shift);
    let before = before.shifted(shift);
    let before_poly = before.polyline(POLY_DS_MM, POLY_DS_ARC_MM);
    let after_poly = after.polyline(POLY_DS_MM, POLY_DS_ARC_MM);
    let xr = before.x_range();
    // stuck particles along the worn bottom
    let mut particles = Vec::with_capacity(p.particles);
    let mut prng = Rng::derive(p.seed, 2);
    for _ in 0..p.particles {
        let x = prng.range(1.5, l - 1.5);
        let radius = prng.range(0.05, 0.2);
        let xr_raw = x - shift;
        let n = after_b.normal_in(xr_raw);
        let y = after_b.y(xr_raw);
        let centre = [x - 0.3 * radius * n[0], y - 0.3 * radius * n[1]];
        let (p1, p2) = (prng.range(0.0, TAU), prng.range(0.0, TAU));
        let (a1, a2) = (prng.range(0.05, 0.15), prng.range(0.03, 0.1));
        let m = 36;
        let polygon = (0..m)
            .map(|k| {
                let t = TAU * k as f64 / m as f64;
                let rr = radius * (1.0 + a1 * (3.0 * t + p1).sin() + a2 * (5.0 * t + p2).sin());
                [centre[0] + rr * t.cos(), centre[1] + rr * t.sin()]
            })
            .collect();
        particles.push(Particle {
            centre,
            radius,
            polygon,
        });
    }
    Ok(BlockShapes {
        before_area: before.area(),
        after_area: after.area(),
        length_mm: xr[1] - xr[0],
        before,
        after,
        before_poly,
        after_poly,
        particles,
        after_bottom: (after_b, shift),
        before_bottom: (before_b, shift),
    })
}

/// Shoelace area, point-in-polygon test and the distance to a closed
/// polyline: [`crate::polygon`].
pub use crate::polygon::{distance_to_polyline, point_in_polygon, signed_area as polygon_area};

#[cfg(test)]
mod tests {
    use super::*;

    fn params(d: f64, seed: u64) -> ShapeParams {
        ShapeParams {
            length_mm: 30.0,
            height_mm: 11.245,
            wear_depth_mm: d,
            particles: 4,
            seed,
        }
    }

    #[test]
    fn outlines_are_exact_and_nested() {
        for seed in [1, 2, 3] {
            let s = block_shapes(&params(0.12, seed)).unwrap();
            // extent: exactly the requested length, leftmost point at x = 0
            let xr = s.before.x_range();
            assert!(
                xr[0].abs() < 1e-6 && (s.length_mm - 30.0).abs() < 1e-6,
                "{xr:?}"
            );
            // exact area versus the dense polygon (chord error only)
            let pa = polygon_area(&s.before_poly);
            assert!((pa - s.before_area).abs() < 2e-4, "{pa} {}", s.before_area);
            let pb = polygon_area(&s.after_poly);
            assert!((pb - s.after_area).abs() < 2e-4);
            // close to a 30 x 11.245 rectangle minus the S-shape and fillets
            assert!(s.before_area > 30.0 * 10.6 && s.before_area < 30.0 * 11.245);
            // the worn block lies inside the pre-conditioned block
            for q in s.after_poly.iter().step_by(7) {
                let inside = point_in_polygon(*q, &s.before_poly);
                let d = distance_to_polyline(*q, &s.before_poly);
                assert!(inside || d < 1e-5, "{q:?} outside by {d}");
            }
            // wear depth: hundredths to a few tenths of a mm, largest at the lead
            let w = s.after_bottom.0;
            assert!(w.wear(0.0) > 0.2 && w.wear(0.0) < 0.35);
            assert!(w.wear(29.0) > 0.05 && w.wear(29.0) < w.wear(0.0) / 2.0);
            let mean: f64 = (0..300).map(|i| w.wear(i as f64 * 0.1)).sum::<f64>() / 300.0;
            assert!((mean / 0.12 - 1.0).abs() < 0.15, "{mean}");
            // the leftmost point moves right when the leading fillet wears
            assert!(s.after.x_range()[0] > 1e-4);
            // the top corners sit on y = 0
            assert_eq!(s.before.top_corners[0][1], 0.0);
            assert!(s.before_poly.iter().all(|p| p[1] <= 1e-12));
        }
    }

    #[test]
    fn green_area_of_exact_pieces() {
        // a unit disc from two arcs and a rectangle from lines
        let disc = Outline {
            pieces: vec![
                Piece::Arc {
                    c: [2.0, -1.0],
                    r: 1.0,
                    t0: 0.3,
                    t1: 3.0,
                },
                Piece::Arc {
                    c: [2.0, -1.0],
                    r: 1.0,
                    t0: 3.0,
                    t1: 0.3 + TAU,
                },
            ],
            top_corners: [[0.0; 2]; 2],
        };
        assert!((disc.area() - PI).abs() < 1e-12);
        let poly = disc.polyline(0.01, 0.001);
        assert!((polygon_area(&poly) - PI).abs() < 1e-5);
        let xr = disc.x_range();
        assert!((xr[0] - 1.0).abs() < 1e-9 && (xr[1] - 3.0).abs() < 1e-9);
    }
}
