//! `treadwear wear` end to end on the bundled campaign, and its bad inputs:
//! each a clear message, exit code 2, nothing written.

use std::path::{Path, PathBuf};
use std::process::Command;

fn exe() -> &'static str {
    env!("CARGO_BIN_EXE_treadwear")
}

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("treadwear-cli-wear-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// A 24 x 6 mesh of the pre-conditioned block outline (the unworn
/// rectangle folds at its leading corner, see docs/fe.md).
fn mesh(dir: &Path) -> PathBuf {
    let m = treadwear::bench::fe::preconditioned_mesh(24, 6).unwrap();
    let p = dir.join("mesh.inp");
    std::fs::write(&p, treadwear::mesh::write_inp(&m)).unwrap();
    p
}

fn wear(args: &[&str], mesh: &Path, out: &Path) -> std::process::Output {
    Command::new(exe())
        .arg("wear")
        .arg("--mesh")
        .arg(mesh)
        .args(args)
        .arg("--out")
        .arg(out)
        .output()
        .unwrap()
}

#[test]
fn two_runs_write_every_output_and_conserve_the_wear() {
    let d = scratch("ok");
    let m = mesh(&d);
    let out = d.join("w");
    let o = wear(
        &[
            "--campaign",
            "samples/lab-a",
            "--test",
            "p1.2-v100",
            "--runs",
            "2",
            "--k-w",
            "3.9e-5",
        ],
        &m,
        &out,
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for f in [
        "wear.json",
        "worn_contour.csv",
        "contour_run_1.csv",
        "contour_run_2.csv",
        "nodal_power.csv",
        "mass.csv",
        "mesh_run_2.vtu",
        "mesh_runs.pvd",
    ] {
        assert!(out.join(f).exists(), "{f} missing");
    }
    let j: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("wear.json")).unwrap()).unwrap();
    assert_eq!(j["status"], "completed");
    let runs = j["runs"].as_array().unwrap();
    assert_eq!(runs.len(), 2);
    for r in runs {
        let v = r["wear_volume_mm3"].as_f64().unwrap();
        let e = r["frictional_energy_n_mm"].as_f64().unwrap();
        assert!((v / (3.9e-5 * e) - 1.0).abs() < 1e-9, "volume {v} vs k_w D");
    }
    // mass.csv reads back as a test's mass series: cumulative = Σ runs.
    let mass = std::fs::read_to_string(out.join("mass.csv")).unwrap();
    let last: Vec<f64> = mass
        .lines()
        .last()
        .unwrap()
        .split(',')
        .map(|x| x.parse().unwrap())
        .collect();
    let sum: f64 = runs
        .iter()
        .map(|r| r["mass_loss_mg"].as_f64().unwrap())
        .sum();
    assert!((last[2] - sum).abs() < 1e-9 * sum);
}

#[test]
fn bad_inputs_exit_2_and_write_nothing() {
    let d = scratch("bad");
    let m = mesh(&d);
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (
            vec![
                "--campaign",
                "samples/lab-a",
                "--test",
                "no-such-test",
                "--k-w",
                "3e-5",
            ],
            "test.toml",
        ),
        (
            vec![
                "--campaign",
                "samples/lab-a",
                "--test",
                "p1.2-v100",
                "--runs",
                "0",
                "--k-w",
                "3e-5",
            ],
            "at least one run",
        ),
        (
            vec![
                "--campaign",
                "samples/lab-a",
                "--test",
                "p1.2-v100",
                "--k-w=-1e-5",
            ],
            "k_w",
        ),
        (
            // A negative number as its own argument reaches the check
            // (an exponent form needs `--k-w=-1e-5`: clap reads `-1e-5`
            // as short flags).
            vec![
                "--campaign",
                "samples/lab-a",
                "--test",
                "p1.2-v100",
                "--k-w",
                "-0.00001",
            ],
            "k_w",
        ),
    ];
    // A campaign copy with a test outside the friction grid (p = 3 MPa).
    let camp = d.join("campaign");
    std::fs::create_dir_all(camp.join("tests/p3-v100")).unwrap();
    for f in ["campaign.toml", "friction.csv", "material.toml", "wear.csv"] {
        std::fs::copy(Path::new("samples/lab-a").join(f), camp.join(f)).unwrap();
    }
    std::fs::write(
        camp.join("tests/p3-v100/test.toml"),
        "pressure_mpa = 3.0\nvelocity_mm_s = 100.0\nruns = 2\n",
    )
    .unwrap();
    let camp_s = camp.display().to_string();
    let mut cases = cases;
    cases.push((
        vec![
            "--campaign",
            camp_s.as_str(),
            "--test",
            "p3-v100",
            "--k-w",
            "3e-5",
        ],
        "outside the friction grid",
    ));
    for (i, (args, expect)) in cases.iter().enumerate() {
        let out = d.join(format!("out{i}"));
        let o = wear(args, &m, &out);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(
            err.contains(expect),
            "{args:?}: message '{err}' lacks '{expect}'"
        );
        assert!(!out.exists(), "{args:?}: {} was written", out.display());
    }
}

/// Reads `wear.json` of a failed test and checks what it keeps: status,
/// error, the completed runs numbered 1..n with their figures, and the
/// per-run outputs of exactly those runs. Returns n.
fn check_failed_report(out: &Path, k_w: f64, message: &str) -> usize {
    let j: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("wear.json")).unwrap()).unwrap();
    assert_eq!(j["status"], "failed");
    let error = j["error"].as_str().expect("error is a string");
    assert!(
        message.contains(error),
        "stderr '{message}' lacks the error '{error}'"
    );
    let runs = j["runs"].as_array().unwrap();
    for (i, r) in runs.iter().enumerate() {
        assert_eq!(r["run"].as_u64(), Some(i as u64 + 1));
        let v = r["wear_volume_mm3"].as_f64().unwrap();
        let e = r["frictional_energy_n_mm"].as_f64().unwrap();
        assert!((v / (k_w * e) - 1.0).abs() < 1e-9, "volume {v} vs k_w D");
    }
    let n = runs.len();
    let mass = std::fs::read_to_string(out.join("mass.csv")).unwrap();
    let rows = mass
        .lines()
        .filter(|l| !l.starts_with('#') && !l.starts_with("run"))
        .count();
    assert_eq!(rows, n, "mass.csv rows");
    for k in 1..=n {
        assert!(out.join(format!("contour_run_{k}.csv")).exists());
    }
    assert!(!out.join(format!("contour_run_{}.csv", n + 1)).exists());
    assert!(out.join("worn_contour.csv").exists());
    n
}

#[test]
fn a_wear_that_inverts_the_mesh_exits_2_and_keeps_the_runs_done() {
    let d = scratch("fail");
    let m = mesh(&d);
    // k_w = 2e-3 (50x the campaign's fit: ~1 mm of wear per run) wears the
    // leading corner so far that its first element folds in the sand-paper
    // step of a later run; k_w = 1e-2 distorts it in the first run's
    // re-meshing (scaled Jacobian < 0.2), before any run is complete.
    for (k_w, runs, at_least) in [(2e-3, 8, 1), (1e-2, 3, 0)] {
        let out = d.join(format!("w{k_w}"));
        let o = wear(
            &[
                "--campaign",
                "samples/lab-a",
                "--test",
                "p1.2-v100",
                "--runs",
                &runs.to_string(),
                "--k-w",
                &k_w.to_string(),
            ],
            &m,
            &out,
        );
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "k_w = {k_w}: {err}");
        assert!(
            err.contains("wear.json") && err.contains("\"status\": \"failed\""),
            "k_w = {k_w}: the message does not point to the report: {err}"
        );
        let n = check_failed_report(&out, k_w, &err);
        assert!(
            n >= at_least && n < runs,
            "k_w = {k_w}: {n} runs completed of {runs}"
        );
        // The message says which run failed and how many were kept.
        assert!(err.contains(&format!("run {}:", n + 1)), "{err}");
        match n {
            0 => assert!(err.contains("no run completed"), "{err}"),
            1 => assert!(err.contains("the run before is"), "{err}"),
            n => assert!(err.contains(&format!("the {n} runs before are")), "{err}"),
        }
    }
}
