//! Volumetric part of the rubber law (Hartung et al. 2021, Eq. 18-19).

use super::voigt::{assemble, Kinematics};
use nalgebra::{Matrix6, Vector6};

/// Volumetric energy `Ψ_vol = κ0/2 (J - 1)²` (Eq. 18). It is elastic: the
/// generalized Maxwell model acts on the isochoric part only (Fig. 4).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Volumetric {
    /// Bulk modulus κ0 in MPa.
    pub kappa0: f64,
}

impl Volumetric {
    /// Bulk modulus of Eq. 19, `κ0 = 4 C10 (1 + ν) / (3 γ∞ (1 - 2ν))`: the
    /// bulk modulus that belongs to the instantaneous Young's modulus
    /// `E0 = 4 C10 (1 + ν) / γ∞` at Poisson's ratio ν (C10 is the long-term
    /// Yeoh parameter; γ∞ = 1 without Maxwell branches).
    pub fn from_poisson(c10: f64, nu: f64, gamma_inf: f64) -> Self {
        Volumetric {
            kappa0: 4.0 * c10 * (1.0 + nu) / (3.0 * gamma_inf * (1.0 - 2.0 * nu)),
        }
    }

    /// `Ψ_vol(J)` (Eq. 18).
    #[allow(non_snake_case)]
    pub fn energy(&self, J: f64) -> f64 {
        0.5 * self.kappa0 * (J - 1.0) * (J - 1.0)
    }

    /// Stress `S_vol = J p C⁻¹` with `p = dΨ_vol/dJ = κ0 (J - 1)`, and the
    /// tangent `ℂ_vol = 2 ∂S_vol/∂C = J (p + J κ0) C⁻¹⊗C⁻¹ - 2 J p C⁻¹⊙C⁻¹`
    /// (from `∂J/∂C = J/2 C⁻¹` and `∂C⁻¹/∂C = -C⁻¹⊙C⁻¹`), both in Voigt form.
    pub fn stress_tangent(&self, k: &Kinematics) -> (Vector6<f64>, Matrix6<f64>) {
        let (s, [g, d]) = self.parts(k);
        (s, assemble(k, &s, 0.0, 0.0, g, d))
    }

    /// Stress and the coefficients `[γ, δ]` of the tangent in the form of
    /// [`assemble`]: `γ = J (p + J κ0)`, `δ = -2 J p`.
    pub(crate) fn parts(&self, k: &Kinematics) -> (Vector6<f64>, [f64; 2]) {
        let p = self.kappa0 * (k.J - 1.0);
        (
            k.cinv * (k.J * p),
            [k.J * (p + k.J * self.kappa0), -2.0 * k.J * p],
        )
    }
}
