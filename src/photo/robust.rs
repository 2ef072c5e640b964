//! The robust photo -> contour chain (the default method).
//!
//! Run literally on realistic photos the chain of Section 2.5.1 is fragile:
//! global histogram equalization stretches the dark block's few grey levels
//! over a wide range, so sensor noise inside the block exceeds the flood
//! tolerance of 0.01 and the flood fill stops after a few pixels; a lighting
//! gradient moves any global threshold (here the blue minimum 0.85) across the
//! edge; the level-0.9 iso-line of a Gaussian-blurred white mask sits inside
//! the block edge by an amount that depends on the blur; particles stuck to
//! the bottom and the glue layer under the mount become part of the contour.
//! This chain keeps the paper's idea (dark block, connected region from a
//! seed, iso-line with sub-pixel vertices) and changes each fragile step:
//!
//! 1. **Cheap downsampled detection, automatic seed** ([`detect_block`]): the
//!    photo is box-averaged to at most `coarse_max_side` px; Otsu's threshold
//!    and Otsu's threshold of the dark class (and of its dark class) are
//!    candidate splits; for each, the dark 4-connected components that do not
//!    touch the image border, fill at least half of their bounding box and
//!    have a plausible aspect ratio are candidates; the darkest split
//!    whose best component has at least 60 % of the largest candidate area
//!    wins (this separates the block from a dark board or a dark mount).
//!    The seed is the component's deepest point (chamfer distance maximum).
//!    Fixes: the hand-picked seed, and lets all further work run on a region
//!    of interest (ROI) around the block (speed).
//! 2. **Threshold that adapts to the local lighting** ([`local_threshold`]):
//!    a two-class (isodata / Ridler-Calvard) model in a moving window: the
//!    threshold at each place is the mean of the local dark-class and
//!    bright-class means, iterated three times from the global split,
//!    computed on the coarse grid with integral images and interpolated
//!    bilinearly. Fixes: vignetting, one-sided lighting gradients and a
//!    different board hue or brightness move a global threshold; the local
//!    mid-level follows them. Nothing is tuned to particular colours: both
//!    classes are measured in the image.
//! 3. **Connected region and hole filling** ([`fill_holes`]): the region is the
//!    4-connected set of below-threshold pixels (of the lightly smoothed ROI)
//!    that holds the seed; enclosed background pixels (specular spots, noise)
//!    are filled. Fixes: holes that would add inner contours and pull the
//!    region boundary.
//! 4. **Top surface** ([`detect_top_surface`]): the paper sets it by hand
//!    because the glue layer hides it. Here, over the central half of the
//!    block's columns the mean intensity profile is taken row by row; going
//!    up from the seed, the first row where the region covers less than half
//!    of these columns brackets the rubber -> glue/mount transition, and the
//!    top surface is the sub-pixel maximum of the upward brightening
//!    (parabolic fit to the profile derivative); if a thin bright layer (the
//!    glue) lies above, a least-squares fit of two blurred steps removes the
//!    pull of its upper edge. The region is cut there and the contour closes
//!    along that row; wall points within the blur zone of the glue
//!    (2 + 2 `edge_sigma_px` px) are replaced by the wall's vertical
//!    continuation. `--top-y` overrides the detection.
//! 5. **Particles stuck to the bottom** ([`remove_bottom_particles`]): the
//!    bottom profile `b(col)` (lowest region row per column) is opened with a
//!    flat 1-D structuring element of half-width `r = particle_radius_frac x
//!    block length` (about 1 mm on a 30 mm block). A flat opening keeps every
//!    straight, monotone or gently curved profile exactly (a hill of
//!    curvature radius R is lowered by at most r^2 / 2R) and removes every
//!    downward bump narrower than 2r. Runs of columns where the opening lowered
//!    the profile by at least `particle_min_height_px` are particles: the
//!    region below the opened profile is removed there and the edge points
//!    of those columns are not measured but bridged linearly between their
//!    neighbours. Documented limits: bumps wider than 2r or flatter than
//!    `particle_min_height_px` are kept; particles on the side walls are not
//!    treated.
//! 6. **Sub-pixel edge at the gradient peak** ([`refine_edges`]): the region
//!    boundary (marching squares on the binary region, resampled to 1 px and
//!    smoothed along the contour) only fixes where to look. Along each
//!    outward normal the smoothed photo (Gaussian `edge_sigma_px`, bicubic
//!    sampling) is differentiated; pass 1 takes the strongest dark-to-bright
//!    derivative within +-`edge_search_px`, a running median along the
//!    contour rejects outliers (print, marks); pass 2 takes the derivative
//!    maximum within +-2 px of that on the pixel grid, along the grid axis
//!    nearest to the normal, with a Gaussian sub-pixel fit (see
//!    `grid_edge`: no interpolation bias). For a straight edge blurred by any
//!    symmetric point-spread function the derivative peak is the edge itself,
//!    independent of the two intensities (no threshold bias); smooth shading
//!    and board texture move it by (their slope) / (curvature of the edge
//!    derivative), about 0.1 px for a 4 % texture next to the edge. The
//!    offsets along the normals are smoothed with a Gaussian of
//!    `offset_smoothing_px` along the contour (noise). Where a dark shadow
//!    makes the board next to the edge as dark as the rubber, the edge is a
//!    kink rather than a step; there the region's bottom is first pulled
//!    back to where the profile leaves the rubber level
//!    (`pull_bottom_out_of_shadow`) and a least-squares step + ramp model
//!    (`StepRampModel`) places the edge. Known limit: a shadow as dark as the
//!    rubber that fades over a mm or more still leaves errors of tenths of a
//!    mm (see the benchmark).
//!    Fixes: the 0.9-level bias of the paper chain, pixel staircase, noise.

use super::chroma::{chroma_cue, ChromaCue, CHROMA_MIN_SNR};
use super::draw;
use super::{
    fit_walls, gaussian, luma, marching_squares, signed_area_image, ContourError, ContourOutput,
    ContourParams, GrayF32, PixelContour,
};
use image::{GrayImage, RgbImage};
use std::time::Instant;

/// Parameters of the robust chain (see the module documentation).
#[derive(Debug, Clone, PartialEq)]
pub struct RobustParams {
    /// Longest side of the downsampled image used for detection, px.
    pub coarse_max_side: u32,
    /// Window radius of the local two-class threshold as a fraction of the
    /// block's smaller bounding-box side.
    pub window_frac: f64,
    /// Standard deviation of the smoothing before thresholding and edge
    /// placement, px.
    pub edge_sigma_px: f32,
    /// Region threshold as a fraction of the way from the local block level
    /// to the local background level (0.5 = isodata mid-level).
    pub region_level: f64,
    /// Half-width of the first (coarse) edge search along the normal, px.
    pub edge_search_px: f64,
    /// Half-width of the flat opening that removes bottom particles, as a
    /// fraction of the block's horizontal extent.
    pub particle_radius_frac: f64,
    /// Minimal height of a bump (px) to be treated as a particle.
    pub particle_min_height_px: f64,
    /// Standard deviation (in contour vertices, ~px) of the smoothing of the
    /// edge offsets along the contour.
    pub offset_smoothing_px: f64,
}

impl Default for RobustParams {
    fn default() -> Self {
        RobustParams {
            coarse_max_side: 640,
            window_frac: 0.35,
            edge_sigma_px: 1.0,
            region_level: 0.5,
            edge_search_px: 5.0,
            particle_radius_frac: 1.0 / 30.0,
            particle_min_height_px: 2.0,
            offset_smoothing_px: 1.5,
        }
    }
}

/// Result of the downsampled detection ([`detect_block`]).
#[derive(Debug, Clone)]
pub struct BlockDetection {
    /// Automatic seed (deepest point of the block), full-resolution `(col, row)`.
    pub seed_px: [f64; 2],
    /// Bounding box of the detected block, full resolution `[c0, r0, c1, r1]`.
    pub bbox_px: [u32; 4],
    /// Downsampling factor.
    pub factor: u32,
    /// Global split used (grey value in [0, 1]).
    pub threshold: f32,
    /// Downsampled grey image.
    pub coarse: GrayF32,
    /// Block component on the downsampled grid (255 inside).
    pub coarse_mask: GrayImage,
}

fn no_block(reason: impl Into<String>) -> ContourError {
    ContourError::NoBlock {
        reason: reason.into(),
    }
}

/// Box-average the luma of `img` by `f` x `f` blocks.
fn downsample(img: &RgbImage, f: u32) -> GrayF32 {
    let (w, h) = img.dimensions();
    let (cw, ch) = (w.div_ceil(f), h.div_ceil(f));
    let mut sum = vec![0f32; (cw * ch) as usize];
    let mut cnt = vec![0u32; (cw * ch) as usize];
    let raw = img.as_raw();
    for y in 0..h {
        let base = ((y / f) * cw) as usize;
        let row = &raw[(y * w * 3) as usize..((y + 1) * w * 3) as usize];
        for (x, p) in row.chunks_exact(3).enumerate() {
            let i = base + x / f as usize;
            sum[i] += 0.2125 * p[0] as f32 + 0.7154 * p[1] as f32 + 0.0721 * p[2] as f32;
            cnt[i] += 1;
        }
    }
    let data = sum
        .iter()
        .zip(&cnt)
        .map(|(s, &n)| s / (255.0 * n.max(1) as f32))
        .collect();
    GrayF32::from_raw(cw, ch, data).expect("size matches")
}

/// Otsu's threshold of the values `< below` in `[0, 1]` (256 bins); `None`
/// if fewer than two distinct bins are populated.
fn otsu(values: &[f32], below: f32) -> Option<f32> {
    let mut hist = [0f64; 256];
    let mut n = 0f64;
    for &v in values {
        if v < below {
            hist[((v.clamp(0.0, 1.0) * 255.0) as usize).min(255)] += 1.0;
            n += 1.0;
        }
    }
    if n < 2.0 || hist.iter().filter(|&&c| c > 0.0).count() < 2 {
        return None;
    }
    let total: f64 = hist.iter().enumerate().map(|(i, &c)| i as f64 * c).sum();
    let (mut wb, mut sb, mut best, mut best_t) = (0f64, 0f64, -1f64, 0usize);
    for (t, &c) in hist.iter().enumerate() {
        wb += c;
        if wb == 0.0 {
            continue;
        }
        let wf = n - wb;
        if wf == 0.0 {
            break;
        }
        sb += t as f64 * c;
        let mb = sb / wb;
        let mf = (total - sb) / wf;
        let between = wb * wf * (mb - mf) * (mb - mf);
        if between > best {
            best = between;
            best_t = t;
        }
    }
    // Class "dark" = bins <= best_t: split at the upper edge of that bin.
    Some((best_t as f32 + 1.0) / 255.0)
}

/// Per component: area, bbox `[c0, r0, c1, r1]`, touches the image border.
type ComponentStats = (usize, [usize; 4], bool);

/// 4-connected components of `mask` (true = foreground). Returns labels
/// (0 = background, k >= 1) and the stats of label k at index k - 1.
fn components(mask: &[bool], w: usize, h: usize) -> (Vec<u32>, Vec<ComponentStats>) {
    let mut lab = vec![0u32; w * h];
    let mut stats = Vec::new();
    let mut stack = Vec::new();
    for start in 0..w * h {
        if !mask[start] || lab[start] != 0 {
            continue;
        }
        let id = stats.len() as u32 + 1;
        let mut area = 0;
        let mut bb = [usize::MAX, usize::MAX, 0, 0];
        lab[start] = id;
        stack.push(start);
        while let Some(i) = stack.pop() {
            let (c, r) = (i % w, i / w);
            area += 1;
            bb[0] = bb[0].min(c);
            bb[1] = bb[1].min(r);
            bb[2] = bb[2].max(c);
            bb[3] = bb[3].max(r);
            let mut push = |j: usize| {
                if mask[j] && lab[j] == 0 {
                    lab[j] = id;
                    stack.push(j);
                }
            };
            if c > 0 {
                push(i - 1);
            }
            if c + 1 < w {
                push(i + 1);
            }
            if r > 0 {
                push(i - w);
            }
            if r + 1 < h {
                push(i + w);
            }
        }
        let border = bb[0] == 0 || bb[1] == 0 || bb[2] == w - 1 || bb[3] == h - 1;
        stats.push((area, bb, border));
    }
    (lab, stats)
}

/// Fill the holes of a binary mask: background pixels (4-connected) that
/// cannot be reached from the image border become foreground. Pure; 255 =
/// foreground.
pub fn fill_holes(mask: &GrayImage) -> GrayImage {
    let (w, h) = mask.dimensions();
    let mut m: Vec<bool> = mask.as_raw().iter().map(|&v| v > 0).collect();
    fill_holes_bool(&mut m, w as usize, h as usize);
    to_gray_image(&m, w, h)
}

fn to_gray_image(m: &[bool], w: u32, h: u32) -> GrayImage {
    GrayImage::from_raw(w, h, m.iter().map(|&b| if b { 255 } else { 0 }).collect())
        .expect("size matches")
}

fn fill_holes_bool(m: &mut [bool], w: usize, h: usize) {
    let mut reached = vec![false; w * h];
    let mut stack = Vec::new();
    for c in 0..w {
        for r in [0, h - 1] {
            let i = r * w + c;
            if !m[i] && !reached[i] {
                reached[i] = true;
                stack.push(i);
            }
        }
    }
    for r in 0..h {
        for c in [0, w - 1] {
            let i = r * w + c;
            if !m[i] && !reached[i] {
                reached[i] = true;
                stack.push(i);
            }
        }
    }
    while let Some(i) = stack.pop() {
        let (c, r) = (i % w, i / w);
        let mut go = |j: usize| {
            if !m[j] && !reached[j] {
                reached[j] = true;
                stack.push(j);
            }
        };
        if c > 0 {
            go(i - 1);
        }
        if c + 1 < w {
            go(i + 1);
        }
        if r > 0 {
            go(i - w);
        }
        if r + 1 < h {
            go(i + w);
        }
    }
    for (v, &rch) in m.iter_mut().zip(&reached) {
        if !rch {
            *v = true;
        }
    }
}

/// Keep only the 4-connected component of `m` containing `seed`.
fn keep_component(m: &mut [bool], w: usize, h: usize, seed: usize) {
    let mut keep = vec![false; w * h];
    if !m[seed] {
        m.iter_mut().for_each(|v| *v = false);
        return;
    }
    let mut stack = vec![seed];
    keep[seed] = true;
    while let Some(i) = stack.pop() {
        let (c, r) = (i % w, i / w);
        let mut go = |j: usize| {
            if m[j] && !keep[j] {
                keep[j] = true;
                stack.push(j);
            }
        };
        if c > 0 {
            go(i - 1);
        }
        if c + 1 < w {
            go(i + 1);
        }
        if r > 0 {
            go(i - w);
        }
        if r + 1 < h {
            go(i + w);
        }
    }
    m.copy_from_slice(&keep);
}

/// Downsampled block detection and automatic seed (step 1 of the module
/// documentation). Errors: all-black image, no contrast, no compact dark
/// region away from the image border.
pub fn detect_block(
    img: &RgbImage,
    p: &super::RobustParams,
) -> Result<BlockDetection, ContourError> {
    let (w, h) = img.dimensions();
    if w < 16 || h < 16 {
        return Err(no_block(format!("the image is only {w} x {h} px")));
    }
    let f = w.max(h).div_ceil(p.coarse_max_side.max(64)).max(1);
    let coarse = downsample(img, f);
    let (cw, ch) = (coarse.width() as usize, coarse.height() as usize);
    let vals = coarse.as_raw();
    let max = vals.iter().cloned().fold(0f32, f32::max);
    if max < 0.03 {
        return Err(ContourError::AllBlack { max: max as f64 });
    }
    let mut sorted = vals.clone();
    sorted.sort_by(|a, b| a.partial_cmp(b).unwrap());
    let (p1, p99) = (sorted[sorted.len() / 100], sorted[sorted.len() * 99 / 100]);
    if p99 - p1 < 0.03 {
        return Err(no_block(format!(
            "the image has no contrast (1st to 99th percentile grey {p1:.3} to {p99:.3})"
        )));
    }
    let mut thresholds = Vec::new();
    let mut below = 2.0f32;
    for _ in 0..3 {
        match otsu(vals, below) {
            Some(t) if t < below => {
                thresholds.push(t);
                below = t;
            }
            _ => break,
        }
    }
    // Per threshold: the best compact component not touching the border.
    let min_area = (0.002 * (cw * ch) as f64).max(16.0) as usize;
    let mut cands: Vec<(f32, usize, Vec<bool>, [usize; 4])> = Vec::new();
    for &t in &thresholds {
        let mask: Vec<bool> = vals.iter().map(|&v| v < t).collect();
        let (lab, stats) = components(&mask, cw, ch);
        let mut order: Vec<usize> = (0..stats.len())
            .filter(|&k| !stats[k].2 && stats[k].0 >= min_area)
            .collect();
        order.sort_by(|&a, &b| stats[b].0.cmp(&stats[a].0));
        let mut best: Option<(usize, Vec<bool>, [usize; 4])> = None;
        for &k in order.iter().take(3) {
            let bb = stats[k].1;
            let (bw, bh) = (bb[2] - bb[0] + 1, bb[3] - bb[1] + 1);
            let aspect = bw as f64 / bh as f64;
            if !(0.1..=20.0).contains(&aspect) {
                continue;
            }
            // Component with its holes filled, inside its bbox (+1 px frame).
            let (fw, fh) = (bw + 2, bh + 2);
            let mut sub = vec![false; fw * fh];
            for r in bb[1]..=bb[3] {
                for c in bb[0]..=bb[2] {
                    sub[(r - bb[1] + 1) * fw + (c - bb[0] + 1)] = lab[r * cw + c] == k as u32 + 1;
                }
            }
            fill_holes_bool(&mut sub, fw, fh);
            let filled = sub.iter().filter(|&&b| b).count();
            if (filled as f64) < 0.5 * (bw * bh) as f64 {
                continue;
            }
            if best.as_ref().map(|b| filled > b.0).unwrap_or(true) {
                best = Some((filled, sub, bb));
            }
        }
        if let Some((a, sub, bb)) = best {
            cands.push((t, a, sub, bb));
        }
    }
    let max_area = cands.iter().map(|c| c.1).max().ok_or_else(|| {
        no_block(format!(
            "no compact dark region away from the image border (grey splits tried: {})",
            thresholds
                .iter()
                .map(|t| format!("{t:.3}"))
                .collect::<Vec<_>>()
                .join(", ")
        ))
    })?;
    cands.sort_by(|a, b| a.0.partial_cmp(&b.0).unwrap());
    let chosen = cands
        .into_iter()
        .find(|c| c.1 as f64 >= 0.6 * max_area as f64)
        .expect("the largest candidate qualifies");
    let (threshold, _, sub, bb) = chosen;
    let (fw, fh) = (bb[2] - bb[0] + 3, bb[3] - bb[1] + 3);
    // Deepest point by a 3-4 chamfer distance transform.
    let big = u32::MAX / 4;
    let mut d: Vec<u32> = sub.iter().map(|&b| if b { big } else { 0 }).collect();
    for r in 1..fh - 1 {
        for c in 1..fw - 1 {
            let i = r * fw + c;
            if d[i] > 0 {
                let v = (d[i - 1] + 3)
                    .min(d[i - fw] + 3)
                    .min(d[i - fw - 1] + 4)
                    .min(d[i - fw + 1] + 4);
                d[i] = d[i].min(v);
            }
        }
    }
    for r in (1..fh - 1).rev() {
        for c in (1..fw - 1).rev() {
            let i = r * fw + c;
            if d[i] > 0 {
                let v = (d[i + 1] + 3)
                    .min(d[i + fw] + 3)
                    .min(d[i + fw + 1] + 4)
                    .min(d[i + fw - 1] + 4);
                d[i] = d[i].min(v);
            }
        }
    }
    let (imax, _) = d
        .iter()
        .enumerate()
        .max_by_key(|(i, &v)| (v, std::cmp::Reverse(*i)))
        .expect("non-empty");
    let (sc, sr) = (imax % fw + bb[0] - 1, imax / fw + bb[1] - 1);
    let seed_px = [
        ((sc as f64 + 0.5) * f as f64 - 0.5).min(w as f64 - 1.0),
        ((sr as f64 + 0.5) * f as f64 - 0.5).min(h as f64 - 1.0),
    ];
    let mut coarse_mask = GrayImage::new(cw as u32, ch as u32);
    for r in 0..fh - 2 {
        for c in 0..fw - 2 {
            if sub[(r + 1) * fw + c + 1] {
                coarse_mask.put_pixel((c + bb[0]) as u32, (r + bb[1]) as u32, image::Luma([255]));
            }
        }
    }
    let fu = f as usize;
    let bbox_px = [
        (bb[0] * fu) as u32,
        (bb[1] * fu) as u32,
        (((bb[2] + 1) * fu).min(w as usize) - 1) as u32,
        (((bb[3] + 1) * fu).min(h as usize) - 1) as u32,
    ];
    Ok(BlockDetection {
        seed_px,
        bbox_px,
        factor: f,
        threshold,
        coarse,
        coarse_mask,
    })
}

/// Local two-class model (step 2): starting from the scalar
/// `initial`, `iterations` times: split the pixels at the current field, take
/// the dark-class and bright-class means over the `(2 radius + 1)^2` window
/// (integral images) and set the field to their mid-level where both classes
/// hold at least 10 % of the window; elsewhere the field keeps its value.
pub fn local_two_class(gray: &GrayF32, initial: f32, radius: u32, iterations: u32) -> LocalClasses {
    let (w, h) = gray.dimensions();
    let (wu, hu) = (w as usize, h as usize);
    let v = gray.as_raw();
    let mut t = vec![initial; wu * hu];
    let stride = wu + 1;
    let mut sd = vec![0f64; stride * (hu + 1)];
    let mut nd = vec![0f64; stride * (hu + 1)];
    let mut sa = vec![0f64; stride * (hu + 1)];
    let mut na = vec![0f64; stride * (hu + 1)];
    let rad = radius as usize;
    let mut dark = vec![f32::NAN; wu * hu];
    let mut bright = vec![f32::NAN; wu * hu];
    for _ in 0..iterations {
        for r in 0..hu {
            let (mut rsd, mut rnd, mut rsa, mut rna) = (0f64, 0f64, 0f64, 0f64);
            for c in 0..wu {
                let i = r * wu + c;
                if v[i] < t[i] {
                    rsd += v[i] as f64;
                    rnd += 1.0;
                } else {
                    rsa += v[i] as f64;
                    rna += 1.0;
                }
                let j = (r + 1) * stride + c + 1;
                sd[j] = sd[j - stride] + rsd;
                nd[j] = nd[j - stride] + rnd;
                sa[j] = sa[j - stride] + rsa;
                na[j] = na[j - stride] + rna;
            }
        }
        let rect = |a: &[f64], c0: usize, r0: usize, c1: usize, r1: usize| {
            a[r1 * stride + c1] - a[r0 * stride + c1] - a[r1 * stride + c0] + a[r0 * stride + c0]
        };
        let mut next = t.clone();
        for r in 0..hu {
            let (r0, r1) = (r.saturating_sub(rad), (r + rad + 1).min(hu));
            for c in 0..wu {
                let (c0, c1) = (c.saturating_sub(rad), (c + rad + 1).min(wu));
                let area = ((r1 - r0) * (c1 - c0)) as f64;
                let n_d = rect(&nd, c0, r0, c1, r1);
                let n_a = rect(&na, c0, r0, c1, r1);
                if n_d >= 0.1 * area && n_a >= 0.1 * area {
                    let md = rect(&sd, c0, r0, c1, r1) / n_d;
                    let ma = rect(&sa, c0, r0, c1, r1) / n_a;
                    next[r * wu + c] = (0.5 * (md + ma)) as f32;
                    dark[r * wu + c] = md as f32;
                    bright[r * wu + c] = ma as f32;
                }
            }
        }
        t = next;
    }
    let img = |v: Vec<f32>| GrayF32::from_raw(w, h, v).expect("size matches");
    LocalClasses {
        threshold: img(t),
        dark: img(dark),
        bright: img(bright),
    }
}

/// The local two-class model of [`local_two_class`].
#[derive(Debug, Clone)]
pub struct LocalClasses {
    /// Mid-level between the local class means (the isodata threshold).
    pub threshold: GrayF32,
    /// Local dark-class (block) mean; NaN where a class is too small.
    pub dark: GrayF32,
    /// Local bright-class (background) mean; NaN where a class is too small.
    pub bright: GrayF32,
}

/// Local two-class threshold field (step 2): the isodata mid-level of
/// [`local_two_class`].
pub fn local_threshold(gray: &GrayF32, initial: f32, radius: u32, iterations: u32) -> GrayF32 {
    local_two_class(gray, initial, radius, iterations).threshold
}

/// Standard normal cdf (Abramowitz-Stegun 7.1.26, |error| < 1.5e-7).
fn phi(z: f64) -> f64 {
    let x = z / std::f64::consts::SQRT_2;
    let t = 1.0 / (1.0 + 0.3275911 * x.abs());
    let y = 1.0
        - (((((1.061405429 * t - 1.453152027) * t) + 1.421413741) * t - 0.284496736) * t
            + 0.254829592)
            * t
            * (-x * x).exp();
    0.5 * (1.0 + if x >= 0.0 { y } else { -y })
}

/// Least-squares fit (Levenberg-Marquardt) of a row profile `prof` over the
/// rows `lo..=hi` by two blurred steps, mount level `M` above `e2`, glue level
/// `G` between `e2` and `e1`, rubber level `R` below `e1`:
/// `P(r) = M + (G - M) Phi((r - e2)/s) + (R - G) Phi((r - e1)/s)`.
/// Returns `e1` (the rubber/glue boundary), or `None` if the fit does not
/// settle on a plausible solution.
fn fit_two_edges(prof: &[f64], lo: usize, hi: usize, e1: f64, e2: f64) -> Option<f64> {
    let rows: Vec<usize> = (lo..=hi).collect();
    if rows.len() < 8 {
        return None;
    }
    let at = |r: f64| prof[(r.round().max(lo as f64).min(hi as f64)) as usize];
    let g0 = (e2.ceil() as usize..=e1.floor() as usize)
        .map(|r| prof[r.clamp(lo, hi)])
        .fold(f64::NEG_INFINITY, f64::max);
    let mut x = [at(e2 - 4.0), g0, at(e1 + 5.0), e1, e2, 1.0];
    let model = |x: &[f64; 6], r: f64| {
        x[0] + (x[1] - x[0]) * phi((r - x[4]) / x[5]) + (x[2] - x[1]) * phi((r - x[3]) / x[5])
    };
    let cost = |x: &[f64; 6]| {
        rows.iter()
            .map(|&r| (prof[r] - model(x, r as f64)).powi(2))
            .sum::<f64>()
    };
    let mut c = cost(&x);
    let mut lambda = 1e-2;
    for _ in 0..60 {
        let mut jtj = nalgebra::SMatrix::<f64, 6, 6>::zeros();
        let mut jtr = nalgebra::SVector::<f64, 6>::zeros();
        for &r in &rows {
            let res = prof[r] - model(&x, r as f64);
            let mut j = nalgebra::SVector::<f64, 6>::zeros();
            for k in 0..6 {
                let h = 1e-6 * x[k].abs().max(1e-3);
                let mut xp = x;
                xp[k] += h;
                j[k] = (model(&xp, r as f64) - model(&x, r as f64)) / h;
            }
            jtj += j * j.transpose();
            jtr += j * res;
        }
        let mut improved = false;
        for _ in 0..8 {
            let mut a = jtj;
            for k in 0..6 {
                a[(k, k)] *= 1.0 + lambda;
                a[(k, k)] += 1e-12;
            }
            let Some(dx) = a.lu().solve(&jtr) else { break };
            let mut xn = x;
            for k in 0..6 {
                xn[k] += dx[k];
            }
            xn[5] = xn[5].clamp(0.2, 6.0);
            let cn = cost(&xn);
            if cn < c {
                let done = (c - cn) < 1e-14 * (1.0 + c);
                x = xn;
                c = cn;
                lambda = (lambda * 0.3).max(1e-9);
                improved = !done;
                break;
            }
            lambda *= 10.0;
        }
        if !improved {
            break;
        }
    }
    let ok = x[4] < x[3] && (x[3] - e1).abs() < 3.0 && x[5] < 5.0 && x[1] > x[2];
    ok.then_some(x[3])
}

/// Top surface row (step 4) in the coordinates of `gray`/`mask`: `seed` is
/// a point inside the block. The row profile is the mean of `gray` over the
/// central half of the region's columns (averaging over hundreds of columns
/// removes the noise, so `gray` need not be smoothed). The top is bracketed
/// where the region covers less than half of those columns, then placed at
/// the maximum of the upward brightening `P(r-1) - P(r+1)` with a parabolic
/// fit. When a thin bright layer (glue) lies above, its upper edge is within
/// a few blur widths and pulls that maximum down; then the rubber/glue edge
/// is taken from a least-squares fit of two blurred steps (rubber -> glue
/// -> mount) to the profile, which removes that bias. Returns `None` if the
/// region has no columns.
pub fn detect_top_surface(gray: &GrayF32, mask: &GrayImage, seed: (u32, u32)) -> Option<f64> {
    let (c0, c1) = mask_columns(mask)?;
    let span = c1 - c0;
    let (a, b) = (c0 + span / 4, c1 - span / 4);
    if b <= a {
        return None;
    }
    top_in_columns(gray, mask, seed.1, [a, b], 0.0, 0.0)
}

/// First and last column of a mask's foreground.
fn mask_columns(mask: &GrayImage) -> Option<(u32, u32)> {
    let (w, h) = mask.dimensions();
    let m = mask.as_raw();
    let (mut c0, mut c1) = (u32::MAX, 0u32);
    for r in 0..h {
        for c in 0..w {
            if m[(r * w + c) as usize] > 0 {
                c0 = c0.min(c);
                c1 = c1.max(c);
            }
        }
    }
    (c0 <= c1).then_some((c0, c1))
}

/// [`detect_top_surface`] over the columns `cols = [a, b]`, on rows sheared
/// by `shear` about column `cc`: the profile at row `r` is the mean of
/// `gray(r + shear (c - cc), c)` (linear along the column), so a top line of
/// that slope becomes level; `seed_row` is in the sheared rows. With
/// `shear = 0` it is the plain row profile.
fn top_in_columns(
    gray: &GrayF32,
    mask: &GrayImage,
    seed_row: u32,
    cols: [u32; 2],
    shear: f64,
    cc: f64,
) -> Option<f64> {
    let (w, h) = mask.dimensions();
    let m = mask.as_raw();
    let [a, b] = cols;
    if b <= a || b >= w {
        return None;
    }
    let ncols = (b - a + 1) as f64;
    let s = gray.as_raw();
    let at = |r: u32, c: u32| -> f64 {
        if shear == 0.0 {
            return s[(r * w + c) as usize] as f64;
        }
        let y = (r as f64 + shear * (c as f64 - cc)).clamp(0.0, (h - 1) as f64);
        let y0 = y.floor() as u32;
        let y1 = (y0 + 1).min(h - 1);
        let f = y - y0 as f64;
        (1.0 - f) * s[(y0 * w + c) as usize] as f64 + f * s[(y1 * w + c) as usize] as f64
    };
    let inside = |r: u32, c: u32| -> bool {
        let y = (r as f64 + shear * (c as f64 - cc)).round();
        y >= 0.0 && y < h as f64 && m[(y as u32 * w + c) as usize] > 0
    };
    let profile: Vec<f64> = (0..h)
        .map(|r| (a..=b).map(|c| at(r, c)).sum::<f64>() / ncols)
        .collect();
    let cover = |r: u32| -> f64 { (a..=b).filter(|&c| inside(r, c)).count() as f64 / ncols };
    let mut r1 = 0i64;
    let mut r = seed_row.min(h - 1) as i64;
    while r >= 0 {
        if cover(r as u32) < 0.5 {
            r1 = r;
            break;
        }
        r -= 1;
    }
    let hi_lim = h as i64 - 2;
    let lo = (r1 - 6).max(1);
    let hi = (r1 + 6).min(hi_lim);
    if hi < lo {
        return Some(r1 as f64 + 0.5);
    }
    let dd = |r: i64| profile[(r - 1) as usize] - profile[(r + 1) as usize];
    let mut best = lo;
    for r in lo..=hi {
        if dd(r) > dd(best) {
            best = r;
        }
    }
    if dd(best) <= 0.0 {
        return Some(r1 as f64 + 0.5);
    }
    let mut t = best as f64;
    if best > 1 && best < hi_lim {
        let (ym, y0, yp) = (dd(best - 1), dd(best), dd(best + 1));
        let den = ym - 2.0 * y0 + yp;
        if den < 0.0 {
            t += (0.5 * (ym - yp) / den).clamp(-0.5, 0.5);
        }
    }
    // A darkening-upward edge (glue -> mount) close above?
    let up_lo = (best - 14).max(1);
    let mut e2 = None;
    for r in up_lo..best {
        if dd(r) < 0.0 && e2.map(|q: i64| dd(r) < dd(q)).unwrap_or(true) {
            e2 = Some(r);
        }
    }
    if let Some(q) = e2 {
        if -dd(q) > 0.2 * dd(best) {
            let lo = (q - 6).max(0) as usize;
            let hi = ((best + 7).min(h as i64 - 1)) as usize;
            if let Some(e1) = fit_two_edges(&profile, lo, hi, t, q as f64) {
                return Some(e1);
            }
        }
    }
    Some(t)
}

/// Tilt of the top surface (step 4, for a camera that is not level with the
/// rig, e.g. the after photo of a remounted block): the central 80 % of the
/// region's columns are split into 8 bands, [`detect_top_surface`] runs on
/// each band, and a line `row = t + s (col - col_c)` is fitted to the band
/// rows by least squares, once refitted without the worst band if it is off
/// by more than 3 times the median residual and 0.5 px. Returns
/// `(col_c, s)`, `col_c` the middle of the region's columns; `None` if fewer
/// than 4 bands give a top.
pub fn detect_top_tilt(gray: &GrayF32, mask: &GrayImage, seed: (u32, u32)) -> Option<(f64, f64)> {
    let (c0, c1) = mask_columns(mask)?;
    if c0 >= c1 {
        return None;
    }
    let span = (c1 - c0) as f64;
    let cc = 0.5 * (c0 + c1) as f64;
    let bands = 8;
    let (a0, a1) = (c0 as f64 + 0.1 * span, c1 as f64 - 0.1 * span);
    let bw = (a1 - a0) / bands as f64;
    let mut pts = Vec::new();
    for k in 0..bands {
        // The central half of each band (as detect_top_surface takes the
        // central half of the block).
        let (b0, b1) = (
            (a0 + (k as f64 + 0.25) * bw).round() as u32,
            (a0 + (k as f64 + 0.75) * bw).round() as u32,
        );
        if b1 <= b0 + 2 {
            continue;
        }
        if let Some(t) = top_in_columns(gray, mask, seed.1, [b0, b1], 0.0, 0.0) {
            pts.push([0.5 * (b0 + b1) as f64 - cc, t]);
        }
    }
    let fit = |p: &[[f64; 2]]| -> Option<(f64, f64)> {
        let n = p.len() as f64;
        let (sx, sy) = p.iter().fold((0.0, 0.0), |a, q| (a.0 + q[0], a.1 + q[1]));
        let (mx, my) = (sx / n, sy / n);
        let (mut sxx, mut sxy) = (0.0, 0.0);
        for q in p {
            sxx += (q[0] - mx) * (q[0] - mx);
            sxy += (q[0] - mx) * (q[1] - my);
        }
        (sxx > 0.0).then(|| (my - sxy / sxx * mx, sxy / sxx))
    };
    if pts.len() < 4 {
        return None;
    }
    let (t, sl) = fit(&pts)?;
    let res: Vec<f64> = pts.iter().map(|q| (q[1] - t - sl * q[0]).abs()).collect();
    let mut sorted = res.clone();
    sorted.sort_by(|a, b| a.partial_cmp(b).unwrap_or(std::cmp::Ordering::Equal));
    let med = sorted[sorted.len() / 2];
    let (worst, wv) = res
        .iter()
        .enumerate()
        .fold((0, 0.0), |a, (i, &v)| if v > a.1 { (i, v) } else { a });
    if wv > 3.0 * med && wv > 0.5 && pts.len() > 4 {
        pts.remove(worst);
        let (_, sl2) = fit(&pts)?;
        return Some((cc, sl2));
    }
    Some((cc, sl))
}

/// Remove particles stuck to the bottom (step 5): flat 1-D opening of the
/// bottom profile with half-width `radius_px`; bumps lowered by at least
/// `min_height_px` are cut off. Returns the cleaned mask and, per column, whether
/// the column's bottom edge was occluded by a particle (with a 2 px margin).
pub fn remove_bottom_particles(
    mask: &GrayImage,
    radius_px: usize,
    min_height_px: f64,
) -> (GrayImage, Vec<bool>) {
    let (w, h) = mask.dimensions();
    let (wu, hu) = (w as usize, h as usize);
    let m = mask.as_raw();
    let mut bottom = vec![-1i64; wu];
    for r in 0..hu {
        for c in 0..wu {
            if m[r * wu + c] > 0 {
                bottom[c] = r as i64;
            }
        }
    }
    let cols: Vec<usize> = (0..wu).filter(|&c| bottom[c] >= 0).collect();
    let mut out = mask.clone();
    let mut occluded = vec![false; wu];
    if cols.is_empty() {
        return (out, occluded);
    }
    let (ca, cb) = (cols[0], *cols.last().expect("non-empty"));
    let n = cb - ca + 1;
    // Columns without region inside [ca, cb] act as very high (removed) values.
    let prof: Vec<i64> = (ca..=cb).map(|c| bottom[c].max(-1)).collect();
    let rad = radius_px.max(1);
    let ero: Vec<i64> = (0..n)
        .map(|i| {
            let (lo, hi) = (i.saturating_sub(rad), (i + rad).min(n - 1));
            *prof[lo..=hi].iter().min().expect("non-empty")
        })
        .collect();
    let opened: Vec<i64> = (0..n)
        .map(|i| {
            let (lo, hi) = (i.saturating_sub(rad), (i + rad).min(n - 1));
            *ero[lo..=hi].iter().max().expect("non-empty")
        })
        .collect();
    let diff: Vec<i64> = (0..n).map(|i| prof[i] - opened[i]).collect();
    let mut i = 0;
    let o = out.as_mut();
    while i < n {
        if diff[i] <= 0 {
            i += 1;
            continue;
        }
        let s = i;
        while i < n && diff[i] > 0 {
            i += 1;
        }
        let e = i; // run [s, e)
        let peak = diff[s..e].iter().max().copied().unwrap_or(0);
        if (peak as f64) < min_height_px {
            continue;
        }
        for (k, &op) in opened.iter().enumerate().take(e).skip(s) {
            let c = ca + k;
            for r in (op + 1).max(0) as usize..hu {
                o[r * wu + c] = 0;
            }
        }
        // Occluded: the columns where the bump is at least the minimal
        // height (not the 1 px jags of the run around it), and beyond them
        // about the bump's height, which the blurred flanks of a round
        // particle reach.
        let mut k = s;
        while k < e {
            if (diff[k] as f64) < min_height_px {
                k += 1;
                continue;
            }
            let k0 = k;
            while k < e && (diff[k] as f64) >= min_height_px {
                k += 1;
            }
            let sub_peak = diff[k0..k].iter().max().copied().unwrap_or(0);
            let margin = 2 + sub_peak.max(0) as usize;
            let (o0, o1) = ((ca + k0).saturating_sub(margin), (ca + k + margin).min(wu));
            occluded[o0..o1].iter_mut().for_each(|v| *v = true);
        }
    }
    (out, occluded)
}

/// Bottom of the region out of a dark shadow: per column (profile averaged
/// over 7 columns), the rubber level `R` and spread `sigma` (median and
/// median absolute deviation of the rows a quarter to an eighth of the
/// block height above the region's bottom) and the brightest value `B` within 60 px below; the onset of the
/// rise is the first row below those where the profile exceeds
/// `R + max(0.1 (B - R), 6 sigma)`. If the region reaches more than 2 px past
/// that onset (a shadow as dark as the threshold joined it), it is cut 2 px
/// below the onset, so that the edge fits start near the real edge. A clean
/// edge has its onset about one blur width inside the region's bottom and is
/// left alone.
fn pull_bottom_out_of_shadow(region: &mut [bool], smooth: &GrayF32, w: usize, h: usize, top: f64) {
    let s = smooth.as_raw();
    let mut bottom = vec![-1i64; w];
    for r in 0..h {
        for c in 0..w {
            if region[r * w + c] {
                bottom[c] = r as i64;
            }
        }
    }
    let prof = |r: i64, c: usize| -> f64 {
        let (c0, c1) = (c.saturating_sub(3), (c + 3).min(w - 1));
        (c0..=c1)
            .map(|cc| s[r as usize * w + cc] as f64)
            .sum::<f64>()
            / (c1 - c0 + 1) as f64
    };
    for c in 0..w {
        let b = bottom[c];
        // Inside rows: a quarter to an eighth of the block height above b.
        let l_in = ((b as f64 - top) * 0.25) as i64;
        if b < 0 || l_in < 16 || b + 1 >= h as i64 {
            continue;
        }
        let mut inside: Vec<f64> = (b - l_in..=b - l_in / 2).map(|r| prof(r, c)).collect();
        inside.sort_by(|x, y| x.partial_cmp(y).unwrap_or(std::cmp::Ordering::Equal));
        let rr = inside[inside.len() / 2];
        let mut dev: Vec<f64> = inside.iter().map(|v| (v - rr).abs()).collect();
        dev.sort_by(|x, y| x.partial_cmp(y).unwrap_or(std::cmp::Ordering::Equal));
        let sigma = 1.4826 * dev[dev.len() / 2];
        let lo_end = (b + 60).min(h as i64 - 1);
        let bb = (b..=lo_end)
            .map(|r| prof(r, c))
            .fold(f64::NEG_INFINITY, f64::max);
        if bb <= rr {
            continue;
        }
        let thr = rr + (0.1 * (bb - rr)).max(6.0 * sigma);
        if let Some(onset) = (b - l_in / 2..=lo_end).find(|&r| prof(r, c) > thr) {
            if onset + 2 < b {
                for r in (onset + 2 + 1) as usize..=b as usize {
                    region[r * w + c] = false;
                }
            }
        }
    }
}

/// Keys cubic convolution weights (a = -0.5) for offsets -1, 0, 1, 2.
#[inline]
fn keys(t: f64) -> [f64; 4] {
    let t2 = t * t;
    let t3 = t2 * t;
    [
        -0.5 * t3 + t2 - 0.5 * t,
        1.5 * t3 - 2.5 * t2 + 1.0,
        -1.5 * t3 + 2.0 * t2 + 0.5 * t,
        0.5 * t3 - 0.5 * t2,
    ]
}

/// Bicubic sample of `img` at `(x, y)` = `(column, row)`, edges clamped.
fn sample(img: &GrayF32, x: f64, y: f64) -> f64 {
    let (w, h) = (img.width() as i64, img.height() as i64);
    let (x0, y0) = (x.floor(), y.floor());
    let (wx, wy) = (keys(x - x0), keys(y - y0));
    let (x0, y0) = (x0 as i64, y0 as i64);
    let s = img.as_raw();
    let mut acc = 0.0;
    for (j, wyj) in wy.iter().enumerate() {
        let yy = (y0 - 1 + j as i64).clamp(0, h - 1);
        let row = (yy * w) as usize;
        let mut ra = 0.0;
        for (i, wxi) in wx.iter().enumerate() {
            let xx = (x0 - 1 + i as i64).clamp(0, w - 1);
            ra += wxi * s[row + xx as usize] as f64;
        }
        acc += wyj * ra;
    }
    acc
}

/// Strongest dark-to-bright derivative along `p + t n` for `t` in
/// `[t_lo, t_hi]` at spacing `dt` (central difference over 1 px), with a
/// parabolic sub-sample fit. Returns `(t, derivative, at_window_edge)`.
fn peak_along(
    img: &GrayF32,
    p: [f64; 2],
    n: [f64; 2],
    t_lo: f64,
    t_hi: f64,
    dt: f64,
) -> Option<(f64, f64, bool)> {
    let k = ((t_hi - t_lo) / dt).round() as usize;
    if k < 2 {
        return None;
    }
    let at = |t: f64| sample(img, p[0] + t * n[0], p[1] + t * n[1]);
    let d: Vec<f64> = (0..=k)
        .map(|j| {
            let t = t_lo + j as f64 * dt;
            at(t + 0.5) - at(t - 0.5)
        })
        .collect();
    let (mut jb, mut db) = (0usize, f64::NEG_INFINITY);
    for (j, &v) in d.iter().enumerate() {
        if v > db {
            db = v;
            jb = j;
        }
    }
    if db <= 0.0 {
        return None;
    }
    let edge = jb == 0 || jb == k;
    let mut t = t_lo + jb as f64 * dt;
    if !edge {
        let (ym, y0, yp) = (d[jb - 1], d[jb], d[jb + 1]);
        let den = ym - 2.0 * y0 + yp;
        if den < 0.0 {
            t += (0.5 * (ym - yp) / den).clamp(-0.5, 0.5) * dt;
        }
    }
    Some((t, db, edge))
}

/// Sub-pixel edge on the pixel grid: along the grid axis closest to the
/// outward normal `n`, through the pixel nearest to `p`, the dark-to-bright
/// central difference `D_k = I_{k+1} - I_{k-1}` is evaluated at the pixel
/// centres within +-2 px; its maximum is refined by fitting a Gaussian
/// (a parabola to `ln D`; a plain parabola if a value is not positive).
/// Sampling on the grid avoids the phase-dependent bias of interpolating the
/// image between pixels (up to 0.06 px with bicubic interpolation at a blur
/// of 0.8 px); the derivative of a blurred edge is close to a Gaussian, so
/// the Gaussian fit is unbiased to < 0.005 px for a straight edge blurred by
/// 0.5 px or more. For a straight edge the derivative along any direction
/// that crosses it peaks on the edge, so scanning along the axis instead of
/// the normal costs nothing.
fn grid_edge(img: &GrayF32, p: [f64; 2], n: [f64; 2]) -> Option<[f64; 2]> {
    let (w, h) = (img.width() as i64, img.height() as i64);
    let s = img.as_raw();
    let vertical = n[1].abs() >= n[0].abs();
    let (line, pos, len, sign) = if vertical {
        (p[0].round() as i64, p[1].round() as i64, h, n[1].signum())
    } else {
        (p[1].round() as i64, p[0].round() as i64, w, n[0].signum())
    };
    let lim = if vertical { w } else { h };
    if line < 0 || line >= lim || pos - 3 < 0 || pos + 3 >= len {
        return None;
    }
    let at = |k: i64| -> f64 {
        if vertical {
            s[(k * w + line) as usize] as f64
        } else {
            s[(line * w + k) as usize] as f64
        }
    };
    let d = |k: i64| sign * (at(k + 1) - at(k - 1));
    let mut best = pos - 2;
    for k in pos - 2..=pos + 2 {
        if d(k) > d(best) {
            best = k;
        }
    }
    let (ym, y0, yp) = (d(best - 1), d(best), d(best + 1));
    if y0 <= 0.0 || ym > y0 || yp > y0 {
        return None;
    }
    let delta = if ym > 0.0 && yp > 0.0 {
        let (lm, l0, lp) = (ym.ln(), y0.ln(), yp.ln());
        let den = lm - 2.0 * l0 + lp;
        if den < 0.0 {
            0.5 * (lm - lp) / den
        } else {
            0.0
        }
    } else {
        let den = ym - 2.0 * y0 + yp;
        if den < 0.0 {
            0.5 * (ym - yp) / den
        } else {
            0.0
        }
    };
    let e = best as f64 + delta.clamp(-0.5, 0.5);
    Some(if vertical {
        [line as f64, e]
    } else {
        [e, line as f64]
    })
}

/// Least-squares edge model for profiles without a clear step: a dark
/// shadow next to the contact edge can make the board there as dark as the
/// rubber, so the edge is only a kink (flat rubber, then a rising shadow).
/// Along the normal the profile is fitted by
/// `I(t) = a + d (t - t0) + b Phi((t - t0)/s) + m s rho((t - t0)/s)`,
/// `rho(z) = z Phi(z) + phi(z)` (a blurred step plus a blurred ramp that both
/// start at the edge `t0`, over a linear trend), linear in `a, d, b, m` for
/// fixed `t0` and `s`; `t0` is scanned on a 0.25 px grid and refined by a
/// parabola through the residuals. The normal matrices depend only on `t0`,
/// so they are inverted once for all contour points.
struct StepRampModel {
    s: f64,
    ts: Vec<f64>,
    cands: Vec<f64>,
    basis: Vec<Vec<[f64; 4]>>,
    ainv: Vec<nalgebra::Matrix4<f64>>,
    dc: f64,
}

impl StepRampModel {
    /// Samples at `k dt` for `|k dt| <= half`, edge candidates every `dc`
    /// within `+-reach`.
    fn new(s: f64, half: f64, dt: f64, reach: f64, dc: f64) -> Self {
        let nt = (half / dt).round() as i64;
        let nc = (reach / dc).round() as i64;
        let ts: Vec<f64> = (-nt..=nt).map(|j| j as f64 * dt).collect();
        let cands: Vec<f64> = (-nc..=nc).map(|k| k as f64 * dc).collect();
        let inv_sqrt_2pi = 1.0 / (2.0 * std::f64::consts::PI).sqrt();
        let mut basis = Vec::with_capacity(cands.len());
        let mut ainv = Vec::with_capacity(cands.len());
        for &t0 in &cands {
            let f: Vec<[f64; 4]> = ts
                .iter()
                .map(|&t| {
                    let z = (t - t0) / s;
                    let ph = phi(z);
                    let rho = z * ph + inv_sqrt_2pi * (-0.5 * z * z).exp();
                    [1.0, t - t0, ph, s * rho]
                })
                .collect();
            let mut a = nalgebra::Matrix4::<f64>::zeros();
            for row in &f {
                for i in 0..4 {
                    for j in 0..4 {
                        a[(i, j)] += row[i] * row[j];
                    }
                }
            }
            for i in 0..4 {
                a[(i, i)] += 1e-9;
            }
            ainv.push(a.try_inverse().unwrap_or_else(nalgebra::Matrix4::zeros));
            basis.push(f);
        }
        StepRampModel {
            s,
            ts,
            cands,
            basis,
            ainv,
            dc,
        }
    }

    /// Fit along `p + t n`: returns `(t0, step b, ramp slope m)`.
    fn fit(&self, img: &GrayF32, p: [f64; 2], n: [f64; 2]) -> Option<(f64, f64, f64)> {
        let y: Vec<f64> = self
            .ts
            .iter()
            .map(|&t| sample(img, p[0] + t * n[0], p[1] + t * n[1]))
            .collect();
        let yy: f64 = y.iter().map(|v| v * v).sum();
        let mut sse = Vec::with_capacity(self.cands.len());
        let mut coefs = Vec::with_capacity(self.cands.len());
        for (f, ai) in self.basis.iter().zip(&self.ainv) {
            let mut bv = nalgebra::Vector4::<f64>::zeros();
            for (row, &v) in f.iter().zip(&y) {
                for i in 0..4 {
                    bv[i] += row[i] * v;
                }
            }
            let c = ai * bv;
            sse.push(yy - c.dot(&bv));
            coefs.push(c);
        }
        let (mut k, mut best) = (0usize, f64::INFINITY);
        for (i, &v) in sse.iter().enumerate() {
            if v < best {
                best = v;
                k = i;
            }
        }
        if k == 0 || k == sse.len() - 1 {
            return None;
        }
        let c = coefs[k];
        if c[2] + 5.0 * self.s * c[3] <= 0.0 {
            return None;
        }
        let (ym, y0, yp) = (sse[k - 1], sse[k], sse[k + 1]);
        let den = ym - 2.0 * y0 + yp;
        let delta = if den > 0.0 {
            (0.5 * (ym - yp) / den).clamp(-0.5, 0.5)
        } else {
            0.0
        };
        Some((self.cands[k] + self.dc * delta, c[2], c[3]))
    }
}

/// Circular Gaussian smoothing of a closed polyline's vertices.
fn smooth_closed(pts: &[[f64; 2]], sigma: f64) -> Vec<[f64; 2]> {
    let n = pts.len();
    let r = (3.0 * sigma).ceil() as i64;
    let k: Vec<f64> = (-r..=r)
        .map(|i| (-(i * i) as f64 / (2.0 * sigma * sigma)).exp())
        .collect();
    let ks: f64 = k.iter().sum();
    (0..n as i64)
        .map(|i| {
            let mut s = [0.0, 0.0];
            for (j, kv) in k.iter().enumerate() {
                let q = pts[(i + j as i64 - r).rem_euclid(n as i64) as usize];
                s[0] += kv * q[0];
                s[1] += kv * q[1];
            }
            [s[0] / ks, s[1] / ks]
        })
        .collect()
}

/// Resample a closed polyline at (about) equal arc-length spacing `step`.
fn resample_closed(pts: &[[f64; 2]], step: f64) -> Vec<[f64; 2]> {
    let n = pts.len();
    let seg = |i: usize| {
        let (a, b) = (pts[i], pts[(i + 1) % n]);
        ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2)).sqrt()
    };
    let total: f64 = (0..n).map(seg).sum();
    let m = ((total / step).round() as usize).max(3);
    let ds = total / m as f64;
    let mut out = Vec::with_capacity(m);
    let (mut i, mut acc) = (0usize, 0.0);
    let mut l = seg(0);
    for k in 0..m {
        let s = k as f64 * ds;
        while acc + l < s && i < n - 1 {
            acc += l;
            i += 1;
            l = seg(i);
        }
        let t = if l > 0.0 {
            ((s - acc) / l).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let (a, b) = (pts[i], pts[(i + 1) % n]);
        out.push([a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])]);
    }
    out
}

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
fn outward_normals(base: &[[f64; 2]]) -> Vec<[f64; 2]> {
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

/// [`refine_edges`] with the points not to measure given per index.
#[allow(clippy::too_many_arguments)]
fn refine_edges_skip(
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
    // Kink edges (shadow as dark as the rubber at the edge): the step+ramp
    // model decides where the ramp dominates the step over two blur widths.
    // A wide fit (+-16 px window, 1 px samples) finds the kink even when the
    // region reaches well into the shadow; a narrow one (+-6 px) places it.
    let wide = StepRampModel::new(model_sigma, 16.0, 1.0, 12.0, 0.5);
    let narrow = StepRampModel::new(model_sigma, 6.0, 0.5, 2.0, 0.25);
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
                if m > 0.0 && b < 5.0 * narrow.s * m {
                    kink[i] = tw + t0;
                }
            }
        }
    }
    // Pass 1: strongest dark-to-bright derivative in +-search.
    let mut t1 = vec![f64::NAN; n];
    let mut strength = vec![0.0; n];
    for i in 0..n {
        if skip[i] || !kink[i].is_nan() {
            continue;
        }
        if let Some((t, d, edge)) =
            peak_along(smoothed, base[i], normals[i], -search_px, search_px, 0.5)
        {
            if !edge {
                t1[i] = t;
                strength[i] = d;
            }
        }
    }
    // Median edge strength away from the top edge (the bright glue above
    // the top would dominate it).
    let mut st: Vec<f64> = (0..n)
        .filter(|&i| strength[i] > 0.0 && normals[i][1] > -0.7)
        .map(|i| strength[i])
        .collect();
    st.sort_by(|a, b| a.partial_cmp(b).unwrap());
    let med_strength = if st.is_empty() { 0.0 } else { st[st.len() / 2] };
    for i in 0..n {
        if strength[i] < 0.25 * med_strength {
            t1[i] = f64::NAN;
        }
    }
    // Running median (+-7 vertices) rejects outliers.
    let half = 7i64;
    let mut tm = vec![f64::NAN; n];
    let mut buf = Vec::with_capacity(15);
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
    // Smooth the offsets along the contour over measured neighbours. With
    // `max_smoothing` above `offset_smoothing` the width adapts to the noise
    // of the offsets: their scatter `sd` (from second differences of
    // neighbours, robust) is brought to about 0.1 px by a Gaussian of
    // `(sd / 0.1)^2 / (2 sqrt(pi))` vertices (white noise shrinks by the
    // square root of that), within [offset_smoothing, max_smoothing].
    let mut sig = offset_smoothing.max(0.0);
    if max_smoothing > sig {
        let mut r2: Vec<f64> = (0..n)
            .filter_map(|i| {
                let (a, b, c) = (d2[(i + n - 1) % n], d2[i], d2[(i + 1) % n]);
                (!(a.is_nan() || b.is_nan() || c.is_nan())).then(|| (b - 0.5 * (a + c)).abs())
            })
            .collect();
        if r2.len() >= 10 {
            r2.sort_by(|a, b| a.partial_cmp(b).unwrap());
            let sd = 1.4826 * r2[r2.len() / 2] / 1.5f64.sqrt();
            let want = (sd / 0.1).powi(2) / (2.0 * std::f64::consts::PI.sqrt());
            sig = want.clamp(sig, max_smoothing);
        }
    }
    let mut d = d2.clone();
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

/// Weighted polynomial fit (degree 1 or 2) of the offsets `d` (NaN = no
/// measurement, circular) around vertex `i` with a Gaussian of `sig`
/// vertices, window +-3 sig. Returns the coefficients `[c0, c1, c2]` of
/// `c0 + c1 j + c2 j^2` (c2 = 0 for degree 1), `None` if the window holds
/// too few measurements. Written by hand: a 3x3 normal-equation solve per
/// vertex, no need for a linear-algebra crate here.
fn local_poly(d: &[f64], i: usize, sig: f64, degree: usize) -> Option<[f64; 3]> {
    let n = d.len() as i64;
    let r = ((3.0 * sig).ceil() as i64).min((n - 1) / 2);
    let mut m = [[0.0f64; 3]; 3];
    let mut b = [0.0f64; 3];
    let mut cnt = 0;
    for j in -r..=r {
        let v = d[(i as i64 + j).rem_euclid(n) as usize];
        if v.is_nan() {
            continue;
        }
        cnt += 1;
        let x = j as f64 / sig.max(1e-9);
        let w = (-0.5 * x * x).exp();
        let p = [1.0, x, x * x];
        for a in 0..3 {
            b[a] += w * p[a] * v;
            for c in 0..3 {
                m[a][c] += w * p[a] * p[c];
            }
        }
    }
    let k = degree + 1;
    if cnt < 2 * k + 1 {
        return None;
    }
    // Gaussian elimination with partial pivoting on the k x k system.
    for col in 0..k {
        let piv = (col..k).max_by(|&p, &q| m[p][col].abs().total_cmp(&m[q][col].abs()))?;
        if m[piv][col].abs() < 1e-12 {
            return None;
        }
        m.swap(col, piv);
        b.swap(col, piv);
        for row in col + 1..k {
            let f = m[row][col] / m[col][col];
            let pivot_row = m[col];
            for (v, &pv) in m[row].iter_mut().zip(pivot_row.iter()).take(k).skip(col) {
                *v -= f * pv;
            }
            b[row] -= f * b[col];
        }
    }
    let mut c = [0.0f64; 3];
    for row in (0..k).rev() {
        let mut s = b[row];
        for cc in row + 1..k {
            s -= m[row][cc] * c[cc];
        }
        c[row] = s / m[row][row];
    }
    let s = sig.max(1e-9);
    Some([c[0], c[1] / s, c[2] / (s * s)])
}

/// Median chroma contrast-to-noise of the points `at`: the chroma feature's
/// mean at 2, 3, 4 `model_sigma` outside minus inside along the outward
/// normal (as in `chroma_edge_points`), over the feature noise. NaN if no
/// point is used.
fn chroma_cnr(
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
            let (p, nr) = (base[i], normals[i]);
            let (mut a, mut b) = (0.0, 0.0);
            for k in [2.0, 3.0, 4.0] {
                let t = k * model_sigma;
                a += sample(feature, p[0] - t * nr[0], p[1] - t * nr[1]);
                b += sample(feature, p[0] + t * nr[0], p[1] + t * nr[1]);
            }
            (b - a) / 3.0 / noise.max(1e-12)
        })
        .collect();
    if r.is_empty() {
        return f64::NAN;
    }
    let k = r.len() / 2;
    *r.select_nth_unstable_by(k, |a, b| a.total_cmp(b)).1
}

/// Widths for [`smooth_points_adaptive`] from the edge's contrast-to-noise
/// `cnr` (step `A` over the noise `s_n`): a blurred step of width `sigma`
/// located in white noise has a position scatter of about
/// `sd = sqrt(2 sqrt(pi) sigma) s_n / A` px (the Cramer-Rao bound of the 1-D
/// edge position). A Gaussian average over `w` vertices shrinks white noise
/// by `sqrt(2 sqrt(pi) w)`, so `w_max = (sd / EDGE_NOISE_TARGET_PX)^2 /
/// (2 sqrt(pi))` brings it to the target (within `[sig_min, sig_cap]`), and the
/// bias budget is `EDGE_BIAS_PER_SD` x `sd` (a clean edge tolerates little
/// bias, a noisy one more). `None` when the widest width is the narrowest (no
/// second pass needed) or `cnr` is not finite.
fn adaptive_widths(cnr: f64, model_sigma: f64, sig_min: f64, sig_cap: f64) -> Option<(f64, f64)> {
    if !cnr.is_finite() || cnr <= 0.0 {
        return None;
    }
    let c = 2.0 * std::f64::consts::PI.sqrt();
    let sd = (c * model_sigma).sqrt() / cnr;
    let w = ((sd / EDGE_NOISE_TARGET_PX).powi(2) / c).min(sig_cap);
    (w > sig_min).then_some((w, EDGE_BIAS_PER_SD * sd))
}

/// Target position noise of the chroma edge after the adaptive pass, px.
const EDGE_NOISE_TARGET_PX: f64 = 0.01;
/// Bias budget of the adaptive pass in units of the single-point scatter.
const EDGE_BIAS_PER_SD: f64 = 1.5;

/// Curvature-adaptive smoothing of edge points along a contour (step 6b,
/// chroma edge; not in the paper). A fixed Gaussian average along the edge
/// trades noise for a bias of about `|p''| sigma^2` (local linear fit,
/// `p''/2` the quadratic coefficient per vertex^2) where the edge bends
/// (rounded corners). Each point (`xs`, `ys`: its coordinates, NaN = not
/// smoothed, circular order) gets the widest Gaussian (in vertices, at most
/// `sig_max`) whose bias stays within `tol` px: `|p''|/2` is measured by a
/// local quadratic fit at `sig_max`, the width is `sqrt(tol / (|p''|/2))`
/// clamped to `[sig_min, sig_max]`, then the minimum of that over
/// +-`sig_max` vertices (the window narrows before it reaches a bend), and
/// the point is the value of a local *linear* fit of each coordinate at that
/// width (no bias from a slope, nor at the ends of a run of points). The
/// bend is measured at the widest scale, so a bend much shorter than
/// `sig_max` is underestimated: the rounded corners of a block are longer
/// than the widest width used (at most the particle radius, a fraction of
/// the corner radius), which the unit test states.
fn smooth_points_adaptive(
    xs: &[f64],
    ys: &[f64],
    sig_min: f64,
    sig_max: f64,
    tol: f64,
) -> Vec<[f64; 2]> {
    let n = xs.len();
    let lim: Vec<f64> = (0..n)
        .map(|i| {
            if xs[i].is_nan() {
                return sig_max;
            }
            match (local_poly(xs, i, sig_max, 2), local_poly(ys, i, sig_max, 2)) {
                (Some(a), Some(b)) => {
                    let c2 = (a[2] * a[2] + b[2] * b[2]).sqrt();
                    if c2 > 1e-12 {
                        (tol / c2).sqrt().clamp(sig_min, sig_max)
                    } else {
                        sig_max
                    }
                }
                _ => sig_min,
            }
        })
        .collect();
    let r = sig_max.ceil() as i64;
    (0..n)
        .map(|i| {
            if xs[i].is_nan() {
                return [f64::NAN, f64::NAN];
            }
            let s = (-r..=r)
                .map(|j| lim[(i as i64 + j).rem_euclid(n as i64) as usize])
                .fold(sig_max, f64::min);
            [
                local_poly(xs, i, s, 1).map_or(xs[i], |c| c[0]),
                local_poly(ys, i, s, 1).map_or(ys[i], |c| c[0]),
            ]
        })
        .collect()
}

/// Gaussian along rows only (horizontal), edges clamped.
fn gaussian_rows(img: &GrayF32, sigma: f32) -> GrayF32 {
    let k = super::gaussian_kernel(sigma);
    let r = (k.len() / 2) as i64;
    let (w, h) = (img.width() as i64, img.height() as i64);
    let s = img.as_raw();
    let mut out = vec![0f32; s.len()];
    for y in 0..h {
        let row = &s[(y * w) as usize..((y + 1) * w) as usize];
        for x in 0..w {
            let mut acc = 0.0;
            for (j, &kv) in k.iter().enumerate() {
                let xx = (x + j as i64 - r).clamp(0, w - 1);
                acc += kv * row[xx as usize];
            }
            out[(y * w + x) as usize] = acc;
        }
    }
    GrayF32::from_raw(w as u32, h as u32, out).expect("size matches")
}

/// Bridge the unmeasured runs of a closed polyline linearly between their
/// measured neighbours (in place).
fn bridge_unmeasured(out: &mut [[f64; 2]], measured: &[bool]) {
    let n = out.len();
    if measured.iter().any(|&m| m) {
        let n_i = n as i64;
        let mut i = 0i64;
        while i < n_i {
            if measured[i as usize] {
                i += 1;
                continue;
            }
            let mut a = i - 1;
            while !measured[a.rem_euclid(n_i) as usize] {
                a -= 1;
            }
            let mut b = i;
            while !measured[b.rem_euclid(n_i) as usize] {
                b += 1;
            }
            let (pa, pb) = (
                out[a.rem_euclid(n_i) as usize],
                out[b.rem_euclid(n_i) as usize],
            );
            for k in (a + 1)..b {
                let t = (k - a) as f64 / (b - a) as f64;
                out[k.rem_euclid(n_i) as usize] =
                    [pa[0] + t * (pb[0] - pa[0]), pa[1] + t * (pb[1] - pa[1])];
            }
            i = b;
        }
    }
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
fn chroma_edge_points(
    luma: &GrayF32,
    cue: &ChromaCue,
    base: &[[f64; 2]],
    normals: &[[f64; 2]],
    model_sigma: f64,
) -> Vec<bool> {
    let n = base.len();
    let means = |img: &GrayF32, i: usize| -> (f64, f64) {
        let (p, nr) = (base[i], normals[i]);
        let (mut a, mut b) = (0.0, 0.0);
        for k in [2.0, 3.0, 4.0] {
            let t = k * model_sigma;
            a += sample(img, p[0] - t * nr[0], p[1] - t * nr[1]);
            b += sample(img, p[0] + t * nr[0], p[1] + t * nr[1]);
        }
        (a / 3.0, b / 3.0)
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
            weber < 0.5 && f_out - f_in > CHROMA_MIN_SNR * cue.feature_noise
        })
        .collect();
    let half = 10i64;
    (0..n as i64)
        .map(|i| {
            let k = (-half..=half)
                .filter(|&j| raw[(i + j).rem_euclid(n as i64) as usize])
                .count() as i64;
            2 * k > 2 * half + 1
        })
        .collect()
}

/// Sutherland-Hodgman clip of a closed polygon to the half-plane below the
/// top line, `row >= top(col)` (`top` affine in the column).
fn clip_below(pts: &[[f64; 2]], top: &dyn Fn(f64) -> f64) -> Vec<[f64; 2]> {
    let n = pts.len();
    let g = |p: [f64; 2]| p[1] - top(p[0]);
    let mut out = Vec::with_capacity(n + 4);
    for i in 0..n {
        let a = pts[i];
        let b = pts[(i + 1) % n];
        let (ga, gb) = (g(a), g(b));
        let (ain, bin) = (ga >= 0.0, gb >= 0.0);
        if ain {
            out.push(a);
        }
        if ain != bin {
            let t = ga / (ga - gb);
            let x = a[0] + t * (b[0] - a[0]);
            out.push([x, top(x)]);
        }
    }
    out
}

/// Close the contour along the top surface line `row = top(col)`: drop the
/// points of the top edge and of the walls within the blur zone of the glue
/// (`is_top`), extend the two wall ends vertically above the line, and clip
/// there.
fn close_at_top(pts: &[[f64; 2]], is_top: &[bool], top: &dyn Fn(f64) -> f64) -> Vec<[f64; 2]> {
    let n = pts.len();
    let Some(first_top) = is_top.iter().position(|&t| t) else {
        return clip_below(pts, top);
    };
    // Start right after the (circular) run of top points that contains first_top.
    let mut s = first_top;
    while is_top[s % n] {
        s += 1;
        if s - first_top > n {
            return clip_below(pts, top);
        }
    }
    let chain: Vec<[f64; 2]> = (0..n)
        .map(|k| (s + k) % n)
        .filter(|&i| !is_top[i])
        .map(|i| pts[i])
        .collect();
    if chain.len() < 3 {
        return clip_below(pts, top);
    }
    let mut poly = Vec::with_capacity(chain.len() + 2);
    let (f, l) = (chain[0], *chain.last().expect("non-empty"));
    poly.push([f[0], top(f[0]) - 1.0]);
    poly.extend_from_slice(&chain);
    poly.push([l[0], top(l[0]) - 1.0]);
    clip_below(&poly, top)
}

pub(crate) fn contour_robust(
    img: &RgbImage,
    p: &ContourParams,
) -> Result<ContourOutput, ContourError> {
    let rp = &p.robust;
    let (w, h) = img.dimensions();
    let mut stages = Vec::new();
    let mut walls = Vec::new();
    let mut clock = Instant::now();
    let mut lap = |name: &str, walls: &mut Vec<(String, f64)>| {
        walls.push((name.to_string(), clock.elapsed().as_secs_f64()));
        clock = Instant::now();
    };

    // 1. Downsampled detection and automatic seed.
    let det = detect_block(img, rp)?;
    let f = det.factor as usize;
    if let Some(s) = p.seed_px {
        let b = det.bbox_px;
        if !(s[0] >= b[0] as f64
            && s[0] <= b[2] as f64
            && s[1] >= b[1] as f64
            && s[1] <= b[3] as f64)
        {
            return Err(ContourError::SeedOutsideBlock {
                col: s[0],
                row: s[1],
                reason: format!(
                    "the block was found in columns {}..{}, rows {}..{}",
                    b[0], b[2], b[1], b[3]
                ),
            });
        }
    }
    if p.debug_images {
        let mut im = draw::gray_to_rgb(&det.coarse, 0.0, 1.0, false);
        let m: Vec<bool> = det.coarse_mask.as_raw().iter().map(|&v| v > 0).collect();
        draw::tint(&mut im, &m, [0, 120, 255], 0.5);
        draw::cross(
            &mut im,
            [det.seed_px[0] / f as f64, det.seed_px[1] / f as f64],
            4.0,
            [255, 0, 0],
        );
        stages.push(("detect".to_string(), im));
    }
    lap("detect", &mut walls);

    // 2. ROI, smoothing, local two-class threshold.
    let bb = det.bbox_px;
    let margin =
        (3 * f) as u32 + (rp.edge_search_px + 4.0 * rp.edge_sigma_px as f64).ceil() as u32 + 8;
    let rx0 = bb[0].saturating_sub(margin);
    let ry0 = bb[1].saturating_sub(margin);
    let rx1 = (bb[2] + margin).min(w - 1);
    let ry1 = (bb[3] + margin).min(h - 1);
    let (rw, rh) = (rx1 - rx0 + 1, ry1 - ry0 + 1);
    let (rwu, rhu) = (rw as usize, rh as usize);
    let mut gray = GrayF32::new(rw, rh);
    {
        let raw = img.as_raw();
        let g = gray.as_mut();
        for r in 0..rhu {
            let src = ((ry0 as usize + r) * w as usize + rx0 as usize) * 3;
            for c in 0..rwu {
                let q = &raw[src + 3 * c..src + 3 * c + 3];
                g[r * rwu + c] = luma(&image::Rgb([q[0], q[1], q[2]]));
            }
        }
    }
    let smooth = gaussian(&gray, rp.edge_sigma_px);
    // Coarse threshold field on the coarse ROI.
    let cbb = [
        bb[0] as usize / f,
        bb[1] as usize / f,
        bb[2] as usize / f,
        bb[3] as usize / f,
    ];
    let side = (cbb[2] - cbb[0] + 1).min(cbb[3] - cbb[1] + 1) as f64;
    let radius = ((rp.window_frac * side).round() as usize).max(3);
    let (cwid, chei) = (det.coarse.width() as usize, det.coarse.height() as usize);
    let cx0 = cbb[0].saturating_sub(radius + 2);
    let cy0 = cbb[1].saturating_sub(radius + 2);
    let cx1 = (cbb[2] + radius + 2).min(cwid - 1);
    let cy1 = (cbb[3] + radius + 2).min(chei - 1);
    let sub = GrayF32::from_fn((cx1 - cx0 + 1) as u32, (cy1 - cy0 + 1) as u32, |c, r| {
        *det.coarse.get_pixel(c + cx0 as u32, r + cy0 as u32)
    });
    let classes = local_two_class(&sub, det.threshold, radius as u32, 3);
    // Region threshold: a fraction `region_level` of the way from the local
    // block level to the local background level (default 0.5, the isodata
    // mid-level); the sub-pixel edge is placed later from the gradient.
    let frac = rp.region_level as f32;
    let tfield = GrayF32::from_fn(sub.width(), sub.height(), |c, r| {
        let (d, b) = (
            classes.dark.get_pixel(c, r)[0],
            classes.bright.get_pixel(c, r)[0],
        );
        if d.is_finite() && b.is_finite() && b > d {
            image::Luma([d + frac * (b - d)])
        } else {
            *classes.threshold.get_pixel(c, r)
        }
    });
    let (tw, th) = (tfield.width() as i64, tfield.height() as i64);
    let tv = tfield.as_raw();
    let tat = |x: f64, y: f64| -> f32 {
        // Full-res ROI pixel -> coarse sub-grid coordinates (pixel centres).
        let u = ((x + rx0 as f64 + 0.5) / f as f64 - 0.5 - cx0 as f64).clamp(0.0, (tw - 1) as f64);
        let v = ((y + ry0 as f64 + 0.5) / f as f64 - 0.5 - cy0 as f64).clamp(0.0, (th - 1) as f64);
        let (u0, v0) = (u.floor() as i64, v.floor() as i64);
        let (u1, v1) = ((u0 + 1).min(tw - 1), (v0 + 1).min(th - 1));
        let (fu, fv) = ((u - u0 as f64) as f32, (v - v0 as f64) as f32);
        let g = |a: i64, b: i64| tv[(b * tw + a) as usize];
        (1.0 - fv) * ((1.0 - fu) * g(u0, v0) + fu * g(u1, v0))
            + fv * ((1.0 - fu) * g(u0, v1) + fu * g(u1, v1))
    };
    let sv = smooth.as_raw();
    let mut region = vec![false; rwu * rhu];
    // The threshold field varies slowly: evaluate it on a 4 px lattice row by row.
    for r in 0..rhu {
        let mut c = 0;
        while c < rwu {
            let c_end = (c + 4).min(rwu);
            let (ta, tb) = (tat(c as f64, r as f64), tat(c_end as f64, r as f64));
            for k in c..c_end {
                let tt = ta + (tb - ta) * ((k - c) as f32 / 4.0);
                region[r * rwu + k] = sv[r * rwu + k] < tt;
            }
            c = c_end;
        }
    }
    let (seed, user_seed) = match p.seed_px {
        Some(s) => (s, true),
        None => (det.seed_px, false),
    };
    let sc = (seed[0].round() as i64 - rx0 as i64).clamp(0, rwu as i64 - 1) as usize;
    let sr = (seed[1].round() as i64 - ry0 as i64).clamp(0, rhu as i64 - 1) as usize;
    let mut seed_i = sr * rwu + sc;
    if !region[seed_i] {
        if user_seed {
            return Err(ContourError::SeedOutsideBlock {
                col: seed[0],
                row: seed[1],
                reason: format!(
                    "the (smoothed) grey value there, {:.3}, is above the local block/background threshold {:.3}",
                    sv[seed_i],
                    tat(sc as f64, sr as f64)
                ),
            });
        }
        // The automatic seed is a coarse point: take the nearest dark pixel.
        let rad = 2 * f as i64 + 2;
        let mut best = None;
        for dr in -rad..=rad {
            for dc in -rad..=rad {
                let (c, r) = (sc as i64 + dc, sr as i64 + dr);
                if c >= 0 && r >= 0 && (c as usize) < rwu && (r as usize) < rhu {
                    let i = r as usize * rwu + c as usize;
                    let d2 = dr * dr + dc * dc;
                    if region[i] && best.map(|(bd, _)| d2 < bd).unwrap_or(true) {
                        best = Some((d2, i));
                    }
                }
            }
        }
        seed_i = best
            .ok_or_else(|| no_block("the detected block has no pixel below the local threshold"))?
            .1;
    }
    keep_component(&mut region, rwu, rhu, seed_i);
    fill_holes_bool(&mut region, rwu, rhu);
    let seed_local = ((seed_i % rwu) as u32, (seed_i / rwu) as u32);
    if p.debug_images {
        let mut im = draw::gray_to_rgb(&smooth, 0.0, 1.0, false);
        draw::tint(&mut im, &region, [0, 120, 255], 0.45);
        stages.push(("threshold".to_string(), im));
    }
    lap("threshold", &mut walls);

    // 4. Top surface: given or detected; cut the region there.
    // A tilted top (a camera not level with the rig) is found per column
    // band; if it moves by a quarter pixel or more over the block, the top
    // is placed on the sheared image (the top edge made level) and the
    // region is cut and the contour closed along the tilted line.
    let region_img = to_gray_image(&region, rw, rh);
    let no_top = || no_block("the top surface could not be found above the seed");
    let (top_local, top_slope, top_cc) = match p.top_y_px {
        Some(t) => (t - ry0 as f64, 0.0, seed_local.0 as f64),
        None => {
            let tilt = detect_top_tilt(&gray, &region_img, seed_local);
            let (cc, sl) = tilt.unwrap_or((seed_local.0 as f64, 0.0));
            let (mut c_lo, mut c_hi) = (usize::MAX, 0usize);
            for (i, &v) in region.iter().enumerate() {
                if v {
                    c_lo = c_lo.min(i % rwu);
                    c_hi = c_hi.max(i % rwu);
                }
            }
            let half = 0.5 * c_hi.saturating_sub(c_lo) as f64;
            if (sl * half).abs() >= 0.25 {
                let sr = (seed_local.1 as f64 - sl * (seed_local.0 as f64 - cc))
                    .clamp(0.0, (rhu - 1) as f64) as u32;
                let q = (c_hi - c_lo) as u32 / 4;
                let cols = [c_lo as u32 + q, c_hi as u32 - q];
                let t = top_in_columns(&gray, &region_img, sr, cols, sl, cc).ok_or_else(no_top)?;
                (t, sl, cc)
            } else {
                (
                    detect_top_surface(&gray, &region_img, seed_local).ok_or_else(no_top)?,
                    0.0,
                    cc,
                )
            }
        }
    };
    let top_at = |c: f64| top_local + top_slope * (c - top_cc);
    if top_local >= seed_local.1 as f64 {
        return Err(ContourError::BadTopSurface {
            top_y: top_local + ry0 as f64,
            reason: format!(
                "it is not above the point inside the block (row {})",
                seed_local.1 + ry0
            ),
        });
    }
    for c in 0..rwu {
        let cut = ((top_at(c as f64).floor() - 1.0).max(0.0) as usize).min(rhu);
        for r in 0..cut {
            region[r * rwu + c] = false;
        }
    }
    keep_component(&mut region, rwu, rhu, seed_i);
    fill_holes_bool(&mut region, rwu, rhu);
    // 4b. Chroma: board pixels that a shadow made as dark as the rubber
    // leave the region (see `chroma.rs`); below the blur zone of the glue.
    let cue = chroma_cue(
        img,
        [rx0, ry0, rw, rh],
        &region,
        top_local,
        &smooth,
        rp.edge_sigma_px,
    )
    .filter(|c| c.usable());
    if let Some(cue) = &cue {
        let margin = 2.0 + 4.0 * rp.edge_sigma_px as f64;
        let mut trimmed = region.clone();
        for (i, v) in trimmed.iter_mut().enumerate() {
            if *v && ((i / rwu) as f64) >= top_at((i % rwu) as f64) + margin && cue.board_like(i) {
                *v = false;
            }
        }
        if trimmed[seed_i] {
            keep_component(&mut trimmed, rwu, rhu, seed_i);
            // The ratio weighs a mixed edge pixel by its brightness, so on a
            // bright (unshadowed) board it calls pixels with up to ~3/4
            // rubber coverage board: the trimmed region grows back by one
            // pixel (4-neighbours) within the luma region, which leaves
            // unshadowed edges as they were and removes all but one pixel
            // of a shadow joined to the block.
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
            region = grown;
        }
    }
    if p.debug_images {
        let mut im = draw::gray_to_rgb(&smooth, 0.0, 1.0, false);
        draw::tint(&mut im, &region, [0, 120, 255], 0.3);
        draw::polyline(
            &mut im,
            &[[0.0, top_at(0.0)], [rw as f64, top_at(rw as f64)]],
            [255, 0, 0],
            false,
        );
        stages.push(("top_surface".to_string(), im));
    }
    lap("top_surface", &mut walls);

    // 5. Particles stuck to the bottom.
    let (c_lo, c_hi) = {
        let mut lo = usize::MAX;
        let mut hi = 0;
        for (i, &v) in region.iter().enumerate() {
            if v {
                lo = lo.min(i % rwu);
                hi = hi.max(i % rwu);
            }
        }
        (lo, hi)
    };
    if c_lo > c_hi {
        return Err(no_block("the block region is empty below the top surface"));
    }
    let prad = ((rp.particle_radius_frac * (c_hi - c_lo) as f64).round() as usize).max(2);
    let (cleaned, occluded_cols) = remove_bottom_particles(
        &to_gray_image(&region, rw, rh),
        prad,
        rp.particle_min_height_px,
    );
    let removed: Vec<bool> = region
        .iter()
        .zip(cleaned.as_raw())
        .map(|(&a, &b)| a && b == 0)
        .collect();
    let mut region: Vec<bool> = cleaned.as_raw().iter().map(|&v| v > 0).collect();
    pull_bottom_out_of_shadow(&mut region, &smooth, rwu, rhu, top_local);
    if p.debug_images {
        let mut im = draw::gray_to_rgb(&smooth, 0.0, 1.0, false);
        draw::tint(&mut im, &removed, [255, 0, 0], 0.7);
        stages.push(("particles".to_string(), im));
    }
    lap("particles", &mut walls);

    // 6. Contour of the region, then sub-pixel edges.
    let rf = GrayF32::from_raw(
        rw,
        rh,
        region.iter().map(|&b| if b { 1.0 } else { 0.0 }).collect(),
    )
    .expect("size matches");
    let outer = marching_squares(&rf, 0.5)
        .into_iter()
        .map(|c| (-signed_area_image(&c), c))
        .filter(|(a, _)| *a > 0.0)
        .max_by(|a, b| a.0.partial_cmp(&b.0).unwrap())
        .ok_or_else(|| no_block("the block region has no outline"))?
        .1;
    let base = smooth_closed(&resample_closed(&outer, 1.0), 2.0);
    let occluded = |q: [f64; 2], nrm: [f64; 2]| -> bool {
        let c = q[0].round();
        nrm[1] > 0.5 && c >= 0.0 && (c as usize) < rwu && occluded_cols[c as usize]
    };
    // Blur of a sharp edge after the smoothing: smoothing, a 0.5 px lens
    // blur and the pixel box (1/12 px^2).
    let model_sigma = ((rp.edge_sigma_px as f64).powi(2) + 0.25 + 1.0 / 12.0).sqrt();
    let (mut refined, mut measured) = refine_edges(
        &smooth,
        &base,
        rp.edge_search_px,
        rp.offset_smoothing_px,
        model_sigma,
        &occluded,
    );
    let n = base.len();
    // 6b. Where the luma has no usable step but the chroma feature has,
    // the edge is placed on the chroma feature.
    if let Some(cue) = &cue {
        let normals = outward_normals(&base);
        let need = chroma_edge_points(&smooth, cue, &base, &normals, model_sigma);
        let skip: Vec<bool> = (0..n)
            .map(|i| !need[i] || occluded(base[i], normals[i]))
            .collect();
        if skip.iter().any(|&s| !s) {
            // The chroma feature is noisier (a shadowed, dark board, often
            // subsampled chroma). Along the bottom (outward normal within
            // 26 deg of straight down, n_y > 0.9) the feature is first averaged along
            // the rows with a Gaussian of a tenth of the particle radius
            // (~0.1 mm): for a straight edge this only widens the blur
            // across it symmetrically (by sigma sin(slope)), for the gently
            // curved bottom (radius >= tens of mm) the shift sigma^2 / 2R
            // is below 0.01 px; steeper parts keep the isotropic feature.
            // The offsets' smoothing adapts up to a quarter of the particle
            // radius (~0.25 mm).
            let sa = (0.1 * prad as f64).max(1.0) as f32;
            let feat = gaussian_rows(&cue.feature, sa);
            let skip_h: Vec<bool> = (0..n).map(|i| skip[i] || normals[i][1] < 0.9).collect();
            let skip_o: Vec<bool> = (0..n).map(|i| skip[i] || normals[i][1] >= 0.9).collect();
            let (cp_h, cm_h) = refine_edges_skip(
                &feat,
                &base,
                rp.edge_search_px,
                rp.offset_smoothing_px,
                (0.25 * prad as f64).max(rp.offset_smoothing_px),
                model_sigma,
                &skip_h,
            );
            let (mut cp, mut cm) = refine_edges_skip(
                &cue.feature,
                &base,
                rp.edge_search_px,
                rp.offset_smoothing_px,
                (0.25 * prad as f64).max(rp.offset_smoothing_px),
                model_sigma,
                &skip_o,
            );
            for i in 0..n {
                if !skip_h[i] {
                    cp[i] = cp_h[i];
                    cm[i] = cm_h[i];
                }
            }
            // Second, curvature-adaptive pass along the edge over the chroma
            // points (see `smooth_points_adaptive`); noise level and bias
            // budget come from the chroma contrast-to-noise of these points.
            let use_pt: Vec<bool> = (0..n).map(|i| !skip[i] && cm[i]).collect();
            let cnr = chroma_cnr(
                &cue.feature,
                cue.feature_noise,
                &base,
                &normals,
                &use_pt,
                model_sigma,
            );
            if let Some((sig_max, tol)) = adaptive_widths(
                cnr,
                model_sigma,
                rp.offset_smoothing_px.max(1.0),
                (prad as f64).max(rp.offset_smoothing_px),
            ) {
                let xs: Vec<f64> = (0..n)
                    .map(|i| if use_pt[i] { cp[i][0] } else { f64::NAN })
                    .collect();
                let ys: Vec<f64> = (0..n)
                    .map(|i| if use_pt[i] { cp[i][1] } else { f64::NAN })
                    .collect();
                let sp =
                    smooth_points_adaptive(&xs, &ys, rp.offset_smoothing_px.max(1.0), sig_max, tol);
                for i in 0..n {
                    if use_pt[i] {
                        cp[i] = sp[i];
                    }
                }
            }
            // Chroma points replace the luma ones; then the unmeasured runs
            // are bridged again between the merged measured points.
            for i in 0..n {
                if need[i] {
                    measured[i] = !skip[i] && cm[i];
                    if measured[i] {
                        refined[i] = cp[i];
                    }
                }
            }
            bridge_unmeasured(&mut refined, &measured);
        }
    }
    let top_zone = 2.0 + 2.0 * rp.edge_sigma_px as f64;
    let is_top: Vec<bool> = (0..n)
        .map(|i| {
            let a = base[(i + n - 1) % n];
            let b = base[(i + 1) % n];
            // Upward normal <=> the tangent runs towards -column (world CCW).
            let up = (a[0] - b[0]) > 0.7 * ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2)).sqrt();
            // The top edge, and the walls within the blur zone of the glue.
            let t = top_at(base[i][0]);
            (up && base[i][1] < t + 2.5) || base[i][1] < t + top_zone
        })
        .collect();
    // Above the straight part of each wall, points that stand out of the
    // wall line belong to what is glued on top (a glue layer overhanging the
    // block, its blur), not to the block: they are dropped like the top, so
    // the wall continues vertically to the top surface.
    let mut is_top = is_top;
    if let Some(walls) = fit_walls(
        &PixelContour {
            points: refined.clone(),
        },
        top_local,
    ) {
        for (k, wl) in walls.iter().enumerate() {
            let sign = if k == 0 { -1.0 } else { 1.0 };
            let tol = (3.0 * wl.rms_px).max(0.15);
            let mid = 0.5 * (walls[0].col(wl.r0) + walls[1].col(wl.r0));
            for (i, q) in refined.iter().enumerate() {
                if q[1] < wl.rows[0]
                    && (q[0] - mid) * sign > 0.0
                    && (q[0] - wl.col(q[1])) * sign > tol
                {
                    is_top[i] = true;
                }
            }
        }
    }
    let closed = close_at_top(&refined, &is_top, &top_at);
    let points: Vec<[f64; 2]> = closed
        .iter()
        .map(|q| [q[0] + rx0 as f64, q[1] + ry0 as f64])
        .collect();
    if points.len() < 8 {
        return Err(no_block("the block outline is degenerate"));
    }
    let pixel = PixelContour::new(points);
    if p.debug_images {
        let mut im = draw::gray_to_rgb(&smooth, 0.0, 1.0, false);
        let local: Vec<[f64; 2]> = pixel
            .points
            .iter()
            .map(|q| [q[0] - rx0 as f64, q[1] - ry0 as f64])
            .collect();
        draw::polyline(&mut im, &local, [0, 230, 0], true);
        for (q, &m) in refined.iter().zip(&measured) {
            if !m {
                draw::cross(&mut im, *q, 1.5, [255, 0, 0]);
            }
        }
        stages.push(("contour".to_string(), im));
    }
    lap("edges", &mut walls);

    let mut mb = [u32::MAX, u32::MAX, 0, 0];
    for (i, &v) in region.iter().enumerate() {
        if v {
            let (c, r) = ((i % rwu) as u32 + rx0, (i / rwu) as u32 + ry0);
            mb[0] = mb[0].min(c);
            mb[1] = mb[1].min(r);
            mb[2] = mb[2].max(c);
            mb[3] = mb[3].max(r);
        }
    }
    Ok(ContourOutput {
        pixel,
        stages,
        stage_wall_s: walls,
        block_mask_bbox: mb,
        top_y_px: top_local + ry0 as f64,
        top_slope,
        top_col_px: top_cc + rx0 as f64,
        seed_px: [
            seed_local.0 as f64 + rx0 as f64,
            seed_local.1 as f64 + ry0 as f64,
        ],
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::photo::testscene::Scene;
    use crate::photo::{contour_from_photo, ContourParams};

    /// Closed rounded rectangle (half-sizes `a`, `b`, corner radius `rc`)
    /// sampled every ~1 px of arc, counter-clockwise in image coordinates
    /// with its outward normals; and the distance of a point to it.
    fn rounded_rect(a: f64, b: f64, rc: f64) -> (Vec<[f64; 2]>, Vec<[f64; 2]>) {
        let (ha, hb) = (a - rc, b - rc);
        let mut p = Vec::new();
        let mut nrm = Vec::new();
        let centres = [[ha, hb], [-ha, hb], [-ha, -hb], [ha, -hb]];
        let straight = [2.0 * ha, 2.0 * hb, 2.0 * ha, 2.0 * hb];
        for k in 0..4 {
            let c = centres[k];
            let th0 = k as f64 * std::f64::consts::FRAC_PI_2;
            let m = (rc * std::f64::consts::FRAC_PI_2).round() as usize;
            for j in 0..m {
                let th = th0 + j as f64 / m as f64 * std::f64::consts::FRAC_PI_2;
                nrm.push([th.cos(), th.sin()]);
                p.push([c[0] + rc * th.cos(), c[1] + rc * th.sin()]);
            }
            let th = th0 + std::f64::consts::FRAC_PI_2;
            let (nx, ny) = (th.cos(), th.sin());
            let (tx, ty) = (-ny, nx);
            let l = straight[k];
            let start = [c[0] + rc * nx, c[1] + rc * ny];
            for j in 0..l.round() as usize {
                nrm.push([nx, ny]);
                p.push([start[0] + tx * j as f64, start[1] + ty * j as f64]);
            }
        }
        (p, nrm)
    }

    fn dist_rounded_rect(q: [f64; 2], a: f64, b: f64, rc: f64) -> f64 {
        let (dx, dy) = (q[0].abs() - (a - rc), q[1].abs() - (b - rc));
        let outside = (dx.max(0.0).powi(2) + dy.max(0.0).powi(2)).sqrt();
        (outside + dx.max(dy).min(0.0) - rc).abs()
    }

    #[test]
    fn adaptive_edge_smoothing_beats_a_fixed_width_and_keeps_the_corners() {
        let (a, b, rc) = (150.0, 100.0, 40.0);
        let (truth, nrm) = rounded_rect(a, b, rc);
        let n = truth.len();
        // Gaussian noise of 0.3 px along the normal (deterministic), and a
        // run of 40 unmeasured points on one straight side.
        let mut state: u64 = 0x9E3779B97F4A7C15;
        let mut uni = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        let sd = 0.3;
        let (mut xs, mut ys) = (vec![0.0; n], vec![0.0; n]);
        for i in 0..n {
            let e = (uni() + uni() + uni() + uni() - 2.0) * 3f64.sqrt() * sd;
            xs[i] = truth[i][0] + e * nrm[i][0];
            ys[i] = truth[i][1] + e * nrm[i][1];
        }
        let gap = 120..160;
        for i in gap.clone() {
            xs[i] = f64::NAN;
            ys[i] = f64::NAN;
        }
        let used = |i: usize| !gap.contains(&i);
        let in_corner = |q: [f64; 2]| q[0].abs() > a - rc && q[1].abs() > b - rc;
        let err = |q: [f64; 2]| dist_rounded_rect(q, a, b, rc);
        let rms = |pts: &dyn Fn(usize) -> [f64; 2]| {
            let v: Vec<f64> = (0..n).filter(|&i| used(i)).map(|i| err(pts(i))).collect();
            (v.iter().map(|e| e * e).sum::<f64>() / v.len() as f64).sqrt()
        };
        let (sig_min, sig_max, tol) = (1.5, 20.0, 0.15);
        let ad = smooth_points_adaptive(&xs, &ys, sig_min, sig_max, tol);
        let fixed = |s: f64| -> Vec<[f64; 2]> {
            (0..n)
                .map(
                    |i| match (local_poly(&xs, i, s, 1), local_poly(&ys, i, s, 1)) {
                        (Some(u), Some(v)) => [u[0], v[0]],
                        _ => [xs[i], ys[i]],
                    },
                )
                .collect()
        };
        let (f8, f15) = (fixed(8.0), fixed(sig_min));
        let r_raw = rms(&|i| [xs[i], ys[i]]);
        let r_ad = rms(&|i| ad[i]);
        let r_f8 = rms(&|i| f8[i]);
        let r_f15 = rms(&|i| f15[i]);
        assert!((r_raw - sd).abs() < 0.03, "raw {r_raw}");
        // Wide where straight, narrow at the corners: below both fixed widths.
        assert!(r_ad < 0.75 * r_f8, "adaptive {r_ad}, fixed 8 {r_f8}");
        assert!(r_ad < 0.85 * r_f15, "adaptive {r_ad}, fixed 1.5 {r_f15}");
        // Corners (radius 40 px): the fixed 8-vertex fit cuts them by about
        // sigma^2 / (2 R) = 0.8 px; the adaptive pass stays within its bias
        // budget plus a few noise widths (0.15 + 0.35 px).
        let cmax = |pts: &[[f64; 2]]| {
            (0..n)
                .filter(|&i| in_corner(truth[i]))
                .map(|i| err(pts[i]))
                .fold(0.0, f64::max)
        };
        assert!(cmax(&f8) > 0.7, "fixed 8 corner {}", cmax(&f8));
        assert!(cmax(&ad) < 0.5, "adaptive corner {}", cmax(&ad));
        // Straight parts: well below the raw noise (white noise over up to
        // 30 vertices), also next to the unmeasured run (local linear fit).
        let straight: Vec<f64> = (0..n)
            .filter(|&i| used(i) && !in_corner(truth[i]))
            .map(|i| err(ad[i]))
            .collect();
        let rs = (straight.iter().map(|e| e * e).sum::<f64>() / straight.len() as f64).sqrt();
        assert!(rs < 0.1, "straight rms {rs}");
        for i in gap {
            assert!(ad[i][0].is_nan());
        }
    }

    #[test]
    fn adaptive_widths_follow_the_contrast_to_noise() {
        // A clean edge needs no second pass; a noisy one a wider one.
        assert!(adaptive_widths(500.0, 1.4, 1.5, 30.0).is_none());
        let (w1, t1) = adaptive_widths(50.0, 1.4, 1.5, 30.0).unwrap();
        let (w2, t2) = adaptive_widths(20.0, 1.4, 1.5, 30.0).unwrap();
        assert!(w2 > 2.0 * w1 && t2 > 2.0 * t1, "{w1} {t1} {w2} {t2}");
        // Capped at the given widest width.
        assert_eq!(adaptive_widths(5.0, 1.4, 1.5, 30.0).unwrap().0, 30.0);
        assert!(adaptive_widths(f64::NAN, 1.4, 1.5, 30.0).is_none());
    }

    /// RMS and max distance of the contour's bottom points (below mid-height,
    /// outward normal pointing down by more than 60 deg from the horizontal is
    /// not required: all points below the corner centres) to the scene outline.
    fn bottom_errors(s: &Scene, pts: &[[f64; 2]]) -> (f64, f64, usize) {
        let (mut ss, mut mx, mut n) = (0.0, 0f64, 0usize);
        let mid = 0.5 * (s.top + s.bottom);
        for p in pts {
            // Bottom = below the mid-height and away from the vertical walls.
            if p[1] > mid && p[0] > s.x0 + 2.0 && p[0] < s.x1 - 2.0 {
                let d = s.distance_to_outline(p[0], p[1]);
                ss += d * d;
                mx = mx.max(d);
                n += 1;
            }
        }
        ((ss / n.max(1) as f64).sqrt(), mx, n)
    }

    #[test]
    fn robust_chain_finds_the_block_edge_to_a_tenth_of_a_pixel() {
        let s = Scene::default();
        let out = contour_from_photo(&s.render(), &ContourParams::default()).unwrap();
        let (rms, mx, n) = bottom_errors(&s, &out.pixel.points);
        assert!(n > 200, "{n} bottom points");
        assert!(rms < 0.1 && mx < 0.35, "bottom rms {rms} max {mx} px");
        assert!(
            (out.top_y_px - s.top).abs() < 0.25,
            "top {} vs {}",
            out.top_y_px,
            s.top
        );
        // Closed along the top row; CCW in the world sense.
        assert!(out.pixel.signed_area_world() > 0.0);
        let rmin = out
            .pixel
            .points
            .iter()
            .map(|p| p[1])
            .fold(f64::INFINITY, f64::min);
        assert!((rmin - out.top_y_px).abs() < 1e-9);
        // Extreme columns (used for the scale) within 0.3 px of the walls.
        let cmin = out
            .pixel
            .points
            .iter()
            .map(|p| p[0])
            .fold(f64::INFINITY, f64::min);
        let cmax = out
            .pixel
            .points
            .iter()
            .map(|p| p[0])
            .fold(f64::NEG_INFINITY, f64::max);
        assert!(
            (cmin - s.x0).abs() < 0.3 && (cmax - s.x1).abs() < 0.3,
            "{cmin} {cmax}"
        );
        // Area within 0.5 %.
        let rho = s.corner_radius;
        let exact = (s.x1 - s.x0) * (s.bottom - s.top)
            - 2.0 * rho * rho * (1.0 - std::f64::consts::FRAC_PI_4);
        assert!((out.pixel.area() - exact).abs() / exact < 5e-3);
    }

    #[test]
    fn particles_noise_defocus_and_strong_gradient_are_handled() {
        let s = Scene {
            particles: vec![(120.0, 4.0), (205.5, 3.0), (250.0, 6.0)],
            light: [0.55, 1.25],
            noise: 0.025,
            blur: 1.3,
            ..Scene::default()
        };
        let p = ContourParams {
            debug_images: true,
            ..ContourParams::default()
        };
        let out = contour_from_photo(&s.render(), &p).unwrap();
        let (rms, mx, _) = bottom_errors(&s, &out.pixel.points);
        assert!(rms < 0.12 && mx < 0.5, "bottom rms {rms} max {mx} px");
        let names: Vec<&str> = out.stages.iter().map(|s| s.0.as_str()).collect();
        assert_eq!(
            names,
            ["detect", "threshold", "top_surface", "particles", "contour"]
        );
        assert_eq!(out.stage_wall_s.len(), 5);
    }

    #[test]
    fn errors_for_all_black_uniform_and_seed_outside() {
        let black = RgbImage::new(100, 80);
        let e = contour_from_photo(&black, &ContourParams::default())
            .unwrap_err()
            .to_string();
        assert!(e.contains("all black"), "{e}");
        let flat = RgbImage::from_pixel(100, 80, image::Rgb([120, 110, 60]));
        let e = contour_from_photo(&flat, &ContourParams::default())
            .unwrap_err()
            .to_string();
        assert!(e.contains("no block"), "{e}");
        let img = Scene::default().render();
        for seed in [[5.0, 5.0], [180.0, 190.0], [61.0, 162.0]] {
            let p = ContourParams {
                seed_px: Some(seed),
                ..ContourParams::default()
            };
            let e = contour_from_photo(&img, &p).unwrap_err().to_string();
            assert!(e.contains("outside the block"), "{e}");
        }
        // A seed inside the block works and gives the same contour region.
        let p = ContourParams {
            seed_px: Some([100.0, 100.0]),
            ..ContourParams::default()
        };
        assert!(contour_from_photo(&img, &p).is_ok());
    }

    #[test]
    fn detection_seed_is_inside_the_block_and_bbox_covers_it() {
        let s = Scene::default();
        let d = detect_block(&s.render(), &RobustParams::default()).unwrap();
        assert!(s.in_block(d.seed_px[0], d.seed_px[1]));
        let b = d.bbox_px;
        // The detection is coarse: within 3 px (the ROI adds a margin).
        assert!((b[0] as f64) <= s.x0 + 3.0 && (b[2] as f64) >= s.x1 - 3.0);
        assert!((b[3] as f64) >= s.bottom - 3.0 && (b[1] as f64) <= s.top + 3.0);
    }

    #[test]
    fn local_threshold_follows_a_lighting_gradient() {
        // Dark square (0.1 * L) on bright ground (0.5 * L), L from 0.5 to 1.5.
        let img = GrayF32::from_fn(120, 60, |c, r| {
            let l = 0.5 + c as f32 / 120.0;
            let dark = (20..100).contains(&c) && (15..45).contains(&r);
            image::Luma([if dark { 0.1 * l } else { 0.5 * l }])
        });
        let t = local_threshold(&img, 0.3, 12, 3);
        for c in [22u32, 60, 97] {
            let l = 0.5 + c as f32 / 120.0;
            let v = t.get_pixel(c, 16)[0];
            // Mid-level between the local classes (0.3 L) within 25 % of the class gap.
            assert!(
                (v - 0.3 * l).abs() < 0.25 * 0.4 * l,
                "c {c}: {v} vs {}",
                0.3 * l
            );
        }
    }

    #[test]
    fn holes_are_filled_but_open_bays_are_not() {
        let mut m = GrayImage::new(20, 20);
        for r in 3..17 {
            for c in 3..17 {
                m.put_pixel(c, r, image::Luma([255]));
            }
        }
        for r in 7..10 {
            for c in 7..10 {
                m.put_pixel(c, r, image::Luma([0]));
            }
        }
        // A bay open to the outside at the right.
        for c in 12..17 {
            m.put_pixel(c, 13, image::Luma([0]));
        }
        let f = fill_holes(&m);
        assert_eq!(f.get_pixel(8, 8)[0], 255);
        assert_eq!(f.get_pixel(14, 13)[0], 0);
        assert_eq!(f.get_pixel(1, 1)[0], 0);
    }

    #[test]
    fn flat_opening_removes_narrow_bumps_and_keeps_slopes() {
        // Sloped bottom row b(c) = 30 + c / 10, with a bump of 5 px x 6 columns.
        let (w, h) = (100u32, 60u32);
        let bottom = |c: u32| 30 + c / 10;
        let mut m = GrayImage::new(w, h);
        for c in 0..w {
            let extra = if (40..46).contains(&c) { 5 } else { 0 };
            for r in 5..=bottom(c) + extra {
                m.put_pixel(c, r, image::Luma([255]));
            }
        }
        let (out, occ) = remove_bottom_particles(&m, 8, 2.0);
        for c in 0..w {
            let b = (0..h).rev().find(|&r| out.get_pixel(c, r)[0] > 0).unwrap();
            assert_eq!(b, bottom(c), "column {c}");
        }
        assert!(occ[40] && occ[45] && occ[38] && !occ[30] && !occ[60]);
        // A 1 px bump is below the minimal height and is kept.
        let mut m2 = m.clone();
        for c in 40..46 {
            for r in bottom(c) + 2..h {
                m2.put_pixel(c, r, image::Luma([0]));
            }
        }
        let (out2, occ2) = remove_bottom_particles(&m2, 8, 2.0);
        assert_eq!(out2.get_pixel(42, bottom(42) + 1)[0], 255);
        assert!(!occ2[42]);
    }

    #[test]
    fn top_surface_is_the_upward_brightening_peak() {
        // Rows < 20.5 bright (glue/mount), below dark (rubber): edge at 20.5,
        // blurred by sigma 1.5.
        let sharp = GrayF32::from_fn(80, 60, |_, r| {
            image::Luma([if r <= 20 { 0.8 } else { 0.05 }])
        });
        let sm = gaussian(&sharp, 1.5);
        let mut mask = GrayImage::new(80, 60);
        for r in 21..50 {
            for c in 10..70 {
                mask.put_pixel(c, r, image::Luma([255]));
            }
        }
        let t = detect_top_surface(&sm, &mask, (40, 40)).unwrap();
        assert!((t - 20.5).abs() < 0.05, "{t}");
    }

    #[test]
    fn tilted_top_surface_slope_and_row_are_found() {
        // Bright above the line row = 30.4 + 0.03 (col - 100), rubber below,
        // exact coverage per pixel, blurred by sigma 1.2 px.
        let (w, h) = (200u32, 90u32);
        let line = |c: f64| 30.4 + 0.03 * (c - 100.0);
        let sharp = GrayF32::from_fn(w, h, |c, r| {
            // Fraction of the pixel's rows [r - 0.5, r + 0.5] below the line.
            let k = ((r as f64 + 0.5) - line(c as f64)).clamp(0.0, 1.0) as f32;
            image::Luma([0.8 - 0.7 * k])
        });
        let sm = gaussian(&sharp, 1.2);
        let mut mask = GrayImage::new(w, h);
        for c in 20..180 {
            for r in (line(c as f64).ceil() as u32)..80 {
                mask.put_pixel(c, r, image::Luma([255]));
            }
        }
        let (cc, sl) = detect_top_tilt(&sm, &mask, (100, 60)).unwrap();
        assert!((sl - 0.03).abs() < 2e-3, "slope {sl}");
        assert!((cc - 99.5).abs() < 1.0, "{cc}");
        let sr = (60.0 - sl * (100.0 - cc)) as u32;
        let t = top_in_columns(&sm, &mask, sr, [60, 140], sl, cc).unwrap();
        assert!((t - line(cc)).abs() < 0.1, "top {t} vs {}", line(cc));
        // The closing follows the line: a square clipped by it.
        let sq = vec![[50.0, 10.0], [50.0, 70.0], [150.0, 70.0], [150.0, 10.0]];
        let clipped = clip_below(&sq, &line);
        for q in &clipped {
            assert!(q[1] >= line(q[0]) - 1e-9);
        }
        let on_line = clipped
            .iter()
            .filter(|q| (q[1] - line(q[0])).abs() < 1e-9)
            .count();
        assert_eq!(on_line, 2);
    }

    #[test]
    fn refined_disc_edge_has_the_true_radius() {
        // Dark disc of radius 20.3 on bright ground, coverage-rendered, blurred.
        let (cx, cy, rad) = (40.2, 38.7, 20.3);
        let mut img = GrayF32::new(80, 80);
        for r in 0..80 {
            for c in 0..80 {
                let mut a = 0.0;
                for j in 0..8 {
                    for i in 0..8 {
                        let x = c as f64 - 0.5 + (i as f64 + 0.5) / 8.0;
                        let y = r as f64 - 0.5 + (j as f64 + 0.5) / 8.0;
                        if (x - cx).powi(2) + (y - cy).powi(2) < rad * rad {
                            a += 1.0;
                        }
                    }
                }
                img.put_pixel(c, r, image::Luma([0.8 - 0.7 * (a / 64.0) as f32]));
            }
        }
        let sm = gaussian(&img, 1.0);
        // Start from a circle 1.2 px too large (a coarse region boundary).
        let base: Vec<[f64; 2]> = (0..200)
            .map(|k| {
                let t = k as f64 / 200.0 * std::f64::consts::TAU;
                // CCW in the world sense = clockwise in image coordinates.
                [cx + (rad + 1.2) * t.cos(), cy - (rad + 1.2) * t.sin()]
            })
            .collect();
        let (pts, measured) = refine_edges(&sm, &base, 5.0, 1.5, 1.2, &|_, _| false);
        assert!(measured.iter().all(|&m| m));
        let errs: Vec<f64> = pts
            .iter()
            .map(|p| ((p[0] - cx).powi(2) + (p[1] - cy).powi(2)).sqrt() - rad)
            .collect();
        let mean = errs.iter().sum::<f64>() / errs.len() as f64;
        let worst = errs.iter().fold(0f64, |a, &e| a.max(e.abs()));
        // Gradient peak of a blurred disc sits inside by ~ sigma^2 / (2 R) ~ 0.03 px.
        assert!(
            mean.abs() < 0.06 && worst < 0.1,
            "mean {mean} worst {worst}"
        );
    }
}
