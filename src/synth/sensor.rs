//! Sensor and image processor of the holdout imaging ([`super::imaging`]):
//! Bayer RGGB colour filter array, shot and read noise on the raw values,
//! bilinear demosaicing and 4:2:0 chroma subsampling before JPEG.
//!
//! The standard renderer adds signal-dependent Gaussian noise to each of
//! the three channels of every pixel and encodes JPEG without chroma
//! subsampling. A real colour camera measures one colour per photosite,
//! interpolates the other two (colour fringes along sharp edges), and its
//! JPEGs store the chroma at half resolution. Written here because the named
//! crates have neither a CFA model nor a demosaicer, and `image`'s JPEG
//! encoder writes 4:4:4 only.

use crate::rng::Rng;
use image::RgbImage;

/// Colour of the RGGB filter at (column, row): 0 = red (even row, even
/// column), 1 = green (the two mixed sites), 2 = blue (odd row, odd column).
#[inline]
pub fn bayer_channel(c: usize, r: usize) -> usize {
    match (r % 2, c % 2) {
        (0, 0) => 0,
        (1, 1) => 2,
        _ => 1,
    }
}

/// The raw mosaic of an interleaved RGB image: each photosite keeps the
/// channel of its filter.
pub fn mosaic_rggb(rgb: &[f32], w: usize, h: usize) -> Vec<f32> {
    let mut raw = vec![0.0f32; w * h];
    for r in 0..h {
        for c in 0..w {
            raw[r * w + c] = rgb[3 * (r * w + c) + bayer_channel(c, r)];
        }
    }
    raw
}

/// Photon shot noise plus read noise on raw values in [0, 1] (1 = full
/// well), then a 12-bit converter. A value v collects `v x full_well_e`
/// electrons with Poisson variance equal to their number; read noise adds
/// `read_noise_e^2`. The Poisson count is drawn as a Gaussian of the same
/// mean and variance (exact enough above ~10 electrons, i.e. everywhere but
/// the deepest shadows, where read noise dominates). Values saturate at 0
/// and 1. `full_well_e = 0` leaves the signal noise-free (only the ADC).
pub fn add_sensor_noise(raw: &mut [f32], full_well_e: f64, read_noise_e: f64, rng: &mut Rng) {
    let fw = full_well_e as f32;
    let rd2 = (read_noise_e * read_noise_e) as f32;
    for v in raw.iter_mut() {
        let mut x = *v;
        if fw > 0.0 {
            let e = x.max(0.0) * fw;
            let sd = (e + rd2).sqrt();
            x = (e + sd * rng.normal_fast()) / fw;
        }
        *v = ((x.clamp(0.0, 1.0) * 4095.0).round()) / 4095.0;
    }
}

/// Bilinear demosaicing of an RGGB mosaic (the textbook method: each
/// missing colour is the mean of the nearest 2 or 4 photosites of that
/// colour). Borders are mirrored about the edge photosite (index -1 -> 1),
/// which keeps the filter pattern, so a flat colour is returned exactly
/// (the means are formed pairwise: (a + a) + (a + a) is exact in floating
/// point). Needs w, h >= 2.
pub fn demosaic_bilinear(raw: &[f32], w: usize, h: usize) -> Vec<f32> {
    let mir = |i: i64, n: usize| -> usize {
        let n = n as i64;
        let j = if i < 0 {
            -i
        } else if i >= n {
            2 * (n - 1) - i
        } else {
            i
        };
        j as usize
    };
    let at = |c: i64, r: i64| raw[mir(r, h) * w + mir(c, w)];
    let mut out = vec![0.0f32; 3 * w * h];
    for r in 0..h {
        for c in 0..w {
            let (ci, ri) = (c as i64, r as i64);
            let v = raw[r * w + c];
            let cross =
                ((at(ci - 1, ri) + at(ci + 1, ri)) + (at(ci, ri - 1) + at(ci, ri + 1))) * 0.25;
            let diag = ((at(ci - 1, ri - 1) + at(ci + 1, ri + 1))
                + (at(ci + 1, ri - 1) + at(ci - 1, ri + 1)))
                * 0.25;
            let horiz = (at(ci - 1, ri) + at(ci + 1, ri)) * 0.5;
            let vert = (at(ci, ri - 1) + at(ci, ri + 1)) * 0.5;
            let rgb = match (r % 2, c % 2) {
                (0, 0) => [v, cross, diag],
                (1, 1) => [diag, cross, v],
                (0, _) => [horiz, v, vert],
                _ => [vert, v, horiz],
            };
            out[3 * (r * w + c)..3 * (r * w + c) + 3].copy_from_slice(&rgb);
        }
    }
    out
}

/// 4:2:0 chroma subsampling as a JPEG codec does it, on an 8-bit image:
/// RGB -> YCbCr (JFIF, BT.601 full range), Cb and Cr averaged over 2 x 2
/// blocks (co-sited between the pixels), back to full size by libjpeg's
/// "fancy" upsampling (triangle filter: weights 3/4 and 1/4 per axis towards
/// the nearer and the farther chroma sample, edges replicated), then RGB.
/// Followed by `image`'s (4:4:4) JPEG round trip, this reproduces the chroma
/// loss of a 4:2:0 JPEG; the remaining difference from a true 4:2:0 encoder
/// is that the chroma DCT quantisation acts on the full-size planes.
pub fn chroma_subsample_420(img: &RgbImage) -> RgbImage {
    let (w, h) = (img.width() as usize, img.height() as usize);
    let (cw, ch) = (w.div_ceil(2), h.div_ceil(2));
    let px = img.as_raw();
    let mut y = vec![0.0f32; w * h];
    let mut cb = vec![0.0f32; cw * ch];
    let mut cr = vec![0.0f32; cw * ch];
    let mut cnt = vec![0.0f32; cw * ch];
    for r in 0..h {
        for c in 0..w {
            let p = &px[3 * (r * w + c)..3 * (r * w + c) + 3];
            let (rr, gg, bb) = (p[0] as f32, p[1] as f32, p[2] as f32);
            y[r * w + c] = 0.299 * rr + 0.587 * gg + 0.114 * bb;
            let k = (r / 2) * cw + c / 2;
            cb[k] += -0.168_736 * rr - 0.331_264 * gg + 0.5 * bb;
            cr[k] += 0.5 * rr - 0.418_688 * gg - 0.081_312 * bb;
            cnt[k] += 1.0;
        }
    }
    for k in 0..cw * ch {
        cb[k] /= cnt[k];
        cr[k] /= cnt[k];
    }
    let sample = |plane: &[f32], i: i64, j: i64| -> f32 {
        let i = i.clamp(0, cw as i64 - 1) as usize;
        let j = j.clamp(0, ch as i64 - 1) as usize;
        plane[j * cw + i]
    };
    let mut out = RgbImage::new(w as u32, h as u32);
    let o = out.as_mut();
    for r in 0..h {
        let j = (r / 2) as i64;
        let jn = if r % 2 == 0 { j - 1 } else { j + 1 };
        for c in 0..w {
            let i = (c / 2) as i64;
            let inb = if c % 2 == 0 { i - 1 } else { i + 1 };
            let up = |pl: &[f32]| {
                0.5625 * sample(pl, i, j)
                    + 0.1875 * sample(pl, inb, j)
                    + 0.1875 * sample(pl, i, jn)
                    + 0.0625 * sample(pl, inb, jn)
            };
            let (yy, b, rr) = (y[r * w + c], up(&cb), up(&cr));
            let rgb = [
                yy + 1.402 * rr,
                yy - 0.344_136 * b - 0.714_136 * rr,
                yy + 1.772 * b,
            ];
            for k in 0..3 {
                o[3 * (r * w + c) + k] = (rgb[k].clamp(0.0, 255.0) + 0.5) as u8;
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pattern_and_noise_statistics() {
        assert_eq!(
            [
                bayer_channel(0, 0),
                bayer_channel(1, 0),
                bayer_channel(0, 1),
                bayer_channel(1, 1)
            ],
            [0, 1, 1, 2]
        );
        // shot + read noise: variance (v FW + read^2) / FW^2
        let (fw, rd, v) = (5000.0, 8.0, 0.3f32);
        let mut raw = vec![v; 200_000];
        add_sensor_noise(&mut raw, fw, rd, &mut Rng::new(3));
        let n = raw.len() as f64;
        let m = raw.iter().map(|&x| x as f64).sum::<f64>() / n;
        let var = raw.iter().map(|&x| (x as f64 - m).powi(2)).sum::<f64>() / n;
        let want = (v as f64 * fw + rd * rd) / (fw * fw);
        assert!((m - v as f64).abs() < 1e-4, "{m}");
        assert!((var / want - 1.0).abs() < 0.03, "{var} vs {want}");
    }

    #[test]
    fn chroma_subsampling_keeps_flat_colours_and_luma_edges() {
        let mut img = RgbImage::from_pixel(10, 8, image::Rgb([120, 90, 40]));
        let flat = chroma_subsample_420(&img);
        for (a, b) in flat.as_raw().iter().zip(img.as_raw()) {
            assert!((*a as i32 - *b as i32).abs() <= 1);
        }
        // a grey step keeps its luma; a colour step bleeds into chroma
        for r in 0..8 {
            for c in 5..10 {
                img.put_pixel(c, r, image::Rgb([30, 160, 150]));
            }
        }
        let s = chroma_subsample_420(&img);
        let p4 = s.get_pixel(4, 3).0;
        assert!(p4 != [120, 90, 40], "chroma must bleed across the edge");
    }
}
