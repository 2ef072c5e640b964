//! `treadwear loop`: a campaign's wear.csv -> the discrepancy loop
//! (`src/discrepancy/`) -> `loop.json`, `wear_extended.toml`, `loop.html`.
//!
//! The wear characteristic is read as for the wear-law fit
//! ([`read_wear_data`], Eq. 59-60), with wear.csv's extra numeric columns
//! kept as covariates; the loop itself is the pure stage
//! [`crate::discrepancy::run_loop`]. Its wall time is measured here.

use crate::config::FrictionTable;
use crate::discrepancy::{
    run_loop, CampaignData, Condition, DiscrepancyReport, Effect, Form, LoopParams,
};
use crate::error::{Error, Result};
use crate::io::OutDir;
use crate::pipeline::fit::{read_wear_data, sig, WearData};
use crate::pipeline::wear::LawSource;
use crate::report::{panels, Plot, Scale, Series, Style, PALETTE};
use serde_json::{json, Map, Value};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Outcome of [`loop_campaign`].
#[derive(Debug, Clone)]
pub struct LoopOutput {
    /// The wear data read.
    pub data: WearData,
    /// The loop's report.
    pub report: DiscrepancyReport,
    /// Wall time of the loop itself (all candidates, CV and permutations), s.
    pub wall_s: f64,
    /// `loop.json`.
    pub json: Value,
    /// `wear_extended.toml`.
    pub toml: String,
    /// Files written (none without an output folder).
    pub files: Vec<PathBuf>,
    /// The test level (empty unless run).
    pub tests: Vec<crate::pipeline::test_loop::TestLoopEntry>,
}

/// Name of the sliding-distance candidate ([`campaign_data`]).
pub use crate::wear::extension::SLIDING_DISTANCE;

/// The loop's view of a campaign's wear data: one [`Condition`] per row of
/// wear.csv, labelled `wear.csv:LINE`, with its recorded covariates and,
/// when it varies over the rows, wear.csv's `sliding_distance_mm` (the
/// distance L over which a condition's mass loss was weighed: a run-in or
/// any history effect shows against it) as one more covariate, unless an
/// extra column already has that name.
pub fn campaign_data(data: &WearData) -> Result<CampaignData> {
    let ls: Vec<f64> = data
        .conditions
        .iter()
        .map(|c| c.sliding_distance_mm)
        .collect();
    let varies = ls
        .iter()
        .any(|&l| (l - ls[0]).abs() > 1e-9 * l.abs().max(ls[0].abs()));
    let with_l =
        !ls.is_empty() && varies && !data.covariate_names.iter().any(|n| n == SLIDING_DISTANCE);
    let mut names = data.covariate_names.clone();
    if with_l {
        names.push(SLIDING_DISTANCE.into());
    }
    let conditions = data
        .conditions
        .iter()
        .map(|c| Condition {
            label: format!("{}:{}", data.wear_file.display(), c.line),
            pressure_mpa: c.pressure_mpa,
            velocity_mm_s: c.velocity_mm_s,
            mu: c.mu,
            frictional_power_n_mm_s: c.point.frictional_power_n_mm_s,
            wear_rate_mm3_s: c.point.wear_rate_mm3_s,
            log_sigma: c
                .mass_loss_std_mg
                .map(|s| s / c.mass_loss_mg / c.repetitions.unwrap_or(1.0).max(1.0).sqrt()),
            covariates: {
                let mut x = c.covariates.clone();
                if with_l {
                    x.push(c.sliding_distance_mm);
                }
                x
            },
        })
        .collect();
    CampaignData::new(conditions, names)
        .map_err(|e| Error::context(data.wear_file.display().to_string(), e))
}

/// Add friction.csv's extra numeric columns as covariates of the wear
/// conditions, matched by (p, v) (relative tolerance 1e-9): named as in
/// friction.csv, or `friction.NAME` when wear.csv has a column of that name.
/// When some wear condition has no friction row at its (p, v), the columns
/// are not used and a note says so. Without friction.csv nothing changes.
pub fn add_friction_covariates(campaign: &Path, data: &mut WearData) -> Result<()> {
    let path = campaign.join("friction.csv");
    if !path.is_file() {
        return Ok(());
    }
    let table = FrictionTable::read(&path)?;
    data.notes.extend(table.notes.iter().cloned());
    if table.extra_columns.is_empty() {
        return Ok(());
    }
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-9 * a.abs().max(b.abs());
    let mut rows = Vec::with_capacity(data.conditions.len());
    for c in &data.conditions {
        match table.rows.iter().find(|r| {
            close(r.pressure_mpa, c.pressure_mpa) && close(r.velocity_mm_s, c.velocity_mm_s)
        }) {
            Some(r) => rows.push(r),
            None => {
                data.notes.push(format!(
                    "{}: extra columns {} not used as covariates: no row at (p = {}, v = {}) of {}:{}",
                    path.display(),
                    table.extra_columns.join(", "),
                    c.pressure_mpa,
                    c.velocity_mm_s,
                    data.wear_file.display(),
                    c.line
                ));
                return Ok(());
            }
        }
    }
    for name in &table.extra_columns {
        let taken = data.covariate_names.contains(name);
        data.covariate_names.push(if taken {
            format!("friction.{name}")
        } else {
            name.clone()
        });
    }
    for (c, r) in data.conditions.iter_mut().zip(rows) {
        c.covariates.extend(r.extra.iter().cloned());
    }
    Ok(())
}

/// The value of a recorded covariate (a column of wear.csv, or of
/// friction.csv as [`add_friction_covariates`] names it) at the condition
/// (p, v): the mean over wear.csv's rows at that condition (relative
/// tolerance 1e-6), with where it came from. An error when the campaign
/// does not record the column or has no row at (p, v): an extension on a
/// recorded covariate cannot be applied where the covariate is unknown.
pub fn covariate_at(
    campaign: &Path,
    name: &str,
    pressure_mpa: f64,
    velocity_mm_s: f64,
) -> Result<(f64, String)> {
    let mut data = read_wear_data(campaign)?;
    add_friction_covariates(campaign, &mut data)?;
    let file = data.wear_file.display().to_string();
    let Some(k) = data.covariate_names.iter().position(|n| n == name) else {
        return Err(Error::config(
            &data.wear_file,
            format!(
                "the wear-law extension on '{name}' needs that covariate, but the campaign records no column of that name (its extra columns: {}); remove the extension or add the column",
                if data.covariate_names.is_empty() {
                    "none".to_string()
                } else {
                    data.covariate_names.join(", ")
                }
            ),
        ));
    };
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-6 * a.abs().max(b.abs());
    let rows: Vec<&crate::pipeline::fit::WearCondition> = data
        .conditions
        .iter()
        .filter(|c| close(c.pressure_mpa, pressure_mpa) && close(c.velocity_mm_s, velocity_mm_s))
        .collect();
    if rows.is_empty() {
        return Err(Error::config(
            &data.wear_file,
            format!(
                "the wear-law extension on '{name}' needs its value at p = {pressure_mpa} MPa, v = {velocity_mm_s} mm/s, but no row of wear.csv has that condition; a recorded covariate is known only where it was recorded"
            ),
        ));
    }
    let mean = rows.iter().map(|c| c.covariates[k]).sum::<f64>() / rows.len() as f64;
    let lines: Vec<String> = rows.iter().map(|c| c.line.to_string()).collect();
    Ok((mean, format!("{file}:{} ({name})", lines.join(","))))
}

/// Run the loop on a campaign folder; with `out`, write `loop.json`,
/// `wear_extended.toml` and `loop.html` there (staged: all or nothing).
/// Campaign level only (see [`loop_campaign_tests`]).
pub fn loop_campaign(
    campaign: &Path,
    params: &LoopParams,
    out: Option<&Path>,
) -> Result<LoopOutput> {
    loop_campaign_tests(campaign, params, out, None)
}

/// The tests to rerun at test level, with the job's settings.
#[derive(Debug, Clone, Copy)]
pub enum TestLevel<'a> {
    /// What each test's photos and mesh gave in the main job
    /// ([`crate::pipeline::run::prepare_test`]).
    Prepared(
        &'a crate::pipeline::run::RunJob,
        &'a [std::sync::Arc<crate::pipeline::run::TestPrep>],
    ),
    /// Test folders whose photos and mesh are made here first, into
    /// `out/tests/<test>/photos/` and `mesh/`.
    Folders(&'a crate::pipeline::run::RunJob, &'a [String]),
}

/// [`loop_campaign`] and, with `tests` and `out`, the test level: when the
/// loop selected an effect, every test is rerun with the baseline and with
/// the extended law ([`crate::pipeline::test_loop`]) into
/// `out/tests/<test>/`, and `loop.json`'s `tests` holds the errors before and
/// after. With no effect selected there is nothing to rerun: `tests` stays
/// empty and a note says so.
pub fn loop_campaign_tests(
    campaign: &Path,
    params: &LoopParams,
    out: Option<&Path>,
    tests: Option<TestLevel>,
) -> Result<LoopOutput> {
    let mut data = read_wear_data(campaign)?;
    add_friction_covariates(campaign, &mut data)?;
    let cd = campaign_data(&data)?;
    let t0 = Instant::now();
    let report = run_loop(&cd, params)
        .map_err(|e| Error::context(data.wear_file.display().to_string(), e))?;
    let wall_s = t0.elapsed().as_secs_f64();
    let mut json = loop_json(&report, wall_s);
    let toml = extension_toml(&report, &data);
    let mut files = Vec::new();
    let mut entries = Vec::new();
    let mut failed = Vec::new();
    if let Some(out) = out {
        let dir = OutDir::new(out)?;
        if let Some(level) = tests {
            let (job, preps) = match level {
                _ if report.selected().is_empty() => (None, Vec::new()),
                TestLevel::Prepared(job, preps) => (Some(job), preps.to_vec()),
                TestLevel::Folders(job, names) => {
                    let mut preps = Vec::new();
                    for t in names {
                        let sub = OutDir::new(&dir.path(&format!("tests/{t}"))?)?;
                        let hidden = indicatif::ProgressBar::hidden();
                        match crate::pipeline::run::prepare_test(job, t, &sub, &hidden, &|_, _| {})
                        {
                            Ok((_, _, _, prep, _)) => {
                                sub.commit()?;
                                preps.push(prep);
                            }
                            Err(e) => {
                                failed.push(crate::pipeline::test_loop::TestLoopEntry::failed(
                                    t,
                                    format!("photos or mesh: {e}"),
                                ))
                            }
                        }
                    }
                    (Some(job), preps)
                }
            };
            if report.selected().is_empty() {
                json["tests_note"] =
                    json!("no effect selected: the tests were not rerun (the law is the baseline)");
            } else if let Some(job) = job.filter(|_| !preps.is_empty()) {
                let extended =
                    crate::config::StageParams::parse(&toml, &out.join("wear_extended.toml"))?
                        .wear
                        .expect("the extended law has a [wear] table");
                let before = LawSource::Law {
                    table: crate::config::WearLawTable {
                        k_w: report.baseline.k_w,
                        a_w: report.baseline.a_w,
                        basis: crate::config::WearBasis::Block,
                        extension: Vec::new(),
                    },
                    source: format!(
                        "{} baseline (Eq. 42 fitted in log space)",
                        out.join("loop.json").display()
                    ),
                };
                let after = LawSource::Law {
                    table: extended,
                    source: out.join("wear_extended.toml").display().to_string(),
                };
                entries =
                    crate::pipeline::test_loop::loop_tests(job, &preps, &before, &after, &dir)?;
                entries.append(&mut failed);
                json["tests"] = serde_json::to_value(&entries).map_err(|e| Error::Encode {
                    what: "loop.json".into(),
                    reason: e.to_string(),
                })?;
            }
        }
        dir.write_json("loop.json", &json)?;
        dir.write("wear_extended.toml", &toml)?;
        dir.write("loop.html", loop_html(&report, &data, wall_s, &entries))?;
        let target = dir.commit()?;
        files = ["loop.json", "wear_extended.toml", "loop.html"]
            .iter()
            .map(|f| target.join(f))
            .collect();
    }
    Ok(LoopOutput {
        data,
        report,
        wall_s,
        json,
        toml,
        files,
        tests: entries,
    })
}

fn effect_params(e: &Effect) -> Map<String, Value> {
    e.params()
        .into_iter()
        .map(|(k, v)| (k.to_string(), json!(v)))
        .collect()
}

/// `loop.json`; its `tests` are filled by [`loop_campaign_tests`].
pub fn loop_json(r: &DiscrepancyReport, wall_s: f64) -> Value {
    let candidates: Vec<Value> = r
        .candidates
        .iter()
        .map(|c| {
            let mut p = effect_params(&c.effect);
            p.insert("k_w".into(), json!(c.k_w));
            p.insert("a_w".into(), json!(c.a_w));
            json!({
                "round": c.round,
                "name": c.name,
                "covariate": c.covariate,
                "form": c.form.name(),
                "params": p,
                "cv_rel_rmse": c.cv_rel_rmse,
                "improvement": c.improvement,
                "p_value": c.p_value,
                "accepted": c.accepted,
                "note": c.note,
            })
        })
        .collect();
    let selected: Vec<Value> = r
        .selected()
        .iter()
        .map(|e| {
            json!({
                "name": format!("{}:{}", e.covariate, e.form.name()),
                "covariate": e.covariate,
                "form": e.form.name(),
                "formula": e.form.formula(),
                "params": effect_params(e),
            })
        })
        .collect();
    let unattributed: Vec<Value> = r
        .unattributed
        .iter()
        .map(|u| json!({"kind": u.kind, "against": u.against, "p_value": u.p_value, "message": u.message}))
        .collect();
    json!({
        "n_conditions": r.n_conditions,
        "baseline": {
            "k_w": r.baseline.k_w,
            "a_w": r.baseline.a_w,
            "cv_rel_rmse": r.baseline.cv_rel_rmse,
            "rel_rmse": r.baseline.rel_rmse,
        },
        "noise_floor": r.noise_floor,
        "test": r.test,
        "candidates": candidates,
        "selected": selected,
        "after": {
            "k_w": r.model.k_w,
            "a_w": r.model.a_w,
            "cv_rel_rmse": r.model.cv_rel_rmse,
            "rel_rmse": r.model.rel_rmse,
        },
        "tests": [],
        "unattributed": unattributed,
        "notes": r.notes,
        "verdict": r.verdict,
        "wall_time_s": wall_s,
    })
}

/// `wear_extended.toml`: the law with its selected effects, `[wear]` and one
/// `[[wear.extension]]` table per effect (V̇ = k_w Ḋ^a_w Π f_j(x_j),
/// Eq. 42 times the factors of [`Form`]).
pub fn extension_toml(r: &DiscrepancyReport, data: &WearData) -> String {
    let mut s = format!(
        "# Wear law of {} with the effects found by `treadwear loop`:\n\
         #   V̇ = k_w Ḋ^a_w Π f_j(x_j), Ḋ = μ p A v of the whole block (Eq. 42, 59), A = {} mm²\n\
         # fitted in log space, weighted by the repetition noise; leave-one-condition-out\n\
         # relative RMS error {:.2} % (power law alone: {:.2} %).\n",
        data.wear_file.display(),
        data.area_mm2,
        100.0 * r.model.cv_rel_rmse,
        100.0 * r.baseline.cv_rel_rmse
    );
    if r.selected().is_empty() {
        s.push_str("# No effect found: the power law is kept, no [[wear.extension]].\n");
    } else {
        s.push_str(
            "# Each [[wear.extension]] names a column of wear.csv / friction.csv, a test\n\
             # condition, mu, frictional_power or sliding_distance_mm (the run history).\n",
        );
    }
    let table = crate::config::WearLawTable {
        k_w: r.model.k_w,
        a_w: r.model.a_w,
        basis: crate::config::WearBasis::Block,
        extension: r
            .selected()
            .iter()
            .map(|e| crate::config::ExtensionTable {
                covariate: e.covariate.clone(),
                form: e.form.name().to_string(),
                x0: e.x0,
                b: e.b,
                c: (e.form == Form::LogQuadratic).then_some(e.c),
            })
            .collect(),
    };
    s.push_str(&table.to_toml());
    s
}

/// The test level of `loop.html`: a table of the errors before and after
/// and each test's mass series (weighed, baseline, extended law).
fn test_level_html(tests: &[crate::pipeline::test_loop::TestLoopEntry]) -> String {
    let o = |v: Option<f64>, f: &dyn Fn(f64) -> String| v.map_or("–".to_string(), f);
    let mut b = String::from(
        "<h2>Tests rerun with the extended law</h2><p>Each test's wear simulation on the mesh of its \
         photo-measured before contour, with the baseline law and with the selected effects.</p>\
         <table><tr><th>test</th><th>mass series rel. RMS before</th><th>after</th>\
         <th>profile RMS before (mm)</th><th>after (mm)</th><th>simulated mg before</th>\
         <th>after</th><th>weighed mg</th></tr>",
    );
    for t in tests {
        if let Some(e) = &t.error {
            b.push_str(&format!(
                "<tr><td>{}</td><td colspan=7>failed: {}</td></tr>",
                esc(&t.name),
                esc(e)
            ));
            continue;
        }
        b.push_str(&format!(
            "<tr><td>{}</td><td class=n>{}</td><td class=n>{}</td><td class=n>{}</td><td class=n>{}</td><td class=n>{}</td><td class=n>{}</td><td class=n>{}</td></tr>",
            esc(&t.name),
            o(t.mass_rel_rmse_before, &pct),
            o(t.mass_rel_rmse_after, &pct),
            o(t.profile_rms_before_mm, &|v| format!("{v:.4}")),
            o(t.profile_rms_after_mm, &|v| format!("{v:.4}")),
            o(t.simulated_mg_before, &|v| format!("{v:.2}")),
            o(t.simulated_mg_after, &|v| format!("{v:.2}")),
            o(t.weighed_mg, &|v| format!("{v:.2}")),
        ));
        if let Some(n) = &t.not_attributed {
            b.push_str(&format!(
                "<tr><td></td><td colspan=7>Not attributed: {}</td></tr>",
                esc(n)
            ));
        }
    }
    b.push_str("</table>");
    let series = |v: &[f64]| -> Vec<(f64, f64)> {
        v.iter()
            .enumerate()
            .map(|(i, &m)| ((i + 1) as f64, m))
            .collect()
    };
    let plots: Vec<Plot> = tests
        .iter()
        .filter(|t| t.error.is_none())
        .map(|t| Plot {
            title: format!("{}: cumulative mass loss", t.name),
            x_label: "run".into(),
            y_label: "mass loss [mg]".into(),
            x_scale: Scale::Linear,
            y_scale: Scale::Linear,
            series: vec![
                Series {
                    label: "weighed (mass.csv)".into(),
                    points: t
                        .weighed_series_mg
                        .iter()
                        .map(|&(r, m)| (r as f64, m))
                        .collect(),
                    style: Style::Markers,
                    color: PALETTE[2].into(),
                },
                Series {
                    label: "baseline law".into(),
                    points: series(&t.simulated_series_before_mg),
                    style: Style::Line,
                    color: PALETTE[0].into(),
                },
                Series {
                    label: "with the selected effects".into(),
                    points: series(&t.simulated_series_after_mg),
                    style: Style::Line,
                    color: PALETTE[1].into(),
                },
            ],
        })
        .collect();
    if !plots.is_empty() {
        b.push_str(&panels(&plots, 520.0, 340.0));
    }
    b
}

fn pct(v: f64) -> String {
    format!("{:.2} %", 100.0 * v)
}

/// The printed summary: baseline, ranking, selection, before/after, verdict.
pub fn summary_text(out: &LoopOutput) -> String {
    let r = &out.report;
    let d = &out.data;
    let mut s = String::new();
    s.push_str(&format!(
        "# Discrepancy loop on {}: {} conditions, covariates: {}\n",
        d.wear_file.display(),
        r.n_conditions,
        r.covariates
            .iter()
            .map(|c| c.name.as_str())
            .collect::<Vec<_>>()
            .join(", ")
    ));
    match r.noise_floor {
        Some(f) => s.push_str(&format!(
            "# noise floor (RMS of mass_loss_std_mg / mass_loss_mg / √repetitions): {}\n",
            pct(f)
        )),
        None => s.push_str("# noise floor: unknown (no mass_loss_std_mg)\n"),
    }
    s.push_str(&format!(
        "baseline (Eq. 42 in log space): k_w = {}, a_w = {}, relative RMS {}, CV relative RMS {}\n",
        sig(r.baseline.k_w),
        sig(r.baseline.a_w),
        pct(r.baseline.rel_rmse),
        pct(r.baseline.cv_rel_rmse)
    ));
    s.push_str(&format!("test: {}\n\n", r.test));
    s.push_str(&format!(
        "{:>5}  {:<34} {:<22} {:<13} {:<44} {:>9} {:>9} {:>7}  {}\n",
        "round", "candidate", "covariate", "form", "params", "CV rel", "improv.", "p", "accepted"
    ));
    for c in &r.candidates {
        let mut p: Vec<String> = c
            .effect
            .params()
            .iter()
            .filter(|(k, _)| *k != "x0")
            .map(|(k, v)| format!("{k}={}", sig(*v)))
            .collect();
        p.push(format!("a_w={}", sig(c.a_w)));
        p.push(format!("x0={}", sig(c.effect.x0)));
        s.push_str(&format!(
            "{:>5}  {:<34} {:<22} {:<13} {:<44} {:>9} {:>8.1}% {:>7}  {}\n",
            c.round,
            c.name,
            c.covariate,
            c.form.name(),
            p.join(" "),
            pct(c.cv_rel_rmse),
            100.0 * c.improvement,
            format!("{:.3}", c.p_value),
            if c.accepted { "yes" } else { "no" }
        ));
    }
    s.push('\n');
    if r.selected().is_empty() {
        s.push_str("selected: none\n");
    } else {
        for e in r.selected() {
            s.push_str(&format!("selected: {}\n", e.describe()));
        }
    }
    s.push_str(&format!(
        "after: k_w = {}, a_w = {}, relative RMS {}, CV relative RMS {} (before {})\n",
        sig(r.model.k_w),
        sig(r.model.a_w),
        pct(r.model.rel_rmse),
        pct(r.model.cv_rel_rmse),
        pct(r.baseline.cv_rel_rmse)
    ));
    if r.unattributed.is_empty() {
        s.push_str(
            "not attributed: nothing (no residual trend left, no scatter beyond the noise)\n",
        );
    }
    for u in &r.unattributed {
        s.push_str(&format!("not attributed: {}\n", u.message));
    }
    for n in d.notes.iter().chain(&r.notes) {
        s.push_str(&format!("note: {n}\n"));
    }
    s.push_str(&format!("verdict: {}\n", r.verdict));
    s.push_str(&format!(
        "time: {:.1} ms for the loop ({} candidates scored, CV and permutation tests included)\n",
        1e3 * out.wall_s,
        r.candidates.len()
    ));
    if !out.tests.is_empty() {
        s.push_str(
            "\ntests rerun (baseline -> extended law):\n  test                 mass series rel RMS      profile RMS (mm)\n",
        );
        let pc = |v: Option<f64>| v.map_or("n/a".to_string(), |x| format!("{:.2} %", 100.0 * x));
        let mm = |v: Option<f64>| v.map_or("n/a".to_string(), |x| format!("{x:.4}"));
        for t in &out.tests {
            match &t.error {
                None => s.push_str(&format!(
                    "  {:<20} {:>9} -> {:<9}  {:>8} -> {:<8}\n",
                    t.name,
                    pc(t.mass_rel_rmse_before),
                    pc(t.mass_rel_rmse_after),
                    mm(t.profile_rms_before_mm),
                    mm(t.profile_rms_after_mm)
                )),
                Some(e) => s.push_str(&format!("  {:<20} failed: {e}\n", t.name)),
            }
            if let Some(n) = &t.not_attributed {
                s.push_str(&format!("  {:<20} not attributed: {n}\n", ""));
            }
        }
    }
    s
}

fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// `loop.html`: verdict, before/after, the ranking, and the residual
/// ln(V̇_meas/V̇_law) against every candidate covariate, before (baseline)
/// and after (the extended law).
pub fn loop_html(
    r: &DiscrepancyReport,
    data: &WearData,
    wall_s: f64,
    tests: &[crate::pipeline::test_loop::TestLoopEntry],
) -> String {
    let mut b = String::new();
    b.push_str(&format!(
        "<h1>Discrepancy loop: {}</h1><p><b>{}</b></p>",
        esc(&data.wear_file.display().to_string()),
        esc(&r.verdict)
    ));
    b.push_str(
        "<table><tr><th></th><th>k_w</th><th>a_w</th><th>rel. RMS</th><th>CV rel. RMS</th></tr>",
    );
    for (name, k, a, rr, cv) in [
        (
            "baseline (Eq. 42)",
            r.baseline.k_w,
            r.baseline.a_w,
            r.baseline.rel_rmse,
            r.baseline.cv_rel_rmse,
        ),
        (
            "after",
            r.model.k_w,
            r.model.a_w,
            r.model.rel_rmse,
            r.model.cv_rel_rmse,
        ),
    ] {
        b.push_str(&format!(
            "<tr><td>{name}</td><td class=n>{}</td><td class=n>{}</td><td class=n>{}</td><td class=n>{}</td></tr>",
            sig(k), sig(a), pct(rr), pct(cv)
        ));
    }
    b.push_str("</table>");
    if let Some(f) = r.noise_floor {
        b.push_str(&format!("<p>Noise floor (repetitions): {}</p>", pct(f)));
    }
    for e in r.selected() {
        b.push_str(&format!("<p>Selected: {}</p>", esc(&e.describe())));
    }
    for u in &r.unattributed {
        b.push_str(&format!("<p>Not attributed: {}</p>", esc(&u.message)));
    }
    b.push_str(&format!("<h2>Candidates</h2><p>{}</p><table><tr><th>round</th><th>candidate</th><th>params</th><th>CV rel. RMS</th><th>improvement</th><th>p</th><th>accepted</th></tr>", esc(&r.test)));
    for c in &r.candidates {
        let p: Vec<String> = c
            .effect
            .params()
            .iter()
            .map(|(k, v)| format!("{k} = {}", sig(*v)))
            .collect();
        b.push_str(&format!(
            "<tr><td class=n>{}</td><td>{}</td><td>{}</td><td class=n>{}</td><td class=n>{:.1} %</td><td class=n>{:.3}</td><td>{}</td></tr>",
            c.round,
            esc(&c.name),
            esc(&p.join(", ")),
            pct(c.cv_rel_rmse),
            100.0 * c.improvement,
            c.p_value,
            if c.accepted { "<b>yes</b>" } else { "no" }
        ));
    }
    b.push_str("</table><h2>Residual against each covariate</h2>");
    let plots: Vec<Plot> = r
        .covariates
        .iter()
        .map(|c| {
            let pos = c.values.iter().all(|&x| x > 0.0);
            let pts = |res: &[f64]| c.values.iter().cloned().zip(res.iter().cloned()).collect();
            Plot {
                title: format!("{} ({})", c.name, c.kind),
                x_label: c.name.clone(),
                y_label: "ln(V̇ meas / V̇ law) [-]".into(),
                x_scale: if pos { Scale::Log } else { Scale::Linear },
                y_scale: Scale::Linear,
                series: vec![
                    Series {
                        label: "before: power law (Eq. 42)".into(),
                        points: pts(&r.residuals_before),
                        style: Style::Markers,
                        color: PALETTE[0].into(),
                    },
                    Series {
                        label: "after: with the selected effects".into(),
                        points: pts(&r.residuals_after),
                        style: Style::Markers,
                        color: PALETTE[1].into(),
                    },
                ],
            }
        })
        .collect();
    b.push_str(&panels(&plots, 520.0, 380.0));
    if !tests.is_empty() {
        b.push_str(test_level_html(tests).as_str());
    }
    if !r.notes.is_empty() || !data.notes.is_empty() {
        b.push_str("<h2>Notes</h2><ul>");
        for n in data.notes.iter().chain(&r.notes) {
            b.push_str(&format!("<li>{}</li>", esc(n)));
        }
        b.push_str("</ul>");
    }
    b.push_str(&format!("<p>Loop wall time: {:.1} ms.</p>", 1e3 * wall_s));
    format!(
        "<!doctype html><html lang=\"en\"><head><meta charset=\"utf-8\"><title>treadwear loop</title>\
         <style>body{{font-family:system-ui,sans-serif;max-width:1200px;margin:1em auto;padding:0 1em;color:#222}}\
         table{{border-collapse:collapse}}td,th{{padding:3px 10px;border-bottom:1px solid #eee;text-align:left}}\
         td.n{{text-align:right;font-variant-numeric:tabular-nums}}</style></head><body>{b}</body></html>\n"
    )
}
