//! `treadwear photos` and `treadwear align`.

use crate::error::Result;
use crate::photo::align::{Backend, LensMode, Model};
use crate::pipeline::photos::{align_command, photos_command, CommandParams};
use std::path::PathBuf;

/// Alignment backend on the command line.
#[derive(Debug, Clone, Copy, clap::ValueEnum)]
pub enum BackendArg {
    /// ORB + RANSAC + sub-pixel refinement of this crate.
    Native,
    /// OpenCV's ORB, BFMatcher and estimateAffinePartial2D (build with --features opencv).
    Opencv,
}

/// Transform model on the command line.
#[derive(Debug, Clone, Copy, clap::ValueEnum)]
pub enum ModelArg {
    /// Rotation, scale, translation.
    Similarity,
    /// General affine map.
    Affine,
}

/// Lens model on the command line.
#[derive(Debug, Clone, Copy, clap::ValueEnum)]
pub enum LensArg {
    /// Pinhole camera: the photos differ by the transform alone.
    None,
    /// One radial distortion k1 shared by both photos, estimated with the
    /// similarity (centred principal point); k1 = 0 unless determined.
    Radial,
}

/// Alignment options shared by both commands.
#[derive(Debug, Clone, clap::Args)]
pub struct AlignOpts {
    /// Alignment backend.
    #[arg(long, value_enum, default_value = "native")]
    pub backend: BackendArg,
    /// Transform between the photos.
    #[arg(long, value_enum, default_value = "similarity")]
    pub model: ModelArg,
    /// Lens distortion model of the camera.
    #[arg(long, value_enum, default_value = "radial")]
    pub lens: LensArg,
    #[command(flatten)]
    pub params: super::ParamsArg,
}

impl AlignOpts {
    fn params(&self) -> Result<CommandParams> {
        let mut p = CommandParams::default();
        self.params.read()?.photo.apply(&mut p.contour);
        p.align.backend = match self.backend {
            BackendArg::Native => Backend::Native,
            BackendArg::Opencv => Backend::OpenCv,
        };
        p.align.ransac.model = match self.model {
            ModelArg::Similarity => Model::Similarity,
            ModelArg::Affine => Model::Affine,
        };
        p.align.lens.mode = match self.lens {
            LensArg::None => LensMode::None,
            LensArg::Radial => LensMode::Radial,
        };
        Ok(p)
    }
}

/// Arguments of `treadwear photos`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Test folder (docs/formats.md): test.toml, before.png, after.png, mass.csv;
    /// campaign.toml two levels up gives the block width and density.
    pub testdir: PathBuf,
    /// Output folder (photos.json, contour and wear-profile CSVs, images).
    #[arg(long)]
    pub out: PathBuf,
    #[command(flatten)]
    pub opts: AlignOpts,
}

/// Arguments of `treadwear align`.
#[derive(Debug, clap::Args)]
pub struct AlignArgs {
    /// Photo before the wear test (PNG or JPEG).
    pub before: PathBuf,
    /// Photo after the wear test.
    pub after: PathBuf,
    /// Output folder (alignment.json, after_warped.png, matches.png).
    #[arg(long)]
    pub out: PathBuf,
    #[command(flatten)]
    pub opts: AlignOpts,
}

/// Run `treadwear photos`.
pub fn run(args: &Args) -> Result<()> {
    let (j, _) = photos_command(&args.testdir, &args.out, &args.opts.params()?)?;
    println!(
        "photo-derived mass loss {:.2} mg (worn area {:.4} mm^2 x {} mm x {} g/mm^3)",
        j.mass_loss_mg, j.area_mm2, j.width_mm, j.density_g_per_mm3
    );
    if let (Some(w), Some(d)) = (j.weighed_mass_loss_mg, j.photo_vs_weighed_percent) {
        println!("weighed mass loss {w:.2} mg: photo {d:+.1} %");
    }
    let a = &j.alignment;
    println!(
        "alignment ({}): scale {:.5}, rotation {:.3} deg, shift ({:.2}, {:.2}) px, {} inliers, residual {:.3} px",
        a.backend, a.scale, a.rotation_deg, a.tx_px, a.ty_px, a.inliers, a.residual_px
    );
    if let Some(n) = &a.lens_note {
        println!("lens: {n}");
    }
    for n in &j.notes {
        println!("note: {n}");
    }
    println!("wrote {}", args.out.display());
    Ok(())
}

/// Run `treadwear align`.
pub fn run_align(args: &AlignArgs) -> Result<()> {
    let a = align_command(&args.before, &args.after, &args.out, &args.opts.params()?)?;
    println!(
        "alignment ({}): scale {:.5}, rotation {:.3} deg, shift ({:.2}, {:.2}) px, {} inliers of {} matches, residual {:.3} px",
        a.backend, a.scale, a.rotation_deg, a.tx_px, a.ty_px, a.inliers, a.matches, a.residual_px
    );
    if let Some(n) = &a.lens_note {
        println!("lens: {n}");
    }
    println!("wrote {}", args.out.display());
    Ok(())
}
