//! Step 4 of the robust chain: the top surface row, level or tilted.

use super::no_block;
use super::normal_cdf::phi;
use crate::photo::region::{column_span, to_gray_image};
use crate::photo::{ContourError, GrayF32};
use image::GrayImage;

/// Share of the central columns that the region must cover for a row to be
/// inside the block: the first row above the seed below it brackets the top.
const TOP_MIN_COVER: f64 = 0.5;
/// Half-width of the search for the brightening peak around the bracketing
/// row, rows: the bracket lies within the blur of the edge (a few px).
const TOP_SEARCH_ROWS: i64 = 6;
/// How far above the top edge a glue -> mount edge is looked for, rows: a
/// glue layer thicker than this does not pull the top's peak.
const GLUE_SEARCH_ROWS: i64 = 14;
/// A darkening edge above counts as the glue's upper edge when it is at
/// least this fraction of the top edge's brightening.
const GLUE_MIN_RELATIVE_STEP: f64 = 0.2;
/// Column bands of the tilt detection.
const TILT_BANDS: usize = 8;
/// Share of the region's columns left out at each end by the tilt
/// detection (the rounded corners).
const TILT_END_FRACTION: f64 = 0.1;
/// Fewest bands with a top for a tilt fit.
const TILT_MIN_BANDS: usize = 4;
/// A band whose residual exceeds this many median residuals (and
/// [`TILT_OUTLIER_MIN_PX`]) is dropped once.
const TILT_OUTLIER_MEDIANS: f64 = 3.0;
/// Smallest residual of a dropped band, px.
const TILT_OUTLIER_MIN_PX: f64 = 0.5;
/// The top is placed on the sheared image when the tilt moves it by at
/// least this much over half the block, px (below, the level detection is
/// as good).
const TILT_MIN_SHIFT_PX: f64 = 0.25;

/// Least-squares fit (Levenberg-Marquardt) of a row profile `prof` over the
/// rows `lo..=hi` by two blurred steps, mount level `M` above `e2`, glue level
/// `G` between `e2` and `e1`, rubber level `R` below `e1`:
/// `P(r) = M + (G - M) Phi((r - e2)/s) + (R - G) Phi((r - e1)/s)`.
/// Returns `e1` (the rubber/glue boundary), or `None` if the fit does not
/// settle on a plausible solution.
fn fit_two_edges(prof: &[f64], lo: usize, hi: usize, e1: f64, e2: f64) -> Option<f64> {
    let rows: Vec<usize> = (lo..=hi).collect();
    if rows.len() < 8 {
        return None;
    }
    let at = |r: f64| prof[(r.round().max(lo as f64).min(hi as f64)) as usize];
    let g0 = (e2.ceil() as usize..=e1.floor() as usize)
        .map(|r| prof[r.clamp(lo, hi)])
        .fold(f64::NEG_INFINITY, f64::max);
    let mut x = [at(e2 - 4.0), g0, at(e1 + 5.0), e1, e2, 1.0];
    let model = |x: &[f64; 6], r: f64| {
        x[0] + (x[1] - x[0]) * phi((r - x[4]) / x[5]) + (x[2] - x[1]) * phi((r - x[3]) / x[5])
    };
    let cost = |x: &[f64; 6]| {
        rows.iter()
            .map(|&r| (prof[r] - model(x, r as f64)).powi(2))
            .sum::<f64>()
    };
    let mut c = cost(&x);
    let mut lambda = 1e-2;
    for _ in 0..60 {
        let mut jtj = nalgebra::SMatrix::<f64, 6, 6>::zeros();
        let mut jtr = nalgebra::SVector::<f64, 6>::zeros();
        for &r in &rows {
            let res = prof[r] - model(&x, r as f64);
            let mut j = nalgebra::SVector::<f64, 6>::zeros();
            for k in 0..6 {
                let h = 1e-6 * x[k].abs().max(1e-3);
                let mut xp = x;
                xp[k] += h;
                j[k] = (model(&xp, r as f64) - model(&x, r as f64)) / h;
            }
            jtj += j * j.transpose();
            jtr += j * res;
        }
        let mut improved = false;
        for _ in 0..8 {
            let mut a = jtj;
            for k in 0..6 {
                a[(k, k)] *= 1.0 + lambda;
                a[(k, k)] += 1e-12;
            }
            let Some(dx) = a.lu().solve(&jtr) else { break };
            let mut xn = x;
            for k in 0..6 {
                xn[k] += dx[k];
            }
            xn[5] = xn[5].clamp(0.2, 6.0);
            let cn = cost(&xn);
            if cn < c {
                let done = (c - cn) < 1e-14 * (1.0 + c);
                x = xn;
                c = cn;
                lambda = (lambda * 0.3).max(1e-9);
                improved = !done;
                break;
            }
            lambda *= 10.0;
        }
        if !improved {
            break;
        }
    }
    let ok = x[4] < x[3] && (x[3] - e1).abs() < 3.0 && x[5] < 5.0 && x[1] > x[2];
    ok.then_some(x[3])
}

/// Top surface row (step 4) in the coordinates of `gray`/`mask`: `seed` is
/// a point inside the block. The row profile is the mean of `gray` over the
/// central half of the region's columns (averaging over hundreds of columns
/// removes the noise, so `gray` need not be smoothed). The top is bracketed
/// where the region covers less than half of those columns, then placed at
/// the maximum of the upward brightening `P(r-1) - P(r+1)` with a parabolic
/// fit. When a thin bright layer (glue) lies above, its upper edge is within
/// a few blur widths and pulls that maximum down; then the rubber/glue edge
/// is taken from a least-squares fit of two blurred steps (rubber -> glue
/// -> mount) to the profile, which removes that bias. Returns `None` if the
/// region has no columns.
pub fn detect_top_surface(gray: &GrayF32, mask: &GrayImage, seed: (u32, u32)) -> Option<f64> {
    let (c0, c1) = mask_columns(mask)?;
    let span = c1 - c0;
    let (a, b) = (c0 + span / 4, c1 - span / 4);
    if b <= a {
        return None;
    }
    top_in_columns(gray, mask, seed.1, [a, b], 0.0, 0.0)
}

/// First and last column of a mask's foreground.
fn mask_columns(mask: &GrayImage) -> Option<(u32, u32)> {
    let (w, h) = mask.dimensions();
    let m = mask.as_raw();
    let (mut c0, mut c1) = (u32::MAX, 0u32);
    for r in 0..h {
        for c in 0..w {
            if m[(r * w + c) as usize] > 0 {
                c0 = c0.min(c);
                c1 = c1.max(c);
            }
        }
    }
    (c0 <= c1).then_some((c0, c1))
}

/// [`detect_top_surface`] over the columns `cols = [a, b]`, on rows sheared
/// by `shear` about column `cc`: the profile at row `r` is the mean of
/// `gray(r + shear (c - cc), c)` (linear along the column), so a top line of
/// that slope becomes level; `seed_row` is in the sheared rows. With
/// `shear = 0` it is the plain row profile.
pub(super) fn top_in_columns(
    gray: &GrayF32,
    mask: &GrayImage,
    seed_row: u32,
    cols: [u32; 2],
    shear: f64,
    cc: f64,
) -> Option<f64> {
    let (w, h) = mask.dimensions();
    let m = mask.as_raw();
    let [a, b] = cols;
    if b <= a || b >= w {
        return None;
    }
    let ncols = (b - a + 1) as f64;
    let s = gray.as_raw();
    let at = |r: u32, c: u32| -> f64 {
        if shear == 0.0 {
            return s[(r * w + c) as usize] as f64;
        }
        let y = (r as f64 + shear * (c as f64 - cc)).clamp(0.0, (h - 1) as f64);
        let y0 = y.floor() as u32;
        let y1 = (y0 + 1).min(h - 1);
        let f = y - y0 as f64;
        (1.0 - f) * s[(y0 * w + c) as usize] as f64 + f * s[(y1 * w + c) as usize] as f64
    };
    let inside = |r: u32, c: u32| -> bool {
        let y = (r as f64 + shear * (c as f64 - cc)).round();
        y >= 0.0 && y < h as f64 && m[(y as u32 * w + c) as usize] > 0
    };
    let profile: Vec<f64> = (0..h)
        .map(|r| (a..=b).map(|c| at(r, c)).sum::<f64>() / ncols)
        .collect();
    let cover = |r: u32| -> f64 { (a..=b).filter(|&c| inside(r, c)).count() as f64 / ncols };
    let mut r1 = 0i64;
    let mut r = seed_row.min(h - 1) as i64;
    while r >= 0 {
        if cover(r as u32) < TOP_MIN_COVER {
            r1 = r;
            break;
        }
        r -= 1;
    }
    let hi_lim = h as i64 - 2;
    let lo = (r1 - TOP_SEARCH_ROWS).max(1);
    let hi = (r1 + TOP_SEARCH_ROWS).min(hi_lim);
    if hi < lo {
        return Some(r1 as f64 + 0.5);
    }
    let dd = |r: i64| profile[(r - 1) as usize] - profile[(r + 1) as usize];
    let mut best = lo;
    for r in lo..=hi {
        if dd(r) > dd(best) {
            best = r;
        }
    }
    if dd(best) <= 0.0 {
        return Some(r1 as f64 + 0.5);
    }
    let mut t = best as f64;
    if best > 1 && best < hi_lim {
        let (ym, y0, yp) = (dd(best - 1), dd(best), dd(best + 1));
        let den = ym - 2.0 * y0 + yp;
        if den < 0.0 {
            t += (0.5 * (ym - yp) / den).clamp(-0.5, 0.5);
        }
    }
    // A darkening-upward edge (glue -> mount) close above?
    let up_lo = (best - GLUE_SEARCH_ROWS).max(1);
    let mut e2 = None;
    for r in up_lo..best {
        if dd(r) < 0.0 && e2.map(|q: i64| dd(r) < dd(q)).unwrap_or(true) {
            e2 = Some(r);
        }
    }
    if let Some(q) = e2 {
        if -dd(q) > GLUE_MIN_RELATIVE_STEP * dd(best) {
            let lo = (q - 6).max(0) as usize;
            let hi = ((best + 7).min(h as i64 - 1)) as usize;
            if let Some(e1) = fit_two_edges(&profile, lo, hi, t, q as f64) {
                return Some(e1);
            }
        }
    }
    Some(t)
}

/// Tilt of the top surface (step 4, for a camera that is not level with the
/// rig, e.g. the after photo of a remounted block): the central 80 % of the
/// region's columns are split into 8 bands, [`detect_top_surface`] runs on
/// each band, and a line `row = t + s (col - col_c)` is fitted to the band
/// rows by least squares, once refitted without the worst band if it is off
/// by more than 3 times the median residual and 0.5 px. Returns
/// `(col_c, s)`, `col_c` the middle of the region's columns; `None` if fewer
/// than 4 bands give a top.
pub fn detect_top_tilt(gray: &GrayF32, mask: &GrayImage, seed: (u32, u32)) -> Option<(f64, f64)> {
    let (c0, c1) = mask_columns(mask)?;
    if c0 >= c1 {
        return None;
    }
    let span = (c1 - c0) as f64;
    let cc = 0.5 * (c0 + c1) as f64;
    let bands = TILT_BANDS;
    let (a0, a1) = (
        c0 as f64 + TILT_END_FRACTION * span,
        c1 as f64 - TILT_END_FRACTION * span,
    );
    let bw = (a1 - a0) / bands as f64;
    let mut pts = Vec::new();
    for k in 0..bands {
        // The central half of each band (as detect_top_surface takes the
        // central half of the block).
        let (b0, b1) = (
            (a0 + (k as f64 + 0.25) * bw).round() as u32,
            (a0 + (k as f64 + 0.75) * bw).round() as u32,
        );
        if b1 <= b0 + 2 {
            continue;
        }
        if let Some(t) = top_in_columns(gray, mask, seed.1, [b0, b1], 0.0, 0.0) {
            pts.push([0.5 * (b0 + b1) as f64 - cc, t]);
        }
    }
    let fit = |p: &[[f64; 2]]| -> Option<(f64, f64)> {
        let n = p.len() as f64;
        let (sx, sy) = p.iter().fold((0.0, 0.0), |a, q| (a.0 + q[0], a.1 + q[1]));
        let (mx, my) = (sx / n, sy / n);
        let (mut sxx, mut sxy) = (0.0, 0.0);
        for q in p {
            sxx += (q[0] - mx) * (q[0] - mx);
            sxy += (q[0] - mx) * (q[1] - my);
        }
        (sxx > 0.0).then(|| (my - sxy / sxx * mx, sxy / sxx))
    };
    if pts.len() < TILT_MIN_BANDS {
        return None;
    }
    let (t, sl) = fit(&pts)?;
    let res: Vec<f64> = pts.iter().map(|q| (q[1] - t - sl * q[0]).abs()).collect();
    let mut sorted = res.clone();
    sorted.sort_by(|a, b| a.partial_cmp(b).unwrap_or(std::cmp::Ordering::Equal));
    let med = sorted[sorted.len() / 2];
    let (worst, wv) = res
        .iter()
        .enumerate()
        .fold((0, 0.0), |a, (i, &v)| if v > a.1 { (i, v) } else { a });
    if wv > TILT_OUTLIER_MEDIANS * med && wv > TILT_OUTLIER_MIN_PX && pts.len() > TILT_MIN_BANDS {
        pts.remove(worst);
        let (_, sl2) = fit(&pts)?;
        return Some((cc, sl2));
    }
    Some((cc, sl))
}

/// The top surface line of the block in ROI px: `row(col) = row + slope (col
/// - col)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct TopLine {
    /// Row at the column `col`.
    pub row: f64,
    /// Rows per column (0 = level).
    pub slope: f64,
    /// Column about which the line is given.
    pub col: f64,
}

impl TopLine {
    /// Row of the line at column `c`.
    pub fn at(&self, c: f64) -> f64 {
        self.row + self.slope * (c - self.col)
    }

    /// The given row (level) or the detected line (step 4). A tilted top (a
    /// camera not level with the rig) is found per column band; if it moves
    /// by [`TILT_MIN_SHIFT_PX`] or more over the block, the top is placed on
    /// the sheared image (the top edge made level).
    pub fn find(
        given_row: Option<f64>,
        gray: &GrayF32,
        region: &[bool],
        seed: (u32, u32),
    ) -> Result<TopLine, ContourError> {
        let (rw, rh) = gray.dimensions();
        let (rwu, rhu) = (rw as usize, rh as usize);
        if let Some(t) = given_row {
            return Ok(TopLine {
                row: t,
                slope: 0.0,
                col: seed.0 as f64,
            });
        }
        let region_img = to_gray_image(region, rw, rh);
        let no_top = || no_block("the top surface could not be found above the seed");
        let tilt = detect_top_tilt(gray, &region_img, seed);
        let (cc, sl) = tilt.unwrap_or((seed.0 as f64, 0.0));
        let (c_lo, c_hi) = column_span(region, rwu);
        let half = 0.5 * c_hi.saturating_sub(c_lo) as f64;
        if (sl * half).abs() >= TILT_MIN_SHIFT_PX {
            let sr =
                (seed.1 as f64 - sl * (seed.0 as f64 - cc)).clamp(0.0, (rhu - 1) as f64) as u32;
            let q = (c_hi - c_lo) as u32 / 4;
            let cols = [c_lo as u32 + q, c_hi as u32 - q];
            let t = top_in_columns(gray, &region_img, sr, cols, sl, cc).ok_or_else(no_top)?;
            Ok(TopLine {
                row: t,
                slope: sl,
                col: cc,
            })
        } else {
            Ok(TopLine {
                row: detect_top_surface(gray, &region_img, seed).ok_or_else(no_top)?,
                slope: 0.0,
                col: cc,
            })
        }
    }

    /// Remove the region's rows above the line (from one row above it).
    pub fn cut_above(&self, region: &mut [bool], w: usize, h: usize) {
        for c in 0..w {
            let cut = ((self.at(c as f64).floor() - 1.0).max(0.0) as usize).min(h);
            for r in 0..cut {
                region[r * w + c] = false;
            }
        }
    }
}
