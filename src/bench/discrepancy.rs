//! `treadwear bench loop`: the false-positive rate of the discrepancy loop
//! on null campaigns, and its wall time.
//!
//! A null campaign is the paper's 4 x 5 (p, v) grid of Section 3.1
//! (A = 30 x 20 mm², μ = 1.25 - 0.3 p + 0.02 ln v) whose wear rate is the
//! pure power law of Eq. 42, V̇ = k_w Ḋ^a_w (k_w = 3e-5, a_w = 1.05), times
//! lab noise: ln V̇ of each mean scatters with σ_i = 5.4 % x U(0.7, 1.3)
//! (12 % per repetition, 5 repetitions), and σ_i is stated as
//! mass_loss_std_mg / √repetitions. Two recorded covariates that carry no
//! effect: `temp_like`, which follows μ p v as a temperature rise does
//! (1.7 + 1.425 (μ p v)^0.35, 3 % scatter: correlated with the law's Ḋ, the
//! hard case), and `independent`, uniform in [10, 30]. The loop's nominal
//! family-wise level per round is `--level`; the benchmark prints the
//! fraction of campaigns where anything was selected, with its binomial
//! standard error, and the loop's wall time.
//!
//! `--confusion`: the acceptance measurement of issue 13 at campaign level
//! ([`confusion`]). For every hidden-effect kind of
//! [`crate::synth::effects`] x both strengths x `--confusion-seeds` seeds,
//! and the null kind `none` over `--null-seeds` seeds, the campaign is
//! written to a temporary folder ([`write_effect_campaign`]), the loop runs
//! on it as `treadwear loop` does ([`loop_campaign`]) and what it selected is
//! scored against `truth.json` ([`score`]):
//! - `recorded-covariate`, `condition`, `history`: **correct** when the
//!   FIRST selected effect's covariate is the truth's covariate (the column
//!   name; `velocity_mm_s` for the bump in ln v, `pressure_mpa` for the
//!   pressure threshold, `sliding_distance_mm` for the run-in), **wrong
//!   covariate** when it is another one, **nothing found** when nothing is
//!   selected;
//! - `unrecorded`: the truth's column is absent, so **correct** means no
//!   recorded column (an extra column of wear.csv/friction.csv or
//!   `sliding_distance_mm`) is selected AND the loop reports unattributed
//!   scatter or a residual trend; **wrong covariate** when a recorded column
//!   is selected (the effect forced onto a distractor); **nothing found**
//!   otherwise (a condition or derived covariate may then have absorbed it
//!   as a proxy: counted apart as `proxy`);
//! - `none`: **correct** when nothing is selected ("no effect found"),
//!   **wrong covariate** otherwise.
//!
//! Errors: the loop's leave-one-condition-out relative RMS error is the
//! held-out error; "CV after ≤ before" is checked on every campaign, and
//! "held-out after ≤ 1.2 x noise floor" on every campaign whose effect was
//! found (scored correct with a selected effect, `unrecorded` excluded), the noise floor being the loop's own estimate
//! (RMS over the conditions of mass_loss_std_mg / mass_loss_mg /
//! √repetitions, `noise_floor` of loop.json).

use crate::discrepancy::{run_loop, CampaignData, Condition, DiscrepancyReport, LoopParams};
use crate::error::{Error, Result};
use crate::pipeline::discrepancy::{loop_campaign, SLIDING_DISTANCE};
use crate::pipeline::samples::write_effect_campaign;
use crate::rng::Rng;
use crate::synth::effects::{EffectKind, EffectTruth, Strength};
use std::path::PathBuf;
use std::time::Instant;

/// Arguments of `treadwear bench loop`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Number of null campaigns (one seed each).
    #[arg(long, default_value_t = 200)]
    pub seeds: u64,
    /// Permutations per test.
    #[arg(long, default_value_t = 199)]
    pub permutations: usize,
    /// Family-wise level per round.
    #[arg(long, default_value_t = 0.05)]
    pub level: f64,
    /// Instead: the confusion measurement on generated hidden-effect
    /// campaigns (issue 13 acceptance, scoring rules in docs/discrepancy.md).
    #[arg(long)]
    pub confusion: bool,
    /// With --confusion: seeds per effect kind and strength.
    #[arg(long, default_value_t = 3)]
    pub confusion_seeds: u64,
    /// With --confusion: seeds of the null kind `none`.
    #[arg(long, default_value_t = 30)]
    pub null_seeds: u64,
}

/// A null campaign for `seed` (see the module documentation).
pub fn null_campaign(seed: u64) -> CampaignData {
    let mut rng = Rng::derive(seed, 0x4c4f4f50);
    let mut out = Vec::new();
    for p in [0.4, 0.8, 1.2, 1.6] {
        for v in [10.0f64, 50.0, 100.0, 1000.0, 3000.0] {
            let mu = 1.25 - 0.3 * p + 0.02 * v.ln();
            let d = mu * p * 600.0 * v;
            let sigma = 0.054 * rng.range(0.7, 1.3);
            let rate = 3.0e-5 * d.powf(1.05) * (sigma * rng.normal()).exp();
            let temp = (1.7 + 1.425 * (mu * p * v).powf(0.35)) * (1.0 + 0.03 * rng.normal());
            let indep = rng.range(10.0, 30.0);
            out.push(Condition {
                label: format!("p = {p}, v = {v}"),
                pressure_mpa: p,
                velocity_mm_s: v,
                mu,
                frictional_power_n_mm_s: d,
                wear_rate_mm3_s: rate,
                log_sigma: Some(sigma),
                covariates: vec![temp, indep],
            });
        }
    }
    CampaignData::new(out, vec!["temp_like".into(), "independent".into()])
        .expect("the null campaign is valid")
}

/// How the loop's selection compares with the truth ([`score`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Outcome {
    /// The right covariate (or, for `none`, nothing; for `unrecorded`,
    /// no recorded column and an unattributed note).
    Correct,
    /// Another covariate.
    Wrong,
    /// Nothing selected (and, for `unrecorded`, no unattributed note).
    Nothing,
}

/// One scored campaign of the confusion measurement.
#[derive(Debug, Clone)]
pub struct Scored {
    /// The generated campaign's truth.
    pub truth: EffectTruth,
    /// What the loop selected, `covariate:form`, in order.
    pub selected: Vec<String>,
    /// The outcome.
    pub outcome: Outcome,
    /// Whether an unattributed note (scatter or trend) was reported.
    pub unattributed: bool,
    /// `unrecorded`: a condition or derived covariate selected (a proxy).
    pub proxy: bool,
    /// Leave-one-condition-out relative RMS error, before (baseline) and after.
    pub cv_before: f64,
    /// After the selected effects.
    pub cv_after: f64,
    /// The loop's noise-floor estimate.
    pub noise_floor: Option<f64>,
    /// Loop wall time, s.
    pub wall_s: f64,
}

impl Scored {
    /// CV error after ≤ before (1e-12 slack).
    pub fn cv_ok(&self) -> bool {
        self.cv_after <= self.cv_before * (1.0 + 1e-12)
    }

    /// Whether the effect was found: correct with a selection, the kind
    /// not `unrecorded` (there the effect can only be reported, and a
    /// selected proxy is not the effect).
    pub fn found(&self) -> bool {
        self.outcome == Outcome::Correct
            && !self.selected.is_empty()
            && self.truth.kind != EffectKind::Unrecorded
    }

    /// Held-out error after ≤ 1.2 x the loop's noise floor (None without it).
    pub fn floor_ok(&self) -> Option<bool> {
        self.noise_floor.map(|f| self.cv_after <= 1.2 * f)
    }
}

/// Score the loop's report against the truth (rules in the module docs).
pub fn score(truth: &EffectTruth, r: &DiscrepancyReport) -> (Outcome, bool) {
    let sel = r.selected();
    let recorded = |c: &str| {
        c == SLIDING_DISTANCE
            || truth.wear_extra_columns.iter().any(|x| x == c)
            || truth.friction_extra_columns.iter().any(|x| x == c)
            || c.strip_prefix("friction.")
                .is_some_and(|x| truth.friction_extra_columns.iter().any(|y| y == x))
    };
    match truth.kind {
        EffectKind::None => (
            if sel.is_empty() {
                Outcome::Correct
            } else {
                Outcome::Wrong
            },
            false,
        ),
        EffectKind::Unrecorded => {
            let forced = sel.iter().any(|e| recorded(&e.covariate));
            let proxy = !forced && !sel.is_empty();
            let o = if forced {
                Outcome::Wrong
            } else if !r.unattributed.is_empty() {
                Outcome::Correct
            } else {
                Outcome::Nothing
            };
            (o, proxy)
        }
        _ => {
            let o = match sel.first() {
                None => Outcome::Nothing,
                Some(e) if Some(&e.covariate) == truth.covariate.as_ref() => Outcome::Correct,
                Some(_) => Outcome::Wrong,
            };
            (o, false)
        }
    }
}

/// Generate the campaign (kind, strength, seed) in a temporary folder, run
/// the loop on it and score it.
pub fn score_campaign(
    kind: EffectKind,
    strength: Strength,
    seed: u64,
    params: &LoopParams,
) -> Result<Scored> {
    let dir = std::env::temp_dir().join(format!(
        "treadwear-confusion-{}-{}-{}-{seed}",
        std::process::id(),
        kind.name(),
        strength.name()
    ));
    let _ = std::fs::remove_dir_all(&dir);
    let res = (|| -> Result<Scored> {
        let truth = write_effect_campaign(kind, strength, seed, &dir)?;
        let out = loop_campaign(&dir, params, None)?;
        let r = &out.report;
        let (outcome, proxy) = score(&truth, r);
        Ok(Scored {
            selected: r
                .selected()
                .iter()
                .map(|e| format!("{}:{}", e.covariate, e.form.name()))
                .collect(),
            outcome,
            unattributed: !r.unattributed.is_empty(),
            proxy,
            cv_before: r.baseline.cv_rel_rmse,
            cv_after: r.model.cv_rel_rmse,
            noise_floor: r.noise_floor,
            wall_s: out.wall_s,
            truth,
        })
    })();
    let _ = std::fs::remove_dir_all(&dir);
    res.map_err(|e| Error::context(PathBuf::from(&dir).display().to_string(), e))
}

/// The confusion measurement: every effect kind but `none` x both strengths
/// x seeds `0..seeds`, then `none` x `0..null_seeds` (strength weak: the
/// strength does not matter without an effect).
pub fn confusion(seeds: u64, null_seeds: u64, params: &LoopParams) -> Result<Vec<Scored>> {
    let mut out = Vec::new();
    for kind in EffectKind::ALL {
        if kind == EffectKind::None {
            continue;
        }
        for strength in [Strength::Weak, Strength::Strong] {
            for seed in 0..seeds {
                let p = LoopParams {
                    seed,
                    ..params.clone()
                };
                out.push(score_campaign(kind, strength, seed, &p)?);
            }
        }
    }
    for seed in 0..null_seeds {
        let p = LoopParams {
            seed,
            ..params.clone()
        };
        out.push(score_campaign(EffectKind::None, Strength::Weak, seed, &p)?);
    }
    Ok(out)
}

fn pct_of(k: usize, n: usize) -> String {
    if n == 0 {
        "-".into()
    } else {
        format!("{k}/{n} = {:.0} %", 100.0 * k as f64 / n as f64)
    }
}

/// The printed confusion table and summary of [`confusion`]'s results.
pub fn confusion_text(rows: &[Scored], params: &LoopParams, wall_s: f64) -> String {
    let mut s = String::new();
    s.push_str(&format!(
        "# discrepancy loop, confusion on generated hidden-effect campaigns (treadwear samples effect), {} permutations, level {}\n",
        params.permutations, params.level
    ));
    s.push_str(&format!(
        "{:<26} {:>8} {:>15} {:>14} {:>4}\n",
        "kind / strength", "correct", "wrong covariate", "nothing found", "n"
    ));
    let mut groups: Vec<(EffectKind, Option<Strength>)> = Vec::new();
    for r in rows {
        let g = (
            r.truth.kind,
            (r.truth.kind != EffectKind::None).then_some(r.truth.strength),
        );
        if !groups.contains(&g) {
            groups.push(g);
        }
    }
    for (kind, strength) in &groups {
        let g: Vec<&Scored> = rows
            .iter()
            .filter(|r| {
                r.truth.kind == *kind && (strength.is_none() || Some(r.truth.strength) == *strength)
            })
            .collect();
        let count = |o: Outcome| g.iter().filter(|r| r.outcome == o).count();
        let label = match strength {
            Some(st) => format!("{} / {}", kind.name(), st.name()),
            None => format!("{} (null)", kind.name()),
        };
        s.push_str(&format!(
            "{:<26} {:>8} {:>15} {:>14} {:>4}\n",
            label,
            count(Outcome::Correct),
            count(Outcome::Wrong),
            count(Outcome::Nothing),
            g.len()
        ));
    }
    s.push('\n');
    let effect: Vec<&Scored> = rows
        .iter()
        .filter(|r| r.truth.kind != EffectKind::None)
        .collect();
    let null: Vec<&Scored> = rows
        .iter()
        .filter(|r| r.truth.kind == EffectKind::None)
        .collect();
    for st in [Strength::Strong, Strength::Weak] {
        let g: Vec<&&Scored> = effect.iter().filter(|r| r.truth.strength == st).collect();
        let c = g.iter().filter(|r| r.outcome == Outcome::Correct).count();
        s.push_str(&format!(
            "correct, {} effects (all kinds): {}\n",
            st.name(),
            pct_of(c, g.len())
        ));
    }
    let nc = null
        .iter()
        .filter(|r| r.outcome == Outcome::Correct)
        .count();
    s.push_str(&format!(
        "\"no effect found\" on null campaigns: {}\n",
        pct_of(nc, null.len())
    ));
    let cv = rows.iter().filter(|r| r.cv_ok()).count();
    s.push_str(&format!(
        "CV error after <= before: {}\n",
        pct_of(cv, rows.len())
    ));
    let found: Vec<&Scored> = rows.iter().filter(|r| r.found()).collect();
    let fl = found.iter().filter(|r| r.floor_ok() == Some(true)).count();
    s.push_str(&format!(
        "held-out (leave-one-condition-out) error after <= 1.2 x the loop's noise floor, campaigns whose effect was found: {}\n",
        pct_of(fl, found.len())
    ));
    let mut by_cov: Vec<(String, usize)> = Vec::new();
    for r in null.iter().filter(|r| r.outcome != Outcome::Correct) {
        let c = r.selected[0].split(':').next().unwrap_or("").to_string();
        match by_cov.iter_mut().find(|(n, _)| *n == c) {
            Some(x) => x.1 += 1,
            None => by_cov.push((c, 1)),
        }
    }
    if !by_cov.is_empty() {
        let list: Vec<String> = by_cov.iter().map(|(c, k)| format!("{c} {k}")).collect();
        s.push_str(&format!(
            "  false positives on null campaigns by first selected covariate: {}\n",
            list.join(", ")
        ));
    }
    let nf = null.iter().filter(|r| r.floor_ok() == Some(true)).count();
    s.push_str(&format!(
        "  reference: null campaigns (the baseline is the true law) with held-out error <= 1.2 x noise floor: {}\n",
        pct_of(nf, null.len())
    ));
    let proxies = rows.iter().filter(|r| r.proxy).count();
    if proxies > 0 {
        s.push_str(&format!(
            "unrecorded campaigns where a condition/derived covariate was selected (proxy): {proxies}\n"
        ));
    }
    s.push_str(
        "
per campaign that is not correct or misses an error target:\n",
    );
    for r in rows {
        let bad = r.outcome != Outcome::Correct
            || !r.cv_ok()
            || (r.found() && r.floor_ok() != Some(true));
        if !bad {
            continue;
        }
        s.push_str(&format!(
            "  {} / {} seed {}: truth {} ({}), selected [{}], unattributed {}, CV {:.2} % -> {:.2} %, floor {}\n",
            r.truth.kind.name(),
            r.truth.strength.name(),
            r.truth.seed,
            r.truth.covariate.as_deref().unwrap_or("-"),
            r.truth.form,
            r.selected.join(", "),
            if r.unattributed { "yes" } else { "no" },
            100.0 * r.cv_before,
            100.0 * r.cv_after,
            r.noise_floor
                .map(|f| format!("{:.2} %", 100.0 * f))
                .unwrap_or_else(|| "-".into())
        ));
    }
    let mut t: Vec<f64> = rows.iter().map(|r| r.wall_s).collect();
    t.sort_by(f64::total_cmp);
    if !t.is_empty() {
        s.push_str(&format!(
            "
wall time: {:.1} s for {} campaigns (generation, reading and loop); loop median {:.1} ms, max {:.1} ms\n",
            wall_s,
            rows.len(),
            1e3 * t[t.len() / 2],
            1e3 * t[t.len() - 1]
        ));
    }
    s
}

/// Run the benchmark.
pub fn run(a: &Args) -> Result<()> {
    if a.confusion {
        let params = LoopParams {
            permutations: a.permutations,
            level: a.level,
            ..Default::default()
        };
        let t = Instant::now();
        let rows = confusion(a.confusion_seeds, a.null_seeds, &params)?;
        print!(
            "{}",
            confusion_text(&rows, &params, t.elapsed().as_secs_f64())
        );
        return Ok(());
    }
    let mut positives = 0usize;
    let mut by_cov: Vec<(String, usize)> = Vec::new();
    let mut times = Vec::new();
    let mut unattributed = 0usize;
    for seed in 0..a.seeds {
        let data = null_campaign(seed);
        let params = LoopParams {
            permutations: a.permutations,
            level: a.level,
            seed,
            ..Default::default()
        };
        let t = Instant::now();
        let r = run_loop(&data, &params)?;
        times.push(t.elapsed().as_secs_f64());
        if !r.unattributed.is_empty() {
            unattributed += 1;
        }
        if let Some(e) = r.selected().first() {
            positives += 1;
            match by_cov.iter_mut().find(|(n, _)| *n == e.covariate) {
                Some(x) => x.1 += 1,
                None => by_cov.push((e.covariate.clone(), 1)),
            }
        }
    }
    let n = a.seeds as f64;
    let rate = positives as f64 / n;
    let se = (rate * (1.0 - rate) / n).sqrt();
    times.sort_by(f64::total_cmp);
    println!(
        "# discrepancy loop on {} null campaigns (20 conditions, pure power law + lab noise, 2 covariates without effect), {} permutations, level {}",
        a.seeds, a.permutations, a.level
    );
    println!(
        "false-positive rate: {positives} of {} = {:.1} % ± {:.1} % (nominal {:.0} %, ratio {:.2})",
        a.seeds,
        100.0 * rate,
        100.0 * se,
        100.0 * a.level,
        rate / a.level
    );
    for (c, k) in &by_cov {
        println!("  selected {c}: {k}");
    }
    println!(
        "campaigns with an unattributed residual note: {unattributed} of {}",
        a.seeds
    );
    println!(
        "loop wall time: median {:.2} ms, max {:.2} ms",
        1e3 * times[times.len() / 2],
        1e3 * times[times.len() - 1]
    );
    Ok(())
}
