//! The contour stage's typed result: photo -> pixel contour -> contour in
//! mm, with the scale and where it came from (Section 2.5.1-2.5.2). The
//! scale travels with the contour to the stages after it (the mesh, the
//! demo), which take these values, not a file.

use super::Scaled;
use super::{contour_from_photo, level_contour, scale_to_mm, ContourOutput, ContourParams, Method};
use crate::error::Result;
use image::RgbImage;

/// Where the scale of a contour came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ScaleSource {
    /// Lines fitted to the straight middle of both side walls.
    WallLines,
    /// The two extreme contour points (the paper's choice, Fig. 11a).
    ExtremePoints,
}

impl ScaleSource {
    /// Name used in `contour.json` (`scale_from`).
    pub fn name(self) -> &'static str {
        match self {
            ScaleSource::WallLines => "wall lines",
            ScaleSource::ExtremePoints => "extreme points",
        }
    }
}

impl Scaled {
    /// Where [`Scaled::px_per_mm`] came from.
    pub fn source(&self) -> ScaleSource {
        match self.walls {
            Some(_) => ScaleSource::WallLines,
            None => ScaleSource::ExtremePoints,
        }
    }
}

/// One photo's contour in pixels and in mm.
#[derive(Debug, Clone)]
pub struct MeasuredContour {
    /// The pixel contour, stage images and timings.
    pub output: ContourOutput,
    /// The contour in mm with the scale (`px_per_mm`), origin and scale
    /// source used.
    pub scaled: Scaled,
    /// The chain that ran.
    pub method: Method,
}

/// A contour output in mm: levelled about its top line (a tilted camera;
/// a level one is unchanged), then scaled so that the block is `length_mm`
/// long (Section 2.5.2), y = 0 at the top line.
pub fn contour_in_mm(output: &ContourOutput, length_mm: f64) -> Result<Scaled> {
    let levelled = level_contour(
        &output.pixel,
        output.top_y_px,
        output.top_col_px,
        output.top_slope,
    );
    scale_to_mm(&levelled, length_mm, Some(output.top_y_px))
}

/// Photo -> contour in pixels and in mm (the contour stage).
pub fn measure_contour(
    img: &RgbImage,
    length_mm: f64,
    params: &ContourParams,
) -> Result<MeasuredContour> {
    let output = contour_from_photo(img, params)?;
    let scaled = contour_in_mm(&output, length_mm)?;
    Ok(MeasuredContour {
        output,
        scaled,
        method: params.method,
    })
}
