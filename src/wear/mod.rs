//! Wear stage (Section 3.3.2): what is integrated from the FE stage's
//! converged increments.
//!
//! * [`energy`]: the nodal frictional energy D_i (Eq. 47), accumulated
//!   increment by increment as an [`crate::fe::Observer`].
//! * [`remesh`]: moving the block mesh by given nodal wear (Eq. 50-58):
//!   contact, free boundary and inner nodes, and the mesh check.

pub mod energy;
mod error;
pub mod remesh;

pub use energy::FrictionalEnergy;
pub use error::RemeshError;
pub use remesh::{
    tributary_lengths, FreeEdges, InnerRule, Moved, NodalWear, RemeshParams, Remesher,
};
