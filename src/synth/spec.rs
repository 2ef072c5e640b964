//! What one synthetic case is: the block, the camera change between the two
//! photos and the nuisances. Every field is plain data so a case round-trips
//! through `truth.json`.

use crate::error::{Error, Result};
use serde::{Deserialize, Serialize};

/// Width and height of the default field of view, in mm of the scene: the
/// 30 mm block spans half of the 60 mm width (3600 x 2400 px = 8.6 MP at
/// 60 px/mm).
pub const FIELD_MM: [f64; 2] = [60.0, 40.0];

/// One synthetic case: a before/after photo pair with known truth.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CaseSpec {
    /// Case name (folder name of its test).
    pub name: String,
    /// Seed of every random choice (shape, board features, sensor noise).
    pub seed: u64,
    /// Resolution in the before photo, px per mm (20..60 in the benchmark).
    pub px_per_mm: f64,
    /// Image size [width, height] in px; `None` = the `FIELD_MM` field of view.
    pub image_size_px: Option<[u32; 2]>,
    /// Max horizontal extent of the pre-conditioned block, mm.
    pub block_length_mm: f64,
    /// Block width (depth into the photo), mm.
    pub block_width_mm: f64,
    /// Nominal block height, mm.
    pub block_height_mm: f64,
    /// Rubber density, g/mm^3 (Section 3.2).
    pub density_g_per_mm3: f64,
    /// Mean wear scale d of the wear height h(x), mm.
    pub wear_depth_mm: f64,
    /// Extra relative wear in the block's centre compared with the
    /// photographed side (Section 3.3.2): weighed mass loss =
    /// photo-side mass loss x (1 + center_excess).
    pub center_excess: f64,
    /// Vignetting: relative darkening at the image corners (0 = off).
    pub vignetting: f64,
    /// One-sided lighting gradient: relative darkening at the left edge of
    /// the field (the lamp stands on the right; 0 = off).
    pub gradient: f64,
    /// Sensor noise standard deviation at mid-grey, 8-bit levels.
    pub noise_sigma: f64,
    /// Defocus: Gaussian blur sigma, px (0 = sharp).
    pub defocus_px: f64,
    /// JPEG round trip with this quality (None = lossless).
    pub jpeg_quality: Option<u8>,
    /// Number of rubber particles stuck to the worn bottom.
    pub particles: usize,
    /// A dark soft shadow on the board under the block.
    pub shadow: bool,
    /// Hue rotation of the board, degrees.
    pub board_hue_deg: f64,
    /// Camera change between the photos, in before-photo pixels: shift
    /// (column, row) of the image centre.
    pub after_shift_px: [f64; 2],
    /// Rotation about the image centre, degrees (positive = clockwise on
    /// screen, see `transform::similarity_about`).
    pub after_rotation_deg: f64,
    /// Scale of the after photo relative to the before photo.
    pub after_scale: f64,
    /// The holdout imaging chain (another camera set-up and rendering, see
    /// `synth::imaging`); `None` = the standard renderer. Not written to
    /// `truth.json` when `None`, so standard cases serialise as before.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub imaging: Option<super::imaging::Imaging>,
}

impl CaseSpec {
    /// A clean case at 40 px/mm with a mild realistic camera change, light
    /// sensor noise and a slight lens blur; 0.1 mm wear scale.
    pub fn new(name: impl Into<String>, seed: u64) -> Self {
        CaseSpec {
            name: name.into(),
            seed,
            px_per_mm: 40.0,
            image_size_px: None,
            block_length_mm: 30.0,
            block_width_mm: 20.0,
            block_height_mm: 11.245,
            density_g_per_mm3: 1.12e-3,
            wear_depth_mm: 0.1,
            center_excess: 0.0,
            vignetting: 0.0,
            gradient: 0.0,
            noise_sigma: 1.5,
            defocus_px: 0.6,
            jpeg_quality: None,
            particles: 0,
            shadow: false,
            board_hue_deg: 0.0,
            after_shift_px: [24.5, -15.25],
            after_rotation_deg: 0.8,
            after_scale: 1.01,
            imaging: None,
        }
    }

    /// This case with the camera change between the photos: `shift`
    /// (column, row) px of the image centre, rotation `rotation_deg` about
    /// it and `scale`.
    pub fn with_camera_change(mut self, shift: [f64; 2], rotation_deg: f64, scale: f64) -> Self {
        self.after_shift_px = shift;
        self.after_rotation_deg = rotation_deg;
        self.after_scale = scale;
        self
    }

    /// Image size [width, height] in px.
    pub fn image_size(&self) -> [u32; 2] {
        self.image_size_px.unwrap_or([
            (FIELD_MM[0] * self.px_per_mm).round() as u32,
            (FIELD_MM[1] * self.px_per_mm).round() as u32,
        ])
    }

    /// Check every value; the error names the field, its value and the range.
    pub fn validate(&self) -> Result<()> {
        let check = |name: &str, v: f64, lo: f64, hi: f64| -> Result<()> {
            if v.is_finite() && v >= lo && v <= hi {
                Ok(())
            } else {
                Err(Error::Argument {
                    name: name.into(),
                    value: format!("{v}"),
                    reason: format!("case '{}': must be in {lo}..{hi}", self.name),
                })
            }
        };
        check("px_per_mm", self.px_per_mm, 5.0, 120.0)?;
        check("block_length_mm", self.block_length_mm, 10.0, 100.0)?;
        check("block_width_mm", self.block_width_mm, 1.0, 200.0)?;
        check("block_height_mm", self.block_height_mm, 3.0, 30.0)?;
        check("density_g_per_mm3", self.density_g_per_mm3, 1e-4, 1e-2)?;
        check("wear_depth_mm", self.wear_depth_mm, 0.0, 1.0)?;
        check("center_excess", self.center_excess, -0.5, 2.0)?;
        check("vignetting", self.vignetting, 0.0, 0.9)?;
        check("gradient", self.gradient, 0.0, 0.9)?;
        check("noise_sigma", self.noise_sigma, 0.0, 60.0)?;
        check("defocus_px", self.defocus_px, 0.0, 10.0)?;
        check("board_hue_deg", self.board_hue_deg, -360.0, 360.0)?;
        check("after_shift_px[0]", self.after_shift_px[0], -1e4, 1e4)?;
        check("after_shift_px[1]", self.after_shift_px[1], -1e4, 1e4)?;
        check("after_rotation_deg", self.after_rotation_deg, -20.0, 20.0)?;
        check("after_scale", self.after_scale, 0.8, 1.25)?;
        check("particles", self.particles as f64, 0.0, 200.0)?;
        if let Some(q) = self.jpeg_quality {
            check("jpeg_quality", q as f64, 1.0, 100.0)?;
        }
        let [w, h] = self.image_size();
        check("image width px", w as f64, 16.0, 20_000.0)?;
        check("image height px", h as f64, 16.0, 20_000.0)?;
        if let Some(im) = &self.imaging {
            im.validate(self)?;
        }
        Ok(())
    }
}

impl Default for CaseSpec {
    /// `CaseSpec::new("case", 1)`.
    fn default() -> Self {
        CaseSpec::new("case", 1)
    }
}

/// The benchmark case called `name`, if any.
pub fn bench_case(name: &str) -> Option<CaseSpec> {
    bench_cases().into_iter().find(|c| c.name == name)
}

/// The benchmark cases, from easy to hard: one nuisance at a time at
/// 40 px/mm, then low (20 px/mm) and high (60 px/mm, 8.6 MP) resolution and
/// all nuisances together. Each has its own non-trivial camera change
/// (shift of tens of px, rotation up to 1.5 deg, scale 0.98..1.02).
pub fn bench_cases() -> Vec<CaseSpec> {
    let case = |name: &str, seed: u64, shift: [f64; 2], rot: f64, scale: f64| {
        CaseSpec::new(name, seed).with_camera_change(shift, rot, scale)
    };
    let mut v = Vec::new();
    v.push(case("clean-40", 101, [31.5, -18.25], 0.7, 1.008));
    let mut c = case("lighting-40", 102, [-22.75, 27.5], -1.1, 0.992);
    c.vignetting = 0.35;
    c.gradient = 0.4;
    v.push(c);
    let mut c = case("noise-defocus-40", 103, [45.2, 12.6], 1.4, 1.015);
    c.noise_sigma = 6.0;
    c.defocus_px = 1.3;
    v.push(c);
    let mut c = case("jpeg-40", 104, [-38.4, -21.3], -0.5, 0.985);
    c.noise_sigma = 2.5;
    c.jpeg_quality = Some(85);
    v.push(c);
    let mut c = case("particles-40", 105, [18.7, 33.9], 1.2, 1.02);
    c.particles = 6;
    v.push(c);
    let mut c = case("shadow-40", 106, [-27.1, 15.8], -1.45, 0.98);
    c.shadow = true;
    v.push(c);
    let mut c = case("hue-40", 107, [36.3, -29.4], 0.35, 1.012);
    c.board_hue_deg = 40.0;
    v.push(c);
    let mut c = case("lowres-20", 108, [14.6, -9.8], -0.9, 0.99);
    c.px_per_mm = 20.0;
    v.push(c);
    let mut c = case("highres-60", 109, [52.8, 24.1], 1.05, 1.006);
    c.px_per_mm = 60.0;
    v.push(c);
    let mut c = case("combined-30", 110, [-41.2, -33.7], 1.5, 0.982);
    c.px_per_mm = 30.0;
    c.vignetting = 0.3;
    c.gradient = 0.3;
    c.noise_sigma = 4.0;
    c.defocus_px = 1.0;
    c.jpeg_quality = Some(90);
    c.particles = 4;
    c.shadow = true;
    c.board_hue_deg = -25.0;
    v.push(c);
    v
}
