//! `treadwear contour`.

use crate::error::{Error, Result};

/// Arguments of `treadwear contour`.
#[derive(Debug, clap::Args)]
pub struct Args {}

/// Run `treadwear contour`.
pub fn run(_args: &Args) -> Result<()> {
    Err(Error::stage("contour", "not built yet"))
}
