//! The README's main job: `treadwear demo` on the bundled sample runs the
//! whole chain and its figures agree with the sample's ground truth.

use std::process::Command;

fn bin() -> &'static str {
    env!("CARGO_BIN_EXE_treadwear")
}

/// Goal: the demo (`treadwear run` on the bundled campaign) completes the
/// whole chain on `samples/lab-a/tests/p1.2-v100`.
/// References: the sample's `truth.json` (exact side-profile mass loss, the
/// leading edge at min x by the generator's construction) and its weighed
/// `mass.csv`. Tolerances: photo-derived mass loss within 3 % of the truth
/// (photos without stuck particles dominate the error budget); the 20-run
/// simulation with the campaign's fitted law within 5 % of the weighed
/// loss (1.6 % measured; the synthetic campaign's wear grows with the
/// surface temperature, which a linear law fitted over the whole grid
/// absorbs only on average); the comparison figures finite and the
/// regions named from the leading end.
#[test]
fn demo_on_bundled_sample_matches_truth() {
    let out = std::env::temp_dir().join(format!("tw-demo-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    let st = Command::new(bin())
        .args(["demo", "--test", "p1.2-v100", "--quiet", "--out"])
        .arg(&out)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap();
    assert!(
        st.status.success(),
        "{}",
        String::from_utf8_lossy(&st.stderr)
    );
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("p1.2-v100/summary.json")).unwrap())
            .unwrap();
    let truth: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(
            std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
                .join("samples/lab-a/tests/p1.2-v100/truth.json"),
        )
        .unwrap(),
    )
    .unwrap();
    let photo = s["photos"]["mass_loss_mg"].as_f64().unwrap();
    let exact = truth["mass_loss_mg"].as_f64().unwrap();
    assert!(
        (photo - exact).abs() / exact < 0.03,
        "photo {photo} mg vs truth {exact} mg"
    );
    assert!(s["mesh"]["min_scaled_jacobian"].as_f64().unwrap() >= 0.5);
    assert_eq!(s["mesh"]["leading"]["side"], "min-x");
    assert_eq!(s["mesh"]["leading"]["detection"]["leading"], "min-x");
    assert_eq!(s["wear"]["runs"], 20);
    assert!(s["wear"]["min_scaled_jacobian"].as_f64().unwrap() >= 0.4);
    let m = &s["compare"]["mass"];
    let pct = m["simulated_vs_weighed_pct"].as_f64().unwrap();
    assert!(pct.abs() < 5.0, "simulated vs weighed {pct} %");
    let c = &s["compare"];
    assert_eq!(c["regions"][0]["name"], "leading");
    for k in ["profile_rms_mm", "hausdorff_mm"] {
        assert!(c[k].as_f64().unwrap().is_finite(), "{k}");
    }
    for f in [
        "index.html",
        "summary.json",
        "p1.2-v100/report.html",
        "p1.2-v100/mesh/mesh.vtu",
        "p1.2-v100/mesh/mesh.inp",
        "p1.2-v100/photos/photos.json",
        "p1.2-v100/wear/mesh_runs.pvd",
    ] {
        assert!(out.join(f).is_file(), "missing {f}");
    }
    std::fs::remove_dir_all(&out).unwrap();
}

/// A campaign without the named test: exit code 2, message names the folder,
/// nothing written.
#[test]
fn demo_missing_test_is_a_clear_error() {
    let out = std::env::temp_dir().join(format!("tw-demo-bad-{}", std::process::id()));
    let st = Command::new(bin())
        .args(["demo", "--test", "no-such-test", "--out"])
        .arg(&out)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap();
    assert_eq!(st.status.code(), Some(2));
    let err = String::from_utf8_lossy(&st.stderr);
    assert!(err.contains("no-such-test"), "{err}");
    assert!(!out.exists());
}

/// The bundled sample is found when the demo runs from another folder.
#[test]
fn demo_runs_from_any_folder() {
    let cwd = std::env::temp_dir().join(format!("tw-demo-cwd-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&cwd);
    std::fs::create_dir_all(&cwd).unwrap();
    let st = Command::new(bin())
        .args([
            "demo",
            "--test",
            "p1.2-v100",
            "--runs",
            "1",
            "--quiet",
            "--out",
            "o",
        ])
        .current_dir(&cwd)
        .output()
        .unwrap();
    assert!(
        st.status.success(),
        "{}",
        String::from_utf8_lossy(&st.stderr)
    );
    assert!(cwd.join("o/p1.2-v100/report.html").is_file());
    std::fs::remove_dir_all(&cwd).unwrap();
}
