//! Optics of the holdout imaging ([`super::imaging`]): point-spread
//! functions of a stated width, radial lens distortion and camera tone
//! curves.
//!
//! The standard renderer blurs with a point-sampled Gaussian of
//! `CaseSpec::defocus_px` on display values and its camera is an exact
//! pinhole. The holdout renderer instead blurs in linear light with one of
//! the kernels here, maps every pixel through a radial (Brown) distortion
//! and encodes linear light with a tone curve, so that a method tuned to the
//! first renderer's edge profile or to an exactly constant px/mm would show
//! it. All functions are pure; written here because the named crates have no
//! pixel-integrated disc PSF, no lens model and no invertible camera tone
//! curve.

use crate::error::{Error, Result};
use serde::{Deserialize, Serialize};

/// Point-spread function of the lens, in px of the photo.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Psf {
    /// Gaussian of standard deviation `sigma_px` (aberrations + sensor
    /// anti-aliasing filter).
    Gaussian {
        /// Standard deviation, px.
        sigma_px: f64,
    },
    /// Uniform disc of radius `radius_px`: the geometric defocus blur of a
    /// thin lens with a circular aperture.
    Disc {
        /// Radius, px.
        radius_px: f64,
    },
}

/// A normalised 2-D convolution kernel of odd size `2 r + 1`, row-major.
#[derive(Debug, Clone, PartialEq)]
pub struct Kernel {
    /// Half-width, px.
    pub r: usize,
    /// Weights, `(2 r + 1)^2`, summing to 1.
    pub w: Vec<f64>,
}

impl Kernel {
    /// Per-axis variance of the kernel, px^2 (sum of w x^2).
    pub fn variance(&self) -> f64 {
        let n = 2 * self.r + 1;
        let mut v = 0.0;
        for j in 0..n {
            for i in 0..n {
                let x = i as f64 - self.r as f64;
                v += self.w[j * n + i] * x * x;
            }
        }
        v
    }
}

impl Psf {
    /// Check the width; the error names the field and the range.
    pub fn validate(&self) -> Result<()> {
        let (name, v) = match *self {
            Psf::Gaussian { sigma_px } => ("psf.sigma_px", sigma_px),
            Psf::Disc { radius_px } => ("psf.radius_px", radius_px),
        };
        if v.is_finite() && (0.1..=8.0).contains(&v) {
            Ok(())
        } else {
            Err(Error::Argument {
                name: name.into(),
                value: v.to_string(),
                reason: "must be in 0.1..8 px".into(),
            })
        }
    }

    /// The discrete kernel. Gaussian: point samples of the density out to
    /// 4 sigma, normalised (the pixel area itself is already integrated by
    /// the coverage raster); its per-axis variance is sigma^2 within 0.25 %
    /// at sigma = 0.7 (sampling) and 1e-4 relative from sigma = 0.9
    /// (truncation). Disc: the area of each pixel square inside the
    /// disc (32 x 32 sub-samples per tap), normalised: the disc box-filtered
    /// by one pixel and sampled on the pixel grid, whose per-axis variance
    /// tends to r^2/4 + 1/12 px^2 as r grows (sampling a sharp-edged kernel:
    /// +17 % at r = 1, -10 % at r = 1.5, -3 % at r = 2.5, +0.5 % at r = 4).
    pub fn kernel(&self) -> Kernel {
        match *self {
            Psf::Gaussian { sigma_px } => {
                let r = (4.0 * sigma_px).ceil().max(1.0) as usize;
                let n = 2 * r + 1;
                let g: Vec<f64> = (0..n)
                    .map(|i| {
                        let x = i as f64 - r as f64;
                        (-0.5 * (x / sigma_px).powi(2)).exp()
                    })
                    .collect();
                let mut w = vec![0.0; n * n];
                for j in 0..n {
                    for i in 0..n {
                        w[j * n + i] = g[i] * g[j];
                    }
                }
                normalise(&mut w);
                Kernel { r, w }
            }
            Psf::Disc { radius_px } => {
                let r = (radius_px + 0.5).ceil() as usize;
                let n = 2 * r + 1;
                let sub = 32;
                let mut w = vec![0.0; n * n];
                for j in 0..n {
                    for i in 0..n {
                        let (cx, cy) = (i as f64 - r as f64, j as f64 - r as f64);
                        let mut k = 0usize;
                        for b in 0..sub {
                            for a in 0..sub {
                                let x = cx - 0.5 + (a as f64 + 0.5) / sub as f64;
                                let y = cy - 0.5 + (b as f64 + 0.5) / sub as f64;
                                if x * x + y * y <= radius_px * radius_px {
                                    k += 1;
                                }
                            }
                        }
                        w[j * n + i] = k as f64;
                    }
                }
                normalise(&mut w);
                Kernel { r, w }
            }
        }
    }
}

fn normalise(w: &mut [f64]) {
    let s: f64 = w.iter().sum();
    w.iter_mut().for_each(|v| *v /= s);
}

/// Convolve an interleaved RGB f32 image with `k` (edges replicated).
/// Total intensity is conserved exactly (up to rounding) wherever the image
/// is constant within `k.r` px of its border, since the weights sum to 1.
pub fn convolve_rgb(buf: &[f32], w: usize, h: usize, k: &Kernel) -> Vec<f32> {
    let r = k.r as i64;
    let n = 2 * k.r + 1;
    let taps: Vec<(i64, i64, f32)> = (0..n * n)
        .filter(|&t| k.w[t] > 0.0)
        .map(|t| ((t % n) as i64 - r, (t / n) as i64 - r, k.w[t] as f32))
        .collect();
    let mut out = vec![0.0f32; buf.len()];
    let (wi, hi) = (w as i64, h as i64);
    for y in 0..hi {
        let orow = &mut out[(y as usize) * 3 * w..(y as usize + 1) * 3 * w];
        let interior_y = y >= r && y < hi - r;
        for x in 0..wi {
            let mut acc = [0.0f32; 3];
            if interior_y && x >= r && x < wi - r {
                for &(dx, dy, kw) in &taps {
                    let s = 3 * (((y + dy) * wi + x + dx) as usize);
                    acc[0] += kw * buf[s];
                    acc[1] += kw * buf[s + 1];
                    acc[2] += kw * buf[s + 2];
                }
            } else {
                for &(dx, dy, kw) in &taps {
                    let xx = (x + dx).clamp(0, wi - 1);
                    let yy = (y + dy).clamp(0, hi - 1);
                    let s = 3 * ((yy * wi + xx) as usize);
                    acc[0] += kw * buf[s];
                    acc[1] += kw * buf[s + 1];
                    acc[2] += kw * buf[s + 2];
                }
            }
            orow[3 * x as usize..3 * x as usize + 3].copy_from_slice(&acc);
        }
    }
    out
}

/// Apply the PSF to a linear-light RGB buffer (in place). A Gaussian is
/// separable and runs as two 1-D passes; a disc as one 2-D pass.
pub fn apply_psf(buf: &mut Vec<f32>, w: usize, h: usize, psf: &Psf) {
    match *psf {
        Psf::Gaussian { .. } => {
            let k = psf.kernel();
            let n = 2 * k.r + 1;
            // the 1-D factor: the middle row, renormalised
            let mut g: Vec<f64> = (0..n).map(|i| k.w[k.r * n + i]).collect();
            normalise(&mut g);
            let row = Kernel {
                r: k.r,
                w: (0..n * n)
                    .map(|t| if t / n == k.r { g[t % n] } else { 0.0 })
                    .collect(),
            };
            let col = Kernel {
                r: k.r,
                w: (0..n * n)
                    .map(|t| if t % n == k.r { g[t / n] } else { 0.0 })
                    .collect(),
            };
            let tmp = convolve_rgb(buf, w, h, &row);
            *buf = convolve_rgb(&tmp, w, h, &col);
        }
        Psf::Disc { .. } => {
            *buf = convolve_rgb(buf, w, h, &psf.kernel());
        }
    }
}

/// Radial (Brown) lens distortion about the image centre:
/// `p_d = c + (p_u - c) (1 + k1 rho_u^2)` with `rho_u = |p_u - c| / R`,
/// R = half the image diagonal. k1 < 0 is barrel distortion (the image
/// shrinks towards the corners: -100 k1 % at the corners), as in most
/// short-focus and zoom lenses.
///
/// Frames in the holdout truth: contours in mm are the physical block;
/// contours in px are where its edges are in the (distorted) photo, i.e.
/// `distort(block_to_*_px (x, y))`. The linear camera `block_to_*_px` is the
/// ideal pinhole part, so px/mm is constant only up to `(1 + 3 k1 rho^2)`
/// radially and `(1 + k1 rho^2)` tangentially; a method that assumes a
/// pinhole sees that as a (physical) error.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Lens {
    /// Distortion coefficient k1 (dimensionless, rho in units of R).
    pub k1: f64,
    /// Centre of distortion, (column, row) px.
    pub centre_px: [f64; 2],
    /// Normalising radius R, px.
    pub radius_px: f64,
}

impl Lens {
    /// The lens of a `w` x `h` photo with coefficient `k1`.
    pub fn new(k1: f64, w: u32, h: u32) -> Lens {
        let c = [(w as f64 - 1.0) / 2.0, (h as f64 - 1.0) / 2.0];
        Lens {
            k1,
            centre_px: c,
            radius_px: (c[0] * c[0] + c[1] * c[1]).sqrt(),
        }
    }

    /// Ideal (pinhole) image point -> distorted image point.
    #[inline]
    pub fn distort(&self, p: [f64; 2]) -> [f64; 2] {
        let (dx, dy) = (p[0] - self.centre_px[0], p[1] - self.centre_px[1]);
        let rho2 = (dx * dx + dy * dy) / (self.radius_px * self.radius_px);
        let f = 1.0 + self.k1 * rho2;
        [self.centre_px[0] + dx * f, self.centre_px[1] + dy * f]
    }

    /// Distorted image point -> ideal image point: Newton's method on
    /// `rho + k1 rho^3 = rho_d` (monotone for |k1| < 1/3 at rho <= 1;
    /// five steps reach 1e-15 for |k1| <= 0.05).
    #[inline]
    pub fn undistort(&self, p: [f64; 2]) -> [f64; 2] {
        let (dx, dy) = (p[0] - self.centre_px[0], p[1] - self.centre_px[1]);
        let rd = (dx * dx + dy * dy).sqrt() / self.radius_px;
        if rd == 0.0 {
            return p;
        }
        let mut ru = rd;
        for _ in 0..5 {
            let f = ru + self.k1 * ru * ru * ru - rd;
            ru -= f / (1.0 + 3.0 * self.k1 * ru * ru);
        }
        let s = ru / rd;
        [self.centre_px[0] + dx * s, self.centre_px[1] + dy * s]
    }
}

/// Tone curve of the camera: linear sensor signal in [0, 1] -> output
/// value in [0, 1].
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Tone {
    /// No curve: the output is the linear signal (the standard renderer's
    /// implicit choice).
    #[default]
    Linear,
    /// The sRGB transfer function (IEC 61966-2-1): linear toe below
    /// 0.0031308, then 1.055 v^(1/2.4) - 0.055.
    Srgb,
    /// sRGB followed by a symmetric contrast S-curve about mid-grey,
    /// `0.5 + 0.5 tanh(c (y - 0.5)) / tanh(c / 2)` (the "vivid"/"standard"
    /// picture styles of cameras); `contrast` = c > 0, about 2-4.
    SCurve {
        /// Steepness c of the tanh.
        contrast: f64,
    },
}

fn srgb_encode(v: f64) -> f64 {
    if v <= 0.003_130_8 {
        12.92 * v
    } else {
        1.055 * v.powf(1.0 / 2.4) - 0.055
    }
}

fn srgb_decode(y: f64) -> f64 {
    if y <= 0.040_45 {
        y / 12.92
    } else {
        ((y + 0.055) / 1.055).powf(2.4)
    }
}

impl Tone {
    /// Check the parameters.
    pub fn validate(&self) -> Result<()> {
        if let Tone::SCurve { contrast } = *self {
            if !(contrast.is_finite() && (0.1..=10.0).contains(&contrast)) {
                return Err(Error::Argument {
                    name: "tone.contrast".into(),
                    value: contrast.to_string(),
                    reason: "must be in 0.1..10".into(),
                });
            }
        }
        Ok(())
    }

    /// Linear signal -> output value (clamped to [0, 1] first).
    #[inline]
    pub fn encode(&self, v: f64) -> f64 {
        let v = v.clamp(0.0, 1.0);
        match *self {
            Tone::Linear => v,
            Tone::Srgb => srgb_encode(v),
            Tone::SCurve { contrast: c } => {
                let y = srgb_encode(v);
                0.5 + 0.5 * (c * (y - 0.5)).tanh() / (0.5 * c).tanh()
            }
        }
    }

    /// [`Tone::encode`] of each channel; the linear curve leaves the colour
    /// as it is (no clamping), so the standard chain's values pass exactly.
    #[inline]
    pub fn encode_rgb(&self, c: [f32; 3]) -> [f32; 3] {
        match self {
            Tone::Linear => c,
            _ => c.map(|v| self.encode(v as f64) as f32),
        }
    }

    /// [`Tone::decode`] of each channel; the linear curve leaves the colour
    /// as it is (no clamping).
    #[inline]
    pub fn decode_rgb(&self, c: [f32; 3]) -> [f32; 3] {
        match self {
            Tone::Linear => c,
            _ => c.map(|v| self.decode(v as f64) as f32),
        }
    }

    /// Output value -> linear signal (the exact inverse of `encode` on
    /// [0, 1]).
    #[inline]
    pub fn decode(&self, y: f64) -> f64 {
        let y = y.clamp(0.0, 1.0);
        match *self {
            Tone::Linear => y,
            Tone::Srgb => srgb_decode(y),
            Tone::SCurve { contrast: c } => {
                let t = ((2.0 * y - 1.0) * (0.5 * c).tanh()).clamp(-1.0, 1.0);
                srgb_decode((0.5 + t.atanh() / c).clamp(0.0, 1.0))
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn kernels_have_unit_sum_and_the_stated_variance() {
        for (s, tol) in [(0.7, 2.5e-3), (0.9, 1e-4), (1.0, 1e-4), (1.6, 1e-4)] {
            let k = Psf::Gaussian { sigma_px: s }.kernel();
            assert!((k.w.iter().sum::<f64>() - 1.0).abs() < 1e-12);
            let rel = k.variance() / (s * s) - 1.0;
            assert!(rel.abs() < tol, "{s}: {}", k.variance());
        }
        // the grid sampling error shrinks as the disc grows (see `kernel`)
        for (r, tol) in [(1.0, 0.2), (1.5, 0.12), (2.5, 0.04), (4.0, 0.01)] {
            let k = Psf::Disc { radius_px: r }.kernel();
            assert!((k.w.iter().sum::<f64>() - 1.0).abs() < 1e-12);
            let v = r * r / 4.0 + 1.0 / 12.0;
            assert!((k.variance() - v).abs() < tol * v, "{r}: {}", k.variance());
        }
        assert!(Psf::Disc { radius_px: 0.0 }.validate().is_err());
    }

    #[test]
    fn lens_round_trip_and_barrel_direction() {
        let l = Lens::new(-0.02, 2000, 1500);
        for p in [
            [0.0, 0.0],
            [1999.0, 1499.0],
            [1200.5, 300.25],
            [999.5, 749.5],
        ] {
            let q = l.undistort(l.distort(p));
            assert!((q[0] - p[0]).abs() < 1e-9 && (q[1] - p[1]).abs() < 1e-9);
        }
        // barrel: the corner moves towards the centre by |k1| R
        let d = l.distort([0.0, 0.0]);
        let shift = ((d[0]).powi(2) + (d[1]).powi(2)).sqrt();
        assert!((shift - 0.02 * l.radius_px).abs() < 1e-9, "{shift}");
    }

    #[test]
    fn tone_curves_invert_and_match_srgb() {
        for t in [Tone::Linear, Tone::Srgb, Tone::SCurve { contrast: 3.0 }] {
            for i in 0..=100 {
                let v = i as f64 / 100.0;
                let y = t.encode(v);
                assert!((0.0..=1.0).contains(&y));
                assert!((t.decode(y) - v).abs() < 1e-9, "{t:?} {v}");
            }
        }
        // sRGB of 18 % grey is 0.4613561 (IEC 61966-2-1)
        assert!((Tone::Srgb.encode(0.18) - 0.461_356_1).abs() < 1e-6);
        // the S-curve keeps 0, 1 and mid-grey and steepens mid-tones
        let s = Tone::SCurve { contrast: 3.0 };
        let mid = srgb_decode(0.5);
        assert!((s.encode(mid) - 0.5).abs() < 1e-12 && (s.encode(1.0) - 1.0).abs() < 1e-12);
        assert!(s.encode(srgb_decode(0.6)) > 0.6);
    }
}
