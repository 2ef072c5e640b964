//! Plots (SVG) and reports.

pub mod plot;

pub use plot::{panels, Plot, Scale, Series, Style, PALETTE};
