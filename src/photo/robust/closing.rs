//! Closing the contour along the top surface line.

use super::top::TopLine;
use crate::photo::{fit_walls, PixelContour};

/// Sutherland-Hodgman clip of a closed polygon to the half-plane below the
/// top line, `row >= top(col)` (`top` affine in the column).
pub(super) fn clip_below(pts: &[[f64; 2]], top: &dyn Fn(f64) -> f64) -> Vec<[f64; 2]> {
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
pub(super) fn close_at_top(
    pts: &[[f64; 2]],
    is_top: &[bool],
    top: &dyn Fn(f64) -> f64,
) -> Vec<[f64; 2]> {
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

/// Contour points whose normal points up more steeply than this (the
/// tangent runs towards -column by this share of its length) are on the
/// top edge.
const UP_TANGENT_SHARE: f64 = 0.7;
/// Points of the top edge lie within this many rows of the top line.
const TOP_EDGE_ROWS: f64 = 2.5;
/// Depth of the glue's blur zone below the top line: this many px plus
/// [`GLUE_ZONE_SIGMAS`] edge sigmas.
const GLUE_ZONE_PX: f64 = 2.0;
/// The blur part of the glue zone, edge sigmas.
const GLUE_ZONE_SIGMAS: f64 = 2.0;
/// A point above the straight wall stands out of the wall line when it is
/// more than this many wall RMS residuals outside it (and
/// [`OVERHANG_MIN_PX`]).
const OVERHANG_RMS: f64 = 3.0;
/// Smallest offset from the wall line of an overhang point, px.
const OVERHANG_MIN_PX: f64 = 0.15;

/// Which points of the refined contour are dropped before closing: the top
/// edge, the walls within the blur zone of the glue, and above the straight
/// part of each wall the points that stand out of the wall line (what is
/// glued on top: a glue layer overhanging the block, its blur), so that the
/// wall continues vertically to the top surface. `base` is the outline the
/// points were measured from, `edge_sigma` the edge smoothing, px.
pub(super) fn top_zone(
    base: &[[f64; 2]],
    refined: &[[f64; 2]],
    top: &TopLine,
    edge_sigma: f64,
) -> Vec<bool> {
    let n = base.len();
    let top_zone = GLUE_ZONE_PX + GLUE_ZONE_SIGMAS * edge_sigma;
    let mut is_top: Vec<bool> = (0..n)
        .map(|i| {
            let a = base[(i + n - 1) % n];
            let b = base[(i + 1) % n];
            // Upward normal <=> the tangent runs towards -column (world CCW).
            let up = (a[0] - b[0])
                > UP_TANGENT_SHARE * ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2)).sqrt();
            let t = top.at(base[i][0]);
            (up && base[i][1] < t + TOP_EDGE_ROWS) || base[i][1] < t + top_zone
        })
        .collect();
    let contour = PixelContour {
        points: refined.to_vec(),
    };
    if let Some(walls) = fit_walls(&contour, top.row) {
        for (k, wl) in walls.iter().enumerate() {
            let sign = if k == 0 { -1.0 } else { 1.0 };
            let tol = (OVERHANG_RMS * wl.rms_px).max(OVERHANG_MIN_PX);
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
    is_top
}
