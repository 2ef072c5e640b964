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
    /// Rectangular block LxH in mm instead of --mesh (e.g. 30x11.245).
    #[arg(long)]
    pub block: Option<String>,
    /// Elements along the block length (with --block).
    #[arg(long, default_value_t = 25)]
    pub nx: usize,
    /// Elements over the block height (with --block).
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
    /// Steps to run, comma-separated (stops after the last one listed).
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

/// Parse `LxH`.
pub fn parse_block(s: &str) -> Result<(f64, f64)> {
    let bad = || Error::Argument {
        name: "--block".into(),
        value: s.into(),
        reason: "expected LENGTHxHEIGHT in mm, e.g. 30x11.245".into(),
    };
    let (a, b) = s.split_once('x').ok_or_else(bad)?;
    let l: f64 = a.trim().parse().map_err(|_| bad())?;
    let h: f64 = b.trim().parse().map_err(|_| bad())?;
    if l > 0.0 && h > 0.0 {
        Ok((l, h))
    } else {
        Err(bad())
    }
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
            if nx == 0 || ny == 0 {
                return Err(Error::Argument {
                    name: "--nx/--ny".into(),
                    value: format!("{nx}x{ny}"),
                    reason: "need at least one element in each direction".into(),
                });
            }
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

/// Run `treadwear simulate`.
pub fn run(args: &Args) -> Result<()> {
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
