//! Step 6b of the robust chain: curvature-adaptive smoothing along the
//! chroma edge.

/// Weighted polynomial fit (degree 1 or 2) of the offsets `d` (NaN = no
/// measurement, circular) around vertex `i` with a Gaussian of `sig`
/// vertices, window +-3 sig. Returns the coefficients `[c0, c1, c2]` of
/// `c0 + c1 j + c2 j^2` (c2 = 0 for degree 1), `None` if the window holds
/// too few measurements. Written by hand: a 3x3 normal-equation solve per
/// vertex, no need for a linear-algebra crate here.
pub(super) fn local_poly(d: &[f64], i: usize, sig: f64, degree: usize) -> Option<[f64; 3]> {
    let n = d.len() as i64;
    let r = ((3.0 * sig).ceil() as i64).min((n - 1) / 2);
    let mut m = [[0.0f64; 3]; 3];
    let mut b = [0.0f64; 3];
    let mut cnt = 0;
    for j in -r..=r {
        let v = d[(i as i64 + j).rem_euclid(n) as usize];
        if v.is_nan() {
            continue;
        }
        cnt += 1;
        let x = j as f64 / sig.max(1e-9);
        let w = (-0.5 * x * x).exp();
        let p = [1.0, x, x * x];
        for a in 0..3 {
            b[a] += w * p[a] * v;
            for c in 0..3 {
                m[a][c] += w * p[a] * p[c];
            }
        }
    }
    let k = degree + 1;
    if cnt < 2 * k + 1 {
        return None;
    }
    // Gaussian elimination with partial pivoting on the k x k system.
    for col in 0..k {
        let piv = (col..k).max_by(|&p, &q| m[p][col].abs().total_cmp(&m[q][col].abs()))?;
        if m[piv][col].abs() < 1e-12 {
            return None;
        }
        m.swap(col, piv);
        b.swap(col, piv);
        for row in col + 1..k {
            let f = m[row][col] / m[col][col];
            let pivot_row = m[col];
            for (v, &pv) in m[row].iter_mut().zip(pivot_row.iter()).take(k).skip(col) {
                *v -= f * pv;
            }
            b[row] -= f * b[col];
        }
    }
    let mut c = [0.0f64; 3];
    for row in (0..k).rev() {
        let mut s = b[row];
        for cc in row + 1..k {
            s -= m[row][cc] * c[cc];
        }
        c[row] = s / m[row][row];
    }
    let s = sig.max(1e-9);
    Some([c[0], c[1] / s, c[2] / (s * s)])
}

/// Widths for [`smooth_points_adaptive`] from the edge's contrast-to-noise
/// `cnr` (step `A` over the noise `s_n`): a blurred step of width `sigma`
/// located in white noise has a position scatter of about
/// `sd = sqrt(2 sqrt(pi) sigma) s_n / A` px (the Cramer-Rao bound of the 1-D
/// edge position). A Gaussian average over `w` vertices shrinks white noise
/// by `sqrt(2 sqrt(pi) w)`, so `w_max = (sd / EDGE_NOISE_TARGET_PX)^2 /
/// (2 sqrt(pi))` brings it to the target (within `[sig_min, sig_cap]`), and the
/// bias budget is `EDGE_BIAS_PER_SD` x `sd` (a clean edge tolerates little
/// bias, a noisy one more). `None` when the widest width is the narrowest (no
/// second pass needed) or `cnr` is not finite.
pub(super) fn adaptive_widths(
    cnr: f64,
    model_sigma: f64,
    sig_min: f64,
    sig_cap: f64,
) -> Option<(f64, f64)> {
    if !cnr.is_finite() || cnr <= 0.0 {
        return None;
    }
    let c = 2.0 * std::f64::consts::PI.sqrt();
    let sd = (c * model_sigma).sqrt() / cnr;
    let w = ((sd / EDGE_NOISE_TARGET_PX).powi(2) / c).min(sig_cap);
    (w > sig_min).then_some((w, EDGE_BIAS_PER_SD * sd))
}

/// Target position noise of the chroma edge after the adaptive pass, px.
const EDGE_NOISE_TARGET_PX: f64 = 0.01;
/// Bias budget of the adaptive pass in units of the single-point scatter.
const EDGE_BIAS_PER_SD: f64 = 1.5;

/// Curvature-adaptive smoothing of edge points along a contour (step 6b,
/// chroma edge; not in the paper). A fixed Gaussian average along the edge
/// trades noise for a bias of about `|p''| sigma^2` (local linear fit,
/// `p''/2` the quadratic coefficient per vertex^2) where the edge bends
/// (rounded corners). Each point (`xs`, `ys`: its coordinates, NaN = not
/// smoothed, circular order) gets the widest Gaussian (in vertices, at most
/// `sig_max`) whose bias stays within `tol` px: `|p''|/2` is measured by a
/// local quadratic fit at `sig_max`, the width is `sqrt(tol / (|p''|/2))`
/// clamped to `[sig_min, sig_max]`, then the minimum of that over
/// +-`sig_max` vertices (the window narrows before it reaches a bend), and
/// the point is the value of a local *linear* fit of each coordinate at that
/// width (no bias from a slope, nor at the ends of a run of points). The
/// bend is measured at the widest scale, so a bend much shorter than
/// `sig_max` is underestimated: the rounded corners of a block are longer
/// than the widest width used (at most the particle radius, a fraction of
/// the corner radius), which the unit test states.
pub(super) fn smooth_points_adaptive(
    xs: &[f64],
    ys: &[f64],
    sig_min: f64,
    sig_max: f64,
    tol: f64,
) -> Vec<[f64; 2]> {
    let n = xs.len();
    let lim: Vec<f64> = (0..n)
        .map(|i| {
            if xs[i].is_nan() {
                return sig_max;
            }
            match (local_poly(xs, i, sig_max, 2), local_poly(ys, i, sig_max, 2)) {
                (Some(a), Some(b)) => {
                    let c2 = (a[2] * a[2] + b[2] * b[2]).sqrt();
                    if c2 > 1e-12 {
                        (tol / c2).sqrt().clamp(sig_min, sig_max)
                    } else {
                        sig_max
                    }
                }
                _ => sig_min,
            }
        })
        .collect();
    let r = sig_max.ceil() as i64;
    (0..n)
        .map(|i| {
            if xs[i].is_nan() {
                return [f64::NAN, f64::NAN];
            }
            let s = (-r..=r)
                .map(|j| lim[(i as i64 + j).rem_euclid(n as i64) as usize])
                .fold(sig_max, f64::min);
            [
                local_poly(xs, i, s, 1).map_or(xs[i], |c| c[0]),
                local_poly(ys, i, s, 1).map_or(ys[i], |c| c[0]),
            ]
        })
        .collect()
}
