//! Yeoh hyperelasticity on the isochoric invariant (Hartung et al. 2021,
//! Eq. 15-19).

use super::error::{finite, positive, ParamError};
use super::law::Hyperelastic;
use super::voigt::{assemble, identity, Kinematics};
use super::volumetric::Volumetric;
use nalgebra::{Matrix3, Matrix6, Vector6};

/// Compressible Yeoh material, the long-term (equilibrium) response of the
/// rubber of Section 2.3:
///
///   Ψ = Ψ_YEOH(Ī1) + Ψ_vol(J),
///   Ψ_YEOH = C10 (Ī1 - 3) + C20 (Ī1 - 3)² + C30 (Ī1 - 3)³      (Eq. 16)
///   Ī1 = tr C̄,  C̄ = J^(-2/3) C                                 (Eq. 17)
///   Ψ_vol = κ0/2 (J - 1)²                                      (Eq. 18)
///
/// Stress `S = 2 ∂Ψ/∂C` and tangent `ℂ = 4 ∂²Ψ/∂C∂C` (Eq. 15) are exact:
/// with `A = ∂Ī1/∂C = J^(-2/3) (1 - I1/3 C⁻¹)`, `W1 = dΨ_YEOH/dĪ1`,
/// `W2 = d²Ψ_YEOH/dĪ1²`:
///
///   S_iso = 2 W1 A,
///   ℂ_iso = 4 W2 A⊗A + 4 W1 [ -J^(-2/3)/3 (1⊗C⁻¹ + C⁻¹⊗1)
///                             + Ī1/9 C⁻¹⊗C⁻¹ + Ī1/3 C⁻¹⊙C⁻¹ ].
///
/// Plane strain is the same law at `C33 = 1`.
#[derive(Debug, Clone, PartialEq)]
pub struct Yeoh {
    /// C10 in MPa (> 0).
    pub c10: f64,
    /// C20 in MPa.
    pub c20: f64,
    /// C30 in MPa.
    pub c30: f64,
    /// Volumetric part (Eq. 18).
    pub vol: Volumetric,
}

impl Yeoh {
    /// Yeoh law with an explicit bulk modulus `kappa0` (MPa). `c10` and
    /// `kappa0` must be positive, `c20`, `c30` finite.
    pub fn new(c10: f64, c20: f64, c30: f64, kappa0: f64) -> Result<Self, ParamError> {
        Ok(Yeoh {
            c10: positive("yeoh.c10", c10)?,
            c20: finite("yeoh.c20", c20)?,
            c30: finite("yeoh.c30", c30)?,
            vol: Volumetric {
                kappa0: positive("kappa0", kappa0)?,
            },
        })
    }

    /// Yeoh law with κ0 from Eq. 19 for Poisson's ratio `nu` and the
    /// long-term factor `gamma_inf` (1 for a purely hyperelastic material).
    pub fn from_poisson(
        c10: f64,
        c20: f64,
        c30: f64,
        nu: f64,
        gamma_inf: f64,
    ) -> Result<Self, ParamError> {
        if !(nu.is_finite() && nu > -1.0 && nu < 0.5) {
            return Err(ParamError::new("yeoh.poisson", nu, "must lie in (-1, 0.5)"));
        }
        if !(gamma_inf.is_finite() && gamma_inf > 0.0 && gamma_inf <= 1.0) {
            return Err(ParamError::new(
                "gamma_inf",
                gamma_inf,
                "must lie in (0, 1]",
            ));
        }
        let c10 = positive("yeoh.c10", c10)?;
        Yeoh::new(
            c10,
            c20,
            c30,
            Volumetric::from_poisson(c10, nu, gamma_inf).kappa0,
        )
    }

    /// The long-term response of the paper's rubber: Table 1 (C10, C20, C30)
    /// with κ0 from Eq. 19 at ν = 0.49 and γ∞ = 1 - Σγ_k of Table 2, so that
    /// it is exactly the fully relaxed limit of
    /// [`Viscoelastic::paper`](super::Viscoelastic::paper).
    pub fn paper() -> Self {
        let gamma_inf = super::Prony::paper().gamma_inf();
        Yeoh::from_poisson(PAPER_C10, PAPER_C20, PAPER_C30, PAPER_NU, gamma_inf)
            .expect("paper parameters are valid")
    }

    /// `Ψ_YEOH(Ī1)` (Eq. 16).
    pub fn iso_energy(&self, i1_bar: f64) -> f64 {
        let x = i1_bar - 3.0;
        x * (self.c10 + x * (self.c20 + x * self.c30))
    }

    /// `dΨ_YEOH/dĪ1 = C10 + 2 C20 (Ī1 - 3) + 3 C30 (Ī1 - 3)²`.
    pub fn dw(&self, i1_bar: f64) -> f64 {
        let x = i1_bar - 3.0;
        self.c10 + x * (2.0 * self.c20 + 3.0 * self.c30 * x)
    }

    /// `d²Ψ_YEOH/dĪ1² = 2 C20 + 6 C30 (Ī1 - 3)`.
    pub fn ddw(&self, i1_bar: f64) -> f64 {
        2.0 * self.c20 + 6.0 * self.c30 * (i1_bar - 3.0)
    }

    /// Isochoric stress `S_iso` and tangent `ℂ_iso` in Voigt form.
    pub(crate) fn iso_stress_tangent(&self, k: &Kinematics) -> (Vector6<f64>, Matrix6<f64>) {
        let (s, a, [al, be, ga, de]) = self.iso_parts(k);
        (s, assemble(k, &a, al, be, ga, de))
    }

    /// `S_iso`, `A = ∂Ī1/∂C` and the coefficients of `ℂ_iso` in the form of
    /// [`assemble`]: `[4 W2, -4 W1 J^(-2/3)/3, 4 W1 Ī1/9, 4 W1 Ī1/3]`.
    pub(crate) fn iso_parts(&self, k: &Kinematics) -> (Vector6<f64>, Vector6<f64>, [f64; 4]) {
        let w1 = self.dw(k.I1_bar);
        let w2 = self.ddw(k.I1_bar);
        let a = (identity() - k.cinv * (k.I1 / 3.0)) * k.Jm23;
        let s = a * (2.0 * w1);
        (
            s,
            a,
            [
                4.0 * w2,
                -4.0 * w1 * k.Jm23 / 3.0,
                4.0 * w1 * k.I1_bar / 9.0,
                4.0 * w1 * k.I1_bar / 3.0,
            ],
        )
    }

    /// Stress and tangent of the whole law with the isochoric part scaled by
    /// `factor` in the tangent (1 for the hyperelastic law; Eq. 14 factor
    /// for the viscoelastic one). Returns `(S_iso, S_vol, D)`.
    pub(crate) fn stress_parts(
        &self,
        k: &Kinematics,
        factor: f64,
    ) -> (Vector6<f64>, Vector6<f64>, Matrix6<f64>) {
        let (si, a, [al, be, ga, de]) = self.iso_parts(k);
        let (sv, [gv, dv]) = self.vol.parts(k);
        let d = assemble(
            k,
            &a,
            factor * al,
            factor * be,
            factor * ga + gv,
            factor * de + dv,
        );
        (si, sv, d)
    }

    /// Isochoric second Piola-Kirchhoff stress `S_iso = 2 ∂Ψ_YEOH(Ī1)/∂C`.
    #[allow(non_snake_case)]
    pub fn isochoric_stress(&self, C: &Matrix3<f64>) -> Matrix3<f64> {
        super::voigt::from_voigt(&self.iso_stress_tangent(&Kinematics::new(C)).0)
    }
}

/// Table 1, C10 in MPa.
pub const PAPER_C10: f64 = 0.57935;
/// Table 1, C20 in MPa.
pub const PAPER_C20: f64 = -0.04953;
/// Table 1, C30 in MPa.
pub const PAPER_C30: f64 = 0.02483;
/// Poisson's ratio of Eq. 19.
pub const PAPER_NU: f64 = 0.49;

impl Hyperelastic for Yeoh {
    #[allow(non_snake_case)]
    fn strain_energy(&self, C: &Matrix3<f64>) -> f64 {
        let k = Kinematics::new(C);
        self.iso_energy(k.I1_bar) + self.vol.energy(k.J)
    }

    #[allow(non_snake_case)]
    fn stress_tangent(&self, C: &Matrix3<f64>) -> (Matrix3<f64>, Matrix6<f64>) {
        let k = Kinematics::new(C);
        let (si, sv, d) = self.stress_parts(&k, 1.0);
        (super::voigt::from_voigt(&(si + sv)), d)
    }
}
