//! `treadwear samples`.

use crate::error::{Error, Result};
use crate::pipeline::samples;
use crate::pipeline::wear::LawSource;
use crate::synth::campaign::{LAB_A_PX_PER_MM, LAB_A_SEED};
use crate::synth::effects::{EffectKind, Strength};
use crate::synth::CaseSet;
use std::path::PathBuf;

/// Arguments of `treadwear samples`.
#[derive(Debug, clap::Args)]
#[command(args_conflicts_with_subcommands = true, subcommand_negates_reqs = true)]
pub struct Args {
    /// `experiment`: a synthetic experiment with a known answer instead.
    #[command(subcommand)]
    pub command: Option<Sub>,
    /// Output folder (written atomically: nothing appears if anything fails).
    #[arg(long, required = true)]
    pub out: Option<PathBuf>,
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
    /// With --bench-cases: only these cases, a comma-separated list of case
    /// names of either set (`--cases` is always a list of case names; an
    /// unknown name is an error that lists the known ones).
    #[arg(long, value_delimiter = ',', requires = "bench_cases")]
    pub cases: Vec<String>,
    /// With --bench-cases: which generated cases, `standard` (the
    /// benchmark's cases), `holdout` (another camera set-up and rendering)
    /// or `all`.
    #[arg(long, default_value = "standard", requires = "bench_cases")]
    pub set: CaseSet,
}

/// Subcommands of `treadwear samples`.
#[derive(Debug, clap::Subcommand)]
pub enum Sub {
    /// A synthetic experiment with a known answer: the after photo of each
    /// test drawn from the project's own wear simulation (the wear test with
    /// the declared law on the 32 x 8 mesh of the before contour, as
    /// `treadwear run` meshes it), written as a campaign folder that
    /// `treadwear run` reads.
    #[command(
        after_help = "Example:\n  treadwear samples experiment --test p1.2-v100 --runs 2 --out out/experiment\n  treadwear run out/experiment --out out/experiment-run"
    )]
    Experiment(ExperimentArgs),
    /// Campaign-level data (friction.csv, wear.csv, campaign.toml,
    /// material.toml; no tests) with one hidden effect on the wear rate,
    /// written only to OUT/truth.json (docs/samples.md).
    #[command(
        after_help = "Example:\n  treadwear samples effect --kind recorded-covariate --seed 3 --out out/effect\n  treadwear loop out/effect"
    )]
    Effect(EffectArgs),
}

/// Arguments of `treadwear samples effect`.
#[derive(Debug, clap::Args)]
pub struct EffectArgs {
    /// Kind of the hidden effect.
    #[arg(long, value_enum)]
    pub kind: EffectKind,
    /// Strength: the part of the effect the baseline law cannot absorb is 1x
    /// (weak) or 4x (strong) the noise floor of the log wear rate.
    #[arg(long, value_enum, default_value = "strong")]
    pub strength: Strength,
    /// Seed (baseline law, noise, distractor columns and the effect's details).
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Output campaign folder (written atomically).
    #[arg(long)]
    pub out: PathBuf,
}

/// Arguments of `treadwear samples experiment`.
#[derive(Debug, clap::Args)]
pub struct ExperimentArgs {
    /// Source campaign, rendered by `treadwear samples` (its tests have truth.json).
    #[arg(long, default_value = "samples/lab-a")]
    pub campaign: PathBuf,
    /// Only this test folder (repeatable; default: every test).
    #[arg(long)]
    pub test: Vec<String>,
    /// Truth law k_w (mm^2/N, whole-block basis; default: fitted to the
    /// campaign's wear.csv, the law `treadwear run` uses without --wear).
    #[arg(long)]
    pub k_w: Option<f64>,
    /// Truth law a_w (default 1 with --k-w).
    #[arg(long)]
    pub a_w: Option<f64>,
    /// Runs (default: `runs` of each test.toml).
    #[arg(long)]
    pub runs: Option<usize>,
    /// Mesh the simulation on the contour the photo chain measures on the
    /// before photo (`photo`, what `treadwear run` meshes) or on the exact
    /// truth outline (`truth`).
    #[arg(long, value_enum, default_value = "photo")]
    pub mesh_on: samples::ExperimentMesh,
    /// Output campaign folder (written atomically).
    #[arg(long)]
    pub out: PathBuf,
}

/// Run `treadwear samples`.
pub fn run(args: &Args) -> Result<()> {
    match &args.command {
        Some(Sub::Experiment(e)) => return run_experiment(e),
        Some(Sub::Effect(e)) => return run_effect(e),
        None => {}
    }
    let out = args.out.as_ref().ok_or_else(|| Error::Argument {
        name: "--out".into(),
        value: String::new(),
        reason: "an output folder is required".into(),
    })?;
    let reports = if args.bench_cases {
        let cases = samples::select_cases(&args.cases, args.set)?;
        samples::write_bench_cases(out, &cases)?
    } else {
        let c = samples::campaign_spec(&args.campaign, args.seed, args.px_per_mm)?;
        samples::write_campaign(out, &c)?
    };
    print_reports(&reports);
    println!("wrote {}", out.display());
    Ok(())
}

/// Run `treadwear samples experiment`: one line per test with the truth
/// law, the simulated and the photo-area mass loss.
fn run_experiment(a: &ExperimentArgs) -> Result<()> {
    let campaign = super::bundled_or(&a.campaign)?;
    let mut job = samples::ExperimentJob::new(&campaign, &a.out);
    job.tests = a.test.clone();
    job.runs = a.runs;
    job.mesh_on = a.mesh_on;
    job.law = match (a.k_w, a.a_w) {
        (Some(k_w), a_w) => LawSource::Values {
            k_w,
            a_w: a_w.unwrap_or(1.0),
        },
        (None, None) => LawSource::Fit,
        (None, Some(_)) => {
            return Err(Error::Argument {
                name: "--a-w".into(),
                value: a.a_w.map(|v| v.to_string()).unwrap_or_default(),
                reason: "give --k-w with --a-w".into(),
            })
        }
    };
    let reports = samples::simulated_experiment(&job)?;
    println!(
        "{:<12} {:>11} {:>5} {:>5} {:>9} {:>10} {:>10} {:>10} {:>7} {:>8}",
        "test",
        "k_w",
        "a_w",
        "runs",
        "elements",
        "sim mg",
        "photo mg",
        "area mm2",
        "wear s",
        "render s"
    );
    for r in &reports {
        let Some(s) = &r.truth.simulation else {
            continue;
        };
        println!(
            "{:<12} {:>11.4e} {:>5} {:>5} {:>9} {:>10.3} {:>10.3} {:>10.4} {:>7.2} {:>8.2}",
            r.test,
            s.k_w,
            s.a_w,
            s.runs,
            r.elements,
            s.mass_loss_mg.last().copied().unwrap_or(0.0),
            r.truth.mass_loss_mg,
            r.truth.area_between_mm2,
            r.wear_s,
            r.render_s
        );
    }
    println!("wrote {}", a.out.display());
    Ok(())
}

/// Run `treadwear samples effect`: what was written, without the effect
/// (that is in truth.json only).
fn run_effect(a: &EffectArgs) -> Result<()> {
    let truth = samples::write_effect_campaign(a.kind, a.strength, a.seed, &a.out)?;
    let cols = |c: &[String]| {
        if c.is_empty() {
            "-".to_string()
        } else {
            c.join(", ")
        }
    };
    println!(
        "campaign {}: {} conditions x {} repetitions, sliding distance {}",
        truth.campaign,
        truth.conditions.len(),
        truth.repetitions,
        if truth.distance_varies {
            "per condition"
        } else {
            "4000 mm"
        }
    );
    println!(
        "extra columns: wear.csv: {}; friction.csv: {}",
        cols(&truth.wear_extra_columns),
        cols(&truth.friction_extra_columns)
    );
    println!(
        "the hidden effect is in {}",
        a.out.join("truth.json").display()
    );
    println!("wrote {}", a.out.display());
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
