//! `treadwear samples`: render synthetic cases and write them as test
//! folders (per `docs/formats.md`) with their `truth.json`; `treadwear
//! samples experiment`: the synthetic experiment with a known answer
//! ([`simulated_experiment`]); `treadwear samples effect`: campaign-level
//! data with one hidden effect ([`write_effect_campaign`]).

use crate::config::{Campaign, WearBasis, WearLawTable};
use crate::error::{Error, Result};
use crate::geometry::orient::LeadingOption;
use crate::geometry::Contour;
use crate::io::OutDir;
use crate::mesh::{outline, MeshParams};
use crate::pipeline::mesh::contour_mesh;
use crate::pipeline::photos::{measure_pair, pair_params, read_test_folder, CommandParams};
use crate::pipeline::run::RunJob;
use crate::pipeline::wear::{wear, LawSource, WearRequest};
use crate::synth::campaign::{self, CampaignSpec};
use crate::synth::effects::{effect_campaign, EffectKind, EffectTruth, Strength};
use crate::synth::experiment::{before_outline, experiment_pair, experiment_spec, SimulatedWear};
use crate::synth::{cases, find_case, render_pair, CaseSet, CaseSpec, SynthPair, Truth};
use crate::wear::{Algorithm, NodalLaw};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// What was written for one case.
#[derive(Debug, Clone)]
pub struct CaseReport {
    /// Folder, relative to the output folder.
    pub folder: String,
    /// Image size [width, height], px.
    pub image_size_px: [u32; 2],
    /// Wall time of `render_pair`, s.
    pub render_s: f64,
    /// CPU time of the process while rendering, s (Linux; None elsewhere):
    /// all threads, so on a shared machine this is the figure to compare.
    pub render_cpu_s: Option<f64>,
    /// The truth.
    pub truth: Truth,
}

/// Test conditions written to `test.toml`.
#[derive(Debug, Clone, Copy)]
pub struct TestConditions {
    /// Mean contact pressure, N/mm^2.
    pub pressure_mpa: f64,
    /// Sliding velocity, mm/s.
    pub velocity_mm_s: f64,
    /// Abrasive passes in the test.
    pub runs: u32,
}

pub use crate::io::png_bytes;

/// `test.toml` of a rendered case, with the comments of `docs/formats.md`.
pub fn test_toml(cond: &TestConditions, truth: &Truth) -> String {
    let t = truth.top_y_px;
    format!(
        "# Validation wear test (synthetic, rendered by `treadwear samples`; the\n\
         # ground truth of the photos is in truth.json next to this file).\n\
         pressure_mpa = {:.2}            # mean contact pressure, N/mm^2 (> 0; grid 0.4..1.6)\n\
         velocity_mm_s = {:.1}          # sliding velocity on the abrasive track, mm/s (> 0; grid 10..3000)\n\
         runs = {}                       # abrasive passes in this test (>= 1)\n\
         \n\
         [photo]                         # optional hints; the program should not need them\n\
         block_length_mm = {:.4}       # measured block length used to scale pixels to mm (> 0)\n\
         # top_y_px = [{:.1}, {:.1}]   # top surface row in before/after (glue hides it)\n",
        cond.pressure_mpa, cond.velocity_mm_s, cond.runs, truth.length_mm, t[0], t[1]
    )
}

/// Files of a generated folder, in memory: text files and photos by
/// relative path (photos are PNG-encoded only when written).
#[derive(Debug, Clone, Default)]
pub struct Files {
    /// (relative path, content) of the text files.
    pub texts: Vec<(String, String)>,
    /// (relative path, image) of the photos.
    pub photos: Vec<(String, image::RgbImage)>,
}

impl Files {
    /// Write everything into `out`; `small_png` selects best PNG compression.
    pub fn write(&self, out: &OutDir, small_png: bool) -> Result<()> {
        for (rel, text) in &self.texts {
            out.write(rel, text)?;
        }
        for (rel, img) in &self.photos {
            out.write(rel, png_bytes(img, small_png)?)?;
        }
        Ok(())
    }
}

/// The files of one rendered pair as a test folder `rel/`: before.png,
/// after.png, test.toml and truth.json.
pub fn test_folder_files(
    files: &mut Files,
    rel: &str,
    pair: &SynthPair,
    cond: &TestConditions,
) -> Result<()> {
    files
        .photos
        .push((format!("{rel}/before.png"), pair.before.clone()));
    files
        .photos
        .push((format!("{rel}/after.png"), pair.after.clone()));
    files
        .texts
        .push((format!("{rel}/test.toml"), test_toml(cond, &pair.truth)));
    // compact JSON: the dense contours would triple in size when pretty-printed
    let json = serde_json::to_string(&pair.truth).map_err(|e| Error::Encode {
        what: "truth.json".into(),
        reason: e.to_string(),
    })?;
    files.texts.push((format!("{rel}/truth.json"), json + "\n"));
    Ok(())
}

/// User + system CPU time of this process, s, from `/proc/self/stat`
/// (fields 14 and 15, in clock ticks of 1/100 s, the USER_HZ of Linux;
/// None elsewhere).
pub fn process_cpu_s() -> Option<f64> {
    let s = std::fs::read_to_string("/proc/self/stat").ok()?;
    // the command name (field 2) is in parentheses and may contain spaces
    let rest = &s[s.rfind(')')? + 1..];
    let f: Vec<&str> = rest.split_whitespace().collect();
    // rest starts at field 3, so utime (14) and stime (15) are at 11 and 12
    let ticks: f64 = f.get(11)?.parse::<f64>().ok()? + f.get(12)?.parse::<f64>().ok()?;
    Some(ticks / 100.0)
}

/// Render one case and time it: (pair, wall s, CPU s).
pub fn render_timed(spec: &CaseSpec) -> Result<(SynthPair, f64, Option<f64>)> {
    let c0 = process_cpu_s();
    let t0 = Instant::now();
    let pair = render_pair(spec)?;
    let wall = t0.elapsed().as_secs_f64();
    let cpu = match (c0, process_cpu_s()) {
        (Some(a), Some(b)) => Some(b - a),
        _ => None,
    };
    Ok((pair, wall, cpu))
}

/// The standard benchmark cases selected by name (all if `names` is
/// empty); see [`select_cases`].
pub fn select_bench_cases(names: &[String]) -> Result<Vec<CaseSpec>> {
    select_cases(names, CaseSet::Standard)
}

/// The cases of `set` (all of them if `names` is empty), or the standard
/// and holdout cases called `names`; an unknown name is an error that lists
/// the known ones.
pub fn select_cases(names: &[String], set: CaseSet) -> Result<Vec<CaseSpec>> {
    if names.is_empty() {
        return Ok(cases(set));
    }
    let all = cases(CaseSet::All);
    names
        .iter()
        .map(|n| {
            find_case(n).ok_or_else(|| Error::Argument {
                name: "--cases".into(),
                value: n.clone(),
                reason: format!(
                    "unknown bench case (known: {})",
                    all.iter()
                        .map(|c| c.name.as_str())
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
            })
        })
        .collect()
}

/// Write each case as a test folder `out/<case>/` (before.png, after.png,
/// test.toml, truth.json). The folder appears only when every case is
/// written.
pub fn write_bench_cases(out: &Path, cases: &[CaseSpec]) -> Result<Vec<CaseReport>> {
    let dir = OutDir::new(out)?;
    let cond = TestConditions {
        pressure_mpa: 1.2,
        velocity_mm_s: 100.0,
        runs: 20,
    };
    let mut reports = Vec::new();
    for spec in cases {
        let (pair, render_s, render_cpu_s) = render_timed(spec)?;
        let mut files = Files::default();
        test_folder_files(&mut files, &spec.name, &pair, &cond)?;
        files.write(&dir, false)?;
        reports.push(CaseReport {
            folder: spec.name.clone(),
            image_size_px: spec.image_size(),
            render_s,
            render_cpu_s,
            truth: pair.truth,
        });
    }
    dir.commit()?;
    Ok(reports)
}

/// The named campaign (only `lab-a` is defined).
pub fn campaign_spec(name: &str, seed: u64, px_per_mm: f64) -> Result<CampaignSpec> {
    if !(px_per_mm.is_finite() && (5.0..=120.0).contains(&px_per_mm)) {
        return Err(Error::Argument {
            name: "--px-per-mm".into(),
            value: px_per_mm.to_string(),
            reason: "must be in 5..120".into(),
        });
    }
    match name {
        "lab-a" => Ok(campaign::lab_a(seed, px_per_mm)),
        other => Err(Error::Argument {
            name: "--campaign".into(),
            value: other.into(),
            reason: "unknown campaign (known: lab-a)".into(),
        }),
    }
}

/// Everything of a campaign folder per `docs/formats.md`, in memory:
/// campaign.toml, material.toml, friction.csv, wear.csv and tests/<name>/
/// with test.toml, mass.csv, before.png, after.png and truth.json.
pub fn campaign_files(c: &CampaignSpec) -> Result<(Files, Vec<CaseReport>)> {
    let mut files = Files::default();
    let mut text = |rel: &str, s: String| files.texts.push((rel.to_string(), s));
    text("campaign.toml", campaign::campaign_toml(c));
    text(
        "material.toml",
        campaign::material_toml(c.block.density_g_per_mm3),
    );
    let friction = campaign::friction_table(c);
    text("friction.csv", campaign::friction_csv(&friction));
    let wear = campaign::wear_table(c, &friction);
    text("wear.csv", campaign::wear_csv(&wear));
    let mut reports = Vec::new();
    for t in &c.tests {
        let case = campaign::test_case(c, t)?;
        let (pair, render_s, render_cpu_s) = render_timed(&case)?;
        let rel = format!("tests/{}", t.name);
        let cond = TestConditions {
            pressure_mpa: t.pressure_mpa,
            velocity_mm_s: t.velocity_mm_s,
            runs: t.runs,
        };
        test_folder_files(&mut files, &rel, &pair, &cond)?;
        let rows = campaign::mass_rows(t, &pair.truth, c.abrasive_track_mm);
        files
            .texts
            .push((format!("{rel}/mass.csv"), campaign::mass_csv(&rows)));
        reports.push(CaseReport {
            folder: rel,
            image_size_px: case.image_size(),
            render_s,
            render_cpu_s,
            truth: pair.truth,
        });
    }
    Ok((files, reports))
}

/// Write a whole campaign folder (see [`campaign_files`]); PNGs use the
/// best compression, so the bundled samples stay small.
pub fn write_campaign(out: &Path, c: &CampaignSpec) -> Result<Vec<CaseReport>> {
    // the output target first: an existing file is refused before the work
    let dir = OutDir::new(out)?;
    let (files, reports) = campaign_files(c)?;
    files.write(&dir, true)?;
    dir.commit()?;
    Ok(reports)
}

/// Write the campaign of [`crate::synth::effects::effect_campaign`] into
/// `dir`: campaign.toml, material.toml, friction.csv, wear.csv and, apart
/// from the data, truth.json with the hidden effect (kind, covariate, form,
/// parameters, seed). The folder appears only when everything is written.
pub fn write_effect_campaign(
    kind: EffectKind,
    strength: Strength,
    seed: u64,
    dir: &Path,
) -> Result<EffectTruth> {
    let (files, truth) = effect_campaign(kind, strength, seed);
    let out = OutDir::new(dir)?;
    for (rel, text) in &files {
        out.write(rel, text)?;
    }
    out.write("truth.json", truth.to_json())?;
    out.commit()?;
    Ok(truth)
}

/// What `treadwear samples experiment` does: a synthetic experiment with a
/// known answer ([`crate::synth::experiment`]) from the tests of a rendered
/// campaign.
#[derive(Debug, Clone)]
pub struct ExperimentJob {
    /// Source campaign (rendered by `treadwear samples`: each test has a
    /// `truth.json` with its photo case).
    pub campaign: PathBuf,
    /// Test folder names (empty: every test of the campaign).
    pub tests: Vec<String>,
    /// The declared truth law.
    pub law: LawSource,
    /// Runs (default: each test's `runs`).
    pub runs: Option<usize>,
    /// Mesh density, spreading length and algorithm of the simulation
    /// (defaults: those of `treadwear run`, so that `run` rebuilds the
    /// same simulation on the photo contour).
    pub nx: usize,
    pub ny: usize,
    pub spread_mm: f64,
    pub algorithm: Algorithm,
    /// Which before contour the simulation is meshed on.
    pub mesh_on: ExperimentMesh,
    /// Output campaign folder (written atomically).
    pub out: PathBuf,
}

/// The before contour the simulation of a synthetic experiment is meshed on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum ExperimentMesh {
    /// The contour the photo chain measures on the experiment's before photo
    /// (what `treadwear run` meshes): `run` then rebuilds the very same mesh
    /// and simulation, and what is left of the comparison is the photo
    /// chain's error. The default.
    Photo,
    /// The exact truth outline. The mesh's bottom corners can then sit
    /// elsewhere on the rounded leading edge than on the photo contour, a few
    /// µm away (docs/samples.md), and `run` simulates on another mesh.
    Truth,
}

impl ExperimentJob {
    /// The defaults on `campaign`: every test, the law fitted to the
    /// campaign's wear.csv (as `treadwear run` without `--wear`), and the
    /// mesh and wear settings of [`RunJob::new`].
    pub fn new(campaign: &Path, out: &Path) -> ExperimentJob {
        let r = RunJob::new(campaign, out);
        ExperimentJob {
            campaign: campaign.to_path_buf(),
            tests: Vec::new(),
            law: LawSource::Fit,
            runs: None,
            nx: r.nx,
            ny: r.ny,
            spread_mm: r.spread_mm,
            algorithm: r.algorithm,
            mesh_on: ExperimentMesh::Photo,
            out: out.to_path_buf(),
        }
    }
}

/// What was written for one test of a synthetic experiment.
#[derive(Debug, Clone)]
pub struct ExperimentReport {
    /// Test folder name.
    pub test: String,
    /// Mesh elements of the simulation.
    pub elements: usize,
    /// Wall time of the wear test and of the rendering, s.
    pub wear_s: f64,
    pub render_s: f64,
    /// The truth (with `simulation`).
    pub truth: Truth,
}

/// Write a synthetic experiment (Section 3.3.3 with a known answer) as a
/// campaign folder `job.out`: the source campaign's top-level files
/// (campaign.toml, material.toml, friction.csv, wear.csv, ...) copied, and
/// per test `tests/<name>/` with test.toml, before.png (the source case's
/// before photo), after.png (the wear simulation with the declared law, on
/// the 32 x 8 mesh of the before contour as `treadwear run` meshes it, see
/// [`ExperimentMesh`], its boundary displacement drawn onto the exact
/// before outline), mass.csv (the simulated cumulative masses at the
/// source's weighing runs, 0.1 mg), truth_law.toml (`[wear]`, for
/// `treadwear run --wear`) and truth.json (with `simulation`: law, mesh
/// boundary before/after, masses). The wear test's own outputs are kept
/// under `simulation/<name>/`.
pub fn simulated_experiment(job: &ExperimentJob) -> Result<Vec<ExperimentReport>> {
    let campaign = Campaign::read(&job.campaign)?;
    let tests = if job.tests.is_empty() {
        campaign.tests.clone()
    } else {
        job.tests.clone()
    };
    let dir = OutDir::new(&job.out)?;
    let mut files = Files::default();
    let rd = std::fs::read_dir(&job.campaign).map_err(|e| Error::io(&job.campaign, e))?;
    let mut top: Vec<PathBuf> = rd
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.is_file())
        .collect();
    top.sort();
    let mut reports = Vec::new();
    for p in &top {
        let bytes = std::fs::read(p).map_err(|e| Error::io(p, e))?;
        let name = p.file_name().map(|n| n.to_string_lossy().into_owned());
        dir.write(&name.unwrap_or_default(), bytes)?;
    }
    for test in &tests {
        let test_dir = job.campaign.join("tests").join(test);
        let truth_path = test_dir.join("truth.json");
        let text = crate::io::read_text(&truth_path)?;
        let source: Truth = serde_json::from_str(&text).map_err(|e| {
            Error::config(
                &truth_path,
                format!("not a truth.json of `treadwear samples` ({e}); a synthetic experiment starts from a rendered test"),
            )
        })?;
        let case = crate::config::TestCase::read(&test_dir)?;
        let spec = experiment_spec(&source.spec);
        let ctx = |what: &str| format!("synthetic experiment {test}: {what}");
        let before = match job.mesh_on {
            ExperimentMesh::Truth => Contour::new(before_outline(&spec)?),
            ExperimentMesh::Photo => {
                // The before photo of the experiment is that of the
                // analytic pair; the after photo only serves the alignment
                // that the pair chain needs to put the before contour in mm.
                let analytic = render_pair(&spec)?;
                let inputs = read_test_folder(&test_dir)?;
                let pp = pair_params(&inputs, &CommandParams::default());
                measure_pair(&analytic.before, &analytic.after, &pp)
                    .map_err(|e| Error::context(ctx("before contour"), e))?
                    .before_mm
            }
        };
        let mut params = MeshParams::default();
        params.seed.nx = job.nx;
        params.seed.ny = job.ny;
        let (quad, _) = contour_mesh(&before, &params, LeadingOption::Auto)
            .map_err(|e| Error::context(ctx("mesh"), e))?;
        let wear_dir = dir.path(&format!("simulation/{test}"))?;
        let t0 = Instant::now();
        let report = wear(&WearRequest {
            steady: None,
            progress: None,
            mesh: quad.clone(),
            mesh_source: format!("mesh of the truth before outline of {}", test_dir.display()),
            campaign: job.campaign.clone(),
            test: test.clone(),
            algorithm: job.algorithm,
            runs: job.runs,
            law: job.law.clone(),
            nodal_law: NodalLaw::Density,
            solver: Default::default(),
            spread_mm: job.spread_mm,
            out: wear_dir.clone(),
        })
        .map_err(|e| Error::context(ctx("wear"), e))?;
        let wear_s = t0.elapsed().as_secs_f64();
        let mesh_before = outline(&quad)
            .ok_or_else(|| Error::stage("experiment", "the mesh has no single closed boundary"))?;
        let mesh_after = crate::io::read_contour_csv(&wear_dir.join("worn_contour.csv"))?;
        let masses: Vec<f64> = report
            .runs
            .iter()
            .map(|r| r.record.cumulative_mass_loss_mg)
            .collect();
        let sim = SimulatedWear {
            k_w: report.wear_law.k_w,
            a_w: report.wear_law.a_w,
            basis: report.wear_law.basis.into(),
            law_source: report.wear_law.source.clone(),
            algorithm: match job.algorithm {
                Algorithm::PostProcessing => "post-processing".into(),
                Algorithm::Adaptive { .. } => "adaptive".into(),
            },
            runs: masses.len(),
            nx: job.nx,
            ny: job.ny,
            spread_mm: job.spread_mm,
            pressure_mpa: report.pressure_mpa,
            velocity_mm_s: report.velocity_mm_s,
            mu_sp: report.mu_sp,
            mesh_before_mm: mesh_before.points,
            mesh_after_mm: mesh_after.points,
            mass_loss_mg: masses.clone(),
        };
        let t1 = Instant::now();
        let pair = experiment_pair(&spec, sim).map_err(|e| Error::context(ctx("render"), e))?;
        let render_s = t1.elapsed().as_secs_f64();
        let rel = format!("tests/{test}");
        let runs = masses.len() as u32;
        let cond = TestConditions {
            pressure_mpa: case.pressure_mpa,
            velocity_mm_s: case.velocity_mm_s,
            runs,
        };
        test_folder_files(&mut files, &rel, &pair, &cond)?;
        let mut weigh: Vec<u32> = case
            .mass
            .as_ref()
            .map(|m| {
                m.rows
                    .iter()
                    .map(|r| r.run)
                    .filter(|&k| k <= runs)
                    .collect()
            })
            .unwrap_or_default();
        if weigh.last() != Some(&runs) {
            weigh.push(runs);
        }
        let track = campaign.rig.abrasive_track_mm;
        let rows: Vec<(u32, f64, f64)> = weigh
            .iter()
            .filter(|&&k| k >= 1)
            .map(|&k| (k, k as f64 * track, masses[k as usize - 1]))
            .collect();
        files
            .texts
            .push((format!("{rel}/mass.csv"), campaign::mass_csv(&rows)));
        let law = WearLawTable {
            k_w: pair.truth.simulation.as_ref().map_or(0.0, |s| s.k_w),
            a_w: pair.truth.simulation.as_ref().map_or(0.0, |s| s.a_w),
            basis: WearBasis::Block,
            extension: Vec::new(),
        };
        files.texts.push((
            format!("{rel}/truth_law.toml"),
            format!(
                "# The declared truth law of this synthetic experiment (treadwear samples\n\
                 # experiment): the after photo shows the worn outline it simulated.\n{}",
                law.to_toml()
            ),
        ));
        reports.push(ExperimentReport {
            test: test.clone(),
            elements: quad.elements.len(),
            wear_s,
            render_s,
            truth: pair.truth,
        });
    }
    files.write(&dir, false)?;
    dir.commit()?;
    Ok(reports)
}
