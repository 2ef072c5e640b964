//! Finite element solver: plane-strain block, frictional contact, test steps (Section 3.3.1).
//!
//! * [`element`]: 4-node plane-strain quadrilateral, total Lagrangian, F-bar.
//! * [`assembly`]: fixed sparsity pattern, faer sparse LU (symbolic once per mesh).
//! * [`contact`]: node-to-rigid-surface contact, augmented Lagrangian, Coulomb
//!   friction regularised by Eq. 45 or Eq. 46; frictionless mount face.
//! * [`steps`]: the five steps of Table 4.
//! * [`solver`]: Newton with line search, Uzawa augmentations, adaptive increments.
//! * [`state`]: committed state and the per-increment contact output.

pub mod assembly;
pub mod calculix;
pub mod contact;
pub mod element;
pub mod output;
pub mod solver;
pub mod state;
pub mod steps;

pub use contact::FrictionLaw;
pub use element::{Element, Quad4};
pub use solver::{FeError, Model, Params, Simulation, Solver, StepSummary};
pub use state::{ContactHistory, ContactNodeRecord, Frame, IncrementRecord, State};
pub use steps::{Step, TestProgram, Vertical, STEP_NAMES};
