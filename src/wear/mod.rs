//! Wear stage (Section 3.3.2): what is integrated from the FE stage's
//! converged increments.
//!
//! * [`energy`]: the nodal frictional energy D_i (Eq. 47), accumulated
//!   increment by increment as an [`crate::fe::Observer`].
//! * [`law`]: the wear law V̇ = k_w Ḋ^a_w (Eq. 42) and its nodal forms.
//! * [`driver`]: the multi-run wear test with post-processing re-meshing
//!   or adaptive meshing (Section 2.4).
//! * [`extension`]: factors f(x) that multiply the law (the effects the
//!   discrepancy loop adds, `[[wear.extension]]`).
//! * [`steady`]: the steady-state extrapolation of the sand-paper step.
//! * [`remesh`]: moving the block mesh by given nodal wear (Eq. 50-58):
//!   contact, free boundary and inner nodes, and the mesh check.

pub mod driver;
pub mod energy;
mod error;
pub mod extension;
pub mod law;
pub mod remesh;
pub mod steady;

pub use driver::{
    run_wear_test, Algorithm, NodalWearRecord, RunRecord, WearError, WearOutcome, WearTest,
};
pub use energy::FrictionalEnergy;
pub use error::RemeshError;
pub use extension::{history_run_factors, Extension, Form};
pub use law::{NodalLaw, WearLaw, WearLawError};
pub use remesh::{
    tributary_lengths, FreeEdges, InnerRule, Moved, NodalWear, NormalFrame, RemeshParams, Remesher,
};
pub use steady::{SteadyPower, SteadyWindow};
