//! The discrepancy loop at campaign level (issue 13): residual -> effect ->
//! extended law.
//!
//! Goal: the loop finds an effect the law lacks when there is one, and says
//! "no effect found" when there is none. Set-up: campaigns on the paper's
//! 4 x 5 (p, v) grid of Section 3.1 (A = 30 x 20 mm², μ falling with p),
//! built in the test as the loop sees them (Ḋ = μ p A v of Eq. 59, V̇ of
//! Eq. 60 from the law of Eq. 42 times a factor), and the bundled
//! samples/lab-a. Expected: (1) each form recovers its own parameters on
//! noiseless data; (2) on null data (pure power law, lab-like noise) the
//! loop selects nothing in all but a few seeds; (3) on samples/lab-a it
//! selects the recorded `temperature_rise_c` and the CV error falls;
//! (4) bad input gives a clear message.

use std::path::{Path, PathBuf};
use treadwear::discrepancy::{run_loop, CampaignData, Condition, Effect, Form, LoopParams};
use treadwear::pipeline::discrepancy::{loop_campaign, summary_text};
use treadwear::pipeline::fit::read_wear_data;
use treadwear::rng::Rng;

const AREA: f64 = 600.0;
const PRESSURES: [f64; 4] = [0.4, 0.8, 1.2, 1.6];
const VELOCITIES: [f64; 5] = [10.0, 50.0, 100.0, 1000.0, 3000.0];
const K_W: f64 = 3.0e-5;
const A_W: f64 = 1.05;

/// The 20 conditions of the grid with one recorded covariate `x`; the wear
/// rate is k_w Ḋ^a_w times `factor(x)` times exp(σ_i n_i) (n_i standard
/// normal, σ_i the stated noise of ln V̇, `noise` = its mean; 0 for none).
fn grid(
    seed: u64,
    x_of: impl Fn(usize, f64, &mut Rng) -> f64,
    factor: impl Fn(f64) -> f64,
    noise: f64,
) -> CampaignData {
    let mut rng = Rng::derive(seed, 7);
    let mut out = Vec::new();
    for (i, &p) in PRESSURES.iter().enumerate() {
        for (j, &v) in VELOCITIES.iter().enumerate() {
            let k = 5 * i + j;
            let mu: f64 = 1.25 - 0.3 * p + 0.02 * v.ln();
            let d = mu * p * AREA * v;
            let x = x_of(k, mu * p * v, &mut rng);
            let sigma = noise * rng.range(0.7, 1.3);
            let rate = K_W * d.powf(A_W) * factor(x) * (sigma * rng.normal()).exp();
            out.push(Condition {
                label: format!("row {}", k + 1),
                pressure_mpa: p,
                velocity_mm_s: v,
                mu,
                frictional_power_n_mm_s: d,
                wear_rate_mm3_s: rate,
                log_sigma: (noise > 0.0).then_some(sigma),
                covariates: vec![x],
            });
        }
    }
    CampaignData::new(out, vec!["x".into()]).unwrap()
}

/// A covariate that varies independently of the conditions.
fn independent(k: usize, _: f64, _: &mut Rng) -> f64 {
    12.0 + 6.0 * (k as f64 * 2.399).sin() + 0.3 * k as f64
}

fn candidate<'a>(
    r: &'a treadwear::discrepancy::DiscrepancyReport,
    cov: &str,
    form: Form,
) -> &'a treadwear::discrepancy::CandidateScore {
    r.candidates
        .iter()
        .find(|c| c.round == 1 && c.covariate == cov && c.form == form)
        .unwrap_or_else(|| panic!("no candidate {cov}:{}", form.name()))
}

/// (1) Noiseless data V̇ = k_w Ḋ^a_w f(x) for each form: the candidate of
/// that form on `x` has CV error ~ 0 and returns the generating parameters
/// (about its reference x0: the log-quadratic exp(c ln² x + b ln x) becomes
/// c ln²(x/x0) + (b + 2 c ln x0) ln(x/x0)), and the loop selects `x`.
/// Tolerance 1e-8 relative (round-off of a 20 x 4 least-squares problem).
#[test]
fn each_form_recovers_its_own_parameters_on_noiseless_data() {
    let cases: [(Form, f64, f64); 3] = [
        (Form::Power, 0.6, 0.0),
        (Form::Exponential, 0.05, 0.0),
        (Form::LogQuadratic, 0.4, -0.35),
    ];
    for (form, b, c) in cases {
        let f = move |x: f64| match form {
            Form::Power => x.powf(b),
            Form::Exponential => (b * x).exp(),
            Form::LogQuadratic => (c * x.ln().powi(2) + b * x.ln()).exp(),
        };
        let data = grid(1, independent, f, 0.0);
        let r = run_loop(&data, &LoopParams::default()).unwrap();
        let s = candidate(&r, "x", form);
        let x0 = s.effect.x0;
        let (b_ref, c_ref) = match form {
            Form::LogQuadratic => (b + 2.0 * c * x0.ln(), c),
            _ => (b, 0.0),
        };
        assert!(s.cv_rel_rmse < 1e-9, "{}: CV {}", s.name, s.cv_rel_rmse);
        assert!(
            (s.effect.b - b_ref).abs() < 1e-8 * b_ref.abs().max(1.0),
            "{}: b {} vs {b_ref}",
            s.name,
            s.effect.b
        );
        assert!(
            (s.effect.c - c_ref).abs() < 1e-8,
            "{}: c {} vs {c_ref}",
            s.name,
            s.effect.c
        );
        assert!((s.a_w - A_W).abs() < 1e-8, "{}: a_w {}", s.name, s.a_w);
        // k_w at x0 times the factor reproduces every rate.
        for (cd, x) in data
            .conditions()
            .iter()
            .zip(data.conditions().iter().map(|c| c.covariates[0]))
        {
            let pred = s.k_w * cd.frictional_power_n_mm_s.powf(s.a_w) * s.effect.factor(x);
            assert!((pred / cd.wear_rate_mm3_s - 1.0).abs() < 1e-8, "{}", s.name);
        }
        assert_eq!(r.selected().len(), 1, "{}: {:?}", s.name, r.selected());
        assert_eq!(r.selected()[0].covariate, "x");
        assert!(r.model.cv_rel_rmse < 1e-9 && r.baseline.cv_rel_rmse > 0.01);
    }
}

/// A factor of a named form written out by hand matches [`Effect::factor`].
#[test]
fn effect_factor_is_the_stated_formula() {
    let e = Effect {
        covariate: "x".into(),
        form: Form::LogQuadratic,
        x0: 2.0,
        b: 0.3,
        c: -0.2,
    };
    let u = (5.0f64 / 2.0).ln();
    assert!((e.factor(5.0) - (-0.2 * u * u + 0.3 * u).exp()).abs() < 1e-14);
    let e = Effect {
        form: Form::Exponential,
        ..e
    };
    assert!((e.factor(5.0) - (0.3f64 * 3.0).exp()).abs() < 1e-14);
    let e = Effect {
        form: Form::Power,
        ..e
    };
    assert!((e.factor(5.0) - 2.5f64.powf(0.3)).abs() < 1e-14);
    assert!((e.factor(2.0) - 1.0).abs() < 1e-15);
}

/// (2) Null data: the pure power law with the lab's noise (12 % per
/// repetition, 5 repetitions: σ of ln V̇ of the mean 5.4 % x U(0.7, 1.3)),
/// and a recorded covariate that depends on μ p v like a temperature rise
/// (so it correlates with the law's Ḋ, the hard case) with 3 % scatter.
/// Measured over 50 seeds: the rate of campaigns where the loop selects
/// anything. Nominal 5 % (family-wise per round); allowed ≤ 8 of 50 =
/// 2 x nominal + 6 % (about 3 binomial standard deviations at n = 50).
/// The ≥ 200-seed figure is `treadwear bench loop`.
#[test]
fn null_data_give_no_effect_for_most_seeds() {
    let seeds = 50;
    let mut positives = Vec::new();
    let mut worst_ms: f64 = 0.0;
    for seed in 0..seeds {
        let data = grid(
            1000 + seed,
            |_, q, rng| (1.7 + 1.425 * q.powf(0.35)) * (1.0 + 0.03 * rng.normal()),
            |_| 1.0,
            0.054,
        );
        let t = std::time::Instant::now();
        let r = run_loop(
            &data,
            &LoopParams {
                seed,
                ..Default::default()
            },
        )
        .unwrap();
        worst_ms = worst_ms.max(1e3 * t.elapsed().as_secs_f64());
        assert!(r.model.cv_rel_rmse <= r.baseline.cv_rel_rmse);
        if !r.selected().is_empty() {
            positives.push((seed, r.selected()[0].describe()));
        } else {
            assert!(r.verdict.starts_with("No effect found"), "{}", r.verdict);
        }
    }
    println!(
        "null data: {} of {seeds} campaigns with a selected effect ({:.0} %), nominal 5 %; slowest loop {worst_ms:.1} ms",
        positives.len(),
        100.0 * positives.len() as f64 / seeds as f64
    );
    assert!(positives.len() <= 8, "false positives: {positives:?}");
}

/// An effect of a covariate that was not recorded (a hidden per-condition
/// factor exp(0.25 z), z standard normal): the loop does not force a
/// recorded covariate and says the scatter exceeds the repetition noise.
#[test]
fn an_unrecorded_effect_is_reported_as_unattributed_scatter() {
    let mut hidden = Rng::new(99);
    let z: Vec<f64> = (0..20).map(|_| hidden.normal()).collect();
    let data = grid(5, independent, |_| 1.0, 0.03);
    // Apply the hidden factor to the rates after the fact.
    let conds: Vec<Condition> = data
        .conditions()
        .iter()
        .zip(&z)
        .map(|(c, z)| Condition {
            wear_rate_mm3_s: c.wear_rate_mm3_s * (0.25 * z).exp(),
            ..c.clone()
        })
        .collect();
    let data = CampaignData::new(conds, vec!["x".into()]).unwrap();
    let r = run_loop(&data, &LoopParams::default()).unwrap();
    assert!(r.selected().is_empty(), "{:?}", r.selected());
    assert!(
        r.unattributed.iter().any(|u| u.kind == "scatter"),
        "{:?}",
        r.unattributed
    );
    assert!(
        r.verdict.contains("No effect found") && r.verdict.contains("not attributed"),
        "{}",
        r.verdict
    );
}

fn lab_a() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("samples/lab-a")
}

/// (3) samples/lab-a (generated with k_w (1 + 0.03 ΔT), ΔT recorded as
/// `temperature_rise_c`): the loop selects `temperature_rise_c`, the CV
/// error after is below before, and the outputs are complete and parse.
#[test]
fn lab_a_selects_the_temperature_rise() {
    let out = std::env::temp_dir().join(format!("treadwear-loop-{}", std::process::id()));
    let o = loop_campaign(&lab_a(), &LoopParams::default(), Some(&out)).unwrap();
    println!("{}", summary_text(&o));
    let r = &o.report;
    assert_eq!(r.selected().len(), 1, "{:?}", r.selected());
    assert_eq!(r.selected()[0].covariate, "temperature_rise_c");
    assert!(r.model.cv_rel_rmse < r.baseline.cv_rel_rmse);
    // b near d ln(1 + 0.03 ΔT)/dΔT at x0 (0.022 at 12 °C), within the data's noise.
    let b = r.selected()[0].b;
    assert!(b > 0.01 && b < 0.035, "b = {b}");
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("loop.json")).unwrap()).unwrap();
    for key in [
        "baseline",
        "candidates",
        "selected",
        "after",
        "tests",
        "verdict",
    ] {
        assert!(json.get(key).is_some(), "loop.json lacks {key}");
    }
    for key in ["k_w", "a_w", "cv_rel_rmse"] {
        assert!(json["baseline"][key].is_f64(), "baseline.{key}");
    }
    let c0 = &json["candidates"][0];
    for key in [
        "name",
        "covariate",
        "form",
        "params",
        "cv_rel_rmse",
        "improvement",
        "p_value",
        "accepted",
    ] {
        assert!(c0.get(key).is_some(), "candidate lacks {key}");
    }
    assert_eq!(json["selected"][0]["covariate"], "temperature_rise_c");
    let toml: toml::Value =
        toml::from_str(&std::fs::read_to_string(out.join("wear_extended.toml")).unwrap()).unwrap();
    assert_eq!(
        toml["wear"]["extension"][0]["covariate"].as_str(),
        Some("temperature_rise_c")
    );
    assert!(std::fs::read_to_string(out.join("loop.html"))
        .unwrap()
        .contains("<svg"));
    let _ = std::fs::remove_dir_all(&out);
}

/// A copy of samples/lab-a with wear.csv replaced by `wear`.
fn campaign_with(name: &str, wear: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("treadwear-loop-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    for f in ["campaign.toml", "friction.csv", "material.toml"] {
        std::fs::copy(lab_a().join(f), d.join(f)).unwrap();
    }
    std::fs::write(d.join("wear.csv"), wear).unwrap();
    d
}

/// lab-a's wear.csv with one more column `name` whose value on data row i is `cell(i)`.
fn lab_a_wear_plus(name: &str, cell: impl Fn(usize) -> String) -> String {
    let text = std::fs::read_to_string(lab_a().join("wear.csv")).unwrap();
    let mut out = String::new();
    let mut row = None;
    for line in text.lines() {
        if line.starts_with('#') || line.trim().is_empty() {
            out.push_str(line);
        } else if row.is_none() {
            out.push_str(&format!("{line},{name}"));
            row = Some(0);
        } else {
            let i = row.unwrap();
            out.push_str(&format!("{line},{}", cell(i)));
            row = Some(i + 1);
        }
        out.push('\n');
    }
    out
}

/// (4) Bad input: each handled with a clear message.
#[test]
fn bad_inputs_give_clear_messages() {
    // Fewer conditions than the law has parameters (+ one left out).
    let text = std::fs::read_to_string(lab_a().join("wear.csv")).unwrap();
    let keep_rows = |keep: &dyn Fn(usize) -> bool| -> String {
        let mut row = 0;
        text.lines()
            .filter(|l| {
                if l.starts_with('#') || l.starts_with("pressure") {
                    true
                } else {
                    row += 1;
                    keep(row - 1)
                }
            })
            .collect::<Vec<_>>()
            .join("\n")
    };
    let short = keep_rows(&|i| i < 2);
    let d = campaign_with("short", &short);
    let e = loop_campaign(&d, &LoopParams::default(), None)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("2 condition(s)") && e.contains("at least 3"),
        "{e}"
    );

    // Four conditions: the baseline runs, the log-quadratic forms (4
    // parameters need 6 conditions) are skipped with a note.
    let four = keep_rows(&|i| i % 5 == 0);
    let d4 = campaign_with("four", &four);
    let o = loop_campaign(&d4, &LoopParams::default(), None).unwrap();
    assert!(
        o.report.notes.iter().any(
            |n| n.contains("log_quadratic skipped") && n.contains("need at least 6 conditions")
        ),
        "{:?}",
        o.report.notes
    );

    // A constant covariate column: skipped with a note.
    let dc = campaign_with("const", &lab_a_wear_plus("humidity_pct", |_| "45".into()));
    let o = loop_campaign(&dc, &LoopParams::default(), None).unwrap();
    assert!(
        o.report
            .notes
            .iter()
            .any(|n| n.contains("'humidity_pct' is constant")),
        "{:?}",
        o.report.notes
    );
    assert!(o
        .report
        .candidates
        .iter()
        .all(|c| c.covariate != "humidity_pct"));

    // A non-numeric column: ignored with a note naming the file and line.
    let dn = campaign_with("text", &lab_a_wear_plus("batch", |i| format!("B{}", i % 3)));
    let w = read_wear_data(&dn).unwrap();
    assert_eq!(w.covariate_names, vec!["temperature_rise_c"]);
    assert!(
        w.notes
            .iter()
            .any(|n| n.contains("wear.csv:15") && n.contains("'batch' is not numeric")),
        "{:?}",
        w.notes
    );
    let o = loop_campaign(&dn, &LoopParams::default(), None).unwrap();
    assert_eq!(o.report.selected()[0].covariate, "temperature_rise_c");

    // NaN in a row of a numeric column: an error naming the file and line.
    let dnan = campaign_with(
        "nan",
        &lab_a_wear_plus("humidity_pct", |i| {
            if i == 3 {
                "NaN".into()
            } else {
                format!("{}", 40 + i)
            }
        }),
    );
    let e = loop_campaign(&dnan, &LoopParams::default(), None)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("wear.csv:18") && e.contains("humidity_pct") && e.contains("not finite"),
        "{e}"
    );

    // The stage itself rejects NaN with the condition's label.
    let mut c = grid(1, independent, |_| 1.0, 0.0).conditions().to_vec();
    c[4].covariates[0] = f64::NAN;
    let e = CampaignData::new(c, vec!["x".into()])
        .unwrap_err()
        .to_string();
    assert!(e.contains("row 5") && e.contains("'x' is NaN"), "{e}");
    // friction.csv's extra columns are covariates too, matched by (p, v).
    let df = campaign_with(
        "friction",
        &std::fs::read_to_string(lab_a().join("wear.csv")).unwrap(),
    );
    let f = std::fs::read_to_string(lab_a().join("friction.csv")).unwrap();
    let mut row = 0;
    let f: String = f
        .lines()
        .map(|l| {
            if l.starts_with('#') || l.trim().is_empty() {
                l.to_string()
            } else if l.starts_with("pressure") {
                format!("{l},humidity_pct")
            } else {
                row += 1;
                format!("{l},{}", 40 + (row * 7) % 11)
            }
        })
        .collect::<Vec<_>>()
        .join("\n");
    std::fs::write(df.join("friction.csv"), f).unwrap();
    let o = loop_campaign(&df, &LoopParams::default(), None).unwrap();
    assert!(
        o.data.covariate_names.contains(&"humidity_pct".to_string()),
        "{:?}",
        o.data.covariate_names
    );
    assert!(o
        .report
        .candidates
        .iter()
        .any(|c| c.covariate == "humidity_pct"));
    for d in [d, d4, dc, dn, dnan, df] {
        let _ = std::fs::remove_dir_all(d);
    }
}

/// Effects beyond the power law on the test conditions, with lab noise
/// (σ of ln V̇ 5.4 % x U(0.7, 1.3)), 10 seeds each: a pressure exponent
/// p^0.4 and a curvature of the law in ln(μ p v) (c = -0.03, a bump over the
/// grid's 5.5 decades of μ p v). Expected: an effect is found in every seed,
/// the generating covariate is among the significant candidates of round 1
/// in every seed and is the selected one in at least 7 of 10, and the CV
/// error after is never above before. Why not always selected: ln Ḋ =
/// ln μ + ln p + ln v + ln A, so with a_w re-fitted, p^b is the same law as
/// (μ v)^-b; only μ's own variation separates a pressure exponent from a
/// velocity or friction one, and the loop says so in a note.
#[test]
fn effects_on_the_conditions_are_found() {
    type Truth = fn(&Condition) -> f64;
    let cases: [(&str, Truth); 2] = [
        ("pressure_mpa", |c| c.pressure_mpa.powf(0.4)),
        ("frictional_power", |c| {
            let u = (c.mu * c.pressure_mpa * c.velocity_mm_s / 150.0).ln();
            (-0.03 * u * u).exp()
        }),
    ];
    let mut failures = Vec::new();
    for (want, f) in cases {
        let (mut hits, mut significant, mut found) = (0, 0, 0);
        for seed in 0..10 {
            let base = grid(300 + seed, independent, |_| 1.0, 0.054);
            let conds: Vec<Condition> = base
                .conditions()
                .iter()
                .map(|c| Condition {
                    wear_rate_mm3_s: c.wear_rate_mm3_s * f(c),
                    ..c.clone()
                })
                .collect();
            let data = CampaignData::new(conds, vec!["x".into()]).unwrap();
            let r = run_loop(
                &data,
                &LoopParams {
                    seed,
                    ..Default::default()
                },
            )
            .unwrap();
            assert!(r.model.cv_rel_rmse <= r.baseline.cv_rel_rmse);
            found += usize::from(!r.selected().is_empty());
            if r.candidates
                .iter()
                .any(|c| c.round == 1 && c.covariate == want && c.p_value <= 0.05)
            {
                significant += 1;
            }
            if r.selected().first().is_some_and(|e| e.covariate == want) {
                hits += 1;
            } else {
                println!(
                    "{want}, seed {seed}: selected {:?}",
                    r.selected()
                        .iter()
                        .map(|e| e.describe())
                        .collect::<Vec<_>>()
                );
            }
        }
        println!("{want}: found an effect in {found}, significant in {significant}, selected in {hits} of 10 seeds");
        if found < 10 || significant < 10 || hits < 7 {
            failures.push(format!(
                "{want}: found {found}, significant {significant}, selected {hits}"
            ));
        }
    }
    assert!(failures.is_empty(), "{failures:?}");
}
