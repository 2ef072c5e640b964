//! Shading: the light every pixel of one photo receives from the scene,
//! before the imaging chain's blur, sensor and output coding.
//!
//! Both imaging chains ([`super::render`], the standard one, and
//! [`super::imaging`], the holdout one) see the scene the same way: the
//! pixel centre is mapped back to scene millimetres by the camera (through
//! the lens, if it distorts), the board is evaluated there and darkened by
//! the block's shadow, mount and glue are composited over it, the rubber is
//! blended in with the exact area coverage of the outline, and the result is
//! lit by the vignetting (fixed to the lens) and the one-sided lighting
//! gradient (fixed to the rig). They differ in the options of [`Shading`]:
//! the tone curve in whose linear light the blending happens, the lens, the
//! shadow's look and the lamp's side; [`Shading::STANDARD`] is the standard
//! chain's choice of each. What comes after shading (Gaussian defocus and
//! 8-bit noise there; PSF, Bayer sensor and tone curve here) is each
//! chain's own.
//!
//! Rows are shaded on up to four threads (bands of rows); each row is a pure
//! function of the scene, so the output is the same for any thread count.

use super::optics::{Lens, Tone};
use super::raster::coverage;
use super::scene::Scene;
use super::shape::Bottom;
use super::spec::{CaseSpec, FIELD_MM};
use super::transform::{apply, mat_inv, Mat3};
use crate::error::{Error, Result};
use serde::{Deserialize, Serialize};

/// The shadow the block throws on the board (with `CaseSpec::shadow`):
/// factor `1 - depth exp(-dy / fade_mm) exp(-(dx / taper_mm)^2)` on the
/// board's radiance, dy below the bottom, dx beyond the block's ends. The
/// standard renderer's shadow is depth 0.75, fade 1.5 mm, taper 0.8 mm.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ShadowLook {
    /// Darkening right at the bottom edge, 0..1.
    pub depth: f64,
    /// Decay length below the bottom, mm.
    pub fade_mm: f64,
    /// Decay length beyond the block's ends, mm.
    pub taper_mm: f64,
}

impl ShadowLook {
    /// The standard renderer's shadow: the lamp is above and in front, so
    /// the block throws a dark band (75 % darker at the bottom edge) that
    /// fades over ~1.5 mm below its bottom and ~0.8 mm beyond its ends. It
    /// makes the board next to the contact edge almost as dark as the
    /// rubber, which defeats a global threshold.
    pub const STANDARD: ShadowLook = ShadowLook {
        depth: 0.75,
        fade_mm: 1.5,
        taper_mm: 0.8,
    };
}

/// How a chain shades (see the module documentation).
#[derive(Debug, Clone, Copy)]
pub(super) struct Shading<'a> {
    /// Tone curve of the camera: scene colours are its output values, the
    /// shadow and the rubber's coverage act on its linear light.
    pub tone: Tone,
    /// Lens distortion (None = an exact pinhole).
    pub lens: Option<&'a Lens>,
    /// Look of the shadow with `CaseSpec::shadow`.
    pub shadow_look: ShadowLook,
    /// The lamp stands on the left: the gradient darkens the right side.
    pub light_from_left: bool,
}

impl Shading<'static> {
    /// The standard renderer: display values are linear, pinhole camera,
    /// standard shadow, lamp on the right.
    pub const STANDARD: Shading<'static> = Shading {
        tone: Tone::Linear,
        lens: None,
        shadow_look: ShadowLook::STANDARD,
        light_from_left: false,
    };
}

/// One shaded photo: `w` x `h` px, interleaved linear RGB, row-major.
pub(super) struct Shaded {
    pub w: usize,
    pub h: usize,
    pub rgb: Vec<f32>,
}

/// Shadow factor on the board (see [`ShadowLook`]) at scene point (x, y)
/// of a block of length `len` whose bottom is `bottom`.
#[inline]
fn shadow_factor(s: &ShadowLook, bottom: &(Bottom, f64), len: f64, x: f64, y: f64) -> f32 {
    // beyond 3.75 taper lengths the factor is 1 - 8e-7 depth: cut there
    // (3 mm for the standard taper)
    let reach = (3.75 * s.taper_mm).max(3.0);
    if !(-reach..=len + reach).contains(&x) || y > 0.0 {
        return 1.0;
    }
    let (b, shift) = bottom;
    let xc = x.clamp(0.6, len - 0.6);
    let yb = b.y(xc - shift);
    let dy = (yb - y).max(0.0);
    let out = (x - xc).abs();
    let taper = (-(out / s.taper_mm).powi(2)).exp();
    1.0 - (s.depth * (-dy / s.fade_mm).exp() * taper) as f32
}

/// Shade one photo of `scene`: `polys_px` are the rubber outlines in the
/// photo (distorted by the lens, if any), `bottom` the block's bottom (for
/// the shadow), `block_to_px` the linear (pinhole) camera.
pub(super) fn shade_photo(
    spec: &CaseSpec,
    scene: &Scene,
    polys_px: &[Vec<[f64; 2]>],
    bottom: (Bottom, f64),
    block_to_px: &Mat3,
    sh: &Shading,
) -> Result<Shaded> {
    let [w, h] = spec.image_size();
    let (w, h) = (w as usize, h as usize);
    let cov = coverage(polys_px, w, h)?;
    let inv = mat_inv(block_to_px).ok_or_else(|| Error::stage("synth camera", "singular"))?;
    // pixel size in the scene, mm (a similarity has the same in x and y)
    let fw = (inv[0][0].powi(2) + inv[1][0].powi(2)).sqrt();
    // image centre and its squared half diagonal (vignetting)
    let cc = [(w as f64 - 1.0) / 2.0, (h as f64 - 1.0) / 2.0];
    let r2max = cc[0] * cc[0] + cc[1] * cc[1];
    // left end of the lighting gradient, mm
    let field_x0 = 0.5 * spec.block_length_mm - 0.5 * FIELD_MM[0];
    let (vig, grad) = (spec.vignetting as f32, spec.gradient);
    let len = spec.block_length_mm;
    let tone = sh.tone;
    let shade_row = |r: usize, row: &mut [f32]| {
        let p0 = apply(&inv, [0.0, r as f64]);
        let (dx, dy) = (inv[0][0], inv[1][0]);
        let dr2 = (r as f64 - cc[1]).powi(2);
        for c in 0..w {
            let [x, y] = match sh.lens {
                Some(l) => apply(&inv, l.undistort([c as f64, r as f64])),
                None => [p0[0] + dx * c as f64, p0[1] + dy * c as f64],
            };
            let shadow = if spec.shadow {
                shadow_factor(&sh.shadow_look, &bottom, len, x, y)
            } else {
                1.0
            };
            // the shadow multiplies the board's linear radiance
            let bg = scene.background(x, y, fw, |col: [f32; 3]| {
                if shadow >= 1.0 {
                    col
                } else {
                    tone.encode_rgb(tone.decode_rgb(col).map(|v| v * shadow))
                }
            });
            let mut col = tone.decode_rgb(bg);
            let k = cov[r * w + c];
            if k > 0.0 {
                let rb = tone.decode_rgb(scene.rubber(x, y, fw));
                for ch in 0..3 {
                    col[ch] += (rb[ch] - col[ch]) * k;
                }
            }
            let mut light = 1.0f32;
            if vig > 0.0 {
                let rho2 = (((c as f64 - cc[0]).powi(2) + dr2) / r2max) as f32;
                light *= 1.0 - vig * rho2;
            }
            if grad > 0.0 {
                let mut u = ((x - field_x0) / FIELD_MM[0]).clamp(0.0, 1.0);
                if sh.light_from_left {
                    u = 1.0 - u;
                }
                light *= (1.0 - grad * (1.0 - u)) as f32;
            }
            let o = &mut row[3 * c..3 * c + 3];
            o[0] = col[0] * light;
            o[1] = col[1] * light;
            o[2] = col[2] * light;
        }
    };
    let rgb = shade_rows(w, h, &shade_row);
    Ok(Shaded { w, h, rgb })
}

/// A `w` x `h` interleaved RGB float image shaded row by row by `shade_row`
/// (row index, row buffer of `3 w` values), in parallel bands of rows.
fn shade_rows(w: usize, h: usize, shade_row: &(dyn Fn(usize, &mut [f32]) + Sync)) -> Vec<f32> {
    let mut buf = vec![0.0f32; 3 * w * h];
    let threads = std::thread::available_parallelism()
        .map(|n| n.get())
        .unwrap_or(1)
        .clamp(1, 4);
    let band = h.div_ceil(threads).max(1);
    std::thread::scope(|sc| {
        for (b, chunk) in buf.chunks_mut(3 * w * band).enumerate() {
            sc.spawn(move || {
                for (i, row) in chunk.chunks_mut(3 * w).enumerate() {
                    shade_row(b * band + i, row);
                }
            });
        }
    });
    buf
}
