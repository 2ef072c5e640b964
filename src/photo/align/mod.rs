//! Photo-pair alignment (Hartung et al. 2021, Section 2.5.1 and Fig. 10).
//!
//! The photo after the wear test is taken after the block was dismounted and
//! remounted, so the camera view shifts, rotates and rescales slightly. The
//! pair is aligned on the scene around the block (board, ruler, marks and
//! mount); the block itself is excluded because its shape is what changed.
//!
//! Native pipeline ([`Backend::Native`]):
//! 1. grey images, box-downsampled to a working size (`work_max_dim`);
//! 2. ORB keypoints and steered BRIEF descriptors on a pyramid of the
//!    working image ([`orb`]), outside the excluded regions;
//! 3. brute-force Hamming matching both ways with cross-check and ratio test;
//! 4. RANSAC for a similarity (or affine) transform with a least-squares
//!    refit on the inliers ([`ransac`]);
//! 5. sub-pixel Lucas-Kanade refinement of the inliers on the working and
//!    full-resolution images and a robust refit ([`refine`]): keypoints on
//!    pyramid levels alone are good to a fraction of a working pixel, the
//!    wear measurement needs a small fraction of a full-resolution pixel;
//! 6. with `--lens radial` (the default), one radial lens distortion k1
//!    shared by both photos is estimated jointly with the similarity on the
//!    refined correspondences ([`lens`]); it is kept only when it is
//!    determined (|k1| >= 3 standard errors), else the similarity alone is
//!    the result (k1 = 0);
//! 7. the after photo is warped into the before frame ([`warp`]).
//!
//! [`Backend::OpenCv`] (cargo feature `opencv`) runs OpenCV's ORB,
//! brute-force matcher with cross-check and `estimateAffinePartial2D` with
//! RANSAC on the full-resolution photos, as a reference.
//!
//! The result maps before-photo pixels `(column, row)` to after-photo
//! pixels by the composite map `D(S(U(p)))` ([`Alignment::pair_map`]):
//! `U` undistorts with the estimated lens, `S` = [`Alignment::before_to_after`]
//! is the similarity between undistorted pixels, `D` distorts again. Without
//! a lens (k1 = 0) `U` and `D` are the identity and `S` is the pixel map.

pub mod lens;
pub mod orb;
mod pair_frame;
pub mod ransac;
pub mod refine;
pub mod transform;
pub mod warp;

#[cfg(feature = "opencv")]
pub mod opencv;

pub use lens::{LensMode, LensParams, PairMap, RadialLens};
pub use orb::{Descriptor, Keypoint, MatchParams, OrbParams};
pub use pair_frame::{pair_in_mm, PairInMm};
pub use ransac::{Model, RansacParams};
pub use refine::RefineParams;
pub use transform::Affine2;
pub use warp::{to_gray, transform_points, warp_rgb};

use image::{GrayImage, Rgb, RgbImage};

/// Smallest photo side that is aligned, px (and the floor of the working
/// size and of the debug image's width).
const MIN_PHOTO_SIDE_PX: u32 = 64;
/// Largest ratio of the two axis scales of an affine transform: beyond it
/// the transform is degenerate (the photos are of one planar scene from
/// nearly the same view).
const MAX_ANISOTROPY: f64 = 1.5;
/// Smallest spread (standard deviation) of the inlier positions as a
/// fraction of the photo's diagonal: below it the support is clustered.
const MIN_SUPPORT_SPREAD_FRAC: f64 = 0.03;
/// Largest change of scale between the two photos of a pair, |s - 1|.
/// Both photos come from one camera on a fixed stand: a refocus or a
/// remounted camera changes the scale by a few per cent (the bundled and
/// generated pairs: 0.98-1.02). Beyond 10 % the after photo was taken at
/// another zoom or distance or was resampled (an after photo at 2x gave
/// scale 1.99 against the true 2.02 and a 5.6 px residual), and its contour
/// is no longer measured like the before contour.
pub const MAX_PAIR_SCALE_CHANGE: f64 = 0.10;
/// Largest RMS residual of the final fit, full-resolution px, when the
/// correspondences are refined to sub-pixel accuracy (the default). The
/// expected noise of one camera's pair is 0.02-0.1 px (bundled pairs
/// 0.025-0.029 px, generated ones up to about 0.1 px with JPEG and noise);
/// 1 px is ten times that and 0.04 mm at 25 px/mm: beyond it the mapped
/// after contour is off by more than the wear being measured.
pub const MAX_RESIDUAL_PX: f64 = 1.0;
/// Radius of the keypoint circles of the debug image, px.
const KEYPOINT_CIRCLE_PX: i32 = 3;
/// Radius of the matched-keypoint circles of the debug image, px.
const MATCH_CIRCLE_PX: i32 = 4;
/// Most inlier lines drawn in the debug image (readability).
const MAX_INLIER_LINES: usize = 150;

/// Which implementation aligns the pair.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Backend {
    /// ORB + RANSAC + sub-pixel refinement written in this crate.
    Native,
    /// OpenCV's ORB, BFMatcher and `estimateAffinePartial2D` (feature `opencv`).
    OpenCv,
}

impl Backend {
    /// Backends available in this build.
    pub fn available() -> Vec<Backend> {
        if cfg!(feature = "opencv") {
            vec![Backend::Native, Backend::OpenCv]
        } else {
            vec![Backend::Native]
        }
    }

    /// Short name.
    pub fn name(self) -> &'static str {
        match self {
            Backend::Native => "native",
            Backend::OpenCv => "opencv",
        }
    }
}

/// Alignment settings; the defaults follow ORB's paper (scale factor 1.2,
/// FAST threshold 20, 31 px patches) and common RANSAC practice.
#[derive(Debug, Clone, PartialEq)]
pub struct AlignParams {
    /// Implementation.
    pub backend: Backend,
    /// Longest side (px) of the working image the keypoints are detected on;
    /// larger photos are box-downsampled by an integer factor.
    pub work_max_dim: u32,
    /// ORB detector.
    pub orb: OrbParams,
    /// Descriptor matching.
    pub matching: MatchParams,
    /// RANSAC; `threshold` and `min_sample_separation` are in working-image px.
    pub ransac: RansacParams,
    /// Sub-pixel refinement (native backend).
    pub refine: RefineParams,
    /// Joint radial lens + similarity fit (native backend, similarity model).
    pub lens: LensParams,
    /// Fewer RANSAC inliers than this is an error (different scenes, too few
    /// matches).
    pub min_inliers: usize,
    /// Excluded rectangles are grown on every side by this fraction of their
    /// larger side (margin for stuck particles, shadow and contour error).
    pub exclude_grow: f64,
}

impl Default for AlignParams {
    fn default() -> Self {
        AlignParams {
            backend: Backend::Native,
            work_max_dim: 1000,
            orb: OrbParams::default(),
            matching: MatchParams::default(),
            ransac: RansacParams::default(),
            refine: RefineParams::default(),
            lens: LensParams::default(),
            min_inliers: 15,
            exclude_grow: 0.08,
        }
    }
}

/// Regions (full-resolution pixel rectangles `[col0, row0, col1, row1]`)
/// whose keypoints are not used, per photo: the block, whose shape changed.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Exclusion {
    pub before: Vec<[f64; 4]>,
    pub after: Vec<[f64; 4]>,
}

impl Exclusion {
    fn grown(rects: &[[f64; 4]], grow: f64) -> Vec<[f64; 4]> {
        rects
            .iter()
            .map(|r| {
                let g = grow * (r[2] - r[0]).abs().max((r[3] - r[1]).abs());
                [
                    r[0].min(r[2]) - g,
                    r[1].min(r[3]) - g,
                    r[0].max(r[2]) + g,
                    r[1].max(r[3]) + g,
                ]
            })
            .collect()
    }

    /// Whether a point lies in any of the rectangles.
    fn hits(rects: &[[f64; 4]], p: [f64; 2]) -> bool {
        rects
            .iter()
            .any(|r| p[0] >= r[0] && p[0] <= r[2] && p[1] >= r[1] && p[1] <= r[3])
    }
}

/// Keypoints, putative matches and RANSAC inliers, for the Fig. 10 image.
#[derive(Debug, Clone, Default)]
pub struct MatchDebug {
    /// Keypoints of the before photo (full-resolution px).
    pub before_kp: Vec<[f64; 2]>,
    /// Keypoints of the after photo (full-resolution px).
    pub after_kp: Vec<[f64; 2]>,
    /// Putative matches `[i_before, i_after]`.
    pub matches: Vec<[usize; 2]>,
    /// RANSAC inlier flag per match.
    pub inlier: Vec<bool>,
}

/// The lens of an alignment: what was estimated and what the pair map uses.
#[derive(Debug, Clone, PartialEq)]
pub struct LensEstimate {
    /// What was asked for.
    pub mode: LensMode,
    /// The lens of the pair map: centre and radius of the centred principal
    /// point; `k1` is the estimate when it is used, else 0.
    pub lens: RadialLens,
    /// The joint fit's k1 (NaN when no joint fit ran).
    pub k1_estimate: f64,
    /// Its standard error (NaN when no joint fit ran).
    pub k1_se: f64,
    /// Whether the pair map uses the estimate.
    pub used: bool,
    /// What was decided and why, for the outputs.
    pub note: Option<String>,
}

impl LensEstimate {
    /// No lens (k1 = 0) for a `w` x `h` photo, with a reason.
    pub fn pinhole(mode: LensMode, w: u32, h: u32, note: Option<String>) -> Self {
        LensEstimate {
            mode,
            lens: RadialLens::centred(0.0, w, h),
            k1_estimate: f64::NAN,
            k1_se: f64::NAN,
            used: false,
            note,
        }
    }
}

/// An aligned photo pair.
#[derive(Debug, Clone)]
pub struct Alignment {
    /// The similarity between *undistorted* pixels: undistorted before-photo
    /// pixel `(column, row)` -> undistorted after-photo pixel. With k1 = 0
    /// (no lens estimated or not determined) it is the pixel map itself; the
    /// full pixel map is [`Alignment::pair_map`].
    pub before_to_after: Affine2,
    /// Radial lens distortion shared by both photos.
    pub lens: LensEstimate,
    /// Backend that produced it.
    pub backend: Backend,
    /// Keypoints found `[before, after]`.
    pub keypoints: [usize; 2],
    /// Putative matches after cross-check and ratio test.
    pub matches: usize,
    /// RANSAC inliers.
    pub inliers: usize,
    /// Correspondences kept after the sub-pixel refinement (0 if not refined).
    pub refined: usize,
    /// RMS residual (full-resolution px) of the correspondences of the final fit.
    pub residual_px: f64,
    /// Keypoints and matches for the debug image.
    pub debug: MatchDebug,
    /// Wall time per step, s, in order: filled in by a caller that timed
    /// the run through [`align_steps`] (the stage reads no clock); empty
    /// otherwise.
    pub stage_wall_s: Vec<(&'static str, f64)>,
}

impl Alignment {
    /// The composite pixel map `D(S(U(.)))` of the pair.
    pub fn pair_map(&self) -> PairMap {
        PairMap {
            similarity: self.before_to_after,
            lens: self.lens.lens,
        }
    }

    /// Before-photo pixel -> after-photo pixel through the lens.
    pub fn map_before_to_after(&self, p: [f64; 2]) -> [f64; 2] {
        self.pair_map().before_to_after(p)
    }

    /// After-photo pixel -> before-photo pixel through the lens.
    pub fn map_after_to_before(&self, q: [f64; 2]) -> [f64; 2] {
        self.pair_map().after_to_before(q)
    }

    /// Photo pixel -> undistorted (pinhole) pixel with the estimated lens
    /// (identity when k1 = 0).
    pub fn undistort(&self, p: [f64; 2]) -> [f64; 2] {
        self.lens.lens.undistort(p)
    }

    /// The inverse of [`Alignment::before_to_after`]: undistorted after
    /// pixel -> undistorted before pixel.
    pub fn after_to_before(&self) -> Affine2 {
        self.before_to_after
            .inverse()
            .expect("alignment transforms are checked to be invertible")
    }
}

/// Alignment failures; all carry the counts that failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum AlignError {
    #[error("too few keypoints (before {before}, after {after}): the photos are featureless or the excluded block covers them")]
    TooFewKeypoints { before: usize, after: usize },
    #[error("only {matches} descriptor matches, {inliers} RANSAC inliers (need {min}): the photos likely show different scenes, or are too blurred or dark to match")]
    TooFewInliers {
        matches: usize,
        inliers: usize,
        min: usize,
    },
    #[error("degenerate transform from {inliers} inliers ({reason}): the photos likely show different scenes or the matched points are clustered")]
    Degenerate { inliers: usize, reason: String },
    #[error("implausible alignment from {inliers} inliers: {reason}")]
    Implausible { inliers: usize, reason: String },
    #[error("photo of {width}x{height} px is too small to align")]
    TooSmall { width: u32, height: u32 },
    #[error("backend '{0}' is not available in this build (enable the cargo feature 'opencv')")]
    Unavailable(&'static str),
    #[error("OpenCV: {0}")]
    OpenCv(String),
}

/// Working-image downsampling factor for a photo.
pub fn work_factor(w: u32, h: u32, work_max_dim: u32) -> u32 {
    w.max(h)
        .div_ceil(work_max_dim.max(MIN_PHOTO_SIDE_PX))
        .max(1)
}

/// Align two grey photos of the same scene: find the before -> after pixel
/// transform (Section 2.5.1). `exclude` lists the block regions.
pub fn align(
    before: &GrayImage,
    after: &GrayImage,
    exclude: &Exclusion,
    params: &AlignParams,
) -> Result<Alignment, AlignError> {
    align_steps(before, after, exclude, params, &mut |_| {})
}

/// [`align`], reporting the end of each step (downsample, orb, match,
/// ransac, refine, lens) to `on_step`, so that the caller can time them.
pub fn align_steps(
    before: &GrayImage,
    after: &GrayImage,
    exclude: &Exclusion,
    params: &AlignParams,
    on_step: &mut dyn FnMut(&'static str),
) -> Result<Alignment, AlignError> {
    for img in [before, after] {
        let (w, h) = img.dimensions();
        if w < MIN_PHOTO_SIDE_PX || h < MIN_PHOTO_SIDE_PX {
            return Err(AlignError::TooSmall {
                width: w,
                height: h,
            });
        }
    }
    let al = match params.backend {
        Backend::Native => align_native(before, after, exclude, params, on_step),
        #[cfg(feature = "opencv")]
        Backend::OpenCv => opencv::align_opencv(before, after, exclude, params),
        #[cfg(not(feature = "opencv"))]
        Backend::OpenCv => Err(AlignError::Unavailable("opencv")),
    }?;
    check_plausible(&al, params.refine.enabled)?;
    Ok(al)
}

/// The plausibility of a found alignment ([`MAX_PAIR_SCALE_CHANGE`],
/// [`MAX_RESIDUAL_PX`] when the correspondences were to be refined).
pub fn check_plausible(al: &Alignment, refined: bool) -> Result<(), AlignError> {
    let s = al.before_to_after.scale();
    let change = (s - 1.0).abs();
    if change.is_nan() || change > MAX_PAIR_SCALE_CHANGE {
        return Err(AlignError::Implausible {
            inliers: al.inliers,
            reason: format!(
                "the after photo is at scale {s:.4} of the before photo (limit 1 +- {MAX_PAIR_SCALE_CHANGE}): \
                 the two photos of a pair come from one fixed camera; take both with the same camera, \
                 distance and zoom, and do not resize either"
            ),
        });
    }
    if refined && (al.residual_px.is_nan() || al.residual_px > MAX_RESIDUAL_PX) {
        return Err(AlignError::Implausible {
            inliers: al.inliers,
            reason: format!(
                "the residual of the fit is {:.3} px RMS (limit {MAX_RESIDUAL_PX} px; a pair of one camera \
                 aligns to 0.02-0.1 px, {} of the correspondences were refined): the photos do not map \
                 onto each other by one similarity; check that both show the same scene from the same \
                 camera, unmoved and not resampled",
                al.residual_px, al.refined
            ),
        });
    }
    Ok(())
}

/// Check the estimated transform and the spread of its support.
pub(crate) fn check_transform(
    t: &Affine2,
    inlier_pts: &[[f64; 2]],
    size: (u32, u32),
    params: &AlignParams,
) -> Result<(), AlignError> {
    let n = inlier_pts.len();
    let s = t.scale();
    let [lo, hi] = params.ransac.scale_range;
    if t.det().is_nan() || t.det() <= 0.0 || !s.is_finite() || s < lo || s > hi {
        return Err(AlignError::Degenerate {
            inliers: n,
            reason: format!("scale {s:.3} outside [{lo}, {hi}] or a reflection"),
        });
    }
    if params.ransac.model == Model::Affine {
        let [[a, b, _], [c, d, _]] = t.m;
        let s1 = (a * a + c * c).sqrt();
        let s2 = (b * b + d * d).sqrt();
        if s1 / s2 > MAX_ANISOTROPY || s2 / s1 > MAX_ANISOTROPY {
            return Err(AlignError::Degenerate {
                inliers: n,
                reason: format!("anisotropic scales {s1:.3} and {s2:.3}"),
            });
        }
    }
    // Spread of the support: standard deviation of the inlier positions.
    let m = inlier_pts
        .iter()
        .fold([0.0, 0.0], |a, p| [a[0] + p[0], a[1] + p[1]]);
    let m = [m[0] / n as f64, m[1] / n as f64];
    let var = inlier_pts
        .iter()
        .map(|p| (p[0] - m[0]).powi(2) + (p[1] - m[1]).powi(2))
        .sum::<f64>()
        / n as f64;
    let diag = ((size.0 as f64).powi(2) + (size.1 as f64).powi(2)).sqrt();
    if var.sqrt() < MIN_SUPPORT_SPREAD_FRAC * diag {
        return Err(AlignError::Degenerate {
            inliers: n,
            reason: format!(
                "inliers clustered within {:.0} px of a {:.0} px diagonal",
                var.sqrt(),
                diag
            ),
        });
    }
    Ok(())
}

fn align_native(
    before: &GrayImage,
    after: &GrayImage,
    exclude: &Exclusion,
    params: &AlignParams,
    on_step: &mut dyn FnMut(&'static str),
) -> Result<Alignment, AlignError> {
    let mut lap = |name: &'static str| on_step(name);
    let ex_b = Exclusion::grown(&exclude.before, params.exclude_grow);
    let ex_a = Exclusion::grown(&exclude.after, params.exclude_grow);
    let fb = work_factor(before.width(), before.height(), params.work_max_dim);
    let fa = work_factor(after.width(), after.height(), params.work_max_dim);
    let wb = warp::downsample_box(before, fb);
    let wa = warp::downsample_box(after, fa);
    let (fbf, faf) = (fb as f64, fa as f64);
    lap("downsample");
    let (kb, db) = orb::detect(&wb, &params.orb, &|p| {
        !Exclusion::hits(&ex_b, transform::from_level(p, fbf))
    });
    let (ka, da) = orb::detect(&wa, &params.orb, &|p| {
        !Exclusion::hits(&ex_a, transform::from_level(p, faf))
    });
    lap("orb");
    if kb.len() < params.min_inliers || ka.len() < params.min_inliers {
        return Err(AlignError::TooFewKeypoints {
            before: kb.len(),
            after: ka.len(),
        });
    }
    let pb: Vec<[f64; 2]> = kb
        .iter()
        .map(|k| transform::from_level(k.pos, fbf))
        .collect();
    let pa: Vec<[f64; 2]> = ka
        .iter()
        .map(|k| transform::from_level(k.pos, faf))
        .collect();
    let matches = orb::match_descriptors(&db, &da, &params.matching);
    lap("match");
    let src: Vec<[f64; 2]> = matches.iter().map(|m| pb[m.a]).collect();
    let dst: Vec<[f64; 2]> = matches.iter().map(|m| pa[m.b]).collect();
    let mut debug = MatchDebug {
        before_kp: pb.clone(),
        after_kp: pa.clone(),
        matches: matches.iter().map(|m| [m.a, m.b]).collect(),
        inlier: vec![false; matches.len()],
    };
    let too_few = |inliers: usize| AlignError::TooFewInliers {
        matches: matches.len(),
        inliers,
        min: params.min_inliers,
    };
    if matches.len() < params.min_inliers {
        return Err(too_few(0));
    }
    let f = fbf.max(faf);
    let rp = RansacParams {
        threshold: params.ransac.threshold * f,
        min_sample_separation: params.ransac.min_sample_separation * f,
        ..params.ransac.clone()
    };
    let fit = ransac::ransac(&src, &dst, &rp).ok_or_else(|| too_few(0))?;
    if fit.n_inliers < params.min_inliers {
        return Err(too_few(fit.n_inliers));
    }
    debug.inlier = fit.inliers.clone();
    lap("ransac");
    let inl_pts: Vec<[f64; 2]> = src
        .iter()
        .zip(&fit.inliers)
        .filter(|(_, &f)| f)
        .map(|(p, _)| *p)
        .collect();
    check_transform(&fit.transform, &inl_pts, before.dimensions(), params)?;
    let mut transform = fit.transform;
    let mut residual = fit.rms;
    let mut refined = 0;
    let (w, h) = before.dimensions();
    let mut candidates = Vec::new();
    if params.refine.enabled {
        let coarse = (fb == fa).then_some(refine::Coarse {
            factor: fb,
            before: &wb,
            after: &wa,
        });
        if let Some(r) = refine::refine(
            before,
            after,
            coarse,
            &fit.transform,
            &inl_pts,
            params.ransac.model,
            &params.refine,
        ) {
            let pts: Vec<[f64; 2]> = r.pairs.iter().map(|p| p.0).collect();
            if check_transform(&r.transform, &pts, before.dimensions(), params).is_ok() {
                transform = r.transform;
                residual = r.rms;
                refined = r.used;
                candidates = r.candidates;
            }
        }
        lap("refine");
    }
    let mut lens = LensEstimate::pinhole(params.lens.mode, w, h, None);
    if params.lens.mode == LensMode::Radial {
        let skip = if params.ransac.model != Model::Similarity {
            Some("no lens estimated: the lens model goes with the similarity model only".into())
        } else if before.dimensions() != after.dimensions() {
            Some("no lens estimated: the photos differ in size, so they do not share one lens centre".into())
        } else if candidates.is_empty() {
            Some("no lens estimated: no sub-pixel refined correspondences".into())
        } else {
            None
        };
        match skip {
            Some(n) => lens.note = Some(n),
            None => {
                let (est, fallback) = estimate_lens(&candidates, &transform, w, h, params);
                if let Some(f) = fallback {
                    transform = f.map.similarity;
                    residual = f.rms;
                    refined = f.used;
                }
                lens = est;
            }
        }
        lap("lens");
    }
    Ok(Alignment {
        before_to_after: transform,
        lens,
        backend: Backend::Native,
        keypoints: [kb.len(), ka.len()],
        matches: matches.len(),
        inliers: fit.n_inliers,
        refined,
        residual_px: residual,
        debug,
        stage_wall_s: Vec::new(),
    })
}

/// The joint lens + similarity fit on the refined correspondences and the
/// decision whether to use it: `(estimate, Some(fit))` when k1 is used.
fn estimate_lens(
    candidates: &[([f64; 2], [f64; 2])],
    similarity: &Affine2,
    w: u32,
    h: u32,
    params: &AlignParams,
) -> (LensEstimate, Option<lens::LensFit>) {
    let geom = RadialLens::centred(0.0, w, h);
    let lp = &params.lens;
    let mut est = LensEstimate::pinhole(lp.mode, w, h, None);
    let Some(f) = lens::fit_radial(candidates, similarity, geom.centre_px, geom.radius_px, lp)
    else {
        est.note = Some(format!(
            "lens fit failed on {} correspondences: k1 = 0 (similarity only)",
            candidates.len()
        ));
        return (est, None);
    };
    let (k1, se) = (f.map.lens.k1, f.k1_se);
    est.k1_estimate = k1;
    est.k1_se = se;
    let pts: Vec<[f64; 2]> = f.pairs.iter().map(|p| p.0).collect();
    if !(k1.abs() <= lp.max_abs_k1 && se.is_finite()) {
        est.note = Some(format!(
            "lens fit gave k1 = {k1:.3e} +- {se:.1e}, outside |k1| <= {}: k1 = 0 (similarity only)",
            lp.max_abs_k1
        ));
        return (est, None);
    }
    if check_transform(&f.map.similarity, &pts, (w, h), params).is_err() {
        est.note = Some("lens fit gave a degenerate similarity: k1 = 0 (similarity only)".into());
        return (est, None);
    }
    if k1.abs() < lp.min_sigmas * se {
        est.note = Some(format!(
            "k1 = {k1:.2e} +- {se:.1e} is within {} standard errors of 0 (no distortion, or too little camera motion to tell): k1 = 0 (similarity only)",
            lp.min_sigmas
        ));
        return (est, None);
    }
    est.used = true;
    est.lens = f.map.lens;
    est.note = Some(format!(
        "radial lens distortion k1 = {k1:.3e} +- {se:.1e} (centred principal point, R = half diagonal) estimated with the similarity on {} correspondences",
        f.used
    ));
    (est, Some(f))
}

/// RMS distance (px) between two before -> after pixel maps over a set of
/// before-photo points (e.g. the block region).
pub fn rms_map_difference(
    a: &dyn Fn([f64; 2]) -> [f64; 2],
    b: &dyn Fn([f64; 2]) -> [f64; 2],
    pts: &[[f64; 2]],
) -> f64 {
    if pts.is_empty() {
        return f64::NAN;
    }
    let ss: f64 = pts
        .iter()
        .map(|p| {
            let (u, v) = (a(*p), b(*p));
            (u[0] - v[0]).powi(2) + (u[1] - v[1]).powi(2)
        })
        .sum();
    (ss / pts.len() as f64).sqrt()
}

/// RMS distance (px) between two before -> after transforms over a set of
/// before-photo points (e.g. the block region): the alignment error measure
/// of the benchmark.
pub fn rms_difference(a: &Affine2, b: &Affine2, pts: &[[f64; 2]]) -> f64 {
    if pts.is_empty() {
        return f64::NAN;
    }
    let ss: f64 = pts
        .iter()
        .map(|p| {
            let (u, v) = (a.apply(*p), b.apply(*p));
            (u[0] - v[0]).powi(2) + (u[1] - v[1]).powi(2)
        })
        .sum();
    (ss / pts.len() as f64).sqrt()
}

/// Debug image like Fig. 10: before and after side by side (grey,
/// downsampled so the pair is at most `max_width` px wide), all keypoints as
/// grey circles, matched keypoints as blue circles and the RANSAC inlier
/// matches as orange lines (at most ~[`MAX_INLIER_LINES`] of them, evenly
/// picked).
pub fn match_image(
    before: &GrayImage,
    after: &GrayImage,
    al: &Alignment,
    max_width: u32,
) -> RgbImage {
    use imageproc::drawing::{draw_hollow_circle_mut, draw_line_segment_mut};
    let total = before.width() + after.width();
    let f = total.div_ceil(max_width.max(MIN_PHOTO_SIDE_PX)).max(1);
    let (b, a) = (
        warp::downsample_box(before, f),
        warp::downsample_box(after, f),
    );
    let h = b.height().max(a.height());
    let mut img = RgbImage::new(b.width() + a.width(), h);
    for (x, y, p) in b.enumerate_pixels() {
        img.put_pixel(x, y, Rgb([p[0], p[0], p[0]]));
    }
    let off = b.width() as f32;
    for (x, y, p) in a.enumerate_pixels() {
        img.put_pixel(x + b.width(), y, Rgb([p[0], p[0], p[0]]));
    }
    let ff = f as f64;
    let to = |p: [f64; 2], dx: f32| {
        let q = transform::to_level(p, ff);
        (q[0] as f32 + dx, q[1] as f32)
    };
    let grey = Rgb([150, 150, 150]);
    let blue = Rgb([40, 110, 255]);
    let orange = Rgb([255, 140, 0]);
    for p in &al.debug.before_kp {
        let (x, y) = to(*p, 0.0);
        draw_hollow_circle_mut(&mut img, (x as i32, y as i32), KEYPOINT_CIRCLE_PX, grey);
    }
    for p in &al.debug.after_kp {
        let (x, y) = to(*p, off);
        draw_hollow_circle_mut(&mut img, (x as i32, y as i32), KEYPOINT_CIRCLE_PX, grey);
    }
    for [i, j] in &al.debug.matches {
        let (x, y) = to(al.debug.before_kp[*i], 0.0);
        draw_hollow_circle_mut(&mut img, (x as i32, y as i32), MATCH_CIRCLE_PX, blue);
        let (x, y) = to(al.debug.after_kp[*j], off);
        draw_hollow_circle_mut(&mut img, (x as i32, y as i32), MATCH_CIRCLE_PX, blue);
    }
    let n_inl = al.debug.inlier.iter().filter(|&&f| f).count();
    let every = n_inl.div_ceil(MAX_INLIER_LINES).max(1);
    let mut k = 0usize;
    for ([i, j], &inl) in al.debug.matches.iter().zip(&al.debug.inlier) {
        if inl {
            k += 1;
            if !k.is_multiple_of(every) {
                continue;
            }
            let s = to(al.debug.before_kp[*i], 0.0);
            let e = to(al.debug.after_kp[*j], off);
            draw_line_segment_mut(&mut img, s, e, orange);
        }
    }
    img
}

#[cfg(test)]
mod tests {
    use super::*;

    fn found(scale: f64, residual_px: f64) -> Alignment {
        Alignment {
            before_to_after: Affine2 {
                m: [[scale, 0.0, 3.0], [0.0, scale, -2.0]],
            },
            lens: LensEstimate::pinhole(LensMode::None, 1250, 800, None),
            backend: Backend::Native,
            keypoints: [900, 900],
            matches: 700,
            inliers: 600,
            refined: 200,
            residual_px,
            debug: MatchDebug::default(),
            stage_wall_s: Vec::new(),
        }
    }

    #[test]
    fn a_scale_change_or_a_large_residual_is_implausible() {
        assert!(check_plausible(&found(1.012, 0.029), true).is_ok());
        assert!(check_plausible(&found(0.98, 0.1), true).is_ok());
        let e = check_plausible(&found(1.9856, 0.03), true)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("scale 1.9856") && e.contains("limit 1 +- 0.1"),
            "{e}"
        );
        let e = check_plausible(&found(1.01, 5.61), true)
            .unwrap_err()
            .to_string();
        assert!(e.contains("5.610 px") && e.contains("limit 1 px"), "{e}");
        // Without the sub-pixel refinement the residual is that of the
        // pyramid keypoints and is not held to the refined limit.
        assert!(check_plausible(&found(1.01, 1.5), false).is_ok());
    }

    #[test]
    fn degenerate_transforms_are_errors_naming_the_inliers() {
        let p = AlignParams::default();
        let spread: Vec<[f64; 2]> = (0..40)
            .map(|k| [(k % 8) as f64 * 100.0, (k / 8) as f64 * 100.0])
            .collect();
        let ok = Affine2::similarity(1.01, 0.02, 3.0, 4.0);
        assert!(check_transform(&ok, &spread, (1000, 800), &p).is_ok());
        let big = Affine2::similarity(3.0, 0.0, 0.0, 0.0);
        let e = check_transform(&big, &spread, (1000, 800), &p).unwrap_err();
        assert!(
            matches!(e, AlignError::Degenerate { inliers: 40, .. }),
            "{e}"
        );
        assert!(e.to_string().contains("40 inliers"), "{e}");
        let mirror = Affine2 {
            m: [[-1.0, 0.0, 0.0], [0.0, 1.0, 0.0]],
        };
        assert!(check_transform(&mirror, &spread, (1000, 800), &p).is_err());
        let clustered: Vec<[f64; 2]> = (0..40)
            .map(|k| [500.0 + (k % 3) as f64, 400.0 + (k % 5) as f64])
            .collect();
        let e = check_transform(&ok, &clustered, (1000, 800), &p).unwrap_err();
        assert!(e.to_string().contains("clustered"), "{e}");
    }
}
