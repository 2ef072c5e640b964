//! Sub-pixel refinement of the RANSAC transform.
//!
//! ORB keypoints sit on integer pixels of downsampled pyramid levels, so the
//! RANSAC fit is only as good as a fraction of a working-level pixel (several
//! full-resolution pixels for an 8-megapixel photo). Section 2.5.1 needs the
//! two contours in one frame to ~0.01 mm, i.e. well below a pixel, so each
//! RANSAC inlier is refined by Lucas-Kanade patch alignment (Lucas & Kanade
//! 1981) on the full-resolution images, coarse to fine (the detector's
//! working resolution, then full resolution), and the transform is refitted by least squares on
//! the refined correspondences with residual-based outlier rejection.
//!
//! Per patch around a before point `c` (integer pixel of the level), with the
//! current transform `q = A c + t` and patch offsets `u`, the model is
//!   `I_after(q + d + A u) ≈ alpha T(u) + beta`,   `T(u) = I_before(c + u)`,
//! solved by Gauss-Newton for the shift `d` with the gain `alpha` and offset
//! `beta` as linear unknowns (so uneven or changed lighting does not bias
//! the shift). The warped patch is sampled bicubically and its gradient is
//! taken by central differences on the sampled grid, mapped to `d` by
//! `A^{-T}` (forward-additive Lucas-Kanade).

use super::ransac::{fit, Model};
use super::transform::{from_level, to_level, Affine2};
use super::warp::sample_bicubic;
use crate::photo::MAD_TO_SD;
use image::GrayImage;

/// Pivot below which the 4x4 normal matrix counts as singular.
const MIN_PIVOT: f64 = 1e-12;
/// Norm of a Gauss-Newton shift update (px of the level) below which a
/// patch has converged.
const SHIFT_TOL_PX: f64 = 1e-4;
/// Floor of the cross-correlation's denominator, against a flat patch.
const MIN_NCC_DENOMINATOR: f64 = 1e-12;
/// Most rounds of residual-based rejection and refit.
const MAX_REJECTION_ROUNDS: usize = 4;
/// Floor of the rejection limit, px: residuals below it are always kept
/// (noise-free data would otherwise reject good points).
const MIN_REJECTION_LIMIT_PX: f64 = 0.1;
/// Correspondences beyond the minimal sample that the robust fit must keep.
const MIN_KEPT_EXTRA: usize = 2;
/// Converged patches beyond the minimal sample that a level needs for its
/// fit.
const MIN_CONVERGED_EXTRA: usize = 4;

/// Refinement settings.
#[derive(Debug, Clone, PartialEq)]
pub struct RefineParams {
    /// Switch the refinement off (the RANSAC transform is returned).
    pub enabled: bool,
    /// Patch half-size (px of the level): the patch is `(2r+1)^2`.
    pub patch_radius: i32,
    /// Gauss-Newton iterations per patch and level.
    pub iterations: usize,
    /// Minimum normalised cross-correlation of an accepted patch.
    pub min_ncc: f64,
    /// Largest accepted correction per level (px of the level).
    pub max_shift: f64,
    /// Minimum grey-level standard deviation of a usable template.
    pub min_contrast: f64,
    /// Most points refined at full resolution (evenly subsampled if there are more).
    pub max_points: usize,
    /// Most points refined on the coarse level.
    pub max_points_coarse: usize,
    /// Outlier rejection: residual above the median + `k` x 1.4826 x MAD
    /// (and above `MIN_REJECTION_LIMIT_PX`).
    pub outlier_k: f64,
}

impl Default for RefineParams {
    fn default() -> Self {
        RefineParams {
            enabled: true,
            patch_radius: 10,
            iterations: 8,
            min_ncc: 0.8,
            max_shift: 4.0,
            min_contrast: 3.0,
            max_points: 250,
            max_points_coarse: 150,
            outlier_k: 3.0,
        }
    }
}

/// Result of [`refine`].
#[derive(Debug, Clone)]
pub struct Refined {
    /// Refined before -> after transform (full resolution).
    pub transform: Affine2,
    /// Correspondences kept in the final fit.
    pub used: usize,
    /// RMS residual of the kept correspondences (full-resolution px).
    pub rms: f64,
    /// The kept correspondences (before, after), full resolution.
    pub pairs: Vec<([f64; 2], [f64; 2])>,
    /// Every converged patch of the last level, before the outlier
    /// rejection of the transform fit (for a fit with another model, e.g.
    /// [`super::lens::fit_radial`], whose residuals differ).
    pub candidates: Vec<([f64; 2], [f64; 2])>,
}

/// Solve the 4x4 symmetric system `N x = b` by Gaussian elimination with
/// partial pivoting; `None` when singular.
#[allow(clippy::needless_range_loop)] // index notation mirrors the elimination
fn solve4(mut n: [[f64; 4]; 4], mut b: [f64; 4]) -> Option<[f64; 4]> {
    for k in 0..4 {
        let p = (k..4).max_by(|&i, &j| n[i][k].abs().total_cmp(&n[j][k].abs()))?;
        if n[p][k].abs() < MIN_PIVOT {
            return None;
        }
        n.swap(k, p);
        b.swap(k, p);
        for i in k + 1..4 {
            let f = n[i][k] / n[k][k];
            for j in k..4 {
                n[i][j] -= f * n[k][j];
            }
            b[i] -= f * b[k];
        }
    }
    let mut x = [0.0; 4];
    for k in (0..4).rev() {
        let s: f64 = (k + 1..4).map(|j| n[k][j] * x[j]).sum();
        x[k] = (b[k] - s) / n[k][k];
    }
    Some(x)
}

/// Refine one patch on one level. Returns the refined after point (level
/// coordinates) for the before pixel `c`.
#[allow(clippy::needless_range_loop)] // normal equations in index notation
fn refine_patch(
    before: &GrayImage,
    after: &GrayImage,
    t: &Affine2,
    c: [i32; 2],
    p: &RefineParams,
) -> Option<[f64; 2]> {
    let r = p.patch_radius;
    let (w, h) = before.dimensions();
    if c[0] - r < 0 || c[1] - r < 0 || c[0] + r >= w as i32 || c[1] + r >= h as i32 {
        return None;
    }
    let side = (2 * r + 1) as usize;
    let bw = w as usize;
    let braw = before.as_raw();
    let mut tpl = Vec::with_capacity(side * side);
    for v in -r..=r {
        let row = (c[1] + v) as usize * bw;
        for u in -r..=r {
            tpl.push(braw[row + (c[0] + u) as usize] as f64);
        }
    }
    let n = tpl.len() as f64;
    let mean_t = tpl.iter().sum::<f64>() / n;
    let var_t = tpl.iter().map(|v| (v - mean_t).powi(2)).sum::<f64>() / n;
    if var_t.sqrt() < p.min_contrast {
        return None;
    }
    let a = t.m;
    let q0 = t.apply([c[0] as f64, c[1] as f64]);
    // A^{-T} maps gradients w.r.t. the patch offset u to gradients w.r.t. d.
    let det = a[0][0] * a[1][1] - a[0][1] * a[1][0];
    let ait = [
        [a[1][1] / det, -a[1][0] / det],
        [-a[0][1] / det, a[0][0] / det],
    ];
    let ext = side + 2;
    let mut wv = vec![0f64; ext * ext];
    let mut d = [0.0f64; 2];
    for _ in 0..p.iterations {
        // Sample the warped after patch on the grid extended by one pixel.
        for (jj, v) in (-r - 1..=r + 1).enumerate() {
            for (ii, u) in (-r - 1..=r + 1).enumerate() {
                let x = q0[0] + d[0] + a[0][0] * u as f64 + a[0][1] * v as f64;
                let y = q0[1] + d[1] + a[1][0] * u as f64 + a[1][1] * v as f64;
                wv[jj * ext + ii] = sample_bicubic(after, x, y)? as f64;
            }
        }
        let mut nm = [[0.0f64; 4]; 4];
        let mut rhs = [0.0f64; 4];
        for jj in 0..side {
            for ii in 0..side {
                let e = (jj + 1) * ext + ii + 1;
                let gu = 0.5 * (wv[e + 1] - wv[e - 1]);
                let gv = 0.5 * (wv[e + ext] - wv[e - ext]);
                let gx = ait[0][0] * gu + ait[0][1] * gv;
                let gy = ait[1][0] * gu + ait[1][1] * gv;
                let tv = tpl[jj * side + ii] - mean_t;
                // W + g.dd - alpha T - beta = 0  ->  J = [gx, gy, -T, -1], r = W.
                let jrow = [gx, gy, -tv, -1.0];
                let res = wv[e];
                for k in 0..4 {
                    for l in k..4 {
                        nm[k][l] += jrow[k] * jrow[l];
                    }
                    rhs[k] -= jrow[k] * res;
                }
            }
        }
        for k in 0..4 {
            for l in 0..k {
                nm[k][l] = nm[l][k];
            }
        }
        let x = solve4(nm, rhs)?;
        d[0] += x[0];
        d[1] += x[1];
        if d[0].hypot(d[1]) > p.max_shift {
            return None;
        }
        if x[0].hypot(x[1]) < SHIFT_TOL_PX {
            break;
        }
    }
    // Normalised cross-correlation at the final position.
    for (jj, v) in (-r..=r).enumerate() {
        for (ii, u) in (-r..=r).enumerate() {
            let x = q0[0] + d[0] + a[0][0] * u as f64 + a[0][1] * v as f64;
            let y = q0[1] + d[1] + a[1][0] * u as f64 + a[1][1] * v as f64;
            wv[jj * side + ii] = sample_bicubic(after, x, y)? as f64;
        }
    }
    let wslice = &wv[..side * side];
    let mean_w = wslice.iter().sum::<f64>() / n;
    let (mut sxy, mut syy) = (0.0, 0.0);
    for (tv, wv) in tpl.iter().zip(wslice) {
        sxy += (tv - mean_t) * (wv - mean_w);
        syy += (wv - mean_w).powi(2);
    }
    let ncc = sxy / (var_t * n * syy).sqrt().max(MIN_NCC_DENOMINATOR);
    if ncc < p.min_ncc {
        return None;
    }
    Some([q0[0] + d[0], q0[1] + d[1]])
}

/// Least-squares fit with iterative rejection of residual outliers.
fn robust_fit(
    model: Model,
    pairs: &[([f64; 2], [f64; 2])],
    k: f64,
) -> Option<(Affine2, Vec<usize>, f64)> {
    let mut keep: Vec<usize> = (0..pairs.len()).collect();
    for _ in 0..MAX_REJECTION_ROUNDS {
        let src: Vec<[f64; 2]> = keep.iter().map(|&i| pairs[i].0).collect();
        let dst: Vec<[f64; 2]> = keep.iter().map(|&i| pairs[i].1).collect();
        let t = fit(model, &src, &dst, None)?;
        let res: Vec<f64> = pairs
            .iter()
            .map(|(p, q)| {
                let e = t.apply(*p);
                (e[0] - q[0]).hypot(e[1] - q[1])
            })
            .collect();
        let mut kr: Vec<f64> = keep.iter().map(|&i| res[i]).collect();
        kr.sort_by(f64::total_cmp);
        let med = kr[kr.len() / 2];
        let mut dev: Vec<f64> = kr.iter().map(|v| (v - med).abs()).collect();
        dev.sort_by(f64::total_cmp);
        let mad = dev[dev.len() / 2];
        let lim = (med + k * MAD_TO_SD * mad).max(MIN_REJECTION_LIMIT_PX);
        let new: Vec<usize> = (0..pairs.len()).filter(|&i| res[i] <= lim).collect();
        if new.len() < model.sample_size() + MIN_KEPT_EXTRA {
            return None;
        }
        if new == keep {
            break;
        }
        keep = new;
    }
    let src: Vec<[f64; 2]> = keep.iter().map(|&i| pairs[i].0).collect();
    let dst: Vec<[f64; 2]> = keep.iter().map(|&i| pairs[i].1).collect();
    let t = fit(model, &src, &dst, None)?;
    let ss: f64 = keep
        .iter()
        .map(|&i| {
            let e = t.apply(pairs[i].0);
            (e[0] - pairs[i].1[0]).powi(2) + (e[1] - pairs[i].1[1]).powi(2)
        })
        .sum();
    Some((t, keep.clone(), (ss / keep.len() as f64).sqrt()))
}

/// A coarse level for [`refine`]: the photos box-downsampled by `factor`
/// (see [`super::warp::downsample_box`]).
pub struct Coarse<'a> {
    pub factor: u32,
    pub before: &'a GrayImage,
    pub after: &'a GrayImage,
}

/// Refine `initial` (before -> after, full resolution) with Lucas-Kanade
/// patches centred on `points` (before photo, full resolution), first on the
/// coarse level (if given; the alignment passes its working images, so the
/// RANSAC error of a few full-resolution px is well inside the convergence
/// range) then on the full-resolution photos. `None` when too few patches
/// converge (the caller keeps the RANSAC transform).
pub fn refine(
    before: &GrayImage,
    after: &GrayImage,
    coarse: Option<Coarse<'_>>,
    initial: &Affine2,
    points: &[[f64; 2]],
    model: Model,
    params: &RefineParams,
) -> Option<Refined> {
    let mut t = *initial;
    let mut last = None;
    let mut levels: Vec<(f64, &GrayImage, &GrayImage, usize)> = Vec::new();
    if let Some(c) = coarse.filter(|c| c.factor > 1) {
        levels.push((c.factor as f64, c.before, c.after, params.max_points_coarse));
    }
    levels.push((1.0, before, after, params.max_points));
    for (f, b, a, max_points) in levels {
        let step = points.len().div_ceil(max_points.max(1)).max(1);
        let pts: Vec<[f64; 2]> = points.iter().step_by(step).copied().collect();
        let tl = t.rescaled(f);
        let mut pairs = Vec::new();
        for p in &pts {
            let pl = to_level(*p, f);
            let c = [pl[0].round() as i32, pl[1].round() as i32];
            if let Some(q) = refine_patch(b, a, &tl, c, params) {
                pairs.push((from_level([c[0] as f64, c[1] as f64], f), from_level(q, f)));
            }
        }
        if pairs.len() < model.sample_size() + MIN_CONVERGED_EXTRA {
            return last;
        }
        let (nt, keep, rms) = robust_fit(model, &pairs, params.outlier_k)?;
        t = nt;
        last = Some(Refined {
            transform: t,
            used: keep.len(),
            rms,
            pairs: keep.iter().map(|&i| pairs[i]).collect(),
            candidates: pairs,
        });
    }
    last
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solve4_inverts() {
        let n = [
            [4.0, 1.0, 0.0, 0.5],
            [1.0, 3.0, 0.2, 0.0],
            [0.0, 0.2, 2.0, 0.1],
            [0.5, 0.0, 0.1, 1.0],
        ];
        let x = [1.0, -2.0, 0.5, 3.0];
        let b: Vec<f64> = (0..4)
            .map(|i| (0..4).map(|j| n[i][j] * x[j]).sum())
            .collect();
        let s = solve4(n, [b[0], b[1], b[2], b[3]]).unwrap();
        for k in 0..4 {
            assert!((s[k] - x[k]).abs() < 1e-12);
        }
    }
}
