//! Weighted linear least squares in log space and its leave-one-out
//! residuals in closed form.
//!
//! The extended law V̇ = k_w Ḋ^a_w Π f_j(x_j) (Eq. 42 times the effects)
//! is linear in log space:
//!   ln V̇_i = ln k_w + a_w ln Ḋ_i + Σ_j θ_j g_j(x_i) + ε_i,
//! with weights w_i = 1/σ_i² (σ_i the noise of ln V̇_i, 1 without one).
//! With the thin QR of W^½ X = Q R, the hat matrix is Q Qᵀ, its diagonal
//! the leverages h_i, and the residual of condition i when the law is
//! fitted without it is e_i / (1 - h_i) (e the unweighted residual): the
//! cross-validation costs one fit.

use nalgebra::{DMatrix, DVector};

/// Relative size below which a column counts as lying in the span of the
/// others (after weighting): it would make the law unidentifiable.
pub const COLLINEAR_TOL: f64 = 1e-7;

/// Relative distance below which a candidate column counts as already in
/// the model (e.g. the power law of μ p v is the baseline's a_w itself).
pub const SPAN_TOL: f64 = 1e-6;

/// A design matrix, factorised once for many right-hand sides.
#[derive(Debug, Clone)]
pub struct Design {
    q: DMatrix<f64>,
    r: DMatrix<f64>,
    sw: Vec<f64>,
    leverage: Vec<f64>,
}

impl Design {
    /// Factorise the design of `columns` (each one value per condition)
    /// with square-root weights `sw`. `None` if the columns are linearly
    /// dependent or there are not more conditions than columns.
    pub fn new(columns: &[Vec<f64>], sw: &[f64]) -> Option<Design> {
        let n = sw.len();
        let k = columns.len();
        if k == 0 || n <= k {
            return None;
        }
        let a = DMatrix::from_fn(n, k, |i, j| columns[j][i] * sw[i]);
        let norms: Vec<f64> = (0..k).map(|j| a.column(j).norm()).collect();
        let qr = a.qr();
        let r = qr.r();
        for j in 0..k {
            if r[(j, j)].abs().is_nan() || r[(j, j)].abs() <= COLLINEAR_TOL * norms[j] {
                return None;
            }
        }
        let q = qr.q();
        let leverage = (0..n).map(|i| q.row(i).norm_squared()).collect();
        Some(Design {
            q,
            r,
            sw: sw.to_vec(),
            leverage,
        })
    }

    /// Number of columns.
    pub fn len(&self) -> usize {
        self.r.ncols()
    }

    /// Whether the design has no columns (never, by construction).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The weighted least-squares coefficients for `y`.
    pub fn coef(&self, y: &[f64]) -> Vec<f64> {
        let yw = DVector::from_iterator(y.len(), y.iter().zip(&self.sw).map(|(y, s)| y * s));
        let qty = self.q.transpose() * yw;
        let k = self.len();
        let mut x = vec![0.0; k];
        for i in (0..k).rev() {
            let s: f64 = qty[i] - (i + 1..k).map(|j| self.r[(i, j)] * x[j]).sum::<f64>();
            x[i] = s / self.r[(i, i)];
        }
        x
    }

    /// The unweighted residuals e_i = y_i - x_iᵀ β.
    pub fn residuals(&self, y: &[f64]) -> Vec<f64> {
        let yw = DVector::from_iterator(y.len(), y.iter().zip(&self.sw).map(|(y, s)| y * s));
        let qty = self.q.transpose() * &yw;
        let fit = &self.q * qty;
        (0..y.len())
            .map(|i| (yw[i] - fit[i]) / self.sw[i])
            .collect()
    }

    /// The leave-one-out residuals e_i / (1 - h_i); infinite for a
    /// condition the law cannot predict without itself (h_i = 1).
    pub fn loo_residuals(&self, y: &[f64]) -> Vec<f64> {
        self.residuals(y)
            .iter()
            .zip(&self.leverage)
            .map(|(e, h)| {
                if 1.0 - h > 1e-9 {
                    e / (1.0 - h)
                } else {
                    f64::INFINITY
                }
            })
            .collect()
    }

    /// The leave-one-condition-out RMS of ln(V̇_meas / V̇_pred): the
    /// relative error of the prediction to first order.
    pub fn loo_rmse(&self, y: &[f64]) -> f64 {
        rms(&self.loo_residuals(y))
    }

    /// Whether `column` lies (nearly) in the span of this design's columns
    /// (weighted): relative distance below [`SPAN_TOL`].
    pub fn spans(&self, column: &[f64]) -> bool {
        let cw = DVector::from_iterator(
            column.len(),
            column.iter().zip(&self.sw).map(|(c, s)| c * s),
        );
        let norm = cw.norm();
        if norm == 0.0 {
            return true;
        }
        let proj = &self.q * (self.q.transpose() * &cw);
        (cw - proj).norm() <= SPAN_TOL * norm
    }
}

/// Root mean square.
pub fn rms(v: &[f64]) -> f64 {
    (v.iter().map(|x| x * x).sum::<f64>() / v.len() as f64).sqrt()
}
