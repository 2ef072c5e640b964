//! Steps 1-2 of Table 4 bring the counter surface into contact and load the
//! block to F = p·A without overloading it first.
//!
//! Goal: the normal force F_N = Σ N_i never exceeds the target p·A by more
//! than 5 % in Steps 1 (contact) and 2 (loading). An overload would leave a
//! viscoelastic memory (Eq. 13) in the compression at the end of loading.
//! Blocks: the unworn 25 x 9 rectangle (Fig. 12a) and the pre-conditioned
//! 32 x 8 block (`bench::fe::preconditioned_mesh`), with the paper's rubber
//! (`Viscoelastic::paper()`), at (p, v) = (1.2 MPa, 100 mm/s) and
//! (0.4 MPa, 1000 mm/s); the rig of `config::defaults`.
//! Tolerance 5 %: the brief's bound; a force-controlled approach should stay
//! at the ramp's values to the Newton tolerance.

use treadwear::bench::fe::preconditioned_mesh;
use treadwear::config::defaults::{program, RIG};
use treadwear::fe::{Model, Params, Solver};
use treadwear::material::Viscoelastic;
use treadwear::mesh::QuadMesh;

/// The largest F_N / (p·A) over the converged increments of Steps 1-2, and
/// the compression of the bottom centre node at the end of Step 2.
fn peak_ratio(mesh: &QuadMesh, p: f64, v: f64) -> (f64, f64) {
    let mat = Viscoelastic::paper();
    let model = Model::block(mesh, &mat).unwrap();
    let solver = Solver::new(
        &model,
        Params {
            keep_frames: false,
            ..Params::default()
        },
    )
    .unwrap();
    let prog = treadwear::fe::TestProgram {
        area_mm: model.top_length(),
        ..program(&RIG, p, v, 1.0)
    };
    let steps = prog.steps();
    let sim = solver.run(&steps[..2], solver.initial_state(), &mut |_, _| {});
    assert!(sim.failure.is_none(), "{:?}", sim.failure);
    assert!(sim.steps.iter().all(|s| s.completed));
    let target = p * prog.area_mm;
    let peak = sim
        .history
        .increments
        .iter()
        .map(|i| i.normal_force_n / target)
        .fold(0.0, f64::max);
    let end = sim.history.increments.last().unwrap();
    assert!((end.normal_force_n - target).abs() < 1e-6 * target);
    (peak, sim.steps[1].compression_mm)
}

fn check(name: &str, mesh: &QuadMesh) {
    for (p, v) in [(1.2, 100.0), (0.4, 1000.0)] {
        let (peak, compression) = peak_ratio(mesh, p, v);
        println!(
            "{name}, p = {p}, v = {v}: peak F_N / (p A) in steps 1-2 = {peak:.4}, compression at the end of loading {compression:.5} mm"
        );
        assert!(peak <= 1.05, "{name} p = {p} v = {v}: peak {peak}");
    }
}

#[test]
fn unworn_block_is_not_overloaded_in_steps_1_2() {
    check("unworn 25x9", &QuadMesh::rectangle(30.0, 11.245, 25, 9));
}

#[test]
fn preconditioned_block_is_not_overloaded_in_steps_1_2() {
    check("pre-conditioned 32x8", &preconditioned_mesh(32, 8).unwrap());
}
