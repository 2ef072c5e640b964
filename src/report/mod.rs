//! Plots (SVG) and reports.

pub mod plot;

pub use plot::{Plot, Scale, Series, Style, PALETTE};
