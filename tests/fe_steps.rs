//! The five steps of Table 4 on the paper's rubber (`Viscoelastic::paper()`)
//! at p = 1.2 MPa, v = 100 mm/s, μ_sp = 1.0: the unworn 25 x 9 block of
//! Fig. 12a, which folds at its leading edge, and the pre-conditioned 32 x 8
//! block (`bench::fe::preconditioned_mesh`), which completes and carries the
//! sliding checks. One run of each is shared by the tests below.

use std::sync::OnceLock;
use treadwear::bench::fe::preconditioned_mesh;
use treadwear::fe::FeError;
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

fn run(mesh: &QuadMesh) -> Simulation {
    let mat = Viscoelastic::paper();
    let model = Model::block(mesh, &mat).unwrap();
    let solver = Solver::new(&model, Params::default()).unwrap();
    let steps = program(1.2, 100.0, model.top_length(), MU_SP).steps();
    solver.run(&steps, solver.initial_state(), &mut |_, _| {})
}

fn unworn_run() -> &'static Simulation {
    static S: OnceLock<Simulation> = OnceLock::new();
    S.get_or_init(|| run(mesh()))
}

fn preconditioned() -> &'static QuadMesh {
    static M: OnceLock<QuadMesh> = OnceLock::new();
    M.get_or_init(|| preconditioned_mesh(32, 8).unwrap())
}

fn preconditioned_run() -> &'static Simulation {
    static S: OnceLock<Simulation> = OnceLock::new();
    S.get_or_init(|| run(preconditioned()))
}

/// Fig. 17a: "the leading edge of the unworn block folds immediately at the
/// beginning of the sliding step, which causes the simulation to abort".
/// The solver has no self-contact; it checks every converged increment for
/// a self-crossing boundary and for non-positive corner Jacobians and stops
/// with a typed error. Expected: Steps 1-3 complete, the run fails in a
/// sliding step with `BoundaryFold` or `FoldedCorner`, the folding edge or
/// element has a node on the `leading` face or the bottom within 3 mm of
/// it, and the message names the step and the time.
#[test]
fn unworn_25x9_block_folds_at_its_leading_edge_and_stops_with_a_fold_error() {
    let sim = unworn_run();
    for s in &sim.steps {
        println!(
            "{:<22} increments {:>4} Newton {:>5} F_N {:.4} F_T {:.4} completed {}",
            s.name,
            s.increments,
            s.newton_iterations,
            s.normal_force_n,
            s.tangential_force_n,
            s.completed
        );
    }
    let e = sim.failure.as_ref().expect("the unworn block must fold");
    let msg = e.to_string();
    println!("{msg}");
    assert!(sim.steps[..3].iter().all(|s| s.completed));
    let last = sim.steps.last().unwrap();
    assert!(!last.completed);
    assert!(msg.contains(&format!("step '{}'", last.name)) && msg.contains("t = "));
    let nodes: Vec<usize> = match e {
        FeError::BoundaryFold { edge_a, edge_b, .. } => {
            edge_a.iter().chain(edge_b).copied().collect()
        }
        FeError::FoldedCorner { nodes, .. } => nodes.clone(),
        other => panic!("not a fold error: {other:?}"),
    };
    let m = mesh();
    let lead = m.node_set("leading").unwrap();
    let x_lead = lead
        .iter()
        .map(|&n| m.nodes[n][0])
        .fold(f64::INFINITY, f64::min);
    assert!(
        nodes
            .iter()
            .any(|&n| lead.contains(&n) || (m.nodes[n][0] - x_lead).abs() < 3.0),
        "fold away from the leading edge: {nodes:?}"
    );
}

/// Goal: the sliding direction and the friction moment, on the
/// pre-conditioned block. Its `leading` set is at min x, so the counter surface moves in +x (d = +1)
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
    let sim = preconditioned_run();
    assert!(sim.failure.is_none(), "{:?}", sim.failure);
    assert_eq!(sim.sliding_direction, 1.0);
    let m = preconditioned();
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
/// 1 % (acceptance criterion of the issue), and F_N equals p·A to 1e-6
/// (A the top length of the pre-conditioned block).
#[test]
fn steady_sliding_friction_force_equals_mu_times_normal_force() {
    let sim = preconditioned_run();
    let m = preconditioned();
    let xs: Vec<f64> = m
        .node_set("top")
        .unwrap()
        .iter()
        .map(|&n| m.nodes[n][0])
        .collect();
    let top = xs.iter().cloned().fold(f64::NEG_INFINITY, f64::max)
        - xs.iter().cloned().fold(f64::INFINITY, f64::min);
    let target = 1.2 * top;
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
        assert!((inc.normal_force_n - target).abs() < 1e-6 * target);
    }
}

/// Frictional dissipation (Eq. 47, trapezoidal per node) equals the work of
/// the friction force on the counter surface, Σ ½(F_T,n + F_T,n+1)|Δx_s|,
/// over the second half of the abrasive track, where the block is in steady
/// state (no more elastic or viscous work into the block). Tolerance 0.5 %.
#[test]
fn frictional_dissipation_equals_work_of_friction_force_in_steady_sliding() {
    let sim = preconditioned_run();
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

/// Eq. 50: `area_ref_mm` is each contact candidate's fixed reference
/// tributary length A0, half of every boundary edge to an adjacent
/// candidate. By hand on the L x H = 30 x 11.245 mm rectangle with nx x ny =
/// 25 x 9 elements (dx = L/nx, dy = H/ny; candidates: the `free` set, the
/// bottom and both sides without the glued top corners): a bottom node
/// between two bottom nodes has A0 = dx, a bottom corner dx/2 + dy/2 (one
/// bottom and one side edge), a side node between two side candidates dy,
/// the side node below a top corner dy/2 (its edge to the glued corner is
/// not between two candidates). Expected at every converged increment of
/// the unworn run (whose leading side rolls into contact, so the contact
/// zone's edge moves): these values to 1e-12 mm, whatever the contact.
#[test]
fn area_ref_is_the_fixed_reference_tributary_length_a0() {
    let sim = unworn_run();
    let m = mesh();
    let (dx, dy) = (30.0 / 25.0, 11.245 / 9.0);
    let bottom = m.node_set("bottom").unwrap();
    let y_top = m
        .nodes
        .iter()
        .map(|p| p[1])
        .fold(f64::NEG_INFINITY, f64::max);
    let a0 = |n: usize| -> f64 {
        let [x, y] = m.nodes[n];
        let corner_x = x.abs() < 1e-9 || (x - 30.0).abs() < 1e-9;
        if bottom.contains(&n) {
            if corner_x {
                0.5 * dx + 0.5 * dy
            } else {
                dx
            }
        } else if (y - (y_top - dy)).abs() < 1e-9 {
            0.5 * dy
        } else {
            dy
        }
    };
    assert!(!sim.history.increments.is_empty());
    let mut worst: f64 = 0.0;
    for inc in &sim.history.increments {
        assert_eq!(inc.nodes.len(), 26 + 2 * 8);
        for r in &inc.nodes {
            worst = worst.max((r.area_ref_mm - a0(r.node)).abs());
        }
    }
    println!(
        "largest |A0 - hand value| over {} increments: {worst:.2e} mm",
        sim.history.increments.len()
    );
    assert!(worst < 1e-12, "{worst}");
}
