//! The robust photo -> contour chain on photos from the project's generator
//! (`synth`), against its exact truth, with the acceptance tolerance of the
//! benchmark: bottom-contour RMS normal distance <= 0.02 mm per photo.

use treadwear::bench::contour::{contour_errors, from_leftmost, measure_photo};
use treadwear::geometry::Contour;
use treadwear::photo::Method;
use treadwear::synth::{render_pair, CaseSpec};

#[test]
fn robust_chain_meets_the_bottom_tolerance_on_a_generated_low_resolution_pair() {
    // 20 px/mm (the benchmark's low resolution), lighting and noise nuisances.
    let mut spec = CaseSpec::new("test-20", 4242);
    spec.px_per_mm = 20.0;
    spec.vignetting = 0.2;
    spec.gradient = 0.2;
    spec.noise_sigma = 2.0;
    let pair = render_pair(&spec).unwrap();
    for (which, img) in [(0, &pair.before), (1, &pair.after)] {
        let r = measure_photo(img, &pair.truth, which, Method::Robust);
        let e = r.errors.unwrap();
        assert!(
            e.bottom_points > 200,
            "photo {which}: {} bottom points",
            e.bottom_points
        );
        assert!(
            e.bottom_rms_mm <= 0.02,
            "photo {which}: bottom rms {} mm",
            e.bottom_rms_mm
        );
        assert!(
            e.bottom_max_mm <= 0.1,
            "photo {which}: bottom max {} mm",
            e.bottom_max_mm
        );
        assert!(
            r.top_err_px.abs() < 1.0,
            "photo {which}: top {} px off",
            r.top_err_px
        );
    }
}

#[test]
fn bundled_sample_contour_matches_its_truth() {
    let dir =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("samples/lab-a/tests/p1.2-v100");
    let truth: treadwear::synth::Truth =
        serde_json::from_str(&std::fs::read_to_string(dir.join("truth.json")).unwrap()).unwrap();
    let out = std::env::temp_dir().join(format!("tw-photo-synth-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    let st = std::process::Command::new(env!("CARGO_BIN_EXE_treadwear"))
        .arg("contour")
        .arg(dir.join("before.png"))
        .args(["--length-mm", &truth.length_mm.to_string(), "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(
        st.status.success(),
        "{}",
        String::from_utf8_lossy(&st.stderr)
    );
    let csv = std::fs::read_to_string(out.join("contour.csv")).unwrap();
    let pts: Vec<[f64; 2]> = csv
        .lines()
        .skip(1)
        .map(|l| {
            let v: Vec<f64> = l.split(',').map(|x| x.parse().unwrap()).collect();
            [v[0], v[1]]
        })
        .collect();
    let e = contour_errors(
        &Contour::new(pts),
        &Contour::new(from_leftmost(&truth.before_contour_mm)),
    );
    assert!(e.bottom_rms_mm <= 0.02, "bottom rms {} mm", e.bottom_rms_mm);
    assert!((e.area_err_mm2 / e.area_mm2).abs() < 2e-3, "area {e:?}");
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("contour.json")).unwrap()).unwrap();
    let ppm = json["px_per_mm"].as_f64().unwrap();
    assert!(
        (ppm - truth.px_per_mm).abs() / truth.px_per_mm < 1e-3,
        "px/mm {ppm}"
    );
    assert!((json["top_y_px"].as_f64().unwrap() - truth.top_y_px[0]).abs() < 0.5);
    std::fs::remove_dir_all(&out).unwrap();
}
