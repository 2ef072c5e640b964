//! Consistency of the material laws by central finite differences.
//!
//! Goal: the stress is the derivative of the energy, `S = 2 ∂Ψ/∂C`, and the
//! tangent is the derivative of the stress, `D = dS/dE = 2 ∂S/∂C` (Voigt
//! order 11, 22, 33, 12, 23, 13, engineering shear in the strain slots).
//! States: 30 % uniaxial compression, 50 % simple shear, plane strain
//! (F33 = 1), equibiaxial tension, a general state with J ≠ 1.
//! For the viscoelastic law the derivative is that of the algorithmic stress
//! of Eq. 13 with respect to C at fixed committed history h_n and Δt.
//! Tolerance: 1e-6 relative to the largest component (central differences
//! with step 1e-6 have truncation error ~1e-12 and round-off ~1e-10 here).

use nalgebra::{Matrix3, Matrix6};
use treadwear::material::voigt::VOIGT;
use treadwear::material::{Material, Viscoelastic, Yeoh};

const H: f64 = 1e-6;

#[allow(non_snake_case)]
fn states() -> Vec<(&'static str, Matrix3<f64>)> {
    let l: f64 = 0.7;
    let a = 1.0 / l.sqrt();
    vec![
        (
            "30 % uniaxial compression, J = 0.995",
            Matrix3::new(l, 0.0, 0.0, 0.0, a, 0.0, 0.0, 0.0, a) * 0.995f64.cbrt(),
        ),
        (
            "50 % simple shear",
            Matrix3::new(1.0, 0.5, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0),
        ),
        (
            "plane strain, F33 = 1",
            Matrix3::new(1.2, 0.3, 0.0, -0.1, 0.85, 0.0, 0.0, 0.0, 1.0),
        ),
        (
            "equibiaxial 1.5",
            Matrix3::new(1.5, 0.0, 0.0, 0.0, 1.5, 0.0, 0.0, 0.0, 1.0 / 2.25),
        ),
        (
            "general, J = 1.03",
            Matrix3::new(1.1, 0.2, -0.15, 0.05, 0.95, 0.1, -0.08, 0.12, 1.0),
        ),
    ]
}

/// Symmetric perturbation of slot `v` of C by ±H.
#[allow(non_snake_case)]
fn perturb(C: &Matrix3<f64>, v: usize, h: f64) -> Matrix3<f64> {
    let (i, j) = VOIGT[v];
    let mut c = *C;
    c[(i, j)] += h;
    if i != j {
        c[(j, i)] += h;
    }
    c
}

fn max_abs(it: impl Iterator<Item = f64>) -> f64 {
    it.fold(0.0, |m, x| m.max(x.abs()))
}

#[allow(non_snake_case)]
fn check_stress_is_energy_gradient(
    S: &Matrix3<f64>,
    energy: &dyn Fn(&Matrix3<f64>) -> f64,
    C: &Matrix3<f64>,
    what: &str,
) {
    let scale = max_abs(S.iter().copied());
    for (v, &(i, j)) in VOIGT.iter().enumerate() {
        let dw = (energy(&perturb(C, v, H)) - energy(&perturb(C, v, -H))) / (2.0 * H);
        // Diagonal: S_ii = 2 dΨ/dC_ii; off-diagonal (C_ij and C_ji moved): S_ij = dΨ/dh.
        let fd = if i == j { 2.0 * dw } else { dw };
        let err = (fd - S[(i, j)]).abs() / scale;
        assert!(
            err < 1e-6,
            "{what}: S{}{} = {} vs FD {fd}, rel err {err:e}",
            i + 1,
            j + 1,
            S[(i, j)]
        );
    }
}

#[allow(non_snake_case)]
fn check_tangent_is_stress_derivative(
    D: &Matrix6<f64>,
    stress: &dyn Fn(&Matrix3<f64>) -> Matrix3<f64>,
    C: &Matrix3<f64>,
    what: &str,
) {
    let scale = max_abs(D.iter().copied());
    for (col, &(k, l)) in VOIGT.iter().enumerate() {
        let sp = stress(&perturb(C, col, H));
        let sm = stress(&perturb(C, col, -H));
        // dE_voigt: diagonal h/2, off-diagonal (engineering) h.
        let de = if k == l { 0.5 * H } else { H };
        for (row, &(i, j)) in VOIGT.iter().enumerate() {
            let fd = (sp[(i, j)] - sm[(i, j)]) / (2.0 * de);
            let err = (fd - D[(row, col)]).abs() / scale;
            assert!(
                err < 1e-6,
                "{what}: D[{row},{col}] = {} vs FD {fd}, rel err {err:e}",
                D[(row, col)]
            );
        }
    }
    // Major symmetry of the exact (hyperelastic-type) tangent.
    assert!(
        (D - D.transpose()).amax() < 1e-12 * scale,
        "{what}: D not symmetric"
    );
}

#[test]
#[allow(non_snake_case)]
fn yeoh_stress_and_tangent_match_finite_differences() {
    for law in [
        Yeoh::paper(),
        Yeoh::from_poisson(0.5, 0.1, -0.01, 0.45, 1.0).unwrap(),
    ] {
        for (name, F) in states() {
            let C = F.transpose() * F;
            let (S, D) = law.update(&C, 0.0, &[], &mut []);
            check_stress_is_energy_gradient(&S, &|c| law.energy(c), &C, name);
            check_tangent_is_stress_derivative(
                &D,
                &|c| law.update(c, 0.0, &[], &mut []).0,
                &C,
                name,
            );
        }
    }
}

/// A committed history: two steps through other states.
#[allow(non_snake_case)]
fn history_after(law: &Viscoelastic, path: &[Matrix3<f64>], dt: f64) -> Vec<f64> {
    let n = law.history_len();
    let mut h = vec![0.0; n];
    law.init_history(&mut h);
    let mut h_new = vec![0.0; n];
    for F in path {
        let C = F.transpose() * F;
        law.update(&C, dt, &h, &mut h_new);
        std::mem::swap(&mut h, &mut h_new);
    }
    h
}

#[test]
#[allow(non_snake_case)]
fn viscoelastic_algorithmic_tangent_matches_finite_differences() {
    let law = Viscoelastic::paper();
    let n = law.history_len();
    let pre = [
        Matrix3::new(1.05, 0.1, 0.0, 0.0, 0.97, 0.0, 0.0, 0.0, 0.99),
        Matrix3::new(0.9, 0.2, 0.0, 0.05, 1.08, 0.0, 0.0, 0.0, 1.02),
    ];
    for dt in [1e-7, 1e-3, 0.1, 50.0] {
        let h_n = history_after(&law, &pre, dt);
        for (name, F) in states() {
            let C = F.transpose() * F;
            let mut h_new = vec![0.0; n];
            let (_, D) = law.update(&C, dt, &h_n, &mut h_new);
            let stress = |c: &Matrix3<f64>| {
                let mut scratch = vec![0.0; n];
                law.update(c, dt, &h_n, &mut scratch).0
            };
            check_tangent_is_stress_derivative(&D, &stress, &C, &format!("{name}, dt = {dt}"));
        }
    }
}

#[test]
#[allow(non_snake_case)]
fn viscoelastic_stress_is_gradient_of_instantaneous_and_long_term_energy() {
    // From the relaxed state: a sudden step (dt -> 0) answers with the
    // instantaneous energy Ψ_eq/γ∞ + Ψ_vol, an infinitely slow one (dt -> ∞)
    // with the long-term energy Ψ_eq + Ψ_vol (= Material::energy).
    let law = Viscoelastic::paper();
    let n = law.history_len();
    let h0 = vec![0.0; n];
    for (name, F) in states() {
        let C = F.transpose() * F;
        let mut h = vec![0.0; n];
        let (S0, _) = law.update(&C, 0.0, &h0, &mut h);
        check_stress_is_energy_gradient(&S0, &|c| law.instantaneous_energy(c), &C, name);
        let (Sinf, _) = law.update(&C, 1e30, &h0, &mut h);
        check_stress_is_energy_gradient(&Sinf, &|c| law.energy(c), &C, name);
        let (Sy, Dy) = law.long_term().update(&C, 0.0, &[], &mut []);
        let (_, Dinf) = law.update(&C, 1e30, &h0, &mut h);
        assert!(
            (Sinf - Sy).amax() <= 1e-12 * Sy.amax(),
            "{name}: long-term limit differs from Yeoh::paper()"
        );
        assert!((Dinf - Dy).amax() <= 1e-12 * Dy.amax());
    }
    assert_eq!(law.long_term(), &Yeoh::paper());
}
