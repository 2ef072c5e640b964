//! Standard error of each sub-pixel edge point (step 6c of the robust chain).
//!
//! **Per point.** The edge is the peak of the central difference
//! `D_k = S_{k+1} - S_{k-1}` of the smoothed photo `S` along the grid axis
//! nearest to the normal, refined by a parabola through `ln D` at
//! `k - 1, k, k + 1` (`edge_peak::grid_edge`):
//! `delta = (l_- - l_+) / (2 (l_- - 2 l_0 + l_+))`. For a blurred step `D` is
//! close to a Gaussian of width `sigma_D`, so `l_- - 2 l_0 + l_+ = -1 /
//! sigma_D^2`; to first order in the noise `n` of `S` the numerator is
//! `(n(D_-) - n(D_+)) / D_0` and `n(D_-) - n(D_+) = -(S_{k+2} - 2 S_k +
//! S_{k-2})_noise`. Hence (linear error propagation, e.g. Taylor 1997,
//! *An Introduction to Error Analysis*, Eq. 3.47)
//!
//! `se_axis = sigma_D^2 SD(Delta2_2 S) / (2 D_0)`,                (1)
//!
//! with `Delta2_2 S = S_{k+2} - 2 S_k + S_{k-2}`, the step-2 second
//! difference whose standard deviation `SD` is measured on the smoothed
//! photo itself, in the rubber and on the board away from the edge (robust,
//! MAD). All three factors are measured: `D_0` is the local contrast (for a
//! step `C` blurred to `sigma_D`, `D_0 = 2 C / (sqrt(2 pi) sigma_D)`, so (1)
//! is `sqrt(2 pi) sigma_D^3 SD / (4 C)`: the error grows with the cube of the
//! blur width and falls with the contrast-to-noise ratio `C / SD`, as the
//! Cramér-Rao bound of a blurred step does, Kakarala & Hero 1992); measuring
//! `SD` on `S` instead of the raw pixel noise takes in the smoothing,
//! correlated (JPEG, demosaicing) noise and board texture at the scale the
//! estimator sees. A scan along the grid axis at cosine `c` to the normal
//! gives the normal error `c se_axis`. `sigma_D^2` and `D_0` are running
//! medians over [`SE_MEDIAN_HALF`] neighbours on each side (the per-point
//! fit is noisy).
//!
//! **Sample count along the edge.** Each point's error is white noise
//! filtered along the edge by the photo smoothing (`s` px) and then by the
//! offset smoothing (`sigma_o` vertices of 1 px): a Gaussian-filtered white
//! noise keeps the share `s / sqrt(s^2 + sigma_o^2)` of its variance (the
//! ratio of `int g^2` of the two Gaussians), so the final point has
//! `se = se_raw sqrt(s / sqrt(s^2 + sigma_o^2))`, and its errors are
//! correlated over `sqrt(s^2 + sigma_o^2)`. An integral along the edge (an
//! area) has the variance `sum se_k^2 ell ds_k` with `ell = 2 sqrt(pi)
//! sqrt(s^2 + sigma_o^2)` (the integral of the Gaussian autocorrelation):
//! [`ContourOutput::edge_se_corr_px`](crate::photo::ContourOutput).
//!
//! What it does not hold: errors that do not average out along the edge
//! (a tone curve, a systematic shading slope, a bias of the model) and the
//! shape of a bridged particle gap (bridged points take the standard error
//! of their measured neighbours). The benchmarks print how often the
//! stated 95 % interval covers the true error.

use super::closed_polyline::bridge_unmeasured_scalar;
use crate::photo::GrayF32;

/// Half-width of the running medians of `sigma_D^2` and `D_0` along the
/// contour, vertices (as the pass-1 outlier median, `edge.rs`).
pub(super) const SE_MEDIAN_HALF: usize = 7;
/// Distance from the region boundary of the pixels on which the noise of
/// the second difference is measured, px: beyond the reach of a blurred
/// edge (4 sigma of the default 1 px smoothing plus the 2 px difference
/// step).
const FLAT_MARGIN_PX: usize = 6;
/// Sampling step of the noise pixels, px (every 2nd row and column).
const FLAT_STEP_PX: usize = 2;
/// Fewest noise samples per class for a measured noise.
const MIN_FLAT_SAMPLES: usize = 50;
/// Two-sided 95 % quantile of the normal law (Φ⁻¹(0.975)).
pub const Z95: f64 = 1.959964;

/// Robust standard deviation of the step-2 second difference of `s`
/// (`[along rows (horizontal scan), along columns (vertical scan)]`), over
/// pixels at least [`FLAT_MARGIN_PX`] inside one class of `region` (rubber
/// or board) and below the row `top_row`: the pooled RMS of the two
/// classes' MAD-based values. `None` with too few samples.
pub(super) fn second_difference_sd(s: &GrayF32, region: &[bool], top_row: f64) -> Option<[f64; 2]> {
    let (w, h) = (s.width() as usize, s.height() as usize);
    let v = s.as_raw();
    let m = FLAT_MARGIN_PX;
    if w <= 2 * m + 1 || h <= 2 * m + 1 {
        return None;
    }
    let r0 = ((top_row.max(0.0) as usize) + m).max(m);
    // [class][axis] samples.
    let mut acc: [[Vec<f64>; 2]; 2] = Default::default();
    for r in (r0..h - m).step_by(FLAT_STEP_PX) {
        for c in (m..w - m).step_by(FLAT_STEP_PX) {
            let i = r * w + c;
            let cls = region[i];
            let same = region[i - m] == cls
                && region[i + m] == cls
                && region[i - m * w] == cls
                && region[i + m * w] == cls;
            if !same {
                continue;
            }
            let k = cls as usize;
            let hx = v[i + 2] as f64 - 2.0 * v[i] as f64 + v[i - 2] as f64;
            let vy = v[i + 2 * w] as f64 - 2.0 * v[i] as f64 + v[i - 2 * w] as f64;
            acc[k][0].push(hx.abs());
            acc[k][1].push(vy.abs());
        }
    }
    let mut out = [0.0; 2];
    for (axis, o) in out.iter_mut().enumerate() {
        let mut var = 0.0;
        for class in acc.iter_mut() {
            let a = &mut class[axis];
            if a.len() < MIN_FLAT_SAMPLES {
                return None;
            }
            let mid = a.len() / 2;
            a.select_nth_unstable_by(mid, |x, y| x.total_cmp(y));
            var += (crate::photo::MAD_TO_SD * a[mid]).powi(2);
        }
        *o = (0.5 * var).sqrt();
    }
    Some(out)
}

/// `(D_0, sigma_D^2, c)` of the grid profile at `p` along the grid axis
/// nearest to the normal `n` (the quantities of Eq. (1)); `None` without a
/// usable peak.
fn grid_peak_shape(img: &GrayF32, p: [f64; 2], n: [f64; 2]) -> Option<(f64, f64, f64)> {
    let (w, h) = (img.width() as i64, img.height() as i64);
    let s = img.as_raw();
    let vertical = n[1].abs() >= n[0].abs();
    let (line, pos, len, sign, c) = if vertical {
        (
            p[0].round() as i64,
            p[1].round() as i64,
            h,
            n[1].signum(),
            n[1].abs(),
        )
    } else {
        (
            p[1].round() as i64,
            p[0].round() as i64,
            w,
            n[0].signum(),
            n[0].abs(),
        )
    };
    let lim = if vertical { w } else { h };
    if line < 0 || line >= lim || pos - 3 < 0 || pos + 3 >= len {
        return None;
    }
    let at = |k: i64| -> f64 {
        if vertical {
            s[(k * w + line) as usize] as f64
        } else {
            s[(line * w + k) as usize] as f64
        }
    };
    let d = |k: i64| sign * (at(k + 1) - at(k - 1));
    let (ym, y0, yp) = (d(pos - 1), d(pos), d(pos + 1));
    if y0 <= 0.0 || ym <= 0.0 || yp <= 0.0 {
        return None;
    }
    let den = ym.ln() - 2.0 * y0.ln() + yp.ln();
    if den >= 0.0 {
        return None;
    }
    Some((y0, -1.0 / den, c))
}

/// Running median over `half` neighbours on each side of the finite values
/// of a closed sequence (NaN where no finite value is near).
fn running_median(v: &[f64], half: usize) -> Vec<f64> {
    let n = v.len();
    let mut buf = Vec::with_capacity(2 * half + 1);
    (0..n)
        .map(|i| {
            buf.clear();
            for j in 0..=2 * half {
                let x = v[((i + j) as i64 - half as i64).rem_euclid(n as i64) as usize];
                if x.is_finite() {
                    buf.push(x);
                }
            }
            if buf.is_empty() {
                return f64::NAN;
            }
            let mid = buf.len() / 2;
            buf.select_nth_unstable_by(mid, |a, b| a.total_cmp(b));
            buf[mid]
        })
        .collect()
}

/// Eq. (1) at each refined point `pts[i]` (normal `normals[i]`) on the
/// smoothed image `img` whose second-difference noise is `sd`; `smoothing`
/// = `(s, sigma_o)`; returns the standard error of the final (offset-
/// smoothed) point, px. Points not `measured` take their neighbours'
/// value (bridged).
pub(super) fn edge_point_se(
    img: &GrayF32,
    pts: &[[f64; 2]],
    normals: &[[f64; 2]],
    measured: &[bool],
    sd: [f64; 2],
    (s, sigma_o): (f64, f64),
) -> Vec<f64> {
    let n = pts.len();
    let mut d0 = vec![f64::NAN; n];
    let mut var_d = vec![f64::NAN; n];
    let mut cosine = vec![1.0; n];
    let mut axis = vec![0usize; n];
    for i in 0..n {
        axis[i] = (normals[i][1].abs() >= normals[i][0].abs()) as usize;
        if !measured[i] {
            continue;
        }
        if let Some((a, b, c)) = grid_peak_shape(img, pts[i], normals[i]) {
            d0[i] = a;
            var_d[i] = b;
            cosine[i] = c;
        }
    }
    let d0 = running_median(&d0, SE_MEDIAN_HALF);
    let var_d = running_median(&var_d, SE_MEDIAN_HALF);
    let keep = (s / (s * s + sigma_o * sigma_o).sqrt()).sqrt();
    let mut se: Vec<f64> = (0..n)
        .map(|i| {
            let v = cosine[i] * var_d[i] * sd[axis[i]] / (2.0 * d0[i]) * keep;
            if measured[i] && v.is_finite() && v > 0.0 {
                v
            } else {
                f64::NAN
            }
        })
        .collect();
    bridge_unmeasured_scalar(&mut se);
    se
}

/// Correlation length of the point errors along the edge for an integral
/// (`ell` of the module documentation), px.
pub(super) fn correlation_length_px(s: f64, sigma_o: f64) -> f64 {
    2.0 * std::f64::consts::PI.sqrt() * (s * s + sigma_o * sigma_o).sqrt()
}
