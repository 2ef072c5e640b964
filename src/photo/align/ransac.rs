//! Robust estimation of the before -> after transform from putative matches:
//! RANSAC (Fischler & Bolles 1981) with degeneracy guards and an adaptive
//! iteration count, followed by a least-squares refit on the inliers.
//!
//! Written here rather than taken from a crate: no maintained pure-Rust
//! crate offers RANSAC for 2D similarity/affine models with the guards the
//! photo pair needs (coincident or collinear samples, scale out of range).

use super::transform::Affine2;
use crate::rng::Rng;

/// Source spread (weighted sum of squared centred distances, units^2) below
/// which all source points coincide and no similarity is defined.
const MIN_SOURCE_SPREAD: f64 = 1e-12;
/// Floor of the source spread in the collinearity test, against a zero scale.
const MIN_SPREAD_SCALE: f64 = 1e-300;
/// Determinant of the source scatter, relative to its squared trace, below
/// which the source points count as collinear (no affine map).
const MIN_RELATIVE_SCATTER_DET: f64 = 1e-9;
/// Distance of the outlier-free sample probability from 0 or 1 below which
/// the adaptive iteration count is not computed by logarithms.
const PROBABILITY_EPS: f64 = 1e-12;
/// Most rounds of inlier re-selection and least-squares refit.
const MAX_REFIT_ROUNDS: usize = 5;

/// Which transform family is estimated.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Model {
    /// Rotation, isotropic scale and translation (4 parameters, 2-point samples).
    Similarity,
    /// General affine map (6 parameters, 3-point samples).
    Affine,
}

impl Model {
    /// Points in a minimal sample.
    pub fn sample_size(self) -> usize {
        match self {
            Model::Similarity => 2,
            Model::Affine => 3,
        }
    }
}

/// RANSAC settings.
#[derive(Debug, Clone, PartialEq)]
pub struct RansacParams {
    /// Transform family.
    pub model: Model,
    /// Inlier threshold on the reprojection distance (same units as the points).
    pub threshold: f64,
    /// Required probability that at least one sample is outlier-free.
    pub confidence: f64,
    /// Upper bound on the number of samples drawn.
    pub max_iterations: usize,
    /// Accepted range of the isotropic scale `sqrt(|det|)` (degeneracy guard:
    /// the two photos show the same scene from nearly the same distance).
    pub scale_range: [f64; 2],
    /// Minimum distance between two sample points (coincidence guard), in
    /// the units of the points.
    pub min_sample_separation: f64,
    /// Seed of the deterministic sampler.
    pub seed: u64,
}

impl Default for RansacParams {
    fn default() -> Self {
        RansacParams {
            model: Model::Similarity,
            threshold: 3.0,
            confidence: 0.999,
            max_iterations: 4000,
            scale_range: [0.5, 2.0],
            min_sample_separation: 10.0,
            seed: 0x005e_ed0f_a119,
        }
    }
}

/// Result of [`ransac`].
#[derive(Debug, Clone)]
pub struct RansacFit {
    /// Least-squares transform on the final inlier set.
    pub transform: Affine2,
    /// Inlier flag per correspondence.
    pub inliers: Vec<bool>,
    /// Number of inliers.
    pub n_inliers: usize,
    /// RMS reprojection distance of the inliers.
    pub rms: f64,
    /// Samples drawn.
    pub iterations: usize,
}

/// Least-squares similarity `q ≈ s R p + t` (Umeyama 1991, without
/// reflection). In 2D it has the closed form, with centred points
/// `p~ = p - p_mean`, `q~ = q - q_mean` written as complex numbers,
///   `s e^{i theta} = sum_k w_k conj(p~_k) q~_k / sum_k w_k |p~_k|^2`,
///   `t = q_mean - s R p_mean`,
/// which is Umeyama's solution (scale normalised by the source variance).
/// `None` if all source points coincide.
pub fn fit_similarity(src: &[[f64; 2]], dst: &[[f64; 2]], w: Option<&[f64]>) -> Option<Affine2> {
    let n = src.len();
    if n < 2 || dst.len() != n {
        return None;
    }
    let wt = |k: usize| w.map_or(1.0, |w| w[k]);
    let mut sw = 0.0;
    let (mut mp, mut mq) = ([0.0; 2], [0.0; 2]);
    for k in 0..n {
        let wk = wt(k);
        sw += wk;
        mp[0] += wk * src[k][0];
        mp[1] += wk * src[k][1];
        mq[0] += wk * dst[k][0];
        mq[1] += wk * dst[k][1];
    }
    if sw <= 0.0 {
        return None;
    }
    for v in mp.iter_mut().chain(mq.iter_mut()) {
        *v /= sw;
    }
    let (mut sa, mut sb, mut sp) = (0.0, 0.0, 0.0);
    for k in 0..n {
        let wk = wt(k);
        let (px, py) = (src[k][0] - mp[0], src[k][1] - mp[1]);
        let (qx, qy) = (dst[k][0] - mq[0], dst[k][1] - mq[1]);
        sa += wk * (px * qx + py * qy);
        sb += wk * (px * qy - py * qx);
        sp += wk * (px * px + py * py);
    }
    if sp <= MIN_SOURCE_SPREAD {
        return None;
    }
    let (a, b) = (sa / sp, sb / sp);
    let tx = mq[0] - (a * mp[0] - b * mp[1]);
    let ty = mq[1] - (b * mp[0] + a * mp[1]);
    Some(Affine2 {
        m: [[a, -b, tx], [b, a, ty]],
    })
}

/// Least-squares affine map `q ≈ M p + t` (normal equations on centred
/// points). `None` if the source points are (nearly) collinear.
pub fn fit_affine(src: &[[f64; 2]], dst: &[[f64; 2]], w: Option<&[f64]>) -> Option<Affine2> {
    let n = src.len();
    if n < 3 || dst.len() != n {
        return None;
    }
    let wt = |k: usize| w.map_or(1.0, |w| w[k]);
    let mut sw = 0.0;
    let (mut mp, mut mq) = ([0.0; 2], [0.0; 2]);
    for k in 0..n {
        let wk = wt(k);
        sw += wk;
        for d in 0..2 {
            mp[d] += wk * src[k][d];
            mq[d] += wk * dst[k][d];
        }
    }
    if sw <= 0.0 {
        return None;
    }
    for v in mp.iter_mut().chain(mq.iter_mut()) {
        *v /= sw;
    }
    let (mut sxx, mut sxy, mut syy) = (0.0, 0.0, 0.0);
    let mut c = [[0.0; 2]; 2]; // c[i][j] = sum q~_i p~_j
    for k in 0..n {
        let wk = wt(k);
        let p = [src[k][0] - mp[0], src[k][1] - mp[1]];
        let q = [dst[k][0] - mq[0], dst[k][1] - mq[1]];
        sxx += wk * p[0] * p[0];
        sxy += wk * p[0] * p[1];
        syy += wk * p[1] * p[1];
        for i in 0..2 {
            for j in 0..2 {
                c[i][j] += wk * q[i] * p[j];
            }
        }
    }
    let det = sxx * syy - sxy * sxy;
    let scale = (sxx + syy).max(MIN_SPREAD_SCALE);
    if det <= MIN_RELATIVE_SCATTER_DET * scale * scale {
        return None;
    }
    // M = C S^{-1}, S = [[sxx, sxy], [sxy, syy]].
    let inv = [[syy / det, -sxy / det], [-sxy / det, sxx / det]];
    let mut m = [[0.0; 3]; 2];
    for i in 0..2 {
        m[i][0] = c[i][0] * inv[0][0] + c[i][1] * inv[1][0];
        m[i][1] = c[i][0] * inv[0][1] + c[i][1] * inv[1][1];
        m[i][2] = mq[i] - (m[i][0] * mp[0] + m[i][1] * mp[1]);
    }
    Some(Affine2 { m })
}

/// Least-squares fit of the chosen model.
pub fn fit(model: Model, src: &[[f64; 2]], dst: &[[f64; 2]], w: Option<&[f64]>) -> Option<Affine2> {
    match model {
        Model::Similarity => fit_similarity(src, dst, w),
        Model::Affine => fit_affine(src, dst, w),
    }
}

fn dist2(a: [f64; 2], b: [f64; 2]) -> f64 {
    (a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)
}

/// True when a minimal sample is degenerate: coincident points (in either
/// image) or, for the affine model, three (nearly) collinear points.
fn degenerate(model: Model, s: &[[f64; 2]], d: &[[f64; 2]], min_sep: f64) -> bool {
    let m2 = min_sep * min_sep;
    for i in 0..s.len() {
        for j in i + 1..s.len() {
            if dist2(s[i], s[j]) < m2 || dist2(d[i], d[j]) < m2 {
                return true;
            }
        }
    }
    if model == Model::Affine {
        for pts in [s, d] {
            let ux = pts[1][0] - pts[0][0];
            let uy = pts[1][1] - pts[0][1];
            let vx = pts[2][0] - pts[0][0];
            let vy = pts[2][1] - pts[0][1];
            let area2 = (ux * vy - uy * vx).abs();
            let longest = (ux * ux + uy * uy).max(vx * vx + vy * vy).sqrt();
            // Height of the triangle below the coincidence distance: collinear.
            if area2 < min_sep * longest {
                return true;
            }
        }
    }
    false
}

fn scale_ok(t: &Affine2, range: [f64; 2]) -> bool {
    let s = t.scale();
    t.det() > 0.0 && s >= range[0] && s <= range[1]
}

fn count_inliers(t: &Affine2, src: &[[f64; 2]], dst: &[[f64; 2]], thr2: f64) -> usize {
    src.iter()
        .zip(dst)
        .filter(|(p, q)| dist2(t.apply(**p), **q) <= thr2)
        .count()
}

/// RANSAC over correspondences `src[k] -> dst[k]`.
///
/// Each iteration draws a minimal sample, rejects degenerate samples and
/// hypotheses whose scale is out of `scale_range` or that reflect, and
/// counts inliers within `threshold`. The number of iterations adapts to the
/// best inlier ratio `w` found so far: `N = log(1 - confidence) / log(1 - w^m)`
/// with `m` the sample size (Fischler & Bolles 1981). The best hypothesis is
/// then refitted by least squares on its inliers (Umeyama for the
/// similarity), and inliers are re-selected and refitted until the set is
/// stable (at most `MAX_REFIT_ROUNDS` rounds). `None` if no valid hypothesis was found.
pub fn ransac(src: &[[f64; 2]], dst: &[[f64; 2]], params: &RansacParams) -> Option<RansacFit> {
    let n = src.len();
    let m = params.model.sample_size();
    if n < m || dst.len() != n {
        return None;
    }
    let thr2 = params.threshold * params.threshold;
    let mut rng = Rng::from_state(params.seed);
    let mut best: Option<(usize, Affine2)> = None;
    let mut needed = params.max_iterations;
    let mut it = 0;
    let mut s = [[0.0; 2]; 3];
    let mut d = [[0.0; 2]; 3];
    while it < needed.min(params.max_iterations) {
        it += 1;
        let mut idx = [0usize; 3];
        for k in 0..m {
            loop {
                let c = rng.below_mod(n);
                if !idx[..k].contains(&c) {
                    idx[k] = c;
                    break;
                }
            }
            s[k] = src[idx[k]];
            d[k] = dst[idx[k]];
        }
        if degenerate(params.model, &s[..m], &d[..m], params.min_sample_separation) {
            continue;
        }
        let Some(t) = fit(params.model, &s[..m], &d[..m], None) else {
            continue;
        };
        if !scale_ok(&t, params.scale_range) {
            continue;
        }
        let c = count_inliers(&t, src, dst, thr2);
        if best.as_ref().is_none_or(|(bc, _)| c > *bc) {
            best = Some((c, t));
            let w = c as f64 / n as f64;
            let p_good = w.powi(m as i32);
            needed = if p_good >= 1.0 - PROBABILITY_EPS {
                it
            } else if p_good <= PROBABILITY_EPS {
                params.max_iterations
            } else {
                let k = (1.0 - params.confidence).ln() / (1.0 - p_good).ln();
                (k.ceil() as usize).max(1)
            };
        }
    }
    let (_, mut t) = best?;
    let mut inl: Vec<bool> = Vec::new();
    for _ in 0..MAX_REFIT_ROUNDS {
        let new: Vec<bool> = src
            .iter()
            .zip(dst)
            .map(|(p, q)| dist2(t.apply(*p), *q) <= thr2)
            .collect();
        if new == inl {
            break;
        }
        inl = new;
        let (ss, dd): (Vec<[f64; 2]>, Vec<[f64; 2]>) = src
            .iter()
            .zip(dst)
            .zip(&inl)
            .filter(|(_, &f)| f)
            .map(|((p, q), _)| (*p, *q))
            .unzip();
        match fit(params.model, &ss, &dd, None) {
            Some(r) if scale_ok(&r, params.scale_range) => t = r,
            _ => break,
        }
    }
    let n_inliers = inl.iter().filter(|&&f| f).count();
    let mut ss = 0.0;
    for ((p, q), &f) in src.iter().zip(dst).zip(&inl) {
        if f {
            ss += dist2(t.apply(*p), *q);
        }
    }
    let rms = if n_inliers > 0 {
        (ss / n_inliers as f64).sqrt()
    } else {
        f64::INFINITY
    };
    Some(RansacFit {
        transform: t,
        inliers: inl,
        n_inliers,
        rms,
        iterations: it,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn umeyama_exact_on_noise_free_points() {
        let t = Affine2::similarity(0.97, -0.3, 5.0, 8.0);
        let src: Vec<[f64; 2]> = (0..10)
            .map(|k| [k as f64 * 13.0, (k * k) as f64 * 3.0 - 20.0])
            .collect();
        let dst: Vec<[f64; 2]> = src.iter().map(|p| t.apply(*p)).collect();
        let f = fit_similarity(&src, &dst, None).unwrap();
        let fa = fit_affine(&src, &dst, None).unwrap();
        for i in 0..2 {
            for j in 0..3 {
                assert!((f.m[i][j] - t.m[i][j]).abs() < 1e-10);
                assert!((fa.m[i][j] - t.m[i][j]).abs() < 1e-9);
            }
        }
    }

    #[test]
    fn degenerate_samples_are_rejected() {
        let a = [[0.0, 0.0], [1.0, 0.0], [2.0, 0.0]];
        assert!(degenerate(Model::Similarity, &a[..2], &a[..2], 5.0));
        let b = [[0.0, 0.0], [100.0, 0.0], [200.0, 1.0]];
        assert!(degenerate(Model::Affine, &b, &b, 5.0));
        let c = [[0.0, 0.0], [100.0, 0.0], [50.0, 80.0]];
        assert!(!degenerate(Model::Affine, &c, &c, 5.0));
        assert!(fit_affine(&b[..2], &b[..2], None).is_none());
    }
}
