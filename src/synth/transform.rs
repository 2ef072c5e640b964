//! 3x3 homogeneous transforms, row-major, acting on column vectors
//! (x, y, 1): block mm -> pixel (column, row), and pixel -> pixel.

/// Row-major 3x3 matrix.
pub type Mat3 = [[f64; 3]; 3];

/// Identity.
pub const IDENTITY: Mat3 = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];

/// Matrix product `a * b` (apply `b` first).
pub fn mat_mul(a: &Mat3, b: &Mat3) -> Mat3 {
    let mut c = [[0.0; 3]; 3];
    for (i, ci) in c.iter_mut().enumerate() {
        for (j, cij) in ci.iter_mut().enumerate() {
            *cij = (0..3).map(|k| a[i][k] * b[k][j]).sum();
        }
    }
    c
}

/// Inverse by the adjugate; `None` if singular.
pub fn mat_inv(m: &Mat3) -> Option<Mat3> {
    let [[a, b, c], [d, e, f], [g, h, i]] = *m;
    let co = [
        [e * i - f * h, c * h - b * i, b * f - c * e],
        [f * g - d * i, a * i - c * g, c * d - a * f],
        [d * h - e * g, b * g - a * h, a * e - b * d],
    ];
    let det = a * co[0][0] + b * co[1][0] + c * co[2][0];
    if det.abs() < 1e-300 || !det.is_finite() {
        return None;
    }
    let mut r = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            r[i][j] = co[i][j] / det;
        }
    }
    Some(r)
}

/// Apply to a point (with the homogeneous divide).
#[inline]
pub fn apply(m: &Mat3, p: [f64; 2]) -> [f64; 2] {
    let x = m[0][0] * p[0] + m[0][1] * p[1] + m[0][2];
    let y = m[1][0] * p[0] + m[1][1] * p[1] + m[1][2];
    let w = m[2][0] * p[0] + m[2][1] * p[1] + m[2][2];
    [x / w, y / w]
}

/// Similarity in pixel (column, row) coordinates about the centre `c`:
/// `p' = s R(theta) (p - c) + c + shift`, with
/// `R = [[cos, -sin], [sin, cos]]` acting on (column, row). Because rows grow
/// downwards, a positive angle turns the picture clockwise on screen.
pub fn similarity_about(c: [f64; 2], scale: f64, rotation_deg: f64, shift: [f64; 2]) -> Mat3 {
    let (sn, cs) = rotation_deg.to_radians().sin_cos();
    let (a, b) = (scale * cs, scale * sn);
    [
        [a, -b, c[0] - (a * c[0] - b * c[1]) + shift[0]],
        [b, a, c[1] - (b * c[0] + a * c[1]) + shift[1]],
        [0.0, 0.0, 1.0],
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inverse_and_similarity() {
        let s = similarity_about([100.0, 50.0], 1.02, 1.3, [12.5, -7.0]);
        let inv = mat_inv(&s).unwrap();
        let p = [321.0, -44.0];
        let q = apply(&inv, apply(&s, p));
        assert!((q[0] - p[0]).abs() < 1e-10 && (q[1] - p[1]).abs() < 1e-10);
        let c = apply(&s, [100.0, 50.0]);
        assert!((c[0] - 112.5).abs() < 1e-12 && (c[1] - 43.0).abs() < 1e-12);
        let id = mat_mul(&s, &inv);
        for (i, row) in id.iter().enumerate() {
            for (j, v) in row.iter().enumerate() {
                assert!((v - IDENTITY[i][j]).abs() < 1e-12);
            }
        }
        assert!(mat_inv(&[[1.0, 2.0, 0.0], [2.0, 4.0, 0.0], [0.0, 0.0, 1.0]]).is_none());
    }
}
