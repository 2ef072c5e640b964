//! Closed polylines: smoothing, resampling and bridging unmeasured runs.

/// Circular Gaussian smoothing of a closed polyline's vertices.
pub(super) fn smooth_closed(pts: &[[f64; 2]], sigma: f64) -> Vec<[f64; 2]> {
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
pub(super) fn resample_closed(pts: &[[f64; 2]], step: f64) -> Vec<[f64; 2]> {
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

/// Bridge the unmeasured runs of a closed polyline linearly between their
/// measured neighbours (in place).
pub(super) fn bridge_unmeasured(out: &mut [[f64; 2]], measured: &[bool]) {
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

/// [`bridge_unmeasured`] for one value per vertex of a closed sequence:
/// the non-finite values are interpolated linearly between the nearest
/// finite ones on either side (unchanged if none is finite).
pub(super) fn bridge_unmeasured_scalar(v: &mut [f64]) {
    let measured: Vec<bool> = v.iter().map(|x| x.is_finite()).collect();
    let mut pts: Vec<[f64; 2]> = v.iter().map(|&x| [x, 0.0]).collect();
    bridge_unmeasured(&mut pts, &measured);
    for (x, p) in v.iter_mut().zip(&pts) {
        *x = p[0];
    }
}
