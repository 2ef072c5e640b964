//! `treadwear bench material`.

use crate::error::{Error, Result};

/// Arguments of `treadwear bench material`.
#[derive(Debug, clap::Args)]
pub struct Args {}

/// Run the benchmark.
pub fn run(_args: &Args) -> Result<()> {
    Err(Error::stage("bench material", "not built yet"))
}
