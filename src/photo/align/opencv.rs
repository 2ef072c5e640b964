//! OpenCV backend (cargo feature `opencv`): `cv::ORB` (Harris-ranked
//! oriented FAST on an 8-level pyramid, learned rBRIEF), `cv::BFMatcher`
//! with Hamming norm and cross-check, and `cv::estimateAffinePartial2D`
//! (similarity by RANSAC followed by Levenberg-Marquardt refinement on the
//! inliers), run on the full-resolution grey photos with the block masked
//! out. It is the reference the native backend is compared with in
//! `treadwear bench photos`; it has no separate sub-pixel refinement stage.

use super::{
    check_transform, Affine2, AlignError, AlignParams, Alignment, Backend, Exclusion, LensEstimate,
    LensMode, MatchDebug,
};
use image::GrayImage;
use opencv::core::{self, Mat, Point2f, Vector};
use opencv::prelude::*;
use opencv::{calib3d, features2d};

fn cv(e: opencv::Error) -> AlignError {
    AlignError::OpenCv(e.to_string())
}

fn mask_for(img: &GrayImage, rects: &[[f64; 4]]) -> Vec<u8> {
    let (w, h) = img.dimensions();
    let mut m = vec![255u8; (w * h) as usize];
    for r in rects {
        let c0 = r[0].floor().clamp(0.0, w as f64) as usize;
        let c1 = r[2].ceil().clamp(0.0, w as f64) as usize;
        let r0 = r[1].floor().clamp(0.0, h as f64) as usize;
        let r1 = r[3].ceil().clamp(0.0, h as f64) as usize;
        for row in r0..r1 {
            m[row * w as usize + c0..row * w as usize + c1].fill(0);
        }
    }
    m
}

/// Align with OpenCV; same inputs and result type as the native backend.
pub fn align_opencv(
    before: &GrayImage,
    after: &GrayImage,
    exclude: &Exclusion,
    params: &AlignParams,
) -> Result<Alignment, AlignError> {
    let ex_b = Exclusion::grown(&exclude.before, params.exclude_grow);
    let ex_a = Exclusion::grown(&exclude.after, params.exclude_grow);
    let mb = mask_for(before, &ex_b);
    let ma = mask_for(after, &ex_a);
    let mat = |img: &GrayImage| -> Result<Mat, AlignError> {
        let m = Mat::new_rows_cols_with_data::<u8>(
            img.height() as i32,
            img.width() as i32,
            img.as_raw(),
        )
        .map_err(cv)?;
        m.try_clone().map_err(cv)
    };
    let mmask = |m: &[u8], img: &GrayImage| -> Result<Mat, AlignError> {
        let mm = Mat::new_rows_cols_with_data::<u8>(img.height() as i32, img.width() as i32, m)
            .map_err(cv)?;
        mm.try_clone().map_err(cv)
    };
    let (ib, ia) = (mat(before)?, mat(after)?);
    let (kmb, kma) = (mmask(&mb, before)?, mmask(&ma, after)?);
    let mut orb = features2d::ORB::create(
        params.orb.n_features as i32,
        params.orb.scale_factor as f32,
        8,
        31,
        0,
        2,
        features2d::ORB_ScoreType::HARRIS_SCORE,
        31,
        params.orb.fast_threshold as i32,
    )
    .map_err(cv)?;
    let mut kb = Vector::<core::KeyPoint>::new();
    let mut ka = Vector::<core::KeyPoint>::new();
    let mut db = Mat::default();
    let mut da = Mat::default();
    orb.detect_and_compute(&ib, &kmb, &mut kb, &mut db, false)
        .map_err(cv)?;
    orb.detect_and_compute(&ia, &kma, &mut ka, &mut da, false)
        .map_err(cv)?;
    if kb.len() < params.min_inliers || ka.len() < params.min_inliers {
        return Err(AlignError::TooFewKeypoints {
            before: kb.len(),
            after: ka.len(),
        });
    }
    let matcher = features2d::BFMatcher::new(core::NORM_HAMMING, true).map_err(cv)?;
    let mut matches = Vector::<core::DMatch>::new();
    matcher
        .train_match(&db, &da, &mut matches, &core::no_array())
        .map_err(cv)?;
    let too_few = |n: usize, inl: usize| AlignError::TooFewInliers {
        matches: n,
        inliers: inl,
        min: params.min_inliers,
    };
    if matches.len() < params.min_inliers {
        return Err(too_few(matches.len(), 0));
    }
    let pt = |k: &core::KeyPoint| [k.pt().x as f64, k.pt().y as f64];
    let pb: Vec<[f64; 2]> = kb.iter().map(|k| pt(&k)).collect();
    let pa: Vec<[f64; 2]> = ka.iter().map(|k| pt(&k)).collect();
    let mut src = Vector::<Point2f>::new();
    let mut dst = Vector::<Point2f>::new();
    let mut pairs = Vec::new();
    for m in matches.iter() {
        let (i, j) = (m.query_idx as usize, m.train_idx as usize);
        pairs.push([i, j]);
        src.push(Point2f::new(pb[i][0] as f32, pb[i][1] as f32));
        dst.push(Point2f::new(pa[j][0] as f32, pa[j][1] as f32));
    }
    let mut inl = Mat::default();
    let t = calib3d::estimate_affine_partial_2d(
        &src,
        &dst,
        &mut inl,
        calib3d::RANSAC,
        params.ransac.threshold,
        params.ransac.max_iterations,
        params.ransac.confidence,
        10,
    )
    .map_err(cv)?;
    if t.empty() || t.rows() != 2 || t.cols() != 3 {
        return Err(too_few(matches.len(), 0));
    }
    let mut m = [[0.0; 3]; 2];
    for (r, row) in m.iter_mut().enumerate() {
        for (c, v) in row.iter_mut().enumerate() {
            *v = *t.at_2d::<f64>(r as i32, c as i32).map_err(cv)?;
        }
    }
    let transform = Affine2 { m };
    let mut flags = vec![false; pairs.len()];
    for (k, f) in flags.iter_mut().enumerate() {
        *f = *inl.at_2d::<u8>(k as i32, 0).map_err(cv)? != 0;
    }
    let n_inl = flags.iter().filter(|&&f| f).count();
    if n_inl < params.min_inliers {
        return Err(too_few(matches.len(), n_inl));
    }
    let inl_pts: Vec<[f64; 2]> = pairs
        .iter()
        .zip(&flags)
        .filter(|(_, &f)| f)
        .map(|(p, _)| pb[p[0]])
        .collect();
    check_transform(&transform, &inl_pts, before.dimensions(), params)?;
    let ss: f64 = pairs
        .iter()
        .zip(&flags)
        .filter(|(_, &f)| f)
        .map(|(p, _)| {
            let e = transform.apply(pb[p[0]]);
            (e[0] - pa[p[1]][0]).powi(2) + (e[1] - pa[p[1]][1]).powi(2)
        })
        .sum();
    Ok(Alignment {
        before_to_after: transform,
        lens: LensEstimate::pinhole(
            params.lens.mode,
            before.width(),
            before.height(),
            (params.lens.mode == LensMode::Radial)
                .then(|| "the opencv backend has no lens model: k1 = 0 (similarity only)".into()),
        ),
        backend: Backend::OpenCv,
        keypoints: [kb.len(), ka.len()],
        matches: matches.len(),
        inliers: n_inl,
        refined: 0,
        residual_px: (ss / n_inl as f64).sqrt(),
        debug: MatchDebug {
            before_kp: pb,
            after_kp: pa,
            matches: pairs,
            inlier: flags,
        },
        stage_wall_s: Vec::new(),
    })
}
