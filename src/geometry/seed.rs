//! Edge seeding (Section 2.5.2, Fig. 11b): the four block corners on the
//! smoothed contour and equidistant nodes along each side.
//!
//! Corners. The block's top corners (where the sides meet the glued top
//! surface) are sharp, the bottom ones (where the sides meet the contact
//! surface) are rounded by wear, the leading one strongly (radius ~1.5 mm in
//! the paper's photos). A rounded corner has no unique corner point; we
//! define each corner as **the point of the spline closest to the
//! corresponding corner of the spline's bounding box** (for a circular arc of
//! a 90 degree corner this is the arc's midpoint, at 45 degrees). This is
//! robust: unlike a curvature maximum it does not depend on noise in the
//! second derivative, and it splits a rounded edge evenly between the side
//! and the contact surface. The corners must appear counter-clockwise in the
//! order bottom-left, bottom-right, top-right, top-left.
//!
//! Seeds. The contact surface (bottom, between the bottom corners) gets `nx`
//! equal arc-length segments (the paper's d = l/25 for nx = 25), so does the
//! top; each side gets `ny` equal segments.

use super::{BSpline, GeometryError};

/// Node counts per side.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SeedParams {
    /// Segments along the contact surface and the top (paper: 25, d = l/25).
    pub nx: usize,
    /// Segments along each side (paper: 9 for the unworn block).
    pub ny: usize,
}

impl Default for SeedParams {
    fn default() -> Self {
        SeedParams { nx: 25, ny: 9 }
    }
}

/// Corner parameters on the spline, each in [0, 1).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Corners {
    pub bottom_left: f64,
    pub bottom_right: f64,
    pub top_right: f64,
    pub top_left: f64,
}

/// Seeded spline parameters of the four sides, unwrapped (they may exceed 1;
/// the spline takes `t` modulo 1).
///
/// - `bottom[i]`, i = 0..=nx: bottom-left -> bottom-right (contact surface);
/// - `trailing[j]`, j = 0..=ny: bottom-right -> top-right (max x side);
/// - `top[i]`, i = 0..=nx: top-left -> top-right (glued surface);
/// - `leading[j]`, j = 0..=ny: bottom-left -> top-left (min x side).
///
/// Shared corners are the same points.
#[derive(Debug, Clone, PartialEq)]
pub struct EdgeSeed {
    pub corners: Corners,
    pub bottom: Vec<f64>,
    pub trailing: Vec<f64>,
    pub top: Vec<f64>,
    pub leading: Vec<f64>,
}

/// Find the four corners (see the module doc).
pub fn find_corners(spline: &BSpline) -> Result<Corners, GeometryError> {
    let b = spline.bbox();
    let bl = spline.closest([b[0], b[1]]).0;
    let br = spline.closest([b[2], b[1]]).0;
    let tr = spline.closest([b[2], b[3]]).0;
    let tl = spline.closest([b[0], b[3]]).0;
    let gap = |a: f64, c: f64| (c - a).rem_euclid(1.0);
    let total = gap(bl, br) + gap(br, tr) + gap(tr, tl) + gap(tl, bl);
    let distinct = [gap(bl, br), gap(br, tr), gap(tr, tl), gap(tl, bl)]
        .iter()
        .all(|g| *g > 1e-9);
    if (total - 1.0).abs() > 1e-9 || !distinct {
        return Err(GeometryError::Corners {
            reason: format!(
                "the points closest to the bounding-box corners are not in counter-clockwise order \
                 bottom-left, bottom-right, top-right, top-left (parameters {bl:.4}, {br:.4}, {tr:.4}, {tl:.4}); \
                 the contour is not block-shaped"
            ),
        });
    }
    Ok(Corners {
        bottom_left: bl,
        bottom_right: br,
        top_right: tr,
        top_left: tl,
    })
}

/// `k + 1` parameters from `a` to `b` (unwrapped, `b > a`) at equal arc length.
fn equidistant(spline: &BSpline, a: f64, b: f64, k: usize) -> Vec<f64> {
    let (sa, sb) = (spline.arc_at(a), spline.arc_at(b));
    let mut v: Vec<f64> = (0..=k)
        .map(|i| spline.param_at_arc(sa + (sb - sa) * i as f64 / k as f64))
        .collect();
    v[0] = a;
    v[k] = b;
    v
}

/// Seed the four sides (see the module doc).
pub fn seed_edges(spline: &BSpline, params: &SeedParams) -> Result<EdgeSeed, GeometryError> {
    for (name, v) in [("nx", params.nx), ("ny", params.ny)] {
        if !(1..=2000).contains(&v) {
            return Err(GeometryError::Param {
                name,
                value: v.to_string(),
                reason: "segments per side must be in 1..=2000".into(),
            });
        }
    }
    let c = find_corners(spline)?;
    let bl = c.bottom_left;
    let br = bl + (c.bottom_right - bl).rem_euclid(1.0);
    let tr = br + (c.top_right - br).rem_euclid(1.0);
    let tl = tr + (c.top_left - tr).rem_euclid(1.0);
    let bl2 = bl + 1.0;
    let bottom = equidistant(spline, bl, br, params.nx);
    let trailing = equidistant(spline, br, tr, params.ny);
    let mut top = equidistant(spline, tr, tl, params.nx);
    top.reverse();
    let mut leading = equidistant(spline, tl, bl2, params.ny);
    leading.reverse();
    Ok(EdgeSeed {
        corners: c,
        bottom,
        trailing,
        top,
        leading,
    })
}
