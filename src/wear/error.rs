//! Errors of the wear stage.

/// A re-meshing input that cannot be used, or a moved mesh that must not
/// be used. Node and element ids are 0-based (the `.inp` numbers them from 1).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RemeshError {
    /// A re-meshing parameter is out of range.
    #[error("invalid re-meshing parameter {name} = {value}: {reason}")]
    Param {
        name: &'static str,
        value: String,
        reason: String,
    },
    /// The mesh boundary is not one closed loop of boundary faces.
    #[error("the mesh boundary is not one closed loop: re-meshing needs a simply connected block")]
    NotOneLoop,
    /// A node given as worn cannot be worn.
    #[error("worn node {node} (inp id {}) {reason}", node + 1)]
    WornNode { node: usize, reason: &'static str },
    /// A worn node has no boundary face to another worn node, so no
    /// tributary length (Eq. 50).
    #[error("worn node {node} (inp id {}) has no boundary face to another worn node: its reference tributary length A0 (Eq. 50) is zero", node + 1)]
    NoTributaryLength { node: usize },
    /// A per-node or per-mesh-node input has the wrong length.
    #[error("{what}: {got} values, expected {expected}")]
    Length {
        what: &'static str,
        expected: usize,
        got: usize,
    },
    /// A wear height, volume or time step is negative or not finite.
    #[error("worn node {node} (inp id {}): {what} = {value} (must be finite and >= 0)", node + 1)]
    BadWear {
        node: usize,
        what: &'static str,
        value: f64,
    },
    /// The contact faces at a worn node have no defined normal in the
    /// current configuration (zero length or cancelling faces).
    #[error("worn node {node} (inp id {}) has no normal in the current configuration (its contact faces have zero length or cancel)", node + 1)]
    NoNormal { node: usize },
    /// The inner-node system (Eq. 55) could not be factorised.
    #[error("the inner-node system (Eq. 55) cannot be factorised: {reason}")]
    InnerSystem { reason: String },
    /// A moved element has a corner with non-positive Jacobian.
    #[error("after the wear move element {element} (inp id {}) is inverted: scaled Jacobian {scaled_jacobian:.4} <= 0 (the wear is too deep for this mesh: shorten the run or re-mesh from the worn contour)", element + 1)]
    Inverted {
        element: usize,
        scaled_jacobian: f64,
    },
    /// A moved element is valid but too distorted.
    #[error("after the wear move element {element} (inp id {}) is badly shaped: scaled Jacobian {scaled_jacobian:.4} < {min_allowed} (shorten the run or re-mesh from the worn contour)", element + 1)]
    BadShape {
        element: usize,
        scaled_jacobian: f64,
        min_allowed: f64,
    },
    /// The moved outline crosses or touches itself.
    #[error("after the wear move the block outline crosses itself: boundary edge {}-{} meets edge {}-{} (node ids, 0-based)", edges[0][0], edges[0][1], edges[1][0], edges[1][1])]
    SelfIntersection { edges: [[usize; 2]; 2] },
}
