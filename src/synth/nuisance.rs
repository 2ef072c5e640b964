//! Optics and sensor: defocus, sensor noise and quantisation, JPEG.
//! (Uneven lighting is applied while rendering, see `render`.)

use crate::error::{Error, Result};
use crate::rng::Rng;
use image::RgbImage;

/// Normalised Gaussian kernel of standard deviation `sigma` px, radius
/// ceil(3 sigma).
fn gaussian_kernel(sigma: f64) -> Vec<f32> {
    let r = (3.0 * sigma).ceil().max(1.0) as i64;
    let k: Vec<f64> = (-r..=r)
        .map(|i| (-0.5 * (i as f64 / sigma).powi(2)).exp())
        .collect();
    let s: f64 = k.iter().sum();
    k.iter().map(|v| (v / s) as f32).collect()
}

/// Defocus as a separable Gaussian blur (the thin-lens defocus disc is
/// closer to a pillbox, but lens aberrations and the sensor's anti-aliasing
/// filter round it to a near-Gaussian point spread; a Gaussian also matches
/// the "slight defocus" of a focused macro shot). In place on an interleaved
/// RGB f32 buffer; edges are clamped. The vertical pass keeps a ring of the
/// 2r+1 original rows instead of a second full image (100 MB at 8 MP).
pub fn gaussian_blur_rgb(buf: &mut [f32], w: usize, h: usize, sigma: f64) {
    if sigma < 0.05 {
        return;
    }
    let k = gaussian_kernel(sigma);
    let r = (k.len() / 2) as i64;
    let rw = 3 * w;
    // horizontal
    let mut tmp = vec![0.0f32; rw];
    for y in 0..h {
        let row = &mut buf[y * rw..(y + 1) * rw];
        tmp.copy_from_slice(row);
        for x in 0..w {
            let mut acc = [0.0f32; 3];
            for (j, kj) in k.iter().enumerate() {
                let xx = (x as i64 + j as i64 - r).clamp(0, w as i64 - 1) as usize;
                acc[0] += kj * tmp[3 * xx];
                acc[1] += kj * tmp[3 * xx + 1];
                acc[2] += kj * tmp[3 * xx + 2];
            }
            row[3 * x..3 * x + 3].copy_from_slice(&acc);
        }
    }
    // vertical, with a ring of original rows q = y-r .. y+r (clamped)
    let n = k.len();
    let mut ring = vec![0.0f32; n * rw];
    let slot = |q: i64| q.rem_euclid(n as i64) as usize;
    for q in -r..r {
        let src = q.clamp(0, h as i64 - 1) as usize;
        let s = slot(q);
        ring[s * rw..(s + 1) * rw].copy_from_slice(&buf[src * rw..(src + 1) * rw]);
    }
    let mut out = vec![0.0f32; rw];
    for y in 0..h as i64 {
        let q = y + r;
        let src = q.clamp(0, h as i64 - 1) as usize;
        let s = slot(q);
        ring[s * rw..(s + 1) * rw].copy_from_slice(&buf[src * rw..(src + 1) * rw]);
        out.iter_mut().for_each(|v| *v = 0.0);
        for (j, kj) in k.iter().enumerate() {
            let s = slot(y - r + j as i64);
            for (o, v) in out.iter_mut().zip(&ring[s * rw..(s + 1) * rw]) {
                *o += kj * v;
            }
        }
        let yy = y as usize;
        buf[yy * rw..(yy + 1) * rw].copy_from_slice(&out);
    }
}

/// Sensor noise and 8-bit quantisation. Signal-dependent Gaussian noise:
/// variance = sigma^2 (0.6 + 0.8 v) for a value v in [0, 1], i.e. read noise
/// plus a shot-noise (Poisson-like) part growing with the signal, equal to
/// `sigma` at mid-grey.
pub fn expose(buf: &[f32], w: usize, h: usize, sigma: f64, rng: &mut Rng) -> RgbImage {
    let mut img = RgbImage::new(w as u32, h as u32);
    let s = sigma as f32;
    for (o, v) in img.as_mut().iter_mut().zip(buf) {
        let v = v.clamp(0.0, 1.0);
        let n = if s > 0.0 {
            s * (0.6 + 0.8 * v).sqrt() * rng.normal_fast()
        } else {
            0.0
        };
        // round half up; the value is clamped to [0, 255] first
        *o = ((v * 255.0 + n).clamp(0.0, 255.0) + 0.5) as u8;
    }
    img
}

/// JPEG encode + decode with the `image` crate (baseline; its encoder does
/// not subsample the chroma).
pub fn jpeg_round_trip(img: &RgbImage, quality: u8) -> Result<RgbImage> {
    let mut bytes = Vec::new();
    let enc = image::codecs::jpeg::JpegEncoder::new_with_quality(&mut bytes, quality);
    img.write_with_encoder(enc)
        .map_err(|e| Error::stage("synth jpeg", e))?;
    let dec = image::load_from_memory_with_format(&bytes, image::ImageFormat::Jpeg)
        .map_err(|e| Error::stage("synth jpeg", e))?;
    Ok(dec.to_rgb8())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn blur_preserves_mean_and_spreads_a_step() {
        let (w, h) = (40, 30);
        let mut buf = vec![0.0f32; 3 * w * h];
        for y in 0..h {
            for x in 20..w {
                for c in 0..3 {
                    buf[3 * (y * w + x) + c] = 1.0;
                }
            }
        }
        // a point in the middle of a row, to check the vertical pass too
        buf[3 * (15 * w + 5)] = 9.0;
        let before: f32 = buf.iter().sum();
        gaussian_blur_rgb(&mut buf, w, h, 1.5);
        let after: f32 = buf.iter().sum();
        assert!((before - after).abs() / before < 1e-3);
        // step at x = 19.5: symmetric values around it
        let v19 = buf[3 * (5 * w + 19) + 1];
        let v20 = buf[3 * (5 * w + 20) + 1];
        assert!((v19 + v20 - 1.0).abs() < 1e-5, "{v19} {v20}");
        // the spike spreads symmetrically up and down
        let up = buf[3 * (13 * w + 5)];
        let down = buf[3 * (17 * w + 5)];
        assert!(up > 0.0 && (up - down).abs() < 1e-6);
        let mut rng = Rng::new(1);
        let img = expose(&vec![0.5; 3 * 64 * 64], 64, 64, 4.0, &mut rng);
        let m: f64 = img.as_raw().iter().map(|&v| v as f64).sum::<f64>() / (3.0 * 4096.0);
        let var: f64 = img
            .as_raw()
            .iter()
            .map(|&v| (v as f64 - m).powi(2))
            .sum::<f64>()
            / (3.0 * 4096.0);
        assert!(
            (m - 127.5).abs() < 0.3 && (var.sqrt() - 4.0).abs() < 0.2,
            "{m} {var}"
        );
    }
}
