//! The seed of the block region: the user's point, checked, or the
//! automatic seed of the detection moved onto the nearest dark pixel.

use super::roi::Roi;
use super::threshold::ThresholdField;
use super::{no_block, BlockDetection};
use crate::photo::{ContourError, GrayF32};

/// Search radius for a dark pixel around the automatic seed, in coarse
/// pixels (plus [`NEAREST_DARK_EXTRA_PX`]): the automatic seed is the centre
/// of a coarse pixel, so the full-resolution dark class lies within about
/// one coarse pixel of it.
const NEAREST_DARK_COARSE_PX: i64 = 2;
/// Extra search radius for the nearest dark pixel, px.
const NEAREST_DARK_EXTRA_PX: i64 = 2;

/// A given seed must lie in the detected block's bounding box.
pub(super) fn check_in_bbox(
    seed: Option<[f64; 2]>,
    det: &BlockDetection,
) -> Result<(), ContourError> {
    let Some(s) = seed else { return Ok(()) };
    let b = det.bbox_px;
    if s[0] >= b[0] as f64 && s[0] <= b[2] as f64 && s[1] >= b[1] as f64 && s[1] <= b[3] as f64 {
        return Ok(());
    }
    Err(ContourError::SeedOutsideBlock {
        col: s[0],
        row: s[1],
        reason: format!(
            "the block was found in columns {}..{}, rows {}..{}",
            b[0], b[2], b[1], b[3]
        ),
    })
}

/// Flat ROI index of the seed pixel in `region` (below-threshold pixels):
/// the given seed, which must be dark, or the automatic seed, moved to the
/// nearest dark pixel.
pub(super) fn seed_index(
    region: &[bool],
    roi: &Roi,
    field: &ThresholdField,
    smooth: &GrayF32,
    given: Option<[f64; 2]>,
    det: &BlockDetection,
) -> Result<usize, ContourError> {
    let (rwu, rhu) = (roi.w as usize, roi.h as usize);
    let seed = given.unwrap_or(det.seed_px);
    let sc = (seed[0].round() as i64 - roi.x0 as i64).clamp(0, rwu as i64 - 1) as usize;
    let sr = (seed[1].round() as i64 - roi.y0 as i64).clamp(0, rhu as i64 - 1) as usize;
    let seed_i = sr * rwu + sc;
    if region[seed_i] {
        return Ok(seed_i);
    }
    if given.is_some() {
        return Err(ContourError::SeedOutsideBlock {
            col: seed[0],
            row: seed[1],
            reason: format!(
                "the (smoothed) grey value there, {:.3}, is above the local block/background threshold {:.3}",
                smooth.as_raw()[seed_i],
                field.at(sc as f64, sr as f64)
            ),
        });
    }
    let rad = NEAREST_DARK_COARSE_PX * det.factor as i64 + NEAREST_DARK_EXTRA_PX;
    let mut best = None;
    for dr in -rad..=rad {
        for dc in -rad..=rad {
            let (c, r) = (sc as i64 + dc, sr as i64 + dr);
            if c >= 0 && r >= 0 && (c as usize) < rwu && (r as usize) < rhu {
                let i = r as usize * rwu + c as usize;
                let d2 = dr * dr + dc * dc;
                if region[i] && best.map(|(bd, _)| d2 < bd).unwrap_or(true) {
                    best = Some((d2, i));
                }
            }
        }
    }
    Ok(best
        .ok_or_else(|| no_block("the detected block has no pixel below the local threshold"))?
        .1)
}
