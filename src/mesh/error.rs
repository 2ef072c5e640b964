//! Errors of the mesh stage.

use std::path::PathBuf;

/// A mesh that must not be used, or a mesh file that cannot be read.
/// Element ids are 0-based (the `.inp` numbers them from 1).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MeshError {
    /// An element has a corner with non-positive Jacobian (folded or clockwise).
    #[error("element {element} (inp id {}) is inverted: scaled Jacobian {scaled_jacobian:.4} <= 0; the mesh folds there (check the contour near this element or change the node counts)", element + 1)]
    Inverted {
        element: usize,
        scaled_jacobian: f64,
    },
    /// An element is valid but too distorted for the solver.
    #[error("element {element} (inp id {}) is badly shaped: scaled Jacobian {scaled_jacobian:.4} < {min_allowed} (change the node counts or smooth the contour more)", element + 1)]
    BadShape {
        element: usize,
        scaled_jacobian: f64,
        min_allowed: f64,
    },
    /// An element is too elongated.
    #[error("element {element} (inp id {}) has aspect ratio {aspect_ratio:.2} > {max_allowed} (balance --nx and --ny with the block's length and height)", element + 1)]
    Stretched {
        element: usize,
        aspect_ratio: f64,
        max_allowed: f64,
    },
    /// A mesh parameter is out of range.
    #[error("invalid mesh parameter {name} = {value}: {reason}")]
    Param {
        name: &'static str,
        value: String,
        reason: String,
    },
    /// The mesh carries no sliding direction: its side sets are missing
    /// (0 nodes) or not on opposite sides.
    #[error("the mesh has no node sets LEADING and TRAILING on opposite sides ({leading_nodes} and {trailing_nodes} nodes): the counter surface moves from the leading towards the trailing side (`treadwear mesh` writes both)")]
    NoLeadingSide {
        leading_nodes: usize,
        trailing_nodes: usize,
    },
    /// The contour or block is not a plausible tread block (size, unit,
    /// orientation) or the mesh's quality is not finite.
    #[error("{0}")]
    Implausible(String),
    /// A mesh file (`.inp`) has a problem at a line (1-based).
    #[error("{}:{line}: {reason}", file.display())]
    Parse {
        file: PathBuf,
        line: usize,
        reason: String,
    },
}
