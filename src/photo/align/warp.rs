//! Warp of the after photo into the before photo's frame (Section 2.5.1:
//! "the second image (after the wear test) is warped according to a given
//! coordinate transformation"), image samplers, and transforms of point lists.

use super::lens::PairMap;
use super::transform::Affine2;
use image::{GrayImage, RgbImage};

/// Bilinear sample of a grey image at `(column, row)` (pixel centres at
/// integers); `None` outside `[0, w-1] x [0, h-1]`.
#[inline]
pub fn sample_bilinear(img: &GrayImage, x: f64, y: f64) -> Option<f32> {
    let (w, h) = img.dimensions();
    if !(x >= 0.0 && y >= 0.0 && x <= (w - 1) as f64 && y <= (h - 1) as f64) {
        return None;
    }
    let x0 = (x.floor() as u32).min(w.saturating_sub(2));
    let y0 = (y.floor() as u32).min(h.saturating_sub(2));
    let fx = (x - x0 as f64) as f32;
    let fy = (y - y0 as f64) as f32;
    let p = img.as_raw();
    let i = (y0 * w + x0) as usize;
    let w = w as usize;
    let (a, b, c, d) = (
        p[i] as f32,
        p[i + 1] as f32,
        p[i + w] as f32,
        p[i + w + 1] as f32,
    );
    let top = a + fx * (b - a);
    let bot = c + fx * (d - c);
    Some(top + fy * (bot - top))
}

/// Keys' cubic convolution weights (a = -0.5, Catmull-Rom) for offset `t` in [0, 1).
#[inline]
fn cubic_weights(t: f32) -> [f32; 4] {
    let t2 = t * t;
    let t3 = t2 * t;
    [
        -0.5 * t3 + t2 - 0.5 * t,
        1.5 * t3 - 2.5 * t2 + 1.0,
        -1.5 * t3 + 2.0 * t2 + 0.5 * t,
        0.5 * t3 - 0.5 * t2,
    ]
}

/// Bicubic (Keys, a = -0.5) sample; `None` unless the 4x4 support lies
/// inside the image. Used for the sub-pixel refinement, where bilinear
/// interpolation's phase-dependent smoothing biases the estimated shift.
#[inline]
pub fn sample_bicubic(img: &GrayImage, x: f64, y: f64) -> Option<f32> {
    let (w, h) = img.dimensions();
    let xf = x.floor();
    let yf = y.floor();
    if !(xf >= 1.0 && yf >= 1.0 && xf + 2.0 < w as f64 && yf + 2.0 < h as f64) {
        return None;
    }
    let (x0, y0) = (xf as usize - 1, yf as usize - 1);
    let wx = cubic_weights((x - xf) as f32);
    let wy = cubic_weights((y - yf) as f32);
    let p = img.as_raw();
    let w = w as usize;
    let mut acc = 0f32;
    for (j, wyj) in wy.iter().enumerate() {
        let r = &p[(y0 + j) * w + x0..(y0 + j) * w + x0 + 4];
        let row =
            wx[0] * r[0] as f32 + wx[1] * r[1] as f32 + wx[2] * r[2] as f32 + wx[3] * r[3] as f32;
        acc += wyj * row;
    }
    Some(acc)
}

/// Warp `after` into the before frame: output pixel `p` (before frame, size
/// `width` x `height`) takes the bilinear sample of `after` at
/// `before_to_after(p)`; pixels that fall outside the after photo are black.
pub fn warp_rgb(after: &RgbImage, before_to_after: &Affine2, width: u32, height: u32) -> RgbImage {
    let (aw, ah) = after.dimensions();
    let src = after.as_raw();
    let mut out = vec![0u8; (width * height * 3) as usize];
    let m = before_to_after.m;
    let (maxx, maxy) = ((aw - 1) as f64, (ah - 1) as f64);
    for j in 0..height as usize {
        let row = &mut out[j * width as usize * 3..(j + 1) * width as usize * 3];
        let mut x = m[0][1] * j as f64 + m[0][2];
        let mut y = m[1][1] * j as f64 + m[1][2];
        for o in row.chunks_exact_mut(3) {
            if x >= 0.0 && y >= 0.0 && x <= maxx && y <= maxy {
                sample_rgb(src, aw, ah, x, y, o);
            }
            x += m[0][0];
            y += m[1][0];
        }
    }
    RgbImage::from_raw(width, height, out).expect("buffer size")
}

/// Bilinear sample of an interleaved `aw x ah` RGB buffer at `(x, y)`
/// (inside the photo) into `o`.
#[inline]
fn sample_rgb(src: &[u8], aw: u32, ah: u32, x: f64, y: f64, o: &mut [u8]) {
    let x0 = (x as u32).min(aw.saturating_sub(2));
    let y0 = (y as u32).min(ah.saturating_sub(2));
    let fx = (x - x0 as f64) as f32;
    let fy = (y - y0 as f64) as f32;
    let i = ((y0 * aw + x0) * 3) as usize;
    bilinear_rgb(src, i, (aw * 3) as usize, fx, fy, o);
}

/// Bilinear sample of an interleaved RGB buffer: `i` is the index of the
/// top-left neighbour's red byte, `stride` the row length in bytes, (fx, fy)
/// the fractional offsets; rounds to the nearest byte into `o`.
#[inline]
fn bilinear_rgb(src: &[u8], i: usize, stride: usize, fx: f32, fy: f32, o: &mut [u8]) {
    for c in 0..3 {
        let a = src[i + c] as f32;
        let b = src[i + 3 + c] as f32;
        let cc = src[i + stride + c] as f32;
        let d = src[i + stride + 3 + c] as f32;
        let top = a + fx * (b - a);
        let bot = cc + fx * (d - cc);
        o[c] = (top + fy * (bot - top) + 0.5) as u8;
    }
}

/// Warp `after` into the before frame through the composite pair map
/// (lens distortion included): output pixel `p` takes the bilinear sample of
/// `after` at `map.before_to_after(p)`; outside the after photo is black.
/// With k1 = 0 it is [`warp_rgb`] of the similarity. With a lens the map is
/// evaluated exactly on a grid of every [`WARP_GRID`] px and interpolated
/// bilinearly in between (undistorting every pixel by Newton's method would
/// cost about as much as the rest of the photos command). The
/// interpolation error is at most `G^2/8 (|f_xx| + |f_yy|) <= 1.5 G^2 |k1| / R`
/// px (second derivatives of the cubic radial term `<= 6 |k1| / R`): 4e-4 px
/// for k1 = -0.006, R = 1500 px.
pub fn warp_rgb_pair(after: &RgbImage, map: &PairMap, width: u32, height: u32) -> RgbImage {
    if map.lens.k1 == 0.0 {
        return warp_rgb(after, &map.similarity, width, height);
    }
    let grid = MapGrid::new(map, width, height);
    let (aw, ah) = after.dimensions();
    let src = after.as_raw();
    let mut out = vec![0u8; (width * height * 3) as usize];
    let (maxx, maxy) = ((aw - 1) as f64, (ah - 1) as f64);
    for j in 0..height as usize {
        let row = &mut out[j * width as usize * 3..(j + 1) * width as usize * 3];
        for (i, o) in row.chunks_exact_mut(3).enumerate() {
            let [x, y] = grid.at(i, j);
            if x >= 0.0 && y >= 0.0 && x <= maxx && y <= maxy {
                sample_rgb(src, aw, ah, x, y, o);
            }
        }
    }
    RgbImage::from_raw(width, height, out).expect("buffer size")
}

/// Grid step of [`warp_rgb_pair`], px.
pub const WARP_GRID: usize = 8;

/// A pair map sampled exactly every [`WARP_GRID`] px (and on the last row
/// and column), bilinearly interpolated in between.
pub struct MapGrid {
    cols: Vec<usize>,
    rows: Vec<usize>,
    nodes: Vec<[f64; 2]>,
}

impl MapGrid {
    /// Sample `map.before_to_after` on the grid of a `width` x `height` frame.
    pub fn new(map: &PairMap, width: u32, height: u32) -> Self {
        let axis = |n: u32| -> Vec<usize> {
            let last = n.max(1) as usize - 1;
            let mut v: Vec<usize> = (0..=last).step_by(WARP_GRID).collect();
            if *v.last().expect("non-empty") != last {
                v.push(last);
            }
            v
        };
        let (cols, rows) = (axis(width), axis(height));
        let mut nodes = Vec::with_capacity(cols.len() * rows.len());
        for &r in &rows {
            for &c in &cols {
                nodes.push(map.before_to_after([c as f64, r as f64]));
            }
        }
        MapGrid { cols, rows, nodes }
    }

    /// The interpolated map at pixel `(i, j)`.
    #[inline]
    pub fn at(&self, i: usize, j: usize) -> [f64; 2] {
        let l = (i / WARP_GRID).min(self.cols.len().saturating_sub(2));
        let k = (j / WARP_GRID).min(self.rows.len().saturating_sub(2));
        let nc = self.cols.len();
        let (c0, c1) = (self.cols[l], self.cols[(l + 1).min(nc - 1)]);
        let (r0, r1) = (self.rows[k], self.rows[(k + 1).min(self.rows.len() - 1)]);
        let fx = if c1 > c0 {
            (i - c0) as f64 / (c1 - c0) as f64
        } else {
            0.0
        };
        let fy = if r1 > r0 {
            (j - r0) as f64 / (r1 - r0) as f64
        } else {
            0.0
        };
        let l1 = (l + 1).min(nc - 1);
        let k1 = (k + 1).min(self.rows.len() - 1);
        let (a, b) = (self.nodes[k * nc + l], self.nodes[k * nc + l1]);
        let (c, d) = (self.nodes[k1 * nc + l], self.nodes[k1 * nc + l1]);
        let mut q = [0.0; 2];
        for t in 0..2 {
            let top = a[t] + fx * (b[t] - a[t]);
            let bot = c[t] + fx * (d[t] - c[t]);
            q[t] = top + fy * (bot - top);
        }
        q
    }
}

/// Apply a transform to a list of points.
pub fn transform_points(t: &Affine2, pts: &[[f64; 2]]) -> Vec<[f64; 2]> {
    pts.iter().map(|p| t.apply(*p)).collect()
}

/// Box-filter downsample by an integer factor (each output pixel is the mean
/// of a `factor` x `factor` block; trailing partial blocks are averaged over
/// the pixels present). Output pixel `i` is centred at `(i + 0.5) f - 0.5`.
pub fn downsample_box(img: &GrayImage, factor: u32) -> GrayImage {
    if factor <= 1 {
        return img.clone();
    }
    let (w, h) = img.dimensions();
    let (ow, oh) = (w.div_ceil(factor), h.div_ceil(factor));
    let p = img.as_raw();
    let mut acc = vec![0u32; ow as usize];
    let mut cnt = vec![0u32; ow as usize];
    let mut out = vec![0u8; (ow * oh) as usize];
    for oy in 0..oh {
        acc.iter_mut().for_each(|v| *v = 0);
        cnt.iter_mut().for_each(|v| *v = 0);
        for y in oy * factor..((oy + 1) * factor).min(h) {
            let row = &p[(y * w) as usize..((y + 1) * w) as usize];
            for (ox, chunk) in row.chunks(factor as usize).enumerate() {
                acc[ox] += chunk.iter().map(|&v| v as u32).sum::<u32>();
                cnt[ox] += chunk.len() as u32;
            }
        }
        let o = &mut out[(oy * ow) as usize..((oy + 1) * ow) as usize];
        for ((v, a), c) in o.iter_mut().zip(&acc).zip(&cnt) {
            *v = ((a + c / 2) / c) as u8;
        }
    }
    GrayImage::from_raw(ow, oh, out).expect("buffer size")
}

/// Grey value `(77 R + 150 G + 29 B) / 256` (Rec. 601 luma in integers).
pub fn to_gray(img: &RgbImage) -> GrayImage {
    let (w, h) = img.dimensions();
    let data: Vec<u8> = img
        .as_raw()
        .chunks_exact(3)
        .map(|c| ((77 * c[0] as u32 + 150 * c[1] as u32 + 29 * c[2] as u32 + 128) >> 8) as u8)
        .collect();
    GrayImage::from_raw(w, h, data).expect("buffer size")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn samplers_reproduce_linear_ramps() {
        let img = GrayImage::from_fn(20, 20, |x, y| image::Luma([(3 * x + 5 * y) as u8]));
        let v = sample_bilinear(&img, 4.25, 7.5).unwrap();
        assert!((v - (3.0 * 4.25 + 5.0 * 7.5)).abs() < 1e-4);
        let c = sample_bicubic(&img, 6.3, 9.8).unwrap();
        assert!((c - (3.0 * 6.3 + 5.0 * 9.8) as f32).abs() < 1e-3);
        assert!(sample_bicubic(&img, 0.5, 5.0).is_none());
    }

    #[test]
    fn warp_by_translation_moves_pixels() {
        let after = RgbImage::from_fn(30, 20, |x, y| image::Rgb([x as u8 * 5, y as u8 * 7, 9]));
        let t = Affine2::similarity(1.0, 0.0, 3.0, 2.0);
        let w = warp_rgb(&after, &t, 30, 20);
        assert_eq!(w.get_pixel(4, 5), after.get_pixel(7, 7));
        assert_eq!(w.get_pixel(29, 19), &image::Rgb([0, 0, 0]));
    }

    #[test]
    fn pair_warp_follows_the_composite_map() {
        use super::super::lens::RadialLens;
        let after = RgbImage::from_fn(60, 40, |x, y| image::Rgb([x as u8 * 4, y as u8 * 6, 9]));
        let map = PairMap {
            similarity: Affine2::similarity(1.0, 0.0, 2.0, 1.0),
            lens: RadialLens::centred(-0.05, 60, 40),
        };
        let w = warp_rgb_pair(&after, &map, 60, 40);
        for (i, j) in [(10u32, 7u32), (30, 20), (50, 30)] {
            let q = map.before_to_after([i as f64, j as f64]);
            // the after photo is linear in x and y: bilinear sampling is exact
            let want = [4.0 * q[0], 6.0 * q[1]];
            let got = w.get_pixel(i, j);
            assert!(
                (got[0] as f64 - want[0]).abs() <= 0.5 + 1e-9,
                "{got:?} {want:?}"
            );
            assert!(
                (got[1] as f64 - want[1]).abs() <= 0.5 + 1e-9,
                "{got:?} {want:?}"
            );
        }
    }

    #[test]
    fn map_grid_is_exact_on_nodes_and_within_its_bound_between() {
        use super::super::lens::RadialLens;
        let (w, h) = (2401u32, 1803u32);
        let map = PairMap {
            similarity: Affine2::similarity(1.015, -1.35f64.to_radians(), -44.3, -25.7),
            lens: RadialLens::centred(-0.006, w, h),
        };
        let g = MapGrid::new(&map, w, h);
        let bound = 1.5 * (WARP_GRID * WARP_GRID) as f64 * 0.006 / map.lens.radius_px;
        let mut worst = 0.0f64;
        for (i, j) in [
            (0, 0),
            (8, 16),
            (2400, 1802),
            (2400, 0),
            (0, 1802),
            (1203, 905),
            (3, 1801),
            (2399, 5),
        ] {
            let e = map.before_to_after([i as f64, j as f64]);
            let q = g.at(i, j);
            let d = (q[0] - e[0]).hypot(q[1] - e[1]);
            if i % WARP_GRID == 0 && j % WARP_GRID == 0 || (i == 2400 && j == 1802) {
                assert!(d < 1e-9, "node ({i}, {j}): {d}");
            }
            worst = worst.max(d);
        }
        for j in (0..h as usize).step_by(37) {
            for i in (0..w as usize).step_by(41) {
                let e = map.before_to_after([i as f64, j as f64]);
                let q = g.at(i, j);
                worst = worst.max((q[0] - e[0]).hypot(q[1] - e[1]));
            }
        }
        assert!(worst <= bound, "{worst} > {bound}");
        assert!(worst > 0.0);
    }

    #[test]
    fn box_downsample_centres() {
        let img = GrayImage::from_fn(8, 8, |x, _| image::Luma([(10 * x) as u8]));
        let d = downsample_box(&img, 4);
        assert_eq!(d.dimensions(), (2, 2));
        // Output pixel 0 covers x = 0..3, mean 15 = value at x = 1.5 = (0 + 0.5) * 4 - 0.5.
        assert_eq!(d.get_pixel(0, 0)[0], 15);
    }
}
