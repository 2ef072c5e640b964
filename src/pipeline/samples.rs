//! `treadwear samples`: render synthetic cases and write them as test
//! folders (per `docs/formats.md`) with their `truth.json`.

use crate::error::{Error, Result};
use crate::io::OutDir;
use crate::synth::campaign::{self, CampaignSpec};
use crate::synth::{cases, find_case, render_pair, CaseSet, CaseSpec, SynthPair, Truth};
use std::path::Path;
use std::time::Instant;

/// What was written for one case.
#[derive(Debug, Clone)]
pub struct CaseReport {
    /// Folder, relative to the output folder.
    pub folder: String,
    /// Image size [width, height], px.
    pub image_size_px: [u32; 2],
    /// Wall time of `render_pair`, s.
    pub render_s: f64,
    /// CPU time of the process while rendering, s (Linux; None elsewhere):
    /// all threads, so on a shared machine this is the figure to compare.
    pub render_cpu_s: Option<f64>,
    /// The truth.
    pub truth: Truth,
}

/// Test conditions written to `test.toml`.
#[derive(Debug, Clone, Copy)]
pub struct TestConditions {
    /// Mean contact pressure, N/mm^2.
    pub pressure_mpa: f64,
    /// Sliding velocity, mm/s.
    pub velocity_mm_s: f64,
    /// Abrasive passes in the test.
    pub runs: u32,
}

pub use crate::io::png_bytes;

/// `test.toml` of a rendered case, with the comments of `docs/formats.md`.
pub fn test_toml(cond: &TestConditions, truth: &Truth) -> String {
    let t = truth.top_y_px;
    format!(
        "# Validation wear test (synthetic, rendered by `treadwear samples`; the\n\
         # ground truth of the photos is in truth.json next to this file).\n\
         pressure_mpa = {:.2}            # mean contact pressure, N/mm^2 (> 0; grid 0.4..1.6)\n\
         velocity_mm_s = {:.1}          # sliding velocity on the abrasive track, mm/s (> 0; grid 10..3000)\n\
         runs = {}                       # abrasive passes in this test (>= 1)\n\
         \n\
         [photo]                         # optional hints; the program should not need them\n\
         block_length_mm = {:.4}       # measured block length used to scale pixels to mm (> 0)\n\
         # top_y_px = [{:.1}, {:.1}]   # top surface row in before/after (glue hides it)\n",
        cond.pressure_mpa, cond.velocity_mm_s, cond.runs, truth.length_mm, t[0], t[1]
    )
}

/// Files of a generated folder, in memory: text files and photos by
/// relative path (photos are PNG-encoded only when written).
#[derive(Debug, Clone, Default)]
pub struct Files {
    /// (relative path, content) of the text files.
    pub texts: Vec<(String, String)>,
    /// (relative path, image) of the photos.
    pub photos: Vec<(String, image::RgbImage)>,
}

impl Files {
    /// Write everything into `out`; `small_png` selects best PNG compression.
    pub fn write(&self, out: &OutDir, small_png: bool) -> Result<()> {
        for (rel, text) in &self.texts {
            out.write(rel, text)?;
        }
        for (rel, img) in &self.photos {
            out.write(rel, png_bytes(img, small_png)?)?;
        }
        Ok(())
    }
}

/// The files of one rendered pair as a test folder `rel/`: before.png,
/// after.png, test.toml and truth.json.
pub fn test_folder_files(
    files: &mut Files,
    rel: &str,
    pair: &SynthPair,
    cond: &TestConditions,
) -> Result<()> {
    files
        .photos
        .push((format!("{rel}/before.png"), pair.before.clone()));
    files
        .photos
        .push((format!("{rel}/after.png"), pair.after.clone()));
    files
        .texts
        .push((format!("{rel}/test.toml"), test_toml(cond, &pair.truth)));
    // compact JSON: the dense contours would triple in size when pretty-printed
    let json = serde_json::to_string(&pair.truth).map_err(|e| Error::Encode {
        what: "truth.json".into(),
        reason: e.to_string(),
    })?;
    files.texts.push((format!("{rel}/truth.json"), json + "\n"));
    Ok(())
}

/// User + system CPU time of this process, s, from `/proc/self/stat`
/// (fields 14 and 15, in clock ticks of 1/100 s, the USER_HZ of Linux;
/// None elsewhere).
pub fn process_cpu_s() -> Option<f64> {
    let s = std::fs::read_to_string("/proc/self/stat").ok()?;
    // the command name (field 2) is in parentheses and may contain spaces
    let rest = &s[s.rfind(')')? + 1..];
    let f: Vec<&str> = rest.split_whitespace().collect();
    // rest starts at field 3, so utime (14) and stime (15) are at 11 and 12
    let ticks: f64 = f.get(11)?.parse::<f64>().ok()? + f.get(12)?.parse::<f64>().ok()?;
    Some(ticks / 100.0)
}

/// Render one case and time it: (pair, wall s, CPU s).
pub fn render_timed(spec: &CaseSpec) -> Result<(SynthPair, f64, Option<f64>)> {
    let c0 = process_cpu_s();
    let t0 = Instant::now();
    let pair = render_pair(spec)?;
    let wall = t0.elapsed().as_secs_f64();
    let cpu = match (c0, process_cpu_s()) {
        (Some(a), Some(b)) => Some(b - a),
        _ => None,
    };
    Ok((pair, wall, cpu))
}

/// The standard benchmark cases selected by name (all if `names` is
/// empty); see [`select_cases`].
pub fn select_bench_cases(names: &[String]) -> Result<Vec<CaseSpec>> {
    select_cases(names, CaseSet::Standard)
}

/// The cases of `set` (all of them if `names` is empty), or the standard
/// and holdout cases called `names`; an unknown name is an error that lists
/// the known ones.
pub fn select_cases(names: &[String], set: CaseSet) -> Result<Vec<CaseSpec>> {
    if names.is_empty() {
        return Ok(cases(set));
    }
    let all = cases(CaseSet::All);
    names
        .iter()
        .map(|n| {
            find_case(n).ok_or_else(|| Error::Argument {
                name: "--cases".into(),
                value: n.clone(),
                reason: format!(
                    "unknown bench case (known: {})",
                    all.iter()
                        .map(|c| c.name.as_str())
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
            })
        })
        .collect()
}

/// Write each case as a test folder `out/<case>/` (before.png, after.png,
/// test.toml, truth.json). The folder appears only when every case is
/// written.
pub fn write_bench_cases(out: &Path, cases: &[CaseSpec]) -> Result<Vec<CaseReport>> {
    let dir = OutDir::new(out)?;
    let cond = TestConditions {
        pressure_mpa: 1.2,
        velocity_mm_s: 100.0,
        runs: 20,
    };
    let mut reports = Vec::new();
    for spec in cases {
        let (pair, render_s, render_cpu_s) = render_timed(spec)?;
        let mut files = Files::default();
        test_folder_files(&mut files, &spec.name, &pair, &cond)?;
        files.write(&dir, false)?;
        reports.push(CaseReport {
            folder: spec.name.clone(),
            image_size_px: spec.image_size(),
            render_s,
            render_cpu_s,
            truth: pair.truth,
        });
    }
    dir.commit()?;
    Ok(reports)
}

/// The named campaign (only `lab-a` is defined).
pub fn campaign_spec(name: &str, seed: u64, px_per_mm: f64) -> Result<CampaignSpec> {
    if !(px_per_mm.is_finite() && (5.0..=120.0).contains(&px_per_mm)) {
        return Err(Error::Argument {
            name: "--px-per-mm".into(),
            value: px_per_mm.to_string(),
            reason: "must be in 5..120".into(),
        });
    }
    match name {
        "lab-a" => Ok(campaign::lab_a(seed, px_per_mm)),
        other => Err(Error::Argument {
            name: "--campaign".into(),
            value: other.into(),
            reason: "unknown campaign (known: lab-a)".into(),
        }),
    }
}

/// Everything of a campaign folder per `docs/formats.md`, in memory:
/// campaign.toml, material.toml, friction.csv, wear.csv and tests/<name>/
/// with test.toml, mass.csv, before.png, after.png and truth.json.
pub fn campaign_files(c: &CampaignSpec) -> Result<(Files, Vec<CaseReport>)> {
    let mut files = Files::default();
    let mut text = |rel: &str, s: String| files.texts.push((rel.to_string(), s));
    text("campaign.toml", campaign::campaign_toml(c));
    text(
        "material.toml",
        campaign::material_toml(c.block.density_g_per_mm3),
    );
    let friction = campaign::friction_table(c);
    text("friction.csv", campaign::friction_csv(&friction));
    let wear = campaign::wear_table(c, &friction);
    text("wear.csv", campaign::wear_csv(&wear));
    let mut reports = Vec::new();
    for t in &c.tests {
        let case = campaign::test_case(c, t)?;
        let (pair, render_s, render_cpu_s) = render_timed(&case)?;
        let rel = format!("tests/{}", t.name);
        let cond = TestConditions {
            pressure_mpa: t.pressure_mpa,
            velocity_mm_s: t.velocity_mm_s,
            runs: t.runs,
        };
        test_folder_files(&mut files, &rel, &pair, &cond)?;
        let rows = campaign::mass_rows(t, &pair.truth, c.abrasive_track_mm);
        files
            .texts
            .push((format!("{rel}/mass.csv"), campaign::mass_csv(&rows)));
        reports.push(CaseReport {
            folder: rel,
            image_size_px: case.image_size(),
            render_s,
            render_cpu_s,
            truth: pair.truth,
        });
    }
    Ok((files, reports))
}

/// Write a whole campaign folder (see [`campaign_files`]); PNGs use the
/// best compression, so the bundled samples stay small.
pub fn write_campaign(out: &Path, c: &CampaignSpec) -> Result<Vec<CaseReport>> {
    let (files, reports) = campaign_files(c)?;
    let dir = OutDir::new(out)?;
    files.write(&dir, true)?;
    dir.commit()?;
    Ok(reports)
}
