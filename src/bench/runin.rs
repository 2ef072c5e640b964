//! `treadwear bench runin`: the run-in of an unworn block, beyond the paper
//! (which pre-conditions its blocks on the rig until the wear rate is
//! constant, Section 2.1, and simulates from the photographed
//! pre-conditioned shape).
//!
//! * **The block.** A 30 x 11.245 mm rectangle (the pre-conditioned block's
//!   size) whose two bottom corners are circular arcs of a small radius r
//!   ([`rounded_block_mesh`], meshed by [`crate::mesh::mesh_contour`], node
//!   set `leading` at min x, so the counter surface moves in +x). The sharp
//!   rectangle folds through itself at its leading corner in the sand-paper
//!   step (Sec. 3.3.1, Fig. 17a; [`crate::fe::FeError::BoundaryFold`]); the
//!   benchmark first scans r and takes the smallest radius whose run gets
//!   through the sand-paper step with the contact on the bottom and its arcs
//!   ([`one_run_ok`]: at r = 0.3 and 0.5 mm on 32 x 8 elements the leading
//!   face rolls onto the counter surface, a fold the boundary check cannot
//!   see).
//! * **The run-in.** Repeated runs of the five steps of Table 4 with
//!   post-processing re-meshing (Section 2.4.1): nodal frictional energy
//!   over the sand-paper step (Eq. 47), its rate (Eq. 49), the nodal wear of
//!   the law V̇ = k_w Ḋ^a_w (Eq. 42) on the fixed reference tributary length
//!   A0 (Eq. 50), the mesh moved (Eq. 51-56) against the *reference*
//!   normals ([`NormalFrame::Reference`]: with the current ones the rotated
//!   leading corner is moved out of the block and folds in run 5). k_w is
//!   the campaign's fitted linear law times an acceleration factor, so
//!   that the run-in that takes the rig many runs happens in 20 (default
//!   factor 3).
//! * **Per run** it prints the peak-to-mean ratio of the frictional power
//!   density q_i = Ḋ_s,i / A0_i (Eq. 49-50) over the nodes in sliding
//!   contact, the same ratio of the contact pressure σ_N,i = F_N,i / A_i at
//!   the last increment of the sand-paper step (a second FE pass of the run's
//!   block, the solver's [`crate::fe::Observer`]), the wear volume of the
//!   run, the largest wear depth, the smoothness figure
//!   max_i |q_{i+1} − q_i| / q̄ (neighbours along x), and the peak-to-mean
//!   ratio of the wear depth ([`wear_peak`]: the power smoothed over the
//!   spreading length, free of the single-node peak at the contact edge).
//! * **Fig. 18.** The unworn block against the pre-conditioned one
//!   ([`crate::bench::fe::preconditioned_mesh`]) on the same grid: where the
//!   power peaks, its peak-to-mean ratio and smoothness; after the run-in the
//!   mean accumulated wear depth over the leading and the trailing 5 mm.

use crate::config::{defaults, Campaign, TestCase};
use crate::error::{Error, Result};
use crate::fe::{Action, IncrementRecord, Model, Params, Solver, State, Step};
use crate::material::Material;
use crate::mesh::{mesh_contour, MeshParams, QuadMesh};
use crate::polygon::Contour;
use crate::wear::{
    run_wear_test, Algorithm, FreeEdges, InnerRule, NodalLaw, NodalWearRecord, NormalFrame,
    RemeshParams, RunRecord, WearLaw, WearTest,
};
use std::f64::consts::FRAC_PI_2;
use std::path::{Path, PathBuf};

/// Length and height of the block (mm): those of the pre-conditioned block
/// of [`crate::bench::fe::preconditioned_mesh`].
pub const BLOCK_MM: [f64; 2] = [30.0, 11.245];

/// Width of the end bands over which the accumulated wear is averaged (mm).
pub const END_BAND_MM: f64 = 5.0;

/// Outline of the block `[0, length] x [-height, 0]` with circular-arc
/// bottom corners of `radius` (mm), counter-clockwise from the leading
/// bottom corner: straight runs sampled every 0.02 mm, arcs every 0.008 mm
/// (the sampling of `synth::shape`'s outlines), sharp glued top corners.
pub fn rounded_block_outline(length: f64, height: f64, radius: f64) -> Vec<[f64; 2]> {
    let r = radius;
    let mut pts: Vec<[f64; 2]> = Vec::new();
    let line = |pts: &mut Vec<[f64; 2]>, a: [f64; 2], b: [f64; 2]| {
        let len = ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2)).sqrt();
        let n = (len / 0.02).ceil().max(1.0) as usize;
        for k in 0..n {
            let t = k as f64 / n as f64;
            pts.push([a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])]);
        }
    };
    let arc = |pts: &mut Vec<[f64; 2]>, c: [f64; 2], t0: f64| {
        if r <= 0.0 {
            pts.push(c);
            return;
        }
        let n = (r * FRAC_PI_2 / 0.008).ceil().max(2.0) as usize;
        for k in 0..n {
            let t = t0 + FRAC_PI_2 * k as f64 / n as f64;
            pts.push([c[0] + r * t.cos(), c[1] + r * t.sin()]);
        }
    };
    let y0 = -height;
    // Leading side (x = 0), downwards to the leading arc.
    line(&mut pts, [0.0, 0.0], [0.0, y0 + r]);
    arc(&mut pts, [r, y0 + r], std::f64::consts::PI);
    line(&mut pts, [r, y0], [length - r, y0]);
    arc(&mut pts, [length - r, y0 + r], -FRAC_PI_2);
    line(&mut pts, [length, y0 + r], [length, 0.0]);
    line(&mut pts, [length, 0.0], [0.0, 0.0]);
    pts
}

/// A structured `nx` x `ny` mesh of [`rounded_block_outline`] by the
/// project's mesher ([`mesh_contour`]: smoothing spline, edge seed,
/// structured mesh; node set `leading` at min x).
pub fn rounded_block_mesh(
    length: f64,
    height: f64,
    radius: f64,
    nx: usize,
    ny: usize,
) -> Result<QuadMesh> {
    let mut params = MeshParams::default();
    params.seed.nx = nx;
    params.seed.ny = ny;
    let outline = rounded_block_outline(length, height, radius);
    Ok(mesh_contour(&Contour::new(outline), &params)?.mesh)
}

/// The condition and the law of a run-in, from a campaign's test.
pub struct Setup {
    pub material: Box<dyn Material>,
    pub pressure_mpa: f64,
    pub velocity_mm_s: f64,
    pub mu_sp: f64,
    /// k_w of the campaign's linear relative-error fit (Table 3 column 3).
    pub k_w_fit: f64,
    /// k_w used: `k_w_fit` times the acceleration factor.
    pub k_w: f64,
    pub density_g_per_mm3: f64,
    pub width_mm: f64,
    pub block_area_mm2: f64,
    /// Where the wear-move normals of Eq. 51 are taken (default: reference,
    /// see [`NormalFrame::Reference`]).
    pub normals: NormalFrame,
    rig: crate::config::Rig,
}

/// The end of the sand-paper step of one run.
pub struct SandPaperEnd {
    /// Contact records of its last converged increment.
    pub nodes: Vec<crate::fe::ContactNodeRecord>,
    /// Largest reference height above the lowest node (mm) of a node that
    /// carried normal force in any increment of the step: above the edge
    /// radius, the leading face itself has rolled onto the counter surface.
    pub contact_height_mm: f64,
}

impl Setup {
    /// Read `campaign`, its test `test`, fit the wear law and scale k_w by
    /// `k_w_factor`.
    pub fn new(campaign: &Path, test: &str, k_w_factor: f64) -> Result<Self> {
        let c = Campaign::read(campaign)?;
        let case = TestCase::read(&campaign.join("tests").join(test))?;
        let mu = c.friction.mu_sp(case.pressure_mpa, case.velocity_mm_s)?;
        if let Some(note) = mu.note {
            return Err(Error::stage(
                "bench runin",
                format!("test {test} lies outside the friction grid: {note}"),
            ));
        }
        let (form, measure) = crate::pipeline::fit::RECOMMENDED;
        let fit = crate::pipeline::fit::fit_wear_campaign(campaign, Some((form, measure)), None)?;
        Ok(Setup {
            material: c.material.build(),
            pressure_mpa: case.pressure_mpa,
            velocity_mm_s: case.velocity_mm_s,
            mu_sp: mu.mu,
            k_w_fit: fit.chosen.k_w,
            k_w: fit.chosen.k_w * k_w_factor,
            density_g_per_mm3: c.block.density_g_per_mm3,
            width_mm: c.block.width_mm,
            block_area_mm2: c.block.length_mm * c.block.width_mm,
            normals: NormalFrame::Reference,
            rig: c.rig,
        })
    }

    /// The five steps of Table 4 on `mesh` (F = p A with A its top length).
    pub fn steps(&self, mesh: &QuadMesh) -> Result<Vec<Step>> {
        let mut program =
            defaults::program(&self.rig, self.pressure_mpa, self.velocity_mm_s, self.mu_sp);
        program.area_mm = Model::block(mesh, self.material.as_ref())?.top_length();
        Ok(program.steps())
    }

    /// The post-processing wear test of `runs` runs on `mesh` (the
    /// pipeline's re-meshing rules, `spread_mm` of wear spreading).
    pub fn wear_test(&self, mesh: &QuadMesh, runs: usize, spread_mm: f64) -> Result<WearTest> {
        let steps = self.steps(mesh)?;
        let law = WearLaw::new(
            self.k_w,
            1.0,
            self.block_area_mm2,
            self.width_mm,
            NodalLaw::Density,
        )
        .map_err(|e| Error::stage("bench runin", e.to_string()))?;
        Ok(WearTest {
            steady: None,
            wear_step: steps.len() - 1,
            steps,
            runs,
            law,
            run_factors: Vec::new(),
            algorithm: Algorithm::PostProcessing,
            density_g_per_mm3: self.density_g_per_mm3,
            solver: Params {
                keep_frames: false,
                ..Params::default()
            },
            remesh: RemeshParams {
                inner: InnerRule::Displacements,
                free_edges: FreeEdges::BoundaryEdges,
                abrasion: false,
                normals: self.normals,
                ..RemeshParams::default()
            },
            pp_substeps: 10,
            spread_mm,
        })
    }

    /// The end of the sand-paper step (the last step) of one run on `mesh`,
    /// or the solver's error.
    pub fn sand_paper_end(&self, mesh: &QuadMesh) -> Result<SandPaperEnd> {
        let steps = self.steps(mesh)?;
        let model = Model::block(mesh, self.material.as_ref())?;
        let solver = Solver::new(
            &model,
            Params {
                keep_frames: false,
                ..Params::default()
            },
        )?;
        let wear_step = steps.len() - 1;
        let y_min = mesh
            .nodes
            .iter()
            .map(|p| p[1])
            .fold(f64::INFINITY, f64::min);
        let mut last: Vec<crate::fe::ContactNodeRecord> = Vec::new();
        let mut height: f64 = 0.0;
        let mut obs = |r: &IncrementRecord, _: &State| {
            if r.step == wear_step {
                for n in r.nodes.iter().filter(|n| n.normal_force_n > 0.0) {
                    height = height.max(mesh.nodes[n.node][1] - y_min);
                }
                last = r.nodes.clone();
            }
            Action::Continue
        };
        let out = solver.drive(&steps, solver.initial_state(), None, &mut obs);
        if let Some(e) = out.failure {
            return Err(e.into());
        }
        Ok(SandPaperEnd {
            nodes: last,
            contact_height_mm: height,
        })
    }
}

/// Distribution figures of a nodal quantity along the contact.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Profile {
    /// max_i f_i / f̄, f̄ = Σ F_i / Σ A_i over the nodes with F_i > 0.
    pub peak_to_mean: f64,
    /// max |f_{i+1} − f_i| / f̄ over neighbours along x.
    pub smoothness: f64,
    /// Reference x of the peak (mm).
    pub peak_x_mm: f64,
    /// Nodes with F_i > 0.
    pub nodes: usize,
}

/// [`Profile`] of the nodal values `f` (a force or power per node) on the
/// nodal lengths `a` at x positions `x`: densities f_i / a_i over the
/// nodes with f_i > 0.
pub fn profile(x: &[f64], f: &[f64], a: &[f64]) -> Profile {
    let mut pts: Vec<(f64, f64, f64)> = x
        .iter()
        .zip(f)
        .zip(a)
        .filter(|((_, &fi), &ai)| fi > 0.0 && ai > 0.0)
        .map(|((&xi, &fi), &ai)| (xi, fi, ai))
        .collect();
    pts.sort_by(|p, q| p.0.total_cmp(&q.0));
    let total: f64 = pts.iter().map(|p| p.1).sum();
    let length: f64 = pts.iter().map(|p| p.2).sum();
    let mean = if length > 0.0 { total / length } else { 0.0 };
    let dens: Vec<f64> = pts.iter().map(|p| p.1 / p.2).collect();
    let (mut peak, mut peak_x) = (0.0, f64::NAN);
    for (p, &d) in pts.iter().zip(&dens) {
        if d > peak {
            peak = d;
            peak_x = p.0;
        }
    }
    let jump = dens
        .windows(2)
        .map(|w| (w[1] - w[0]).abs())
        .fold(0.0, f64::max);
    Profile {
        peak_to_mean: if mean > 0.0 { peak / mean } else { 0.0 },
        smoothness: if mean > 0.0 { jump / mean } else { 0.0 },
        peak_x_mm: peak_x,
        nodes: pts.len(),
    }
}

/// Frictional power profile of a run (q_i = Ḋ_s,i / A0_i, Eq. 49-50).
pub fn power_profile(nodes: &[NodalWearRecord]) -> Profile {
    let x: Vec<f64> = nodes.iter().map(|n| n.x_mm).collect();
    let f: Vec<f64> = nodes.iter().map(|n| n.frictional_power).collect();
    let a: Vec<f64> = nodes.iter().map(|n| n.a0_mm).collect();
    profile(&x, &f, &a)
}

/// Peak-to-mean ratio and peak x of the run's wear depth h_i = V_i / A0_i:
/// with a_w = 1 and the density form of the law, h_i is k_w t times the
/// frictional power density of Eq. 49-50 smoothed over the spreading
/// length ([`crate::wear::driver::spread_volumes`]), so this is the
/// peak-to-mean ratio of the power that actually wears, free of the
/// single-node peak at the contact edge. Mean: Σ V_i / Σ A0_i over the
/// nodes with power.
pub fn wear_peak(nodes: &[NodalWearRecord]) -> (f64, f64) {
    let volume: f64 = nodes.iter().map(|n| n.wear_depth_mm * n.a0_mm).sum();
    let length: f64 = nodes
        .iter()
        .filter(|n| n.frictional_power > 0.0)
        .map(|n| n.a0_mm)
        .sum();
    let (mut peak, mut x) = (0.0, f64::NAN);
    for n in nodes {
        if n.wear_depth_mm > peak {
            peak = n.wear_depth_mm;
            x = n.x_mm;
        }
    }
    if volume > 0.0 {
        (peak * length / volume, x)
    } else {
        (0.0, x)
    }
}

/// Contact pressure profile (σ_N,i = F_N,i / A_cur,i) of a contact record.
pub fn pressure_profile(nodes: &[crate::fe::ContactNodeRecord]) -> Profile {
    let x: Vec<f64> = nodes.iter().map(|n| n.x_mm).collect();
    let f: Vec<f64> = nodes.iter().map(|n| n.normal_force_n).collect();
    let a: Vec<f64> = nodes.iter().map(|n| n.area_cur_mm).collect();
    profile(&x, &f, &a)
}

/// One run of a run-in.
#[derive(Debug, Clone)]
pub struct RunRow {
    pub record: RunRecord,
    /// Nodal frictional power density (the single edge node dominates).
    pub power: Profile,
    /// [`wear_peak`]: peak-to-mean ratio and x of the smoothed power.
    pub wear_peak: (f64, f64),
    /// Pressure at the end of the sand-paper step, if computed.
    pub pressure: Option<Profile>,
}

/// A run-in: the runs, the accumulated wear and the end bands.
#[derive(Debug, Clone)]
pub struct RunIn {
    pub rows: Vec<RunRow>,
    /// Why it stopped early.
    pub failure: Option<String>,
    /// Mean accumulated wear depth (mm) over the contact nodes within
    /// [`END_BAND_MM`] of the leading and of the trailing end.
    pub leading_wear_mm: f64,
    pub trailing_wear_mm: f64,
    /// Lowest scaled Jacobian over the runs.
    pub min_scaled_jacobian: f64,
    pub wall_s: f64,
    /// The block at the start of every run, and after the last one.
    pub meshes: Vec<QuadMesh>,
}

impl RunIn {
    /// Relative spread of the wear volume over the last `n` runs:
    /// max |V_k − V̄| / V̄.
    pub fn volume_band(&self, n: usize) -> f64 {
        self.band(n, |r| r.record.wear_volume_mm3)
    }

    /// As [`RunIn::volume_band`] for the largest wear depth of a run.
    pub fn depth_band(&self, n: usize) -> f64 {
        self.band(n, |r| r.record.max_wear_depth_mm)
    }

    fn band(&self, n: usize, f: impl Fn(&RunRow) -> f64) -> f64 {
        let last: Vec<f64> = self.rows.iter().rev().take(n).map(f).collect();
        let mean = last.iter().sum::<f64>() / last.len().max(1) as f64;
        last.iter()
            .map(|v| (v - mean).abs() / mean)
            .fold(0.0, f64::max)
    }
}

/// Mean x of a node set of `mesh`.
fn set_mean_x(mesh: &QuadMesh, name: &str) -> Result<f64> {
    let set = mesh
        .node_set(name)
        .filter(|s| !s.is_empty())
        .ok_or_else(|| Error::stage("bench runin", format!("the mesh has no node set {name}")))?;
    Ok(set.iter().map(|&n| mesh.nodes[n][0]).sum::<f64>() / set.len() as f64)
}

/// Run `runs` post-processing runs on `mesh`; the pressure pass is made for
/// the runs where `pressure_of(run)` is true (one extra FE run each).
pub fn run_in(
    setup: &Setup,
    mesh: &QuadMesh,
    runs: usize,
    spread_mm: f64,
    pressure_of: &dyn Fn(usize) -> bool,
) -> Result<RunIn> {
    let test = setup.wear_test(mesh, runs, spread_mm)?;
    let t0 = std::time::Instant::now();
    let mut starts: Vec<QuadMesh> = vec![mesh.clone()];
    let mut on_run = |_: &RunRecord, m: &QuadMesh| starts.push(m.clone());
    let outcome = run_wear_test(mesh, setup.material.as_ref(), &test, &mut on_run)
        .map_err(|e| Error::stage("bench runin", e.to_string()))?;
    let mut rows = Vec::new();
    for r in &outcome.runs {
        let pressure = if pressure_of(r.run) {
            Some(pressure_profile(
                &setup.sand_paper_end(&starts[r.run - 1])?.nodes,
            ))
        } else {
            None
        };
        rows.push(RunRow {
            record: r.clone(),
            power: power_profile(&r.nodes),
            wear_peak: wear_peak(&r.nodes),
            pressure,
        });
    }
    // Accumulated wear depth per contact node (same node order every run).
    let (xl, xt) = (set_mean_x(mesh, "leading")?, set_mean_x(mesh, "trailing")?);
    let (mut lead, mut trail) = ((0.0, 0usize), (0.0, 0usize));
    if let Some(first) = outcome.runs.first() {
        for (k, n) in first.nodes.iter().enumerate() {
            let touched = outcome
                .runs
                .iter()
                .any(|r| r.nodes[k].frictional_power > 0.0);
            if !touched {
                continue;
            }
            let depth: f64 = outcome.runs.iter().map(|r| r.nodes[k].wear_depth_mm).sum();
            if (n.x_mm - xl).abs() <= END_BAND_MM {
                lead.0 += depth;
                lead.1 += 1;
            } else if (n.x_mm - xt).abs() <= END_BAND_MM {
                trail.0 += depth;
                trail.1 += 1;
            }
        }
    }
    let mean = |(s, n): (f64, usize)| if n > 0 { s / n as f64 } else { 0.0 };
    Ok(RunIn {
        min_scaled_jacobian: rows
            .iter()
            .map(|r| r.record.min_scaled_jacobian)
            .fold(f64::INFINITY, f64::min),
        rows,
        failure: outcome.failure.map(|e| e.to_string()),
        leading_wear_mm: mean(lead),
        trailing_wear_mm: mean(trail),
        wall_s: t0.elapsed().as_secs_f64(),
        meshes: starts,
    })
}

/// Tolerance on the contact height against the edge radius (mm).
const ROLL_TOL_MM: f64 = 0.05;

/// Whether one run of the five steps on the block `mesh` with edge radius
/// `radius` gets through the sand-paper step with the contact on the
/// bottom and its arcs: `Err` with the solver's fold (Sec. 3.3.1, Fig. 17a)
/// or with the height up the leading face that rolled onto the counter
/// surface (a fold the boundary check cannot see: the rolled face lies on
/// the surface, under the lifted bottom, without crossing it).
pub fn one_run_ok(setup: &Setup, mesh: &QuadMesh, radius: f64) -> std::result::Result<f64, String> {
    let end = setup.sand_paper_end(mesh).map_err(|e| e.to_string())?;
    if end.contact_height_mm > radius + ROLL_TOL_MM {
        return Err(format!(
            "the leading face rolls onto the counter surface: a node {:.2} mm above the bottom carries normal force (edge radius {radius} mm)",
            end.contact_height_mm
        ));
    }
    Ok(end.contact_height_mm)
}

/// Arguments of `treadwear bench runin`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Campaign with the test and the wear data to fit k_w to.
    #[arg(long, default_value = "samples/lab-a")]
    pub campaign: PathBuf,
    /// Test whose condition (p, v) is run.
    #[arg(long, default_value = "p1.2-v100")]
    pub test: String,
    /// Runs of the run-in.
    #[arg(long, default_value_t = 20)]
    pub runs: usize,
    /// k_w = factor x the campaign's fitted k_w (accelerated run-in; at 3
    /// the 20 runs keep the fixed-topology mesh above the scaled-Jacobian
    /// limit, at 5 the corner element reaches it in run 16).
    #[arg(long, default_value_t = 3.0)]
    pub k_w_factor: f64,
    /// Elements along the block and through its height (both blocks).
    #[arg(long, default_value_t = 32)]
    pub nx: usize,
    #[arg(long, default_value_t = 8)]
    pub ny: usize,
    /// Length over which the nodal wear is spread (mm).
    #[arg(long, default_value_t = 1.0)]
    pub spread_mm: f64,
    /// Edge radius (mm); default: the smallest of 0.3, 0.5, 1.0 that runs.
    #[arg(long)]
    pub radius: Option<f64>,
    /// Fewer runs (8) and pressure on the first and last run only.
    #[arg(long)]
    pub quick: bool,
    /// Write the outline at the start of every run (`contour_run_K.csv`,
    /// K = 1.., the last one after the last run) and the nodal power
    /// (`nodal_power.csv`) here.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Move the worn nodes against the current normals (Eq. 51 as written)
    /// instead of the reference ones.
    #[arg(long)]
    pub current_normals: bool,
}

/// Write the run-in's outlines and nodal power to `dir`.
fn write_out(dir: &Path, r: &RunIn) -> Result<()> {
    std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
    for (k, m) in r.meshes.iter().enumerate() {
        let c = crate::mesh::outline(m)
            .ok_or_else(|| Error::stage("bench runin", "the mesh has no single closed boundary"))?;
        let p = dir.join(format!("contour_run_{}.csv", k + 1));
        std::fs::write(&p, crate::io::write_contour_csv(&c, Some(6)))
            .map_err(|e| Error::io(&p, e))?;
    }
    let mut s = String::from("run,x_mm,y_mm,a0_mm,frictional_power,wear_depth_mm\n");
    for row in &r.rows {
        for n in &row.record.nodes {
            s.push_str(&format!(
                "{},{},{},{},{},{}\n",
                row.record.run, n.x_mm, n.y_mm, n.a0_mm, n.frictional_power, n.wear_depth_mm
            ));
        }
    }
    let p = dir.join("nodal_power.csv");
    std::fs::write(&p, s).map_err(|e| Error::io(&p, e))
}

fn fmt_opt(p: Option<Profile>, f: impl Fn(Profile) -> f64) -> String {
    p.map_or("-".into(), |p| format!("{:.3}", f(p)))
}

/// Edge radii tried, smallest first (mm).
pub const RADII_MM: [f64; 4] = [0.3, 0.5, 1.0, 1.5];

/// Run the benchmark.
pub fn run(args: &Args) -> Result<()> {
    let mut setup = Setup::new(&args.campaign, &args.test, args.k_w_factor)?;
    if args.current_normals {
        setup.normals = NormalFrame::Current;
    }
    let [l, h] = BLOCK_MM;
    let runs = if args.quick {
        args.runs.min(8)
    } else {
        args.runs
    };
    println!(
        "treadwear bench runin ({} {}: p = {} MPa, v = {} mm/s, mu_sp = {:.4}; k_w = {} x {:.4e} = {:.4e} mm^2/N; {}x{} elements; spread {} mm; post-processing re-meshing, {:?} normals)",
        args.campaign.display(),
        args.test,
        setup.pressure_mpa,
        setup.velocity_mm_s,
        setup.mu_sp,
        args.k_w_factor,
        setup.k_w_fit,
        setup.k_w,
        args.nx,
        args.ny,
        args.spread_mm,
        setup.normals
    );
    // The edge radius: the sharp rectangle folds; the smallest that runs.
    let radius = match args.radius {
        Some(r) => r,
        None => {
            let sharp = QuadMesh::rectangle(l, h, args.nx, args.ny);
            match one_run_ok(&setup, &sharp, 0.0) {
                Ok(_) => println!("edge radius 0 (QuadMesh::rectangle): runs through"),
                Err(e) => println!("edge radius 0 (QuadMesh::rectangle): {e}"),
            }
            let mut chosen = None;
            for r in RADII_MM {
                let mesh = rounded_block_mesh(l, h, r, args.nx, args.ny)?;
                match one_run_ok(&setup, &mesh, r) {
                    Ok(c) => {
                        println!("edge radius {r} mm: runs through the sand-paper step, contact up to {c:.2} mm above the bottom");
                        chosen = Some(r);
                        break;
                    }
                    Err(e) => println!("edge radius {r} mm: {e}"),
                }
            }
            chosen.ok_or_else(|| {
                Error::stage(
                    "bench runin",
                    format!("no edge radius of {RADII_MM:?} mm runs"),
                )
            })?
        }
    };
    let unworn = rounded_block_mesh(l, h, radius, args.nx, args.ny)?;
    let every = !args.quick;
    let r = run_in(&setup, &unworn, runs, args.spread_mm, &|k| {
        every || k == 1 || k == runs
    })?;
    println!(
        "run-in from the unworn block, edge radius {radius} mm ({} elements), {} runs, {:.1} s:",
        unworn.elements.len(),
        r.rows.len(),
        r.wall_s
    );
    println!(
        "{:>4} | {:>11} {:>9} {:>7} | {:>9} {:>9} | {:>11} {:>8} | {:>10} {:>9} {:>7}",
        "run",
        "node pk/mn",
        "at x mm",
        "smooth",
        "wear pk/mn",
        "at x mm",
        "press pk/mn",
        "smooth",
        "wear mm^3",
        "max h mm",
        "min SJ"
    );
    for row in &r.rows {
        println!(
            "{:>4} | {:>11.3} {:>9.2} {:>7.3} | {:>9.3} {:>9.2} | {:>11} {:>8} | {:>10.4} {:>9.4} {:>7.3}",
            row.record.run,
            row.power.peak_to_mean,
            row.power.peak_x_mm,
            row.power.smoothness,
            row.wear_peak.0,
            row.wear_peak.1,
            fmt_opt(row.pressure, |p| p.peak_to_mean),
            fmt_opt(row.pressure, |p| p.smoothness),
            row.record.wear_volume_mm3,
            row.record.max_wear_depth_mm,
            row.record.min_scaled_jacobian
        );
    }
    if let Some(e) = &r.failure {
        println!("stopped early: {e}");
    }
    if let Some(dir) = &args.out {
        write_out(dir, &r)?;
    }
    let n_band = 5.min(r.rows.len());
    println!(
        "last {n_band} runs: wear volume per run within {:.2} % of its mean, max wear depth per run within {:.2} % of its mean",
        100.0 * r.volume_band(n_band),
        100.0 * r.depth_band(n_band)
    );
    // Fig. 18: unworn against pre-conditioned, same grid, one run.
    let pre = crate::bench::fe::preconditioned_mesh(args.nx, args.ny)?;
    let p = run_in(&setup, &pre, 1, args.spread_mm, &|_| true)?;
    let first = &r.rows[0];
    println!("Fig. 18, first run (frictional power density q = D_s,i / A0_i, Eq. 49-50):");
    for (name, row) in [
        (format!("unworn r = {radius} mm"), first),
        ("pre-conditioned".to_string(), &p.rows[0]),
    ] {
        println!(
            "  {:<22} nodal power peak/mean {:.3} at x = {:.2} mm (leading end x = 0), smoothness {:.3}; smoothed (wear) peak/mean {:.3} at x = {:.2} mm; pressure peak/mean {} at x = {} mm, smoothness {}",
            name,
            row.power.peak_to_mean,
            row.power.peak_x_mm,
            row.power.smoothness,
            row.wear_peak.0,
            row.wear_peak.1,
            fmt_opt(row.pressure, |p| p.peak_to_mean),
            fmt_opt(row.pressure, |p| p.peak_x_mm),
            fmt_opt(row.pressure, |p| p.smoothness)
        );
    }
    println!(
        "after {} runs: mean wear depth over the leading {END_BAND_MM} mm {:.4} mm, over the trailing {END_BAND_MM} mm {:.4} mm (ratio {:.2})",
        r.rows.len(),
        r.leading_wear_mm,
        r.trailing_wear_mm,
        r.leading_wear_mm / r.trailing_wear_mm
    );
    match crate::bench::peak_memory_mib() {
        Some(m) => println!("peak memory: {m:.1} MiB"),
        None => println!("peak memory: unknown"),
    }
    Ok(())
}
