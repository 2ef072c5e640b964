//! Region growing on a pixel grid: the one routine behind the flood fill
//! of Section 2.5.1, connected-component labelling, hole filling and
//! keeping the component of a seed.
//!
//! Pixels are flat indices `i = row * w + column` (x = column, y = row,
//! row down). A region grows from its seeds to every neighbour for which a
//! predicate holds; the result is a set, so it does not depend on the order
//! in which pixels are visited (explicit stack: no recursion).

use image::GrayImage;

/// Which neighbours a region grows to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Connectivity {
    /// Left, right, up, down.
    Four,
    /// The 8 pixels around (scikit-image's full connectivity).
    Eight,
}

/// Grow a region on a `w x h` grid. The `seeds` join unconditionally (unless
/// already `reached`); afterwards every neighbour `j` (by `conn`) of a joined
/// pixel joins when it is not yet `reached` and `joins(j)`. Each joined pixel
/// is marked in `reached` and passed to `on_join` once.
pub fn grow_region(
    w: usize,
    h: usize,
    conn: Connectivity,
    reached: &mut [bool],
    seeds: impl IntoIterator<Item = usize>,
    joins: impl Fn(usize) -> bool,
    mut on_join: impl FnMut(usize),
) {
    debug_assert_eq!(reached.len(), w * h);
    let mut stack = Vec::new();
    for s in seeds {
        if !reached[s] {
            reached[s] = true;
            on_join(s);
            stack.push(s);
        }
    }
    while let Some(i) = stack.pop() {
        let (c, r) = (i % w, i / w);
        let mut visit = |j: usize| {
            if !reached[j] && joins(j) {
                reached[j] = true;
                on_join(j);
                stack.push(j);
            }
        };
        match conn {
            Connectivity::Four => {
                if c > 0 {
                    visit(i - 1);
                }
                if c + 1 < w {
                    visit(i + 1);
                }
                if r > 0 {
                    visit(i - w);
                }
                if r + 1 < h {
                    visit(i + w);
                }
            }
            Connectivity::Eight => {
                for rr in r.saturating_sub(1)..=(r + 1).min(h - 1) {
                    for cc in c.saturating_sub(1)..=(c + 1).min(w - 1) {
                        visit(rr * w + cc);
                    }
                }
            }
        }
    }
}

/// Area, bounding box `[c0, r0, c1, r1]` and whether a component touches
/// the image border.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ComponentStats {
    /// Number of pixels.
    pub area: usize,
    /// Bounding box `[col_min, row_min, col_max, row_max]`.
    pub bbox: [usize; 4],
    /// The component reaches the first or last row or column.
    pub touches_border: bool,
}

/// 4-connected components of `mask` (true = foreground). Returns labels
/// (0 = background, k >= 1, in raster order of the components' first pixel)
/// and the stats of label k at index k - 1.
pub fn components(mask: &[bool], w: usize, h: usize) -> (Vec<u32>, Vec<ComponentStats>) {
    let mut lab = vec![0u32; w * h];
    let mut reached = vec![false; w * h];
    let mut stats = Vec::new();
    for start in 0..w * h {
        if !mask[start] || reached[start] {
            continue;
        }
        let id = stats.len() as u32 + 1;
        let mut area = 0;
        let mut bb = [usize::MAX, usize::MAX, 0, 0];
        grow_region(
            w,
            h,
            Connectivity::Four,
            &mut reached,
            [start],
            |j| mask[j],
            |i| {
                let (c, r) = (i % w, i / w);
                lab[i] = id;
                area += 1;
                bb[0] = bb[0].min(c);
                bb[1] = bb[1].min(r);
                bb[2] = bb[2].max(c);
                bb[3] = bb[3].max(r);
            },
        );
        let touches_border = bb[0] == 0 || bb[1] == 0 || bb[2] == w - 1 || bb[3] == h - 1;
        stats.push(ComponentStats {
            area,
            bbox: bb,
            touches_border,
        });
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

/// A boolean mask as a grey image (255 = true).
pub(crate) fn to_gray_image(m: &[bool], w: u32, h: u32) -> GrayImage {
    GrayImage::from_raw(w, h, m.iter().map(|&b| if b { 255 } else { 0 }).collect())
        .expect("size matches")
}

/// Scanline (span) flood fill, 4-connected, on a `w x h` grid: from each
/// seed, every pixel reachable through pixels with `joins` true that are
/// not yet `reached` is marked in `reached`. The same set as
/// [`grow_region`] with [`Connectivity::Four`] (a connected set does not
/// depend on the visiting order), with one stack entry per run of a row
/// instead of one per pixel (Heckbert 1990, "A seed fill algorithm",
/// Graphics Gems I): the fills of a block region run several times faster.
pub(crate) fn span_fill(
    w: usize,
    h: usize,
    reached: &mut [bool],
    seeds: impl IntoIterator<Item = usize>,
    joins: impl Fn(usize) -> bool,
) {
    debug_assert_eq!(reached.len(), w * h);
    let mut stack: Vec<usize> = Vec::new();
    let open = |reached: &[bool], i: usize| !reached[i] && joins(i);
    for s in seeds {
        stack.push(s);
        while let Some(i) = stack.pop() {
            if !open(reached, i) {
                continue;
            }
            let row = i - i % w;
            let (mut l, mut r) = (i, i);
            while l > row && open(reached, l - 1) {
                l -= 1;
            }
            while r + 1 < row + w && open(reached, r + 1) {
                r += 1;
            }
            reached[l..=r].fill(true);
            let y = row / w;
            for ny in [y.wrapping_sub(1), y + 1] {
                if ny >= h {
                    continue;
                }
                let off = ny * w;
                let mut inside = false;
                for j in l + off - row..=r + off - row {
                    let o = open(reached, j);
                    if o && !inside {
                        stack.push(j);
                    }
                    inside = o;
                }
            }
        }
    }
}

/// [`fill_holes`] in place on a boolean mask.
pub(crate) fn fill_holes_bool(m: &mut [bool], w: usize, h: usize) {
    let mut reached = vec![false; w * h];
    let border = (0..w)
        .flat_map(|c| [c, (h - 1) * w + c])
        .chain((0..h).flat_map(|r| [r * w, r * w + w - 1]))
        .filter(|&i| !m[i])
        .collect::<Vec<_>>();
    span_fill(w, h, &mut reached, border, |j| !m[j]);
    for (v, &rch) in m.iter_mut().zip(&reached) {
        if !rch {
            *v = true;
        }
    }
}

/// Keep only the 4-connected component of `m` containing `seed` (all false
/// if the seed is not in `m`).
pub(crate) fn keep_component(m: &mut [bool], w: usize, h: usize, seed: usize) {
    let mut keep = vec![false; w * h];
    if m[seed] {
        span_fill(w, h, &mut keep, [seed], |j| m[j]);
    }
    m.copy_from_slice(&keep);
}

/// First and last column `(lo, hi)` of the foreground of a `w`-wide mask;
/// `lo > hi` when the mask is empty.
pub(crate) fn column_span(mask: &[bool], w: usize) -> (usize, usize) {
    let (mut lo, mut hi) = (usize::MAX, 0usize);
    for row in mask.chunks_exact(w) {
        if let Some(a) = row.iter().position(|&v| v) {
            lo = lo.min(a);
            hi = hi.max(row.iter().rposition(|&v| v).unwrap_or(a));
        }
    }
    (lo, hi)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The span fill reaches exactly the set of the pixel-by-pixel region
    /// growth, on a mask with holes, bays and diagonal contacts (a
    /// deterministic pseudo-random mask of 40 % density).
    #[test]
    fn span_fill_equals_region_growth() {
        let (w, h) = (53usize, 37usize);
        let mut x = 12345u64;
        let mask: Vec<bool> = (0..w * h)
            .map(|_| {
                x = x
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                (x >> 33) % 10 < 6
            })
            .collect();
        for seed in [0usize, 7 * w + 11, w * h - 1, 20 * w + 30] {
            let mut a = vec![false; w * h];
            let mut b = vec![false; w * h];
            grow_region(
                w,
                h,
                Connectivity::Four,
                &mut a,
                [seed],
                |j| mask[j],
                |_| {},
            );
            span_fill(w, h, &mut b, [seed], |j| mask[j]);
            assert_eq!(a, b, "seed {seed}");
            assert!(a.iter().filter(|&&v| v).count() > 0 || !mask[seed]);
        }
        let mut m = mask.clone();
        fill_holes_bool(&mut m, w, h);
        let mut reached = vec![false; w * h];
        let border: Vec<usize> = (0..w * h)
            .filter(|&i| (i % w == 0 || i % w == w - 1 || i / w == 0 || i / w == h - 1) && !mask[i])
            .collect();
        grow_region(
            w,
            h,
            Connectivity::Four,
            &mut reached,
            border,
            |j| !mask[j],
            |_| {},
        );
        let expect: Vec<bool> = reached.iter().map(|&r| !r).collect();
        assert_eq!(m, expect);
        assert_eq!(column_span(&mask, w), (0, w - 1));
    }
}
