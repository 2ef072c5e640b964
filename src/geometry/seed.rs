//! Edge seeding (Section 2.5.2, Figs. 11b and 12): the four block corners on
//! the smoothed contour and the nodes along each side.
//!
//! **Top corners.** The top is the glued surface (y = 0); its corners are
//! sharp. On a glued-top fit ([`crate::geometry::fit_smoothing_spline`]) they
//! are the spline's sharp corners, i.e. the intersections of the fitted sides
//! with the top line; otherwise the spline points closest to the top corners
//! of the bounding box.
//!
//! **Bottom corners.** The bottom ones (where the sides meet the contact
//! surface) are rounded by wear, the leading one strongly (radius ~1.2-2 mm,
//! Fig. 2). A rounded corner has no unique corner point. Start: the spline
//! point closest to the bounding-box corner, i.e. the middle (45 degrees) of
//! the rounded edge (robust: no second derivative of noisy data). That point
//! is kept on an edge whose radius there is at least the contact spacing d:
//! the first contact chord then lies on the arc, and the corner in the middle
//! splits the turning evenly between the first contact chord and the first
//! side chord, which for a given corner angle of the corner element gives
//! the least chord area (the area of a chord of turning theta on radius r is
//! r^2 (theta - sin theta) / 2). On a smaller edge (radius < d, the trailing
//! fillets of 0.4-0.7 mm) a contact chord of length d reaches past the arc onto
//! the flat and cuts a triangle of about d r (1 - cos phi) / 2 off the corner,
//! phi being the corner's turn from the contact surface; so the corner moves
//! to the point where the tangent has turned `small_corner_turn_deg` (20)
//! from the contact direction, and the side seeds resolve the rest of the arc.
//!
//! **Contact surface and top.** `nx` equal arc-length segments between the
//! corners: the paper's equidistant seeding d = l/25 for nx = 25 (Fig. 11b),
//! l being the contact surface's length between the bottom corners. The FE
//! contact relies on it; it is not graded.
//!
//! **Sides** (`ny` segments each; choices of ours, the paper shows uniform
//! side seeds on the unworn block, Fig. 12a). A straight-edged mesh misses the
//! chord segments between its boundary edges and the curve, and at 25 x 9
//! uniform side seeds (~1.25 mm) over a 1.5 mm fillet miss ~0.1 % of the
//! area. So the side nodes are placed at equal steps of the measure
//! `M = integral (1 + w |kappa| [|kappa| > kappa_r]) ds`: arc length plus
//! `w = turn_weight_mm` mm per radian of turning on rounded stretches (radius
//! below `1 / kappa_r` = 5 mm; the straight sides, the top corners' straight
//! spans and the gently curved contact surface count as length only), which
//! puts more nodes where the side rounds into the contact surface. The
//! element at a rounded corner has the two first boundary chords as edges;
//! its corner angle is 180 degrees minus the turning between the chords, and
//! grows towards 180 as the chords shorten. So the first side node is moved
//! up the side, where needed, until that angle is at most
//! `max_corner_angle_deg` (145: scaled Jacobian >= sin 145 = 0.57), and the
//! remaining `ny - 1` segments are graded from there. Nodes stay points of
//! the spline: only their spline parameters are chosen.

use super::{BSpline, GeometryError};

/// Node counts per side and the grading of the sides (module doc).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SeedParams {
    /// Segments along the contact surface and the top (paper: 25, d = l/25).
    pub nx: usize,
    /// Segments along each side (paper: 9 for the unworn block).
    pub ny: usize,
    /// Largest corner angle of the element at a rounded bottom corner, deg.
    pub max_corner_angle_deg: f64,
    /// Side grading: mm of side length that one radian of turning on a
    /// rounded stretch counts as (0 = uniform arc length).
    pub turn_weight_mm: f64,
    /// Curvature above which a stretch counts as rounded, 1/mm.
    pub rounded_curvature: f64,
    /// Turn of a small rounded corner (radius < d) from the contact direction, deg.
    pub small_corner_turn_deg: f64,
}

impl Default for SeedParams {
    fn default() -> Self {
        SeedParams {
            nx: 25,
            ny: 9,
            max_corner_angle_deg: 149.0,
            turn_weight_mm: 1.0,
            rounded_curvature: 0.2,
            small_corner_turn_deg: 20.0,
        }
    }
}

impl SeedParams {
    /// `nx` x `ny` segments with the default grading.
    pub fn counts(nx: usize, ny: usize) -> Self {
        SeedParams {
            nx,
            ny,
            ..SeedParams::default()
        }
    }

    /// Uniform seeding (the earlier scheme): every side at equal arc length,
    /// the bottom corners at the middle of the rounded edges.
    pub fn uniform(nx: usize, ny: usize) -> Self {
        SeedParams {
            nx,
            ny,
            max_corner_angle_deg: 180.0,
            turn_weight_mm: 0.0,
            rounded_curvature: 0.2,
            small_corner_turn_deg: 0.0,
        }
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

/// Find the four corners: the top ones (sharp corners of a glued-top fit,
/// else closest points) and the middle of each rounded bottom edge (the
/// spline point closest to the bounding-box corner). [`seed_edges`] moves a
/// small rounded bottom corner towards the contact surface (module doc).
pub fn find_corners(spline: &BSpline) -> Result<Corners, GeometryError> {
    let b = spline.bbox();
    let bl = spline.closest([b[0], b[1]]).0;
    let br = spline.closest([b[2], b[1]]).0;
    // Top corners: the sharp corners of a glued-top fit, else closest points.
    let sharp = |q: [f64; 2]| {
        spline
            .sharp_corners()
            .iter()
            .map(|&t| {
                let p = spline.eval(t);
                (t, (p[0] - q[0]).hypot(p[1] - q[1]))
            })
            .min_by(|a, c| a.1.total_cmp(&c.1))
    };
    let top = |q: [f64; 2]| match sharp(q) {
        Some((t, _)) if spline.sharp_corners().len() >= 2 => t,
        _ => spline.closest(q).0,
    };
    let tr = top([b[2], b[3]]);
    let tl = top([b[0], b[3]]);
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

/// `k + 1` parameters from `a` to `b` (unwrapped, any order) at equal steps of
/// the grading measure `M` (module doc), tabulated with 3-point Gauss-Legendre
/// on one interval per knot span (no evaluation at the ends, where a sharp
/// corner has zero parametric speed) and inverted by linear interpolation.
fn graded(spline: &BSpline, a: f64, b: f64, k: usize, p: &SeedParams) -> Vec<f64> {
    let (lo, hi) = (a.min(b), a.max(b));
    let steps = ((hi - lo) * spline.spans() as f64).ceil().max(8.0) as usize;
    let h = (hi - lo) / steps as f64;
    let g = 0.5 * (0.6f64).sqrt() * h;
    let density = |t: f64| {
        let d = spline.deriv(t);
        let speed = d[0].hypot(d[1]);
        let kappa = spline.curvature(t).abs();
        let turn = if kappa.is_finite() && kappa > p.rounded_curvature {
            p.turn_weight_mm * kappa
        } else {
            0.0
        };
        speed * (1.0 + turn)
    };
    let mut m = Vec::with_capacity(steps + 1);
    m.push(0.0);
    for i in 0..steps {
        let mid = lo + (i as f64 + 0.5) * h;
        let inc = h * (5.0 * density(mid - g) + 8.0 * density(mid) + 5.0 * density(mid + g)) / 18.0;
        m.push(m[i] + inc);
    }
    let total = m[steps];
    let mut v = Vec::with_capacity(k + 1);
    v.push(lo);
    let mut j = 0;
    for i in 1..k {
        let target = total * i as f64 / k as f64;
        while j + 1 < steps && m[j + 1] < target {
            j += 1;
        }
        let u = ((target - m[j]) / (m[j + 1] - m[j]).max(1e-300)).clamp(0.0, 1.0);
        v.push(lo + (j as f64 + u) * h);
    }
    v.push(hi);
    if a > b {
        v.reverse();
    }
    v
}

/// Interior angle (deg, 0..180) at `spline(c)` between the chords to
/// `spline(p)` and `spline(q)`.
fn chord_angle(spline: &BSpline, c: f64, p: f64, q: f64) -> f64 {
    let (o, a, b) = (spline.eval(c), spline.eval(p), spline.eval(q));
    let e1 = [a[0] - o[0], a[1] - o[1]];
    let e2 = [b[0] - o[0], b[1] - o[1]];
    (e1[0] * e2[1] - e1[1] * e2[0])
        .abs()
        .atan2(e1[0] * e2[0] + e1[1] * e2[1])
        .to_degrees()
}

/// Side seed from the bottom corner `c` to the top corner `top` (unwrapped
/// parameters, either order), `ny` segments: graded, with the first node
/// moved towards `top` until the corner angle with the first contact node
/// `b1` is at most the limit (module doc).
fn side_seed(spline: &BSpline, c: f64, b1: f64, top: f64, p: &SeedParams) -> Vec<f64> {
    let v = graded(spline, c, top, p.ny, p);
    if p.ny < 2 || chord_angle(spline, c, b1, v[1]) <= p.max_corner_angle_deg {
        return v;
    }
    // The angle falls as the first side node moves up; bisect for the limit.
    let (mut near, mut far) = (v[1], v[p.ny - 1]);
    if chord_angle(spline, c, b1, far) > p.max_corner_angle_deg {
        return v;
    }
    for _ in 0..60 {
        let mid = 0.5 * (near + far);
        if chord_angle(spline, c, b1, mid) > p.max_corner_angle_deg {
            near = mid;
        } else {
            far = mid;
        }
    }
    let mut out = vec![c];
    out.extend(graded(spline, far, top, p.ny - 1, p));
    out
}

/// Signed angle (deg) from direction `u` to the spline tangent at `t`.
fn turn_from(spline: &BSpline, u: [f64; 2], t: f64) -> f64 {
    let d = spline.deriv(t);
    (u[0] * d[1] - u[1] * d[0])
        .atan2(u[0] * d[0] + u[1] * d[1])
        .to_degrees()
}

/// A small rounded bottom corner (module doc): from the mid-edge point `t0`
/// walk towards the contact surface (`dir` = +1 from the leading corner, -1
/// from the trailing one) to the point whose tangent has turned `phi` deg
/// from the contact direction `u`; `t0` if there is none within `reach` of
/// parameter.
fn lower_corner(spline: &BSpline, t0: f64, dir: f64, u: [f64; 2], phi: f64, reach: f64) -> f64 {
    let above = |t: f64| turn_from(spline, u, t).abs() > phi;
    if !above(t0) {
        return t0;
    }
    let h = 0.125 / spline.spans() as f64;
    let steps = (reach / h).ceil() as usize;
    let mut prev = t0;
    for i in 1..=steps {
        let t = t0 + dir * h * i as f64;
        if !above(t) {
            let (mut a, mut b) = (prev, t);
            for _ in 0..50 {
                let m = 0.5 * (a + b);
                if above(m) {
                    a = m;
                } else {
                    b = m;
                }
            }
            return b;
        }
        prev = t;
    }
    t0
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
    for (name, v, lo, hi) in [
        (
            "max_corner_angle_deg",
            params.max_corner_angle_deg,
            90.0,
            180.0,
        ),
        ("turn_weight_mm", params.turn_weight_mm, 0.0, 1e3),
        ("rounded_curvature", params.rounded_curvature, 0.0, 1e6),
        (
            "small_corner_turn_deg",
            params.small_corner_turn_deg,
            0.0,
            45.0,
        ),
    ] {
        if !(v >= lo && v <= hi) {
            return Err(GeometryError::Param {
                name,
                value: v.to_string(),
                reason: format!("must be in {lo}..={hi}"),
            });
        }
    }
    let mut c = find_corners(spline)?;
    let bl0 = c.bottom_left;
    let br0 = bl0 + (c.bottom_right - bl0).rem_euclid(1.0);
    let tr = br0 + (c.top_right - br0).rem_euclid(1.0);
    let tl = tr + (c.top_left - tr).rem_euclid(1.0);
    // Small rounded bottom corners move towards the contact surface.
    let d = (spline.arc_at(br0) - spline.arc_at(bl0)) / params.nx as f64;
    let (pa, pb) = (spline.eval(bl0), spline.eval(br0));
    let len = (pb[0] - pa[0]).hypot(pb[1] - pa[1]);
    let u = [(pb[0] - pa[0]) / len, (pb[1] - pa[1]) / len];
    let small = |t: f64| spline.curvature(t).abs() * d > 1.0;
    let reach = 0.25 * (br0 - bl0);
    let phi = params.small_corner_turn_deg;
    let bl = if phi > 0.0 && small(bl0) {
        lower_corner(spline, bl0, 1.0, u, phi, reach)
    } else {
        bl0
    };
    let br = if phi > 0.0 && small(br0) {
        lower_corner(spline, br0, -1.0, u, phi, reach)
    } else {
        br0
    };
    c.bottom_left = bl.rem_euclid(1.0);
    c.bottom_right = br.rem_euclid(1.0);
    let bottom = equidistant(spline, bl, br, params.nx);
    let trailing = side_seed(spline, br, bottom[params.nx - 1], tr, params);
    let mut top = equidistant(spline, tr, tl, params.nx);
    top.reverse();
    let leading = side_seed(spline, bl + 1.0, bottom[1] + 1.0, tl, params);
    Ok(EdgeSeed {
        corners: c,
        bottom,
        trailing,
        top,
        leading,
    })
}
