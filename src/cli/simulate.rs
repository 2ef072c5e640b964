//! `treadwear simulate`.

use crate::error::{Error, Result};

/// Arguments of `treadwear simulate`.
#[derive(Debug, clap::Args)]
pub struct Args {}

/// Run `treadwear simulate`.
pub fn run(_args: &Args) -> Result<()> {
    Err(Error::stage("simulate", "not built yet"))
}
