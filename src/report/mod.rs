//! Plots (SVG) and reports.

mod demo;
pub mod plot;
mod run;

pub use demo::demo_index_html;
pub use plot::{panels, Plot, Scale, Series, Style, PALETTE};
pub use run::{campaign_index_html, inline_image, mesh_svg, test_report_html};
