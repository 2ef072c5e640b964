//! `treadwear bench wear-mesh`: does the multi-run wear test (post-processing
//! re-meshing) depend on the mesh?
//!
//! * **Mesh independence of the nodal law.** A power law (Eq. 42,
//!   `V̇ = k_w Ḋ^a_w`, a_w = [`A_W`]) on the 25 x 9 and the 50 x 18
//!   pre-conditioned meshes: the total wear volume of the density form
//!   ([`NodalLaw::Density`], `ḣ_i = k_w A^(a_w−1) (P_i/A0_i)^a_w` with the
//!   reference tributary length A0_i of Eq. 50) and of the paper's nodal form
//!   ([`NodalLaw::Paper`], Eq. 42 applied to the node's power,
//!   `V̇_i = k_w (w P_i)^a_w`), and its change from the coarse to the fine
//!   mesh. k_w is scaled ([`calibrate_power_law`]) so that one run of the
//!   density form on the 32 x 8 demo mesh wears exactly as much as one run
//!   of the campaign's linear fit: the wear per run is of the campaign's size.
//! * **Wear-profile convergence.** The campaign's linear fit (as
//!   `treadwear wear` uses by default) on 32 x 8, 64 x 16 and 128 x 32: the
//!   cumulative wear depth along x of the bottom ([`depth_profile`]: the
//!   bottom height of the worn outline minus that of the unworn one, both of
//!   the same mesh, on a common x grid), its RMS difference to the finest
//!   mesh's profile in % of that profile's maximum depth.
//!
//! Runs: 20 per case (the test's `runs`), `--quick` 3, `--runs N` any.
//! Figures and their discussion: docs/wear.md, "Mesh study".

use crate::error::{Error, Result};
use crate::pipeline::wear::{wear, LawSource, WearReport, WearRequest};
use crate::wear::{Algorithm, NodalLaw};
use std::path::{Path, PathBuf};

/// a_w of the mesh-independence study.
pub const A_W: f64 = 1.2;

/// The meshes of the mesh-independence study (nx, ny).
pub const INDEPENDENCE_MESHES: [(usize, usize); 2] = [(25, 9), (50, 18)];

/// The meshes of the profile-convergence study (nx, ny), coarse to fine.
pub const PROFILE_MESHES: [(usize, usize); 3] = [(32, 8), (64, 16), (128, 32)];

/// Margin (mm) kept from the block's ends by the depth profile's x grid:
/// within it the outline turns into the side faces and a vertical depth is
/// no longer a wear depth.
pub const PROFILE_END_MARGIN_MM: f64 = 1.0;

/// Spacing (mm) of the depth profile's x grid.
pub const PROFILE_STEP_MM: f64 = 0.1;

/// Arguments of `treadwear bench wear-mesh`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Campaign with the test.
    #[arg(long, default_value = "samples/lab-a")]
    pub campaign: PathBuf,
    /// Test folder name under CAMPAIGN/tests/.
    #[arg(long, default_value = "p1.2-v100")]
    pub test: String,
    /// Runs per case (default: the test's `runs`; 3 with --quick).
    #[arg(long)]
    pub runs: Option<usize>,
    /// Fewer runs (3) per case.
    #[arg(long)]
    pub quick: bool,
    /// Length over which the nodal wear is spread (mm).
    #[arg(long, default_value_t = 1.0)]
    pub spread_mm: f64,
}

/// One wear test of the study.
#[derive(Debug, Clone)]
pub struct Case {
    /// The test's report (`wear.json`).
    pub report: WearReport,
    /// Elements of the mesh.
    pub elements: usize,
    /// Σ wear volume of all runs, whole block (mm³).
    pub total_volume_mm3: f64,
    /// Cumulative wear depth (mm) on the grid given to [`run_case`].
    pub profile: Vec<f64>,
}

/// The pre-conditioned block mesh `nx` x `ny` (`bench::fe::preconditioned_mesh`).
pub fn mesh(nx: usize, ny: usize) -> Result<crate::mesh::QuadMesh> {
    crate::bench::fe::preconditioned_mesh(nx, ny)
}

/// Lowest y (mm) of the closed polygon `poly` on the vertical line at `x`:
/// the block's bottom there (None if the line misses the polygon).
pub fn bottom_y(poly: &[[f64; 2]], x: f64) -> Option<f64> {
    let n = poly.len();
    let mut low: Option<f64> = None;
    for i in 0..n {
        let (a, b) = (poly[i], poly[(i + 1) % n]);
        let (lo, hi) = if a[0] <= b[0] { (a, b) } else { (b, a) };
        if x < lo[0] || x > hi[0] || hi[0] == lo[0] {
            continue;
        }
        let t = (x - lo[0]) / (hi[0] - lo[0]);
        let y = lo[1] + t * (hi[1] - lo[1]);
        low = Some(low.map_or(y, |l: f64| l.min(y)));
    }
    low
}

/// Cumulative wear depth (mm) along x of the bottom: `bottom_y(worn, x) −
/// bottom_y(before, x)` (y up: the worn bottom is higher) at every x of
/// `grid`. Both outlines are of the same mesh, so the mesh's own
/// discretisation of the unworn shape cancels.
pub fn depth_profile(before: &[[f64; 2]], worn: &[[f64; 2]], grid: &[f64]) -> Result<Vec<f64>> {
    grid.iter()
        .map(|&x| match (bottom_y(before, x), bottom_y(worn, x)) {
            (Some(b), Some(w)) => Ok(w - b),
            _ => Err(Error::stage(
                "bench wear-mesh",
                format!("the depth profile's x = {x} mm lies outside the block"),
            )),
        })
        .collect()
}

/// The depth profile's x grid: from `x_min + margin` to `x_max − margin` of
/// the unworn outline `before` in steps of [`PROFILE_STEP_MM`].
pub fn profile_grid(before: &[[f64; 2]]) -> Vec<f64> {
    let x0 = before.iter().map(|p| p[0]).fold(f64::INFINITY, f64::min) + PROFILE_END_MARGIN_MM;
    let x1 = before
        .iter()
        .map(|p| p[0])
        .fold(f64::NEG_INFINITY, f64::max)
        - PROFILE_END_MARGIN_MM;
    let n = ((x1 - x0) / PROFILE_STEP_MM).floor() as usize;
    (0..=n).map(|i| x0 + i as f64 * PROFILE_STEP_MM).collect()
}

/// RMS difference of two profiles on the same grid, in % of the maximum
/// depth of `reference`.
pub fn profile_rms_percent(profile: &[f64], reference: &[f64]) -> f64 {
    let n = profile.len().min(reference.len()).max(1);
    let s: f64 = profile
        .iter()
        .zip(reference)
        .map(|(a, b)| (a - b).powi(2))
        .sum();
    let max = reference.iter().copied().fold(0.0, f64::max);
    100.0 * (s / n as f64).sqrt() / max
}

/// Run one post-processing wear test of `runs` runs on the pre-conditioned
/// `nx` x `ny` mesh in the scratch folder `out`, and measure it. A test that
/// stops early is an error (the figures would compare different run counts).
#[allow(clippy::too_many_arguments)]
pub fn run_case(
    campaign: &Path,
    test: &str,
    (nx, ny): (usize, usize),
    runs: usize,
    law: LawSource,
    nodal_law: NodalLaw,
    spread_mm: f64,
    grid: &[f64],
    out: &Path,
) -> Result<Case> {
    let m = mesh(nx, ny)?;
    let before = crate::mesh::outline(&m)
        .ok_or_else(|| Error::stage("bench wear-mesh", "the mesh has no single closed boundary"))?;
    let report = wear(&WearRequest {
        steady: None,
        progress: None,
        mesh: m.clone(),
        mesh_source: format!("pre-conditioned {nx}x{ny}"),
        campaign: campaign.to_path_buf(),
        test: test.to_string(),
        algorithm: Algorithm::PostProcessing,
        runs: Some(runs),
        law,
        nodal_law,
        solver: crate::fe::Params::default(),
        spread_mm,
        out: out.to_path_buf(),
    })?;
    let worn = crate::io::read_contour_csv(&out.join("worn_contour.csv"))?;
    let profile = depth_profile(&before.points, &worn.points, grid)?;
    Ok(Case {
        elements: m.elements.len(),
        total_volume_mm3: report.runs.iter().map(|r| r.record.wear_volume_mm3).sum(),
        profile,
        report,
    })
}

/// k_w (mm³/s per (N mm/s)^a_w) of the power law with exponent `a_w` whose
/// one run on the 32 x 8 demo mesh (density form, Eq. 42 at the node's
/// power density) wears as much as one run of the campaign's linear fit:
/// the wear volume is proportional to k_w, so
/// `k_w = k_lin · V_lin / V(k_lin, a_w)`. Returns (k_lin, k_w).
pub fn calibrate_power_law(
    campaign: &Path,
    test: &str,
    a_w: f64,
    spread_mm: f64,
    scratch: &Path,
) -> Result<(f64, f64)> {
    let grid = profile_grid(&crate::mesh::outline(&mesh(32, 8)?).map_or(vec![], |c| c.points));
    let lin = run_case(
        campaign,
        test,
        (32, 8),
        1,
        LawSource::Fit,
        NodalLaw::Density,
        spread_mm,
        &grid,
        &scratch.join("calibrate-linear"),
    )?;
    let k_lin = lin.report.wear_law.k_w;
    let pow = run_case(
        campaign,
        test,
        (32, 8),
        1,
        LawSource::Values { k_w: k_lin, a_w },
        NodalLaw::Density,
        spread_mm,
        &grid,
        &scratch.join("calibrate-power"),
    )?;
    Ok((k_lin, k_lin * lin.total_volume_mm3 / pow.total_volume_mm3))
}

fn law_name(l: NodalLaw) -> &'static str {
    match l {
        NodalLaw::Density => "density",
        NodalLaw::Paper => "paper",
    }
}

/// Run the benchmark.
pub fn run(args: &Args) -> Result<()> {
    let case = crate::config::TestCase::read(&args.campaign.join("tests").join(&args.test))?;
    let runs = args
        .runs
        .unwrap_or(if args.quick { 3 } else { case.runs as usize });
    let scratch =
        std::env::temp_dir().join(format!("treadwear-bench-wear-mesh-{}", std::process::id()));
    println!(
        "treadwear bench wear-mesh ({}, test {}; post-processing re-meshing, {} runs per case; spread {} mm; release build, one thread)",
        args.campaign.display(),
        args.test,
        runs,
        args.spread_mm
    );
    let (k_lin, k_pow) =
        calibrate_power_law(&args.campaign, &args.test, A_W, args.spread_mm, &scratch)?;
    println!(
        "power law a_w = {A_W}: k_w = {k_pow:.6e} mm³/s per (N mm/s)^a_w (one run on 32x8, density form, wears as much as the linear fit k_w = {k_lin:.6e} mm²/N)"
    );
    let header = || {
        println!(
            "{:<8} {:>6} {:<8} {:>5} | {:>10} {:>8} | {:>10} {:>8} | {:>7}",
            "mesh",
            "elems",
            "law",
            "runs",
            "volume mm3",
            "change",
            "max depth",
            "RMS/max",
            "wall s"
        )
    };
    // Mesh independence: a_w = 1.2, both nodal forms, coarse -> fine.
    println!(
        "-- mesh independence: total wear volume, {A_W} power law, change from the coarse mesh"
    );
    header();
    for nodal_law in [NodalLaw::Density, NodalLaw::Paper] {
        let mut coarse: Option<f64> = None;
        for (nx, ny) in INDEPENDENCE_MESHES {
            let m = mesh(nx, ny)?;
            let grid = profile_grid(&crate::mesh::outline(&m).map_or(vec![], |c| c.points));
            let label = format!("{nx}x{ny}");
            let c = match run_case(
                &args.campaign,
                &args.test,
                (nx, ny),
                runs,
                LawSource::Values {
                    k_w: k_pow,
                    a_w: A_W,
                },
                nodal_law,
                args.spread_mm,
                &grid,
                &scratch.join(format!("{label}-{}", law_name(nodal_law))),
            ) {
                Ok(c) => c,
                Err(e) => {
                    println!("{label:<8} {:<8}: failed: {e}", law_name(nodal_law));
                    continue;
                }
            };
            let change = coarse.map_or("-".to_string(), |v0| {
                format!("{:+.2}%", 100.0 * (c.total_volume_mm3 / v0 - 1.0))
            });
            coarse.get_or_insert(c.total_volume_mm3);
            println!(
                "{:<8} {:>6} {:<8} {:>5} | {:>10.4} {:>8} | {:>10.4} {:>8} | {:>7.2}",
                label,
                c.elements,
                law_name(nodal_law),
                c.report.runs.len(),
                c.total_volume_mm3,
                change,
                c.profile.iter().copied().fold(0.0, f64::max),
                "-",
                c.report.total_wall_s
            );
        }
    }
    // Profile convergence: the linear fit, 32x8 / 64x16 / 128x32.
    println!(
        "-- wear-profile convergence: cumulative depth of the bottom on x = [x_min + {m}, x_max - {m}] mm every {s} mm, RMS to the finest mesh in % of its max depth",
        m = PROFILE_END_MARGIN_MM,
        s = PROFILE_STEP_MM
    );
    header();
    let grid = profile_grid(
        &crate::mesh::outline(&mesh(PROFILE_MESHES[0].0, PROFILE_MESHES[0].1)?)
            .map_or(vec![], |c| c.points),
    );
    let mut cases = Vec::new();
    for (nx, ny) in PROFILE_MESHES {
        let label = format!("{nx}x{ny}");
        match run_case(
            &args.campaign,
            &args.test,
            (nx, ny),
            runs,
            LawSource::Fit,
            NodalLaw::Density,
            args.spread_mm,
            &grid,
            &scratch.join(format!("{label}-profile")),
        ) {
            Ok(c) => cases.push((label, c)),
            Err(e) => println!("{label:<8} linear  : failed: {e}"),
        }
    }
    if let Some((_, finest)) = cases.last() {
        let reference = finest.profile.clone();
        let v_ref = finest.total_volume_mm3;
        for (label, c) in &cases {
            println!(
                "{:<8} {:>6} {:<8} {:>5} | {:>10.4} {:>+7.2}% | {:>10.4} {:>7.2}% | {:>7.2}",
                label,
                c.elements,
                "linear",
                c.report.runs.len(),
                c.total_volume_mm3,
                100.0 * (c.total_volume_mm3 / v_ref - 1.0),
                c.profile.iter().copied().fold(0.0, f64::max),
                profile_rms_percent(&c.profile, &reference),
                c.report.total_wall_s
            );
        }
        // The pairs of the acceptance criterion: each mesh against the next finer one.
        for w in cases.windows(2) {
            println!(
                "{} vs {}: profile RMS {:.2} % of the max depth {:.4} mm",
                w[0].0,
                w[1].0,
                profile_rms_percent(&w[0].1.profile, &w[1].1.profile),
                w[1].1.profile.iter().copied().fold(0.0, f64::max)
            );
        }
    }
    println!("change: volume against the first mesh of the block (independence) or the finest mesh (convergence); max depth: of the cumulative depth profile; wall s: the wear test without the calibration");
    let _ = std::fs::remove_dir_all(&scratch);
    match crate::bench::peak_memory_mib() {
        Some(m) => println!("peak memory: {m:.1} MiB"),
        None => println!("peak memory: unknown"),
    }
    Ok(())
}
