//! `treadwear bench wear`: the multi-run wear test on both validation tests
//! of a campaign (default `samples/lab-a`), post-processing re-meshing (PP)
//! and adaptive meshing (AM), on the 256-element pre-conditioned mesh
//! (`bench::fe::preconditioned_mesh(32, 8)`, the demo's layout): wall time
//! in total and per run, increments, the AM/PP time ratio (the paper
//! reports PP 62 % and 40 % cheaper), the cumulative mass against the closed
//! form `runs · ρ k_w μ_sp p A L_sp` of steady sliding, and PP against AM
//! (mass, final contour). The wear law is the campaign's linear
//! relative-error fit, as `treadwear wear` uses by default. Then the speed
//! option: PP with the steady-state extrapolation of the sand-paper step
//! ([`crate::wear::steady`], default window) against full PP: wall time,
//! speed-up, cumulative mass error (threshold 0.5 %), contour RMS.

use crate::error::{Error, Result};
use crate::pipeline::wear::{wear, LawSource, WearReport, WearRequest};
use crate::wear::{Algorithm, NodalLaw, SteadyWindow};
use std::path::PathBuf;

/// Arguments of `treadwear bench wear`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Campaign with the validation tests.
    #[arg(long, default_value = "samples/lab-a")]
    pub campaign: PathBuf,
    /// Runs per test (default: each test's `runs`).
    #[arg(long)]
    pub runs: Option<usize>,
    /// Length over which the nodal wear is spread (mm).
    #[arg(long, default_value_t = 1.0)]
    pub spread_mm: f64,
}

/// Node-wise RMS distance (mm) of two contour CSVs with the same nodes.
fn contour_rms(a: &std::path::Path, b: &std::path::Path) -> Result<f64> {
    let (ca, cb) = (
        crate::io::read_contour_csv(a)?,
        crate::io::read_contour_csv(b)?,
    );
    if ca.points.len() != cb.points.len() || ca.points.is_empty() {
        return Err(Error::stage(
            "bench wear",
            "the two worn contours differ in length",
        ));
    }
    let s: f64 = ca
        .points
        .iter()
        .zip(&cb.points)
        .map(|(p, q)| (p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2))
        .sum();
    Ok((s / ca.points.len() as f64).sqrt())
}

/// Run the benchmark.
pub fn run(args: &Args) -> Result<()> {
    let campaign = crate::config::Campaign::read(&args.campaign)?;
    let mesh = crate::bench::fe::preconditioned_mesh(32, 8)?;
    let scratch = std::env::temp_dir().join(format!("treadwear-bench-wear-{}", std::process::id()));
    println!(
        "treadwear bench wear ({}; pre-conditioned 32x8 mesh, {} elements; release build, one thread; spread {} mm)",
        args.campaign.display(),
        mesh.elements.len(),
        args.spread_mm
    );
    println!(
        "{:<12} {:>3} {:>5} | {:>8} {:>8} {:>7} | {:>11} {:>11} {:>7} | {:>7}",
        "test",
        "alg",
        "runs",
        "total s",
        "per run",
        "incr",
        "mass mg",
        "closed mg",
        "gap",
        "min SJ"
    );
    let mut speed = Vec::new();
    for test in &campaign.tests {
        let request = |algorithm, steady, out: &PathBuf| WearRequest {
            mesh: mesh.clone(),
            mesh_source: "pre-conditioned 32x8".into(),
            campaign: args.campaign.clone(),
            test: test.clone(),
            algorithm,
            runs: args.runs,
            law: LawSource::Fit,
            nodal_law: NodalLaw::Density,
            solver: crate::fe::Params::default(),
            spread_mm: args.spread_mm,
            steady,
            progress: None,
            out: out.clone(),
        };
        let mut reports: Vec<(WearReport, PathBuf)> = Vec::new();
        for (name, algorithm) in [
            ("pp", Algorithm::PostProcessing),
            ("am", Algorithm::Adaptive { update_every: 1 }),
        ] {
            let out = scratch.join(format!("{test}-{name}"));
            let req = request(algorithm, None, &out);
            let r = match wear(&req) {
                Ok(r) => r,
                Err(e) => {
                    println!("{test:<12} {name:>3}: failed: {e}");
                    continue;
                }
            };
            let n = r.runs.len();
            let last = r.runs.last().map(|x| &x.record);
            let mass = last.map_or(0.0, |x| x.cumulative_mass_loss_mg);
            // Steady sliding over the whole abrasive track, every run:
            // D = μ_sp p A L (N mm), mass = ρ k_w D (a_w = 1).
            let b = campaign.block;
            let closed = n as f64
                * b.density_g_per_mm3
                * 1e3
                * r.wear_law.k_w
                * (r.mu_sp
                    * r.pressure_mpa
                    * b.length_mm
                    * b.width_mm
                    * campaign.rig.abrasive_track_mm)
                    .powf(r.wear_law.a_w);
            let increments: usize = r.runs.iter().map(|x| x.record.increments).sum();
            let min_sj = r
                .runs
                .iter()
                .map(|x| x.record.min_scaled_jacobian)
                .fold(f64::INFINITY, f64::min);
            println!(
                "{:<12} {:>3} {:>5} | {:>8.2} {:>8.3} {:>7} | {:>11.3} {:>11.3} {:>6.2}% | {:>7.3}",
                test,
                name,
                n,
                r.total_wall_s,
                r.total_wall_s / n.max(1) as f64,
                increments,
                mass,
                closed,
                100.0 * (mass / closed - 1.0),
                min_sj
            );
            reports.push((r, out));
        }
        if let [(pp, pp_dir), (am, am_dir)] = &reports[..] {
            let mp = pp
                .runs
                .last()
                .map_or(0.0, |x| x.record.cumulative_mass_loss_mg);
            let ma = am
                .runs
                .last()
                .map_or(0.0, |x| x.record.cumulative_mass_loss_mg);
            let rms = contour_rms(
                &pp_dir.join("worn_contour.csv"),
                &am_dir.join("worn_contour.csv"),
            )?;
            println!(
                "{:<12} PP vs AM: mass {:+.3} %, final contour node-wise RMS {:.4} mm, AM/PP time {:.2} (PP {:.0} % cheaper)",
                test,
                100.0 * (mp / ma - 1.0),
                rms,
                am.total_wall_s / pp.total_wall_s,
                100.0 * (1.0 - pp.total_wall_s / am.total_wall_s)
            );
        }
        // The speed option against full PP (the first report, if PP ran).
        let Some((pp, pp_dir)) = reports
            .first()
            .filter(|(r, _)| r.algorithm == Algorithm::PostProcessing)
        else {
            continue;
        };
        let w = SteadyWindow::default();
        let out = scratch.join(format!("{test}-pp-steady"));
        let line = match wear(&request(Algorithm::PostProcessing, Some(w), &out)) {
            Err(e) => format!("{test:<12} PP steady: failed: {e}"),
            Ok(st) => {
                let cum = |r: &WearReport| {
                    r.runs
                        .last()
                        .map_or(0.0, |x| x.record.cumulative_mass_loss_mg)
                };
                let incr =
                    |r: &WearReport| r.runs.iter().map(|x| x.record.increments).sum::<usize>();
                let err = 100.0 * (cum(&st) / cum(pp) - 1.0);
                let from = st.runs.iter().filter_map(|x| x.record.extrapolated_from_s);
                format!(
                    "{:<12} PP steady (tol {:e}, {} mm/{} incr): {:.2} s vs {:.2} s, speed-up {:.2}x, incr {} vs {}, {}/{} runs extrapolated (from <= {:.3} s of {:.1} s), mass error {:+.4} % ({}), contour RMS vs full PP {:.2e} mm",
                    test,
                    w.tol,
                    w.window_mm,
                    w.increments,
                    st.total_wall_s,
                    pp.total_wall_s,
                    pp.total_wall_s / st.total_wall_s,
                    incr(&st),
                    incr(pp),
                    from.clone().count(),
                    st.runs.len(),
                    from.fold(0.0, f64::max),
                    campaign.rig.abrasive_track_mm / st.velocity_mm_s,
                    err,
                    if err.abs() <= 0.5 { "<= 0.5 %: ok" } else { "> 0.5 %: FAILS" },
                    contour_rms(&pp_dir.join("worn_contour.csv"), &out.join("worn_contour.csv"))?
                )
            }
        };
        speed.push(line);
    }
    println!("speed option: steady-state extrapolation of the sand-paper step vs full PP (threshold: mass error <= 0.5 %)");
    for line in &speed {
        println!("{line}");
    }
    println!(
        "closed form: runs x rho k_w (mu_sp p A L_sp)^a_w; the gap is the mu ramp at the start of the sand-paper step and the block's own shear (Eq. 47 integrates the nodal friction work, not mu F_N L)"
    );
    let _ = std::fs::remove_dir_all(&scratch);
    match crate::bench::peak_memory_mib() {
        Some(m) => println!("peak memory: {m:.1} MiB"),
        None => println!("peak memory: unknown"),
    }
    Ok(())
}
