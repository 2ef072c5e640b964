//! `treadwear bench mesh`.

use crate::error::{Error, Result};

/// Arguments of `treadwear bench mesh`.
#[derive(Debug, clap::Args)]
pub struct Args {}

/// Run the benchmark.
pub fn run(_args: &Args) -> Result<()> {
    Err(Error::stage("bench mesh", "not built yet"))
}
