//! The test level's check of a mass series: does the weighed cumulative
//! mass depart from the simulated one by a trend over the runs (a run-in, a
//! glazing, a change of the abrasive) that the law does not have?
//!
//! With w_k the weighed and s_k the simulated cumulative mass after run
//! r_k, the log ratio y_k = ln(w_k / s_k) is regressed on ln r_k (a power of
//! the distance, the form a history effect takes at campaign level). The
//! slope's significance is a permutation test of the correlation of y and
//! ln r (two-sided, |r| of 9 999 random orderings of y against the
//! observed; exact in level for any noise that is exchangeable over the
//! runs). Cumulative weighings are correlated over the runs (each holds the
//! ones before), which makes a trend look more regular than independent
//! noise would: the test is a screen that reports, not a selection that
//! changes the law.

use super::stats::{correlation, permutation};
use crate::rng::Rng;

/// Random orderings of the permutation test.
pub const SERIES_PERMUTATIONS: usize = 9_999;

/// A trend of ln(weighed / simulated) over ln(run).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct SeriesTrend {
    /// Weighed runs used.
    pub n: usize,
    /// d ln(w/s) / d ln(run): the exponent b of a factor (s / s0)^b the
    /// series would need.
    pub slope: f64,
    /// Correlation of ln(w/s) with ln(run).
    pub r: f64,
    /// Two-sided permutation p-value of r.
    pub p_value: f64,
}

/// The trend of `(run, weighed, simulated)` triples (runs ≥ 1, positive
/// masses); none with fewer than 4 usable runs (with 3, the 3! = 6
/// orderings cannot reach 5 %) or when ln r or ln(w/s) is constant.
pub fn series_trend(points: &[(u32, f64, f64)], seed: u64) -> Option<SeriesTrend> {
    let pts: Vec<(f64, f64)> = points
        .iter()
        .filter(|(r, w, s)| *r >= 1 && *w > 0.0 && *s > 0.0 && w.is_finite() && s.is_finite())
        .map(|&(r, w, s)| ((r as f64).ln(), (w / s).ln()))
        .collect();
    if pts.len() < 4 {
        return None;
    }
    let x: Vec<f64> = pts.iter().map(|p| p.0).collect();
    let y: Vec<f64> = pts.iter().map(|p| p.1).collect();
    let r = correlation(&x, &y);
    let n = x.len() as f64;
    let mx = x.iter().sum::<f64>() / n;
    let my = y.iter().sum::<f64>() / n;
    let sxx: f64 = x.iter().map(|v| (v - mx) * (v - mx)).sum();
    let syy: f64 = y.iter().map(|v| (v - my) * (v - my)).sum();
    if sxx <= 0.0 || syy <= 1e-300 {
        return None;
    }
    let slope = x
        .iter()
        .zip(&y)
        .map(|(a, b)| (a - mx) * (b - my))
        .sum::<f64>()
        / sxx;
    let mut rng = Rng::new(seed);
    let mut order = Vec::new();
    let mut yp = vec![0.0; y.len()];
    let mut hits = 0usize;
    for _ in 0..SERIES_PERMUTATIONS {
        permutation(&mut rng, y.len(), &mut order);
        for (k, &j) in order.iter().enumerate() {
            yp[k] = y[j];
        }
        if correlation(&x, &yp).abs() >= r.abs() - 1e-12 {
            hits += 1;
        }
    }
    Some(SeriesTrend {
        n: x.len(),
        slope,
        r,
        p_value: (1 + hits) as f64 / (1 + SERIES_PERMUTATIONS) as f64,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_power_of_the_run_is_found_with_its_exponent_and_a_flat_ratio_is_not() {
        let runs = [1u32, 2, 3, 5, 10, 15, 20];
        let pts: Vec<(u32, f64, f64)> = runs
            .iter()
            .map(|&r| (r, 5.0 * r as f64 * (r as f64).powf(-0.2), 5.0 * r as f64))
            .collect();
        let t = series_trend(&pts, 1).unwrap();
        assert!((t.slope + 0.2).abs() < 1e-12, "{t:?}");
        assert!(t.p_value < 0.01, "{t:?}");
        // Null: independent 3 % noise on a flat ratio; the level holds
        // over 200 seeds (5 % nominal: binomial 95 % band up to 8.5 %).
        let mut rng = Rng::new(7);
        let mut hits = 0;
        for seed in 0..200 {
            let pts: Vec<(u32, f64, f64)> = runs
                .iter()
                .map(|&r| (r, r as f64 * (1.0 + 0.03 * rng.normal()), r as f64))
                .collect();
            if series_trend(&pts, seed).unwrap().p_value <= 0.05 {
                hits += 1;
            }
        }
        assert!(hits <= 17, "{hits} of 200 null series flagged at 5 %");
        assert!(series_trend(&pts[..3], 1).is_none());
    }
}
