//! `treadwear mesh`.

use crate::error::{Error, Result};

/// Arguments of `treadwear mesh`.
#[derive(Debug, clap::Args)]
pub struct Args {}

/// Run `treadwear mesh`.
pub fn run(_args: &Args) -> Result<()> {
    Err(Error::stage("mesh", "not built yet"))
}
