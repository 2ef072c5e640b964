//! `treadwear bench fe`.

use crate::error::{Error, Result};

/// Arguments of `treadwear bench fe`.
#[derive(Debug, clap::Args)]
pub struct Args {}

/// Run the benchmark.
pub fn run(_args: &Args) -> Result<()> {
    Err(Error::stage("bench fe", "not built yet"))
}
