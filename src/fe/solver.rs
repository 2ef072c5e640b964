//! Quasi-static incremental solver: Newton with line search inside an
//! augmented-Lagrangian (Uzawa) loop, adaptive increments with cut-back and
//! history roll-back (Section 3.3.1, Table 4).
//!
//! Equilibrium R(u, y_s) = f_int(u) − f_contact(u, y_s) = 0 is solved for the
//! free nodal displacements and the counter surface's height y_s. While the
//! surface is under load control its equation is Σ N_i − F(t) = 0 (one extra
//! dof, Table 4 Step 2 onwards); under displacement control it is
//! y_s − y_s(t) = 0. Time enters only through the material's Δt (viscoelastic
//! rate dependence, Eq. 13) and the friction law. The material history and
//! the contact state are trial values during an increment and are committed
//! only when it has converged; a failed increment is retried from the
//! committed state with a smaller Δt.

use super::assembly::Pattern;
use super::contact::{counter_surface, mount, FrictionLaw, NodeContactState, NodeResponse};
use super::element::{Element, Quad4};
use super::state::{ContactHistory, ContactNodeRecord, Frame, IncrementRecord, State};
use super::steps::{Step, Vertical};
use crate::material::Material;
use crate::mesh::QuadMesh;
use serde::Serialize;
use std::time::Instant;

/// Errors of the FE stage; each names the step, the time and the element or node.
#[derive(Debug, Clone, PartialEq, thiserror::Error, Serialize)]
pub enum FeError {
    /// An increment failed at the smallest allowed size.
    #[error("step '{step}', t = {time_s:.6e} s: increment of {dt_s:.3e} s did not converge and cannot be cut further (residual {residual:.3e} N after {iterations} Newton iterations{detail})")]
    Diverged {
        step: String,
        time_s: f64,
        dt_s: f64,
        residual: f64,
        iterations: usize,
        detail: String,
    },
    /// An element inverted (det F ≤ 0) at the smallest allowed increment.
    #[error("step '{step}', t = {time_s:.6e} s: element {element} inverted (det F = {det_f:.3e}) and the increment cannot be cut further; the mesh folds there (nodes {nodes:?})")]
    InvertedElement {
        step: String,
        time_s: f64,
        element: usize,
        det_f: f64,
        nodes: Vec<usize>,
    },
    /// The mesh has no contact candidate nodes.
    #[error("mesh has no contact set: node set '{set}' is missing or empty (the solver needs the free boundary nodes as contact candidates)")]
    NoContactSet { set: String },
    /// The sliding direction cannot be taken from the mesh's side node sets.
    #[error("cannot take the sliding direction from the mesh: {reason} (the counter surface moves from the node set 'leading' towards 'trailing'; `treadwear mesh` writes both)")]
    NoSlidingDirection { reason: String },
    /// A model or parameter value is out of range.
    #[error("invalid value {name} = {value}: {reason}")]
    Invalid {
        name: String,
        value: String,
        reason: String,
    },
}

/// Solver parameters (defaults as documented; the paper gives none).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Params {
    /// Normal penalty ε_N of the augmented Lagrangian (MPa/mm).
    pub penalty_mpa_per_mm: f64,
    /// Gap tolerance: largest admissible penetration after augmentation (mm).
    pub gap_tol_mm: f64,
    /// Friction regularisation (Eq. 45 or 46).
    pub friction: FrictionLaw,
    /// Newton iterations per solve before the increment is cut.
    pub max_newton: usize,
    /// Uzawa augmentations per increment.
    pub max_augmentations: usize,
    /// Residual tolerance relative to the force scale.
    pub tol_residual: f64,
    /// Increment growth factor after an easy increment.
    pub growth: f64,
    /// Increments whose Newton solves (each augmentation) converge within
    /// this many iterations count as easy and let the next one grow.
    pub easy_iterations: usize,
    /// Cut-back factor.
    pub cutback: f64,
    /// Smallest increment as a fraction of the step duration.
    pub min_increment: f64,
    /// Largest increment as a fraction of the step duration.
    pub max_increment: f64,
    /// Backtracking line search (halvings; 0 disables).
    pub line_search: usize,
    /// The full Newton step is accepted unless it raises ‖R‖₂ by more than
    /// this factor (the residual mixes penalty-stiff contact rows with the
    /// body's, so a strict decrease rejects good steps).
    pub full_step_growth: f64,
    /// Keep a frame per increment (for `.vtu` output).
    pub keep_frames: bool,
    /// Newton predictor: start each increment from the linear extrapolation
    /// of the last two converged increments of the same step (displacements
    /// and surface height, scaled by Δt/Δt_prev, capped at 2); the converged
    /// answer does not depend on the start, only the iteration count does.
    pub predictor: bool,
}

impl Default for Params {
    fn default() -> Self {
        Params {
            penalty_mpa_per_mm: 1.0e4,
            gap_tol_mm: 1.0e-4,
            friction: FrictionLaw::default(),
            max_newton: 16,
            max_augmentations: 30,
            tol_residual: 1.0e-8,
            growth: 1.5,
            easy_iterations: 5,
            cutback: 0.5,
            min_increment: 1.0e-7,
            max_increment: 1.0,
            line_search: 5,
            full_step_growth: 10.0,
            keep_frames: true,
            predictor: true,
        }
    }
}

/// A supported dof: node and direction (0 = x, 1 = y).
pub type Support = (usize, usize);

/// The FE model: mesh, material, supports and contact candidates.
pub struct Model<'a> {
    /// The block mesh.
    pub mesh: &'a QuadMesh,
    /// Material at every Gauss point.
    pub material: &'a dyn Material,
    /// Element formulation.
    pub element: Quad4,
    /// Fixed dofs (zero displacement).
    pub supports: Vec<Support>,
    /// Counter-surface contact candidates (node ids).
    pub candidates: Vec<usize>,
    /// Frictionless mount face height (block below it), acting on the candidates.
    pub mount_y: Option<f64>,
}

impl<'a> Model<'a> {
    /// The block of Fig. 16: `top` nodes glued (fixed), every `free` node a
    /// candidate for the counter surface and for the frictionless mount face
    /// at the top height.
    pub fn block(mesh: &'a QuadMesh, material: &'a dyn Material) -> Result<Self, FeError> {
        let top = mesh
            .node_set("top")
            .filter(|s| !s.is_empty())
            .ok_or(FeError::NoContactSet { set: "top".into() })?;
        let free = mesh
            .node_set("free")
            .filter(|s| !s.is_empty())
            .ok_or(FeError::NoContactSet { set: "free".into() })?;
        let y_top = top
            .iter()
            .map(|&n| mesh.nodes[n][1])
            .fold(f64::NEG_INFINITY, f64::max);
        Ok(Model {
            mesh,
            material,
            element: Quad4::default(),
            supports: top.iter().flat_map(|&n| [(n, 0), (n, 1)]).collect(),
            candidates: free.to_vec(),
            mount_y: Some(y_top),
        })
    }

    /// Sign d = ±1 of the counter surface's motion along x: from the side
    /// node set `leading` towards `trailing`, d = sign(x̄_trailing − x̄_leading)
    /// with x̄ the mean reference x of a set.
    ///
    /// Convention (README "Conventions"): the leading edge is the side face
    /// that the counter surface reaches first; surface material enters the
    /// contact there and leaves it at the trailing edge. It is a property of
    /// the mesh, not a separate flag: a mesh with `leading` at min x (our
    /// photos, `QuadMesh::rectangle`) slides with d = +1, the paper's
    /// orientation (leading edge at max x, Sec. 3.3.1, Fig. 18) gives d = −1,
    /// the "negative x-direction" of Table 4 (Sec. 3.3.1).
    pub fn sliding_direction(&self) -> Result<f64, FeError> {
        let mean_x = |name: &str| -> Result<f64, FeError> {
            let set = self
                .mesh
                .node_set(name)
                .filter(|s| !s.is_empty())
                .ok_or_else(|| FeError::NoSlidingDirection {
                    reason: format!("node set '{name}' is missing or empty"),
                })?;
            Ok(set.iter().map(|&n| self.mesh.nodes[n][0]).sum::<f64>() / set.len() as f64)
        };
        let (xl, xt) = (mean_x("leading")?, mean_x("trailing")?);
        let scale = (self.mesh.area() / self.mesh.elements.len().max(1) as f64).sqrt();
        if (xt - xl).abs().is_nan() || (xt - xl).abs() <= 1e-9 * scale {
            return Err(FeError::NoSlidingDirection {
                reason: format!(
                    "the node sets 'leading' (mean x {xl} mm) and 'trailing' (mean x {xt} mm) are not on opposite sides"
                ),
            });
        }
        Ok((xt - xl).signum())
    }

    /// Length of the top (glued) face: A of F = p·A in 2D (mm).
    pub fn top_length(&self) -> f64 {
        let top = self.mesh.node_set("top").unwrap_or(&[]);
        let xs: Vec<f64> = top.iter().map(|&n| self.mesh.nodes[n][0]).collect();
        let max = xs.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
        let min = xs.iter().cloned().fold(f64::INFINITY, f64::min);
        if xs.is_empty() {
            0.0
        } else {
            max - min
        }
    }
}

/// Summary of one step (`result.json`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StepSummary {
    /// Step name.
    pub name: String,
    /// Time at the end of the step (s).
    pub end_time_s: f64,
    /// Converged increments.
    pub increments: usize,
    /// Newton iterations (converged increments and failed attempts).
    pub newton_iterations: usize,
    /// Total normal force at the end (N per mm width).
    pub normal_force_n: f64,
    /// Friction force at the end, F_T = d·Σ T_i: on the block along the
    /// counter surface's direction of motion d·x (N per mm width; positive
    /// in sliding, see [`IncrementRecord::tangential_force_n`]).
    pub tangential_force_n: f64,
    /// Upward displacement of the bottom centre node (mm).
    pub compression_mm: f64,
    /// Contact pressure at the bottom centre node (MPa).
    pub center_pressure_mpa: f64,
    /// Wall time (s).
    pub wall_s: f64,
    /// Whether the step reached its end.
    pub completed: bool,
}

/// Result of a simulation: everything up to the last converged increment.
#[derive(Debug, Clone)]
pub struct Simulation {
    /// Per-step summaries (the failed step last, `completed = false`).
    pub steps: Vec<StepSummary>,
    /// Contact output per increment.
    pub history: ContactHistory,
    /// Frames (if kept).
    pub frames: Vec<Frame>,
    /// Last converged state.
    pub state: State,
    /// Why the run stopped early, if it did.
    pub failure: Option<FeError>,
    /// Bottom centre node used for `compression_mm`.
    pub centre_node: usize,
    /// Direction d = ±1 of the counter surface's motion along x
    /// ([`Model::sliding_direction`]).
    pub sliding_direction: f64,
}

enum Attempt {
    Diverged { residual: f64, iterations: usize },
    Inverted { element: usize, det_f: f64 },
    Singular { iterations: usize },
}

struct Increment {
    state: State,
    record: IncrementRecord,
    pressure: Vec<f64>,
    max_solve_iterations: usize,
}

/// Per-candidate geometry.
struct Cand {
    node: usize,
    /// Neighbouring candidate nodes along the boundary.
    nbrs: Vec<usize>,
    k: f64,
    eqx: Option<usize>,
    eqy: Option<usize>,
    // value positions: (x,x) (x,y) (x,s) (y,y) (y,s) (s,x) (s,y)
    pos: [usize; 7],
}

/// The solver for one model: pattern and factorisation set up once per mesh.
pub struct Solver<'a> {
    model: &'a Model<'a>,
    params: Params,
    eq: Vec<Option<usize>>,
    eq_s: usize,
    pattern: Pattern,
    elem_pos: Vec<[usize; 64]>,
    cands: Vec<Cand>,
    nh: usize,
    f_scale: f64,
    /// d = ±1: the counter surface moves in d·x ([`Model::sliding_direction`]).
    direction: f64,
}

const NONE: usize = usize::MAX;

impl<'a> Solver<'a> {
    /// Set up equation numbers, the sparsity pattern and the symbolic LU.
    pub fn new(model: &'a Model<'a>, params: Params) -> Result<Self, FeError> {
        faer::set_global_parallelism(faer::Par::Seq);
        let mesh = model.mesh;
        let nn = mesh.nodes.len();
        if model.candidates.is_empty() {
            return Err(FeError::NoContactSet { set: "free".into() });
        }
        let direction = model.sliding_direction()?;
        if params.penalty_mpa_per_mm.is_nan() || params.penalty_mpa_per_mm <= 0.0 {
            return Err(FeError::Invalid {
                name: "penalty_mpa_per_mm".into(),
                value: params.penalty_mpa_per_mm.to_string(),
                reason: "must be > 0".into(),
            });
        }
        for (e, el) in mesh.elements.iter().enumerate() {
            if el.iter().any(|&n| n >= nn) || mesh.element_area(e) <= 0.0 {
                return Err(FeError::InvertedElement {
                    step: "setup".into(),
                    time_s: 0.0,
                    element: e,
                    det_f: mesh.element_area(e),
                    nodes: el.to_vec(),
                });
            }
        }
        let mut fixed = vec![false; 2 * nn];
        for &(n, d) in &model.supports {
            fixed[2 * n + d] = true;
        }
        let mut eq = vec![None; 2 * nn];
        let mut ne = 0;
        for (d, e) in eq.iter_mut().enumerate() {
            if !fixed[d] {
                *e = Some(ne);
                ne += 1;
            }
        }
        let eq_s = ne;
        let n = ne + 1;
        let mut pairs = Vec::new();
        for el in &mesh.elements {
            let dofs: Vec<Option<usize>> = el
                .iter()
                .flat_map(|&n| [eq[2 * n], eq[2 * n + 1]])
                .collect();
            for r in dofs.iter().flatten() {
                for c in dofs.iter().flatten() {
                    pairs.push((*r, *c));
                }
            }
        }
        for &c in &model.candidates {
            for d in 0..2 {
                if let Some(e) = eq[2 * c + d] {
                    pairs.push((e, eq_s));
                    pairs.push((eq_s, e));
                }
            }
            if let (Some(x), Some(y)) = (eq[2 * c], eq[2 * c + 1]) {
                pairs.push((x, y));
                pairs.push((y, x));
            }
        }
        let pattern = Pattern::new(n, pairs);
        let elem_pos = mesh
            .elements
            .iter()
            .map(|el| {
                let dofs: Vec<Option<usize>> = el
                    .iter()
                    .flat_map(|&n| [eq[2 * n], eq[2 * n + 1]])
                    .collect();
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
        // boundary edges between candidates
        let is_cand: Vec<bool> = {
            let mut v = vec![false; nn];
            for &c in &model.candidates {
                v[c] = true;
            }
            v
        };
        let mut edge_count = std::collections::HashMap::new();
        for el in &mesh.elements {
            for i in 0..4 {
                let (a, b) = (el[i], el[(i + 1) % 4]);
                *edge_count.entry((a.min(b), a.max(b))).or_insert(0) += 1;
            }
        }
        let mut nbrs: Vec<Vec<usize>> = vec![Vec::new(); nn];
        for (&(a, b), &cnt) in &edge_count {
            if cnt == 1 && is_cand[a] && is_cand[b] {
                nbrs[a].push(b);
                nbrs[b].push(a);
            }
        }
        let dist = |a: usize, b: usize| {
            let (p, q) = (mesh.nodes[a], mesh.nodes[b]);
            ((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2)).sqrt()
        };
        let cands = model
            .candidates
            .iter()
            .map(|&c| {
                let mut area: f64 = nbrs[c].iter().map(|&b| 0.5 * dist(c, b)).sum();
                if area <= 0.0 {
                    area = (mesh.area() / mesh.elements.len() as f64).sqrt();
                }
                let (eqx, eqy) = (eq[2 * c], eq[2 * c + 1]);
                let p = |r: Option<usize>, col: Option<usize>| match (r, col) {
                    (Some(r), Some(col)) => pattern.position(r, col),
                    _ => NONE,
                };
                let s = Some(eq_s);
                Cand {
                    node: c,
                    nbrs: nbrs[c].clone(),
                    k: params.penalty_mpa_per_mm * area,
                    eqx,
                    eqy,
                    pos: [
                        p(eqx, eqx),
                        p(eqx, eqy),
                        p(eqx, s),
                        p(eqy, eqy),
                        p(eqy, s),
                        p(s, eqx),
                        p(s, eqy),
                    ],
                }
            })
            .collect();
        let nh = model.material.history_len() * model.element.n_gauss();
        // Force scale: a modulus-free scale from the mesh size (N per mm per
        // MPa); multiplied by the current load in `tolerance`.
        let f_scale = (mesh.area() / mesh.elements.len() as f64).sqrt();
        Ok(Solver {
            model,
            params,
            eq,
            eq_s,
            pattern,
            elem_pos,
            cands,
            nh,
            f_scale,
            direction,
        })
    }

    /// Number of equations.
    pub fn n_equations(&self) -> usize {
        self.pattern.n
    }

    /// d = ±1: the counter surface moves in d·x, from the mesh's `leading`
    /// towards its `trailing` side ([`Model::sliding_direction`]).
    pub fn sliding_direction(&self) -> f64 {
        self.direction
    }

    /// Initial state: undeformed, relaxed, counter surface touching the lowest candidate.
    pub fn initial_state(&self) -> State {
        let mesh = self.model.mesh;
        let mut history = vec![0.0; self.nh * mesh.elements.len()];
        let hl = self.model.material.history_len();
        if hl > 0 {
            for h in history.chunks_mut(hl) {
                self.model.material.init_history(h);
            }
        }
        let ys = self
            .cands
            .iter()
            .map(|c| mesh.nodes[c.node][1])
            .fold(f64::INFINITY, f64::min);
        State {
            time_s: 0.0,
            u: vec![0.0; 2 * mesh.nodes.len()],
            ys,
            xs: 0.0,
            history,
            contact: self
                .cands
                .iter()
                .map(|c| NodeContactState {
                    s: mesh.nodes[c.node][0],
                    ..Default::default()
                })
                .collect(),
        }
    }

    /// Assemble residual and tangent. Returns the residual, the internal force
    /// (all dofs) and the trial history, or the first inverted element.
    /// Response of contact candidate `i`, now at `xy` (current configuration),
    /// to the counter surface at height `ys` and horizontal position `xs`, from
    /// the committed state `base` with the current augmented-Lagrangian
    /// multiplier `lambda_n`.
    #[allow(clippy::too_many_arguments)]
    fn contact_response(
        &self,
        i: usize,
        xy: [f64; 2],
        ys: f64,
        xs: f64,
        mu: f64,
        dt: f64,
        base: &State,
        lambda_n: f64,
    ) -> NodeResponse {
        let c = &self.cands[i];
        counter_surface(
            xy[1],
            ys,
            xy[0] - xs,
            &NodeContactState {
                lambda: lambda_n,
                ..base.contact[i]
            },
            c.k,
            mu,
            self.params.friction,
            dt,
        )
    }

    #[allow(clippy::too_many_arguments)]
    fn assemble(
        &self,
        u: &[f64],
        ys: f64,
        xs: f64,
        control: Control,
        mu: f64,
        dt: f64,
        base: &State,
        lambda: &[(f64, f64)],
        values: &mut [f64],
        res: &mut [f64],
        fint: &mut [f64],
        h_new: &mut [f64],
    ) -> Result<(), (usize, f64)> {
        let mesh = self.model.mesh;
        values.iter_mut().for_each(|v| *v = 0.0);
        res.iter_mut().for_each(|v| *v = 0.0);
        fint.iter_mut().for_each(|v| *v = 0.0);
        let mut x0 = [0.0; 8];
        let mut ue = [0.0; 8];
        let mut fe = [0.0; 8];
        let mut ke = [0.0; 64];
        let nh = self.nh;
        for (e, el) in mesh.elements.iter().enumerate() {
            for a in 0..4 {
                x0[2 * a] = mesh.nodes[el[a]][0];
                x0[2 * a + 1] = mesh.nodes[el[a]][1];
                ue[2 * a] = u[2 * el[a]];
                ue[2 * a + 1] = u[2 * el[a] + 1];
            }
            self.model
                .element
                .compute(
                    &x0,
                    &ue,
                    self.model.material,
                    dt,
                    &base.history[e * nh..(e + 1) * nh],
                    &mut h_new[e * nh..(e + 1) * nh],
                    &mut fe,
                    Some(&mut ke),
                )
                .map_err(|inv| (e, inv.det_f))?;
            for a in 0..4 {
                for d in 0..2 {
                    let dof = 2 * el[a] + d;
                    fint[dof] += fe[2 * a + d];
                    if let Some(q) = self.eq[dof] {
                        res[q] += fe[2 * a + d];
                    }
                }
            }
            let pos = &self.elem_pos[e];
            for i in 0..64 {
                if pos[i] != NONE {
                    values[pos[i]] += ke[i];
                }
            }
        }
        let s = self.eq_s;
        let mut fsum = 0.0;
        for (i, c) in self.cands.iter().enumerate() {
            let n = c.node;
            let x = mesh.nodes[n][0] + u[2 * n];
            let y = mesh.nodes[n][1] + u[2 * n + 1];
            let r = self.contact_response(i, [x, y], ys, xs, mu, dt, base, lambda[i].0);
            fsum += r.n;
            if let Some(ex) = c.eqx {
                res[ex] -= r.t;
                values[c.pos[0]] -= r.dt_dx;
                if c.pos[1] != NONE {
                    values[c.pos[1]] -= r.dt_dn * r.dn_dy;
                }
                values[c.pos[2]] += r.dt_dn * r.dn_dy;
            }
            if let Some(ey) = c.eqy {
                res[ey] -= r.n;
                values[c.pos[3]] -= r.dn_dy;
                values[c.pos[4]] += r.dn_dy;
                if let Some(y_m) = self.model.mount_y {
                    let (m, dm) = mount(y, y_m, lambda[i].1, c.k);
                    res[ey] += m;
                    values[c.pos[3]] += dm;
                }
            }
            if let Control::Force(_) = control {
                if c.pos[6] != NONE {
                    values[c.pos[6]] += r.dn_dy;
                }
                let pss = self.pattern.position(s, s);
                values[pss] -= r.dn_dy;
            }
        }
        match control {
            Control::Force(f) => res[s] = fsum - f,
            Control::Position(y) => {
                res[s] = ys - y;
                values[self.pattern.position(s, s)] += 1.0;
            }
        }
        Ok(())
    }

    /// Residual tolerance: relative to the larger of the applied load and the
    /// largest internal nodal force (which includes the support reactions).
    fn tolerance(&self, load: f64, fint: &[f64]) -> f64 {
        (self.params.tol_residual * load.abs().max(norm_inf(fint))).max(1e-10)
    }

    /// Solve one increment from the committed state `base` to time `t` (step time `tau`).
    #[allow(clippy::too_many_arguments)]
    fn increment(
        &self,
        base: &State,
        step_idx: usize,
        step: &Step,
        step_start: &State,
        f_start: f64,
        tau: f64,
        dt: f64,
        prev: Option<&(State, f64)>,
        newton_total: &mut usize,
    ) -> Result<Increment, Attempt> {
        let mesh = self.model.mesh;
        // Step motions are along the sliding direction (leading -> trailing).
        let xs = step_start.xs + self.direction * step.x_shift(tau);
        let mu = step.mu_at(tau);
        let frac = if step.duration_s > 0.0 {
            tau / step.duration_s
        } else {
            1.0
        };
        let control = match step.vertical {
            Vertical::Lift { lift_mm } => Control::Position(step_start.ys + lift_mm * frac),
            Vertical::ForceRamp { to_n } => Control::Force(f_start + (to_n - f_start) * frac),
            Vertical::Force { n } => Control::Force(n),
        };
        let load = match control {
            Control::Force(f) => f,
            Control::Position(_) => f_start.max(1e-3),
        };
        let mut u = base.u.clone();
        let mut ys = match control {
            Control::Position(y) => y,
            Control::Force(_) => base.ys,
        };
        let mut predicted = false;
        if let Some((p, dt_prev)) = prev.filter(|_| self.params.predictor) {
            if *dt_prev > 0.0 {
                let r = (dt / dt_prev).min(2.0);
                for (ui, pi) in u.iter_mut().zip(&p.u) {
                    *ui += r * (*ui - pi);
                }
                if let Control::Force(_) = control {
                    ys += r * (base.ys - p.ys);
                }
                predicted = true;
            }
        }
        let n = self.pattern.n;
        let mut values = vec![0.0; self.pattern.nnz()];
        let mut res = vec![0.0; n];
        let mut fint = vec![0.0; u.len()];
        let mut h_new = base.history.clone();
        // Warm start of the multipliers from the last converged increment; under
        // load control they are scaled by the change of the applied force, so
        // that a large load change (Step 2 unloads from the Step-1 reaction)
        // does not start from multipliers that pull the surface open.
        let scale = match control {
            Control::Force(f) => {
                let s: f64 = base.contact.iter().map(|c| c.lambda).sum();
                if s > 0.0 && f > 0.0 {
                    f / s
                } else {
                    1.0
                }
            }
            Control::Position(_) => 1.0,
        };
        let mut lambda: Vec<(f64, f64)> = base
            .contact
            .iter()
            .map(|c| (c.lambda * scale, c.lambda_mount))
            .collect();
        let mut iterations = 0;
        let mut max_solve_iterations = 0;
        let mut augmentations = 0;
        let mut trial_values = values.clone();
        let mut trial_res = res.clone();
        let mut trial_fint = fint.clone();
        let mut trial_h = h_new.clone();
        let max_pen;
        loop {
            augmentations += 1;
            // Newton
            let r0 = self.assemble(
                &u,
                ys,
                xs,
                control,
                mu,
                dt,
                base,
                &lambda,
                &mut values,
                &mut res,
                &mut fint,
                &mut h_new,
            );
            let r0 = match r0 {
                // A predictor that inverts an element falls back to the committed state.
                Err(_) if predicted => {
                    u.copy_from_slice(&base.u);
                    if let Control::Force(_) = control {
                        ys = base.ys;
                    }
                    self.assemble(
                        &u,
                        ys,
                        xs,
                        control,
                        mu,
                        dt,
                        base,
                        &lambda,
                        &mut values,
                        &mut res,
                        &mut fint,
                        &mut h_new,
                    )
                }
                r => r,
            };
            predicted = false;
            if let Err((element, det_f)) = r0 {
                return Err(Attempt::Inverted { element, det_f });
            }
            let mut rnorm = norm_inf(&res);
            if std::env::var_os("TREADWEAR_FE_TRACE").is_some() {
                let imax = (0..res.len())
                    .max_by(|&a, &b| res[a].abs().partial_cmp(&res[b].abs()).unwrap())
                    .unwrap();
                let dof = self.eq.iter().position(|e| *e == Some(imax));
                eprintln!("  t={:.6e} dt={dt:.3e} aug={augmentations} it=0 |R|={rnorm:.3e} at eq {imax} dof {dof:?} mu={mu}", base.time_s + dt);
            }
            let mut it = 0;
            while rnorm > self.tolerance(load, &fint) {
                if it >= self.params.max_newton {
                    *newton_total += iterations;
                    return Err(Attempt::Diverged {
                        residual: rnorm,
                        iterations,
                    });
                }
                it += 1;
                iterations += 1;
                let mut du: Vec<f64> = res.iter().map(|v| -v).collect();
                if self.pattern.solve(&values, &mut du).is_err() {
                    *newton_total += iterations;
                    return Err(Attempt::Singular { iterations });
                }
                // Backtracking line search on ‖R‖₂: the full step is taken unless it
                // raises the residual by more than `full_step_growth`; otherwise α
                // is halved until the residual decreases; if none does, the full Newton
                // step (active-set changes may raise the residual transiently).
                let r2 = norm2(&res);
                let mut alpha = 1.0;
                let mut accepted = false;
                let mut last_inv = None;
                let n_ls = self.params.line_search;
                for ls in 0..=n_ls + 1 {
                    let fallback = ls == n_ls + 1;
                    if fallback {
                        alpha = 1.0;
                    }
                    let mut ut = u.clone();
                    for (d, e) in self.eq.iter().enumerate() {
                        if let Some(q) = e {
                            ut[d] += alpha * du[*q];
                        }
                    }
                    let yt = ys + alpha * du[self.eq_s];
                    match self.assemble(
                        &ut,
                        yt,
                        xs,
                        control,
                        mu,
                        dt,
                        base,
                        &lambda,
                        &mut trial_values,
                        &mut trial_res,
                        &mut trial_fint,
                        &mut trial_h,
                    ) {
                        Ok(()) => {
                            let r2t = norm2(&trial_res);
                            if (r2t
                                < r2 * if ls == 0 {
                                    self.params.full_step_growth
                                } else {
                                    1.0
                                }
                                || n_ls == 0
                                || fallback)
                                && r2t.is_finite()
                            {
                                u = ut;
                                ys = yt;
                                std::mem::swap(&mut values, &mut trial_values);
                                std::mem::swap(&mut res, &mut trial_res);
                                std::mem::swap(&mut fint, &mut trial_fint);
                                std::mem::swap(&mut h_new, &mut trial_h);
                                accepted = true;
                                break;
                            }
                        }
                        Err(e) => last_inv = Some(e),
                    }
                    if n_ls == 0 {
                        break;
                    }
                    alpha *= 0.5;
                }
                if !accepted {
                    *newton_total += iterations;
                    if let Some((element, det_f)) = last_inv {
                        return Err(Attempt::Inverted { element, det_f });
                    }
                    return Err(Attempt::Diverged {
                        residual: rnorm,
                        iterations,
                    });
                }
                let rn = norm_inf(&res);
                // Round-off floor: a correction below 1e-12 of the element size
                // with a residual near the tolerance is converged.
                if alpha == 1.0
                    && norm_inf(&du) < 1e-12 * self.f_scale
                    && rn < 1e3 * self.tolerance(load, &fint)
                {
                    break;
                }
                if !rn.is_finite() {
                    *newton_total += iterations;
                    return Err(Attempt::Diverged {
                        residual: rn,
                        iterations,
                    });
                }
                rnorm = rn;
                if std::env::var_os("TREADWEAR_FE_TRACE").is_some() {
                    eprintln!("  t={:.6e} dt={dt:.3e} aug={augmentations} it={it} alpha={alpha} |R|={rn:.3e} tol={:.3e} ys={ys:.6}", base.time_s + dt, self.tolerance(load, &fint));
                }
            }
            max_solve_iterations = max_solve_iterations.max(it);
            // Uzawa check
            let mut pen: f64 = 0.0;
            let mut new_lambda = lambda.clone();
            for (i, c) in self.cands.iter().enumerate() {
                let nd = c.node;
                let y = mesh.nodes[nd][1] + u[2 * nd + 1];
                // KKT residual of the augmented Lagrangian: |Λ_new − Λ| / k is
                // the penetration of a pressed node and the opening of a node
                // that still carries multiplier force.
                let nforce = (lambda[i].0 - c.k * (y - ys)).max(0.0);
                pen = pen.max((nforce - lambda[i].0).abs() / c.k);
                new_lambda[i].0 = nforce;
                if let Some(ym) = self.model.mount_y {
                    let (m, _) = mount(y, ym, lambda[i].1, c.k);
                    pen = pen.max((m - lambda[i].1).abs() / c.k);
                    new_lambda[i].1 = m;
                }
            }
            if pen <= self.params.gap_tol_mm {
                max_pen = pen;
                break;
            }
            if augmentations >= self.params.max_augmentations {
                *newton_total += iterations;
                return Err(Attempt::Diverged {
                    residual: pen,
                    iterations,
                });
            }
            lambda = new_lambda;
        }
        *newton_total += iterations;
        // Build the committed state and the record.
        let mut contact = base.contact.clone();
        let mut recs = Vec::with_capacity(self.cands.len());
        let mut forces = Vec::with_capacity(self.cands.len());
        for (i, c) in self.cands.iter().enumerate() {
            let nd = c.node;
            let x = mesh.nodes[nd][0] + u[2 * nd];
            let y = mesh.nodes[nd][1] + u[2 * nd + 1];
            let r = self.contact_response(i, [x, y], ys, xs, mu, dt, base, lambda[i].0);
            let m = self
                .model
                .mount_y
                .map(|ym| mount(y, ym, lambda[i].1, c.k).0)
                .unwrap_or(0.0);
            contact[i] = NodeContactState {
                lambda: r.n,
                lambda_mount: m,
                g_el: if r.n > 0.0 { r.g_el } else { 0.0 },
                s: x - xs,
            };
            forces.push((r, m, x, y));
        }
        let mut ft = 0.0;
        let mut fn_ = 0.0;
        let mut fm = 0.0;
        let mut pressure = vec![0.0; mesh.nodes.len()];
        let active: Vec<bool> = forces.iter().map(|f| f.0.n > 0.0).collect();
        let index_of: std::collections::HashMap<usize, usize> = self
            .cands
            .iter()
            .enumerate()
            .map(|(i, c)| (c.node, i))
            .collect();
        for (i, c) in self.cands.iter().enumerate() {
            let (r, m, x, y) = forces[i];
            let mut aref = 0.0;
            let mut acur = 0.0;
            let mut any = false;
            for pass in 0..2 {
                for &b in &c.nbrs {
                    let j = index_of[&b];
                    if pass == 1 || (active[i] && active[j]) {
                        let (p, q) = (mesh.nodes[c.node], mesh.nodes[b]);
                        aref += 0.5 * ((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2)).sqrt();
                        let (_, _, xb, yb) = forces[j];
                        acur += 0.5 * ((x - xb).powi(2) + (y - yb).powi(2)).sqrt();
                        any = true;
                    }
                }
                if any {
                    break;
                }
            }
            let press = if acur > 0.0 { r.n / acur } else { 0.0 };
            pressure[c.node] = press;
            // F_T: friction on the block along the surface's motion (d·x).
            ft += self.direction * r.t;
            fn_ += r.n;
            fm += m;
            recs.push(ContactNodeRecord {
                node: c.node,
                x_mm: x,
                y_mm: y,
                area_ref_mm: aref,
                area_cur_mm: acur,
                normal_force_n: r.n,
                pressure_mpa: press,
                tangential_force_n: r.t,
                traction_mpa: if acur > 0.0 { r.t / acur } else { 0.0 },
                slip_increment_mm: r.dg,
                gap_mm: r.gap,
                mount_force_n: m,
            });
        }
        let mut reaction = [0.0; 2];
        for &(nd, d) in &self.model.supports {
            reaction[d] += fint[2 * nd + d];
        }
        let state = State {
            time_s: base.time_s + dt,
            u,
            ys,
            xs,
            history: h_new,
            contact,
        };
        let record = IncrementRecord {
            step: step_idx,
            time_s: state.time_s,
            dt_s: dt,
            xs_mm: xs,
            ys_mm: ys,
            mu,
            normal_force_n: fn_,
            tangential_force_n: ft,
            effective_mu: if fn_ > 0.0 { ft / fn_ } else { 0.0 },
            reaction_n: reaction,
            mount_force_n: fm,
            newton_iterations: iterations,
            augmentations,
            max_penetration_mm: max_pen,
            nodes: recs,
        };
        Ok(Increment {
            state,
            record,
            pressure,
            max_solve_iterations,
        })
    }

    /// Bottom node nearest to the centre of the bottom face (or of the candidates).
    pub fn centre_node(&self) -> usize {
        let mesh = self.model.mesh;
        let set: Vec<usize> = match mesh.node_set("bottom") {
            Some(b) if !b.is_empty() => b.to_vec(),
            _ => self.cands.iter().map(|c| c.node).collect(),
        };
        let xmin = set
            .iter()
            .map(|&n| mesh.nodes[n][0])
            .fold(f64::INFINITY, f64::min);
        let xmax = set
            .iter()
            .map(|&n| mesh.nodes[n][0])
            .fold(f64::NEG_INFINITY, f64::max);
        let xc = 0.5 * (xmin + xmax);
        *set.iter()
            .min_by(|&&a, &&b| {
                (mesh.nodes[a][0] - xc)
                    .abs()
                    .partial_cmp(&(mesh.nodes[b][0] - xc).abs())
                    .unwrap()
            })
            .unwrap()
    }

    /// Run the steps from `state`; progress is reported through `progress`
    /// (step name, time) after every converged increment.
    pub fn run(
        &self,
        steps: &[Step],
        mut state: State,
        progress: &mut dyn FnMut(&str, f64),
    ) -> Simulation {
        let centre = self.centre_node();
        let mut history = ContactHistory {
            step_names: steps.iter().map(|s| s.name.clone()).collect(),
            increments: Vec::new(),
        };
        let mut frames = Vec::new();
        let mut summaries = Vec::new();
        let mut f_current = 0.0;
        let mut last_pressure = vec![0.0; self.model.mesh.nodes.len()];
        let mut failure = None;
        if self.params.keep_frames {
            frames.push(Frame {
                time_s: state.time_s,
                step: 0,
                u: state.u.clone(),
                pressure: last_pressure.clone(),
                surface: [state.xs, state.ys],
            });
        }
        'steps: for (si, step) in steps.iter().enumerate() {
            let t0 = Instant::now();
            let start = state.clone();
            let f_start = f_current;
            let mut tau = 0.0;
            let mut dt = (step.first_increment * step.duration_s).max(0.0);
            let dt_min = self.params.min_increment * step.duration_s;
            let dt_max = self.params.max_increment * step.duration_s;
            let mut increments = 0;
            let mut newton = 0;
            let mut ft_end = history
                .increments
                .last()
                .map(|r| r.tangential_force_n)
                .unwrap_or(0.0);
            let mut completed = step.duration_s <= 0.0;
            let mut prev: Option<(State, f64)> = None;
            while step.duration_s > 0.0 && tau < step.duration_s * (1.0 - 1e-12) {
                dt = dt.min(step.duration_s - tau).min(dt_max);
                if step.duration_s - tau - dt < 1e-9 * step.duration_s {
                    dt = step.duration_s - tau;
                }
                match self.increment(
                    &state,
                    si,
                    step,
                    &start,
                    f_start,
                    tau + dt,
                    dt,
                    prev.as_ref(),
                    &mut newton,
                ) {
                    Ok(inc) => {
                        tau += dt;
                        increments += 1;
                        let easy = inc.max_solve_iterations <= self.params.easy_iterations;
                        f_current = inc.record.normal_force_n;
                        ft_end = inc.record.tangential_force_n;
                        prev = Some((std::mem::replace(&mut state, inc.state), dt));
                        last_pressure = inc.pressure;
                        if self.params.keep_frames {
                            frames.push(Frame {
                                time_s: state.time_s,
                                step: si,
                                u: state.u.clone(),
                                pressure: last_pressure.clone(),
                                surface: [state.xs, state.ys],
                            });
                        }
                        history.increments.push(inc.record);
                        progress(&step.name, state.time_s);
                        if easy {
                            dt *= self.params.growth;
                        }
                    }
                    Err(a) => {
                        dt *= self.params.cutback;
                        if dt < dt_min {
                            let time_s = state.time_s;
                            failure = Some(match a {
                                Attempt::Inverted { element, det_f, .. } => FeError::InvertedElement {
                                    step: step.name.clone(),
                                    time_s,
                                    element,
                                    det_f,
                                    nodes: self.model.mesh.elements[element].to_vec(),
                                },
                                Attempt::Diverged { residual, iterations } => FeError::Diverged {
                                    step: step.name.clone(),
                                    time_s,
                                    dt_s: dt / self.params.cutback,
                                    residual,
                                    iterations,
                                    detail: String::new(),
                                },
                                Attempt::Singular { iterations } => FeError::Diverged {
                                    step: step.name.clone(),
                                    time_s,
                                    dt_s: dt / self.params.cutback,
                                    residual: f64::NAN,
                                    iterations,
                                    detail: "; singular tangent: the counter surface has no active contact node or the block is unsupported".into(),
                                },
                            });
                            summaries.push(self.summary(
                                step,
                                &state,
                                increments,
                                newton,
                                f_current,
                                ft_end,
                                centre,
                                &last_pressure,
                                t0,
                                false,
                            ));
                            break 'steps;
                        }
                    }
                }
            }
            if tau >= step.duration_s * (1.0 - 1e-12) {
                completed = true;
            }
            summaries.push(self.summary(
                step,
                &state,
                increments,
                newton,
                f_current,
                ft_end,
                centre,
                &last_pressure,
                t0,
                completed,
            ));
        }
        Simulation {
            steps: summaries,
            history,
            frames,
            state,
            failure,
            centre_node: centre,
            sliding_direction: self.direction,
        }
    }

    #[allow(clippy::too_many_arguments)]
    fn summary(
        &self,
        step: &Step,
        state: &State,
        increments: usize,
        newton: usize,
        fnorm: f64,
        ft: f64,
        centre: usize,
        pressure: &[f64],
        t0: Instant,
        completed: bool,
    ) -> StepSummary {
        StepSummary {
            name: step.name.clone(),
            end_time_s: state.time_s,
            increments,
            newton_iterations: newton,
            normal_force_n: fnorm,
            tangential_force_n: ft,
            compression_mm: state.u[2 * centre + 1],
            center_pressure_mpa: pressure[centre],
            wall_s: t0.elapsed().as_secs_f64(),
            completed,
        }
    }
}

#[derive(Debug, Clone, Copy)]
enum Control {
    Force(f64),
    Position(f64),
}

fn norm_inf(v: &[f64]) -> f64 {
    v.iter().fold(
        0.0f64,
        |a, x| if x.is_nan() { f64::NAN } else { a.max(x.abs()) },
    )
}

fn norm2(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}
