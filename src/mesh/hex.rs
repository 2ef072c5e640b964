//! 3D block models by extrusion of the plane mesh (Section 2.5.2, Fig. 13):
//! "the two-dimensional models are extruded in the third dimension while
//! renaming the vertical axis (y -> z)".
//!
//! 3D frame: x along the block length, y across the width (0..width), z up
//! (z = 0 at the glued top surface, the block at z < 0). A plane node
//! `(x, y2)` in layer `k` becomes `(x, k * width / nz, y2)`.

use super::faces::{boundary_faces, faces_in_set};
use super::quality::HEX_FACES;
use super::sets::{Grid, NodeSets};
use super::{MeshError, QuadMesh};

/// A mesh of 8-node hexahedra (Abaqus C3D8 / VTK_HEXAHEDRON node order:
/// nodes 0-3 one face, 4-7 the opposite face, positive volume).
///
/// Node sets: `top`, `bottom`, `leading`, `trailing` (the plane sets extruded
/// through all layers), `front` (y = 0), `back` (y = width), `free` (all
/// boundary nodes not in `top`).
#[derive(Debug, Clone, PartialEq)]
pub struct HexMesh {
    /// Node coordinates (x, y, z) mm.
    pub nodes: Vec<[f64; 3]>,
    /// Element connectivity, 0-based.
    pub elements: Vec<[usize; 8]>,
    /// Node sets (sorted, 0-based).
    pub node_sets: NodeSets,
    /// Structured grid of the extruded plane mesh (`None` if unstructured).
    pub grid: Option<Grid>,
    /// Element layers through the width (`None` if not known).
    pub layers: Option<usize>,
}

impl HexMesh {
    /// Volume of element `e` (2x2x2 Gauss integration of det J; exact for
    /// trilinear hexahedra).
    pub fn element_volume(&self, e: usize) -> f64 {
        let c = self.elements[e].map(|n| self.nodes[n]);
        let g = 1.0 / 3f64.sqrt();
        let sgn: [[f64; 3]; 8] = [
            [-1.0, -1.0, -1.0],
            [1.0, -1.0, -1.0],
            [1.0, 1.0, -1.0],
            [-1.0, 1.0, -1.0],
            [-1.0, -1.0, 1.0],
            [1.0, -1.0, 1.0],
            [1.0, 1.0, 1.0],
            [-1.0, 1.0, 1.0],
        ];
        let mut v = 0.0;
        for gp in sgn {
            let xi = [gp[0] * g, gp[1] * g, gp[2] * g];
            let mut j = [[0.0; 3]; 3];
            for (a, s) in sgn.iter().enumerate() {
                let dn = [
                    0.125 * s[0] * (1.0 + s[1] * xi[1]) * (1.0 + s[2] * xi[2]),
                    0.125 * s[1] * (1.0 + s[0] * xi[0]) * (1.0 + s[2] * xi[2]),
                    0.125 * s[2] * (1.0 + s[0] * xi[0]) * (1.0 + s[1] * xi[1]),
                ];
                for r in 0..3 {
                    for q in 0..3 {
                        j[r][q] += c[a][r] * dn[q];
                    }
                }
            }
            let det = j[0][0] * (j[1][1] * j[2][2] - j[1][2] * j[2][1])
                - j[0][1] * (j[1][0] * j[2][2] - j[1][2] * j[2][0])
                + j[0][2] * (j[1][0] * j[2][1] - j[1][1] * j[2][0]);
            v += det;
        }
        v
    }

    /// Total volume, mm^3.
    pub fn volume(&self) -> f64 {
        (0..self.elements.len())
            .map(|e| self.element_volume(e))
            .sum()
    }

    /// A node set by name (`None` when absent).
    pub fn node_set(&self, name: &str) -> Option<&[usize]> {
        self.node_sets.get(name)
    }

    /// Node ids of local face `f` of element `e` ([`HEX_FACES`]).
    pub fn face_nodes(&self, e: usize, f: usize) -> [usize; 4] {
        HEX_FACES[f].map(|i| self.elements[e][i])
    }

    /// Boundary faces `(element, local face)`, face `k` = Abaqus `S{k+1}`
    /// ([`HEX_FACES`]); a face is on the boundary when no other element shares it.
    pub fn boundary_faces(&self) -> Vec<(usize, usize)> {
        boundary_faces(self.elements.len(), 6, |e, f| self.face_nodes(e, f))
    }

    /// Face set of a node set: boundary faces with all four nodes in the set.
    pub fn face_set(&self, name: &str) -> Vec<(usize, usize)> {
        faces_in_set(self.boundary_faces(), self.node_set(name), |e, f| {
            self.face_nodes(e, f)
        })
    }
}

/// Extrude a plane mesh to `nz` layers of hexahedra over `width` mm (Fig. 13:
/// width 20 mm, 20 layers of 1 mm). Element `e` of layer `k` is element
/// `k * n_elements + e`; node `n` of layer `k` is `k * n_nodes + n`.
pub fn extrude(mesh: &QuadMesh, width: f64, nz: usize) -> Result<HexMesh, MeshError> {
    if !(width > 0.0 && width.is_finite()) {
        return Err(MeshError::Param {
            name: "width",
            value: width.to_string(),
            reason: "extrusion width must be a positive length in mm".into(),
        });
    }
    if !(1..=10_000).contains(&nz) {
        return Err(MeshError::Param {
            name: "nz",
            value: nz.to_string(),
            reason: "number of layers must be in 1..=10000".into(),
        });
    }
    let n2 = mesh.nodes.len();
    let mut nodes = Vec::with_capacity(n2 * (nz + 1));
    for k in 0..=nz {
        let y = width * k as f64 / nz as f64;
        nodes.extend(mesh.nodes.iter().map(|p| [p[0], y, p[1]]));
    }
    // A counter-clockwise quad in (x, z) has its right-hand normal along -y,
    // so the face at the larger y comes first (nodes 0-3) for positive volume.
    let mut elements = Vec::with_capacity(mesh.elements.len() * nz);
    for k in 0..nz {
        let (lo, hi) = (k * n2, (k + 1) * n2);
        for q in &mesh.elements {
            elements.push([
                q[0] + hi,
                q[1] + hi,
                q[2] + hi,
                q[3] + hi,
                q[0] + lo,
                q[1] + lo,
                q[2] + lo,
                q[3] + lo,
            ]);
        }
    }
    let layers = |set: &[usize]| -> Vec<usize> {
        let mut v: Vec<usize> = (0..=nz)
            .flat_map(|k| set.iter().map(move |&n| k * n2 + n))
            .collect();
        v.sort_unstable();
        v
    };
    let plane = &mesh.node_sets;
    let mut sets = NodeSets {
        other: Default::default(),
        ..plane.map(layers)
    };
    sets.front = (0..n2).collect();
    sets.back = (nz * n2..(nz + 1) * n2).collect();
    let top: std::collections::HashSet<usize> = sets.top.iter().copied().collect();
    let mut free = std::mem::take(&mut sets.free);
    free.extend(
        (0..n2)
            .chain(nz * n2..(nz + 1) * n2)
            .filter(|n| !top.contains(n)),
    );
    free.sort_unstable();
    free.dedup();
    sets.free = free;
    Ok(HexMesh {
        nodes,
        elements,
        node_sets: sets,
        grid: mesh.grid,
        layers: Some(nz),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::HashSet;

    #[test]
    fn unworn_block_4500_hexes_positive_volume() {
        let q = QuadMesh::rectangle(30.0, 11.245, 25, 9);
        let h = extrude(&q, 20.0, 20).unwrap();
        assert_eq!(h.elements.len(), 4500);
        assert_eq!(h.nodes.len(), 260 * 21);
        assert!((0..h.elements.len()).all(|e| h.element_volume(e) > 0.0));
        assert!((h.volume() - 30.0 * 11.245 * 20.0).abs() < 1e-8);
        assert!(h
            .node_set("top")
            .unwrap()
            .iter()
            .all(|&n| h.nodes[n][2] == 0.0));
        // Boundary faces: 2 (25 x 9) + 2 (25 x 20) + 2 (9 x 20).
        assert_eq!(h.boundary_faces().len(), 2 * 225 + 2 * 500 + 2 * 180);
        assert_eq!(h.face_set("bottom").len(), 500);
        assert_eq!(h.face_set("front").len(), 225);
        // Free = all boundary nodes minus the top surface.
        let boundary: HashSet<usize> = h
            .boundary_faces()
            .iter()
            .flat_map(|&(e, f)| HEX_FACES[f].map(|i| h.elements[e][i]))
            .collect();
        let top: HashSet<usize> = h.node_set("top").unwrap().iter().copied().collect();
        assert_eq!(
            h.node_set("free").unwrap().len(),
            boundary.difference(&top).count()
        );
    }
}
