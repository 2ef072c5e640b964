//! CLI test of `treadwear contour`: runs the built binary on a generated side
//! photo and on each kind of bad input.

use std::path::{Path, PathBuf};
use std::process::Command;
use treadwear::photo::testscene::Scene;

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_treadwear"))
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("tw-cli-contour-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Runs `treadwear contour` and returns (exit code, stderr).
fn contour(photo: &Path, extra: &[&str], out: &Path) -> (i32, String) {
    let o = bin()
        .arg("contour")
        .arg(photo)
        .args(extra)
        .arg("--out")
        .arg(out)
        .output()
        .unwrap();
    (
        o.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

#[test]
fn contour_of_a_generated_photo_writes_csv_json_and_stage_images() {
    let d = tmp("ok");
    let s = Scene::default();
    let photo = d.join("before.png");
    s.render().save(&photo).unwrap();
    let out = d.join("out");
    let length_mm = 12.0;
    let (code, err) = contour(&photo, &["--length-mm", "12", "--debug-images"], &out);
    assert_eq!(code, 0, "{err}");
    let csv = std::fs::read_to_string(out.join("contour.csv")).unwrap();
    let mut lines = csv.lines();
    assert_eq!(lines.next(), Some("x_mm,y_mm"));
    let pts: Vec<[f64; 2]> = lines
        .map(|l| {
            let v: Vec<f64> = l.split(',').map(|x| x.parse().unwrap()).collect();
            [v[0], v[1]]
        })
        .collect();
    let n = pts.len();
    let area: f64 = 0.5
        * (0..n)
            .map(|i| pts[i][0] * pts[(i + 1) % n][1] - pts[(i + 1) % n][0] * pts[i][1])
            .sum::<f64>();
    assert!(area > 0.0, "counter-clockwise");
    let ppm_true = (s.x1 - s.x0) / length_mm;
    let rho = s.corner_radius;
    let exact_px =
        (s.x1 - s.x0) * (s.bottom - s.top) - 2.0 * rho * rho * (1.0 - std::f64::consts::FRAC_PI_4);
    let exact_mm2 = exact_px / (ppm_true * ppm_true);
    assert!(
        (area - exact_mm2).abs() / exact_mm2 < 1e-2,
        "area {area} vs {exact_mm2}"
    );
    let xmin = pts.iter().map(|p| p[0]).fold(f64::INFINITY, f64::min);
    let xmax = pts.iter().map(|p| p[0]).fold(f64::NEG_INFINITY, f64::max);
    let ymax = pts.iter().map(|p| p[1]).fold(f64::NEG_INFINITY, f64::max);
    let ymin = pts.iter().map(|p| p[1]).fold(f64::INFINITY, f64::min);
    // x = 0 and x = length at the walls' extreme points, read off the wall
    // lines (Section 2.5.2 with fitted walls): the contour's own extreme
    // points are within a quarter pixel of them.
    let qpx = 0.25 / ppm_true;
    assert!(
        xmin.abs() < qpx && (xmax - length_mm).abs() < qpx && ymax.abs() < 1e-9,
        "x {xmin}..{xmax}, top {ymax}"
    );
    let h_mm = (s.bottom - s.top) / ppm_true;
    assert!((ymin + h_mm).abs() < 0.02, "height {ymin} vs {}", -h_mm);
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("contour.json")).unwrap()).unwrap();
    let ppm = json["px_per_mm"].as_f64().unwrap();
    assert!(
        (ppm - ppm_true).abs() / ppm_true < 2e-3,
        "px/mm {ppm} vs {ppm_true}"
    );
    assert!((json["top_y_px"].as_f64().unwrap() - s.top).abs() < 0.25);
    assert_eq!(json["method"], "robust");
    // Stated standard error of the bottom (edge noise, Eq. (1) of
    // robust/edge_se.rs): for noise 0.015 on a contrast of ~0.6 a few
    // hundredths of a pixel, i.e. positive and well below 0.1 px.
    let se_mm = json["bottom_rms_se_mm"].as_f64().unwrap();
    assert!(se_mm > 0.0 && se_mm * ppm < 0.1, "bottom_rms_se_mm {se_mm}");
    assert!(json["stage_wall_s"].as_object().unwrap().len() >= 5);
    let stages: Vec<String> = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with("stage_") && n.ends_with(".png"))
        .collect();
    assert_eq!(stages.len(), 5, "{stages:?}");
    // Without --debug-images: the same contour, no stage images.
    let out_plain = d.join("out-plain");
    let (code, err) = contour(&photo, &["--length-mm", "12"], &out_plain);
    assert_eq!(code, 0, "{err}");
    assert_eq!(
        std::fs::read_to_string(out_plain.join("contour.csv")).unwrap(),
        csv
    );
    let pngs = std::fs::read_dir(&out_plain)
        .unwrap()
        .filter(|e| e.as_ref().unwrap().path().extension() == Some("png".as_ref()))
        .count();
    assert_eq!(pngs, 0);
    // The paper chain runs too (whatever its accuracy) and names itself.
    let out2 = d.join("out-paper");
    let (code, err) = contour(
        &photo,
        &["--length-mm", "12", "--method", "paper", "--top-y", "42.5"],
        &out2,
    );
    if code == 0 {
        let j: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(out2.join("contour.json")).unwrap())
                .unwrap();
        assert_eq!(j["method"], "paper");
        assert_eq!(j["top_y_px"].as_f64(), Some(42.5));
    } else {
        assert_eq!(code, 2);
        assert!(err.contains("paper chain"), "{err}");
        assert!(!out2.exists());
    }
    std::fs::remove_dir_all(&d).unwrap();
}

fn assert_bad(d: &Path, photo: &Path, extra: &[&str], expect: &[&str]) {
    let out = d.join("out");
    let (code, err) = contour(photo, extra, &out);
    assert_eq!(code, 2, "{err}");
    for e in expect {
        assert!(err.contains(e), "stderr {err:?} lacks {e:?}");
    }
    assert!(!out.exists(), "no partial output");
    let left: Vec<_> = std::fs::read_dir(d)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.contains("partial"))
        .collect();
    assert!(left.is_empty(), "staging left behind: {left:?}");
}

#[test]
fn bad_inputs_give_exit_code_2_a_clear_message_and_no_output() {
    let d = tmp("bad");
    let text = d.join("notes.png");
    std::fs::write(&text, "this is not an image\n").unwrap();
    assert_bad(
        &d,
        &text,
        &["--length-mm", "30"],
        &["notes.png", "not a PNG or JPEG"],
    );

    let good = d.join("good.png");
    Scene::default().render().save(&good).unwrap();
    let bytes = std::fs::read(&good).unwrap();
    let corrupt = d.join("corrupt.png");
    std::fs::write(&corrupt, &bytes[..bytes.len() / 3]).unwrap();
    assert_bad(
        &d,
        &corrupt,
        &["--length-mm", "30"],
        &["corrupt.png", "damaged"],
    );

    let flat = d.join("board.png");
    image::RgbImage::from_pixel(200, 120, image::Rgb([120, 105, 50]))
        .save(&flat)
        .unwrap();
    assert_bad(
        &d,
        &flat,
        &["--length-mm", "30"],
        &["board.png", "no block found"],
    );

    let black = d.join("black.png");
    image::RgbImage::new(200, 120).save(&black).unwrap();
    assert_bad(
        &d,
        &black,
        &["--length-mm", "30"],
        &["black.png", "all black"],
    );

    assert_bad(
        &d,
        &good,
        &["--length-mm", "30", "--seed-px", "5,5"],
        &["good.png", "outside the block"],
    );
    for l in ["0", "-3"] {
        assert_bad(
            &d,
            &good,
            &["--length-mm", l],
            &["--length-mm", "good.png", "positive"],
        );
    }
    assert_bad(
        &d,
        &d.join("missing.png"),
        &["--length-mm", "30"],
        &["missing.png"],
    );
    std::fs::remove_dir_all(&d).unwrap();
}
