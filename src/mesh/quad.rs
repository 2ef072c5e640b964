//! Plane quadrilateral meshes.

use super::faces::{boundary_faces, faces_in_set};
use super::sets::{Grid, NodeSets};
use crate::geometry::orient::Side;

/// A 2D mesh of 4-node quadrilaterals in mm (world frame: x along the block,
/// y up, top surface at y = 0). Element nodes are counter-clockwise.
///
/// The node sets used by the solver are typed ([`NodeSets`]): `top` (glued
/// to the mount), `bottom` (contact surface), `leading`, `trailing` (the two
/// sides), `free` (the contact candidates: all boundary nodes not in `top`).
/// The leading edge is the side the counter surface reaches first: the FE
/// solver moves the surface from `leading` towards `trailing`, so the mesh
/// carries the sliding direction ([`QuadMesh::leading_side`]). The mesher
/// lays `leading` at min x; [`QuadMesh::orient`] puts it on the chosen side.
#[derive(Debug, Clone, PartialEq)]
pub struct QuadMesh {
    /// Node coordinates (x_mm, y_mm).
    pub nodes: Vec<[f64; 2]>,
    /// Element connectivity, counter-clockwise, 0-based node ids.
    pub elements: Vec<[usize; 4]>,
    /// Node sets (sorted, 0-based node ids).
    pub node_sets: NodeSets,
    /// Size of the structured grid the mesh was built on (`None` for an
    /// unstructured mesh).
    pub grid: Option<Grid>,
}

/// Elements of a structured grid, node `(i, j)` at id `j (nx + 1) + i`,
/// element `(i, j)` at id `j nx + i`, counter-clockwise.
pub(crate) fn grid_elements(grid: Grid) -> Vec<[usize; 4]> {
    let Grid { nx, ny } = grid;
    let id = |i: usize, j: usize| j * (nx + 1) + i;
    let mut el = Vec::with_capacity(nx * ny);
    for j in 0..ny {
        for i in 0..nx {
            el.push([id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)]);
        }
    }
    el
}

impl QuadMesh {
    /// A structured `nx` x `ny` mesh of the rectangle `[0, l] x [-h, 0]`
    /// (the unworn block of Fig. 12a is `rectangle(30.0, 11.245, 25, 9)`).
    pub fn rectangle(l: f64, h: f64, nx: usize, ny: usize) -> Self {
        assert!(nx >= 1 && ny >= 1 && l > 0.0 && h > 0.0);
        let mut nodes = Vec::with_capacity((nx + 1) * (ny + 1));
        for j in 0..=ny {
            for i in 0..=nx {
                nodes.push([l * i as f64 / nx as f64, -h + h * j as f64 / ny as f64]);
            }
        }
        let grid = Grid { nx, ny };
        QuadMesh {
            nodes,
            elements: grid_elements(grid),
            node_sets: NodeSets::structured(grid),
            grid: Some(grid),
        }
    }

    /// Area of element `e` (positive when counter-clockwise).
    pub fn element_area(&self, e: usize) -> f64 {
        let c = self.elements[e].map(|n| self.nodes[n]);
        0.5 * ((c[0][0] - c[2][0]) * (c[1][1] - c[3][1])
            - (c[1][0] - c[3][0]) * (c[0][1] - c[2][1]))
    }

    /// Total mesh area.
    pub fn area(&self) -> f64 {
        (0..self.elements.len()).map(|e| self.element_area(e)).sum()
    }

    /// A node set by name (`None` when absent).
    pub fn node_set(&self, name: &str) -> Option<&[usize]> {
        self.node_sets.get(name)
    }

    /// Exchange the side node sets `leading` and `trailing` (nodes and
    /// elements are unchanged). The leading edge is the side the counter
    /// surface reaches first (README "Conventions"); the FE solver moves the
    /// surface from `leading` towards `trailing`, so this turns the sliding
    /// direction of the mesh around. A missing set stays missing under the
    /// other name.
    pub fn swap_leading_trailing(&mut self) {
        self.node_sets.swap_leading_trailing();
    }

    /// Side of the node set `leading` relative to `trailing` (by their mean
    /// x): the sliding direction the mesh carries. `None` if either set is
    /// absent or they are not on opposite sides.
    pub fn leading_side(&self) -> Option<Side> {
        let mean_x = |name: &str| {
            let set = self.node_set(name)?;
            Some(set.iter().map(|&n| self.nodes[n][0]).sum::<f64>() / set.len() as f64)
        };
        let (xl, xt) = (mean_x("leading")?, mean_x("trailing")?);
        if xl < xt {
            Some(Side::MinX)
        } else if xl > xt {
            Some(Side::MaxX)
        } else {
            None
        }
    }

    /// Put the node set `leading` on `side` (swapping the side sets if it is
    /// on the other one); returns whether the sets were swapped.
    pub fn orient(&mut self, side: Side) -> bool {
        let swap = self.leading_side() == Some(side.opposite());
        if swap {
            self.swap_leading_trailing();
        }
        swap
    }

    /// Node ids of local face `k` of element `e`: element nodes `k` and
    /// `k + 1` (mod 4), i.e. Abaqus face `S{k+1}`.
    pub fn face_nodes(&self, e: usize, k: usize) -> [usize; 2] {
        let el = self.elements[e];
        [el[k], el[(k + 1) % 4]]
    }

    /// Boundary edges as `(element, local face)` ([`QuadMesh::face_nodes`]);
    /// an edge is on the boundary when no other element shares it.
    pub fn boundary_faces(&self) -> Vec<(usize, usize)> {
        boundary_faces(self.elements.len(), 4, |e, k| self.face_nodes(e, k))
    }

    /// Edge set of a node set: the boundary edges whose two nodes are both in
    /// the node set `name` (e.g. `bottom` gives the contact faces), as
    /// `(element, local face)` (see [`QuadMesh::boundary_faces`]).
    pub fn face_set(&self, name: &str) -> Vec<(usize, usize)> {
        faces_in_set(self.boundary_faces(), self.node_set(name), |e, k| {
            self.face_nodes(e, k)
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rectangle_counts_area_sets() {
        let m = QuadMesh::rectangle(30.0, 11.245, 25, 9);
        assert_eq!(m.elements.len(), 225);
        assert_eq!(m.nodes.len(), 26 * 10);
        assert!((m.area() - 30.0 * 11.245).abs() < 1e-9);
        assert!((0..225).all(|e| m.element_area(e) > 0.0));
        assert_eq!(m.node_set("bottom").unwrap().len(), 26);
        assert!(m
            .node_set("top")
            .unwrap()
            .iter()
            .all(|&n| m.nodes[n][1] == 0.0));
        assert_eq!(m.node_set("free").unwrap().len(), 26 + 2 * 8);
    }

    #[test]
    fn swap_leading_trailing_exchanges_the_side_sets_only() {
        let m = QuadMesh::rectangle(30.0, 11.245, 25, 9);
        let mut s = m.clone();
        s.swap_leading_trailing();
        assert_eq!(s.node_set("leading"), m.node_set("trailing"));
        assert_eq!(s.node_set("trailing"), m.node_set("leading"));
        assert!(s
            .node_set("leading")
            .unwrap()
            .iter()
            .all(|&n| s.nodes[n][0] == 30.0));
        assert_eq!((&s.nodes, &s.elements), (&m.nodes, &m.elements));
        for k in ["top", "bottom", "free"] {
            assert_eq!(s.node_set(k), m.node_set(k));
        }
        s.swap_leading_trailing();
        assert_eq!(s, m);
    }
}
