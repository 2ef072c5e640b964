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
