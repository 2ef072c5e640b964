//! `treadwear bench contour`: photo -> contour accuracy, wall time per stage
//! and peak memory on the generated benchmark cases (`synth::bench_cases()`),
//! for the robust (default) and the literal paper chain, before and after
//! photo of each case.
//!
//! Frames. Before photo: the pipeline's own frame, exactly as `treadwear
//! contour` produces it (Section 2.5.2: px/mm from the two horizontally
//! extreme points of the side walls, read off lines fitted to the walls
//! (`photo::scale_to_mm`), and the known length, x from the leftmost point,
//! y = 0 at the top surface row, detected by the robust chain, given from the
//! truth to the paper chain as the paper's user does); the truth contour is in
//! the same frame (x from its leftmost point, y from the top surface). After
//! photo: the camera moved (rotation, scale), so a pixel-row frame is not the
//! block frame; the pipeline maps it through the photo alignment. To measure
//! the contour alone, the after pixel contour is mapped into the block frame
//! by the true camera transform, then shifted to x from its leftmost point,
//! like the truth.
//!
//! Bottom (contact) part: the points of the measured contour below the
//! mid-height (y < y_min / 2) whose nearest truth segment faces down by more
//! than 45 degrees (outward normal n_y < -0.707). That excludes the side walls
//! and the top, and includes the rounded leading edge as far as it faces the
//! counter surface. RMS and max are over those points' distances to the
//! truth polyline (point-to-segment, i.e. normal distance).

use crate::error::{Error, Result};
use crate::geometry::Contour;
use crate::photo::{contour_from_photo, contour_in_mm, level_contour, ContourParams, Method, Z95};
use crate::synth::transform::{apply, mat_inv};
use crate::synth::{cases, render_pair, CaseSet, Truth};
use std::path::PathBuf;
use std::time::Instant;

/// Arguments of `treadwear bench contour`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Read cases from this folder (sub-folders with before.png, after.png and
    /// truth.json, as `treadwear samples --bench-cases` writes them) instead
    /// of generating the benchmark's cases in memory.
    #[arg(long)]
    pub cases: Option<PathBuf>,
    /// Generated cases: `standard` (the benchmark's cases), `holdout`
    /// (another camera set-up and rendering) or `all`.
    #[arg(long, default_value = "standard")]
    pub set: CaseSet,
}

/// Errors of a contour against the truth, mm.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContourErrors {
    /// RMS normal distance of the bottom points to the truth.
    pub bottom_rms_mm: f64,
    /// Max normal distance of the bottom points to the truth.
    pub bottom_max_mm: f64,
    /// Number of bottom points.
    pub bottom_points: usize,
    /// Area(measured) - area(truth), mm^2.
    pub area_err_mm2: f64,
    /// Truth area, mm^2.
    pub area_mm2: f64,
    /// RMS of the stated standard errors of the bottom points, mm (NaN
    /// without estimates).
    pub stated_rms_mm: f64,
    /// Bottom points with a stated standard error, and how many of them lie
    /// within their 95 % interval (distance <= 1.96 se) of the truth.
    pub with_se: usize,
    pub covered: usize,
}

/// Shift a polyline so that its leftmost point has x = 0.
pub fn from_leftmost(pts: &[[f64; 2]]) -> Vec<[f64; 2]> {
    let x0 = pts.iter().map(|p| p[0]).fold(f64::INFINITY, f64::min);
    pts.iter().map(|p| [p[0] - x0, p[1]]).collect()
}

/// Distance from `p` to segment `a b` and the segment's outward normal y
/// component (for a counter-clockwise polygon the outward normal of a->b is
/// (dy, -dx)/len).
fn seg_dist(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> (f64, f64) {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let l2 = dx * dx + dy * dy;
    let d = crate::polygon::distance_to_segment(p, a, b);
    let ny = if l2 > 0.0 { -dx / l2.sqrt() } else { 0.0 };
    (d, ny)
}

/// Bottom-contour and area errors of `measured` against `truth` (both
/// counter-clockwise, same frame, mm); see the module documentation for the
/// definition of the bottom part.
pub fn contour_errors(measured: &Contour, truth: &Contour) -> ContourErrors {
    contour_errors_se(measured, truth, None)
}

/// [`contour_errors`] with the stated standard error of each measured
/// point, mm (`se_mm[k]` for `measured.points[k]`): also the coverage of
/// the 95 % intervals on the bottom.
pub fn contour_errors_se(
    measured: &Contour,
    truth: &Contour,
    se_mm: Option<&[f64]>,
) -> ContourErrors {
    let se_mm = se_mm.filter(|s| s.len() == measured.points.len());
    let (mut ss_se, mut with_se, mut covered) = (0.0, 0usize, 0usize);
    let t = &truth.points;
    let n = t.len();
    let ymin = t.iter().map(|p| p[1]).fold(f64::INFINITY, f64::min);
    let ymid = 0.5 * ymin;
    // Bucket truth segments by x (0.25 mm bins) for the nearest-segment search.
    let xmin = t.iter().map(|p| p[0]).fold(f64::INFINITY, f64::min) - 1.0;
    let xmax = t.iter().map(|p| p[0]).fold(f64::NEG_INFINITY, f64::max) + 1.0;
    let bin = 0.25;
    let nb = (((xmax - xmin) / bin).ceil() as usize).max(1);
    let mut bins: Vec<Vec<usize>> = vec![Vec::new(); nb];
    for i in 0..n {
        let (a, b) = (t[i], t[(i + 1) % n]);
        let lo = (((a[0].min(b[0]) - xmin) / bin).floor().max(0.0) as usize).min(nb - 1);
        let hi = (((a[0].max(b[0]) - xmin) / bin).floor().max(0.0) as usize).min(nb - 1);
        for bb in bins.iter_mut().take(hi + 1).skip(lo) {
            bb.push(i);
        }
    }
    let (mut ss, mut mx, mut cnt) = (0.0, 0f64, 0usize);
    for (pi, p) in measured.points.iter().enumerate() {
        if p[1] >= ymid {
            continue;
        }
        let k = (((p[0] - xmin) / bin).floor().max(0.0) as usize).min(nb - 1);
        let mut best = (f64::INFINITY, 0.0);
        let mut reach = 2usize;
        loop {
            for bb in bins
                .iter()
                .take((k + reach + 1).min(nb))
                .skip(k.saturating_sub(reach))
            {
                for &i in bb {
                    let r = seg_dist(*p, t[i], t[(i + 1) % n]);
                    if r.0 < best.0 {
                        best = r;
                    }
                }
            }
            if best.0 <= (reach as f64 - 1.0) * bin || reach > nb {
                break;
            }
            reach *= 2;
        }
        if best.1 < -std::f64::consts::FRAC_1_SQRT_2 {
            ss += best.0 * best.0;
            mx = mx.max(best.0);
            cnt += 1;
            if let Some(se) = se_mm.map(|v| v[pi]).filter(|v| v.is_finite()) {
                ss_se += se * se;
                with_se += 1;
                covered += (best.0 <= Z95 * se) as usize;
            }
        }
    }
    ContourErrors {
        bottom_rms_mm: if cnt > 0 {
            (ss / cnt as f64).sqrt()
        } else {
            f64::NAN
        },
        bottom_max_mm: if cnt > 0 { mx } else { f64::NAN },
        bottom_points: cnt,
        area_err_mm2: measured.area() - truth.area(),
        area_mm2: truth.area(),
        stated_rms_mm: if with_se > 0 {
            (ss_se / with_se as f64).sqrt()
        } else {
            f64::NAN
        },
        with_se,
        covered,
    }
}

/// One measured photo.
#[derive(Debug, Clone)]
pub struct PhotoResult {
    /// Errors, or the failure message.
    pub errors: std::result::Result<ContourErrors, String>,
    /// Top surface row error (detected or given - truth), px.
    pub top_err_px: f64,
    /// Wall time per stage, s.
    pub stage_wall_s: Vec<(String, f64)>,
    /// Total wall time, s.
    pub total_s: f64,
    /// CPU time of the calling thread for the whole chain, s (the one-thread
    /// cost; wall time includes waiting for the CPU on a shared machine).
    pub cpu_s: Option<f64>,
}

/// Measure one photo (`which` = 0 before, 1 after) with one method.
pub fn measure_photo(
    img: &image::RgbImage,
    truth: &Truth,
    which: usize,
    method: Method,
) -> PhotoResult {
    let params = ContourParams {
        method,
        top_y_px: match method {
            Method::Paper => Some(truth.top_y_px[which]),
            Method::Robust => None,
        },
        ..ContourParams::default()
    };
    let c0 = crate::pipeline::photos::thread_cpu_s();
    let t0 = Instant::now();
    let out = contour_from_photo(img, &params);
    let total_s = t0.elapsed().as_secs_f64();
    let cpu_s = c0
        .zip(crate::pipeline::photos::thread_cpu_s())
        .map(|(a, b)| b - a);
    let out = match out {
        Ok(o) => o,
        Err(e) => {
            return PhotoResult {
                errors: Err(e.to_string()),
                top_err_px: f64::NAN,
                stage_wall_s: vec![],
                total_s,
                cpu_s,
            }
        }
    };
    let truth_pts = if which == 0 {
        &truth.before_contour_mm
    } else {
        &truth.after_contour_mm
    };
    let truth_c = Contour::new(from_leftmost(truth_pts));
    let measured = if which == 0 {
        let len = truth.length_mm;
        match contour_in_mm(&out, len) {
            Ok(s) => {
                // The scaling may cut small loops (points leave, crossings
                // join): each kept point takes the standard error of the
                // pixel point it was mapped from (bit for bit).
                let lev = level_contour(&out.pixel, out.top_y_px, out.top_col_px, out.top_slope);
                let key = |q: [f64; 2]| (q[0].to_bits(), q[1].to_bits());
                let by_point: std::collections::HashMap<(u64, u64), f64> = lev
                    .points
                    .iter()
                    .zip(&out.edge_se_px)
                    .map(|(p, &se)| {
                        let q = [
                            (p[0] - s.x0_px) / s.px_per_mm,
                            (s.top_y_px - p[1]) / s.px_per_mm,
                        ];
                        (key(q), se)
                    })
                    .collect();
                let se_px: Vec<f64> = s
                    .contour
                    .points
                    .iter()
                    .map(|&q| by_point.get(&key(q)).copied().unwrap_or(f64::NAN))
                    .collect();
                Ok((s.contour, s.px_per_mm, se_px))
            }
            Err(e) => Err(e.to_string()),
        }
    } else {
        match mat_inv(&truth.block_to_after_px) {
            Some(inv) => {
                let mm: Vec<[f64; 2]> = out.pixel.points.iter().map(|&p| apply(&inv, p)).collect();
                let m = &truth.block_to_after_px;
                let ppm = (m[0][0] * m[0][0] + m[1][0] * m[1][0]).sqrt();
                let mut se_px = out.edge_se_px.clone();
                if crate::polygon::signed_area(&mm) < 0.0 {
                    se_px.reverse();
                }
                Ok((Contour::new(from_leftmost(&mm)), ppm, se_px))
            }
            None => Err("singular camera transform".to_string()),
        }
    };
    PhotoResult {
        errors: measured.map(|(m, ppm, se_px)| {
            let se: Vec<f64> = if out.edge_se_px.is_empty() {
                Vec::new()
            } else {
                se_px.iter().map(|v| v / ppm).collect()
            };
            contour_errors_se(&m, &truth_c, (!se.is_empty()).then_some(se.as_slice()))
        }),
        top_err_px: out.top_y_px - truth.top_y_px[which],
        stage_wall_s: out.stage_wall_s,
        total_s,
        cpu_s,
    }
}

/// CPU time of what the chain's figure leaves out, s: decoding the photo
/// from a PNG (encoded here in memory, as `treadwear contour` reads it),
/// and the extra time of the debug images (`--debug-images`: the robust
/// chain with them minus without).
fn side_costs(img: &image::RgbImage) -> (Option<f64>, Option<f64>) {
    let cpu = crate::pipeline::photos::thread_cpu_s;
    let decode = crate::io::png_bytes(img, false).ok().and_then(|bytes| {
        let c0 = cpu();
        let ok = image::load_from_memory_with_format(&bytes, image::ImageFormat::Png)
            .map(|d| d.to_rgb8())
            .is_ok();
        c0.zip(cpu()).filter(|_| ok).map(|(a, b)| b - a)
    });
    let params = |debug_images| ContourParams {
        debug_images,
        ..ContourParams::default()
    };
    let run = |p: &ContourParams| {
        let c0 = cpu();
        let ok = contour_from_photo(img, p).is_ok();
        c0.zip(cpu()).filter(|_| ok).map(|(a, b)| b - a)
    };
    let plain = run(&params(false));
    let with = run(&params(true));
    (decode, with.zip(plain).map(|(a, b)| a - b))
}

fn load_cases(
    dir: &std::path::Path,
) -> Result<Vec<(String, image::RgbImage, image::RgbImage, Truth)>> {
    let mut names: Vec<PathBuf> = std::fs::read_dir(dir)
        .map_err(|e| Error::io(dir, e))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.join("truth.json").exists())
        .collect();
    names.sort();
    if names.is_empty() {
        return Err(Error::stage(
            dir.display().to_string(),
            "no case folders (with before.png, after.png, truth.json) found",
        ));
    }
    let mut out = Vec::new();
    for p in names {
        let tj = p.join("truth.json");
        let truth: Truth = serde_json::from_str(&crate::io::read_text(&tj)?)
            .map_err(|e| Error::config(&tj, e.to_string()))?;
        let before = crate::pipeline::contour::read_photo(&p.join("before.png"))?;
        let after = crate::pipeline::contour::read_photo(&p.join("after.png"))?;
        let name = p
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        out.push((name, before, after, truth));
    }
    Ok(out)
}

fn fmt_stages(s: &[(String, f64)]) -> String {
    s.iter()
        .map(|(k, v)| format!("{k} {:.3}", v))
        .collect::<Vec<_>>()
        .join(", ")
}

/// Run the benchmark.
pub fn run(args: &Args) -> Result<()> {
    println!("# treadwear bench contour: bottom-contour error vs the generator's truth");
    println!("# before: pipeline frame (scale from the walls' extreme points, top detected by robust / given to paper);");
    println!("# after: true camera transform to the block frame. bottom = points below mid-height facing down > 45 deg.");
    println!(
        "{:<18} {:<6} {:<6} {:>5} {:>9} {:>9} {:>10} {:>7} {:>8} {:>8} {:>8} {:>9} {:>7}",
        "case",
        "photo",
        "method",
        "px/mm",
        "rms_mm",
        "max_mm",
        "area_mm2",
        "area_%",
        "top_px",
        "total_s",
        "peakMiB",
        "se_mm",
        "cov95_%"
    );
    let (mut all_with, mut all_cov) = (0usize, 0usize);
    let mut photo_cov = Vec::new();
    let mut robust_rms = Vec::new();
    let mut robust_8mp = Vec::new();
    let mut stage_lines = Vec::new();
    let mut failures = Vec::new();
    let mut each = |name: &str,
                    before: &image::RgbImage,
                    after: &image::RgbImage,
                    truth: &Truth| {
        for (which, img) in [(0usize, before), (1, after)] {
            let photo = if which == 0 { "before" } else { "after" };
            for method in [Method::Robust, Method::Paper] {
                let r = measure_photo(img, truth, which, method);
                let mem = crate::bench::peak_memory_mib().unwrap_or(f64::NAN);
                match &r.errors {
                    Ok(e) => {
                        let cov = 100.0 * e.covered as f64 / e.with_se.max(1) as f64;
                        let (se_s, cov_s) = if e.with_se > 0 {
                            (format!("{:.5}", e.stated_rms_mm), format!("{cov:.1}"))
                        } else {
                            ("-".to_string(), "-".to_string())
                        };
                        println!(
                            "{:<18} {:<6} {:<6} {:>5.0} {:>9.5} {:>9.5} {:>10.4} {:>7.3} {:>8.3} {:>8.3} {:>8.0} {:>9} {:>7}",
                            name,
                            photo,
                            method.name(),
                            truth.px_per_mm,
                            e.bottom_rms_mm,
                            e.bottom_max_mm,
                            e.area_err_mm2,
                            100.0 * e.area_err_mm2 / e.area_mm2,
                            r.top_err_px,
                            r.total_s,
                            mem,
                            se_s,
                            cov_s
                        );
                        if method == Method::Robust {
                            robust_rms.push(e.bottom_rms_mm);
                            all_with += e.with_se;
                            all_cov += e.covered;
                            if e.with_se > 0 {
                                photo_cov.push((format!("{name} {photo}"), cov));
                            }
                        }
                    }
                    Err(msg) => {
                        println!(
                            "{:<18} {:<6} {:<6} {:>5.0} {:>9} {:>9} {:>10} {:>7} {:>8} {:>8.3} {:>8.0}",
                            name,
                            photo,
                            method.name(),
                            truth.px_per_mm,
                            "FAILED",
                            "-",
                            "-",
                            "-",
                            "-",
                            r.total_s,
                            mem
                        );
                        failures.push(format!("{name} {photo} {}: {msg}", method.name()));
                        if method == Method::Robust {
                            robust_rms.push(f64::INFINITY);
                        }
                    }
                }
                let mp = (img.width() as f64 * img.height() as f64) / 1e6;
                if method == Method::Robust && mp > 7.5 {
                    let (decode, debug) = side_costs(img);
                    robust_8mp.push((
                        name.to_string(),
                        photo,
                        mp,
                        r.total_s,
                        r.cpu_s,
                        decode,
                        debug,
                    ));
                }
                stage_lines.push(format!(
                    "{:<18} {:<6} {:<6} {}",
                    name,
                    photo,
                    method.name(),
                    fmt_stages(&r.stage_wall_s)
                ));
            }
        }
    };
    match &args.cases {
        Some(dir) => {
            for (name, b, a, t) in load_cases(dir)? {
                each(&name, &b, &a, &t);
            }
        }
        None => {
            for spec in cases(args.set) {
                let pair = render_pair(&spec)?;
                each(&spec.name, &pair.before, &pair.after, &pair.truth);
            }
        }
    }
    println!();
    println!("# wall time per stage, s (release, one thread)");
    for l in &stage_lines {
        println!("{l}");
    }
    if !failures.is_empty() {
        println!();
        println!("# failures");
        for f in &failures {
            println!("{f}");
        }
    }
    println!();
    let mut sorted = robust_rms.clone();
    sorted.sort_by(|a, b| a.partial_cmp(b).unwrap_or(std::cmp::Ordering::Equal));
    let median = if sorted.is_empty() {
        f64::NAN
    } else if sorted.len() % 2 == 1 {
        sorted[sorted.len() / 2]
    } else {
        0.5 * (sorted[sorted.len() / 2 - 1] + sorted[sorted.len() / 2])
    };
    let worst = sorted.last().copied().unwrap_or(f64::NAN);
    println!(
        "robust: bottom rms over {} photos: median {:.5} mm, worst {:.5} mm (acceptance: every <= 0.02, median <= 0.01)",
        sorted.len(),
        median,
        worst
    );
    if all_with > 0 {
        photo_cov.sort_by(|a, b| a.1.total_cmp(&b.1));
        let within = photo_cov
            .iter()
            .filter(|c| (90.0..=98.0).contains(&c.1))
            .count();
        println!(
            "robust: coverage of the 95 % intervals of the bottom points: {:.1} % of {} points over {} photos; per photo {:.1} % ({}) to {:.1} % ({}), {} of {} photos within 90-98 % (target 90-98 %)",
            100.0 * all_cov as f64 / all_with as f64,
            all_with,
            photo_cov.len(),
            photo_cov[0].1,
            photo_cov[0].0,
            photo_cov[photo_cov.len() - 1].1,
            photo_cov[photo_cov.len() - 1].0,
            within,
            photo_cov.len()
        );
    }
    for (name, photo, mp, s, cpu, decode, debug) in &robust_8mp {
        let f = |c: &Option<f64>| c.map_or("-".to_string(), |c| format!("{c:.3}"));
        println!(
            "robust: {name} {photo} ({mp:.1} MP): whole chain {s:.3} s wall, {} s CPU (acceptance <= 0.1 s per 8.6 MP); not in it: PNG decoding {} s CPU, debug images {} s CPU",
            f(cpu),
            f(decode),
            f(debug)
        );
    }
    if let Some(m) = crate::bench::peak_memory_mib() {
        println!("peak memory: {m:.0} MiB");
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn errors_of_a_shifted_square_bottom() {
        // Truth: 10 x 4 rectangle below y = 0; measured: bottom 0.01 lower.
        let truth = Contour::new(vec![[0.0, 0.0], [0.0, -4.0], [10.0, -4.0], [10.0, 0.0]]);
        let m: Vec<[f64; 2]> = (0..=100)
            .map(|i| [i as f64 * 0.1, -4.01])
            .chain([[10.0, 0.0], [0.0, 0.0]])
            .collect();
        let e = contour_errors(&Contour::new(m), &truth);
        assert!((e.bottom_rms_mm - 0.01).abs() < 1e-9, "{e:?}");
        assert!((e.bottom_max_mm - 0.01).abs() < 1e-9);
        // The two wall corners' neighbours face sideways, the rest down.
        assert!(e.bottom_points >= 99);
        assert!((e.area_err_mm2 - 0.1).abs() < 1e-9);
    }
}
