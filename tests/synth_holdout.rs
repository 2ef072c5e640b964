//! The holdout imaging chain (`synth::imaging`) checked against its own
//! truth, as `synth_truth.rs` checks the standard renderer: the edges of a
//! rendered, demosaiced, distorted block lie on the px truth, its area is
//! the truth's, the sensor and optics pieces do what their docs say, and
//! with every option off the chain is the standard renderer.

use treadwear::synth::imaging::ShadowLook;
use treadwear::synth::optics::{apply_psf, Psf, Tone};
use treadwear::synth::sensor::{demosaic_bilinear, mosaic_rggb};
use treadwear::synth::shape::{point_in_polygon, polygon_area};
use treadwear::synth::transform::apply;
use treadwear::synth::{
    bench_cases, cases, find_case, holdout_cases, render_pair, CaseSet, CaseSpec, Imaging,
};

/// Linear-light luminance (mean of the decoded channels) of every pixel.
fn linear_luma(img: &image::RgbImage, tone: Tone) -> Vec<f64> {
    let lut: Vec<f64> = (0..256).map(|v| tone.decode(v as f64 / 255.0)).collect();
    img.pixels()
        .map(|p| (lut[p.0[0] as usize] + lut[p.0[1] as usize] + lut[p.0[2] as usize]) / 3.0)
        .collect()
}

fn bilinear(l: &[f64], w: usize, x: f64, y: f64) -> f64 {
    let (c, r) = (x.floor() as usize, y.floor() as usize);
    let (fx, fy) = (x - c as f64, y - r as f64);
    let g = |dc: usize, dr: usize| l[(r + dr) * w + c + dc];
    (1.0 - fy) * ((1.0 - fx) * g(0, 0) + fx * g(1, 0)) + fy * ((1.0 - fx) * g(0, 1) + fx * g(1, 1))
}

/// A small holdout-style case (16 px/mm, 960 x 640 px): sRGB Bayer camera
/// with a Gaussian PSF, strong barrel distortion (k1 = -0.03, so that the
/// distorted and the pinhole outline are 0.2-2 px apart on the block),
/// camera roll and an off-centre block.
fn small_holdout(name: &str, seed: u64) -> CaseSpec {
    let mut c = CaseSpec::new(name, seed);
    c.px_per_mm = 16.0;
    c.noise_sigma = 0.0;
    c.defocus_px = 0.0;
    c.imaging = Some(Imaging {
        psf: Some(Psf::Gaussian { sigma_px: 0.9 }),
        distortion_k1: -0.03,
        tone: Tone::Srgb,
        bayer: true,
        full_well_e: 20000.0,
        read_noise_e: 4.0,
        roll_deg: 2.0,
        offset_px: [-25.0, 12.0],
        board_rgb: Some([0.42, 0.42, 0.41]),
        ..Imaging::default()
    });
    c
}

/// Edge fractions in linear light at every 5th truth vertex below the glued
/// top: (g - g_in) / (g_out - g_in) with g_in / g_out 4 px inside / outside
/// along the normal of the polyline `px`.
fn edge_fractions(lum: &[f64], w: usize, px: &[[f64; 2]], mm: &[[f64; 2]]) -> Vec<f64> {
    let n = px.len();
    let mut out = Vec::new();
    for i in (0..n).step_by(5) {
        if mm[i][1] > -1.0 {
            continue;
        }
        let a = px[(i + n - 2) % n];
        let b = px[(i + 2) % n];
        let (tx, ty) = (b[0] - a[0], b[1] - a[1]);
        let l = (tx * tx + ty * ty).sqrt();
        // CCW in mm is clockwise in px (rows down): outward normal (-t_y, t_x)
        let (nx, ny) = (-ty / l, tx / l);
        let p = px[i];
        let g_in = bilinear(lum, w, p[0] - 4.0 * nx, p[1] - 4.0 * ny);
        let g_out = bilinear(lum, w, p[0] + 4.0 * nx, p[1] + 4.0 * ny);
        let g = bilinear(lum, w, p[0], p[1]);
        out.push((g - g_in) / (g_out - g_in));
    }
    out
}

/// Reference: the px truth, i.e. the outline mapped through the pinhole
/// camera and the lens distortion. In linear light the PSF and the
/// demosaicing are linear and symmetric, so the edge sits at fraction 1/2.
/// Tolerance: mean fraction 0.5 +- 0.01 (shot noise, board texture and the
/// demosaic's colour fringes average out over > 500 vertices; measured
/// 0.0007-0.002), every vertex within 0.5 +- 0.15 (measured <= 0.08). The
/// pinhole outline without the distortion must be clearly off (mean
/// |f - 1/2| at least 5 times larger; measured 10x), so the test can tell
/// the two apart.
#[test]
fn holdout_edges_lie_on_the_distorted_truth() {
    let spec = small_holdout("hx-edges", 31);
    let pair = render_pair(&spec).unwrap();
    let t = &pair.truth;
    let lens = t.lens.expect("the case has distortion");
    assert!((lens.k1 + 0.03).abs() < 1e-15);
    let w = t.image_size_px[0] as usize;
    for (img, px, mm, m) in [
        (
            &pair.before,
            &t.before_contour_px,
            &t.before_contour_mm,
            &t.block_to_before_px,
        ),
        (
            &pair.after,
            &t.after_contour_px,
            &t.after_contour_mm,
            &t.block_to_after_px,
        ),
    ] {
        let lum = linear_luma(img, Tone::Srgb);
        let f = edge_fractions(&lum, w, px, mm);
        let mean = f.iter().sum::<f64>() / f.len() as f64;
        let dev = f.iter().map(|v| (v - 0.5).abs()).sum::<f64>() / f.len() as f64;
        assert!(f.len() > 500, "{}", f.len());
        assert!((mean - 0.5).abs() < 0.01, "mean fraction {mean}");
        for v in &f {
            assert!((v - 0.5).abs() < 0.15, "fraction {v}");
        }
        // px truth = distort(pinhole): check, and the pinhole outline is off
        let pinhole: Vec<[f64; 2]> = mm.iter().map(|&p| apply(m, p)).collect();
        for (q, p) in pinhole.iter().zip(px.iter()).step_by(50) {
            let d = lens.distort(*q);
            assert!((d[0] - p[0]).abs() < 1e-5 && (d[1] - p[1]).abs() < 1e-5);
        }
        let fp = edge_fractions(&lum, w, &pinhole, mm);
        let dev_p = fp.iter().map(|v| (v - 0.5).abs()).sum::<f64>() / fp.len() as f64;
        assert!(dev_p > 5.0 * dev, "pinhole {dev_p} vs distorted {dev}");
    }
    // the camera rolled: the top surface is not a pixel row
    let [tl, tr] = [
        t.mm_to_before_px([0.5, 0.0]),
        t.mm_to_before_px([t.length_mm - 0.5, 0.0]),
    ];
    let tilt = (tr[1] - tl[1]).atan2(tr[0] - tl[0]).to_degrees();
    assert!((tilt - 2.0).abs() < 0.1, "{tilt}");
}

/// The board is one scene seen through two cameras with the same lens: a
/// before pixel away from the block, mapped by the exact correspondence
/// `Truth::before_px_to_after_px` (undistort, camera change, distort), has
/// the same linear-light value in the after photo. Tolerance: median
/// absolute difference < 0.004 (about 2 sensor-noise sigma of two samples
/// on the board; measured 0.0014); the correspondence 2 px off must be
/// clearly worse (> 1.5 x, measured 2.9 x), as in `synth_truth.rs`, and so
/// must `before_to_after` alone, which ignores the lens (> 1.3 x, measured
/// 1.8 x at k1 = -0.03).
#[test]
fn the_holdout_board_is_one_scene_through_two_cameras() {
    let spec = small_holdout("hx-cameras", 33);
    let pair = render_pair(&spec).unwrap();
    let t = &pair.truth;
    let [w, h] = t.image_size_px.map(|v| v as usize);
    let (lb, la) = (
        linear_luma(&pair.before, Tone::Srgb),
        linear_luma(&pair.after, Tone::Srgb),
    );
    let inv = treadwear::synth::transform::mat_inv(&t.block_to_before_px).unwrap();
    let lens = t.lens.unwrap();
    let mut rng = treadwear::rng::Rng::new(5);
    let (mut diffs, mut diffs_off, mut diffs_s) = (Vec::new(), Vec::new(), Vec::new());
    while diffs.len() < 3000 {
        let c = rng.range(30.0, w as f64 - 30.0).round();
        let r = rng.range(30.0, h as f64 - 30.0).round();
        let mm = apply(&inv, lens.undistort([c, r]));
        if mm[0] > -2.0 && mm[0] < t.length_mm + 2.0 && mm[1] > -spec.block_height_mm - 2.0 {
            continue; // the block and the mount above it
        }
        let q = t.before_px_to_after_px([c, r]);
        if q[0] < 1.0 || q[1] < 1.0 || q[0] > w as f64 - 4.0 || q[1] > h as f64 - 4.0 {
            continue;
        }
        let g0 = lb[r as usize * w + c as usize];
        diffs.push((bilinear(&la, w, q[0], q[1]) - g0).abs());
        diffs_off.push((bilinear(&la, w, q[0] + 2.0, q[1]) - g0).abs());
        let s = apply(&t.before_to_after, [c, r]);
        diffs_s.push((bilinear(&la, w, s[0], s[1]) - g0).abs());
    }
    let median = |v: &mut Vec<f64>| {
        v.sort_by(|a, b| a.partial_cmp(b).unwrap());
        v[v.len() / 2]
    };
    let (m, m_off) = (median(&mut diffs), median(&mut diffs_off));
    let m_s = median(&mut diffs_s);
    assert!(m < 0.004, "median |after(T p) - before(p)| = {m}");
    assert!(
        m_off > 1.5 * m,
        "a 2 px error must be visible: {m_off} vs {m}"
    );
    // the pinhole similarity alone (the lens ignored) is off too
    assert!(m_s > 1.3 * m, "lens ignored: {m_s} vs {m}");
}

/// The part of polygon `p` on the side `a x + b y + c > 0` of a line
/// (Sutherland-Hodgman against one half-plane).
fn clip(p: &[[f64; 2]], l: [f64; 3]) -> Vec<[f64; 2]> {
    let f = |q: [f64; 2]| l[0] * q[0] + l[1] * q[1] + l[2];
    let mut out = Vec::new();
    for i in 0..p.len() {
        let (a, b) = (p[i], p[(i + 1) % p.len()]);
        let (fa, fb) = (f(a), f(b));
        if fa > 0.0 {
            out.push(a);
        }
        if (fa > 0.0) != (fb > 0.0) {
            let t = fa / (fa - fb);
            out.push([a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])]);
        }
    }
    out
}

/// Area of the rendered, demosaiced, distorted block against the area of
/// the px truth polygon, below a line 1 mm under the glued top (the top
/// edge borders the bright glue, not the board, so one threshold cannot
/// serve both). Count of the pixels (centres) below that line, in the
/// block's box grown 8 px, darker in linear light than the mid-level
/// between rubber (median 6-12 px inside) and board (median 3-8 px
/// outside). Reference: the exact area of the px truth polygon clipped by
/// the same line. Tolerance 0.2 % (~150 px of 77 000; measured -0.03 %: in
/// linear light the symmetric PSF and demosaicing leave the mid-level
/// crossing on the edge; what remains is the curvature of the rounded
/// corners, texture and noise). The pinhole outline's area differs by more
/// (measured 0.9 %), which is checked.
#[test]
fn holdout_block_area_matches_the_truth() {
    let mut spec = small_holdout("hx-area", 32);
    spec.particles = 0;
    let pair = render_pair(&spec).unwrap();
    let t = &pair.truth;
    let [w, h] = t.image_size_px.map(|v| v as usize);
    let lum = linear_luma(&pair.before, Tone::Srgb);
    let px = &t.before_contour_px;
    // the line through the block 1 mm below its top, in the photo
    let p0 = t.mm_to_before_px([0.0, -1.0]);
    let p1 = t.mm_to_before_px([t.length_mm, -1.0]);
    // a x + b y + c > 0 below the line (rows grow downwards)
    let line = [p0[1] - p1[1], p1[0] - p0[0], 0.0];
    let line = [line[0], line[1], -(line[0] * p0[0] + line[1] * p0[1])];
    let below = |q: [f64; 2]| line[0] * q[0] + line[1] * q[1] + line[2] > 0.0;
    assert!(below(t.mm_to_before_px([15.0, -5.0])));
    let truth_area = polygon_area(&clip(px, line)).abs();
    let pinhole: Vec<[f64; 2]> = t
        .before_contour_mm
        .iter()
        .map(|&p| apply(&t.block_to_before_px, p))
        .collect();
    let pinhole_area = polygon_area(&clip(&pinhole, line)).abs();
    let mut b = [f64::INFINITY, f64::INFINITY, 0.0f64, 0.0f64];
    for p in px {
        b = [
            b[0].min(p[0]),
            b[1].min(p[1]),
            b[2].max(p[0]),
            b[3].max(p[1]),
        ];
    }
    let rows = (b[1] as usize).saturating_sub(8)..((b[3] as usize) + 9).min(h);
    let cols = (b[0] as usize).saturating_sub(8)..((b[2] as usize) + 9).min(w);
    let (mut inside, mut outside) = (Vec::new(), Vec::new());
    for r in rows.clone() {
        for c in cols.clone() {
            let q = [c as f64, r as f64];
            if !below(q) {
                continue;
            }
            let d = treadwear::synth::shape::distance_to_polyline(q, px);
            if point_in_polygon(q, px) {
                if (6.0..12.0).contains(&d) {
                    inside.push(lum[r * w + c]);
                }
            } else if (3.0..8.0).contains(&d) {
                outside.push(lum[r * w + c]);
            }
        }
    }
    let median = |v: &mut Vec<f64>| {
        v.sort_by(|a, b| a.partial_cmp(b).unwrap());
        v[v.len() / 2]
    };
    let thr = 0.5 * (median(&mut inside) + median(&mut outside));
    let mut count = 0usize;
    for r in rows.clone() {
        for c in cols.clone() {
            if below([c as f64, r as f64]) && lum[r * w + c] < thr {
                count += 1;
            }
        }
    }
    let err = (count as f64 - truth_area) / truth_area;
    let err_pinhole = (count as f64 - pinhole_area) / pinhole_area;
    assert!(
        err.abs() < 0.002,
        "area {count} vs truth {truth_area}: {err}"
    );
    assert!(
        err_pinhole.abs() > 0.002,
        "pinhole {pinhole_area}: {err_pinhole}"
    );
}

/// Reference: the definition of bilinear demosaicing. A flat colour comes
/// back exactly (bit for bit), on even and odd image sizes, including the
/// mirrored borders; a horizontal step shows the colour fringes of a real
/// demosaicer (interpolated channels spread over the edge).
#[test]
fn demosaicing_a_flat_colour_returns_it_exactly() {
    for (w, h) in [(8, 6), (7, 5), (2, 2)] {
        for col in [
            [0.37f32, 0.11, 0.93],
            [0.0, 1.0, 0.5],
            [0.123_456_7, 0.2, 0.3],
        ] {
            let rgb: Vec<f32> = (0..w * h).flat_map(|_| col).collect();
            let raw = mosaic_rggb(&rgb, w, h);
            let back = demosaic_bilinear(&raw, w, h);
            assert!(back == rgb, "{w}x{h} {col:?}");
        }
    }
    // a vertical edge between grey 0.2 and 0.8: red and blue disagree with
    // green next to it (fringe), far from it all three are exact
    let (w, h) = (12, 6);
    let rgb: Vec<f32> = (0..w * h)
        .flat_map(|i| {
            let v = if i % w < 6 { 0.2 } else { 0.8 };
            [v, v, v]
        })
        .collect();
    let back = demosaic_bilinear(&mosaic_rggb(&rgb, w, h), w, h);
    let px = |c: usize, r: usize| &back[3 * (r * w + c)..3 * (r * w + c) + 3];
    assert!(px(1, 2).iter().all(|&v| v == 0.2) && px(10, 3).iter().all(|&v| v == 0.8));
    let fringe = (4..8).any(|c| (0..h).any(|r| (px(c, r)[0] - px(c, r)[1]).abs() > 0.1));
    assert!(fringe, "no colour fringe at the edge");
}

/// The PSF redistributes light without creating or losing any: the total
/// intensity of an image whose content keeps clear of the border by the
/// kernel radius is unchanged (f32 sums, 1e-5 relative), for the Gaussian
/// (two separable passes) and the disc; a point source spreads into the
/// kernel itself.
#[test]
fn the_psf_conserves_total_intensity() {
    let (w, h) = (60, 48);
    let mut rng = treadwear::rng::Rng::new(9);
    let mut buf = vec![0.0f32; 3 * w * h];
    for r in 10..h - 10 {
        for c in 10..w - 10 {
            for k in 0..3 {
                buf[3 * (r * w + c) + k] = rng.uniform() as f32;
            }
        }
    }
    let total = |b: &[f32]| b.iter().map(|&v| v as f64).sum::<f64>();
    let t0 = total(&buf);
    for psf in [
        Psf::Gaussian { sigma_px: 1.3 },
        Psf::Disc { radius_px: 2.2 },
    ] {
        let mut b = buf.clone();
        apply_psf(&mut b, w, h, &psf);
        assert!((total(&b) - t0).abs() < 1e-5 * t0, "{psf:?}");
        assert!(b != buf);
        // point source: the response is the kernel
        let mut p = vec![0.0f32; 3 * w * h];
        p[3 * (20 * w + 30) + 1] = 1.0;
        apply_psf(&mut p, w, h, &psf);
        let k = psf.kernel();
        let n = 2 * k.r + 1;
        for j in 0..n {
            for i in 0..n {
                let v = p[3 * ((20 + j - k.r) * w + 30 + i - k.r) + 1] as f64;
                assert!((v - k.w[j * n + i]).abs() < 1e-6, "{psf:?} {i} {j}");
            }
        }
    }
}

/// With every option off and no defocus or noise, the holdout chain is the
/// standard renderer, pixel for pixel, including shadow, lighting,
/// particles and hue; only the spec in the truth differs.
#[test]
fn default_imaging_is_the_standard_renderer() {
    let mut std_spec = CaseSpec::new("same", 41);
    std_spec.px_per_mm = 12.0;
    std_spec.noise_sigma = 0.0;
    std_spec.defocus_px = 0.0;
    std_spec.shadow = true;
    std_spec.particles = 3;
    std_spec.gradient = 0.3;
    std_spec.vignetting = 0.2;
    std_spec.board_hue_deg = 20.0;
    let mut lab = std_spec.clone();
    lab.imaging = Some(Imaging::default());
    let a = render_pair(&std_spec).unwrap();
    let b = render_pair(&lab).unwrap();
    assert!(a.before == b.before && a.after == b.after);
    assert!(a.truth.before_contour_px == b.truth.before_contour_px);
    assert!(a.truth.block_to_after_px == b.truth.block_to_after_px);
    assert!(b.truth.lens.is_none());
    // and an explicit standard shadow look is the same shadow
    let mut lab2 = lab.clone();
    lab2.imaging.as_mut().unwrap().shadow_look = Some(ShadowLook::STANDARD);
    assert!(render_pair(&lab2).unwrap().before == a.before);
    // standard truth.json carries no holdout keys
    let json = serde_json::to_string(&a.truth).unwrap();
    assert!(!json.contains("imaging") && !json.contains("lens"));
}

#[test]
fn holdout_cases_cover_the_other_set_up_and_are_deterministic() {
    let hx = holdout_cases();
    assert!((6..=8).contains(&hx.len()));
    let std_names: Vec<String> = bench_cases().into_iter().map(|c| c.name).collect();
    let mut names: Vec<&str> = hx.iter().map(|c| c.name.as_str()).collect();
    names.sort();
    names.dedup();
    assert_eq!(names.len(), hx.len(), "names must be unique");
    for c in &hx {
        assert!(c.name.starts_with("hx-") && !std_names.contains(&c.name));
        c.validate().unwrap();
        assert!(c.imaging.is_some(), "{}", c.name);
        assert!(c.after_rotation_deg.abs() > 0.1 && c.after_rotation_deg.abs() <= 1.5);
        assert!((0.98..=1.02).contains(&c.after_scale));
        assert_eq!(find_case(&c.name).as_ref(), Some(c));
    }
    assert_eq!(cases(CaseSet::Standard).len(), std_names.len());
    assert_eq!(cases(CaseSet::All).len(), std_names.len() + hx.len());
    assert_eq!("holdout".parse::<CaseSet>().unwrap(), CaseSet::Holdout);
    assert!("nope".parse::<CaseSet>().is_err());
    let im = |f: &dyn Fn(&CaseSpec, &Imaging) -> bool| {
        hx.iter().any(|c| f(c, c.imaging.as_ref().unwrap()))
    };
    assert!(im(&|c, _| c.px_per_mm == 33.0) && im(&|c, _| c.px_per_mm == 48.0));
    assert!(im(&|_, i| i.roll_deg.abs() >= 2.0) && im(&|_, i| i.offset_px != [0.0; 2]));
    assert!(im(&|_, i| i.distortion_k1 < 0.0));
    assert!(im(&|_, i| matches!(i.psf, Some(Psf::Disc { .. }))));
    assert!(im(&|_, i| matches!(i.psf, Some(Psf::Gaussian { .. }))));
    assert!(im(&|_, i| i.tone == Tone::Srgb));
    assert!(im(&|_, i| matches!(i.tone, Tone::SCurve { .. })));
    assert!(im(&|_, i| i.wb_gains != [1.0; 3]));
    assert!(hx.iter().all(|c| c.imaging.as_ref().unwrap().bayer));
    assert!(im(&|c, i| i.chroma_420 && c.jpeg_quality.is_some()));
    assert!(im(&|c, i| i.light_from_left && c.gradient > 0.0));
    assert!(im(&|_, i| i.board_rgb.is_some_and(|b| (b[0] - b[1]).abs()
        < 0.02
        && (b[1] - b[2]).abs() < 0.02)));
    assert!(im(&|_, i| i.board_rgb.is_some_and(|b| b[1] > 2.0 * b[0])));
    assert!(im(&|c, i| c.shadow
        && i.shadow_look
            .is_some_and(|s| s.depth < ShadowLook::STANDARD.depth)));
    assert!(im(&|c, i| c.shadow
        && i.shadow_look
            .is_some_and(|s| s.depth > ShadowLook::STANDARD.depth)));
    assert!(im(&|_, i| i.glue_thickness_mm.is_some_and(|t| t > 0.3)));
    assert!(im(&|_, i| i.mount_grey.is_some_and(|g| g != 1.0)));
    assert!(im(&|c, _| c.particles > 0));

    // deterministic per seed (the combined case at a quarter of its size)
    let mut c = find_case("hx-combined-48").unwrap();
    c.px_per_mm = 12.0;
    c.image_size_px = Some([600, 450]);
    let a = render_pair(&c).unwrap();
    let b = render_pair(&c).unwrap();
    assert!(a.before == b.before && a.after == b.after && a.truth == b.truth);
    // the truth round-trips through truth.json with the lens and imaging
    let json = serde_json::to_string(&a.truth).unwrap();
    let back: treadwear::synth::Truth = serde_json::from_str(&json).unwrap();
    assert!(back.spec == a.truth.spec && back.lens.is_some());
    c.seed += 1;
    let d = render_pair(&c).unwrap();
    assert!(a.before != d.before && a.truth.before_contour_mm != d.truth.before_contour_mm);
}

#[test]
fn bad_holdout_specs_name_the_field() {
    let mut s = small_holdout("bad", 1);
    s.defocus_px = 0.5;
    let e = render_pair(&s).unwrap_err().to_string();
    assert!(e.contains("imaging.psf") && e.contains("defocus_px"), "{e}");
    let mut s = small_holdout("bad", 1);
    s.imaging.as_mut().unwrap().chroma_420 = true;
    let e = render_pair(&s).unwrap_err().to_string();
    assert!(
        e.contains("chroma_420") && e.contains("jpeg_quality"),
        "{e}"
    );
    let mut s = small_holdout("bad", 1);
    s.imaging.as_mut().unwrap().distortion_k1 = 0.2;
    let e = render_pair(&s).unwrap_err().to_string();
    assert!(e.contains("distortion_k1") && e.contains("0.2"), "{e}");
}
