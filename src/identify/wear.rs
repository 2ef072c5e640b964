//! Wear-law identification (Hartung et al. 2021, Section 3.2, Eq. 59-62).
//!
//! The wear law of Eq. 42, `V̇_w = k_w · Ḋ_s^a_w`, is identified on
//! whole-block quantities of the quasi-steady wear tests:
//!
//! * frictional energy rate (Eq. 59): `Ḋ_s,exp = μ p A L / Δt = μ p A v`
//!   (N mm/s), with `A` the block's top surface (length x width, mm²) and
//!   `Δt = L / v` the time the abrasive distance `L` took;
//! * abrasion rate in volume (Eq. 60): `V̇_w,exp = (Δm / ρ) / Δt` (mm³/s).
//!
//! The fit minimises the averaged Euclidean distance of Eq. 61, absolute
//! `√(1/n Σ (V̇_exp,i − V̇_i)²)` or relative (each term divided by
//! `V̇_exp,i²`), and reports the coefficient of determination of Eq. 62
//! (always on the absolute residuals, as the paper's Table 3 does).
//!
//! **Method.** For a fixed exponent `a` both objectives are quadratic in
//! `k`, so the optimal `k(a)` is closed form:
//! absolute `k = Σ V_i D_i^a / Σ D_i^{2a}`, relative
//! `k = Σ (D_i^a / V_i) / Σ (D_i^a / V_i)²`. The linear law (`a_w = 1`) is
//! that closed form. For the power law the profile objective `S(a)` (one
//! variable, smooth) is scanned on a grid over [`A_MIN`, `A_MAX`] and its
//! best bracket refined by golden-section search to `A_TOL`, which gives the
//! global least-squares optimum of the two-parameter problem (checked in the
//! tests against an independent two-parameter minimisation). The powers are
//! taken of `D / D_ref` (the geometric mean of `D`) so that `D^a` cannot
//! overflow, and `k` is transformed back.
//!
//! The paper used "an optimization tool" (Sec. 3.2); no crate this project
//! uses offers a bounded one-dimensional minimiser, and the problem is
//! small enough that the closed form plus golden section is exact and fast.

use super::IdentifyError;

/// Lower end of the exponent search (a_w > 0: wear grows with power).
pub const A_MIN: f64 = 0.05;
/// Upper end of the exponent search; a wear exponent beyond 5 is far
/// outside what rubber abrasion shows (the paper: 1.089-1.234).
pub const A_MAX: f64 = 5.0;
/// Grid points of the coarse scan of `S(a)` over [A_MIN, A_MAX].
const A_GRID: usize = 200;
/// Absolute tolerance of the golden-section refinement of `a`.
pub const A_TOL: f64 = 1e-10;

/// One quasi-steady wear condition, in the quantities of Eq. 59-60.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WearPoint {
    /// Frictional energy rate of the whole block Ḋ_s,exp = μ p A v (N mm/s).
    pub frictional_power_n_mm_s: f64,
    /// Abrasion rate V̇_w,exp = Δm / (ρ Δt) (mm³/s).
    pub wear_rate_mm3_s: f64,
}

impl WearPoint {
    /// Build a point from a wear test: friction coefficient `mu`, pressure
    /// `p` (MPa), top area `area` (mm²), velocity `v` (mm/s), abrasive
    /// distance `l` (mm), mass loss `dm` (mg) and density `rho` (g/mm³);
    /// Eq. 59-60 with Δt = L / v.
    pub fn from_test(mu: f64, p: f64, area: f64, v: f64, l: f64, dm_mg: f64, rho: f64) -> Self {
        let dt = l / v;
        WearPoint {
            frictional_power_n_mm_s: mu * p * area * v,
            wear_rate_mm3_s: (dm_mg * 1e-3 / rho) / dt,
        }
    }
}

/// The form of the wear law.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum WearLawForm {
    /// `a_w = 1` (Table 3, columns 2-3).
    Linear,
    /// `a_w` identified with `k_w` (Table 3, columns 4-5).
    Power,
}

/// The error measure minimised (Eq. 61).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ErrorMeasure {
    /// Absolute: `√(1/n Σ (V̇_exp − V̇)²)` (mm³/s).
    Absolute,
    /// Relative: `√(1/n Σ ((V̇_exp − V̇) / V̇_exp)²)` (-).
    Relative,
}

/// An identified wear law and its figures of merit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WearFit {
    /// The law's form.
    pub form: WearLawForm,
    /// The error measure that was minimised.
    pub measure: ErrorMeasure,
    /// Wear coefficient k_w (mm³/s per (N mm/s)^a_w; mm²/N for a_w = 1).
    pub k_w: f64,
    /// Wear exponent a_w (1 for the linear law).
    pub a_w: f64,
    /// The minimised error of Eq. 61, in the measure's unit.
    pub mean_error: f64,
    /// Coefficient of determination, Eq. 62 (absolute residuals).
    pub r2: f64,
}

impl WearFit {
    /// The law's abrasion rate V̇ = k_w Ḋ^a_w (mm³/s) at `d` (N mm/s).
    pub fn rate(&self, d: f64) -> f64 {
        self.k_w * d.powf(self.a_w)
    }
}

/// Identify the wear law of Eq. 42 on `points` (Eq. 59-62).
///
/// Errors: fewer points than parameters, or a non-finite or non-positive
/// frictional power or wear rate (named by its index).
pub fn fit_wear_law(
    points: &[WearPoint],
    form: WearLawForm,
    measure: ErrorMeasure,
) -> Result<WearFit, IdentifyError> {
    let what = "wear-law fit";
    let n_params = match form {
        WearLawForm::Linear => 1,
        WearLawForm::Power => 2,
    };
    if points.len() < n_params + 1 {
        return Err(IdentifyError::new(
            what,
            format!(
                "{} condition(s) for a {}-parameter law: give at least {} conditions",
                points.len(),
                n_params,
                n_params + 1
            ),
        ));
    }
    for (i, p) in points.iter().enumerate() {
        for (name, v) in [
            ("frictional power", p.frictional_power_n_mm_s),
            ("wear rate", p.wear_rate_mm3_s),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(IdentifyError::new(
                    what,
                    format!(
                        "condition {} has {name} {v}: it must be finite and > 0",
                        i + 1
                    ),
                ));
            }
        }
    }
    let d_ref = geometric_mean(points.iter().map(|p| p.frictional_power_n_mm_s));
    let scaled: Vec<(f64, f64)> = points
        .iter()
        .map(|p| (p.frictional_power_n_mm_s / d_ref, p.wear_rate_mm3_s))
        .collect();
    let a_w = match form {
        WearLawForm::Linear => 1.0,
        WearLawForm::Power => best_exponent(&scaled, measure),
    };
    let k_scaled = optimal_k(&scaled, a_w, measure);
    let k_w = k_scaled / d_ref.powf(a_w);
    let fit = WearFit {
        form,
        measure,
        k_w,
        a_w,
        mean_error: 0.0,
        r2: 0.0,
    };
    Ok(WearFit {
        mean_error: mean_error(points, &fit, measure),
        r2: r_squared(points, &fit),
        ..fit
    })
}

/// Eq. 61 for a law on `points`.
pub fn mean_error(points: &[WearPoint], fit: &WearFit, measure: ErrorMeasure) -> f64 {
    let s: f64 = points
        .iter()
        .map(|p| {
            let r = p.wear_rate_mm3_s - fit.rate(p.frictional_power_n_mm_s);
            match measure {
                ErrorMeasure::Absolute => r * r,
                ErrorMeasure::Relative => (r / p.wear_rate_mm3_s).powi(2),
            }
        })
        .sum();
    (s / points.len() as f64).sqrt()
}

/// Eq. 62: `R² = 1 − Σ (V̇_exp − V̇)² / Σ (V̇_exp − mean V̇_exp)²`.
pub fn r_squared(points: &[WearPoint], fit: &WearFit) -> f64 {
    let n = points.len() as f64;
    let mean = points.iter().map(|p| p.wear_rate_mm3_s).sum::<f64>() / n;
    let (mut ss_res, mut ss_tot) = (0.0, 0.0);
    for p in points {
        ss_res += (p.wear_rate_mm3_s - fit.rate(p.frictional_power_n_mm_s)).powi(2);
        ss_tot += (p.wear_rate_mm3_s - mean).powi(2);
    }
    1.0 - ss_res / ss_tot
}

fn geometric_mean(v: impl Iterator<Item = f64>) -> f64 {
    let (s, n) = v.fold((0.0, 0usize), |(s, n), x| (s + x.ln(), n + 1));
    (s / n as f64).exp()
}

/// The optimal `k` for a fixed exponent `a` on scaled points `(D/D_ref, V)`.
fn optimal_k(points: &[(f64, f64)], a: f64, measure: ErrorMeasure) -> f64 {
    let (mut num, mut den) = (0.0, 0.0);
    for &(d, v) in points {
        let da = d.powf(a);
        match measure {
            ErrorMeasure::Absolute => {
                num += v * da;
                den += da * da;
            }
            ErrorMeasure::Relative => {
                num += da / v;
                den += (da / v).powi(2);
            }
        }
    }
    num / den
}

/// The profile objective S(a) = Σ residual² at the optimal k(a).
fn profile_objective(points: &[(f64, f64)], a: f64, measure: ErrorMeasure) -> f64 {
    let k = optimal_k(points, a, measure);
    points
        .iter()
        .map(|&(d, v)| {
            let r = v - k * d.powf(a);
            match measure {
                ErrorMeasure::Absolute => r * r,
                ErrorMeasure::Relative => (r / v).powi(2),
            }
        })
        .sum()
}

/// The exponent minimising S(a): grid scan, then golden section on the
/// bracket around the best grid point.
fn best_exponent(points: &[(f64, f64)], measure: ErrorMeasure) -> f64 {
    let step = (A_MAX - A_MIN) / A_GRID as f64;
    let s = |a: f64| profile_objective(points, a, measure);
    let best = (0..=A_GRID)
        .map(|i| A_MIN + step * i as f64)
        .map(|a| (a, s(a)))
        .min_by(|x, y| x.1.total_cmp(&y.1))
        .map(|(a, _)| a)
        .unwrap_or(1.0);
    golden_section(s, (best - step).max(A_MIN), (best + step).min(A_MAX), A_TOL)
}

/// Golden-section minimisation of a unimodal `f` on `[lo, hi]` to `tol`.
fn golden_section(f: impl Fn(f64) -> f64, mut lo: f64, mut hi: f64, tol: f64) -> f64 {
    let g = 0.5 * (5f64.sqrt() - 1.0);
    let mut x1 = hi - g * (hi - lo);
    let mut x2 = lo + g * (hi - lo);
    let (mut f1, mut f2) = (f(x1), f(x2));
    while hi - lo > tol {
        if f1 <= f2 {
            hi = x2;
            x2 = x1;
            f2 = f1;
            x1 = hi - g * (hi - lo);
            f1 = f(x1);
        } else {
            lo = x1;
            x1 = x2;
            f1 = f2;
            x2 = lo + g * (hi - lo);
            f2 = f(x2);
        }
    }
    0.5 * (lo + hi)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The 4 x 5 (p, v) grid of Section 3.1 with μ = 1, A = 30 x 20 mm².
    fn grid(k: f64, a: f64, noise: impl Fn(usize) -> f64) -> Vec<WearPoint> {
        let mut pts = Vec::new();
        for (i, p) in [0.4, 0.8, 1.2, 1.6].into_iter().enumerate() {
            for (j, v) in [10.0, 50.0, 100.0, 1000.0, 3000.0].into_iter().enumerate() {
                let d: f64 = p * 600.0 * v;
                pts.push(WearPoint {
                    frictional_power_n_mm_s: d,
                    wear_rate_mm3_s: k * d.powf(a) * (1.0 + noise(5 * i + j)),
                });
            }
        }
        pts
    }

    #[test]
    fn from_test_is_eq_59_and_60() {
        // μ 1.1, p 1.2 MPa, A 600 mm², v 100 mm/s, L 4000 mm (Δt 40 s),
        // Δm 112 mg, ρ 1.12e-3 g/mm³: Ḋ = 1.1·1.2·600·100 = 79 200 N mm/s,
        // V = 0.112 g / 1.12e-3 = 100 mm³ over 40 s = 2.5 mm³/s.
        let p = WearPoint::from_test(1.1, 1.2, 600.0, 100.0, 4000.0, 112.0, 1.12e-3);
        assert!((p.frictional_power_n_mm_s - 79_200.0).abs() < 1e-9);
        assert!((p.wear_rate_mm3_s - 2.5).abs() < 1e-12);
    }

    #[test]
    fn noiseless_data_recover_their_law() {
        for measure in [ErrorMeasure::Absolute, ErrorMeasure::Relative] {
            let pts = grid(1.452e-4 / 20f64.powf(1.089), 1.089, |_| 0.0);
            let f = fit_wear_law(&pts, WearLawForm::Power, measure).unwrap();
            assert!((f.a_w - 1.089).abs() < 1e-8, "{measure:?}: a_w {}", f.a_w);
            let k_true = 1.452e-4 / 20f64.powf(1.089);
            assert!(
                (f.k_w / k_true - 1.0).abs() < 1e-7,
                "{measure:?}: k_w {}",
                f.k_w
            );
            assert!(f.mean_error < 1e-9 * pts[19].wear_rate_mm3_s);
            assert!((f.r2 - 1.0).abs() < 1e-12);
            let lin = grid(3.0e-5, 1.0, |_| 0.0);
            let f = fit_wear_law(&lin, WearLawForm::Linear, measure).unwrap();
            assert!((f.k_w / 3.0e-5 - 1.0).abs() < 1e-12);
        }
    }

    /// Independent reference: a two-parameter minimisation of the full
    /// objective in (ln k, a) by coordinate-free Nelder-Mead-like pattern
    /// search from a far start must not find a lower error than the fit.
    #[test]
    fn the_fit_is_the_least_squares_optimum() {
        let noise = |i: usize| 0.12 * ((i as f64 * 2.399).sin());
        let pts = grid(2.0e-6, 1.2, noise);
        for measure in [ErrorMeasure::Absolute, ErrorMeasure::Relative] {
            let f = fit_wear_law(&pts, WearLawForm::Power, measure).unwrap();
            let err = |lnk: f64, a: f64| {
                let trial = WearFit {
                    k_w: lnk.exp(),
                    a_w: a,
                    ..f
                };
                mean_error(&pts, &trial, measure)
            };
            // Pattern search from (ln k, a) = (ln 1e-5, 0.8).
            let (mut x, mut y, mut h) = ((1e-5f64).ln(), 0.8, 0.5);
            let mut best = err(x, y);
            while h > 1e-12 {
                let mut moved = false;
                for (dx, dy) in [(h, 0.0), (-h, 0.0), (0.0, h), (0.0, -h), (h, -h), (-h, h)] {
                    let e = err(x + dx, y + dy);
                    if e < best {
                        (x, y, best, moved) = (x + dx, y + dy, e, true);
                    }
                }
                if !moved {
                    h *= 0.5;
                }
            }
            assert!(
                f.mean_error <= best * (1.0 + 1e-9),
                "{measure:?}: fit {} > pattern search {}",
                f.mean_error,
                best
            );
            assert!(
                (f.a_w - y).abs() < 1e-4,
                "{measure:?}: a {} vs {}",
                f.a_w,
                y
            );
        }
    }

    #[test]
    fn r2_is_eq_62() {
        let pts = grid(3.0e-5, 1.0, |i| if i % 2 == 0 { 0.1 } else { -0.1 });
        let f = fit_wear_law(&pts, WearLawForm::Linear, ErrorMeasure::Absolute).unwrap();
        let mean = pts.iter().map(|p| p.wear_rate_mm3_s).sum::<f64>() / 20.0;
        let ss_res: f64 = pts
            .iter()
            .map(|p| (p.wear_rate_mm3_s - f.k_w * p.frictional_power_n_mm_s).powi(2))
            .sum();
        let ss_tot: f64 = pts.iter().map(|p| (p.wear_rate_mm3_s - mean).powi(2)).sum();
        assert!((f.r2 - (1.0 - ss_res / ss_tot)).abs() < 1e-14);
        assert!(f.r2 < 1.0 && f.r2 > 0.9);
    }

    #[test]
    fn bad_input_is_named() {
        let mut pts = grid(3.0e-5, 1.0, |_| 0.0);
        pts[3].wear_rate_mm3_s = f64::NAN;
        let e = fit_wear_law(&pts, WearLawForm::Linear, ErrorMeasure::Relative).unwrap_err();
        assert!(e.reason.contains("condition 4"), "{e}");
        let e = fit_wear_law(&pts[..2], WearLawForm::Power, ErrorMeasure::Absolute).unwrap_err();
        assert!(e.reason.contains("at least 3"), "{e}");
    }
}
