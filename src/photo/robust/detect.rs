//! Step 1 of the robust chain: downsampled block detection and automatic
//! seed (see the module documentation of `robust`).

use super::{no_block, RobustParams};
use crate::photo::draw;
use crate::photo::region::{components, fill_holes_bool};
use crate::photo::{ContourError, GrayF32};
use image::{GrayImage, RgbImage};

/// Smallest photo side that is searched for a block, px.
const MIN_PHOTO_SIDE_PX: u32 = 16;
/// Smallest longest side of the coarse grid, px (a smaller
/// `coarse_max_side` is raised to it): below it the block covers too few
/// coarse pixels for the component tests.
const MIN_COARSE_SIDE_PX: u32 = 64;
/// Brightest coarse grey value below which the photo counts as black.
const ALL_BLACK_MAX_GREY: f32 = 0.03;
/// Smallest 1st-to-99th percentile grey range of a photo with contrast.
const MIN_CONTRAST_GREY: f32 = 0.03;
/// Otsu splits tried (the global split, that of its dark class and that
/// of the dark class's dark class): separates the block from a dark board or
/// a dark mount, which the first split can lump with it.
const OTSU_LEVELS: usize = 3;
/// Smallest candidate component as a fraction of the coarse image (and at
/// least [`MIN_COMPONENT_PX`] coarse pixels): noise specks are not blocks.
const MIN_COMPONENT_FRACTION: f64 = 0.002;
/// Smallest candidate component, coarse pixels.
const MIN_COMPONENT_PX: f64 = 16.0;
/// Largest components examined per split (by area).
const COMPONENTS_PER_SPLIT: usize = 3;
/// Plausible width / height of a block's bounding box: a side photo of a
/// tread block is wider than tall, never a line.
const ASPECT_RANGE: std::ops::RangeInclusive<f64> = 0.1..=20.0;
/// Smallest fill of the bounding box by the hole-filled component: a block
/// is compact, a shadow or a cable is not.
const MIN_BBOX_FILL: f64 = 0.5;
/// The darkest split wins whose best component has at least this fraction
/// of the largest candidate's area (a dark board or mount joined to the
/// block makes a larger component at a brighter split).
const MIN_AREA_OF_LARGEST: f64 = 0.6;
/// Chamfer distance steps (3-4 chamfer: axial 3, diagonal 4, an integer
/// approximation of 1 : sqrt 2).
const CHAMFER_AXIAL: u32 = 3;
const CHAMFER_DIAGONAL: u32 = 4;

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

/// Box-average the luma of `img` by `f` x `f` blocks (Rec. 709 weights of
/// [`crate::photo::luma`]). The channels are summed as integers per block
/// (exact) and weighted once per block: one pass over the photo without a
/// division or float conversion per pixel.
fn downsample(img: &RgbImage, f: u32) -> GrayF32 {
    let (w, h) = img.dimensions();
    let (cw, ch) = (w.div_ceil(f), h.div_ceil(f));
    let (fu, wu, cwu) = (f as usize, w as usize, cw as usize);
    let mut sum = vec![[0u32; 3]; cwu * ch as usize];
    let raw = img.as_raw();
    for (y, row) in raw.chunks_exact(3 * wu).enumerate() {
        let cells = &mut sum[(y / fu) * cwu..(y / fu + 1) * cwu];
        for (cell, px) in cells.iter_mut().zip(row.chunks(3 * fu)) {
            let (mut r, mut g, mut b) = (0u32, 0u32, 0u32);
            for p in px.chunks_exact(3) {
                r += p[0] as u32;
                g += p[1] as u32;
                b += p[2] as u32;
            }
            cell[0] += r;
            cell[1] += g;
            cell[2] += b;
        }
    }
    let data = sum
        .iter()
        .enumerate()
        .map(|(i, s)| {
            let (cx, cy) = ((i % cwu) as u32, (i / cwu) as u32);
            let n = ((w - cx * f).min(f) * (h - cy * f).min(f)).max(1) as f64;
            ((0.2125 * s[0] as f64 + 0.7154 * s[1] as f64 + 0.0721 * s[2] as f64) / (255.0 * n))
                as f32
        })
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

/// Downsampled block detection and automatic seed (step 1 of the module
/// documentation). Errors: all-black image, no contrast, no compact dark
/// region away from the image border.
pub fn detect_block(img: &RgbImage, p: &RobustParams) -> Result<BlockDetection, ContourError> {
    let (w, h) = img.dimensions();
    if w < MIN_PHOTO_SIDE_PX || h < MIN_PHOTO_SIDE_PX {
        return Err(no_block(format!("the image is only {w} x {h} px")));
    }
    let f = w
        .max(h)
        .div_ceil(p.coarse_max_side.max(MIN_COARSE_SIDE_PX))
        .max(1);
    let coarse = downsample(img, f);
    let (cw, ch) = (coarse.width() as usize, coarse.height() as usize);
    let thresholds = grey_splits(coarse.as_raw())?;
    let cands: Vec<Candidate> = thresholds
        .iter()
        .filter_map(|&t| best_component(coarse.as_raw(), t, cw, ch))
        .collect();
    let chosen = choose(cands).ok_or_else(|| {
        no_block(format!(
            "no compact dark region away from the image border (grey splits tried: {})",
            thresholds
                .iter()
                .map(|t| format!("{t:.3}"))
                .collect::<Vec<_>>()
                .join(", ")
        ))
    })?;
    let bb = chosen.bbox;
    let fw = bb[2] - bb[0] + 3;
    let imax = deepest_point(&chosen.filled, fw);
    let (sc, sr) = (imax % fw + bb[0] - 1, imax / fw + bb[1] - 1);
    let seed_px = [
        ((sc as f64 + 0.5) * f as f64 - 0.5).min(w as f64 - 1.0),
        ((sr as f64 + 0.5) * f as f64 - 0.5).min(h as f64 - 1.0),
    ];
    let coarse_mask = chosen.coarse_mask(cw, ch);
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
        threshold: chosen.threshold,
        coarse,
        coarse_mask,
    })
}

/// The candidate grey splits of the coarse image: Otsu's threshold, then
/// Otsu's threshold of the dark class, ... ([`OTSU_LEVELS`] at most).
/// Errors: an all-black image or one without contrast.
fn grey_splits(vals: &[f32]) -> Result<Vec<f32>, ContourError> {
    let max = vals.iter().cloned().fold(0f32, f32::max);
    if max < ALL_BLACK_MAX_GREY {
        return Err(ContourError::AllBlack { max: max as f64 });
    }
    // The 1st and 99th percentiles by selection (the values of a full sort).
    let mut sorted = vals.to_vec();
    let (i1, i99) = (sorted.len() / 100, sorted.len() * 99 / 100);
    let p1 = *sorted.select_nth_unstable_by(i1, |a, b| a.total_cmp(b)).1;
    let p99 = *sorted.select_nth_unstable_by(i99, |a, b| a.total_cmp(b)).1;
    if p99 - p1 < MIN_CONTRAST_GREY {
        return Err(no_block(format!(
            "the image has no contrast (1st to 99th percentile grey {p1:.3} to {p99:.3})"
        )));
    }
    let mut thresholds = Vec::new();
    let mut below = 2.0f32;
    for _ in 0..OTSU_LEVELS {
        match otsu(vals, below) {
            Some(t) if t < below => {
                thresholds.push(t);
                below = t;
            }
            _ => break,
        }
    }
    Ok(thresholds)
}

/// The best compact dark component of one grey split.
struct Candidate {
    /// The split, grey value.
    threshold: f32,
    /// Area of the hole-filled component, coarse pixels.
    area: usize,
    /// The hole-filled component inside its bounding box plus a 1 px frame.
    filled: Vec<bool>,
    /// Bounding box on the coarse grid `[c0, r0, c1, r1]`.
    bbox: [usize; 4],
}

impl Candidate {
    /// The component as a mask of the whole coarse grid (255 inside).
    fn coarse_mask(&self, cw: usize, ch: usize) -> GrayImage {
        let bb = self.bbox;
        let (fw, fh) = (bb[2] - bb[0] + 3, bb[3] - bb[1] + 3);
        let mut coarse_mask = GrayImage::new(cw as u32, ch as u32);
        for r in 0..fh - 2 {
            for c in 0..fw - 2 {
                if self.filled[(r + 1) * fw + c + 1] {
                    coarse_mask.put_pixel(
                        (c + bb[0]) as u32,
                        (r + bb[1]) as u32,
                        image::Luma([255]),
                    );
                }
            }
        }
        coarse_mask
    }
}

/// Of the dark 4-connected components at split `t` that do not touch the
/// border, the largest compact one (plausible aspect, bounding box at least
/// half filled once its holes are filled), among the
/// [`COMPONENTS_PER_SPLIT`] largest.
fn best_component(vals: &[f32], t: f32, cw: usize, ch: usize) -> Option<Candidate> {
    let min_area = (MIN_COMPONENT_FRACTION * (cw * ch) as f64).max(MIN_COMPONENT_PX) as usize;
    let mask: Vec<bool> = vals.iter().map(|&v| v < t).collect();
    let (lab, stats) = components(&mask, cw, ch);
    let mut order: Vec<usize> = (0..stats.len())
        .filter(|&k| !stats[k].touches_border && stats[k].area >= min_area)
        .collect();
    order.sort_by(|&a, &b| stats[b].area.cmp(&stats[a].area));
    let mut best: Option<Candidate> = None;
    for &k in order.iter().take(COMPONENTS_PER_SPLIT) {
        let bb = stats[k].bbox;
        let (bw, bh) = (bb[2] - bb[0] + 1, bb[3] - bb[1] + 1);
        let aspect = bw as f64 / bh as f64;
        if !ASPECT_RANGE.contains(&aspect) {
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
        if (filled as f64) < MIN_BBOX_FILL * (bw * bh) as f64 {
            continue;
        }
        if best.as_ref().map(|b| filled > b.area).unwrap_or(true) {
            best = Some(Candidate {
                threshold: t,
                area: filled,
                filled: sub,
                bbox: bb,
            });
        }
    }
    best
}

/// The darkest split whose component has at least [`MIN_AREA_OF_LARGEST`]
/// of the largest candidate's area; `None` without candidates.
fn choose(mut cands: Vec<Candidate>) -> Option<Candidate> {
    let max_area = cands.iter().map(|c| c.area).max()?;
    cands.sort_by(|a, b| a.threshold.partial_cmp(&b.threshold).unwrap());
    cands
        .into_iter()
        .find(|c| c.area as f64 >= MIN_AREA_OF_LARGEST * max_area as f64)
}

/// Flat index of the deepest point of a mask `fw` wide with a false frame
/// (3-4 chamfer distance transform, two passes; the first index of the
/// maximum).
fn deepest_point(sub: &[bool], fw: usize) -> usize {
    let fh = sub.len() / fw;
    let (a, d4) = (CHAMFER_AXIAL, CHAMFER_DIAGONAL);
    let big = u32::MAX / 4;
    let mut d: Vec<u32> = sub.iter().map(|&b| if b { big } else { 0 }).collect();
    for r in 1..fh - 1 {
        for c in 1..fw - 1 {
            let i = r * fw + c;
            if d[i] > 0 {
                let v = (d[i - 1] + a)
                    .min(d[i - fw] + a)
                    .min(d[i - fw - 1] + d4)
                    .min(d[i - fw + 1] + d4);
                d[i] = d[i].min(v);
            }
        }
    }
    for r in (1..fh - 1).rev() {
        for c in (1..fw - 1).rev() {
            let i = r * fw + c;
            if d[i] > 0 {
                let v = (d[i + 1] + a)
                    .min(d[i + fw] + a)
                    .min(d[i + fw + 1] + d4)
                    .min(d[i + fw - 1] + d4);
                d[i] = d[i].min(v);
            }
        }
    }
    d.iter()
        .enumerate()
        .max_by_key(|(i, &v)| (v, std::cmp::Reverse(*i)))
        .expect("non-empty")
        .0
}

/// Debug image of the detection: the coarse grey image, the block tinted,
/// the seed crossed.
pub(super) fn debug_image(det: &BlockDetection) -> RgbImage {
    let f = det.factor as f64;
    let mut im = draw::gray_to_rgb(&det.coarse, 0.0, 1.0, false);
    let m: Vec<bool> = det.coarse_mask.as_raw().iter().map(|&v| v > 0).collect();
    draw::tint(&mut im, &m, [0, 120, 255], 0.5);
    draw::cross(
        &mut im,
        [det.seed_px[0] / f, det.seed_px[1] / f],
        4.0,
        [255, 0, 0],
    );
    im
}
