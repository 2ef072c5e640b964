//! Plots (SVG) and reports.

pub mod plot;
mod run;

pub use plot::{panels, Plot, Scale, Series, Style, PALETTE};
pub use run::{campaign_index_html, inline_image, mesh_svg, test_report_html};
