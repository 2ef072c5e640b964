//! The multi-run wear test (Section 2.4, 3.3.2): `runs` repetitions of the
//! five steps of Table 4 on the current block, the block losing material
//! each run and its mesh moving with it.
//!
//! * Every run starts from an unloaded, relaxed block (zero displacement,
//!   zero Maxwell history, no contact) on the worn reference geometry: the
//!   paper lets the block cool to ambient between runs, and the pause is
//!   long against the longest relaxation time that matters at these
//!   frequencies. The mesh topology never changes, so one
//!   [`crate::fe::Topology`] (pattern, symbolic factorisation) serves all
//!   runs.
//! * **Which steps wear.** Only the sand-paper step (Table 4, step 5): the
//!   aluminium run-up (steps 3-4) is the rig's smooth sheet, whose abrasion
//!   the paper neglects, and steps 1-2 do not slide. The frictional energy
//!   of a node (Eq. 47) over that step, spread evenly over its duration,
//!   is the nodal power of Eq. 49.
//! * **Post-processing re-meshing** ([`Algorithm::PostProcessing`], Section
//!   2.4.1): after the run, wear volume per node `V_i` from the law
//!   ([`WearLaw::volume_per_width`]), the contact nodes moved against the
//!   averaged current normal of the end of the run (Eq. 51) with the
//!   abrasion-factor iteration (the element-level area matches Σ V_i), free
//!   boundary and inner nodes following ([`Remesher`], Eq. 52-56), the mesh
//!   checked.
//! * **Adaptive meshing** ([`Algorithm::Adaptive`], Section 2.4.2): inside
//!   the run, after every `update_every`-th converged increment of the
//!   sand-paper step, the wear volume of those increments (Eq. 57-58, the
//!   increment's own frictional power) moves the reference configuration
//!   through the solver's observer ([`crate::fe::Action::MoveReference`]).
//!   Every element keeps its Gauss-point history and every contact node
//!   its friction state across a move: the history is carried as if the
//!   material points had not moved against the mesh, which neglects the
//!   convection of the internal variables over a move (a move is a few µm
//!   against element sizes of ~1 mm), as the commercial code's adaptive
//!   meshing does without re-mapping. Wear left over at the end of the
//!   step is applied after the run.
//!
//! * **Steady-state extrapolation** (`steady`, post-processing only, off
//!   by default; [`super::steady`]): once the nodal frictional power
//!   (Eq. 49) of the sand-paper step has converged over a window, the run
//!   stops there and the rest of the step's energy (Eq. 47) is the steady
//!   power times the remaining time.
//!
//! The stage keeps no clock: the caller times the runs through `on_run`.

use super::error::RemeshError;
use super::law::WearLaw;
use super::remesh::{NodalWear, RemeshParams, Remesher};
use super::steady::{SteadyPower, SteadyWindow};
use crate::fe::{
    Action, FeError, IncrementRecord, Model, Observer, Params, Solver, State, Step, Topology,
};
use crate::material::Material;
use crate::mesh::{quad_quality, QuadMesh};
use crate::polygon::signed_area;
use serde::Serialize;
use std::sync::Arc;

/// Where the wear is applied.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case", tag = "kind")]
pub enum Algorithm {
    /// After each whole run (Section 2.4.1).
    PostProcessing,
    /// Inside the run, after every `update_every` converged increments of
    /// the sand-paper step (Section 2.4.2).
    Adaptive {
        /// Increments between mesh updates (>= 1).
        update_every: usize,
    },
}

/// One wear test.
#[derive(Debug, Clone)]
pub struct WearTest {
    /// The five steps of one run (Table 4).
    pub steps: Vec<Step>,
    /// Index of the step that wears (the sand-paper step).
    pub wear_step: usize,
    /// Number of runs (>= 1).
    pub runs: usize,
    /// Wear law.
    pub law: WearLaw,
    /// Factor on k_w of each run (run i uses `run_factors[i - 1]`; empty:
    /// 1 for every run): the run-history extensions of the law
    /// ([`super::extension::history_run_factors`]).
    pub run_factors: Vec<f64>,
    /// Re-meshing or adaptive meshing.
    pub algorithm: Algorithm,
    /// Rubber density (g/mm³).
    pub density_g_per_mm3: f64,
    /// Solver parameters.
    pub solver: Params,
    /// Re-meshing parameters.
    pub remesh: RemeshParams,
    /// Post-processing: the run's wear is applied in this many equal moves
    /// (each with its normals and abrasion iteration; module doc).
    pub pp_substeps: usize,
    /// Length (mm) over which the nodal wear volumes are spread along the
    /// worn boundary before a move ([`spread_volumes`]); 0 applies them
    /// node by node as the paper does.
    pub spread_mm: f64,
    /// Post-processing: stop the sand-paper step once its nodal power is
    /// steady and integrate the rest from the steady power (Eq. 47-49,
    /// [`super::steady`]); `None` simulates the whole step.
    pub steady: Option<SteadyWindow>,
}

/// Nodal figures of one run (the data of Fig. 18).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct NodalWearRecord {
    /// Node id.
    pub node: usize,
    /// Reference x at the start of the run (mm).
    pub x_mm: f64,
    /// Reference y at the start of the run (mm).
    pub y_mm: f64,
    /// Fixed reference tributary length A0 (mm, Eq. 50).
    pub a0_mm: f64,
    /// Frictional power over the sand-paper step, per unit width
    /// (N mm/s per mm, Eq. 49).
    pub frictional_power: f64,
    /// Wear depth of this run (mm): V_i / A0_i.
    pub wear_depth_mm: f64,
    /// Contact pressure at the end of the sand-paper step (MPa; Fig. 18).
    pub contact_pressure_mpa: f64,
}

/// Figures of one run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RunRecord {
    /// Run number, 1-based.
    pub run: usize,
    /// Σ nodal wear volume of the run, whole block (mm³).
    pub wear_volume_mm3: f64,
    /// Area the mesh outline lost in the run (mm², per the 2D section).
    pub mesh_area_loss_mm2: f64,
    /// Mass loss of the run (mg): volume x ρ.
    pub mass_loss_mg: f64,
    /// Mass loss since the start of the test (mg).
    pub cumulative_mass_loss_mg: f64,
    /// Frictional energy of the sand-paper step, whole block (N mm).
    pub frictional_energy_n_mm: f64,
    /// Largest wear depth of the run (mm).
    pub max_wear_depth_mm: f64,
    /// Lowest element scaled Jacobian after the run's re-meshing.
    pub min_scaled_jacobian: f64,
    /// Converged increments of the run.
    pub increments: usize,
    /// Newton iterations of the run.
    pub newton_iterations: usize,
    /// Mesh updates of the run (1 for post-processing).
    pub mesh_updates: usize,
    /// With [`WearTest::steady`]: the time into the sand-paper step (s)
    /// from which its frictional energy was extrapolated from the steady
    /// nodal power instead of simulated; `None` if the whole step was
    /// simulated.
    pub extrapolated_from_s: Option<f64>,
    /// Per contact candidate.
    #[serde(skip)]
    pub nodes: Vec<NodalWearRecord>,
}

/// Why a wear test stopped early.
#[derive(Debug, Clone, thiserror::Error)]
pub enum WearError {
    /// The FE run failed.
    #[error("run {run}: {source}")]
    Fe {
        /// Run number (1-based).
        run: usize,
        /// The solver's error.
        source: FeError,
    },
    /// The wear would invert or distort the mesh (or another re-meshing error).
    #[error("run {run}: re-meshing: {source}")]
    Remesh {
        /// Run number (1-based).
        run: usize,
        /// The re-meshing error.
        source: RemeshError,
    },
    /// Invalid test definition.
    #[error("wear test: {0}")]
    Invalid(String),
}

/// The end of a wear test.
#[derive(Debug, Clone)]
pub struct WearOutcome {
    /// Completed runs.
    pub runs: Vec<RunRecord>,
    /// The mesh after the last completed run.
    pub mesh: QuadMesh,
    /// Why it stopped early, if it did (the runs before are kept).
    pub failure: Option<WearError>,
}

/// Run `test` on `mesh`; `on_run` sees every completed run with the mesh
/// after it.
pub fn run_wear_test(
    mesh: &QuadMesh,
    material: &dyn Material,
    test: &WearTest,
    on_run: &mut dyn FnMut(&RunRecord, &QuadMesh),
) -> Result<WearOutcome, WearError> {
    if test.runs == 0 {
        return Err(WearError::Invalid("runs must be >= 1".into()));
    }
    if test.wear_step >= test.steps.len() {
        return Err(WearError::Invalid(format!(
            "wear step {} is not one of the {} steps",
            test.wear_step,
            test.steps.len()
        )));
    }
    if let Algorithm::Adaptive { update_every: 0 } = test.algorithm {
        return Err(WearError::Invalid("update_every must be >= 1".into()));
    }
    if let Some(w) = &test.steady {
        if !matches!(test.algorithm, Algorithm::PostProcessing) {
            return Err(WearError::Invalid(
                "steady-state extrapolation is an option of post-processing re-meshing only (adaptive meshing moves the mesh inside the step: simulate the whole step)".into(),
            ));
        }
        w.check(&test.steps[test.wear_step])
            .map_err(WearError::Invalid)?;
    }
    if !(test.density_g_per_mm3 > 0.0 && test.density_g_per_mm3.is_finite()) {
        return Err(WearError::Invalid(format!(
            "density {} g/mm^3 must be finite and > 0",
            test.density_g_per_mm3
        )));
    }
    if !test.run_factors.is_empty()
        && (test.run_factors.len() != test.runs
            || test
                .run_factors
                .iter()
                .any(|f| !(f.is_finite() && *f > 0.0)))
    {
        return Err(WearError::Invalid(format!(
            "run factors: {} given for {} runs; each must be finite and > 0",
            test.run_factors.len(),
            test.runs
        )));
    }
    let fe = |source| WearError::Fe { run: 1, source };
    let model0 = Model::block(mesh, material).map_err(fe)?;
    let candidates = model0.candidates.clone();
    let remesher = Remesher::new(mesh, &candidates, test.remesh)
        .map_err(|source| WearError::Remesh { run: 1, source })?;
    let topology = Arc::new(
        Topology::new(
            &mesh.elements,
            mesh.nodes.len(),
            &model0.supports,
            &candidates,
        )
        .map_err(fe)?,
    );
    drop(model0);
    let mut current = mesh.clone();
    let mut runs = Vec::new();
    let mut cumulative = 0.0;
    for run in 1..=test.runs {
        let scaled;
        let this = match test.run_factors.get(run - 1) {
            Some(&f) if f != 1.0 => {
                scaled = WearTest {
                    law: WearLaw {
                        k_w: test.law.k_w * f,
                        ..test.law
                    },
                    ..test.clone()
                };
                &scaled
            }
            _ => test,
        };
        match one_run(
            &current,
            material,
            this,
            &remesher,
            &topology,
            &candidates,
            run,
        ) {
            Ok((mut record, moved)) => {
                cumulative += record.mass_loss_mg;
                record.cumulative_mass_loss_mg = cumulative;
                current.nodes = moved;
                on_run(&record, &current);
                runs.push(record);
            }
            Err(e) => {
                return Ok(WearOutcome {
                    runs,
                    mesh: current,
                    failure: Some(e),
                })
            }
        }
    }
    Ok(WearOutcome {
        runs,
        mesh: current,
        failure: None,
    })
}

/// Area of the mesh outline (mm²): the sum of the element areas.
fn mesh_area(mesh: &QuadMesh, nodes: &[[f64; 2]]) -> f64 {
    mesh.elements
        .iter()
        .map(|el| {
            let p: Vec<[f64; 2]> = el.iter().map(|&n| nodes[n]).collect();
            signed_area(&p)
        })
        .sum()
}

/// Move the mesh by the nodal wear volumes `v` (per unit width) so that the
/// area the outline loses equals `Σ v` (to 1e-10 relative): the move of
/// [`Remesher::apply`] is scaled by one global factor, updated by the
/// ratio of nodal to lost area until they agree. The remesher's per-node
/// abrasion factors (if enabled) shape the distribution; the global factor
/// closes the balance, which the bounded per-node factors cannot always do
/// at a worn corner.
fn move_matching(
    remesher: &Remesher,
    x_ref: &[[f64; 2]],
    x_cur: &[[f64; 2]],
    v: &[f64],
) -> Result<super::Moved, RemeshError> {
    let total: f64 = v.iter().sum();
    let mut scale = 1.0;
    let mut scaled = v.to_vec();
    let mut moved = remesher.apply(x_ref, x_cur, NodalWear::Volume(&scaled))?;
    for _ in 0..30 {
        if total <= 0.0 || moved.area_lost_mm2 <= 0.0 {
            break;
        }
        let ratio = total / moved.area_lost_mm2;
        if (ratio - 1.0).abs() <= 1e-11 {
            break;
        }
        scale *= ratio;
        for (s, x) in scaled.iter_mut().zip(v) {
            *s = x * scale;
        }
        moved = remesher.apply(x_ref, x_cur, NodalWear::Volume(&scaled))?;
    }
    Ok(moved)
}

/// Spread the nodal wear volumes `v` (per worn node, in the remesher's
/// order) along the worn boundary with a Gaussian kernel of width `ell`
/// (mm, arc length in the positions `x`, cut at 3 `ell`): node j gives its
/// volume to the nodes i around it in proportion to `A0_i K(s_i − s_j)`,
/// so `Σ V` is kept exactly. Why: the frictional power of the node at the
/// contact edge is a discretisation peak (it grows without bound as the
/// mesh is refined; docs/fe.md), and moving that one node by its own wear
/// run after run flattens the corner element until the mesh check stops
/// the test; spread over a fixed length in mm the wear profile is the same
/// on every mesh finer than that length.
pub fn spread_volumes(
    remesher: &Remesher,
    x: &[[f64; 2]],
    a0: &[f64],
    v: &[f64],
    ell: f64,
) -> Vec<f64> {
    if ell <= 0.0 {
        return v.to_vec();
    }
    let worn = remesher.worn();
    // Arc length along the boundary loop, of every worn node.
    let boundary = remesher.boundary();
    let nb = boundary.len();
    // Start the loop at a non-worn node so that the worn chain is not cut.
    let start = (0..nb)
        .find(|&k| !remesher.is_worn(boundary[k]))
        .unwrap_or(0);
    let mut s_of = std::collections::HashMap::new();
    let mut s = 0.0;
    for i in 0..nb {
        let (a, b) = (boundary[(start + i) % nb], boundary[(start + i + 1) % nb]);
        s_of.insert(a, s);
        s += ((x[b][0] - x[a][0]).powi(2) + (x[b][1] - x[a][1]).powi(2)).sqrt();
    }
    let pos: Vec<f64> = worn.iter().map(|n| s_of[n]).collect();
    let kernel = |d: f64| {
        let r = d / ell;
        if r.abs() > 3.0 {
            0.0
        } else {
            (-0.5 * r * r).exp()
        }
    };
    let mut out = vec![0.0; v.len()];
    for (j, &vj) in v.iter().enumerate() {
        if vj <= 0.0 {
            continue;
        }
        let norm: f64 = (0..v.len()).map(|i| a0[i] * kernel(pos[i] - pos[j])).sum();
        if norm <= 0.0 {
            out[j] += vj;
            continue;
        }
        for i in 0..v.len() {
            out[i] += vj * a0[i] * kernel(pos[i] - pos[j]) / norm;
        }
    }
    out
}

/// Nodal wear of the adaptive algorithm inside one run.
struct AdaptiveWear<'r> {
    remesher: &'r Remesher,
    law: &'r WearLaw,
    wear_step: usize,
    update_every: usize,
    /// Reference coordinates now (moved by every update).
    x_ref: Vec<[f64; 2]>,
    a0: Vec<f64>,
    /// |F_T,i| of the previous increment, per candidate.
    previous_force: Vec<f64>,
    /// Frictional energy of the wear step per candidate (N mm per mm).
    energy: Vec<f64>,
    /// Wear volume per width not yet applied, per worn node (mm²).
    pending: Vec<f64>,
    /// Wear volume per width applied, per worn node (mm²).
    applied: Vec<f64>,
    since_update: usize,
    updates: usize,
    error: Option<RemeshError>,
    spread_mm: f64,
}

impl AdaptiveWear<'_> {
    fn current(&self, state: &State) -> Vec<[f64; 2]> {
        self.x_ref
            .iter()
            .enumerate()
            .map(|(n, x)| [x[0] + state.u[2 * n], x[1] + state.u[2 * n + 1]])
            .collect()
    }

    /// Move the reference by the pending wear; returns the node deltas.
    fn flush(&mut self, x_cur: &[[f64; 2]]) -> Result<Vec<[f64; 2]>, RemeshError> {
        self.pending = spread_volumes(
            self.remesher,
            &self.x_ref,
            &self.a0,
            &self.pending,
            self.spread_mm,
        );
        let moved = move_matching(self.remesher, &self.x_ref, x_cur, &self.pending)?;
        let delta = moved
            .nodes
            .iter()
            .zip(&self.x_ref)
            .map(|(a, b)| [a[0] - b[0], a[1] - b[1]])
            .collect();
        for (a, p) in self.applied.iter_mut().zip(self.pending.iter_mut()) {
            *a += *p;
            *p = 0.0;
        }
        self.x_ref = moved.nodes;
        self.updates += 1;
        self.since_update = 0;
        Ok(delta)
    }
}

impl Observer for AdaptiveWear<'_> {
    fn on_converged(&mut self, record: &IncrementRecord, state: &State) -> Action {
        let wearing = record.step == self.wear_step;
        for (k, n) in record.nodes.iter().enumerate() {
            let f = n.tangential_force_n.abs();
            if wearing {
                let d = 0.5 * (self.previous_force[k] + f) * n.slip_increment_mm.abs();
                self.energy[k] += d;
                if d > 0.0 && record.dt_s > 0.0 {
                    self.pending[k] += self.law.volume_per_width(d, self.a0[k], record.dt_s);
                }
            }
            self.previous_force[k] = f;
        }
        if !wearing {
            return Action::Continue;
        }
        self.since_update += 1;
        if self.since_update < self.update_every {
            return Action::Continue;
        }
        let x_cur = self.current(state);
        match self.flush(&x_cur) {
            Ok(delta) => Action::MoveReference(delta),
            Err(e) => {
                self.error = Some(e);
                Action::Stop
            }
        }
    }
}

/// Forwards to `inner` and keeps, per contact candidate, the contact
/// pressure of the last converged increment of step `step` (Fig. 18).
struct WithPressure<'o, O: Observer> {
    inner: &'o mut O,
    step: usize,
    pressure: Vec<f64>,
}

impl<O: Observer> Observer for WithPressure<'_, O> {
    fn on_converged(&mut self, record: &IncrementRecord, state: &State) -> Action {
        if record.step == self.step {
            self.pressure.clear();
            self.pressure
                .extend(record.nodes.iter().map(|n| n.pressure_mpa.max(0.0)));
        }
        self.inner.on_converged(record, state)
    }
}

/// One run on `mesh`; returns its record (cumulative mass not yet set) and
/// the moved node coordinates.
fn one_run(
    mesh: &QuadMesh,
    material: &dyn Material,
    test: &WearTest,
    remesher: &Remesher,
    topology: &Arc<Topology>,
    candidates: &[usize],
    run: usize,
) -> Result<(RunRecord, Vec<[f64; 2]>), WearError> {
    let fe = |source| WearError::Fe { run, source };
    let remesh_err = |source| WearError::Remesh { run, source };
    let model = Model::block(mesh, material).map_err(fe)?;
    let solver =
        Solver::with_topology(&model, test.solver.clone(), topology.clone()).map_err(fe)?;
    // The remesher was built on the candidate list, so its worn nodes, the
    // records' contact nodes and every per-node vector here share one order.
    let worn = remesher.worn();
    debug_assert_eq!(worn, candidates);
    let a0 = crate::wear::remesh::tributary_lengths(mesh, &mesh.nodes, worn);
    let t_wear = test.steps[test.wear_step].duration_s;
    let area_before = mesh_area(mesh, &mesh.nodes);
    let mut extrapolated_from_s = None;
    let pressure: Vec<f64>;
    let (outcome, energy, volume, moved, updates) = match test.algorithm {
        Algorithm::PostProcessing => {
            let (out, d) = match test.steady {
                None => {
                    let mut energy = super::FrictionalEnergy::for_steps(&[test.wear_step]);
                    let mut obs = WithPressure {
                        inner: &mut energy,
                        step: test.wear_step,
                        pressure: Vec::new(),
                    };
                    let out = solver.drive(&test.steps, solver.initial_state(), None, &mut obs);
                    pressure = obs.pressure;
                    let d: Vec<f64> = energy.per_node().into_iter().map(|(_, di)| di).collect();
                    (out, d)
                }
                Some(window) => {
                    let step = &test.steps[test.wear_step];
                    let mut watch = SteadyPower::new(window, test.wear_step, step);
                    let mut obs = WithPressure {
                        inner: &mut watch,
                        step: test.wear_step,
                        pressure: Vec::new(),
                    };
                    let out = solver.drive(&test.steps, solver.initial_state(), None, &mut obs);
                    pressure = obs.pressure;
                    // The only stop is the watcher's, in the wear step (the
                    // last one): the state at the stop is the run's end.
                    extrapolated_from_s = watch.steady().map(|s| s.from_s);
                    (out, watch.energies())
                }
            };
            if let Some(e) = out.failure.clone() {
                return Err(fe(e));
            }
            let v: Vec<f64> = d
                .iter()
                .zip(&a0)
                .map(|(&di, &a)| test.law.volume_per_width(di, a, t_wear))
                .collect();
            let x_cur: Vec<[f64; 2]> = mesh
                .nodes
                .iter()
                .enumerate()
                .map(|(n, x)| [x[0] + out.state.u[2 * n], x[1] + out.state.u[2 * n + 1]])
                .collect();
            // The run's wear is applied in `pp_substeps` equal parts, each
            // with its own normals (Eq. 51 in the current configuration
            // moved with the reference) and abrasion iteration: one large
            // move at a worn corner turns the averaged normal so far from
            // the faces that the bounded abrasion factors cannot make the
            // element volume match the nodal one.
            let v = spread_volumes(remesher, &mesh.nodes, &a0, &v, test.spread_mm);
            let parts = test.pp_substeps.max(1);
            let vp: Vec<f64> = v.iter().map(|x| x / parts as f64).collect();
            let mut x_ref = mesh.nodes.clone();
            for _ in 0..parts {
                let x_now: Vec<[f64; 2]> = x_ref
                    .iter()
                    .zip(&x_cur)
                    .zip(&mesh.nodes)
                    .map(|((r, c), x0)| [r[0] + c[0] - x0[0], r[1] + c[1] - x0[1]])
                    .collect();
                let moved = move_matching(remesher, &x_ref, &x_now, &vp).map_err(remesh_err)?;
                x_ref = moved.nodes;
            }
            (out, d, v, x_ref, parts)
        }
        Algorithm::Adaptive { update_every } => {
            let n = candidates.len();
            let mut am = AdaptiveWear {
                remesher,
                law: &test.law,
                wear_step: test.wear_step,
                update_every,
                x_ref: mesh.nodes.clone(),
                a0: a0.clone(),
                previous_force: vec![0.0; n],
                energy: vec![0.0; n],
                pending: vec![0.0; worn.len()],
                applied: vec![0.0; worn.len()],
                since_update: 0,
                updates: 0,
                error: None,
                spread_mm: test.spread_mm,
            };
            let mut obs = WithPressure {
                inner: &mut am,
                step: test.wear_step,
                pressure: Vec::new(),
            };
            let out = solver.drive(&test.steps, solver.initial_state(), None, &mut obs);
            pressure = obs.pressure;
            if let Some(e) = am.error.take() {
                return Err(remesh_err(e));
            }
            if let Some(e) = out.failure.clone() {
                return Err(fe(e));
            }
            if am.pending.iter().any(|&p| p > 0.0) {
                let x_cur = am.current(&out.state);
                am.flush(&x_cur).map_err(remesh_err)?;
            }
            (out, am.energy, am.applied, am.x_ref, am.updates)
        }
    };
    let area_after = mesh_area(mesh, &moved);
    let quality = quad_quality(&QuadMesh {
        nodes: moved.clone(),
        ..mesh.clone()
    });
    let w = test.law.width_mm;
    let volume_2d: f64 = volume.iter().sum();
    let nodes: Vec<NodalWearRecord> = worn
        .iter()
        .enumerate()
        .map(|(k, &node)| NodalWearRecord {
            node,
            x_mm: mesh.nodes[node][0],
            y_mm: mesh.nodes[node][1],
            a0_mm: a0[k],
            frictional_power: energy[k] / t_wear,
            contact_pressure_mpa: pressure.get(k).copied().unwrap_or(0.0),
            wear_depth_mm: if a0[k] > 0.0 { volume[k] / a0[k] } else { 0.0 },
        })
        .collect();
    let record = RunRecord {
        run,
        wear_volume_mm3: volume_2d * w,
        mesh_area_loss_mm2: area_before - area_after,
        mass_loss_mg: volume_2d * w * test.density_g_per_mm3 * 1e3,
        cumulative_mass_loss_mg: 0.0,
        frictional_energy_n_mm: energy.iter().sum::<f64>() * w,
        max_wear_depth_mm: nodes.iter().map(|n| n.wear_depth_mm).fold(0.0, f64::max),
        min_scaled_jacobian: quality.min_scaled_jacobian,
        increments: outcome.steps.iter().map(|s| s.increments).sum(),
        newton_iterations: outcome.steps.iter().map(|s| s.newton_iterations).sum(),
        mesh_updates: updates,
        extrapolated_from_s,
        nodes,
    };
    Ok((record, moved))
}
