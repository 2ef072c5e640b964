//! The synthetic generator's truth checked against its own rendering.
//!
//! Goal: every number in `truth.json` must describe the pixels that were
//! rendered, since all accuracy figures of the photo stages are measured
//! against it. Each test states its reference and tolerance.

#![allow(clippy::needless_range_loop)] // 3x3 matrices compared entry by entry

use treadwear::synth::shape::{distance_to_polyline, point_in_polygon, polygon_area};
use treadwear::synth::transform::{apply, mat_inv, mat_mul};
use treadwear::synth::{bench_cases, render_pair, CaseSpec, SynthPair};

fn gray(img: &image::RgbImage, c: i64, r: i64) -> f64 {
    let p = img.get_pixel(c as u32, r as u32).0;
    (p[0] as f64 + p[1] as f64 + p[2] as f64) / 3.0
}

/// Bilinear grey value at (column, row).
fn bilinear(img: &image::RgbImage, x: f64, y: f64) -> f64 {
    let (c, r) = (x.floor() as i64, y.floor() as i64);
    let (fx, fy) = (x - c as f64, y - r as f64);
    let g = |dc, dr| gray(img, c + dc, r + dr);
    (1.0 - fy) * ((1.0 - fx) * g(0, 0) + fx * g(1, 0)) + fy * ((1.0 - fx) * g(0, 1) + fx * g(1, 1))
}

fn small_case(name: &str, seed: u64) -> CaseSpec {
    let mut c = CaseSpec::new(name, seed);
    c.px_per_mm = 24.0;
    c
}

/// Mid-level along the outline: at a truth contour vertex of a straight or
/// gently curved part (bottom and sides, away from the glued top whose
/// neighbour is the bright glue), the grey value must be half way between
/// the rubber 3 px inside and the board 3 px outside (exact box-filter
/// coverage of 1/2 on the edge, blurred symmetrically). Tolerance: mean
/// fraction 0.5 +- 0.05, every single vertex 0.5 +- 0.25 (sensor noise of
/// 1.5 levels over a ~70 level step, texture).
fn check_mid_level(
    img: &image::RgbImage,
    px: &[[f64; 2]],
    mm: &[[f64; 2]],
    skip: &[[f64; 3]],
    tol_vertex: f64,
) {
    let n = px.len();
    let mut fr = Vec::new();
    for i in (0..n).step_by(5) {
        if mm[i][1] > -1.0 {
            continue;
        }
        let near_particle = skip
            .iter()
            .any(|p| ((mm[i][0] - p[0]).powi(2) + (mm[i][1] - p[1]).powi(2)).sqrt() < p[2] + 0.4);
        if near_particle {
            continue;
        }
        let a = px[(i + n - 2) % n];
        let b = px[(i + 2) % n];
        let (tx, ty) = (b[0] - a[0], b[1] - a[1]);
        let l = (tx * tx + ty * ty).sqrt();
        // CCW in mm (y up) is clockwise in pixels (rows down): the outward
        // normal of the tangent t in pixel coordinates is (-t_y, t_x)
        let (nx, ny) = (-ty / l, tx / l);
        let p = px[i];
        let g_in = bilinear(img, p[0] - 3.0 * nx, p[1] - 3.0 * ny);
        let g_out = bilinear(img, p[0] + 3.0 * nx, p[1] + 3.0 * ny);
        let g = bilinear(img, p[0], p[1]);
        assert!(g_out - g_in > 25.0, "weak edge at {p:?}: {g_in} {g_out}");
        let f = (g - g_in) / (g_out - g_in);
        assert!(
            (f - 0.5).abs() < tol_vertex,
            "vertex {i} at {p:?}: fraction {f}"
        );
        fr.push(f);
    }
    let mean = fr.iter().sum::<f64>() / fr.len() as f64;
    assert!(
        fr.len() > 200 && (mean - 0.5).abs() < 0.05,
        "mean fraction {mean}"
    );
}

/// Dark inside, bright outside: pixels more than 2 px inside the truth
/// outline are rubber (grey < 60 of 255), pixels more than 2 px outside and
/// within 10 px are board, glue or mount (grey > 70).
fn check_inside_outside(img: &image::RgbImage, px: &[[f64; 2]], skip_px: &[[f64; 3]]) {
    let mut b = [
        f64::INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::NEG_INFINITY,
    ];
    for p in px {
        b[0] = b[0].min(p[0]);
        b[1] = b[1].min(p[1]);
        b[2] = b[2].max(p[0]);
        b[3] = b[3].max(p[1]);
    }
    let (mut n_in, mut n_out) = (0, 0);
    let step = 7;
    let mut r = (b[1] - 10.0) as i64;
    while r < (b[3] + 10.0) as i64 {
        let mut c = (b[0] - 10.0) as i64;
        while c < (b[2] + 10.0) as i64 {
            let q = [c as f64, r as f64];
            let d = distance_to_polyline(q, px);
            let skip = skip_px
                .iter()
                .any(|s| ((q[0] - s[0]).powi(2) + (q[1] - s[1]).powi(2)).sqrt() < s[2] + 4.0);
            if d > 2.0 && d < 10.0 && !skip {
                let g = gray(img, c, r);
                if point_in_polygon(q, px) {
                    assert!(g < 60.0, "inside pixel ({c},{r}) at {d:.1} px is {g}");
                    n_in += 1;
                } else {
                    assert!(g > 70.0, "outside pixel ({c},{r}) at {d:.1} px is {g}");
                    n_out += 1;
                }
            }
            c += step;
        }
        r += step;
    }
    assert!(n_in > 100 && n_out > 100, "{n_in} {n_out}");
}

fn particles_px(pair: &SynthPair) -> Vec<[f64; 3]> {
    let t = &pair.truth;
    t.particles_mm
        .iter()
        .map(|p| {
            let q = t.mm_to_after_px([p[0], p[1]]);
            [q[0], q[1], p[2] * t.px_per_mm * t.spec.after_scale]
        })
        .collect()
}

#[test]
fn truth_contours_lie_on_the_rendered_edges() {
    let mut spec = small_case("edges", 11);
    spec.particles = 4;
    let pair = render_pair(&spec).unwrap();
    let t = &pair.truth;
    check_mid_level(
        &pair.before,
        &t.before_contour_px,
        &t.before_contour_mm,
        &[],
        0.25,
    );
    check_mid_level(
        &pair.after,
        &t.after_contour_px,
        &t.after_contour_mm,
        &t.particles_mm,
        0.25,
    );
    check_inside_outside(&pair.before, &t.before_contour_px, &[]);
    check_inside_outside(&pair.after, &t.after_contour_px, &particles_px(&pair));
    // the particles are dark in the after photo although outside the truth
    let pp = particles_px(&pair);
    assert_eq!(pp.len(), 4);
    let dark = pp
        .iter()
        .filter(|p| {
            let q = [p[0], p[1] + 0.8 * p[2]];
            !point_in_polygon(q, &t.after_contour_px) && bilinear(&pair.after, q[0], q[1]) < 70.0
        })
        .count();
    assert!(
        dark >= 2,
        "stuck particles must show below the worn bottom ({dark})"
    );
}

/// The same with uneven lighting, strong noise, defocus and JPEG: the
/// edge stays where the truth says (the mean fraction is unbiased; single
/// vertices scatter more: +-0.35 for 4-level noise and JPEG ringing).
#[test]
fn truth_holds_under_nuisances() {
    let mut spec = small_case("nuisances", 14);
    spec.vignetting = 0.3;
    spec.gradient = 0.3;
    spec.noise_sigma = 4.0;
    spec.defocus_px = 1.0;
    spec.jpeg_quality = Some(90);
    spec.board_hue_deg = 30.0;
    let pair = render_pair(&spec).unwrap();
    let t = &pair.truth;
    check_mid_level(
        &pair.before,
        &t.before_contour_px,
        &t.before_contour_mm,
        &[],
        0.35,
    );
    check_mid_level(
        &pair.after,
        &t.after_contour_px,
        &t.after_contour_mm,
        &[],
        0.35,
    );
}

#[test]
fn areas_transforms_and_mass_are_consistent() {
    let spec = small_case("consistency", 12);
    let pair = render_pair(&spec).unwrap();
    let t = &pair.truth;
    // exact analytic area vs polygon areas of the written contours:
    // chord error of the dense polylines only (< 1e-3 mm^2 = 0.03 %)
    let poly = polygon_area(&t.before_contour_mm) - polygon_area(&t.after_contour_mm);
    assert!(
        (t.area_between_mm2 - poly).abs() < 1e-3,
        "{} vs {poly}",
        t.area_between_mm2
    );
    assert!(t.area_between_mm2 > 1.0 && t.area_between_mm2 < 6.0);
    // both contours counter-clockwise in the block frame
    assert!(polygon_area(&t.before_contour_mm) > 0.0 && polygon_area(&t.after_contour_mm) > 0.0);
    let m = t.area_between_mm2 * t.width_mm * t.density_g_per_mm3 * 1000.0;
    assert!((t.mass_loss_mg - m).abs() < 1e-9);
    assert!((t.mass_loss_weighed_mg - m * (1.0 + spec.center_excess)).abs() < 1e-9);
    // frame: leftmost point at x = 0, extent = length_mm, top at y = 0
    let xs: Vec<f64> = t.before_contour_mm.iter().map(|p| p[0]).collect();
    let xmin = xs.iter().cloned().fold(f64::INFINITY, f64::min);
    let xmax = xs.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
    assert!(xmin.abs() < 1e-6 && (xmax - xmin - t.length_mm).abs() < 1e-6);
    assert!((t.length_mm - 30.0).abs() < 1e-5);
    let ymax = t
        .before_contour_mm
        .iter()
        .map(|p| p[1])
        .fold(f64::MIN, f64::max);
    assert!(ymax.abs() < 1e-9);
    // block_to_*_px maps the mm contours onto the px contours (1e-5 px =
    // the rounding of the written values)
    for (mm, px, m) in [
        (
            &t.before_contour_mm,
            &t.before_contour_px,
            &t.block_to_before_px,
        ),
        (
            &t.after_contour_mm,
            &t.after_contour_px,
            &t.block_to_after_px,
        ),
    ] {
        assert_eq!(mm.len(), px.len());
        for (a, b) in mm.iter().zip(px.iter()) {
            let q = apply(m, *a);
            assert!((q[0] - b[0]).abs() < 1e-5 && (q[1] - b[1]).abs() < 1e-5);
        }
    }
    // before_to_after = block_to_after * inverse(block_to_before)
    let composed = mat_mul(
        &t.block_to_after_px,
        &mat_inv(&t.block_to_before_px).unwrap(),
    );
    for i in 0..3 {
        for j in 0..3 {
            assert!((composed[i][j] - t.before_to_after[i][j]).abs() < 1e-9);
        }
    }
    // the camera change is the requested similarity: scale and angle
    let b = t.before_to_after;
    let scale = (b[0][0].powi(2) + b[1][0].powi(2)).sqrt();
    let angle = b[1][0].atan2(b[0][0]).to_degrees();
    assert!((scale - spec.after_scale).abs() < 1e-12);
    assert!((angle - spec.after_rotation_deg).abs() < 1e-9);
    // resolution and top row
    let s = t.block_to_before_px;
    assert!((s[0][0] - spec.px_per_mm).abs() < 1e-12 && s[0][1] == 0.0);
    let top = apply(&t.block_to_after_px, [0.5 * t.length_mm, 0.0]);
    assert!((t.top_y_px[1] - top[1]).abs() < 1e-9);
    assert!((t.top_y_px[0] - apply(&s, [15.0, 0.0])[1]).abs() < 1e-9);
    // truth.json round trip (serde_json's default float parser may differ
    // in the last bit, hence 1e-12 relative)
    let json = serde_json::to_string(t).unwrap();
    let back: treadwear::synth::Truth = serde_json::from_str(&json).unwrap();
    assert!(back.spec == t.spec && back.image_size_px == t.image_size_px);
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * a.abs().max(1.0);
    assert!(close(back.area_between_mm2, t.area_between_mm2));
    for (a, b) in back.after_contour_px.iter().zip(&t.after_contour_px) {
        assert!(close(a[0], b[0]) && close(a[1], b[1]));
    }
    for i in 0..3 {
        for j in 0..3 {
            assert!(close(back.before_to_after[i][j], t.before_to_after[i][j]));
        }
    }
}

/// The board is the same scene in both photos: a before pixel away from the
/// block, mapped by `before_to_after`, has the same grey value in the after
/// photo (bilinear interpolation). Reference: the truth transform.
/// Tolerance: median absolute difference < 4 levels (two noise samples of
/// sigma 1.5 plus resampling of a textured board), while a transform off by
/// 2 px gives a much larger difference (checked too).
#[test]
fn the_board_is_one_scene_seen_through_two_cameras() {
    let spec = small_case("cameras", 13);
    let pair = render_pair(&spec).unwrap();
    let t = &pair.truth;
    let [w, h] = t.image_size_px;
    let mut rng = treadwear::rng::Rng::new(5);
    let mut diffs = Vec::new();
    let mut diffs_off = Vec::new();
    while diffs.len() < 3000 {
        let c = rng.range(40.0, w as f64 - 40.0).round();
        let r = rng.range(40.0, h as f64 - 40.0).round();
        let mm = apply(&mat_inv(&t.block_to_before_px).unwrap(), [c, r]);
        if mm[0] > -2.0
            && mm[0] < t.length_mm + 2.0
            && mm[1] > -spec.block_height_mm - 2.0
            && mm[1] < 1.0
        {
            continue; // the block changed between the photos
        }
        let q = apply(&t.before_to_after, [c, r]);
        if q[0] < 1.0 || q[1] < 1.0 || q[0] > w as f64 - 3.0 || q[1] > h as f64 - 3.0 {
            continue;
        }
        let g0 = gray(&pair.before, c as i64, r as i64);
        diffs.push((bilinear(&pair.after, q[0], q[1]) - g0).abs());
        diffs_off.push((bilinear(&pair.after, q[0] + 2.0, q[1]) - g0).abs());
    }
    let median = |v: &mut Vec<f64>| {
        v.sort_by(|a, b| a.partial_cmp(b).unwrap());
        v[v.len() / 2]
    };
    let m = median(&mut diffs);
    let m_off = median(&mut diffs_off);
    assert!(m < 4.0, "median |after(T p) - before(p)| = {m}");
    assert!(
        m_off > 1.5 * m,
        "a 2 px error must be visible: {m_off} vs {m}"
    );
}

#[test]
fn rendering_is_deterministic_per_seed() {
    let mut spec = CaseSpec::new("det", 21);
    spec.px_per_mm = 12.0;
    spec.particles = 2;
    spec.jpeg_quality = Some(85);
    spec.shadow = true;
    let a = render_pair(&spec).unwrap();
    let b = render_pair(&spec).unwrap();
    assert!(a.before == b.before && a.after == b.after);
    assert!(a.truth == b.truth);
    spec.seed = 22;
    let c = render_pair(&spec).unwrap();
    assert!(a.before != c.before && a.after != c.after);
    assert!(a.truth.before_contour_mm != c.truth.before_contour_mm);
}

#[test]
fn bench_cases_cover_the_nuisances_and_camera_changes() {
    let cases = bench_cases();
    assert!(cases.len() >= 9);
    let mut names: Vec<&str> = cases.iter().map(|c| c.name.as_str()).collect();
    names.sort();
    names.dedup();
    assert_eq!(names.len(), cases.len(), "case names must be unique");
    for c in &cases {
        c.validate().unwrap();
        let s = c.after_shift_px;
        assert!((s[0].powi(2) + s[1].powi(2)).sqrt() >= 10.0, "{}", c.name);
        assert!(c.after_rotation_deg.abs() > 0.1 && c.after_rotation_deg.abs() <= 1.5);
        assert!((0.98..=1.02).contains(&c.after_scale) && c.after_scale != 1.0);
    }
    let any = |f: &dyn Fn(&CaseSpec) -> bool| cases.iter().any(f);
    assert!(any(&|c| c.vignetting > 0.0 && c.gradient > 0.0));
    assert!(any(&|c| c.defocus_px >= 1.0 && c.noise_sigma >= 4.0));
    assert!(any(&|c| c.jpeg_quality == Some(85)));
    assert!(any(&|c| c.particles > 0));
    assert!(any(&|c| c.shadow));
    assert!(any(&|c| c.board_hue_deg.abs() >= 20.0));
    assert!(any(&|c| c.px_per_mm == 20.0));
    let hi = cases.iter().find(|c| c.px_per_mm == 60.0).unwrap();
    let [w, h] = hi.image_size();
    assert!(
        (w as f64 * h as f64) > 7.5e6,
        "high-resolution case is ~8 MP"
    );
}

#[test]
fn bad_specs_are_rejected_with_the_field_name() {
    let mut s = CaseSpec::new("bad", 1);
    s.px_per_mm = -3.0;
    let e = render_pair(&s).unwrap_err().to_string();
    assert!(e.contains("px_per_mm") && e.contains("-3"), "{e}");
    let mut s = CaseSpec::new("small", 1);
    s.image_size_px = Some([300, 200]);
    let e = render_pair(&s).unwrap_err().to_string();
    assert!(e.contains("does not fit"), "{e}");
}
