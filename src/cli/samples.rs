//! `treadwear samples`.

use crate::error::{Error, Result};

/// Arguments of `treadwear samples`.
#[derive(Debug, clap::Args)]
pub struct Args {}

/// Run `treadwear samples`.
pub fn run(_args: &Args) -> Result<()> {
    Err(Error::stage("samples", "not built yet"))
}
