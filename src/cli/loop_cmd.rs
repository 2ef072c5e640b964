//! `treadwear loop`: the discrepancy loop on a campaign's wear characteristic.

use crate::discrepancy::LoopParams;
use crate::error::Result;
use crate::pipeline::discrepancy::{loop_campaign, summary_text};
use std::path::PathBuf;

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
}

/// Run `treadwear loop`.
pub fn run(a: &Args) -> Result<()> {
    let params = LoopParams {
        permutations: a.permutations,
        level: a.level,
        seed: a.seed,
        max_effects: a.max_effects,
    };
    let out = loop_campaign(&a.campaign, &params, a.out.as_deref())?;
    print!("{}", summary_text(&out));
    for f in &out.files {
        println!("wrote {}", f.display());
    }
    Ok(())
}
