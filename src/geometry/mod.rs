//! Geometry: contours in mm, smoothing B-splines, edge seeding.

mod contour;

pub use contour::Contour;
