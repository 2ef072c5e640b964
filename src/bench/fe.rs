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
    /// Print where the time of the five-step run goes: units of work
    /// counted by the solver times their cost timed one by one.
    #[arg(long)]
    pub profile: bool,
    /// Runs of each whole-process timing (the median is printed).
    #[arg(long, default_value_t = 3)]
    pub repeat: usize,
}

/// Median and minimum wall time (s) of `repeat` runs of this executable
/// with `args`, each a whole process as a user runs it.
fn process_wall(args: &[String], repeat: usize) -> Result<(f64, f64, Option<String>)> {
    let exe = std::env::current_exe().map_err(|e| {
        Error::stage(
            "bench fe",
            format!("cannot locate the treadwear executable: {e}"),
        )
    })?;
    let mut walls = Vec::new();
    let mut failed = None;
    for _ in 0..repeat.max(1) {
        let t = std::time::Instant::now();
        let out = std::process::Command::new(&exe)
            .args(args)
            .output()
            .map_err(|e| Error::stage("bench fe", format!("cannot run {}: {e}", exe.display())))?;
        walls.push(t.elapsed().as_secs_f64());
        if !out.status.success() {
            // A run that stops early (exit 2, everything written up to the
            // last converged increment) is timed all the same; the caller
            // checks that its own run of the mesh failed too.
            failed = Some(format!(
                "`treadwear {}` failed: {}",
                args.join(" "),
                String::from_utf8_lossy(&out.stderr).trim()
            ));
        }
    }
    walls.sort_by(f64::total_cmp);
    Ok((walls[walls.len() / 2], walls[0], failed))
}

/// Wall time per call (s) of `f`, called until `min_s` has passed (at least
/// `min_calls` times).
fn unit_cost(min_calls: usize, min_s: f64, mut f: impl FnMut()) -> f64 {
    f();
    let t = std::time::Instant::now();
    let mut n = 0;
    while n < min_calls || t.elapsed().as_secs_f64() < min_s {
        f();
        n += 1;
    }
    t.elapsed().as_secs_f64() / n as f64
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
    /// Newton iterations (failed attempts included) per converged increment
    /// in the three sliding steps.
    pub sliding_newton_per_increment: f64,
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
        sliding_newton_per_increment: {
            let sliding = &sim.steps[sim.steps.len().min(2)..];
            let n: usize = sliding.iter().map(|s| s.newton_iterations).sum();
            let i: usize = sliding.iter().map(|s| s.increments).sum();
            n as f64 / i.max(1) as f64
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
    let scratch = std::env::temp_dir().join(format!("treadwear-bench-fe-{}", std::process::id()));
    std::fs::create_dir_all(&scratch).map_err(|e| Error::io(&scratch, e))?;
    println!(
        "five steps at p = 1.2 MPa, v = 100 mm/s: `process s` is `treadwear simulate --mesh M.inp --no-frames` as a whole process (median of {}),",
        args.repeat.max(1)
    );
    println!(
        "`solve s` the solver's run alone; compression: frictionless, long-term Yeoh, solver set-up included, against CalculiX's whole process"
    );
    println!(
        "{:<24} {:>5} | {:>9} {:>8} {:>6} {:>7} {:>7} {:>8} | {:>10} {:>7} | {:>9} {:>8}",
        "mesh",
        "elem",
        "process s",
        "solve s",
        "incr",
        "Newton",
        "N/incr",
        "F_T/F_N",
        "compr. s",
        "Newton",
        "ccx s",
        "speed-up"
    );
    let mu12 = mu_at(1.2, 100.0)?;
    let mut direction_rows = Vec::new();
    for (i, (name, mesh, flat)) in meshes.iter().enumerate() {
        let inp = scratch.join(format!("mesh{i}.inp"));
        std::fs::write(&inp, crate::mesh::write_inp(mesh)).map_err(|e| Error::io(&inp, e))?;
        let mut cmd: Vec<String> = vec![
            "simulate".into(),
            "--mesh".into(),
            inp.display().to_string(),
            "--pressure".into(),
            "1.2".into(),
            "--velocity".into(),
            "100".into(),
            "--mu".into(),
            format!("{mu12}"),
            "--no-frames".into(),
            "--out".into(),
            scratch.join(format!("out{i}")).display().to_string(),
        ];
        if campaign.is_some() {
            cmd.extend(["--campaign".into(), args.campaign.display().to_string()]);
        }
        let (process_s, _, process_failed) = process_wall(&cmd, args.repeat)?;
        let r = five_steps(mesh, 1.2, 100.0, mu12, mu_alu)?;
        if let (Some(f), true) = (&process_failed, r.completed) {
            return Err(Error::stage("bench fe", f.clone()));
        }
        direction_rows.push((
            if r.completed {
                name.clone()
            } else {
                format!("{name} (failed)")
            },
            mesh.clone(),
            r.sliding_direction,
            r.leading_end_force_n,
            r.trailing_end_force_n,
            r.bottom_contact,
        ));
        // Frictionless compression at p = 1.2 (long-term Yeoh) on the flat-bottom
        // mesh of the same layout, where the CalculiX rigid-plate deck applies.
        let t = std::time::Instant::now();
        let (csim, _) = crate::pipeline::simulate::fe_compression(flat, &Yeoh::paper(), 1.2)?;
        let cwall = t.elapsed().as_secs_f64();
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
            "{:<24} {:>5} | {:>9.3} {:>8.3} {:>6} {:>7} {:>7.2} {:>8} | {:>10.4} {:>7} | {:>9} {:>8}",
            name,
            mesh.elements.len(),
            process_s,
            r.wall_s,
            r.increments,
            r.newton,
            r.sliding_newton_per_increment,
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
            println!("    {name} failed: {f}");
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
        "\nleading edge (node set `leading`; the counter surface moves from it), end of the abrasive track (of the last converged increment for a failed run), p = 1.2, v = 100:"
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
    if args.profile {
        profile(&meshes[1].1, mu12, mu_alu)?;
    }
    let _ = std::fs::remove_dir_all(&scratch);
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

/// `--profile`: the five-step run on `mesh`, its units of work (counted by
/// the solver) and the cost of each unit (timed one by one at the final
/// state of the run), and what is left (Newton bookkeeping, records).
fn profile(mesh: &QuadMesh, mu_sp: f64, mu_alu: f64) -> Result<()> {
    use crate::fe::{Params, Solver};
    let mat = Viscoelastic::paper();
    let model = Model::block(mesh, &mat)?;
    let rig = crate::config::Rig {
        mu_aluminium: mu_alu,
        ..crate::config::defaults::RIG
    };
    let mut program = crate::config::defaults::program(&rig, 1.2, 100.0, mu_sp);
    program.area_mm = model.top_length();
    let steps = program.steps();
    let t = std::time::Instant::now();
    let solver = Solver::new(
        &model,
        Params {
            keep_frames: false,
            ..Params::default()
        },
    )?;
    let setup_s = t.elapsed().as_secs_f64();
    let t = std::time::Instant::now();
    let sim = solver.run(&steps, solver.initial_state(), &mut |_, _| {});
    let run_s = t.elapsed().as_secs_f64();
    if let Some(e) = &sim.failure {
        return Err(e.clone().into());
    }
    let c = sim.counts;
    let last = steps.last().expect("five steps");
    let dt = sim.history.increments.last().map_or(1e-3, |i| i.dt_s);
    let mut k = solver.kernels(&sim.state, last, dt);
    if !k.assemble() {
        return Err(Error::stage(
            "bench fe --profile",
            "the final state has an inverted element",
        ));
    }
    let t_asm = unit_cost(20, 0.2, || {
        k.assemble();
    });
    let t_contact = unit_cost(200, 0.05, || k.contact());
    k.assemble();
    let t_lu = unit_cost(50, 0.2, || {
        k.factor_solve(false);
    });
    let t_pivot = unit_cost(10, 0.2, || {
        k.factor_solve(true);
    });
    let agreement = k.solver_agreement();
    let rows = [
        (
            "assembly: elements + material (4 GP)",
            c.assemblies,
            t_asm - t_contact,
        ),
        ("assembly: contact", c.assemblies, t_contact),
        (
            "LU factorisation + solve (static pivots)",
            c.factorizations,
            t_lu,
        ),
    ];
    println!(
        "\nprofile of the five-step run on {} elements ({} equations), p = 1.2, v = 100: solver set-up {:.1} ms, run {:.1} ms",
        mesh.elements.len(),
        k.n_equations(),
        1e3 * setup_s,
        1e3 * run_s
    );
    println!(
        "  {} increments, {} Newton iterations ({} in {} failed attempts retried with a smaller step), {} rejected line-search trials ({} searches ended with the full step after all), {} pivoting fallbacks",
        sim.steps.iter().map(|s| s.increments).sum::<usize>(),
        sim.steps.iter().map(|s| s.newton_iterations).sum::<usize>(),
        sim.steps.iter().map(|s| s.newton_iterations).sum::<usize>()
            - sim.history.increments.iter().map(|i| i.newton_iterations).sum::<usize>(),
        c.failed_attempts,
        c.rejected_trials,
        c.line_search_fallbacks,
        c.pivoting_fallbacks
    );
    for s in &sim.steps {
        println!(
            "    {:<22} {:>4} increments {:>5} Newton  {:>5.2} per increment",
            s.name,
            s.increments,
            s.newton_iterations,
            s.newton_iterations as f64 / s.increments.max(1) as f64
        );
    }
    println!(
        "  {:<42} {:>7} {:>10} {:>10} {:>7}",
        "phase", "count", "unit ms", "total ms", "share"
    );
    let mut sum = 0.0;
    for (name, n, unit) in rows {
        let total = n as f64 * unit;
        sum += total;
        println!(
            "  {:<42} {:>7} {:>10.4} {:>10.1} {:>6.1}%",
            name,
            n,
            1e3 * unit,
            1e3 * total,
            100.0 * total / run_s
        );
    }
    println!(
        "  {:<42} {:>7} {:>10} {:>10.1} {:>6.1}%",
        "other (Newton vectors, records, checks)",
        "-",
        "-",
        1e3 * (run_s - sum),
        100.0 * (run_s - sum) / run_s
    );
    if let Some((nnz, flops)) = k.static_factor_size() {
        println!(
            "  static LU: {nnz} entries in L (and U), {flops} multiply-adds per factorisation"
        );
    }
    println!(
        "  faer's pivoting sparse LU (COLAMD, supernodal) instead: {:.4} ms per factorisation + solve ({:.1}x), solutions agree to {:.1e} (relative)",
        1e3 * t_pivot,
        t_pivot / t_lu,
        agreement
    );
    Ok(())
}
