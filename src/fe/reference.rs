//! The reference configuration: node coordinates X and what the solver
//! derives from them, the contact candidates' fixed tributary lengths A0_i
//! (Eq. 50), the penalty tributary lengths A_i and
//! penalty stiffnesses k_i = ε_N A_i, and the force scale of the
//! convergence test. It is updatable: moving the reference (adaptive
//! meshing of the wear stage, Eq. 57-58, or re-meshing between runs)
//! recomputes all of them on the same [`Topology`].

use super::error::FeError;
use super::topology::Topology;

/// Node coordinates of the reference configuration and the quantities derived from them.
#[derive(Debug, Clone, PartialEq)]
pub struct Reference {
    /// Node coordinates X (mm).
    pub nodes: Vec<[f64; 2]>,
    /// Fixed reference tributary length A0_i of each contact candidate
    /// (Eq. 50, in 2D a length, mm² per mm width = mm): half the reference
    /// length of every boundary edge between the node and an adjacent
    /// candidate, A0_i = ½ Σ_j |X_i − X_j| over the candidates j that share
    /// a boundary edge with i; 0 for a candidate without one. It does not
    /// depend on which nodes are in contact, so it is the same in every
    /// increment of a reference configuration (computed once here).
    pub a0_mm: Vec<f64>,
    /// Tributary length A_i of the penalty: A0_i, or
    /// [`Reference::force_scale`] for a candidate without candidate edges.
    pub tributary_mm: Vec<f64>,
    /// Penalty stiffness k_i = ε_N A_i of each candidate (N/mm per mm width).
    pub penalty: Vec<f64>,
    /// Force scale: the square root of the mean element area (mm; N per
    /// MPa per mm width), multiplied by the load in the residual tolerance.
    pub force_scale: f64,
}

impl Reference {
    /// The reference configuration at `nodes` for `topology` with the normal
    /// penalty ε_N = `penalty_mpa_per_mm`; fails on an element with a
    /// non-positive area.
    pub fn new(
        topology: &Topology,
        nodes: Vec<[f64; 2]>,
        penalty_mpa_per_mm: f64,
    ) -> Result<Self, FeError> {
        if nodes.len() != topology.n_nodes {
            return Err(FeError::Invalid {
                name: "reference nodes".into(),
                value: nodes.len().to_string(),
                reason: format!("the topology has {} nodes", topology.n_nodes),
            });
        }
        let mut area = 0.0;
        for (e, el) in topology.elements.iter().enumerate() {
            let a = element_area(&nodes, el);
            if a <= 0.0 {
                return Err(FeError::InvertedElement {
                    step: "setup".into(),
                    time_s: 0.0,
                    element: e,
                    det_f: a,
                    nodes: el.to_vec(),
                });
            }
            area += a;
        }
        let force_scale = (area / topology.elements.len() as f64).sqrt();
        let dist = |a: usize, b: usize| {
            let (p, q) = (nodes[a], nodes[b]);
            ((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2)).sqrt()
        };
        let cands = &topology.candidates;
        let a0_mm: Vec<f64> = cands
            .iter()
            .map(|c| {
                c.neighbours
                    .iter()
                    .map(|&j| 0.5 * dist(c.node, cands[j].node))
                    .sum()
            })
            .collect();
        let tributary_mm: Vec<f64> = a0_mm
            .iter()
            .map(|&a| if a <= 0.0 { force_scale } else { a })
            .collect();
        let penalty = tributary_mm
            .iter()
            .map(|a| penalty_mpa_per_mm * a)
            .collect();
        Ok(Reference {
            nodes,
            a0_mm,
            tributary_mm,
            penalty,
            force_scale,
        })
    }

    /// The reference moved by `delta` (per node, mm): X ← X + ΔX, with
    /// tributary lengths, penalties and the force scale recomputed.
    pub fn moved(
        &self,
        topology: &Topology,
        delta: &[[f64; 2]],
        penalty_mpa_per_mm: f64,
    ) -> Result<Self, FeError> {
        if delta.len() != self.nodes.len() {
            return Err(FeError::Invalid {
                name: "reference displacement".into(),
                value: delta.len().to_string(),
                reason: format!("one per node expected ({} nodes)", self.nodes.len()),
            });
        }
        let nodes = self
            .nodes
            .iter()
            .zip(delta)
            .map(|(x, d)| [x[0] + d[0], x[1] + d[1]])
            .collect();
        Reference::new(topology, nodes, penalty_mpa_per_mm)
    }
}

/// Area of the quadrilateral `el` (half the cross product of its diagonals;
/// positive when counter-clockwise).
fn element_area(nodes: &[[f64; 2]], el: &[usize; 4]) -> f64 {
    let c = el.map(|n| nodes[n]);
    0.5 * ((c[0][0] - c[2][0]) * (c[1][1] - c[3][1]) - (c[1][0] - c[3][0]) * (c[0][1] - c[2][1]))
}
