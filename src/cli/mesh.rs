//! `treadwear mesh`: contour CSV (or an unworn block) -> structured mesh files.

use crate::error::{Error, Result};
use crate::geometry::orient::LeadingOption;
use crate::mesh::MeshParams;
use crate::pipeline::mesh::{run_mesh, MeshJob};
use std::path::PathBuf;

/// Arguments of `treadwear mesh`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Contour CSV: header `x_mm,y_mm`, one closed polyline in mm (y = 0 at the
    /// glued top, block at y < 0), e.g. the `contour.csv` of `treadwear contour`.
    pub contour: Option<PathBuf>,
    /// Mesh an unworn rectangular block LENGTHxHEIGHT in mm instead of a
    /// contour (e.g. 30x11.245; `x` or `X`; each side 0.01..1000 mm).
    #[arg(
        long,
        value_name = "LxH",
        conflicts_with = "contour",
        allow_hyphen_values = true
    )]
    pub block: Option<String>,
    /// Elements along the contact surface and the top (d = l/nx; default:
    /// `[mesh] nx` of --params, else the paper's 25).
    #[arg(long)]
    pub nx: Option<usize>,
    /// Elements along each side (default: `[mesh] ny` of --params, else the
    /// paper's 9 for the unworn block).
    #[arg(long)]
    pub ny: Option<usize>,
    /// Extrude to 3D hexahedra over this width in mm (paper: 20).
    #[arg(long, value_name = "WIDTH_MM")]
    pub extrude: Option<f64>,
    /// Layers of the extrusion (default: 1 mm layers).
    #[arg(long, requires = "extrude")]
    pub nz: Option<usize>,
    /// Smoothing budget of the B-spline: residual sum of squares in mm^2
    /// (default: number of points x estimated noise variance).
    #[arg(long, value_name = "S")]
    pub smoothing: Option<f64>,
    /// Smallest acceptable element scaled Jacobian (0..1; default:
    /// `[mesh] min_scaled_jacobian` of --params, else 0.2).
    #[arg(long)]
    pub min_scaled_jacobian: Option<f64>,
    /// Leading edge (the side the counter surface reaches first; node set
    /// `leading`): auto = the more worn end of the contour (min-x when the
    /// contour is not clearly asymmetric), or min-x / max-x.
    #[arg(long, default_value = "auto", value_parser = parse_leading)]
    pub leading: LeadingOption,
    /// Output folder: mesh.vtu, mesh.inp, mesh.msh, mesh.json.
    #[arg(long, default_value = "out/mesh")]
    pub out: PathBuf,
    #[command(flatten)]
    pub params: super::ParamsArg,
}

/// Parse `--leading auto|min-x|max-x`.
pub fn parse_leading(s: &str) -> std::result::Result<LeadingOption, String> {
    s.parse()
}

fn parse_block(s: &str) -> Result<[f64; 2]> {
    let (l, h) = super::parse_block(s)?;
    Ok([l, h])
}

/// Run `treadwear mesh`.
pub fn run(args: &Args) -> Result<()> {
    let block = args.block.as_deref().map(parse_block).transpose()?;
    let mut params = MeshParams::default();
    args.params.read()?.mesh.apply(&mut params);
    let cli = crate::config::MeshTable {
        nx: args.nx,
        ny: args.ny,
        smoothing_mm2: args.smoothing,
        min_scaled_jacobian: args.min_scaled_jacobian,
    };
    if let Some(j) = args.min_scaled_jacobian {
        if !(j > 0.0 && j <= 1.0) {
            return Err(Error::Argument {
                name: "--min-scaled-jacobian".into(),
                value: j.to_string(),
                reason: "must be in (0, 1]".into(),
            });
        }
    }
    if let Some(w) = args.extrude {
        if !(w.is_finite() && w > 0.0 && w <= super::BLOCK_MAX_MM) {
            return Err(Error::Argument {
                name: "--extrude".into(),
                value: super::short(w),
                reason: format!(
                    "the extrusion width must be a positive length in mm, at most {} mm",
                    super::BLOCK_MAX_MM
                ),
            });
        }
    }
    cli.apply(&mut params);
    let extrude = args.extrude.map(|w| {
        let nz = args.nz.unwrap_or_else(|| (w.round() as usize).max(1));
        (w, nz)
    });
    let job = MeshJob {
        contour: args.contour.clone(),
        block,
        params,
        extrude,
        out: args.out.clone(),
        leading: args.leading,
    };
    let s = run_mesh(&job)?;
    println!(
        "{}: {} nodes, {} {} elements; min scaled Jacobian {:.3}, max aspect ratio {:.2}, angles {:.1}..{:.1} deg",
        job.out.display(),
        s.nodes,
        s.elements,
        s.element_type,
        s.min_scaled_jacobian,
        s.max_aspect_ratio,
        s.min_angle_deg,
        s.max_angle_deg
    );
    println!("{}", s.leading.reason);
    if s.source == "contour" {
        println!(
            "spline: max deviation {:.4} mm, RMS {:.4} mm from the contour; boundary nodes within {:.1e} mm; area error {:+.4} %",
            s.spline_max_dev_mm,
            s.spline_rms_dev_mm,
            s.boundary_max_dev_mm,
            100.0 * s.area_rel_error
        );
    }
    Ok(())
}
