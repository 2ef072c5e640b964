//! `treadwear wear`: the multi-run wear test of one test folder (Section 2.4).

use crate::error::{Error, Result};
use crate::fe::Params;
use crate::pipeline::wear::{wear, LawSource, WearRequest};
use crate::wear::{Algorithm, NodalLaw, SteadyWindow};
use std::path::PathBuf;

/// Arguments of `treadwear wear`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Block mesh as Abaqus .inp (from `treadwear mesh`).
    #[arg(long)]
    pub mesh: PathBuf,
    /// Campaign folder (campaign.toml, friction.csv, wear.csv, tests/).
    #[arg(long)]
    pub campaign: PathBuf,
    /// Test folder name under CAMPAIGN/tests/ (its test.toml gives p, v, runs).
    #[arg(long)]
    pub test: String,
    /// pp: post-processing re-meshing after each run (Section 2.4.1);
    /// am: adaptive meshing inside the sand-paper step (Section 2.4.2).
    #[arg(long, default_value = "pp", value_parser = ["pp", "am"])]
    pub algorithm: String,
    /// With --algorithm am: increments of the sand-paper step between mesh updates.
    #[arg(long, default_value_t = 1)]
    pub update_every: usize,
    /// Runs (default: `runs` of test.toml).
    #[arg(long)]
    pub runs: Option<usize>,
    /// Wear law file with a [wear] table and optional [[wear.extension]] tables (as written by `treadwear fit wear --out` or `treadwear loop --out`).
    #[arg(long, conflicts_with_all = ["k_w", "a_w"])]
    pub wear: Option<PathBuf>,
    /// k_w of the block law V̇ = k_w Ḋ^a_w (mm³/s per (N mm/s)^a_w).
    #[arg(long = "k-w")]
    pub k_w: Option<f64>,
    /// a_w of the block law (default 1 with --k-w).
    #[arg(long = "a-w", requires = "k_w")]
    pub a_w: Option<f64>,
    /// density: ḣ = k_w A^(a_w-1) (P_i/A0_i)^a_w (mesh-independent);
    /// paper: Eq. 42 applied to the node's power w·P_i.
    #[arg(long, default_value = "density", value_parser = ["density", "paper"])]
    pub nodal_law: String,
    /// Length (mm) over which each node's wear is spread along the worn
    /// boundary before the mesh moves (0: node by node, as the paper).
    #[arg(long, default_value_t = 1.0)]
    pub spread_mm: f64,
    /// With --algorithm pp: steady-state extrapolation of the sand-paper
    /// step. Once its nodal frictional power changes by less than TOL
    /// (relative) over the window, the rest of the track is integrated from
    /// the steady power instead of simulated (docs/wear.md).
    #[arg(long, value_name = "TOL")]
    pub steady: Option<f64>,
    /// With --steady: sliding distance the window covers (mm; default 5).
    #[arg(long, value_name = "MM", requires = "steady")]
    pub steady_window_mm: Option<f64>,
    /// With --steady: converged increments the window holds (default 3, >= 2).
    #[arg(long, value_name = "N", requires = "steady")]
    pub steady_increments: Option<usize>,
    /// Output folder.
    #[arg(long)]
    pub out: PathBuf,
    #[command(flatten)]
    pub params: super::ParamsArg,
}

/// Run `treadwear wear`.
pub fn run(args: &Args) -> Result<()> {
    let (mesh, mesh_source) = crate::pipeline::simulate::read_mesh(&args.mesh)?;
    let algorithm = match args.algorithm.as_str() {
        "am" => {
            if args.update_every == 0 {
                return Err(Error::Argument {
                    name: "--update-every".into(),
                    value: "0".into(),
                    reason: "must be >= 1 (increments between mesh updates)".into(),
                });
            }
            Algorithm::Adaptive {
                update_every: args.update_every,
            }
        }
        _ => Algorithm::PostProcessing,
    };
    let steady = match args.steady {
        None => None,
        Some(tol) => {
            let d = SteadyWindow::default();
            let w = SteadyWindow {
                tol,
                window_mm: args.steady_window_mm.unwrap_or(d.window_mm),
                increments: args.steady_increments.unwrap_or(d.increments),
            };
            let bad = |name: &str, value: String, reason: &str| Error::Argument {
                name: name.into(),
                value,
                reason: reason.into(),
            };
            if !matches!(algorithm, Algorithm::PostProcessing) {
                return Err(bad(
                    "--steady",
                    tol.to_string(),
                    "is an option of --algorithm pp only (adaptive meshing moves the mesh inside the step)",
                ));
            }
            if !(w.tol >= 0.0 && w.tol.is_finite()) {
                return Err(bad(
                    "--steady",
                    tol.to_string(),
                    "must be a finite tolerance >= 0",
                ));
            }
            if !(w.window_mm >= 0.0 && w.window_mm.is_finite()) {
                return Err(bad(
                    "--steady-window-mm",
                    w.window_mm.to_string(),
                    "must be a length >= 0 in mm",
                ));
            }
            if w.increments < 2 {
                return Err(bad(
                    "--steady-increments",
                    w.increments.to_string(),
                    "must be >= 2",
                ));
            }
            Some(w)
        }
    };
    let stage = args.params.read()?;
    let law = match (&args.wear, args.k_w) {
        (Some(p), _) => LawSource::File(p.clone()),
        (None, Some(k)) => LawSource::Values {
            k_w: k,
            a_w: args.a_w.unwrap_or(1.0),
        },
        (None, None) => match stage.wear {
            Some(table) => LawSource::Law {
                table,
                source: args
                    .params
                    .file
                    .as_ref()
                    .map_or("--params".into(), |p| p.display().to_string()),
            },
            None => LawSource::Fit,
        },
    };
    let mut solver = Params::default();
    stage.solver.apply(&mut solver);
    let req = WearRequest {
        mesh,
        mesh_source,
        campaign: args.campaign.clone(),
        test: args.test.clone(),
        algorithm,
        runs: args.runs,
        law,
        nodal_law: if args.nodal_law == "paper" {
            NodalLaw::Paper
        } else {
            NodalLaw::Density
        },
        solver,
        spread_mm: args.spread_mm,
        steady,
        progress: None,
        out: args.out.clone(),
    };
    let r = wear(&req)?;
    println!(
        "wear law: k_w = {:.6e}, a_w = {}, basis block, nodal law {:?} ({})",
        r.wear_law.k_w, r.wear_law.a_w, r.wear_law.nodal_law, r.wear_law.source
    );
    for e in &r.wear_law.extensions {
        match (e.value, e.factor) {
            (Some(x), Some(f)) => println!(
                "  extension {} ({}): {} = {} from {} -> factor {:.4} on k_w",
                e.covariate, e.form, e.covariate, x, e.source, f
            ),
            _ => println!(
                "  extension {} ({}): run factors {:.4} .. {:.4} on k_w ({})",
                e.covariate,
                e.form,
                e.run_factors.first().copied().unwrap_or(1.0),
                e.run_factors.last().copied().unwrap_or(1.0),
                e.source
            ),
        }
    }
    println!(
        "test {}: p = {} MPa, v = {} mm/s, mu_sp = {:.4} ({})",
        r.test, r.pressure_mpa, r.velocity_mm_s, r.mu_sp, r.mu_sp_source
    );
    println!(
        "{:>4} {:>12} {:>12} {:>10} {:>12} {:>12} {:>10} {:>7} {:>6} {:>8}",
        "run",
        "volume mm3",
        "area mm2",
        "mass mg",
        "cumul. mg",
        "energy N mm",
        "max h mm",
        "min SJ",
        "incr",
        "wall s"
    );
    for run in &r.runs {
        let x = &run.record;
        println!(
            "{:>4} {:>12.5} {:>12.6} {:>10.4} {:>12.4} {:>12.1} {:>10.5} {:>7.3} {:>6} {:>8.3}",
            x.run,
            x.wear_volume_mm3,
            x.mesh_area_loss_mm2,
            x.mass_loss_mg,
            x.cumulative_mass_loss_mg,
            x.frictional_energy_n_mm,
            x.max_wear_depth_mm,
            x.min_scaled_jacobian,
            x.increments,
            run.wall_s
        );
    }
    if let Some(w) = &r.steady {
        let from: Vec<f64> = r
            .runs
            .iter()
            .filter_map(|x| x.record.extrapolated_from_s)
            .collect();
        let lo = from.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = from.iter().copied().fold(0.0, f64::max);
        println!(
            "steady-state extrapolation (tol {}, window {} mm / {} increments): {} of {} runs extrapolated{}",
            w.tol,
            w.window_mm,
            w.increments,
            from.len(),
            r.runs.len(),
            if from.is_empty() {
                String::new()
            } else {
                format!(", the sand-paper step simulated to {lo:.4}-{hi:.4} s")
            }
        );
    }
    println!(
        "total {:.2} s; wrote {}",
        r.total_wall_s,
        args.out.display()
    );
    Ok(())
}
