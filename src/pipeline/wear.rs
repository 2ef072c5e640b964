//! `wear`: campaign + test + mesh -> the multi-run wear test (Section 2.4,
//! 3.3.2) -> `wear.json`, `worn_contour.csv`, `contour_run_K.csv`,
//! `nodal_power.csv`, `mass.csv`, `mesh_run_K.vtu` + `mesh_runs.pvd`.
//!
//! The condition (p, v, runs) comes from the test's `test.toml`, μ_sp at
//! (p, v) from the campaign's `friction.csv` (bilinear in p and ln v; a
//! condition outside its grid is an error), μ_alu, the acceleration and the track lengths
//! from `campaign.toml`, ρ and the block width from its `[block]`. The wear
//! law comes from a `[wear]` file, from `--k-w/--a-w`, or, if neither is
//! given, is fitted to the campaign's `wear.csv` (the linear law with the
//! relative error, as the paper's validation uses; the choice is reported).
//!
//! A test that stops early (a run that fails, a wear that would invert the
//! mesh) still writes the runs done so far, with `"status": "failed"` and
//! the error in `wear.json`, and then returns the error (exit code 2).

use crate::config::{defaults, read_wear_law, Campaign, TestCase};
use crate::error::{Error, Result};
use crate::fe::{Model, Params};
use crate::io::OutDir;
use crate::mesh::{outline, write_vtu, QuadMesh};
use crate::wear::{
    run_wear_test, Algorithm, FreeEdges, InnerRule, NodalLaw, RemeshParams, RunRecord,
    SteadyWindow, WearLaw, WearTest,
};
use serde::Serialize;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Where the wear law comes from.
#[derive(Debug, Clone)]
pub enum LawSource {
    /// A `[wear]` TOML file (as `treadwear fit wear --out` writes).
    File(PathBuf),
    /// Given values.
    Values { k_w: f64, a_w: f64 },
    /// Fitted to the campaign's `wear.csv` (linear law, relative error).
    Fit,
    /// A law in memory (with its extensions) and what to call its source.
    Law {
        table: crate::config::WearLawTable,
        source: String,
    },
}

/// Inputs of one wear test.
#[derive(Debug, Clone)]
pub struct WearRequest {
    /// Block mesh and where it came from.
    pub mesh: QuadMesh,
    pub mesh_source: String,
    /// Campaign folder.
    pub campaign: PathBuf,
    /// Test folder name under `campaign/tests/`.
    pub test: String,
    /// Post-processing re-meshing or adaptive meshing.
    pub algorithm: Algorithm,
    /// Runs (default: the test's `runs`).
    pub runs: Option<usize>,
    /// Wear law.
    pub law: LawSource,
    /// Nodal form of the law.
    pub nodal_law: NodalLaw,
    /// Solver parameters.
    pub solver: Params,
    /// Length over which the nodal wear is spread along the worn boundary
    /// (mm; 0 = node by node, see [`crate::wear::driver::spread_volumes`]).
    pub spread_mm: f64,
    /// Steady-state extrapolation of the sand-paper step (post-processing
    /// only; `None`: the whole step is simulated).
    pub steady: Option<SteadyWindow>,
    /// Called after every completed run with (run, runs).
    pub progress: Option<Progress>,
    /// Output folder.
    pub out: PathBuf,
}

/// A progress callback: `(completed run, runs)`.
#[derive(Clone)]
pub struct Progress(pub std::sync::Arc<dyn Fn(usize, usize) + Send + Sync>);

impl std::fmt::Debug for Progress {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("Progress")
    }
}

/// `wear.json`.
#[derive(Debug, Clone, Serialize)]
pub struct WearReport {
    /// "completed" or "failed".
    pub status: &'static str,
    /// The error, if failed.
    pub error: Option<String>,
    pub mesh: String,
    pub campaign: String,
    pub test: String,
    pub algorithm: Algorithm,
    pub wear_law: LawReport,
    pub spread_mm: f64,
    /// The steady-state extrapolation used, if any.
    pub steady: Option<SteadyWindow>,
    pub pressure_mpa: f64,
    pub velocity_mm_s: f64,
    pub mu_sp: f64,
    pub mu_sp_source: String,
    pub density_g_per_mm3: f64,
    pub width_mm: f64,
    pub runs: Vec<RunReport>,
    pub total_wall_s: f64,
}

/// The law as used.
#[derive(Debug, Clone, Serialize)]
pub struct LawReport {
    /// k_w as given (at the extensions' references x0).
    pub k_w: f64,
    pub a_w: f64,
    pub basis: &'static str,
    pub nodal_law: NodalLaw,
    /// Where it came from.
    pub source: String,
    /// The law's extensions as applied to this test (empty: none).
    pub extensions: Vec<AppliedExtension>,
    /// k_w times the constant factors of the extensions: the k_w the
    /// solver used (times the run factor of run-history extensions).
    pub k_w_effective: f64,
}

/// One `[[wear.extension]]` evaluated for a test.
#[derive(Debug, Clone, Serialize)]
pub struct AppliedExtension {
    pub covariate: String,
    pub form: &'static str,
    pub x0: f64,
    pub b: f64,
    pub c: f64,
    /// The covariate's value at the test's condition (none for the run
    /// history, which changes run by run).
    pub value: Option<f64>,
    /// f(value), the factor on k_w (none for the run history).
    pub factor: Option<f64>,
    /// Per run: the factor on k_w ([`crate::wear::history_run_factors`];
    /// empty unless the covariate is the run history).
    pub run_factors: Vec<f64>,
    /// Where the value came from.
    pub source: String,
}

/// The test's value of each extension's covariate and the factor it gives:
/// `pressure_mpa`, `velocity_mm_s`, `mu` (μ_sp at the test's condition),
/// `frictional_power` (μ p A v of the whole block, Eq. 59) from the test;
/// `sliding_distance_mm` (the run history) as run factors; any other name
/// is a recorded covariate, taken from wear.csv's rows at the test's
/// (p, v) ([`crate::pipeline::discrepancy::covariate_at`]). Choice: a
/// campaign-level effect is a factor of the whole-block law, so it is
/// applied to the test as one factor on k_w at the test's nominal
/// condition, not to the local nodal fields.
#[allow(clippy::too_many_arguments)]
fn apply_extensions(
    extensions: &[crate::wear::Extension],
    campaign: &Path,
    case: &TestCase,
    mu: f64,
    area_mm2: f64,
    track_mm: f64,
    runs: usize,
    source: &str,
) -> Result<(f64, Vec<f64>, Vec<AppliedExtension>)> {
    use crate::wear::extension::SLIDING_DISTANCE;
    let bad = |e: &crate::wear::Extension, reason: String| Error::Argument {
        name: "wear law".into(),
        value: format!(
            "[[wear.extension]] covariate = \"{}\" of {source}",
            e.covariate
        ),
        reason,
    };
    let mut constant = 1.0;
    let mut history = Vec::new();
    let mut applied = Vec::new();
    for e in extensions {
        let (p, v) = (case.pressure_mpa, case.velocity_mm_s);
        let value = match e.covariate.as_str() {
            SLIDING_DISTANCE => None,
            "pressure_mpa" => Some((p, "test.toml pressure_mpa".to_string())),
            "velocity_mm_s" => Some((v, "test.toml velocity_mm_s".to_string())),
            "mu" => Some((
                mu,
                "μ_sp at the test's condition (friction.csv)".to_string(),
            )),
            "frictional_power" => Some((
                mu * p * area_mm2 * v,
                format!("μ p A v with A = {area_mm2} mm² (Eq. 59)"),
            )),
            name => Some(crate::pipeline::discrepancy::covariate_at(
                campaign, name, p, v,
            )?),
        };
        let mut a = AppliedExtension {
            covariate: e.covariate.clone(),
            form: e.form.name(),
            x0: e.x0,
            b: e.b,
            c: e.c,
            value: None,
            factor: None,
            run_factors: Vec::new(),
            source: String::new(),
        };
        match value {
            Some((x, from)) => {
                let f = e.factor_at(x).map_err(|r| bad(e, r))?;
                constant *= f;
                a.value = Some(x);
                a.factor = Some(f);
                a.source = from;
            }
            None => {
                a.run_factors = crate::wear::history_run_factors(&[e], track_mm, runs)
                    .map_err(|r| bad(e, r))?;
                a.source = format!("cumulative abrasive distance, {track_mm} mm per run");
                history.push(e);
            }
        }
        applied.push(a);
    }
    let run_factors = if history.is_empty() {
        Vec::new()
    } else {
        crate::wear::history_run_factors(&history, track_mm, runs)
            .map_err(|r| bad(history[0], r))?
    };
    Ok((constant, run_factors, applied))
}

/// One run with its wall time.
#[derive(Debug, Clone, Serialize)]
pub struct RunReport {
    #[serde(flatten)]
    pub record: RunRecord,
    pub wall_s: f64,
}

/// The resolved law: k_w, a_w, its extensions and where it came from.
type Resolved = (f64, f64, Vec<crate::wear::Extension>, String);

/// Resolve the wear law.
fn resolve_law(source: &LawSource, campaign: &Path) -> Result<Resolved> {
    match source {
        LawSource::File(p) => {
            let t = read_wear_law(p)?;
            let ext = t.extension.iter().map(|e| e.extension()).collect();
            Ok((t.k_w, t.a_w, ext, format!("{}", p.display())))
        }
        LawSource::Values { k_w, a_w } => Ok((*k_w, *a_w, Vec::new(), "--k-w/--a-w".into())),
        LawSource::Law { table, source } => Ok((
            table.k_w,
            table.a_w,
            table.extension.iter().map(|e| e.extension()).collect(),
            source.clone(),
        )),
        LawSource::Fit => {
            let (form, measure) = crate::pipeline::fit::RECOMMENDED;
            let f = crate::pipeline::fit::fit_wear_campaign(campaign, Some((form, measure)), None)?;
            Ok((
                f.chosen.k_w,
                f.chosen.a_w,
                Vec::new(),
                format!(
                    "fitted to {} (linear law, relative error, R² = {:.4}; give --wear FILE or --k-w to choose)",
                    f.data.wear_file.display(),
                    f.chosen.r2
                ),
            ))
        }
    }
}

/// Run the wear test and write its outputs; returns the report (also on
/// failure, after writing the runs done, as `Err`).
pub fn wear(req: &WearRequest) -> Result<WearReport> {
    let campaign = Campaign::read(&req.campaign)?;
    let test_dir = req.campaign.join("tests").join(&req.test);
    if !test_dir.join("test.toml").exists() {
        return Err(Error::Argument {
            name: "--test".into(),
            value: req.test.clone(),
            reason: format!(
                "{} does not exist; tests of this campaign: {}",
                test_dir.join("test.toml").display(),
                if campaign.tests.is_empty() {
                    "none".into()
                } else {
                    campaign.tests.join(", ")
                }
            ),
        });
    }
    let case = TestCase::read(&test_dir)?;
    if !(req.spread_mm >= 0.0 && req.spread_mm.is_finite()) {
        return Err(Error::Argument {
            name: "--spread-mm".into(),
            value: req.spread_mm.to_string(),
            reason: "must be a length >= 0 in mm".into(),
        });
    }
    let runs = req.runs.unwrap_or(case.runs as usize);
    if runs == 0 {
        return Err(Error::Argument {
            name: "--runs".into(),
            value: "0".into(),
            reason: "a wear test needs at least one run".into(),
        });
    }
    let (k_w, a_w, extensions, law_source) = resolve_law(&req.law, &req.campaign)?;
    let block = campaign.block;
    let mu = campaign
        .friction
        .mu_sp(case.pressure_mpa, case.velocity_mm_s)?;
    let (factor, run_factors, applied) = apply_extensions(
        &extensions,
        &req.campaign,
        &case,
        mu.mu,
        block.length_mm * block.width_mm,
        campaign.rig.abrasive_track_mm,
        runs,
        &law_source,
    )?;
    let law = WearLaw::new(
        k_w * factor,
        a_w,
        block.length_mm * block.width_mm,
        block.width_mm,
        req.nodal_law,
    )
    .map_err(|e| Error::Argument {
        name: "wear law".into(),
        value: format!("k_w = {k_w}, a_w = {a_w}"),
        reason: format!("{e} (from {law_source})"),
    })?;
    if let Some(note) = &mu.note {
        // A wear test at a condition the friction measurements do not
        // cover would run on a guessed μ_sp: refused, not warned.
        return Err(Error::Argument {
            name: "--test".into(),
            value: req.test.clone(),
            reason: format!(
                "its condition p = {} MPa, v = {} mm/s lies outside the friction grid: {note}; extend friction.csv to cover it",
                case.pressure_mpa, case.velocity_mm_s
            ),
        });
    }
    let mu_source = format!(
        "interpolated in {} (bilinear in p and ln v){}",
        campaign.friction.file.display(),
        mu.note.map(|n| format!("; {n}")).unwrap_or_default()
    );
    let material = campaign.material.build();
    // The physical ranges of `simulate` (docs/fe.md): a condition the
    // tester cannot run would make the solver run something else.
    let test_toml = test_dir.join("test.toml").display().to_string();
    let arg = |(name, value, reason): (&'static str, String, String)| Error::Argument {
        name: format!("{name} ({test_toml})"),
        value,
        reason,
    };
    crate::fe::plausible::check_condition(
        case.pressure_mpa,
        case.velocity_mm_s,
        mu.mu,
        &req.solver.friction,
    )
    .map_err(arg)?;
    let mut program =
        defaults::program(&campaign.rig, case.pressure_mpa, case.velocity_mm_s, mu.mu);
    crate::fe::plausible::check_program(&program).map_err(arg)?;
    program.area_mm = Model::block(&req.mesh, material.as_ref())?.top_length();
    let steps = program.steps();
    let test = WearTest {
        wear_step: steps.len() - 1,
        steps,
        runs,
        law,
        run_factors,
        algorithm: req.algorithm,
        density_g_per_mm3: block.density_g_per_mm3,
        solver: Params {
            keep_frames: false,
            ..req.solver.clone()
        },
        remesh: RemeshParams {
            inner: InnerRule::Displacements,
            free_edges: FreeEdges::BoundaryEdges,
            abrasion: false,
            ..RemeshParams::default()
        },
        pp_substeps: 10,
        spread_mm: req.spread_mm,
        steady: req.steady,
    };
    let out = OutDir::new(&req.out)?;
    let t0 = std::time::Instant::now();
    let mut last = t0;
    let mut walls = Vec::new();
    let mut nodal = String::from(
        "run,x_mm,frictional_power_n_mm_s_per_mm,wear_depth_mm,contact_pressure_mpa\n",
    );
    let mut mass = String::from(
        "# Simulated cumulative mass loss (treadwear wear).\n# run: run index (1-based)\n# sliding_distance_mm: cumulative abrasive distance, mm\n# mass_loss_mg: cumulative mass loss, mg\nrun,sliding_distance_mm,mass_loss_mg\n",
    );
    let mut pvd = String::from(
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n<Collection>\n",
    );
    let mut write_err: Option<Error> = None;
    let track = campaign.rig.abrasive_track_mm;
    let mut per_run = |r: &RunRecord, mesh: &QuadMesh| {
        if let Some(p) = &req.progress {
            (p.0)(r.run, test.runs);
        }
        let now = std::time::Instant::now();
        walls.push((now - last).as_secs_f64());
        last = now;
        let mut nodes: Vec<_> = r
            .nodes
            .iter()
            .filter(|n| {
                n.frictional_power > 0.0 || n.wear_depth_mm > 0.0 || n.contact_pressure_mpa > 0.0
            })
            .collect();
        nodes.sort_by(|a, b| a.x_mm.total_cmp(&b.x_mm));
        for n in nodes {
            let _ = writeln!(
                nodal,
                "{},{},{},{},{}",
                r.run, n.x_mm, n.frictional_power, n.wear_depth_mm, n.contact_pressure_mpa
            );
        }
        let _ = writeln!(
            mass,
            "{},{},{}",
            r.run,
            track * r.run as f64,
            r.cumulative_mass_loss_mg
        );
        let _ = writeln!(
            pvd,
            r#"<DataSet timestep="{}" group="" part="0" file="mesh_run_{}.vtu"/>"#,
            r.run, r.run
        );
        let write = || -> Result<()> {
            out.write(&format!("mesh_run_{}.vtu", r.run), write_vtu(mesh))?;
            out.write(&format!("contour_run_{}.csv", r.run), contour_csv(mesh)?)?;
            Ok(())
        };
        if let Err(e) = write() {
            write_err.get_or_insert(e);
        }
    };
    let outcome = run_wear_test(&req.mesh, material.as_ref(), &test, &mut per_run)
        .map_err(|e| Error::stage("wear", e.to_string()))?;
    if let Some(e) = write_err {
        return Err(e);
    }
    pvd.push_str("</Collection>\n</VTKFile>\n");
    let report = WearReport {
        status: if outcome.failure.is_some() {
            "failed"
        } else {
            "completed"
        },
        error: outcome.failure.as_ref().map(|e| e.to_string()),
        mesh: req.mesh_source.clone(),
        campaign: req.campaign.display().to_string(),
        test: req.test.clone(),
        algorithm: req.algorithm,
        spread_mm: req.spread_mm,
        steady: req.steady,
        wear_law: LawReport {
            k_w,
            a_w,
            basis: "block",
            nodal_law: req.nodal_law,
            source: law_source,
            extensions: applied,
            k_w_effective: k_w * factor,
        },
        pressure_mpa: case.pressure_mpa,
        velocity_mm_s: case.velocity_mm_s,
        mu_sp: mu.mu,
        mu_sp_source: mu_source,
        density_g_per_mm3: block.density_g_per_mm3,
        width_mm: block.width_mm,
        runs: outcome
            .runs
            .iter()
            .zip(&walls)
            .map(|(r, &w)| RunReport {
                record: r.clone(),
                wall_s: w,
            })
            .collect(),
        total_wall_s: t0.elapsed().as_secs_f64(),
    };
    out.write("worn_contour.csv", contour_csv(&outcome.mesh)?)?;
    out.write("nodal_power.csv", nodal)?;
    out.write("mass.csv", mass)?;
    out.write("mesh_runs.pvd", pvd)?;
    out.write_json("wear.json", &report)?;
    out.commit()?;
    if let Some(e) = outcome.failure {
        let done = match report.runs.len() {
            0 => "no run completed; the report is".to_string(),
            1 => "the run before is".to_string(),
            n => format!("the {n} runs before are"),
        };
        return Err(Error::stage(
            "wear",
            format!(
                "{e}; {done} in {}/wear.json (\"status\": \"failed\")",
                crate::io::final_path(&req.out).display()
            ),
        ));
    }
    Ok(report)
}

/// The mesh outline as a closed, counter-clockwise contour CSV (mm).
fn contour_csv(mesh: &QuadMesh) -> Result<String> {
    // `outline` builds a `Contour`, which is counter-clockwise already.
    let c = outline(mesh)
        .ok_or_else(|| Error::stage("wear", "the mesh has no single closed boundary"))?;
    Ok(crate::io::write_contour_csv(&c, Some(6)))
}
