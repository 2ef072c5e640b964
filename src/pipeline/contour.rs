//! `treadwear contour`: photo file -> contour in mm, written to an output folder.

use crate::error::{Error, Result};
use crate::io::OutDir;
use crate::photo::{contour_from_photo_steps, contour_in_mm, ContourParams};
use std::path::{Path, PathBuf};

/// What `treadwear contour` computes for one photo: the contour stage's
/// typed result (pixel contour, contour in mm, scale and its source).
pub use crate::photo::MeasuredContour as ContourRun;

pub use crate::io::read_photo;

/// Photo file -> contour in mm. `length_mm` is the measured block length
/// (Section 2.5.2); errors name the file.
pub fn contour_of_photo_file(
    photo: &Path,
    length_mm: f64,
    params: &ContourParams,
) -> Result<ContourRun> {
    check_length(photo, length_mm)?;
    let img = read_photo(photo)?;
    if let Some(t) = params.top_y_px {
        check_top_y(photo, t, img.height())?;
    }
    let ctx = photo.display().to_string();
    let (mut t, mut walls) = (std::time::Instant::now(), Vec::new());
    let mut output = contour_from_photo_steps(&img, params, &mut |name| {
        walls.push((name.to_string(), t.elapsed().as_secs_f64()));
        t = std::time::Instant::now();
    })
    .map_err(|e| Error::context(ctx.clone(), e))?;
    output.stage_wall_s = walls;
    let scaled = contour_in_mm(&output, length_mm).map_err(|e| Error::context(ctx.clone(), e))?;
    crate::photo::plausible::check_block(&scaled.contour, scaled.px_per_mm)
        .map_err(|reason| Error::stage(&ctx, reason))?;
    Ok(ContourRun {
        output,
        scaled,
        method: params.method,
    })
}

fn check_length(photo: &Path, length_mm: f64) -> Result<()> {
    crate::photo::plausible::check_length(length_mm).map_err(|reason| Error::Argument {
        name: "--length-mm".into(),
        value: length_mm.to_string(),
        reason: format!("the measured block length of {}: {reason}", photo.display()),
    })
}

/// A given top row must lie inside the photo (rows `0..height`).
fn check_top_y(photo: &Path, top_y: f64, height: u32) -> Result<()> {
    if !(top_y.is_finite() && top_y >= 0.0 && top_y < height as f64) {
        return Err(Error::Argument {
            name: "--top-y".into(),
            value: top_y.to_string(),
            reason: format!(
                "the top surface row {top_y} must lie inside {} (rows 0..{height}); give the row of the glued top in px, or leave --top-y out to detect it",
                photo.display()
            ),
        });
    }
    Ok(())
}

/// `contour.csv`: header `x_mm,y_mm`, one closed counter-clockwise polyline
/// (first point not repeated).
pub fn contour_csv(run: &ContourRun) -> String {
    crate::io::write_contour_csv(&run.scaled.contour, Some(6))
}

/// `contour.json`: `px_per_mm`, `top_y_px`, `method`, `stage_wall_s`
/// (stage -> seconds) and a few more facts of the run (the top line's
/// `top_slope` in rows per column at `top_col_px`, about which a tilted
/// contour was levelled; `scale_from`: wall lines or extreme points).
pub fn contour_json(run: &ContourRun, photo: &Path, length_mm: f64) -> serde_json::Value {
    let mut walls = serde_json::Map::new();
    for (k, v) in &run.output.stage_wall_s {
        walls.insert(k.clone(), serde_json::json!(v));
    }
    let total: f64 = run.output.stage_wall_s.iter().map(|s| s.1).sum();
    // The RMS of the per-point standard errors of the bottom points
    // (`photo::uncertainty::bottom_rms_se_px`), in mm; null when not estimated.
    let bottom_rms_se_mm =
        crate::photo::uncertainty::bottom_rms_se_px(&run.output).map(|v| v / run.scaled.px_per_mm);
    serde_json::json!({
        "photo": photo.display().to_string(),
        "method": run.method.name(),
        "length_mm": length_mm,
        "px_per_mm": run.scaled.px_per_mm,
        "top_y_px": run.scaled.top_y_px,
        "x0_px": run.scaled.x0_px,
        "top_slope": run.output.top_slope,
        "top_col_px": run.output.top_col_px,
        "scale_from": run.scaled.source().name(),
        "seed_px": run.output.seed_px,
        "block_mask_bbox": run.output.block_mask_bbox,
        "n_points": run.scaled.contour.points.len(),
        "area_mm2": run.scaled.contour.area(),
        "bottom_rms_se_mm": bottom_rms_se_mm,
        "stage_wall_s": walls,
        "total_wall_s": total,
    })
}

/// Run `treadwear contour` end to end: nothing is written unless everything
/// succeeded (staged output folder). Returns the output folder.
pub fn run_contour(
    photo: &Path,
    length_mm: f64,
    params: &ContourParams,
    out: &Path,
) -> Result<PathBuf> {
    // the output target first: an existing file is refused before the work
    let dir = OutDir::new(out)?;
    let run = contour_of_photo_file(photo, length_mm, params)?;
    dir.write("contour.csv", contour_csv(&run))?;
    dir.write_json("contour.json", &contour_json(&run, photo, length_mm))?;
    for (i, (name, img)) in run.output.stages.iter().enumerate() {
        dir.write(
            &format!("stage_{}_{}.png", i + 1, name),
            crate::io::png_bytes(img, false)?,
        )?;
    }
    dir.commit()
}
