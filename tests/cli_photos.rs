//! `treadwear photos` and `treadwear align` on the bundled synthetic test
//! folders (samples/lab-a/tests/*, rendered with known truth in truth.json),
//! and their errors.

use std::path::{Path, PathBuf};
use std::process::Command;
use treadwear::compare::bottom_curve;

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_treadwear"))
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("tw-cli-photos-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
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

fn read_xy(p: &Path, header: &str) -> Vec<[f64; 2]> {
    let text = std::fs::read_to_string(p).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some(header), "{}", p.display());
    lines
        .map(|l| {
            let mut it = l.split(',').map(|v| v.parse::<f64>().unwrap());
            [it.next().unwrap(), it.next().unwrap()]
        })
        .collect()
}

/// Runs `photos` on a bundled folder and checks the outputs against
/// truth.json: alignment over the block, mass loss within `mass_tol_pct`,
/// wear profile RMS within 0.01 mm.
fn check_folder(name: &str, mass_tol_pct: f64) {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("samples/lab-a/tests")
        .join(name);
    let out = tmp(name);
    let o = bin()
        .arg("photos")
        .arg(&dir)
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let truth = json(&dir.join("truth.json"));
    let r = json(&out.join("photos.json"));
    // The bundled pairs pass every plausibility check without a warning.
    assert_eq!(r["warnings"], serde_json::json!([]), "{}", r["warnings"]);
    assert!(!String::from_utf8_lossy(&o.stderr).contains("warning"));

    // Alignment: RMS over the before block's corners and centre, against the true matrix.
    let h: Vec<f64> = r["alignment"]["before_to_after"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    let t: Vec<Vec<f64>> = truth["before_to_after"]
        .as_array()
        .unwrap()
        .iter()
        .map(|row| {
            row.as_array()
                .unwrap()
                .iter()
                .map(|v| v.as_f64().unwrap())
                .collect()
        })
        .collect();
    let bpx = points(&truth["before_contour_px"]);
    let mut ss = 0.0;
    for p in &bpx {
        let e = [
            h[0] * p[0] + h[1] * p[1] + h[2],
            h[3] * p[0] + h[4] * p[1] + h[5],
        ];
        let q = [
            t[0][0] * p[0] + t[0][1] * p[1] + t[0][2],
            t[1][0] * p[0] + t[1][1] * p[1] + t[1][2],
        ];
        ss += (e[0] - q[0]).powi(2) + (e[1] - q[1]).powi(2);
    }
    let align_rms = (ss / bpx.len() as f64).sqrt();
    assert!(r["alignment"]["inliers"].as_u64().unwrap() >= 15);
    assert!(align_rms <= 0.1, "{name}: alignment RMS {align_rms} px");

    // Mass loss against the truth of the photographed profile.
    let m = r["mass_loss_mg"].as_f64().unwrap();
    let mt = truth["mass_loss_mg"].as_f64().unwrap();
    let rel = 100.0 * (m - mt) / mt;
    assert!(
        rel.abs() <= mass_tol_pct,
        "{name}: mass loss {m} vs {mt} mg ({rel:+.2} %)"
    );
    let area = r["area_mm2"].as_f64().unwrap();
    assert!((area * 20.0 * 1.12e-3 * 1000.0 - m).abs() < 1e-9 * m);

    // Wear profile against the true contours on the same grid.
    // The stated standard errors (docs/photo.md, "Uncertainty"): positive,
    // and small against the figures they qualify (edge noise of a clean
    // 25 px/mm photo: well under a micrometre per point).
    let se = r["mass_loss_se_mg"].as_f64().unwrap();
    assert!(
        se > 0.0 && se < 0.05 * m,
        "{name}: mass loss se {se} mg of {m} mg"
    );
    let prof = read_xy(&out.join("wear_profile.csv"), "x_mm,wear_mm,wear_se_mm");
    let se_col: Vec<f64> = std::fs::read_to_string(out.join("wear_profile.csv"))
        .unwrap()
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(2).unwrap().parse().unwrap())
        .collect();
    assert!(
        se_col.iter().all(|&v| v > 0.0 && v < 0.01),
        "{name}: wear_se_mm outside (0, 0.01) mm"
    );
    let xs: Vec<f64> = prof.iter().map(|p| p[0]).collect();
    let yb = bottom_curve(&points(&truth["before_contour_mm"]), &xs);
    let ya = bottom_curve(&points(&truth["after_contour_mm"]), &xs);
    let mut ss = 0.0;
    for ((p, b), a) in prof.iter().zip(&yb).zip(&ya) {
        ss += (p[1] - (a - b)).powi(2);
    }
    let prof_rms = (ss / prof.len() as f64).sqrt();
    assert!(prof.len() > 100);
    assert!(prof_rms <= 0.01, "{name}: wear profile RMS {prof_rms} mm");

    let before = read_xy(&out.join("before_contour.csv"), "x_mm,y_mm");
    let after = read_xy(&out.join("after_contour.csv"), "x_mm,y_mm");
    assert!(before.len() > 100 && after.len() > 100);
    for f in ["matches.png", "overlay.png", "after_warped.png"] {
        assert!(out.join(f).is_file(), "{f}");
    }
    println!("{name}: alignment {align_rms:.4} px, mass {rel:+.2} %, profile {prof_rms:.4} mm");
    std::fs::remove_dir_all(&out).unwrap();
}

/// Clean pair (no stuck particles): mass loss within 3 %.
#[test]
fn photos_on_bundled_clean_pair() {
    check_folder("p0.8-v10", 3.0);
}

/// Pair with three stuck particles on the worn bottom: the contour stage
/// removes them, the mass loss is within 5 % (the paper's photos were
/// 18-20 % low because particles stayed in the contour).
#[test]
fn photos_on_bundled_pair_with_particles() {
    check_folder("p1.2-v100", 5.0);
}

/// `align` on the bundled pair writes its three outputs.
#[test]
fn align_writes_outputs() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("samples/lab-a/tests/p0.8-v10");
    let out = tmp("align");
    let o = bin()
        .arg("align")
        .arg(dir.join("before.png"))
        .arg(dir.join("after.png"))
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let a = json(&out.join("alignment.json"));
    assert_eq!(a["before_to_after"].as_array().unwrap().len(), 9);
    assert!(a["inliers"].as_u64().unwrap() >= 15);
    for f in ["after_warped.png", "matches.png"] {
        assert!(out.join(f).is_file(), "{f}");
    }
    std::fs::remove_dir_all(&out).unwrap();
}

/// Photos of different scenes: exit code 2, a message naming the inlier
/// count and the likely cause, and no output folder.
#[test]
fn different_scenes_exit_2() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("samples/lab-a/tests/p0.8-v10");
    let work = tmp("scenes");
    std::fs::create_dir_all(&work).unwrap();
    // An unrelated scene of the same size: smoothed random texture.
    let (w, h) = image::image_dimensions(dir.join("before.png")).unwrap();
    let mut rng = treadwear::rng::Rng::from_state(0x1234_5678_9abc_def0);
    let noise = image::GrayImage::from_fn(w, h, |_, _| image::Luma([(rng.next_u64() >> 56) as u8]));
    let other = imageproc::filter::gaussian_blur_f32(&noise, 1.5);
    let other_path = work.join("other.png");
    image::DynamicImage::ImageLuma8(other)
        .to_rgb8()
        .save(&other_path)
        .unwrap();
    let out = work.join("out");
    let o = bin()
        .arg("align")
        .arg(dir.join("before.png"))
        .arg(&other_path)
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("inliers") && err.contains("different scenes"),
        "{err}"
    );
    assert!(!out.exists());
    std::fs::remove_dir_all(&work).unwrap();
}

/// A test folder without test.toml: exit code 2 naming the file.
#[test]
fn missing_test_toml_exit_2() {
    let work = tmp("missing");
    std::fs::create_dir_all(&work).unwrap();
    let o = bin()
        .arg("photos")
        .arg(&work)
        .arg("--out")
        .arg(work.join("out"))
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("test.toml"), "{err}");
    std::fs::remove_dir_all(&work).unwrap();
}

/// A block length in test.toml 3 % off the campaign's: the result is
/// usable, with a warning on stderr and in photos.json.
#[test]
fn a_length_off_the_campaign_warns_in_stderr_and_photos_json() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("samples/lab-a");
    let camp = tmp("warn-campaign");
    std::fs::create_dir_all(camp.join("tests/p1.2-v100")).unwrap();
    for f in ["campaign.toml", "friction.csv", "material.toml", "wear.csv"] {
        std::fs::copy(root.join(f), camp.join(f)).unwrap();
    }
    let test = camp.join("tests/p1.2-v100");
    for f in [
        "before.png",
        "after.png",
        "mass.csv",
        "truth.json",
        "test.toml",
    ] {
        std::fs::copy(root.join("tests/p1.2-v100").join(f), test.join(f)).unwrap();
    }
    let toml = std::fs::read_to_string(test.join("test.toml")).unwrap();
    assert!(toml.contains("block_length_mm = 30.0000"));
    std::fs::write(
        test.join("test.toml"),
        toml.replace("block_length_mm = 30.0000", "block_length_mm = 30.9"),
    )
    .unwrap();
    let out = tmp("warn-out");
    let o = bin()
        .arg("photos")
        .arg(&test)
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{err}");
    assert!(err.contains("warning") && err.contains("+3.0 %"), "{err}");
    let w = json(&out.join("photos.json"))["warnings"].clone();
    let w = w.as_array().unwrap();
    assert_eq!(w.len(), 1, "{w:?}");
    assert!(w[0].as_str().unwrap().contains("block_length_mm = 30.9"));
    std::fs::remove_dir_all(&camp).unwrap();
    std::fs::remove_dir_all(&out).unwrap();
}
