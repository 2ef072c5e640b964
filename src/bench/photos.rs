//! `treadwear bench photos`: photo-pair alignment and photo-derived wear on
//! the generated cases (`synth::bench_cases()`), per backend.
//!
//! Each case is rendered, written as a test folder (before.png, after.png,
//! test.toml, campaign.toml two levels up) into a temporary directory, and
//! `treadwear photos` runs on it in-process. Printed per case and backend:
//! - `align_px`: RMS over the block region (a grid inside the true before
//!   contour) of |estimated - true| before -> after pixel mapping, px; the
//!   truth is `Truth::before_px_to_after_px` (through the lens when the case
//!   has one), the estimate the alignment's composite map `D(S(U(p)))`;
//! - `k1` / `k1_true`: the estimated radial distortion (`-` when not
//!   determined and k1 = 0 is used; the joint estimate is then in
//!   brackets) and the case's true one;
//! - `mass_%`: photo-derived mass loss against the truth's (the true
//!   photographed profile's area x width x density), %;
//! - `prof_mm`: RMS of the wear profile h(x) against the one of the true
//!   contours on the same x grid, mm;
//! - wall and thread-CPU time of the alignment (grey conversion included)
//!   and of the whole command (reading, contours, alignment, wear, writing);
//! - peak resident memory of the process so far.
//!
//! Wall times include waiting for the CPU on a shared machine; the CPU
//! times are the one-thread cost.

use crate::compare::bottom_curve;
use crate::error::{Error, Result};
use crate::io::png_bytes;
use crate::io::OutDir;
use crate::photo::align::{rms_map_difference, Backend};
use crate::photo::Z95;
use crate::pipeline::photos::{photos_command, thread_cpu_s, CommandParams};
use std::time::Instant;

/// Arguments of `treadwear bench photos`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Only the cases whose name contains this text (a filter, not a list:
    /// `--case jpeg` runs every JPEG case).
    #[arg(long)]
    pub case: Option<String>,
    /// Generated cases: `standard` (the benchmark's cases), `holdout`
    /// (another camera set-up and rendering) or `all`.
    #[arg(long, default_value = "standard")]
    pub set: crate::synth::CaseSet,
    /// Lens model of the alignment: `radial` (default) or `none`.
    #[arg(long, default_value = "radial")]
    pub lens: crate::photo::align::LensMode,
}

/// Grid points (every `step` px) inside a pixel polygon.
pub fn region_points(poly: &[[f64; 2]], step: f64) -> Vec<[f64; 2]> {
    let (mut x0, mut y0, mut x1, mut y1) = (f64::MAX, f64::MAX, f64::MIN, f64::MIN);
    for p in poly {
        x0 = x0.min(p[0]);
        y0 = y0.min(p[1]);
        x1 = x1.max(p[0]);
        y1 = y1.max(p[1]);
    }
    let mut out = Vec::new();
    let mut y = y0;
    while y <= y1 {
        let mut x = x0;
        while x <= x1 {
            if crate::polygon::point_in_polygon([x, y], poly) {
                out.push([x, y]);
            }
            x += step;
        }
        y += step;
    }
    out
}

/// One row of the benchmark.
#[derive(Debug, Clone)]
pub struct Row {
    pub case: String,
    pub backend: Backend,
    pub megapixels: f64,
    pub inliers: usize,
    pub align_err_px: f64,
    pub mass_err_pct: f64,
    pub profile_rms_mm: f64,
    pub align_wall_s: f64,
    pub align_cpu_s: Option<f64>,
    pub photos_wall_s: f64,
    pub photos_cpu_s: Option<f64>,
    pub peak_mib: Option<f64>,
    /// Stated standard error of the mass loss, % of the true mass loss
    /// (NaN when not estimated).
    pub mass_se_pct: f64,
    /// Profile points with a stated standard error, and how many of them
    /// lie within their 95 % interval of the true h(x).
    pub profile_with_se: usize,
    pub profile_covered: usize,
}

fn opt(v: Option<f64>) -> String {
    v.map_or("-".into(), |v| format!("{v:.3}"))
}

/// Run the benchmark.
pub fn run(args: &Args) -> Result<()> {
    let base = std::env::temp_dir().join(format!("treadwear-bench-photos-{}", std::process::id()));
    let result = run_in(&base, args);
    let _ = std::fs::remove_dir_all(&base);
    result
}

fn run_in(base: &std::path::Path, args: &Args) -> Result<()> {
    let cases: Vec<_> = crate::synth::cases(args.set)
        .into_iter()
        .filter(|c| {
            args.case
                .as_ref()
                .is_none_or(|s| c.name.contains(s.as_str()))
        })
        .collect();
    if cases.is_empty() {
        return Err(Error::Argument {
            name: "--case".into(),
            value: args.case.clone().unwrap_or_default(),
            reason: "matches no generated case".into(),
        });
    }
    println!(
        "treadwear bench photos: {} generated cases, backends {:?}",
        cases.len(),
        Backend::available()
            .iter()
            .map(|b| b.name())
            .collect::<Vec<_>>()
    );
    println!(
        "{:<18} {:<7} {:>5} {:>6} {:>9} {:>20} {:>8} {:>8} {:>8} {:>15} {:>15} {:>8} {:>8} {:>7}",
        "case",
        "backend",
        "MP",
        "inl",
        "align_px",
        "k1 (+- se)",
        "k1_true",
        "mass_%",
        "prof_mm",
        "align_s wall/cpu",
        "photos_s wall/cpu",
        "peak_MiB",
        "mass_se%",
        "hcov95%"
    );
    let mut rows = Vec::new();
    for spec in &cases {
        let pair = crate::synth::render_pair(spec)?;
        let t = &pair.truth;
        let camp = base.join(&spec.name);
        let dir = camp.join("tests").join(&spec.name);
        let o = OutDir::new(&dir)?;
        o.write("before.png", png_bytes(&pair.before, false)?)?;
        o.write("after.png", png_bytes(&pair.after, false)?)?;
        o.write(
            "test.toml",
            format!("pressure_mpa = 1.0\nvelocity_mm_s = 100.0\nruns = 20\n\n[photo]\nblock_length_mm = {}\n", t.length_mm),
        )?;
        o.commit()?;
        std::fs::write(
            camp.join("campaign.toml"),
            format!(
                "[block]\nlength_mm = {}\nwidth_mm = {}\nheight_mm = {}\ndensity_g_per_mm3 = {}\n",
                t.length_mm, t.width_mm, spec.block_height_mm, t.density_g_per_mm3
            ),
        )
        .map_err(|e| Error::io(camp.join("campaign.toml"), e))?;
        let k1_true = t.lens.map_or(0.0, |l| l.k1);
        let region = region_points(&t.before_contour_px, 4.0);
        let mp = (pair.before.width() * pair.before.height()) as f64 / 1e6;
        for backend in Backend::available() {
            let mut params = CommandParams::default();
            params.align.backend = backend;
            params.align.lens.mode = args.lens;
            let out = base.join(format!("out-{}-{}", spec.name, backend.name()));
            let c0 = thread_cpu_s();
            let t0 = Instant::now();
            let run = photos_command(&dir, &out, &params);
            let wall = t0.elapsed().as_secs_f64();
            let cpu = c0.zip(thread_cpu_s()).map(|(a, b)| b - a);
            let (json, r) = match run {
                Ok(v) => v,
                Err(e) => {
                    println!("{:<18} {:<7} error: {e}", spec.name, backend.name());
                    continue;
                }
            };
            let al = &r.alignment;
            let err = rms_map_difference(
                &|p| al.map_before_to_after(p),
                &|p| t.before_px_to_after_px(p),
                &region,
            );
            let k1 = if al.lens.used {
                format!("{:+.5} +- {:.5}", al.lens.lens.k1, al.lens.k1_se)
            } else if al.lens.k1_estimate.is_finite() {
                format!("- ({:+.5} +- {:.5})", al.lens.k1_estimate, al.lens.k1_se)
            } else {
                "-".into()
            };
            let mass = 100.0 * (json.mass_loss_mg - t.mass_loss_mg) / t.mass_loss_mg;
            let xs = &r.wear.profile.x_mm;
            let yb = bottom_curve(&t.before_contour_mm, xs);
            let ya = bottom_curve(&t.after_contour_mm, xs);
            // Stated standard errors (contour stage run again for them;
            // not in the timings above).
            let frame = crate::photo::uncertainty::PairFrame::of_pair(
                &r.scale,
                &r.alignment,
                params.wear.band_fraction,
                t.width_mm,
                t.density_g_per_mm3,
            );
            let unc = crate::photo::uncertainty::pair_uncertainty_of_photos(
                &pair.before,
                &pair.after,
                &params.contour,
                &params.contour,
                &frame,
                &r.wear.profile.x_mm,
            )
            .ok()
            .flatten();
            let wear_se = unc
                .as_ref()
                .map(|u| u.wear_se_mm.clone())
                .unwrap_or_default();
            let (mut ss, mut n, mut p_with, mut p_cov) = (0.0, 0usize, 0usize, 0usize);
            for (k, ((h, b), a)) in r.wear.profile.wear_mm.iter().zip(&yb).zip(&ya).enumerate() {
                if a.is_finite() && b.is_finite() {
                    ss += (h - (a - b)).powi(2);
                    n += 1;
                    if let Some(se) = wear_se.get(k).filter(|v| v.is_finite()) {
                        p_with += 1;
                        p_cov += ((h - (a - b)).abs() <= Z95 * se) as usize;
                    }
                }
            }
            let mass_se_pct = unc.as_ref().map_or(f64::NAN, |u| {
                100.0 * u.mass_loss_se_mg / t.mass_loss_mg.abs()
            });
            let prof = if n > 0 {
                (ss / n as f64).sqrt()
            } else {
                f64::NAN
            };
            let row = Row {
                case: spec.name.clone(),
                backend,
                megapixels: mp,
                inliers: r.alignment.inliers,
                align_err_px: err,
                mass_err_pct: mass,
                profile_rms_mm: prof,
                align_wall_s: r.timing.align_s,
                align_cpu_s: r.timing.align_cpu_s,
                photos_wall_s: wall,
                photos_cpu_s: cpu,
                peak_mib: super::peak_memory_mib(),
                mass_se_pct,
                profile_with_se: p_with,
                profile_covered: p_cov,
            };
            println!(
                "{:<18} {:<7} {:>5.2} {:>6} {:>9.4} {:>20} {:>+8.4} {:>+8.2} {:>8.4} {:>7.3}/{:<7} {:>7.3}/{:<7} {:>8} {:>8.3} {:>7}",
                row.case,
                backend.name(),
                row.megapixels,
                row.inliers,
                row.align_err_px,
                k1,
                k1_true,
                row.mass_err_pct,
                row.profile_rms_mm,
                row.align_wall_s,
                opt(row.align_cpu_s),
                row.photos_wall_s,
                opt(row.photos_cpu_s),
                row.peak_mib.map_or("-".into(), |v| format!("{v:.0}")),
                row.mass_se_pct,
                if row.profile_with_se > 0 {
                    format!("{:.1}", 100.0 * row.profile_covered as f64 / row.profile_with_se as f64)
                } else {
                    "-".into()
                },
            );
            let _ = std::fs::remove_dir_all(&out);
            rows.push(row);
        }
        let _ = std::fs::remove_dir_all(&camp);
    }
    println!();
    for backend in Backend::available() {
        let rs: Vec<&Row> = rows.iter().filter(|r| r.backend == backend).collect();
        if rs.is_empty() {
            continue;
        }
        let max = |f: &dyn Fn(&Row) -> f64| rs.iter().map(|r| f(r)).fold(f64::NAN, f64::max);
        println!(
            "{:<7} over {} cases: max align error {:.4} px, max |mass error| {:.2} %, max profile RMS {:.4} mm, max align CPU {} s, max photos CPU {} s",
            backend.name(),
            rs.len(),
            max(&|r| r.align_err_px),
            max(&|r| r.mass_err_pct.abs()),
            max(&|r| r.profile_rms_mm),
            opt(Some(max(&|r| r.align_cpu_s.unwrap_or(f64::NAN)))),
            opt(Some(max(&|r| r.photos_cpu_s.unwrap_or(f64::NAN)))),
        );
    }
    let with_mass: Vec<&Row> = rows.iter().filter(|r| r.mass_se_pct.is_finite()).collect();
    if !with_mass.is_empty() {
        let covered = with_mass
            .iter()
            .filter(|r| r.mass_err_pct.abs() <= Z95 * r.mass_se_pct)
            .count();
        let (pw, pc) = rows.iter().fold((0, 0), |a, r| {
            (a.0 + r.profile_with_se, a.1 + r.profile_covered)
        });
        println!(
            "coverage of the 95 % intervals: mass loss {} of {} cases ({:.0} %), h(x) {:.1} % of {} profile points (target 90-98 %)",
            covered,
            with_mass.len(),
            100.0 * covered as f64 / with_mass.len() as f64,
            100.0 * pc as f64 / pw.max(1) as f64,
            pw
        );
    }
    if let Some(p) = super::peak_memory_mib() {
        println!("peak resident memory {p:.0} MiB");
    }
    Ok(())
}
