//! Marching squares iso-contours with sub-pixel vertices (Section 2.5.1, Fig. 9f).

use super::GrayF32;
use std::collections::HashMap;

/// Iso-contours of `img` at `level` by marching squares (Section 2.5.1, the
/// paper's [26]; scikit-image's `measure.find_contours`): every cell of four
/// neighbouring pixel centres whose corners lie on both sides of `level` gets
/// one segment (two for a saddle), with vertices on the cell edges placed by
/// linear interpolation, `t = (level - f_a) / (f_b - f_a)`. Pixel `(c, r)` has
/// its centre at `(c, r)`; vertices are `(column, row)`.
///
/// "Inside" means `value > level`. Values outside the image count as below
/// the level, so every returned polyline is closed (regions touching the
/// border are closed through the border pixel centres); the first vertex is
/// not repeated. Outer boundaries of inside regions are counter-clockwise in
/// the world sense (y up), holes clockwise. Saddle cells are resolved by the
/// mean of the four corners (inside if above the level).
///
/// Written by hand because imageproc's `find_contours` traces pixel borders of
/// a binary image and has no sub-pixel vertices.
pub fn marching_squares(img: &GrayF32, level: f32) -> Vec<Vec<[f64; 2]>> {
    let (w, h) = img.dimensions();
    let (w, h) = (w as i64, h as i64);
    let src = img.as_raw();
    let level = level as f64;
    const PAD: f64 = -1e30;
    let val = |r: i64, c: i64| -> f64 {
        if r < 0 || c < 0 || r >= h || c >= w {
            PAD
        } else {
            src[(r * w + c) as usize] as f64
        }
    };
    // Edge ids on the padded grid (rows -1..=h, columns -1..=w).
    let w2 = w + 2;
    let hid = |r: i64, c: i64| -> u64 { (2 * ((r + 1) * w2 + (c + 1))) as u64 };
    let vid = |r: i64, c: i64| -> u64 { (2 * ((r + 1) * w2 + (c + 1)) + 1) as u64 };
    let mut next: HashMap<u64, u64> = HashMap::new();
    // Inside flags of the previous row's corners are recomputed; cheap.
    for r in -1..h {
        for c in -1..w {
            let v = [val(r, c), val(r, c + 1), val(r + 1, c + 1), val(r + 1, c)];
            let inside = [v[0] > level, v[1] > level, v[2] > level, v[3] > level];
            if inside.iter().all(|&b| b) || inside.iter().all(|&b| !b) {
                continue;
            }
            // Perimeter edges in clockwise-world order: e_k from corner k to k+1.
            let edges = [hid(r, c), vid(r, c + 1), hid(r + 1, c), vid(r, c)];
            let mut cross: [(u64, bool); 4] = [(0, false); 4];
            let mut n = 0;
            for k in 0..4 {
                let k1 = (k + 1) % 4;
                if inside[k] != inside[k1] {
                    // true = out -> in crossing.
                    cross[n] = (edges[k], !inside[k] && inside[k1]);
                    n += 1;
                }
            }
            if n == 2 {
                let (from, to) = if cross[0].1 {
                    (cross[0].0, cross[1].0)
                } else {
                    (cross[1].0, cross[0].0)
                };
                next.insert(from, to);
            } else {
                let centre_inside = (v[0] + v[1] + v[2] + v[3]) / 4.0 > level;
                for i in 0..4 {
                    if cross[i].1 {
                        let j = if centre_inside {
                            (i + 3) % 4
                        } else {
                            (i + 1) % 4
                        };
                        next.insert(cross[i].0, cross[j].0);
                    }
                }
            }
        }
    }
    let point = |id: u64| -> [f64; 2] {
        let cell = (id / 2) as i64;
        let (r, c) = (cell / w2 - 1, cell % w2 - 1);
        if id.is_multiple_of(2) {
            let (a, b) = (val(r, c), val(r, c + 1));
            let t = ((level - a) / (b - a)).clamp(0.0, 1.0);
            [c as f64 + t, r as f64]
        } else {
            let (a, b) = (val(r, c), val(r + 1, c));
            let t = ((level - a) / (b - a)).clamp(0.0, 1.0);
            [c as f64, r as f64 + t]
        }
    };
    // Trace cycles in a deterministic order (sorted start ids).
    let mut starts: Vec<u64> = next.keys().copied().collect();
    starts.sort_unstable();
    let mut out = Vec::new();
    for s in starts {
        if !next.contains_key(&s) {
            continue;
        }
        let mut poly = Vec::new();
        let mut e = s;
        while let Some(nx) = next.remove(&e) {
            poly.push(point(e));
            e = nx;
        }
        if poly.len() >= 3 {
            out.push(poly);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::photo::signed_area_image;

    /// Exact area of the unit pixel `[x0, x0+1] x [y0, y0+1]` covered by the
    /// disc of radius `rad` at the origin: integral over x of the clipped chord,
    /// composite Simpson (200 intervals) between the kinks of the integrand
    /// (where the circle meets y0 or y0 + 1), so the quadrature is exact to ~1e-9.
    fn disc_coverage(x0: f64, y0: f64, rad: f64) -> f64 {
        let half = |x: f64| -> f64 {
            let s = rad * rad - x * x;
            if s <= 0.0 {
                0.0
            } else {
                s.sqrt()
            }
        };
        let f = |x: f64| -> f64 {
            let hh = half(x);
            let lo = y0.max(-hh);
            let hi = (y0 + 1.0).min(hh);
            (hi - lo).max(0.0)
        };
        let mut knots = vec![x0, x0 + 1.0];
        for y in [y0, y0 + 1.0] {
            if y.abs() < rad {
                let xk = (rad * rad - y * y).sqrt();
                for xx in [xk, -xk] {
                    if xx > x0 && xx < x0 + 1.0 {
                        knots.push(xx);
                    }
                }
            }
        }
        for xx in [rad, -rad] {
            if xx > x0 && xx < x0 + 1.0 {
                knots.push(xx);
            }
        }
        knots.sort_by(|a, b| a.partial_cmp(b).unwrap());
        let mut area = 0.0;
        for k in knots.windows(2) {
            let (a, b) = (k[0], k[1]);
            let m = 200;
            let hstep = (b - a) / m as f64;
            let mut s = f(a) + f(b);
            for i in 1..m {
                let x = a + i as f64 * hstep;
                s += if i % 2 == 1 { 4.0 } else { 2.0 } * f(x);
            }
            area += s * hstep / 3.0;
        }
        area
    }

    /// Exact pixel coverage of an ellipse: by the affine map (x/a, y/b) the
    /// pixel becomes a rectangle; coverage of the unit disc by that rectangle
    /// is integrated the same way.
    fn ellipse_coverage(x0: f64, y0: f64, a: f64, b: f64) -> f64 {
        // Integrate over x in the pixel the chord length of the ellipse within [y0, y0+1].
        let f = |x: f64| -> f64 {
            let s = 1.0 - (x / a).powi(2);
            if s <= 0.0 {
                return 0.0;
            }
            let hh = b * s.sqrt();
            ((y0 + 1.0).min(hh) - y0.max(-hh)).max(0.0)
        };
        let mut knots = vec![x0, x0 + 1.0];
        for y in [y0, y0 + 1.0] {
            if y.abs() < b {
                let xk = a * (1.0 - (y / b).powi(2)).sqrt();
                for xx in [xk, -xk] {
                    if xx > x0 && xx < x0 + 1.0 {
                        knots.push(xx);
                    }
                }
            }
        }
        for xx in [a, -a] {
            if xx > x0 && xx < x0 + 1.0 {
                knots.push(xx);
            }
        }
        knots.sort_by(|p, q| p.partial_cmp(q).unwrap());
        let mut area = 0.0;
        for k in knots.windows(2) {
            let (lo, hi) = (k[0], k[1]);
            let m = 200;
            let hstep = (hi - lo) / m as f64;
            let mut s = f(lo) + f(hi);
            for i in 1..m {
                s += if i % 2 == 1 { 4.0 } else { 2.0 } * f(lo + i as f64 * hstep);
            }
            area += s * hstep / 3.0;
        }
        area
    }

    /// Render a shape by exact coverage; pixel (c, r) covers [c-0.5, c+0.5] x [r-0.5, r+0.5].
    fn render(w: u32, h: u32, cov: impl Fn(f64, f64) -> f64) -> GrayF32 {
        GrayF32::from_fn(w, h, |c, r| {
            image::Luma([cov(c as f64 - 0.5, r as f64 - 0.5) as f32])
        })
    }

    /// Distances of the vertices of the level contour of `img` to a curve.
    fn vertex_errors(
        img: &GrayF32,
        level: f32,
        dist: impl Fn(f64, f64) -> f64,
    ) -> (f64, f64, usize) {
        let cs = marching_squares(img, level);
        assert_eq!(cs.len(), 1, "one closed contour");
        let c = &cs[0];
        let (mut worst, mut sum) = (0f64, 0f64);
        for p in c {
            let d = dist(p[0], p[1]);
            worst = worst.max(d);
            sum += d;
        }
        (worst, sum / c.len() as f64, c.len())
    }

    /// Disc and ellipse given by a field whose zero set is the curve and that
    /// is linear across the curve (the signed distance for the disc, the
    /// normalised implicit function for the ellipse): marching squares with
    /// linear interpolation puts every vertex within 0.05 px of the curve.
    #[test]
    fn disc_and_ellipse_vertices_lie_within_0_05_px_of_the_true_curve() {
        let (cx, cy, rad) = (24.3, 21.7, 15.2);
        let img = GrayF32::from_fn(50, 46, |c, r| {
            image::Luma([(rad - ((c as f64 - cx).powi(2) + (r as f64 - cy).powi(2)).sqrt()) as f32])
        });
        let (worst, _, n) = vertex_errors(&img, 0.0, |x, y| {
            ((x - cx).powi(2) + (y - cy).powi(2)).sqrt() - rad
        });
        let worst = worst.abs();
        assert!(n > 100);
        assert!(worst < 0.05, "disc: worst {worst} px");
        let (cx, cy, a, b) = (40.6, 20.2, 30.5, 12.25);
        let img = GrayF32::from_fn(82, 42, |c, r| {
            let (x, y) = ((c as f64 - cx) / a, (r as f64 - cy) / b);
            // Implicit function scaled to unit gradient on the curve (approximately).
            image::Luma([((1.0 - (x * x + y * y).sqrt()) * a.min(b)) as f32])
        });
        let (worst, _, _) = vertex_errors(&img, 0.0, |x, y| ellipse_distance(x - cx, y - cy, a, b));
        assert!(worst < 0.05, "ellipse: worst {worst} px");
    }

    /// Disc and ellipse rendered with exact anti-aliased (box-filter) pixel
    /// coverage, contour at level 0.5. Linear interpolation of box coverage
    /// is not exact: a pixel is only partly covered within +-0.5 px of the
    /// edge, so between a fully covered and a partly covered pixel the linear
    /// model misplaces the edge by up to 1/12 px (an axis-parallel edge at
    /// 0.25 px from a pixel boundary). Asserted: mean distance <= 0.05 px,
    /// every vertex within 0.1 px. (The robust chain does not use this
    /// interpolation for its final edge; see `robust.rs`.)
    #[test]
    fn coverage_rendered_disc_and_ellipse_mean_error_below_0_05_px() {
        let (cx, cy, rad) = (24.3, 21.7, 15.2);
        let img = render(50, 46, |x0, y0| disc_coverage(x0 - cx, y0 - cy, rad));
        let (worst, mean, _) = vertex_errors(&img, 0.5, |x, y| {
            (((x - cx).powi(2) + (y - cy).powi(2)).sqrt() - rad).abs()
        });
        assert!(
            mean < 0.05 && worst < 0.1,
            "disc: mean {mean} worst {worst}"
        );
        let cs = marching_squares(&img, 0.5);
        let area = -signed_area_image(&cs[0]);
        let exact = std::f64::consts::PI * rad * rad;
        assert!(
            (area - exact).abs() / exact < 5e-3,
            "area {area} vs {exact}"
        );
        let (cx, cy, a, b) = (40.6, 20.2, 30.5, 12.25);
        let img = render(82, 42, |x0, y0| ellipse_coverage(x0 - cx, y0 - cy, a, b));
        let (worst, mean, _) =
            vertex_errors(&img, 0.5, |x, y| ellipse_distance(x - cx, y - cy, a, b));
        assert!(
            mean < 0.05 && worst < 0.1,
            "ellipse: mean {mean} worst {worst}"
        );
    }

    /// Distance from a point to the ellipse x^2/a^2 + y^2/b^2 = 1, by
    /// minimising over the parameter angle (dense scan then Newton-free
    /// golden refinement).
    fn ellipse_distance(x: f64, y: f64, a: f64, b: f64) -> f64 {
        let d2 = |t: f64| (a * t.cos() - x).powi(2) + (b * t.sin() - y).powi(2);
        let n = 2000;
        let mut best = 0.0;
        let mut bv = f64::INFINITY;
        for i in 0..n {
            let t = i as f64 / n as f64 * std::f64::consts::TAU;
            let v = d2(t);
            if v < bv {
                bv = v;
                best = t;
            }
        }
        let (mut lo, mut hi) = (best - 0.01, best + 0.01);
        for _ in 0..60 {
            let m1 = lo + (hi - lo) / 3.0;
            let m2 = hi - (hi - lo) / 3.0;
            if d2(m1) < d2(m2) {
                hi = m2;
            } else {
                lo = m1;
            }
        }
        d2(0.5 * (lo + hi)).sqrt()
    }

    #[test]
    fn square_with_hole_gives_outer_ccw_and_inner_cw_and_closes_at_border() {
        // Ring: inside = 1 on a 9x9 block touching the top-left border, hole in the middle.
        let img = GrayF32::from_fn(12, 12, |c, r| {
            let ring = c < 9 && r < 9 && (!(3..6).contains(&c) || !(3..6).contains(&r));
            image::Luma([if ring { 1.0 } else { 0.0 }])
        });
        let mut cs = marching_squares(&img, 0.5);
        assert_eq!(cs.len(), 2);
        cs.sort_by(|p, q| {
            signed_area_image(p)
                .abs()
                .partial_cmp(&signed_area_image(q).abs())
                .unwrap()
        });
        let (hole, outer) = (&cs[0], &cs[1]);
        assert!(-signed_area_image(outer) > 0.0, "outer must be CCW (world)");
        assert!(-signed_area_image(hole) < 0.0, "hole must be CW (world)");
        // The outer boundary passes half-way between pixel centres and through
        // the border pixel centres (values outside the image count as below).
        for p in outer {
            assert!(p[0] >= -1e-9 && p[1] >= -1e-9 && p[0] <= 8.5 + 1e-9 && p[1] <= 8.5 + 1e-9);
        }
        // Hole: 3x3 zeros at 3..6 -> square from 2.5 to 5.5 whose four corners
        // are cut by the diagonal of their cell (legs 0.5): area 9 - 4/8.
        assert!((signed_area_image(hole).abs() - 8.5).abs() < 1e-9);
    }

    #[test]
    fn saddle_is_resolved_by_the_cell_mean() {
        // Diagonal pair of bright pixels: mean above level joins them.
        let img = GrayF32::from_raw(2, 2, vec![1.0, 0.0, 0.0, 1.0]).unwrap();
        assert_eq!(marching_squares(&img, 0.4).len(), 1);
        assert_eq!(marching_squares(&img, 0.6).len(), 2);
    }
}
