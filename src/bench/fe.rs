//! `treadwear bench fe`: wall time and Newton iterations of the five-step run
//! (p = 1.2 MPa, v = 100 mm/s) and of the frictionless compression alone on
//! the 225-element unworn block and on 256- and 1026-element pre-conditioned
//! blocks, CalculiX's wall time on the same compression, peak memory; with
//! `--grid`, the 20 (p, v) conditions of the paper on the 256-element mesh
//! with the steady-sliding check F_T/F_N = μ_sp ± 1 % over the last 10 % of
//! the abrasive track. A second table shows the leading edge at work: the
//! counter surface moves from the mesh's node set `leading` (min x here)
//! towards `trailing`; at the end of the abrasive track it prints the normal
//! force carried within 3 mm of each end and the share of the bottom in
//! contact, also for the pre-conditioned block slid the other way (sets
//! swapped), which takes the friction moment on its less worn end.
//!
//! The pre-conditioned meshes are meshed (`mesh::mesh_contour`) from the
//! analytic pre-conditioned outline of `synth::shape` (30 x 11.245 mm, seed 1).

use crate::error::{Error, Result};
use crate::fe::Model;
use crate::geometry::Contour;
use crate::material::{Viscoelastic, Yeoh};
use crate::mesh::{mesh_contour, MeshParams, QuadMesh};
use std::path::PathBuf;

/// Arguments of `treadwear bench fe`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Also run the 20-condition (p, v) grid on the 256-element mesh.
    #[arg(long)]
    pub grid: bool,
    /// Campaign whose friction.csv gives μ_sp(p, v) (else μ_sp = 1.0).
    #[arg(long, default_value = "samples/lab-a")]
    pub campaign: PathBuf,
    /// Skip the CalculiX timing.
    #[arg(long)]
    pub no_ccx: bool,
    /// Skip the 1026-element mesh.
    #[arg(long)]
    pub quick: bool,
}

/// A structured mesh of the pre-conditioned block outline with `nx` x `ny` elements.
pub fn preconditioned_mesh(nx: usize, ny: usize) -> Result<QuadMesh> {
    let shapes = crate::synth::shape::block_shapes(&crate::synth::shape::ShapeParams {
        length_mm: 30.0,
        height_mm: 11.245,
        wear_depth_mm: 0.0,
        particles: 0,
        seed: 1,
    })?;
    let mut params = MeshParams::default();
    params.seed.nx = nx;
    params.seed.ny = ny;
    Ok(mesh_contour(&Contour::new(shapes.before_poly), &params)?.mesh)
}

/// One five-step run: (completed, wall s, increments, Newton, steady error, error text).
pub struct RunFigures {
    pub completed: bool,
    pub wall_s: f64,
    pub increments: usize,
    pub newton: usize,
    /// max |F_T/F_N − μ_sp|/μ_sp over the last 10 % of the track.
    pub steady_error: f64,
    pub failure: Option<String>,
    /// d = ±1: the counter surface moved in d·x (from `leading` to `trailing`).
    pub sliding_direction: f64,
    /// At the last increment: normal force on the contact nodes within
    /// [`END_BAND_MM`] (reference x) of the leading end and of the trailing
    /// end (N per mm width).
    pub leading_end_force_n: f64,
    pub trailing_end_force_n: f64,
    /// At the last increment: share of the `bottom` set's reference nodal
    /// area whose nodes carry normal force.
    pub bottom_contact: f64,
}

/// Width of the end bands of [`RunFigures::leading_end_force_n`] (mm).
pub const END_BAND_MM: f64 = 3.0;

/// Run the five steps on `mesh` at (p, v) with μ_sp.
pub fn five_steps(mesh: &QuadMesh, p: f64, v: f64, mu_sp: f64, mu_alu: f64) -> Result<RunFigures> {
    let mat = Viscoelastic::paper();
    let model = Model::block(mesh, &mat)?;
    let rig = crate::config::Rig {
        mu_aluminium: mu_alu,
        ..crate::config::defaults::RIG
    };
    let mut program = crate::config::defaults::program(&rig, p, v, mu_sp);
    program.area_mm = model.top_length();
    let (sim, wall_s) = crate::pipeline::simulate::run_without_frames(&model, &program.steps())?;
    let t_end = sim.state.time_s;
    let t_sp = 200.0 / v;
    let last_step = sim.history.step_names.len() - 1;
    let steady_error = sim
        .history
        .increments
        .iter()
        .filter(|i| i.step == last_step && i.time_s >= t_end - 0.1 * t_sp - 1e-12)
        .map(|i| (i.effective_mu - mu_sp).abs() / mu_sp)
        .fold(0.0, f64::max);
    let d = sim.sliding_direction;
    let (xmin, xmax) = mesh
        .nodes
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
            (a.min(p[0]), b.max(p[0]))
        });
    let (x_lead, x_trail) = if d > 0.0 { (xmin, xmax) } else { (xmax, xmin) };
    let bottom = mesh.node_set("bottom").unwrap_or(&[]);
    let (mut f_lead, mut f_trail, mut a_touch, mut a_bottom) = (0.0, 0.0, 0.0, 0.0);
    if let Some(last) = sim.history.increments.last() {
        for n in &last.nodes {
            let x = mesh.nodes[n.node][0];
            if (x - x_lead).abs() <= END_BAND_MM {
                f_lead += n.normal_force_n;
            }
            if (x - x_trail).abs() <= END_BAND_MM {
                f_trail += n.normal_force_n;
            }
            if bottom.contains(&n.node) {
                a_bottom += n.area_ref_mm;
                if n.normal_force_n > 0.0 {
                    a_touch += n.area_ref_mm;
                }
            }
        }
    }
    Ok(RunFigures {
        sliding_direction: d,
        leading_end_force_n: f_lead,
        trailing_end_force_n: f_trail,
        bottom_contact: if a_bottom > 0.0 {
            a_touch / a_bottom
        } else {
            0.0
        },
        completed: sim.failure.is_none(),
        wall_s,
        increments: sim.steps.iter().map(|s| s.increments).sum(),
        newton: sim.steps.iter().map(|s| s.newton_iterations).sum(),
        steady_error,
        failure: sim.failure.map(|e| e.to_string()),
    })
}

/// Run the benchmark.
pub fn run(args: &Args) -> Result<()> {
    let campaign = crate::config::Campaign::read(&args.campaign).ok();
    let mu_at = |p: f64, v: f64| -> Result<f64> {
        match &campaign {
            Some(c) => Ok(c.friction.mu_sp(p, v)?.mu),
            None => Ok(1.0),
        }
    };
    let mu_alu = campaign
        .as_ref()
        .map_or(crate::config::defaults::RIG.mu_aluminium, |c| {
            c.rig.mu_aluminium
        });
    println!(
        "treadwear bench fe (μ_sp from {}; release build, one thread)",
        if campaign.is_some() {
            args.campaign.display().to_string()
        } else {
            "default 1.0".into()
        }
    );
    let mut meshes: Vec<(String, QuadMesh, QuadMesh)> = vec![(
        "unworn rectangle 25x9".into(),
        QuadMesh::rectangle(30.0, 11.245, 25, 9),
        QuadMesh::rectangle(30.0, 11.245, 25, 9),
    )];
    meshes.push((
        "pre-conditioned 32x8".into(),
        preconditioned_mesh(32, 8)?,
        QuadMesh::rectangle(30.0, 11.245, 32, 8),
    ));
    if !args.quick {
        meshes.push((
            "pre-conditioned 54x19".into(),
            preconditioned_mesh(54, 19)?,
            QuadMesh::rectangle(30.0, 11.245, 54, 19),
        ));
    }
    let ccx = !args.no_ccx && crate::pipeline::simulate::ccx_available();
    println!(
        "{:<24} {:>5} | {:>9} {:>6} {:>7} {:>8} | {:>10} {:>7} | {:>9} {:>8}",
        "mesh",
        "elem",
        "5-step s",
        "incr",
        "Newton",
        "F_T/F_N",
        "compr. s",
        "Newton",
        "ccx s",
        "speed-up"
    );
    let mu12 = mu_at(1.2, 100.0)?;
    let mut direction_rows = Vec::new();
    for (name, mesh, flat) in &meshes {
        let r = five_steps(mesh, 1.2, 100.0, mu12, mu_alu)?;
        direction_rows.push((
            name.clone(),
            mesh.clone(),
            r.sliding_direction,
            r.leading_end_force_n,
            r.trailing_end_force_n,
            r.bottom_contact,
        ));
        // Frictionless compression at p = 1.2 (long-term Yeoh) on the flat-bottom
        // mesh of the same layout, where the CalculiX rigid-plate deck applies.
        let (csim, cwall) = crate::pipeline::simulate::fe_compression(flat, &Yeoh::paper(), 1.2)?;
        let cnewton: usize = csim.steps.iter().map(|s| s.newton_iterations).sum();
        let (ccx_s, speed) = if ccx {
            let work = std::env::temp_dir().join(format!(
                "treadwear-bench-ccx-{}-{}",
                std::process::id(),
                flat.elements.len()
            ));
            let c = crate::pipeline::simulate::compare_with_calculix(
                flat,
                &Yeoh::paper(),
                &[1.2],
                &work,
            )?;
            let _ = std::fs::remove_dir_all(&work);
            (
                format!("{:.3}", c.ccx_wall_s),
                format!("{:.0}x", c.ccx_wall_s / cwall),
            )
        } else {
            ("-".into(), "-".into())
        };
        println!(
            "{:<24} {:>5} | {:>9.3} {:>6} {:>7} {:>8} | {:>10.4} {:>7} | {:>9} {:>8}",
            name,
            mesh.elements.len(),
            r.wall_s,
            r.increments,
            r.newton,
            if r.completed {
                format!("{:.2}%", 100.0 * r.steady_error)
            } else {
                "failed".into()
            },
            cwall,
            cnewton,
            ccx_s,
            speed
        );
        if let Some(f) = &r.failure {
            println!("    {name}: {f}");
        }
    }
    // The leading edge: the counter surface moves from the node set `leading`
    // towards `trailing`; the same pre-conditioned block slid the other way
    // (sets swapped) for comparison.
    let mut reversed = meshes[1].1.clone();
    reversed.swap_leading_trailing();
    let r = five_steps(&reversed, 1.2, 100.0, mu12, mu_alu)?;
    direction_rows.push((
        format!("{} reversed", meshes[1].0),
        reversed,
        r.sliding_direction,
        r.leading_end_force_n,
        r.trailing_end_force_n,
        r.bottom_contact,
    ));
    println!(
        "\nleading edge (node set `leading`; the counter surface moves from it), end of the abrasive track, p = 1.2, v = 100:"
    );
    println!(
        "{:<33} {:>7} {:>7} | {:>13} {:>13} | {:>10}",
        "mesh", "leading", "surface", "F_N lead 3mm", "F_N trail 3mm", "in contact"
    );
    for (name, mesh, d, fl, ft, c) in &direction_rows {
        let side = match mesh.leading_side() {
            Some(s) => s.name(),
            None => "-",
        };
        println!(
            "{:<33} {:>7} {:>7} | {:>13.3} {:>13.3} | {:>9.1}%",
            name,
            side,
            if *d > 0.0 { "+x" } else { "-x" },
            fl,
            ft,
            100.0 * c
        );
    }
    if args.grid {
        let mesh = &meshes[1].1;
        println!("\n20-condition grid on the 256-element pre-conditioned mesh (five steps, viscoelastic):");
        println!(
            "{:>6} {:>7} {:>7} | {:>9} {:>6} {:>7} {:>10} {:>6}",
            "p", "v", "μ_sp", "wall s", "incr", "Newton", "steady err", "ok"
        );
        let mut ok = 0;
        for &p in &[0.4, 0.8, 1.2, 1.6] {
            for &v in &[10.0, 50.0, 100.0, 1000.0, 3000.0] {
                let mu = mu_at(p, v)?;
                let r = five_steps(mesh, p, v, mu, mu_alu)?;
                let good = r.completed && r.steady_error <= 0.01;
                ok += good as usize;
                println!(
                    "{:>6.1} {:>7.0} {:>7.3} | {:>9.3} {:>6} {:>7} {:>9.3}% {:>6}",
                    p,
                    v,
                    mu,
                    r.wall_s,
                    r.increments,
                    r.newton,
                    100.0 * r.steady_error,
                    if good { "yes" } else { "NO" }
                );
                if let Some(f) = &r.failure {
                    println!("    {f}");
                }
            }
        }
        println!("grid: {ok}/20 conditions complete with steady sliding within 1 %");
    }
    match crate::bench::peak_memory_mib() {
        Some(m) => println!("peak memory: {m:.1} MiB"),
        None => println!("peak memory: unknown"),
    }
    if campaign.is_none() && args.campaign.exists() {
        return Err(Error::stage(
            "bench fe",
            format!("{} is not a valid campaign", args.campaign.display()),
        ));
    }
    Ok(())
}
