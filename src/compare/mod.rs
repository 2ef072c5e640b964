//! Comparisons of block shapes and mass losses.
//!
//! [`photo_wear`]: wear measured from the aligned before/after photos
//! (Hartung et al. 2021, Section 3.3.2): the worn area between the two
//! contours, times the block width and the rubber density, is the
//! photo-derived mass loss; the wear profile `h(x)` along the contact
//! surface is the vertical distance between the two bottom curves.

mod photo_wear;

pub use photo_wear::{
    bottom_curve, clip_below, photo_wear, PhotoWear, PhotoWearError, PhotoWearParams, WearProfile,
};
