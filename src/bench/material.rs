//! `treadwear bench material`: time of one Gauss-point stress + tangent
//! update for the viscoelastic law (15 branches, Table 2) and for the
//! hyperelastic long-term law; accuracy and time of the Prony identification
//! on a master curve generated from Table 2.

use crate::error::Result;
use crate::identify::prony::eq38_error;
use crate::identify::{fit_prony, master_curve, noisy_master_curve, PronyFitParams};
use crate::io::OutDir;
use crate::material::{Material, Prony, Viscoelastic, Yeoh, PAPER_C10, PAPER_NU};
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
    /// Also write the synthetic master curve (Table 2, 2 % noise, seed 2021)
    /// as DIR/master_table2_noise2.csv, for `treadwear fit prony`.
    #[arg(long)]
    pub write_master: Option<std::path::PathBuf>,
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

    // Prony identification on a master curve generated from Table 2.
    let truth = Prony::paper();
    let e0 = 4.0 * PAPER_C10 * (1.0 + PAPER_NU) / truth.gamma_inf();
    let freqs: Vec<f64> = (0..=90)
        .map(|i| 10f64.powf(-3.0 + i as f64 / 10.0))
        .collect();
    let clean = master_curve(&truth, e0, &freqs);
    let noisy = noisy_master_curve(&truth, e0, &freqs, 0.02, 2021);
    println!("Prony fit (Eq. 33-39, n = 15) of the Table 2 master curve, 91 points 1e-3..1e6 Hz:");
    for (name, data) in [("noise-free", &clean), ("2 % noise (seed 2021)", &noisy)] {
        let t0 = Instant::now();
        let fit = fit_prony(data, &PronyFitParams::default())?;
        let ms = t0.elapsed().as_secs_f64() * 1e3;
        println!(
            "  {name:<22} Eq. 38: Eq. 33 tau {:.4}, fit 1 {:.4}, after Eq. 39 {:.4}, final {:.4} (vs noise-free curve {:.4}); {} branches kept; {ms:.0} ms",
            fit.error_initial,
            fit.error_adapted,
            fit.error_paper,
            fit.error_final,
            eq38_error(&fit.prony, fit.e0, &clean),
            fit.prony.len()
        );
    }
    println!(
        "  (Table 2 itself on the noisy curve: Eq. 38 = {:.4}, the noise floor)",
        eq38_error(&truth, e0, &noisy)
    );
    if let Some(dir) = &args.write_master {
        let out = OutDir::new(dir)?;
        let mut csv = String::from(
            "# Master curve of Table 2 (Eq. 7-8, E0 = 4 C10 (1 + nu) / gamma_inf) with 2 % Gaussian noise, seed 2021\nfrequency_hz,storage_mpa,loss_mpa\n",
        );
        for p in &noisy {
            csv += &format!("{:e},{:e},{:e}\n", p.frequency_hz, p.storage, p.loss);
        }
        out.write("master_table2_noise2.csv", csv)?;
        let target = out.commit()?;
        println!(
            "wrote {}",
            target.join("master_table2_noise2.csv").display()
        );
    }
    Ok(())
}
