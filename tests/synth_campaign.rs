//! The generated campaign against docs/formats.md and the paper's ranges, and
//! the committed `samples/lab-a` against a fresh regeneration.

use std::path::{Path, PathBuf};
use treadwear::io::{read_csv, read_toml};
use treadwear::pipeline::samples::{campaign_files, campaign_spec, write_campaign};
use treadwear::synth::campaign::{LAB_A_PX_PER_MM, LAB_A_SEED};
use treadwear::synth::Truth;

fn tmp(name: &str) -> PathBuf {
    std::env::temp_dir().join(format!("tw-synth-{name}-{}", std::process::id()))
}

fn table(v: &toml::Value, key: &str) -> toml::Value {
    v.get(key)
        .unwrap_or_else(|| panic!("missing [{key}]"))
        .clone()
}

fn num(v: &toml::Value, key: &str) -> f64 {
    match v.get(key) {
        Some(toml::Value::Float(f)) => *f,
        Some(toml::Value::Integer(i)) => *i as f64,
        other => panic!("key {key}: {other:?}"),
    }
}

#[test]
fn campaign_files_follow_formats_and_the_paper_ranges() {
    let dir = tmp("campaign");
    let c = campaign_spec("lab-a", 7, 10.0).unwrap();
    write_campaign(&dir, &c).unwrap();
    // campaign.toml: required keys with the rig of Section 2.1
    let camp: toml::Value = read_toml(&dir.join("campaign.toml")).unwrap();
    let block = table(&camp, "block");
    assert_eq!(num(&block, "length_mm"), 30.0);
    assert_eq!(num(&block, "width_mm"), 20.0);
    assert_eq!(num(&block, "height_mm"), 11.245);
    assert_eq!(num(&block, "density_g_per_mm3"), 1.12e-3);
    let rig = table(&camp, "rig");
    assert_eq!(num(&rig, "abrasive_track_mm"), 200.0);
    assert_eq!(num(&rig, "acceleration_mm_s2"), 49050.0);
    assert_eq!(num(&rig, "mu_aluminium"), 0.35);
    assert_eq!(num(&rig, "aluminium_track_mm"), 100.0);
    let mat_file = table(&camp, "material")["file"]
        .as_str()
        .unwrap()
        .to_string();
    // material.toml equals the paper's Tables 1 and 2 (parameters.toml)
    let mat: toml::Value = read_toml(&dir.join(mat_file)).unwrap();
    let yeoh = table(&mat, "yeoh");
    assert_eq!(
        [
            num(&yeoh, "c10"),
            num(&yeoh, "c20"),
            num(&yeoh, "c30"),
            num(&yeoh, "poisson")
        ],
        [0.57935, -0.04953, 0.02483, 0.49]
    );
    let mx = table(&mat, "maxwell");
    let gamma = mx["gamma"].as_array().unwrap();
    let tau = mx["tau_s"].as_array().unwrap();
    assert_eq!((gamma.len(), tau.len()), (15, 15));
    let g: Vec<f64> = gamma.iter().map(|x| x.as_float().unwrap()).collect();
    let t: Vec<f64> = tau.iter().map(|x| x.as_float().unwrap()).collect();
    // Table 2: first, a middle and the last branch
    assert_eq!([g[0], g[7], g[14]], [0.02301, 0.02132, 0.55373]);
    assert_eq!([t[0], t[7], t[14]], [8.01352e2, 5.84217e-3, 3.73187e-8]);
    assert!(t.windows(2).all(|x| x[1] < x[0]));
    assert!(
        (1.0 - g.iter().sum::<f64>() - 0.02365).abs() < 1e-9,
        "gamma_inf"
    );
    assert_eq!(num(&mat, "density_g_per_mm3"), 1.12e-3);
    // friction.csv: the 20 conditions, mu in 0.7..1.3 decreasing with pressure
    let f = read_csv(&dir.join("friction.csv")).unwrap();
    for col in [
        "pressure_mpa",
        "velocity_mm_s",
        "mu",
        "mu_std",
        "repetitions",
    ] {
        f.column(col).unwrap();
    }
    let (p, v, mu) = (
        f.f64_column("pressure_mpa").unwrap(),
        f.f64_column("velocity_mm_s").unwrap(),
        f.f64_column("mu").unwrap(),
    );
    assert_eq!(p.len(), 20);
    let mut grid: Vec<(f64, f64)> = p.iter().cloned().zip(v.iter().cloned()).collect();
    grid.sort_by(|a, b| a.partial_cmp(b).unwrap());
    grid.dedup();
    assert_eq!(grid.len(), 20, "all (p, v) of the 4 x 5 grid, once each");
    assert!(mu.iter().all(|m| (0.7..=1.3).contains(m)), "{mu:?}");
    let at =
        |vals: &[f64], pp: f64, vv: f64| vals[(0..20).find(|&i| p[i] == pp && v[i] == vv).unwrap()];
    for vv in [10.0, 50.0, 100.0, 1000.0, 3000.0] {
        assert!(at(&mu, 0.4, vv) > at(&mu, 0.8, vv) && at(&mu, 1.2, vv) > at(&mu, 1.6, vv));
    }
    for pp in [0.4, 0.8, 1.2, 1.6] {
        assert!(
            (at(&mu, pp, 10.0) - at(&mu, pp, 3000.0)).abs() < 0.08,
            "flat with speed"
        );
    }
    // wear.csv: FORMATS columns plus the covariate; rates 0.01..0.05 mg/mm
    let w = read_csv(&dir.join("wear.csv")).unwrap();
    for col in [
        "pressure_mpa",
        "velocity_mm_s",
        "sliding_distance_mm",
        "mass_loss_mg",
        "mass_loss_std_mg",
        "repetitions",
        "mu",
        "temperature_rise_c",
    ] {
        w.column(col).unwrap();
    }
    assert_eq!(w.f64_column("pressure_mpa").unwrap(), p);
    assert_eq!(w.f64_column("velocity_mm_s").unwrap(), v);
    let s = w.f64_column("sliding_distance_mm").unwrap();
    let m = w.f64_column("mass_loss_mg").unwrap();
    let rate: Vec<f64> = m.iter().zip(&s).map(|(m, s)| m / s).collect();
    assert!(rate.iter().all(|r| (0.01..=0.05).contains(r)), "{rate:?}");
    for vv in [10.0, 50.0, 100.0, 1000.0, 3000.0] {
        let r: Vec<f64> = [0.4, 0.8, 1.2, 1.6]
            .iter()
            .map(|&pp| at(&rate, pp, vv))
            .collect();
        assert!(
            r.windows(2).all(|x| x[1] > x[0]),
            "increasing with pressure {r:?}"
        );
    }
    for pp in [0.4, 0.8, 1.2, 1.6] {
        assert!(
            at(&rate, pp, 3000.0) > 1.15 * at(&rate, pp, 10.0),
            "increasing with speed"
        );
    }
    let dt = w.f64_column("temperature_rise_c").unwrap();
    let mean = dt.iter().sum::<f64>() / 20.0;
    assert!((mean - 12.2).abs() < 1.5, "mean temperature rise {mean}");
    assert!((at(&dt, 1.6, 3000.0) - 27.1).abs() < 2.5);
    assert!(dt.iter().all(|&d| d <= at(&dt, 1.6, 3000.0) + 1e-9));
    // tests/<name>/: test.toml, mass.csv consistent with truth.json
    for name in ["p1.2-v100", "p0.8-v10"] {
        let t = dir.join("tests").join(name);
        for f in [
            "before.png",
            "after.png",
            "truth.json",
            "test.toml",
            "mass.csv",
        ] {
            assert!(t.join(f).is_file(), "{name}/{f}");
        }
        let truth: Truth =
            serde_json::from_str(&std::fs::read_to_string(t.join("truth.json")).unwrap()).unwrap();
        let tt: toml::Value = read_toml(&t.join("test.toml")).unwrap();
        let runs = num(&tt, "runs");
        assert_eq!(runs, 20.0);
        let photo = table(&tt, "photo");
        assert!((num(&photo, "block_length_mm") - truth.length_mm).abs() < 1e-4);
        let mc = read_csv(&t.join("mass.csv")).unwrap();
        let run = mc.f64_column("run").unwrap();
        let dist = mc.f64_column("sliding_distance_mm").unwrap();
        let ml = mc.f64_column("mass_loss_mg").unwrap();
        assert_eq!(*run.last().unwrap(), runs);
        assert!(ml.windows(2).all(|x| x[1] > x[0]), "cumulative");
        for (r, d) in run.iter().zip(&dist) {
            assert_eq!(*d, r * 200.0);
        }
        // the last weighing is the truth's weighed mass loss at 0.1 mg resolution
        assert!((ml.last().unwrap() - truth.mass_loss_weighed_mg).abs() <= 0.05 + 1e-9);
        for x in &ml {
            assert!(((x * 10.0).round() - x * 10.0).abs() < 1e-9);
        }
        // earlier rows follow the run count (3 % scatter, 2 sigma, + rounding)
        for (r, x) in run.iter().zip(&ml) {
            let expect = truth.mass_loss_weighed_mg * r / runs;
            assert!(
                (x - expect).abs() <= 0.065 * expect + 0.1,
                "run {r}: {x} vs {expect}"
            );
        }
        // weighed = photo side x (1 + center_excess), and the wear law's rate
        assert!(truth.center_excess > 0.0);
        let ratio = truth.mass_loss_weighed_mg / truth.mass_loss_mg;
        assert!((ratio - 1.0 - truth.center_excess).abs() < 1e-12);
        let wear_rate = truth.mass_loss_weighed_mg / (runs * 200.0);
        assert!((0.01..=0.05).contains(&wear_rate), "{name}: {wear_rate}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Regenerating `samples/lab-a` with the default seed reproduces the
/// committed files: text files byte for byte, photos pixel for pixel.
#[test]
fn committed_samples_regenerate_exactly() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("samples/lab-a");
    let c = campaign_spec("lab-a", LAB_A_SEED, LAB_A_PX_PER_MM).unwrap();
    let (files, _) = campaign_files(&c).unwrap();
    assert!(files.texts.len() >= 4 + 2 * 3);
    for (rel, text) in &files.texts {
        let committed = std::fs::read_to_string(root.join(rel))
            .unwrap_or_else(|e| panic!("samples/lab-a/{rel}: {e}"));
        assert!(
            committed == *text,
            "samples/lab-a/{rel} differs from a regeneration"
        );
    }
    for (rel, img) in &files.photos {
        let committed = image::open(root.join(rel)).unwrap().to_rgb8();
        assert!(committed == *img, "samples/lab-a/{rel}: pixels differ");
    }
}
