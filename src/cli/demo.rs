//! `treadwear demo`.

use crate::error::{Error, Result};

/// Arguments of `treadwear demo`.
#[derive(Debug, clap::Args)]
pub struct Args {}

/// Run `treadwear demo`.
pub fn run(_args: &Args) -> Result<()> {
    Err(Error::stage("demo", "not built yet"))
}
