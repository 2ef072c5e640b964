//! Step 6 of the robust chain: sub-pixel edge placement along the normals.

use super::closed_polyline::bridge_unmeasured;
use super::edge_peak::{grid_edge, peak_along};
use super::step_ramp::StepRampModel;
use crate::photo::GrayF32;

/// Sub-pixel edge placement (step 6) for a closed, world-CCW polyline `base`
/// in the coordinates of `smoothed`: returns the refined points and, per
/// point, whether it was measured (`false`: bridged from its neighbours).
/// `occluded(p, n)` tells which base points must not be measured.
pub fn refine_edges(
    smoothed: &GrayF32,
    base: &[[f64; 2]],
    search_px: f64,
    offset_smoothing: f64,
    model_sigma: f64,
    occluded: &dyn Fn([f64; 2], [f64; 2]) -> bool,
) -> (Vec<[f64; 2]>, Vec<bool>) {
    let normals = outward_normals(base);
    let skip: Vec<bool> = base
        .iter()
        .zip(&normals)
        .map(|(&p, &nr)| occluded(p, nr))
        .collect();
    refine_edges_skip(
        smoothed,
        base,
        search_px,
        offset_smoothing,
        offset_smoothing,
        model_sigma,
        &skip,
    )
}

/// Outward unit normals of a closed, world-CCW polyline in image
/// coordinates (central differences).
pub(super) fn outward_normals(base: &[[f64; 2]]) -> Vec<[f64; 2]> {
    let n = base.len();
    (0..n)
        .map(|i| {
            let a = base[(i + n - 1) % n];
            let b = base[(i + 1) % n];
            let (tc, tr) = (b[0] - a[0], b[1] - a[1]);
            let l = (tc * tc + tr * tr).sqrt().max(1e-12);
            // Outward normal of a world-CCW contour in image coordinates.
            [-tr / l, tc / l]
        })
        .collect()
}

/// Edge search of pass 1: samples along the normal, px.
const PASS1_STEP_PX: f64 = 0.5;
/// Pass-1 peaks weaker than this share of the median edge strength are
/// not edges (print, marks, the glue's edge above the top).
const MIN_RELATIVE_STRENGTH: f64 = 0.25;
/// Normals with a row component above this (not pointing up more than
/// ~45 deg) count for the median edge strength (the bright glue above the
/// top would dominate it).
const STRENGTH_NORMAL_MIN: f64 = -0.7;
/// Half-width of the running median of the pass-1 offsets, vertices: a
/// run of up to 7 outliers among 15 is rejected.
const RUNNING_MEDIAN_HALF: i64 = 7;
/// Target scatter of the smoothed offsets when the smoothing adapts to the
/// noise, px.
const OFFSET_NOISE_TARGET_PX: f64 = 0.1;
/// Fewest second differences for the adaptive smoothing's noise estimate.
const MIN_NOISE_SAMPLES: usize = 10;
/// Kink model, wide fit: window half-width, sample spacing, reach of the
/// edge candidates and their spacing, px. It finds the kink even when the
/// region reaches well into the shadow.
const WIDE_FIT_PX: [f64; 4] = [16.0, 1.0, 12.0, 0.5];
/// Kink model, narrow fit around the wide fit's edge (same order as
/// [`WIDE_FIT_PX`]): places the kink.
const NARROW_FIT_PX: [f64; 4] = [6.0, 0.5, 2.0, 0.25];
/// A profile is kink-dominated when the fitted step is below this many
/// model sigmas times the ramp slope (the ramp dominates the step over two
/// blur widths and more).
const KINK_STEP_PER_RAMP_SIGMAS: f64 = 5.0;

/// [`refine_edges`] with the points not to measure given per index.
#[allow(clippy::too_many_arguments)]
pub(super) fn refine_edges_skip(
    smoothed: &GrayF32,
    base: &[[f64; 2]],
    search_px: f64,
    offset_smoothing: f64,
    max_smoothing: f64,
    model_sigma: f64,
    skip: &[bool],
) -> (Vec<[f64; 2]>, Vec<bool>) {
    let n = base.len();
    let normals = outward_normals(base);
    let (kink, fitted) = kink_fits(smoothed, base, &normals, model_sigma, skip);
    let tm = pass1(smoothed, base, &normals, search_px, skip, &kink);
    // Pass 2: on the pixel grid near the pass-1 position (no interpolation).
    let mut d2 = vec![f64::NAN; n];
    for i in 0..n {
        if tm[i].is_nan() {
            continue;
        }
        let nr = normals[i];
        let p1 = [base[i][0] + tm[i] * nr[0], base[i][1] + tm[i] * nr[1]];
        if let Some(v) = grid_edge(smoothed, p1, nr) {
            d2[i] = (v[0] - base[i][0]) * nr[0] + (v[1] - base[i][1]) * nr[1];
        }
    }
    for i in 0..n {
        // Kink-dominated profiles, and those without a usable gradient peak
        // (a weak step on a shadow ramp), take the model's edge.
        if !kink[i].is_nan() || d2[i].is_nan() {
            d2[i] = fitted[i];
        }
    }
    let d = smooth_offsets(&d2, offset_smoothing, max_smoothing);
    let measured: Vec<bool> = d.iter().map(|v| !v.is_nan()).collect();
    let mut out: Vec<[f64; 2]> = (0..n)
        .map(|i| {
            if measured[i] {
                [
                    base[i][0] + d[i] * normals[i][0],
                    base[i][1] + d[i] * normals[i][1],
                ]
            } else {
                base[i]
            }
        })
        .collect();
    bridge_unmeasured(&mut out, &measured);
    (out, measured)
}

/// Kink edges (shadow as dark as the rubber at the edge): the step + ramp
/// model's edge offset per point (`fitted`), and the same where the ramp
/// dominates the step (`kink`; NaN elsewhere).
fn kink_fits(
    smoothed: &GrayF32,
    base: &[[f64; 2]],
    normals: &[[f64; 2]],
    model_sigma: f64,
    skip: &[bool],
) -> (Vec<f64>, Vec<f64>) {
    let n = base.len();
    let [wh, wd, wr, wc] = WIDE_FIT_PX;
    let [nh, nd, nr_, nc] = NARROW_FIT_PX;
    let wide = StepRampModel::new(model_sigma, wh, wd, wr, wc);
    let narrow = StepRampModel::new(model_sigma, nh, nd, nr_, nc);
    let mut kink = vec![f64::NAN; n];
    let mut fitted = vec![f64::NAN; n];
    for i in 0..n {
        if skip[i] {
            continue;
        }
        let nr = normals[i];
        if let Some((tw, _, _)) = wide.fit(smoothed, base[i], nr) {
            let q = [base[i][0] + tw * nr[0], base[i][1] + tw * nr[1]];
            if let Some((t0, b, m)) = narrow.fit(smoothed, q, nr) {
                fitted[i] = tw + t0;
                if m > 0.0 && b < KINK_STEP_PER_RAMP_SIGMAS * narrow.s * m {
                    kink[i] = tw + t0;
                }
            }
        }
    }
    (kink, fitted)
}

/// Pass 1: the strongest dark-to-bright derivative within +-`search_px`
/// along each normal (not at kink points), weak peaks dropped, then a
/// running median along the contour that rejects outliers. NaN where no
/// offset is found.
fn pass1(
    smoothed: &GrayF32,
    base: &[[f64; 2]],
    normals: &[[f64; 2]],
    search_px: f64,
    skip: &[bool],
    kink: &[f64],
) -> Vec<f64> {
    let n = base.len();
    let mut t1 = vec![f64::NAN; n];
    let mut strength = vec![0.0; n];
    for i in 0..n {
        if skip[i] || !kink[i].is_nan() {
            continue;
        }
        if let Some((t, d, edge)) = peak_along(
            smoothed,
            base[i],
            normals[i],
            -search_px,
            search_px,
            PASS1_STEP_PX,
        ) {
            if !edge {
                t1[i] = t;
                strength[i] = d;
            }
        }
    }
    let mut st: Vec<f64> = (0..n)
        .filter(|&i| strength[i] > 0.0 && normals[i][1] > STRENGTH_NORMAL_MIN)
        .map(|i| strength[i])
        .collect();
    st.sort_by(|a, b| a.partial_cmp(b).unwrap());
    let med_strength = if st.is_empty() { 0.0 } else { st[st.len() / 2] };
    for i in 0..n {
        if strength[i] < MIN_RELATIVE_STRENGTH * med_strength {
            t1[i] = f64::NAN;
        }
    }
    let half = RUNNING_MEDIAN_HALF;
    let mut tm = vec![f64::NAN; n];
    let mut buf = Vec::with_capacity(2 * half as usize + 1);
    for i in 0..n as i64 {
        if t1[i as usize].is_nan() {
            continue;
        }
        buf.clear();
        for j in -half..=half {
            let v = t1[(i + j).rem_euclid(n as i64) as usize];
            if !v.is_nan() {
                buf.push(v);
            }
        }
        buf.sort_by(|a, b| a.partial_cmp(b).unwrap());
        tm[i as usize] = buf[buf.len() / 2];
    }
    tm
}

/// Smooth the offsets `d2` (NaN = none) along the contour over measured
/// neighbours with a Gaussian of `offset_smoothing` vertices. With
/// `max_smoothing` above `offset_smoothing` the width adapts to the noise
/// of the offsets: their scatter `sd` (from second differences of
/// neighbours, robust) is brought to about [`OFFSET_NOISE_TARGET_PX`] by a
/// Gaussian of `(sd / target)^2 / (2 sqrt(pi))` vertices (white noise
/// shrinks by the square root of that), within [offset_smoothing,
/// max_smoothing].
fn smooth_offsets(d2: &[f64], offset_smoothing: f64, max_smoothing: f64) -> Vec<f64> {
    let n = d2.len();
    let mut sig = offset_smoothing.max(0.0);
    if max_smoothing > sig {
        let mut r2: Vec<f64> = (0..n)
            .filter_map(|i| {
                let (a, b, c) = (d2[(i + n - 1) % n], d2[i], d2[(i + 1) % n]);
                (!(a.is_nan() || b.is_nan() || c.is_nan())).then(|| (b - 0.5 * (a + c)).abs())
            })
            .collect();
        if r2.len() >= MIN_NOISE_SAMPLES {
            r2.sort_by(|a, b| a.partial_cmp(b).unwrap());
            let sd = crate::photo::MAD_TO_SD * r2[r2.len() / 2] / 1.5f64.sqrt();
            let want = (sd / OFFSET_NOISE_TARGET_PX).powi(2) / (2.0 * std::f64::consts::PI.sqrt());
            sig = want.clamp(sig, max_smoothing);
        }
    }
    let mut d = d2.to_vec();
    if sig > 0.0 {
        let r = (3.0 * sig).ceil() as i64;
        for i in 0..n as i64 {
            if d2[i as usize].is_nan() {
                continue;
            }
            let (mut s, mut ws) = (0.0, 0.0);
            for j in -r..=r {
                let v = d2[(i + j).rem_euclid(n as i64) as usize];
                if !v.is_nan() {
                    let wgt = (-(j * j) as f64 / (2.0 * sig * sig)).exp();
                    s += wgt * v;
                    ws += wgt;
                }
            }
            d[i as usize] = s / ws;
        }
    }
    d
}
