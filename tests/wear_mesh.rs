//! The wear test's mesh study (`treadwear bench wear-mesh` does the same
//! with 20 runs and a third, finer mesh; figures in docs/wear.md, "Mesh
//! study"): the total wear volume of the density form of the nodal law
//! (Eq. 42 at the node's power density, A0 of Eq. 50) does not depend on the
//! mesh, and the cumulative wear-depth profile converges.

use std::path::{Path, PathBuf};
use treadwear::bench::wear_mesh::{
    calibrate_power_law, mesh, profile_grid, profile_rms_percent, run_case, Case, A_W,
};
use treadwear::pipeline::wear::LawSource;
use treadwear::wear::NodalLaw;

const CAMPAIGN: &str = "samples/lab-a";
const TEST: &str = "p1.2-v100";
const SPREAD_MM: f64 = 1.0;

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("treadwear-wear-mesh-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn grid(nx: usize, ny: usize) -> Vec<f64> {
    profile_grid(
        &treadwear::mesh::outline(&mesh(nx, ny).unwrap())
            .unwrap()
            .points,
    )
}

fn case(
    d: &Path,
    (nx, ny): (usize, usize),
    runs: usize,
    law: LawSource,
    nodal: NodalLaw,
    g: &[f64],
) -> Case {
    let out = d.join(format!("{nx}x{ny}-{nodal:?}"));
    let c = run_case(
        Path::new(CAMPAIGN),
        TEST,
        (nx, ny),
        runs,
        law,
        nodal,
        SPREAD_MM,
        g,
        &out,
    )
    .unwrap();
    assert_eq!(c.report.status, "completed");
    assert_eq!(c.report.runs.len(), runs);
    c
}

/// 3 runs (the benchmark: 20) of the a_w = 1.2 power law, k_w scaled so that
/// one run on 32 x 8 wears as much as the campaign's linear fit, on the
/// 25 x 9 and the 50 x 18 pre-conditioned meshes: the density form's total
/// wear volume changes by at most 2 %; the paper's form changes more.
#[test]
fn density_law_total_wear_is_mesh_independent_for_a_power_law() {
    let d = scratch("independence");
    let (k_lin, k_w) = calibrate_power_law(Path::new(CAMPAIGN), TEST, A_W, SPREAD_MM, &d).unwrap();
    // The scale factor is about Ḋ^(1 − a_w) of the block (Ḋ = μ p A v ≈
    // 6.5e4 N mm/s): k_w / k_lin ≈ 0.11.
    assert!(
        (0.08..0.14).contains(&(k_w / k_lin)),
        "k_w {k_w} vs k_lin {k_lin}"
    );
    let runs = 3;
    let mut change = Vec::new();
    for nodal in [NodalLaw::Density, NodalLaw::Paper] {
        let law = || LawSource::Values { k_w, a_w: A_W };
        let coarse = case(&d, (25, 9), runs, law(), nodal, &grid(25, 9));
        let fine = case(&d, (50, 18), runs, law(), nodal, &grid(50, 18));
        let c = fine.total_volume_mm3 / coarse.total_volume_mm3 - 1.0;
        println!(
            "{nodal:?}: 25x9 {:.4} mm³, 50x18 {:.4} mm³, change {:+.2} %",
            coarse.total_volume_mm3,
            fine.total_volume_mm3,
            100.0 * c
        );
        change.push(c);
    }
    assert!(
        change[0].abs() <= 0.02,
        "density form: total wear changes by {:+.2} % from 25x9 to 50x18",
        100.0 * change[0]
    );
    // The paper's form applies Eq. 42 to the node's power: halving A0
    // scales its wear by about 2^(1 − a_w) − 1 = −13 %.
    assert!(
        change[1].abs() > 5.0 * change[0].abs() && change[1] < -0.05,
        "paper form: change {:+.2} %",
        100.0 * change[1]
    );
}

/// The campaign's linear fit on 32 x 8 and 64 x 16: the cumulative wear
/// depth of the bottom on a common x grid differs by at most 5 % of the
/// maximum depth in RMS. 5 runs here (20 runs on 64 x 16 take ~70 s of CPU,
/// ~2 min on a loaded machine); the benchmark does 20.
#[test]
fn wear_depth_profile_converges_from_32x8_to_64x16() {
    let d = scratch("profile");
    let g = grid(32, 8);
    let runs = 5;
    let coarse = case(&d, (32, 8), runs, LawSource::Fit, NodalLaw::Density, &g);
    let fine = case(&d, (64, 16), runs, LawSource::Fit, NodalLaw::Density, &g);
    let max = fine.profile.iter().copied().fold(0.0, f64::max);
    // 5 runs of ~7 µm mean depth each: the profile is of that size.
    assert!(max > 0.02 && max < 0.2, "max depth {max} mm");
    assert!(
        fine.profile.iter().all(|&h| h > -1e-6),
        "negative wear depth"
    );
    let rms = profile_rms_percent(&coarse.profile, &fine.profile);
    println!("32x8 vs 64x16, {runs} runs: profile RMS {rms:.2} % of the max depth {max:.4} mm");
    assert!(rms <= 5.0, "profile RMS {rms:.2} % of the max depth");
}
