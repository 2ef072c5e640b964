//! Run-in of an unworn block (beyond the paper) and the Fig. 18 comparison
//! of the unworn and the pre-conditioned block (`treadwear bench runin`).
//!
//! One run-in serves both tests: the 30 x 11.245 mm block with 1 mm bottom
//! edge radii (the smallest of 0.3, 0.5, 1.0 mm whose leading face does not
//! roll onto the counter surface on this grid, see `bench::runin`), 32 x 8
//! elements, test p1.2-v100 of `samples/lab-a`, 8 post-processing runs at
//! k_w = 10 x the campaign's fitted k_w (the cumulative wear of ~80 runs at
//! the fitted k_w; 9 runs would take the leading corner element below the
//! scaled-Jacobian limit 0.2), wear spread over 1 mm.
//!
//! `cargo test --release --test wear_runin -- --nocapture` prints the figures.

use std::path::Path;
use std::sync::OnceLock;
use treadwear::bench::runin::{rounded_block_mesh, run_in, RunIn, Setup, BLOCK_MM};

const RUNS: usize = 8;
const K_W_FACTOR: f64 = 10.0;
const RADIUS_MM: f64 = 1.0;

struct Figures {
    unworn: RunIn,
    pre: RunIn,
}

fn figures() -> &'static Figures {
    static F: OnceLock<Figures> = OnceLock::new();
    F.get_or_init(|| {
        let campaign = Path::new(env!("CARGO_MANIFEST_DIR")).join("samples/lab-a");
        let setup = Setup::new(&campaign, "p1.2-v100", K_W_FACTOR).unwrap();
        let [l, h] = BLOCK_MM;
        let mesh = rounded_block_mesh(l, h, RADIUS_MM, 32, 8).unwrap();
        let unworn = run_in(&setup, &mesh, RUNS, 1.0, &|k| k == 1 || k == RUNS).unwrap();
        let pre_mesh = treadwear::bench::fe::preconditioned_mesh(32, 8).unwrap();
        let pre = run_in(&setup, &pre_mesh, 1, 1.0, &|_| true).unwrap();
        println!("run | node peak/mean  wear peak/mean  pressure peak/mean | wear mm^3  max h mm  min SJ");
        for r in &unworn.rows {
            println!(
                "{:>3} | {:>14.3} {:>15.3} {:>19} | {:>9.4} {:>9.4} {:>7.3}",
                r.record.run,
                r.power.peak_to_mean,
                r.wear_peak.0,
                r.pressure
                    .map_or("-".into(), |p| format!("{:.3} @ {:.2}", p.peak_to_mean, p.peak_x_mm)),
                r.record.wear_volume_mm3,
                r.record.max_wear_depth_mm,
                r.record.min_scaled_jacobian
            );
        }
        Figures { unworn, pre }
    })
}

#[test]
fn run_in_lowers_the_leading_edge_peak_and_the_wear_per_run_settles() {
    let f = figures();
    let r = &f.unworn;
    assert!(r.failure.is_none(), "{:?}", r.failure);
    assert_eq!(r.rows.len(), RUNS);
    let (first, last) = (&r.rows[0], &r.rows[RUNS - 1]);
    // The power that wears (nodal power density smoothed over the 1 mm
    // spreading length, = the wear depth profile): its leading-edge peak
    // falls run by run, to below 60 % of the first run's (measured ~0.48).
    let (p1, pn) = (first.wear_peak.0, last.wear_peak.0);
    println!("smoothed power peak/mean: run 1 {p1:.3}, run {RUNS} {pn:.3}");
    assert!(first.wear_peak.1 < 2.0, "peak at x = {}", first.wear_peak.1);
    assert!(pn < 0.6 * p1, "run 1 {p1}, run {RUNS} {pn}");
    for w in r.rows.windows(2) {
        assert!(
            w[1].wear_peak.0 < w[0].wear_peak.0 * 1.02,
            "run {}: {} after {}",
            w[1].record.run,
            w[1].wear_peak.0,
            w[0].wear_peak.0
        );
    }
    // The wear per run settles: total volume (a_w = 1: k_w times the
    // friction work, shape-independent) within 0.5 % over the last 5 runs;
    // the largest wear depth per run within 12 % of its mean over the last
    // 5 runs, and changing by less than 5 % in the last run (26 % in the
    // second).
    let vb = r.volume_band(5);
    let db = r.depth_band(5);
    let h = |k: usize| r.rows[k].record.max_wear_depth_mm;
    let last_change = (h(RUNS - 1) - h(RUNS - 2)).abs() / h(RUNS - 2);
    println!(
        "last 5 runs: volume band {:.3} %, max depth band {:.2} %, last change {:.2} %",
        100.0 * vb,
        100.0 * db,
        100.0 * last_change
    );
    assert!(vb < 0.005, "{vb}");
    assert!(db < 0.12, "{db}");
    assert!(last_change < 0.05, "{last_change}");
}

#[test]
fn fig18_leading_edge_peak_unworn_smoother_preconditioned_more_wear_at_the_leading_edge() {
    let f = figures();
    let (u, p) = (&f.unworn.rows[0], &f.pre.rows[0]);
    println!(
        "unworn: nodal power peak/mean {:.3} at x = {:.2} mm, smoothness {:.3}, smoothed {:.3}",
        u.power.peak_to_mean, u.power.peak_x_mm, u.power.smoothness, u.wear_peak.0
    );
    println!(
        "pre-conditioned: nodal power peak/mean {:.3} at x = {:.2} mm, smoothness {:.3}, smoothed {:.3}",
        p.power.peak_to_mean, p.power.peak_x_mm, p.power.smoothness, p.wear_peak.0
    );
    // The unworn block's power peaks at the leading edge (leading at min x,
    // x = 0): within 2 mm of it.
    assert!(u.power.peak_x_mm < 2.0, "{}", u.power.peak_x_mm);
    // Lower and smoother on the pre-conditioned block: peak/mean below
    // 75 % (measured 3.40 vs 6.35), smoothness below 50 % (1.78 vs 6.35),
    // smoothed peak below 75 % (1.95 vs 3.43).
    assert!(p.power.peak_to_mean < 0.75 * u.power.peak_to_mean);
    assert!(p.power.smoothness < 0.5 * u.power.smoothness);
    assert!(p.wear_peak.0 < 0.75 * u.wear_peak.0);
    // After the run-in the leading 5 mm have lost more than 3x the
    // trailing 5 mm (mean accumulated wear depth of the contact nodes).
    let (lead, trail) = (f.unworn.leading_wear_mm, f.unworn.trailing_wear_mm);
    println!("after {RUNS} runs: leading 5 mm {lead:.4} mm, trailing 5 mm {trail:.4} mm");
    assert!(trail > 0.0 && lead > 3.0 * trail, "{lead} vs {trail}");
}
