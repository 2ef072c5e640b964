//! `treadwear bench contour`.

use crate::error::{Error, Result};

/// Arguments of `treadwear bench contour`.
#[derive(Debug, clap::Args)]
pub struct Args {}

/// Run the benchmark.
pub fn run(_args: &Args) -> Result<()> {
    Err(Error::stage("bench contour", "not built yet"))
}
