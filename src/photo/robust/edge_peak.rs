//! Step 6 of the robust chain: the gradient peak along a normal and on the
//! pixel grid.

use super::bicubic::sample;
use crate::photo::GrayF32;

/// Strongest dark-to-bright derivative along `p + t n` for `t` in
/// `[t_lo, t_hi]` at spacing `dt` (central difference over 1 px), with a
/// parabolic sub-sample fit. Returns `(t, derivative, at_window_edge)`.
pub(super) fn peak_along(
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
pub(super) fn grid_edge(img: &GrayF32, p: [f64; 2], n: [f64; 2]) -> Option<[f64; 2]> {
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
