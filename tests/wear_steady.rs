//! Steady-state extrapolation of the sand-paper step (`WearTest::steady`).

use std::time::Instant;
use treadwear::config::{defaults, Campaign};
use treadwear::fe::{Action, IncrementRecord, Model, Params, Solver, State};
use treadwear::material::Viscoelastic;
use treadwear::mesh::QuadMesh;
use treadwear::wear::{
    run_wear_test, Algorithm, FreeEdges, InnerRule, NodalLaw, RemeshParams, RunRecord,
    SteadyWindow, WearError, WearLaw, WearOutcome, WearTest,
};

/// The small test of `tests/wear_law.rs`: 24x6 pre-conditioned mesh,
/// p = 1.2 MPa, v = 100 mm/s, μ_sp = 0.9, linear law.
fn small_test(
    algorithm: Algorithm,
    runs: usize,
    steady: Option<SteadyWindow>,
) -> (QuadMesh, WearTest) {
    let mesh = treadwear::bench::fe::preconditioned_mesh(24, 6).unwrap();
    let mat = Viscoelastic::paper();
    let mut program = defaults::program(&defaults::RIG, 1.2, 100.0, 0.9);
    program.area_mm = Model::block(&mesh, &mat).unwrap().top_length();
    let steps = program.steps();
    let test = WearTest {
        wear_step: steps.len() - 1,
        steps,
        runs,
        law: WearLaw::new(3.9e-5, 1.0, 600.0, 20.0, NodalLaw::Density).unwrap(),
        run_factors: Vec::new(),
        algorithm,
        density_g_per_mm3: 1.12e-3,
        // The line search of the commit the golden figures below were
        // printed on: `stagnation = 0` is that rule bit for bit (a
        // backtracked step is only accepted when it lowers the residual).
        solver: Params {
            keep_frames: false,
            stagnation: 0.0,
            ..Params::default()
        },
        remesh: RemeshParams {
            inner: InnerRule::Displacements,
            free_edges: FreeEdges::BoundaryEdges,
            abrasion: false,
            ..RemeshParams::default()
        },
        pp_substeps: 4,
        spread_mm: 1.0,
        steady,
    };
    (mesh, test)
}

/// The paper's rubber at its instantaneous stiffness with a negligible, fast Prony term: sliding on the
/// sand paper becomes steady within a few mm (no creep over the track).
fn quasi_elastic() -> Viscoelastic {
    use treadwear::material::{Prony, PAPER_C10, PAPER_C20, PAPER_C30, PAPER_NU};
    let p = Prony::new(vec![1e-3], vec![1e-4]).unwrap();
    // The paper's instantaneous stiffness, held: no relaxation to creep by.
    let g = Prony::paper().gamma_inf();
    Viscoelastic::new(PAPER_C10 / g, PAPER_C20 / g, PAPER_C30 / g, PAPER_NU, p).unwrap()
}

fn run(steady: Option<SteadyWindow>) -> WearOutcome {
    run_on(&Viscoelastic::paper(), steady)
}

fn run_on(mat: &Viscoelastic, steady: Option<SteadyWindow>) -> WearOutcome {
    let (mesh, test) = small_test(Algorithm::PostProcessing, 2, steady);
    let out = run_wear_test(&mesh, mat, &test, &mut |_, _| {}).unwrap();
    assert!(out.failure.is_none(), "{:?}", out.failure);
    assert_eq!(out.runs.len(), 2);
    out
}

fn mesh_hash(m: &QuadMesh) -> u64 {
    m.nodes
        .iter()
        .flatten()
        .fold(0u64, |h, x| h.rotate_left(5) ^ x.to_bits())
}

/// Bit-exact figures of a run, without the new field.
fn bits(r: &RunRecord) -> (u64, u64, u64, usize, usize) {
    (
        r.mass_loss_mg.to_bits(),
        r.frictional_energy_n_mm.to_bits(),
        r.mesh_area_loss_mm2.to_bits(),
        r.increments,
        r.newton_iterations,
    )
}

#[test]
fn option_off_is_bit_identical_to_before() {
    // Printed by the same test on commit bc206e5 (before the option).
    let golden = [
        (
            0x40163a31d8b33d5a,
            0x40ff0f0d25e85e3a,
            0x3fcfc0d97eb6e800,
            45,
            219,
        ),
        (
            0x40163a7dcb3fc4ba,
            0x40ff0f774577adf3,
            0x3fcfc145fdc8f800,
            43,
            195,
        ),
    ];
    let out = run(None);
    for (r, g) in out.runs.iter().zip(golden) {
        assert_eq!(bits(r), g, "run {}", r.run);
        assert_eq!(r.extrapolated_from_s, None);
    }
    assert_eq!(mesh_hash(&out.mesh), 0x47ac766d355db224);
}

#[test]
fn steady_extrapolation_keeps_the_mass_with_fewer_increments() {
    // The paper's rubber creeps over the whole track (its leading edge
    // rolls on, the nodal power drifts by 2-5 % per increment to the end:
    // docs/wear.md), so the default window never finds it steady; a block
    // that does not relax slides steadily after a few mm.
    let mat = quasi_elastic();
    let full = run_on(&mat, None);
    let fast = run_on(&mat, Some(SteadyWindow::default()));
    let (_, test) = small_test(Algorithm::PostProcessing, 2, None);
    let t = test.steps[test.wear_step].duration_s;
    for (a, b) in full.runs.iter().zip(&fast.runs) {
        let from = b.extrapolated_from_s.expect("the run was not extrapolated");
        assert!(
            from > 0.0 && from < 0.5 * t,
            "run {}: from {from} s of {t} s",
            b.run
        );
        assert!(
            b.increments < a.increments,
            "run {}: {} increments vs {} in full",
            b.run,
            b.increments,
            a.increments
        );
        println!(
            "run {}: extrapolated from {from:.4} s of {t} s, {} vs {} increments, mass {:.6} vs {:.6} mg ({:+.4} %)",
            b.run,
            b.increments,
            a.increments,
            b.mass_loss_mg,
            a.mass_loss_mg,
            100.0 * (b.mass_loss_mg / a.mass_loss_mg - 1.0)
        );
        // The bookkeeping of the law holds for the extrapolated energy too.
        assert!((b.wear_volume_mm3 / (3.9e-5 * b.frictional_energy_n_mm) - 1.0).abs() < 1e-9);
    }
    let (ma, mb) = (
        full.runs[1].cumulative_mass_loss_mg,
        fast.runs[1].cumulative_mass_loss_mg,
    );
    assert!((mb / ma - 1.0).abs() <= 5e-3, "mass {mb} vs full {ma} mg");
}

#[test]
fn a_tolerance_that_never_converges_gives_the_full_simulation() {
    let full = run(None);
    let never = run(Some(SteadyWindow {
        tol: 0.0,
        ..SteadyWindow::default()
    }));
    for (a, b) in full.runs.iter().zip(&never.runs) {
        assert_eq!(bits(a), bits(b), "run {}", a.run);
        assert_eq!(b.extrapolated_from_s, None);
    }
    assert_eq!(mesh_hash(&full.mesh), mesh_hash(&never.mesh));
}

#[test]
fn steady_with_adaptive_meshing_or_a_bad_window_is_refused() {
    let mat = Viscoelastic::paper();
    let (mesh, am) = small_test(
        Algorithm::Adaptive { update_every: 1 },
        1,
        Some(SteadyWindow::default()),
    );
    let e = run_wear_test(&mesh, &mat, &am, &mut |_, _| {}).unwrap_err();
    assert!(
        matches!(&e, WearError::Invalid(m) if m.contains("post-processing")),
        "{e}"
    );
    for w in [
        SteadyWindow {
            increments: 1,
            ..SteadyWindow::default()
        },
        SteadyWindow {
            tol: f64::NAN,
            ..SteadyWindow::default()
        },
        SteadyWindow {
            window_mm: -1.0,
            ..SteadyWindow::default()
        },
    ] {
        let (mesh, pp) = small_test(Algorithm::PostProcessing, 1, Some(w));
        assert!(matches!(
            run_wear_test(&mesh, &mat, &pp, &mut |_, _| {}),
            Err(WearError::Invalid(_))
        ));
    }
}

/// Where one PP run's time goes, on the bench's 32x8 mesh and the two
/// validation tests of `samples/lab-a`:
/// `cargo test --release --test wear_steady profile -- --ignored --nocapture`.
#[test]
#[ignore]
fn profile_one_run() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("samples/lab-a");
    let campaign = Campaign::read(&dir).unwrap();
    let mesh = treadwear::bench::fe::preconditioned_mesh(32, 8).unwrap();
    let material = campaign.material.build();
    for (p, v) in [(0.8, 10.0), (1.2, 100.0)] {
        let mu = campaign.friction.mu_sp(p, v).unwrap().mu;
        let mut program = defaults::program(&campaign.rig, p, v, mu);
        let model = Model::block(&mesh, material.as_ref()).unwrap();
        program.area_mm = model.top_length();
        let steps = program.steps();
        let solver = Solver::new(
            &model,
            Params {
                keep_frames: false,
                ..Params::default()
            },
        )
        .unwrap();
        let t0 = Instant::now();
        let mut wall = vec![0.0; steps.len()];
        let mut last = t0;
        let mut sp: Vec<(f64, f64, f64)> = Vec::new();
        let wear_step = steps.len() - 1;
        let mut obs = |r: &IncrementRecord, _s: &State| {
            let now = Instant::now();
            wall[r.step] += (now - last).as_secs_f64();
            last = now;
            if r.step == wear_step {
                sp.push((r.time_s, r.dt_s, r.tangential_force_n));
            }
            Action::Continue
        };
        let out = solver.drive(&steps, solver.initial_state(), None, &mut obs);
        assert!(out.failure.is_none());
        println!(
            "p = {p} MPa, v = {v} mm/s: total {:.3} s, counts {:?}",
            t0.elapsed().as_secs_f64(),
            out.counts
        );
        for (s, w) in out.steps.iter().zip(&wall) {
            println!(
                "  {:<22} {:>8.4} s sim, {:>5} incr, {:>5} newton, {:>7.3} s wall",
                s.name,
                steps.iter().find(|x| x.name == s.name).unwrap().duration_s,
                s.increments,
                s.newton_iterations,
                w
            );
        }
        let t_start = sp.first().map_or(0.0, |x| x.0 - x.1);
        for (t, dt, ft) in &sp {
            println!(
                "    t-t0 {:>9.5} dt {:>9.5} F_T {:>9.4}",
                t - t_start,
                dt,
                ft
            );
        }
    }
}
