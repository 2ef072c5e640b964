//! Candidate covariates of the discrepancy loop; the forms an effect may
//! take and the fitted effect are the wear law's extensions
//! ([`crate::wear::extension`]: an effect the loop selects is an extension
//! the `wear` stage applies).

pub(crate) use crate::wear::extension::sig;
pub use crate::wear::extension::{Extension as Effect, Form};

/// A candidate covariate: a recorded column of wear.csv (by its header
/// name), a test condition or a derived quantity, one value per condition.
#[derive(Debug, Clone, PartialEq)]
pub struct Covariate {
    /// Name (the column header, `pressure_mpa`, `velocity_mm_s`, `mu`,
    /// `frictional_power`).
    pub name: String,
    /// What it is: `recorded`, `condition` or `derived (μ p v)`.
    pub kind: String,
    /// Values, one per condition.
    pub values: Vec<f64>,
}
