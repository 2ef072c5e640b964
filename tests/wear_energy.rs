//! The nodal frictional energy of Eq. 47, streamed from a running FE solve.
//!
//! Goal: `wear::FrictionalEnergy`, fed increment by increment as the
//! observer of a run, sums to the work of the friction force on the
//! counter surface in steady sliding.
//!
//! Set-up: the pre-conditioned 30 x 11.245 mm block of 32 x 8 elements
//! (`bench::fe::preconditioned_mesh`; the unworn rectangle's leading edge
//! folds through itself on the sand paper and stops the run),
//! the paper's viscoelastic rubber, Table 4 at p = 1.2 MPa, v = 100 mm/s,
//! μ_alu = 0.35, μ_sp = 1.0, with 5 mm of aluminium and 100 mm of sand paper.
//! Increments are at most 1 % of a step (1 mm of sliding), so that the
//! trapezoidal rules resolve the sliding; the solver's default would take
//! the steady half in three increments.
//! The energy is integrated over the second half of the sand paper, where
//! the block slides steadily: no more elastic or viscous work goes into the
//! block, so all the work of the friction force is dissipated at the nodes.
//!
//! Reference: the work of the friction force over the same increments,
//! W = Σ ½ (F_T(t_n) + F_T(t_{n+1})) |Δx_s|, summed by the same observer.
//! Expected D ≤ W, and D within 1 % of W. The block still creeps a little
//! (the long relaxation times of the Prony series), so a small part of the
//! friction work still goes into the block rather than into nodal slip (the
//! test prints both). The same block in `fe_steps.rs`, slid 200 mm, comes
//! within 0.5 %.

use treadwear::fe::{
    Action, IncrementRecord, Model, Params, RunStatus, Solver, State, TestProgram,
};
use treadwear::material::Viscoelastic;
use treadwear::wear::FrictionalEnergy;

#[test]
fn streamed_frictional_energy_equals_work_of_friction_force_in_steady_sliding() {
    let mesh = treadwear::bench::fe::preconditioned_mesh(32, 8).unwrap();
    let mat = Viscoelastic::paper();
    let model = Model::block(&mesh, &mat).unwrap();
    let program = TestProgram {
        aluminium_track_mm: 5.0,
        abrasive_track_mm: 100.0,
        area_mm: model.top_length(),
        ..treadwear::config::defaults::program(&treadwear::config::defaults::RIG, 1.2, 100.0, 1.0)
    };
    let steps = program.steps();
    let sandpaper = steps.len() - 1;
    let t_end: f64 = steps.iter().map(|s| s.duration_s).sum();
    let t_from = t_end - 0.5 * steps[sandpaper].duration_s;
    let steady = move |r: &IncrementRecord| r.step == sandpaper && r.time_s > t_from + 1e-12;

    let solver = Solver::new(
        &model,
        Params {
            keep_frames: false,
            max_increment: 0.01,
            ..Params::default()
        },
    )
    .unwrap();
    let mut energy = FrictionalEnergy::filtered(Box::new(steady));
    let mut work = 0.0;
    let mut last: Option<(f64, f64)> = None;
    let mut observer = |r: &IncrementRecord, _: &State| {
        energy.add(r);
        if let (true, Some((ft, xs))) = (steady(r), last) {
            work += 0.5 * (ft + r.tangential_force_n) * (r.xs_mm - xs).abs();
        }
        last = Some((r.tangential_force_n, r.xs_mm));
        Action::Continue
    };
    let out = solver.drive(&steps, solver.initial_state(), None, &mut observer);
    assert_eq!(out.status, RunStatus::Completed, "{:?}", out.failure);
    let d = energy.total();
    println!(
        "Eq. 47 energy {d:.4} N mm/mm, friction work {work:.4} N mm/mm over {} increments",
        energy.increments()
    );
    assert!(energy.increments() >= 10);
    assert!(work > 0.0);
    assert!(d <= work, "{d} vs {work}");
    assert!(work - d < 1e-2 * work, "{d} vs {work}");
}
