//! `treadwear bench material`: time of one Gauss-point stress + tangent
//! update for the viscoelastic law (15 branches, Table 2) and for the
//! hyperelastic long-term law.

use crate::error::Result;
use crate::material::{Material, Viscoelastic, Yeoh};
use nalgebra::Matrix3;
use std::hint::black_box;
use std::time::Instant;

/// Arguments of `treadwear bench material`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Updates per timed repeat.
    #[arg(long, default_value_t = 200_000)]
    pub iterations: usize,
    /// Timed repeats (the median is printed).
    #[arg(long, default_value_t = 9)]
    pub repeats: usize,
}

/// Median time per update in ns over `repeats` runs of `iterations` updates.
#[allow(non_snake_case)]
fn time_update(law: &dyn Material, iterations: usize, repeats: usize) -> (f64, f64) {
    let n = law.history_len();
    let mut h_n = vec![0.0; n];
    law.init_history(&mut h_n);
    let mut h_new = vec![0.0; n];
    // A representative state: 20 % compression with shear, plane strain.
    let F = Matrix3::new(1.05, 0.25, 0.0, -0.02, 0.8, 0.0, 0.0, 0.0, 1.0);
    let C = F.transpose() * F;
    // Realistic, non-zero history.
    law.update(&C, 1e-3, &h_n.clone(), &mut h_n);
    let mut times = Vec::with_capacity(repeats);
    let mut sink = 0.0;
    for _ in 0..repeats.max(1) {
        let t0 = Instant::now();
        for i in 0..iterations {
            let dt = black_box(1e-3 + 1e-12 * (i & 7) as f64);
            let (S, D) = law.update(black_box(&C), dt, black_box(&h_n), &mut h_new);
            sink += S[(0, 1)] + D[(3, 3)] + h_new.first().copied().unwrap_or(0.0);
        }
        times.push(t0.elapsed().as_secs_f64() * 1e9 / iterations.max(1) as f64);
    }
    black_box(sink);
    times.sort_by(|a, b| a.total_cmp(b));
    (times[times.len() / 2], times[0])
}

/// Run the benchmark.
pub fn run(args: &Args) -> Result<()> {
    let visco = Viscoelastic::paper();
    let hyper = Yeoh::paper();
    println!(
        "material update (S + D at one Gauss point), median of {} x {} updates",
        args.repeats, args.iterations
    );
    let (m, best) = time_update(&visco, args.iterations, args.repeats);
    println!(
        "  viscoelastic, {} branches (Table 2): {:8.1} ns/update (best {:.1} ns; goal <= 2000 ns)",
        visco.prony().len(),
        m,
        best
    );
    let (m, best) = time_update(&hyper, args.iterations, args.repeats);
    println!("  hyperelastic Yeoh (long-term):     {m:8.1} ns/update (best {best:.1} ns)");
    Ok(())
}
