//! Verification of the generalized Maxwell law (Hartung et al. 2021,
//! Eq. 7-14) against the Prony series and the storage and loss moduli.

use nalgebra::Matrix3;
use std::f64::consts::PI;
use treadwear::material::{Material, Prony, Viscoelastic, PAPER_C10, PAPER_NU};

#[allow(non_snake_case)]
fn shear(g: f64) -> Matrix3<f64> {
    let F = Matrix3::new(1.0, g, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0);
    F.transpose() * F
}

/// Step strain, then hold.
///
/// Goal: the stress relaxes as the Prony series. Sketch: from the relaxed
/// state, a 20 % simple shear (finite strain) is applied in one increment of
/// length t_r = 1e-10 s and held; the hold is integrated with increments
/// that vary over 12 decades. Reference: the convolution of Eq. 13 for a
/// driving stress that rises linearly during t_r and then stays constant,
///   S(t) = S_vol + S_eq [1 + Σ (γ_k/γ∞) (τ_k/t_r)(1 - e^{-t_r/τ_k}) e^{-(t-t_r)/τ_k}],
/// which for t_r -> 0 is the relaxation function S_eq g(t)/γ∞ with
/// g(t) = γ∞ + Σ γ_k e^{-t/τ_k}. Expected: 1e-10 relative agreement with
/// the exact convolution (the recurrence is exact for piecewise-linear
/// driving stress), and 1e-2 with the t_r -> 0 Prony series (the ramp
/// correction is at most t_r/(2 τ_15) ≈ 1.3e-3).
#[test]
#[allow(non_snake_case)]
fn step_strain_relaxes_as_the_prony_series() {
    let law = Viscoelastic::paper();
    let p = law.prony().clone();
    let gi = p.gamma_inf();
    let n = law.history_len();
    let C = shear(0.2);
    let S_eq = law.long_term().isochoric_stress(&C);
    let (S_long, _) = law.long_term().update(&C, 0.0, &[], &mut []);
    let S_vol = S_long - S_eq;
    let tr = 1e-10;
    let mut h = vec![0.0; n];
    law.init_history(&mut h);
    let mut h_new = vec![0.0; n];
    let (mut S, _) = law.update(&C, tr, &h, &mut h_new);
    std::mem::swap(&mut h, &mut h_new);
    let mut t = tr;
    let mut checked = 0;
    // 3 increments per decade from 1e-10 s to 1e4 s.
    for e in 0..42 {
        let t_next = 1e-10 * 10f64.powf((e + 1) as f64 / 3.0);
        let dt = t_next - t;
        S = law.update(&C, dt, &h, &mut h_new).0;
        std::mem::swap(&mut h, &mut h_new);
        t = t_next;
        let mut exact = 1.0;
        for (g, tau) in p.gamma().iter().zip(p.tau()) {
            exact += g / gi * (tau / tr) * (-(tr / tau)).exp_m1().abs() * (-(t - tr) / tau).exp();
        }
        let want = S_vol + S_eq * exact;
        let prony = S_vol + S_eq * (p.relaxation(t) / gi);
        let scale = want.amax();
        assert!(
            (S - want).amax() <= 1e-10 * scale,
            "t = {t:e}: S12 = {} vs {}",
            S[(0, 1)],
            want[(0, 1)]
        );
        assert!(
            (S - prony).amax() <= 1e-2 * prony.amax(),
            "t = {t:e}: vs Prony"
        );
        checked += 1;
    }
    assert_eq!(checked, 42);
    // Fully relaxed: the long-term (Table 1) response.
    assert!((S - S_long).amax() <= 1e-3 * S_long.amax());
}

/// Small-amplitude harmonic shear: storage and loss moduli.
///
/// Goal: the finite-strain law reproduces E'(ω), E''(ω) of Eq. 7-8 with
/// `E∞ = γ∞ E0 = 4 C10 (1 + ν)` (Eq. 39), which pins down the γ reading of
/// `Viscoelastic`. Sketch: simple shear γ(t) = γ̂ sin ωt, γ̂ = 1e-4, from
/// rest; 256 increments per cycle (the recurrence is exact for the
/// piecewise-linear history; interpolating the sine costs (π/256)²/3 ≈ 5e-5
/// of the amplitude), 40 cycles; the last 8 cycles (steady state: the
/// transient of branch k decays as e^{-t/τ_k} and is orthogonal to sin/cos
/// to order 1/(ωτ_k)) are projected onto sin and cos: G' = S12·sin,
/// G'' = S12·cos amplitudes / γ̂, and E = 2 (1 + ν) G (J = 1 in simple shear,
/// the volumetric part does not enter). Frequencies: one per decade,
/// 1e-3 .. 1e6 Hz. Tolerance 0.5 % on each of E', E''.
#[test]
#[allow(non_snake_case)]
fn harmonic_shear_reproduces_storage_and_loss_moduli_of_eq_7_8() {
    let law = Viscoelastic::paper();
    let p = law.prony().clone();
    let e_inf = 4.0 * PAPER_C10 * (1.0 + PAPER_NU);
    let e0 = e_inf / p.gamma_inf();
    let n = law.history_len();
    let amp = 1e-4;
    let steps = 256;
    let cycles = 40;
    let avg = 8;
    for dec in -3..=6 {
        let f = 10f64.powi(dec);
        let omega = 2.0 * PI * f;
        let dt = 1.0 / (f * steps as f64);
        let mut h = vec![0.0; n];
        let mut h_new = vec![0.0; n];
        let (mut a_sin, mut a_cos) = (0.0, 0.0);
        for s in 1..=steps * cycles {
            let t = s as f64 * dt;
            let g = amp * (omega * t).sin();
            let (S, _) = law.update(&shear(g), dt, &h, &mut h_new);
            std::mem::swap(&mut h, &mut h_new);
            if s > steps * (cycles - avg) {
                a_sin += S[(0, 1)] * (omega * t).sin();
                a_cos += S[(0, 1)] * (omega * t).cos();
            }
        }
        let m = (steps * avg) as f64;
        let g1 = 2.0 * a_sin / m / amp;
        let g2 = 2.0 * a_cos / m / amp;
        let (e1, e2) = (2.0 * (1.0 + PAPER_NU) * g1, 2.0 * (1.0 + PAPER_NU) * g2);
        let (w1, w2) = p.moduli(e0, omega);
        let (r1, r2) = (e1 / w1 - 1.0, e2 / w2 - 1.0);
        eprintln!(
            "f = {f:7.0e} Hz: E' = {e1:10.4} MPa ({r1:+.1e}), E'' = {e2:10.4} MPa ({r2:+.1e})"
        );
        assert!(
            r1.abs() < 5e-3 && r2.abs() < 5e-3,
            "f = {f:e} Hz: E' = {e1} (Eq. 7: {w1}, {r1:+.2e}), E'' = {e2} (Eq. 8: {w2}, {r2:+.2e})"
        );
    }
}

#[test]
fn prony_moduli_limits() {
    // Eq. 7-8: E'(0) = γ∞ E0, E'(∞) = E0, E''(0) = E''(∞) = 0.
    let p = Prony::paper();
    let (a, b) = p.moduli(1.0, 1e-12);
    assert!((a - p.gamma_inf()).abs() < 1e-9 && b < 1e-9);
    let (a, b) = p.moduli(1.0, 1e15);
    assert!((a - 1.0).abs() < 1e-6 && b < 1e-6);
    assert!((p.gamma_inf() - 0.02365).abs() < 1e-12);
}
