//! A lens model for the photo pair: one radial (Brown) distortion shared by
//! both photos, estimated jointly with the similarity between them.
//!
//! Both photos are taken with the same camera and lens, and the board is
//! planar, so in *undistorted* pixels the pair differs by a similarity `S`
//! (the camera moved, Section 2.5.1). In the photos themselves
//!   `x_after = D(S(U(x_before)))`,
//! where `D` is the radial distortion
//!   `p_d = c + (p_u - c) (1 + k1 rho_u^2)`,   `rho_u = |p_u - c| / R`,
//! and `U = D^{-1}`. Assumption: a centred principal point, the usual
//! default of the Brown model: the centre `c` is the image centre
//! `((w - 1) / 2, (h - 1) / 2)` (pixel centres at integers) and `R` is half
//! the diagonal, `|c|`. Only `k1` is estimated: with the small camera moves
//! between the two photos higher orders and a free centre are not
//! determined by the correspondences.
//!
//! [`fit_radial`] estimates `S` and `k1` by Gauss-Newton with a
//! Levenberg-Marquardt damping on the distorted-pixel residuals
//! `D(S(U(x_i))) - y_i`, with Tukey biweights (iteratively reweighted) so
//! that wrong correspondences drop out. The standard error of `k1` is the
//! larger of the weighted least-squares one at the final weights,
//! `sigma^2 (J^T W J)^{-1}` with `sigma^2 = sum w |r|^2 / (2 sum w - 5)`
//! (at least `min_scale_px^2`), and a cluster-robust one (cells of R/3:
//! neighbouring patches have correlated errors).
//! How well `k1` is determined depends on the camera motion: with no motion
//! `D(U(x)) = x` for every `k1`. When `|k1| < min_sigmas` (3) standard errors the
//! caller keeps the similarity-only fit (`k1 = 0`).
//!
//! Written here: the named crates have no lens model for a pair of photos
//! (OpenCV calibrates from a known target, which the wear photos lack); the
//! 5-parameter normal equations are solved with `nalgebra`.

use super::transform::Affine2;
use nalgebra::{Matrix5, Vector5};

/// Most Newton steps of the undistortion `rho + k1 rho^3 = rho_d`
/// (quadratic convergence reaches rounding in a few).
const UNDISTORT_MAX_STEPS: usize = 30;
/// Relative step of the undistortion's Newton iteration at which it stops:
/// below the f64 rounding of `rho_d`.
const UNDISTORT_REL_TOL: f64 = 1e-16;
/// Floor of `rho_d` in the undistortion's stopping test, against a zero
/// tolerance.
const UNDISTORT_MIN_RADIUS: f64 = 1e-300;
/// Fewest correspondences for the 5-parameter lens + similarity fit.
const MIN_CORRESPONDENCES: usize = 8;
/// Median of the norm of an isotropic 2-D Gaussian error in units of its
/// per-axis sigma, `sqrt(2 ln 2)`.
const MEDIAN_NORM_PER_SIGMA: f64 = 1.1774;
/// Initial Levenberg-Marquardt damping (relative to the normal matrix's
/// diagonal).
const LM_INITIAL_LAMBDA: f64 = 1e-6;
/// Most damping increases per Gauss-Newton iteration before it gives up.
const LM_MAX_TRIES: usize = 12;
/// Floor of the normal matrix's diagonal in the damping term.
const LM_MIN_DIAGONAL: f64 = 1e-12;
/// Floor of the damping after an accepted step.
const LM_MIN_LAMBDA: f64 = 1e-12;
/// Factor on the damping after a rejected step.
const LM_LAMBDA_UP: f64 = 10.0;
/// Factor on the damping after an accepted step.
const LM_LAMBDA_DOWN: f64 = 0.1;
/// Change of a Tukey weight below which the weights count as stable.
const WEIGHT_CHANGE_TOL: f64 = 1e-9;
/// Norm of the parameter step (normalised units) below which the fit has
/// converged.
const STEP_TOL: f64 = 1e-13;

/// Whether the alignment estimates a lens distortion.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum LensMode {
    /// Pinhole camera: the pair differs by the transform alone.
    None,
    /// One radial coefficient k1 shared by both photos (default).
    #[default]
    Radial,
}

impl LensMode {
    /// Short name.
    pub fn name(self) -> &'static str {
        match self {
            LensMode::None => "none",
            LensMode::Radial => "radial",
        }
    }
}

impl std::str::FromStr for LensMode {
    type Err = crate::Error;
    fn from_str(s: &str) -> Result<Self, crate::Error> {
        match s {
            "none" => Ok(LensMode::None),
            "radial" => Ok(LensMode::Radial),
            other => Err(crate::Error::Argument {
                name: "--lens".into(),
                value: other.into(),
                reason: "must be none or radial".into(),
            }),
        }
    }
}

/// Settings of the joint lens + similarity fit.
#[derive(Debug, Clone, PartialEq)]
pub struct LensParams {
    /// Estimate a radial distortion or not.
    pub mode: LensMode,
    /// `k1` is used only when `|k1| >= min_sigmas` standard errors. 3, not
    /// the customary 2: at 2 one in twenty undistorted pairs would take a
    /// spurious k1 (in `bench photos`, `combined-30` gives 2.1 SE and its
    /// alignment error grows from 0.0028 to 0.0042 px), while the distorted
    /// holdout cases are at 39-44 SE.
    pub min_sigmas: f64,
    /// Largest accepted `|k1|` (beyond it the one-coefficient model and its
    /// inverse are not trusted: the fit is treated as failed).
    pub max_abs_k1: f64,
    /// Tukey biweight constant, in robust standard deviations (4.685: 95 %
    /// efficiency at Gaussian noise).
    pub tukey_c: f64,
    /// Gauss-Newton / LM iterations.
    pub iterations: usize,
    /// Floor of the robust residual scale, px (keeps noise-free data from
    /// getting zero weights).
    pub min_scale_px: f64,
}

impl Default for LensParams {
    fn default() -> Self {
        LensParams {
            mode: LensMode::Radial,
            min_sigmas: 3.0,
            max_abs_k1: 0.1,
            tukey_c: 4.685,
            iterations: 50,
            min_scale_px: 1e-3,
        }
    }
}

/// Radial distortion `p_d = c + (p_u - c)(1 + k1 |p_u - c|^2 / R^2)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RadialLens {
    /// Coefficient (dimensionless; < 0 barrel).
    pub k1: f64,
    /// Centre of distortion `(column, row)`, px.
    pub centre_px: [f64; 2],
    /// Normalising radius R, px.
    pub radius_px: f64,
}

impl RadialLens {
    /// The lens of a `w` x `h` photo with a centred principal point: centre
    /// `((w - 1) / 2, (h - 1) / 2)`, R = half the diagonal (`|centre|`).
    pub fn centred(k1: f64, w: u32, h: u32) -> RadialLens {
        let c = [(w as f64 - 1.0) / 2.0, (h as f64 - 1.0) / 2.0];
        RadialLens {
            k1,
            centre_px: c,
            radius_px: c[0].hypot(c[1]),
        }
    }

    /// Undistorted (pinhole) pixel -> distorted pixel.
    #[inline]
    pub fn distort(&self, p: [f64; 2]) -> [f64; 2] {
        if self.k1 == 0.0 {
            return p;
        }
        let (dx, dy) = (p[0] - self.centre_px[0], p[1] - self.centre_px[1]);
        let f = 1.0 + self.k1 * (dx * dx + dy * dy) / (self.radius_px * self.radius_px);
        [self.centre_px[0] + dx * f, self.centre_px[1] + dy * f]
    }

    /// Distorted pixel -> undistorted pixel: Newton's method on
    /// `rho + k1 rho^3 = rho_d` from `rho = rho_d`, to rounding (monotone,
    /// hence unique, for `rho < 1 / sqrt(-3 k1)` when `k1 < 0`, i.e. over the
    /// whole photo for `k1 > -1/3`).
    #[inline]
    pub fn undistort(&self, p: [f64; 2]) -> [f64; 2] {
        if self.k1 == 0.0 {
            return p;
        }
        let (dx, dy) = (p[0] - self.centre_px[0], p[1] - self.centre_px[1]);
        let rd = dx.hypot(dy) / self.radius_px;
        if rd == 0.0 {
            return p;
        }
        let mut ru = rd;
        for _ in 0..UNDISTORT_MAX_STEPS {
            let f = ru + self.k1 * ru * ru * ru - rd;
            let step = f / (1.0 + 3.0 * self.k1 * ru * ru);
            ru -= step;
            if step.abs() <= UNDISTORT_REL_TOL * rd.max(UNDISTORT_MIN_RADIUS) {
                break;
            }
        }
        let s = ru / rd;
        [self.centre_px[0] + dx * s, self.centre_px[1] + dy * s]
    }
}

/// The composite pixel map of a photo pair: `before -> after` is
/// `D(S(U(p)))`, `after -> before` is `D(S^{-1}(U(q)))`, with `S` the
/// similarity between undistorted pixels and `D` the shared lens.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PairMap {
    /// Undistorted before pixel -> undistorted after pixel.
    pub similarity: Affine2,
    /// Lens of both photos (k1 = 0: the map is the similarity itself).
    pub lens: RadialLens,
}

impl PairMap {
    /// Before-photo pixel `(column, row)` -> after-photo pixel.
    #[inline]
    pub fn before_to_after(&self, p: [f64; 2]) -> [f64; 2] {
        self.lens
            .distort(self.similarity.apply(self.lens.undistort(p)))
    }

    /// After-photo pixel -> before-photo pixel (the exact inverse of
    /// [`PairMap::before_to_after`]).
    pub fn after_to_before(&self, q: [f64; 2]) -> [f64; 2] {
        let inv = self
            .similarity
            .inverse()
            .expect("alignment transforms are checked to be invertible");
        self.lens.distort(inv.apply(self.lens.undistort(q)))
    }

    /// [`PairMap::after_to_before`] of many points.
    pub fn after_to_before_all(&self, pts: &[[f64; 2]]) -> Vec<[f64; 2]> {
        let inv = self
            .similarity
            .inverse()
            .expect("alignment transforms are checked to be invertible");
        pts.iter()
            .map(|&q| self.lens.distort(inv.apply(self.lens.undistort(q))))
            .collect()
    }
}

/// Result of [`fit_radial`].
#[derive(Debug, Clone)]
pub struct LensFit {
    /// Similarity between undistorted pixels and the estimated lens.
    pub map: PairMap,
    /// Standard error of `k1`.
    pub k1_se: f64,
    /// Correspondences with a non-zero final weight.
    pub used: usize,
    /// RMS residual of those, distorted px.
    pub rms: f64,
    /// The correspondences with a non-zero final weight.
    pub pairs: Vec<([f64; 2], [f64; 2])>,
}

/// Residual (normalised units) and its Jacobian with respect to
/// `theta = [a, b, tx, ty, k1]` for one correspondence, in coordinates
/// `x_hat = (x - c) / R`, where `S(u) = [[a, -b], [b, a]] u + t` and
/// `D(v) = v (1 + k1 |v|^2)`.
#[inline]
fn residual_jacobian(th: &[f64; 5], x: [f64; 2], y: [f64; 2]) -> ([f64; 2], [[f64; 5]; 2]) {
    let [a, b, tx, ty, k1] = *th;
    // u = U(x): radial, ru solves ru + k1 ru^3 = rd.
    let rd = x[0].hypot(x[1]);
    let mut ru = rd;
    if k1 != 0.0 && rd > 0.0 {
        for _ in 0..UNDISTORT_MAX_STEPS {
            let step = (ru + k1 * ru * ru * ru - rd) / (1.0 + 3.0 * k1 * ru * ru);
            ru -= step;
            if step.abs() <= UNDISTORT_REL_TOL * rd {
                break;
            }
        }
    }
    let su = if rd > 0.0 { ru / rd } else { 1.0 };
    let u = [x[0] * su, x[1] * su];
    let ru2 = ru * ru;
    // du/dk1 = -u ru^2 / (1 + 3 k1 ru^2)
    let g = -ru2 / (1.0 + 3.0 * k1 * ru2);
    let du = [u[0] * g, u[1] * g];
    let v = [a * u[0] - b * u[1] + tx, b * u[0] + a * u[1] + ty];
    let rv2 = v[0] * v[0] + v[1] * v[1];
    let f = 1.0 + k1 * rv2;
    let pred = [v[0] * f, v[1] * f];
    // dD/dv = f I + 2 k1 v v^T
    let dd = [
        [f + 2.0 * k1 * v[0] * v[0], 2.0 * k1 * v[0] * v[1]],
        [2.0 * k1 * v[1] * v[0], f + 2.0 * k1 * v[1] * v[1]],
    ];
    // dv/dtheta for the similarity parameters
    let dv = [[u[0], -u[1], 1.0, 0.0], [u[1], u[0], 0.0, 1.0]];
    let mut j = [[0.0; 5]; 2];
    for r in 0..2 {
        for k in 0..4 {
            j[r][k] = dd[r][0] * dv[0][k] + dd[r][1] * dv[1][k];
        }
    }
    // dk1: direct term v |v|^2 plus dD/dv S_lin du/dk1
    let sdu = [a * du[0] - b * du[1], b * du[0] + a * du[1]];
    for r in 0..2 {
        j[r][4] = v[r] * rv2 + dd[r][0] * sdu[0] + dd[r][1] * sdu[1];
    }
    ([pred[0] - y[0], pred[1] - y[1]], j)
}

/// Estimate the similarity `S` between undistorted pixels and the shared
/// radial coefficient `k1` from correspondences `(before px, after px)`,
/// starting from `initial` (a before -> after similarity, e.g. the
/// similarity-only fit) and `k1 = 0`, for a lens of centre `centre_px` and
/// radius `radius_px`. Robust: Tukey biweights on the residual norm with the
/// scale re-estimated each iteration from the median residual (for isotropic
/// Gaussian 2-D errors the median norm is [`MEDIAN_NORM_PER_SIGMA`] sigma). `None` when there
/// are fewer than [`MIN_CORRESPONDENCES`] correspondences or the normal equations are singular.
pub fn fit_radial(
    pairs: &[([f64; 2], [f64; 2])],
    initial: &Affine2,
    centre_px: [f64; 2],
    radius_px: f64,
    params: &LensParams,
) -> Option<LensFit> {
    if pairs.len() < MIN_CORRESPONDENCES || radius_px.is_nan() || radius_px <= 0.0 {
        return None;
    }
    let c = centre_px;
    let r = radius_px;
    let norm = |p: [f64; 2]| [(p[0] - c[0]) / r, (p[1] - c[1]) / r];
    let data: Vec<([f64; 2], [f64; 2])> = pairs.iter().map(|(x, y)| (norm(*x), norm(*y))).collect();
    // Initial similarity in normalised coordinates: y^ = A x^ + (A c + t - c) / R.
    let m = initial.m;
    let a0 = 0.5 * (m[0][0] + m[1][1]);
    let b0 = 0.5 * (m[1][0] - m[0][1]);
    let t0 = [
        (a0 * c[0] - b0 * c[1] + m[0][2] - c[0]) / r,
        (b0 * c[0] + a0 * c[1] + m[1][2] - c[1]) / r,
    ];
    let mut th = [a0, b0, t0[0], t0[1], 0.0];
    let min_scale = params.min_scale_px / r;
    let norms = |th: &[f64; 5]| -> Vec<f64> {
        data.iter()
            .map(|(x, y)| {
                let (e, _) = residual_jacobian(th, *x, *y);
                e[0].hypot(e[1])
            })
            .collect()
    };
    let weights = |res: &[f64]| -> Vec<f64> {
        let mut s: Vec<f64> = res.to_vec();
        s.sort_by(f64::total_cmp);
        let sigma = (s[s.len() / 2] / MEDIAN_NORM_PER_SIGMA).max(min_scale);
        let lim = params.tukey_c * sigma;
        res.iter()
            .map(|&e| {
                if e < lim {
                    let q = 1.0 - (e / lim).powi(2);
                    q * q
                } else {
                    0.0
                }
            })
            .collect()
    };
    let normal = |th: &[f64; 5], w: &[f64]| -> (Matrix5<f64>, Vector5<f64>, f64) {
        let mut n = Matrix5::zeros();
        let mut g = Vector5::zeros();
        let mut cost = 0.0;
        for ((x, y), &wi) in data.iter().zip(w) {
            if wi == 0.0 {
                continue;
            }
            let (e, j) = residual_jacobian(th, *x, *y);
            for row in 0..2 {
                let jr = Vector5::from_row_slice(&j[row]);
                n += wi * jr * jr.transpose();
                g += wi * e[row] * jr;
                cost += wi * e[row] * e[row];
            }
        }
        (n, g, cost)
    };
    let mut lambda = LM_INITIAL_LAMBDA;
    let mut w = weights(&norms(&th));
    for _ in 0..params.iterations {
        let (n, g, cost) = normal(&th, &w);
        let mut accepted = false;
        let mut step_size = 0.0;
        for _ in 0..LM_MAX_TRIES {
            let mut nd = n;
            for k in 0..5 {
                nd[(k, k)] += lambda * n[(k, k)].max(LM_MIN_DIAGONAL);
            }
            let Some(ch) = nd.cholesky() else {
                lambda *= LM_LAMBDA_UP;
                continue;
            };
            let d = ch.solve(&(-g));
            let trial = [
                th[0] + d[0],
                th[1] + d[1],
                th[2] + d[2],
                th[3] + d[3],
                th[4] + d[4],
            ];
            let (_, _, tc) = normal(&trial, &w);
            if tc <= cost {
                th = trial;
                lambda = (lambda * LM_LAMBDA_DOWN).max(LM_MIN_LAMBDA);
                accepted = true;
                step_size = d.norm();
                break;
            }
            lambda *= LM_LAMBDA_UP;
        }
        let new_w = weights(&norms(&th));
        let w_changed = new_w
            .iter()
            .zip(&w)
            .any(|(a, b)| (a - b).abs() > WEIGHT_CHANGE_TOL);
        w = new_w;
        if !accepted || (step_size < STEP_TOL && !w_changed) {
            break;
        }
    }
    if !th.iter().all(|v| v.is_finite()) {
        return None;
    }
    let (n, _, cost) = normal(&th, &w);
    let k1_se = k1_standard_error(&data, &w, &th, &n, cost, min_scale)?;
    let [a, b, tx, ty, k1] = th;
    // Back to pixels: S(p) = A p + (c - A c + R t^).
    let similarity = Affine2 {
        m: [
            [a, -b, c[0] - (a * c[0] - b * c[1]) + r * tx],
            [b, a, c[1] - (b * c[0] + a * c[1]) + r * ty],
        ],
    };
    let lens = RadialLens {
        k1,
        centre_px: c,
        radius_px: r,
    };
    let kept: Vec<([f64; 2], [f64; 2])> = pairs
        .iter()
        .zip(&w)
        .filter(|(_, &wi)| wi > 0.0)
        .map(|(p, _)| *p)
        .collect();
    let map = PairMap { similarity, lens };
    let ss: f64 = kept
        .iter()
        .map(|(x, y)| {
            let q = map.before_to_after(*x);
            (q[0] - y[0]).powi(2) + (q[1] - y[1]).powi(2)
        })
        .sum();
    Some(LensFit {
        map,
        k1_se,
        used: kept.len(),
        rms: (ss / kept.len().max(1) as f64).sqrt(),
        pairs: kept,
    })
}

/// Cells of the cluster-robust covariance per normalising radius (cells of
/// R/3 x R/3 px): patches closer than that share texture, compression and
/// lighting.
const CELLS_PER_RADIUS: f64 = 3.0;

/// Standard error of k1 at the solution `th` of [`fit_radial`] (normal
/// matrix `n`, weighted cost `cost`, weights `w` of the normalised `data`;
/// `min_scale` the residual-scale floor); `None` without degrees of freedom
/// or with a singular normal matrix.
fn k1_standard_error(
    data: &[([f64; 2], [f64; 2])],
    w: &[f64],
    th: &[f64; 5],
    n: &Matrix5<f64>,
    cost: f64,
    min_scale: f64,
) -> Option<f64> {
    let sw: f64 = w.iter().sum();
    let dof = 2.0 * sw - 5.0;
    if dof <= 0.0 {
        return None;
    }
    let cov = n.try_inverse()?;
    // the residual-scale floor also bounds the noise variance from below, so
    // that exact (noise-free) data do not claim a zero standard error
    let sigma2 = (cost / dof).max(min_scale * min_scale);
    // Cluster-robust (sandwich) covariance N^-1 B N^-1 with
    // B = C/(C-1) sum_cells g_c g_c^T, g_c = sum_{i in cell} w_i J_i^T e_i,
    // cells of R/3 x R/3 px on the before photo: LK errors of neighbouring
    // patches share texture, compression and lighting and are correlated,
    // which the classical formula ignores (it underestimates the error of
    // k1 on undistorted photos, whose estimates scatter by more than it
    // says). The larger of the two is reported.
    let mut cells: std::collections::BTreeMap<(i64, i64), Vector5<f64>> = Default::default();
    for ((x, y), &wi) in data.iter().zip(w) {
        if wi == 0.0 {
            continue;
        }
        let (e, j) = residual_jacobian(th, *x, *y);
        let g = cells
            .entry((
                (CELLS_PER_RADIUS * x[0]).floor() as i64,
                (CELLS_PER_RADIUS * x[1]).floor() as i64,
            ))
            .or_insert_with(Vector5::zeros);
        for (row, jr) in j.iter().enumerate() {
            *g += wi * e[row] * Vector5::from_row_slice(jr);
        }
    }
    let nc = cells.len() as f64;
    let mut bm = Matrix5::zeros();
    for g in cells.values() {
        bm += g * g.transpose();
    }
    let sandwich = cov * bm * cov * (nc / (nc - 1.0).max(1.0));
    Some((sigma2 * cov[(4, 4)]).max(sandwich[(4, 4)]).sqrt())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn jacobian_matches_finite_differences() {
        let th = [1.01, 0.015, 0.02, -0.01, -0.006];
        let (x, y) = ([0.4, -0.3], [0.41, -0.29]);
        let (_, j) = residual_jacobian(&th, x, y);
        for k in 0..5 {
            let h = 1e-6;
            let (mut tp, mut tm) = (th, th);
            tp[k] += h;
            tm[k] -= h;
            let (ep, _) = residual_jacobian(&tp, x, y);
            let (em, _) = residual_jacobian(&tm, x, y);
            for r in 0..2 {
                let fd = (ep[r] - em[r]) / (2.0 * h);
                assert!(
                    (fd - j[r][k]).abs() < 1e-8,
                    "d r{r} / d th{k}: {fd} vs {}",
                    j[r][k]
                );
            }
        }
    }

    #[test]
    fn undistort_inverts_distort() {
        let l = RadialLens::centred(-0.006, 2400, 1800);
        for p in [
            [0.0, 0.0],
            [2399.0, 1799.0],
            [1200.3, 10.0],
            [1199.5, 899.5],
        ] {
            let q = l.distort(l.undistort(p));
            assert!((q[0] - p[0]).abs() < 1e-9 && (q[1] - p[1]).abs() < 1e-9);
        }
        // barrel: the corner moves towards the centre by |k1| R
        let d = l.distort([0.0, 0.0]);
        let c = l.centre_px;
        let moved = c[0].hypot(c[1]) - (d[0] - c[0]).hypot(d[1] - c[1]);
        assert!((moved - 0.006 * l.radius_px).abs() < 1e-9, "{moved}");
    }
}
