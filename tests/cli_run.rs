//! `treadwear run` on the bundled campaign (both tests, every output, the
//! comparison figures) and on a campaign with broken tests: each failed
//! test is named with its file in the summary, exit code 2, the others
//! complete, and a failed test writes no folder.

use std::path::{Path, PathBuf};
use std::process::Command;

fn exe() -> &'static str {
    env!("CARGO_BIN_EXE_treadwear")
}

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("treadwear-cli-run-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn json(p: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(p).unwrap()).unwrap()
}

#[test]
fn both_tests_of_the_bundled_campaign_with_report_and_figures() {
    let d = scratch("ok");
    let out = d.join("run");
    let o = Command::new(exe())
        .args(["run", "samples/lab-a", "--runs", "3", "--quiet", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(
        o.status.success(),
        "{}\n{}",
        stdout,
        String::from_utf8_lossy(&o.stderr)
    );
    for t in ["p0.8-v10", "p1.2-v100"] {
        for f in [
            "report.html",
            "summary.json",
            "compare/compare.json",
            "compare/profile.csv",
            "photos/photos.json",
            "mesh/mesh.inp",
            "wear/wear.json",
            "wear/worn_contour.csv",
        ] {
            assert!(out.join(t).join(f).is_file(), "{t}/{f} missing");
        }
        let c = json(&out.join(t).join("compare/compare.json"));
        for k in [
            "profile_rms_mm",
            "profile_max_mm",
            "profile_bias_mm",
            "hausdorff_mm",
            "flagged_length_mm",
        ] {
            let v = c[k].as_f64().unwrap_or(f64::NAN);
            assert!(v.is_finite() && v >= -1.0, "{t}: {k} = {v}");
        }
        assert_eq!(c["regions"].as_array().unwrap().len(), 3);
        assert_eq!(c["regions"][0]["name"], "leading");
        // 3 runs of 20: the simulation has ~3/20 of the weighed loss; the
        // series compares only the weighed runs it reached (1, 2, 3).
        let series = c["mass_series"].as_array().unwrap();
        assert!(!series.is_empty() && series.len() <= 3, "{series:?}");
        let sim3 = c["mass"]["simulated_mg"].as_f64().unwrap();
        assert!(sim3 > 0.0);
        let html = std::fs::read_to_string(out.join(t).join("report.html")).unwrap();
        assert!(html.starts_with("<!doctype html>") && html.trim_end().ends_with("</html>"));
        assert!(html.matches("<svg").count() >= 5, "figures missing");
        assert!(
            !html.contains("http://")
                || html.matches("http://www.w3.org/2000/svg").count()
                    == html.matches("http://").count(),
            "the report must not load anything"
        );
        assert!(stdout.contains(&format!("{t}:")), "{stdout}");
    }
    assert!(stdout.contains("profile: RMS") && stdout.contains("mass:    simulated"));
    let s = json(&out.join("summary.json"));
    assert_eq!(s["failed"], 0);
    assert_eq!(s["tests"].as_array().unwrap().len(), 2);
    assert!(out.join("index.html").is_file());
    // The campaign-level loop is run and linked.
    assert!(out.join("loop/loop.json").is_file());
    assert!(s["loop_verdict"].as_str().is_some_and(|v| !v.is_empty()));
    assert!(std::fs::read_to_string(out.join("index.html"))
        .unwrap()
        .contains("loop/loop.html"));
    assert!(stdout.contains("loop:"));
    // lab-a's loop selects an effect: every test is rerun with the baseline
    // and the extended law (3 runs each), errors before and after.
    let l = json(&out.join("loop/loop.json"));
    assert!(!l["selected"].as_array().unwrap().is_empty());
    let tests = l["tests"].as_array().unwrap();
    assert_eq!(tests.len(), 2, "{tests:?}");
    for t in tests {
        assert_eq!(t["status"], "completed", "{t}");
        for k in [
            "mass_rel_rmse_before",
            "mass_rel_rmse_after",
            "profile_rms_before_mm",
            "profile_rms_after_mm",
        ] {
            let v = t[k].as_f64().unwrap_or(f64::NAN);
            assert!(v.is_finite() && v >= 0.0, "{}: {k} = {v}", t["name"]);
        }
        assert_eq!(t["simulated_series_after_mg"].as_array().unwrap().len(), 3);
        let name = t["name"].as_str().unwrap();
        let w = json(&out.join(format!("loop/tests/{name}/wear_after/wear.json")));
        assert!(!w["wear_law"]["extensions"].as_array().unwrap().is_empty());
        assert!(stdout.contains(&format!("{name}: mass series")), "{stdout}");
    }
    assert_eq!(s["loop_tests"].as_array().unwrap().len(), 2);
}

fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for e in std::fs::read_dir(from).unwrap() {
        let e = e.unwrap();
        let p = e.path();
        if p.is_dir() {
            copy_dir(&p, &to.join(e.file_name()));
        } else {
            std::fs::copy(&p, to.join(e.file_name())).unwrap();
        }
    }
}

#[test]
fn broken_tests_fail_alone_with_a_message_naming_the_file() {
    let d = scratch("bad");
    let camp = d.join("campaign");
    std::fs::create_dir_all(camp.join("tests")).unwrap();
    for f in ["campaign.toml", "friction.csv", "material.toml", "wear.csv"] {
        std::fs::copy(Path::new("samples/lab-a").join(f), camp.join(f)).unwrap();
    }
    let src = Path::new("samples/lab-a/tests/p1.2-v100");
    for t in ["good", "no-after", "two-blocks", "mass-down"] {
        copy_dir(src, &camp.join("tests").join(t));
    }
    std::fs::remove_file(camp.join("tests/no-after/after.png")).unwrap();
    // The after photo of another block: 27 mm instead of 30 mm long, same
    // scene and camera.
    let truth = json(&src.join("truth.json"));
    let mut spec: treadwear::synth::CaseSpec =
        serde_json::from_value(truth["spec"].clone()).unwrap();
    spec.block_length_mm = 27.0;
    let other = treadwear::synth::render_pair(&spec).unwrap();
    other
        .after
        .save(camp.join("tests/two-blocks/after.png"))
        .unwrap();
    // A weighing lower than the one before.
    let mass = std::fs::read_to_string(src.join("mass.csv")).unwrap();
    std::fs::write(
        camp.join("tests/mass-down/mass.csv"),
        mass.replace("5,1000,26.8", "5,1000,12.0"),
    )
    .unwrap();
    let out = d.join("run");
    let o = Command::new(exe())
        .arg("run")
        .arg(&camp)
        .args(["--runs", "1", "--quiet", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("3 of 4 tests failed"), "{stderr}");
    let s = json(&out.join("summary.json"));
    let by = |name: &str| -> serde_json::Value {
        s["tests"]
            .as_array()
            .unwrap()
            .iter()
            .find(|t| t["test"] == name)
            .unwrap()
            .clone()
    };
    assert_eq!(by("good")["status"], "completed");
    assert!(out.join("good/report.html").is_file());
    for (t, expect) in [
        ("no-after", "after.png"),
        ("two-blocks", "not show the same block"),
        ("mass-down", "mass.csv"),
    ] {
        let e = by(t);
        assert_eq!(e["status"], "failed", "{t}");
        let msg = e["error"].as_str().unwrap();
        assert!(msg.contains(expect), "{t}: '{msg}' lacks '{expect}'");
        assert!(!out.join(t).exists(), "{t}: a folder was written");
    }
    assert!(by("mass-down")["error"].as_str().unwrap().contains("line"));
}

#[test]
fn an_output_target_that_is_a_file_is_refused_before_any_work() {
    let d = scratch("outfile");
    let f = d.join("file");
    std::fs::write(&f, "x").unwrap();
    for (out, expect) in [
        (f.clone(), "is an existing file"),
        (f.join("sub"), "is a file"),
    ] {
        let o = Command::new(exe())
            .args(["run", "samples/lab-a", "--quiet", "--out"])
            .arg(&out)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{err}");
        assert!(err.contains(expect) && err.contains("--out"), "{err}");
        // Refused up front: no staging folder was made.
        let staged = std::fs::read_dir(&d)
            .unwrap()
            .flatten()
            .any(|e| e.file_name().to_string_lossy().contains(".partial-"));
        assert!(!staged);
    }
    assert_eq!(std::fs::read_to_string(&f).unwrap(), "x");
}
