//! `treadwear simulate`: the five steps of Table 4 for one (p, v) condition.

use crate::error::{Error, Result};
use crate::fe::{FrictionLaw, Params};
use crate::geometry::orient::LeadingOption;
use crate::mesh::QuadMesh;
use crate::pipeline::simulate::{simulate, SimulateRequest};
use std::path::PathBuf;

/// Arguments of `treadwear simulate`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Block mesh as Abaqus .inp (from `treadwear mesh`).
    #[arg(long, conflicts_with = "block")]
    pub mesh: Option<PathBuf>,
    /// Simulate an unworn rectangular block LENGTHxHEIGHT in mm instead of
    /// --mesh (e.g. 30x11.245; `x` or `X`; each side 0.01..1000 mm).
    #[arg(long, value_name = "LxH", allow_hyphen_values = true)]
    pub block: Option<String>,
    /// Elements along the block length (with --block; the paper's 25).
    #[arg(long, default_value_t = 25)]
    pub nx: usize,
    /// Elements over the block height (with --block; the paper's 9).
    #[arg(long, default_value_t = 9)]
    pub ny: usize,
    /// Campaign folder (campaign.toml, friction.csv, ...).
    #[arg(long)]
    pub campaign: Option<PathBuf>,
    /// Material file overriding the campaign's material.
    #[arg(long)]
    pub material: Option<PathBuf>,
    /// Nominal pressure p (MPa).
    #[arg(long)]
    pub pressure: f64,
    /// Sliding velocity v (mm/s).
    #[arg(long)]
    pub velocity: f64,
    /// Sand-paper friction coefficient (overrides friction.csv).
    #[arg(long)]
    pub mu: Option<f64>,
    /// Steps to run, comma-separated, of the five of Table 4 in order:
    /// contact, loading, ramping, sliding-on-aluminum, sliding-on-sandpaper
    /// (the run stops after the last one listed; default: all five).
    #[arg(long, value_delimiter = ',')]
    pub steps: Option<Vec<String>>,
    /// Friction regularisation: bilinear:G_CRIT_MM (Eq. 45) or tanh:EPS_MM_S
    /// (Eq. 46) (default: `[solver] friction` of --params, else bilinear:0.05).
    #[arg(long)]
    pub friction: Option<String>,
    /// Leading edge (the side the counter surface reaches first): auto = the
    /// mesh's node set `leading` (with --block: min x), or min-x / max-x to
    /// put it there. The counter surface moves from leading to trailing.
    #[arg(long, default_value = "auto", value_parser = super::mesh::parse_leading)]
    pub leading: LeadingOption,
    /// Do not write .vtu frames.
    #[arg(long)]
    pub no_frames: bool,
    /// Output folder.
    #[arg(long)]
    pub out: PathBuf,
    #[command(flatten)]
    pub params: super::ParamsArg,
}

/// Parse `LxH` (the one parser of `--block`, [`super::parse_block`]).
pub fn parse_block(s: &str) -> Result<(f64, f64)> {
    super::parse_block(s)
}

/// Parse the friction law option (see [`crate::config::parse_friction`]).
pub fn parse_friction(s: &str) -> Result<FrictionLaw> {
    crate::config::parse_friction(s).map_err(|reason| Error::Argument {
        name: "--friction".into(),
        value: s.into(),
        reason,
    })
}

/// The solver's parameters: defaults, then `[solver]` of --params, then
/// the command line.
fn solver_params(args: &Args) -> Result<Params> {
    let mut p = Params::default();
    args.params.read()?.solver.apply(&mut p);
    if let Some(f) = &args.friction {
        p.friction = parse_friction(f)?;
    }
    p.keep_frames = !args.no_frames;
    Ok(p)
}

/// Read the mesh given by --mesh or --block.
pub fn load_mesh(
    mesh: &Option<PathBuf>,
    block: &Option<String>,
    nx: usize,
    ny: usize,
) -> Result<(QuadMesh, String)> {
    match (mesh, block) {
        (Some(p), _) => crate::pipeline::simulate::read_mesh(p),
        (None, Some(b)) => {
            let (l, h) = parse_block(b)?;
            crate::pipeline::mesh::check_segments(nx, ny)?;
            Ok((
                QuadMesh::rectangle(l, h, nx, ny),
                format!("rectangle {l} x {h} mm, {nx} x {ny} elements"),
            ))
        }
        (None, None) => Err(Error::Argument {
            name: "--mesh".into(),
            value: String::new(),
            reason: "give --mesh MESH.inp or --block LxH".into(),
        }),
    }
}

/// Largest `--pressure` accepted, MPa: far above what a rubber tread block
/// carries (the paper's grid is 0.4..1.6 MPa), so a larger value is a unit
/// slip (kPa for MPa).
pub const PRESSURE_MAX_MPA: f64 = 10.0;
/// Largest `--velocity` accepted, mm/s (100 m/s; the paper's grid ends at
/// 3000 mm/s), so a larger value is a unit slip.
pub const VELOCITY_MAX_MM_S: f64 = 1e5;

/// Reject a pressure or velocity beyond the physical range of the test rig.
fn check_condition(args: &Args) -> Result<()> {
    for (name, v, max, unit) in [
        ("--pressure", args.pressure, PRESSURE_MAX_MPA, "MPa"),
        ("--velocity", args.velocity, VELOCITY_MAX_MM_S, "mm/s"),
    ] {
        if v.is_finite() && v > max {
            return Err(Error::Argument {
                name: name.into(),
                value: super::short(v),
                reason: format!(
                    "above {max} {unit}, beyond what a tread block on a friction tester sees (the paper's grid: 0.4..1.6 MPa, 10..3000 mm/s); is the unit {unit}?"
                ),
            });
        }
    }
    Ok(())
}

/// Run `treadwear simulate`.
pub fn run(args: &Args) -> Result<()> {
    check_condition(args)?;
    let (mesh, mesh_source) = load_mesh(&args.mesh, &args.block, args.nx, args.ny)?;
    let req = SimulateRequest {
        mesh,
        mesh_source,
        campaign: args.campaign.clone(),
        material: args.material.clone(),
        pressure_mpa: args.pressure,
        velocity_mm_s: args.velocity,
        mu: args.mu,
        steps: args.steps.clone(),
        out: args.out.clone(),
        frames: !args.no_frames,
        solver: solver_params(args)?,
        leading: args.leading,
    };
    let r = simulate(&req)?;
    println!(
        "{}: the counter surface moves in {}",
        r.leading_reason, r.sliding_direction
    );
    for s in &r.steps {
        println!(
            "{:<22} t = {:>9.5} s  increments {:>4}  Newton {:>5}  F_N = {:>8.4} N/mm  F_T = {:>8.4} N/mm  compression {:.4} mm  centre p {:.4} MPa  {:.3} s",
            s.name, s.end_time_s, s.increments, s.newton_iterations, s.normal_force_n, s.tangential_force_n, s.compression_mm, s.center_pressure_mpa, s.wall_s
        );
    }
    println!(
        "mu_sp = {:.4} ({}); wrote {}",
        r.mu_sp,
        r.mu_sp_source,
        args.out.display()
    );
    Ok(())
}
