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

use crate::discrepancy::{run_loop, CampaignData, Condition, LoopParams};
use crate::error::Result;
use crate::rng::Rng;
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

/// Run the benchmark.
pub fn run(a: &Args) -> Result<()> {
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
