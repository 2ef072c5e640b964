//! Moving a block mesh by given nodal wear (Hartung et al. 2021, Section
//! 2.4, Eq. 50-58, Fig. 8): contact nodes against their normal, free
//! boundary nodes along element edges, inner nodes to the centre of their
//! element centres, top nodes fixed. Pure geometry: no FE solve inside. The
//! wear driver calls [`Remesher::apply`] after each run (post-processing
//! re-meshing, PP, Section 2.4.1) or [`Remesher::apply_increment`] after each
//! converged increment (adaptive meshing, AM, Section 2.4.2).
//!
//! # Sets
//!
//! * **Worn candidates** (`worn`, given once to [`Remesher::new`]): every
//!   boundary node that can touch the counter surface, `bottom` and any
//!   side / fillet node (never a `top` node). They define the *worn
//!   boundary*: the boundary faces whose two nodes are both candidates.
//! * **Contact nodes** of one move: the candidates with wear `h_i > 0`. A
//!   candidate with zero wear in this move is a free boundary node for this
//!   move (it slides by Eq. 52-53 like any other).
//! * **Free boundary nodes**: boundary nodes that are neither `top` nor
//!   contact nodes of this move.
//! * **Inner nodes**: nodes not on the boundary. **Top nodes** are never
//!   written (bit-exact).
//!
//! # Eq. 50: reference tributary length A0_i
//!
//! `A0_i = ½ Σ_e |e|` over the boundary faces `e` of the worn boundary that
//! contain node `i`, in the reference geometry given to [`Remesher::new`]:
//! fixed, whatever touches in a run or increment (an edge counts when its
//! two end nodes are *candidates*, not when they are both in contact now:
//! [`tributary_lengths`]). This is the FE nodal area of a node of the
//! contact surface. Eq. 50 writes `A_0,i(t_{n+1})`; we keep A0 of the
//! geometry the remesher was built on (the wear law divides by the same
//! number every increment), and [`tributary_lengths`] gives it for any other
//! reference geometry.
//!
//! # Eq. 51: contact node move
//!
//! `u_w,i = -f_w,i h_i n̄_i`, `n̄_i` the unit average of the outward normals
//! of the worn-boundary faces at `i` in the *current* configuration `x_cur`
//! ([`crate::mesh::averaged_normals`]), applied to the reference position
//! `x_ref`. Pass `x_cur = x_ref` for reference normals.
//!
//! # Abrasion-factor iteration (Section 2.4.1, text after Eq. 51)
//!
//! The paper multiplies each `u_w,i` by `f_w,i`, `f^[1] = 1`, bounded to
//! `1 ± f_max`, "by comparing nodal and elemental wear", without an update
//! rule. Ours:
//!
//! * *Nodal volume* (per unit width): `V_i = h_i A0_i` (input as heights) or
//!   given directly (input as volumes, then `h_i = V_i / A0_i`).
//! * *Element-level volume* `E_i`: the area swept by the boundary between
//!   the old (`x_ref`) and the new polyline, exactly by the shoelace
//!   formula. Each boundary edge `a -> b` is split at its midpoint into the
//!   quads `(X_a, M, m, x_a)` and `(M, X_b, x_b, m)` (`M`, `m` the old and
//!   new midpoints); their signed areas add up to the edge's swept quad,
//!   and over the loop to `A_old - A_new` exactly. The half at node `n`
//!   belongs to the contact node that moved `n`: `n` itself, or for a free
//!   boundary node the contact node at the root of its Eq. 52-53 chain; if
//!   `n` did not move, to the owner of the other end (a half between two
//!   unmoved nodes has zero area). So `Σ_i E_i = A_old - A_new` exactly.
//! * *Update* (multiplicative, per node, Jacobi):
//!   `f_i^[m+1] = clamp(f_i^[m] V_i / E_i^[m], 1 - f_max, 1 + f_max)`
//!   (`f_i` kept where `E_i <= 0`). `E_i` grows with `f_i` (own weight 3/4
//!   on a straight edge, neighbours 1/4), so this is a diagonally dominant
//!   fixed-point iteration converging geometrically.
//! * *Stop* when `|Σ E - Σ V| <= tol Σ V` and `max_i |E_i - V_i| <= tol Σ
//!   V` (converged), when no factor changes (all bounded: not converged), or
//!   after `max_abrasion_iterations` moves. The achieved mismatch is
//!   reported in [`Moved`] either way.
//!
//! # Eq. 52-53: free boundary nodes (our reading)
//!
//! The paper's text: a free boundary node `i` attached (by an element edge)
//! to a moved node `j` moves along one of its element edges, towards the
//! node `k != j` maximising `d_k = (X_i - X_j)·(X_k - X_i)` (Eq. 52), by
//! (Eq. 53, the extracted text garbles it; read as)
//!
//!   u_fb,i = |u_j| (d_k/ΔX) / (ΔX + d_k/ΔX) (X_k - X_i)/|X_k - X_i|,
//!   ΔX = |X_i - X_j|,
//!
//! i.e. `d_k/ΔX` is the length of edge `i k` projected on the direction
//! `j -> i`, and on a straight side `i` moves by `|u_j| |ik| / |jk|`: the
//! linear interpolation between `j` moved and `k` fixed. Then "the next row
//! of free boundary nodes ... analogously" with `j` the node moved in the
//! previous row: rows are fronts of a breadth-first walk over element
//! edges, from the contact nodes, through free boundary nodes only, until
//! none is left (so on a side with rows 1, 2, 3 of equal spacing the moves
//! are |u|/2, |u|/4, |u|/8: each row interpolates towards its next node as
//! if that stayed, as the paper's recursion says). Positions `X` are the
//! reference `x_ref`. Choices where the text is silent: a node reached
//! from several moved nodes in the same row takes the one with the largest
//! `|u_j|` (the smallest id on a tie); a node whose best `d_k <= 0` (a
//! corner turning by 90 degrees or more) does not move; candidate edges are
//! all element edges at `i` ([`FreeEdges::ElementEdges`], the paper's
//! words) or only its two boundary edges ([`FreeEdges::BoundaryEdges`],
//! which keeps every free node on the old outline). On a straight side both
//! give the same: the inner edge has `d = 0`.
//!
//! # Eq. 54-56: inner nodes
//!
//! Eq. 54, `f_in,i = Σ_{e ∋ i} (x_el,e - x_i) = 0` with `x_el,e` the mean of
//! the four nodes of element `e`. Multiplied by -4: `Σ_{e ∋ i} (3 x_i -
//! Σ_{a ∈ e, a != i} x_a) = 0`, so `K_ii = 3 n_e(i)`, `K_im = -(number of
//! elements holding i and m)` for inner `m`, and the outer nodes (top,
//! contact, free boundary) go to `r_out` (Eq. 55). `K = Σ_e (4 I_e - 1_e
//! 1_e^T)` restricted to the inner nodes is symmetric positive definite
//! (each term is positive semi-definite, and every inner component reaches
//! an outer node), so it is factorised once per topology by a sparse
//! Cholesky (`faer`) and both coordinates are solved as two right-hand
//! sides of that factor. [`InnerRule::Positions`] solves Eq. 54 for the
//! positions as the paper does (a mesh whose inner nodes do not already
//! satisfy it, e.g. a graded one, is relaxed on the first move even without
//! wear); [`InnerRule::Displacements`] solves the same system for the inner
//! *displacements* from the outer ones, which keeps the mesh's own grading
//! and moves nothing without wear.
//!
//! # Mesh check
//!
//! After every move: the scaled Jacobian of every element
//! ([`crate::mesh::quad_figures`]); the element with the lowest value is an
//! [`RemeshError::Inverted`] error when `<= 0` (any corner Jacobian
//! non-positive), [`RemeshError::BadShape`] below `min_scaled_jacobian`;
//! then the new outline must be simple
//! ([`crate::polygon::first_self_intersection`]). [`Remesher::check`] runs
//! the same checks on any configuration (e.g. every FE increment).

use super::RemeshError;
use crate::mesh::{averaged_normals, boundary_nodes, quad_figures, QuadMesh};
use crate::polygon::{first_self_intersection, signed_area};
use faer::prelude::Solve;
use faer::sparse::linalg::solvers::{Llt, SymbolicLlt};
use faer::sparse::{SparseColMat, Triplet};
use faer::{Mat, Side};
use std::collections::BTreeMap;

/// Which element edges a free boundary node may move along (Eq. 52).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FreeEdges {
    /// Every element edge at the node (the paper's wording).
    ElementEdges,
    /// Only the node's two boundary edges (keeps it on the old outline).
    BoundaryEdges,
}

/// What Eq. 54 is solved for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum InnerRule {
    /// Inner node positions (Eq. 54 as written).
    Positions,
    /// Inner node displacements from the outer ones (same matrix).
    Displacements,
}

/// Configuration in which the contact-node normals of Eq. 51 are averaged.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum NormalFrame {
    /// The current configuration `x_cur` (Eq. 51 as written; the paper's
    /// pre-conditioned blocks rotate little at their edges).
    Current,
    /// The reference configuration `x_ref`: the pull-back of a worn layer
    /// of the current surface is a layer along the reference normal
    /// (Nanson, N ∝ Fᵀ n), whereas the current normal applied to reference
    /// positions adds a spurious tangential slide, and points outwards
    /// where the edge has rotated by more than 90° (the leading edge of a
    /// sharp-edged block rolling onto the counter surface).
    Reference,
}

/// Parameters of the re-meshing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RemeshParams {
    /// Run the abrasion-factor iteration in [`Remesher::apply`].
    pub abrasion: bool,
    /// Bound of the abrasion factors, `f in [1 - f_max, 1 + f_max]`, `0 <= f_max < 1`.
    pub f_max: f64,
    /// Relative tolerance of the abrasion iteration (on `Σ V`).
    pub abrasion_tol: f64,
    /// Largest number of moves in the abrasion iteration (>= 1).
    pub max_abrasion_iterations: usize,
    /// Smallest acceptable element scaled Jacobian after a move, in (0, 1].
    pub min_scaled_jacobian: f64,
    /// Candidate directions of free boundary nodes (Eq. 52).
    pub free_edges: FreeEdges,
    /// What Eq. 54 is solved for.
    pub inner: InnerRule,
    /// Where the normals of Eq. 51 are taken.
    pub normals: NormalFrame,
}

impl Default for RemeshParams {
    fn default() -> Self {
        RemeshParams {
            abrasion: true,
            f_max: 0.5,
            abrasion_tol: 1e-10,
            max_abrasion_iterations: 100,
            min_scaled_jacobian: 0.2,
            free_edges: FreeEdges::ElementEdges,
            inner: InnerRule::Positions,
            normals: NormalFrame::Current,
        }
    }
}

impl RemeshParams {
    fn validate(&self) -> Result<(), RemeshError> {
        let bad = |name, value: String, reason: &str| {
            Err(RemeshError::Param {
                name,
                value,
                reason: reason.into(),
            })
        };
        if !(self.f_max >= 0.0 && self.f_max < 1.0) {
            return bad("f_max", self.f_max.to_string(), "must be in [0, 1)");
        }
        if !(self.abrasion_tol > 0.0 && self.abrasion_tol.is_finite()) {
            return bad("abrasion_tol", self.abrasion_tol.to_string(), "must be > 0");
        }
        if self.max_abrasion_iterations == 0 {
            return bad("max_abrasion_iterations", "0".into(), "must be >= 1");
        }
        if !(self.min_scaled_jacobian > 0.0 && self.min_scaled_jacobian <= 1.0) {
            return bad(
                "min_scaled_jacobian",
                self.min_scaled_jacobian.to_string(),
                "must be in (0, 1]",
            );
        }
        Ok(())
    }
}

/// Wear of the worn candidates, one value per node of `worn` (in its order).
#[derive(Debug, Clone, Copy)]
pub enum NodalWear<'a> {
    /// Wear heights `h_i`, mm (Eq. 50).
    Height(&'a [f64]),
    /// Wear volumes per unit width `V_i`, mm^2 (`h_i = V_i / A0_i`).
    Volume(&'a [f64]),
}

/// A moved mesh and the figures of the move.
#[derive(Debug, Clone, PartialEq)]
pub struct Moved {
    /// New node positions (reference configuration of the next run).
    pub nodes: Vec<[f64; 2]>,
    /// Wear height `h_i` per worn candidate, mm (before the abrasion factor).
    pub height: Vec<f64>,
    /// Abrasion factor `f_w,i` per worn candidate (1 where not iterated).
    pub abrasion_factors: Vec<f64>,
    /// Element-level volume `E_i` per worn candidate, mm^2 (module doc).
    pub element_volume: Vec<f64>,
    /// `A_old - A_new` of the outline (shoelace), mm^2.
    pub area_lost_mm2: f64,
    /// `Σ V_i = Σ h_i A0_i`, mm^2.
    pub nodal_volume_mm2: f64,
    /// `(area_lost - nodal_volume) / nodal_volume` (0 without wear).
    pub volume_mismatch: f64,
    /// `max_i |E_i - V_i| / Σ V` (0 without wear).
    pub max_node_mismatch: f64,
    /// Moves made by the abrasion iteration (1 = the move with `f = 1` only).
    pub abrasion_iterations: usize,
    /// Whether the abrasion iteration reached its tolerance (false when not run).
    pub abrasion_converged: bool,
    /// Free boundary nodes moved by Eq. 52-53.
    pub free_moved: usize,
    /// Lowest element scaled Jacobian of the moved mesh.
    pub min_scaled_jacobian: f64,
    /// Element with that value.
    pub worst_element: usize,
}

/// The re-meshing of one mesh topology: boundary loop, worn candidates and
/// their A0 (Eq. 50), edge neighbours (Eq. 52), and the factorised
/// inner-node system (Eq. 55-56). See the module doc.
#[derive(Debug, Clone)]
pub struct Remesher {
    params: RemeshParams,
    n_nodes: usize,
    elements: Vec<[usize; 4]>,
    /// Boundary nodes, counter-clockwise.
    boundary: Vec<usize>,
    /// Worn candidates, in the caller's order.
    worn: Vec<usize>,
    /// Index into `worn` per mesh node.
    worn_index: Vec<Option<usize>>,
    /// A0_i per worn candidate, mm.
    a0: Vec<f64>,
    /// Faces of the worn boundary, counter-clockwise `[a, b]`.
    worn_faces: Vec<[usize; 2]>,
    is_top: Vec<bool>,
    on_boundary: Vec<bool>,
    /// Element-edge neighbours per node (sorted).
    neighbours: Vec<Vec<usize>>,
    /// The two boundary neighbours (previous, next) per boundary node.
    boundary_neighbours: Vec<Option<[usize; 2]>>,
    /// Inner nodes, ascending.
    inner: Vec<usize>,
    /// Outer-node terms `(node, weight)` of `r_out` per inner node (Eq. 55).
    rhs_terms: Vec<Vec<(usize, f64)>>,
    /// Cholesky factor of K_in (Eq. 56); `None` without inner nodes.
    llt: Option<Llt<usize, f64>>,
}

/// Reference tributary length `A0_i` (Eq. 50, 2D: a length, mm) of every
/// node of `worn` in the positions `x`: half the length of each boundary
/// face of `mesh` that contains node `i` and whose other node is in `worn`
/// too (the worn boundary, module doc). Zero for a worn node with no such
/// face.
pub fn tributary_lengths(mesh: &QuadMesh, x: &[[f64; 2]], worn: &[usize]) -> Vec<f64> {
    let faces: Vec<[usize; 2]> = mesh
        .boundary_faces()
        .into_iter()
        .map(|(e, k)| mesh.face_nodes(e, k))
        .collect();
    let index: BTreeMap<usize, usize> = worn.iter().enumerate().map(|(k, &n)| (n, k)).collect();
    face_lengths(x, &worn_faces_of(&faces, &index), &index, worn.len())
}

fn worn_faces_of(faces: &[[usize; 2]], index: &BTreeMap<usize, usize>) -> Vec<[usize; 2]> {
    faces
        .iter()
        .copied()
        .filter(|f| index.contains_key(&f[0]) && index.contains_key(&f[1]))
        .collect()
}

fn face_lengths(
    x: &[[f64; 2]],
    worn_faces: &[[usize; 2]],
    index: &BTreeMap<usize, usize>,
    n: usize,
) -> Vec<f64> {
    let mut a0 = vec![0.0; n];
    for &[a, b] in worn_faces {
        let l = dist(x[a], x[b]);
        a0[index[&a]] += 0.5 * l;
        a0[index[&b]] += 0.5 * l;
    }
    a0
}

fn sub(a: [f64; 2], b: [f64; 2]) -> [f64; 2] {
    [a[0] - b[0], a[1] - b[1]]
}

fn dot(a: [f64; 2], b: [f64; 2]) -> f64 {
    a[0] * b[0] + a[1] * b[1]
}

fn dist(a: [f64; 2], b: [f64; 2]) -> f64 {
    let d = sub(b, a);
    d[0].hypot(d[1])
}

fn mid(a: [f64; 2], b: [f64; 2]) -> [f64; 2] {
    [0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1])]
}

/// Boundary of one move with abrasion factors `f`: new positions of the
/// boundary nodes, the owner (index into `worn`) of every moved node, and
/// the number of free boundary nodes moved.
struct BoundaryMove {
    x: Vec<[f64; 2]>,
    owner: Vec<Option<usize>>,
    free_moved: usize,
}

impl Remesher {
    /// Build the re-meshing of `mesh` (its `nodes` are the reference
    /// geometry for A0) with the worn candidates `worn` (boundary nodes, not
    /// `top`, no repeats; module doc). Factorises the inner-node system.
    pub fn new(mesh: &QuadMesh, worn: &[usize], params: RemeshParams) -> Result<Self, RemeshError> {
        params.validate()?;
        let n_nodes = mesh.nodes.len();
        let boundary = boundary_nodes(mesh).ok_or(RemeshError::NotOneLoop)?;
        let mut on_boundary = vec![false; n_nodes];
        let mut boundary_neighbours = vec![None; n_nodes];
        let nb = boundary.len();
        for (k, &n) in boundary.iter().enumerate() {
            on_boundary[n] = true;
            boundary_neighbours[n] = Some([boundary[(k + nb - 1) % nb], boundary[(k + 1) % nb]]);
        }
        let mut is_top = vec![false; n_nodes];
        for &n in mesh.node_set("top").unwrap_or(&[]) {
            is_top[n] = true;
        }
        let mut worn_index = vec![None; n_nodes];
        for (k, &n) in worn.iter().enumerate() {
            let reason = if n >= n_nodes {
                Some("is not a node of the mesh")
            } else if !on_boundary[n] {
                Some("is not on the boundary")
            } else if is_top[n] {
                Some("is a top node (top nodes are fixed)")
            } else if worn_index[n].is_some() {
                Some("is given twice")
            } else {
                None
            };
            if let Some(reason) = reason {
                return Err(RemeshError::WornNode { node: n, reason });
            }
            worn_index[n] = Some(k);
        }
        let index: BTreeMap<usize, usize> = worn.iter().enumerate().map(|(k, &n)| (n, k)).collect();
        let faces: Vec<[usize; 2]> = (0..nb)
            .map(|k| [boundary[k], boundary[(k + 1) % nb]])
            .collect();
        let worn_faces = worn_faces_of(&faces, &index);
        let a0 = face_lengths(&mesh.nodes, &worn_faces, &index, worn.len());
        if let Some(k) = a0.iter().position(|&a| a.is_nan() || a <= 0.0) {
            return Err(RemeshError::NoTributaryLength { node: worn[k] });
        }
        let mut neighbours = vec![Vec::new(); n_nodes];
        for el in &mesh.elements {
            for k in 0..4 {
                let (a, b) = (el[k], el[(k + 1) % 4]);
                neighbours[a].push(b);
                neighbours[b].push(a);
            }
        }
        for v in &mut neighbours {
            v.sort_unstable();
            v.dedup();
        }
        let inner: Vec<usize> = (0..n_nodes).filter(|&n| !on_boundary[n]).collect();
        let mut inner_index = vec![None; n_nodes];
        for (k, &n) in inner.iter().enumerate() {
            inner_index[n] = Some(k);
        }
        // Eq. 54 times -4, per element: 3 on the diagonal, -1 to inner
        // neighbours in the element, +1 (x_a) to the right-hand side.
        let mut k_in: BTreeMap<(usize, usize), f64> = BTreeMap::new();
        let mut rhs: Vec<BTreeMap<usize, f64>> = vec![BTreeMap::new(); inner.len()];
        for el in &mesh.elements {
            for &i in el {
                let Some(r) = inner_index[i] else { continue };
                *k_in.entry((r, r)).or_insert(0.0) += 3.0;
                for &a in el.iter().filter(|&&a| a != i) {
                    match inner_index[a] {
                        Some(c) => *k_in.entry((r, c)).or_insert(0.0) -= 1.0,
                        None => *rhs[r].entry(a).or_insert(0.0) += 1.0,
                    }
                }
            }
        }
        let llt = if inner.is_empty() {
            None
        } else {
            let fail = |e: String| RemeshError::InnerSystem { reason: e };
            let trip: Vec<Triplet<usize, usize, f64>> = k_in
                .iter()
                .map(|(&(r, c), &v)| Triplet::new(r, c, v))
                .collect();
            let m = inner.len();
            let a = SparseColMat::<usize, f64>::try_new_from_triplets(m, m, &trip)
                .map_err(|e| fail(format!("{e:?}")))?;
            let symbolic = SymbolicLlt::try_new(a.symbolic(), Side::Lower)
                .map_err(|e| fail(format!("{e:?}")))?;
            Some(
                Llt::try_new_with_symbolic(symbolic, a.as_ref(), Side::Lower).map_err(|e| {
                    fail(format!(
                        "{e:?} (an inner node not connected to the boundary?)"
                    ))
                })?,
            )
        };
        Ok(Remesher {
            params,
            n_nodes,
            elements: mesh.elements.clone(),
            boundary,
            worn: worn.to_vec(),
            worn_index,
            a0,
            worn_faces,
            is_top,
            on_boundary,
            neighbours,
            boundary_neighbours,
            inner,
            rhs_terms: rhs.into_iter().map(|m| m.into_iter().collect()).collect(),
            llt,
        })
    }

    /// The worn candidates, in the order of every per-node slice.
    pub fn worn(&self) -> &[usize] {
        &self.worn
    }

    /// Reference tributary length A0_i per worn candidate (Eq. 50), mm.
    pub fn a0(&self) -> &[f64] {
        &self.a0
    }

    /// Boundary nodes, counter-clockwise.
    pub fn boundary(&self) -> &[usize] {
        &self.boundary
    }

    /// Inner nodes (the unknowns of Eq. 55), ascending.
    pub fn inner(&self) -> &[usize] {
        &self.inner
    }

    /// The parameters.
    pub fn params(&self) -> &RemeshParams {
        &self.params
    }

    /// Post-processing re-meshing (Section 2.4.1): move the mesh at `x_ref`
    /// by `wear`, normals from `x_cur` (Eq. 51), with the abrasion-factor
    /// iteration if [`RemeshParams::abrasion`]; then free boundary, inner
    /// nodes and the mesh check (module doc).
    pub fn apply(
        &self,
        x_ref: &[[f64; 2]],
        x_cur: &[[f64; 2]],
        wear: NodalWear<'_>,
    ) -> Result<Moved, RemeshError> {
        let moved = self.apply_unchecked(x_ref, x_cur, wear, self.params.abrasion)?;
        self.check(&moved.nodes)?;
        Ok(moved)
    }

    /// Adaptive meshing (Section 2.4.2, Eq. 58): move the contact nodes by
    /// `Δh_i = V̇_i Δt / A0_i` against the current normal, `volume_rate` the
    /// wear volume rate per unit width V̇_i (mm^2/s) per worn candidate and
    /// `dt` the increment (s); the free boundary and inner nodes follow and
    /// the mesh is checked as in [`Remesher::apply`]. The abrasion iteration
    /// runs only if `abrasion`.
    pub fn apply_increment(
        &self,
        x_ref: &[[f64; 2]],
        x_cur: &[[f64; 2]],
        volume_rate: &[f64],
        dt: f64,
        abrasion: bool,
    ) -> Result<Moved, RemeshError> {
        if !(dt >= 0.0 && dt.is_finite()) {
            return Err(RemeshError::Param {
                name: "dt",
                value: dt.to_string(),
                reason: "the time increment must be finite and >= 0".into(),
            });
        }
        self.check_len("volume rates", self.worn.len(), volume_rate.len())?;
        let v: Vec<f64> = volume_rate.iter().map(|r| r * dt).collect();
        let moved = self.apply_unchecked(x_ref, x_cur, NodalWear::Volume(&v), abrasion)?;
        self.check(&moved.nodes)?;
        Ok(moved)
    }

    fn check_len(
        &self,
        what: &'static str,
        expected: usize,
        got: usize,
    ) -> Result<(), RemeshError> {
        if expected != got {
            return Err(RemeshError::Length {
                what,
                expected,
                got,
            });
        }
        Ok(())
    }

    /// The move of [`Remesher::apply`] without the mesh check (for
    /// inspecting a move that the check rejects); input errors still return.
    pub fn apply_unchecked(
        &self,
        x_ref: &[[f64; 2]],
        x_cur: &[[f64; 2]],
        wear: NodalWear<'_>,
        abrasion: bool,
    ) -> Result<Moved, RemeshError> {
        self.check_len("reference positions", self.n_nodes, x_ref.len())?;
        self.check_len("current positions", self.n_nodes, x_cur.len())?;
        let (values, what) = match wear {
            NodalWear::Height(h) => (h, "wear height"),
            NodalWear::Volume(v) => (v, "wear volume"),
        };
        self.check_len("worn-node wear values", self.worn.len(), values.len())?;
        if let Some(k) = values.iter().position(|v| !(v.is_finite() && *v >= 0.0)) {
            return Err(RemeshError::BadWear {
                node: self.worn[k],
                what,
                value: values[k],
            });
        }
        let (h, v): (Vec<f64>, Vec<f64>) = match wear {
            NodalWear::Height(h) => (
                h.to_vec(),
                h.iter().zip(&self.a0).map(|(h, a)| h * a).collect(),
            ),
            NodalWear::Volume(v) => (
                v.iter().zip(&self.a0).map(|(v, a)| v / a).collect(),
                v.to_vec(),
            ),
        };
        let frame = match self.params.normals {
            NormalFrame::Current => x_cur,
            NormalFrame::Reference => x_ref,
        };
        let normals = averaged_normals(frame, &self.worn_faces, &self.worn);
        let mut dir = vec![[0.0; 2]; self.worn.len()];
        for (k, n) in normals.iter().enumerate() {
            if h[k] > 0.0 {
                let n = n.ok_or(RemeshError::NoNormal { node: self.worn[k] })?;
                dir[k] = [-n[0], -n[1]];
            }
        }
        let v_total: f64 = v.iter().sum();
        let mut f = vec![1.0; self.worn.len()];
        let mut iterations = 0;
        let mut converged = false;
        let (mut bm, mut e, mut area);
        loop {
            iterations += 1;
            bm = self.move_boundary(x_ref, &h, &f, &dir);
            (e, area) = self.element_volumes(x_ref, &bm);
            let total_ok = (area - v_total).abs() <= self.params.abrasion_tol * v_total;
            let node_ok = e
                .iter()
                .zip(&v)
                .all(|(e, v)| (e - v).abs() <= self.params.abrasion_tol * v_total);
            if v_total == 0.0 || (total_ok && node_ok) {
                converged = abrasion;
                break;
            }
            if !abrasion || iterations >= self.params.max_abrasion_iterations {
                break;
            }
            let (lo, hi) = (1.0 - self.params.f_max, 1.0 + self.params.f_max);
            let mut changed = false;
            for k in 0..f.len() {
                if h[k] > 0.0 && e[k] > 0.0 {
                    let g = (f[k] * v[k] / e[k]).clamp(lo, hi);
                    changed |= g != f[k];
                    f[k] = g;
                }
            }
            if !changed {
                break;
            }
        }
        let mut x = bm.x;
        self.move_inner(x_ref, &mut x)?;
        let (min_sj, worst) = self.worst_element(&x);
        let mismatch = |d: f64| if v_total > 0.0 { d / v_total } else { 0.0 };
        let max_node = e
            .iter()
            .zip(&v)
            .map(|(e, v)| (e - v).abs())
            .fold(0.0, f64::max);
        Ok(Moved {
            nodes: x,
            height: h,
            abrasion_factors: f,
            element_volume: e,
            area_lost_mm2: area,
            nodal_volume_mm2: v_total,
            volume_mismatch: mismatch(area - v_total),
            max_node_mismatch: mismatch(max_node),
            abrasion_iterations: iterations,
            abrasion_converged: converged,
            free_moved: bm.free_moved,
            min_scaled_jacobian: min_sj,
            worst_element: worst,
        })
    }

    /// Contact nodes (Eq. 51 with the factors `f`) and free boundary nodes
    /// (Eq. 52-53); every other node keeps `x_ref`.
    fn move_boundary(
        &self,
        x_ref: &[[f64; 2]],
        h: &[f64],
        f: &[f64],
        dir: &[[f64; 2]],
    ) -> BoundaryMove {
        let mut x = x_ref.to_vec();
        let mut owner = vec![None; self.n_nodes];
        // |u| per moved node; a node is settled once it is in a row.
        let mut u_len = vec![0.0; self.n_nodes];
        let mut settled = vec![false; self.n_nodes];
        let mut front = Vec::new();
        for (k, &n) in self.worn.iter().enumerate() {
            if h[k] > 0.0 {
                let s = f[k] * h[k];
                x[n] = [x_ref[n][0] + s * dir[k][0], x_ref[n][1] + s * dir[k][1]];
                owner[n] = Some(k);
                u_len[n] = s;
                settled[n] = true;
                front.push(n);
            }
        }
        let mut free_moved = 0;
        while !front.is_empty() {
            // Next row: free nodes attached to the front, with their mover j.
            let mut row: BTreeMap<usize, usize> = BTreeMap::new();
            for &j in &front {
                let free = |&&n: &&usize| self.on_boundary[n] && !self.is_top[n] && !settled[n];
                for &i in self.neighbours[j].iter().filter(free) {
                    let better = match row.get(&i) {
                        None => true,
                        Some(&p) => u_len[j] > u_len[p] || (u_len[j] == u_len[p] && j < p),
                    };
                    if better {
                        row.insert(i, j);
                    }
                }
            }
            for (&i, &j) in &row {
                settled[i] = true;
                let xi = x_ref[i];
                let along = sub(xi, x_ref[j]);
                let dx = along[0].hypot(along[1]);
                let candidates: &[usize] = match self.params.free_edges {
                    FreeEdges::ElementEdges => &self.neighbours[i],
                    FreeEdges::BoundaryEdges => {
                        self.boundary_neighbours[i].as_ref().map_or(&[], |b| &b[..])
                    }
                };
                // Eq. 52: k = argmax d_k over the edges at i, k != j.
                let mut best: Option<(usize, f64)> = None;
                for &k in candidates.iter().filter(|&&k| k != j) {
                    let d = dot(along, sub(x_ref[k], xi));
                    if best.is_none_or(|(_, b)| d > b) {
                        best = Some((k, d));
                    }
                }
                let Some((k, d)) = best else { continue };
                if !(d > 0.0 && dx > 0.0) || u_len[j] == 0.0 {
                    continue;
                }
                // Eq. 53.
                let p = d / dx;
                let s = u_len[j] * p / (dx + p);
                let e = sub(x_ref[k], xi);
                let le = e[0].hypot(e[1]);
                x[i] = [xi[0] + s * e[0] / le, xi[1] + s * e[1] / le];
                u_len[i] = s;
                owner[i] = owner[j];
                free_moved += 1;
            }
            front = row.into_keys().collect();
        }
        BoundaryMove {
            x,
            owner,
            free_moved,
        }
    }

    /// Element-level volume per worn candidate and the area lost `A_old -
    /// A_new` (module doc).
    fn element_volumes(&self, x_ref: &[[f64; 2]], bm: &BoundaryMove) -> (Vec<f64>, f64) {
        let mut e = vec![0.0; self.worn.len()];
        let nb = self.boundary.len();
        for k in 0..nb {
            let (a, b) = (self.boundary[k], self.boundary[(k + 1) % nb]);
            let (xa, xb) = (bm.x[a], bm.x[b]);
            if xa == x_ref[a] && xb == x_ref[b] {
                continue;
            }
            let (m_old, m_new) = (mid(x_ref[a], x_ref[b]), mid(xa, xb));
            let half_a = signed_area(&[x_ref[a], m_old, m_new, xa]);
            let half_b = signed_area(&[m_old, x_ref[b], xb, m_new]);
            for (half, n, other) in [(half_a, a, b), (half_b, b, a)] {
                if let Some(o) = bm.owner[n].or(bm.owner[other]) {
                    e[o] += half;
                }
            }
        }
        let poly =
            |x: &[[f64; 2]]| -> Vec<[f64; 2]> { self.boundary.iter().map(|&n| x[n]).collect() };
        let area = signed_area(&poly(x_ref)) - signed_area(&poly(&bm.x));
        (e, area)
    }

    /// Inner nodes by Eq. 55 from the outer nodes already in `x`.
    fn move_inner(&self, x_ref: &[[f64; 2]], x: &mut [[f64; 2]]) -> Result<(), RemeshError> {
        let Some(llt) = &self.llt else { return Ok(()) };
        let disp = self.params.inner == InnerRule::Displacements;
        let mut r = Mat::<f64>::zeros(self.inner.len(), 2);
        for (row, terms) in self.rhs_terms.iter().enumerate() {
            for &(a, w) in terms {
                let p = if disp { sub(x[a], x_ref[a]) } else { x[a] };
                r[(row, 0)] += w * p[0];
                r[(row, 1)] += w * p[1];
            }
        }
        let s = llt.solve(&r);
        for (row, &n) in self.inner.iter().enumerate() {
            let p = [s[(row, 0)], s[(row, 1)]];
            x[n] = if disp {
                [x_ref[n][0] + p[0], x_ref[n][1] + p[1]]
            } else {
                p
            };
            if !(x[n][0].is_finite() && x[n][1].is_finite()) {
                return Err(RemeshError::InnerSystem {
                    reason: format!("non-finite position of inner node {n}"),
                });
            }
        }
        Ok(())
    }

    /// Lowest element scaled Jacobian of the positions `x` and its element
    /// (the first one on a tie).
    fn worst_element(&self, x: &[[f64; 2]]) -> (f64, usize) {
        let mut worst = (f64::INFINITY, 0);
        for (e, el) in self.elements.iter().enumerate() {
            let (sj, ..) = quad_figures(el.map(|n| x[n]));
            if sj < worst.0 || sj.is_nan() {
                worst = (sj, e);
                if sj.is_nan() {
                    break;
                }
            }
        }
        worst
    }

    /// The mesh check of the module doc on the positions `x` (one per mesh
    /// node): returns the lowest scaled Jacobian and its element.
    pub fn check(&self, x: &[[f64; 2]]) -> Result<(f64, usize), RemeshError> {
        self.check_len("positions", self.n_nodes, x.len())?;
        let (sj, element) = self.worst_element(x);
        if sj.is_nan() || sj <= 0.0 {
            return Err(RemeshError::Inverted {
                element,
                scaled_jacobian: sj,
            });
        }
        if sj < self.params.min_scaled_jacobian {
            return Err(RemeshError::BadShape {
                element,
                scaled_jacobian: sj,
                min_allowed: self.params.min_scaled_jacobian,
            });
        }
        let outline: Vec<[f64; 2]> = self.boundary.iter().map(|&n| x[n]).collect();
        if let Some((k, m)) = first_self_intersection(&outline) {
            let nb = self.boundary.len();
            let edge = |k: usize| [self.boundary[k], self.boundary[(k + 1) % nb]];
            return Err(RemeshError::SelfIntersection {
                edges: [edge(k), edge(m)],
            });
        }
        Ok((sj, element))
    }

    /// Whether node `n` is a worn candidate.
    pub fn is_worn(&self, n: usize) -> bool {
        self.worn_index.get(n).is_some_and(|k| k.is_some())
    }
}
