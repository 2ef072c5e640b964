//! Plane quadrilateral meshes.

use std::collections::{BTreeMap, HashMap, HashSet};

/// A 2D mesh of 4-node quadrilaterals in mm (world frame: x along the block,
/// y up, top surface at y = 0). Element nodes are counter-clockwise.
///
/// Node sets used by the solver (names are fixed):
/// `top` (glued to the mount), `bottom` (contact surface), `leading`,
/// `trailing` (the two sides), `free` (all boundary nodes not in `top`).
/// The leading edge is the side the counter surface reaches first: the FE
/// solver moves the surface from `leading` towards `trailing`. Meshes are
/// built with `leading` at min x (our photos); see
/// [`QuadMesh::swap_leading_trailing`] for blocks photographed the other way.
#[derive(Debug, Clone, PartialEq)]
pub struct QuadMesh {
    /// Node coordinates (x_mm, y_mm).
    pub nodes: Vec<[f64; 2]>,
    /// Element connectivity, counter-clockwise, 0-based node ids.
    pub elements: Vec<[usize; 4]>,
    /// Named node sets (sorted, 0-based node ids).
    pub node_sets: BTreeMap<String, Vec<usize>>,
}

impl QuadMesh {
    /// A structured `nx` x `ny` mesh of the rectangle `[0, l] x [-h, 0]`
    /// (the unworn block of Fig. 12a is `rectangle(30.0, 11.245, 25, 9)`).
    pub fn rectangle(l: f64, h: f64, nx: usize, ny: usize) -> Self {
        assert!(nx >= 1 && ny >= 1 && l > 0.0 && h > 0.0);
        let id = |i: usize, j: usize| j * (nx + 1) + i;
        let mut nodes = Vec::with_capacity((nx + 1) * (ny + 1));
        for j in 0..=ny {
            for i in 0..=nx {
                nodes.push([l * i as f64 / nx as f64, -h + h * j as f64 / ny as f64]);
            }
        }
        let mut elements = Vec::with_capacity(nx * ny);
        for j in 0..ny {
            for i in 0..nx {
                elements.push([id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)]);
            }
        }
        let mut sets = BTreeMap::new();
        sets.insert(
            "top".to_string(),
            (0..=nx).map(|i| id(i, ny)).collect::<Vec<_>>(),
        );
        sets.insert("bottom".to_string(), (0..=nx).map(|i| id(i, 0)).collect());
        sets.insert("leading".to_string(), (0..=ny).map(|j| id(0, j)).collect());
        sets.insert(
            "trailing".to_string(),
            (0..=ny).map(|j| id(nx, j)).collect(),
        );
        let mut free: Vec<usize> = Vec::new();
        for i in 0..=nx {
            free.push(id(i, 0));
        }
        for j in 1..ny {
            free.push(id(0, j));
            free.push(id(nx, j));
        }
        free.sort_unstable();
        sets.insert("free".to_string(), free);
        for v in sets.values_mut() {
            v.sort_unstable();
        }
        QuadMesh {
            nodes,
            elements,
            node_sets: sets,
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

    /// A node set by name.
    pub fn node_set(&self, name: &str) -> Option<&[usize]> {
        self.node_sets.get(name).map(|v| v.as_slice())
    }

    /// Exchange the names of the side node sets `leading` and `trailing`
    /// (nodes and elements are unchanged). The leading edge is the side the
    /// counter surface reaches first (README "Conventions"); the FE solver
    /// moves the surface from `leading` towards `trailing`, so this turns the
    /// sliding direction of the mesh around. A missing set stays missing
    /// under the other name.
    pub fn swap_leading_trailing(&mut self) {
        let lead = self.node_sets.remove("leading");
        let trail = self.node_sets.remove("trailing");
        if let Some(t) = trail {
            self.node_sets.insert("leading".to_string(), t);
        }
        if let Some(l) = lead {
            self.node_sets.insert("trailing".to_string(), l);
        }
    }

    /// Boundary edges as `(element, local face)`: face `k` joins element nodes
    /// `k` and `k + 1` (mod 4), i.e. Abaqus face `S{k+1}`; an edge is on the
    /// boundary when no other element shares it.
    pub fn boundary_faces(&self) -> Vec<(usize, usize)> {
        let mut count: HashMap<(usize, usize), usize> = HashMap::new();
        let key = |a: usize, b: usize| (a.min(b), a.max(b));
        for el in &self.elements {
            for k in 0..4 {
                *count.entry(key(el[k], el[(k + 1) % 4])).or_default() += 1;
            }
        }
        let mut out = Vec::new();
        for (e, el) in self.elements.iter().enumerate() {
            for k in 0..4 {
                if count[&key(el[k], el[(k + 1) % 4])] == 1 {
                    out.push((e, k));
                }
            }
        }
        out
    }

    /// Edge set of a node set: the boundary edges whose two nodes are both in
    /// the node set `name` (e.g. `bottom` gives the contact faces), as
    /// `(element, local face)` (see [`QuadMesh::boundary_faces`]).
    pub fn face_set(&self, name: &str) -> Vec<(usize, usize)> {
        let Some(set) = self.node_sets.get(name) else {
            return Vec::new();
        };
        let member: HashSet<usize> = set.iter().copied().collect();
        self.boundary_faces()
            .into_iter()
            .filter(|&(e, k)| {
                let el = self.elements[e];
                member.contains(&el[k]) && member.contains(&el[(k + 1) % 4])
            })
            .collect()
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
