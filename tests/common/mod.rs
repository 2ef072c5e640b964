//! Shared test material: compressible neo-Hookean solid,
//! W = μ/2 (I1 − 3 − 2 ln J) + λ/2 (ln J)², checked by finite differences in
//! `fe_consistency.rs`.
#![allow(dead_code, non_snake_case)]

use nalgebra::{Matrix3, Matrix6};
use treadwear::material::Material;
pub use treadwear::material::NeoHooke;

/// One-branch viscoelastic test material (the structure of Eq. 10-14 with a
/// neo-Hookean isochoric-free equilibrium part): S = S_eq + S_neq with
/// S_neq,n+1 = e^{−Δt/τ} S_neq,n + γ (1 − e^{−Δt/τ})/(Δt/τ) (S_eq,n+1 − S_eq,n).
/// History: S_neq (6) and S_eq (6) in Voigt order.
pub struct OneMaxwell {
    pub eq: NeoHooke,
    pub gamma: f64,
    pub tau: f64,
}

fn to_voigt(s: &Matrix3<f64>) -> [f64; 6] {
    [
        s[(0, 0)],
        s[(1, 1)],
        s[(2, 2)],
        s[(0, 1)],
        s[(1, 2)],
        s[(0, 2)],
    ]
}

fn from_voigt(v: &[f64]) -> Matrix3<f64> {
    Matrix3::new(v[0], v[3], v[5], v[3], v[1], v[4], v[5], v[4], v[2])
}

impl Material for OneMaxwell {
    fn history_len(&self) -> usize {
        12
    }
    fn energy(&self, C: &Matrix3<f64>) -> f64 {
        self.eq.energy(C)
    }
    fn update(
        &self,
        C: &Matrix3<f64>,
        dt: f64,
        h_n: &[f64],
        h_new: &mut [f64],
    ) -> (Matrix3<f64>, Matrix6<f64>) {
        let (Seq, Deq) = self.eq.update(C, dt, &[], &mut []);
        let x = dt / self.tau;
        let e = (-x).exp();
        let g = if x > 1e-12 { (1.0 - e) / x } else { 1.0 };
        let sneq_n = from_voigt(&h_n[0..6]);
        let seq_n = from_voigt(&h_n[6..12]);
        let sneq = e * sneq_n + self.gamma * g * (Seq - seq_n);
        h_new[0..6].copy_from_slice(&to_voigt(&sneq));
        h_new[6..12].copy_from_slice(&to_voigt(&Seq));
        (Seq + sneq, Deq * (1.0 + self.gamma * g))
    }
}
