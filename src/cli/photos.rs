//! `treadwear photos` and `treadwear align`.

use crate::error::{Error, Result};

/// Arguments of `treadwear photos`.
#[derive(Debug, clap::Args)]
pub struct Args {}

/// Arguments of `treadwear align`.
#[derive(Debug, clap::Args)]
pub struct AlignArgs {}

/// Run `treadwear photos`.
pub fn run(_args: &Args) -> Result<()> {
    Err(Error::stage("photos", "not built yet"))
}

/// Run `treadwear align`.
pub fn run_align(_args: &AlignArgs) -> Result<()> {
    Err(Error::stage("align", "not built yet"))
}
