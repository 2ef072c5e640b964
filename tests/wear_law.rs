//! The wear law's nodal forms (Eq. 42, 59) and the multi-run wear test's
//! bookkeeping on a small block.

use treadwear::config::defaults;
use treadwear::fe::{Model, Params};
use treadwear::material::Viscoelastic;
use treadwear::mesh::QuadMesh;
use treadwear::wear::{
    run_wear_test, Algorithm, FreeEdges, InnerRule, NodalLaw, RemeshParams, WearLaw, WearTest,
};

const K_W: f64 = 3.9e-5;

#[test]
fn density_law_reproduces_the_block_law_under_uniform_contact() {
    // Uniform contact at q = μ p v over A: V̇ = ḣ A must equal k_w (μ p v A)^a_w.
    let (mu, p, v, a) = (0.9, 1.2, 100.0, 600.0);
    for a_w in [1.0, 1.2, 0.8] {
        let law = WearLaw::new(K_W, a_w, a, 20.0, NodalLaw::Density).unwrap();
        // Any tributary length: the nodal power per width is q·A0.
        for a0 in [0.3, 1.0, 2.5] {
            let q = mu * p * v;
            let h_dot = law.height_rate(q * a0, a0);
            let block = law.block_rate(mu * p * a * v);
            assert!(
                ((h_dot * a) / block - 1.0).abs() < 1e-12,
                "a_w = {a_w}, A0 = {a0}: {} vs {block}",
                h_dot * a
            );
        }
    }
}

#[test]
fn paper_nodal_form_depends_on_the_mesh_for_nonlinear_laws() {
    // Halving A0 (doubling the mesh density) at the same power density:
    // the density form's wear height is unchanged, the paper's changes by
    // 2^(1 - a_w).
    let (q, a0) = (108.0, 1.0);
    let a_w = 1.2;
    let d = WearLaw::new(K_W, a_w, 600.0, 20.0, NodalLaw::Density).unwrap();
    let p = WearLaw::new(K_W, a_w, 600.0, 20.0, NodalLaw::Paper).unwrap();
    let ratio_density = d.height_rate(q * a0 / 2.0, a0 / 2.0) / d.height_rate(q * a0, a0);
    let ratio_paper = p.height_rate(q * a0 / 2.0, a0 / 2.0) / p.height_rate(q * a0, a0);
    assert!((ratio_density - 1.0).abs() < 1e-12);
    assert!(
        (ratio_paper - 2f64.powf(1.0 - a_w)).abs() < 1e-12,
        "{ratio_paper}"
    );
    // For a_w = 1 both forms agree exactly.
    let d1 = WearLaw::new(K_W, 1.0, 600.0, 20.0, NodalLaw::Density).unwrap();
    let p1 = WearLaw::new(K_W, 1.0, 600.0, 20.0, NodalLaw::Paper).unwrap();
    assert!((d1.height_rate(50.0, 0.7) / p1.height_rate(50.0, 0.7) - 1.0).abs() < 1e-12);
}

#[test]
fn invalid_laws_are_refused() {
    assert!(WearLaw::new(-1.0, 1.0, 600.0, 20.0, NodalLaw::Density).is_err());
    assert!(WearLaw::new(K_W, 0.0, 600.0, 20.0, NodalLaw::Density).is_err());
    assert!(WearLaw::new(f64::NAN, 1.0, 600.0, 20.0, NodalLaw::Density).is_err());
}

fn small_test(algorithm: Algorithm, runs: usize) -> (QuadMesh, WearTest) {
    // The pre-conditioned outline: the unworn rectangle folds at its
    // leading corner (docs/fe.md).
    let mesh = treadwear::bench::fe::preconditioned_mesh(24, 6).unwrap();
    let rig = defaults::RIG;
    let mat = Viscoelastic::paper();
    let mut program = defaults::program(&rig, 1.2, 100.0, 0.9);
    program.area_mm = Model::block(&mesh, &mat).unwrap().top_length();
    let steps = program.steps();
    let test = WearTest {
        wear_step: steps.len() - 1,
        steps,
        runs,
        law: WearLaw::new(K_W, 1.0, 600.0, 20.0, NodalLaw::Density).unwrap(),
        run_factors: Vec::new(),
        algorithm,
        density_g_per_mm3: 1.12e-3,
        solver: Params {
            keep_frames: false,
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
        steady: None,
    };
    (mesh, test)
}

#[test]
fn post_processing_conserves_wear_and_area_and_keeps_the_top_fixed() {
    let (mesh, test) = small_test(Algorithm::PostProcessing, 2);
    let mat = Viscoelastic::paper();
    let out = run_wear_test(&mesh, &mat, &test, &mut |_, _| {}).unwrap();
    assert!(out.failure.is_none(), "{:?}", out.failure);
    assert_eq!(out.runs.len(), 2);
    let w = test.law.width_mm;
    for r in &out.runs {
        // a_w = 1: Σ V_i = k_w Σ D_i exactly (bookkeeping, 1e-9).
        let expect = K_W * r.frictional_energy_n_mm;
        assert!(
            (r.wear_volume_mm3 / expect - 1.0).abs() < 1e-9,
            "run {}: volume {} vs k_w D {}",
            r.run,
            r.wear_volume_mm3,
            expect
        );
        // Geometry follows volume: the area lost per width within 0.5 %.
        let v2 = r.wear_volume_mm3 / w;
        assert!(
            (r.mesh_area_loss_mm2 / v2 - 1.0).abs() < 5e-3,
            "run {}: area {} vs volume/width {}",
            r.run,
            r.mesh_area_loss_mm2,
            v2
        );
        // Mass = volume x ρ.
        assert!((r.mass_loss_mg - r.wear_volume_mm3 * 1.12e-3 * 1e3).abs() < 1e-12);
        assert!(r.min_scaled_jacobian > 0.4);
    }
    let top = mesh.node_set("top").unwrap();
    for &n in top {
        assert_eq!(out.mesh.nodes[n], mesh.nodes[n], "top node {n} moved");
    }
    assert!(
        (out.runs[1].cumulative_mass_loss_mg - out.runs[0].mass_loss_mg - out.runs[1].mass_loss_mg)
            .abs()
            < 1e-12
    );
}

#[test]
fn adaptive_and_post_processing_agree_on_the_mass() {
    let mat = Viscoelastic::paper();
    let (mesh, pp) = small_test(Algorithm::PostProcessing, 1);
    let (_, am) = small_test(Algorithm::Adaptive { update_every: 1 }, 1);
    let a = run_wear_test(&mesh, &mat, &pp, &mut |_, _| {}).unwrap();
    let b = run_wear_test(&mesh, &mat, &am, &mut |_, _| {}).unwrap();
    assert!(
        a.failure.is_none() && b.failure.is_none(),
        "{:?} {:?}",
        a.failure,
        b.failure
    );
    let (ma, mb) = (a.runs[0].mass_loss_mg, b.runs[0].mass_loss_mg);
    assert!((ma / mb - 1.0).abs() < 0.02, "PP {ma} mg, AM {mb} mg");
    // AM also conserves: volume = k_w x energy.
    let r = &b.runs[0];
    assert!((r.wear_volume_mm3 / (K_W * r.frictional_energy_n_mm) - 1.0).abs() < 1e-9);
    assert!((r.mesh_area_loss_mm2 / (r.wear_volume_mm3 / 20.0) - 1.0).abs() < 5e-3);
}

#[test]
fn zero_runs_is_an_error() {
    let (mesh, test) = small_test(Algorithm::PostProcessing, 0);
    let mat = Viscoelastic::paper();
    assert!(run_wear_test(&mesh, &mat, &test, &mut |_, _| {}).is_err());
}

#[test]
fn spreading_keeps_the_total_wear_and_lowers_the_edge_peak() {
    use treadwear::wear::driver::spread_volumes;
    use treadwear::wear::{tributary_lengths, Remesher};
    let mesh = treadwear::bench::fe::preconditioned_mesh(24, 6).unwrap();
    let worn = mesh.node_set("free").unwrap().to_vec();
    let rm = Remesher::new(&mesh, &worn, RemeshParams::default()).unwrap();
    let a0 = tributary_lengths(&mesh, &mesh.nodes, rm.worn());
    // A spike at one bottom node on top of a uniform wear.
    let bottom = mesh.node_set("bottom").unwrap();
    let spike = rm.worn().iter().position(|n| n == &bottom[3]).unwrap();
    let v: Vec<f64> = (0..a0.len())
        .map(|i| 1e-3 * a0[i] + if i == spike { 5e-3 } else { 0.0 })
        .collect();
    let total: f64 = v.iter().sum();
    for ell in [0.5, 1.0, 2.0] {
        let s = spread_volumes(&rm, &mesh.nodes, &a0, &v, ell);
        let t: f64 = s.iter().sum();
        assert!(
            (t / total - 1.0).abs() < 1e-12,
            "ℓ = {ell}: total {t} vs {total}"
        );
        let peak = |w: &[f64]| {
            w.iter()
                .zip(&a0)
                .filter(|(_, a)| **a > 0.0)
                .map(|(w, a)| w / a)
                .fold(0.0, f64::max)
        };
        assert!(
            peak(&s) < peak(&v),
            "ℓ = {ell}: the peak height did not fall"
        );
    }
    // ℓ = 0 is the identity.
    assert_eq!(spread_volumes(&rm, &mesh.nodes, &a0, &v, 0.0), v);
}
