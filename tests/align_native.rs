//! Native alignment stage: ORB rotation invariance, RANSAC with outliers,
//! sub-pixel accuracy on a procedural photo pair, different-scene errors.
//!
//! Procedural photo pairs: a textured "board" with
//! marks, seen by a camera that moves (shift, rotation, scale) between the
//! two photos; the true before -> after transform is known exactly.

use image::{GrayImage, Luma};
use treadwear::photo::align::warp::sample_bilinear;
use treadwear::photo::align::Affine2;

/// Deterministic test data: the crate's SplitMix64 stream started from a
/// raw state, with a Box-Muller normal.
pub struct Rng(treadwear::rng::Rng);
impl Rng {
    pub fn new(state: u64) -> Self {
        Rng(treadwear::rng::Rng::from_state(state))
    }
    pub fn next_u64(&mut self) -> u64 {
        self.0.next_u64()
    }
    pub fn unit(&mut self) -> f64 {
        self.0.uniform()
    }
    pub fn normal(&mut self) -> f64 {
        let u = self.unit().max(1e-12);
        let v = self.unit();
        (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * v).cos()
    }
}

/// A scene texture: smoothed noise plus dark rectangles and lines ("print
/// and ruler marks"), `w` x `h` px.
pub fn scene(w: u32, h: u32, seed: u64) -> GrayImage {
    let mut rng = Rng::new(seed);
    let noise = GrayImage::from_fn(w, h, |_, _| Luma([(rng.next_u64() >> 56) as u8]));
    let mut img = imageproc::filter::gaussian_blur_f32(&noise, 1.5);
    // Stretch the blurred noise to 60..200 grey levels.
    let (mut lo, mut hi) = (255u8, 0u8);
    for p in img.pixels() {
        lo = lo.min(p[0]);
        hi = hi.max(p[0]);
    }
    for p in img.pixels_mut() {
        let t = (p[0] - lo) as f64 / (hi - lo).max(1) as f64;
        p[0] = (60.0 + 140.0 * t) as u8;
    }
    for _ in 0..(w * h / 20000) {
        let x0 = (rng.unit() * w as f64) as u32;
        let y0 = (rng.unit() * h as f64) as u32;
        let rw = 3 + (rng.unit() * 40.0) as u32;
        let rh = 3 + (rng.unit() * 12.0) as u32;
        let v = if rng.unit() < 0.5 { 20 } else { 235 };
        for y in y0..(y0 + rh).min(h) {
            for x in x0..(x0 + rw).min(w) {
                img.put_pixel(x, y, Luma([v]));
            }
        }
    }
    img
}

/// Photo of `scene` with `w` x `h` px: photo pixel `p` sees scene point
/// `cam(p)`; each pixel averages 2 x 2 bilinear samples (sensor area), plus
/// Gaussian noise of `sigma` grey levels.
pub fn photo(scene: &GrayImage, cam: &Affine2, w: u32, h: u32, sigma: f64, seed: u64) -> GrayImage {
    let mut rng = Rng::new(seed);
    GrayImage::from_fn(w, h, |x, y| {
        let mut s = 0.0;
        for (dx, dy) in [(-0.25, -0.25), (0.25, -0.25), (-0.25, 0.25), (0.25, 0.25)] {
            let q = cam.apply([x as f64 + dx, y as f64 + dy]);
            s += sample_bilinear(scene, q[0], q[1]).unwrap_or(0.0) as f64;
        }
        let v = s / 4.0 + sigma * rng.normal();
        Luma([v.round().clamp(0.0, 255.0) as u8])
    })
}

/// Fill a rectangle `[c0, r0, c1, r1]` of a photo with a dark value ("the block").
pub fn paint_block(img: &mut GrayImage, r: [u32; 4], v: u8) {
    for y in r[1]..r[3] {
        for x in r[0]..r[2] {
            img.put_pixel(x, y, Luma([v]));
        }
    }
}

use treadwear::photo::align::orb::{detect, match_descriptors, MatchParams, OrbParams};
use treadwear::photo::align::ransac::{ransac, Model, RansacParams};
use treadwear::photo::align::{
    align, rms_difference, rms_map_difference, AlignError, AlignParams, Exclusion,
};

/// Fraction of keypoints of the first image whose match in the second lies
/// within 3 px of the true position.
fn match_rate(theta_deg: f64) -> (f64, usize) {
    let sc = scene(900, 900, 7);
    let c = 450.0;
    let (w, h) = (560u32, 560u32);
    let half = (w as f64 - 1.0) / 2.0;
    // Photo pixel p -> scene point: rotate about the photo centre, centre on the scene centre.
    let cam = |deg: f64| {
        let r = Affine2::similarity(1.0, deg.to_radians(), 0.0, 0.0);
        let q = r.apply([half, half]);
        Affine2 {
            m: [
                [r.m[0][0], r.m[0][1], c - q[0]],
                [r.m[1][0], r.m[1][1], c - q[1]],
            ],
        }
    };
    let ca = cam(0.0);
    let cb = cam(theta_deg);
    let a = photo(&sc, &ca, w, h, 1.0, 1);
    let b = photo(&sc, &cb, w, h, 1.0, 2);
    let truth = cb.inverse().unwrap().compose(&ca); // a pixel -> b pixel
    let p = OrbParams {
        n_features: 800,
        ..OrbParams::default()
    };
    let (ka, da) = detect(&a, &p, &|_| true);
    let (kb, db) = detect(&b, &p, &|_| true);
    let m = match_descriptors(&da, &db, &MatchParams::default());
    let good = m
        .iter()
        .filter(|mm| {
            let t = truth.apply(ka[mm.a].pos);
            let q = kb[mm.b].pos;
            (t[0] - q[0]).hypot(t[1] - q[1]) < 3.0 * ka[mm.a].level_scale.max(kb[mm.b].level_scale)
        })
        .count();
    (good as f64 / ka.len().min(kb.len()) as f64, m.len())
}

/// Steered BRIEF is rotation invariant: the share of keypoints with a
/// correct match stays high at 30 and 90 degrees. (Unsteered BRIEF drops to
/// near zero beyond ~15 degrees: Rublee et al. 2011, Fig. 7.)
#[test]
fn descriptors_are_rotation_invariant() {
    let rates: Vec<(f64, f64, usize)> = [0.0, 30.0, 90.0]
        .iter()
        .map(|&d| {
            let (r, n) = match_rate(d);
            (d, r, n)
        })
        .collect();
    for (d, r, n) in &rates {
        println!("rotation {d:5.1} deg: correct-match rate {r:.3} ({n} matches)");
    }
    assert!(rates[0].1 > 0.5, "0 deg: {:?}", rates[0]);
    assert!(rates[1].1 > 0.25, "30 deg: {:?}", rates[1]);
    assert!(rates[2].1 > 0.35, "90 deg: {:?}", rates[2]);
}

/// RANSAC recovers a known similarity from 100 noisy inliers and 100
/// uniformly random outliers (50 %), and flags the inliers.
#[test]
fn ransac_recovers_transform_with_half_outliers() {
    let truth = Affine2::similarity(1.015, 0.04, 25.0, -13.0);
    let mut rng = Rng::new(11);
    let mut src = Vec::new();
    let mut dst = Vec::new();
    for k in 0..200 {
        let p = [rng.unit() * 3000.0, rng.unit() * 2000.0];
        if k % 2 == 0 {
            let q = truth.apply(p);
            src.push(p);
            dst.push([q[0] + 0.3 * rng.normal(), q[1] + 0.3 * rng.normal()]);
        } else {
            src.push(p);
            dst.push([rng.unit() * 3000.0, rng.unit() * 2000.0]);
        }
    }
    for model in [Model::Similarity, Model::Affine] {
        let params = RansacParams {
            model,
            threshold: 1.5,
            ..RansacParams::default()
        };
        let fit = ransac(&src, &dst, &params).expect("a fit");
        let true_in = fit.inliers.iter().step_by(2).filter(|&&f| f).count();
        let false_in = fit
            .inliers
            .iter()
            .skip(1)
            .step_by(2)
            .filter(|&&f| f)
            .count();
        let grid: Vec<[f64; 2]> = (0..=10)
            .flat_map(|i| (0..=10).map(move |j| [300.0 * i as f64, 200.0 * j as f64]))
            .collect();
        let err = rms_difference(&fit.transform, &truth, &grid);
        println!("{model:?}: {true_in} true, {false_in} false inliers, RMS error {err:.4} px");
        assert!(true_in >= 98, "{model:?}: {true_in}");
        assert!(false_in <= 2, "{model:?}: {false_in}");
        // Least squares with p parameters on N = 100 points with noise sigma =
        // 0.3 px per coordinate: the expected RMS prediction error over the
        // data region is sigma sqrt(p / N) (trace of the hat matrix); allow 3x.
        let p = if model == Model::Similarity { 4.0 } else { 6.0 };
        let expected = 0.3 * (p / 100.0f64).sqrt();
        assert!(
            err < 3.0 * expected,
            "{model:?}: {err} vs expected {expected}"
        );
    }
}

/// A 1600 x 1200 pair with a moved camera (scale 1.02, 1.5 degrees,
/// shift), noise and a "block" whose bottom changed. Returns the photos, the
/// block exclusion, the true before -> after transform and block-region points.
fn moved_camera_pair() -> (GrayImage, GrayImage, Exclusion, Affine2, Vec<[f64; 2]>) {
    let sc = scene(2000, 1600, 3);
    let (w, h) = (1600u32, 1200u32);
    let cam_b = Affine2::similarity(1.0, 0.0, 180.0, 160.0);
    let cam_a = Affine2::similarity(1.02, 1.5f64.to_radians(), 166.0, 175.0);
    let truth = cam_a.inverse().unwrap().compose(&cam_b);
    let mut before = photo(&sc, &cam_b, w, h, 2.0, 5);
    let mut after = photo(&sc, &cam_a, w, h, 2.0, 6);
    paint_block(&mut before, [600, 300, 1000, 620], 25);
    // The worn block in the after photo: the same block, 20 px less tall.
    let corners: Vec<[f64; 2]> = [
        [600.0, 300.0],
        [1000.0, 300.0],
        [1000.0, 600.0],
        [600.0, 600.0],
    ]
    .iter()
    .map(|p| truth.apply(*p))
    .collect();
    let bx = corners
        .iter()
        .fold([f64::MAX, f64::MAX, 0.0f64, 0.0f64], |b, p| {
            [
                b[0].min(p[0]),
                b[1].min(p[1]),
                b[2].max(p[0]),
                b[3].max(p[1]),
            ]
        });
    paint_block(
        &mut after,
        [bx[0] as u32, bx[1] as u32, bx[2] as u32, bx[3] as u32],
        25,
    );
    let ex = Exclusion {
        before: vec![[600.0, 300.0, 1000.0, 620.0]],
        after: vec![bx],
    };
    let region: Vec<[f64; 2]> = (0..=20)
        .flat_map(|i| (0..=16).map(move |j| [600.0 + 20.0 * i as f64, 300.0 + 20.0 * j as f64]))
        .collect();
    (before, after, ex, truth, region)
}

/// The block is excluded and the transform over the block region is
/// recovered to well below 0.1 px RMS.
#[test]
fn pair_alignment_is_sub_pixel() {
    let (before, after, ex, truth, region) = moved_camera_pair();
    let al = align(&before, &after, &ex, &AlignParams::default()).expect("aligned");
    let err = rms_difference(&al.before_to_after, &truth, &region);
    println!(
        "keypoints {:?}, matches {}, inliers {}, refined {}, residual {:.3} px, block-region error {:.4} px",
        al.keypoints, al.matches, al.inliers, al.refined, al.residual_px, err
    );
    assert!(al.refined > 50);
    assert!(err < 0.05, "block-region RMS error {err} px");
    // An undistorting camera: the joint lens fit finds k1 within 2 standard
    // errors of 0, and the stage falls back to the similarity (k1 = 0).
    println!("lens: {:?}", al.lens.note);
    assert!(al.lens.k1_estimate.is_finite() && al.lens.k1_se > 0.0);
    assert!(
        al.lens.k1_estimate.abs() < 2.0 * al.lens.k1_se,
        "{:?}",
        al.lens
    );
    assert!(!al.lens.used && al.lens.lens.k1 == 0.0, "{:?}", al.lens);
    assert!(al
        .lens
        .note
        .as_deref()
        .unwrap_or("")
        .contains("standard errors"));
    assert!((al.before_to_after.scale() - 1.0 / 1.02).abs() < 1e-4);
}

/// Both backends align the same pair; the native one is at least as accurate.
#[cfg(feature = "opencv")]
#[test]
fn opencv_backend_agrees_and_native_is_no_worse() {
    use treadwear::photo::align::Backend;
    let (before, after, ex, truth, region) = moved_camera_pair();
    let native = align(&before, &after, &ex, &AlignParams::default()).expect("native");
    let params = AlignParams {
        backend: Backend::OpenCv,
        ..AlignParams::default()
    };
    let cv = align(&before, &after, &ex, &params).expect("opencv");
    let en = rms_difference(&native.before_to_after, &truth, &region);
    let ec = rms_difference(&cv.before_to_after, &truth, &region);
    println!(
        "block-region RMS error: native {en:.4} px, opencv {ec:.4} px ({} inliers)",
        cv.inliers
    );
    assert!(ec < 1.0, "opencv error {ec}");
    assert!(en <= ec, "native {en} vs opencv {ec}");
}

/// Photos of two different scenes: a clear error naming the inlier count.
#[test]
fn different_scenes_are_refused() {
    let a = photo(&scene(900, 700, 21), &Affine2::identity(), 800, 600, 1.0, 1);
    let b = photo(&scene(900, 700, 22), &Affine2::identity(), 800, 600, 1.0, 2);
    let e = align(&a, &b, &Exclusion::default(), &AlignParams::default()).unwrap_err();
    let msg = e.to_string();
    println!("{msg}");
    assert!(
        matches!(
            e,
            AlignError::TooFewInliers { .. } | AlignError::Degenerate { .. }
        ),
        "{msg}"
    );
    assert!(
        msg.contains("inliers") && msg.contains("different scenes"),
        "{msg}"
    );
}

use treadwear::photo::align::lens::{fit_radial, LensParams, PairMap, RadialLens};

/// A correspondence (before px, after px).
type Pair = ([f64; 2], [f64; 2]);

/// Correspondences `(before, after)` of a 2400 x 1800 photo pair seen
/// through `lens`, with the camera move of a remount (shift (27.3, -19.6) px,
/// -0.9 deg, scale 1.012): 300 points spread over the photo outside the
/// block, Gaussian noise `sigma` px per coordinate, and every third-plus
/// point (30 %) an outlier moved 1-20 px in a random direction.
fn lens_correspondences(
    lens: &RadialLens,
    sigma: f64,
    seed: u64,
) -> (Affine2, Vec<Pair>, Vec<bool>) {
    let s = Affine2::similarity(1.012, (-0.9f64).to_radians(), 27.3, -19.6);
    let map = PairMap {
        similarity: s,
        lens: *lens,
    };
    let mut rng = Rng::new(seed);
    let (mut pairs, mut outlier) = (Vec::new(), Vec::new());
    while pairs.len() < 300 {
        let p = [20.0 + rng.unit() * 2360.0, 20.0 + rng.unit() * 1760.0];
        if p[0] > 800.0 && p[0] < 1600.0 && p[1] > 600.0 && p[1] < 1200.0 {
            continue; // the block
        }
        let q = map.before_to_after(p);
        let mut q = [q[0] + sigma * rng.normal(), q[1] + sigma * rng.normal()];
        let bad = pairs.len() % 10 < 3;
        if bad {
            let (d, a) = (1.0 + 19.0 * rng.unit(), std::f64::consts::TAU * rng.unit());
            q = [q[0] + d * a.cos(), q[1] + d * a.sin()];
        }
        pairs.push((p, q));
        outlier.push(bad);
    }
    (s, pairs, outlier)
}

/// The similarity-only RANSAC start of the joint fit (as in the stage).
fn ransac_start(pairs: &[([f64; 2], [f64; 2])]) -> Affine2 {
    let src: Vec<[f64; 2]> = pairs.iter().map(|p| p.0).collect();
    let dst: Vec<[f64; 2]> = pairs.iter().map(|p| p.1).collect();
    let params = RansacParams {
        threshold: 1.0,
        ..RansacParams::default()
    };
    ransac(&src, &dst, &params).expect("a fit").transform
}

/// The joint fit recovers a known barrel distortion and similarity from
/// noisy correspondences with 30 % outliers, at the camera motion of a
/// remount: k1 within 3 % (and 4 standard errors) of the truth, the pixel
/// map within 0.005 px RMS over the photo, every outlier rejected.
#[test]
fn joint_fit_recovers_k1_and_similarity_with_outliers() {
    for (k1, seed) in [(-0.004, 31), (-0.006, 32), (0.003, 33)] {
        let lens = RadialLens::centred(k1, 2400, 1800);
        let (s, pairs, outlier) = lens_correspondences(&lens, 0.02, seed);
        let start = ransac_start(&pairs);
        let f = fit_radial(
            &pairs,
            &start,
            lens.centre_px,
            lens.radius_px,
            &LensParams::default(),
        )
        .expect("a fit");
        let truth = PairMap {
            similarity: s,
            lens,
        };
        let grid: Vec<[f64; 2]> = (0..=12)
            .flat_map(|i| (0..=9).map(move |j| [200.0 * i as f64, 200.0 * j as f64]))
            .collect();
        let err = rms_map_difference(
            &|p| f.map.before_to_after(p),
            &|p| truth.before_to_after(p),
            &grid,
        );
        let kept_out = pairs
            .iter()
            .zip(&outlier)
            .filter(|(p, &o)| o && f.pairs.contains(p))
            .count();
        let est = f.map.lens.k1;
        println!("k1 {k1}: estimate {est:.6} +- {:.6}, map error {err:.5} px, {} used, {kept_out} outliers kept", f.k1_se, f.used);
        assert!((est - k1).abs() < 0.03 * k1.abs(), "k1 {est} vs {k1}");
        assert!(
            (est - k1).abs() < 4.0 * f.k1_se,
            "k1 {est} +- {} vs {k1}",
            f.k1_se
        );
        assert!(f.k1_se < 0.02 * k1.abs(), "se {}", f.k1_se);
        assert!(err < 0.005, "map error {err} px");
        assert_eq!(kept_out, 0);
        assert!(f.used >= 205, "{} used of 210 inliers", f.used);
    }
}

/// Undistorted data (k1 = 0): the estimate is within 2 standard errors of
/// 0, so the stage's rule keeps the similarity; and with no camera motion at
/// all, k1 is undetermined (a huge standard error or a singular fit).
#[test]
fn joint_fit_on_undistorted_data_is_within_two_standard_errors() {
    let lens = RadialLens::centred(0.0, 2400, 1800);
    for seed in [41, 42, 43] {
        let (_, pairs, _) = lens_correspondences(&lens, 0.02, seed);
        let f = fit_radial(
            &pairs,
            &ransac_start(&pairs),
            lens.centre_px,
            lens.radius_px,
            &LensParams::default(),
        )
        .expect("a fit");
        println!("seed {seed}: k1 {:.2e} +- {:.1e}", f.map.lens.k1, f.k1_se);
        assert!(
            f.map.lens.k1.abs() < 2.0 * f.k1_se,
            "k1 {:.2e} +- {:.1e}",
            f.map.lens.k1,
            f.k1_se
        );
        assert!(f.k1_se < 1e-4);
    }
    // no motion: D(U(x)) = x for every k1
    let mut rng = Rng::new(44);
    let pairs: Vec<([f64; 2], [f64; 2])> = (0..100)
        .map(|k| {
            let p = [(k % 10) as f64 * 240.0 + 3.0, (k / 10) as f64 * 180.0 + 5.0];
            (p, [p[0] + 0.02 * rng.normal(), p[1] + 0.02 * rng.normal()])
        })
        .collect();
    let f = fit_radial(
        &pairs,
        &Affine2::identity(),
        lens.centre_px,
        lens.radius_px,
        &LensParams::default(),
    );
    if let Some(f) = f {
        println!("no motion: k1 {:.2e} +- {:.1e}", f.map.lens.k1, f.k1_se);
        assert!(
            f.k1_se.is_nan() || f.map.lens.k1.abs() < 2.0 * f.k1_se,
            "k1 {} +- {}",
            f.map.lens.k1,
            f.k1_se
        );
    }
}

/// The composite map's inverse round-trips to 1e-9 px over the whole photo
/// and beyond its corners.
#[test]
fn pair_map_inverse_round_trips() {
    for k1 in [-0.006, -0.02, 0.0, 0.01] {
        let map = PairMap {
            similarity: Affine2::similarity(0.987, 1.25f64.to_radians(), -33.8, 22.1),
            lens: RadialLens::centred(k1, 2400, 1800),
        };
        let mut worst = 0.0f64;
        for i in -2..=26 {
            for j in -2..=20 {
                let p = [100.0 * i as f64 + 0.37, 100.0 * j as f64 - 0.61];
                let q = map.after_to_before(map.before_to_after(p));
                let r = map.before_to_after(map.after_to_before(p));
                worst = worst.max((q[0] - p[0]).hypot(q[1] - p[1]));
                worst = worst.max((r[0] - p[0]).hypot(r[1] - p[1]));
            }
        }
        println!("k1 {k1}: worst round trip {worst:.2e} px");
        assert!(worst < 1e-9, "k1 {k1}: {worst}");
    }
}

/// A distorted holdout case (`hx-roll-40`: k1 = -0.004, camera roll, 4:2:0
/// JPEG) through the photo-pair chain: the composite map agrees with the
/// generator's exact pixel correspondence to <= 0.1 px RMS over the block
/// (the similarity alone cannot: 0.09 px against the pinhole similarity,
/// more against the correspondence), and k1 is recovered within 10 %.
#[test]
fn holdout_distorted_case_aligns_through_the_lens() {
    use treadwear::pipeline::photos::{measure_pair, PairParams};
    let spec = treadwear::synth::find_case("hx-roll-40").expect("case");
    let pair = treadwear::synth::render_pair(&spec).expect("rendered");
    let t = &pair.truth;
    let k1_true = t.lens.expect("a distorted case").k1;
    let p = PairParams {
        align: AlignParams::default(),
        contour_before: Default::default(),
        contour_after: Default::default(),
        wear: Default::default(),
        length_mm: t.length_mm,
    };
    let r = measure_pair(&pair.before, &pair.after, &p).expect("measured");
    let al = &r.alignment;
    let region = treadwear::bench::photos::region_points(&t.before_contour_px, 4.0);
    let err = rms_map_difference(
        &|p| al.map_before_to_after(p),
        &|p| t.before_px_to_after_px(p),
        &region,
    );
    println!(
        "k1 {:.5} +- {:.5} (true {k1_true}), block-region error {err:.4} px; {:?}",
        al.lens.lens.k1, al.lens.k1_se, al.lens.note
    );
    assert!(al.lens.used);
    // from real LK correspondences k1 is good to about 2 standard errors
    // (~5 %, the bench measures -0.00418 +- 0.00009 here); 10 % is asserted
    assert!((al.lens.lens.k1 - k1_true).abs() < 0.10 * k1_true.abs());
    assert!(err <= 0.1, "{err} px");
    // the after contour in the before frame follows the same map
    let back = al.map_after_to_before(al.map_before_to_after(r.before_px.points[0]));
    assert!((back[0] - r.before_px.points[0][0]).abs() < 1e-9);
}
