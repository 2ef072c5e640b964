//! The wear test against the closed form of steady sliding, and where the
//! gap between them comes from.
//!
//! Closed form (linear law, a_w = 1): every run removes
//! `ρ k_w μ_sp p A L_sp` (mg ×1e-3), the steady-sliding frictional energy
//! of the whole abrasive track times k_w. The simulation dissipates less:
//! (a) the friction coefficient ramps from μ_alu to μ_sp over the first
//! 1 mm of the sand paper (`config::defaults::MU_TRANSITION_MM`), and (b)
//! when the friction rises at the start of the sand paper the block's
//! bottom shears further along with the counter surface, so the contact
//! nodes slip less than the counter surface travels. Per increment and
//! contact node i, with the counter-surface travel Δx, the node's slip s_i,
//! its normal force N_i and friction force F_i:
//! `μ_sp N_i Δx − F_i s_i = (μ_sp N_i − F_i) Δx + F_i (Δx − s_i)`:
//! the first term is the ramp (and any sticking), the second the shear.
//! Summed over the sand-paper step, the two explain the whole gap of a run
//! (an identity, checked to 1e-9), and the test prints their shares. (c)
//! The closed form's A is length x width, while the FE load is p times the
//! block's top length, which on the pre-conditioned block is a little
//! shorter. (a) + (b) + (c) of the first run explain the 20-run gap to 0.1
//! percentage point.
//! Reference for the 2 % acceptance: 20 runs at p = 1.2, v = 100 on the
//! pre-conditioned 32 x 8 mesh.

use treadwear::fe::{Action, IncrementRecord, Model, Params, Solver, State, TestProgram};
use treadwear::pipeline::wear::{wear, LawSource, WearRequest};
use treadwear::wear::{Algorithm, NodalLaw};

#[test]
fn twenty_runs_within_2_percent_of_the_closed_form_and_the_gap_explained() {
    let mesh = treadwear::bench::fe::preconditioned_mesh(32, 8).unwrap();
    let k_w = 3.874e-5;
    let out = std::env::temp_dir().join(format!("treadwear-closed-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    let r = wear(&WearRequest {
        mesh: mesh.clone(),
        mesh_source: "pre-conditioned 32x8".into(),
        campaign: "samples/lab-a".into(),
        test: "p1.2-v100".into(),
        algorithm: Algorithm::PostProcessing,
        runs: None,
        law: LawSource::Values { k_w, a_w: 1.0 },
        nodal_law: NodalLaw::Density,
        solver: Params::default(),
        spread_mm: 1.0,
        steady: None,
        progress: None,
        out: out.clone(),
    })
    .unwrap();
    let _ = std::fs::remove_dir_all(&out);
    let campaign =
        treadwear::config::Campaign::read(std::path::Path::new("samples/lab-a")).unwrap();
    let b = campaign.block;
    let l_sp = campaign.rig.abrasive_track_mm;
    let per_run = b.density_g_per_mm3
        * 1e3
        * k_w
        * r.mu_sp
        * r.pressure_mpa
        * b.length_mm
        * b.width_mm
        * l_sp;
    let n = r.runs.len();
    assert_eq!(n, 20);
    let mass = r.runs[n - 1].record.cumulative_mass_loss_mg;
    let closed = n as f64 * per_run;
    let gap = mass / closed - 1.0;
    println!(
        "20 runs: {mass:.3} mg, closed form {closed:.3} mg, gap {:+.3} %",
        100.0 * gap
    );
    assert!(gap.abs() < 0.02, "gap {gap}");

    // One run's sand-paper step, decomposed.
    let mat = campaign.material.build();
    let model = Model::block(&mesh, mat.as_ref()).unwrap();
    let mut program: TestProgram = treadwear::config::defaults::program(
        &campaign.rig,
        r.pressure_mpa,
        r.velocity_mm_s,
        r.mu_sp,
    );
    program.area_mm = model.top_length();
    let steps = program.steps();
    let sp = steps.len() - 1;
    let solver = Solver::new(
        &model,
        Params {
            keep_frames: false,
            ..Params::default()
        },
    )
    .unwrap();
    let (mut closed_w, mut dissipated, mut ramp, mut shear) = (0.0, 0.0, 0.0, 0.0);
    let mut last_xs: Option<f64> = None;
    let mut last_nf: Vec<(f64, f64)> = Vec::new();
    let mut obs = |rec: &IncrementRecord, _: &State| {
        let now: Vec<(f64, f64)> = rec
            .nodes
            .iter()
            .map(|nd| (nd.normal_force_n.abs(), nd.tangential_force_n.abs()))
            .collect();
        if rec.step == sp {
            if let Some(x0) = last_xs {
                let dx = (rec.xs_mm - x0).abs();
                for (k, nd) in rec.nodes.iter().enumerate() {
                    // Trapezoidal in time, as Eq. 47.
                    let (n0, f0) = last_nf.get(k).copied().unwrap_or((0.0, 0.0));
                    let (nf, f) = (0.5 * (n0 + now[k].0), 0.5 * (f0 + now[k].1));
                    let s = nd.slip_increment_mm.abs();
                    closed_w += r.mu_sp * nf * dx;
                    dissipated += f * s;
                    ramp += (r.mu_sp * nf - f) * dx;
                    shear += f * (dx - s);
                }
            }
        }
        last_xs = Some(rec.xs_mm);
        last_nf = now;
        Action::Continue
    };
    let o = solver.drive(&steps, solver.initial_state(), None, &mut obs);
    assert!(o.failure.is_none(), "{:?}", o.failure);
    let total_gap = closed_w - dissipated;
    println!(
        "one run, per mm of width: mu_sp N L {closed_w:.2} N mm, dissipated {dissipated:.2} N mm, gap {:.3} % = ramp/sticking {:.3} % + shear of the block {:.3} %",
        100.0 * total_gap / closed_w,
        100.0 * ramp / closed_w,
        100.0 * shear / closed_w
    );
    assert!((total_gap - ramp - shear).abs() < 1e-9 * closed_w);
    // The ramp's share is (μ_sp − μ_alu)/(2 μ_sp) · 1 mm / L_sp if nothing sticks.
    let ramp_expected = (r.mu_sp - campaign.rig.mu_aluminium) / (2.0 * r.mu_sp) * 1.0 / l_sp;
    println!(
        "ramp share expected without sticking: {:.3} %",
        100.0 * ramp_expected
    );
    assert!(ramp / closed_w >= 0.5 * ramp_expected);
    assert!(shear > 0.0);
    // The closed form's A is length x width; the FE load is p times the
    // top surface's length, which on the pre-conditioned block is shorter.
    let top = 1.0 - model.top_length() / b.length_mm;
    let explained = top + total_gap / closed_w;
    println!(
        "top surface {:.3} mm of {} mm: {:.3} %; explained {:.3} % of the 20-run gap {:.3} %",
        model.top_length(),
        b.length_mm,
        100.0 * top,
        100.0 * explained,
        -100.0 * gap
    );
    assert!(
        (explained + gap).abs() < 0.1e-2,
        "explained {explained} vs gap {gap}"
    );
    // The same energy as the wear stage's Eq. 47 (its first run).
    let d_wear = r.runs[0].record.frictional_energy_n_mm / b.width_mm;
    assert!(
        (dissipated / d_wear - 1.0).abs() < 1e-3,
        "{dissipated} vs {d_wear}"
    );
}
