//! Step 6b of the robust chain: which points take the chroma edge.

use super::adaptive::{adaptive_widths, smooth_points_adaptive};
use super::bicubic::sample;
use super::closed_polyline::bridge_unmeasured;
use super::edge::{outward_normals, refine_edges_skip};
use super::top::TopLine;
use super::RobustParams;
use crate::photo::chroma::{ChromaCue, CHROMA_MIN_SNR};
use crate::photo::region::{fill_holes_bool, keep_component};
use crate::photo::{gaussian_rows, GrayF32};

/// Where the two sides of an edge are sampled along the normal, in model
/// sigmas: beyond the blurred step (which reaches about 2 sigma), close
/// enough that a shadow ramp has not yet changed the level much.
const SIDE_SAMPLES: [f64; 3] = [2.0, 3.0, 4.0];
/// Half-width of the majority vote along the contour, vertices.
const MAJORITY_HALF: i64 = 10;
/// Luma Weber contrast below which the chroma edge is taken (the luma edge
/// would be displaced more than twice as much as the chroma edge).
const MAX_LUMA_WEBER: f64 = 0.5;

/// Sums of `img` at [`SIDE_SAMPLES`] model sigmas inside and outside `p`
/// along the outward normal `nr`: `(inside, outside)`.
fn side_sums(img: &GrayF32, p: [f64; 2], nr: [f64; 2], model_sigma: f64) -> (f64, f64) {
    let (mut a, mut b) = (0.0, 0.0);
    for k in SIDE_SAMPLES {
        let t = k * model_sigma;
        a += sample(img, p[0] - t * nr[0], p[1] - t * nr[1]);
        b += sample(img, p[0] + t * nr[0], p[1] + t * nr[1]);
    }
    (a, b)
}

/// Median chroma contrast-to-noise of the points `at`: the chroma feature's
/// mean at 2, 3, 4 `model_sigma` outside minus inside along the outward
/// normal (as in `chroma_edge_points`), over the feature noise. NaN if no
/// point is used.
pub(super) fn chroma_cnr(
    feature: &GrayF32,
    noise: f64,
    base: &[[f64; 2]],
    normals: &[[f64; 2]],
    at: &[bool],
    model_sigma: f64,
) -> f64 {
    let mut r: Vec<f64> = (0..base.len())
        .filter(|&i| at[i])
        .map(|i| {
            let (a, b) = side_sums(feature, base[i], normals[i], model_sigma);
            (b - a) / SIDE_SAMPLES.len() as f64 / noise.max(1e-12)
        })
        .collect();
    if r.is_empty() {
        return f64::NAN;
    }
    let k = r.len() / 2;
    *r.select_nth_unstable_by(k, |a, b| a.total_cmp(b)).1
}

/// Which contour points take their edge from the chroma feature (step 6b).
/// Along the outward normal at each base point, `L_in` / `L_out` are the
/// mean luma at 2, 3, 4 `model_sigma` inside / outside, and the chroma step
/// is the same difference of the chroma feature. Where a shadow ramp starts
/// at the edge, the outside is `S(t) B`; the gradient peak of a blurred step
/// `A` plus a ramp of slope `m` is displaced by `sigma^2 m / A`, and for the
/// luma `m / A = S' L_B / (S L_B - L_R)`, for the chroma feature (zero on the
/// rubber) `S' / S`: the luma's displacement is the chroma's divided by the
/// luma's Weber contrast `c_L = (L_out - L_in) / L_out`. A point takes the
/// chroma edge where `c_L < 1/2` (the luma edge would be displaced more than
/// twice as much) and the chroma step is above `CHROMA_MIN_SNR` times the
/// chroma noise; elsewhere the luma keeps its finer resolution (chroma is
/// often subsampled by JPEG and demosaicing). The decision is a majority over
/// +-10 vertices, so that it does not flicker along the contour.
pub(super) fn chroma_edge_points(
    luma: &GrayF32,
    cue: &ChromaCue,
    base: &[[f64; 2]],
    normals: &[[f64; 2]],
    model_sigma: f64,
) -> Vec<bool> {
    let n = base.len();
    let means = |img: &GrayF32, i: usize| -> (f64, f64) {
        let (a, b) = side_sums(img, base[i], normals[i], model_sigma);
        let k = SIDE_SAMPLES.len() as f64;
        (a / k, b / k)
    };
    let raw: Vec<bool> = (0..n)
        .map(|i| {
            let (l_in, l_out) = means(luma, i);
            let (f_in, f_out) = means(&cue.feature, i);
            let weber = if l_out > 0.0 {
                (l_out - l_in) / l_out
            } else {
                0.0
            };
            weber < MAX_LUMA_WEBER && f_out - f_in > CHROMA_MIN_SNR * cue.feature_noise
        })
        .collect();
    let half = MAJORITY_HALF;
    (0..n as i64)
        .map(|i| {
            let k = (-half..=half)
                .filter(|&j| raw[(i + j).rem_euclid(n as i64) as usize])
                .count() as i64;
            2 * k > 2 * half + 1
        })
        .collect()
}

/// Below the top line, region pixels at least this many px (plus
/// [`CHROMA_TOP_MARGIN_SIGMAS`] edge sigmas) down are trimmed by chroma: the
/// blur zone of the glue and mount above is not board.
const CHROMA_TOP_MARGIN_PX: f64 = 2.0;
/// The blur part of the chroma trim's margin below the top, edge sigmas.
const CHROMA_TOP_MARGIN_SIGMAS: f64 = 4.0;

/// Step 4b: board pixels that a shadow made as dark as the rubber leave the
/// region (see `chroma.rs`); below the blur zone of the glue. The ratio
/// weighs a mixed edge pixel by its brightness, so on a bright (unshadowed)
/// board it calls pixels with up to ~3/4 rubber coverage board: the trimmed
/// region grows back by one pixel (4-neighbours) within the luma region,
/// which leaves unshadowed edges as they were and removes all but one pixel
/// of a shadow joined to the block. Nothing changes if the seed would leave.
pub(super) fn trim_board(
    region: &mut [bool],
    cue: &ChromaCue,
    top: &TopLine,
    seed_i: usize,
    [rwu, rhu]: [usize; 2],
    rp: &RobustParams,
) {
    let margin = CHROMA_TOP_MARGIN_PX + CHROMA_TOP_MARGIN_SIGMAS * rp.edge_sigma_px as f64;
    let mut trimmed = region.to_vec();
    for (r, row) in trimmed.chunks_exact_mut(rwu).enumerate() {
        for (c, v) in row.iter_mut().enumerate() {
            if *v && r as f64 >= top.at(c as f64) + margin && cue.board_like(r * rwu + c) {
                *v = false;
            }
        }
    }
    if !trimmed[seed_i] {
        return;
    }
    keep_component(&mut trimmed, rwu, rhu, seed_i);
    let mut grown = trimmed.clone();
    for r in 0..rhu {
        for c in 0..rwu {
            let i = r * rwu + c;
            if region[i] && !trimmed[i] {
                let near = (c > 0 && trimmed[i - 1])
                    || (c + 1 < rwu && trimmed[i + 1])
                    || (r > 0 && trimmed[i - rwu])
                    || (r + 1 < rhu && trimmed[i + rwu]);
                grown[i] = near;
            }
        }
    }
    fill_holes_bool(&mut grown, rwu, rhu);
    region.copy_from_slice(&grown);
}

/// Outward normals with a row component at least this are on the bottom
/// (within 26 deg of straight down), where the chroma feature is first
/// averaged along the rows.
const BOTTOM_ROWS_NORMAL_MIN: f64 = 0.9;
/// Row averaging of the chroma feature along the bottom, in particle radii
/// (~0.1 mm; at least 1 px): for a straight edge this only widens the blur
/// across it symmetrically (by sigma sin(slope)), for the gently curved
/// bottom (radius >= tens of mm) the shift sigma^2 / 2R is below 0.01 px.
const ROW_AVERAGING_PER_RADIUS: f64 = 0.1;
/// Widest smoothing of the chroma offsets along the contour, in particle
/// radii (~0.25 mm): the chroma feature is noisier than the luma.
const MAX_OFFSET_SMOOTHING_PER_RADIUS: f64 = 0.25;

/// Step 6b: where the luma has no usable step but the chroma feature has,
/// the edge is placed on the chroma feature.
pub(super) struct ChromaPass<'a> {
    pub cue: &'a ChromaCue,
    /// Smoothed ROI luma.
    pub luma: &'a GrayF32,
    /// Base outline (where to look).
    pub base: &'a [[f64; 2]],
    /// Blur of a sharp edge after the smoothing, px.
    pub model_sigma: f64,
    /// Half-width of the particle opening, px.
    pub particle_radius_px: usize,
    pub params: &'a RobustParams,
}

impl ChromaPass<'_> {
    /// Replace the luma edge points by chroma edge points where the chroma
    /// edge is needed (`chroma_edge_points`), then bridge the unmeasured
    /// runs again between the merged measured points. Returns, per point,
    /// whether it was placed on the chroma feature.
    pub fn apply(
        &self,
        occluded: &dyn Fn([f64; 2], [f64; 2]) -> bool,
        refined: &mut [[f64; 2]],
        measured: &mut [bool],
    ) -> Vec<bool> {
        let base = self.base;
        let n = base.len();
        let normals = outward_normals(base);
        let need = chroma_edge_points(self.luma, self.cue, base, &normals, self.model_sigma);
        let skip: Vec<bool> = (0..n)
            .map(|i| !need[i] || occluded(base[i], normals[i]))
            .collect();
        let mut from_chroma = vec![false; n];
        if skip.iter().all(|&s| s) {
            return from_chroma;
        }
        let (cp, cm) = self.chroma_points(&normals, &skip);
        for i in 0..n {
            if need[i] {
                measured[i] = !skip[i] && cm[i];
                if measured[i] {
                    refined[i] = cp[i];
                    from_chroma[i] = true;
                }
            }
        }
        bridge_unmeasured(refined, measured);
        from_chroma
    }

    /// Edge points on the chroma feature (row-averaged along the bottom),
    /// then the curvature-adaptive second pass along the edge over them
    /// (see `smooth_points_adaptive`); noise level and bias budget come from
    /// the chroma contrast-to-noise of these points.
    fn chroma_points(&self, normals: &[[f64; 2]], skip: &[bool]) -> (Vec<[f64; 2]>, Vec<bool>) {
        let (base, rp, cue) = (self.base, self.params, self.cue);
        let n = base.len();
        let prad = self.particle_radius_px as f64;
        let sa = (ROW_AVERAGING_PER_RADIUS * prad).max(1.0) as f32;
        let feat = gaussian_rows(&cue.feature, sa);
        let max_smoothing = (MAX_OFFSET_SMOOTHING_PER_RADIUS * prad).max(rp.offset_smoothing_px);
        let bottom = |i: usize| normals[i][1] >= BOTTOM_ROWS_NORMAL_MIN;
        let skip_h: Vec<bool> = (0..n).map(|i| skip[i] || !bottom(i)).collect();
        let skip_o: Vec<bool> = (0..n).map(|i| skip[i] || bottom(i)).collect();
        let refine = |img: &GrayF32, sk: &[bool]| {
            refine_edges_skip(
                img,
                base,
                rp.edge_search_px,
                rp.offset_smoothing_px,
                max_smoothing,
                self.model_sigma,
                sk,
            )
        };
        let (cp_h, cm_h) = refine(&feat, &skip_h);
        let (mut cp, mut cm) = refine(&cue.feature, &skip_o);
        for i in 0..n {
            if !skip_h[i] {
                cp[i] = cp_h[i];
                cm[i] = cm_h[i];
            }
        }
        let use_pt: Vec<bool> = (0..n).map(|i| !skip[i] && cm[i]).collect();
        let cnr = chroma_cnr(
            &cue.feature,
            cue.feature_noise,
            base,
            normals,
            &use_pt,
            self.model_sigma,
        );
        let sig_min = rp.offset_smoothing_px.max(1.0);
        let sig_cap = prad.max(rp.offset_smoothing_px);
        if let Some((sig_max, tol)) = adaptive_widths(cnr, self.model_sigma, sig_min, sig_cap) {
            let xs: Vec<f64> = (0..n)
                .map(|i| if use_pt[i] { cp[i][0] } else { f64::NAN })
                .collect();
            let ys: Vec<f64> = (0..n)
                .map(|i| if use_pt[i] { cp[i][1] } else { f64::NAN })
                .collect();
            let sp = smooth_points_adaptive(&xs, &ys, sig_min, sig_max, tol);
            for i in 0..n {
                if use_pt[i] {
                    cp[i] = sp[i];
                }
            }
        }
        (cp, cm)
    }
}
