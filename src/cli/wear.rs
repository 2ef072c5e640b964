//! `treadwear wear`: the multi-run wear test of one test folder (Section 2.4).

use crate::error::{Error, Result};
use crate::fe::Params;
use crate::pipeline::wear::{wear, LawSource, WearRequest};
use crate::wear::{Algorithm, NodalLaw};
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
    /// Wear law file with a [wear] table (as written by `treadwear fit wear --out`).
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
    let stage = args.params.read()?;
    let law = match (&args.wear, args.k_w) {
        (Some(p), _) => LawSource::File(p.clone()),
        (None, Some(k)) => LawSource::Values {
            k_w: k,
            a_w: args.a_w.unwrap_or(1.0),
        },
        (None, None) => match stage.wear {
            Some(w) => LawSource::Values {
                k_w: w.k_w,
                a_w: w.a_w,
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
        out: args.out.clone(),
    };
    let r = wear(&req)?;
    println!(
        "wear law: k_w = {:.6e}, a_w = {}, basis block, nodal law {:?} ({})",
        r.wear_law.k_w, r.wear_law.a_w, r.wear_law.nodal_law, r.wear_law.source
    );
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
    println!(
        "total {:.2} s; wrote {}",
        r.total_wall_s,
        args.out.display()
    );
    Ok(())
}
