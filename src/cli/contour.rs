//! `treadwear contour`.

use crate::error::{Error, Result};
use crate::photo::{ContourParams, Method};
use std::path::PathBuf;

/// Chain to run.
#[derive(Debug, Clone, Copy, clap::ValueEnum)]
pub enum MethodArg {
    /// Adaptive sub-pixel chain (default).
    Robust,
    /// The literal chain of the paper's Section 2.5.1.
    Paper,
}

/// Arguments of `treadwear contour`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Side photo of the block (PNG or JPEG).
    pub photo: PathBuf,
    /// Measured block length in mm, 2..200 (maps the two horizontally
    /// extreme contour points).
    #[arg(long, allow_hyphen_values = true)]
    pub length_mm: f64,
    /// Row (px) of the block's top (glued) surface; detected if left out.
    #[arg(long, allow_hyphen_values = true)]
    pub top_y: Option<f64>,
    /// Chain: robust or paper (default: `[photo] method` of --params, else robust).
    #[arg(long, value_enum)]
    pub method: Option<MethodArg>,
    /// A point inside the block, `COL,ROW` in px; found automatically if left out.
    #[arg(long, value_parser = parse_seed, allow_hyphen_values = true)]
    pub seed_px: Option<[f64; 2]>,
    /// Output folder: contour.csv, contour.json (and the stage images with
    /// --debug-images).
    #[arg(long)]
    pub out: PathBuf,
    /// Also write one debug image per stage (stage_1_detect.png ...); they
    /// cost more time than the chain itself on a large photo.
    #[arg(long)]
    pub debug_images: bool,
    #[command(flatten)]
    pub params: super::ParamsArg,
}

fn parse_seed(s: &str) -> std::result::Result<[f64; 2], String> {
    let parts: Vec<&str> = s.split(',').map(str::trim).collect();
    if parts.len() != 2 {
        return Err(format!("expected COL,ROW (two numbers), got '{s}'"));
    }
    let c: f64 = parts[0]
        .parse()
        .map_err(|_| format!("'{}' is not a number", parts[0]))?;
    let r: f64 = parts[1]
        .parse()
        .map_err(|_| format!("'{}' is not a number", parts[1]))?;
    Ok([c, r])
}

/// Run `treadwear contour`.
pub fn run(args: &Args) -> Result<()> {
    let mut params = ContourParams {
        seed_px: args.seed_px,
        top_y_px: args.top_y,
        debug_images: args.debug_images,
        ..ContourParams::default()
    };
    args.params.read()?.photo.apply(&mut params);
    if let Some(m) = args.method {
        params.method = match m {
            MethodArg::Robust => Method::Robust,
            MethodArg::Paper => Method::Paper,
        };
    }
    if let Some(t) = args.top_y {
        if !t.is_finite() {
            return Err(Error::Argument {
                name: "--top-y".into(),
                value: t.to_string(),
                reason: "must be a row in px".into(),
            });
        }
    }
    // The range of --length-mm and --top-y inside the photo are the photo
    // stage's plausibility checks (src/photo/plausible.rs, docs/photo.md).
    let dir =
        crate::pipeline::contour::run_contour(&args.photo, args.length_mm, &params, &args.out)?;
    println!("wrote {}", dir.display());
    Ok(())
}
