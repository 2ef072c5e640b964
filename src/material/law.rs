//! The material interface the FE solver calls at every Gauss point.

use nalgebra::{Matrix3, Matrix6};

/// A finite-strain material in the total Lagrangian form.
///
/// History (viscoelastic internal variables) is explicit state: a flat slice
/// of `history_len()` values per Gauss point. The solver keeps the committed
/// history `h_n` of the last converged increment and writes a trial `h_new`;
/// it commits `h_new` after convergence and discards it on a cut-back.
pub trait Material: Send + Sync {
    /// Number of history values per Gauss point (0 for hyperelastic).
    fn history_len(&self) -> usize;

    /// Initial (undeformed, relaxed) history.
    fn init_history(&self, h: &mut [f64]) {
        h.iter_mut().for_each(|v| *v = 0.0);
    }

    /// Strain energy density of the long-term (equilibrium) response at the
    /// right Cauchy-Green tensor `C` (for finite-difference checks).
    #[allow(non_snake_case)]
    fn energy(&self, C: &Matrix3<f64>) -> f64;

    /// Second Piola-Kirchhoff stress `S` and algorithmic tangent `D = dS/dE`
    /// (Voigt, see the module doc) at `C`, after a time step `dt` from the
    /// committed history `h_n`; writes the trial history to `h_new`.
    #[allow(non_snake_case)]
    fn update(
        &self,
        C: &Matrix3<f64>,
        dt: f64,
        h_n: &[f64],
        h_new: &mut [f64],
    ) -> (Matrix3<f64>, Matrix6<f64>);
}

/// A material without history: stress and tangent depend on `C` alone, so
/// the time step and the history slices of [`Material::update`] are unused.
/// Every `Hyperelastic` law is a [`Material`] with `history_len() == 0`.
pub trait Hyperelastic: Send + Sync {
    /// Strain energy density at `C`.
    #[allow(non_snake_case)]
    fn strain_energy(&self, C: &Matrix3<f64>) -> f64;

    /// `S = 2 ∂Ψ/∂C` and `D = dS/dE` (Voigt) at `C`.
    #[allow(non_snake_case)]
    fn stress_tangent(&self, C: &Matrix3<f64>) -> (Matrix3<f64>, Matrix6<f64>);
}

impl<T: Hyperelastic> Material for T {
    fn history_len(&self) -> usize {
        0
    }

    #[allow(non_snake_case)]
    fn energy(&self, C: &Matrix3<f64>) -> f64 {
        self.strain_energy(C)
    }

    #[allow(non_snake_case)]
    fn update(
        &self,
        C: &Matrix3<f64>,
        _dt: f64,
        _h_n: &[f64],
        _h_new: &mut [f64],
    ) -> (Matrix3<f64>, Matrix6<f64>) {
        self.stress_tangent(C)
    }
}

/// Cauchy stress `σ = F S Fᵀ / J` from a second Piola-Kirchhoff stress `S`.
#[allow(non_snake_case)]
pub fn cauchy_stress(F: &Matrix3<f64>, S: &Matrix3<f64>) -> Matrix3<f64> {
    F * S * F.transpose() / F.determinant()
}
