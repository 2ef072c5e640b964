//! Errors of the identification stage.

/// Identification failed on valid-looking input; the message names the value.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{what}: {reason}")]
pub struct IdentifyError {
    /// What was being identified (e.g. `Yeoh fit`).
    pub what: String,
    /// What went wrong and what to do.
    pub reason: String,
}

impl IdentifyError {
    pub(crate) fn new(what: impl Into<String>, reason: impl Into<String>) -> Self {
        IdentifyError {
            what: what.into(),
            reason: reason.into(),
        }
    }
}
