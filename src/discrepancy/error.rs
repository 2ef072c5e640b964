//! Errors of the discrepancy stage.

/// The loop cannot run on this campaign; the message names the condition or
/// the covariate and says what to do.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("discrepancy loop: {reason}")]
pub struct DiscrepancyError {
    /// What went wrong.
    pub reason: String,
}

impl DiscrepancyError {
    pub(crate) fn new(reason: impl Into<String>) -> Self {
        DiscrepancyError {
            reason: reason.into(),
        }
    }
}
