//! `treadwear samples` run as a binary: writes test folders per docs/formats.md,
//! and bad arguments exit with code 2 leaving nothing behind.

use std::process::Command;

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_treadwear"))
}

#[test]
fn samples_cli_writes_bench_cases_and_rejects_bad_input() {
    let base = std::env::temp_dir().join(format!("tw-synth-cli-{}", std::process::id()));
    let out = base.join("bench");
    let o = bin()
        .args(["samples", "--bench-cases", "--cases", "lowres-20", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(
        stdout.contains("lowres-20") && stdout.contains("1200x800"),
        "{stdout}"
    );
    for f in ["before.png", "after.png", "test.toml", "truth.json"] {
        assert!(out.join("lowres-20").join(f).is_file(), "{f}");
    }
    let img = image::open(out.join("lowres-20/before.png")).unwrap();
    assert_eq!((img.width(), img.height()), (1200, 800));
    // unknown case, unknown campaign, bad resolution: exit 2, message, no output
    for (args, msg) in [
        (
            vec!["--bench-cases", "--cases", "nope"],
            "unknown bench case",
        ),
        (vec!["--campaign", "lab-z"], "unknown campaign"),
        (vec!["--px-per-mm", "0"], "--px-per-mm"),
        (
            vec!["--bench-cases", "--set", "bogus"],
            "must be standard, holdout or all",
        ),
    ] {
        let target = base.join("bad");
        let o = bin()
            .arg("samples")
            .args(&args)
            .arg("--out")
            .arg(&target)
            .output()
            .unwrap();
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains(msg), "{args:?}: {err}");
        assert!(!target.exists(), "{args:?} left output behind");
    }
    std::fs::remove_dir_all(&base).unwrap();
}

/// A holdout case by name through the CLI: the folder has the photos at
/// the case's size and a truth.json with the lens and the imaging options;
/// `--set` of the benchmarks rejects an unknown set with exit code 2.
#[test]
fn samples_cli_writes_a_holdout_case_and_bench_rejects_a_bad_set() {
    let base = std::env::temp_dir().join(format!("tw-synth-cli-hx-{}", std::process::id()));
    let out = base.join("hx");
    let o = bin()
        .args([
            "samples",
            "--bench-cases",
            "--set",
            "holdout",
            "--cases",
            "hx-jpeg420-33",
            "--out",
        ])
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let dir = out.join("hx-jpeg420-33");
    let img = image::open(dir.join("after.png")).unwrap();
    assert_eq!((img.width(), img.height()), (1980, 1320));
    let truth: treadwear::synth::Truth =
        serde_json::from_str(&std::fs::read_to_string(dir.join("truth.json")).unwrap()).unwrap();
    assert_eq!(truth.lens.map(|l| l.k1), Some(-0.006));
    assert!(truth.spec.imaging.as_ref().is_some_and(|i| i.chroma_420));
    assert_eq!(
        Some(truth.spec),
        treadwear::synth::find_case("hx-jpeg420-33")
    );
    for what in ["contour", "photos"] {
        let o = bin()
            .args(["bench", what, "--set", "bogus"])
            .output()
            .unwrap();
        assert_eq!(o.status.code(), Some(2), "bench {what}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains("must be standard, holdout or all"), "{err}");
    }
    std::fs::remove_dir_all(&base).unwrap();
}
