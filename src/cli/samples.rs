//! `treadwear samples`.

use crate::error::Result;
use crate::pipeline::samples;
use crate::synth::campaign::{LAB_A_PX_PER_MM, LAB_A_SEED};
use crate::synth::CaseSet;
use std::path::PathBuf;

/// Arguments of `treadwear samples`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Output folder (written atomically: nothing appears if anything fails).
    #[arg(long)]
    pub out: PathBuf,
    /// Campaign to generate.
    #[arg(long, default_value = "lab-a")]
    pub campaign: String,
    /// Seed of the campaign (the bundled samples/lab-a uses the default).
    #[arg(long, default_value_t = LAB_A_SEED)]
    pub seed: u64,
    /// Resolution of the campaign photos, px/mm.
    #[arg(long, default_value_t = LAB_A_PX_PER_MM)]
    pub px_per_mm: f64,
    /// Write the benchmark cases as test folders OUT/<case>/ instead of a campaign.
    #[arg(long)]
    pub bench_cases: bool,
    /// With --bench-cases: only these cases (comma-separated names, of
    /// either set).
    #[arg(long, value_delimiter = ',')]
    pub cases: Vec<String>,
    /// With --bench-cases: which cases, `standard` (synth::bench_cases),
    /// `holdout` (synth::holdout_cases: another camera set-up and
    /// rendering) or `all`.
    #[arg(long, default_value = "standard")]
    pub set: CaseSet,
}

/// Run `treadwear samples`.
pub fn run(args: &Args) -> Result<()> {
    let reports = if args.bench_cases {
        let cases = samples::select_cases(&args.cases, args.set)?;
        samples::write_bench_cases(&args.out, &cases)?
    } else {
        let c = samples::campaign_spec(&args.campaign, args.seed, args.px_per_mm)?;
        samples::write_campaign(&args.out, &c)?
    };
    print_reports(&reports);
    println!("wrote {}", args.out.display());
    Ok(())
}

/// One line per case: image size, truth area and weighed mass loss, and the
/// time `render_pair` took (wall, and CPU of all threads).
fn print_reports(reports: &[samples::CaseReport]) {
    println!(
        "{:<18} {:>11} {:>6} {:>7} {:>9} {:>9} {:>9} {:>9}",
        "case", "size px", "MP", "px/mm", "area mm2", "mass mg", "wall s", "cpu s"
    );
    for r in reports {
        let [w, h] = r.image_size_px;
        println!(
            "{:<18} {:>11} {:>6.2} {:>7.1} {:>9.4} {:>9.2} {:>9.2} {:>9}",
            r.folder,
            format!("{w}x{h}"),
            (w as f64 * h as f64) / 1e6,
            r.truth.px_per_mm,
            r.truth.area_between_mm2,
            r.truth.mass_loss_weighed_mg,
            r.render_s,
            r.render_cpu_s
                .map(|c| format!("{c:.2}"))
                .unwrap_or_else(|| "-".into())
        );
    }
}
