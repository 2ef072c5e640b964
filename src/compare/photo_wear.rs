//! Wear measured from a before/after photo pair (Section 3.3.2).
//!
//! Both contours are in the before photo's mm frame (x along the block, y up,
//! y = 0 at the top surface, block at y < 0).
//!
//! **Worn area.** The paper multiplies "the area between the contour of the
//! pre-conditioned block and the block after the wear test" by the block
//! width (w = 20 mm) and the density (rho = 1.12e-3 g/mm^3). Choice made
//! here: the *signed* area difference restricted to the bottom band,
//!   `A = area(B ∩ {y < y_cut}) - area(A ∩ {y < y_cut})`,
//! each term by the shoelace formula on the polygon clipped at `y_cut`
//! (Sutherland-Hodgman against one half-plane, exact for simple polygons).
//! `y_cut` lies `band_fraction` of the block height above the before bottom,
//! so the top surface, which the glue hides and the scaling sets by hand,
//! does not enter. Why signed and not the symmetric difference: contour noise
//! and a residual misalignment move parts of the after contour both inside
//! and outside the before contour; the signed difference cancels them to
//! first order, the symmetric difference adds their magnitudes and biases
//! the wear upwards. The price is that material *added* below the before
//! bottom (stuck rubber particles) subtracts from the wear, which is exactly
//! the deficit the paper reports (18-20 %); the contour stage removes the
//! particles, and the parts of the symmetric difference are reported
//! separately ([`PhotoWear::worn_area_mm2`], [`PhotoWear::added_area_mm2`])
//! so that such material is visible.
//!
//! **Wear profile.** `h(x) = y_bottom,after(x) - y_bottom,before(x)` on a
//! uniform x grid over the common x range (shrunk by `edge_margin_mm` at both
//! ends, where the side walls make the bottom curve steep), with
//! `y_bottom(x)` the lowest crossing of the vertical line at x with the contour.

use crate::geometry::Contour;
use crate::polygon::signed_area;

/// Settings of [`photo_wear`]; defaults are the paper's block (w = 20 mm,
/// rho = 1.12e-3 g/mm^3).
#[derive(Debug, Clone, PartialEq)]
pub struct PhotoWearParams {
    /// Block width (depth into the photo), mm.
    pub width_mm: f64,
    /// Rubber density, g/mm^3.
    pub density_g_per_mm3: f64,
    /// Height of the bottom band, as a fraction of the before block's height.
    pub band_fraction: f64,
    /// Spacing of the wear-profile grid, mm.
    pub profile_step_mm: f64,
    /// The profile grid stays this far from both ends of the common x range, mm.
    pub edge_margin_mm: f64,
}

impl Default for PhotoWearParams {
    fn default() -> Self {
        PhotoWearParams {
            width_mm: 20.0,
            density_g_per_mm3: 1.12e-3,
            band_fraction: 0.5,
            profile_step_mm: 0.05,
            edge_margin_mm: 0.5,
        }
    }
}

/// Wear profile on a uniform grid.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct WearProfile {
    /// Grid, mm.
    pub x_mm: Vec<f64>,
    /// Wear depth `h(x)` (positive where material was removed), mm.
    pub wear_mm: Vec<f64>,
}

/// Photo-derived wear.
#[derive(Debug, Clone, PartialEq)]
pub struct PhotoWear {
    /// Signed worn area in the bottom band (see the module doc), mm^2.
    pub area_mm2: f64,
    /// Part of the symmetric difference where material was removed, mm^2
    /// (integral of `max(h, 0)` over the profile grid).
    pub worn_area_mm2: f64,
    /// Part where material was added (e.g. stuck particles), mm^2.
    pub added_area_mm2: f64,
    /// Mass loss `area x width x density`, mg.
    pub mass_loss_mg: f64,
    /// Upper edge of the bottom band, mm.
    pub y_cut_mm: f64,
    /// Wear profile along the contact surface.
    pub profile: WearProfile,
}

/// Invalid input of [`photo_wear`].
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PhotoWearError {
    #[error("{which} contour has {n} points (need at least 3)")]
    TooFewPoints { which: &'static str, n: usize },
    #[error("the contours do not overlap in x (before {before:?}, after {after:?} mm): they are not in one frame")]
    NoOverlap { before: [f64; 2], after: [f64; 2] },
    #[error("invalid parameter {name} = {value}")]
    Param { name: &'static str, value: f64 },
}

/// The part of a closed polygon below `y_cut` (Sutherland-Hodgman against
/// the half-plane `y <= y_cut`). Its shoelace area is exact even where the
/// result has zero-width bridges along the cut line.
pub fn clip_below(points: &[[f64; 2]], y_cut: f64) -> Vec<[f64; 2]> {
    let n = points.len();
    let mut out = Vec::with_capacity(n + 4);
    for i in 0..n {
        let p = points[i];
        let q = points[(i + 1) % n];
        let pin = p[1] <= y_cut;
        let qin = q[1] <= y_cut;
        if pin {
            out.push(p);
        }
        if pin != qin {
            let t = (y_cut - p[1]) / (q[1] - p[1]);
            out.push([p[0] + t * (q[0] - p[0]), y_cut]);
        }
    }
    out
}

/// Lowest crossing `y_bottom(x)` of the vertical lines at `xs` with the
/// closed polyline (NaN where the line misses it). Edges are half-open in x
/// so a vertex is counted once.
pub fn bottom_curve(points: &[[f64; 2]], xs: &[f64]) -> Vec<f64> {
    let mut y = vec![f64::INFINITY; xs.len()];
    let n = points.len();
    let sorted = xs.windows(2).all(|w| w[0] <= w[1]);
    for i in 0..n {
        let p = points[i];
        let q = points[(i + 1) % n];
        if p[0] == q[0] {
            continue;
        }
        let (lo, hi) = if p[0] < q[0] { (p, q) } else { (q, p) };
        let range = if sorted {
            let a = xs.partition_point(|&x| x < lo[0]);
            let b = xs.partition_point(|&x| x < hi[0]);
            a..b
        } else {
            0..xs.len()
        };
        for k in range {
            let x = xs[k];
            if x >= lo[0] && x < hi[0] {
                let t = (x - lo[0]) / (hi[0] - lo[0]);
                let yy = lo[1] + t * (hi[1] - lo[1]);
                if yy < y[k] {
                    y[k] = yy;
                }
            }
        }
    }
    y.into_iter()
        .map(|v| if v.is_finite() { v } else { f64::NAN })
        .collect()
}

/// Wear between the before and the after contour (both in the before
/// photo's mm frame): signed worn area of the bottom band, mass loss
/// (Section 3.3.2: area x width x density) and wear profile `h(x)`.
pub fn photo_wear(
    before: &Contour,
    after: &Contour,
    params: &PhotoWearParams,
) -> Result<PhotoWear, PhotoWearError> {
    for (which, c) in [("before", before), ("after", after)] {
        if c.points.len() < 3 {
            return Err(PhotoWearError::TooFewPoints {
                which,
                n: c.points.len(),
            });
        }
    }
    let checks = [
        ("width_mm", params.width_mm, params.width_mm > 0.0),
        (
            "density_g_per_mm3",
            params.density_g_per_mm3,
            params.density_g_per_mm3 > 0.0,
        ),
        (
            "band_fraction",
            params.band_fraction,
            params.band_fraction > 0.0 && params.band_fraction <= 1.0,
        ),
        (
            "profile_step_mm",
            params.profile_step_mm,
            params.profile_step_mm > 0.0,
        ),
        (
            "edge_margin_mm",
            params.edge_margin_mm,
            params.edge_margin_mm >= 0.0,
        ),
    ];
    for (name, value, ok) in checks {
        if !ok || !value.is_finite() {
            return Err(PhotoWearError::Param { name, value });
        }
    }
    let bb = before.bbox();
    let ba = after.bbox();
    let x0 = bb[0].max(ba[0]) + params.edge_margin_mm;
    let x1 = bb[2].min(ba[2]) - params.edge_margin_mm;
    if x1 <= x0 {
        return Err(PhotoWearError::NoOverlap {
            before: [bb[0], bb[2]],
            after: [ba[0], ba[2]],
        });
    }
    let y_cut = bb[1] + params.band_fraction * (bb[3] - bb[1]);
    let area_b = signed_area(&clip_below(&before.points, y_cut)).abs();
    let area_a = signed_area(&clip_below(&after.points, y_cut)).abs();
    let area = area_b - area_a;

    let n = ((x1 - x0) / params.profile_step_mm).floor() as usize + 1;
    let xs: Vec<f64> = (0..n)
        .map(|i| x0 + i as f64 * params.profile_step_mm)
        .collect();
    let yb = bottom_curve(&before.points, &xs);
    let ya = bottom_curve(&after.points, &xs);
    let mut x_mm = Vec::with_capacity(n);
    let mut wear_mm = Vec::with_capacity(n);
    for ((x, b), a) in xs.iter().zip(&yb).zip(&ya) {
        if b.is_finite() && a.is_finite() {
            x_mm.push(*x);
            wear_mm.push(a - b);
        }
    }
    // Trapezoidal integrals of the positive and negative parts of h.
    let (mut worn, mut added) = (0.0, 0.0);
    for i in 1..x_mm.len() {
        let dx = x_mm[i] - x_mm[i - 1];
        worn += 0.5 * dx * (wear_mm[i].max(0.0) + wear_mm[i - 1].max(0.0));
        added += 0.5 * dx * ((-wear_mm[i]).max(0.0) + (-wear_mm[i - 1]).max(0.0));
    }
    Ok(PhotoWear {
        area_mm2: area,
        worn_area_mm2: worn,
        added_area_mm2: added,
        mass_loss_mg: area * params.width_mm * params.density_g_per_mm3 * 1000.0,
        y_cut_mm: y_cut,
        profile: WearProfile { x_mm, wear_mm },
    })
}

/// How well the after contour matches the before contour away from the
/// worn bottom: a worn block keeps its upper half, a different block does
/// not (see [`same_block`]).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct SameBlock {
    /// |length(after) − length(before)| of the x extents, mm.
    pub length_diff_mm: f64,
    /// RMS distance of the after contour's points in the upper half of the
    /// block (below the top 0.5 mm, which the glue hides) to the before
    /// contour, mm.
    pub upper_rms_mm: f64,
    /// Points that entered `upper_rms_mm`.
    pub upper_points: usize,
}

/// Length of the x extent above which two photos show different blocks:
/// wear rounds the bottom corners by tenths of a mm, it does not shorten
/// the block's upper half (mm).
pub const SAME_BLOCK_MAX_LENGTH_DIFF_MM: f64 = 0.25;
/// Upper-half RMS distance above which two photos show different blocks
/// (mm); on the 18 synthetic benchmark pairs the same block matches to
/// at most 0.006 mm RMS and 0.011 mm in length (`bench photos --set all`).
pub const SAME_BLOCK_MAX_UPPER_RMS_MM: f64 = 0.05;

/// Compare the upper half of the two outlines (both in the before frame,
/// y = 0 at the top, block at y < 0).
pub fn same_block(before: &Contour, after: &Contour) -> SameBlock {
    let bb = before.bbox();
    let ba = after.bbox();
    let y_lo = bb[1] + 0.5 * (bb[3] - bb[1]);
    let y_hi = bb[3] - 0.5;
    let (mut s, mut k) = (0.0, 0usize);
    for &p in after.points.iter().filter(|p| p[1] > y_lo && p[1] < y_hi) {
        s += crate::polygon::distance_to_polyline(p, &before.points).powi(2);
        k += 1;
    }
    SameBlock {
        length_diff_mm: ((ba[2] - ba[0]) - (bb[2] - bb[0])).abs(),
        upper_rms_mm: if k > 0 {
            (s / k as f64).sqrt()
        } else {
            f64::INFINITY
        },
        upper_points: k,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Block of length L and height H whose bottom follows `y = -H + h(x)`,
    /// as a dense CCW polyline.
    fn block(l: f64, hgt: f64, h: impl Fn(f64) -> f64, n: usize) -> Contour {
        let mut pts = Vec::new();
        for i in 0..=n {
            let x = l * i as f64 / n as f64;
            pts.push([x, -hgt + h(x)]);
        }
        pts.push([l, 0.0]);
        pts.push([0.0, 0.0]);
        Contour::new(pts)
    }

    #[test]
    fn parabolic_wear_area_profile_and_mass() {
        // Verification against the analytic integral: h(x) = h0 + c (x - L/2)^2
        // on [0, L] has area h0 L + c L^3 / 12.
        let (l, hgt, h0, c) = (30.0, 11.245, 0.05, 4e-4);
        let hw = |x: f64| h0 + c * (x - l / 2.0).powi(2);
        let before = block(l, hgt, |_| 0.0, 600);
        let after = block(l, hgt, hw, 6000);
        let p = PhotoWearParams::default();
        let w = photo_wear(&before, &after, &p).unwrap();
        let exact = h0 * l + c * l.powi(3) / 12.0;
        assert!(
            (w.area_mm2 - exact).abs() < 1e-6 * exact,
            "{} vs {exact}",
            w.area_mm2
        );
        let m = exact * 20.0 * 1.12e-3 * 1000.0;
        assert!((w.mass_loss_mg - m).abs() < 1e-6 * m);
        // Profile on [0.5, 29.5] with 0.05 mm steps; chord error of the
        // 0.005 mm polyline is below 1e-8 mm.
        assert_eq!(w.profile.x_mm.len(), 581);
        for (x, h) in w.profile.x_mm.iter().zip(&w.profile.wear_mm) {
            assert!((h - hw(*x)).abs() < 1e-8, "h({x}) = {h}");
        }
        assert!(w.added_area_mm2 == 0.0);
    }

    #[test]
    fn particle_reduces_signed_area_by_its_area() {
        // A stuck particle (triangle of base 1 mm, height 0.08 mm below the worn
        // bottom) reduces the signed worn area by exactly its area 0.04 mm^2.
        let (l, hgt) = (30.0, 10.0);
        let before = block(l, hgt, |_| 0.0, 300);
        let worn = |x: f64| 0.1 + 0.0 * x;
        let clean = block(l, hgt, worn, 300);
        let with = block(
            l,
            hgt,
            |x| worn(x) - (0.08 - 0.16 * (x - 10.0).abs()).max(0.0),
            3000,
        );
        let p = PhotoWearParams::default();
        let a = photo_wear(&before, &clean, &p).unwrap();
        let b = photo_wear(&before, &with, &p).unwrap();
        assert!((a.area_mm2 - 3.0).abs() < 1e-9);
        assert!(
            (a.area_mm2 - b.area_mm2 - 0.04).abs() < 1e-9,
            "{}",
            b.area_mm2
        );
        // The particle stays 0.02 mm above the before bottom: no added area.
        assert!(b.added_area_mm2 < 1e-12);
    }

    #[test]
    fn top_surface_and_side_shift_do_not_count() {
        // A different top (glue) does not enter the band; a small x shift of the
        // after contour cancels in the signed difference.
        let before = block(30.0, 10.0, |_| 0.0, 300);
        let mut after = block(30.0, 10.0, |_| 0.2, 300);
        for p in after.points.iter_mut() {
            p[0] += 0.02;
            if p[1] > -0.5 {
                p[1] += 0.3;
            }
        }
        let w = photo_wear(&before, &after, &PhotoWearParams::default()).unwrap();
        assert!((w.area_mm2 - 6.0).abs() < 1e-9, "{}", w.area_mm2);
    }

    #[test]
    fn clip_and_bottom_curve_of_a_square() {
        let sq = [[0.0, -2.0], [2.0, -2.0], [2.0, 0.0], [0.0, 0.0]];
        assert!((signed_area(&clip_below(&sq, -0.5)) - 3.0).abs() < 1e-12);
        let y = bottom_curve(&sq, &[-1.0, 0.0, 1.0, 2.5]);
        assert!(y[0].is_nan() && y[3].is_nan());
        assert_eq!(y[1], -2.0);
        assert_eq!(y[2], -2.0);
    }
}
