//! 2D transforms between photo pixel frames.
//!
//! Pixel coordinates are `(column, row)` with the centre of pixel `(i, j)` at
//! `(i, j)` (integer centres), row down. A transform maps a point of the
//! before photo to the corresponding point of the after photo.

/// A 2D affine map `q = M p + t`, stored as the top two rows of the 3x3
/// homogeneous matrix, row-major: `[[m00, m01, tx], [m10, m11, ty]]`.
///
/// A similarity (rotation `theta`, scale `s`, translation) has
/// `m00 = m11 = s cos(theta)`, `m10 = -m01 = s sin(theta)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Affine2 {
    /// Rows `[m00, m01, tx]` and `[m10, m11, ty]`.
    pub m: [[f64; 3]; 2],
}

impl Affine2 {
    /// The identity map.
    pub fn identity() -> Self {
        Affine2 {
            m: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]],
        }
    }

    /// A similarity from scale, rotation (radians, in the pixel frame: from
    /// the column axis towards the row axis) and translation.
    pub fn similarity(scale: f64, theta: f64, tx: f64, ty: f64) -> Self {
        let (s, c) = theta.sin_cos();
        Affine2 {
            m: [[scale * c, -scale * s, tx], [scale * s, scale * c, ty]],
        }
    }

    /// From a 3x3 row-major homogeneous matrix (the last row must be
    /// `[0, 0, 1]` up to rounding; it is ignored).
    pub fn from_matrix3(h: &[f64; 9]) -> Self {
        Affine2 {
            m: [[h[0], h[1], h[2]], [h[3], h[4], h[5]]],
        }
    }

    /// The 3x3 row-major homogeneous matrix.
    pub fn matrix3(&self) -> [f64; 9] {
        let m = &self.m;
        [
            m[0][0], m[0][1], m[0][2], m[1][0], m[1][1], m[1][2], 0.0, 0.0, 1.0,
        ]
    }

    /// Apply to a point `(column, row)`.
    #[inline]
    pub fn apply(&self, p: [f64; 2]) -> [f64; 2] {
        let m = &self.m;
        [
            m[0][0] * p[0] + m[0][1] * p[1] + m[0][2],
            m[1][0] * p[0] + m[1][1] * p[1] + m[1][2],
        ]
    }

    /// Determinant of the linear part.
    pub fn det(&self) -> f64 {
        self.m[0][0] * self.m[1][1] - self.m[0][1] * self.m[1][0]
    }

    /// Inverse map; `None` when the linear part is singular.
    pub fn inverse(&self) -> Option<Self> {
        let d = self.det();
        if !d.is_finite() || d.abs() < 1e-12 {
            return None;
        }
        let [[a, b, tx], [c, e, ty]] = self.m;
        let ia = e / d;
        let ib = -b / d;
        let ic = -c / d;
        let ie = a / d;
        Some(Affine2 {
            m: [
                [ia, ib, -(ia * tx + ib * ty)],
                [ic, ie, -(ic * tx + ie * ty)],
            ],
        })
    }

    /// `self ∘ other` (apply `other` first).
    pub fn compose(&self, other: &Affine2) -> Self {
        let a = &self.m;
        let b = &other.m;
        let mut m = [[0.0; 3]; 2];
        for (i, row) in m.iter_mut().enumerate() {
            for (j, v) in row.iter_mut().enumerate() {
                *v = a[i][0] * b[0][j] + a[i][1] * b[1][j];
            }
            row[2] += a[i][2];
        }
        Affine2 { m }
    }

    /// Isotropic scale: `sqrt(|det|)` (exact for a similarity).
    pub fn scale(&self) -> f64 {
        self.det().abs().sqrt()
    }

    /// Rotation angle in degrees in the pixel frame (from the column axis
    /// towards the row axis, i.e. clockwise on screen), from the polar part of
    /// the linear map (exact for a similarity).
    pub fn rotation_deg(&self) -> f64 {
        let m = &self.m;
        (m[1][0] - m[0][1]).atan2(m[0][0] + m[1][1]).to_degrees()
    }

    /// The same map expressed on images resampled by `factor` (a pixel of
    /// the resampled image covers `factor` x `factor` pixels of this one;
    /// pixel centres map as `x_small = (x + 0.5) / factor - 0.5`).
    pub fn rescaled(&self, factor: f64) -> Self {
        // x_small = x / f + c with c = 0.5 / f - 0.5.
        let c = 0.5 / factor - 0.5;
        let to_small = Affine2 {
            m: [[1.0 / factor, 0.0, c], [0.0, 1.0 / factor, c]],
        };
        let from_small = to_small.inverse().expect("factor > 0");
        to_small.compose(&self.compose(&from_small))
    }
}

/// Map a point from an image resampled by `factor` back to full resolution.
#[inline]
pub fn from_level(p: [f64; 2], factor: f64) -> [f64; 2] {
    [(p[0] + 0.5) * factor - 0.5, (p[1] + 0.5) * factor - 0.5]
}

/// Map a full-resolution point to an image resampled by `factor`.
#[inline]
pub fn to_level(p: [f64; 2], factor: f64) -> [f64; 2] {
    [(p[0] + 0.5) / factor - 0.5, (p[1] + 0.5) / factor - 0.5]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inverse_compose_and_parameters() {
        let t = Affine2::similarity(1.03, 0.2, 12.0, -7.5);
        let i = t.inverse().unwrap();
        let p = [123.0, 45.0];
        let q = i.apply(t.apply(p));
        assert!((q[0] - p[0]).abs() < 1e-12 && (q[1] - p[1]).abs() < 1e-12);
        assert!((t.scale() - 1.03).abs() < 1e-12);
        assert!((t.rotation_deg() - 0.2f64.to_degrees()).abs() < 1e-10);
        let r = t.rescaled(4.0);
        let ps = to_level(p, 4.0);
        let qs = r.apply(ps);
        let qf = from_level(qs, 4.0);
        let qd = t.apply(p);
        assert!((qf[0] - qd[0]).abs() < 1e-10 && (qf[1] - qd[1]).abs() < 1e-10);
    }
}
