//! The region of interest (ROI) around the detected block, in which steps
//! 2-7 of the robust chain work at full resolution.

use super::{BlockDetection, RobustParams};
use crate::photo::{luma, GrayF32};
use image::RgbImage;

/// Slack of the ROI around the detected bounding box, in coarse pixels: the
/// coarse box is a box-averaged, thresholded estimate, so the block's edge
/// can lie a coarse pixel or two outside it.
const SLACK_COARSE_PX: u32 = 3;
/// Reach of the edge smoothing kernel beyond the edge search, in sigmas.
const BLUR_REACH_SIGMAS: f64 = 4.0;
/// Extra margin of the ROI, px: room for the 3 px stencils of the
/// sub-pixel edge (`grid_edge`) and the marching-squares frame.
const EXTRA_MARGIN_PX: u32 = 8;

/// A rectangle of the photo: origin `(x0, y0)` = (column, row) of its first
/// pixel and size `w x h` px. ROI pixel `(x, y)` is photo pixel
/// `(x + x0, y + y0)`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) struct Roi {
    pub x0: u32,
    pub y0: u32,
    pub w: u32,
    pub h: u32,
}

impl Roi {
    /// The detected bounding box grown by the slack of the detection, the
    /// edge search, the smoothing and the stencils, clipped to the photo.
    pub fn around(det: &BlockDetection, rp: &RobustParams, (w, h): (u32, u32)) -> Roi {
        let bb = det.bbox_px;
        let margin = SLACK_COARSE_PX * det.factor
            + (rp.edge_search_px + BLUR_REACH_SIGMAS * rp.edge_sigma_px as f64).ceil() as u32
            + EXTRA_MARGIN_PX;
        let x0 = bb[0].saturating_sub(margin);
        let y0 = bb[1].saturating_sub(margin);
        let x1 = (bb[2] + margin).min(w - 1);
        let y1 = (bb[3] + margin).min(h - 1);
        Roi {
            x0,
            y0,
            w: x1 - x0 + 1,
            h: y1 - y0 + 1,
        }
    }

    /// The luma of the ROI (Rec. 709 weights, [`luma`]).
    pub fn luma(&self, img: &RgbImage) -> GrayF32 {
        let (rwu, rhu) = (self.w as usize, self.h as usize);
        let iw = img.width() as usize;
        let mut gray = GrayF32::new(self.w, self.h);
        let raw = img.as_raw();
        let g = gray.as_mut();
        for r in 0..rhu {
            let src = ((self.y0 as usize + r) * iw + self.x0 as usize) * 3;
            for c in 0..rwu {
                let q = &raw[src + 3 * c..src + 3 * c + 3];
                g[r * rwu + c] = luma(&image::Rgb([q[0], q[1], q[2]]));
            }
        }
        gray
    }

    /// ROI point -> photo point (px).
    pub fn photo_point(&self, q: [f64; 2]) -> [f64; 2] {
        [q[0] + self.x0 as f64, q[1] + self.y0 as f64]
    }

    /// Photo point -> ROI point (px).
    pub fn roi_point(&self, q: [f64; 2]) -> [f64; 2] {
        [q[0] - self.x0 as f64, q[1] - self.y0 as f64]
    }

    /// Bounding box `[col_min, row_min, col_max, row_max]` (photo px) of a
    /// ROI mask.
    pub fn mask_bbox(&self, mask: &[bool]) -> [u32; 4] {
        let rwu = self.w as usize;
        let mut mb = [u32::MAX, u32::MAX, 0, 0];
        for (r, row) in mask.chunks_exact(rwu).enumerate() {
            if let (Some(a), Some(b)) = (row.iter().position(|&v| v), row.iter().rposition(|&v| v))
            {
                let r = r as u32 + self.y0;
                mb[0] = mb[0].min(a as u32 + self.x0);
                mb[1] = mb[1].min(r);
                mb[2] = mb[2].max(b as u32 + self.x0);
                mb[3] = mb[3].max(r);
            }
        }
        mb
    }
}
