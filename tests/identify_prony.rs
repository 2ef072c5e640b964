//! Prony identification (Eq. 33-39) on a master curve generated from Table 2.
//!
//! Goal: recover the master curve from noisy data. Sketch: E'(f), E''(f) of
//! Eq. 7-8 with Table 2 and `E0 = 4 C10 (1 + ν) / γ∞` (so Eq. 39 holds for
//! the true series), 10 points per decade over 1e-3 .. 1e6 Hz (91 points,
//! the band of Section 2.3.2), each modulus multiplied by (1 + 0.02 z) with
//! z standard normal (seeded SplitMix64 + Box-Muller). Expected: Eq. 38
//! error against the noisy data <= 3 % (the noise alone contributes about
//! sqrt(2) * 2 % = 2.8 % for the true series), against the noise-free
//! curve <= 2 % (the ~29 fitted parameters pick up about
//! 2.8 % * sqrt(29/182) = 1.1 % of the noise), long-term factor satisfied,
//! band-edge moduli within 3 %. A noise-free curve is fitted to < 1 %.

use std::f64::consts::PI;
use treadwear::identify::prony::eq38_error;
use treadwear::identify::{fit_prony, master_curve, MasterPoint, PronyFitParams};
use treadwear::material::{Prony, PAPER_C10, PAPER_NU};
use treadwear::rng::Rng;

/// The crate's SplitMix64 stream with a Box-Muller normal.
struct Noise(Rng);
impl Noise {
    fn normal(&mut self) -> f64 {
        let u1 = self.0.uniform().max(1e-300);
        let u2 = self.0.uniform();
        (-2.0 * u1.ln()).sqrt() * (2.0 * PI * u2).cos()
    }
}

#[test]
fn master_curve_from_table_2_with_2_percent_noise_is_fitted_back() {
    let truth = Prony::paper();
    let e0 = 4.0 * PAPER_C10 * (1.0 + PAPER_NU) / truth.gamma_inf();
    let freqs: Vec<f64> = (0..=90)
        .map(|i| 10f64.powf(-3.0 + i as f64 / 10.0))
        .collect();
    let clean = master_curve(&truth, e0, &freqs);
    let mut rng = Noise(Rng::from_state(20210113));
    let noisy: Vec<MasterPoint> = clean
        .iter()
        .map(|p| MasterPoint {
            frequency_hz: p.frequency_hz,
            storage: p.storage * (1.0 + 0.02 * rng.normal()),
            loss: p.loss * (1.0 + 0.02 * rng.normal()),
        })
        .collect();
    let noise_floor = eq38_error(&truth, e0, &noisy);
    let fit = fit_prony(&noisy, &PronyFitParams::default()).unwrap();
    let vs_clean = eq38_error(&fit.prony, fit.e0, &clean);
    eprintln!(
        "Eq. 38: initial {:.4}, fit 1 {:.4}, paper scheme {:.4}, refined {:.4} (true series on noisy data {:.4}); vs clean {:.4}; f_inf {:.6} -> 1 in {} iterations; {} branches removed; E0 {:.3} (true {:.3})",
        fit.error_initial, fit.error_adapted, fit.error_paper, fit.error_final, noise_floor, vs_clean, fit.f_inf_initial, fit.long_term_iterations, fit.removed, fit.e0, e0
    );
    assert!(fit.error_final <= 0.03, "Eq. 38 error {}", fit.error_final);
    assert!(fit.error_final <= fit.error_paper);
    assert!(
        vs_clean <= 0.02,
        "error against the noise-free curve {vs_clean}"
    );
    // Eq. 39 holds after the loop.
    let e_inf = fit.prony.gamma_inf() * fit.e0;
    assert!((e_inf / (4.0 * PAPER_C10 * (1.0 + PAPER_NU)) - 1.0).abs() < 1e-9);
    // E0 itself is not identifiable from a band that ends at 1e6 Hz (the
    // stiffest branch of Table 2 has ωτ = 0.23 there); the band edges are.
    for &f in &[1e-3, 1e6] {
        let (s_fit, l_fit) = fit.prony.moduli(fit.e0, 2.0 * PI * f);
        let (s, l) = truth.moduli(e0, 2.0 * PI * f);
        assert!(
            (s_fit / s - 1.0).abs() < 0.03 && (l_fit / l - 1.0).abs() < 0.03,
            "f = {f}: {s_fit} vs {s}, {l_fit} vs {l}"
        );
    }
}

#[test]
fn noise_free_curve_is_fitted_closely() {
    let truth = Prony::paper();
    let e0 = 4.0 * PAPER_C10 * (1.0 + PAPER_NU) / truth.gamma_inf();
    let freqs: Vec<f64> = (0..=45)
        .map(|i| 10f64.powf(-3.0 + i as f64 / 5.0))
        .collect();
    let clean = master_curve(&truth, e0, &freqs);
    let fit = fit_prony(&clean, &PronyFitParams::default()).unwrap();
    eprintln!(
        "noise-free: Eq. 38 {:.5} (initial {:.5})",
        fit.error_final, fit.error_initial
    );
    assert!(fit.error_final < 0.01, "{}", fit.error_final);
}

#[test]
fn too_few_points_is_an_error() {
    let truth = Prony::paper();
    let data = master_curve(&truth, 100.0, &[1.0, 10.0, 100.0]);
    let e = fit_prony(&data, &PronyFitParams::default()).unwrap_err();
    assert!(e.to_string().contains("need at least"), "{e}");
}
