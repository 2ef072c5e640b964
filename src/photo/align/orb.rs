//! ORB keypoints and descriptors (Rublee, Rabaud, Konolige & Bradski 2011,
//! "ORB: an efficient alternative to SIFT or SURF"), as used in Section 2.5.1
//! of Hartung et al. (2021) to align the before/after photos (Fig. 10).
//!
//! What comes from `imageproc` and what is added here, and why:
//! - FAST-9 segment tests and their scores: [`imageproc::corners::corners_fast9`].
//! - Added: the image pyramid (scale factor 1.2 by default, ORB's), the
//!   per-level feature budget, 3x3 non-maximum suppression on the FAST score
//!   and the ranking by the Harris measure. `imageproc::corners::oriented_fast`
//!   works on one scale, keeps clustered FAST responses (no suppression) and
//!   ranks by the FAST score, which ORB replaces by the Harris measure because
//!   FAST responds strongly along edges.
//! - Added: the orientation by the intensity centroid over a *circular* patch
//!   of radius 15 (ORB Sec. 3.2; imageproc's private version uses a square
//!   patch, whose corners bias the angle).
//! - Added: steered BRIEF. `imageproc::binary_descriptors::brief` computes
//!   unrotated BRIEF only (its test pairs are fixed in the image frame), so it
//!   is not rotation invariant, and the after photo is rotated. Here the 256
//!   test pairs are rotated by each keypoint's orientation (ORB Sec. 4.1) and
//!   read from a Gaussian-smoothed image (sigma 2, as ORB smooths before the
//!   tests; [`gaussian_blur`], integer separable, for speed). The pairs are drawn i.i.d. Gaussian (BRIEF's sampling G II,
//!   sigma = 31/5, clipped to the radius-15 disc) from a fixed seed rather
//!   than ORB's learned, decorrelated set; the match tests in this module
//!   measure the resulting rotation invariance.
//! - Added: brute-force Hamming matching on `[u64; 4]` descriptors with
//!   `count_ones` (one popcount per word), mutual cross-check and Lowe's
//!   ratio test. imageproc's matcher is LSH-based and has neither check.

use crate::rng::Rng;
use image::GrayImage;
use std::sync::OnceLock;

/// A 256-bit binary descriptor.
pub type Descriptor = [u64; 4];

/// Patch radius of the orientation and the BRIEF tests (ORB: 31x31 patch).
pub const PATCH_RADIUS: i32 = 15;

/// Radius of the integer Gaussian kernel, in standard deviations.
const BLUR_RADIUS_SIGMAS: f32 = 3.0;
/// Bits of the integer Gaussian kernel's fixed point (weights sum to 2^12).
const KERNEL_SHIFT: u32 = 12;
/// Sum of the integer Gaussian kernel's weights.
const KERNEL_ONE: u32 = 1 << KERNEL_SHIFT;
/// Rounding offset of the fixed-point convolution (half of `KERNEL_ONE`).
const KERNEL_HALF: u32 = KERNEL_ONE / 2;
/// Half-size of the block over which the Harris matrix is summed, px
/// (7x7 block).
const HARRIS_HALF_WINDOW: i64 = 3;
/// Seed of the fixed BRIEF test pattern.
const BRIEF_PATTERN_SEED: u64 = 0x000b_b21e_f256;
/// Standard deviation of the BRIEF test points, px: BRIEF's sampling G II,
/// `S / 5` for the 31 px patch.
const BRIEF_SIGMA_PX: f64 = 31.0 / 5.0;
/// Floor of the uniform deviate of the Box-Muller transform (keeps its
/// logarithm finite).
const MIN_UNIFORM: f64 = 1e-12;
/// Factor on the FAST threshold when a level has too few corners; tuned on
/// the standard benchmark set.
const FAST_THRESHOLD_DECAY: f32 = 0.6;
/// Margin between the BRIEF patch and the level's border, px (room for the
/// rounding of the rotated test points).
const BORDER_MARGIN_PX: u32 = 2;
/// Smallest level interior (inside the borders), px, that is still searched
/// (a smaller level holds hardly a corner).
const MIN_LEVEL_INTERIOR_PX: u32 = 8;
/// FAST corners kept per keypoint of the level's budget, for the ranking by
/// the Harris measure.
const FAST_CANDIDATES_PER_KEYPOINT: usize = 2;

/// ORB detector settings.
#[derive(Debug, Clone, PartialEq)]
pub struct OrbParams {
    /// Total number of keypoints kept over all levels.
    pub n_features: usize,
    /// Number of pyramid levels.
    pub n_levels: usize,
    /// Scale factor between consecutive levels.
    pub scale_factor: f64,
    /// FAST intensity threshold (grey levels) tried first.
    pub fast_threshold: u8,
    /// Lowest FAST threshold tried when a level has too few corners.
    pub min_fast_threshold: u8,
    /// Harris constant `k` in `det(M) - k tr(M)^2`.
    pub harris_k: f32,
    /// Standard deviation (px) of the smoothing applied before the BRIEF tests.
    pub blur_sigma: f32,
}

impl Default for OrbParams {
    fn default() -> Self {
        OrbParams {
            n_features: 1500,
            n_levels: 4,
            scale_factor: 1.2,
            fast_threshold: 20,
            min_fast_threshold: 5,
            harris_k: 0.04,
            blur_sigma: 2.0,
        }
    }
}

/// An oriented keypoint.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Keypoint {
    /// Position `(column, row)` in the frame of the image given to [`detect`].
    pub pos: [f64; 2],
    /// Pyramid level it was found on.
    pub level: usize,
    /// Scale of that level relative to the input image (>= 1).
    pub level_scale: f64,
    /// Orientation (radians, pixel frame: from the column towards the row axis).
    pub angle: f64,
    /// Harris response.
    pub response: f32,
}

/// Matcher settings.
#[derive(Debug, Clone, PartialEq)]
pub struct MatchParams {
    /// Lowe's ratio test: best distance must be below `ratio` x second best.
    pub ratio: f64,
    /// Largest accepted Hamming distance (of 256 bits).
    pub max_distance: u32,
    /// Keep only mutual best matches.
    pub cross_check: bool,
}

impl Default for MatchParams {
    fn default() -> Self {
        MatchParams {
            ratio: 0.85,
            max_distance: 80,
            cross_check: true,
        }
    }
}

/// A putative match: indices into the two keypoint lists and the distance.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Match {
    pub a: usize,
    pub b: usize,
    pub distance: u32,
}

/// Bilinear resize; destination pixel centre `i` samples the source at
/// `(i + 0.5) * w_src / w_dst - 0.5`.
pub fn resize_bilinear(img: &GrayImage, w: u32, h: u32) -> GrayImage {
    let (sw, sh) = img.dimensions();
    let sx = sw as f64 / w as f64;
    let sy = sh as f64 / h as f64;
    let src = img.as_raw();
    let mut out = vec![0u8; (w * h) as usize];
    let xs: Vec<(usize, usize, f32)> = (0..w)
        .map(|i| {
            let x = ((i as f64 + 0.5) * sx - 0.5).clamp(0.0, sw as f64 - 1.0);
            let x0 = x.floor() as usize;
            let x1 = (x0 + 1).min(sw as usize - 1);
            (x0, x1, (x - x0 as f64) as f32)
        })
        .collect();
    for j in 0..h as usize {
        let y = ((j as f64 + 0.5) * sy - 0.5).clamp(0.0, sh as f64 - 1.0);
        let y0 = y.floor() as usize;
        let y1 = (y0 + 1).min(sh as usize - 1);
        let fy = (y - y0 as f64) as f32;
        let r0 = &src[y0 * sw as usize..(y0 + 1) * sw as usize];
        let r1 = &src[y1 * sw as usize..(y1 + 1) * sw as usize];
        let row = &mut out[j * w as usize..(j + 1) * w as usize];
        for (o, &(x0, x1, fx)) in row.iter_mut().zip(&xs) {
            let a = r0[x0] as f32 + fx * (r0[x1] as f32 - r0[x0] as f32);
            let b = r1[x0] as f32 + fx * (r1[x1] as f32 - r1[x0] as f32);
            *o = (a + fy * (b - a) + 0.5) as u8;
        }
    }
    GrayImage::from_raw(w, h, out).expect("buffer size")
}

/// Separable Gaussian blur with an integer kernel (weights sum to 2^12,
/// radius `ceil(3 sigma)`, borders clamped). Written here because
/// `imageproc::filter::gaussian_blur_f32` converts through `f32` images and
/// was the slowest step of the detector (4x the rest on a 1 MP level).
pub fn gaussian_blur(img: &GrayImage, sigma: f32) -> GrayImage {
    if sigma <= 0.0 {
        return img.clone();
    }
    let r = (BLUR_RADIUS_SIGMAS * sigma).ceil() as i32;
    let raw: Vec<f64> = (-r..=r)
        .map(|x| (-(x * x) as f64 / (2.0 * (sigma as f64).powi(2))).exp())
        .collect();
    let sum: f64 = raw.iter().sum();
    let mut k: Vec<u32> = raw
        .iter()
        .map(|v| (v / sum * KERNEL_ONE as f64).round() as u32)
        .collect();
    let ks: u32 = k.iter().sum();
    k[r as usize] = (k[r as usize] + KERNEL_ONE).saturating_sub(ks);
    let (w, h) = (img.width() as usize, img.height() as usize);
    let src = img.as_raw();
    let mut tmp = vec![0u8; w * h];
    for y in 0..h {
        let row = &src[y * w..(y + 1) * w];
        let out = &mut tmp[y * w..(y + 1) * w];
        for (x, o) in out.iter_mut().enumerate() {
            let mut acc = KERNEL_HALF;
            if x as i32 >= r && (x as i32) + r < w as i32 {
                let base = x - r as usize;
                for (i, kv) in k.iter().enumerate() {
                    acc += kv * row[base + i] as u32;
                }
            } else {
                for (i, kv) in k.iter().enumerate() {
                    let xx = (x as i32 + i as i32 - r).clamp(0, w as i32 - 1) as usize;
                    acc += kv * row[xx] as u32;
                }
            }
            *o = (acc >> KERNEL_SHIFT).min(255) as u8;
        }
    }
    let mut out = vec![0u8; w * h];
    let mut acc = vec![0u32; w];
    for y in 0..h {
        acc.iter_mut().for_each(|a| *a = KERNEL_HALF);
        for (i, kv) in k.iter().enumerate() {
            let yy = (y as i32 + i as i32 - r).clamp(0, h as i32 - 1) as usize;
            let row = &tmp[yy * w..(yy + 1) * w];
            for (a, &v) in acc.iter_mut().zip(row) {
                *a += kv * v as u32;
            }
        }
        for (o, a) in out[y * w..(y + 1) * w].iter_mut().zip(&acc) {
            *o = (a >> KERNEL_SHIFT).min(255) as u8;
        }
    }
    GrayImage::from_raw(w as u32, h as u32, out).expect("buffer size")
}

/// Harris measure `det(M) - k tr(M)^2` with `M` summed over a 7x7 block of
/// Sobel gradients (ORB ranks FAST corners by it).
fn harris(img: &GrayImage, x: u32, y: u32, k: f32) -> f32 {
    let w = img.width() as usize;
    let p = img.as_raw();
    let (cx, cy) = (x as i64, y as i64);
    let (mut a, mut b, mut c) = (0f32, 0f32, 0f32);
    for yy in cy - HARRIS_HALF_WINDOW..=cy + HARRIS_HALF_WINDOW {
        for xx in cx - HARRIS_HALF_WINDOW..=cx + HARRIS_HALF_WINDOW {
            let at = |dx: i64, dy: i64| p[((yy + dy) as usize) * w + (xx + dx) as usize] as f32;
            let ix = (at(1, -1) + 2.0 * at(1, 0) + at(1, 1))
                - (at(-1, -1) + 2.0 * at(-1, 0) + at(-1, 1));
            let iy = (at(-1, 1) + 2.0 * at(0, 1) + at(1, 1))
                - (at(-1, -1) + 2.0 * at(0, -1) + at(1, -1));
            a += ix * ix;
            b += iy * iy;
            c += ix * iy;
        }
    }
    a * b - c * c - k * (a + b) * (a + b)
}

/// Half-widths of the circular patch, per row offset `-R..=R`, made
/// symmetric under exchanging rows and columns (as in ORB's reference
/// implementation), so the disc does not bias the angle towards one axis.
fn umax() -> &'static [i32] {
    static U: OnceLock<Vec<i32>> = OnceLock::new();
    U.get_or_init(|| {
        let r = PATCH_RADIUS as usize;
        let rf = PATCH_RADIUS as f64;
        let mut u = vec![0i32; r + 1];
        let vmax = (rf * std::f64::consts::SQRT_2 / 2.0 + 1.0).floor() as usize;
        let vmin = (rf * std::f64::consts::SQRT_2 / 2.0).ceil() as usize;
        for (v, uv) in u.iter_mut().enumerate().take(vmax.min(r) + 1) {
            *uv = (rf * rf - (v * v) as f64).sqrt().round() as i32;
        }
        let mut v0 = 0usize;
        let mut v = r;
        while v >= vmin {
            while u[v0] == u[v0 + 1] {
                v0 += 1;
            }
            u[v] = v0 as i32;
            v0 += 1;
            v -= 1;
        }
        (-PATCH_RADIUS..=PATCH_RADIUS)
            .map(|dy| u[dy.unsigned_abs() as usize])
            .collect()
    })
}

/// Orientation by the intensity centroid (ORB Sec. 3.2):
/// `m_pq = sum x^p y^q I(x, y)` over the disc, `theta = atan2(m01, m10)`.
fn centroid_angle(img: &GrayImage, x: u32, y: u32) -> f64 {
    let w = img.width() as usize;
    let p = img.as_raw();
    let (mut m10, mut m01) = (0i64, 0i64);
    for (k, &half) in umax().iter().enumerate() {
        let dy = k as i32 - PATCH_RADIUS;
        let row = (y as i32 + dy) as usize * w;
        let mut s = 0i64;
        for dx in -half..=half {
            let v = p[row + (x as i32 + dx) as usize] as i64;
            m10 += dx as i64 * v;
            s += v;
        }
        m01 += dy as i64 * s;
    }
    (m01 as f64).atan2(m10 as f64)
}

/// The 256 BRIEF test pairs `(x1, y1, x2, y2)` in the canonical patch frame.
fn pattern() -> &'static [[f32; 4]; 256] {
    static P: OnceLock<[[f32; 4]; 256]> = OnceLock::new();
    P.get_or_init(|| {
        let mut rng = Rng::from_state(BRIEF_PATTERN_SEED);
        let sigma = BRIEF_SIGMA_PX;
        let lim = (PATCH_RADIUS - 1) as f64;
        let mut point = || loop {
            let u1 = rng.uniform().max(MIN_UNIFORM);
            let u2 = rng.uniform();
            let r = (-2.0 * u1.ln()).sqrt() * sigma;
            let (s, c) = (std::f64::consts::TAU * u2).sin_cos();
            let (x, y) = (r * c, r * s);
            if x * x + y * y <= lim * lim {
                return [x as f32, y as f32];
            }
        };
        let mut out = [[0f32; 4]; 256];
        for o in out.iter_mut() {
            let a = point();
            let b = point();
            *o = [a[0], a[1], b[0], b[1]];
        }
        out
    })
}

/// Steered BRIEF (ORB Sec. 4.1) of the keypoint at integer `(x, y)` with
/// orientation `angle` on the smoothed level image.
fn steered_brief(smooth: &GrayImage, x: u32, y: u32, angle: f64) -> Descriptor {
    let w = smooth.width() as i32;
    let p = smooth.as_raw();
    let (s, c) = angle.sin_cos();
    let (s, c) = (s as f32, c as f32);
    let at = |u: f32, v: f32| -> u8 {
        let du = (c * u - s * v).round() as i32;
        let dv = (s * u + c * v).round() as i32;
        p[((y as i32 + dv) * w + x as i32 + du) as usize]
    };
    let mut d = [0u64; 4];
    for (i, t) in pattern().iter().enumerate() {
        if at(t[0], t[1]) < at(t[2], t[3]) {
            d[i / 64] |= 1u64 << (i % 64);
        }
    }
    d
}

/// FAST-9 corners with 3x3 non-maximum suppression on the FAST score, at
/// least `border` px from the edge. Lowers the threshold (down to
/// `min_threshold`) until `want` corners survive or the floor is reached.
fn fast_nms(
    img: &GrayImage,
    threshold: u8,
    min_threshold: u8,
    want: usize,
    border: u32,
) -> Vec<(u32, u32, u8)> {
    let (w, h) = img.dimensions();
    let mut t = threshold.max(1);
    loop {
        let raw = imageproc::corners::corners_fast9(img, t);
        let mut score = vec![0u8; (w * h) as usize];
        for c in &raw {
            score[(c.y * w + c.x) as usize] = c.score.clamp(1.0, 255.0) as u8;
        }
        let mut kept = Vec::new();
        for c in &raw {
            let (x, y) = (c.x, c.y);
            if x < border || y < border || x + border >= w || y + border >= h {
                continue;
            }
            let s = score[(y * w + x) as usize];
            let mut is_max = true;
            'n: for dy in -1i32..=1 {
                for dx in -1i32..=1 {
                    if dx == 0 && dy == 0 {
                        continue;
                    }
                    let o = score[((y as i32 + dy) as u32 * w + (x as i32 + dx) as u32) as usize];
                    // Ties: the earlier pixel in raster order wins.
                    let earlier = dy < 0 || (dy == 0 && dx < 0);
                    if o > s || (o == s && earlier) {
                        is_max = false;
                        break 'n;
                    }
                }
            }
            if is_max {
                kept.push((x, y, s));
            }
        }
        if kept.len() >= want || t <= min_threshold {
            return kept;
        }
        t = ((t as f32 * FAST_THRESHOLD_DECAY) as u8).max(min_threshold);
    }
}

/// Detect oriented FAST keypoints on an image pyramid and compute their
/// steered BRIEF descriptors. `allow(pos)` filters keypoints by their
/// position in the input frame (e.g. to exclude the block).
pub fn detect(
    img: &GrayImage,
    params: &OrbParams,
    allow: &dyn Fn([f64; 2]) -> bool,
) -> (Vec<Keypoint>, Vec<Descriptor>) {
    let (w0, h0) = img.dimensions();
    let border = PATCH_RADIUS as u32 + BORDER_MARGIN_PX;
    let nl = params.n_levels.max(1);
    let f = 1.0 / params.scale_factor;
    // ORB's per-level budget: geometric in the level's linear size.
    let norm: f64 = (0..nl).map(|l| f.powi(l as i32)).sum();
    let mut kps = Vec::new();
    let mut descs = Vec::new();
    for l in 0..nl {
        let s = params.scale_factor.powi(l as i32);
        let (w, h) = (
            (w0 as f64 / s).round() as u32,
            (h0 as f64 / s).round() as u32,
        );
        if w <= 2 * border + MIN_LEVEL_INTERIOR_PX || h <= 2 * border + MIN_LEVEL_INTERIOR_PX {
            break;
        }
        let level = if l == 0 {
            img.clone()
        } else {
            resize_bilinear(img, w, h)
        };
        let (sx, sy) = (w0 as f64 / w as f64, h0 as f64 / h as f64);
        let budget = ((params.n_features as f64 * f.powi(l as i32) / norm).round() as usize).max(1);
        let to_input = |x: u32, y: u32| [(x as f64 + 0.5) * sx - 0.5, (y as f64 + 0.5) * sy - 0.5];
        let corners = fast_nms(
            &level,
            params.fast_threshold,
            params.min_fast_threshold,
            FAST_CANDIDATES_PER_KEYPOINT * budget,
            border,
        );
        let mut ranked: Vec<(f32, u32, u32)> = corners
            .into_iter()
            .filter(|&(x, y, _)| allow(to_input(x, y)))
            .map(|(x, y, _)| (harris(&level, x, y, params.harris_k), x, y))
            .collect();
        ranked.sort_by(|a, b| b.0.total_cmp(&a.0));
        ranked.truncate(budget);
        let smooth = gaussian_blur(&level, params.blur_sigma);
        for (r, x, y) in ranked {
            let angle = centroid_angle(&level, x, y);
            descs.push(steered_brief(&smooth, x, y, angle));
            kps.push(Keypoint {
                pos: to_input(x, y),
                level: l,
                level_scale: s,
                angle,
                response: r,
            });
        }
    }
    (kps, descs)
}

/// Hamming distance of two descriptors (popcount per 64-bit word).
#[inline]
pub fn hamming(a: &Descriptor, b: &Descriptor) -> u32 {
    (a[0] ^ b[0]).count_ones()
        + (a[1] ^ b[1]).count_ones()
        + (a[2] ^ b[2]).count_ones()
        + (a[3] ^ b[3]).count_ones()
}

/// Brute-force matching of `a` against `b`: nearest neighbour by Hamming
/// distance, with Lowe's ratio test, a distance cap and (optionally) a mutual
/// cross-check ("matching descriptors from the first image in the second one
/// and vice-versa", Section 2.5.1).
pub fn match_descriptors(a: &[Descriptor], b: &[Descriptor], params: &MatchParams) -> Vec<Match> {
    let mut col_best = vec![(u32::MAX, usize::MAX); b.len()];
    let mut row = Vec::with_capacity(a.len());
    for (i, da) in a.iter().enumerate() {
        let (mut b1, mut b2, mut j1) = (u32::MAX, u32::MAX, usize::MAX);
        for (j, db) in b.iter().enumerate() {
            let d = hamming(da, db);
            if d < b1 {
                b2 = b1;
                b1 = d;
                j1 = j;
            } else if d < b2 {
                b2 = d;
            }
            if d < col_best[j].0 {
                col_best[j] = (d, i);
            }
        }
        row.push((j1, b1, b2));
    }
    let mut out = Vec::new();
    for (i, &(j, d1, d2)) in row.iter().enumerate() {
        if j == usize::MAX || d1 > params.max_distance {
            continue;
        }
        if d2 != u32::MAX && d1 as f64 >= params.ratio * d2 as f64 {
            continue;
        }
        if params.cross_check && col_best[j].1 != i {
            continue;
        }
        out.push(Match {
            a: i,
            b: j,
            distance: d1,
        });
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn blur_keeps_constants_and_mean() {
        let c = GrayImage::from_pixel(30, 20, image::Luma([77]));
        assert!(gaussian_blur(&c, 2.0).pixels().all(|p| p[0] == 77));
        // A centred impulse spreads with unit mass (up to rounding).
        let mut d = GrayImage::new(41, 41);
        d.put_pixel(20, 20, image::Luma([255]));
        let b = gaussian_blur(&d, 1.0);
        let mass: u32 = b.pixels().map(|p| p[0] as u32).sum();
        assert!((mass as i32 - 255).abs() <= 12, "{mass}");
        assert_eq!(b.get_pixel(19, 20), b.get_pixel(21, 20));
    }

    #[test]
    fn hamming_counts_bits() {
        let a = [0u64, u64::MAX, 0b1011, 0];
        let b = [1u64, u64::MAX, 0, 1 << 63];
        // Word by word: 1 + 0 + 3 + 1 differing bits.
        assert_eq!(hamming(&a, &b), 5);
    }

    #[test]
    fn centroid_angle_points_to_bright_side() {
        // Bright half-plane to the lower right (row down): angle ~ +45 degrees.
        let img = GrayImage::from_fn(41, 41, |x, y| {
            image::Luma([if x + y > 40 { 200 } else { 20 }])
        });
        let a = centroid_angle(&img, 20, 20).to_degrees();
        assert!((a - 45.0).abs() < 1.0, "angle {a}");
    }
}
