//! treadwear: tire tread wear on block level.
//!
//! Data flows one way (see README, "Architecture"):
//! `photo -> geometry -> mesh -> fe -> wear -> compare -> discrepancy`, with `material` and
//! `identify` feeding the FE stage; `io`, `pipeline`, `report` and `cli` wire the
//! stages together and are the only places that touch files.
//!
//! Conventions, enforced at the boundaries: image pixels are indexed as the
//! `image`/`imageproc` crates index them, `(x = column, y = row)` with row
//! down and the centre of pixel `(c, r)` at `(c, r)`; only the scaling step of
//! the photo stage converts pixels to mm. World coordinates are (x, y) in mm
//! with y up and x along the sliding direction; closed contours and element
//! nodes are counter-clockwise; units are mm, N, s, MPa (N/mm^2), g.

pub mod config;
pub mod error;
pub mod io;
pub mod polygon;

pub mod compare;
pub mod discrepancy;
pub mod fe;
pub mod geometry;
pub mod identify;
pub mod material;
pub mod mesh;
pub mod photo;
pub mod rng;
pub mod synth;
pub mod wear;

pub mod bench;
pub mod cli;
pub mod pipeline;
pub mod report;

pub use error::{Error, Result};
