//! The campaign's wear characteristic as the loop sees it.

use super::DiscrepancyError;
use crate::identify::WearPoint;

/// One quasi-steady wear condition (one row of wear.csv).
#[derive(Debug, Clone, PartialEq)]
pub struct Condition {
    /// Where the row came from, used in messages (e.g. `wear.csv:15`).
    pub label: String,
    /// Pressure p (MPa).
    pub pressure_mpa: f64,
    /// Velocity v (mm/s).
    pub velocity_mm_s: f64,
    /// Friction coefficient μ.
    pub mu: f64,
    /// Ḋ_s,exp = μ p A v of the whole block (N mm/s), Eq. 59.
    pub frictional_power_n_mm_s: f64,
    /// V̇_w,exp = Δm / (ρ Δt) (mm³/s), Eq. 60.
    pub wear_rate_mm3_s: f64,
    /// Standard deviation of ln V̇ of the mean, (s_Δm / Δm) / √n, when the
    /// row gives the repetitions' standard deviation (n = 1 without
    /// `repetitions`).
    pub log_sigma: Option<f64>,
    /// Recorded covariates, in the order of [`CampaignData::covariate_names`].
    pub covariates: Vec<f64>,
}

impl Condition {
    /// A condition from a wear test (Eq. 59-60 with Δt = L / v): friction
    /// `mu`, pressure `p` (MPa), top area `area` (mm²), velocity `v` (mm/s),
    /// abrasive distance `l` (mm), mean mass loss `dm_mg`, its standard
    /// deviation over the repetitions `std_mg` and their number `reps`
    /// (if given), density `rho` (g/mm³) and the recorded covariates.
    #[allow(clippy::too_many_arguments)]
    pub fn from_test(
        label: impl Into<String>,
        mu: f64,
        p: f64,
        area: f64,
        v: f64,
        l: f64,
        dm_mg: f64,
        std_mg: Option<f64>,
        reps: Option<f64>,
        rho: f64,
        covariates: Vec<f64>,
    ) -> Self {
        let w = WearPoint::from_test(mu, p, area, v, l, dm_mg, rho);
        Condition {
            label: label.into(),
            pressure_mpa: p,
            velocity_mm_s: v,
            mu,
            frictional_power_n_mm_s: w.frictional_power_n_mm_s,
            wear_rate_mm3_s: w.wear_rate_mm3_s,
            log_sigma: std_mg.map(|s| s / dm_mg / reps.unwrap_or(1.0).max(1.0).sqrt()),
            covariates,
        }
    }
}

/// A campaign's conditions and the names of its recorded covariates,
/// validated: at least 3 conditions (the baseline k_w, a_w and one left out),
/// positive finite p, v, μ, Ḋ, V̇, finite covariates, a positive noise where
/// given.
#[derive(Debug, Clone, PartialEq)]
pub struct CampaignData {
    conditions: Vec<Condition>,
    covariate_names: Vec<String>,
}

impl CampaignData {
    /// Validate; errors name the condition's label and the value.
    pub fn new(
        conditions: Vec<Condition>,
        covariate_names: Vec<String>,
    ) -> Result<Self, DiscrepancyError> {
        let n = conditions.len();
        if n < 3 {
            return Err(DiscrepancyError::new(format!(
                "{n} condition(s): the baseline law has 2 parameters (k_w, a_w) and leave-one-condition-out cross-validation needs at least 3 conditions (an effect with m parameters needs 3 + m)"
            )));
        }
        for (i, name) in covariate_names.iter().enumerate() {
            if covariate_names[..i].contains(name) {
                return Err(DiscrepancyError::new(format!(
                    "covariate '{name}' appears twice"
                )));
            }
        }
        for c in &conditions {
            for (name, v) in [
                ("pressure_mpa", c.pressure_mpa),
                ("velocity_mm_s", c.velocity_mm_s),
                ("mu", c.mu),
                ("frictional power", c.frictional_power_n_mm_s),
                ("wear rate", c.wear_rate_mm3_s),
            ] {
                if !(v.is_finite() && v > 0.0) {
                    return Err(DiscrepancyError::new(format!(
                        "{}: {name} is {v}; it must be finite and > 0",
                        c.label
                    )));
                }
            }
            if let Some(s) = c.log_sigma {
                if !(s.is_finite() && s > 0.0) {
                    return Err(DiscrepancyError::new(format!(
                        "{}: the relative noise of the mean is {s}; mass_loss_std_mg must be > 0",
                        c.label
                    )));
                }
            }
            if c.covariates.len() != covariate_names.len() {
                return Err(DiscrepancyError::new(format!(
                    "{}: {} covariate values for {} covariate names",
                    c.label,
                    c.covariates.len(),
                    covariate_names.len()
                )));
            }
            for (name, v) in covariate_names.iter().zip(&c.covariates) {
                if !v.is_finite() {
                    return Err(DiscrepancyError::new(format!(
                        "{}: covariate '{name}' is {v}; give a number or drop the column",
                        c.label
                    )));
                }
            }
        }
        Ok(CampaignData {
            conditions,
            covariate_names,
        })
    }

    /// The conditions.
    pub fn conditions(&self) -> &[Condition] {
        &self.conditions
    }

    /// Names of the recorded covariates.
    pub fn covariate_names(&self) -> &[String] {
        &self.covariate_names
    }

    /// ln V̇ of each condition.
    pub fn log_rates(&self) -> Vec<f64> {
        self.conditions
            .iter()
            .map(|c| c.wear_rate_mm3_s.ln())
            .collect()
    }

    /// The noise of ln V̇ of each condition, if every condition gives it.
    pub fn log_sigmas(&self) -> Option<Vec<f64>> {
        self.conditions.iter().map(|c| c.log_sigma).collect()
    }
}
