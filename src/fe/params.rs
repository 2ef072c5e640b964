//! Solver parameters: penalty and tolerances of the augmented Lagrangian,
//! Newton and line-search limits, increment control.

use super::contact::FrictionLaw;
use serde::Serialize;

/// Solver parameters (defaults as documented; the paper gives none).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Params {
    /// Normal penalty ε_N of the augmented Lagrangian (MPa/mm).
    pub penalty_mpa_per_mm: f64,
    /// Gap tolerance: largest admissible penetration after augmentation (mm).
    pub gap_tol_mm: f64,
    /// Friction regularisation (Eq. 45 or 46).
    pub friction: FrictionLaw,
    /// Newton iterations per solve before the increment is cut.
    pub max_newton: usize,
    /// Uzawa augmentations per increment.
    pub max_augmentations: usize,
    /// Residual tolerance relative to the force scale.
    pub tol_residual: f64,
    /// Increment growth factor after an easy increment.
    pub growth: f64,
    /// Increments whose Newton solves (each augmentation) converge within
    /// this many iterations count as easy and let the next one grow.
    pub easy_iterations: usize,
    /// Cut-back factor.
    pub cutback: f64,
    /// Smallest increment as a fraction of the step duration.
    pub min_increment: f64,
    /// Largest increment as a fraction of the step duration.
    pub max_increment: f64,
    /// Backtracking line search (halvings; 0 disables).
    pub line_search: usize,
    /// The full Newton step is accepted unless it raises ‖R‖₂ by more than
    /// this factor (the residual mixes penalty-stiff contact rows with the
    /// body's, so a strict decrease rejects good steps).
    pub full_step_growth: f64,
    /// A backtracked step (α < 1) that lowers ‖R‖₂ by less than this
    /// fraction makes the next Newton step a full one, whatever its
    /// residual (0 disables). Near a change of the contact status (stick to
    /// slip, a node closing) the residual mixes penalty-stiff contact rows
    /// with the body's, short steps stall at the same residual for many
    /// iterations, and the full step that changes the status is what
    /// converges; the converged answer does not depend on it. Measured with
    /// `treadwear bench fe --profile`: 0.25 saves 58 of 401 assemblies in
    /// the five-step run (same increments, same forces) and 166 of 283 in
    /// the frictionless compression (docs/fe-speed.md).
    pub stagnation: f64,
    /// Keep a frame per increment (for `.vtu` output).
    pub keep_frames: bool,
    /// Newton predictor: start each increment from the linear extrapolation
    /// of the last two converged increments of the same step (displacements
    /// and surface height, scaled by Δt/Δt_prev, capped at 2); the converged
    /// answer does not depend on the start, only the iteration count does.
    pub predictor: bool,
    /// Linear solver: the static-pivot LU on the AMD order first (true,
    /// default; falls back to the pivoting LU for a matrix whose diagonal
    /// pivot it refuses), or faer's partial-pivoting sparse LU alone
    /// (false). Both give the same solution to round-off; see
    /// [`super::static_lu`].
    pub static_pivots: bool,
}

impl Default for Params {
    fn default() -> Self {
        Params {
            penalty_mpa_per_mm: 1.0e4,
            gap_tol_mm: 1.0e-4,
            friction: FrictionLaw::default(),
            max_newton: 16,
            max_augmentations: 30,
            tol_residual: 1.0e-8,
            growth: 1.5,
            easy_iterations: 5,
            cutback: 0.5,
            min_increment: 1.0e-7,
            max_increment: 1.0,
            line_search: 5,
            full_step_growth: 10.0,
            stagnation: 0.25,
            keep_frames: true,
            predictor: true,
            static_pivots: true,
        }
    }
}
