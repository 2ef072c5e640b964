//! Closed polygons as point lists `[x, y]`: the shoelace area and the
//! even-odd point-in-polygon test, used by every stage (photo pixels, mm
//! contours, generated shapes). The first point is not repeated at the end.
//!
//! [`Contour`] (a closed polyline in mm, the world frame) lives here too: the
//! photo stage's scaling step makes it and every stage downstream takes it,
//! so it belongs to the foundation rather than to one of them.

mod contour;
pub use contour::Contour;

/// Signed area by the shoelace formula,
/// `A = 1/2 sum_i (x_i y_{i+1} - x_{i+1} y_i)`: positive when the points run
/// counter-clockwise in a frame with y up (in image coordinates
/// `(column, row)`, row down, positive for clockwise-in-world).
pub fn signed_area(p: &[[f64; 2]]) -> f64 {
    let n = p.len();
    let mut a = 0.0;
    for i in 0..n {
        let q = p[i];
        let s = p[(i + 1) % n];
        a += q[0] * s[1] - s[0] * q[1];
    }
    0.5 * a
}

/// Even-odd test: whether `p` lies inside the closed polygon `poly` (a ray
/// towards +x crosses its edges an odd number of times). Points on an edge
/// may fall on either side.
pub fn point_in_polygon(p: [f64; 2], poly: &[[f64; 2]]) -> bool {
    let n = poly.len();
    let mut inside = false;
    let mut j = n.wrapping_sub(1);
    for i in 0..n {
        let (a, b) = (poly[i], poly[j]);
        if (a[1] > p[1]) != (b[1] > p[1]) {
            let x = a[0] + (p[1] - a[1]) * (b[0] - a[0]) / (b[1] - a[1]);
            if p[0] < x {
                inside = !inside;
            }
        }
        j = i;
    }
    inside
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unit_square() {
        let sq = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
        assert_eq!(signed_area(&sq), 1.0);
        let mut cw = sq;
        cw.reverse();
        assert_eq!(signed_area(&cw), -1.0);
        assert!(point_in_polygon([0.5, 0.5], &sq) && point_in_polygon([0.5, 0.5], &cw));
        assert!(!point_in_polygon([1.5, 0.5], &sq) && !point_in_polygon([0.5, -0.1], &sq));
        assert_eq!(signed_area(&[]), 0.0);
        assert!(!point_in_polygon([0.0, 0.0], &[]));
    }
}
