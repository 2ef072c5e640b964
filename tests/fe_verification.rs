//! Verification of the FE solver against closed-form solutions.
//!
//! Each test states its goal, set-up, reference and tolerance.

mod common;

use common::{NeoHooke, OneMaxwell};
use treadwear::fe::{Model, Params, Quad4, Solver, Step, Vertical};
use treadwear::material::Material;
use treadwear::mesh::QuadMesh;

fn step(name: &str, duration: f64, vertical: Vertical) -> Step {
    Step {
        name: name.into(),
        duration_s: duration,
        vertical,
        v0_mm_s: 0.0,
        a_mm_s2: 0.0,
        mu: (0.0, 0.0),
        mu_ramp_s: 0.0,
        first_increment: 0.25,
    }
}

/// A model with rollers on the top face (u_y = 0, one node also u_x = 0) and the
/// bottom nodes in frictionless contact with the counter surface: a
/// homogeneous plane-strain compression.
fn roller_model<'a>(mesh: &'a QuadMesh, mat: &'a dyn Material) -> Model<'a> {
    let top = mesh.node_set("top").unwrap();
    let mut supports: Vec<(usize, usize)> = top.iter().map(|&n| (n, 1)).collect();
    supports.push((top[0], 0));
    Model {
        mesh,
        material: mat,
        element: Quad4::default(),
        supports,
        candidates: mesh.node_set("bottom").unwrap().to_vec(),
        mount_y: None,
    }
}

/// Patch test (Taylor & Zienkiewicz): on a distorted 4 x 3 mesh, the boundary
/// nodes are given the displacement of a homogeneous finite deformation
/// F = [[1.1, 0.15], [-0.05, 0.9]]; Newton must return the same homogeneous
/// field at the interior nodes (F-bar reproduces any homogeneous F exactly,
/// since then J0 = J). Tolerance 1e-9 mm (round-off).
#[test]
fn patch_test_homogeneous_deformation_is_reproduced_on_distorted_mesh() {
    let mut mesh = QuadMesh::rectangle(4.0, 3.0, 4, 3);
    // distort interior nodes
    let boundary: std::collections::BTreeSet<usize> = ["top", "bottom", "leading", "trailing"]
        .iter()
        .flat_map(|s| mesh.node_set(s).unwrap().to_vec())
        .collect();
    for (i, p) in mesh.nodes.iter_mut().enumerate() {
        if !boundary.contains(&i) {
            p[0] += 0.23 * ((i * 7 % 5) as f64 - 2.0) / 2.0;
            p[1] += 0.19 * ((i * 3 % 4) as f64 - 1.5) / 1.5;
        }
    }
    let mat = NeoHooke::from_e_nu(3.5, 0.49);
    let f = [[1.1, 0.15], [-0.05, 0.9]];
    let disp = |p: [f64; 2]| {
        [
            (f[0][0] - 1.0) * p[0] + f[0][1] * p[1],
            f[1][0] * p[0] + (f[1][1] - 1.0) * p[1],
        ]
    };
    let supports: Vec<(usize, usize)> = boundary.iter().flat_map(|&n| [(n, 0), (n, 1)]).collect();
    // one boundary node as a (never touched) contact candidate
    let model = Model {
        mesh: &mesh,
        material: &mat,
        element: Quad4::default(),
        supports,
        candidates: vec![0],
        mount_y: None,
    };
    let solver = Solver::new(&model, Params::default()).unwrap();
    let mut s0 = solver.initial_state();
    for &n in &boundary {
        let d = disp(mesh.nodes[n]);
        s0.u[2 * n] = d[0];
        s0.u[2 * n + 1] = d[1];
    }
    s0.ys -= 10.0; // far away
    let sim = solver.run(
        &[step("patch", 1.0, Vertical::Lift { lift_mm: 0.0 })],
        s0,
        &mut |_, _| {},
    );
    assert!(sim.failure.is_none(), "{:?}", sim.failure);
    let mut worst: f64 = 0.0;
    for (i, p) in mesh.nodes.iter().enumerate() {
        let d = disp(*p);
        worst = worst.max((sim.state.u[2 * i] - d[0]).abs());
        worst = worst.max((sim.state.u[2 * i + 1] - d[1]).abs());
    }
    println!("patch test: max nodal error {worst:.3e} mm");
    assert!(worst < 1e-9, "patch test error {worst:e}");
}

/// Homogeneous plane-strain compression, frictionless, under load control.
/// Reference: the closed-form response of the material (principal stretches
/// λ1, λ2, λ3 = 1; S11 = 0 solved by scalar Newton; bottom force per mm
/// width F = λ2 |S22| L). Expected: the bottom centre node rises by
/// h (1 − λ2). Tolerance 1e-7 mm: the deformation is homogeneous, so the
/// element is exact and only the Newton tolerance remains.
#[test]
fn homogeneous_plane_strain_compression_matches_closed_form() {
    let (l, h) = (10.0, 4.0);
    let mesh = QuadMesh::rectangle(l, h, 5, 2);
    let mat = NeoHooke::from_e_nu(3.5, 0.49);
    let model = roller_model(&mesh, &mat);
    let solver = Solver::new(&model, Params::default()).unwrap();
    for &p in &[0.4, 0.8, 1.2] {
        let f = p * l;
        let steps = [
            step("contact", 0.01, Vertical::Lift { lift_mm: 0.05 }),
            step("loading", 1.0, Vertical::ForceRamp { to_n: f }),
        ];
        let sim = solver.run(&steps, solver.initial_state(), &mut |_, _| {});
        assert!(sim.failure.is_none(), "{:?}", sim.failure);
        // closed form: find λ2 with λ2 S22(λ1(λ2), λ2) = −p
        let lam1 = |l2: f64| {
            let mut l1 = 1.0 / l2;
            for _ in 0..50 {
                let r = mat.s_principal([l1, l2, 1.0])[0];
                let d = (mat.s_principal([l1 + 1e-7, l2, 1.0])[0] - r) / 1e-7;
                l1 -= r / d;
            }
            l1
        };
        let nominal = |l2: f64| l2 * mat.s_principal([lam1(l2), l2, 1.0])[1];
        let mut l2 = 0.9;
        for _ in 0..50 {
            let r = nominal(l2) + p;
            let d = (nominal(l2 + 1e-7) - nominal(l2)) / 1e-7;
            l2 -= r / d;
        }
        let expected = h * (1.0 - l2);
        let got = sim.steps[1].compression_mm;
        println!(
            "p = {p}: compression {got:.8} mm, closed form {expected:.8} mm, F_N = {:.6}",
            sim.steps[1].normal_force_n
        );
        assert!(
            (got - expected).abs() < 1e-7,
            "p = {p}: {got} vs {expected}"
        );
        assert!((sim.steps[1].normal_force_n - f).abs() < 1e-6 * f);
        assert!((sim.steps[1].center_pressure_mpa - p / lam1(l2)).abs() < 1e-3 * p);
    }
}

/// Viscoelastic relaxation under held compression. A one-branch Maxwell
/// material (γ = 2, τ = 0.5 s; the recurrence of Eq. 13) is compressed
/// homogeneously by 0.1 % in t_r = 0.01 s and held. Reference (Prony series,
/// linear viscoelasticity, ramp loading): F(t)/F_∞ = 1 + γ (τ/t_r)(1 − e^{−t_r/τ}) e^{−(t−t_r)/τ}.
/// Tolerance 0.2 % of F_∞ (the strain is small, so the material is linear
/// to about that accuracy; the hold itself is integrated exactly).
#[test]
fn viscoelastic_relaxation_under_held_compression_follows_prony_series() {
    let (l, h) = (10.0, 4.0);
    let mesh = QuadMesh::rectangle(l, h, 4, 2);
    let mat = OneMaxwell {
        eq: NeoHooke::from_e_nu(3.5, 0.45),
        gamma: 2.0,
        tau: 0.5,
    };
    let model = roller_model(&mesh, &mat);
    let params = Params {
        gap_tol_mm: 1e-10,
        penalty_mpa_per_mm: 1e5,
        max_increment: 0.05,
        ..Params::default()
    };
    let solver = Solver::new(&model, params).unwrap();
    let tr = 0.01;
    let steps = [
        Step {
            first_increment: 0.01,
            ..step("compress", tr, Vertical::Lift { lift_mm: 0.004 })
        },
        Step {
            first_increment: 0.01,
            ..step("hold", 3.0, Vertical::Lift { lift_mm: 0.0 })
        },
    ];
    let sim = solver.run(&steps, solver.initial_state(), &mut |_, _| {});
    assert!(sim.failure.is_none(), "{:?}", sim.failure);
    // long-term force: the hyperelastic response at the same stretch
    let l2 = 1.0 - 0.004 / h;
    let mut l1 = 1.0 / l2;
    for _ in 0..50 {
        let r = mat.eq.s_principal([l1, l2, 1.0])[0];
        let d = (mat.eq.s_principal([l1 + 1e-9, l2, 1.0])[0] - r) / 1e-9;
        l1 -= r / d;
    }
    let f_inf = -l2 * mat.eq.s_principal([l1, l2, 1.0])[1] * l;
    let mut worst: f64 = 0.0;
    let mut n = 0;
    for inc in sim.history.increments.iter().filter(|i| i.step == 1) {
        let t = inc.time_s - tr;
        let expected = f_inf
            * (1.0
                + mat.gamma
                    * (mat.tau / tr)
                    * (1.0 - (-tr / mat.tau).exp())
                    * (-t / mat.tau).exp());
        worst = worst.max((inc.normal_force_n - expected).abs() / f_inf);
        n += 1;
    }
    println!("relaxation: {n} increments, max |F − F_Prony| / F_inf = {worst:.2e}");
    assert!(n >= 10);
    assert!(worst < 2e-3, "relaxation error {worst}");
}

/// Volumetric locking at ν = 0.49 and ν = 0.4999: a block glued at the top and
/// pressed frictionlessly by the counter surface (p = 0.4 MPa), coarse meshes
/// against a fine F-bar reference (48 x 16). Full integration is too stiff by
/// far more than F-bar on the same coarse mesh; F-bar's error shrinks with
/// refinement. Expected (measured, printed): the F-bar error on 6 x 2 is below
/// a third of the full-integration error.
#[test]
fn fbar_removes_volumetric_locking_of_glued_block_compression() {
    let (l, h) = (30.0, 11.245);
    for &nu in &[0.49, 0.4999] {
        let mat = NeoHooke::from_e_nu(3.5, nu);
        let run = |nx: usize, ny: usize, fbar: bool| {
            let mesh = QuadMesh::rectangle(l, h, nx, ny);
            let mut model = Model::block(&mesh, &mat).unwrap();
            model.element = Quad4 { fbar };
            let solver = Solver::new(&model, Params::default()).unwrap();
            let steps = [
                step("contact", 0.01, Vertical::Lift { lift_mm: 0.05 }),
                step("loading", 1.0, Vertical::ForceRamp { to_n: 0.4 * l }),
            ];
            let sim = solver.run(&steps, solver.initial_state(), &mut |_, _| {});
            assert!(sim.failure.is_none(), "{:?}", sim.failure);
            // mean vertical displacement of the bottom face nodes
            let b = mesh.node_set("bottom").unwrap();
            b.iter().map(|&n| sim.state.u[2 * n + 1]).sum::<f64>() / b.len() as f64
        };
        let reference = run(48, 16, true);
        let fb = run(6, 2, true);
        let full = run(6, 2, false);
        let fb2 = run(12, 4, true);
        let e_fb = (fb - reference).abs() / reference;
        let e_full = (full - reference).abs() / reference;
        let e_fb2 = (fb2 - reference).abs() / reference;
        println!("nu = {nu}: reference {reference:.5} mm; 6x2 F-bar err {e_fb:.4}, full {e_full:.4}; 12x4 F-bar err {e_fb2:.4}");
        assert!(
            e_fb < e_full / 3.0,
            "nu = {nu}: F-bar {e_fb} vs full {e_full}"
        );
        assert!(e_fb2 < e_fb);
    }
}

/// Mesh refinement of the frictionless compression of the glued block (long-term
/// Yeoh of the paper, p = 0.8 MPa): meshes 6x2, 12x4, 24x8, 48x16 (h halved each
/// time). Observed order of convergence of the centre compression from
/// successive differences, q = log2(|u_h − u_h/2| / |u_h/2 − u_h/4|). Q4 gives
/// q = 2 for smooth solutions; the glued top corners are singular, so a lower
/// but positive, stable order is expected. Measured: q ≈ 0.82 and 0.85.
/// Asserted: q > 0.7 for both pairs and the two orders agree within 0.2
/// (the asymptotic range is reached).
#[test]
fn compression_displacement_converges_under_mesh_refinement() {
    use treadwear::material::Yeoh;
    use treadwear::pipeline::simulate::fe_compression;
    let yeoh = Yeoh::paper();
    let u: Vec<f64> = [(6, 2), (12, 4), (24, 8), (48, 16)]
        .iter()
        .map(|&(nx, ny)| {
            let mesh = QuadMesh::rectangle(30.0, 11.245, nx, ny);
            let (sim, _) = fe_compression(&mesh, &yeoh, 0.8).unwrap();
            sim.steps[1].compression_mm
        })
        .collect();
    let d: Vec<f64> = u.windows(2).map(|w| (w[1] - w[0]).abs()).collect();
    let q: Vec<f64> = d.windows(2).map(|w| (w[0] / w[1]).log2()).collect();
    println!("compression 6x2..48x16: {u:?} mm; differences {d:?}; observed orders {q:?}");
    assert!(q.iter().all(|&o| o > 0.7), "orders {q:?}");
    assert!((q[0] - q[1]).abs() < 0.2, "orders {q:?}");
}
