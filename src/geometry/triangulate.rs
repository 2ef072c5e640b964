//! Triangles of a closed contour from the Delaunay triangulation of its
//! points (`delaunator`): an area and a triangle mesh that go neither
//! through the shoelace formula ([`Contour::area`]) nor through the quad
//! mesher, so that each can be checked against them.
//!
//! `delaunator` triangulates the convex hull of the points and does not
//! know the contour's edges (it is not a constrained triangulation). The
//! triangles whose centroid lies inside the contour are kept. Where every
//! contour edge is an edge of the Delaunay triangulation, the kept triangles
//! tile the polygon exactly; [`ContourTriangles::missing_edges`] counts the
//! contour edges that are not (there a kept triangle may cross the contour
//! and the area is off). A densely sampled contour (point spacing well below
//! its local feature size), as the contour stage writes, has none.

use crate::polygon::{point_in_polygon, Contour};
use std::collections::HashSet;

/// The kept Delaunay triangles of a contour's points.
#[derive(Debug, Clone, PartialEq)]
pub struct ContourTriangles {
    /// The contour's points (mm), in its order.
    pub points: Vec<[f64; 2]>,
    /// Triangles inside the contour, counter-clockwise, indices into `points`.
    pub triangles: Vec<[usize; 3]>,
    /// Contour edges that are not an edge of any kept triangle.
    pub missing_edges: usize,
}

impl ContourTriangles {
    /// Sum of the triangle areas (mm²).
    pub fn area(&self) -> f64 {
        self.triangles
            .iter()
            .map(|t| triangle_area(self.points[t[0]], self.points[t[1]], self.points[t[2]]))
            .sum()
    }

    /// Contour edges that are not an edge of any kept triangle (0: the
    /// triangles tile the polygon).
    pub fn missing_edges(&self) -> usize {
        self.missing_edges
    }
}

/// Signed area of the triangle `abc` (> 0 counter-clockwise).
fn triangle_area(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> f64 {
    0.5 * ((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]))
}

/// Delaunay triangles of `points` (a closed polygon, either orientation)
/// whose centroid lies inside it. Fewer than 3 points, or all collinear,
/// give no triangles.
pub fn triangulate_polygon(points: &[[f64; 2]]) -> ContourTriangles {
    let pts: Vec<delaunator::Point> = points
        .iter()
        .map(|p| delaunator::Point { x: p[0], y: p[1] })
        .collect();
    let d = delaunator::triangulate(&pts);
    let mut triangles = Vec::with_capacity(d.len());
    let mut edges: HashSet<(usize, usize)> = HashSet::new();
    for t in d.triangles.chunks_exact(3) {
        let (a, b, c) = (points[t[0]], points[t[1]], points[t[2]]);
        let centroid = [(a[0] + b[0] + c[0]) / 3.0, (a[1] + b[1] + c[1]) / 3.0];
        if !point_in_polygon(centroid, points) {
            continue;
        }
        let tri = if triangle_area(a, b, c) >= 0.0 {
            [t[0], t[1], t[2]]
        } else {
            [t[0], t[2], t[1]]
        };
        for k in 0..3 {
            let (i, j) = (tri[k], tri[(k + 1) % 3]);
            edges.insert((i.min(j), i.max(j)));
        }
        triangles.push(tri);
    }
    let m = points.len();
    let missing_edges = if triangles.is_empty() {
        m
    } else {
        (0..m)
            .filter(|&k| {
                let (i, j) = (k, (k + 1) % m);
                !edges.contains(&(i.min(j), i.max(j)))
            })
            .count()
    };
    ContourTriangles {
        points: points.to_vec(),
        triangles,
        missing_edges,
    }
}

/// [`triangulate_polygon`] of a contour's points.
pub fn triangulate_contour(c: &Contour) -> ContourTriangles {
    triangulate_polygon(&c.points)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_non_convex_polygon_is_tiled_exactly() {
        // an L-shape: the Delaunay triangle across the notch has its
        // centroid outside and is dropped
        let l = [
            [0.0, 0.0],
            [2.0, 0.0],
            [2.0, 1.0],
            [1.0, 1.0],
            [1.0, 2.0],
            [0.0, 2.0],
        ];
        let t = triangulate_polygon(&l);
        assert_eq!(t.missing_edges(), 0);
        assert!((t.area() - 3.0).abs() < 1e-12, "{}", t.area());
        assert_eq!(t.triangles.len(), 4);
        assert!(triangulate_polygon(&[[0.0, 0.0], [1.0, 1.0], [2.0, 2.0]])
            .triangles
            .is_empty());
    }
}
