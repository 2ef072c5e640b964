//! Exact area coverage of polygons on the pixel grid (anti-aliasing).
//!
//! Each pixel gets the exact fraction of its square covered by the polygon
//! (a box filter, the limit of n x n supersampling as n grows), computed by
//! the signed-area accumulation of scanline font rasterisers (R. Levien's
//! font-rs, after libart): every edge deposits, row by row, the signed area
//! it sweeps into a difference buffer, and a prefix sum along each row gives
//! the winding-weighted coverage. Cost is linear in the edge length plus the
//! pixel count, with no per-pixel distance queries; written here because no
//! crate in the dependency set rasterises polygons with exact coverage
//! (imageproc's polygon drawing is aliased).
//!
//! Pixel convention: pixel (column c, row r) is the unit square centred at
//! (c, r) in pixel coordinates. Overlapping polygons of the same
//! orientation (block plus stuck particles) are united by clamping the
//! coverage to 1.

use crate::error::{Error, Result};

/// Coverage in [0, 1] of the union of `polygons` (pixel coordinates,
/// column/row, any orientation) on a `w` x `h` grid, row-major.
/// Fails if a vertex lies outside the image.
pub fn coverage(polygons: &[Vec<[f64; 2]>], w: usize, h: usize) -> Result<Vec<f32>> {
    let stride = w + 2;
    let mut acc = vec![0.0f32; stride * h];
    for poly in polygons {
        for p in poly {
            if !(p[0] >= 0.0 && p[0] <= w as f64 - 1.0 && p[1] >= 0.0 && p[1] <= h as f64 - 1.0) {
                return Err(Error::Argument {
                    name: "image size".into(),
                    value: format!("{w} x {h} px"),
                    reason: format!(
                        "the block does not fit in the photo (a contour point falls at \
                         column {:.1}, row {:.1}); enlarge image_size_px or lower px_per_mm",
                        p[0], p[1]
                    ),
                });
            }
        }
        let n = poly.len();
        for i in 0..n {
            let a = poly[i];
            let b = poly[(i + 1) % n];
            // pixel squares are [c - 0.5, c + 0.5]: shift to cell coordinates
            draw_line(
                &mut acc,
                stride,
                h,
                [a[0] + 0.5, a[1] + 0.5],
                [b[0] + 0.5, b[1] + 0.5],
            );
        }
    }
    let mut out = vec![0.0f32; w * h];
    for r in 0..h {
        let row = &acc[r * stride..r * stride + w];
        let mut s = 0.0f32;
        for (o, a) in out[r * w..(r + 1) * w].iter_mut().zip(row) {
            s += a;
            *o = s.abs().min(1.0);
        }
    }
    Ok(out)
}

/// Deposit the signed area swept by the segment p0 -> p1 (cell coordinates:
/// cell (x, y) is [x, x+1] x [y, y+1]); both points inside [0, w] x [0, h].
fn draw_line(acc: &mut [f32], stride: usize, h: usize, p0: [f64; 2], p1: [f64; 2]) {
    if (p0[1] - p1[1]).abs() <= 1e-12 {
        return;
    }
    let (dir, p0, p1) = if p0[1] < p1[1] {
        (1.0, p0, p1)
    } else {
        (-1.0, p1, p0)
    };
    let dxdy = (p1[0] - p0[0]) / (p1[1] - p0[1]);
    let mut x = p0[0];
    let y0 = p0[1].floor() as usize;
    let y1 = (p1[1].ceil() as usize).min(h);
    for y in y0..y1 {
        let line = y * stride;
        let dy = ((y + 1) as f64).min(p1[1]) - (y as f64).max(p0[1]);
        let xnext = x + dxdy * dy;
        let d = dy * dir;
        let (xa, xb) = if x < xnext { (x, xnext) } else { (xnext, x) };
        let xa_floor = xa.floor();
        let xai = xa_floor as usize;
        let xb_ceil = xb.ceil();
        let xbi = xb_ceil as usize;
        if xbi <= xai + 1 {
            // the segment stays within one cell in this row
            let xmf = 0.5 * (x + xnext) - xa_floor;
            acc[line + xai] += (d - d * xmf) as f32;
            acc[line + xai + 1] += (d * xmf) as f32;
        } else {
            let s = 1.0 / (xb - xa);
            let xaf = xa - xa_floor;
            let a0 = 0.5 * s * (1.0 - xaf) * (1.0 - xaf);
            let xbf = xb - xb_ceil + 1.0;
            let am = 0.5 * s * xbf * xbf;
            acc[line + xai] += (d * a0) as f32;
            if xbi == xai + 2 {
                acc[line + xai + 1] += (d * (1.0 - a0 - am)) as f32;
            } else {
                let a1 = s * (1.5 - xaf);
                acc[line + xai + 1] += (d * (a1 - a0)) as f32;
                for xi in xai + 2..xbi - 1 {
                    acc[line + xi] += (d * s) as f32;
                }
                let a2 = a1 + (xbi - xai - 3) as f64 * s;
                acc[line + xbi - 1] += (d * (1.0 - a2 - am)) as f32;
            }
            acc[line + xbi] += (d * am) as f32;
        }
        x = xnext;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Coverage of a pixel by brute-force supersampling.
    fn brute(poly: &[[f64; 2]], c: usize, r: usize, n: usize) -> f64 {
        let mut k = 0;
        for i in 0..n {
            for j in 0..n {
                let p = [
                    c as f64 - 0.5 + (i as f64 + 0.5) / n as f64,
                    r as f64 - 0.5 + (j as f64 + 0.5) / n as f64,
                ];
                if crate::synth::shape::point_in_polygon(p, poly) {
                    k += 1;
                }
            }
        }
        k as f64 / (n * n) as f64
    }

    #[test]
    fn exact_area_of_a_rotated_square_and_a_disc() {
        // rotated square: total coverage equals its area, pixels match
        // 64 x 64 supersampling within its sampling error
        let (cx, cy, s, t) = (20.3, 17.8, 11.0, 0.37f64);
        let sq: Vec<[f64; 2]> = (0..4)
            .map(|k| {
                let a = t + k as f64 * std::f64::consts::FRAC_PI_2;
                [cx + s * a.cos(), cy + s * a.sin()]
            })
            .collect();
        let cov = coverage(std::slice::from_ref(&sq), 48, 40).unwrap();
        let total: f64 = cov.iter().map(|&v| v as f64).sum();
        let area = 2.0 * s * s;
        assert!((total - area).abs() < 1e-3, "{total} vs {area}");
        for r in 0..40 {
            for c in 0..48 {
                let v = cov[r * 48 + c] as f64;
                if v > 0.0 && v < 1.0 {
                    assert!((v - brute(&sq, c, r, 64)).abs() < 0.03);
                }
            }
        }
        // clockwise disc and the union with an overlapping disc
        let disc = |cx: f64, cy: f64, r: f64, ccw: bool| -> Vec<[f64; 2]> {
            (0..400)
                .map(|k| {
                    let a = std::f64::consts::TAU * k as f64 / 400.0 * if ccw { 1.0 } else { -1.0 };
                    [cx + r * a.cos(), cy + r * a.sin()]
                })
                .collect()
        };
        let d1 = disc(15.0, 15.0, 8.0, false);
        let cov = coverage(std::slice::from_ref(&d1), 32, 32).unwrap();
        let total: f64 = cov.iter().map(|&v| v as f64).sum();
        let exact = crate::synth::shape::polygon_area(&d1).abs();
        assert!((total - exact).abs() < 1e-3);
        let d2 = disc(15.0, 14.0, 3.0, false);
        let cov2 = coverage(&[d1, d2], 32, 32).unwrap();
        assert!(cov2.iter().all(|&v| v <= 1.0));
        let total2: f64 = cov2.iter().map(|&v| v as f64).sum();
        assert!(
            (total2 - exact).abs() < 1e-3,
            "inner disc must not add area"
        );
        assert!(coverage(&[vec![[-1.0, 2.0], [5.0, 2.0], [5.0, 6.0]]], 10, 10).is_err());
    }
}
