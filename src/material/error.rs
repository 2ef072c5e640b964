//! Errors of the material stage: an invalid parameter, named by its key.

/// An invalid material parameter: the key (as in `material.toml`), the value
/// and what is wrong with it.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("`{key}` = {value}: {reason}")]
pub struct ParamError {
    /// Key as written in `material.toml`, e.g. `yeoh.c10` or `maxwell.tau_s[3]`.
    pub key: String,
    /// The offending value.
    pub value: String,
    /// What is wrong and what is expected.
    pub reason: String,
}

impl ParamError {
    pub(crate) fn new(
        key: impl Into<String>,
        value: impl std::fmt::Display,
        reason: impl Into<String>,
    ) -> Self {
        ParamError {
            key: key.into(),
            value: value.to_string(),
            reason: reason.into(),
        }
    }
}

/// Require a finite value.
pub(crate) fn finite(key: &str, v: f64) -> Result<f64, ParamError> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(ParamError::new(key, v, "must be a finite number"))
    }
}

/// Require a finite, strictly positive value.
pub(crate) fn positive(key: &str, v: f64) -> Result<f64, ParamError> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(ParamError::new(key, v, "must be a finite number > 0"))
    }
}
