//! A second, physically different imaging chain for the holdout cases
//! ([`super::holdout`]): another camera set-up and another rendering of the
//! same scenes and truth.
//!
//! The standard renderer ([`super::render`]) blends the rubber into the
//! background with its pixel coverage in display values, blurs with a
//! Gaussian on display values, adds per-channel Gaussian noise and
//! quantises. This chain follows light through a colour camera instead:
//!
//! 1. **Scene in linear light.** The scene's colours are taken as what a
//!    camera with this chain's tone curve would output for them, and turned
//!    into linear reflectance by the inverse curve; the rubber is blended in
//!    with its exact coverage in linear light, so an edge pixel's output is
//!    not the coverage-weighted mean of the output values any more.
//! 2. **Set-up.** The camera may roll about the image centre and the block
//!    may sit off-centre (`roll_deg`, `offset_px`); the lamp may stand on
//!    the left (`light_from_left`); the board may be grey or blue-green, the
//!    mount another grey, the glue line thicker, the shadow lighter/darker
//!    and sharper/softer (still a factor on the board's linear radiance).
//! 3. **Lens.** Vignetting, a point-spread function of a stated width
//!    (Gaussian or disc) in linear light, radial distortion (every pixel is
//!    looked up at its undistorted position; the coverage raster works on
//!    the distorted outline, which is also the px truth).
//! 4. **Sensor.** White-balance cast (channel gains), Bayer RGGB mosaic,
//!    shot + read noise, 12-bit converter, bilinear demosaicing.
//! 5. **Output.** Tone curve, 8-bit quantisation, optional 4:2:0 chroma
//!    subsampling and JPEG (`CaseSpec::jpeg_quality`).
//!
//! `CaseSpec::defocus_px` and `noise_sigma` belong to the standard chain and
//! must be 0 with an [`Imaging`] (the PSF and the sensor model replace
//! them). With every option at its default (`Imaging::default()`) and no
//! defocus and noise, this chain reproduces the standard renderer pixel for
//! pixel (tested), so each option's effect is its own.
//!
//! Steps 1-3 up to the PSF are the shading both chains share
//! ([`super::shading`], with this chain's tone curve, lens, shadow look and
//! lamp side); from the PSF on, the chain is its own. Its lens model
//! ([`super::optics::Lens`]) is written apart from the photo stage's lens
//! correction on purpose: the holdout cases test that measuring code, so
//! they must not be produced by it.

use super::optics::{apply_psf, Lens, Psf, Tone};
use super::scene::Scene;
use super::sensor::{add_sensor_noise, chroma_subsample_420, demosaic_bilinear, mosaic_rggb};
pub use super::shading::ShadowLook;
use super::shading::{shade_photo, Shaded, Shading};
use super::shape::Bottom;
use super::spec::CaseSpec;
use super::transform::Mat3;
use crate::error::{Error, Result};
use crate::rng::Rng;
use image::RgbImage;
use serde::{Deserialize, Serialize};

/// Options of the holdout imaging chain; every default is "off" (see the
/// module documentation).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Imaging {
    /// Lens point-spread function in linear light (None = sharp).
    pub psf: Option<Psf>,
    /// Radial distortion coefficient k1 of [`Lens`] (0 = none, < 0 barrel).
    pub distortion_k1: f64,
    /// Tone curve from linear signal to output values.
    pub tone: Tone,
    /// Gains on linear R, G, B: the cast a mismatched white balance leaves.
    pub wb_gains: [f64; 3],
    /// Bayer RGGB mosaic and bilinear demosaicing.
    pub bayer: bool,
    /// Full-well capacity in electrons at signal 1 (shot noise; 0 = no
    /// sensor noise).
    pub full_well_e: f64,
    /// Read noise, electrons RMS.
    pub read_noise_e: f64,
    /// 4:2:0 chroma subsampling before the JPEG round trip (needs
    /// `CaseSpec::jpeg_quality`).
    pub chroma_420: bool,
    /// Camera roll about the image centre, degrees (positive = the picture
    /// turns clockwise on screen): the top surface is no longer a row.
    pub roll_deg: f64,
    /// Block position in the frame: shift of the picture, (column, row) px.
    pub offset_px: [f64; 2],
    /// The lamp stands on the left: `CaseSpec::gradient` darkens the right
    /// side of the field instead of the left.
    pub light_from_left: bool,
    /// Board base colour (before `board_hue_deg`), output RGB in [0, 1]; None
    /// = the standard dark yellow.
    pub board_rgb: Option<[f32; 3]>,
    /// Shadow look (None = the standard one).
    pub shadow_look: Option<ShadowLook>,
    /// Glue line thickness, mm (None = the standard 0.22 mm).
    pub glue_thickness_mm: Option<f64>,
    /// Glue squeezed out beyond the top corners, mm (None = 0.3 mm).
    pub glue_overhang_mm: Option<f64>,
    /// Mount colour: factor on the standard aluminium grey (None = 1).
    pub mount_grey: Option<f64>,
}

impl Default for Imaging {
    fn default() -> Self {
        Imaging {
            psf: None,
            distortion_k1: 0.0,
            tone: Tone::Linear,
            wb_gains: [1.0; 3],
            bayer: false,
            full_well_e: 0.0,
            read_noise_e: 0.0,
            chroma_420: false,
            roll_deg: 0.0,
            offset_px: [0.0; 2],
            light_from_left: false,
            board_rgb: None,
            shadow_look: None,
            glue_thickness_mm: None,
            glue_overhang_mm: None,
            mount_grey: None,
        }
    }
}

impl Imaging {
    /// Check every value together with the case; the error names the field.
    pub fn validate(&self, spec: &CaseSpec) -> Result<()> {
        let bad = |name: &str, v: String, reason: &str| -> Result<()> {
            Err(Error::Argument {
                name: format!("imaging.{name}"),
                value: v,
                reason: format!("case '{}': {reason}", spec.name),
            })
        };
        let range = |name: &str, v: f64, lo: f64, hi: f64| -> Result<()> {
            if v.is_finite() && v >= lo && v <= hi {
                Ok(())
            } else {
                bad(name, v.to_string(), &format!("must be in {lo}..{hi}"))
            }
        };
        if spec.defocus_px != 0.0 || spec.noise_sigma != 0.0 {
            return bad(
                "psf",
                format!(
                    "defocus_px {} / noise_sigma {}",
                    spec.defocus_px, spec.noise_sigma
                ),
                "the holdout imaging replaces defocus_px by psf and noise_sigma by the \
                 sensor model: set both to 0",
            );
        }
        if let Some(p) = &self.psf {
            p.validate()?;
        }
        self.tone.validate()?;
        range("distortion_k1", self.distortion_k1, -0.05, 0.05)?;
        for (i, g) in self.wb_gains.iter().enumerate() {
            range(&format!("wb_gains[{i}]"), *g, 0.5, 1.5)?;
        }
        range("full_well_e", self.full_well_e, 0.0, 1e6)?;
        if self.full_well_e > 0.0 && self.full_well_e < 100.0 {
            return bad(
                "full_well_e",
                self.full_well_e.to_string(),
                "0 (no noise) or >= 100 electrons",
            );
        }
        range("read_noise_e", self.read_noise_e, 0.0, 100.0)?;
        if self.chroma_420 && spec.jpeg_quality.is_none() {
            return bad("chroma_420", "true".into(), "needs jpeg_quality");
        }
        range("roll_deg", self.roll_deg, -10.0, 10.0)?;
        range("offset_px[0]", self.offset_px[0], -1e4, 1e4)?;
        range("offset_px[1]", self.offset_px[1], -1e4, 1e4)?;
        if let Some(c) = self.board_rgb {
            for (i, v) in c.iter().enumerate() {
                range(&format!("board_rgb[{i}]"), *v as f64, 0.0, 1.0)?;
            }
        }
        if let Some(s) = self.shadow_look {
            range("shadow_look.depth", s.depth, 0.0, 1.0)?;
            range("shadow_look.fade_mm", s.fade_mm, 0.05, 20.0)?;
            range("shadow_look.taper_mm", s.taper_mm, 0.05, 20.0)?;
        }
        if let Some(t) = self.glue_thickness_mm {
            range("glue_thickness_mm", t, 0.02, 2.0)?;
        }
        if let Some(t) = self.glue_overhang_mm {
            range("glue_overhang_mm", t, 0.0, 3.0)?;
        }
        if let Some(g) = self.mount_grey {
            range("mount_grey", g, 0.2, 1.5)?;
        }
        Ok(())
    }

    /// The lens of a photo of `size` px, if there is distortion.
    pub fn lens(&self, size: [u32; 2]) -> Option<Lens> {
        (self.distortion_k1 != 0.0).then(|| Lens::new(self.distortion_k1, size[0], size[1]))
    }
}

/// Render one photo through the holdout chain. `polys_px` are the outlines
/// in the (distorted) photo, `block_to_px` the linear (pinhole) camera;
/// `photo` (0 before, 1 after) selects the noise stream.
#[allow(clippy::too_many_arguments)]
pub fn render_photo(
    spec: &CaseSpec,
    im: &Imaging,
    scene: &Scene,
    polys_px: &[Vec<[f64; 2]>],
    bottom: (Bottom, f64),
    block_to_px: &Mat3,
    lens: Option<&Lens>,
    photo: u64,
) -> Result<RgbImage> {
    let tone = im.tone;
    let shading = Shading {
        tone,
        lens,
        shadow_look: im.shadow_look.unwrap_or(ShadowLook::STANDARD),
        light_from_left: im.light_from_left,
    };
    let Shaded { w, h, rgb: mut buf } =
        shade_photo(spec, scene, polys_px, bottom, block_to_px, &shading)?;
    if let Some(psf) = &im.psf {
        apply_psf(&mut buf, w, h, psf);
    }
    if im.wb_gains != [1.0; 3] {
        let g = im.wb_gains.map(|v| v as f32);
        for px in buf.chunks_mut(3) {
            px[0] *= g[0];
            px[1] *= g[1];
            px[2] *= g[2];
        }
    }
    let mut rng = Rng::derive(spec.seed, 20 + photo);
    if im.bayer {
        let mut raw = mosaic_rggb(&buf, w, h);
        add_sensor_noise(&mut raw, im.full_well_e, im.read_noise_e, &mut rng);
        buf = demosaic_bilinear(&raw, w, h);
    } else if im.full_well_e > 0.0 {
        add_sensor_noise(&mut buf, im.full_well_e, im.read_noise_e, &mut rng);
    }
    let mut img = RgbImage::new(w as u32, h as u32);
    for (o, px) in img.as_mut().chunks_mut(3).zip(buf.chunks(3)) {
        let e = tone.encode_rgb([px[0], px[1], px[2]]);
        for k in 0..3 {
            // as the standard renderer: clamp, round half up
            o[k] = ((e[k].clamp(0.0, 1.0) * 255.0).clamp(0.0, 255.0) + 0.5) as u8;
        }
    }
    drop(buf);
    match spec.jpeg_quality {
        Some(q) => {
            let src = if im.chroma_420 {
                chroma_subsample_420(&img)
            } else {
                img
            };
            super::nuisance::jpeg_round_trip(&src, q)
        }
        None => Ok(img),
    }
}
