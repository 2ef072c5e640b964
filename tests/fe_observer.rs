//! The open solver driven through an observer.
//!
//! Set-up: the streaming test runs the pre-conditioned 30 x 11.245 mm block
//! of 32 x 8 elements (`bench::fe::preconditioned_mesh`), the move test a
//! 30 x 11.245 mm rectangle of 10 x 4 elements (`QuadMesh::rectangle`) with
//! the sand-paper track cut to 4 mm, before its leading edge folds through
//! itself (at about 7 mm, which stops the run, see `tests/fe_steps.rs`);
//! both have the leading edge at min x, so the counter surface moves in +x; the paper's viscoelastic rubber (`Viscoelastic::paper()`,
//! so the Gauss points carry Maxwell history), the five steps of Table 4 at
//! p = 1.2 MPa, v = 100 mm/s, μ_alu = 0.35, μ_sp = 1.0, with the tracks
//! shortened to 5 mm of aluminium and 10 mm of sand paper so that a run
//! takes well under a second.

use treadwear::fe::{
    Action, IncrementRecord, Model, Observer, Params, RunStatus, Solver, State, Step, TestProgram,
};
use treadwear::material::Viscoelastic;
use treadwear::mesh::QuadMesh;
use treadwear::wear::FrictionalEnergy;

const SANDPAPER: usize = 4;

fn mesh() -> QuadMesh {
    treadwear::bench::fe::preconditioned_mesh(32, 8).unwrap()
}

fn rectangle() -> QuadMesh {
    QuadMesh::rectangle(30.0, 11.245, 10, 4)
}

fn steps(model: &Model) -> Vec<Step> {
    steps_with(model, 10.0)
}

fn steps_with(model: &Model, abrasive_track_mm: f64) -> Vec<Step> {
    TestProgram {
        aluminium_track_mm: 5.0,
        abrasive_track_mm,
        area_mm: model.top_length(),
        ..treadwear::config::defaults::program(&treadwear::config::defaults::RIG, 1.2, 100.0, 1.0)
    }
    .steps()
}

fn params() -> Params {
    Params {
        keep_frames: false,
        ..Params::default()
    }
}

/// Running sums over the records it sees; its size does not depend on the
/// number of increments.
#[derive(Default)]
struct Sums {
    increments: usize,
    normal_force_n: f64,
    slip_mm: f64,
    energy: FrictionalEnergy,
}

impl Observer for Sums {
    fn on_converged(&mut self, record: &IncrementRecord, state: &State) -> Action {
        self.increments += 1;
        self.normal_force_n += record.normal_force_n;
        self.slip_mm += record
            .nodes
            .iter()
            .map(|n| n.slip_increment_mm.abs())
            .sum::<f64>();
        self.energy.on_converged(record, state)
    }
}

/// Goal: an observer sees every converged increment as it is committed,
/// and a run can go without storing any per-increment history.
///
/// Run 1 is driven with [`Solver::drive`] and an observer that keeps only
/// running sums (count, Σ F_N, Σ|Δg_T|, and the streamed Eq. 47 energy of
/// [`FrictionalEnergy`]): the driver returns summaries, the last state and
/// the cursor, no records, so the memory of the run does not grow with the
/// number of increments. Run 2 is the collecting entry point
/// [`Solver::run`], which keeps every record in its `ContactHistory`.
///
/// Reference: the count equals the increments of the step summaries of
/// both runs and the length of run 2's history; the streamed sums equal the
/// same sums over run 2's history. Tolerance: exact equality for the count,
/// 1e-12 relative for the sums (the same arithmetic on the same records;
/// the margin only covers summation order).
#[test]
fn observer_streams_every_converged_increment_without_history() {
    let mesh = mesh();
    let mat = Viscoelastic::paper();
    let model = Model::block(&mesh, &mat).unwrap();
    let steps = steps(&model);
    let solver = Solver::new(&model, params()).unwrap();

    let mut sums = Sums::default();
    let streamed = solver.drive(&steps, solver.initial_state(), None, &mut sums);
    assert_eq!(
        streamed.status,
        RunStatus::Completed,
        "{:?}",
        streamed.failure
    );

    let stored = solver.run(&steps, solver.initial_state(), &mut |_, _| {});
    assert!(stored.failure.is_none(), "{:?}", stored.failure);
    let incs = &stored.history.increments;

    let summed: usize = streamed.steps.iter().map(|s| s.increments).sum();
    println!(
        "{} increments streamed, {} in the step summaries, {} stored",
        sums.increments,
        summed,
        incs.len()
    );
    assert!(sums.increments > 20);
    assert_eq!(sums.increments, summed);
    assert_eq!(
        summed,
        stored.steps.iter().map(|s| s.increments).sum::<usize>()
    );
    assert_eq!(sums.increments, incs.len());

    let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * b.abs().max(1e-12);
    let fn_stored: f64 = incs.iter().map(|i| i.normal_force_n).sum();
    let slip_stored: f64 = incs
        .iter()
        .flat_map(|i| &i.nodes)
        .map(|n| n.slip_increment_mm.abs())
        .sum();
    let mut energy_stored = FrictionalEnergy::new();
    incs.iter().for_each(|i| energy_stored.add(i));
    println!(
        "Σ F_N {:.6} / {fn_stored:.6} N/mm, Σ|Δg_T| {:.6} / {slip_stored:.6} mm, D {:.6} / {:.6} N mm/mm",
        sums.normal_force_n,
        sums.slip_mm,
        sums.energy.total(),
        energy_stored.total()
    );
    assert!(close(sums.normal_force_n, fn_stored));
    assert!(close(sums.slip_mm, slip_stored));
    assert!(sums.energy.total() > 0.0);
    assert!(close(sums.energy.total(), energy_stored.total()));
    assert_eq!(streamed.state, stored.state);
}

/// Moves the reference coordinates of the bottom nodes once, at the
/// `at`-th converged increment on the sand paper; counts the increments.
struct MoveOnce {
    at: usize,
    seen: usize,
    delta: Vec<[f64; 2]>,
    stop_instead: bool,
}

impl Observer for MoveOnce {
    fn on_converged(&mut self, record: &IncrementRecord, _state: &State) -> Action {
        if record.step != SANDPAPER {
            return Action::Continue;
        }
        self.seen += 1;
        match (self.seen == self.at, self.stop_instead) {
            (true, false) => Action::MoveReference(self.delta.clone()),
            (true, true) => Action::Stop,
            _ => Action::Continue,
        }
    }
}

/// Goal: moving the reference configuration mid-run (what the wear stage's
/// adaptive meshing does, Eq. 57-58) is the same as restarting the run on
/// the moved mesh with the same history.
///
/// Set-up: the bottom nodes are moved upward by the smooth profile
/// ΔY(x) = 5·10⁻³ mm · sin(π x / 30 mm) (0 at the corners, 5 µm at the
/// centre), at the 3rd converged increment on the sand paper.
/// * Run A: one `drive`; its observer returns `MoveReference` there.
/// * Run B: its observer returns `Stop` there; the mesh is moved by the
///   same field, a new model and solver are built on it sharing run B's
///   topology (pattern and symbolic LU), the stopped state's contact
///   history is carried over (`Topology::carry_contact_over`) and the run
///   is resumed from the stopped cursor: same u, Gauss-point history,
///   contact state, time, step, step-local time and next increment size.
/// * Run C: no move, to show the move matters.
///
/// Reference: run B's final state. Expected: run A's final state (u, y_s,
/// x_s, time, Maxwell history, contact multipliers and slips) equals it to
/// solver tolerance, 1e-9 relative to each field's largest entry: the
/// residual tolerance is 1e-8 of the load, so anything above that would be
/// a real difference (both runs do the same arithmetic, so they agree far
/// below it). Run C's centre displacement differs from run A's by more
/// than 0.1 µm: the move is seen by the solution.
#[test]
fn moving_the_reference_mid_run_equals_a_restart_on_the_moved_mesh() {
    let mesh = rectangle();
    let mat = Viscoelastic::paper();
    let model = Model::block(&mesh, &mat).unwrap();
    let steps = steps_with(&model, 4.0);
    let bottom = mesh.node_set("bottom").unwrap();
    let mut delta = vec![[0.0, 0.0]; mesh.nodes.len()];
    for &n in bottom {
        delta[n][1] = 5e-3 * (std::f64::consts::PI * mesh.nodes[n][0] / 30.0).sin();
    }
    let observer = |stop_instead| MoveOnce {
        at: 3,
        seen: 0,
        delta: delta.clone(),
        stop_instead,
    };

    let solver = Solver::new(&model, params()).unwrap();
    let a = solver.drive(&steps, solver.initial_state(), None, &mut observer(false));
    assert_eq!(a.status, RunStatus::Completed, "{:?}", a.failure);

    let stopped = solver.drive(&steps, solver.initial_state(), None, &mut observer(true));
    assert_eq!(stopped.status, RunStatus::Stopped);
    assert_eq!(stopped.cursor.step, SANDPAPER);
    let mut moved = mesh.clone();
    for (x, d) in moved.nodes.iter_mut().zip(&delta) {
        x[0] += d[0];
        x[1] += d[1];
    }
    assert_eq!(a.reference.nodes, moved.nodes);
    let moved_model = Model::block(&moved, &mat).unwrap();
    let restart = Solver::with_topology(&moved_model, params(), solver.topology().clone()).unwrap();
    let mut state = stopped.state.clone();
    restart.topology().carry_contact_over(&mut state, &delta);
    let b = restart.drive(
        &steps,
        state,
        Some(stopped.cursor.clone()),
        &mut |_: &IncrementRecord, _: &State| Action::Continue,
    );
    assert_eq!(b.status, RunStatus::Completed, "{:?}", b.failure);

    let (sa, sb) = (&a.state, &b.state);
    let rel = |x: &[f64], y: &[f64]| {
        let scale = y.iter().fold(1e-30f64, |m, v| m.max(v.abs()));
        x.iter()
            .zip(y)
            .fold(0.0f64, |m, (p, q)| m.max((p - q).abs()))
            / scale
    };
    let lambda = |s: &State| s.contact.iter().map(|c| c.lambda).collect::<Vec<_>>();
    let slip = |s: &State| s.contact.iter().map(|c| c.s).collect::<Vec<_>>();
    let g_el = |s: &State| s.contact.iter().map(|c| c.g_el).collect::<Vec<_>>();
    let errors = [
        ("u", rel(&sa.u, &sb.u)),
        ("y_s", rel(&[sa.ys], &[sb.ys])),
        ("x_s", rel(&[sa.xs], &[sb.xs])),
        ("time", rel(&[sa.time_s], &[sb.time_s])),
        ("history", rel(&sa.history, &sb.history)),
        ("lambda", rel(&lambda(sa), &lambda(sb))),
        ("slip origin", rel(&slip(sa), &slip(sb))),
        ("elastic slip", rel(&g_el(sa), &g_el(sb))),
    ];
    for (name, e) in errors {
        println!("{name}: relative difference {e:.3e}");
        assert!(e <= 1e-9, "{name} differs by {e:.3e}");
    }

    let c = solver.drive(
        &steps,
        solver.initial_state(),
        None,
        &mut |_: &IncrementRecord, _: &State| Action::Continue,
    );
    let centre = solver.centre_node();
    let (ua, uc) = (sa.u[2 * centre + 1], c.state.u[2 * centre + 1]);
    println!("centre u_y with the move {ua:.6} mm, without {uc:.6} mm");
    assert!((ua - uc).abs() > 1e-4, "the move had no effect");
}
