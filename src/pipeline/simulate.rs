//! `simulate`: campaign + mesh + condition -> the five steps of Table 4 ->
//! `result.json`, `contact.csv`, `increments.csv`, `frames/*.vtu` + `frames.pvd`.
//!
//! A run that stops early (diverged increment, inverted element) still writes
//! everything up to the last converged increment, with `"status": "failed"`
//! and the error in `result.json`, and then returns the error (exit code 2).

use crate::config::{defaults, Campaign, MaterialFile, Rig};
use crate::error::{Error, Result};
use crate::fe::{
    output, Model, Params, RunStatus, Simulation, Solver, Step, StepSummary, TestProgram,
    STEP_NAMES,
};
use crate::geometry::orient::{LeadingOption, Side};
use crate::io::OutDir;
use crate::material::Material;
use crate::mesh::{apply_leading, QuadMesh};
use serde::Serialize;
use std::path::PathBuf;

/// Inputs of one simulation run.
#[derive(Debug, Clone)]
pub struct SimulateRequest {
    /// The block mesh.
    pub mesh: QuadMesh,
    /// Where the mesh came from (for the report).
    pub mesh_source: String,
    /// Campaign folder (rig, material, friction table).
    pub campaign: Option<PathBuf>,
    /// Material file overriding the campaign's.
    pub material: Option<PathBuf>,
    /// Nominal pressure (MPa).
    pub pressure_mpa: f64,
    /// Sliding velocity (mm/s).
    pub velocity_mm_s: f64,
    /// μ_sp override.
    pub mu: Option<f64>,
    /// Steps to run (names of Table 4; the run stops after the last one listed).
    pub steps: Option<Vec<String>>,
    /// Output folder.
    pub out: PathBuf,
    /// Write `.vtu` frames.
    pub frames: bool,
    /// Solver parameters (friction regularisation, tolerances; `keep_frames`
    /// is taken from `frames`).
    pub solver: Params,
    /// Leading edge: `Auto` keeps the mesh's node sets `leading`/`trailing`
    /// (as `treadwear mesh` named them), `MinX`/`MaxX` put `leading` there.
    pub leading: LeadingOption,
}

/// `result.json`.
#[derive(Debug, Clone, Serialize)]
pub struct SimulateResult {
    /// "completed" or "failed".
    pub status: RunStatus,
    /// The error, if failed.
    pub error: Option<String>,
    /// Mesh source.
    pub mesh: String,
    /// Elements / nodes / equations.
    pub elements: usize,
    /// Nodes.
    pub nodes: usize,
    /// Equations (free dofs + counter-surface height).
    pub equations: usize,
    /// Condition.
    pub pressure_mpa: f64,
    /// Condition.
    pub velocity_mm_s: f64,
    /// μ on sand paper used.
    pub mu_sp: f64,
    /// Where μ_sp came from (interpolation note, override).
    pub mu_sp_source: String,
    /// μ on aluminium.
    pub mu_aluminium: f64,
    /// Loaded length A (mm): forces are per mm of block width.
    pub area_mm: f64,
    /// Bottom centre node used for compression and centre pressure.
    pub centre_node: usize,
    /// Side of the leading edge (node set `leading`): "min-x" or "max-x".
    pub leading_edge: Side,
    /// How the leading edge was chosen.
    pub leading_reason: String,
    /// Direction of the counter surface's motion: "+x" or "-x" (from the
    /// leading towards the trailing side).
    pub sliding_direction: String,
    /// Step summaries with their wall times.
    pub steps: Vec<StepReport>,
    /// Total wall time (s).
    pub wall_s: f64,
    /// The program (Table 4 inputs).
    pub program: TestProgram,
}

/// A step's summary and the wall time it took, measured here (the solver
/// reads no clock): from the end of the previous step (or the start of the
/// run) to the step's last converged increment.
#[derive(Debug, Clone, Serialize)]
pub struct StepReport {
    /// What the solver reports of the step.
    #[serde(flatten)]
    pub summary: StepSummary,
    /// Wall time (s).
    pub wall_s: f64,
}

impl std::ops::Deref for StepReport {
    type Target = StepSummary;
    fn deref(&self) -> &StepSummary {
        &self.summary
    }
}

/// Run `steps` with `solver` from its initial state and time each step by
/// the solver's progress reports: returns the simulation, the wall time of
/// each step (in the order of `sim.steps`) and of the whole run (s).
pub fn run_timed(solver: &Solver, steps: &[Step]) -> (Simulation, Vec<f64>, f64) {
    let t0 = std::time::Instant::now();
    // (step name, time of its last converged increment since t0)
    let mut last: Vec<(String, f64)> = Vec::new();
    let sim = solver.run(steps, solver.initial_state(), &mut |name, _| {
        let now = t0.elapsed().as_secs_f64();
        match last.last_mut() {
            Some((n, t)) if n == name => *t = now,
            _ => last.push((name.to_string(), now)),
        }
    });
    let total = t0.elapsed().as_secs_f64();
    let mut prev = 0.0;
    let walls = sim
        .steps
        .iter()
        .map(|st| match last.iter().find(|(n, _)| *n == st.name) {
            Some(&(_, t)) => {
                let w = t - prev;
                prev = t;
                w
            }
            None => 0.0,
        })
        .collect();
    (sim, walls, total)
}

/// Read a block mesh file (Abaqus `.inp`, as written by `treadwear mesh`).
pub fn read_mesh(path: &std::path::Path) -> Result<(QuadMesh, String)> {
    let text = crate::io::read_text(path)?;
    let mesh = crate::mesh::read_inp(&text, path)?;
    Ok((mesh, path.display().to_string()))
}

/// Build the test program and material from the request (no files written).
pub fn prepare(req: &SimulateRequest) -> Result<(TestProgram, Box<dyn Material>, String)> {
    if !(req.pressure_mpa > 0.0 && req.pressure_mpa.is_finite()) {
        return Err(Error::Argument {
            name: "--pressure".into(),
            value: req.pressure_mpa.to_string(),
            reason: "must be a positive pressure in MPa".into(),
        });
    }
    if !(req.velocity_mm_s > 0.0 && req.velocity_mm_s.is_finite()) {
        return Err(Error::Argument {
            name: "--velocity".into(),
            value: req.velocity_mm_s.to_string(),
            reason: "must be a positive velocity in mm/s".into(),
        });
    }
    let campaign = req.campaign.as_deref().map(Campaign::read).transpose()?;
    let material_file = match (&req.material, &campaign) {
        (Some(p), _) => MaterialFile::read(p)?,
        (None, Some(c)) => c.material.clone(),
        (None, None) => MaterialFile::paper(),
    };
    let (mu_sp, source) = match (req.mu, &campaign) {
        (Some(m), _) => {
            if !(m >= 0.0 && m.is_finite()) {
                return Err(Error::Argument {
                    name: "--mu".into(),
                    value: m.to_string(),
                    reason: "must be a non-negative friction coefficient".into(),
                });
            }
            (m, "--mu override".to_string())
        }
        (None, Some(c)) => {
            let i = c.friction.mu_sp(req.pressure_mpa, req.velocity_mm_s)?;
            let src = format!(
                "interpolated in {} (bilinear in p and ln v){}",
                c.friction.file.display(),
                i.note.map(|n| format!("; {n}")).unwrap_or_default()
            );
            (i.mu, src)
        }
        (None, None) => {
            return Err(Error::Argument {
                name: "--campaign".into(),
                value: String::new(),
                reason: "give --campaign DIR (friction.csv) or --mu F for the sand-paper friction"
                    .into(),
            })
        }
    };
    let arg = |(name, value, reason): (&str, String, String)| Error::Argument {
        name: if name == "--mu" && req.mu.is_none() {
            format!("mu_sp ({source})")
        } else {
            name.to_string()
        },
        value,
        reason,
    };
    crate::fe::plausible::check_condition(
        req.pressure_mpa,
        req.velocity_mm_s,
        mu_sp,
        &req.solver.friction,
    )
    .map_err(arg)?;
    let rig = campaign.as_ref().map_or(defaults::RIG, |c| c.rig);
    let program = defaults::program(&rig, req.pressure_mpa, req.velocity_mm_s, mu_sp);
    crate::fe::plausible::check_program(&program).map_err(arg)?;
    Ok((program, material_file.build(), source))
}

/// Run the simulation and write the outputs; returns the result (also on
/// failure, after writing the partial outputs, as `Err`).
pub fn simulate(req: &SimulateRequest) -> Result<SimulateResult> {
    let (mut program, material, source) = prepare(req)?;
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for p in &req.mesh.nodes {
        for k in 0..2 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    crate::mesh::plausible::check_block_size(hi[0] - lo[0], hi[1] - lo[1])
        .map_err(|e| Error::context(req.mesh_source.clone(), e))?;
    let mut mesh = req.mesh.clone();
    let (leading_edge, leading_reason) = apply_leading(&mut mesh, req.leading)?;
    let model = Model::block(&mesh, material.as_ref())?;
    program.area_mm = model.top_length();
    let mut steps = program.steps();
    if let Some(names) = &req.steps {
        let mut last = 0;
        for n in names {
            match steps.iter().position(|s| &s.name == n) {
                Some(i) => last = last.max(i),
                None => {
                    return Err(Error::Argument {
                        name: "--steps".into(),
                        value: n.clone(),
                        reason: format!(
                            "unknown step (expected names from: {})",
                            STEP_NAMES.join(",")
                        ),
                    })
                }
            }
        }
        steps.truncate(last + 1);
    }
    let params = Params {
        keep_frames: req.frames,
        ..req.solver.clone()
    };
    let solver = Solver::new(&model, params)?;
    let (sim, step_walls, wall) = run_timed(&solver, &steps);
    // A run without a solver failure must still have run its whole program
    // and end with the contact closed; otherwise it is a failure too.
    let inconsistent = match &sim.failure {
        Some(_) => None,
        None => {
            let planned: Vec<&str> = steps.iter().map(|s| s.name.as_str()).collect();
            crate::fe::plausible::check_run(
                &planned,
                &sim.steps,
                program.pressure_mpa * program.area_mm,
            )
            .err()
        }
    };
    let result = SimulateResult {
        status: if inconsistent.is_some() {
            RunStatus::Failed
        } else {
            sim.status()
        },
        error: sim
            .failure
            .as_ref()
            .map(|e| e.to_string())
            .or_else(|| inconsistent.clone()),
        mesh: req.mesh_source.clone(),
        elements: req.mesh.elements.len(),
        nodes: req.mesh.nodes.len(),
        equations: solver.n_equations(),
        pressure_mpa: req.pressure_mpa,
        velocity_mm_s: req.velocity_mm_s,
        mu_sp: program.mu_sp,
        mu_sp_source: source,
        mu_aluminium: program.mu_alu,
        area_mm: program.area_mm,
        centre_node: sim.centre_node,
        leading_edge,
        leading_reason,
        sliding_direction: if sim.sliding_direction > 0.0 {
            "+x"
        } else {
            "-x"
        }
        .into(),
        steps: sim
            .steps
            .iter()
            .zip(step_walls)
            .map(|(summary, wall_s)| StepReport {
                summary: summary.clone(),
                wall_s,
            })
            .collect(),
        wall_s: wall,
        program,
    };
    write_outputs(req, &sim, &result)?;
    let shown = crate::io::final_path(&req.out);
    match (&sim.failure, inconsistent) {
        (Some(e), _) => Err(Error::context(
            format!(
                "simulate (partial results up to the last converged increment in {})",
                shown.display()
            ),
            e.clone(),
        )),
        (None, Some(reason)) => Err(Error::stage(
            format!("simulate (results in {}, marked failed)", shown.display()),
            format!("{reason}; the run does not match its test program, do not use its results"),
        )),
        (None, None) => Ok(result),
    }
}

fn write_outputs(req: &SimulateRequest, sim: &Simulation, result: &SimulateResult) -> Result<()> {
    let out = OutDir::new(&req.out)?;
    out.write_json("result.json", result)?;
    out.write("contact.csv", output::contact_csv(&sim.history))?;
    out.write("increments.csv", output::increments_csv(&sim.history))?;
    if req.frames {
        let name = |i: usize| format!("frames/frame_{i:04}.vtu");
        for (i, f) in sim.frames.iter().enumerate() {
            out.write(&name(i), output::frame_vtu(&req.mesh, f))?;
        }
        out.write("frames.pvd", output::pvd(&sim.frames, name))?;
    }
    out.commit()?;
    Ok(())
}

/// One pressure of the CalculiX comparison.
#[derive(Debug, Clone, Serialize)]
pub struct CcxRow {
    /// Nominal pressure (MPa).
    pub pressure_mpa: f64,
    /// treadwear compression of the bottom centre node (mm).
    pub compression_fe_mm: f64,
    /// CalculiX compression at the same plate force (mm).
    pub compression_ccx_mm: f64,
    /// treadwear centre contact pressure N/A (MPa).
    pub centre_pressure_fe_mpa: f64,
    /// CalculiX −σ_yy at the bottom centre node (MPa).
    pub centre_pressure_ccx_mpa: f64,
    /// Whether every bottom node carried pressure in the treadwear solution.
    pub full_contact: bool,
    /// treadwear Newton iterations and wall time of the compression.
    pub fe_newton_iterations: usize,
    /// Wall time (s).
    pub fe_wall_s: f64,
}

/// The CalculiX peer comparison.
#[derive(Debug, Clone, Serialize)]
pub struct CcxComparison {
    /// Rows per pressure.
    pub rows: Vec<CcxRow>,
    /// ccx wall time for the whole F(δ) curve (s).
    pub ccx_wall_s: f64,
    /// ccx increments.
    pub ccx_increments: usize,
}

/// Is `ccx` on the PATH?
pub fn ccx_available() -> bool {
    std::process::Command::new("ccx")
        .arg("-v")
        .output()
        .map(|o| o.status.success() || !o.stdout.is_empty())
        .unwrap_or(false)
}

/// treadwear's frictionless compression (Table 4 Steps 1-2, μ = 0) of `mesh`
/// with the hyperelastic `yeoh` at `p`.
pub fn fe_compression(
    mesh: &QuadMesh,
    yeoh: &crate::material::Yeoh,
    p: f64,
) -> Result<(Simulation, f64)> {
    let model = Model::block(mesh, yeoh)?;
    let rig = Rig {
        mu_aluminium: 0.0,
        ..defaults::RIG
    };
    let mut program = defaults::program(&rig, p, 100.0, 0.0);
    program.area_mm = model.top_length();
    let mut steps = program.steps();
    steps.truncate(2);
    // The material is rate independent: the lift starts with a quarter, the
    // loading step (which unloads from the lift's reaction to p·A) with a half
    // (a single increment fails and is cut back to a half anyway).
    steps[0].first_increment = 0.25;
    steps[1].first_increment = 0.5;
    let (sim, wall) = run_without_frames(&model, &steps)?;
    if let Some(e) = &sim.failure {
        return Err(e.clone().into());
    }
    Ok((sim, wall))
}

/// Run `steps` on `model` from its initial state with the default solver
/// parameters and no frames; returns the simulation and the wall time of
/// the run (s, without the set-up of the solver).
pub fn run_without_frames(model: &Model, steps: &[Step]) -> Result<(Simulation, f64)> {
    let solver = Solver::new(
        model,
        Params {
            keep_frames: false,
            ..Params::default()
        },
    )?;
    let (sim, _, wall) = run_timed(&solver, steps);
    Ok((sim, wall))
}

/// Run treadwear and CalculiX on the frictionless compression of the glued
/// block (flat bottom) at the given pressures; `work` is a scratch folder
/// for the ccx job (created, left for inspection).
pub fn compare_with_calculix(
    mesh: &QuadMesh,
    yeoh: &crate::material::Yeoh,
    pressures: &[f64],
    work: &std::path::Path,
) -> Result<CcxComparison> {
    use crate::fe::calculix;
    let mut fe = Vec::new();
    for &p in pressures {
        let (sim, wall) = fe_compression(mesh, yeoh, p)?;
        fe.push((p, sim, wall));
    }
    let dmax = fe
        .iter()
        .map(|f| f.1.steps[1].compression_mm)
        .fold(0.0, f64::max)
        * 1.15;
    let centre = fe[0].1.centre_node;
    let increments = 40;
    let deck = calculix::compression_deck(mesh, yeoh, dmax, increments, centre);
    std::fs::create_dir_all(work).map_err(|e| Error::io(work, e))?;
    let inp = work.join("compress.inp");
    crate::io::write_file(&inp, &deck.text)?;
    let t0 = std::time::Instant::now();
    let out = std::process::Command::new("ccx")
        .arg("-i")
        .arg("compress")
        .current_dir(work)
        .env("OMP_NUM_THREADS", "1")
        .env("CCX_NPROC_EQUATION_SOLVER", "1")
        .output()
        .map_err(|e| Error::io("ccx", e))?;
    let ccx_wall = t0.elapsed().as_secs_f64();
    let dat = std::fs::read_to_string(work.join("compress.dat")).unwrap_or_default();
    let frd = std::fs::read_to_string(work.join("compress.frd")).unwrap_or_default();
    let totals = calculix::parse_totals(&dat);
    let stress = calculix::parse_frd(&frd, "STRESS", deck.centre_node);
    if totals.len() < 3 || stress.len() != totals.len() {
        return Err(Error::stage(
            format!("ccx in {}", work.display()),
            format!(
                "unexpected output ({} force totals, {} stress blocks); ccx said: {}",
                totals.len(),
                stress.len(),
                String::from_utf8_lossy(&out.stdout)
                    .lines()
                    .rev()
                    .take(5)
                    .collect::<Vec<_>>()
                    .join(" | ")
            ),
        ));
    }
    let mut f = vec![0.0];
    let mut d = vec![0.0];
    let mut syy = vec![0.0];
    for ((t, rf), s) in totals.iter().zip(&stress) {
        f.push(rf[1].abs());
        d.push(t * dmax);
        syy.push(-s[1]);
    }
    let mut rows = Vec::new();
    for (p, sim, wall) in &fe {
        let target = p * Model::block(mesh, yeoh)?.top_length();
        let dc = calculix::interpolate(&f, &d, target)
            .ok_or_else(|| Error::stage("ccx", format!("force {target} N/mm not reached")))?;
        let pc = calculix::interpolate(&d, &syy, dc).unwrap_or(f64::NAN);
        let last = sim.history.increments.last().unwrap();
        let bottom = mesh.node_set("bottom").unwrap_or(&[]);
        let full_contact = last
            .nodes
            .iter()
            .filter(|n| bottom.contains(&n.node))
            .all(|n| n.normal_force_n > 0.0);
        rows.push(CcxRow {
            pressure_mpa: *p,
            compression_fe_mm: sim.steps[1].compression_mm,
            compression_ccx_mm: dc,
            centre_pressure_fe_mpa: sim.steps[1].center_pressure_mpa,
            centre_pressure_ccx_mpa: pc,
            full_contact,
            fe_newton_iterations: sim.steps.iter().map(|s| s.newton_iterations).sum(),
            fe_wall_s: *wall,
        });
    }
    Ok(CcxComparison {
        rows,
        ccx_wall_s: ccx_wall,
        ccx_increments: totals.len(),
    })
}
