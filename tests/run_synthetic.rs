//! `treadwear run` on a synthetic experiment with a known answer
//! (`treadwear samples experiment`, `synth::experiment`; Section 3.3.3).
//!
//! Goal: the comparison of `run` measures what it claims. Set-up: test
//! `p1.2-v100` of the bundled campaign, its after photo redrawn from the
//! project's own wear simulation (20 runs, 32 x 8 mesh of the truth before
//! outline) with the declared truth law (the law fitted to the campaign's
//! wear.csv, written as `truth_law.toml`), then `treadwear run --wear` on it.
//! Expected:
//! - with the truth law the simulation is exact by construction, so what is
//!   left is the photo chain: profile RMS <= 0.01 mm and photo mass within
//!   3 % of the simulated one;
//! - with k_w x 1.3 the simulation wears more, and each region's bias is the
//!   expected excess (the difference of the two generator simulations' wear
//!   profiles, region means) within 0.01 mm;
//! - the library comparison of the same contours in a mirrored frame or with
//!   the sign of the simulated wear flipped gives a clearly large error.
//!
//! Cost: two generator and two `run` wear tests of 20 runs (~20 s each on
//! an idle core); the set-up is shared by the tests of this file.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;
use treadwear::compare::{bottom_curve, compare_contours, CompareParams, LeadingEnd};
use treadwear::geometry::Contour;

const TEST: &str = "p1.2-v100";
const K_W_FACTOR: f64 = 1.3;

fn exe() -> &'static str {
    env!("CARGO_BIN_EXE_treadwear")
}

fn run_ok(args: &[&str]) -> String {
    let o = Command::new(exe()).args(args).output().unwrap();
    assert!(
        o.status.success(),
        "treadwear {args:?} failed:\n{}\n{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn json(p: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(p).unwrap()).unwrap()
}

fn points(v: &serde_json::Value) -> Vec<[f64; 2]> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|p| [p[0].as_f64().unwrap(), p[1].as_f64().unwrap()])
        .collect()
}

fn contour_csv(p: &Path) -> Contour {
    treadwear::io::read_contour_csv(p).unwrap()
}

/// Everything the tests read.
struct Setup {
    /// Generated experiment (truth law) and the one with k_w x 1.3.
    exp: PathBuf,
    exp_pert: PathBuf,
    /// `run` on `exp` with the truth law and with k_w x 1.3.
    run_truth: PathBuf,
    run_pert: PathBuf,
}

fn setup() -> &'static Setup {
    static S: OnceLock<Setup> = OnceLock::new();
    S.get_or_init(|| {
        let d = std::env::temp_dir().join(format!("treadwear-run-synth-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        let s = Setup {
            exp: d.join("exp"),
            exp_pert: d.join("exp-pert"),
            run_truth: d.join("run-truth"),
            run_pert: d.join("run-pert"),
        };
        let p = |p: &Path| p.to_str().unwrap().to_string();
        let out = run_ok(&[
            "samples",
            "experiment",
            "--campaign",
            "samples/lab-a",
            "--test",
            TEST,
            "--out",
            &p(&s.exp),
        ]);
        eprintln!("{out}");
        let law = s.exp.join("tests").join(TEST).join("truth_law.toml");
        let t = json(&s.exp.join("tests").join(TEST).join("truth.json"));
        let k_w = t["simulation"]["k_w"].as_f64().unwrap();
        let a_w = t["simulation"]["a_w"].as_f64().unwrap();
        let pert = d.join("pert_law.toml");
        std::fs::write(
            &pert,
            format!(
                "[wear]\nk_w = {:?}\na_w = {a_w:?}\nbasis = \"block\"\n",
                k_w * K_W_FACTOR
            ),
        )
        .unwrap();
        let out = run_ok(&[
            "samples",
            "experiment",
            "--campaign",
            "samples/lab-a",
            "--test",
            TEST,
            "--k-w",
            &format!("{:?}", k_w * K_W_FACTOR),
            "--a-w",
            &format!("{a_w:?}"),
            "--out",
            &p(&s.exp_pert),
        ]);
        eprintln!("{out}");
        for (dir, law) in [(&s.run_truth, &law), (&s.run_pert, &pert)] {
            let out = run_ok(&[
                "run",
                &p(&s.exp),
                "--wear",
                &p(law),
                "--jobs",
                "1",
                "--quiet",
                "--out",
                &p(dir),
            ]);
            eprintln!("{out}");
        }
        s
    })
}

fn compare_json(run: &Path) -> serde_json::Value {
    json(&run.join(TEST).join("compare/compare.json"))
}

#[test]
fn truth_law_leaves_only_the_photo_chain() {
    let s = setup();
    let c = compare_json(&s.run_truth);
    let rms = c["profile_rms_mm"].as_f64().unwrap();
    let bias = c["profile_bias_mm"].as_f64().unwrap();
    let m = &c["mass"];
    let photo_vs_sim = m["photo_vs_simulated_pct"].as_f64().unwrap();
    eprintln!(
        "truth law: profile RMS {rms:.4} mm, max {:.4} mm, bias {bias:+.4} mm, Hausdorff {:.4} mm, flagged {:.2} mm; mass simulated {:.2} mg, photo {:.2} mg ({photo_vs_sim:+.2} %), weighed {}",
        c["profile_max_mm"].as_f64().unwrap(),
        c["hausdorff_mm"].as_f64().unwrap(),
        c["flagged_length_mm"].as_f64().unwrap(),
        m["simulated_mg"].as_f64().unwrap(),
        m["photo_mg"].as_f64().unwrap(),
        m["weighed_mg"]
    );
    for r in c["regions"].as_array().unwrap() {
        eprintln!(
            "  {}: bias {:+.4} mm, RMS {:.4} mm",
            r["name"],
            r["bias_mm"].as_f64().unwrap(),
            r["rms_mm"].as_f64().unwrap()
        );
    }
    assert!(rms <= 0.01, "profile RMS {rms} mm > 0.01 mm");
    assert!(
        photo_vs_sim.abs() <= 3.0,
        "photo vs simulated mass {photo_vs_sim:+.2} % beyond 3 %"
    );
    // the weighed mass of the experiment is the simulated one
    let sw = m["simulated_vs_weighed_pct"].as_f64().unwrap();
    assert!(sw.abs() <= 0.5, "simulated vs weighed {sw:+.3} %");
    // `run` rebuilt the generator's mesh and simulation exactly
    let t = json(&s.exp.join("tests").join(TEST).join("truth.json"));
    let gen = t["simulation"]["mass_loss_mg"].as_array().unwrap();
    let gen = gen.last().unwrap().as_f64().unwrap();
    let sim = m["simulated_mg"].as_f64().unwrap();
    assert!(
        (sim - gen).abs() <= 1e-9 * gen,
        "run simulated {sim} mg, the generator {gen} mg"
    );
}

/// Mean over `xs` of the generator's simulated wear profile: bottom of the
/// rendered worn outline minus bottom of the before outline, truth frame.
fn truth_wear_mean(truth: &serde_json::Value, xs: &[f64]) -> f64 {
    let b = bottom_curve(&points(&truth["before_contour_mm"]), xs);
    let a = bottom_curve(&points(&truth["after_contour_mm"]), xs);
    let h: Vec<f64> = a.iter().zip(&b).map(|(a, b)| a - b).collect();
    h.iter().sum::<f64>() / h.len() as f64
}

#[test]
fn perturbed_law_shows_the_expected_excess_by_region() {
    let s = setup();
    let t = json(&s.exp.join("tests").join(TEST).join("truth.json"));
    let tp = json(&s.exp_pert.join("tests").join(TEST).join("truth.json"));
    let c = compare_json(&s.run_pert);
    let ct = compare_json(&s.run_truth);
    // the unflagged grid points of the comparison (a flagged section is
    // left out of the region figures, so out of the expectation too)
    let profile =
        std::fs::read_to_string(s.run_pert.join(TEST).join("compare/profile.csv")).unwrap();
    let grid: Vec<(f64, bool)> = profile
        .lines()
        .skip(1)
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            (f[0].parse().unwrap(), f[5] == "1")
        })
        .collect();
    eprintln!(
        "flagged {:.2} mm: {}",
        c["flagged_length_mm"].as_f64().unwrap(),
        c["flagged"]
    );
    let mut worst: f64 = 0.0;
    for (r, rt) in c["regions"]
        .as_array()
        .unwrap()
        .iter()
        .zip(ct["regions"].as_array().unwrap())
    {
        let (x0, x1) = (
            r["x_from_mm"].as_f64().unwrap(),
            r["x_to_mm"].as_f64().unwrap(),
        );
        let xs: Vec<f64> = grid
            .iter()
            .filter(|(x, f)| !f && *x >= x0 - 1e-9 && *x <= x1 + 1e-9)
            .map(|(x, _)| *x)
            .collect();
        let expected = truth_wear_mean(&tp, &xs) - truth_wear_mean(&t, &xs);
        let bias = r["bias_mm"].as_f64().unwrap();
        let run_diff = r["sim_mean_mm"].as_f64().unwrap() - rt["sim_mean_mm"].as_f64().unwrap();
        eprintln!(
            "k_w x {K_W_FACTOR}: {} {x0:.2}..{x1:.2} mm: bias {bias:+.4} mm, expected {expected:+.4} mm (generators), {run_diff:+.4} mm (the two runs' simulations), error {:+.4} mm",
            r["name"],
            bias - expected
        );
        assert!(
            expected > 0.02,
            "{}: the perturbation must be visible ({expected} mm)",
            r["name"]
        );
        worst = worst.max((bias - expected).abs());
    }
    assert!(
        worst <= 0.01,
        "region bias off the expected excess by {worst} mm"
    );
}

#[test]
fn wrong_frame_or_sign_gives_a_large_error() {
    let s = setup();
    let photos = s.run_truth.join(TEST).join("photos");
    let pb = contour_csv(&photos.join("before_contour.csv"));
    let pa = contour_csv(&photos.join("after_contour.csv"));
    // the generator's simulation: mesh boundary before and after the wear
    // test (truth frame, which the photo frame matches to a few µm)
    let t = json(&s.exp.join("tests").join(TEST).join("truth.json"));
    let sb = Contour::new(points(&t["simulation"]["mesh_before_mm"]));
    let sa = Contour::new(points(&t["simulation"]["mesh_after_mm"]));
    let p = CompareParams::default();
    let ok = compare_contours(&pb, &pa, &sb, &sa, LeadingEnd::MinX, &p).unwrap();
    // mirrored frame: x -> L - x for the simulation (leading edge at the
    // wrong end)
    let len = t["length_mm"].as_f64().unwrap();
    let mirror = |c: &Contour| Contour::new(c.points.iter().map(|q| [len - q[0], q[1]]).collect());
    let mir = compare_contours(&pb, &pa, &mirror(&sb), &mirror(&sa), LeadingEnd::MinX, &p).unwrap();
    // wrong sign: the simulated wear taken as growth (before and after swapped)
    let sign = compare_contours(&pb, &pa, &sa, &sb, LeadingEnd::MinX, &p).unwrap();
    // a grown simulated contour: 0.05 mm more material everywhere below
    let grown = Contour::new(sa.points.iter().map(|q| [q[0], q[1] - 0.05]).collect());
    let grow = compare_contours(&pb, &pa, &sb, &grown, LeadingEnd::MinX, &p).unwrap();
    eprintln!(
        "library: RMS {:.4} mm (right), mirrored {:.4} mm, wrong sign {:.4} mm (bias {:+.4}), grown by 0.05 mm {:.4} mm (bias {:+.4})",
        ok.profile_rms_mm,
        mir.profile_rms_mm,
        sign.profile_rms_mm,
        sign.profile_bias_mm,
        grow.profile_rms_mm,
        grow.profile_bias_mm
    );
    assert!(ok.profile_rms_mm <= 0.01, "{}", ok.profile_rms_mm);
    assert!(
        mir.profile_rms_mm > 0.05,
        "mirrored: RMS {}",
        mir.profile_rms_mm
    );
    assert!(
        sign.profile_bias_mm < -0.1,
        "wrong sign: bias {}",
        sign.profile_bias_mm
    );
    assert!(
        (grow.profile_bias_mm + 0.05).abs() <= 0.01 && grow.profile_rms_mm > 0.04,
        "grown: bias {}, RMS {}",
        grow.profile_bias_mm,
        grow.profile_rms_mm
    );
}
