//! `treadwear simulate` end to end: outputs, and a clear error with exit code 2.

use std::process::Command;

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_treadwear"))
}

#[test]
fn simulate_writes_result_contact_csv_and_frames() {
    let out = std::env::temp_dir().join(format!("tw-cli-sim-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    let o = bin()
        .args([
            "simulate",
            "--block",
            "30x11.245",
            "--nx",
            "10",
            "--ny",
            "4",
            "--campaign",
            "samples/lab-a",
            "--pressure",
            "0.8",
            "--velocity",
            "100",
            "--steps",
            "contact,loading",
            "--out",
        ])
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let r: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("result.json")).unwrap()).unwrap();
    let steps = r["steps"].as_array().unwrap();
    assert_eq!(steps.len(), 2);
    assert_eq!(steps[1]["name"], "loading");
    assert!((steps[1]["normal_force_n"].as_f64().unwrap() - 0.8 * 30.0).abs() < 1e-6);
    for k in [
        "end_time_s",
        "increments",
        "newton_iterations",
        "tangential_force_n",
        "compression_mm",
        "center_pressure_mpa",
        "wall_s",
    ] {
        assert!(steps[1].get(k).is_some(), "{k}");
    }
    let csv = std::fs::read_to_string(out.join("contact.csv")).unwrap();
    assert!(csv.contains("area_ref_mm,area_cur_mm,normal_force_n,pressure_mpa"));
    assert!(out.join("frames.pvd").exists() && out.join("frames/frame_0000.vtu").exists());
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn simulate_rejects_bad_input_with_exit_code_2_and_writes_nothing() {
    let out = std::env::temp_dir().join(format!("tw-cli-sim-bad-{}", std::process::id()));
    let o = bin()
        .args([
            "simulate",
            "--block",
            "30x11.245",
            "--pressure",
            "1.2",
            "--velocity",
            "100",
            "--mu",
            "1",
            "--steps",
            "contact,flying",
            "--out",
        ])
        .arg(&out)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(e.contains("--steps") && e.contains("flying"), "{e}");
    assert!(!out.exists());
    let o = bin()
        .args([
            "simulate",
            "--mesh",
            "/nonexistent/mesh.inp",
            "--pressure",
            "1.2",
            "--velocity",
            "100",
            "--mu",
            "1",
            "--out",
        ])
        .arg(&out)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("mesh.inp"));
}
