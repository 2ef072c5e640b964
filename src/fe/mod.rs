//! Finite element solver: plane-strain block, frictional contact, test steps (Section 3.3.1).
//!
//! * [`element`]: 4-node plane-strain quadrilateral, total Lagrangian, F-bar.
//! * [`assembly`]: sparse pattern and faer sparse LU (symbolic once per pattern).
//! * [`contact`]: node-to-rigid-surface contact, augmented Lagrangian, Coulomb
//!   friction regularised by Eq. 45 or Eq. 46; frictionless mount face.
//! * [`steps`]: the five steps of Table 4.
//! * [`model`]: the block's mesh, material, supports, candidates, sliding direction.
//! * [`topology`]: equation numbers, pattern, symbolic LU (once per mesh topology).
//! * [`reference`]: the updatable reference configuration (coordinates,
//!   tributary lengths, penalties).
//! * [`system`]: residual and tangent of the equilibrium system.
//! * [`stepper`]: one increment, Newton with line search inside the Uzawa loop.
//! * [`record`]: contact post-processing of a converged increment.
//! * [`observer`]: the caller's hook after every converged increment.
//! * [`cursor`]: where a run stands in its steps (to resume it).
//! * [`driver`]: the increment loop with cut-back over the steps.
//! * `fold`: the fold-through check of every converged increment (boundary
//!   self-intersection, corner Jacobians).
//! * [`solver`]: the solver of one model and the collecting entry point `run`.
//! * [`state`]: committed state and the per-increment contact output.

pub mod assembly;
pub mod calculix;
pub mod contact;
pub mod cursor;
pub mod driver;
pub mod element;
pub mod error;
mod fold;
pub mod kernels;
pub mod model;
pub mod observer;
pub mod output;
pub mod params;
pub mod plausible;
mod record;
pub mod reference;
pub mod solver;
pub mod state;
pub mod static_lu;
mod stepper;
pub mod steps;
mod system;
pub mod topology;

pub use contact::FrictionLaw;
pub use cursor::{Cursor, Predictor, StepStart};
pub use driver::{RunOutcome, RunStatus, StepSummary};
pub use element::{Element, Quad4};
pub use error::FeError;
pub use kernels::Kernels;
pub use model::{Model, Support};
pub use observer::{Action, Observer};
pub use params::Params;
pub use reference::Reference;
pub use solver::{Simulation, Solver};
pub use state::{ContactHistory, ContactNodeRecord, Frame, IncrementRecord, State};
pub use stepper::SolveCounts;
pub use steps::{Step, TestProgram, Vertical, STEP_NAMES};
pub use topology::{CandidateDofs, Topology};
