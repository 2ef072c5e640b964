//! `treadwear loop`: the discrepancy loop on a campaign's wear characteristic.

use crate::discrepancy::LoopParams;
use crate::error::Result;
use crate::pipeline::discrepancy::{loop_campaign_tests, summary_text, TestLevel};
use crate::pipeline::run::RunJob;
use std::path::{Path, PathBuf};

/// Arguments of `treadwear loop`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Campaign folder (campaign.toml, wear.csv, friction.csv).
    pub campaign: PathBuf,
    /// Output folder for loop.json, wear_extended.toml and loop.html
    /// (nothing is written without it).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Permutations per significance test.
    #[arg(long, default_value_t = 199)]
    pub permutations: usize,
    /// Family-wise level of each selection round.
    #[arg(long, default_value_t = 0.05)]
    pub level: f64,
    /// Seed of the permutations.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Most effects added.
    #[arg(long, default_value_t = 3)]
    pub max_effects: usize,
    /// Campaign level only: do not rerun the tests with the extended law
    /// (by default, with --out and an effect selected, every test folder of
    /// the campaign is simulated with the baseline and with the extended
    /// law into OUT/tests/<test>/).
    #[arg(long)]
    pub campaign_only: bool,
    /// Tests run at once in the test-level rerun (default: the cores).
    #[arg(long)]
    pub jobs: Option<usize>,
}

/// Run `treadwear loop`.
pub fn run(a: &Args) -> Result<()> {
    let params = LoopParams {
        permutations: a.permutations,
        level: a.level,
        seed: a.seed,
        max_effects: a.max_effects,
    };
    let names = if a.campaign_only || a.out.is_none() || !a.campaign.join("tests").is_dir() {
        Vec::new()
    } else {
        crate::pipeline::run::campaign_tests(&a.campaign)?
    };
    let mut job = RunJob::new(
        &a.campaign,
        a.out.as_deref().unwrap_or(Path::new("out/loop")),
    );
    if let Some(j) = a.jobs {
        job.jobs = j.max(1);
    }
    let level = (!names.is_empty()).then_some(TestLevel::Folders(&job, &names));
    let out = loop_campaign_tests(&a.campaign, &params, a.out.as_deref(), level)?;
    print!("{}", summary_text(&out));
    for f in &out.files {
        println!("wrote {}", f.display());
    }
    Ok(())
}
