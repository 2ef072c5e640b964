//! `treadwear fit`.

use crate::error::{Error, Result};

/// Arguments of `treadwear fit`.
#[derive(Debug, clap::Args)]
pub struct Args {}

/// Run `treadwear fit`.
pub fn run(_args: &Args) -> Result<()> {
    Err(Error::stage("fit", "not built yet"))
}
