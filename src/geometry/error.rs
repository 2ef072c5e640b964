//! Errors of the geometry stage (contour checks, spline fit, edge seeding).

/// A contour that cannot be smoothed or seeded, with the values that failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GeometryError {
    /// Fewer distinct points than the fit needs.
    #[error(
        "contour has {n} distinct points, at least {min} are needed (a photo contour has hundreds)"
    )]
    TooFewPoints { n: usize, min: usize },
    /// A coordinate is NaN or infinite.
    #[error("contour point {index} is not finite: ({x}, {y})")]
    NonFinite { index: usize, x: f64, y: f64 },
    /// Two non-adjacent contour segments cross.
    #[error("contour segments {i} and {j} (0-based, segment k joins points k and k+1) cross at ({x:.4}, {y:.4}) mm: the contour is self-intersecting")]
    SelfIntersecting { i: usize, j: usize, x: f64, y: f64 },
    /// All points lie on one line: the contour encloses no area.
    #[error("the contour's {n} points are collinear (all on one line, enclosed area {area_mm2:.3e} mm^2): it is degenerate, not the outline of a block")]
    Collinear { n: usize, area_mm2: f64 },
    /// Two non-adjacent segments lie on one line and overlap: the contour
    /// runs back along itself (a zero-width spike), it does not cross.
    #[error("contour segments {i} and {j} (0-based, segment k joins points k and k+1) are collinear and overlap at ({x:.4}, {y:.4}) mm: the contour runs back along itself (degenerate)")]
    CollinearOverlap { i: usize, j: usize, x: f64, y: f64 },
    /// A parameter is out of range.
    #[error("invalid parameter {name} = {value}: {reason}")]
    Param {
        name: &'static str,
        value: String,
        reason: String,
    },
    /// The four block corners could not be placed in counter-clockwise order.
    #[error("cannot find the four block corners on the contour: {reason}")]
    Corners { reason: String },
}
