//! The five steps of Table 4 on the paper's rubber (`Viscoelastic::paper()`),
//! unworn 25 x 9 block of Fig. 12a at p = 1.2 MPa, v = 100 mm/s, μ_sp = 1.0.
//! One run is shared by the tests below.

use std::sync::OnceLock;
use treadwear::fe::{Model, Params, Simulation, Solver, TestProgram};
use treadwear::material::Viscoelastic;
use treadwear::mesh::QuadMesh;

const MU_SP: f64 = 1.0;

fn program(p: f64, v: f64, l: f64, mu_sp: f64) -> TestProgram {
    TestProgram {
        pressure_mpa: p,
        velocity_mm_s: v,
        area_mm: l,
        contact_preload: treadwear::config::defaults::CONTACT_PRELOAD,
        contact_dt_s: 1e-2,
        loading_dt_s: 1.0,
        acceleration_mm_s2: 49050.0,
        mu_alu: 0.35,
        mu_sp,
        aluminium_track_mm: 100.0,
        abrasive_track_mm: 200.0,
        mu_transition_mm: 1.0,
    }
}

fn mesh() -> &'static QuadMesh {
    static M: OnceLock<QuadMesh> = OnceLock::new();
    M.get_or_init(|| QuadMesh::rectangle(30.0, 11.245, 25, 9))
}

fn unworn_run() -> &'static Simulation {
    static S: OnceLock<Simulation> = OnceLock::new();
    S.get_or_init(|| {
        let mat = Viscoelastic::paper();
        let model = Model::block(mesh(), &mat).unwrap();
        let solver = Solver::new(&model, Params::default()).unwrap();
        let steps = program(1.2, 100.0, model.top_length(), MU_SP).steps();
        solver.run(&steps, solver.initial_state(), &mut |_, _| {})
    })
}

/// Fig. 17a: the unworn block's leading edge folded in the paper's commercial
/// code and aborted it. Here every free node is a contact candidate, so the
/// side face that the sand paper reaches first (the `leading` set, min x for
/// `QuadMesh::rectangle`: the counter surface moves in +x) rolls onto the
/// counter surface and the run completes.
/// Expected: all five steps complete, and at least one side node above the
/// bottom corner carries normal force at the end (side contact happened).
/// If the run fails, the error must name an element or a step and time.
#[test]
fn unworn_25x9_block_completes_five_steps_with_side_contact() {
    let sim = unworn_run();
    if let Some(e) = &sim.failure {
        let msg = e.to_string();
        assert!(msg.contains("element") || msg.contains("step"), "{msg}");
        panic!("unworn block stopped: {msg}");
    }
    assert_eq!(sim.steps.len(), 5);
    assert!(sim.steps.iter().all(|s| s.completed));
    let m = mesh();
    let side: Vec<usize> = m
        .node_set("trailing")
        .unwrap()
        .iter()
        .chain(m.node_set("leading").unwrap())
        .copied()
        .filter(|n| !m.node_set("bottom").unwrap().contains(n))
        .collect();
    let last = sim.history.increments.last().unwrap();
    let side_contact: Vec<(usize, f64)> = last
        .nodes
        .iter()
        .filter(|r| side.contains(&r.node) && r.normal_force_n > 0.0)
        .map(|r| (r.node, r.normal_force_n))
        .collect();
    println!("side nodes in contact at the end: {side_contact:?}");
    for s in &sim.steps {
        println!(
            "{:<22} increments {:>4} Newton {:>5} F_N {:.4} F_T {:.4}",
            s.name, s.increments, s.newton_iterations, s.normal_force_n, s.tangential_force_n
        );
    }
    assert!(!side_contact.is_empty(), "no side node came into contact");
    let lead = m.node_set("leading").unwrap();
    assert!(
        side_contact.iter().all(|(n, _)| lead.contains(n)),
        "side contact off the leading face: {side_contact:?}"
    );
}

/// Goal: the sliding direction and the friction moment. The rectangle's
/// `leading` set is at min x, so the counter surface moves in +x (d = +1)
/// and in sliding the friction force on the block points the same way
/// (Σ T_i > 0, the surface drags the bottom along). With the glued top, this
/// force makes a moment that the contact pressure balances by pressing the
/// leading side into the surface (Fig. 17a: the pressure peak at the
/// leading edge). Expected, at every increment over the last 10 % of the
/// abrasive track: the normal force carried within 3 mm of the leading end
/// (bottom and side nodes, reference x < 3 mm) exceeds that within 3 mm of
/// the trailing end at least twice, and the node with the largest normal
/// force lies within those 3 mm of the leading end.
#[test]
fn friction_moment_raises_the_pressure_at_the_leading_edge() {
    let sim = unworn_run();
    assert!(sim.failure.is_none(), "{:?}", sim.failure);
    assert_eq!(sim.sliding_direction, 1.0);
    let m = mesh();
    let x_ref = |n: usize| m.nodes[n][0];
    let t_end = sim.state.time_s;
    let mut n_checked = 0usize;
    let mut xs_prev = f64::NEG_INFINITY;
    for inc in sim
        .history
        .increments
        .iter()
        .filter(|i| i.step == 4 && i.time_s >= t_end - 0.2)
    {
        assert!(inc.xs_mm > xs_prev, "the surface must move in +x");
        xs_prev = inc.xs_mm;
        let tx: f64 = inc.nodes.iter().map(|n| n.tangential_force_n).sum();
        assert!(tx > 0.0 && (tx - inc.tangential_force_n).abs() < 1e-9 * tx);
        let near = |lo: f64, hi: f64| -> f64 {
            inc.nodes
                .iter()
                .filter(|n| (lo..hi).contains(&x_ref(n.node)))
                .map(|n| n.normal_force_n)
                .sum()
        };
        let (f_lead, f_trail) = (near(0.0, 3.0), near(27.0 + 1e-9, 30.1));
        let peak = inc
            .nodes
            .iter()
            .max_by(|a, b| a.normal_force_n.total_cmp(&b.normal_force_n))
            .unwrap();
        println!(
            "t = {:.4} s: x_s = {:.2} mm, Σ T = {tx:.3} N/mm; normal force within 3 mm of the leading end {f_lead:.3} N/mm, of the trailing end {f_trail:.3} N/mm; largest nodal force {:.3} N/mm at reference x = {:.2} mm",
            inc.time_s, inc.xs_mm, peak.normal_force_n, x_ref(peak.node)
        );
        assert!(f_lead > 2.0 * f_trail, "{f_lead} vs {f_trail}");
        assert!(x_ref(peak.node) < 3.0);
        n_checked += 1;
    }
    assert!(n_checked > 0);
}

/// Steady sliding: over the last 10 % of the abrasive track the effective
/// friction F_T/F_N equals μ_sp (Coulomb, all contact nodes sliding) within
/// 1 % (acceptance criterion of the issue), and F_N equals p·A to 1e-6.
#[test]
fn steady_sliding_friction_force_equals_mu_times_normal_force() {
    let sim = unworn_run();
    assert!(sim.failure.is_none(), "{:?}", sim.failure);
    let t_end = sim.state.time_s;
    let t_sp = 200.0 / 100.0;
    let last: Vec<_> = sim
        .history
        .increments
        .iter()
        .filter(|i| i.step == 4 && i.time_s >= t_end - 0.1 * t_sp)
        .collect();
    assert!(!last.is_empty());
    for inc in last {
        println!("t = {:.4}: F_T/F_N = {:.6}", inc.time_s, inc.effective_mu);
        assert!((inc.effective_mu - MU_SP).abs() < 0.01 * MU_SP);
        assert!((inc.normal_force_n - 1.2 * 30.0).abs() < 1e-6 * 36.0);
    }
}

/// Frictional dissipation (Eq. 47, trapezoidal per node) equals the work of
/// the friction force on the counter surface, Σ ½(F_T,n + F_T,n+1)|Δx_s|,
/// over the second half of the abrasive track, where the block is in steady
/// state (no more elastic or viscous work into the block). Tolerance 0.5 %.
#[test]
fn frictional_dissipation_equals_work_of_friction_force_in_steady_sliding() {
    let sim = unworn_run();
    assert!(sim.failure.is_none(), "{:?}", sim.failure);
    let incs = &sim.history.increments;
    let t_end = sim.state.time_s;
    let start = incs
        .iter()
        .position(|i| i.step == 4 && i.time_s >= t_end - 1.0)
        .unwrap();
    let mut d_nodes = 0.0;
    let mut w = 0.0;
    for k in start.max(1)..incs.len() {
        let (a, b) = (&incs[k - 1], &incs[k]);
        w += 0.5 * (a.tangential_force_n + b.tangential_force_n) * (b.xs_mm - a.xs_mm).abs();
        for (na, nb) in a.nodes.iter().zip(&b.nodes) {
            d_nodes += 0.5
                * (na.tangential_force_n.abs() + nb.tangential_force_n.abs())
                * nb.slip_increment_mm.abs();
        }
    }
    println!(
        "Eq. 47 dissipation {d_nodes:.4} N mm/mm, friction work {w:.4} N mm/mm over {} increments",
        incs.len() - start
    );
    assert!(w > 0.0);
    assert!((d_nodes - w).abs() < 5e-3 * w, "{d_nodes} vs {w}");
}
