//! Fold-through check of a converged increment: the block has no
//! self-contact, so a boundary that crosses itself, or an element whose
//! corner turns inside out while its Gauss points stay positive, is a
//! non-physical state. The paper's code aborted the unworn block there
//! (Sec. 3.3.1, Fig. 17a: "the leading edge of the unworn block folds
//! immediately at the beginning of the sliding step, which causes the
//! simulation to abort"); the driver stops the run with
//! [`super::FeError::BoundaryFold`] or [`super::FeError::FoldedCorner`].
//!
//! * **Boundary self-intersection**: the deformed outline x = X + u of the
//!   topology's boundary loop ([`super::Topology::boundary_loop`], built once
//!   per topology) is tested by [`crate::polygon::first_self_intersection`],
//!   every pair of edges (O(n²), n the boundary nodes: 68 on the 25 x 9
//!   block, 146 on 54 x 19; the unit test `cost_of_one_check` prints its
//!   cost, a full check of an unfolded block, which runs to the end).
//! * **Corner Jacobians**: the Jacobian of the bilinear map at a corner k of
//!   an element is the cross product of its two edges there,
//!   J_k = (x_{k+1} − x_k) × (x_{k−1} − x_k) (a quarter of det J at the
//!   node in the isoparametric frame); it is checked in the current
//!   configuration at every corner whose reference value is positive (a
//!   corner that is already re-entrant in the reference mesh is left to the
//!   Gauss-point check). det F > 0 at the 2 x 2 Gauss points does not bound
//!   it: a corner can fold while the element's Gauss points stay positive.

use super::topology::Topology;

/// What folded.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Fold {
    /// Boundary edges `a` and `b` (node ids along the loop) meet.
    Crossing { a: [usize; 2], b: [usize; 2] },
    /// The corner Jacobian of `element` at `node` is `det_j` ≤ 0 (mm²).
    Corner {
        element: usize,
        node: usize,
        det_j: f64,
    },
}

/// Corner Jacobian of the quadrilateral `el` at its corner `k` (mm²).
fn corner_jacobian(x: &impl Fn(usize) -> [f64; 2], el: &[usize; 4], k: usize) -> f64 {
    let (p, a, b) = (x(el[k]), x(el[(k + 1) % 4]), x(el[(k + 3) % 4]));
    (a[0] - p[0]) * (b[1] - p[1]) - (a[1] - p[1]) * (b[0] - p[0])
}

/// The first fold of the configuration X + u (`nodes` the reference X,
/// `u` the displacements, two per node), or `None`.
pub(crate) fn first_fold(topology: &Topology, nodes: &[[f64; 2]], u: &[f64]) -> Option<Fold> {
    let current = |n: usize| [nodes[n][0] + u[2 * n], nodes[n][1] + u[2 * n + 1]];
    let reference = |n: usize| nodes[n];
    if let Some(lp) = &topology.boundary_loop {
        let outline: Vec<[f64; 2]> = lp.iter().map(|&n| current(n)).collect();
        if let Some((k, m)) = crate::polygon::first_self_intersection(&outline) {
            let edge = |k: usize| [lp[k], lp[(k + 1) % lp.len()]];
            return Some(Fold::Crossing {
                a: edge(k),
                b: edge(m),
            });
        }
    }
    for (e, el) in topology.elements.iter().enumerate() {
        for k in 0..4 {
            let det_j = corner_jacobian(&current, el, k);
            if det_j <= 0.0 && corner_jacobian(&reference, el, k) > 0.0 {
                return Some(Fold::Corner {
                    element: e,
                    node: el[k],
                    det_j,
                });
            }
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Two elements side by side, 2 x 1 mm: unfolded; node 1 (bottom middle)
    /// moved to (1.5, 0.1): still simple; moved to (2.5, 0.5), past the right
    /// side: edge 0-1 crosses edge 2-5 at (2, 0.4), and element 1's corner at
    /// node 1 turns inside out, J = (x2 − x1) × (x4 − x1) =
    /// (−0.5, −0.5) × (−1.5, 0.5) = −0.25 − 0.75 = −1.
    #[test]
    fn pushed_node_folds_the_boundary_and_a_corner() {
        let nodes = [
            [0.0, 0.0],
            [1.0, 0.0],
            [2.0, 0.0],
            [0.0, 1.0],
            [1.0, 1.0],
            [2.0, 1.0],
        ];
        let elements = [[0, 1, 4, 3], [1, 2, 5, 4]];
        let topo = Topology::new(&elements, 6, &[(3, 0), (3, 1)], &[0, 1, 2]).unwrap();
        assert_eq!(topo.boundary_loop, Some(vec![0, 1, 2, 5, 4, 3]));
        let mut u = vec![0.0; 12];
        assert_eq!(first_fold(&topo, &nodes, &u), None);
        u[2] = 0.5;
        u[3] = 0.1;
        assert_eq!(first_fold(&topo, &nodes, &u), None);
        u[2] = 1.5;
        u[3] = 0.5;
        assert_eq!(
            first_fold(&topo, &nodes, &u),
            Some(Fold::Crossing {
                a: [0, 1],
                b: [2, 5]
            })
        );
        // Without a boundary loop only the corner check is left.
        let mut no_loop = topo;
        no_loop.boundary_loop = None;
        match first_fold(&no_loop, &nodes, &u) {
            Some(Fold::Corner {
                element,
                node,
                det_j,
            }) => {
                assert_eq!((element, node), (1, 1));
                assert!((det_j + 1.0).abs() < 1e-12, "{det_j}");
            }
            other => panic!("{other:?}"),
        }
    }

    /// Prints the wall time of one full check (no fold, so every pair and
    /// every corner is tested) on the 25 x 9 and 54 x 19 rectangles; a
    /// figure, not an assertion.
    #[test]
    fn cost_of_one_check() {
        for (nx, ny) in [(25, 9), (54, 19)] {
            let mesh = crate::mesh::QuadMesh::rectangle(30.0, 11.245, nx, ny);
            let topo = Topology::new(&mesh.elements, mesh.nodes.len(), &[], &[0]).unwrap();
            let u = vec![0.0; 2 * mesh.nodes.len()];
            let t = std::time::Instant::now();
            let n = 200;
            for _ in 0..n {
                assert_eq!(first_fold(&topo, &mesh.nodes, &u), None);
            }
            println!(
                "{nx} x {ny}: {} boundary nodes, {} elements: {:.1} µs per check",
                topo.boundary_loop.as_ref().unwrap().len(),
                mesh.elements.len(),
                1e6 * t.elapsed().as_secs_f64() / n as f64
            );
        }
    }
}
