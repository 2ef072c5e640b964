//! `treadwear photos` and `treadwear align`.

use crate::error::Error;
use crate::error::Result;
use crate::photo::align::{Backend, LensMode, Model};
use crate::photo::uncertainty::{pair_uncertainty_of_photos, PairFrame, PairUncertainty};
use crate::pipeline::photos::{
    align_command, pair_params, photos_command, read_test_folder, CommandParams, PairResult,
};
use std::path::{Path, PathBuf};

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

/// Standard errors of a photo pair's results (`photo::uncertainty`): the
/// contour stage is run again on both photos of `testdir` with the
/// parameters `photos_command` used, for the per-point edge standard
/// errors, which `PairResult` does not carry; `None` when they are not
/// estimated.
fn pair_uncertainty_of(
    testdir: &Path,
    params: &CommandParams,
    r: &PairResult,
) -> Result<Option<PairUncertainty>> {
    let t = read_test_folder(testdir)?;
    let pp = pair_params(&t, params);
    let before = crate::io::read_photo(&t.before)?;
    let after = crate::io::read_photo(&t.after)?;
    let frame = PairFrame::of_pair(
        &r.scale,
        &r.alignment,
        pp.wear.band_fraction,
        t.width_mm,
        t.density_g_per_mm3,
    );
    pair_uncertainty_of_photos(
        &before,
        &after,
        &pp.contour_before,
        &pp.contour_after,
        &frame,
        &r.wear.profile.x_mm,
    )
}

/// Add the standard errors to the written `photos.json`
/// (`mass_loss_se_mg`, `area_se_mm2`) and `wear_profile.csv` (column
/// `wear_se_mm`).
fn write_uncertainty(out: &Path, r: &PairResult, u: &PairUncertainty) -> Result<()> {
    let jp = out.join("photos.json");
    let text = crate::io::read_text(&jp)?;
    let mut v: serde_json::Value = serde_json::from_str(&text)
        .map_err(|e| Error::stage(jp.display().to_string(), e.to_string()))?;
    if let Some(o) = v.as_object_mut() {
        o.insert(
            "mass_loss_se_mg".into(),
            serde_json::json!(u.mass_loss_se_mg),
        );
        o.insert("area_se_mm2".into(), serde_json::json!(u.area_se_mm2));
    }
    let pretty = serde_json::to_string_pretty(&v)
        .map_err(|e| Error::stage(jp.display().to_string(), e.to_string()))?;
    std::fs::write(&jp, pretty + "\n").map_err(|e| Error::io(&jp, e))?;
    let mut csv = String::from("x_mm,wear_mm,wear_se_mm\n");
    let p = &r.wear.profile;
    for ((x, h), se) in p.x_mm.iter().zip(&p.wear_mm).zip(&u.wear_se_mm) {
        csv.push_str(&format!("{x:.6},{h:.6},{se:.6}\n"));
    }
    let cp = out.join("wear_profile.csv");
    std::fs::write(&cp, csv).map_err(|e| Error::io(&cp, e))?;
    Ok(())
}

/// Run `treadwear photos`.
pub fn run(args: &Args) -> Result<()> {
    let params = args.opts.params()?;
    let (j, r) = photos_command(&args.testdir, &args.out, &params)?;
    println!(
        "photo-derived mass loss {:.2} mg (worn area {:.4} mm^2 x {} mm x {} g/mm^3)",
        j.mass_loss_mg, j.area_mm2, j.width_mm, j.density_g_per_mm3
    );
    match pair_uncertainty_of(&args.testdir, &params, &r)? {
        Some(u) => {
            write_uncertainty(&args.out, &r, &u)?;
            println!(
                "standard error {:.2} mg (worn area {:.4} mm^2; edge noise only, docs/photo.md)",
                u.mass_loss_se_mg, u.area_se_mm2
            );
        }
        None => println!("standard error: not estimated (no edge standard errors)"),
    }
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
