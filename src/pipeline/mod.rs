//! The only place where files meet stages: read inputs, call the pure stage
//! functions, write outputs through staged [`crate::io::OutDir`]s.
pub mod simulate;

pub mod contour;
pub mod discrepancy;
pub mod fit;
pub mod mesh;
pub mod photos;
pub mod run;
pub mod samples;
pub mod test_loop;
pub mod wear;
