//! The loop: baseline -> candidates -> cross-validated selection that can
//! say no -> the extended law, and what it could not attribute.
//!
//! 1. **Baseline** (Eq. 42 identified as in Section 3.2, Eq. 59-62, but in
//!    log space): ln V̇_i = ln k_w + a_w ln Ḋ_i, weighted by the repetition
//!    noise 1/σ_i² of ln V̇_i where every condition gives it.
//! 2. **Candidates**, built from the data: every recorded covariate (by its
//!    header name), the conditions `pressure_mpa`, `velocity_mm_s`, the
//!    derived `mu` and `frictional_power` = μ p v, each in every [`Form`]
//!    that applies, fitted jointly with k_w, a_w (and the effects already
//!    selected) by linear least squares. A constant covariate is skipped, the
//!    log forms of a covariate with values ≤ 0 are skipped, a term already in
//!    the model's span (the power law of μ p v is a_w itself) is dropped;
//!    each with a note.
//! 3. **Score**: leave-one-condition-out RMS of ln(V̇_meas/V̇_pred) (the
//!    relative error to first order), `cv_rel_rmse`; the improvement of a
//!    candidate is 1 - cv / cv_ref against the model it extends.
//! 4. **Significance**: the Freedman-Lane residual permutation test. The
//!    residuals of the model without the candidate, standardised by the
//!    noise, are permuted across conditions and added back to its fit; every
//!    candidate of the round is refitted and cross-validated on the permuted
//!    data; the largest improvement over all candidates of the round is the
//!    permutation statistic (the max-statistic, or single-step Westfall-Young,
//!    correction for the multiple candidates). The adjusted p-value of a
//!    candidate is (1 + #{max ≥ its improvement}) / (1 + permutations). The
//!    best candidate is accepted when its improvement is positive and its
//!    adjusted p ≤ the level.
//! 5. **Forward selection**: after an acceptance, the remaining covariates
//!    are tried again on the extended model; the loop stops when nothing
//!    passes (or at `max_effects`). One effect per covariate.
//! 6. **What is left**: residual trends of the final model against every
//!    covariate and the file order (|correlation| with the covariate and with
//!    its square, max-statistic permutation test over the checks), and, with
//!    the repetition noise, whether the residual scatter exceeds it
//!    (χ² = Σ (e_i/σ_i)² on n - k degrees of freedom).

use super::data::CampaignData;
use super::effect::{sig, Covariate, Effect, Form};
use super::linear::{rms, Design};
use super::stats::{chi2_upper_tail, correlation, permutation};
use super::DiscrepancyError;
use crate::rng::Rng;

/// Settings of the loop.
#[derive(Debug, Clone, PartialEq)]
pub struct LoopParams {
    /// Permutations per significance test (≥ 19).
    pub permutations: usize,
    /// Family-wise level of each round's test, in (0, 1).
    pub level: f64,
    /// Seed of the permutations ([`crate::rng::Rng`]).
    pub seed: u64,
    /// Most effects added.
    pub max_effects: usize,
}

impl Default for LoopParams {
    fn default() -> Self {
        LoopParams {
            permutations: 199,
            level: 0.05,
            seed: 1,
            max_effects: 3,
        }
    }
}

/// The baseline law, Eq. 42 fitted in log space.
#[derive(Debug, Clone, PartialEq)]
pub struct Baseline {
    /// k_w (mm³/s per (N mm/s)^a_w).
    pub k_w: f64,
    /// a_w.
    pub a_w: f64,
    /// Leave-one-condition-out relative RMS error.
    pub cv_rel_rmse: f64,
    /// In-sample relative RMS error.
    pub rel_rmse: f64,
}

/// The law with its selected effects, V̇ = k_w Ḋ^a_w Π f_j(x_j).
#[derive(Debug, Clone, PartialEq)]
pub struct Model {
    /// k_w at the effects' references x0.
    pub k_w: f64,
    /// a_w.
    pub a_w: f64,
    /// The effects, fitted jointly with k_w and a_w.
    pub effects: Vec<Effect>,
    /// Leave-one-condition-out relative RMS error.
    pub cv_rel_rmse: f64,
    /// In-sample relative RMS error.
    pub rel_rmse: f64,
}

/// One candidate effect as scored in one round.
#[derive(Debug, Clone, PartialEq)]
pub struct CandidateScore {
    /// Selection round (1 = against the baseline).
    pub round: usize,
    /// `covariate:form`.
    pub name: String,
    /// The covariate's name.
    pub covariate: String,
    /// The form.
    pub form: Form,
    /// The effect fitted jointly with the law.
    pub effect: Effect,
    /// k_w re-fitted with the effect.
    pub k_w: f64,
    /// a_w re-fitted with the effect.
    pub a_w: f64,
    /// Leave-one-condition-out relative RMS error of the extended law.
    pub cv_rel_rmse: f64,
    /// 1 - cv_rel_rmse / (the round's reference cv_rel_rmse).
    pub improvement: f64,
    /// Permutation p-value, adjusted for the round's candidates (max-statistic).
    pub p_value: f64,
    /// Whether the loop added it.
    pub accepted: bool,
    /// A remark (a parameter absorbed by the law).
    pub note: Option<String>,
}

/// Something in the residual that the loop could not attribute to a
/// recorded covariate.
#[derive(Debug, Clone, PartialEq)]
pub struct Unattributed {
    /// `trend` (against a covariate or the file order) or `scatter`
    /// (beyond the repetition noise).
    pub kind: String,
    /// The covariate (or `file order`, or empty for scatter).
    pub against: String,
    /// Adjusted p-value of the check.
    pub p_value: f64,
    /// One sentence.
    pub message: String,
}

/// What the loop found.
#[derive(Debug, Clone, PartialEq)]
pub struct DiscrepancyReport {
    /// Number of conditions.
    pub n_conditions: usize,
    /// The baseline law.
    pub baseline: Baseline,
    /// Every candidate of every round, ranked within a round (best first).
    pub candidates: Vec<CandidateScore>,
    /// The final law (the baseline when nothing was selected).
    pub model: Model,
    /// RMS of the repetition noise σ_i of ln V̇ (the error floor), if given.
    pub noise_floor: Option<f64>,
    /// The significance test, in words.
    pub test: String,
    /// The candidate covariates (for plots).
    pub covariates: Vec<Covariate>,
    /// In-sample ln residuals of the baseline, per condition.
    pub residuals_before: Vec<f64>,
    /// In-sample ln residuals of the final law, per condition.
    pub residuals_after: Vec<f64>,
    /// What was skipped and why.
    pub notes: Vec<String>,
    /// What the residual still shows that no candidate explains.
    pub unattributed: Vec<Unattributed>,
    /// One sentence.
    pub verdict: String,
}

impl DiscrepancyReport {
    /// The selected effects.
    pub fn selected(&self) -> &[Effect] {
        &self.model.effects
    }
}

/// A candidate's design in one round.
struct Candidate {
    covariate: usize,
    form: Form,
    x0: f64,
    kept: Vec<bool>,
    new_columns: Vec<Vec<f64>>,
    design: Design,
    note: Option<String>,
}

/// The covariates of the campaign: recorded columns first, then the test
/// conditions and the derived quantities; a constant one is skipped with a
/// note.
fn covariates(data: &CampaignData, notes: &mut Vec<String>) -> Vec<Covariate> {
    let c = data.conditions();
    let mut all: Vec<Covariate> = data
        .covariate_names()
        .iter()
        .enumerate()
        .map(|(j, name)| Covariate {
            name: name.clone(),
            kind: "recorded".into(),
            values: c.iter().map(|c| c.covariates[j]).collect(),
        })
        .collect();
    type Value = fn(&super::Condition) -> f64;
    let built: [(&str, &str, Value); 4] = [
        ("pressure_mpa", "condition", |c| c.pressure_mpa),
        ("velocity_mm_s", "condition", |c| c.velocity_mm_s),
        ("mu", "derived", |c| c.mu),
        ("frictional_power", "derived (μ p v)", |c| {
            c.mu * c.pressure_mpa * c.velocity_mm_s
        }),
    ];
    for (name, kind, f) in built {
        if all.iter().any(|a| a.name == name) {
            continue;
        }
        all.push(Covariate {
            name: name.into(),
            kind: kind.into(),
            values: c.iter().map(f).collect(),
        });
    }
    all.retain(|cv| {
        let lo = cv.values.iter().cloned().fold(f64::INFINITY, f64::min);
        let hi = cv.values.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
        let constant = hi - lo <= 1e-12 * hi.abs().max(lo.abs());
        if constant {
            notes.push(format!(
                "covariate '{}' is constant ({} in all {} conditions): skipped",
                cv.name,
                sig(lo),
                cv.values.len()
            ));
        }
        !constant
    });
    all
}

/// The candidates of a round: every form of every covariate not yet used,
/// with the columns already in the model's span dropped.
#[allow(clippy::too_many_arguments)]
fn candidates(
    covs: &[Covariate],
    used: &[usize],
    columns: &[Vec<f64>],
    model: &Design,
    sw: &[f64],
    labels: &[String],
    notes: Option<&mut Vec<String>>,
) -> Vec<Candidate> {
    let n = sw.len();
    let mut local = Vec::new();
    let mut out = Vec::new();
    for (ci, cov) in covs.iter().enumerate() {
        if used.contains(&ci) {
            continue;
        }
        let nonpositive = cov.values.iter().position(|&x| x <= 0.0);
        for form in Form::ALL {
            let name = format!("{}:{}", cov.name, form.name());
            if form.needs_positive() {
                if let Some(i) = nonpositive {
                    local.push(format!(
                        "{name} skipped: '{}' is {} at {} (the {} form needs x > 0)",
                        cov.name,
                        sig(cov.values[i]),
                        labels[i],
                        form.name()
                    ));
                    continue;
                }
            }
            let x0 = form.reference(&cov.values);
            let cols = form.columns(x0, &cov.values);
            let mut kept = Vec::new();
            let mut new_columns = Vec::new();
            for col in cols {
                let inside = model.spans(&col);
                kept.push(!inside);
                if !inside {
                    new_columns.push(col);
                }
            }
            if new_columns.is_empty() {
                local.push(format!(
                    "{name} skipped: the form is already in the law (its term lies in the span of ln k_w, a_w ln Ḋ and the selected effects)"
                ));
                continue;
            }
            let k = columns.len() + new_columns.len();
            if n < k + 2 {
                local.push(format!(
                    "{name} skipped: {k} parameters need at least {} conditions for leave-one-out, the campaign has {n}",
                    k + 2
                ));
                continue;
            }
            let mut all = columns.to_vec();
            all.extend(new_columns.iter().cloned());
            let Some(design) = Design::new(&all, sw) else {
                local.push(format!(
                    "{name} skipped: its terms and the law's are linearly dependent"
                ));
                continue;
            };
            let absorbed: Vec<&str> = form
                .param_names()
                .iter()
                .zip(&kept)
                .filter(|(_, k)| !**k)
                .map(|(p, _)| *p)
                .collect();
            let note = (!absorbed.is_empty()).then(|| {
                format!(
                    "{} absorbed by the law (its term is already in the model); reported as 0",
                    absorbed.join(", ")
                )
            });
            out.push(Candidate {
                covariate: ci,
                form,
                x0,
                kept,
                new_columns,
                design,
                note,
            });
        }
    }
    if let Some(notes) = notes {
        notes.extend(local);
    }
    out
}

/// The effect of candidate `c` from the coefficients of its design (its own
/// columns are the last ones).
fn effect_of(c: &Candidate, covs: &[Covariate], coef: &[f64]) -> Effect {
    let mut k = coef.len() - c.new_columns.len();
    let mut p = [0.0; 2];
    for (i, kept) in c.kept.iter().enumerate() {
        if *kept {
            p[i] = coef[k];
            k += 1;
        }
    }
    Effect {
        covariate: covs[c.covariate].name.clone(),
        form: c.form,
        x0: c.x0,
        b: p[0],
        c: p[1],
    }
}

/// Run the loop on a campaign (see the module documentation).
///
/// Errors: fewer than 3 conditions (from [`CampaignData::new`]), all
/// conditions at the same frictional power, or bad settings.
pub fn run_loop(
    data: &CampaignData,
    params: &LoopParams,
) -> Result<DiscrepancyReport, DiscrepancyError> {
    if params.permutations < 19 {
        return Err(DiscrepancyError::new(format!(
            "{} permutations: give at least 19 (p-values below 0.05 need 19)",
            params.permutations
        )));
    }
    if !(params.level > 0.0 && params.level < 1.0) {
        return Err(DiscrepancyError::new(format!(
            "level {} must lie in (0, 1)",
            params.level
        )));
    }
    let cond = data.conditions();
    let n = cond.len();
    let labels: Vec<String> = cond.iter().map(|c| c.label.clone()).collect();
    let y = data.log_rates();
    let mut notes = Vec::new();
    let (sw, noise_floor) = match data.log_sigmas() {
        Some(s) => (s.iter().map(|s| 1.0 / s).collect::<Vec<_>>(), Some(rms(&s))),
        None => {
            let given = cond.iter().filter(|c| c.log_sigma.is_some()).count();
            notes.push(if given > 0 {
                format!("mass_loss_std_mg given for {given} of {n} conditions: the fit is unweighted and the noise floor unknown")
            } else {
                "no mass_loss_std_mg: the fit is unweighted and the noise floor unknown".into()
            });
            (vec![1.0; n], None)
        }
    };
    let covs = covariates(data, &mut notes);
    let mut columns: Vec<Vec<f64>> = vec![
        vec![1.0; n],
        cond.iter()
            .map(|c| c.frictional_power_n_mm_s.ln())
            .collect(),
    ];
    let base = Design::new(&columns, &sw).ok_or_else(|| {
        DiscrepancyError::new(
            "all conditions have the same frictional power μ p A v: a_w of Eq. 42 cannot be identified",
        )
    })?;
    let beta = base.coef(&y);
    let residuals_before = base.residuals(&y);
    let baseline = Baseline {
        k_w: beta[0].exp(),
        a_w: beta[1],
        cv_rel_rmse: base.loo_rmse(&y),
        rel_rmse: rms(&residuals_before),
    };

    let mut rng = Rng::derive(params.seed, 0x100);
    let mut scores: Vec<CandidateScore> = Vec::new();
    let mut used: Vec<usize> = Vec::new();
    let mut chosen: Vec<(usize, Form, f64, Vec<bool>)> = Vec::new();
    let mut n_candidates = Vec::new();
    let mut perm = Vec::with_capacity(n);
    let mut y_star = vec![0.0; n];
    for round in 1..=params.max_effects {
        let m0 = Design::new(&columns, &sw).expect("the model's design was checked when extended");
        let cv0 = m0.loo_rmse(&y);
        if cv0 < 1e-10 {
            notes.push(format!(
                "round {round}: the law fits the data exactly (CV error {cv0:.1e}): nothing left to explain"
            ));
            break;
        }
        let cands = candidates(
            &covs,
            &used,
            &columns,
            &m0,
            &sw,
            &labels,
            (round == 1).then_some(&mut notes),
        );
        if cands.is_empty() {
            break;
        }
        n_candidates.push(cands.len());
        let t_obs: Vec<f64> = cands
            .iter()
            .map(|c| 1.0 - c.design.loo_rmse(&y) / cv0)
            .collect();
        // Freedman-Lane: permute the standardised residuals of the reduced model.
        let e0 = m0.residuals(&y);
        let fit0: Vec<f64> = y.iter().zip(&e0).map(|(y, e)| y - e).collect();
        let eps: Vec<f64> = e0.iter().zip(&sw).map(|(e, s)| e * s).collect();
        let mut exceed = vec![0usize; cands.len()];
        for _ in 0..params.permutations {
            permutation(&mut rng, n, &mut perm);
            for i in 0..n {
                y_star[i] = fit0[i] + eps[perm[i]] / sw[i];
            }
            let cv0s = m0.loo_rmse(&y_star);
            let t_max = cands
                .iter()
                .map(|c| 1.0 - c.design.loo_rmse(&y_star) / cv0s)
                .fold(f64::NEG_INFINITY, f64::max);
            for (j, t) in t_obs.iter().enumerate() {
                if t_max >= *t {
                    exceed[j] += 1;
                }
            }
        }
        let p: Vec<f64> = exceed
            .iter()
            .map(|e| (1 + e) as f64 / (1 + params.permutations) as f64)
            .collect();
        let best = (0..cands.len())
            .max_by(|&a, &b| t_obs[a].total_cmp(&t_obs[b]))
            .expect("at least one candidate");
        let accept = t_obs[best] > 0.0 && p[best] <= params.level;
        let mut round_scores: Vec<CandidateScore> = cands
            .iter()
            .enumerate()
            .map(|(j, c)| {
                let coef = c.design.coef(&y);
                let effect = effect_of(c, &covs, &coef);
                CandidateScore {
                    round,
                    name: format!("{}:{}", effect.covariate, c.form.name()),
                    covariate: effect.covariate.clone(),
                    form: c.form,
                    effect,
                    k_w: coef[0].exp(),
                    a_w: coef[1],
                    cv_rel_rmse: c.design.loo_rmse(&y),
                    improvement: t_obs[j],
                    p_value: p[j],
                    accepted: accept && j == best,
                    note: c.note.clone(),
                }
            })
            .collect();
        round_scores.sort_by(|a, b| a.cv_rel_rmse.total_cmp(&b.cv_rel_rmse));
        scores.extend(round_scores);
        if !accept {
            break;
        }
        let c = &cands[best];
        let mut also: Vec<String> = Vec::new();
        for (j, o) in cands.iter().enumerate() {
            let name = &covs[o.covariate].name;
            if o.covariate != c.covariate && p[j] <= params.level && !also.contains(name) {
                also.push(name.clone());
            }
        }
        if !also.is_empty() {
            let r: Vec<String> = also
                .iter()
                .map(|a| {
                    let v = &covs.iter().find(|x| &x.name == a).expect("listed").values;
                    format!("{a} (r = {:.2})", correlation(v, &covs[c.covariate].values))
                })
                .collect();
            notes.push(format!(
                "round {round}: also significant alone, but less predictive than {}: {}; these covariates are correlated with it in this campaign, so the data separate them only by the cross-validated error",
                covs[c.covariate].name,
                r.join(", ")
            ));
        }
        used.push(c.covariate);
        columns.extend(c.new_columns.iter().cloned());
        chosen.push((c.covariate, c.form, c.x0, c.kept.clone()));
    }

    // The final law, all effects re-fitted jointly.
    let fin = Design::new(&columns, &sw).expect("checked when extended");
    let coef = fin.coef(&y);
    let mut k = 2;
    let effects: Vec<Effect> = chosen
        .iter()
        .map(|(ci, form, x0, kept)| {
            let mut p = [0.0; 2];
            for (i, kp) in kept.iter().enumerate() {
                if *kp {
                    p[i] = coef[k];
                    k += 1;
                }
            }
            Effect {
                covariate: covs[*ci].name.clone(),
                form: *form,
                x0: *x0,
                b: p[0],
                c: p[1],
            }
        })
        .collect();
    let residuals_after = fin.residuals(&y);
    let model = Model {
        k_w: coef[0].exp(),
        a_w: coef[1],
        effects,
        cv_rel_rmse: fin.loo_rmse(&y),
        rel_rmse: rms(&residuals_after),
    };
    let unattributed = leftovers(
        &covs,
        &used,
        &fin.loo_residuals(&y),
        &residuals_after,
        &sw,
        noise_floor.is_some(),
        columns.len(),
        params,
        &mut notes,
    );
    let max_c = n_candidates.iter().max().copied().unwrap_or(0);
    let test = format!(
        "Freedman-Lane residual permutation test of the leave-one-condition-out improvement, {} permutations (seed {}), max-statistic over the {} candidates of each round, family-wise level {}",
        params.permutations, params.seed, max_c, params.level
    );
    let verdict = verdict(
        &baseline,
        &model,
        &scores,
        &unattributed,
        noise_floor,
        params,
    );
    Ok(DiscrepancyReport {
        n_conditions: n,
        baseline,
        candidates: scores,
        model,
        noise_floor,
        test,
        covariates: covs,
        residuals_before,
        residuals_after,
        notes,
        unattributed,
        verdict,
    })
}

/// Residual trends left against each covariate and the file order, and
/// scatter beyond the repetition noise.
#[allow(clippy::too_many_arguments)]
fn leftovers(
    covs: &[Covariate],
    used: &[usize],
    loo: &[f64],
    resid: &[f64],
    sw: &[f64],
    weighted: bool,
    k: usize,
    params: &LoopParams,
    notes: &mut Vec<String>,
) -> Vec<Unattributed> {
    let n = resid.len();
    let mut out = Vec::new();
    let mut checks: Vec<(String, Vec<f64>, Vec<f64>)> = Vec::new();
    let mut add = |name: String, t: Vec<f64>| {
        let m = t.iter().sum::<f64>() / t.len() as f64;
        let sq = t.iter().map(|x| (x - m) * (x - m)).collect();
        checks.push((name, t, sq));
    };
    for (i, c) in covs.iter().enumerate() {
        if used.contains(&i) {
            continue;
        }
        let t = if c.values.iter().all(|&x| x > 0.0) {
            c.values.iter().map(|x| x.ln()).collect()
        } else {
            c.values.clone()
        };
        add(c.name.clone(), t);
    }
    add("file order".into(), (0..n).map(|i| i as f64).collect());
    let e: Vec<f64> = if loo.iter().all(|x| x.is_finite()) {
        loo.to_vec()
    } else {
        resid.to_vec()
    };
    let stat = |e: &[f64], ch: &(String, Vec<f64>, Vec<f64>)| {
        correlation(e, &ch.1).abs().max(correlation(e, &ch.2).abs())
    };
    let obs: Vec<f64> = checks.iter().map(|c| stat(&e, c)).collect();
    let mut rng = Rng::derive(params.seed, 0x200);
    let mut perm = Vec::new();
    let mut exceed = vec![0usize; checks.len()];
    let mut ep = vec![0.0; n];
    for _ in 0..params.permutations {
        permutation(&mut rng, n, &mut perm);
        for i in 0..n {
            ep[i] = e[perm[i]];
        }
        let m = checks
            .iter()
            .map(|c| stat(&ep, c))
            .fold(f64::NEG_INFINITY, f64::max);
        for (j, o) in obs.iter().enumerate() {
            if m >= *o {
                exceed[j] += 1;
            }
        }
    }
    for (j, ch) in checks.iter().enumerate() {
        let p = (1 + exceed[j]) as f64 / (1 + params.permutations) as f64;
        if p <= params.level {
            let lin = correlation(&e, &ch.1);
            let quad = correlation(&e, &ch.2);
            let shape = if lin.abs() >= quad.abs() {
                format!(
                    "a {} trend (r = {:.2})",
                    if lin > 0.0 { "rising" } else { "falling" },
                    lin
                )
            } else {
                format!("a curvature (r with the squared deviation = {quad:.2})")
            };
            out.push(Unattributed {
                kind: "trend".into(),
                against: ch.0.clone(),
                p_value: p,
                message: format!(
                    "the residual shows {shape} against {} (permutation p = {}, max-statistic over {} checks) that no single candidate form explains significantly",
                    ch.0,
                    sig(p),
                    checks.len()
                ),
            });
        }
    }
    if weighted {
        let chi2: f64 = resid.iter().zip(sw).map(|(e, s)| (e * s).powi(2)).sum();
        let dof = (n - k) as f64;
        let p_hi = chi2_upper_tail(chi2, dof);
        let ratio = (chi2 / dof).sqrt();
        if p_hi <= params.level {
            out.push(Unattributed {
                kind: "scatter".into(),
                against: String::new(),
                p_value: p_hi,
                message: format!(
                    "the residual scatter is {:.2}x the repetition noise (χ²/dof = {:.2} on {} dof, p = {}): part of the wear rate varies with something not recorded, or the noise is understated",
                    ratio,
                    chi2 / dof,
                    dof,
                    sig(p_hi)
                ),
            });
        } else if 1.0 - p_hi <= params.level {
            notes.push(format!(
                "the residual scatter is only {ratio:.2}x the stated repetition noise (χ²/dof = {:.2}): mass_loss_std_mg / √repetitions overstates the noise of the means",
                chi2 / dof
            ));
        }
    }
    out
}

fn verdict(
    baseline: &Baseline,
    model: &Model,
    scores: &[CandidateScore],
    left: &[Unattributed],
    noise: Option<f64>,
    params: &LoopParams,
) -> String {
    let floor = noise
        .map(|s| format!(" (noise floor {:.1} %)", 100.0 * s))
        .unwrap_or_default();
    let rest = if left.is_empty() {
        String::new()
    } else {
        format!(
            "; not attributed: {}",
            left.iter()
                .map(|u| if u.kind == "trend" {
                    format!("a residual trend against {}", u.against)
                } else {
                    "scatter beyond the repetition noise".to_string()
                })
                .collect::<Vec<_>>()
                .join(", ")
        )
    };
    if model.effects.is_empty() {
        let best = scores
            .iter()
            .filter(|s| s.round == 1)
            .max_by(|a, b| a.improvement.total_cmp(&b.improvement));
        let why = match best {
            Some(b) => format!(
                "the best candidate, {}, improves the cross-validated error by {:.1} % at p = {} > {}",
                b.name,
                100.0 * b.improvement,
                sig(b.p_value),
                params.level
            ),
            None => "there was no candidate to try".into(),
        };
        format!(
            "No effect found: the power law (CV error {:.1} %{floor}) is not improved beyond chance by any recorded covariate or test condition ({why}){rest}.",
            100.0 * baseline.cv_rel_rmse
        )
    } else {
        let eff: Vec<String> = model
            .effects
            .iter()
            .map(|e| format!("{} ({})", e.covariate, e.form.name()))
            .collect();
        format!(
            "Effect found: the wear rate depends on {} beyond the power law; the cross-validated error falls from {:.1} % to {:.1} %{floor}{rest}.",
            eff.join(" and "),
            100.0 * baseline.cv_rel_rmse,
            100.0 * model.cv_rel_rmse
        )
    }
}
