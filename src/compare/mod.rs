//! Comparisons of block shapes and mass losses.
//!
//! * [`photo_wear`]: wear measured from the aligned before/after photos
//!   (Hartung et al. 2021, Section 3.3.2): the worn area between the two
//!   contours, times the block width and the rubber density, is the
//!   photo-derived mass loss; the wear profile `h(x)` along the contact
//!   surface is the vertical distance between the two bottom curves.
//! * [`compare_contours`]: the simulated against the photo-measured worn
//!   contour (Section 3.3.3, Figs. 20-21): profile difference by region,
//!   Hausdorff distance, signed area, flagged particles.
//! * [`compare_mass`]: simulated, weighed and photo-derived mass loss
//!   (Fig. 19).

mod contours;
mod mass;
mod photo_wear;

pub use contours::{
    compare_contours, hausdorff, CompareError, CompareParams, ContourComparison, FlaggedSection,
    LeadingEnd, ProfilePair, RegionFigures,
};
pub use mass::{compare_mass, MassComparison, MassPoint};
pub use photo_wear::{
    bottom_curve, clip_below, photo_wear, same_block, PhotoWear, PhotoWearError, PhotoWearParams,
    SameBlock, WearProfile, SAME_BLOCK_MAX_LENGTH_DIFF_MM, SAME_BLOCK_MAX_UPPER_RMS_MM,
};
