//! Prony series from a storage/loss master curve (Hartung et al. 2021,
//! Eq. 33-39).
//!
//! Steps, as in Section 2.3.2:
//!
//! 1. Log-spaced relaxation times (Eq. 33-34):
//!    `τ_k = 1 / (ω_min 10^{(2(k-1)+1) s_log})`,
//!    `s_log = (log ω_max - log ω_min) / (2n)`, k = 1..n (descending τ).
//! 2. Separate linear systems for storage and loss (Eq. 35-37). The unknowns
//!    are the moduli `γ_j E0` (Eq. 36-37 with E0 moved into the unknowns, so
//!    E0 need not be known beforehand: `E0 = E∞ + Σ E_k` afterwards). Each
//!    row i is divided by the measured modulus, so that the systems minimise
//!    relative residuals like Eq. 38. The loss system has no long-term
//!    column (`c''_i1 = 0`), so `E∞` comes from the storage system; the branch
//!    moduli are combined as `E_k = w' E'_k + w'' E''_k` (weights normalised
//!    to `w' + w'' = 1`).
//! 3. Removal of negative branches: both systems are solved by non-negative
//!    least squares; a branch whose combined modulus is zero is removed.
//! 4. Adaptation of the τ_k to minimise Eq. 38: Levenberg-Marquardt on
//!    `ln τ_k` (kept within two decades of the measured band), with the
//!    relative residuals of Eq. 38 as residual vector and steps 2-3 and 5
//!    re-solved for every trial (variable projection: the moduli are never
//!    free parameters of the search); a step is kept only if it lowers
//!    Eq. 38 of the final (long-term corrected) series.
//! 5. Long-term factor (Eq. 39): `f∞ = γ∞ E0 / (4 C10 (1 + ν))`; the branch
//!    factors are scaled, `γ_k ← f∞ γ_k` (k = 1..n), and all factors are
//!    normalised again (E0 fixed) until `|f∞ - 1|` is below the tolerance.
//!    Its fixed point is `γ∞ = 4 C10 (1 + ν) / E0` with the branch factors
//!    scaled uniformly.
//! 6. Refinement (not in the paper, on by default, `refine = false` gives
//!    the paper's scheme): the combination `w' E'_k + w'' E''_k` of two
//!    separately fitted, nearly collinear systems fits neither modulus
//!    exactly, so a joint Levenberg-Marquardt step on `ln E_k`, `ln τ_k`
//!    minimises Eq. 38 with `E∞` held at its Eq. 39 value. Both errors are
//!    reported (`error_paper`, `error_final`).

use super::error::IdentifyError;
use super::lstsq::nnls;
use crate::material::Prony;
use nalgebra::{DMatrix, DVector};
use std::f64::consts::PI;

/// One point of a master curve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MasterPoint {
    /// Frequency in Hz (> 0).
    pub frequency_hz: f64,
    /// Storage modulus E' in MPa (> 0).
    pub storage: f64,
    /// Loss modulus E'' in MPa (> 0).
    pub loss: f64,
}

/// Parameters of the Prony fit (defaults: Section 2.3.2 and Table 1).
#[derive(Debug, Clone, PartialEq)]
pub struct PronyFitParams {
    /// Number of Maxwell branches n (15).
    pub branches: usize,
    /// Storage weight w' (1/3).
    pub w_storage: f64,
    /// Loss weight w'' (2/3).
    pub w_loss: f64,
    /// Long-term C10 of the Yeoh fit for Eq. 39 (Table 1: 0.57935 MPa).
    pub c10: f64,
    /// Poisson's ratio of Eq. 39 (0.49).
    pub poisson: f64,
    /// Levenberg-Marquardt iterations of the τ adaptation (0: keep Eq. 33).
    pub adapt_iterations: usize,
    /// Step 6 (refinement) on/off.
    pub refine: bool,
    /// Tolerance on `|f∞ - 1|` of the long-term loop.
    pub long_term_tol: f64,
    /// Maximum iterations of the long-term loop.
    pub long_term_max_iter: usize,
}

impl Default for PronyFitParams {
    fn default() -> Self {
        PronyFitParams {
            branches: 15,
            w_storage: 1.0 / 3.0,
            w_loss: 2.0 / 3.0,
            c10: crate::material::PAPER_C10,
            poisson: crate::material::PAPER_NU,
            adapt_iterations: 60,
            refine: true,
            long_term_tol: 1e-10,
            long_term_max_iter: 200,
        }
    }
}

/// Result of [`fit_prony`].
#[derive(Debug, Clone, PartialEq)]
pub struct PronyFit {
    /// Final Prony series (after the long-term loop).
    pub prony: Prony,
    /// Instantaneous modulus E0 in MPa.
    pub e0: f64,
    /// The series before the long-term loop ("fit 1" of Fig. 6), with E0
    /// [`PronyFit::e0_fit1`].
    pub prony_fit1: Prony,
    /// The series of the paper's scheme (steps 1-5, "fit 2" of Fig. 6),
    /// with E0 [`PronyFit::e0_fit1`].
    pub prony_paper: Prony,
    /// E0 of fit 1 and of the paper's scheme (the loop keeps E0), MPa.
    pub e0_fit1: f64,
    /// Eq. 38 error with the log-spaced τ of Eq. 33.
    pub error_initial: f64,
    /// Eq. 38 error of fit 1 (adapted τ, before the long-term loop).
    pub error_adapted: f64,
    /// Eq. 38 error of the paper's scheme (after the long-term loop).
    pub error_paper: f64,
    /// Eq. 38 error of the final series (after the refinement, if enabled).
    pub error_final: f64,
    /// `f∞` of Eq. 39 before the loop.
    pub f_inf_initial: f64,
    /// Iterations of the long-term loop.
    pub long_term_iterations: usize,
    /// Branches removed in step 3 of the paper's scheme (modulus zero: the
    /// unconstrained solution would be negative).
    pub removed: usize,
}

/// Master curve (Eq. 7-8) of a Prony series with instantaneous modulus `e0`.
pub fn master_curve(prony: &Prony, e0: f64, frequencies_hz: &[f64]) -> Vec<MasterPoint> {
    frequencies_hz
        .iter()
        .map(|&f| {
            let (s, l) = prony.moduli(e0, 2.0 * PI * f);
            MasterPoint {
                frequency_hz: f,
                storage: s,
                loss: l,
            }
        })
        .collect()
}

/// A master curve with multiplicative Gaussian noise: each modulus times
/// `(1 + rel_sigma z)`, z standard normal from a seeded SplitMix64 generator
/// (Box-Muller), so the same seed gives the same curve on every platform.
pub fn noisy_master_curve(
    prony: &Prony,
    e0: f64,
    frequencies_hz: &[f64],
    rel_sigma: f64,
    seed: u64,
) -> Vec<MasterPoint> {
    let mut rng = crate::rng::Rng::from_state(seed);
    let mut uniform = move || rng.uniform();
    let mut normal = move || {
        let u1 = uniform().max(1e-300);
        let u2 = uniform();
        (-2.0 * u1.ln()).sqrt() * (2.0 * PI * u2).cos()
    };
    master_curve(prony, e0, frequencies_hz)
        .into_iter()
        .map(|p| MasterPoint {
            frequency_hz: p.frequency_hz,
            storage: p.storage * (1.0 + rel_sigma * normal()),
            loss: p.loss * (1.0 + rel_sigma * normal()),
        })
        .collect()
}

/// Eq. 38 for a Prony series and E0 against the data.
pub fn eq38_error(prony: &Prony, e0: f64, data: &[MasterPoint]) -> f64 {
    let mut moduli = vec![e0 * prony.gamma_inf()];
    moduli.extend(prony.gamma().iter().map(|g| g * e0));
    error_moduli(&moduli, prony.tau(), data)
}

/// Eq. 38 with moduli `[E∞, E_1..E_n]`.
fn error_moduli(moduli: &[f64], tau: &[f64], data: &[MasterPoint]) -> f64 {
    let mut sum = 0.0;
    for p in data {
        let (e1, e2) = series_moduli(moduli, tau, 2.0 * PI * p.frequency_hz);
        sum += (e1 / p.storage - 1.0).powi(2) + (e2 / p.loss - 1.0).powi(2);
    }
    (sum / data.len() as f64).sqrt()
}

/// Storage and loss moduli of the series `[E∞, E_1..E_n]`, `τ_k` at the
/// angular frequency ω (Eq. 7-8):
///   E'(ω) = E∞ + Σ E_k ω²τ_k² / (1 + ω²τ_k²),   E''(ω) = Σ E_k ωτ_k / (1 + ω²τ_k²).
fn series_moduli(moduli: &[f64], tau: &[f64], w: f64) -> (f64, f64) {
    let mut e1 = moduli[0];
    let mut e2 = 0.0;
    for (&ek, &t) in moduli[1..].iter().zip(tau) {
        let wt = w * t;
        let d = 1.0 + wt * wt;
        e1 += ek * wt * wt / d;
        e2 += ek * wt / d;
    }
    (e1, e2)
}

/// Relative residuals `E'_i/E'_exp,i - 1`, `E''_i/E''_exp,i - 1` of Eq. 38.
fn relative_residuals(moduli: &[f64], tau: &[f64], data: &[MasterPoint]) -> DVector<f64> {
    let m = data.len();
    let mut r = DVector::zeros(2 * m);
    for (i, p) in data.iter().enumerate() {
        let (e1, e2) = series_moduli(moduli, tau, 2.0 * PI * p.frequency_hz);
        r[i] = e1 / p.storage - 1.0;
        r[m + i] = e2 / p.loss - 1.0;
    }
    r
}

/// Steps 2-3: moduli `[E∞, E_1..E_n]` for fixed τ.
fn solve_moduli(tau: &[f64], data: &[MasterPoint], ws: f64, wl: f64) -> Vec<f64> {
    let m = data.len();
    let n = tau.len();
    let mut a1 = DMatrix::zeros(m, n + 1);
    let mut a2 = DMatrix::zeros(m, n);
    for (i, p) in data.iter().enumerate() {
        let w = 2.0 * PI * p.frequency_hz;
        a1[(i, 0)] = 1.0 / p.storage;
        for (j, &t) in tau.iter().enumerate() {
            let wt = w * t;
            let d = 1.0 + wt * wt;
            a1[(i, j + 1)] = wt * wt / d / p.storage; // Eq. 36 / E'_exp,i
            a2[(i, j)] = wt / d / p.loss; // Eq. 37 / E''_exp,i
        }
    }
    let ones = DVector::from_element(m, 1.0);
    let x1 = nnls(&a1, &ones);
    let x2 = nnls(&a2, &ones);
    let mut e = vec![x1[0]];
    e.extend((0..n).map(|k| ws * x1[k + 1] + wl * x2[k]));
    e
}

/// Step 6: joint Levenberg-Marquardt refinement of `ln E_k` and `ln τ_k`
/// of the kept branches on the residuals of Eq. 38, with `E∞` held at the
/// value of the long-term loop (so Eq. 39 stays satisfied), analytic
/// Jacobian. Returns the refined `[E∞, E_k...]` and τ (descending).
fn refine(
    moduli: &[f64],
    tau: &[f64],
    data: &[MasterPoint],
    lo: f64,
    hi: f64,
    iterations: usize,
) -> (Vec<f64>, Vec<f64>) {
    let n = tau.len();
    let m = data.len();
    let e_inf = moduli[0];
    let mut p: Vec<f64> = moduli[1..]
        .iter()
        .map(|e| e.ln())
        .chain(tau.iter().map(|t| t.ln()))
        .collect();
    let unpack = |p: &[f64]| {
        let mut e = vec![e_inf];
        e.extend(p[..n].iter().map(|x| x.exp()));
        let t: Vec<f64> = p[n..].iter().map(|x| x.exp()).collect();
        (e, t)
    };
    let (e, t) = unpack(&p);
    let mut r = relative_residuals(&e, &t, data);
    let mut lambda = 1e-3;
    for _ in 0..iterations {
        let (e, t) = unpack(&p);
        let mut jac = DMatrix::zeros(2 * m, 2 * n);
        for (i, d) in data.iter().enumerate() {
            let w = 2.0 * PI * d.frequency_hz;
            for k in 0..n {
                let x = w * t[k];
                let q = 1.0 + x * x;
                let ek = e[k + 1];
                jac[(i, k)] = ek * x * x / q / d.storage;
                jac[(m + i, k)] = ek * x / q / d.loss;
                jac[(i, n + k)] = ek * 2.0 * x * x / (q * q) / d.storage;
                jac[(m + i, n + k)] = ek * x * (1.0 - x * x) / (q * q) / d.loss;
            }
        }
        let f0 = r.norm_squared();
        let jtj = jac.transpose() * &jac;
        let jtr = jac.transpose() * &r;
        let mut improved = false;
        for _ in 0..10 {
            let mut a = jtj.clone();
            for k in 0..2 * n {
                a[(k, k)] += lambda * jtj[(k, k)].max(1e-12) + 1e-12;
            }
            if let Some(c) = a.cholesky() {
                let delta = c.solve(&(-&jtr));
                let mut trial: Vec<f64> = p
                    .iter()
                    .zip(delta.iter())
                    .map(|(x, d)| x + d.clamp(-2.0, 2.0))
                    .collect();
                for x in &mut trial[n..] {
                    *x = x.clamp(lo, hi);
                }
                let (te, tt) = unpack(&trial);
                let rt = relative_residuals(&te, &tt, data);
                if rt.norm_squared() < f0 {
                    p = trial;
                    r = rt;
                    lambda = (lambda / 3.0).max(1e-12);
                    improved = true;
                    break;
                }
            }
            lambda *= 4.0;
        }
        if !improved || f0 - r.norm_squared() < 1e-12 * f0 {
            break;
        }
    }
    let (e, t) = unpack(&p);
    // Sort branches by descending τ; merge exact duplicates.
    let mut idx: Vec<usize> = (0..n).collect();
    idx.sort_by(|&a, &b| t[b].total_cmp(&t[a]));
    let mut out_e = vec![e_inf];
    let mut out_t: Vec<f64> = Vec::new();
    for k in idx {
        if out_t.last() == Some(&t[k]) {
            *out_e.last_mut().expect("non-empty") += e[k + 1];
        } else {
            out_e.push(e[k + 1]);
            out_t.push(t[k]);
        }
    }
    (out_e, out_t)
}

/// Dense-grid start for the refinement: τ on a grid of 4 per decade over
/// `[e^lo, e^hi]`, one joint NNLS on the relative residuals with `E∞ =
/// e_inf`, then the closest neighbours (in ln τ) merged until at most `n`
/// branches remain (moduli added, ln τ modulus-weighted).
fn dense_start(
    data: &[MasterPoint],
    e_inf: f64,
    n: usize,
    lo: f64,
    hi: f64,
) -> (Vec<f64>, Vec<f64>) {
    let per = 4.0 / std::f64::consts::LN_10;
    let count = ((hi - lo) * per).ceil() as usize + 1;
    let grid: Vec<f64> = (0..count).map(|i| hi - i as f64 / per).collect();
    let m = data.len();
    let mut a = DMatrix::zeros(2 * m, count);
    let mut b = DVector::zeros(2 * m);
    for (i, d) in data.iter().enumerate() {
        let w = 2.0 * PI * d.frequency_hz;
        for (j, u) in grid.iter().enumerate() {
            let x = w * u.exp();
            let q = 1.0 + x * x;
            a[(i, j)] = x * x / q / d.storage;
            a[(m + i, j)] = x / q / d.loss;
        }
        b[i] = 1.0 - e_inf / d.storage;
        b[m + i] = 1.0;
    }
    let x = nnls(&a, &b);
    let mut br: Vec<(f64, f64)> = (0..count)
        .filter(|&j| x[j] > 0.0)
        .map(|j| (x[j], grid[j]))
        .collect();
    while br.len() > n {
        let k = (0..br.len() - 1)
            .min_by(|&i, &j| (br[i].1 - br[i + 1].1).total_cmp(&(br[j].1 - br[j + 1].1)))
            .expect("two branches");
        let (e1, u1) = br[k];
        let (e2, u2) = br.remove(k + 1);
        br[k] = (e1 + e2, (e1 * u1 + e2 * u2) / (e1 + e2));
    }
    let mut mo = vec![e_inf];
    mo.extend(br.iter().map(|b| b.0));
    (mo, br.iter().map(|b| b.1.exp()).collect())
}

/// A series after removal of zero branches and the long-term loop.
struct Finalized {
    /// `[E∞, E_k...]` of the kept branches.
    moduli: Vec<f64>,
    tau: Vec<f64>,
    iterations: usize,
}

/// Steps 3 and 5: drop branches with zero modulus, then the Eq. 39 loop
/// `γ_k ← f∞ γ_k`, renormalise, at fixed E0. `None` if E∞ = 0 or
/// `4 C10 (1 + ν) >= E0`.
fn finalize(
    moduli: &[f64],
    tau: &[f64],
    e_target: f64,
    params: &PronyFitParams,
) -> Option<Finalized> {
    let e0: f64 = moduli.iter().sum();
    if !(moduli[0] > 0.0 && e_target < e0) {
        return None;
    }
    let mut gamma_inf = moduli[0] / e0;
    let mut gamma = Vec::with_capacity(tau.len());
    let mut kept_tau = Vec::with_capacity(tau.len());
    for (&ek, &t) in moduli[1..].iter().zip(tau) {
        if ek > 1e-14 * e0 {
            gamma.push(ek / e0);
            kept_tau.push(t);
        }
    }
    let mut iterations = 0;
    loop {
        let f = gamma_inf * e0 / e_target;
        if (f - 1.0).abs() <= params.long_term_tol || iterations >= params.long_term_max_iter {
            break;
        }
        gamma.iter_mut().for_each(|g| *g *= f);
        let sum = gamma_inf + gamma.iter().sum::<f64>();
        gamma_inf /= sum;
        gamma.iter_mut().for_each(|g| *g /= sum);
        iterations += 1;
    }
    let mut m = vec![gamma_inf * e0];
    m.extend(gamma.iter().map(|g| g * e0));
    Some(Finalized {
        moduli: m,
        tau: kept_tau,
        iterations,
    })
}

/// The checks of [`fit_prony`] on its inputs; returns the normalised
/// weights `(w', w'')` and the long-term target `4 C10 (1 + ν)` of Eq. 39.
fn check_inputs(
    data: &[MasterPoint],
    params: &PronyFitParams,
) -> Result<(f64, f64, f64), IdentifyError> {
    let what = "Prony fit";
    let n = params.branches;
    if n == 0 {
        return Err(IdentifyError::new(what, "--branches must be at least 1"));
    }
    if data.len() < n + 1 {
        return Err(IdentifyError::new(
            what,
            format!(
                "{} master-curve points, need at least n + 1 = {} for {n} branches",
                data.len(),
                n + 1
            ),
        ));
    }
    for p in data {
        let ok = |v: f64| v.is_finite() && v > 0.0;
        if !(ok(p.frequency_hz) && ok(p.storage) && ok(p.loss)) {
            return Err(IdentifyError::new(
                what,
                format!(
                    "point f = {} Hz, E' = {}, E'' = {}: frequency and moduli must be finite and > 0",
                    p.frequency_hz, p.storage, p.loss
                ),
            ));
        }
    }
    let wsum = params.w_storage + params.w_loss;
    if !(params.w_storage >= 0.0 && params.w_loss >= 0.0 && wsum > 0.0) {
        return Err(IdentifyError::new(
            what,
            "weights w', w'' must be >= 0 with a positive sum",
        ));
    }
    let (ws, wl) = (params.w_storage / wsum, params.w_loss / wsum);
    let e_target = 4.0 * params.c10 * (1.0 + params.poisson);
    if !(e_target.is_finite() && e_target > 0.0) {
        return Err(IdentifyError::new(
            what,
            format!("C10 = {} must be > 0", params.c10),
        ));
    }
    Ok((ws, wl, e_target))
}

/// Step 4 of [`fit_prony`]: Levenberg-Marquardt on `u = ln τ_k` (each
/// clamped to `[lo, hi]`) with a forward-difference Jacobian of `residuals`,
/// for at most `iterations` steps; `u` is left at the best point found.
fn adapt_tau(
    u: &mut Vec<f64>,
    residuals: &dyn Fn(&[f64]) -> Option<DVector<f64>>,
    lo: f64,
    hi: f64,
    iterations: usize,
) {
    let n = u.len();
    let mut r = residuals(u);
    let mut lambda = 1e-2;
    for _ in 0..iterations {
        let Some(r0) = r.clone() else { break };
        let f0 = r0.norm_squared();
        let h = 1e-5;
        let mut jac = DMatrix::zeros(r0.len(), n);
        let mut ok = true;
        for k in 0..n {
            let mut up = u.clone();
            up[k] += h;
            match residuals(&up) {
                Some(rk) => jac.set_column(k, &((rk - &r0) / h)),
                None => ok = false,
            }
        }
        if !ok {
            break;
        }
        let jtj = jac.transpose() * &jac;
        let jtr = jac.transpose() * &r0;
        let mut improved = false;
        for _ in 0..8 {
            let mut a = jtj.clone();
            for k in 0..n {
                a[(k, k)] += lambda * jtj[(k, k)].max(1e-12);
            }
            let Some(delta) = a.cholesky().map(|c| c.solve(&(-&jtr))) else {
                lambda *= 4.0;
                continue;
            };
            let trial: Vec<f64> = u
                .iter()
                .zip(delta.iter())
                .map(|(x, d)| (x + d).clamp(lo, hi))
                .collect();
            if let Some(rt) = residuals(&trial) {
                if rt.norm_squared() < f0 {
                    *u = trial;
                    r = Some(rt);
                    lambda = (lambda / 3.0).max(1e-9);
                    improved = true;
                    break;
                }
            }
            lambda *= 4.0;
        }
        if !improved {
            break;
        }
        if let Some(rn) = &r {
            if f0 - rn.norm_squared() < 1e-10 * f0 {
                break;
            }
        }
    }
}

/// Fit a Prony series to a master curve (Eq. 33-39, steps in the module doc).
pub fn fit_prony(data: &[MasterPoint], params: &PronyFitParams) -> Result<PronyFit, IdentifyError> {
    let what = "Prony fit";
    let n = params.branches;
    let (ws, wl, e_target) = check_inputs(data, params)?;
    // Step 1: Eq. 33-34.
    let wmin = data
        .iter()
        .map(|p| p.frequency_hz)
        .fold(f64::INFINITY, f64::min)
        * 2.0
        * PI;
    let wmax = data.iter().map(|p| p.frequency_hz).fold(0.0, f64::max) * 2.0 * PI;
    if wmax <= wmin {
        return Err(IdentifyError::new(
            what,
            "the master curve needs more than one frequency",
        ));
    }
    let s_log = (wmax.log10() - wmin.log10()) / (2.0 * n as f64);
    let mut u: Vec<f64> = (1..=n)
        .map(|k| -(wmin.log10() + (2.0 * (k as f64 - 1.0) + 1.0) * s_log) * std::f64::consts::LN_10)
        .collect();
    let taus = |u: &[f64]| u.iter().map(|x| x.exp()).collect::<Vec<_>>();
    let error_initial = {
        let t = taus(&u);
        let e = solve_moduli(&t, data, ws, wl);
        error_moduli(&e, &t, data)
    };
    // Step 4: adapt τ. Objective: Eq. 38 of the series that is delivered,
    // i.e. after removal and the long-term loop (steps 3 and 5). E∞ is poorly
    // determined by a band that does not reach the low-frequency plateau, so
    // the loop moves it; optimising the τ_k for the corrected series lets the
    // branches carry the low-frequency storage modulus instead.
    // (Levenberg-Marquardt on ln τ_k, forward-difference
    // Jacobian of the relative residuals of Eq. 38, steps 2-3 and 5 inside).
    let lo = (1.0 / wmax).ln() - 2.0 * std::f64::consts::LN_10;
    let hi = (1.0 / wmin).ln() + 2.0 * std::f64::consts::LN_10;
    let residuals = |u: &[f64]| -> Option<DVector<f64>> {
        let t = taus(u);
        let e = solve_moduli(&t, data, ws, wl);
        let fin = finalize(&e, &t, e_target, params)?;
        Some(relative_residuals(&fin.moduli, &fin.tau, data))
    };
    adapt_tau(&mut u, &residuals, lo, hi, params.adapt_iterations);
    // Keep the τ descending (Table 2 order); equal τ are merged by the
    // systems (one of the two columns gets a zero modulus and is removed).
    u.sort_by(|a, b| b.total_cmp(a));
    let tau = taus(&u);
    let moduli = solve_moduli(&tau, data, ws, wl);
    let error_adapted = error_moduli(&moduli, &tau, data);
    let e0: f64 = moduli.iter().sum();
    if moduli[0] <= 0.0 {
        return Err(IdentifyError::new(
            what,
            "the fitted long-term modulus is zero: the master curve must reach towards the low-frequency plateau",
        ));
    }
    if e_target >= e0 {
        return Err(IdentifyError::new(
            what,
            format!(
                "4 C10 (1 + nu) = {e_target} MPa is not below the fitted E0 = {e0} MPa; check C10"
            ),
        ));
    }
    let to_prony = |m: &[f64], t: &[f64]| {
        let e0: f64 = m.iter().sum();
        Prony::new(m[1..].iter().map(|e| e / e0).collect(), t.to_vec())
            .map_err(|e| IdentifyError::new(what, format!("invalid series: {e}")))
    };
    let kept: Vec<usize> = (0..n).filter(|&k| moduli[k + 1] > 1e-14 * e0).collect();
    let removed = n - kept.len();
    let mut m1 = vec![moduli[0]];
    m1.extend(kept.iter().map(|&k| moduli[k + 1]));
    let t1: Vec<f64> = kept.iter().map(|&k| tau[k]).collect();
    let prony_fit1 = to_prony(&m1, &t1)?;
    let fin = finalize(&moduli, &tau, e_target, params)
        .ok_or_else(|| IdentifyError::new(what, "the long-term loop (Eq. 39) failed"))?;
    let error_paper = error_moduli(&fin.moduli, &fin.tau, data);
    let prony_paper = to_prony(&fin.moduli, &fin.tau)?;
    let (final_moduli, final_tau) = if params.refine {
        // Two starts: the paper's series, and a dense-grid NNLS series
        // (E∞ fixed at its Eq. 39 value) reduced to at most n branches.
        let a = refine(&fin.moduli, &fin.tau, data, lo, hi, params.adapt_iterations);
        let (dm, dt) = dense_start(data, e_target, n, lo, hi);
        let b = refine(&dm, &dt, data, lo, hi, params.adapt_iterations);
        if error_moduli(&b.0, &b.1, data) < error_moduli(&a.0, &a.1, data) {
            b
        } else {
            a
        }
    } else {
        (fin.moduli.clone(), fin.tau.clone())
    };
    let prony = to_prony(&final_moduli, &final_tau)?;
    let e0_final: f64 = final_moduli.iter().sum();
    let error_final = eq38_error(&prony, e0_final, data);
    let f_inf_initial = moduli[0] / e_target;
    let iterations = fin.iterations;
    Ok(PronyFit {
        prony,
        e0: e0_final,
        prony_fit1,
        prony_paper,
        e0_fit1: e0,
        error_initial,
        error_adapted,
        error_paper,
        error_final,
        f_inf_initial,
        long_term_iterations: iterations,
        removed,
    })
}
