//! The acceptance measurement of issue 13 at campaign level, a small slice
//! of `treadwear bench loop --confusion` (src/bench/discrepancy.rs).
//!
//! Goal: on generated campaigns with one hidden effect
//! (`treadwear samples effect`), the loop selects the truth's covariate
//! where the full benchmark says it is reliable, says "no effect found" on
//! null campaigns, and never makes the cross-validated error worse.
//! Set-up: strong effects, seeds 0..5 per kind; null campaigns, seeds
//! 0..30; 199 permutations at level 0.05 (the defaults). Expected, from the
//! full benchmark (30 seeds per kind and strength, 200 null seeds, see
//! docs/discrepancy.md): `recorded-covariate` and `history` strong were
//! 30/30 correct, so all 5 here; `unrecorded` strong 28/30, so at least
//! 4 of 5; `condition` strong only 23/30 (the bump in ln v is not one of
//! the loop's forms), so no selection threshold, only the error checks;
//! null 182/200 "no effect found" (9 % false positives, above the nominal
//! 5 %), 4 false positives in seeds 0..30, so at most 5 of 30;
//! CV error after ≤ before on every campaign.

use treadwear::bench::discrepancy::{score_campaign, Outcome, Scored};
use treadwear::discrepancy::LoopParams;
use treadwear::synth::effects::{EffectKind, Strength};

fn run(kind: EffectKind, strength: Strength, seeds: u64) -> Vec<Scored> {
    (0..seeds)
        .map(|seed| {
            let p = LoopParams {
                seed,
                ..Default::default()
            };
            score_campaign(kind, strength, seed, &p).unwrap()
        })
        .collect()
}

fn correct(rows: &[Scored]) -> usize {
    rows.iter()
        .filter(|r| r.outcome == Outcome::Correct)
        .count()
}

fn describe(rows: &[Scored]) -> String {
    rows.iter()
        .map(|r| {
            format!(
                "seed {}: truth {:?}, selected {:?}, {:?}, CV {:.4} -> {:.4}",
                r.truth.seed, r.truth.covariate, r.selected, r.outcome, r.cv_before, r.cv_after
            )
        })
        .collect::<Vec<_>>()
        .join("\n")
}

#[test]
fn strong_effects_select_the_truths_covariate_where_reliable() {
    for (kind, need) in [
        (EffectKind::RecordedCovariate, 5),
        (EffectKind::History, 5),
        (EffectKind::Unrecorded, 4),
        (EffectKind::Condition, 0),
    ] {
        let rows = run(kind, Strength::Strong, 5);
        let c = correct(&rows);
        assert!(
            c >= need,
            "{}: {c} of 5 correct, need {need}\n{}",
            kind.name(),
            describe(&rows)
        );
        assert!(
            rows.iter().all(|r| r.cv_ok()),
            "{}: CV error rose\n{}",
            kind.name(),
            describe(&rows)
        );
    }
}

#[test]
fn the_history_effect_is_found_on_the_sliding_distance() {
    let rows = run(EffectKind::History, Strength::Strong, 2);
    for r in &rows {
        assert_eq!(
            r.selected.first().map(|s| s.split(':').next().unwrap()),
            Some("sliding_distance_mm"),
            "{}",
            describe(&rows)
        );
        // found: the held-out error falls to within 1.2 x the noise floor
        assert_eq!(r.floor_ok(), Some(true), "{}", describe(&rows));
    }
}

#[test]
fn null_campaigns_give_no_effect_found() {
    let rows = run(EffectKind::None, Strength::Weak, 30);
    let wrong = rows.len() - correct(&rows);
    assert!(
        wrong <= 5,
        "{wrong} false positives of 30\n{}",
        describe(&rows)
    );
    assert!(rows.iter().all(|r| r.cv_ok()), "{}", describe(&rows));
}
