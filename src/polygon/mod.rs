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

/// Orientation of the triangle `a, b, c`: twice its signed area (> 0 when
/// counter-clockwise).
fn orient(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> f64 {
    (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
}

/// Whether `c` (collinear with `a, b`) lies within the bounding box of the
/// segment `a b`.
fn within(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> bool {
    c[0] >= a[0].min(b[0])
        && c[0] <= a[0].max(b[0])
        && c[1] >= a[1].min(b[1])
        && c[1] <= a[1].max(b[1])
}

/// Whether the closed segments `p1 p2` and `q1 q2` share a point (crossing,
/// touching or overlapping), by the orientation signs.
pub fn segments_intersect(p1: [f64; 2], p2: [f64; 2], q1: [f64; 2], q2: [f64; 2]) -> bool {
    let (d1, d2) = (orient(q1, q2, p1), orient(q1, q2, p2));
    let (d3, d4) = (orient(p1, p2, q1), orient(p1, p2, q2));
    if ((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0))
        && ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0))
    {
        return true;
    }
    (d1 == 0.0 && within(q1, q2, p1))
        || (d2 == 0.0 && within(q1, q2, p2))
        || (d3 == 0.0 && within(p1, p2, q1))
        || (d4 == 0.0 && within(p1, p2, q2))
}

/// The first pair of edges `(k, m)`, `k < m`, of the closed polygon `p`
/// (edge `k` runs from `p[k]` to `p[k + 1]`, the last one back to `p[0]`)
/// that meet although the polygon is simple only if they do not: two
/// non-adjacent edges sharing any point, or two adjacent edges folding back
/// onto each other (collinear, pointing back). `None` for a simple polygon.
/// Every pair is tested (O(n^2)): the polygons checked here have a few
/// hundred vertices, where a sweep line gains nothing worth its code.
pub fn first_self_intersection(p: &[[f64; 2]]) -> Option<(usize, usize)> {
    let n = p.len();
    if n < 3 {
        return None;
    }
    let edge = |k: usize| (p[k], p[(k + 1) % n]);
    for k in 0..n {
        let (a, b) = edge(k);
        // Adjacent edge k+1 folding back onto edge k.
        let c = p[(k + 2) % n];
        let back = (a[0] - b[0]) * (c[0] - b[0]) + (a[1] - b[1]) * (c[1] - b[1]);
        if orient(a, b, c) == 0.0 && back > 0.0 {
            return Some(if k + 1 < n { (k, k + 1) } else { (0, k) });
        }
        for m in k + 2..n {
            if k == 0 && m == n - 1 {
                continue; // adjacent through p[0]
            }
            let (q1, q2) = edge(m);
            if segments_intersect(a, b, q1, q2) {
                return Some((k, m));
            }
        }
    }
    None
}

/// Distance from `p` to the segment `a`-`b` (to `a` when the segment has
/// zero length).
pub fn distance_to_segment(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let l2 = dx * dx + dy * dy;
    let t = if l2 > 0.0 {
        (((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / l2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (a[0] + t * dx - p[0]).hypot(a[1] + t * dy - p[1])
}

/// Unsigned distance from `p` to the closed polyline `poly` (the last point
/// joins the first).
pub fn distance_to_polyline(p: [f64; 2], poly: &[[f64; 2]]) -> f64 {
    let n = poly.len();
    (0..n)
        .map(|i| distance_to_segment(p, poly[i], poly[(i + 1) % n]))
        .fold(f64::INFINITY, f64::min)
}

/// Unsigned distance from `p` to the open polyline `poly` (segments between
/// consecutive points; a single point is its own distance).
pub fn distance_to_open_polyline(p: [f64; 2], poly: &[[f64; 2]]) -> f64 {
    match poly {
        [] => f64::INFINITY,
        [q] => distance_to_segment(p, *q, *q),
        _ => poly
            .windows(2)
            .map(|w| distance_to_segment(p, w[0], w[1]))
            .fold(f64::INFINITY, f64::min),
    }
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

    /// A square is simple; a bow tie crosses itself between its diagonal edges
    /// 1 and 3; a spike folding back onto its own edge is caught as adjacent edges
    /// overlapping; a touching vertex counts.
    #[test]
    fn self_intersection() {
        let sq = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
        assert_eq!(first_self_intersection(&sq), None);
        let bow = [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [1.0, 1.0]];
        assert_eq!(first_self_intersection(&bow), Some((1, 3)));
        let spike = [[0.0, 0.0], [2.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
        assert_eq!(first_self_intersection(&spike), Some((0, 1)));
        // Vertex 4 touches edge 0 (from [0,0] to [2,0]) at [1, 0].
        let touch = [
            [0.0, 0.0],
            [2.0, 0.0],
            [2.0, 1.0],
            [1.0, 0.5],
            [1.0, 0.0],
            [0.0, 1.0],
        ];
        assert!(first_self_intersection(&touch).is_some());
        assert!(segments_intersect(
            [0.0, 0.0],
            [1.0, 1.0],
            [0.0, 1.0],
            [1.0, 0.0]
        ));
        assert!(!segments_intersect(
            [0.0, 0.0],
            [1.0, 0.0],
            [0.0, 1.0],
            [1.0, 1.0]
        ));
    }
}
