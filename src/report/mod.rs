//! Plots (SVG) and reports.
