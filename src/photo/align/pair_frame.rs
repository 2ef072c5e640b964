//! Both contours of an aligned photo pair in the before photo's mm frame
//! (Section 2.5.2 and 3.3.2): the lens undistortion, the levelling of a
//! before photo that is not level, and the scaling with the before photo's
//! scale and origin.

use super::Alignment;
use crate::error::Result;
use crate::photo::{level_contour, pixel_to_mm, scale_to_mm, ContourOutput, PixelContour, Scaled};
use crate::polygon::Contour;

/// Half the base over which the tilt of the before photo's top line is
/// re-measured after undistortion, as a fraction of the block's width
/// (the line is straight in the photo, slightly bent by the lens: its chord
/// over the middle half of the block is its slope at the middle).
const LEVEL_HALF_BASE_FRACTION: f64 = 0.25;
/// Smallest block width for that base, px (a narrower mask still gives a
/// usable chord).
const LEVEL_MIN_WIDTH_PX: f64 = 8.0;

/// The two contours of a photo pair in the before photo's frame.
#[derive(Debug, Clone)]
pub struct PairInMm {
    /// After contour mapped into the before photo, px (through the lens).
    pub after_in_before_px: PixelContour,
    /// Both contours in the before photo's mm frame.
    pub before_mm: Contour,
    pub after_mm: Contour,
    /// The before photo's scaling (px per mm, origin, wall lines), which
    /// also scales the after contour.
    pub scale: Scaled,
}

/// The before contour and the after contour mapped into the before frame,
/// both in undistorted before-photo px (`U(b)` and `S^{-1}(U(a))`), and the
/// top row undistorted at the before contour's middle column (with a lens the
/// level top line of the photo is slightly bent; its row at the block's
/// middle is the one the scaling uses).
fn undistorted_contours(
    al: &Alignment,
    before: &PixelContour,
    after: &PixelContour,
    top_y_px: f64,
) -> (PixelContour, PixelContour, f64) {
    let a2b = al.after_to_before();
    let (lo, hi) = before
        .points
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), p| {
            (l.min(p[0]), h.max(p[0]))
        });
    let top = al.undistort([0.5 * (lo + hi), top_y_px])[1];
    let b = before.points.iter().map(|&p| al.undistort(p)).collect();
    let a = after
        .points
        .iter()
        .map(|&q| a2b.apply(al.undistort(q)))
        .collect();
    (PixelContour::new(b), PixelContour::new(a), top)
}

/// The pair's contours in the before photo's mm frame: the lens bends
/// px -> mm too, so both contours are scaled in undistorted (pinhole) px of
/// the before photo (identity when k1 = 0); a before photo that is not level
/// has both contours levelled about its (undistorted) top line (a level
/// camera is unchanged); then the before contour is scaled to `length_mm`
/// (Section 2.5.2) and the after contour with the same scale and origin.
pub fn pair_in_mm(
    al: &Alignment,
    before: &ContourOutput,
    after: &ContourOutput,
    length_mm: f64,
) -> Result<PairInMm> {
    let cb = before;
    let after_in_before_px =
        PixelContour::new(al.pair_map().after_to_before_all(&after.pixel.points));
    let (before_u, after_u, top_u) = undistorted_contours(al, &cb.pixel, &after.pixel, cb.top_y_px);
    let (before_u, after_u, top_u) = if cb.top_slope == 0.0 {
        (before_u, after_u, top_u)
    } else {
        let width = cb.block_mask_bbox[2] as f64 - cb.block_mask_bbox[0] as f64;
        let d = LEVEL_HALF_BASE_FRACTION * width.max(LEVEL_MIN_WIDTH_PX);
        let q0 = al.undistort([cb.top_col_px - d, cb.top_y_px - cb.top_slope * d]);
        let q1 = al.undistort([cb.top_col_px + d, cb.top_y_px + cb.top_slope * d]);
        let pivot = al.undistort([cb.top_col_px, cb.top_y_px]);
        let slope = (q1[1] - q0[1]) / (q1[0] - q0[0]);
        let level = |c: &PixelContour| level_contour(c, pivot[1], pivot[0], slope);
        (level(&before_u), level(&after_u), pivot[1])
    };
    let scale = scale_to_mm(&before_u, length_mm, Some(top_u))?;
    let after_mm = pixel_to_mm(&after_u, scale.px_per_mm, scale.x0_px, scale.top_y_px);
    Ok(PairInMm {
        after_in_before_px,
        before_mm: scale.contour.clone(),
        after_mm,
        scale,
    })
}
