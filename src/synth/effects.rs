//! Campaign-level lab data with ONE hidden effect (issue 13, item 6): the
//! friction and wear characteristics of a campaign (`friction.csv`,
//! `wear.csv`, `campaign.toml`, `material.toml`, no tests) over the paper's
//! 4 x 5 grid, from the baseline wear law times one effect the baseline does
//! not have. The effect is written only to the campaign's `truth.json`
//! ([`EffectTruth`]); the data files carry generic column descriptions like
//! the bundled campaign's, without the generating law.
//!
//! Baseline: Eq. (42), `Vdot_w = k_w Ddot_s^a_w`, with `Ddot_s = mu p A v`
//! (Eq. 59) and `Vdot_w`, `Ddot_s` of the WHOLE block as in
//! [`super::campaign`] (A = 30 x 20 mm^2). Per seed, a_w = 1 (half of the
//! seeds) or a_w uniform in 0.9..1.3, and
//! `k_w = K_W (Ddot_ref)^(1 - a_w)` with Ddot_ref = 1e5 N mm/s, so that the
//! rates stay those of the bundled campaign in the middle of the grid.
//! Friction: `mu` of [`super::campaign::mu_law`] with 1 % condition noise.
//!
//! Lab noise, per condition and repetition r = 1..5 (Section 3.1: five
//! conditioned samples): the run's friction `mu_r = mu (1 + 0.09 n)`, its
//! mass loss `rho k_w (mu_r p A v)^a_w g (L / v) (1 + 0.12 n)` with the
//! effect's factor g, n standard normal clipped to +-2.5; the files hold the
//! mean and the sample standard deviation over the repetitions
//! (`friction.csv` from its own five friction runs). The noise floor of the
//! log wear rate is therefore 0.12 / sqrt(5) = 5.37 % ([`NOISE_FLOOR`]).
//!
//! Effect kinds ([`EffectKind`]), each a factor g on the wear rate:
//! - `none`: g = 1;
//! - `recorded-covariate`: a column of wear.csv drives g, `exp(beta (x -
//!   x_ref))` or `1 + beta x`, x one of `temperature_rise_c` (from mu p v as
//!   in campaign.rs, 8 % scatter), `humidity_pct` (random per condition,
//!   30..70 %), `sheet_uses` (earlier tests on the abrasive sheet, 0..5,
//!   wear decaying with it);
//! - `condition`: a bump in ln v, `exp(A exp(-(ln(v / v0))^2 / 2 w^2))`, or
//!   a pressure threshold, `max(1, p / p_t)^c`; no extra column;
//! - `unrecorded`: as `recorded-covariate` through the temperature rise or
//!   the humidity, but the column is NOT written;
//! - `history`: a run-in, the wear rate decaying with the sliding distance
//!   to its steady value, `1 + A exp(-s / s0)`, averaged over the weighed
//!   distance L: `g = 1 + A (s0 / L) (1 - exp(-L / s0))`; L
//!   (`sliding_distance_mm`) is 5, 10, 20 or 40 runs x 200 mm per condition.
//!
//! Strength ([`Strength`]): the effect's amplitude is solved per campaign so
//! that the part of ln g the baseline cannot absorb (the RMS over the 20
//! conditions of ln g after a least-squares fit of ln k_w + a_w ln Ddot_s)
//! is 1 x ([`WEAK_EXCESS`]) or 4 x ([`STRONG_EXCESS`]) the noise floor.
//!
//! Columns that carry no effect (`batch`, `room_temp_c`, `track_id`, and
//! the covariates above when they are not the effect's) appear in some
//! campaigns as distractors, and `sliding_distance_mm` varies per condition
//! in some campaigns of every kind.

use super::campaign::{mu_law, temperature_law, K_W_MM2_PER_N, PRESSURES_MPA, VELOCITIES_MM_S};
use crate::rng::{mix64, Rng};
use serde::Serialize;
use std::collections::BTreeMap;
use std::fmt::Write;

/// Scatter of the friction coefficient per repetition (relative).
pub const FRICTION_SCATTER: f64 = 0.09;
/// Scatter of the mass loss per repetition (relative).
pub const WEAR_SCATTER: f64 = 0.12;
/// Repetitions per condition.
pub const REPETITIONS: u32 = 5;
/// Noise floor of the log wear rate of a condition's mean:
/// `WEAR_SCATTER / sqrt(REPETITIONS)`.
pub const NOISE_FLOOR: f64 = 0.12 / 2.236_067_977_499_79;
/// Unexplained part of a weak effect, in units of [`NOISE_FLOOR`].
pub const WEAK_EXCESS: f64 = 1.0;
/// Unexplained part of a strong effect, in units of [`NOISE_FLOOR`].
pub const STRONG_EXCESS: f64 = 4.0;
/// Reference frictional power of the a_w != 1 baselines, N mm/s.
pub const D_REF_N_MM_S: f64 = 1e5;
/// Block of the generated campaigns (as `lab-a`).
const LENGTH_MM: f64 = 30.0;
const WIDTH_MM: f64 = 20.0;
const HEIGHT_MM: f64 = 11.245;
const DENSITY: f64 = 1.12e-3;
const TRACK_MM: f64 = 200.0;

/// The kind of the hidden effect.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, clap::ValueEnum, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum EffectKind {
    /// No effect: the baseline law and the noise.
    None,
    /// A recorded extra column of wear.csv multiplies the wear rate.
    RecordedCovariate,
    /// A dependence on (p, v) beyond the power law; no extra column.
    Condition,
    /// A covariate drives the wear rate but its column is not written.
    Unrecorded,
    /// A run-in over the sliding distance (varying per condition).
    History,
}

impl EffectKind {
    /// Every kind.
    pub const ALL: [EffectKind; 5] = [
        EffectKind::None,
        EffectKind::RecordedCovariate,
        EffectKind::Condition,
        EffectKind::Unrecorded,
        EffectKind::History,
    ];

    /// The name on the command line and in truth.json.
    pub fn name(self) -> &'static str {
        match self {
            EffectKind::None => "none",
            EffectKind::RecordedCovariate => "recorded-covariate",
            EffectKind::Condition => "condition",
            EffectKind::Unrecorded => "unrecorded",
            EffectKind::History => "history",
        }
    }

    fn index(self) -> u64 {
        EffectKind::ALL.iter().position(|&k| k == self).unwrap_or(0) as u64
    }
}

/// The strength of the hidden effect.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, clap::ValueEnum, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Strength {
    /// Unexplained part = 1 x the noise floor.
    Weak,
    /// Unexplained part = 4 x the noise floor.
    Strong,
}

impl Strength {
    /// The target RMS of the unexplained part of ln g (relative wear rate).
    pub fn excess(self) -> f64 {
        match self {
            Strength::Weak => WEAK_EXCESS * NOISE_FLOOR,
            Strength::Strong => STRONG_EXCESS * NOISE_FLOOR,
        }
    }

    /// `weak` or `strong`.
    pub fn name(self) -> &'static str {
        match self {
            Strength::Weak => "weak",
            Strength::Strong => "strong",
        }
    }
}

/// The effect at one condition.
#[derive(Debug, Clone, Serialize)]
pub struct ConditionTruth {
    pub pressure_mpa: f64,
    pub velocity_mm_s: f64,
    pub sliding_distance_mm: f64,
    /// Noiseless frictional power of the whole block mu p A v, N mm/s.
    pub frictional_power_n_mm_s: f64,
    /// The effect's factor g on the wear rate.
    pub factor: f64,
    /// The covariate's value, if the effect has one.
    pub covariate: Option<f64>,
}

/// What generated the campaign: written only to `truth.json`.
#[derive(Debug, Clone, Serialize)]
pub struct EffectTruth {
    /// Campaign name (an opaque code, it does not name the effect).
    pub campaign: String,
    pub kind: EffectKind,
    pub strength: Strength,
    pub seed: u64,
    /// The covariate of the effect: a column name, `velocity_mm_s`,
    /// `pressure_mpa` or `sliding_distance_mm`; None for `none`.
    pub covariate: Option<String>,
    /// Whether the covariate is in the data files.
    pub recorded: bool,
    /// The file holding the covariate, if recorded.
    pub file: Option<String>,
    /// The factor g on the wear rate, as a formula of x (the covariate).
    pub form: String,
    /// The form's parameters.
    pub parameters: BTreeMap<String, f64>,
    /// Target RMS of the part of ln g the baseline cannot absorb.
    pub excess_target: f64,
    /// Achieved RMS of that part (noiseless).
    pub excess: f64,
    /// The noise floor of the log wear rate, [`NOISE_FLOOR`].
    pub noise_floor: f64,
    pub friction_scatter: f64,
    pub wear_scatter: f64,
    pub repetitions: u32,
    /// Baseline Eq. (42): k_w, mm^3/s per (N mm/s)^a_w (whole block).
    pub k_w: f64,
    pub a_w: f64,
    /// Extra columns of wear.csv, in file order.
    pub wear_extra_columns: Vec<String>,
    /// Extra columns of friction.csv, in file order.
    pub friction_extra_columns: Vec<String>,
    /// Extra columns that carry no effect.
    pub distractors: Vec<String>,
    /// Whether sliding_distance_mm varies over the conditions.
    pub distance_varies: bool,
    /// Per condition, in file order.
    pub conditions: Vec<ConditionTruth>,
}

impl EffectTruth {
    /// `truth.json` (pretty, with a trailing newline).
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("the truth serialises") + "\n"
    }
}

/// One generated campaign: the data files (relative path, text) and the truth.
pub type EffectFiles = Vec<(String, String)>;

/// Per-condition covariate values.
#[derive(Debug, Clone)]
struct Covariates {
    values: BTreeMap<&'static str, Vec<f64>>,
}

/// Description comment and decimals of an extra column.
fn column_info(name: &str) -> (&'static str, usize) {
    match name {
        "temperature_rise_c" => (
            "mean rise of the rubber temperature during the runs, degC",
            1,
        ),
        "humidity_pct" => ("relative humidity of the lab air during the runs, %", 1),
        "sheet_uses" => ("earlier tests run on the same abrasive sheet, -", 0),
        "batch" => ("compound batch the blocks were cut from, -", 0),
        "room_temp_c" => ("lab air temperature during the runs, degC", 1),
        "track_id" => ("position of the abrasive sheet on the track, -", 0),
        _ => ("-", 3),
    }
}

/// Columns that may appear as distractors.
const DISTRACTOR_POOL: [&str; 6] = [
    "batch",
    "room_temp_c",
    "track_id",
    "humidity_pct",
    "temperature_rise_c",
    "sheet_uses",
];

/// RMS of `y` after a least-squares fit of `c0 + c1 t` (the baseline's ln k_w
/// + a_w ln Ddot_s in log space).
pub fn unexplained_rms(y: &[f64], t: &[f64]) -> f64 {
    let n = y.len() as f64;
    let (mt, my) = (t.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let stt: f64 = t.iter().map(|a| (a - mt) * (a - mt)).sum();
    let sty: f64 = t.iter().zip(y).map(|(a, b)| (a - mt) * (b - my)).sum();
    let slope = if stt > 0.0 { sty / stt } else { 0.0 };
    let ss: f64 = t
        .iter()
        .zip(y)
        .map(|(a, b)| {
            let r = b - my - slope * (a - mt);
            r * r
        })
        .sum();
    (ss / n).sqrt()
}

/// Smallest theta in [0, hi] with `excess(theta) >= target` by bisection
/// (excess increasing); None if `excess(hi) < target`.
fn solve(target: f64, hi: f64, excess: impl Fn(f64) -> f64) -> Option<f64> {
    if excess(hi) < target {
        return None;
    }
    let (mut a, mut b) = (0.0, hi);
    for _ in 0..80 {
        let m = 0.5 * (a + b);
        if excess(m) < target {
            a = m;
        } else {
            b = m;
        }
    }
    Some(0.5 * (a + b))
}

fn clipped(rng: &mut Rng) -> f64 {
    rng.normal().clamp(-2.5, 2.5)
}

fn mean_std(x: &[f64]) -> (f64, f64) {
    let n = x.len() as f64;
    let m = x.iter().sum::<f64>() / n;
    let v = x.iter().map(|a| (a - m) * (a - m)).sum::<f64>() / (n - 1.0).max(1.0);
    (m, v.sqrt())
}

/// The effect on the conditions: (covariate, recorded, form, parameters,
/// ln g per condition).
struct Effect {
    covariate: Option<String>,
    recorded: bool,
    form: String,
    parameters: BTreeMap<String, f64>,
    log_g: Vec<f64>,
}

/// A log-linear effect `exp(beta (x - x_ref))` with beta solved for `target`.
fn exp_effect(name: &str, x: &[f64], t: &[f64], target: f64, sign: f64) -> Effect {
    let n = x.len() as f64;
    let x_ref = x.iter().sum::<f64>() / n;
    let unit = unexplained_rms(x, t);
    let beta = if unit > 0.0 {
        sign * target / unit
    } else {
        0.0
    };
    let mut parameters = BTreeMap::new();
    parameters.insert("beta".into(), beta);
    parameters.insert("x_ref".into(), x_ref);
    Effect {
        covariate: Some(name.into()),
        recorded: true,
        form: "exp(beta (x - x_ref))".into(),
        parameters,
        log_g: x.iter().map(|xi| beta * (xi - x_ref)).collect(),
    }
}

/// `1 + beta x` (x >= 0, beta > 0) if it can reach `target` with a factor up
/// to 11 over the range of x, else None.
fn linear_effect(name: &str, x: &[f64], t: &[f64], target: f64) -> Option<Effect> {
    let xmax = x.iter().cloned().fold(0.0, f64::max);
    if xmax <= 0.0 || x.iter().any(|&v| v < 0.0) {
        return None;
    }
    let lg = |beta: f64| -> Vec<f64> { x.iter().map(|xi| (1.0 + beta * xi).ln()).collect() };
    let beta = solve(target, 10.0 / xmax, |b| unexplained_rms(&lg(b), t))?;
    let mut parameters = BTreeMap::new();
    parameters.insert("beta".into(), beta);
    Some(Effect {
        covariate: Some(name.into()),
        recorded: true,
        form: "1 + beta x".into(),
        parameters,
        log_g: lg(beta),
    })
}

/// Generate the campaign of (`kind`, `strength`, `seed`): the data files
/// `campaign.toml`, `material.toml`, `friction.csv`, `wear.csv` (relative
/// path, text) and the truth (write it as `truth.json`, see
/// [`EffectTruth::to_json`]). Pure and deterministic per arguments; the
/// baseline, noise and distractors depend on the seed only, so the kinds
/// and strengths of one seed share them.
pub fn effect_campaign(
    kind: EffectKind,
    strength: Strength,
    seed: u64,
) -> (EffectFiles, EffectTruth) {
    let area = LENGTH_MM * WIDTH_MM;
    let mut law = Rng::derive(seed, 0xE100);
    let a_w = if law.uniform() < 0.5 {
        1.0
    } else {
        law.range(0.9, 1.3)
    };
    let k_w = K_W_MM2_PER_N * D_REF_N_MM_S.powf(1.0 - a_w);
    // conditions and their noiseless friction
    let mut cond = Vec::new();
    let mut fr = Rng::derive(seed, 0xE101);
    for &p in &PRESSURES_MPA {
        for &v in &VELOCITIES_MM_S {
            let mu = mu_law(p, v) * (1.0 + 0.01 * clipped(&mut fr));
            cond.push((p, v, mu));
        }
    }
    let n = cond.len();
    let t: Vec<f64> = cond
        .iter()
        .map(|(p, v, mu)| (mu * p * area * v).ln())
        .collect();
    // layout: distances, distractors, column order
    let mut lay = Rng::derive(seed, 0xE104);
    let distance_varies = kind == EffectKind::History || lay.uniform() < 0.4;
    let runs_choice = [5.0, 10.0, 20.0, 40.0];
    let dist: Vec<f64> = (0..n)
        .map(|_| {
            let k = lay.below(4);
            if distance_varies {
                runs_choice[k] * TRACK_MM
            } else {
                20.0 * TRACK_MM
            }
        })
        .collect();
    let n_distract = match lay.uniform() {
        u if u < 0.35 => 0,
        u if u < 0.75 => 1,
        _ => 2,
    };
    let mut pool: Vec<&str> = DISTRACTOR_POOL.to_vec();
    for i in (1..pool.len()).rev() {
        pool.swap(i, lay.below(i + 1));
    }
    let order_key: Vec<u64> = (0..8).map(|_| lay.next_u64()).collect();
    // covariates (all drawn, written only when used)
    let mut cv = Rng::derive(seed, 0xE103);
    let mut values: BTreeMap<&'static str, Vec<f64>> = BTreeMap::new();
    let mut col = |name: &'static str, f: &mut dyn FnMut(usize, &mut Rng) -> f64| {
        let v: Vec<f64> = (0..n).map(|i| f(i, &mut cv)).collect();
        values.insert(name, v);
    };
    col("temperature_rise_c", &mut |i, r| {
        let (p, v, mu) = cond[i];
        let x = temperature_law(p, v, mu) * (1.0 + 0.08 * clipped(r));
        (x * 10.0).round() / 10.0
    });
    col("humidity_pct", &mut |_, r| {
        (r.range(30.0, 70.0) * 10.0).round() / 10.0
    });
    col("sheet_uses", &mut |_, r| r.below(6) as f64);
    col("batch", &mut |_, r| 1.0 + r.below(3) as f64);
    col("room_temp_c", &mut |_, r| {
        (r.range(20.5, 24.5) * 10.0).round() / 10.0
    });
    col("track_id", &mut |_, r| 1.0 + r.below(4) as f64);
    let covs = Covariates { values };
    // the effect
    let target = strength.excess();
    let mut er = Rng::derive(seed ^ mix64(0xEFFE_C700 + kind.index()), 0xE105);
    let effect = match kind {
        EffectKind::None => Effect {
            covariate: None,
            recorded: false,
            form: "1".into(),
            parameters: BTreeMap::new(),
            log_g: vec![0.0; n],
        },
        EffectKind::RecordedCovariate | EffectKind::Unrecorded => {
            let names: &[&str] = if kind == EffectKind::RecordedCovariate {
                &["temperature_rise_c", "humidity_pct", "sheet_uses"]
            } else {
                &["temperature_rise_c", "humidity_pct"]
            };
            let name = names[er.below(names.len())];
            let x = &covs.values[name];
            let want_linear = name != "sheet_uses" && er.uniform() < 0.5;
            let sign = match name {
                "sheet_uses" => -1.0,
                "humidity_pct" if er.uniform() < 0.5 => -1.0,
                _ => 1.0,
            };
            let lin = if want_linear && sign > 0.0 {
                linear_effect(name, x, &t, target)
            } else {
                None
            };
            let mut e = lin.unwrap_or_else(|| exp_effect(name, x, &t, target, sign));
            e.recorded = kind == EffectKind::RecordedCovariate;
            e
        }
        EffectKind::Condition => {
            if er.uniform() < 0.5 {
                let v0 = er.range(40f64.ln(), 1500f64.ln()).exp();
                let w = 1.0;
                let bump: Vec<f64> = cond
                    .iter()
                    .map(|(_, v, _)| (-(v / v0).ln().powi(2) / (2.0 * w * w)).exp())
                    .collect();
                let amp = target / unexplained_rms(&bump, &t);
                let mut parameters = BTreeMap::new();
                parameters.insert("amplitude".into(), amp);
                parameters.insert("v0_mm_s".into(), v0);
                parameters.insert("width_ln".into(), w);
                Effect {
                    covariate: Some("velocity_mm_s".into()),
                    recorded: true,
                    form: "exp(amplitude exp(-(ln(x / v0))^2 / (2 width^2)))".into(),
                    parameters,
                    log_g: bump.iter().map(|b| amp * b).collect(),
                }
            } else {
                let pt = er.range(0.6, 1.1);
                let ramp: Vec<f64> = cond
                    .iter()
                    .map(|(p, _, _)| (p / pt).max(1.0).ln())
                    .collect();
                let c = target / unexplained_rms(&ramp, &t);
                let mut parameters = BTreeMap::new();
                parameters.insert("exponent".into(), c);
                parameters.insert("p_threshold_mpa".into(), pt);
                Effect {
                    covariate: Some("pressure_mpa".into()),
                    recorded: true,
                    form: "max(1, x / p_threshold)^exponent".into(),
                    parameters,
                    log_g: ramp.iter().map(|r| c * r).collect(),
                }
            }
        }
        EffectKind::History => {
            let s0 = er.range(600.0, 2000.0);
            let f: Vec<f64> = dist
                .iter()
                .map(|l| s0 / l * (1.0 - (-l / s0).exp()))
                .collect();
            let lg = |a: f64| -> Vec<f64> { f.iter().map(|fi| (a * fi).ln_1p()).collect() };
            let a = solve(target, 50.0, |a| unexplained_rms(&lg(a), &t)).unwrap_or(50.0);
            let mut parameters = BTreeMap::new();
            parameters.insert("amplitude".into(), a);
            parameters.insert("s0_mm".into(), s0);
            Effect {
                covariate: Some("sliding_distance_mm".into()),
                recorded: true,
                form: "1 + amplitude (s0 / x) (1 - exp(-x / s0))".into(),
                parameters,
                log_g: lg(a),
            }
        }
    };
    let excess = unexplained_rms(&effect.log_g, &t);
    // extra columns: the recorded effect covariate (if a column) and distractors
    let effect_col = effect
        .covariate
        .clone()
        .filter(|c| DISTRACTOR_POOL.contains(&c.as_str()));
    let distractors: Vec<String> = pool
        .iter()
        .filter(|c| Some(c.to_string()) != effect_col)
        .take(n_distract)
        .map(|c| c.to_string())
        .collect();
    let mut wear_extra: Vec<String> = distractors.clone();
    if let (Some(c), true) = (&effect_col, effect.recorded) {
        wear_extra.push(c.clone());
    }
    let key = |c: &String| {
        let i = DISTRACTOR_POOL.iter().position(|d| d == c).unwrap_or(0);
        order_key[i]
    };
    wear_extra.sort_by_key(key);
    let friction_extra: Vec<String> = distractors
        .iter()
        .filter(|c| c.as_str() == "room_temp_c")
        .cloned()
        .collect();
    // repetitions
    let mut fx = Rng::derive(seed, 0xE106);
    let mut wx = Rng::derive(seed, 0xE102);
    let rho = DENSITY;
    let mut friction_lines = Vec::with_capacity(n);
    let mut wear_lines = Vec::with_capacity(n);
    let mut conditions = Vec::with_capacity(n);
    for (i, &(p, v, mu)) in cond.iter().enumerate() {
        let g = effect.log_g[i].exp();
        let l = dist[i];
        let fmu: Vec<f64> = (0..REPETITIONS)
            .map(|_| mu * (1.0 + FRICTION_SCATTER * clipped(&mut fx)))
            .collect();
        let mut wmu = Vec::new();
        let mut mass = Vec::new();
        for _ in 0..REPETITIONS {
            let mu_r = mu * (1.0 + FRICTION_SCATTER * clipped(&mut wx));
            let rate = k_w * (mu_r * p * area * v).powf(a_w) * g;
            let m = 1000.0 * rho * rate * l / v * (1.0 + WEAR_SCATTER * clipped(&mut wx));
            wmu.push(mu_r);
            mass.push(m);
        }
        let (fm, fs) = mean_std(&fmu);
        let (wm, _) = mean_std(&wmu);
        let (mm, ms) = mean_std(&mass);
        let mut fl = format!("{p:.1},{v:.0},{fm:.4},{fs:.4},{REPETITIONS}");
        for c in &friction_extra {
            // the friction runs' own lab air temperature
            let x = covs.values[c.as_str()][(i + 7) % n];
            let _ = write!(fl, ",{x:.1}");
        }
        friction_lines.push(fl);
        let mut wl = format!("{p:.1},{v:.0},{l:.0},{mm:.2},{ms:.2},{REPETITIONS},{wm:.4}");
        for c in &wear_extra {
            let x = covs.values[c.as_str()][i];
            let d = column_info(c).1;
            let _ = write!(wl, ",{x:.d$}");
        }
        wear_lines.push(wl);
        conditions.push(ConditionTruth {
            pressure_mpa: p,
            velocity_mm_s: v,
            sliding_distance_mm: l,
            frictional_power_n_mm_s: mu * p * area * v,
            factor: g,
            covariate: effect.covariate.as_deref().map(|c| match c {
                "velocity_mm_s" => v,
                "pressure_mpa" => p,
                "sliding_distance_mm" => l,
                other => covs.values[other][i],
            }),
        });
    }
    let name = format!(
        "lab-{:06x}",
        mix64(seed ^ mix64(0x5EED + 31 * kind.index() + 7 * strength as u64)) & 0xFF_FFFF
    );
    let files = vec![
        ("campaign.toml".to_string(), campaign_toml(&name)),
        (
            "material.toml".to_string(),
            super::campaign::material_toml(DENSITY),
        ),
        (
            "friction.csv".to_string(),
            friction_csv(&friction_extra, &friction_lines),
        ),
        (
            "wear.csv".to_string(),
            wear_csv(&wear_extra, &wear_lines, distance_varies),
        ),
    ];
    let truth = EffectTruth {
        campaign: name,
        kind,
        strength,
        seed,
        covariate: effect.covariate,
        recorded: effect.recorded,
        file: if effect.recorded && kind != EffectKind::None {
            Some("wear.csv".into())
        } else {
            None
        },
        form: effect.form,
        parameters: effect.parameters,
        excess_target: if kind == EffectKind::None {
            0.0
        } else {
            target
        },
        excess,
        noise_floor: NOISE_FLOOR,
        friction_scatter: FRICTION_SCATTER,
        wear_scatter: WEAR_SCATTER,
        repetitions: REPETITIONS,
        k_w,
        a_w,
        wear_extra_columns: wear_extra,
        friction_extra_columns: friction_extra,
        distractors,
        distance_varies,
        conditions,
    };
    (files, truth)
}

/// `campaign.toml` of a generated campaign (the rig and block of `lab-a`).
fn campaign_toml(name: &str) -> String {
    format!(
        "# Campaign {name}: one rubber compound on grit-60 sand paper (synthetic lab data).\n\
         \n\
         [block]\n\
         length_mm = {LENGTH_MM:.3}             # block length along the sliding direction, mm (> 0)\n\
         width_mm = {WIDTH_MM:.3}              # block width (depth into the side photo), mm (> 0)\n\
         height_mm = {HEIGHT_MM:.3}             # initial block height, mm (> 0; <= 10-12 to limit distortion)\n\
         density_g_per_mm3 = {DENSITY:e}  # rubber density, g/mm^3 (~1e-3)\n\
         \n\
         [rig]\n\
         abrasive_track_mm = {TRACK_MM:.1}      # abrasive (sand paper) distance per run, mm (> 0)\n\
         acceleration_mm_s2 = 49050.0   # acceleration on the aluminium run-up, mm/s^2 (> 0; 5 g)\n\
         mu_aluminium = 0.35             # mean friction on the aluminium run-up sheet, - (0..1)\n\
         aluminium_track_mm = 100.0     # optional: run-up length on aluminium before the abrasive track, mm (>= 0)\n\
         \n\
         [material]\n\
         file = \"material.toml\"         # Yeoh + generalized Maxwell parameters (path relative to this folder)\n"
    )
}

fn extra_comments(s: &mut String, extra: &[String]) {
    for c in extra {
        let _ = writeln!(s, "# {c}: {}", column_info(c).0);
    }
}

fn header(s: &mut String, base: &str, extra: &[String]) {
    s.push_str(base);
    for c in extra {
        s.push(',');
        s.push_str(c);
    }
    s.push('\n');
}

/// `friction.csv` with the bundled campaign's column descriptions.
fn friction_csv(extra: &[String], lines: &[String]) -> String {
    let mut s = String::from(super::campaign::FRICTION_HEADER);
    extra_comments(&mut s, extra);
    header(
        &mut s,
        "pressure_mpa,velocity_mm_s,mu,mu_std,repetitions",
        extra,
    );
    for l in lines {
        s.push_str(l);
        s.push('\n');
    }
    s
}

/// `wear.csv` with the bundled campaign's column descriptions.
fn wear_csv(extra: &[String], lines: &[String], distance_varies: bool) -> String {
    let mut s = String::from(
        "# Quasi-steady wear characteristic on grit-60 sand paper (synthetic).\n\
         # pressure_mpa: mean contact pressure, N/mm^2\n\
         # velocity_mm_s: sliding velocity, mm/s\n",
    );
    s.push_str(if distance_varies {
        "# sliding_distance_mm: abrasive distance over which mass_loss_mg was weighed, mm (runs x 200 mm)\n"
    } else {
        "# sliding_distance_mm: abrasive distance over which mass_loss_mg was weighed, mm (20 runs x 200 mm)\n"
    });
    s.push_str(
        "# mass_loss_mg: mean mass loss over the repetitions, mg\n\
         # mass_loss_std_mg: standard deviation of the mass loss over the repetitions, mg\n\
         # repetitions: number of conditioned blocks tested, -\n\
         # mu: coefficient of friction measured in the same runs, -\n",
    );
    extra_comments(&mut s, extra);
    header(
        &mut s,
        "pressure_mpa,velocity_mm_s,sliding_distance_mm,mass_loss_mg,mass_loss_std_mg,repetitions,mu",
        extra,
    );
    for l in lines {
        s.push_str(l);
        s.push('\n');
    }
    s
}
