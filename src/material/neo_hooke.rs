//! Compressible neo-Hookean solid, a reference material for verification:
//!   W = mu/2 (I1 - 3 - 2 ln J) + lambda/2 (ln J)^2,
//!   S = mu (I - C^-1) + lambda ln J C^-1,
//!   D_ijkl = lambda C^-1_ij C^-1_kl + 2 (mu - lambda ln J) C^-1_(ik C^-1_jl) (sym.).
//! Not a rubber model of the paper: the FE tests use it where a closed-form
//! principal-stretch response is needed (`s_principal`). Its stress and
//! tangent are checked against finite differences in `tests/fe_consistency.rs`.
#![allow(non_snake_case)]

use super::Hyperelastic;
use nalgebra::{Matrix3, Matrix6};

/// Compressible neo-Hookean material with Lame constants `mu`, `lambda` (MPa).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NeoHooke {
    pub mu: f64,
    pub lambda: f64,
}

impl NeoHooke {
    /// From Young's modulus and Poisson's ratio.
    pub fn from_e_nu(e: f64, nu: f64) -> Self {
        NeoHooke {
            mu: e / (2.0 * (1.0 + nu)),
            lambda: e * nu / ((1.0 + nu) * (1.0 - 2.0 * nu)),
        }
    }

    /// Principal second Piola-Kirchhoff stress for principal stretches.
    pub fn s_principal(&self, l: [f64; 3]) -> [f64; 3] {
        let lnj = (l[0] * l[1] * l[2]).ln();
        l.map(|li| self.mu * (1.0 - 1.0 / (li * li)) + self.lambda * lnj / (li * li))
    }
}

impl Hyperelastic for NeoHooke {
    fn strain_energy(&self, C: &Matrix3<f64>) -> f64 {
        let J = C.determinant().sqrt();
        0.5 * self.mu * (C.trace() - 3.0 - 2.0 * J.ln()) + 0.5 * self.lambda * J.ln().powi(2)
    }
    fn stress_tangent(&self, C: &Matrix3<f64>) -> (Matrix3<f64>, Matrix6<f64>) {
        let Ci = C.try_inverse().unwrap();
        let lnJ = 0.5 * C.determinant().ln();
        let S = self.mu * (Matrix3::identity() - Ci) + self.lambda * lnJ * Ci;
        let vi = [(0, 0), (1, 1), (2, 2), (0, 1), (1, 2), (0, 2)];
        let mut D = Matrix6::zeros();
        for (r, &(i, j)) in vi.iter().enumerate() {
            for (c, &(k, l)) in vi.iter().enumerate() {
                let sym = 0.5 * (Ci[(i, k)] * Ci[(j, l)] + Ci[(i, l)] * Ci[(j, k)]);
                D[(r, c)] = self.lambda * Ci[(i, j)] * Ci[(k, l)]
                    + 2.0 * (self.mu - self.lambda * lnJ) * sym;
            }
        }
        (S, D)
    }
}
