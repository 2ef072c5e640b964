//! Simulated, weighed and photo-derived mass loss (Section 3.3.2, Fig. 19).
//!
//! * **Simulated**: the cumulative mass loss after each run of the wear
//!   test (Σ nodal wear volume x width x ρ).
//! * **Weighed**: the test's `mass.csv` (cumulative, at the runs the block
//!   was weighed).
//! * **Photo-derived**: the worn side-profile area between the before and
//!   the after photo, times width and ρ (the paper's method, which came out
//!   18-20 % below the balance).
//!
//! The photo-vs-weighed gap has reasons this program can measure, and
//! [`MassComparison::reasons`] names them with their size: material the
//! after contour shows *below* the before contour (stuck particles, which
//! subtract from the signed area), and the side profile standing for the
//! whole block (a wear that varies across the width, or wear of the side
//! faces, is invisible in a side photo).

use serde::Serialize;

/// One weighed run against the simulation.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MassPoint {
    pub run: u32,
    pub simulated_mg: f64,
    pub weighed_mg: f64,
    /// `100 (simulated / weighed − 1)`; NaN when nothing was weighed (0 mg).
    pub error_pct: f64,
}

/// Simulated, weighed and photo-derived mass loss.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MassComparison {
    /// Simulated cumulative mass loss after the last run, mg.
    pub simulated_mg: f64,
    /// Cumulative mass loss weighed at the last weighed run the simulation
    /// reached, mg (None without mass.csv).
    pub weighed_mg: Option<f64>,
    /// Photo-derived mass loss, mg.
    pub photo_mg: f64,
    /// `100 (simulated / weighed − 1)` at the last weighed run.
    pub simulated_vs_weighed_pct: Option<f64>,
    /// `100 (photo / weighed − 1)` (the paper's −18 to −20 %).
    pub photo_vs_weighed_pct: Option<f64>,
    /// `100 (photo / simulated − 1)`.
    pub photo_vs_simulated_pct: f64,
    /// Every weighed run the simulation reached.
    pub series: Vec<MassPoint>,
    /// What the program can say about the photo-vs-weighed gap.
    pub reasons: Vec<String>,
}

/// Compare the masses. `simulated[k]` is the cumulative mass after run
/// `k + 1`; `weighed` are `(run, cumulative mg)` rows; `added_mm2` the
/// area where the after contour lies outside the before contour and
/// `flagged_mm` the length of flagged (particle) sections of the profile;
/// `mass_per_area` converts a side area to mg (width x ρ x 1000).
pub fn compare_mass(
    simulated: &[f64],
    weighed: &[(u32, f64)],
    photo_mg: f64,
    added_mm2: f64,
    flagged_mm: f64,
    mass_per_area: f64,
) -> MassComparison {
    let pct = |a: f64, b: f64| {
        if b > 0.0 {
            100.0 * (a / b - 1.0)
        } else {
            f64::NAN
        }
    };
    let series: Vec<MassPoint> = weighed
        .iter()
        .filter(|(run, _)| *run >= 1 && (*run as usize) <= simulated.len())
        .map(|&(run, w)| {
            let s = simulated[run as usize - 1];
            MassPoint {
                run,
                simulated_mg: s,
                weighed_mg: w,
                error_pct: pct(s, w),
            }
        })
        .collect();
    let simulated_mg = simulated.last().copied().unwrap_or(0.0);
    // The comparison with the balance is at the last weighed run that the
    // simulation reached (normally the test's last run).
    let last = series.last();
    let weighed_mg = last.map(|p| p.weighed_mg);
    let simulated_vs_weighed_pct = last.map(|p| p.error_pct);
    let photo_vs_weighed_pct = weighed_mg.map(|w| pct(photo_mg, w));
    let mut reasons = Vec::new();
    if let Some(w) = weighed_mg.filter(|&w| w > 0.0) {
        let gap = w - photo_mg;
        let particles = added_mm2 * mass_per_area;
        reasons.push(format!(
            "photo {:.2} mg vs weighed {:.2} mg: gap {:+.2} mg ({:+.1} %)",
            photo_mg,
            w,
            -gap,
            pct(photo_mg, w)
        ));
        if added_mm2 > 0.0 {
            reasons.push(format!(
                "material below the before contour in the after photo (stuck particles, {flagged_mm:.2} mm of flagged profile): {added_mm2:.4} mm^2 = {particles:.2} mg subtracted from the photo-derived loss ({:.0} % of the gap)",
                if gap.abs() > 0.0 { 100.0 * particles / gap } else { 0.0 }
            ));
        }
        let rest = gap - particles;
        reasons.push(format!(
            "not explained by the profile: {rest:+.2} mg ({:.1} % of the weighed loss): wear the side photo cannot see (across the width, on the side faces, crumbs lost between runs)",
            100.0 * rest / w
        ));
    }
    MassComparison {
        simulated_mg,
        weighed_mg,
        photo_mg,
        simulated_vs_weighed_pct,
        photo_vs_weighed_pct,
        photo_vs_simulated_pct: pct(photo_mg, simulated_mg),
        series,
        reasons,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn series_and_gaps() {
        let sim: Vec<f64> = (1..=20).map(|k| 5.0 * k as f64).collect();
        let w = [(1, 4.0), (10, 55.0), (20, 110.0), (25, 140.0)];
        let m = compare_mass(&sim, &w, 88.0, 0.1, 0.4, 22.4);
        assert_eq!(m.series.len(), 3);
        assert!((m.series[0].error_pct - 25.0).abs() < 1e-12);
        assert!(
            (m.simulated_vs_weighed_pct.unwrap() - (100.0 / 110.0 - 1.0) * 100.0).abs() < 1e-12
        );
        assert_eq!(m.weighed_mg, Some(110.0));
        assert!((m.photo_vs_simulated_pct + 12.0).abs() < 1e-12);
        assert_eq!(m.reasons.len(), 3);
    }
}
