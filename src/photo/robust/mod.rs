//! The robust photo -> contour chain (the default method).
//!
//! Run literally on realistic photos the chain of Section 2.5.1 is fragile:
//! global histogram equalization stretches the dark block's few grey levels
//! over a wide range, so sensor noise inside the block exceeds the flood
//! tolerance of 0.01 and the flood fill stops after a few pixels; a lighting
//! gradient moves any global threshold (here the blue minimum 0.85) across the
//! edge; the level-0.9 iso-line of a Gaussian-blurred white mask sits inside
//! the block edge by an amount that depends on the blur; particles stuck to
//! the bottom and the glue layer under the mount become part of the contour.
//! This chain keeps the paper's idea (dark block, connected region from a
//! seed, iso-line with sub-pixel vertices) and changes each fragile step:
//!
//! 1. **Cheap downsampled detection, automatic seed** ([`detect_block`]): the
//!    photo is box-averaged to at most `coarse_max_side` px; Otsu's threshold
//!    and Otsu's threshold of the dark class (and of its dark class) are
//!    candidate splits; for each, the dark 4-connected components that do not
//!    touch the image border, fill at least half of their bounding box and
//!    have a plausible aspect ratio are candidates; the darkest split
//!    whose best component has at least 60 % of the largest candidate area
//!    wins (this separates the block from a dark board or a dark mount).
//!    The seed is the component's deepest point (chamfer distance maximum).
//!    Fixes: the hand-picked seed, and lets all further work run on a region
//!    of interest (ROI) around the block (speed).
//! 2. **Threshold that adapts to the local lighting** ([`local_threshold`]):
//!    a two-class (isodata / Ridler-Calvard) model in a moving window: the
//!    threshold at each place is the mean of the local dark-class and
//!    bright-class means, iterated three times from the global split,
//!    computed on the coarse grid with integral images and interpolated
//!    bilinearly. Fixes: vignetting, one-sided lighting gradients and a
//!    different board hue or brightness move a global threshold; the local
//!    mid-level follows them. Nothing is tuned to particular colours: both
//!    classes are measured in the image.
//! 3. **Connected region and hole filling** ([`fill_holes`]): the region is the
//!    4-connected set of below-threshold pixels (of the lightly smoothed ROI)
//!    that holds the seed; enclosed background pixels (specular spots, noise)
//!    are filled. Fixes: holes that would add inner contours and pull the
//!    region boundary.
//! 4. **Top surface** ([`detect_top_surface`]): the paper sets it by hand
//!    because the glue layer hides it. Here, over the central half of the
//!    block's columns the mean intensity profile is taken row by row; going
//!    up from the seed, the first row where the region covers less than half
//!    of these columns brackets the rubber -> glue/mount transition, and the
//!    top surface is the sub-pixel maximum of the upward brightening
//!    (parabolic fit to the profile derivative); if a thin bright layer (the
//!    glue) lies above, a least-squares fit of two blurred steps removes the
//!    pull of its upper edge. The region is cut there and the contour closes
//!    along that row; wall points within the blur zone of the glue
//!    (2 + 2 `edge_sigma_px` px) are replaced by the wall's vertical
//!    continuation. `--top-y` overrides the detection.
//! 5. **Particles stuck to the bottom** ([`remove_bottom_particles`]): the
//!    bottom profile `b(col)` (lowest region row per column) is opened with a
//!    flat 1-D structuring element of half-width `r = particle_radius_frac x
//!    block length` (about 1 mm on a 30 mm block). A flat opening keeps every
//!    straight, monotone or gently curved profile exactly (a hill of
//!    curvature radius R is lowered by at most r^2 / 2R) and removes every
//!    downward bump narrower than 2r. Runs of columns where the opening lowered
//!    the profile by at least `particle_min_height_px` are particles: the
//!    region below the opened profile is removed there and the edge points
//!    of those columns are not measured but bridged linearly between their
//!    neighbours. Documented limits: bumps wider than 2r or flatter than
//!    `particle_min_height_px` are kept; particles on the side walls are not
//!    treated.
//! 6. **Sub-pixel edge at the gradient peak** ([`refine_edges`]): the region
//!    boundary (marching squares on the binary region, resampled to 1 px and
//!    smoothed along the contour) only fixes where to look. Along each
//!    outward normal the smoothed photo (Gaussian `edge_sigma_px`, bicubic
//!    sampling) is differentiated; pass 1 takes the strongest dark-to-bright
//!    derivative within +-`edge_search_px`, a running median along the
//!    contour rejects outliers (print, marks); pass 2 takes the derivative
//!    maximum within +-2 px of that on the pixel grid, along the grid axis
//!    nearest to the normal, with a Gaussian sub-pixel fit (see
//!    `grid_edge`: no interpolation bias). For a straight edge blurred by any
//!    symmetric point-spread function the derivative peak is the edge itself,
//!    independent of the two intensities (no threshold bias); smooth shading
//!    and board texture move it by (their slope) / (curvature of the edge
//!    derivative), about 0.1 px for a 4 % texture next to the edge. The
//!    offsets along the normals are smoothed with a Gaussian of
//!    `offset_smoothing_px` along the contour (noise). Where a dark shadow
//!    makes the board next to the edge as dark as the rubber, the edge is a
//!    kink rather than a step; there the region's bottom is first pulled
//!    back to where the profile leaves the rubber level
//!    (`pull_bottom_out_of_shadow`) and a least-squares step + ramp model
//!    (`StepRampModel`) places the edge. Known limit: a shadow as dark as the
//!    rubber that fades over a mm or more still leaves errors of tenths of a
//!    mm (see the benchmark).
//!    Fixes: the 0.9-level bias of the paper chain, pixel staircase, noise.

mod adaptive;
mod bicubic;
mod chroma_pass;
mod closed_polyline;
mod closing;
mod detect;
mod edge;
mod edge_peak;
mod edge_se;
mod normal_cdf;
mod params;
mod particles;
mod roi;
mod seed;
mod shadow;
mod step_ramp;
#[cfg(test)]
mod tests;
mod threshold;
mod top;

pub use detect::{detect_block, BlockDetection};
pub use edge::refine_edges;
pub use edge_se::Z95;
pub use params::RobustParams;
pub use particles::remove_bottom_particles;
pub use threshold::{local_threshold, local_two_class, LocalClasses};
pub use top::{detect_top_surface, detect_top_tilt};

use super::chroma::chroma_cue;
use super::draw;
use super::region::{column_span, fill_holes_bool, keep_component, to_gray_image};
use super::{
    gaussian, marching_squares, signed_area_image, ContourError, ContourOutput, ContourParams,
    GrayF32, PixelContour,
};
use image::RgbImage;
use roi::Roi;
use threshold::ThresholdField;
use top::TopLine;

/// Spacing of the resampled region outline that fixes where the edge is
/// looked for, px: one sample per pixel of outline, the image's resolution.
const BASE_SPACING_PX: f64 = 1.0;
/// Gaussian smoothing of the resampled outline along itself, vertices: takes
/// the marching-squares staircase (period 1-2 px) out of the normals.
const BASE_SMOOTHING_VERTICES: f64 = 2.0;
/// Lens blur assumed for a sharp edge in the photo, px (sd): adds to the
/// edge smoothing in the width of the edge models.
const LENS_BLUR_SIGMA_PX: f64 = 0.5;
/// Variance of the pixel box (uniform over 1 px), px^2.
const PIXEL_BOX_VARIANCE_PX2: f64 = 1.0 / 12.0;
/// Smallest half-width of the particle opening, px: a 1 px opening would
/// take the 1 px jags of the bottom row for particles.
const MIN_PARTICLE_RADIUS_PX: usize = 2;
/// Outward normals with a row component above this are on the bottom edge
/// (within 60 deg of straight down), where particles can occlude it.
const BOTTOM_NORMAL_MIN: f64 = 0.5;
/// Fewer contour points than this after closing: no usable outline.
const MIN_OUTLINE_POINTS: usize = 8;

fn no_block(reason: impl Into<String>) -> ContourError {
    ContourError::NoBlock {
        reason: reason.into(),
    }
}

/// Debug images of the chain's steps, and the caller's step sink.
struct StageLog<'s> {
    debug_images: bool,
    stages: Vec<(String, RgbImage)>,
    on_step: &'s mut dyn FnMut(&str),
}

impl<'s> StageLog<'s> {
    fn new(debug_images: bool, on_step: &'s mut dyn FnMut(&str)) -> Self {
        StageLog {
            debug_images,
            stages: Vec::new(),
            on_step,
        }
    }

    /// Add the debug image `make()` under `name` (only when asked for).
    fn image(&mut self, name: &str, make: impl FnOnce() -> RgbImage) {
        if self.debug_images {
            self.stages.push((name.to_string(), make()));
        }
    }

    /// The step `name` has ended (reported to the caller's sink).
    fn lap(&mut self, name: &str) {
        (self.on_step)(name);
    }
}

/// The smoothed ROI luma tinted where `mask` holds.
fn tinted(smooth: &GrayF32, mask: &[bool], rgb: [u8; 3], alpha: f32) -> RgbImage {
    let mut im = draw::gray_to_rgb(smooth, 0.0, 1.0, false);
    draw::tint(&mut im, mask, rgb, alpha);
    im
}

/// The robust chain (module documentation): photo -> closed sub-pixel
/// contour in photo px `(x = column, y = row)`.
pub(crate) fn contour_robust(
    img: &RgbImage,
    p: &ContourParams,
    on_step: &mut dyn FnMut(&str),
) -> Result<ContourOutput, ContourError> {
    let rp = &p.robust;
    let mut log = StageLog::new(p.debug_images, on_step);

    // 1. Downsampled detection and automatic seed.
    let det = detect_block(img, rp)?;
    seed::check_in_bbox(p.seed_px, &det)?;
    log.image("detect", || detect::debug_image(&det));
    log.lap("detect");

    // 2-3. ROI, smoothing, local two-class threshold, region of the seed.
    let roi = Roi::around(&det, rp, img.dimensions());
    let (rw, rh) = (roi.w, roi.h);
    let (rwu, rhu) = (rw as usize, rh as usize);
    let gray = roi.luma(img);
    let smooth = gaussian(&gray, rp.edge_sigma_px);
    let field = ThresholdField::new(&det, &roi, rp);
    let mut region = field.region(&smooth);
    let seed_i = seed::seed_index(&region, &roi, &field, &smooth, p.seed_px, &det)?;
    keep_component(&mut region, rwu, rhu, seed_i);
    fill_holes_bool(&mut region, rwu, rhu);
    let seed_local = ((seed_i % rwu) as u32, (seed_i / rwu) as u32);
    log.image("threshold", || {
        tinted(&smooth, &region, [0, 120, 255], 0.45)
    });
    log.lap("threshold");

    // 4. Top surface: given or detected; cut the region there.
    let top = TopLine::find(
        p.top_y_px.map(|t| t - roi.y0 as f64),
        &gray,
        &region,
        seed_local,
    )?;
    if top.row >= seed_local.1 as f64 {
        return Err(ContourError::BadTopSurface {
            top_y: top.row + roi.y0 as f64,
            reason: format!(
                "it is not above the point inside the block (row {})",
                seed_local.1 + roi.y0
            ),
        });
    }
    top.cut_above(&mut region, rwu, rhu);
    keep_component(&mut region, rwu, rhu, seed_i);
    fill_holes_bool(&mut region, rwu, rhu);
    // 4b. Chroma: board pixels that a shadow made as dark as the rubber
    // leave the region (see `chroma.rs`); below the blur zone of the glue.
    let cue = chroma_cue(
        img,
        [roi.x0, roi.y0, rw, rh],
        &region,
        top.row,
        &smooth,
        rp.edge_sigma_px,
    )
    .filter(|c| c.usable());
    if let Some(cue) = &cue {
        chroma_pass::trim_board(&mut region, cue, &top, seed_i, [rwu, rhu], rp);
    }
    log.image("top_surface", || {
        let mut im = tinted(&smooth, &region, [0, 120, 255], 0.3);
        let line = [[0.0, top.at(0.0)], [rw as f64, top.at(rw as f64)]];
        draw::polyline(&mut im, &line, [255, 0, 0], false);
        im
    });
    log.lap("top_surface");

    // 5. Particles stuck to the bottom.
    let (c_lo, c_hi) = column_span(&region, rwu);
    if c_lo > c_hi {
        return Err(no_block("the block region is empty below the top surface"));
    }
    let prad = ((rp.particle_radius_frac * (c_hi - c_lo) as f64).round() as usize)
        .max(MIN_PARTICLE_RADIUS_PX);
    let (cleaned, occluded_cols) = remove_bottom_particles(
        &to_gray_image(&region, rw, rh),
        prad,
        rp.particle_min_height_px,
    );
    let removed: Vec<bool> = region
        .iter()
        .zip(cleaned.as_raw())
        .map(|(&a, &b)| a && b == 0)
        .collect();
    let mut region: Vec<bool> = cleaned.as_raw().iter().map(|&v| v > 0).collect();
    shadow::pull_bottom_out_of_shadow(&mut region, &smooth, rwu, rhu, top.row);
    log.image("particles", || tinted(&smooth, &removed, [255, 0, 0], 0.7));
    log.lap("particles");

    // 6. Contour of the region, then sub-pixel edges.
    let base = region_outline(&region, rw, rh)?;
    let occluded = |q: [f64; 2], nrm: [f64; 2]| -> bool {
        let c = q[0].round();
        nrm[1] > BOTTOM_NORMAL_MIN && c >= 0.0 && (c as usize) < rwu && occluded_cols[c as usize]
    };
    // Blur of a sharp edge after the smoothing: smoothing, the lens blur and
    // the pixel box.
    let model_sigma =
        ((rp.edge_sigma_px as f64).powi(2) + LENS_BLUR_SIGMA_PX.powi(2) + PIXEL_BOX_VARIANCE_PX2)
            .sqrt();
    let mut from_chroma = Vec::new();
    let (mut refined, mut measured) = refine_edges(
        &smooth,
        &base,
        rp.edge_search_px,
        rp.offset_smoothing_px,
        model_sigma,
        &occluded,
    );
    // 6b. Where the luma has no usable step but the chroma feature has,
    // the edge is placed on the chroma feature.
    if let Some(cue) = &cue {
        let pass = chroma_pass::ChromaPass {
            cue,
            luma: &smooth,
            base: &base,
            model_sigma,
            particle_radius_px: prad,
            params: rp,
        };
        from_chroma = pass.apply(&occluded, &mut refined, &mut measured);
    }
    // 6c. Standard error of each edge point (`edge_se.rs`).
    let smoothing = (rp.edge_sigma_px as f64, rp.offset_smoothing_px);
    let se = edge_standard_errors(
        &smooth,
        cue.as_ref().map(|c| &c.feature),
        &region,
        top.row,
        &base,
        &refined,
        &measured,
        &from_chroma,
        smoothing,
    );
    // 7. Closing along the top surface line.
    let is_top = closing::top_zone(&base, &refined, &top, rp.edge_sigma_px as f64);
    let closed = closing::close_at_top(&refined, &is_top, &|c| top.at(c));
    let mut closed_se = se.as_ref().map(|se| carry_se(&refined, se, &closed));
    let mut points: Vec<[f64; 2]> = closed.iter().map(|&q| roi.photo_point(q)).collect();
    if points.len() < MIN_OUTLINE_POINTS {
        return Err(no_block("the block outline is degenerate"));
    }
    if points.first() == points.last() {
        points.pop();
        if let Some(v) = closed_se.as_mut() {
            v.pop();
        }
    }
    let first = points[0];
    let pixel = PixelContour::new(points);
    if let Some(v) = closed_se.as_mut() {
        if pixel.points[0] != first {
            v.reverse();
        }
    }
    log.image("contour", || {
        let mut im = draw::gray_to_rgb(&smooth, 0.0, 1.0, false);
        let local: Vec<[f64; 2]> = pixel.points.iter().map(|&q| roi.roi_point(q)).collect();
        draw::polyline(&mut im, &local, [0, 230, 0], true);
        for (q, &m) in refined.iter().zip(&measured) {
            if !m {
                draw::cross(&mut im, *q, 1.5, [255, 0, 0]);
            }
        }
        im
    });
    log.lap("edges");

    Ok(ContourOutput {
        pixel,
        stages: log.stages,
        stage_wall_s: Vec::new(),
        block_mask_bbox: roi.mask_bbox(&region),
        top_y_px: top.row + roi.y0 as f64,
        top_slope: top.slope,
        top_col_px: top.col + roi.x0 as f64,
        seed_px: roi.photo_point([seed_local.0 as f64, seed_local.1 as f64]),
        edge_se_px: closed_se.unwrap_or_default(),
        edge_se_corr_px: if se.is_some() {
            edge_se::correlation_length_px(smoothing.0, smoothing.1)
        } else {
            f64::NAN
        },
    })
}

/// Step 6c: the standard error of each refined point (`edge_se.rs`), on
/// the luma, or on the chroma feature where the point was placed on it;
/// `None` without a flat area to measure the noise on.
#[allow(clippy::too_many_arguments)]
fn edge_standard_errors(
    smooth: &GrayF32,
    feature: Option<&GrayF32>,
    region: &[bool],
    top_row: f64,
    base: &[[f64; 2]],
    refined: &[[f64; 2]],
    measured: &[bool],
    from_chroma: &[bool],
    smoothing: (f64, f64),
) -> Option<Vec<f64>> {
    let normals = edge::outward_normals(base);
    let chroma = |i: usize| from_chroma.get(i).copied().unwrap_or(false);
    let sd = edge_se::second_difference_sd(smooth, region, top_row)?;
    let luma_m: Vec<bool> = (0..base.len()).map(|i| measured[i] && !chroma(i)).collect();
    let mut se = edge_se::edge_point_se(smooth, refined, &normals, &luma_m, sd, smoothing);
    if let Some(f) = feature.filter(|_| from_chroma.iter().any(|&c| c)) {
        let chroma_m: Vec<bool> = (0..base.len()).map(|i| measured[i] && chroma(i)).collect();
        if let Some(sdc) = edge_se::second_difference_sd(f, region, top_row) {
            let sc = edge_se::edge_point_se(f, refined, &normals, &chroma_m, sdc, smoothing);
            for (i, v) in se.iter_mut().enumerate() {
                if chroma(i) {
                    *v = sc[i];
                }
            }
        }
    }
    Some(se)
}

/// The standard errors of the refined points carried to the closed
/// contour: a closed point that is a refined point (bit for bit: the
/// closing copies them) takes its value, the closing along the top NaN.
fn carry_se(refined: &[[f64; 2]], se: &[f64], closed: &[[f64; 2]]) -> Vec<f64> {
    let key = |p: &[f64; 2]| (p[0].to_bits(), p[1].to_bits());
    let by_point: std::collections::HashMap<(u64, u64), f64> =
        refined.iter().map(key).zip(se.iter().copied()).collect();
    closed
        .iter()
        .map(|p| by_point.get(&key(p)).copied().unwrap_or(f64::NAN))
        .collect()
}

/// The outer outline of the region (marching squares on the binary region),
/// resampled to [`BASE_SPACING_PX`] and smoothed along itself: where the
/// sub-pixel edge is looked for.
fn region_outline(region: &[bool], rw: u32, rh: u32) -> Result<Vec<[f64; 2]>, ContourError> {
    let rf = GrayF32::from_raw(
        rw,
        rh,
        region.iter().map(|&b| if b { 1.0 } else { 0.0 }).collect(),
    )
    .expect("size matches");
    let outer = marching_squares(&rf, 0.5)
        .into_iter()
        .map(|c| (-signed_area_image(&c), c))
        .filter(|(a, _)| *a > 0.0)
        .max_by(|a, b| a.0.partial_cmp(&b.0).unwrap())
        .ok_or_else(|| no_block("the block region has no outline"))?
        .1;
    Ok(closed_polyline::smooth_closed(
        &closed_polyline::resample_closed(&outer, BASE_SPACING_PX),
        BASE_SMOOTHING_VERTICES,
    ))
}
