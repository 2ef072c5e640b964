//! Wear stage (Section 3.3.2): what is integrated from the FE stage's
//! converged increments.
//!
//! * [`energy`]: the nodal frictional energy D_i (Eq. 47), accumulated
//!   increment by increment as an [`crate::fe::Observer`].

pub mod energy;

pub use energy::FrictionalEnergy;
