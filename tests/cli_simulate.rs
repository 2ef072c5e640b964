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

/// The leading edge from the contour through `treadwear mesh --leading auto`
/// to the solver's sliding direction. The bundled sample's pre-conditioned
/// outline (truth.json, leading edge at min x by construction) and its
/// mirror image (x -> x_max - x: leading edge at max x) are meshed with the
/// default `--leading auto`; the unworn `--block` rectangle is symmetric and
/// falls back to min x with a note; `--leading max-x` overrides. Expected:
/// mesh.json names the side, the LEADING node set lies on it, and
/// `simulate` (through the ramp, with friction) moves the counter surface
/// from it towards the other side ("+x" / "-x") with F_T > 0 along that
/// motion, and says whether the mesh outline agrees (a note for the override).
#[test]
fn leading_edge_from_the_contour_sets_the_sliding_direction() {
    let dir = std::env::temp_dir().join(format!("tw-cli-lead-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let truth: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string("samples/lab-a/tests/p1.2-v100/truth.json").unwrap(),
    )
    .unwrap();
    let pts: Vec<[f64; 2]> = truth["before_contour_mm"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| [p[0].as_f64().unwrap(), p[1].as_f64().unwrap()])
        .collect();
    let xmax = pts.iter().map(|p| p[0]).fold(f64::NEG_INFINITY, f64::max);
    let csv = |f: &dyn Fn(f64) -> f64| {
        let mut s = String::from("x_mm,y_mm\n");
        for p in &pts {
            s.push_str(&format!("{},{}\n", f(p[0]), p[1]));
        }
        s
    };
    std::fs::write(dir.join("orig.csv"), csv(&|x| x)).unwrap();
    std::fs::write(dir.join("mirror.csv"), csv(&|x| xmax - x)).unwrap();
    // (name, mesh arguments, leading side, direction, mesh says, simulate says)
    type Case<'a> = (&'a str, Vec<&'a str>, &'a str, &'a str, &'a str, &'a str);
    let cases: [Case; 4] = [
        (
            "orig",
            vec!["orig.csv"],
            "min-x",
            "+x",
            "detected",
            "its outline is more worn there",
        ),
        (
            "mirror",
            vec!["mirror.csv"],
            "max-x",
            "-x",
            "detected",
            "its outline is more worn there",
        ),
        (
            "block",
            vec!["--block", "30x11.245"],
            "min-x",
            "+x",
            "default",
            "not clearly asymmetric",
        ),
        (
            "override",
            vec!["orig.csv", "--leading", "max-x"],
            "max-x",
            "-x",
            "given by --leading max-x",
            "note: its outline looks more worn at min-x",
        ),
    ];
    for (name, args, side, direction, why, sim_why) in cases {
        let mesh_dir = dir.join(format!("mesh-{name}"));
        let o = bin()
            .current_dir(&dir)
            .arg("mesh")
            .args(&args)
            .args(["--nx", "20", "--ny", "6", "--out"])
            .arg(&mesh_dir)
            .output()
            .unwrap();
        assert!(
            o.status.success(),
            "{name}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        let stdout = String::from_utf8_lossy(&o.stdout);
        assert!(
            stdout.contains(&format!("leading edge at {side}")) && stdout.contains(why),
            "{name}: {stdout}"
        );
        let mj: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(mesh_dir.join("mesh.json")).unwrap())
                .unwrap();
        assert_eq!(mj["leading"]["side"], side, "{name}");
        let sim_dir = dir.join(format!("sim-{name}"));
        let o = bin()
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .args(["simulate", "--mesh"])
            .arg(mesh_dir.join("mesh.inp"))
            .args([
                "--campaign",
                "samples/lab-a",
                "--pressure",
                "1.2",
                "--velocity",
                "100",
                "--steps",
                "ramping",
                "--no-frames",
                "--out",
            ])
            .arg(&sim_dir)
            .output()
            .unwrap();
        assert!(
            o.status.success(),
            "{name}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        let stdout = String::from_utf8_lossy(&o.stdout);
        assert!(
            stdout.contains(&format!("the counter surface moves in {direction}"))
                && stdout.contains(sim_why),
            "{name}: {stdout}"
        );
        let r: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(sim_dir.join("result.json")).unwrap())
                .unwrap();
        assert_eq!(r["leading_edge"], side, "{name}");
        assert_eq!(r["sliding_direction"], direction, "{name}");
        let ramp = &r["steps"][2];
        assert_eq!(ramp["name"], "ramping");
        assert!(ramp["tangential_force_n"].as_f64().unwrap() > 0.0, "{name}");
        // the LEADING set of the mesh file lies on the named side
        let inp = std::fs::read_to_string(mesh_dir.join("mesh.inp")).unwrap();
        let mesh = treadwear::mesh::read_inp(&inp, &mesh_dir.join("mesh.inp")).unwrap();
        assert_eq!(mesh.leading_side().map(|s| s.name()), Some(side), "{name}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// A second run into the folder of an earlier, longer one replaces it
/// whole: none of the earlier run's frames stays beside the new frames.pvd.
#[test]
fn a_second_run_replaces_the_folder_of_the_first() {
    let out = std::env::temp_dir().join(format!("tw-cli-sim-again-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    let run = |steps: &str| {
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
                steps,
                "--out",
            ])
            .arg(&out)
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let mut frames: Vec<String> = std::fs::read_dir(out.join("frames"))
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        frames.sort();
        frames
    };
    let first = run("contact,loading");
    let second = run("contact");
    assert!(first.len() > second.len(), "{first:?} vs {second:?}");
    let pvd = std::fs::read_to_string(out.join("frames.pvd")).unwrap();
    for f in &second {
        assert!(pvd.contains(f.as_str()), "{f} not in frames.pvd");
    }
    assert_eq!(pvd.matches("<DataSet").count(), second.len());
    let parent = out.parent().unwrap();
    let name = out.file_name().unwrap().to_string_lossy().into_owned();
    let left: Vec<String> = std::fs::read_dir(parent)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with(&format!(".{name}.")))
        .collect();
    assert!(left.is_empty(), "left beside the output: {left:?}");
    std::fs::remove_dir_all(&out).unwrap();
}
