//! Step 6 of the robust chain: the step + ramp edge model for kink edges.

use super::bicubic::sample;
use super::normal_cdf::phi;
use crate::photo::GrayF32;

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
pub(super) struct StepRampModel {
    pub s: f64,
    ts: Vec<f64>,
    cands: Vec<f64>,
    basis: Vec<Vec<[f64; 4]>>,
    ainv: Vec<nalgebra::Matrix4<f64>>,
    dc: f64,
}

impl StepRampModel {
    /// Samples at `k dt` for `|k dt| <= half`, edge candidates every `dc`
    /// within `+-reach`.
    pub fn new(s: f64, half: f64, dt: f64, reach: f64, dc: f64) -> Self {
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
    pub fn fit(&self, img: &GrayF32, p: [f64; 2], n: [f64; 2]) -> Option<(f64, f64, f64)> {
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
