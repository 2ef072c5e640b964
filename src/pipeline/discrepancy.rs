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
}

/// Name of the sliding-distance candidate ([`campaign_data`]).
pub const SLIDING_DISTANCE: &str = "sliding_distance_mm";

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

/// Run the loop on a campaign folder; with `out`, write `loop.json`,
/// `wear_extended.toml` and `loop.html` there (staged: all or nothing).
pub fn loop_campaign(
    campaign: &Path,
    params: &LoopParams,
    out: Option<&Path>,
) -> Result<LoopOutput> {
    let mut data = read_wear_data(campaign)?;
    add_friction_covariates(campaign, &mut data)?;
    let cd = campaign_data(&data)?;
    let t0 = Instant::now();
    let report = run_loop(&cd, params)
        .map_err(|e| Error::context(data.wear_file.display().to_string(), e))?;
    let wall_s = t0.elapsed().as_secs_f64();
    let json = loop_json(&report, wall_s);
    let toml = extension_toml(&report, &data);
    let mut files = Vec::new();
    if let Some(out) = out {
        let dir = OutDir::new(out)?;
        dir.write_json("loop.json", &json)?;
        dir.write("wear_extended.toml", &toml)?;
        dir.write("loop.html", loop_html(&report, &data, wall_s))?;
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
    })
}

fn effect_params(e: &Effect) -> Map<String, Value> {
    e.params()
        .into_iter()
        .map(|(k, v)| (k.to_string(), json!(v)))
        .collect()
}

/// `loop.json` (issue 13, item 5; `tests` stays empty until the test-level
/// rerun exists).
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
        "# Wear law of {} with the effects found by `treadwear loop` (issue 13):\n\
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
    }
    s.push_str(&format!(
        "[wear]\nk_w = {:?}\na_w = {:?}\nbasis = \"block\"\n",
        r.model.k_w, r.model.a_w
    ));
    for e in r.selected() {
        s.push_str(&format!(
            "\n[[wear.extension]]\ncovariate = \"{}\"   # a column of wear.csv or a test condition\nform = \"{}\"   # f(x) = {}\nx0 = {:?}\nb = {:?}\n",
            e.covariate,
            e.form.name(),
            e.form.formula(),
            e.x0,
            e.b
        ));
        if e.form == Form::LogQuadratic {
            s.push_str(&format!("c = {:?}\n", e.c));
        }
    }
    s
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
pub fn loop_html(r: &DiscrepancyReport, data: &WearData, wall_s: f64) -> String {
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
