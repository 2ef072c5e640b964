//! Yeoh parameters from homogeneous tests (Hartung et al. 2021, Eq. 20-32).
//!
//! **Check of Eq. 28-29 against Eq. 16.** With `Ψ(I) = C10 (I-3) +
//! C20 (I-3)² + C30 (I-3)³` the nominal stress is
//! `P = dΨ/dI · ∂I/∂λ1` with `dΨ/dI = C10 + 2 C20 (I-3) + 3 C30 (I-3)²`.
//! Eq. 29-32 as printed have `C10 + C20 (I-3) + C30 (I-3)²`, i.e. they drop
//! the factors 2 and 3 (coefficients fitted with them are `2 C20`, `3 C30`
//! of Eq. 16). In equibiaxial tension both in-plane stretches equal λ, so
//! `∂Ψ/∂λ` with `I = 2λ² + λ⁻⁴` (Eq. 25) is `(4λ - 4λ⁻⁵) dΨ/dI`, which is
//! the work of *two* nominal stresses: `P = ½ ∂Ψ/∂λ = 2 (λ - λ⁻⁵) dΨ/dI`.
//! We fit with the correct derivative, so the coefficients mean exactly
//! what they mean in [`crate::material::Yeoh`], the energy the FE solver
//! uses:
//!
//!   uniaxial (Eq. 22-23):    P = 2 (λ - λ⁻²) [C10 + 2 C20 (I-3) + 3 C30 (I-3)²]
//!   equibiaxial (Eq. 24-25): P = 2 (λ - λ⁻⁵) [ ... ]
//!   pure shear (Eq. 26-27):  P = 2 (λ - λ⁻³) [ ... ]
//!
//! The linear system (Eq. 31) has rows `a_i [1, 2(I_i-3), 3(I_i-3)²]`,
//! `a_i` the factor above, right-hand side the measured nominal stress; it
//! is solved in the least-squares sense by Householder QR (no normal
//! equations, which square the condition number).

use super::error::IdentifyError;
use super::lstsq::lstsq_qr;
use nalgebra::{DMatrix, DVector};

/// Homogeneous deformation mode of a test.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Mode {
    /// Uniaxial tension/compression, λ2 = λ3 = λ^(-1/2) (Eq. 22).
    Uniaxial,
    /// Equibiaxial tension, λ1 = λ2 = λ, λ3 = λ⁻² (Eq. 24).
    Equibiaxial,
    /// Pure shear (planar tension), λ2 = 1, λ3 = λ⁻¹ (Eq. 26).
    PureShear,
}

impl Mode {
    /// All modes.
    pub const ALL: [Mode; 3] = [Mode::Uniaxial, Mode::Equibiaxial, Mode::PureShear];

    /// Name as written in data files: `uniaxial`, `equibiaxial`, `pure_shear`.
    pub fn name(self) -> &'static str {
        match self {
            Mode::Uniaxial => "uniaxial",
            Mode::Equibiaxial => "equibiaxial",
            Mode::PureShear => "pure_shear",
        }
    }

    /// Parse a mode name (`biaxial` is accepted for `equibiaxial`).
    pub fn parse(s: &str) -> Option<Mode> {
        match s.trim() {
            "uniaxial" => Some(Mode::Uniaxial),
            "equibiaxial" | "biaxial" => Some(Mode::Equibiaxial),
            "pure_shear" => Some(Mode::PureShear),
            _ => None,
        }
    }

    /// First invariant `I(λ)` (Eq. 23, 25, 27).
    pub fn invariant(self, l: f64) -> f64 {
        match self {
            Mode::Uniaxial => l * l + 2.0 / l,
            Mode::Equibiaxial => 2.0 * l * l + 1.0 / (l * l * l * l),
            Mode::PureShear => 1.0 + l * l + 1.0 / (l * l),
        }
    }

    /// Factor `a(λ)` with `P = a(λ) dΨ/dI`: `∂I/∂λ1` for uniaxial and pure
    /// shear, `½ ∂I/∂λ` for equibiaxial (see the module doc).
    pub fn stress_factor(self, l: f64) -> f64 {
        match self {
            Mode::Uniaxial => 2.0 * (l - 1.0 / (l * l)),
            Mode::Equibiaxial => 2.0 * (l - l.powi(-5)),
            Mode::PureShear => 2.0 * (l - l.powi(-3)),
        }
    }
}

/// One measured point of a homogeneous test.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TestPoint {
    /// Deformation mode.
    pub mode: Mode,
    /// Stretch λ1 (> 0).
    pub stretch: f64,
    /// Nominal (first Piola-Kirchhoff, engineering) stress in MPa.
    pub nominal_stress: f64,
}

/// Parameters of the Yeoh fit.
#[derive(Debug, Clone, PartialEq)]
pub struct YeohFitParams {
    /// Modes to use (default: all three); points of other modes are ignored.
    pub modes: Vec<Mode>,
}

impl Default for YeohFitParams {
    fn default() -> Self {
        YeohFitParams {
            modes: Mode::ALL.to_vec(),
        }
    }
}

/// Goodness of fit of one mode.
#[derive(Debug, Clone, PartialEq)]
pub struct ModeStats {
    /// Mode.
    pub mode: Mode,
    /// Number of points.
    pub points: usize,
    /// Coefficient of determination `1 - SS_res / SS_tot`.
    pub r2: f64,
    /// Root-mean-square error of the nominal stress in MPa.
    pub rms: f64,
}

/// Result of [`fit_yeoh`].
#[derive(Debug, Clone, PartialEq)]
pub struct YeohFit {
    /// C10, C20, C30 in MPa (meaning of Eq. 16).
    pub c: [f64; 3],
    /// Statistics per mode used, in the order of [`Mode::ALL`].
    pub per_mode: Vec<ModeStats>,
    /// RMS error over all points used, MPa.
    pub rms: f64,
}

/// Row `a(λ) [1, 2(I-3), 3(I-3)²]` of Eq. 31 (corrected Eq. 32).
pub fn design_row(mode: Mode, l: f64) -> [f64; 3] {
    let a = mode.stress_factor(l);
    let x = mode.invariant(l) - 3.0;
    [a, 2.0 * a * x, 3.0 * a * x * x]
}

/// Nominal stress of the Yeoh model `c` in mode `mode` at stretch `l`.
pub fn nominal_stress(c: &[f64; 3], mode: Mode, l: f64) -> f64 {
    let r = design_row(mode, l);
    r[0] * c[0] + r[1] * c[1] + r[2] * c[2]
}

/// The linear system of Eq. 31 for the points of the selected modes.
pub fn system(points: &[TestPoint], params: &YeohFitParams) -> (DMatrix<f64>, DVector<f64>) {
    let used: Vec<&TestPoint> = points
        .iter()
        .filter(|p| params.modes.contains(&p.mode))
        .collect();
    let mut a = DMatrix::zeros(used.len(), 3);
    let mut b = DVector::zeros(used.len());
    for (i, p) in used.iter().enumerate() {
        let r = design_row(p.mode, p.stretch);
        for j in 0..3 {
            a[(i, j)] = r[j];
        }
        b[i] = p.nominal_stress;
    }
    (a, b)
}

/// Least-squares solution of Eq. 31 with per-mode R² and RMS error.
pub fn fit_yeoh(points: &[TestPoint], params: &YeohFitParams) -> Result<YeohFit, IdentifyError> {
    let what = "Yeoh fit";
    if params.modes.is_empty() {
        return Err(IdentifyError::new(what, "no deformation mode selected"));
    }
    if let Some(p) = points
        .iter()
        .find(|p| !(p.stretch.is_finite() && p.stretch > 0.0))
    {
        return Err(IdentifyError::new(
            what,
            format!("stretch {} must be finite and > 0", p.stretch),
        ));
    }
    let (a, b) = system(points, params);
    if a.nrows() < 3 {
        return Err(IdentifyError::new(
            what,
            format!(
                "{} data points in the selected modes ({}), need at least 3 for C10, C20, C30",
                a.nrows(),
                params
                    .modes
                    .iter()
                    .map(|m| m.name())
                    .collect::<Vec<_>>()
                    .join(",")
            ),
        ));
    }
    let x = lstsq_qr(&a, &b).ok_or_else(|| {
        IdentifyError::new(
            what,
            "the data do not determine C10, C20, C30 (too few distinct stretches)",
        )
    })?;
    let c = [x[0], x[1], x[2]];
    let mut per_mode = Vec::new();
    let mut ss_all = 0.0;
    let mut n_all = 0;
    for mode in Mode::ALL {
        if !params.modes.contains(&mode) {
            continue;
        }
        let pts: Vec<&TestPoint> = points.iter().filter(|p| p.mode == mode).collect();
        if pts.is_empty() {
            continue;
        }
        let mean = pts.iter().map(|p| p.nominal_stress).sum::<f64>() / pts.len() as f64;
        let ss_res: f64 = pts
            .iter()
            .map(|p| (p.nominal_stress - nominal_stress(&c, mode, p.stretch)).powi(2))
            .sum();
        let ss_tot: f64 = pts.iter().map(|p| (p.nominal_stress - mean).powi(2)).sum();
        ss_all += ss_res;
        n_all += pts.len();
        per_mode.push(ModeStats {
            mode,
            points: pts.len(),
            r2: if ss_tot > 0.0 {
                1.0 - ss_res / ss_tot
            } else {
                f64::NAN
            },
            rms: (ss_res / pts.len() as f64).sqrt(),
        });
    }
    Ok(YeohFit {
        c,
        per_mode,
        rms: (ss_all / n_all as f64).sqrt(),
    })
}
