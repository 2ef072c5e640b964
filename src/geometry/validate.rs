//! Contour checks before smoothing: enough distinct finite points, no
//! self-intersection.

use super::{Contour, GeometryError};

/// Minimum number of distinct contour points accepted by the spline fit.
pub const MIN_CONTOUR_POINTS: usize = 8;

impl Contour {
    /// A copy without consecutive duplicate points (also across the closure).
    pub fn deduplicated(&self) -> Contour {
        let mut pts: Vec<[f64; 2]> = Vec::with_capacity(self.points.len());
        for p in &self.points {
            if pts.last() != Some(p) {
                pts.push(*p);
            }
        }
        while pts.len() > 1 && pts.first() == pts.last() {
            pts.pop();
        }
        Contour { points: pts }
    }

    /// First pair of crossing non-adjacent segments `(i, j, point)`, if any.
    /// Segment `k` joins points `k` and `k + 1` (cyclically).
    ///
    /// Sweep over segments sorted by their minimum x: each segment is tested
    /// only against segments whose x-ranges overlap, which is near-linear for
    /// block contours (a naive all-pairs test is O(m^2) for m ~ 5000 points).
    pub fn self_intersection(&self) -> Option<(usize, usize, [f64; 2])> {
        segments_cross(&self.points)
    }

    /// A copy with small self-intersection loops cut out, and how many were
    /// cut. A sub-pixel edge tracer can fold back over a fraction of a pixel
    /// where two edge estimates meet (at a rounded corner); such a loop of at
    /// most `max_span` points between two crossing segments `i < j` is
    /// replaced by their crossing point (points `i + 1 ..= j` go, or the
    /// complementary run when the loop wraps over the closure). Larger
    /// crossings are left for [`Contour::validate`] to report: they are a
    /// wrong contour, not noise.
    pub fn without_small_loops(&self, max_span: usize) -> (Contour, usize) {
        let mut pts = self.deduplicated().points;
        let mut cut = 0;
        while pts.len() > MIN_CONTOUR_POINTS {
            let Some((i, j, at)) = segments_cross(&pts) else {
                break;
            };
            let m = pts.len();
            if j - i <= max_span {
                pts.splice(i + 1..=j, [at]);
            } else if m - (j - i) <= max_span {
                let mut v = Vec::with_capacity(j - i + 1);
                v.push(at);
                v.extend_from_slice(&pts[i + 1..=j]);
                pts = v;
            } else {
                break;
            }
            cut += 1;
        }
        (Contour { points: pts }, cut)
    }

    /// Check the contour for the spline fit: finite, at least
    /// [`MIN_CONTOUR_POINTS`] distinct points, not self-intersecting
    /// (segment indices in the error refer to the deduplicated points).
    pub fn validate(&self) -> Result<(), GeometryError> {
        for (index, p) in self.points.iter().enumerate() {
            if !p[0].is_finite() || !p[1].is_finite() {
                return Err(GeometryError::NonFinite {
                    index,
                    x: p[0],
                    y: p[1],
                });
            }
        }
        let d = self.deduplicated();
        if d.points.len() < MIN_CONTOUR_POINTS {
            return Err(GeometryError::TooFewPoints {
                n: d.points.len(),
                min: MIN_CONTOUR_POINTS,
            });
        }
        if collinear(&d.points) {
            return Err(GeometryError::Collinear {
                n: d.points.len(),
                area_mm2: crate::polygon::signed_area(&d.points).abs(),
            });
        }
        if let Some((i, j, at)) = segments_cross(&d.points) {
            if segments_collinear(&d.points, i, j) {
                return Err(GeometryError::CollinearOverlap {
                    i,
                    j,
                    x: at[0],
                    y: at[1],
                });
            }
            return Err(GeometryError::SelfIntersecting {
                i,
                j,
                x: at[0],
                y: at[1],
            });
        }
        Ok(())
    }
}

/// True when every point lies on one straight line (within a relative
/// 1e-12 of the extent): the polyline encloses no area.
pub fn collinear(pts: &[[f64; 2]]) -> bool {
    let Some(&a) = pts.first() else {
        return true;
    };
    let Some(&b) = pts
        .iter()
        .max_by(|p, q| dist2(a, **p).total_cmp(&dist2(a, **q)))
    else {
        return true;
    };
    let ext2 = dist2(a, b);
    if ext2 == 0.0 {
        return true;
    }
    // |cross| / |ab| is the distance of p from the line ab.
    pts.iter()
        .all(|&p| cross(a, b, p).abs() <= 1e-12 * ext2.max(f64::MIN_POSITIVE))
}

/// True when segments `i` and `j` of the closed polyline (segment k joins
/// points k and k + 1) lie on one line, so a touch found by
/// [`segments_cross`] is an overlap, not a crossing.
pub fn segments_collinear(pts: &[[f64; 2]], i: usize, j: usize) -> bool {
    let m = pts.len();
    let (p, q) = (pts[i % m], pts[(i + 1) % m]);
    let (r, s) = (pts[j % m], pts[(j + 1) % m]);
    let scale = dist2(p, q).max(dist2(r, s)).max(f64::MIN_POSITIVE);
    cross(p, q, r).abs() <= 1e-12 * scale && cross(p, q, s).abs() <= 1e-12 * scale
}

fn dist2(a: [f64; 2], b: [f64; 2]) -> f64 {
    (a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)
}

/// Crossing of two non-adjacent segments of a closed polyline (see
/// [`Contour::self_intersection`]). Zero-length segments are skipped.
pub fn segments_cross(pts: &[[f64; 2]]) -> Option<(usize, usize, [f64; 2])> {
    let m = pts.len();
    if m < 4 {
        return None;
    }
    let seg = |k: usize| (pts[k], pts[(k + 1) % m]);
    let mut order: Vec<usize> = (0..m).filter(|&k| pts[k] != pts[(k + 1) % m]).collect();
    let xmin = |k: usize| pts[k][0].min(pts[(k + 1) % m][0]);
    let xmax = |k: usize| pts[k][0].max(pts[(k + 1) % m][0]);
    order.sort_by(|&a, &b| xmin(a).total_cmp(&xmin(b)));
    for (oi, &a) in order.iter().enumerate() {
        let ax = xmax(a);
        for &b in &order[oi + 1..] {
            if xmin(b) > ax {
                break;
            }
            let d = a.abs_diff(b);
            if d <= 1 || d == m - 1 {
                continue; // adjacent segments share a point
            }
            let (p, q) = seg(a);
            let (r, s) = seg(b);
            if let Some(x) = proper_crossing(p, q, r, s) {
                return Some((a.min(b), a.max(b), x));
            }
        }
    }
    None
}

fn cross(o: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
}

/// Intersection point of segments pq and rs if they touch or cross.
fn proper_crossing(p: [f64; 2], q: [f64; 2], r: [f64; 2], s: [f64; 2]) -> Option<[f64; 2]> {
    if p[1].max(q[1]) < r[1].min(s[1]) || r[1].max(s[1]) < p[1].min(q[1]) {
        return None;
    }
    let d1 = cross(r, s, p);
    let d2 = cross(r, s, q);
    let d3 = cross(p, q, r);
    let d4 = cross(p, q, s);
    if ((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0))
        && ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0))
    {
        let t = d1 / (d1 - d2);
        return Some([p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1])]);
    }
    // Collinear overlap or a vertex lying on the other segment.
    let on = |a: [f64; 2], b: [f64; 2], c: [f64; 2], d: f64| {
        d == 0.0
            && c[0] >= a[0].min(b[0])
            && c[0] <= a[0].max(b[0])
            && c[1] >= a[1].min(b[1])
            && c[1] <= a[1].max(b[1])
    };
    for (a, b, c, d) in [(r, s, p, d1), (r, s, q, d2), (p, q, r, d3), (p, q, s, d4)] {
        if on(a, b, c, d) {
            return Some(c);
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 10 x 10 square whose corner (10, 0) is traced with a 0.05-unit
    /// fold-back: the loop is cut at its crossing, the result validates and
    /// its area differs from the square's by less than the loop's extent; a
    /// large crossing (a figure eight) is not touched.
    #[test]
    fn small_corner_loop_is_cut_large_crossing_is_kept() {
        let mut pts: Vec<[f64; 2]> = (0..10).map(|k| [k as f64, 0.0]).collect();
        // overshoot past the corner, then come back across the bottom edge
        pts.extend([[10.05, 0.02], [10.02, -0.03], [9.98, 0.05], [10.0, 1.0]]);
        pts.extend((2..=10).map(|k| [10.0, k as f64]));
        pts.extend((0..10).rev().map(|k| [k as f64, 10.0]));
        pts.extend((1..10).rev().map(|k| [0.0, k as f64]));
        let c = Contour { points: pts };
        assert!(c.validate().is_err());
        let (clean, cut) = c.without_small_loops(8);
        assert!(cut >= 1, "cut {cut}");
        clean.validate().unwrap();
        assert!((clean.area() - 100.0).abs() < 0.05, "area {}", clean.area());
        let eight = Contour {
            points: vec![[0.0, 0.0], [1.0, 1.0], [1.0, 0.0], [0.0, 1.0]],
        };
        let (e, n) = eight.without_small_loops(0);
        assert_eq!((n, e.points.len()), (0, 4));
    }

    #[test]
    fn figure_eight_is_found_square_is_not() {
        let sq = Contour::new(vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]);
        assert!(sq.self_intersection().is_none());
        let eight = Contour {
            points: vec![[0.0, 0.0], [1.0, 1.0], [1.0, 0.0], [0.0, 1.0]],
        };
        let (i, j, at) = eight.self_intersection().unwrap();
        assert_eq!((i, j), (0, 2));
        assert!((at[0] - 0.5).abs() < 1e-12 && (at[1] - 0.5).abs() < 1e-12);
    }
}
