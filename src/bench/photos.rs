//! `treadwear bench photos`.

use crate::error::{Error, Result};

/// Arguments of `treadwear bench photos`.
#[derive(Debug, clap::Args)]
pub struct Args {}

/// Run the benchmark.
pub fn run(_args: &Args) -> Result<()> {
    Err(Error::stage("bench photos", "not built yet"))
}
