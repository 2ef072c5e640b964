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

    /// Constants of the time integration over a step `dt` that do not
    /// depend on the deformation (the relaxation factors of Eq. 13 for the
    /// generalized Maxwell model), written to `out`. A solver computes them
    /// once per increment instead of once per Gauss point and iteration and
    /// hands them to [`Material::update_prepared`]. Default: none.
    fn prepare(&self, dt: f64, out: &mut Vec<f64>) {
        let _ = dt;
        out.clear();
    }

    /// [`Material::update`] with the constants of [`Material::prepare`] for
    /// `step.dt`; the result is the same (bit for bit for the laws of this
    /// crate).
    #[allow(non_snake_case)]
    fn update_prepared(
        &self,
        C: &Matrix3<f64>,
        step: &TimeStep,
        h_n: &[f64],
        h_new: &mut [f64],
    ) -> (Matrix3<f64>, Matrix6<f64>) {
        self.update(C, step.dt, h_n, h_new)
    }
}

/// The time step of one increment with the material's per-increment
/// constants ([`Material::prepare`]).
#[derive(Debug, Clone, Copy)]
pub struct TimeStep<'a> {
    /// Δt (s).
    pub dt: f64,
    /// What [`Material::prepare`] wrote for `dt`.
    pub prepared: &'a [f64],
}

impl TimeStep<'static> {
    /// A step without prepared constants: materials that need them compute
    /// them on the fly.
    pub fn plain(dt: f64) -> Self {
        TimeStep { dt, prepared: &[] }
    }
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
