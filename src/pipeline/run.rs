//! `treadwear run`: the main job on a campaign (Section 3.3.2-3.3.3).
//!
//! For each test folder: photo pair -> aligned before/after contours and the
//! photo-derived wear (`photos/`) -> structured mesh of the before contour
//! (`mesh/`) -> the multi-run wear test on that mesh with the campaign's
//! wear law (`wear/`) -> the simulated against the photo-measured worn
//! contour and the three mass losses (`compare/compare.json`) ->
//! `report.html`. The tests of a campaign run in parallel (`jobs` threads);
//! each test writes its own staged sub-folder, so a failed test leaves
//! nothing half-written and does not stop the others. The campaign's
//! `summary.json` and `index.html` list every test, the failed ones with
//! their error.

use crate::compare::{
    compare_contours, compare_mass, CompareParams, ContourComparison, LeadingEnd, MassComparison,
};
use crate::error::{Error, Result};
use crate::geometry::orient::{LeadingOption, Side};
use crate::io::OutDir;
use crate::mesh::{outline, MeshParams};
use crate::pipeline::mesh::{contour_mesh, write_mesh, MeshSummary};
use crate::pipeline::photos::{photos_command, read_test_folder, CommandParams, PhotosJson};
use crate::pipeline::wear::{wear, LawSource, WearReport, WearRequest};
use crate::wear::{Algorithm, NodalLaw};
use serde::Serialize;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// What `run` runs on.
#[derive(Debug, Clone)]
pub struct RunJob {
    /// Campaign folder (docs/formats.md).
    pub campaign: PathBuf,
    /// Test folder names (empty: every folder under `tests/`).
    pub tests: Vec<String>,
    /// Output folder; each test writes `out/<test>/`.
    pub out: PathBuf,
    /// Re-meshing (default) or adaptive meshing.
    pub algorithm: Algorithm,
    /// Wear law.
    pub law: LawSource,
    /// Runs per test (default: each test's `runs`).
    pub runs: Option<usize>,
    /// Mesh density along the contact surface and through the height.
    pub nx: usize,
    pub ny: usize,
    /// Leading edge of the pre-conditioned contour.
    pub leading: LeadingOption,
    /// Wear spreading length (mm).
    pub spread_mm: f64,
    /// Tests run at once.
    pub jobs: usize,
    /// One line per finished stage on stderr.
    pub verbose: bool,
    /// Progress bars on stderr (one per test: stage and run), drawn only
    /// when stderr is a terminal.
    pub bars: bool,
}

impl RunJob {
    /// The defaults of `treadwear run` on `campaign`.
    pub fn new(campaign: &Path, out: &Path) -> RunJob {
        RunJob {
            campaign: campaign.to_path_buf(),
            tests: Vec::new(),
            out: out.to_path_buf(),
            algorithm: Algorithm::PostProcessing,
            law: LawSource::Fit,
            runs: None,
            nx: 32,
            ny: 8,
            leading: LeadingOption::Auto,
            spread_mm: 1.0,
            jobs: std::thread::available_parallelism().map_or(1, |n| n.get()),
            verbose: false,
            bars: false,
        }
    }
}

/// The wear test in brief.
#[derive(Debug, Clone, Serialize)]
pub struct WearBrief {
    pub algorithm: Algorithm,
    pub k_w: f64,
    pub a_w: f64,
    pub law_source: String,
    pub mu_sp: f64,
    pub runs: usize,
    pub increments: usize,
    pub min_scaled_jacobian: f64,
    pub max_wear_depth_mm: f64,
    pub wall_s: f64,
}

/// `compare/compare.json`.
#[derive(Debug, Clone, Serialize)]
pub struct CompareJson {
    #[serde(flatten)]
    pub contour: ContourComparison,
    pub mass: MassComparison,
    /// `mass_series`: the weighed runs against the simulation.
    pub mass_series: Vec<crate::compare::MassPoint>,
    /// Leading end used for the regions.
    pub leading: LeadingEnd,
}

/// `summary.json` of one test.
#[derive(Debug, Clone, Serialize)]
pub struct TestSummary {
    pub campaign: String,
    pub test: String,
    pub photos: PhotosJson,
    pub mesh: MeshSummary,
    pub wear: WearBrief,
    pub compare: CompareJson,
    pub stage_wall_s: Vec<(String, f64)>,
    pub total_wall_s: f64,
    /// Per run: cumulative simulated mass (mg).
    pub simulated_mass_mg: Vec<f64>,
    /// Weighed (run, cumulative mg).
    pub weighed_mass_mg: Vec<(u32, f64)>,
    /// What the test-level loop reuses (not written).
    #[serde(skip)]
    pub prep: Option<std::sync::Arc<TestPrep>>,
}

/// One test in the campaign summary.
#[derive(Debug, Clone, Serialize)]
pub struct TestEntry {
    pub test: String,
    /// "completed" or "failed".
    pub status: &'static str,
    pub error: Option<String>,
    pub profile_rms_mm: Option<f64>,
    pub profile_bias_mm: Option<f64>,
    pub hausdorff_mm: Option<f64>,
    pub simulated_mg: Option<f64>,
    pub weighed_mg: Option<f64>,
    pub photo_mg: Option<f64>,
    pub simulated_vs_weighed_pct: Option<f64>,
    pub photo_vs_weighed_pct: Option<f64>,
    pub wall_s: f64,
}

/// `summary.json` of the campaign.
#[derive(Debug, Clone, Serialize)]
pub struct CampaignSummary {
    pub campaign: String,
    pub tests: Vec<TestEntry>,
    pub failed: usize,
    pub jobs: usize,
    pub total_wall_s: f64,
    /// The campaign-level discrepancy loop (`loop/loop.html`): its verdict,
    /// or why it could not run.
    pub loop_verdict: Option<String>,
    pub loop_error: Option<String>,
    /// The loop's test level: each test's errors with the baseline and the
    /// extended law (empty when no effect was selected).
    pub loop_tests: Vec<crate::pipeline::test_loop::TestLoopEntry>,
    /// The per-test summaries of the completed tests.
    #[serde(skip)]
    pub details: Vec<TestSummary>,
}

/// The test folders of a campaign, sorted.
pub fn campaign_tests(campaign: &Path) -> Result<Vec<String>> {
    let dir = campaign.join("tests");
    let rd = std::fs::read_dir(&dir).map_err(|e| {
        Error::config(
            &dir,
            format!("cannot list the test folders ({e}); a campaign has tests/<name>/ folders (docs/formats.md)"),
        )
    })?;
    let mut names: Vec<String> = rd
        .filter_map(|e| e.ok())
        .filter(|e| e.path().is_dir())
        .filter_map(|e| e.file_name().to_str().map(String::from))
        .filter(|n| !n.starts_with('.'))
        .collect();
    names.sort();
    if names.is_empty() {
        return Err(Error::config(
            &dir,
            "no test folders (expected tests/<name>/ with test.toml, docs/formats.md)",
        ));
    }
    Ok(names)
}

fn stage<T>(name: &str, r: Result<T>) -> Result<T> {
    r.map_err(|e| Error::context(name.to_string(), e))
}

/// What the comparison of a test needs from its photos and mesh, kept for
/// the test-level loop (`crate::pipeline::test_loop`): the mesh of the
/// before contour and the photo-measured contours.
#[derive(Debug, Clone)]
pub struct TestPrep {
    /// Test folder name.
    pub test: String,
    /// Mesh of the photo-measured before contour.
    pub quad: crate::mesh::QuadMesh,
    /// Photo-measured contours (mm), the after one aligned to the before.
    pub before_mm: crate::geometry::Contour,
    pub after_mm: crate::geometry::Contour,
    /// The mesh outline (the simulated before contour).
    pub sim_before: crate::geometry::Contour,
    /// Leading end of the block in the mesh.
    pub leading: LeadingEnd,
    /// Weighed (run, cumulative mg) of mass.csv.
    pub mass_rows: Vec<(u32, f64)>,
}

/// Stage walls, (name, s).
type Walls = Vec<(String, f64)>;

/// The photos and mesh stages of a test into `dir` (`photos/`, `mesh/`).
pub fn prepare_test(
    job: &RunJob,
    test: &str,
    dir: &OutDir,
    bar: &indicatif::ProgressBar,
    say: &dyn Fn(&str, String),
) -> Result<(
    crate::pipeline::photos::TestInputs,
    PhotosJson,
    MeshSummary,
    std::sync::Arc<TestPrep>,
    Walls,
)> {
    // A missing folder is refused by the callers before they stage
    // anything (`run_test_with`, `campaign_tests`); read_test_folder names
    // it too.
    let test_dir = job.campaign.join("tests").join(test);
    let inputs = read_test_folder(&test_dir)?;
    let mass_rows: Vec<(u32, f64)> = crate::config::TestCase::read(&test_dir)?
        .mass
        .map(|m| m.rows.iter().map(|r| (r.run, r.mass_loss_mg)).collect())
        .unwrap_or_default();
    let mut walls = Vec::new();
    bar.set_message("photos");

    let t = Instant::now();
    let (photos, pair) =
        photos_command(&test_dir, &dir.path("photos")?, &CommandParams::default())?;
    walls.push(("photos".to_string(), t.elapsed().as_secs_f64()));
    say(
        "photos",
        format!(
            "photo-derived mass loss {:.2} mg, {} inliers ({:.2} s)",
            photos.mass_loss_mg,
            photos.alignment.inliers,
            t.elapsed().as_secs_f64()
        ),
    );

    bar.set_message("mesh");
    let t = Instant::now();
    let mut params = MeshParams::default();
    params.seed.nx = job.nx;
    params.seed.ny = job.ny;
    let (quad, summary) = stage("mesh", contour_mesh(&pair.before_mm, &params, job.leading))?;
    let mesh = stage(
        "mesh",
        write_mesh(&dir.path("mesh")?, &quad, summary, None, &params),
    )?;
    walls.push(("mesh".to_string(), t.elapsed().as_secs_f64()));
    say(
        "mesh",
        format!(
            "{} elements, min scaled Jacobian {:.3}",
            mesh.elements, mesh.min_scaled_jacobian
        ),
    );

    let sim_before = outline(&quad)
        .ok_or_else(|| Error::stage("compare", "the mesh has no single closed boundary"))?;
    let leading = match mesh.leading.side {
        Side::MinX => LeadingEnd::MinX,
        Side::MaxX => LeadingEnd::MaxX,
    };
    let prep = TestPrep {
        test: test.to_string(),
        quad,
        before_mm: pair.before_mm,
        after_mm: pair.after_mm,
        sim_before,
        leading,
        mass_rows,
    };
    Ok((inputs, photos, mesh, std::sync::Arc::new(prep), walls))
}

/// Run one test into `job.out/<test>/`.
pub fn run_test(job: &RunJob, test: &str) -> Result<TestSummary> {
    run_test_with(job, test, &indicatif::ProgressBar::hidden())
}

/// [`run_test`] with a progress bar (stage as its message, runs as its
/// position); stage lines go through the bar so they do not tear it.
pub fn run_test_with(
    job: &RunJob,
    test: &str,
    bar: &indicatif::ProgressBar,
) -> Result<TestSummary> {
    let t_all = Instant::now();
    let test_dir = job.campaign.join("tests").join(test);
    if !test_dir.is_dir() {
        return Err(Error::config(
            test_dir,
            "test folder not found (expected <campaign>/tests/<name>/ as in docs/formats.md)",
        ));
    }
    let dir = OutDir::new(&job.out.join(test))?;
    let say = |what: &str, line: String| {
        if job.verbose {
            if bar.is_hidden() {
                eprintln!("[{test}] {what}: {line}");
            } else {
                bar.println(format!("[{test}] {what}: {line}"));
            }
        }
    };
    let (inputs, photos, mesh, prep, mut walls) = prepare_test(job, test, &dir, bar, &say)?;
    let TestPrep {
        quad,
        before_mm,
        after_mm,
        mass_rows,
        ..
    } = prep.as_ref().clone();
    bar.set_message("wear");
    bar.set_length(job.runs.unwrap_or(inputs.runs as usize) as u64);
    let t = Instant::now();
    let wear_dir = dir.path("wear")?;
    let run_bar = bar.clone();
    let report: WearReport = wear(&WearRequest {
        steady: None,
        progress: Some(crate::pipeline::wear::Progress(std::sync::Arc::new(
            move |run, runs| {
                run_bar.set_length(runs as u64);
                run_bar.set_position(run as u64);
            },
        ))),
        mesh: quad.clone(),
        mesh_source: format!("mesh of the before contour of {}", test_dir.display()),
        campaign: job.campaign.clone(),
        test: test.to_string(),
        algorithm: job.algorithm,
        runs: job.runs,
        law: job.law.clone(),
        nodal_law: NodalLaw::Density,
        solver: Default::default(),
        spread_mm: job.spread_mm,
        out: wear_dir.clone(),
    })?;
    walls.push(("wear".to_string(), t.elapsed().as_secs_f64()));
    let simulated: Vec<f64> = report
        .runs
        .iter()
        .map(|r| r.record.cumulative_mass_loss_mg)
        .collect();
    say(
        "wear",
        format!(
            "{} runs, simulated mass loss {:.2} mg ({:.2} s)",
            report.runs.len(),
            simulated.last().copied().unwrap_or(0.0),
            t.elapsed().as_secs_f64()
        ),
    );

    bar.set_message("compare");
    let t = Instant::now();
    let sim_before = prep.sim_before.clone();
    let leading = prep.leading;
    let worn_path = wear_dir.join("worn_contour.csv");
    let sim_after = crate::io::read_contour_csv(&worn_path)?;
    let contour = compare_contours(
        &before_mm,
        &after_mm,
        &sim_before,
        &sim_after,
        leading,
        &CompareParams::default(),
    )
    .map_err(|e| Error::stage("compare", e.to_string()))?;
    let mass = compare_mass(
        &simulated,
        &mass_rows,
        photos.mass_loss_mg,
        photos.added_area_mm2,
        contour.flagged_length_mm,
        inputs.width_mm * inputs.density_g_per_mm3 * 1000.0,
    );
    let cmp = CompareJson {
        mass_series: mass.series.clone(),
        contour,
        mass,
        leading,
    };
    dir.write_json("compare/compare.json", &cmp)?;
    dir.write("compare/profile.csv", profile_csv(&cmp.contour))?;
    walls.push(("compare".to_string(), t.elapsed().as_secs_f64()));
    say(
        "compare",
        format!(
            "profile RMS {:.4} mm, bias {:+.4} mm; simulated vs weighed {}",
            cmp.contour.profile_rms_mm,
            cmp.contour.profile_bias_mm,
            cmp.mass
                .simulated_vs_weighed_pct
                .map_or("n/a".into(), |p| format!("{p:+.2} %"))
        ),
    );

    let last = report.runs.last().map(|r| &r.record);
    let summary = TestSummary {
        campaign: job.campaign.display().to_string(),
        test: test.to_string(),
        photos,
        mesh,
        wear: WearBrief {
            algorithm: report.algorithm,
            k_w: report.wear_law.k_w,
            a_w: report.wear_law.a_w,
            law_source: report.wear_law.source.clone(),
            mu_sp: report.mu_sp,
            runs: report.runs.len(),
            increments: report.runs.iter().map(|r| r.record.increments).sum(),
            min_scaled_jacobian: report
                .runs
                .iter()
                .map(|r| r.record.min_scaled_jacobian)
                .fold(f64::INFINITY, f64::min),
            max_wear_depth_mm: last.map_or(0.0, |r| r.max_wear_depth_mm),
            wall_s: report.total_wall_s,
        },
        compare: cmp,
        stage_wall_s: walls,
        total_wall_s: t_all.elapsed().as_secs_f64(),
        simulated_mass_mg: simulated,
        weighed_mass_mg: mass_rows,
        prep: Some(prep),
    };
    let nodal = std::fs::read_to_string(wear_dir.join("nodal_power.csv")).unwrap_or_default();
    let mut images = Vec::new();
    for (file, caption) in [
        (
            "photos/overlay.png",
            "Before photo with the detected before (and aligned after) contour",
        ),
        (
            "photos/after_warped.png",
            "After photo warped into the before photo's frame",
        ),
    ] {
        if let Ok(bytes) = std::fs::read(dir.path(file)?) {
            images.push((caption.to_string(), bytes));
        }
    }
    dir.write(
        "report.html",
        crate::report::test_report_html(&summary, &sim_before, &sim_after, &quad, &images, &nodal),
    )?;
    dir.write_json("summary.json", &summary)?;
    dir.commit()?;
    Ok(summary)
}

/// `compare/profile.csv`: the two wear profiles and their difference.
fn profile_csv(c: &ContourComparison) -> String {
    let p = &c.profile;
    let mut s =
        String::from("x_mm,photo_wear_mm,photo_wear_raw_mm,sim_wear_mm,difference_mm,flagged\n");
    for i in 0..p.x_mm.len() {
        s.push_str(&format!(
            "{:.4},{:.6},{:.6},{:.6},{:.6},{}\n",
            p.x_mm[i],
            p.photo_mm[i],
            p.photo_raw_mm[i],
            p.sim_mm[i],
            p.sim_mm[i] - p.photo_raw_mm[i],
            u8::from(p.flagged[i])
        ));
    }
    s
}

/// Run the campaign: every test (in parallel, `job.jobs` at once), then the
/// campaign's `summary.json` and `index.html` (written through a staged
/// rename). Returns the summary; failed tests are listed in it, and the
/// caller decides the exit code.
pub fn run_campaign(job: &RunJob) -> Result<CampaignSummary> {
    let t0 = Instant::now();
    let tests = if job.tests.is_empty() {
        campaign_tests(&job.campaign)?
    } else {
        job.tests.clone()
    };
    // The campaign and every named test must exist before any test starts.
    crate::config::Campaign::read(&job.campaign)?;
    for t in &job.tests {
        let d = job.campaign.join("tests").join(t);
        if !d.is_dir() {
            return Err(Error::config(
                d,
                "test folder not found (expected <campaign>/tests/<name>/ as in docs/formats.md)",
            ));
        }
    }
    // Settings that would fail every test are refused before any work.
    if job.runs == Some(0) {
        return Err(Error::Argument {
            name: "--runs".into(),
            value: "0".into(),
            reason: "a wear test needs at least one run".into(),
        });
    }
    for (name, v) in [("--nx", job.nx), ("--ny", job.ny)] {
        if v == 0 {
            return Err(Error::Argument {
                name: name.into(),
                value: "0".into(),
                reason: "a mesh needs at least one element in each direction".into(),
            });
        }
        let max = crate::config::MAX_MESH_SEGMENTS;
        if v > max {
            return Err(Error::Argument {
                name: name.into(),
                value: v.to_string(),
                reason: format!("a mesh may have at most {max} elements in each direction"),
            });
        }
    }
    crate::io::check_target(&job.out)?;
    std::fs::create_dir_all(&job.out).map_err(|e| Error::io(&job.out, e))?;
    let jobs = job.jobs.max(1).min(tests.len());
    let next = std::sync::atomic::AtomicUsize::new(0);
    let multi = indicatif::MultiProgress::with_draw_target(if job.bars {
        indicatif::ProgressDrawTarget::stderr()
    } else {
        indicatif::ProgressDrawTarget::hidden()
    });
    let style = indicatif::ProgressStyle::with_template(
        "{prefix:>12} {msg:<8} [{bar:30}] run {pos}/{len} {elapsed}",
    )
    .expect("a valid progress template")
    .progress_chars("=> ");
    let results: std::sync::Mutex<Vec<(usize, Result<TestSummary>, f64)>> =
        std::sync::Mutex::new(Vec::new());
    std::thread::scope(|s| {
        for _ in 0..jobs {
            s.spawn(|| loop {
                let k = next.fetch_add(1, std::sync::atomic::Ordering::SeqCst);
                if k >= tests.len() {
                    break;
                }
                let t = Instant::now();
                let bar = if job.bars {
                    multi.add(indicatif::ProgressBar::new(0))
                } else {
                    indicatif::ProgressBar::hidden()
                };
                bar.set_style(style.clone());
                bar.set_prefix(tests[k].clone());
                let r = run_test_with(job, &tests[k], &bar);
                bar.finish_and_clear();
                if job.verbose {
                    let line = match &r {
                        Ok(_) => {
                            format!("[{}] done ({:.2} s)", tests[k], t.elapsed().as_secs_f64())
                        }
                        Err(e) => format!("[{}] failed: {e}", tests[k]),
                    };
                    if job.bars {
                        let _ = multi.println(line);
                    } else {
                        eprintln!("{line}");
                    }
                }
                results.lock().expect("a test thread panicked").push((
                    k,
                    r,
                    t.elapsed().as_secs_f64(),
                ));
            });
        }
    });
    let mut results = results.into_inner().expect("a test thread panicked");
    results.sort_by_key(|r| r.0);
    let mut entries = Vec::new();
    let mut details = Vec::new();
    for (k, r, wall) in results {
        match r {
            Ok(s) => {
                let c = &s.compare;
                entries.push(TestEntry {
                    test: tests[k].clone(),
                    status: "completed",
                    error: None,
                    profile_rms_mm: Some(c.contour.profile_rms_mm),
                    profile_bias_mm: Some(c.contour.profile_bias_mm),
                    hausdorff_mm: Some(c.contour.hausdorff_mm),
                    simulated_mg: Some(c.mass.simulated_mg),
                    weighed_mg: c.mass.weighed_mg,
                    photo_mg: Some(c.mass.photo_mg),
                    simulated_vs_weighed_pct: c.mass.simulated_vs_weighed_pct,
                    photo_vs_weighed_pct: c.mass.photo_vs_weighed_pct,
                    wall_s: wall,
                });
                details.push(s);
            }
            Err(e) => entries.push(TestEntry {
                test: tests[k].clone(),
                status: "failed",
                error: Some(e.to_string()),
                profile_rms_mm: None,
                profile_bias_mm: None,
                hausdorff_mm: None,
                simulated_mg: None,
                weighed_mg: None,
                photo_mg: None,
                simulated_vs_weighed_pct: None,
                photo_vs_weighed_pct: None,
                wall_s: wall,
            }),
        }
    }
    // The loop on the campaign's wear characteristic (docs/discrepancy.md):
    // what the wear law misses across the conditions. It does not fail the
    // run; its error is reported instead.
    // When it selects an effect, every completed test is rerun with the
    // baseline and with the extended law (`loop/tests/`).
    let preps: Vec<_> = details.iter().filter_map(|d| d.prep.clone()).collect();
    let (loop_verdict, loop_error, loop_tests) =
        match crate::pipeline::discrepancy::loop_campaign_tests(
            &job.campaign,
            &crate::discrepancy::LoopParams::default(),
            Some(&job.out.join("loop")),
            Some(crate::pipeline::discrepancy::TestLevel::Prepared(
                job, &preps,
            )),
        ) {
            Ok(o) => (Some(o.report.verdict.clone()), None, o.tests),
            Err(e) => (None, Some(e.to_string()), Vec::new()),
        };
    let summary = CampaignSummary {
        loop_verdict,
        loop_error,
        loop_tests,
        campaign: job.campaign.display().to_string(),
        failed: entries.iter().filter(|e| e.status == "failed").count(),
        tests: entries,
        jobs,
        total_wall_s: t0.elapsed().as_secs_f64(),
        details,
    };
    write_atomic(
        &job.out.join("summary.json"),
        serde_json::to_string_pretty(&summary).map_err(|e| Error::Encode {
            what: "summary.json".into(),
            reason: e.to_string(),
        })? + "\n",
    )?;
    write_atomic(
        &job.out.join("index.html"),
        crate::report::campaign_index_html(&summary),
    )?;
    Ok(summary)
}

/// Write `bytes` to `path` through a temporary file and a rename.
fn write_atomic(path: &Path, bytes: impl AsRef<[u8]>) -> Result<()> {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let tmp = path.with_file_name(format!(".{name}.partial-{}", std::process::id()));
    std::fs::write(&tmp, bytes).map_err(|e| Error::io(&tmp, e))?;
    std::fs::rename(&tmp, path).map_err(|e| Error::io(path, e))
}
