//! Wear-law extensions (`[[wear.extension]]`, the effects the discrepancy
//! loop adds): read and written back exactly, evaluated at the test's
//! condition, and applied by the wear stage.
//!
//! Independent checks: a constant extension must give exactly the wear test
//! of the plain law with k_w times f(x) (same solver, same mesh: bit for
//! bit); a run-history extension must give the cumulative mass of the
//! plain law times f(s_i) after run i (exact in the run factors, to the
//! small change of the FE wear rate over the runs in the simulation).

use std::path::{Path, PathBuf};
use treadwear::config::{ExtensionTable, StageParams, WearBasis, WearLawTable};
use treadwear::pipeline::wear::{wear, LawSource, WearReport, WearRequest};
use treadwear::wear::{history_run_factors, Algorithm, Extension, Form, NodalLaw};

fn campaign() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("samples/lab-a")
}

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("tw-ext-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn law(extension: Vec<ExtensionTable>) -> WearLawTable {
    WearLawTable {
        k_w: 3.9e-5,
        a_w: 1.0,
        basis: WearBasis::Block,
        extension,
    }
}

fn ext(covariate: &str, form: &str, x0: f64, b: f64, c: Option<f64>) -> ExtensionTable {
    ExtensionTable {
        covariate: covariate.into(),
        form: form.into(),
        x0,
        b,
        c,
    }
}

fn run(law: LawSource, runs: usize, out: &Path) -> treadwear::Result<WearReport> {
    wear(&WearRequest {
        mesh: treadwear::bench::fe::preconditioned_mesh(16, 4).unwrap(),
        mesh_source: "16 x 4 pre-conditioned block".into(),
        campaign: campaign(),
        test: "p1.2-v100".into(),
        algorithm: Algorithm::PostProcessing,
        runs: Some(runs),
        law,
        nodal_law: NodalLaw::Density,
        solver: Default::default(),
        spread_mm: 1.0,
        steady: None,
        progress: None,
        out: out.to_path_buf(),
    })
}

fn cumulative(r: &WearReport) -> Vec<f64> {
    r.runs
        .iter()
        .map(|x| x.record.cumulative_mass_loss_mg)
        .collect()
}

#[test]
fn extension_tables_are_written_and_read_back_exactly_and_bad_ones_are_refused() {
    let t = law(vec![
        ext(
            "temperature_rise_c",
            "exponential",
            12.275000000000002,
            0.0178,
            None,
        ),
        ext("pressure_mpa", "log_quadratic", 0.8, 0.3, Some(-0.12)),
    ]);
    let back = StageParams::parse(&t.to_toml(), Path::new("x.toml"))
        .unwrap()
        .wear
        .unwrap();
    assert_eq!(back, t);
    for (bad, fragment) in [
        (ext("p", "cubic", 1.0, 1.0, None), "must be one of power"),
        (ext("p", "power", -1.0, 1.0, None), "x0 = -1 must be > 0"),
        (ext("p", "power", 1.0, 1.0, Some(0.5)), "log_quadratic only"),
        (ext(" ", "power", 1.0, 1.0, None), "must name a covariate"),
    ] {
        let text = law(vec![bad]).to_toml();
        let e = StageParams::parse(&text, Path::new("bad.toml"))
            .unwrap_err()
            .to_string();
        assert!(e.contains("bad.toml") && e.contains(fragment), "{e}");
    }
    // An unknown key of an extension is an error too.
    let text = law(vec![ext("p", "power", 1.0, 1.0, None)]).to_toml() + "d = 3\n";
    assert!(StageParams::parse(&text, Path::new("k.toml")).is_err());
}

#[test]
fn history_run_factors_give_the_cumulative_wear_s_f_of_s() {
    let e = Extension {
        covariate: "sliding_distance_mm".into(),
        form: Form::Power,
        x0: 4000.0,
        b: -0.3,
        c: 0.0,
    };
    let g = history_run_factors(&[&e], 200.0, 20).unwrap();
    let mut cum = 0.0;
    for (i, gi) in g.iter().enumerate() {
        cum += gi * 200.0;
        let s = 200.0 * (i + 1) as f64;
        assert!((cum - s * e.factor(s)).abs() < 1e-9 * s, "run {}", i + 1);
    }
    // A decreasing mean rate: the first run wears most.
    assert!(g.windows(2).all(|w| w[0] > w[1]), "{g:?}");
    // b < -1 would make the cumulative wear fall: refused.
    let e = Extension { b: -1.5, ..e };
    assert!(history_run_factors(&[&e], 200.0, 5).is_err());
}

#[test]
fn a_constant_extension_is_the_plain_law_with_k_w_times_its_factor() {
    let d = scratch("constant");
    // Exponential in pressure: f = exp(b (p - x0)) at the test's p = 1.2 MPa.
    let (x0, b): (f64, f64) = (0.8, 0.7);
    let f = (b * (1.2 - x0)).exp();
    let with = run(
        LawSource::Law {
            table: law(vec![ext("pressure_mpa", "exponential", x0, b, None)]),
            source: "test".into(),
        },
        2,
        &d.join("with"),
    )
    .unwrap();
    let plain = run(
        LawSource::Values {
            k_w: 3.9e-5 * f,
            a_w: 1.0,
        },
        2,
        &d.join("plain"),
    )
    .unwrap();
    let a = &with.wear_law.extensions[0];
    assert_eq!(a.value, Some(1.2));
    assert!((a.factor.unwrap() - f).abs() < 1e-12 * f);
    assert!((with.wear_law.k_w_effective - 3.9e-5 * f).abs() < 1e-18);
    assert_eq!(cumulative(&with), cumulative(&plain));
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn a_recorded_covariate_is_taken_from_the_campaign_at_the_tests_condition() {
    let d = scratch("recorded");
    let r = run(
        LawSource::Law {
            table: law(vec![ext(
                "temperature_rise_c",
                "exponential",
                12.0,
                0.02,
                None,
            )]),
            source: "test".into(),
        },
        1,
        &d.join("w"),
    )
    .unwrap();
    // samples/lab-a/wear.csv at p = 1.2 MPa, v = 100 mm/s.
    let text = std::fs::read_to_string(campaign().join("wear.csv")).unwrap();
    let mut lines = text.lines().filter(|l| !l.starts_with('#'));
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |n: &str| header.iter().position(|h| *h == n).unwrap();
    let row: Vec<f64> = lines
        .map(|l| {
            l.split(',')
                .map(|v| v.parse().unwrap())
                .collect::<Vec<f64>>()
        })
        .find(|r| {
            (r[col("pressure_mpa")] - 1.2).abs() < 1e-9
                && (r[col("velocity_mm_s")] - 100.0).abs() < 1e-9
        })
        .unwrap();
    let expected = row[col("temperature_rise_c")];
    let a = &r.wear_law.extensions[0];
    assert_eq!(a.value, Some(expected));
    assert!(a.source.contains("wear.csv"), "{}", a.source);
    // A covariate the campaign does not record: refused, naming it.
    let e = run(
        LawSource::Law {
            table: law(vec![ext("humidity_pct", "power", 50.0, 0.5, None)]),
            source: "test".into(),
        },
        1,
        &d.join("x"),
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("humidity_pct") && e.contains("temperature_rise_c"),
        "{e}"
    );
    assert!(!d.join("x").exists(), "nothing written on error");
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn a_history_extension_scales_the_cumulative_mass_by_f_of_the_distance() {
    let d = scratch("history");
    let runs = 4;
    let e = ext("sliding_distance_mm", "power", 4000.0, -0.3, None);
    let with = run(
        LawSource::Law {
            table: law(vec![e.clone()]),
            source: "test".into(),
        },
        runs,
        &d.join("with"),
    )
    .unwrap();
    let plain = run(
        LawSource::Values {
            k_w: 3.9e-5,
            a_w: 1.0,
        },
        runs,
        &d.join("plain"),
    )
    .unwrap();
    let track = 200.0; // campaign.toml [rig] abrasive_track_mm of samples/lab-a
    let ext = e.extension();
    let (cw, cp) = (cumulative(&with), cumulative(&plain));
    for i in 0..runs {
        let s = track * (i + 1) as f64;
        let ratio = cw[i] / cp[i];
        println!(
            "run {}: with / plain = {ratio:.5}, f(s) = {:.5}",
            i + 1,
            ext.factor(s)
        );
        // The FE wear rate of the plain law changes by well under 1 % per
        // run on this block; the history factor falls from 2.46 to 1.62.
        assert!(
            (ratio / ext.factor(s) - 1.0).abs() < 0.01,
            "run {}: {ratio} vs {}",
            i + 1,
            ext.factor(s)
        );
    }
    assert_eq!(with.wear_law.extensions[0].run_factors.len(), runs);
    let _ = std::fs::remove_dir_all(&d);
}
