//! Discrepancy: the residual between the wear law and the measured wear
//! characteristic -> the effect the model lacks -> the extended law, with
//! the error before and after (issue 13, campaign level). `loop` is a Rust
//! keyword, hence the name.
//!
//! * [`data`]: the conditions of a campaign as the loop sees them
//!   (Ḋ_s,exp = μ p A v of Eq. 59, V̇_w,exp = Δm / (ρ Δt) of Eq. 60, the
//!   repetition noise and every recorded covariate), validated once.
//! * [`effect`]: the forms an effect may take, each a factor that multiplies
//!   the wear law of Eq. 42, V̇ = k_w Ḋ^a_w f(x).
//! * [`linear`]: weighted least squares in log space with the closed-form
//!   leave-one-out residuals.
//! * [`series`]: the test level's check of a weighed mass series for a
//!   trend over the runs against the simulation.
//! * [`select`]: the loop itself: baseline, candidates, leave-one-condition-
//!   out cross-validation, the residual permutation test with a max-statistic
//!   correction, forward selection, and what could not be attributed.
//!
//! The stage is pure: it takes values, returns a [`DiscrepancyReport`],
//! reads no file and prints nothing (the pipeline does,
//! `src/pipeline/discrepancy.rs`).

pub mod data;
pub mod effect;
mod error;
pub mod linear;
pub mod select;
pub mod series;
mod stats;

pub use data::{CampaignData, Condition};
pub use effect::{Covariate, Effect, Form};
pub use error::DiscrepancyError;
pub use select::{
    run_loop, Baseline, CandidateScore, DiscrepancyReport, LoopParams, Model, Unattributed,
};
