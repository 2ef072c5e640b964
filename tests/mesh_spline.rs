//! Verification of the smoothing spline (geometry::bspline) on a noisy circle.
//!
//! Goal: the P-spline meets the smoothing budget s (Dierckx's condition
//! RSS = s) and its error against the true curve behaves as smoothing theory
//! says: too small a budget follows the scatter, the noise-level budget
//! s = m sigma^2 is best, a larger budget flattens the curve (error grows
//! like sqrt(s/m - sigma^2)).
//! Sketch: circle R = 5 mm, m = 2000 points (0.016 mm apart, like a photo
//! contour at 60 px/mm), scatter sigma = 0.004 mm along the normal (0.25 px).

use treadwear::bench::mesh::Noise;
use treadwear::geometry::{estimate_noise, fit_smoothing_spline, Contour, SmoothingParams};

const R: f64 = 5.0;
const M: usize = 2000;
const SIGMA: f64 = 0.004;

fn noisy_circle() -> Contour {
    let mut noise = Noise::new(7);
    Contour::new(
        (0..M)
            .map(|k| {
                let a = std::f64::consts::TAU * k as f64 / M as f64;
                let r = R + SIGMA * noise.normal();
                [r * a.cos(), r * a.sin()]
            })
            .collect(),
    )
}

/// RMS radial error of the spline against the true circle (4000 samples).
fn error_vs_truth(c: &Contour, s: f64) -> (f64, f64) {
    let fit = fit_smoothing_spline(
        c,
        &SmoothingParams {
            smoothing: Some(s),
            ..SmoothingParams::default()
        },
    )
    .unwrap();
    let pts = fit.spline.sample(4000);
    let e2: f64 = pts
        .iter()
        .map(|p| (p[0].hypot(p[1]) - R).powi(2))
        .sum::<f64>()
        / 4000.0;
    (e2.sqrt(), fit.rss)
}

#[test]
fn noise_estimate_recovers_sigma() {
    let est = estimate_noise(&noisy_circle().points);
    assert!(
        (est - SIGMA).abs() < 0.1 * SIGMA,
        "estimated {est}, true {SIGMA}"
    );
}

#[test]
fn error_against_truth_falls_to_the_noise_budget_then_grows() {
    let c = noisy_circle();
    let base = M as f64 * SIGMA * SIGMA;
    let factors = [0.6, 0.8, 1.0, 3.0, 10.0, 30.0];
    let mut errs = Vec::new();
    for f in factors {
        let (e, rss) = error_vs_truth(&c, f * base);
        eprintln!(
            "s = {f} m sigma^2: error vs truth {:.5} mm, rss/s = {:.5}",
            e,
            rss / (f * base)
        );
        assert!(
            (rss - f * base).abs() < 1e-3 * f * base,
            "budget not met: rss {rss}, s {}",
            f * base
        );
        errs.push(e);
    }
    // At the noise budget the curve is recovered far below the scatter.
    assert!(
        errs[2] < 0.35 * SIGMA,
        "error at s = m sigma^2: {}",
        errs[2]
    );
    // Smaller budgets follow the scatter: error falls as s grows to m sigma^2
    // (with one knot span per 2 points the least-squares spline has
    // RSS ~ m sigma^2 / 2, the smallest budget that can be met).
    assert!(errs[0] > errs[1] && errs[1] > errs[2], "{errs:?}");
    // Larger budgets flatten the curve: error grows monotonically, and like
    // sqrt(s/m - sigma^2) (= 3 sigma at s = 10 m sigma^2, within 25 %).
    assert!(
        errs[2] < errs[3] && errs[3] < errs[4] && errs[4] < errs[5],
        "{errs:?}"
    );
    let expect = (10.0f64 - 1.0).sqrt() * SIGMA;
    assert!(
        (errs[4] - expect).abs() < 0.25 * expect,
        "{} vs {expect}",
        errs[4]
    );
}

#[test]
fn default_budget_reports_deviation_at_the_noise_level() {
    let c = noisy_circle();
    let fit = fit_smoothing_spline(&c, &SmoothingParams::default()).unwrap();
    // Distances of the data from the curve: RMS ~ sigma, max a few sigma.
    assert!(
        (fit.rms_dev_mm - SIGMA).abs() < 0.15 * SIGMA,
        "{}",
        fit.rms_dev_mm
    );
    assert!(
        fit.max_dev_mm > 2.0 * SIGMA && fit.max_dev_mm < 6.0 * SIGMA,
        "{}",
        fit.max_dev_mm
    );
    // Area against the exact circle (radial bias << sigma).
    let tau = std::f64::consts::TAU;
    assert!(
        (fit.spline.signed_area() - 0.5 * tau * R * R).abs() < tau * R * 0.3 * SIGMA,
        "{}",
        fit.spline.signed_area()
    );
    // Projection of an outside point.
    let (t, d) = fit.spline.closest([0.0, 8.0]);
    assert!((d - 3.0).abs() < 3.0 * SIGMA, "{d}");
    assert!((t - 0.25).abs() < 0.01, "{t}");
}
