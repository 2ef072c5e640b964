//! Photo stage: side photo of a block -> sub-pixel contour (Section 2.5.1),
//! scaling to millimetres (Section 2.5.2), and photo-pair alignment.
//!
//! Two chains turn a photo into a [`PixelContour`]:
//! - [`Method::Paper`]: the literal chain of Section 2.5.1 (Fig. 9a-f):
//!   [`equalize`] -> [`invert`] -> [`remove_background`] (minimal blue 0.85) ->
//!   [`sobel`] -> [`flood_fill`] (tolerance 0.01) -> [`gaussian`] (sigma 0.9) ->
//!   [`marching_squares`] (level 0.9). Kept for comparison; it is fragile on
//!   noisy or unevenly lit photos (see `robust.rs` for why).
//! - [`Method::Robust`] (the default): automatic seed, a threshold that adapts to
//!   the local lighting, hole filling, removal of particles stuck to the bottom
//!   and sub-pixel edge placement at the intensity-gradient peak. Each choice and
//!   what it fixes is documented in `robust.rs`.
//!
//! Pixel convention (the crate's, see `lib.rs`; the `image`/`imageproc`
//! convention): a pixel point is `[x, y]` = `(column, row)` with the centre of
//! pixel `(c, r)` at `(c, r)`, row down; flat indices are `row * width +
//! column`. Every `(column, row)`, `(x, y)` or `(c, r)` in this stage's
//! documentation means that; only [`scale_to_mm`] leaves pixels for mm.
//! Contours are counter-clockwise in the world sense (y up), i.e. with the
//! block on the left when walking along the contour in the frame
//! `(x = column, y = -row)`.

pub mod align;
mod background;
mod chroma;
mod draw;
mod equalize;
mod flood;
mod gaussian;
mod invert;
mod marching_squares;
mod measure;
mod paper;
pub mod plausible;
mod region;
mod robust;
mod scale;
mod sobel;
#[doc(hidden)]
pub mod testscene;
pub mod uncertainty;

/// Median absolute deviation to standard deviation of a normal law
/// (1 / Φ⁻¹(3/4)): the robust noise scale of every step of the chain.
pub(crate) const MAD_TO_SD: f64 = 1.4826;

pub use background::remove_background;
pub use chroma::{chroma_axis, chroma_cue, ChromaCue, CHROMA_MIN_SNR};
pub use equalize::equalize;
pub use flood::flood_fill;
pub use gaussian::{gaussian, gaussian_kernel, gaussian_rows};
pub use invert::invert;
pub use marching_squares::marching_squares;
pub use measure::{contour_in_mm, measure_contour, MeasuredContour, ScaleSource};
pub use region::{components, fill_holes, grow_region, ComponentStats, Connectivity};
pub use robust::{
    detect_block, detect_top_surface, detect_top_tilt, local_threshold, local_two_class,
    refine_edges, remove_bottom_particles, BlockDetection, LocalClasses, RobustParams, Z95,
};
pub use scale::{fit_walls, level_contour, pixel_to_mm, scale_to_mm, Scaled, WallLine};
pub use sobel::sobel;

use image::{ImageBuffer, Luma, RgbImage};

/// A grey image with `f32` values (normally in `[0, 1]`).
pub type GrayF32 = ImageBuffer<Luma<f32>, Vec<f32>>;

/// An RGB image with `f32` channels in `[0, 1]`.
pub type RgbF32 = image::Rgb32FImage;

/// A closed sub-pixel contour in pixel coordinates `(column, row)`,
/// counter-clockwise in the world sense (y up), first point not repeated.
#[derive(Debug, Clone, PartialEq)]
pub struct PixelContour {
    /// Vertices `(column, row)`.
    pub points: Vec<[f64; 2]>,
}

impl PixelContour {
    /// Wrap points: drops a repeated closing point and makes the orientation
    /// counter-clockwise in the world sense.
    pub fn new(mut points: Vec<[f64; 2]>) -> Self {
        if points.len() > 1 && points.first() == points.last() {
            points.pop();
        }
        let mut c = PixelContour { points };
        if c.signed_area_world() < 0.0 {
            c.points.reverse();
        }
        c
    }

    /// Signed area in px^2 in the world frame `(column, -row)`: positive for
    /// a counter-clockwise (world) contour.
    pub fn signed_area_world(&self) -> f64 {
        -signed_area_image(&self.points)
    }

    /// Enclosed area in px^2.
    pub fn area(&self) -> f64 {
        self.signed_area_world().abs()
    }
}

/// Shoelace signed area of a closed polyline in image coordinates
/// `(column, row)` (positive for clockwise-in-world), and the even-odd
/// point-in-polygon test: [`crate::polygon`].
pub(crate) use crate::polygon::{point_in_polygon, signed_area as signed_area_image};

/// Which photo -> contour chain to run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Method {
    /// Adaptive, sub-pixel chain (default), see `robust.rs`.
    #[default]
    Robust,
    /// The literal chain of Section 2.5.1.
    Paper,
}

impl Method {
    /// Name used on the command line and in `contour.json`.
    pub fn name(self) -> &'static str {
        match self {
            Method::Robust => "robust",
            Method::Paper => "paper",
        }
    }
}

/// Parameters of the photo -> contour stage. Defaults: the robust method and
/// the paper's numbers (Section 2.5.1; `paper/parameters.toml`,
/// `[image_processing]`).
#[derive(Debug, Clone, PartialEq)]
pub struct ContourParams {
    /// Chain to run.
    pub method: Method,
    /// Paper: minimal (normalised) blue contribution after inversion, 0.85.
    pub blue_min: f32,
    /// Paper: flood-fill tolerance around the seed value, 0.01.
    pub flood_tolerance: f32,
    /// Paper: standard deviation of the Gaussian filter in px, 0.9.
    pub gaussian_sigma: f32,
    /// Paper: marching-squares level (0 black, 1 white), 0.9.
    pub contour_level: f32,
    /// A point inside the block `(column, row)`; `None` = found automatically.
    pub seed_px: Option<[f64; 2]>,
    /// Row of the block's top (glued) surface; `None` = detected (robust) or
    /// the topmost contour row (paper).
    pub top_y_px: Option<f64>,
    /// Produce a debug image per stage (Fig. 9a-f).
    pub debug_images: bool,
    /// Parameters of the robust chain.
    pub robust: RobustParams,
}

impl Default for ContourParams {
    fn default() -> Self {
        ContourParams {
            method: Method::Robust,
            blue_min: 0.85,
            flood_tolerance: 0.01,
            gaussian_sigma: 0.9,
            contour_level: 0.9,
            seed_px: None,
            top_y_px: None,
            debug_images: false,
            robust: RobustParams::default(),
        }
    }
}

/// Result of [`contour_from_photo`].
#[derive(Debug, Clone)]
pub struct ContourOutput {
    /// The block contour in pixels.
    pub pixel: PixelContour,
    /// Debug image per stage (empty unless `debug_images`), in stage order.
    pub stages: Vec<(String, RgbImage)>,
    /// Wall time per step in seconds, in step order: filled in by a caller
    /// that timed the run through [`contour_from_photo_steps`] (the stage
    /// reads no clock); empty otherwise.
    pub stage_wall_s: Vec<(String, f64)>,
    /// Bounding box of the final block mask `[col_min, row_min, col_max, row_max]`.
    pub block_mask_bbox: [u32; 4],
    /// Row of the top surface used to close the contour (given or detected),
    /// at the column `top_col_px`.
    pub top_y_px: f64,
    /// Tilt of the top surface line, rows per column (0 = level; the robust
    /// chain detects it, a given `top_y_px` is level).
    pub top_slope: f64,
    /// Column at which the top surface is at `top_y_px` (the block's middle).
    pub top_col_px: f64,
    /// Seed point used `(column, row)`.
    pub seed_px: [f64; 2],
    /// Standard error of each point of `pixel` along its normal, px
    /// (robust chain, `robust/edge_se.rs`, Eq. (1)); NaN on the closing
    /// along the top surface, which is not an edge; empty when not
    /// estimated (paper chain, or no flat area to measure the noise on).
    pub edge_se_px: Vec<f64>,
    /// Correlation length of those errors along the contour, px: an
    /// integral along the edge (an area) has the variance
    /// `sum se_k^2 ell ds_k` (`robust/edge_se.rs`); NaN when not estimated.
    pub edge_se_corr_px: f64,
}

/// Errors of the photo -> contour stage.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ContourError {
    /// The image has no usable intensity at all.
    #[error("the image is all black (brightest value {max:.3} of 1): no block can be seen")]
    AllBlack { max: f64 },
    /// No dark compact block could be found.
    #[error("no block found: {reason}")]
    NoBlock { reason: String },
    /// The given seed is not inside the block.
    #[error("seed ({col}, {row}) is outside the block: {reason}; give a point inside the dark block with --seed-px COL,ROW or leave it out")]
    SeedOutsideBlock { col: f64, row: f64, reason: String },
    /// The given top-surface row is not usable.
    #[error("top surface row {top_y} is not usable: {reason}")]
    BadTopSurface { top_y: f64, reason: String },
    /// The literal paper chain did not produce a block contour.
    #[error("paper chain failed: {reason}")]
    PaperChain { reason: String },
    /// Invalid stage parameter.
    #[error("invalid parameter {name} = {value}: {reason}")]
    Param {
        name: &'static str,
        value: f64,
        reason: String,
    },
}

/// Photo -> closed sub-pixel block contour (Section 2.5.1), by the method in
/// `params`.
pub fn contour_from_photo(img: &RgbImage, params: &ContourParams) -> crate::Result<ContourOutput> {
    contour_from_photo_steps(img, params, &mut |_| {})
}

/// [`contour_from_photo`], reporting the end of each step of the chain to
/// `on_step` (its name), so that the caller can time the steps.
pub fn contour_from_photo_steps(
    img: &RgbImage,
    params: &ContourParams,
    on_step: &mut dyn FnMut(&str),
) -> crate::Result<ContourOutput> {
    validate(params)?;
    let out = match params.method {
        Method::Robust => robust::contour_robust(img, params, on_step)?,
        Method::Paper => paper::contour_paper(img, params, on_step)?,
    };
    Ok(out)
}

fn validate(p: &ContourParams) -> Result<(), ContourError> {
    let checks: [(&'static str, f64, bool); 4] = [
        (
            "blue_min",
            p.blue_min as f64,
            (0.0..=1.0).contains(&p.blue_min),
        ),
        (
            "flood_tolerance",
            p.flood_tolerance as f64,
            p.flood_tolerance >= 0.0,
        ),
        (
            "gaussian_sigma",
            p.gaussian_sigma as f64,
            p.gaussian_sigma >= 0.0 && p.gaussian_sigma.is_finite(),
        ),
        (
            "contour_level",
            p.contour_level as f64,
            p.contour_level.is_finite(),
        ),
    ];
    for (name, value, ok) in checks {
        if !ok {
            return Err(ContourError::Param {
                name,
                value,
                reason: "out of range".into(),
            });
        }
    }
    if let Some(t) = p.top_y_px {
        if !t.is_finite() {
            return Err(ContourError::BadTopSurface {
                top_y: t,
                reason: "not a finite number".into(),
            });
        }
    }
    Ok(())
}

/// Luma of an 8-bit RGB pixel in `[0, 1]` with the Rec. 709 weights that
/// scikit-image's `rgb2gray` uses (0.2125, 0.7154, 0.0721).
#[inline]
pub fn luma(p: &image::Rgb<u8>) -> f32 {
    (0.2125 * p[0] as f32 + 0.7154 * p[1] as f32 + 0.0721 * p[2] as f32) / 255.0
}

/// Grey version of a float RGB image (Rec. 709 weights, as `rgb2gray`).
pub fn to_gray(img: &RgbF32) -> GrayF32 {
    let (w, h) = img.dimensions();
    let data = img
        .as_raw()
        .chunks_exact(3)
        .map(|p| 0.2125 * p[0] + 0.7154 * p[1] + 0.0721 * p[2])
        .collect();
    GrayF32::from_raw(w, h, data).expect("size matches")
}

/// Grey version of an 8-bit RGB image in `[0, 1]`.
pub fn gray_of(img: &RgbImage) -> GrayF32 {
    let (w, h) = img.dimensions();
    let data = img.pixels().map(luma).collect();
    GrayF32::from_raw(w, h, data).expect("size matches")
}
