//! Plots (SVG) and reports.

mod demo;
pub mod plot;

pub use demo::demo_index_html;
pub use plot::{panels, Plot, Scale, Series, Style, PALETTE};
