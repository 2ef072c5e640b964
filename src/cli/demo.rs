//! `treadwear demo`: the main job (`treadwear run`) on the bundled sample
//! campaign, written to `out/demo`.

use crate::error::Result;
use std::path::PathBuf;

/// Arguments of `treadwear demo`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Campaign folder (docs/formats.md).
    #[arg(long, default_value = "samples/lab-a")]
    pub campaign: PathBuf,
    /// Only this test folder under `<campaign>/tests/` (repeatable; default: all).
    #[arg(long)]
    pub test: Vec<String>,
    /// Runs per test (default: `runs` of each test.toml).
    #[arg(long)]
    pub runs: Option<usize>,
    /// Output folder.
    #[arg(long, default_value = "out/demo")]
    pub out: PathBuf,
    /// No progress lines on stderr.
    #[arg(long)]
    pub quiet: bool,
}

/// Run `treadwear demo`: `treadwear run CAMPAIGN --out DIR` with the defaults.
pub fn run(args: &Args) -> Result<()> {
    let campaign = super::bundled_or(&args.campaign)?;
    let run = super::run::Args {
        campaign,
        test: args.test.clone(),
        out: args.out.clone(),
        algorithm: "pp".into(),
        wear: None,
        runs: args.runs,
        nx: 32,
        ny: 8,
        leading: crate::geometry::orient::LeadingOption::Auto,
        jobs: None,
        quiet: args.quiet,
        json: false,
    };
    super::run::run(&run)
}
