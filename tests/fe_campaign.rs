//! The campaign reader (`config::Campaign`, docs/formats.md): a campaign written in
//! a temporary folder, the bundled samples/lab-a, and errors naming file, line, key.

use std::path::{Path, PathBuf};
use treadwear::config::Campaign;

fn write(dir: &Path, name: &str, text: &str) {
    std::fs::create_dir_all(dir.join(name).parent().unwrap()).unwrap();
    std::fs::write(dir.join(name), text).unwrap();
}

fn campaign_dir(tag: &str, friction: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("tw-campaign-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    write(&d, "campaign.toml", "[block]\nlength_mm = 30.0\nwidth_mm = 20.0\nheight_mm = 11.245\ndensity_g_per_mm3 = 1.12e-3\n[rig]\nabrasive_track_mm = 200.0\nacceleration_mm_s2 = 49050.0\nmu_aluminium = 0.35\n[material.yeoh]\nc10 = 0.57935\nc20 = -0.04953\nc30 = 0.02483\npoisson = 0.49\n");
    write(&d, "friction.csv", friction);
    write(&d, "wear.csv", "pressure_mpa,velocity_mm_s,sliding_distance_mm,mass_loss_mg,temp_rise_c\n0.4,10,200,2.0,5.5\n1.2,100,200,6.0,12.0\n");
    std::fs::create_dir_all(d.join("tests/t1")).unwrap();
    d
}

const GRID: &str = "# grid\npressure_mpa,velocity_mm_s,mu,humidity\n0.4,10,1.2,40\n0.4,100,1.0,41\n1.2,10,1.0,42\n1.2,100,0.8,43\n";

/// Interpolation is bilinear in p and ln v: at the grid nodes it returns the
/// table, at (0.8, √1000 ≈ 31.62) (the centre in p and ln v) the mean of the four
/// corners, 1.0; outside it clamps with a note. Extra columns are kept.
#[test]
fn campaign_reader_interpolates_friction_in_p_and_log_v_and_keeps_covariates() {
    let d = campaign_dir("ok", GRID);
    let c = Campaign::read(&d).unwrap();
    assert_eq!(c.block.length_mm, 30.0);
    assert_eq!(c.rig.aluminium_track_mm, 100.0);
    assert!(c.material.maxwell.is_none());
    assert_eq!(c.friction.extra_columns, vec!["humidity"]);
    assert_eq!(c.friction.rows[3].extra, vec![43.0]);
    assert_eq!(c.wear.extra_columns, vec!["temp_rise_c"]);
    assert_eq!(c.tests, vec!["t1"]);
    assert_eq!(c.friction.mu_sp(1.2, 100.0).unwrap().mu, 0.8);
    let m = c.friction.mu_sp(0.8, 1000f64.sqrt()).unwrap();
    assert!((m.mu - 1.0).abs() < 1e-12 && m.note.is_none());
    let out = c.friction.mu_sp(2.0, 5.0).unwrap();
    assert_eq!(out.mu, 1.0);
    assert!(out.note.unwrap().contains("clamped"));
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn campaign_reader_errors_name_file_line_and_key() {
    let d = campaign_dir(
        "bad",
        "pressure_mpa,velocity_mm_s,mu\n0.4,10,1.2\n0.4,ten,1.0\n",
    );
    let e = Campaign::read(&d).unwrap_err().to_string();
    assert!(
        e.contains("friction.csv:3") && e.contains("velocity_mm_s"),
        "{e}"
    );
    write(&d, "friction.csv", GRID);
    write(&d, "campaign.toml", "[block]\nlength_mm = -3\n");
    let e = Campaign::read(&d).unwrap_err().to_string();
    assert!(
        e.contains("campaign.toml") && e.contains("block.length_mm"),
        "{e}"
    );
    let _ = std::fs::remove_dir_all(&d);
}

/// The bundled sample campaign reads and covers the paper's 20 conditions.
#[test]
fn bundled_lab_a_campaign_reads_with_the_full_grid() {
    let c = Campaign::read(Path::new("samples/lab-a")).unwrap();
    for &p in &[0.4, 0.8, 1.2, 1.6] {
        for &v in &[10.0, 50.0, 100.0, 1000.0, 3000.0] {
            let m = c.friction.mu_sp(p, v).unwrap();
            assert!(
                m.note.is_none() && (0.5..1.5).contains(&m.mu),
                "p {p} v {v}: {m:?}"
            );
        }
    }
    assert!(c.material.maxwell.is_some());
}
