//! The topology of one FE model: equation numbering, the fixed sparsity
//! pattern with its symbolic LU factorisation ([`Pattern`]), the value
//! positions of every element and contact coupling, and the boundary
//! neighbours of every contact candidate.
//!
//! It depends on the connectivity, the supports and the candidate list only,
//! never on node coordinates, so one `Topology` (built once per mesh
//! topology, shared through an `Arc`) serves every run and every reference
//! configuration of that topology: a run whose reference coordinates move
//! (adaptive meshing, Eq. 57-58) or a re-meshed block with the same
//! connectivity reuse its pattern and symbolic factorisation.

use super::assembly::Pattern;
use super::error::FeError;
use super::model::Support;
use super::state::State;
use std::collections::HashMap;

/// Marks a value position that does not exist (a fixed dof).
pub(crate) const NONE: usize = usize::MAX;

/// Dofs and value positions of one contact candidate node.
#[derive(Debug, Clone)]
pub struct CandidateDofs {
    /// Node id.
    pub node: usize,
    /// Neighbouring candidates along the boundary (indices into the
    /// candidate list).
    pub neighbours: Vec<usize>,
    /// Equation of the node's x dof (None if supported).
    pub eqx: Option<usize>,
    /// Equation of the node's y dof (None if supported).
    pub eqy: Option<usize>,
    /// Value positions (x,x) (x,y) (x,s) (y,y) (y,s) (s,x) (s,y), s the
    /// counter surface's height ([`NONE`] where a dof is fixed).
    pub pos: [usize; 7],
}

/// Equation numbering, sparsity pattern and symbolic factorisation of a mesh topology.
pub struct Topology {
    /// Element connectivity (counter-clockwise node ids).
    pub elements: Vec<[usize; 4]>,
    /// Number of nodes.
    pub n_nodes: usize,
    /// Fixed dofs.
    pub supports: Vec<Support>,
    /// Equation of every dof (2 per node), None where supported.
    pub eq: Vec<Option<usize>>,
    /// Equation of the counter surface's height y_s (the last one).
    pub eq_s: usize,
    /// The sparsity pattern with its symbolic LU.
    pub pattern: Pattern,
    /// Value positions of the 8 x 8 element matrices ([`NONE`] for fixed dofs).
    pub elem_pos: Vec<[usize; 64]>,
    /// Contact candidates, in the order of the model's candidate list.
    pub candidates: Vec<CandidateDofs>,
    /// The outer boundary as a loop of node ids, counter-clockwise (element
    /// edges used by one element, chained end to start from the smallest
    /// node id); `None` if the boundary is not one loop. The fold-through
    /// check of every converged increment ([`super::fold`]) tests it.
    pub boundary_loop: Option<Vec<usize>>,
}

impl Topology {
    /// Number the free dofs (node by node, x then y), append y_s, build the
    /// pattern of element and contact couplings and its symbolic LU.
    pub fn new(
        elements: &[[usize; 4]],
        n_nodes: usize,
        supports: &[Support],
        candidates: &[usize],
    ) -> Result<Self, FeError> {
        if candidates.is_empty() {
            return Err(FeError::NoContactSet { set: "free".into() });
        }
        if let Some(&n) = candidates.iter().find(|&&n| n >= n_nodes) {
            return Err(FeError::Invalid {
                name: "contact candidate".into(),
                value: n.to_string(),
                reason: format!("not a node of the mesh ({n_nodes} nodes)"),
            });
        }
        if let Some((e, el)) = elements
            .iter()
            .enumerate()
            .find(|(_, el)| el.iter().any(|&n| n >= n_nodes))
        {
            return Err(FeError::Invalid {
                name: format!("element {e}"),
                value: format!("{el:?}"),
                reason: format!("refers to a node beyond the mesh's {n_nodes} nodes"),
            });
        }
        if let Some(&(n, d)) = supports.iter().find(|&&(n, d)| n >= n_nodes || d > 1) {
            return Err(FeError::Invalid {
                name: "support".into(),
                value: format!("({n}, {d})"),
                reason: format!("not a dof of the mesh ({n_nodes} nodes, directions 0 and 1)"),
            });
        }
        let eq = number_equations(n_nodes, supports);
        let eq_s = eq.iter().flatten().count();
        let element_dofs = |el: &[usize; 4]| -> Vec<Option<usize>> {
            el.iter()
                .flat_map(|&n| [eq[2 * n], eq[2 * n + 1]])
                .collect()
        };
        let mut pairs = Vec::new();
        for el in elements {
            let dofs = element_dofs(el);
            for r in dofs.iter().flatten() {
                for c in dofs.iter().flatten() {
                    pairs.push((*r, *c));
                }
            }
        }
        for &c in candidates {
            for d in [eq[2 * c], eq[2 * c + 1]].into_iter().flatten() {
                pairs.push((d, eq_s));
                pairs.push((eq_s, d));
            }
            if let (Some(x), Some(y)) = (eq[2 * c], eq[2 * c + 1]) {
                pairs.push((x, y));
                pairs.push((y, x));
            }
        }
        let pattern = Pattern::new(eq_s + 1, pairs);
        let elem_pos = elements
            .iter()
            .map(|el| {
                let dofs = element_dofs(el);
                let mut p = [NONE; 64];
                for r in 0..8 {
                    for c in 0..8 {
                        if let (Some(er), Some(ec)) = (dofs[r], dofs[c]) {
                            p[r * 8 + c] = pattern.position(er, ec);
                        }
                    }
                }
                p
            })
            .collect();
        let neighbours = boundary_neighbours(elements, n_nodes, candidates);
        let boundary_loop = boundary_loop(elements);
        let position = |r: Option<usize>, col: Option<usize>| match (r, col) {
            (Some(r), Some(col)) => pattern.position(r, col),
            _ => NONE,
        };
        let s = Some(eq_s);
        let candidates = candidates
            .iter()
            .zip(neighbours)
            .map(|(&c, neighbours)| {
                let (eqx, eqy) = (eq[2 * c], eq[2 * c + 1]);
                CandidateDofs {
                    node: c,
                    neighbours,
                    eqx,
                    eqy,
                    pos: [
                        position(eqx, eqx),
                        position(eqx, eqy),
                        position(eqx, s),
                        position(eqy, eqy),
                        position(eqy, s),
                        position(s, eqx),
                        position(s, eqy),
                    ],
                }
            })
            .collect();
        Ok(Topology {
            elements: elements.to_vec(),
            n_nodes,
            supports: supports.to_vec(),
            eq,
            eq_s,
            pattern,
            elem_pos,
            candidates,
            boundary_loop,
        })
    }

    /// Number of equations (free dofs and the counter surface's height).
    pub fn n_equations(&self) -> usize {
        self.pattern.n
    }

    /// Whether this topology is the one of `elements`, `n_nodes` nodes,
    /// `supports` and `candidates`.
    pub fn matches(
        &self,
        elements: &[[usize; 4]],
        n_nodes: usize,
        supports: &[Support],
        candidates: &[usize],
    ) -> bool {
        self.n_nodes == n_nodes
            && self.elements == elements
            && self.supports == supports
            && self.candidates.len() == candidates.len()
            && self
                .candidates
                .iter()
                .zip(candidates)
                .all(|(c, &n)| c.node == n)
    }

    /// Carry the contact history of `state` over a move of the reference
    /// coordinates by `delta` (per node, mm) with the displacements kept:
    /// the current position x = X + u of a node moves with X, so its slip
    /// coordinate s = x − x_s (Eq. 48) is shifted by the same amount and the
    /// move does not count as slip in the next increment. Multipliers and
    /// the elastic slip of the bilinear law (Eq. 45) are kept.
    ///
    /// The counter surface's height y_s is shifted by the normal-force
    /// weighted mean y-move of the nodes in contact, so that the next
    /// increment starts in contact when the move is a wear of the contact
    /// surface (under force control a start with every node lifted off has
    /// a singular tangent). y_s is an unknown under force control, so only
    /// Newton's start changes, not the converged answer.
    pub fn carry_contact_over(&self, state: &mut State, delta: &[[f64; 2]]) {
        let (mut w, mut dy) = (0.0, 0.0);
        for (c, st) in self.candidates.iter().zip(state.contact.iter_mut()) {
            st.s += delta[c.node][0];
            if st.lambda > 0.0 {
                w += st.lambda;
                dy += st.lambda * delta[c.node][1];
            }
        }
        if w > 0.0 {
            state.ys += dy / w;
        }
    }
}

/// Equation of every dof: free dofs numbered in node order, x before y.
fn number_equations(n_nodes: usize, supports: &[Support]) -> Vec<Option<usize>> {
    let mut fixed = vec![false; 2 * n_nodes];
    for &(n, d) in supports {
        fixed[2 * n + d] = true;
    }
    let mut eq = vec![None; 2 * n_nodes];
    let mut ne = 0;
    for (d, e) in eq.iter_mut().enumerate() {
        if !fixed[d] {
            *e = Some(ne);
            ne += 1;
        }
    }
    eq
}

/// The boundary edges (used by one element) directed as in their
/// counter-clockwise element, chained into one loop from the smallest node
/// id; `None` if they do not form exactly one loop (as
/// [`crate::mesh::boundary::boundary_nodes`] of a mesh).
fn boundary_loop(elements: &[[usize; 4]]) -> Option<Vec<usize>> {
    let mut count: HashMap<(usize, usize), usize> = HashMap::new();
    for el in elements {
        for i in 0..4 {
            let (a, b) = (el[i], el[(i + 1) % 4]);
            *count.entry((a.min(b), a.max(b))).or_insert(0) += 1;
        }
    }
    let mut next: HashMap<usize, usize> = HashMap::new();
    for el in elements {
        for i in 0..4 {
            let (a, b) = (el[i], el[(i + 1) % 4]);
            if count[&(a.min(b), a.max(b))] == 1 && next.insert(a, b).is_some() {
                return None;
            }
        }
    }
    let start = *next.keys().min()?;
    let mut ids = vec![start];
    let mut n = next[&start];
    while n != start {
        if ids.len() > next.len() {
            return None;
        }
        ids.push(n);
        n = *next.get(&n)?;
    }
    (ids.len() == next.len()).then_some(ids)
}

/// For every candidate, the candidates it shares a boundary edge with (an
/// element edge used by one element only), as indices into `candidates`.
fn boundary_neighbours(
    elements: &[[usize; 4]],
    n_nodes: usize,
    candidates: &[usize],
) -> Vec<Vec<usize>> {
    let mut index = vec![NONE; n_nodes];
    for (i, &c) in candidates.iter().enumerate() {
        index[c] = i;
    }
    let mut edge_count: HashMap<(usize, usize), usize> = HashMap::new();
    for el in elements {
        for i in 0..4 {
            let (a, b) = (el[i], el[(i + 1) % 4]);
            *edge_count.entry((a.min(b), a.max(b))).or_insert(0) += 1;
        }
    }
    let mut edges: Vec<(usize, usize)> = edge_count
        .into_iter()
        .filter(|&((a, b), cnt)| cnt == 1 && index[a] != NONE && index[b] != NONE)
        .map(|(e, _)| e)
        .collect();
    edges.sort_unstable();
    let mut nbrs = vec![Vec::new(); candidates.len()];
    for (a, b) in edges {
        nbrs[index[a]].push(index[b]);
        nbrs[index[b]].push(index[a]);
    }
    nbrs
}
