//! Geometry: contours in mm, smoothing B-splines, edge seeding.

mod bspline;
mod error;
pub mod orient;
mod seed;
mod validate;

pub use crate::polygon::Contour;
pub use bspline::{
    chord_length_params, estimate_noise, fit_smoothing_spline, BSpline, SmoothingParams, SplineFit,
};
pub use error::GeometryError;
pub use seed::{find_corners, seed_edges, Corners, EdgeSeed, SeedParams};
pub use validate::{collinear, segments_collinear, segments_cross, MIN_CONTOUR_POINTS};
