//! Campaigns with one hidden effect (`synth::effects`, issue 13 item 6):
//! they parse with the project's readers with their extra columns kept, the
//! effect is only in truth.json, `none` campaigns fit the baseline law
//! (Eq. 42 with Eq. 59) at the noise floor, strong effects raise the
//! baseline residual clearly above it, and the generation is deterministic.

use std::path::PathBuf;
use treadwear::config::{FrictionTable, WearTable};
use treadwear::pipeline::fit::read_wear_data;
use treadwear::pipeline::samples::write_effect_campaign;
use treadwear::synth::effects::{
    effect_campaign, unexplained_rms, EffectKind, EffectTruth, Strength, NOISE_FLOOR,
};

const STRENGTHS: [Strength; 2] = [Strength::Weak, Strength::Strong];

/// A folder of its own for every call: the tests of this file run in
/// parallel and write the same campaigns.
fn tmp(kind: EffectKind, strength: Strength, seed: u64) -> PathBuf {
    static CALL: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let k = CALL.fetch_add(1, std::sync::atomic::Ordering::SeqCst);
    std::env::temp_dir().join(format!(
        "tw-effects-{}-{}-{seed}-{}-{k}",
        kind.name(),
        strength.name(),
        std::process::id()
    ))
}

/// Write the campaign into a fresh temp folder.
fn write(kind: EffectKind, strength: Strength, seed: u64) -> (PathBuf, EffectTruth) {
    let dir = tmp(kind, strength, seed);
    let _ = std::fs::remove_dir_all(&dir);
    let truth = write_effect_campaign(kind, strength, seed, &dir).unwrap();
    (dir, truth)
}

/// RMS of the log wear rate about the least-squares baseline
/// ln Vdot = ln k_w + a_w ln Ddot (Eq. 42, Ddot of Eq. 59 with the file's mu),
/// read with the project's own reader.
fn baseline_rms(dir: &std::path::Path) -> f64 {
    let data = read_wear_data(dir).unwrap();
    let pts = data.points();
    let y: Vec<f64> = pts.iter().map(|p| p.wear_rate_mm3_s.ln()).collect();
    let t: Vec<f64> = pts.iter().map(|p| p.frictional_power_n_mm_s.ln()).collect();
    unexplained_rms(&y, &t)
}

#[test]
fn files_parse_with_the_project_readers_and_keep_extra_columns() {
    for kind in EffectKind::ALL {
        for strength in STRENGTHS {
            for seed in 1..=4 {
                let (dir, truth) = write(kind, strength, seed);
                let wear = WearTable::read(&dir.join("wear.csv")).unwrap();
                let friction = FrictionTable::read(&dir.join("friction.csv")).unwrap();
                assert_eq!(wear.rows.len(), 20);
                assert_eq!(friction.rows.len(), 20);
                assert_eq!(wear.extra_columns, truth.wear_extra_columns);
                assert_eq!(friction.extra_columns, truth.friction_extra_columns);
                for r in &wear.rows {
                    assert_eq!(r.extra.len(), wear.extra_columns.len());
                    assert!(r.extra.iter().all(|x| x.is_finite()));
                    assert_eq!(r.repetitions, Some(5.0));
                    assert!(r.mass_loss_std_mg.unwrap() > 0.0);
                    assert!(r.mu.unwrap() > 0.5 && r.mu.unwrap() < 1.6);
                }
                let data = read_wear_data(&dir).unwrap();
                assert_eq!(data.conditions.len(), 20);
                let cov = truth.covariate.clone();
                let is_column = cov.as_deref().is_some_and(|c| {
                    !["pressure_mpa", "velocity_mm_s", "sliding_distance_mm"].contains(&c)
                });
                match kind {
                    EffectKind::RecordedCovariate => {
                        assert!(truth.recorded && is_column);
                        assert!(wear.extra_columns.contains(cov.as_ref().unwrap()));
                    }
                    EffectKind::Unrecorded => {
                        assert!(!truth.recorded && is_column);
                        let c = cov.as_ref().unwrap();
                        assert!(!wear.extra_columns.contains(c));
                        assert!(!friction.extra_columns.contains(c));
                    }
                    EffectKind::History => {
                        let d: Vec<f64> = wear.rows.iter().map(|r| r.sliding_distance_mm).collect();
                        assert!(d.iter().any(|&x| x != d[0]), "distance varies");
                    }
                    EffectKind::None => assert!(cov.is_none()),
                    EffectKind::Condition => assert!(!is_column),
                }
                for d in &truth.distractors {
                    assert!(wear.extra_columns.contains(d));
                    assert_ne!(Some(d), cov.as_ref());
                }
                let json: serde_json::Value =
                    serde_json::from_str(&std::fs::read_to_string(dir.join("truth.json")).unwrap())
                        .unwrap();
                assert_eq!(json["kind"], kind.name());
                assert_eq!(json["strength"], strength.name());
                assert_eq!(json["seed"], seed);
                std::fs::remove_dir_all(&dir).unwrap();
            }
        }
    }
}

/// 5 significant digits, as a parameter would be printed.
fn sig5(v: f64) -> String {
    let d = (4 - v.abs().log10().floor() as i32).clamp(0, 12) as usize;
    format!("{v:.d$}")
}

#[test]
fn the_effect_is_only_in_truth_json() {
    let words = [
        "effect",
        "hidden",
        "truth",
        "beta",
        "amplitude",
        "threshold",
        "bump",
        "run-in",
        "eq. 42",
        "eq. (42",
        "eq. 59",
        "eq. (59",
        "generated",
        "law",
        "k_w",
        "a_w",
        "recorded-covariate",
        "unrecorded",
        "history",
        "seed",
    ];
    for kind in EffectKind::ALL {
        for strength in STRENGTHS {
            for seed in 1..=6 {
                let (files, truth) = effect_campaign(kind, strength, seed);
                assert_eq!(
                    files.iter().map(|f| f.0.as_str()).collect::<Vec<_>>(),
                    ["campaign.toml", "material.toml", "friction.csv", "wear.csv"]
                );
                let text: String = files
                    .iter()
                    .map(|f| f.1.to_lowercase())
                    .collect::<Vec<_>>()
                    .join("\n");
                for w in words {
                    assert!(
                        !text.contains(w),
                        "{kind:?} {seed}: data files contain '{w}'"
                    );
                }
                if kind != EffectKind::None {
                    assert!(!text.contains(&truth.form.to_lowercase()));
                }
                for (name, v) in &truth.parameters {
                    if *v != 0.0 && name != "x_ref" && name != "width_ln" {
                        let s = sig5(*v);
                        assert!(
                            !text.contains(&s),
                            "{kind:?} {seed}: {name} = {s} in the data"
                        );
                    }
                }
                let json = truth.to_json();
                assert!(json.contains(kind.name()));
                for name in truth.parameters.keys() {
                    assert!(json.contains(name.as_str()));
                }
            }
        }
    }
}

#[test]
fn generation_is_deterministic_per_seed() {
    for kind in EffectKind::ALL {
        let (a, ta) = effect_campaign(kind, Strength::Strong, 11);
        let (b, tb) = effect_campaign(kind, Strength::Strong, 11);
        assert_eq!(a, b);
        assert_eq!(ta.to_json(), tb.to_json());
        let (c, _) = effect_campaign(kind, Strength::Strong, 12);
        assert_ne!(a[3].1, c[3].1, "another seed, another wear.csv");
    }
    // written files equal the in-memory ones
    let (dir, _) = write(EffectKind::History, Strength::Weak, 3);
    let (files, truth) = effect_campaign(EffectKind::History, Strength::Weak, 3);
    for (rel, text) in &files {
        assert_eq!(&std::fs::read_to_string(dir.join(rel)).unwrap(), text);
    }
    assert_eq!(
        std::fs::read_to_string(dir.join("truth.json")).unwrap(),
        truth.to_json()
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Baseline residual RMS / noise floor over seeds 1..=N, per kind and strength.
fn residual_ratios(kind: EffectKind, strength: Strength, seeds: u64) -> Vec<f64> {
    (1..=seeds)
        .map(|seed| {
            let (dir, _) = write(kind, strength, seed);
            let r = baseline_rms(&dir) / NOISE_FLOOR;
            std::fs::remove_dir_all(&dir).unwrap();
            r
        })
        .collect()
}

fn mean(x: &[f64]) -> f64 {
    x.iter().sum::<f64>() / x.len() as f64
}

#[test]
fn none_campaigns_fit_the_baseline_at_the_noise_floor() {
    // with 20 conditions and 2 fitted parameters the expected RMS is
    // sqrt(18/20) = 0.95 x the floor; its sampling spread is ~17 %
    let r = residual_ratios(EffectKind::None, Strength::Strong, 20);
    eprintln!("none: baseline RMS / floor per seed {r:.2?}");
    // the linear law (a_w = 1 fixed) leaves a trend where a_w != 1
    for seed in 1..=6 {
        let (dir, truth) = write(EffectKind::None, Strength::Strong, seed);
        let pts = read_wear_data(&dir).unwrap().points();
        let d: Vec<f64> = pts
            .iter()
            .map(|p| (p.wear_rate_mm3_s / p.frictional_power_n_mm_s).ln())
            .collect();
        let m = mean(&d);
        let lin = (d.iter().map(|x| (x - m) * (x - m)).sum::<f64>() / d.len() as f64).sqrt();
        eprintln!(
            "none seed {seed}: a_w {:.3}, linear-law RMS / floor {:.2}",
            truth.a_w,
            lin / NOISE_FLOOR
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }
    for (i, x) in r.iter().enumerate() {
        assert!((0.55..=1.5).contains(x), "seed {}: {x:.2}", i + 1);
    }
    assert!((0.8..=1.1).contains(&mean(&r)), "mean {:.3}", mean(&r));
}

#[test]
fn strong_effects_raise_the_baseline_residual_clearly_above_the_floor() {
    let none = residual_ratios(EffectKind::None, Strength::Strong, 10);
    eprintln!(
        "{:<20} {:>8} {:>8} {:>8} {:>8}",
        "kind", "strength", "mean", "min", "max"
    );
    eprintln!(
        "{:<20} {:>8} {:>8.2} {:>8.2} {:>8.2}",
        "none",
        "-",
        mean(&none),
        none.iter().cloned().fold(f64::INFINITY, f64::min),
        none.iter().cloned().fold(0.0, f64::max)
    );
    for kind in &EffectKind::ALL[1..] {
        let mut means = Vec::new();
        for strength in STRENGTHS {
            let r = residual_ratios(*kind, strength, 10);
            let (lo, hi) = (
                r.iter().cloned().fold(f64::INFINITY, f64::min),
                r.iter().cloned().fold(0.0, f64::max),
            );
            eprintln!(
                "{:<20} {:>8} {:>8.2} {:>8.2} {:>8.2}",
                kind.name(),
                strength.name(),
                mean(&r),
                lo,
                hi
            );
            if strength == Strength::Strong {
                for (i, x) in r.iter().enumerate() {
                    assert!(*x > 2.5, "{kind:?} seed {}: {x:.2} x floor", i + 1);
                    assert!(*x > 2.0 * none[i], "{kind:?} seed {}", i + 1);
                }
            }
            means.push(mean(&r));
        }
        assert!(
            means[0] > mean(&none) && means[0] < means[1],
            "{kind:?} {means:?}"
        );
    }
}

#[test]
fn the_noiseless_excess_matches_the_strength() {
    for kind in &EffectKind::ALL[1..] {
        for strength in STRENGTHS {
            for seed in 1..=10 {
                let (_, t) = effect_campaign(*kind, strength, seed);
                assert!(
                    (t.excess / strength.excess() - 1.0).abs() < 1e-6,
                    "{kind:?} {strength:?} {seed}: {} vs {}",
                    t.excess,
                    strength.excess()
                );
            }
        }
    }
    let (_, t) = effect_campaign(EffectKind::None, Strength::Strong, 1);
    assert_eq!(t.excess, 0.0);
    assert!(t.conditions.iter().all(|c| c.factor == 1.0));
}

#[test]
fn the_std_columns_show_the_lab_scatter() {
    // friction: 9 % per repetition; wear: 12 % beyond the friction's, so the
    // mass loss of a repetition scatters by sqrt(0.12^2 + (a_w 0.09)^2) ~ 15 %
    let (mut fr, mut wr, mut k) = (0.0, 0.0, 0.0);
    for seed in 1..=10 {
        let (dir, truth) = write(EffectKind::None, Strength::Weak, seed);
        let f = FrictionTable::read(&dir.join("friction.csv")).unwrap();
        let w = WearTable::read(&dir.join("wear.csv")).unwrap();
        for (a, b) in f.rows.iter().zip(&w.rows) {
            fr += a.mu_std.unwrap() / a.mu;
            wr += b.mass_loss_std_mg.unwrap()
                / b.mass_loss_mg
                / (0.12f64.powi(2) + (truth.a_w * 0.09).powi(2)).sqrt();
            k += 1.0;
        }
        std::fs::remove_dir_all(&dir).unwrap();
    }
    let (fr, wr) = (fr / k, wr / k);
    eprintln!("mean mu_std / mu = {fr:.4}; mean mass std / expected = {wr:.3}");
    // the sample std of 5 values is biased low by c4(5) = 0.94
    assert!((0.075..0.095).contains(&fr), "{fr}");
    assert!((0.85..1.05).contains(&wr), "{wr}");
}

#[test]
fn cli_writes_the_campaign_and_keeps_the_effect_out_of_its_output() {
    let dir = tmp(EffectKind::Condition, Strength::Weak, 2).with_extension("cli");
    let _ = std::fs::remove_dir_all(&dir);
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_treadwear"))
        .args([
            "samples",
            "effect",
            "--kind",
            "condition",
            "--strength",
            "weak",
        ])
        .args(["--seed", "2", "--out"])
        .arg(&dir)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.contains("20 conditions x 5 repetitions"), "{stdout}");
    assert!(!stdout.contains("condition "), "{stdout}");
    let (files, truth) = effect_campaign(EffectKind::Condition, Strength::Weak, 2);
    for (rel, text) in &files {
        assert_eq!(&std::fs::read_to_string(dir.join(rel)).unwrap(), text);
    }
    assert_eq!(
        std::fs::read_to_string(dir.join("truth.json")).unwrap(),
        truth.to_json()
    );
    std::fs::remove_dir_all(&dir).unwrap();
    // an unknown kind names the known ones
    let bad = std::process::Command::new(env!("CARGO_BIN_EXE_treadwear"))
        .args(["samples", "effect", "--kind", "magic", "--out"])
        .arg(&dir)
        .output()
        .unwrap();
    assert!(!bad.status.success());
    let err = String::from_utf8_lossy(&bad.stderr);
    assert!(
        err.contains("recorded-covariate") && err.contains("unrecorded"),
        "{err}"
    );
    assert!(!dir.exists());
}
