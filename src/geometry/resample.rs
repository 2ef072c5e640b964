//! A closed polyline resampled through its points by a piecewise cubic
//! Hermite (Catmull-Rom) interpolation (`splines`), instead of along its
//! chords: for outlines whose points are far apart compared with their
//! curvature, as the boundary of a wear mesh (a node every ~1 mm around
//! fillets of ~1 mm radius), whose chords cut the rounded parts.
//!
//! The keys are the points at their cumulative chord length `s`, for `x(s)`
//! and `y(s)` separately, wrapped by one key at each end so that the closing
//! segments have neighbours. The `splines` crate takes the tangent at key `k`
//! as the central difference `(p[k+1] - p[k-1]) / (s[k+1] - s[k-1])`
//! (Catmull-Rom on non-uniform keys). A corner (a turn of more than
//! `corner_deg` between consecutive chords: the glued top's corners) keeps
//! straight segments on both sides (`Interpolation::Linear` on the two keys
//! before it, the crate's per-segment interpolation mode), so that the cubic
//! does not overshoot there.
//!
//! This interpolates: the curve passes through every point. Smoothing noisy
//! points is [`super::fit_smoothing_spline`]'s job (the `splines` crate has
//! no smoothing).

use splines::{Interpolation, Key, Spline};

/// Turn (degrees) between consecutive chords above which a point is a
/// corner and its two neighbouring segments stay straight.
pub const CORNER_DEG: f64 = 45.0;

/// Interpolating closed curve through a polygon's points.
#[derive(Debug, Clone)]
pub struct ClosedCurve {
    x: Spline<f64, f64>,
    y: Spline<f64, f64>,
    /// Cumulative chord length of the points, `s[m]` = perimeter.
    s: Vec<f64>,
}

impl ClosedCurve {
    /// The curve through `points` (closed: the last point joins the first),
    /// straight at corners sharper than `corner_deg`. `None` for fewer than
    /// 3 points, repeated consecutive points or non-finite coordinates.
    pub fn new(points: &[[f64; 2]], corner_deg: f64) -> Option<ClosedCurve> {
        let m = points.len();
        if m < 3 || points.iter().flatten().any(|v| !v.is_finite()) {
            return None;
        }
        let at = |k: isize| points[k.rem_euclid(m as isize) as usize];
        let mut s = Vec::with_capacity(m + 1);
        s.push(0.0);
        for k in 0..m {
            let (a, b) = (at(k as isize), at(k as isize + 1));
            let d = (b[0] - a[0]).hypot(b[1] - a[1]);
            if d <= 0.0 {
                return None;
            }
            s.push(s[k] + d);
        }
        let len = s[m];
        let cos_corner = corner_deg.to_radians().cos();
        let corner = |k: isize| {
            let (p, c, n) = (at(k - 1), at(k), at(k + 1));
            let (u, v) = ([c[0] - p[0], c[1] - p[1]], [n[0] - c[0], n[1] - c[1]]);
            let cos = (u[0] * v[0] + u[1] * v[1]) / (u[0].hypot(u[1]) * v[0].hypot(v[1]));
            cos < cos_corner
        };
        // keys -1 ..= m + 1 (key m is point 0 again), parameter s
        let param = |k: isize| -> f64 {
            if k < 0 {
                -(len - s[m - 1])
            } else if k as usize > m {
                len + s[1]
            } else {
                s[k as usize]
            }
        };
        let mode = |k: isize| {
            // segment k .. k+1 is straight if either end is a corner
            if corner(k) || corner(k + 1) {
                Interpolation::Linear
            } else {
                Interpolation::CatmullRom
            }
        };
        let keys = |axis: usize| {
            (-1..=m as isize + 1)
                .map(|k| Key::new(param(k), at(k)[axis], mode(k)))
                .collect::<Vec<_>>()
        };
        Some(ClosedCurve {
            x: Spline::from_vec(keys(0)),
            y: Spline::from_vec(keys(1)),
            s,
        })
    }

    /// Perimeter of the polygon (the parameter range), mm.
    pub fn chord_length(&self) -> f64 {
        self.s[self.s.len() - 1]
    }

    /// Point at chord-length parameter `t` (wrapped into `[0, perimeter)`).
    pub fn point(&self, t: f64) -> [f64; 2] {
        let len = self.chord_length();
        let t = t.rem_euclid(len);
        let x = self.x.sample(t);
        let y = self.y.sample(t);
        match (x, y) {
            (Some(x), Some(y)) => [x, y],
            // the keys cover [-first, len + second], so this does not happen
            _ => [f64::NAN, f64::NAN],
        }
    }

    /// `n` points of the curve at equal steps of its own arc length,
    /// starting at the first polygon point. The arc length is tabulated on
    /// `sub` steps per polygon segment (the error of the steps is of order
    /// `(segment / sub)^2` times the curvature).
    pub fn resample(&self, n: usize, sub: usize) -> Vec<[f64; 2]> {
        let sub = sub.max(1);
        let m = self.s.len() - 1;
        let mut ts = Vec::with_capacity(m * sub + 1);
        for k in 0..m {
            for j in 0..sub {
                ts.push(self.s[k] + (self.s[k + 1] - self.s[k]) * j as f64 / sub as f64);
            }
        }
        ts.push(self.chord_length());
        let pts: Vec<[f64; 2]> = ts.iter().map(|&t| self.point(t)).collect();
        let mut arc = Vec::with_capacity(pts.len());
        arc.push(0.0);
        for w in pts.windows(2) {
            let prev = arc[arc.len() - 1];
            arc.push(prev + (w[1][0] - w[0][0]).hypot(w[1][1] - w[0][1]));
        }
        let total = arc[arc.len() - 1];
        let mut out = Vec::with_capacity(n);
        let mut i = 0;
        for j in 0..n {
            let target = total * j as f64 / n as f64;
            while i + 2 < arc.len() && arc[i + 1] < target {
                i += 1;
            }
            let u = ((target - arc[i]) / (arc[i + 1] - arc[i]).max(1e-300)).clamp(0.0, 1.0);
            out.push(self.point(ts[i] + u * (ts[i + 1] - ts[i])));
        }
        out
    }
}

/// `points` (a closed polygon) resampled to `n` points at equal arc length
/// along the Catmull-Rom curve through them ([`ClosedCurve`], corners above
/// [`CORNER_DEG`] kept straight). `None` as [`ClosedCurve::new`].
pub fn resample_closed(points: &[[f64; 2]], n: usize) -> Option<Vec<[f64; 2]>> {
    Some(ClosedCurve::new(points, CORNER_DEG)?.resample(n, 16))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn passes_through_the_points_and_keeps_corners() {
        let sq = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
        let c = ClosedCurve::new(&sq, CORNER_DEG).unwrap();
        for (k, p) in sq.iter().enumerate() {
            let q = c.point(k as f64);
            assert!((q[0] - p[0]).abs() < 1e-12 && (q[1] - p[1]).abs() < 1e-12);
        }
        // every corner is sharp: the square stays a square
        let q = c.point(0.5);
        assert!((q[0] - 0.5).abs() < 1e-12 && q[1].abs() < 1e-12, "{q:?}");
        let r = resample_closed(&sq, 8).unwrap();
        assert_eq!(r.len(), 8);
        assert!(
            (r[1][0] - 0.5).abs() < 1e-9 && r[1][1].abs() < 1e-9,
            "{r:?}"
        );
        assert!(ClosedCurve::new(&sq[..2], CORNER_DEG).is_none());
        assert!(ClosedCurve::new(&[[0.0, 0.0], [0.0, 0.0], [1.0, 1.0]], CORNER_DEG).is_none());
    }
}
