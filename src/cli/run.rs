//! `treadwear run`: the main job on a campaign: photos -> mesh -> wear test
//! -> experiment vs simulation -> report, for every test folder.

use crate::error::{Error, Result};
use crate::geometry::orient::LeadingOption;
use crate::pipeline::run::{run_campaign, CampaignSummary, RunJob};
use crate::pipeline::wear::LawSource;
use crate::wear::Algorithm;
use std::io::IsTerminal;
use std::path::PathBuf;

/// Arguments of `treadwear run`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Campaign folder (campaign.toml, friction.csv, wear.csv, tests/).
    pub campaign: PathBuf,
    /// Only this test folder (repeatable; default: every folder under tests/).
    #[arg(long)]
    pub test: Vec<String>,
    /// Output folder: one sub-folder per test, summary.json and index.html.
    #[arg(long, default_value = "out/run")]
    pub out: PathBuf,
    /// pp: post-processing re-meshing after each run; am: adaptive meshing.
    #[arg(long, default_value = "pp", value_parser = ["pp", "am"])]
    pub algorithm: String,
    /// Wear law file with a [wear] table (default: fitted to the campaign's
    /// wear.csv, linear law with relative error).
    #[arg(long)]
    pub wear: Option<PathBuf>,
    /// Runs per test (default: `runs` of each test.toml).
    #[arg(long)]
    pub runs: Option<usize>,
    /// Elements along the contact surface.
    #[arg(long, default_value_t = 32)]
    pub nx: usize,
    /// Elements through the height.
    #[arg(long, default_value_t = 8)]
    pub ny: usize,
    /// Leading edge: auto, min-x or max-x.
    #[arg(long, default_value = "auto", value_parser = super::mesh::parse_leading)]
    pub leading: LeadingOption,
    /// Tests run at once (default: the number of cores).
    #[arg(long)]
    pub jobs: Option<usize>,
    /// No progress lines on stderr.
    #[arg(long)]
    pub quiet: bool,
    /// Print the campaign summary as JSON on stdout instead of the table.
    #[arg(long)]
    pub json: bool,
}

/// Build the job of `args`.
pub fn job(args: &Args) -> Result<RunJob> {
    let mut job = RunJob::new(&args.campaign, &args.out);
    job.tests = args.test.clone();
    job.algorithm = if args.algorithm == "am" {
        Algorithm::Adaptive { update_every: 1 }
    } else {
        Algorithm::PostProcessing
    };
    if let Some(w) = &args.wear {
        job.law = LawSource::File(w.clone());
    }
    job.runs = args.runs;
    job.nx = args.nx;
    job.ny = args.ny;
    job.leading = args.leading;
    if let Some(j) = args.jobs {
        if j == 0 {
            return Err(Error::Argument {
                name: "--jobs".into(),
                value: "0".into(),
                reason: "must be >= 1".into(),
            });
        }
        job.jobs = j;
    }
    job.verbose = !args.quiet && !args.json;
    job.bars = job.verbose && std::io::stderr().is_terminal();
    Ok(job)
}

/// Print the campaign summary: one block per test with the figures of the
/// comparison.
pub fn print_summary(s: &CampaignSummary) {
    println!(
        "treadwear run on {}: {} tests, {} failed ({} at once, {:.2} s)",
        s.campaign,
        s.tests.len(),
        s.failed,
        s.jobs,
        s.total_wall_s
    );
    for d in &s.details {
        let c = &d.compare.contour;
        let m = &d.compare.mass;
        println!("{}:", d.test);
        println!(
            "  photos:  {:.3} px/mm, {} inliers, residual {:.3} px; photo-derived mass loss {:.2} mg",
            d.photos.px_per_mm, d.photos.alignment.inliers, d.photos.alignment.residual_px, d.photos.mass_loss_mg
        );
        println!(
            "  mesh:    {} elements, min scaled Jacobian {:.3}",
            d.mesh.elements, d.mesh.min_scaled_jacobian
        );
        println!(
            "  wear:    {} runs, k_w = {:.4e}, a_w = {}, mu_sp = {:.3}; {} increments, min scaled Jacobian {:.3}",
            d.wear.runs, d.wear.k_w, d.wear.a_w, d.wear.mu_sp, d.wear.increments, d.wear.min_scaled_jacobian
        );
        println!(
            "  profile: RMS {:.4} mm, max {:.4} mm, bias {:+.4} mm, Hausdorff {:.4} mm, signed area {:+.4} mm^2, flagged {:.2} mm",
            c.profile_rms_mm, c.profile_max_mm, c.profile_bias_mm, c.hausdorff_mm, c.signed_area_mm2, c.flagged_length_mm
        );
        for r in &c.regions {
            println!(
                "  {:<9} {:5.1}..{:5.1} mm: RMS {:.4} mm, bias {:+.4} mm",
                r.name, r.x_from_mm, r.x_to_mm, r.rms_mm, r.bias_mm
            );
        }
        let pct = |v: Option<f64>| v.map_or("n/a".to_string(), |p| format!("{p:+.2} %"));
        println!(
            "  mass:    simulated {:.2} mg, weighed {}, photo {:.2} mg; simulated vs weighed {}, photo vs weighed {}",
            m.simulated_mg,
            m.weighed_mg.map_or("n/a".into(), |w| format!("{w:.2} mg")),
            m.photo_mg,
            pct(m.simulated_vs_weighed_pct),
            pct(m.photo_vs_weighed_pct)
        );
        let walls: Vec<String> = d
            .stage_wall_s
            .iter()
            .map(|(k, v)| format!("{k} {v:.2} s"))
            .collect();
        println!(
            "  wall:    {} (total {:.2} s)",
            walls.join(", "),
            d.total_wall_s
        );
    }
    match (&s.loop_verdict, &s.loop_error) {
        (Some(v), _) => {
            println!("loop:    {v} (loop/loop.html)");
            for t in &s.loop_tests {
                let pct =
                    |v: Option<f64>| v.map_or("n/a".into(), |x| format!("{:.1} %", 100.0 * x));
                let mm = |v: Option<f64>| v.map_or("n/a".into(), |x| format!("{x:.4} mm"));
                match &t.error {
                    None => println!(
                        "         {}: mass series {} -> {}, profile RMS {} -> {} (baseline -> extended law)",
                        t.name,
                        pct(t.mass_rel_rmse_before),
                        pct(t.mass_rel_rmse_after),
                        mm(t.profile_rms_before_mm),
                        mm(t.profile_rms_after_mm)
                    ),
                    Some(e) => println!("         {}: rerun failed: {e}", t.name),
                }
                if let Some(n) = &t.not_attributed {
                    println!("         {}: not attributed: {n}", t.name);
                }
            }
        }
        (None, Some(e)) => println!("loop:    could not run: {e}"),
        _ => {}
    }
    for t in s.tests.iter().filter(|t| t.status == "failed") {
        println!("{}: FAILED: {}", t.test, t.error.as_deref().unwrap_or(""));
    }
}

/// Run `treadwear run`.
pub fn run(args: &Args) -> Result<()> {
    let job = job(args)?;
    let s = run_campaign(&job)?;
    if args.json {
        println!(
            "{}",
            serde_json::to_string_pretty(&s).map_err(|e| Error::Encode {
                what: "summary".into(),
                reason: e.to_string()
            })?
        );
    } else {
        print_summary(&s);
        println!("wrote {} (open index.html)", args.out.display());
    }
    if s.failed > 0 {
        return Err(Error::stage(
            "run",
            format!(
                "{} of {} tests failed (listed in {}/summary.json)",
                s.failed,
                s.tests.len(),
                args.out.display()
            ),
        ));
    }
    Ok(())
}
