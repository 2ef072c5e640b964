//! Homogeneous deformations of the Yeoh law against the closed forms of
//! Hartung et al. 2021, Eq. 22-29.
//!
//! Method: the closed forms are incompressible (Eq. 21). We evaluate the
//! isochoric stress `S_iso` of the law at the isochoric principal stretches
//! of each mode (J = 1), push it forward (`σ = F S Fᵀ`) and remove the
//! undetermined pressure with the traction-free direction 3:
//! `P1 = (σ11 - σ33) / λ1`. The closed form is the nominal stress
//! `P1 = ∂Ψ/∂λ1` with Ψ(I) of Eq. 16 (Eq. 28), i.e. with
//! `dΨ/dI = C10 + 2 C20 (I-3) + 3 C30 (I-3)²` (the derivative of Eq. 16;
//! Eq. 29 as printed drops the factors 2 and 3):
//!
//!   uniaxial (Eq. 22-23):   P = 2 (λ - λ⁻²) dΨ/dI,  I = λ² + 2/λ
//!   equibiaxial (Eq. 24-25): P = 2 (λ - λ⁻⁵) dΨ/dI, I = 2λ² + λ⁻⁴
//!     (½ ∂I/∂λ: both in-plane stretches move, dΨ = 2 P dλ)
//!   pure shear (Eq. 26-27):  P = 2 (λ - λ⁻³) dΨ/dI, I = 1 + λ² + λ⁻²
//!
//! Tolerance 1e-10 relative (round-off only).
//! A second test solves the compressible law (κ0 of Eq. 19) for the lateral
//! stretch that makes the lateral stress vanish and compares with the
//! incompressible closed form; the difference is the compressibility,
//! of order μ/κ0.

use nalgebra::Matrix3;
use treadwear::material::{Material, Yeoh};

fn dpsi(law: &Yeoh, i: f64) -> f64 {
    let x = i - 3.0;
    law.c10 + 2.0 * law.c20 * x + 3.0 * law.c30 * x * x
}

#[derive(Clone, Copy, Debug)]
enum Mode {
    Uniaxial,
    Equibiaxial,
    PureShear,
}

fn stretches(mode: Mode, l: f64) -> [f64; 3] {
    match mode {
        Mode::Uniaxial => [l, 1.0 / l.sqrt(), 1.0 / l.sqrt()], // Eq. 22
        Mode::Equibiaxial => [l, l, 1.0 / (l * l)],            // Eq. 24
        Mode::PureShear => [l, 1.0, 1.0 / l],                  // Eq. 26
    }
}

fn closed_form(law: &Yeoh, mode: Mode, l: f64) -> f64 {
    match mode {
        Mode::Uniaxial => 2.0 * (l - l.powi(-2)) * dpsi(law, l * l + 2.0 / l),
        Mode::Equibiaxial => 2.0 * (l - l.powi(-5)) * dpsi(law, 2.0 * l * l + l.powi(-4)),
        Mode::PureShear => 2.0 * (l - l.powi(-3)) * dpsi(law, 1.0 + l * l + 1.0 / (l * l)),
    }
}

#[test]
#[allow(non_snake_case)]
fn isochoric_response_matches_closed_forms_of_eq_22_to_29() {
    let law = Yeoh::paper();
    for mode in [Mode::Uniaxial, Mode::Equibiaxial, Mode::PureShear] {
        for &l in &[0.6, 0.8, 0.95, 1.05, 1.5, 2.0, 3.0, 5.0] {
            let [l1, l2, l3] = stretches(mode, l);
            let F = Matrix3::from_diagonal(&nalgebra::Vector3::new(l1, l2, l3));
            let S = law.isochoric_stress(&(F.transpose() * F));
            let sigma = F * S * F.transpose();
            let p = (sigma[(0, 0)] - sigma[(2, 2)]) / l1;
            let want = closed_form(&law, mode, l);
            assert!(
                (p - want).abs() <= 1e-10 * want.abs().max(1e-3),
                "{mode:?} λ = {l}: P = {p}, closed form {want}"
            );
            if let Mode::Equibiaxial = mode {
                // Both in-plane directions carry the same stress.
                assert!((sigma[(0, 0)] - sigma[(1, 1)]).abs() <= 1e-12 * sigma[(0, 0)].abs());
            }
        }
    }
}

/// Uniaxial tension of the compressible law: find the lateral stretch a
/// with S22 = S33 = 0 by Newton's method on the consistent tangent.
#[allow(non_snake_case)]
fn compressible_uniaxial(law: &Yeoh, l: f64) -> (f64, f64) {
    let mut a = 1.0 / l.sqrt();
    for _ in 0..50 {
        let C = Matrix3::from_diagonal(&nalgebra::Vector3::new(l * l, a * a, a * a));
        let (S, D) = law.update(&C, 0.0, &[], &mut []);
        // dS22/d(a²) with C22 and C33 both changing: dE22 = dE33 = d(a²)/2.
        let dS22 = 0.5 * (D[(1, 1)] + D[(1, 2)]);
        let step = S[(1, 1)] / dS22;
        a = (a * a - step).sqrt();
        if step.abs() < 1e-15 {
            break;
        }
    }
    let C = Matrix3::from_diagonal(&nalgebra::Vector3::new(l * l, a * a, a * a));
    let (S, _) = law.update(&C, 0.0, &[], &mut []);
    assert!(
        S[(1, 1)].abs() < 1e-9,
        "lateral stress not removed: {}",
        S[(1, 1)]
    );
    (S[(0, 0)] * l, l * a * a)
}

#[test]
fn compressible_uniaxial_tension_approaches_closed_form() {
    // Paper long-term law: κ0 ≈ 2.4e3 MPa, μ = 2 C10 ≈ 1.16 MPa. Up to
    // λ = 2 (σ11 ≈ 4.7 MPa) J stays within 1e-3 of 1 and the nominal stress
    // within 0.1 % of Eq. 22-29 (observed: 1.1e-4 at λ = 0.7, 9.7e-4 at 2);
    // at λ = 3 (σ11 ≈ 55 MPa) the volume change is 0.75 % and only the
    // exact pressure identity is checked.
    let law = Yeoh::paper();
    for &l in &[0.7, 1.2, 2.0, 3.0] {
        let (p, j) = compressible_uniaxial(&law, l);
        let want = closed_form(&law, Mode::Uniaxial, l);
        // Exact: the isochoric Cauchy stress is deviatoric, so the mean
        // Cauchy stress σ11/3 is the pressure κ0 (J - 1) of Eq. 18.
        let sigma11 = p * l / j;
        assert!(
            ((j - 1.0) - sigma11 / (3.0 * law.vol.kappa0)).abs() < 1e-10 * (j - 1.0).abs(),
            "λ = {l}: J - 1 = {} vs σ11/(3κ0) = {}",
            j - 1.0,
            sigma11 / (3.0 * law.vol.kappa0)
        );
        if l <= 2.0 {
            assert!((j - 1.0).abs() < 1e-3, "λ = {l}: J = {j}");
            assert!(
                (p - want).abs() < 1e-3 * want.abs(),
                "λ = {l}: P = {p} vs {want}"
            );
        }
    }
}
