//! Errors of the FE stage: typed, each naming the step, the time and the
//! element or node it concerns.

use serde::Serialize;

/// Errors of the FE stage; each names the step, the time and the element or node.
#[derive(Debug, Clone, PartialEq, thiserror::Error, Serialize)]
pub enum FeError {
    /// An increment failed at the smallest allowed size.
    #[error("step '{step}', t = {time_s:.6e} s: increment of {dt_s:.3e} s did not converge and cannot be cut further (residual {residual:.3e} N after {iterations} Newton iterations)")]
    Diverged {
        step: String,
        time_s: f64,
        dt_s: f64,
        residual: f64,
        iterations: usize,
    },
    /// The tangent was singular at the smallest allowed increment.
    #[error("step '{step}', t = {time_s:.6e} s: increment of {dt_s:.3e} s did not converge and cannot be cut further (residual NaN N after {iterations} Newton iterations; singular tangent: the counter surface has no active contact node or the block is unsupported)")]
    SingularTangent {
        step: String,
        time_s: f64,
        dt_s: f64,
        iterations: usize,
    },
    /// An element inverted (det F ≤ 0) at the smallest allowed increment.
    #[error("step '{step}', t = {time_s:.6e} s: element {element} inverted (det F = {det_f:.3e}) and the increment cannot be cut further; the mesh folds there (nodes {nodes:?})")]
    InvertedElement {
        step: String,
        time_s: f64,
        element: usize,
        det_f: f64,
        nodes: Vec<usize>,
    },
    /// The deformed boundary crosses itself in a converged increment: the
    /// block folds through itself (there is no self-contact), a state the
    /// run does not continue from (Sec. 3.3.1, Fig. 17a: the paper's code
    /// aborted the unworn block there). Edges as node ids (0-based).
    #[error("step '{step}', t = {time_s:.6e} s: the deformed boundary crosses itself: boundary edge {edge_a:?} meets boundary edge {edge_b:?} (node ids, 0-based); the block folds through itself there and has no self-contact, so the run stops at the last increment before")]
    BoundaryFold {
        step: String,
        time_s: f64,
        edge_a: [usize; 2],
        edge_b: [usize; 2],
    },
    /// A corner Jacobian of an element became non-positive in a converged
    /// increment (positive in the reference), although det F is positive
    /// at its Gauss points: the element folds at that corner.
    #[error("step '{step}', t = {time_s:.6e} s: element {element} folds at its corner node {node} (corner Jacobian {det_j:.3e} mm², positive in the reference; nodes {nodes:?}); the run stops at the last increment before")]
    FoldedCorner {
        step: String,
        time_s: f64,
        element: usize,
        node: usize,
        det_j: f64,
        nodes: Vec<usize>,
    },
    /// The mesh has no contact candidate nodes.
    #[error("mesh has no contact set: node set '{set}' is missing or empty (the solver needs the free boundary nodes as contact candidates)")]
    NoContactSet { set: String },
    /// The sliding direction cannot be taken from the mesh's side node sets.
    #[error("cannot take the sliding direction from the mesh: {reason} (the counter surface moves from the node set 'leading' towards 'trailing'; `treadwear mesh` writes both)")]
    NoSlidingDirection { reason: String },
    /// A model or parameter value is out of range.
    #[error("invalid value {name} = {value}: {reason}")]
    Invalid {
        name: String,
        value: String,
        reason: String,
    },
}
