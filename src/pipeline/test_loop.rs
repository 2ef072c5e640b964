//! The test level of the discrepancy loop: each test's wear simulation
//! rerun with the loop's baseline law and with the extended law (the
//! effects it selected, `[[wear.extension]]`), and the test's errors before
//! and after: the weighed mass series (`mass.csv`) against the simulated one
//! run by run, and the photo-measured worn profile against the simulated
//! one along x (`crate::compare`).
//!
//! Both reruns start from the same mesh of the photo-measured before
//! contour (the main job's, [`TestPrep`]), with the same solver settings, so
//! the difference between them is the law alone. "Before" is the loop's
//! baseline (Eq. 42 with k_w, a_w fitted in log space), not the law the main
//! job used (the linear law by default): the loop's before/after must differ
//! by its effects only.

use crate::compare::{compare_contours, CompareParams};
use crate::discrepancy::series::{series_trend, SeriesTrend};
use crate::error::{Error, Result};
use crate::io::OutDir;
use crate::pipeline::run::{RunJob, TestPrep};
use crate::pipeline::wear::{wear, LawSource, WearRequest};
use crate::wear::NodalLaw;
use serde::Serialize;
use std::path::Path;
use std::sync::Arc;

/// One test rerun with one law.
#[derive(Debug, Clone, Serialize)]
pub struct TestFit {
    /// RMS of the simulated minus the photo-measured wear profile (mm).
    pub profile_rms_mm: f64,
    /// Relative RMS error of the simulated cumulative mass loss against
    /// the weighed one over the weighed runs ([`mass_rel_rmse`]); none
    /// without mass.csv.
    pub mass_rel_rmse: Option<f64>,
    /// Simulated cumulative mass loss after each run (mg).
    pub simulated_mg: Vec<f64>,
}

/// One test in `loop.json`'s `tests`.
#[derive(Debug, Clone, Serialize)]
pub struct TestLoopEntry {
    pub name: String,
    /// "completed" or "failed".
    pub status: &'static str,
    pub error: Option<String>,
    pub mass_rel_rmse_before: Option<f64>,
    pub mass_rel_rmse_after: Option<f64>,
    pub profile_rms_before_mm: Option<f64>,
    pub profile_rms_after_mm: Option<f64>,
    /// Final simulated mass loss before and after, and the weighed one (mg).
    pub simulated_mg_before: Option<f64>,
    pub simulated_mg_after: Option<f64>,
    pub weighed_mg: Option<f64>,
    /// Weighed (run, cumulative mg).
    pub weighed_series_mg: Vec<(u32, f64)>,
    /// Simulated cumulative mg per run, before and after.
    pub simulated_series_before_mg: Vec<f64>,
    pub simulated_series_after_mg: Vec<f64>,
    /// Trend of ln(weighed / simulated) over ln(run) with the extended law
    /// ([`crate::discrepancy::series::series_trend`]).
    pub series_trend_after: Option<SeriesTrend>,
    /// What the extended law leaves unexplained in this test's series: a
    /// trend over the runs at the 5 % level, stated, not fitted.
    pub not_attributed: Option<String>,
}

impl TestLoopEntry {
    /// A test that could not be rerun.
    pub fn failed(name: &str, error: String) -> TestLoopEntry {
        TestLoopEntry {
            name: name.to_string(),
            status: "failed",
            error: Some(error),
            mass_rel_rmse_before: None,
            mass_rel_rmse_after: None,
            profile_rms_before_mm: None,
            profile_rms_after_mm: None,
            simulated_mg_before: None,
            simulated_mg_after: None,
            weighed_mg: None,
            weighed_series_mg: Vec::new(),
            simulated_series_before_mg: Vec::new(),
            simulated_series_after_mg: Vec::new(),
            series_trend_after: None,
            not_attributed: None,
        }
    }
}

/// Level of the series-trend screen.
pub const SERIES_LEVEL: f64 = 0.05;

/// The trend of the weighed against the simulated series, and the remark
/// when it is significant at [`SERIES_LEVEL`].
fn trend(weighed: &[(u32, f64)], simulated: &[f64]) -> (Option<SeriesTrend>, Option<String>) {
    let pts: Vec<(u32, f64, f64)> = weighed
        .iter()
        .filter(|(r, _)| *r >= 1 && (*r as usize) <= simulated.len())
        .map(|&(r, w)| (r, w, simulated[r as usize - 1]))
        .collect();
    let t = series_trend(&pts, 1);
    let note = t.filter(|t| t.p_value <= SERIES_LEVEL).map(|t| {
        format!(
            "the weighed mass series departs from the simulation by a trend over the runs: weighed/simulated ∝ run^{:.3} (r = {:.2}, permutation p = {:.4} over {} weighings); the law has no term for it (a run-in, glazing or wear of the abrasive would show so)",
            t.slope, t.r, t.p_value, t.n
        )
    });
    (t, note)
}

/// sqrt(mean over the weighed runs r of ((s_r - w_r) / w_r)²), with s_r the
/// simulated cumulative mass after run r; runs beyond the simulation and
/// weighings ≤ 0 are left out; none when no run is left.
pub fn mass_rel_rmse(simulated: &[f64], weighed: &[(u32, f64)]) -> Option<f64> {
    let e: Vec<f64> = weighed
        .iter()
        .filter(|(r, w)| *r >= 1 && (*r as usize) <= simulated.len() && *w > 0.0)
        .map(|&(r, w)| (simulated[r as usize - 1] - w) / w)
        .collect();
    if e.is_empty() {
        return None;
    }
    Some((e.iter().map(|x| x * x).sum::<f64>() / e.len() as f64).sqrt())
}

/// Rerun the wear test of `prep` with `law` into `out` (the wear stage's
/// files) and compare it with the photos and the weighings.
pub fn fit_with_law(job: &RunJob, prep: &TestPrep, law: LawSource, out: &Path) -> Result<TestFit> {
    let report = wear(&WearRequest {
        mesh: prep.quad.clone(),
        mesh_source: format!("mesh of the before contour of test {}", prep.test),
        campaign: job.campaign.clone(),
        test: prep.test.clone(),
        algorithm: job.algorithm,
        runs: job.runs,
        law,
        nodal_law: NodalLaw::Density,
        solver: Default::default(),
        spread_mm: job.spread_mm,
        steady: None,
        progress: None,
        out: out.to_path_buf(),
    })?;
    let simulated: Vec<f64> = report
        .runs
        .iter()
        .map(|r| r.record.cumulative_mass_loss_mg)
        .collect();
    let sim_after = crate::io::read_contour_csv(&out.join("worn_contour.csv"))?;
    let c = compare_contours(
        &prep.before_mm,
        &prep.after_mm,
        &prep.sim_before,
        &sim_after,
        prep.leading,
        &CompareParams::default(),
    )
    .map_err(|e| Error::stage("compare", e.to_string()))?;
    Ok(TestFit {
        profile_rms_mm: c.profile_rms_mm,
        mass_rel_rmse: mass_rel_rmse(&simulated, &prep.mass_rows),
        simulated_mg: simulated,
    })
}

/// Rerun every test with `before` and `after` into
/// `dir/tests/<test>/wear_before/` and `.../wear_after/`, `jobs` tests at
/// once; a test that fails is reported with its error, the others go on.
pub fn loop_tests(
    job: &RunJob,
    preps: &[Arc<TestPrep>],
    before: &LawSource,
    after: &LawSource,
    dir: &OutDir,
) -> Result<Vec<TestLoopEntry>> {
    let paths: Vec<_> = preps
        .iter()
        .map(|p| {
            Ok((
                dir.path(&format!("tests/{}/wear_before", p.test))?,
                dir.path(&format!("tests/{}/wear_after", p.test))?,
            ))
        })
        .collect::<Result<_>>()?;
    let next = std::sync::atomic::AtomicUsize::new(0);
    let results = std::sync::Mutex::new(Vec::new());
    let jobs = job.jobs.max(1).min(preps.len().max(1));
    std::thread::scope(|s| {
        for _ in 0..jobs {
            s.spawn(|| loop {
                let k = next.fetch_add(1, std::sync::atomic::Ordering::SeqCst);
                if k >= preps.len() {
                    break;
                }
                let p = &preps[k];
                let r = fit_with_law(job, p, before.clone(), &paths[k].0)
                    .and_then(|b| fit_with_law(job, p, after.clone(), &paths[k].1).map(|a| (b, a)));
                results.lock().expect("a test thread panicked").push((k, r));
            });
        }
    });
    let mut results = results.into_inner().expect("a test thread panicked");
    results.sort_by_key(|r| r.0);
    Ok(results
        .into_iter()
        .map(|(k, r)| {
            let p = &preps[k];
            let weighed_mg = p.mass_rows.last().map(|r| r.1);
            match r {
                Ok((b, a)) => {
                    let (series_trend_after, not_attributed) = trend(&p.mass_rows, &a.simulated_mg);
                    TestLoopEntry {
                        name: p.test.clone(),
                        status: "completed",
                        error: None,
                        mass_rel_rmse_before: b.mass_rel_rmse,
                        mass_rel_rmse_after: a.mass_rel_rmse,
                        profile_rms_before_mm: Some(b.profile_rms_mm),
                        profile_rms_after_mm: Some(a.profile_rms_mm),
                        simulated_mg_before: b.simulated_mg.last().copied(),
                        simulated_mg_after: a.simulated_mg.last().copied(),
                        weighed_mg,
                        weighed_series_mg: p.mass_rows.clone(),
                        simulated_series_before_mg: b.simulated_mg,
                        simulated_series_after_mg: a.simulated_mg,
                        series_trend_after,
                        not_attributed,
                    }
                }
                Err(e) => TestLoopEntry {
                    weighed_mg,
                    weighed_series_mg: p.mass_rows.clone(),
                    ..TestLoopEntry::failed(&p.test, e.to_string())
                },
            }
        })
        .collect())
}

#[cfg(test)]
mod tests {
    use super::mass_rel_rmse;

    #[test]
    fn mass_rel_rmse_is_the_rms_of_the_relative_errors_over_the_weighed_runs() {
        let sim = [1.0, 2.0, 3.0, 4.0];
        // Runs 2 and 4 weighed: errors (2 - 2.5)/2.5 = -0.2, (4 - 5)/5 = -0.2.
        let e = mass_rel_rmse(&sim, &[(2, 2.5), (4, 5.0)]).unwrap();
        assert!((e - 0.2).abs() < 1e-12, "{e}");
        // A run beyond the simulation and a zero weighing are left out.
        let e = mass_rel_rmse(&sim, &[(0, 1.0), (1, 0.0), (3, 2.0), (9, 1.0)]).unwrap();
        assert!((e - 0.5).abs() < 1e-12, "{e}");
        assert_eq!(mass_rel_rmse(&sim, &[]), None);
    }
}
