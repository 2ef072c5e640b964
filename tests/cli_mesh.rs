//! `treadwear mesh` end to end: a contour CSV and the unworn block to mesh
//! files; bad input exits with code 2 and leaves `--out` untouched.

use std::path::{Path, PathBuf};
use std::process::Command;
use treadwear::bench::mesh::{preconditioned_block, BlockShape};
use treadwear::io::write_contour_csv;

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("tw-cli-mesh-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn run(args: &[&str]) -> (i32, String, String) {
    let o = Command::new(env!("CARGO_BIN_EXE_treadwear"))
        .args(args)
        .output()
        .unwrap();
    (
        o.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&o.stdout).into(),
        String::from_utf8_lossy(&o.stderr).into(),
    )
}

fn json(p: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(p).unwrap()).unwrap()
}

#[test]
fn contour_and_block_to_mesh_files() {
    let dir = tmp("ok");
    let csv = dir.join("contour.csv");
    std::fs::write(
        &csv,
        write_contour_csv(&preconditioned_block(&BlockShape::default()).0, None),
    )
    .unwrap();
    let out = dir.join("m2");
    let (code, stdout, stderr) = run(&[
        "mesh",
        csv.to_str().unwrap(),
        "--nx",
        "25",
        "--ny",
        "9",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{stderr}");
    assert!(stdout.contains("225 CPE4"), "{stdout}");
    for f in ["mesh.vtu", "mesh.inp", "mesh.msh", "mesh.json"] {
        assert!(out.join(f).exists(), "{f}");
    }
    let j = json(&out.join("mesh.json"));
    assert_eq!(j["nodes"], 260);
    assert_eq!(j["elements"], 225);
    assert!(j["min_scaled_jacobian"].as_f64().unwrap() >= 0.5);
    // Graded sides (geometry::seed): the elements at the rounded corners
    // are up to ~1:3.5 (a short side edge on the fillet under a d = l/25
    // contact edge); the quality limit is 20.
    assert!(j["max_aspect_ratio"].as_f64().unwrap() < 5.0);
    let dev = j["spline_max_dev_mm"].as_f64().unwrap();
    let rms = j["spline_rms_dev_mm"].as_f64().unwrap();
    assert!(rms > 0.0 && rms < dev && dev < 0.1, "{dev} {rms}");
    // The .inp reads back with the solver's sets.
    let m = treadwear::mesh::read_inp(
        &std::fs::read_to_string(out.join("mesh.inp")).unwrap(),
        &out,
    )
    .unwrap();
    assert_eq!(m.node_set("bottom").unwrap().len(), 26);

    let out3 = dir.join("m3");
    let (code, _, stderr) = run(&[
        "mesh",
        csv.to_str().unwrap(),
        "--nx",
        "32",
        "--ny",
        "8",
        "--extrude",
        "20",
        "--nz",
        "20",
        "--out",
        out3.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{stderr}");
    let j = json(&out3.join("mesh.json"));
    assert_eq!(j["elements"], 5120);
    assert_eq!(j["element_type"], "C3D8");

    let outb = dir.join("block");
    let (code, _, stderr) = run(&[
        "mesh",
        "--block",
        "30x11.245",
        "--nx",
        "25",
        "--ny",
        "9",
        "--out",
        outb.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{stderr}");
    let j = json(&outb.join("mesh.json"));
    assert_eq!(j["elements"], 225);
    assert_eq!(j["min_scaled_jacobian"], 1.0);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bad_input_exits_2_and_writes_nothing() {
    let dir = tmp("bad");
    let good = write_contour_csv(&preconditioned_block(&BlockShape::default()).0, None);
    let mut lines: Vec<String> = good.lines().map(String::from).collect();
    let nan = {
        let mut l = lines.clone();
        l[5] = "1.0,NaN".into();
        l.join("\n")
    };
    let header = good.replacen("x_mm,y_mm", "x,y", 1);
    // Swap two points far apart: two segments cross.
    let crossing = {
        let (a, b) = (200, 1500);
        lines.swap(a, b);
        lines.join("\n")
    };
    let cases: Vec<(&str, Option<String>, Vec<&str>, &str)> = vec![
        ("missing", None, vec![], "No such file"),
        ("header", Some(header), vec![], "x_mm"),
        ("nan", Some(nan), vec![], "nan.csv:6:"),
        (
            "few",
            Some("x_mm,y_mm\n0,0\n1,0\n1,-1\n".into()),
            vec![],
            "at least",
        ),
        ("cross", Some(crossing), vec![], "crosses itself"),
        (
            "shape",
            Some(good.clone()),
            vec!["--min-scaled-jacobian", "0.99"],
            "badly shaped",
        ),
    ];
    for (name, text, extra, expect) in cases {
        let csv = dir.join(format!("{name}.csv"));
        if let Some(t) = text {
            std::fs::write(&csv, t).unwrap();
        }
        let out = dir.join(format!("out-{name}"));
        let mut args = vec![
            "mesh",
            csv.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ];
        args.extend(extra);
        let (code, _, stderr) = run(&args);
        assert_eq!(code, 2, "{name}: {stderr}");
        assert!(stderr.contains(expect), "{name}: {stderr}");
        assert!(!out.exists(), "{name}: output folder was created");
    }
    let (code, _, stderr) = run(&[
        "mesh",
        "--block",
        "30by11",
        "--out",
        dir.join("o").to_str().unwrap(),
    ]);
    assert_eq!(code, 2);
    assert!(stderr.contains("LENGTHxHEIGHT"), "{stderr}");
    let _ = std::fs::remove_dir_all(&dir);
}
