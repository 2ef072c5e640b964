//! The README's main job: `treadwear demo` on the bundled sample runs the
//! whole chain and its figures agree with the sample's ground truth.

use std::process::Command;

fn bin() -> &'static str {
    env!("CARGO_BIN_EXE_treadwear")
}

/// Goal: the demo completes on `samples/lab-a/tests/p1.2-v100`.
/// Reference: the sample's `truth.json` (exact side-profile mass loss) and the
/// campaign's friction table. Tolerances: photo-derived mass loss within 3 %
/// (issue acceptance for photos without stuck particles); steady sliding
/// F_T/F_N within 1 % of the interpolated mu_sp, F_T being the friction force
/// on the block along the counter surface's motion (positive in sliding).
/// The sample's leading edge is at min x (generator's construction): the
/// demo detects it from the measured contour and slides in +x.
#[test]
fn demo_on_bundled_sample_matches_truth() {
    let out = std::env::temp_dir().join(format!("tw-demo-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    let st = Command::new(bin())
        .args(["demo", "--out"])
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
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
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
    assert_eq!(s["simulation"]["status"], "completed");
    assert_eq!(s["mesh"]["leading"]["side"], "min-x");
    assert_eq!(s["mesh"]["leading"]["detection"]["leading"], "min-x");
    assert_eq!(s["simulation"]["leading_edge"], "min-x");
    assert_eq!(s["simulation"]["sliding_direction"], "+x");
    let last = s["simulation"]["steps"].as_array().unwrap().last().unwrap();
    let ratio =
        last["tangential_force_n"].as_f64().unwrap() / last["normal_force_n"].as_f64().unwrap();
    let mu = s["simulation"]["mu_sp"].as_f64().unwrap();
    assert!(
        (ratio - mu).abs() / mu < 0.01,
        "F_T/F_N {ratio} vs mu_sp {mu}"
    );
    for f in [
        "index.html",
        "mesh/mesh.vtu",
        "mesh/mesh.inp",
        "photos/photos.json",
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
