//! `treadwear bench mesh`: spline fit and meshing speed, mesh quality,
//! boundary deviation and area error on analytic block contours (and on
//! the generated photo cases' ground-truth contours).
//!
//! Also holds the analytic test contours used by the mesh tests.

use crate::error::Result;
use crate::geometry::{fit_smoothing_spline, seed_edges, Contour, SeedParams};
use crate::mesh::{boundary_fit, extrude, structured_mesh, MeshParams, QuadMesh};
use std::time::Instant;

/// Arguments of `treadwear bench mesh`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Repetitions per timing (the median is printed).
    #[arg(long, default_value_t = 21)]
    pub repeats: usize,
}

/// Deterministic normal deviates (xorshift64* + Box-Muller), for test contours.
pub struct Noise(u64);

impl Noise {
    pub fn new(seed: u64) -> Self {
        Noise(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1)
    }
    fn uniform(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let v = self.0.wrapping_mul(0x2545_F491_4F6C_DD1D);
        ((v >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }
    /// A standard normal deviate.
    pub fn normal(&mut self) -> f64 {
        let (u, v) = (self.uniform(), self.uniform());
        (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * v).cos()
    }
}

/// Shape of an analytic pre-conditioned block (mm).
#[derive(Debug, Clone, Copy)]
pub struct BlockShape {
    pub length: f64,
    pub height: f64,
    /// Radius of the rounded leading (min x) bottom edge.
    pub leading_radius: f64,
    /// Radius of the rounded trailing bottom edge.
    pub trailing_radius: f64,
    /// Amplitude of the S-shaped contact surface (one sine period, tapered
    /// to zero slope at both ends).
    pub s_amplitude: f64,
    /// Camera resolution: contour points per mm.
    pub px_per_mm: f64,
    /// Normal scatter of the points, px (0.2 px for a sub-pixel contour).
    pub noise_px: f64,
    pub seed: u64,
}

impl Default for BlockShape {
    fn default() -> Self {
        BlockShape {
            length: 30.0,
            height: 11.245,
            leading_radius: 1.5,
            trailing_radius: 0.4,
            s_amplitude: 0.3,
            px_per_mm: 40.0,
            noise_px: 0.2,
            seed: 1,
        }
    }
}

/// The analytic pre-conditioned block contour, CCW, densely sampled with
/// scatter on the sides and the contact surface (the glued top stays at
/// y = 0): left side, leading arc, S-shaped bottom
/// `y = -h - a sin(2 pi u) sin^2(pi u)`, trailing arc, right side, top.
/// Also returns the exact (noise-free) polygon.
pub fn preconditioned_block(s: &BlockShape) -> (Contour, Contour) {
    let (l, h, r, rt) = (s.length, s.height, s.leading_radius, s.trailing_radius);
    let ds = 1.0 / s.px_per_mm;
    let mut exact: Vec<([f64; 2], bool)> = Vec::new();
    let line = |a: [f64; 2], b: [f64; 2], noisy: bool, out: &mut Vec<([f64; 2], bool)>| {
        let len = (b[0] - a[0]).hypot(b[1] - a[1]);
        let k = (len / ds).ceil().max(1.0) as usize;
        for i in 0..k {
            let t = i as f64 / k as f64;
            out.push(([a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])], noisy));
        }
    };
    let arc = |c: [f64; 2], rad: f64, a0: f64, a1: f64, out: &mut Vec<([f64; 2], bool)>| {
        let k = ((rad * (a1 - a0).abs()) / ds).ceil().max(1.0) as usize;
        for i in 0..k {
            let a = a0 + (a1 - a0) * i as f64 / k as f64;
            out.push(([c[0] + rad * a.cos(), c[1] + rad * a.sin()], true));
        }
    };
    let pi = std::f64::consts::PI;
    // Left side (top-left down), leading arc, bottom, trailing arc, right side, top.
    line([0.0, 0.0], [0.0, -h + r], true, &mut exact);
    arc([r, -h + r], r, pi, 1.5 * pi, &mut exact);
    let lb = l - r - rt;
    let kb = (lb / ds).ceil() as usize;
    for i in 0..kb {
        let u = i as f64 / kb as f64;
        let x = r + lb * u;
        let y = -h - s.s_amplitude * (2.0 * pi * u).sin() * (pi * u).sin().powi(2);
        exact.push(([x, y], true));
    }
    arc([l - rt, -h + rt], rt, 1.5 * pi, 2.0 * pi, &mut exact);
    line([l, -h + rt], [l, 0.0], true, &mut exact);
    line([l, 0.0], [0.0, 0.0], false, &mut exact);
    let mut noise = Noise::new(s.seed);
    let sigma = s.noise_px / s.px_per_mm;
    let noisy: Vec<[f64; 2]> = exact
        .iter()
        .map(|(p, n)| {
            if *n && p[1] < -1e-9 {
                [p[0] + sigma * noise.normal(), p[1] + sigma * noise.normal()]
            } else {
                *p
            }
        })
        .collect();
    (
        Contour::new(noisy),
        Contour::new(exact.into_iter().map(|e| e.0).collect()),
    )
}

/// An ellipse with semi-axes `a`, `b` centred at `c`, `m` points, isotropic
/// scatter `sigma` mm per coordinate.
pub fn ellipse(a: f64, b: f64, c: [f64; 2], m: usize, sigma: f64, seed: u64) -> Contour {
    let mut noise = Noise::new(seed);
    Contour::new(
        (0..m)
            .map(|k| {
                let t = std::f64::consts::TAU * k as f64 / m as f64;
                [
                    c[0] + a * t.cos() + sigma * noise.normal(),
                    c[1] + b * t.sin() + sigma * noise.normal(),
                ]
            })
            .collect(),
    )
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(|a, b| a.total_cmp(b));
    v[v.len() / 2]
}

fn time_ms<T>(repeats: usize, f: impl FnMut() -> T) -> (f64, T) {
    let (med, _, r) = time_ms_min(repeats, f);
    (med, r)
}

/// Median and minimum wall time (ms) of `repeats` runs, and the last result.
fn time_ms_min<T>(repeats: usize, f: impl FnMut() -> T) -> (f64, f64, T) {
    let (med, min, _, r) = time_ms_cpu(repeats, f);
    (med, min, r)
}

/// Median and minimum wall time, median on-CPU time of the thread (ms; NaN
/// where `/proc/thread-self/schedstat` is missing) of `repeats` runs, and
/// the last result. The on-CPU time does not count the waits for the core
/// on a loaded machine.
fn time_ms_cpu<T>(repeats: usize, mut f: impl FnMut() -> T) -> (f64, f64, f64, T) {
    let mut t = Vec::with_capacity(repeats);
    let mut cpu = Vec::with_capacity(repeats);
    let mut last = None;
    for _ in 0..repeats.max(1) {
        let c0 = crate::pipeline::photos::thread_cpu_s();
        let s = Instant::now();
        let r = f();
        t.push(s.elapsed().as_secs_f64() * 1e3);
        let c1 = crate::pipeline::photos::thread_cpu_s();
        cpu.push(match (c0, c1) {
            (Some(a), Some(b)) => (b - a) * 1e3,
            _ => f64::NAN,
        });
        last = Some(r);
    }
    let min = t.iter().copied().fold(f64::INFINITY, f64::min);
    (median(t), min, median(cpu), last.expect("at least one run"))
}

/// The contour cases of the benchmark: (name, contour).
pub fn bench_contours() -> Vec<(String, Contour)> {
    let mut v = Vec::new();
    let base = BlockShape::default();
    v.push((
        "analytic 40 px/mm".to_string(),
        preconditioned_block(&base).0,
    ));
    v.push((
        "analytic 25 px/mm, r 2.0, a 0.5".to_string(),
        preconditioned_block(&BlockShape {
            px_per_mm: 25.0,
            leading_radius: 2.0,
            s_amplitude: 0.5,
            seed: 2,
            ..base
        })
        .0,
    ));
    v.push((
        "analytic 60 px/mm, r 1.0, a 0.2".to_string(),
        preconditioned_block(&BlockShape {
            px_per_mm: 60.0,
            leading_radius: 1.0,
            s_amplitude: 0.2,
            seed: 3,
            ..base
        })
        .0,
    ));
    v
}

/// Ground-truth contours of the generated photo cases (before = pre-conditioned,
/// after = worn; dense noise-free CCW polylines, mm): (name, contour, exact area).
pub fn synth_contours() -> Result<Vec<(String, Contour, f64)>> {
    let mut v = Vec::new();
    for case in crate::synth::bench_cases() {
        let sh = crate::synth::shape::block_shapes(&crate::synth::shape::ShapeParams {
            length_mm: case.block_length_mm,
            height_mm: case.block_height_mm,
            wear_depth_mm: case.wear_depth_mm,
            particles: 0,
            seed: case.seed,
        })?;
        v.push((
            format!("{} before", case.name),
            Contour::new(sh.before_poly.clone()),
            sh.before_area,
        ));
        v.push((
            format!("{} after", case.name),
            Contour::new(sh.after_poly.clone()),
            sh.after_area,
        ));
    }
    Ok(v)
}

/// Contours measured from the rendered photos of the generated cases: the
/// robust photo chain with its defaults, levelled about the detected top
/// line and scaled by the known block length, as `treadwear contour` does
/// (name "<case> before/after (photo)"). These carry the chain's sub-pixel
/// noise and its closing along the top, which the truth contours do not.
pub fn photo_contours() -> Result<Vec<(String, Contour)>> {
    use crate::photo::{contour_from_photo, level_contour, scale_to_mm, ContourParams};
    let mut v = Vec::new();
    for case in crate::synth::bench_cases() {
        let pair = crate::synth::render_pair(&case)?;
        for (which, img) in [("before", &pair.before), ("after", &pair.after)] {
            let out = contour_from_photo(img, &ContourParams::default())?;
            let lev = level_contour(&out.pixel, out.top_y_px, out.top_col_px, out.top_slope);
            let sc = scale_to_mm(&lev, case.block_length_mm, Some(out.top_y_px))?;
            v.push((format!("{} {which} (photo)", case.name), sc.contour));
        }
    }
    Ok(v)
}

/// Worst figures of one density over all benchmark contours.
struct Worst {
    meshed: usize,
    failed: usize,
    min_sj: f64,
    max_bnd: f64,
    max_top_y: f64,
    area: f64,
    area_case: String,
}

impl Worst {
    fn new() -> Self {
        Worst {
            meshed: 0,
            failed: 0,
            min_sj: f64::INFINITY,
            max_bnd: 0.0,
            max_top_y: 0.0,
            area: 0.0,
            area_case: String::new(),
        }
    }

    fn add(&mut self, name: &str, m: &crate::mesh::StructuredMesh, b: &crate::mesh::BoundaryFit) {
        self.meshed += 1;
        self.min_sj = self.min_sj.min(m.quality.min_scaled_jacobian);
        self.max_bnd = self.max_bnd.max(b.max_node_dev_mm);
        if let Some(top) = m.mesh.node_set("top") {
            for &n in top {
                self.max_top_y = self.max_top_y.max(m.mesh.nodes[n][1].abs());
            }
        }
        if b.area_rel_error.abs() >= self.area.abs() {
            self.area = b.area_rel_error;
            self.area_case = name.to_string();
        }
    }
}

/// Timing of the 54 x 19 (1026-element) meshes over all contours, ms.
struct Timing1026 {
    /// Slowest median.
    worst: f64,
    /// Fastest single run.
    best: f64,
    /// Slowest on-CPU median.
    worst_cpu: f64,
}

impl Timing1026 {
    fn add(&mut self, median: f64, min: f64, cpu: f64) {
        self.worst = self.worst.max(median);
        self.best = self.best.min(min);
        self.worst_cpu = self.worst_cpu.max(cpu);
    }
}

/// Mesh densities of every contour: the paper's 25 x 9, 32 x 8 and 54 x 19.
const DENSITIES: [(usize, usize); 3] = [(25, 9), (32, 8), (54, 19)];

/// The unworn block: rectangle and extrusion.
fn unworn_block(r: usize) -> Result<()> {
    println!("unworn block 30 x 11.245 mm");
    let (t_rect, q) = time_ms(r, || QuadMesh::rectangle(30.0, 11.245, 25, 9));
    let (t_ext, hx) = time_ms(r, || extrude(&q, 20.0, 20));
    let hx = hx?;
    println!(
        "  25 x 9 = {} quads in {:.3} ms; extruded 20 x 1 mm: {} hexahedra in {:.3} ms, volume {:.3} mm^3 (exact {:.3})",
        q.elements.len(),
        t_rect,
        hx.elements.len(),
        t_ext,
        hx.volume(),
        30.0 * 11.245 * 20.0
    );
    Ok(())
}

/// One analytic contour: spline fit and a table row per density.
fn analytic_contour(
    r: usize,
    name: &str,
    c: &Contour,
    params: &MeshParams,
    worst: &mut [Worst; 3],
    timing: &mut Timing1026,
) -> Result<()> {
    let (t_fit, fit) = time_ms(r, || fit_smoothing_spline(c, &params.smoothing));
    let fit = fit?;
    println!(
        "{name}: {} points, {} knot spans, sigma {:.4} mm, s = {:.4} mm^2",
        c.points.len(),
        fit.knots,
        fit.sigma_mm,
        fit.smoothing
    );
    println!(
        "  spline fit {:.2} ms; deviation from the contour: max {:.4} mm, RMS {:.4} mm; spline area {:.3} mm^2 (contour polygon {:.3})",
        t_fit,
        fit.max_dev_mm,
        fit.rms_dev_mm,
        fit.spline.signed_area(),
        c.area()
    );
    println!(
        "  {:>9} {:>9} {:>8} {:>8} {:>7} {:>11} {:>11} {:>10} {:>10}",
        "nx x ny",
        "elements",
        "mesh ms",
        "min SJ",
        "max AR",
        "angles deg",
        "bnd dev mm",
        "area err",
        "tiling"
    );
    for (k, &(nx, ny)) in DENSITIES.iter().enumerate() {
        let sp = SeedParams::counts(nx, ny);
        let (t_mesh, t_min, t_cpu, res) = time_ms_cpu(r, || {
            let seed = seed_edges(&fit.spline, &sp)?;
            let m = structured_mesh(&fit.spline, &seed, &params.structured)?;
            Ok::<_, crate::Error>(m)
        });
        let m = res?;
        if nx == 54 {
            timing.add(t_mesh, t_min, t_cpu);
        }
        let b = boundary_fit(&fit.spline, &m.seed, &m.mesh);
        worst[k].add(name, &m, &b);
        println!(
            "  {:>9} {:>9} {:>8.3} {:>8.3} {:>7.3} {:>5.1}..{:<5.1} {:>11.1e} {:>+9.4}% {:>10.1e}",
            format!("{nx} x {ny}"),
            m.mesh.elements.len(),
            t_mesh,
            m.quality.min_scaled_jacobian,
            m.quality.max_aspect_ratio,
            m.quality.min_angle_deg,
            m.quality.max_angle_deg,
            b.max_node_dev_mm,
            100.0 * b.area_rel_error,
            b.tiling_error
        );
        if (nx, ny) == (32, 8) {
            let (t_ext, h) = time_ms(r, || extrude(&m.mesh, 20.0, 20));
            let h = h?;
            println!(
                "  {:>9} extruded 20 x 1 mm: {} hexahedra in {:.3} ms, volume {:.2} mm^3 = 20 x area {:.2}",
                "",
                h.elements.len(),
                t_ext,
                h.volume(),
                20.0 * m.mesh.area()
            );
        }
    }
    Ok(())
}

/// One generated contour: one table row over the densities.
fn generated_contour(
    r: usize,
    name: &str,
    c: &Contour,
    params: &MeshParams,
    worst: &mut [Worst; 3],
    timing: &mut Timing1026,
) -> Result<()> {
    let (t_fit, fit) = time_ms(r.min(5), || fit_smoothing_spline(c, &params.smoothing));
    let fit = fit?;
    let mut row = Vec::new();
    let mut t1026 = 0.0;
    let mut bnd: f64 = 0.0;
    for (k, &(nx, ny)) in DENSITIES.iter().enumerate() {
        let sp = SeedParams::counts(nx, ny);
        let reps = if nx == 54 { r } else { 1 };
        let (t, tmin, tcpu, res) = time_ms_cpu(reps, || {
            let seed = seed_edges(&fit.spline, &sp)?;
            let m = structured_mesh(&fit.spline, &seed, &params.structured)?;
            Ok::<_, crate::Error>(m)
        });
        match res {
            Ok(m) => {
                let b = boundary_fit(&fit.spline, &m.seed, &m.mesh);
                worst[k].add(name, &m, &b);
                bnd = bnd.max(b.max_node_dev_mm);
                row.push(format!(
                    "{:>6.3} {:>+8.4}%",
                    m.quality.min_scaled_jacobian,
                    100.0 * b.area_rel_error
                ));
            }
            Err(e) => {
                worst[k].failed += 1;
                row.push(format!("FAILED: {e}"))
            }
        }
        if nx == 54 {
            t1026 = t;
            timing.add(t, tmin, tcpu);
        }
    }
    println!(
        "  {:<22} {:>6} {:>7.2} {:>8.4} | {} | {} | {} {:>7.3} | {:>9.1e}",
        name,
        c.points.len(),
        t_fit,
        fit.max_dev_mm,
        row[0],
        row[1],
        row[2],
        t1026,
        bnd
    );
    Ok(())
}

/// Run the benchmark.
pub fn run(args: &Args) -> Result<()> {
    let r = args.repeats.max(1);
    println!("treadwear bench mesh (release build, median of {r} runs)");
    println!();
    unworn_block(r)?;
    let params = MeshParams::default();
    let mut timing = Timing1026 {
        worst: 0.0,
        best: f64::INFINITY,
        worst_cpu: 0.0,
    };
    let mut worst = [Worst::new(), Worst::new(), Worst::new()];
    for (name, c) in bench_contours() {
        println!();
        analytic_contour(r, &name, &c, &params, &mut worst, &mut timing)?;
    }
    let truth: Vec<(String, Contour)> = synth_contours()?
        .into_iter()
        .map(|(n, c, _)| (n, c))
        .collect();
    let photo = photo_contours()?;
    let n_generated = truth.len() + photo.len();
    let sections = [
        ("generated photo cases, ground-truth contours (noise-free, dense)", truth),
        ("generated photo cases, contours measured from the rendered photos (robust chain, Sec. 2.5.1-2.5.2)", photo),
    ];
    for (title, list) in sections {
        println!();
        println!("{title}");
        println!(
            "  {:<22} {:>6} {:>7} {:>8} | {:>6} {:>9} | {:>6} {:>9} | {:>6} {:>9} {:>7} | {:>9}",
            "case",
            "points",
            "fit ms",
            "max dev",
            "SJ 225",
            "area 225",
            "SJ 256",
            "area 256",
            "SJ1026",
            "area 1026",
            "ms 1026",
            "bnd dev"
        );
        for (name, c) in list {
            generated_contour(r, &name, &c, &params, &mut worst, &mut timing)?;
        }
    }
    println!();
    println!("all contours (3 analytic + {n_generated} generated), per density:");
    for (w, (nx, ny)) in worst.iter().zip(DENSITIES) {
        println!(
            "  {nx} x {ny}: {} valid, {} failed; min SJ {:.3}; boundary nodes <= {:.1e} mm from the spline; top nodes |y| <= {:.1e} mm; worst area error {:+.4}% ({})",
            w.meshed, w.failed, w.min_sj, w.max_bnd, w.max_top_y, 100.0 * w.area, w.area_case
        );
    }
    println!();
    println!(
        "meshing 1026 elements: median {:.3} ms on the slowest contour (on-CPU median {:.3} ms), fastest single run {:.3} ms (machine: {} cores, load average {})",
        timing.worst,
        timing.worst_cpu,
        timing.best,
        std::thread::available_parallelism().map(|n| n.get()).unwrap_or(1),
        std::fs::read_to_string("/proc/loadavg")
            .ok()
            .and_then(|s| s.split_whitespace().next().map(String::from))
            .unwrap_or_else(|| "?".into())
    );
    println!(
        "mesh ms = edge seeding (corners, graded sides) + Coons + Winslow smoothing with sliding sides + quality check"
    );
    println!("min SJ = min scaled Jacobian; AR = longest/shortest edge; bnd dev = max distance of a boundary node from the spline");
    println!("area err = (mesh area - spline area) / spline area (straight edges); tiling = mesh area + chord segments - spline area, mm^2");
    Ok(())
}
