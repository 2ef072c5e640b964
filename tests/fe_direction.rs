//! The sliding direction is a property of the mesh: the counter surface
//! moves from the node set `leading` towards `trailing` (README
//! "Conventions"). Checked by physics on the 256-element pre-conditioned
//! block (32 x 8, leading edge at min x as in our photos) at p = 1.2 MPa,
//! v = 100 mm/s, μ_sp = 0.95, with the paper's viscoelastic rubber.

use std::sync::OnceLock;
use treadwear::bench::fe::preconditioned_mesh;
use treadwear::fe::{Model, Params, Simulation, Solver, TestProgram};
use treadwear::material::Viscoelastic;
use treadwear::mesh::QuadMesh;

const P: f64 = 1.2;
const MU_SP: f64 = 0.95;

fn run(mesh: &QuadMesh) -> (f64, Simulation) {
    let mat = Viscoelastic::paper();
    let model = Model::block(mesh, &mat).unwrap();
    let program = TestProgram {
        pressure_mpa: P,
        velocity_mm_s: 100.0,
        area_mm: model.top_length(),
        contact_preload: treadwear::config::defaults::CONTACT_PRELOAD,
        contact_dt_s: 1e-2,
        loading_dt_s: 1.0,
        acceleration_mm_s2: 49050.0,
        mu_alu: 0.35,
        mu_sp: MU_SP,
        aluminium_track_mm: 100.0,
        abrasive_track_mm: 200.0,
        mu_transition_mm: 1.0,
    };
    let solver = Solver::new(
        &model,
        Params {
            keep_frames: false,
            ..Params::default()
        },
    )
    .unwrap();
    let sim = solver.run(&program.steps(), solver.initial_state(), &mut |_, _| {});
    assert!(sim.failure.is_none(), "{:?}", sim.failure);
    (model.sliding_direction().unwrap(), sim)
}

/// x -> x_min + x_max - x, element nodes reversed (counter-clockwise again),
/// node ids and sets kept, so `leading` is now the max-x side: the same block
/// seen from the other side.
fn mirrored(m: &QuadMesh) -> QuadMesh {
    let (lo, hi) = m
        .nodes
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
            (a.min(p[0]), b.max(p[0]))
        });
    let mut r = m.clone();
    for p in &mut r.nodes {
        p[0] = lo + hi - p[0];
    }
    for e in &mut r.elements {
        *e = [e[0], e[3], e[2], e[1]];
    }
    r
}

fn mesh() -> &'static QuadMesh {
    static M: OnceLock<QuadMesh> = OnceLock::new();
    M.get_or_init(|| preconditioned_mesh(32, 8).unwrap())
}

fn original() -> &'static (f64, Simulation) {
    static S: OnceLock<(f64, Simulation)> = OnceLock::new();
    S.get_or_init(|| run(mesh()))
}

/// Goal: mirroring the mesh (x -> L - x, sets swapped) gives the mirrored
/// solution. The mirrored mesh has its leading edge at max x, so its counter
/// surface moves in -x (Table 4's direction) where the original's moves in
/// +x. Reference: mirror symmetry of the equations (isotropic material,
/// rigid flat surfaces). Expected: at the end of every step F_N, F_T (along
/// the direction of motion) and the bottom-centre compression equal, the
/// x-force on the block and the surface position opposite, and every contact
/// node's pressure and force equal at the mirrored position. Tolerance 1e-6
/// relative (the residual tolerance is 1e-8 of the load; the Uzawa loop
/// stops at a 1e-4 mm KKT residual, the same in both runs up to round-off).
#[test]
fn mirrored_mesh_gives_the_mirrored_solution() {
    let (d, a) = original();
    let mm = mirrored(mesh());
    let (dm, b) = run(&mm);
    assert_eq!((*d, dm), (1.0, -1.0));
    assert_eq!(a.steps.len(), b.steps.len());
    let f_scale = P * 30.0;
    for (sa, sb) in a.steps.iter().zip(&b.steps) {
        println!(
            "{:<22} F_N {:.6} / {:.6}  F_T {:.6} / {:.6}  compression {:.6} / {:.6}  increments {} / {}",
            sa.name,
            sa.normal_force_n,
            sb.normal_force_n,
            sa.tangential_force_n,
            sb.tangential_force_n,
            sa.compression_mm,
            sb.compression_mm,
            sa.increments,
            sb.increments
        );
        assert!((sa.normal_force_n - sb.normal_force_n).abs() < 1e-6 * f_scale);
        assert!((sa.tangential_force_n - sb.tangential_force_n).abs() < 1e-6 * f_scale);
        assert!((sa.compression_mm - sb.compression_mm).abs() < 1e-6);
    }
    let (la, lb) = (
        a.history.increments.last().unwrap(),
        b.history.increments.last().unwrap(),
    );
    assert!((la.xs_mm + lb.xs_mm).abs() < 1e-9 * la.xs_mm.abs());
    assert!(la.xs_mm > 299.0, "surface moved {} mm in x", la.xs_mm);
    let tx = |r: &treadwear::fe::IncrementRecord| {
        r.nodes.iter().map(|n| n.tangential_force_n).sum::<f64>()
    };
    println!("x-force on the block: {:.6} / {:.6} N/mm", tx(la), tx(lb));
    assert!(tx(la) > 0.0 && (tx(la) + tx(lb)).abs() < 1e-6 * f_scale);
    let (lo, hi) = mesh()
        .nodes
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
            (a.min(p[0]), b.max(p[0]))
        });
    let p_max = la.nodes.iter().map(|n| n.pressure_mpa).fold(0.0, f64::max);
    let mut worst: f64 = 0.0;
    for (na, nb) in la.nodes.iter().zip(&lb.nodes) {
        assert_eq!(na.node, nb.node);
        assert!(
            (na.x_mm - (lo + hi - nb.x_mm)).abs() < 1e-6,
            "node {}",
            na.node
        );
        assert!((na.y_mm - nb.y_mm).abs() < 1e-6);
        assert!((na.normal_force_n - nb.normal_force_n).abs() < 1e-6 * f_scale);
        assert!((na.tangential_force_n + nb.tangential_force_n).abs() < 1e-6 * f_scale);
        worst = worst.max((na.pressure_mpa - nb.pressure_mpa).abs() / p_max);
    }
    println!("largest mirrored pressure difference: {worst:.2e} of the peak {p_max:.4} MPa");
    assert!(worst < 1e-6);
}

/// Goal: the pre-conditioned shape belongs to its sliding direction. Paper
/// Sec. 2.2: the "S-shaped" bottom, worn stronger at the leading edge, comes
/// from running in that direction and evens out the contact pressure under
/// normal and tangential load. The friction moment presses the leading side
/// into the surface (and lifts the trailing end off), so sliding from the
/// worn, lifted end brings that end into contact, while sliding the same
/// block the other way (sets swapped: the surface comes from the less worn
/// end) presses the low end and leaves the lifted one open. Expected: at the
/// end of the abrasive track a larger part of the bottom (by reference nodal
/// area) carries pressure in the block's own direction, by more than 0.1 of
/// the bottom length; F_T/F_N = μ_sp within 1 % both ways.
#[test]
fn preconditioned_shape_carries_more_of_the_bottom_in_its_own_direction() {
    let (_, right) = original();
    let mut reversed_mesh = mesh().clone();
    reversed_mesh.swap_leading_trailing();
    let (dr, wrong) = run(&reversed_mesh);
    assert_eq!(dr, -1.0);
    let bottom = mesh().node_set("bottom").unwrap();
    let figures = |s: &Simulation| {
        let last = s.history.increments.last().unwrap();
        let on_bottom = || last.nodes.iter().filter(|n| bottom.contains(&n.node));
        let total: f64 = on_bottom().map(|n| n.area_ref_mm).sum();
        let touching: f64 = on_bottom()
            .filter(|n| n.normal_force_n > 0.0)
            .map(|n| n.area_ref_mm)
            .sum();
        (touching / total, last.effective_mu, last.tangential_force_n)
    };
    let (c_right, mu_right, ft_right) = figures(right);
    let (c_wrong, mu_wrong, _) = figures(&wrong);
    println!(
        "bottom in contact at the end: {:.1} % sliding from the worn (leading) end, {:.1} % the other way; F_T/F_N {mu_right:.6} / {mu_wrong:.6}",
        100.0 * c_right,
        100.0 * c_wrong
    );
    assert!(ft_right > 0.0);
    assert!((mu_right - MU_SP).abs() < 0.01 * MU_SP);
    assert!((mu_wrong - MU_SP).abs() < 0.01 * MU_SP);
    assert!(c_right > c_wrong + 0.1, "{c_right} vs {c_wrong}");
}

/// Without the side sets the direction is undefined: the solver refuses the
/// mesh with an error that names the set, instead of guessing a direction.
#[test]
fn mesh_without_side_sets_is_refused_naming_the_set() {
    let mat = Viscoelastic::paper();
    let mut m = QuadMesh::rectangle(30.0, 11.245, 6, 2);
    m.node_sets.remove("leading");
    let model = Model::block(&m, &mat).unwrap();
    let e = Solver::new(&model, Params::default())
        .err()
        .unwrap()
        .to_string();
    assert!(e.contains("'leading'") && e.contains("trailing"), "{e}");
    let mut m = QuadMesh::rectangle(30.0, 11.245, 6, 2);
    let lead = m.node_sets["leading"].clone();
    m.node_sets.insert("trailing".into(), lead);
    let model = Model::block(&m, &mat).unwrap();
    let e = model.sliding_direction().unwrap_err().to_string();
    assert!(e.contains("not on opposite sides"), "{e}");
}
