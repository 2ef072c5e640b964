//! Chroma cue for the block edge where a shadow on the board is as dark as
//! the rubber (robust chain, steps 3b and 6b; not in the paper).
//!
//! A shadow multiplies the board's colour by a factor: the board keeps its
//! chromaticity (the direction of its RGB vector) while it gets as dark as
//! the rubber, so right at a shadowed contact edge the luma has no step but
//! the colour direction does. Black, carbon-filled rubber is close to
//! neutral; the board of a friction rig is not (the paper's own background
//! removal relies on its "minimal blue contribution", Section 2.5.1). Nothing
//! here assumes a particular colour: both are measured in the photo.
//!
//! - **Axis** ([`chroma_axis`]): with the rubber colour `R` (median RGB over
//!   the block's interior) and the board's colour direction `B` (median unit
//!   RGB vector of the background beside and below the block), the feature
//!   is the projection `f = c . u` on the unit vector `u` orthogonal to `R`
//!   in the plane of `R` and `B`. It is zero on the rubber whatever its
//!   brightness (sheen, grain and lighting scale `R`), positive on the board,
//!   and *linear* in the colour, so an edge pixel with rubber coverage `k`
//!   has `f = (1 - k) S f_B`: under a shadow `S` the feature still has a
//!   blurred step at the edge (followed by the shadow's slow ramp), and the
//!   gradient-peak placement of step 6 applies to it unchanged.
//! - **Classification** ([`ChromaCue::board_like`]): the ratio
//!   `rho = f / (r + g + b)` (of the smoothed images) does not depend on the
//!   shadow or the lighting at all; a pixel is board-like where `rho` is
//!   above the mid-level between the rubber's and the board's median ratio.
//! - **Usable** only when the two ratios differ by more than
//!   `CHROMA_MIN_SNR` times the ratio's noise, measured on the block interior
//!   by differences of pixels 4 px apart (beyond the smoothing's correlation
//!   length; texture and noise both count). A neutral (grey) board therefore
//!   switches the cue off and the chain stays with the luma.

use super::MAD_TO_SD;
use super::{gaussian, GrayF32};
use image::RgbImage;

/// Minimal separation of the rubber and board chroma ratios, in units of the
/// ratio's noise, for the chroma cue to be used.
pub const CHROMA_MIN_SNR: f64 = 8.0;

/// Norm below which a colour counts as black (RGB in [0, 1]): no direction.
const MIN_COLOUR_NORM: f64 = 1e-6;
/// Norm of the board direction's part orthogonal to the rubber's below which
/// the two directions coincide (no chroma contrast).
const MIN_ORTHOGONAL_NORM: f64 = 1e-4;
/// Distance of the pixel pairs of the noise estimate, px: beyond the
/// smoothing's correlation length.
const NOISE_PAIR_GAP_PX: usize = 4;
/// Floor of the ratio noise in the separation, against division by zero.
const MIN_RATIO_NOISE: f64 = 1e-12;
/// Fewest block rows below the top, px, for the samples to be taken.
const MIN_BLOCK_HEIGHT_PX: f64 = 8.0;
/// Start of the middle half of the block's rows and columns (rubber
/// samples), and the board's sample rows below the top, as a fraction of
/// the block height: clear of the glue and the mount.
const INNER_FROM_FRAC: f64 = 0.25;
/// End of the middle half of the block's rows (rubber samples), as a
/// fraction of the block height.
const INNER_TO_FRAC: f64 = 0.75;
/// Sampling step of the rubber pixels, px (rows and columns).
const RUBBER_SAMPLE_STEP: usize = 2;
/// Sampling step of the board pixels, px (rows and columns).
const BOARD_SAMPLE_STEP: usize = 3;
/// Fewest rubber, board and board-direction samples for the medians.
const MIN_SAMPLES: usize = 50;
/// Norm (RGB in [0, 1]) below which a board pixel is too dark to give a
/// colour direction.
const MIN_BOARD_PIXEL_NORM: f64 = 0.02;
/// Smoothed channel sum below which the chroma ratio is set to 0 (black).
const MIN_CHANNEL_SUM: f32 = 1e-3;

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn norm(a: [f64; 3]) -> f64 {
    dot(a, a).sqrt()
}

/// Unit vector orthogonal to the rubber colour `rubber`, in the plane of
/// `rubber` and `board`, on the board's side: `f = c . u` is 0 for any
/// multiple of `rubber` and positive for any multiple of `board`. `None` if a
/// colour is black or the two directions coincide (no chroma contrast).
pub fn chroma_axis(rubber: [f64; 3], board: [f64; 3]) -> Option<[f64; 3]> {
    let (nr, nb) = (norm(rubber), norm(board));
    if nr < MIN_COLOUR_NORM || nb < MIN_COLOUR_NORM {
        return None;
    }
    let r = [rubber[0] / nr, rubber[1] / nr, rubber[2] / nr];
    let b = [board[0] / nb, board[1] / nb, board[2] / nb];
    let d = dot(b, r);
    let p = [b[0] - d * r[0], b[1] - d * r[1], b[2] - d * r[2]];
    let np = norm(p);
    (np > MIN_ORTHOGONAL_NORM).then(|| [p[0] / np, p[1] / np, p[2] / np])
}

/// Median of a sample (upper median, by selection); NaN when empty.
fn median(v: &mut [f64]) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    let k = v.len() / 2;
    *v.select_nth_unstable_by(k, |a, b| {
        a.partial_cmp(b).unwrap_or(std::cmp::Ordering::Equal)
    })
    .1
}

/// Robust noise of `img` over the positions `at` (flat indices):
/// `MAD_TO_SD` x the median absolute difference of pixels
/// `NOISE_PAIR_GAP_PX` apart in a row, / sqrt(2).
fn local_noise(img: &GrayF32, at: &[usize]) -> f64 {
    let w = img.width() as usize;
    let v = img.as_raw();
    let mut d: Vec<f64> = at
        .iter()
        .filter(|&&i| i % w + NOISE_PAIR_GAP_PX < w)
        .map(|&i| (v[i] as f64 - v[i + NOISE_PAIR_GAP_PX] as f64).abs())
        .collect();
    MAD_TO_SD * median(&mut d) / std::f64::consts::SQRT_2
}

/// The chroma cue of one photo's region of interest (see the module
/// documentation). Images are in the ROI's pixel coordinates.
#[derive(Debug, Clone)]
pub struct ChromaCue {
    /// Projection axis `u` (RGB, unit).
    pub axis: [f64; 3],
    /// Median rubber colour (RGB in [0, 1]).
    pub rubber_rgb: [f64; 3],
    /// Median board colour direction (unit RGB).
    pub board_dir: [f64; 3],
    /// `c . u` smoothed by the edge sigma.
    pub feature: GrayF32,
    /// `(c . u) / (r + g + b)` of the smoothed images.
    pub ratio: GrayF32,
    /// Median ratio on the rubber and on the board.
    pub ratio_rubber: f64,
    pub ratio_board: f64,
    /// Noise of the ratio and of the feature on the rubber interior.
    pub ratio_noise: f64,
    pub feature_noise: f64,
    /// Noise of the (smoothed) luma on the rubber interior.
    pub luma_noise: f64,
}

impl ChromaCue {
    /// Separation of rubber and board ratio in noise units.
    pub fn snr(&self) -> f64 {
        (self.ratio_board - self.ratio_rubber) / self.ratio_noise.max(MIN_RATIO_NOISE)
    }

    /// Is the cue strong enough to be used (`CHROMA_MIN_SNR`)?
    pub fn usable(&self) -> bool {
        self.snr() > CHROMA_MIN_SNR
    }

    /// Is ROI pixel `i` (flat index) closer in chroma to the board than to
    /// the rubber?
    #[inline]
    pub fn board_like(&self, i: usize) -> bool {
        self.ratio.as_raw()[i] as f64 > 0.5 * (self.ratio_rubber + self.ratio_board)
    }
}

/// Estimate the chroma cue on the ROI `[x0, y0, w, h]` of `img`: `region` is
/// the block region in ROI coordinates (true = block), `top` its top-surface
/// row, `luma_smooth` the smoothed ROI luma, `sigma` the edge smoothing.
/// Rubber samples: region pixels in the middle half of the block's rows and
/// columns (every 2nd row and column); board samples: non-region pixels more
/// than a quarter of the block height below the top (beside and below the
/// block, clear of the glue and the mount; every 3rd row and column). `None` if either sample is too small or the colours have the
/// same direction.
pub fn chroma_cue(
    img: &RgbImage,
    roi: [u32; 4],
    region: &[bool],
    top: f64,
    luma_smooth: &GrayF32,
    sigma: f32,
) -> Option<ChromaCue> {
    let [x0, y0, w, h] = roi;
    let (wu, hu) = (w as usize, h as usize);
    let (iw, _) = img.dimensions();
    let raw = img.as_raw();
    let px = |i: usize| -> [f64; 3] {
        let (c, r) = (i % wu + x0 as usize, i / wu + y0 as usize);
        let k = 3 * (r * iw as usize + c);
        [
            raw[k] as f64 / 255.0,
            raw[k + 1] as f64 / 255.0,
            raw[k + 2] as f64 / 255.0,
        ]
    };
    let (mut c_lo, mut c_hi, mut r_hi) = (usize::MAX, 0usize, 0usize);
    for (i, &v) in region.iter().enumerate() {
        if v {
            c_lo = c_lo.min(i % wu);
            c_hi = c_hi.max(i % wu);
            r_hi = r_hi.max(i / wu);
        }
    }
    if c_lo >= c_hi || (r_hi as f64) <= top + MIN_BLOCK_HEIGHT_PX {
        return None;
    }
    let hgt = r_hi as f64 - top;
    let span = (c_hi - c_lo) as f64;
    let (ra, rb) = (
        (top + INNER_FROM_FRAC * hgt) as usize,
        (top + INNER_TO_FRAC * hgt) as usize,
    );
    let (ca, cb) = (
        (c_lo as f64 + INNER_FROM_FRAC * span) as usize,
        (c_hi as f64 - INNER_FROM_FRAC * span) as usize,
    );
    let mut rubber_at = Vec::new();
    for r in (ra..=rb.min(hu - 1)).step_by(RUBBER_SAMPLE_STEP) {
        for c in (ca..=cb.min(wu - 1)).step_by(RUBBER_SAMPLE_STEP) {
            let i = r * wu + c;
            if region[i] {
                rubber_at.push(i);
            }
        }
    }
    let mut board_at = Vec::new();
    let rb0 = ((top + INNER_FROM_FRAC * hgt) as usize).min(hu);
    for r in (rb0..hu).step_by(BOARD_SAMPLE_STEP) {
        for c in (0..wu).step_by(BOARD_SAMPLE_STEP) {
            let i = r * wu + c;
            if !region[i] {
                board_at.push(i);
            }
        }
    }
    if rubber_at.len() < MIN_SAMPLES || board_at.len() < MIN_SAMPLES {
        return None;
    }
    let mut rubber_rgb = [0.0; 3];
    for (k, v) in rubber_rgb.iter_mut().enumerate() {
        let mut s: Vec<f64> = rubber_at.iter().map(|&i| px(i)[k]).collect();
        *v = median(&mut s);
    }
    let dirs: Vec<[f64; 3]> = board_at
        .iter()
        .map(|&i| px(i))
        .filter(|c| norm(*c) > MIN_BOARD_PIXEL_NORM)
        .map(|c| {
            let n = norm(c);
            [c[0] / n, c[1] / n, c[2] / n]
        })
        .collect();
    if dirs.len() < MIN_SAMPLES {
        return None;
    }
    let mut board_dir = [0.0; 3];
    for (k, v) in board_dir.iter_mut().enumerate() {
        let mut s: Vec<f64> = dirs.iter().map(|d| d[k]).collect();
        *v = median(&mut s);
    }
    let axis = chroma_axis(rubber_rgb, board_dir)?;
    let mut f = GrayF32::new(w, h);
    let mut s = GrayF32::new(w, h);
    {
        let (fv, sv) = (f.as_mut(), s.as_mut());
        let u = [axis[0] as f32, axis[1] as f32, axis[2] as f32];
        for r in 0..hu {
            let base = 3 * ((r + y0 as usize) * iw as usize + x0 as usize);
            for c in 0..wu {
                let q = &raw[base + 3 * c..base + 3 * c + 3];
                let (a, b, d) = (
                    q[0] as f32 / 255.0,
                    q[1] as f32 / 255.0,
                    q[2] as f32 / 255.0,
                );
                fv[r * wu + c] = a * u[0] + b * u[1] + d * u[2];
                sv[r * wu + c] = a + b + d;
            }
        }
    }
    let feature = gaussian(&f, sigma);
    let s = gaussian(&s, sigma);
    let ratio = GrayF32::from_raw(
        w,
        h,
        feature
            .as_raw()
            .iter()
            .zip(s.as_raw())
            .map(|(&a, &b)| if b > MIN_CHANNEL_SUM { a / b } else { 0.0 })
            .collect(),
    )
    .expect("size matches");
    let rv = ratio.as_raw();
    let mut sr: Vec<f64> = rubber_at.iter().map(|&i| rv[i] as f64).collect();
    let mut sb: Vec<f64> = board_at.iter().map(|&i| rv[i] as f64).collect();
    let ratio_rubber = median(&mut sr);
    let ratio_board = median(&mut sb);
    Some(ChromaCue {
        axis,
        rubber_rgb,
        board_dir,
        ratio_noise: local_noise(&ratio, &rubber_at),
        feature_noise: local_noise(&feature, &rubber_at),
        luma_noise: local_noise(luma_smooth, &rubber_at),
        feature,
        ratio,
        ratio_rubber,
        ratio_board,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::photo::{gray_of, refine_edges};

    /// A horizontal edge at row `edge`: neutral dark rubber above, a yellow
    /// board below under a shadow `S(t) = 1 - 0.736 exp(-t / 40)` (t px below
    /// the edge) that makes the board's luma equal to the rubber's at the
    /// edge; exact area coverage per row, Gaussian blur 0.8 px, noise of
    /// 1 grey level (sd), 8-bit.
    fn shadowed_edge(edge: f64) -> RgbImage {
        let (w, h) = (80u32, 70u32);
        let rubber = [0.12f32, 0.12, 0.115];
        let board = [0.56f32, 0.45, 0.20];
        let mut ch: Vec<GrayF32> = (0..3).map(|_| GrayF32::new(w, h)).collect();
        for r in 0..h {
            let k = (edge - (r as f64 - 0.5)).clamp(0.0, 1.0) as f32;
            let t = (r as f64 - edge).max(0.0);
            let sh = (1.0 - 0.736 * (-t / 40.0).exp()) as f32;
            for c in 0..w {
                let tex = 1.0 + 0.03 * ((c as f32 * 0.31).sin() * (r as f32 * 0.43).cos());
                for (i, im) in ch.iter_mut().enumerate() {
                    let v = k * rubber[i] + (1.0 - k) * board[i] * sh * tex;
                    im.put_pixel(c, r, image::Luma([v]));
                }
            }
        }
        let ch: Vec<GrayF32> = ch.iter().map(|c| gaussian(c, 0.8)).collect();
        let mut state: u64 = 0x2545F4914F6CDD1D;
        let mut uni = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        RgbImage::from_fn(w, h, |c, r| {
            let mut px = [0u8; 3];
            for (k, v) in px.iter_mut().enumerate() {
                let n = (uni() + uni() + uni() + uni() - 2.0) * 3f64.sqrt() / 255.0;
                let x = ch[k].get_pixel(c, r)[0] as f64 + n;
                *v = (x.clamp(0.0, 1.0) * 255.0).round() as u8;
            }
            image::Rgb(px)
        })
    }

    #[test]
    fn edge_under_a_multiplicative_shadow_is_found_on_the_chroma_feature() {
        let edge = 40.3;
        let img = shadowed_edge(edge);
        let (w, h) = img.dimensions();
        let luma = gaussian(&gray_of(&img), 1.0);
        // Hardly a luma step at the edge: the means 1-3 px either side differ
        // by less than 4 grey levels (85 without the shadow), while the
        // chroma feature steps clearly.
        let mean_rows = |g: &GrayF32, r0: u32, r1: u32| {
            let mut s = 0.0;
            for r in r0..r1 {
                for c in 0..w {
                    s += g.get_pixel(c, r)[0] as f64;
                }
            }
            s / ((r1 - r0) * w) as f64
        };
        let dl = mean_rows(&luma, 41, 44) - mean_rows(&luma, 37, 40);
        assert!(dl.abs() < 4.0 / 255.0, "luma step {dl}");
        // Region: the rows above a (deliberately wrong) threshold row 44.
        let region: Vec<bool> = (0..w * h).map(|i| i / w < 44).collect();
        let cue = chroma_cue(&img, [0, 0, w, h], &region, 0.0, &luma, 1.0).unwrap();
        assert!(cue.usable(), "snr {}", cue.snr());
        assert!(cue.ratio_rubber.abs() < 0.02 && cue.ratio_board > 0.15);
        let df = mean_rows(&cue.feature, 41, 44) - mean_rows(&cue.feature, 37, 40);
        assert!(
            df > 20.0 * cue.feature_noise,
            "{df} vs {}",
            cue.feature_noise
        );
        // Board-like classification puts the boundary within a pixel of the edge.
        for c in [10usize, 40, 70] {
            let first = (0..h as usize)
                .find(|&r| cue.board_like(r * w as usize + c))
                .unwrap();
            assert!((first as f64 - edge).abs() < 1.0, "col {c}: {first}");
        }
        // Sub-pixel placement on the feature from a base line 1.7 px off:
        // on average within 0.25 px of the true edge, every point within
        // 0.35 px (the shadow ramp displaces the gradient peak outwards by
        // about sigma^2 S'/S = 0.12 px here, sigma = 1.3 px the blur after
        // smoothing; noise and texture add the rest).
        let base: Vec<[f64; 2]> = (5..75).map(|c| [c as f64, edge + 1.7]).collect();
        let (pts, measured) = refine_edges(&cue.feature, &base, 5.0, 1.5, 1.2, &|_, _| false);
        let inner = 15..base.len() - 15;
        let mut mean = 0.0;
        for i in inner.clone() {
            assert!(measured[i]);
            assert!((pts[i][1] - edge).abs() < 0.35, "{i}: {}", pts[i][1]);
            mean += (pts[i][1] - edge) / inner.len() as f64;
        }
        assert!(mean.abs() < 0.25, "mean error {mean}");
        // The luma profile puts its gradient peak elsewhere: the shadow ramp
        // and the missing step drive it off by more than half a pixel.
        let (lp, lm) = refine_edges(&luma, &base, 5.0, 1.5, 1.2, &|_, _| false);
        let off = inner
            .clone()
            .filter(|&i| lm[i])
            .map(|i| (lp[i][1] - edge).abs())
            .sum::<f64>()
            / inner.len() as f64;
        assert!(off > 0.5, "luma edge off by {off} px on average");
    }

    #[test]
    fn axis_is_orthogonal_to_the_rubber_and_positive_on_the_board() {
        let rubber = [0.125, 0.12, 0.115];
        let board = [0.56, 0.45, 0.20];
        let u = chroma_axis(rubber, board).unwrap();
        assert!((norm(u) - 1.0).abs() < 1e-12);
        assert!(dot(u, rubber).abs() < 1e-12);
        // Any shadow factor keeps the board positive, the rubber at zero.
        for s in [0.25, 0.5, 1.0] {
            let b = [s * board[0], s * board[1], s * board[2]];
            assert!(dot(u, b) > 0.1 * s);
        }
        // Same direction: no axis.
        assert!(chroma_axis(rubber, [0.25, 0.24, 0.23]).is_none());
        assert!(chroma_axis([0.0; 3], board).is_none());
    }
}
