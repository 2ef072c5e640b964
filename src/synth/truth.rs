//! Ground truth of a synthetic case, written as `truth.json`.

use super::optics::Lens;
use super::spec::CaseSpec;
use super::transform::{apply, Mat3};
use crate::geometry::Contour;
use serde::{Deserialize, Serialize};

/// What the generator knows about a rendered pair.
///
/// Frames: the block frame is x in mm from the before block's leftmost point,
/// y up, y = 0 at the top (glued) surface; it is also the scene frame, since
/// only the camera moves between the photos. Pixel positions are
/// (column, row) with pixel (c, r) centred at (c, r), rows down. Matrices are
/// 3x3 row-major and act on column vectors (x, y, 1).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Truth {
    /// Resolution of the before photo, px/mm.
    pub px_per_mm: f64,
    /// True max horizontal extent of the before block, mm (the test's
    /// `block_length_mm`).
    pub length_mm: f64,
    /// Block width, mm.
    pub width_mm: f64,
    /// Rubber density, g/mm^3.
    pub density_g_per_mm3: f64,
    /// Pre-conditioned outline, dense closed CCW polyline, block frame, mm.
    pub before_contour_mm: Vec<[f64; 2]>,
    /// Worn outline (without stuck particles), block frame, mm.
    pub after_contour_mm: Vec<[f64; 2]>,
    /// `before_contour_mm` in the before photo, (column, row) px.
    pub before_contour_px: Vec<[f64; 2]>,
    /// `after_contour_mm` in the after photo, (column, row) px.
    pub after_contour_px: Vec<[f64; 2]>,
    /// Row of the top surface at the block centre (x = length/2) in the
    /// before and the after photo.
    pub top_y_px: [f64; 2],
    /// Block mm (x, y) -> before pixel (column, row).
    pub block_to_before_px: Mat3,
    /// Block mm (x, y) -> after pixel (column, row).
    pub block_to_after_px: Mat3,
    /// Before pixel (column, row) -> after pixel (column, row).
    pub before_to_after: Mat3,
    /// Area removed by wear, area(before) - area(after), exact, mm^2.
    pub area_between_mm2: f64,
    /// Mass loss of the photographed profile over the block width:
    /// area x width x density x 1000, mg (Section 3.3.2).
    pub mass_loss_mg: f64,
    /// Weighed mass loss: mass_loss_mg x (1 + center_excess), mg.
    pub mass_loss_weighed_mg: f64,
    /// Relative extra wear in the block's centre (copied from the spec).
    pub center_excess: f64,
    /// Stuck particles (x, y, mean radius) in the block frame, mm; dark in
    /// the after photo but not part of `after_contour_mm`.
    pub particles_mm: Vec<[f64; 3]>,
    /// Image size [width, height], px.
    pub image_size_px: [u32; 2],
    /// The case that was rendered.
    pub spec: CaseSpec,
    /// Radial lens distortion of both photos (holdout imaging only): then
    /// the px contours and `top_y_px` are `lens.distort(block_to_*_px (x,
    /// y))`, and `block_to_*_px` is the ideal pinhole part of the camera.
    /// Not written when `None`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lens: Option<Lens>,
    /// The wear simulation whose worn outline the after photo shows (a
    /// synthetic experiment, [`super::experiment`]); `None` for the
    /// analytic worn shapes, and then not written.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub simulation: Option<super::experiment::SimulatedWear>,
}

impl Truth {
    /// The pre-conditioned outline as a [`Contour`].
    pub fn before_contour(&self) -> Contour {
        Contour::new(self.before_contour_mm.clone())
    }

    /// The worn outline as a [`Contour`].
    pub fn after_contour(&self) -> Contour {
        Contour::new(self.after_contour_mm.clone())
    }

    /// Map a block-frame point (mm) into the before photo (through the
    /// lens distortion, if any).
    pub fn mm_to_before_px(&self, p: [f64; 2]) -> [f64; 2] {
        self.distort(apply(&self.block_to_before_px, p))
    }

    /// Map a block-frame point (mm) into the after photo (through the lens
    /// distortion, if any).
    pub fn mm_to_after_px(&self, p: [f64; 2]) -> [f64; 2] {
        self.distort(apply(&self.block_to_after_px, p))
    }

    /// Where the scene point seen at before-photo pixel `p` (column, row)
    /// appears in the after photo: `before_to_after` itself without a lens;
    /// with lens distortion `distort(before_to_after (undistort(p)))`, which
    /// is not a similarity (the lens stays with the camera while the camera
    /// moves). A similarity fitted to it over the board differs from
    /// `before_to_after` by ~0.1-0.2 px over the block in the holdout cases.
    pub fn before_px_to_after_px(&self, p: [f64; 2]) -> [f64; 2] {
        match &self.lens {
            Some(l) => l.distort(apply(&self.before_to_after, l.undistort(p))),
            None => apply(&self.before_to_after, p),
        }
    }

    fn distort(&self, p: [f64; 2]) -> [f64; 2] {
        match &self.lens {
            Some(l) => l.distort(p),
            None => p,
        }
    }
}
