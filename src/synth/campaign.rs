//! Synthetic lab data of a campaign (`docs/formats.md`): friction and wear
//! characteristics over the paper's test grid, the material file, and
//! validation wear tests with weighed mass loss and photos.
//!
//! The numbers follow the ranges of the paper's Section 3.1 / Fig. 14:
//! - friction (Fig. 14a): mu in 0.7..1.3, clearly decreasing with pressure
//!   (the real contact area saturates), nearly flat with speed:
//!   mu = 1.22 (p / 0.4)^-0.304 (1 + 0.025 sin(0.9 ln(v / 10))), times 1 %
//!   condition-to-condition noise;
//! - temperature rise (Section 3.1 covariate, mean 12.2, max 27.1 degC at
//!   p = 1.6, v = 3000): dT = 1.7 + 1.425 q^0.35 with the frictional power
//!   per area q = mu p v in mW/mm^2, times 3 % noise;
//! - wear (Fig. 14b): 0.01..0.05 mg/mm, increasing with speed and pressure,
//!   from the linear frictional-power law Eq. (42) with a_w = 1,
//!   `Vdot_w = k_w (1 + beta dT) Ddot_s` with `Ddot_s = mu p A v` (Eq. 59),
//!   so mass loss over a sliding distance s is rho k_w (1 + beta dT) mu p A s.
//!   Units (the paper leaves this open, see parameters.toml): Ddot_s and
//!   Vdot_w are both for the WHOLE block, A = length x width; then
//!   k_w = 2.9755e-5 mm^2/N, which is the paper's linear k_w of Table 3
//!   (5.951e-4 mm^2/N, Ddot_s read per mm of width) divided by w = 20 mm.
//!   beta = 0.03 1/degC makes the wear coefficient grow with the surface
//!   temperature, which gives the increase with speed that a flat mu alone
//!   cannot (and that the paper's non-linear fit a_w = 1.234 absorbs);
//!   means carry 2.5 % noise (five repetitions of a 12 % scatter).

use super::spec::CaseSpec;
use super::truth::Truth;
use crate::rng::Rng;
use std::fmt::Write;

/// Pressures of the test grid, N/mm^2 (Section 3.1).
pub const PRESSURES_MPA: [f64; 4] = [0.4, 0.8, 1.2, 1.6];
/// Velocities of the test grid, mm/s (Section 3.1).
pub const VELOCITIES_MM_S: [f64; 5] = [10.0, 50.0, 100.0, 1000.0, 3000.0];
/// Whole-block linear wear coefficient k_w, mm^2/N (see the module doc).
pub const K_W_MM2_PER_N: f64 = 5.951e-4 / 20.0;
/// Temperature sensitivity beta of the wear coefficient, 1/degC.
pub const BETA_PER_C: f64 = 0.03;
/// Abrasive distance of each characteristic point: 20 runs x 200 mm.
pub const CHARACTERISTIC_DISTANCE_MM: f64 = 4000.0;
/// Repetitions per condition (Section 3.1: five conditioned samples).
pub const REPETITIONS: u32 = 5;

/// Mean steady-state friction coefficient at (p, v) before noise.
pub fn mu_law(p: f64, v: f64) -> f64 {
    1.22 * (p / 0.4).powf(-0.304) * (1.0 + 0.025 * (0.9 * (v / 10.0).ln()).sin())
}

/// Temperature rise of the rubber, degC, before noise.
pub fn temperature_law(p: f64, v: f64, mu: f64) -> f64 {
    1.7 + 1.425 * (mu * p * v).powf(0.35)
}

/// Wear rate in mg per mm of sliding, from Eq. (42) as in the module doc.
pub fn wear_rate_law(p: f64, mu: f64, dt: f64, block: &BlockData) -> f64 {
    let area = block.length_mm * block.width_mm;
    1000.0 * block.density_g_per_mm3 * K_W_MM2_PER_N * (1.0 + BETA_PER_C * dt) * mu * p * area
}

/// Block data of a campaign.
#[derive(Debug, Clone, Copy)]
pub struct BlockData {
    pub length_mm: f64,
    pub width_mm: f64,
    pub height_mm: f64,
    pub density_g_per_mm3: f64,
}

/// One row of friction.csv.
#[derive(Debug, Clone, Copy)]
pub struct FrictionRow {
    pub pressure_mpa: f64,
    pub velocity_mm_s: f64,
    pub mu: f64,
    pub mu_std: f64,
    pub repetitions: u32,
}

/// One row of wear.csv.
#[derive(Debug, Clone, Copy)]
pub struct WearRow {
    pub pressure_mpa: f64,
    pub velocity_mm_s: f64,
    pub sliding_distance_mm: f64,
    pub mass_loss_mg: f64,
    pub mass_loss_std_mg: f64,
    pub repetitions: u32,
    pub mu: f64,
    pub temperature_rise_c: f64,
}

/// A validation wear test of the campaign.
#[derive(Debug, Clone)]
pub struct TestSpec {
    /// Folder name under `tests/`.
    pub name: String,
    pub pressure_mpa: f64,
    pub velocity_mm_s: f64,
    /// Abrasive passes.
    pub runs: u32,
    /// Runs after which the block was weighed (last = `runs`).
    pub weigh_after_runs: Vec<u32>,
    /// The photo case (wear depth is solved from the weighed mass loss).
    pub case: CaseSpec,
}

/// A whole campaign.
#[derive(Debug, Clone)]
pub struct CampaignSpec {
    pub name: String,
    pub seed: u64,
    pub block: BlockData,
    pub abrasive_track_mm: f64,
    pub acceleration_mm_s2: f64,
    pub mu_aluminium: f64,
    pub aluminium_track_mm: f64,
    pub tests: Vec<TestSpec>,
}

/// Default seed of the bundled campaign `samples/lab-a`.
pub const LAB_A_SEED: u64 = 1;
/// Default resolution of the bundled campaign photos, px/mm.
pub const LAB_A_PX_PER_MM: f64 = 25.0;

/// The campaign `lab-a`: the paper's rig and block, with the paper's two
/// verification tests (Section 3.3.2): Test 1 at p = 0.8, v = 10 and Test 2
/// at p = 1.2, v = 100, 20 runs each. The photos are a 50 x 32 mm field at
/// `px_per_mm`, with mild lighting nuisances; Test 2 has three stuck
/// particles; both wear more in the centre than on the photographed side.
pub fn lab_a(seed: u64, px_per_mm: f64) -> CampaignSpec {
    let block = BlockData {
        length_mm: 30.0,
        width_mm: 20.0,
        height_mm: 11.245,
        density_g_per_mm3: 1.12e-3,
    };
    let test = |name: &str, p: f64, v: f64, k: u64, shift: [f64; 2], rot: f64, scale: f64| {
        let mut c = CaseSpec::new(name, seed.wrapping_mul(1000).wrapping_add(k));
        c.px_per_mm = px_per_mm;
        c.image_size_px = Some([
            (50.0 * px_per_mm).round() as u32,
            (32.0 * px_per_mm).round() as u32,
        ]);
        c.block_length_mm = block.length_mm;
        c.block_width_mm = block.width_mm;
        c.block_height_mm = block.height_mm;
        c.density_g_per_mm3 = block.density_g_per_mm3;
        c.vignetting = 0.15;
        c.gradient = 0.12;
        c.noise_sigma = 1.2;
        c.defocus_px = 0.7;
        c.after_shift_px = shift;
        c.after_rotation_deg = rot;
        c.after_scale = scale;
        TestSpec {
            name: name.into(),
            pressure_mpa: p,
            velocity_mm_s: v,
            runs: 20,
            weigh_after_runs: vec![1, 2, 3, 5, 10, 15, 20],
            case: c,
        }
    };
    let mut t2 = test("p1.2-v100", 1.2, 100.0, 2, [17.3, -8.6], 0.9, 1.012);
    t2.case.particles = 3;
    t2.case.center_excess = 0.12;
    let mut t1 = test("p0.8-v10", 0.8, 10.0, 1, [-12.4, 14.1], -0.6, 0.991);
    t1.case.center_excess = 0.15;
    CampaignSpec {
        name: "lab-a".into(),
        seed,
        block,
        abrasive_track_mm: 200.0,
        acceleration_mm_s2: 49050.0,
        mu_aluminium: 0.35,
        aluminium_track_mm: 100.0,
        tests: vec![t2, t1],
    }
}

/// Friction characteristic over the grid.
pub fn friction_table(c: &CampaignSpec) -> Vec<FrictionRow> {
    let mut rng = Rng::derive(c.seed, 20);
    let mut rows = Vec::new();
    for &p in &PRESSURES_MPA {
        for &v in &VELOCITIES_MM_S {
            let mu = mu_law(p, v) * (1.0 + 0.01 * rng.normal().clamp(-2.5, 2.5));
            let rel = 0.09 * rng.range(0.7, 1.3);
            rows.push(FrictionRow {
                pressure_mpa: p,
                velocity_mm_s: v,
                mu,
                mu_std: mu * rel,
                repetitions: REPETITIONS,
            });
        }
    }
    rows
}

/// Wear characteristic over the grid (uses the friction of the same runs).
pub fn wear_table(c: &CampaignSpec, friction: &[FrictionRow]) -> Vec<WearRow> {
    let mut rng = Rng::derive(c.seed, 21);
    friction
        .iter()
        .map(|f| {
            let mu = f.mu * (1.0 + 0.01 * rng.normal().clamp(-2.5, 2.5));
            let dt = temperature_law(f.pressure_mpa, f.velocity_mm_s, mu)
                * (1.0 + 0.03 * rng.normal().clamp(-2.5, 2.5));
            let rate = wear_rate_law(f.pressure_mpa, mu, dt, &c.block)
                * (1.0 + 0.025 * rng.normal().clamp(-2.5, 2.5));
            let m = rate * CHARACTERISTIC_DISTANCE_MM;
            WearRow {
                pressure_mpa: f.pressure_mpa,
                velocity_mm_s: f.velocity_mm_s,
                sliding_distance_mm: CHARACTERISTIC_DISTANCE_MM,
                mass_loss_mg: m,
                mass_loss_std_mg: m * 0.12 * rng.range(0.7, 1.3),
                repetitions: REPETITIONS,
                mu,
                temperature_rise_c: dt,
            }
        })
        .collect()
}

/// Weighed mass loss of a validation test, mg: the wear law at its (p, v)
/// over runs x track, with 3 % test-to-test scatter.
pub fn test_weighed_mass_mg(c: &CampaignSpec, t: &TestSpec) -> f64 {
    let mut rng = Rng::derive(t.case.seed, 22);
    let mu = mu_law(t.pressure_mpa, t.velocity_mm_s);
    let dt = temperature_law(t.pressure_mpa, t.velocity_mm_s, mu);
    let rate = wear_rate_law(t.pressure_mpa, mu, dt, &c.block);
    rate * t.runs as f64 * c.abrasive_track_mm * (1.0 + 0.03 * rng.normal().clamp(-2.0, 2.0))
}

/// `campaign.toml`.
pub fn campaign_toml(c: &CampaignSpec) -> String {
    let b = &c.block;
    format!(
        "# Campaign {name}: one rubber compound on grit-60 sand paper (synthetic lab\n\
         # data, written by `treadwear samples --campaign {name} --seed {seed}`).\n\
         \n\
         [block]\n\
         length_mm = {:.3}             # block length along the sliding direction, mm (> 0)\n\
         width_mm = {:.3}              # block width (depth into the side photo), mm (> 0)\n\
         height_mm = {:.3}             # initial block height, mm (> 0; <= 10-12 to limit distortion)\n\
         density_g_per_mm3 = {:e}  # rubber density, g/mm^3 (~1e-3)\n\
         \n\
         [rig]\n\
         abrasive_track_mm = {:.1}      # abrasive (sand paper) distance per run, mm (> 0)\n\
         acceleration_mm_s2 = {:.1}   # acceleration on the aluminium run-up, mm/s^2 (> 0; 5 g)\n\
         mu_aluminium = {}             # mean friction on the aluminium run-up sheet, - (0..1)\n\
         aluminium_track_mm = {:.1}     # optional: run-up length on aluminium before the abrasive track, mm (>= 0)\n\
         \n\
         [material]\n\
         file = \"material.toml\"         # Yeoh + generalized Maxwell parameters (path relative to this folder)\n",
        b.length_mm,
        b.width_mm,
        b.height_mm,
        b.density_g_per_mm3,
        c.abrasive_track_mm,
        c.acceleration_mm_s2,
        c.mu_aluminium,
        c.aluminium_track_mm,
        name = c.name,
        seed = c.seed,
    )
}

/// `material.toml`: the paper's Tables 1 and 2, as in `parameters.toml`.
pub fn material_toml(density_g_per_mm3: f64) -> String {
    format!(
        "# Rubber compound of Hartung et al. (2021), theta = 20 degC.\n\
         density_g_per_mm3 = {density_g_per_mm3:e}  # g/mm^3 (Section 3.2)\n\
         \n\
         [yeoh]             # Table 1, equilibrium branch: W = c10 (I1-3) + c20 (I1-3)^2 + c30 (I1-3)^3\n\
         c10 = 0.57935      # N/mm^2\n\
         c20 = -0.04953     # N/mm^2\n\
         c30 = 0.02483      # N/mm^2\n\
         poisson = 0.49     # Poisson's ratio, sets the bulk modulus (Eq. 19)\n\
         \n\
         [maxwell]          # Table 2, n = 15 branches; gamma_inf = 1 - sum(gamma)\n\
         # gamma: relative stiffness of each branch, -\n\
         gamma = [0.02301, 0.01429, 0.01326, 0.01520, 0.01613, 0.01923, 0.02194, 0.02132,\n\
         \x20        0.02575, 0.03220, 0.03083, 0.04522, 0.08282, 0.06142, 0.55373]\n\
         # tau_s: relaxation time of each branch, s\n\
         tau_s = [8.01352e2, 9.67013e1, 1.97988e1, 4.05365e0, 7.76879e-1, 1.59060e-1,\n\
         \x20        2.67096e-2, 5.84217e-3, 1.04805e-3, 2.00858e-4, 3.15716e-5, 9.60953e-6,\n\
         \x20        1.23883e-6, 3.77065e-7, 3.73187e-8]\n"
    )
}

/// The column descriptions that open a generated `friction.csv`.
pub(crate) const FRICTION_HEADER: &str =
    "# Quasi-steady friction characteristic on grit-60 sand paper (synthetic).\n\
     # pressure_mpa: mean contact pressure, N/mm^2\n\
     # velocity_mm_s: sliding velocity, mm/s\n\
     # mu: mean steady-state coefficient of friction over the repetitions, -\n\
     # mu_std: standard deviation of mu over the repetitions, -\n\
     # repetitions: number of conditioned blocks tested, -\n";

/// `friction.csv`.
pub fn friction_csv(rows: &[FrictionRow]) -> String {
    let mut s = String::from(FRICTION_HEADER);
    s.push_str(
        "# generated as mu = 1.22 (p/0.4)^-0.304 (1 + 0.025 sin(0.9 ln(v/10))) with 1 % noise\n\
         pressure_mpa,velocity_mm_s,mu,mu_std,repetitions\n",
    );
    for r in rows {
        let _ = writeln!(
            s,
            "{:.1},{:.0},{:.4},{:.4},{}",
            r.pressure_mpa, r.velocity_mm_s, r.mu, r.mu_std, r.repetitions
        );
    }
    s
}

/// `wear.csv`.
pub fn wear_csv(rows: &[WearRow]) -> String {
    let mut s = format!(
        "# Quasi-steady wear characteristic on grit-60 sand paper (synthetic).\n\
         # pressure_mpa: mean contact pressure, N/mm^2\n\
         # velocity_mm_s: sliding velocity, mm/s\n\
         # sliding_distance_mm: abrasive distance over which mass_loss_mg was weighed, mm (20 runs x 200 mm)\n\
         # mass_loss_mg: mean mass loss over the repetitions, mg\n\
         # mass_loss_std_mg: standard deviation of the mass loss over the repetitions, mg\n\
         # repetitions: number of conditioned blocks tested, -\n\
         # mu: coefficient of friction measured in the same runs, -\n\
         # temperature_rise_c: mean rise of the rubber temperature during the runs, degC (a covariate)\n\
         # Generated by the linear wear law Eq. (42), Vdot_w = k_w (1 + beta dT) Ddot_s with\n\
         # Ddot_s = mu p A v (Eq. 59). Units: Ddot_s and Vdot_w are for the WHOLE block\n\
         # (A = 30 x 20 mm^2), not per mm of width; k_w = {:.4e} mm^2/N, beta = {} 1/degC,\n\
         # dT = 1.7 + 1.425 (mu p v)^0.35; means carry 2.5 % noise.\n\
         pressure_mpa,velocity_mm_s,sliding_distance_mm,mass_loss_mg,mass_loss_std_mg,repetitions,mu,temperature_rise_c\n",
        K_W_MM2_PER_N, BETA_PER_C
    );
    for r in rows {
        let _ = writeln!(
            s,
            "{:.1},{:.0},{:.0},{:.2},{:.2},{},{:.4},{:.1}",
            r.pressure_mpa,
            r.velocity_mm_s,
            r.sliding_distance_mm,
            r.mass_loss_mg,
            r.mass_loss_std_mg,
            r.repetitions,
            r.mu,
            r.temperature_rise_c
        );
    }
    s
}

/// Cumulative weighed mass loss after each weighing, mg, at the balance
/// resolution of 0.1 mg (Section 2.1): proportional to the run count with
/// 3 % weighing-to-weighing scatter, strictly increasing, the last equal
/// to the truth's weighed mass loss (rounded to 0.1 mg).
pub fn mass_rows(t: &TestSpec, truth: &Truth, track_mm: f64) -> Vec<(u32, f64, f64)> {
    let mut rng = Rng::derive(t.case.seed, 23);
    let total = truth.mass_loss_weighed_mg;
    let mut rows: Vec<(u32, f64, f64)> = Vec::new();
    let mut last = 0.0f64;
    for &k in &t.weigh_after_runs {
        let m = if k == t.runs {
            total
        } else {
            total * k as f64 / t.runs as f64 * (1.0 + 0.03 * rng.normal().clamp(-2.0, 2.0))
        };
        let m = ((m * 10.0).round() / 10.0).max(last + 0.1);
        last = m;
        rows.push((k, k as f64 * track_mm, m));
    }
    rows
}

/// `mass.csv` of a test.
pub fn mass_csv(rows: &[(u32, f64, f64)]) -> String {
    let mut s = String::from(
        "# Weighed cumulative mass loss since before.png (balance resolution 0.1 mg).\n\
         # run: run index after which the block was weighed (1-based)\n\
         # sliding_distance_mm: cumulative abrasive distance, mm\n\
         # mass_loss_mg: cumulative weighed mass loss, mg\n\
         run,sliding_distance_mm,mass_loss_mg\n",
    );
    for (k, d, m) in rows {
        let _ = writeln!(s, "{k},{d:.0},{m:.1}");
    }
    s
}

/// Area between the outlines for a wear scale `d` (shapes only, no render).
fn area_for_depth(case: &CaseSpec, d: f64) -> crate::Result<f64> {
    let s = super::shape::block_shapes(&super::shape::ShapeParams {
        length_mm: case.block_length_mm,
        height_mm: case.block_height_mm,
        wear_depth_mm: d,
        particles: 0,
        seed: case.seed,
    })?;
    Ok(s.before_area - s.after_area)
}

/// The photo case of a test with `wear_depth_mm` solved (secant method on
/// the exact area) so that the truth's weighed mass loss equals
/// [`test_weighed_mass_mg`]: photographed-side area =
/// weighed / (1 + center_excess) / (width x density x 1000).
pub fn test_case(c: &CampaignSpec, t: &TestSpec) -> crate::Result<CaseSpec> {
    let mut case = t.case.clone();
    let weighed = test_weighed_mass_mg(c, t);
    let target = weighed
        / (1.0 + case.center_excess)
        / (case.block_width_mm * case.density_g_per_mm3 * 1000.0);
    let (mut d0, mut d1) = (
        0.5 * target / case.block_length_mm,
        target / case.block_length_mm,
    );
    let mut f0 = area_for_depth(&case, d0)? - target;
    let mut f1 = area_for_depth(&case, d1)? - target;
    for _ in 0..30 {
        if f1.abs() < 1e-10 || (f1 - f0).abs() < 1e-15 {
            break;
        }
        let d2 = (d1 - f1 * (d1 - d0) / (f1 - f0)).clamp(1e-4, 1.0);
        d0 = d1;
        f0 = f1;
        d1 = d2;
        f1 = area_for_depth(&case, d1)? - target;
    }
    case.wear_depth_mm = d1;
    Ok(case)
}
