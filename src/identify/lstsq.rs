//! Dense least squares: Householder QR (nalgebra) and non-negative least
//! squares (Lawson & Hanson 1974, Ch. 23).
//!
//! NNLS is written here because none of the crates this project uses
//! (nalgebra, faer) provides it; the active-set algorithm is short and its
//! subproblems reuse the QR solve below.

use nalgebra::{DMatrix, DVector};

/// Least-squares solution of `A x ≈ b` by Householder QR; `None` if `A`
/// (m >= n) is numerically rank deficient.
#[allow(non_snake_case)]
pub fn lstsq_qr(A: &DMatrix<f64>, b: &DVector<f64>) -> Option<DVector<f64>> {
    let (m, n) = A.shape();
    if m < n || n == 0 {
        return None;
    }
    let qr = A.clone().qr();
    let r = qr.r();
    let qtb = qr.q().transpose() * b;
    let rmax = (0..n).map(|i| r[(i, i)].abs()).fold(0.0, f64::max);
    let mut x = DVector::zeros(n);
    for i in (0..n).rev() {
        let rii = r[(i, i)];
        if rii.abs() <= 1e-13 * rmax {
            return None;
        }
        let mut s = qtb[i];
        for j in i + 1..n {
            s -= r[(i, j)] * x[j];
        }
        x[i] = s / rii;
    }
    Some(x)
}

/// Non-negative least squares `min |A x - b|, x >= 0` (Lawson-Hanson
/// active set). Columns that stay at zero are the removed branches of a
/// Prony fit.
#[allow(non_snake_case)]
pub fn nnls(A: &DMatrix<f64>, b: &DVector<f64>) -> DVector<f64> {
    let n = A.ncols();
    let mut x = DVector::zeros(n);
    let mut passive = vec![false; n];
    let tol = 1e-12 * A.amax().max(1e-300) * b.amax().max(1e-300) * (A.nrows() as f64);
    for _outer in 0..3 * n + 3 {
        let w = A.transpose() * (b - A * &x);
        let cand = (0..n)
            .filter(|&j| !passive[j] && w[j] > tol)
            .max_by(|&i, &j| w[i].total_cmp(&w[j]));
        let Some(j) = cand else { break };
        passive[j] = true;
        loop {
            let idx: Vec<usize> = (0..n).filter(|&k| passive[k]).collect();
            let sub = A.select_columns(&idx);
            let z_p = match lstsq_qr(&sub, b) {
                Some(z) => z,
                None => {
                    // Dependent column: drop the newest one and stop adding it.
                    passive[j] = false;
                    break;
                }
            };
            if z_p.iter().all(|&v| v > 0.0) {
                x.fill(0.0);
                for (k, &c) in idx.iter().enumerate() {
                    x[c] = z_p[k];
                }
                break;
            }
            let mut alpha = f64::INFINITY;
            for (k, &c) in idx.iter().enumerate() {
                if z_p[k] <= 0.0 {
                    alpha = alpha.min(x[c] / (x[c] - z_p[k]));
                }
            }
            for (k, &c) in idx.iter().enumerate() {
                x[c] += alpha * (z_p[k] - x[c]);
                if x[c] <= 1e-15 * x.amax().max(1e-300) {
                    x[c] = 0.0;
                    passive[c] = false;
                }
            }
            if !passive.iter().any(|&p| p) {
                break;
            }
        }
    }
    x
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nnls_matches_kkt_conditions() {
        // Unconstrained solution has a negative component; NNLS must satisfy
        // KKT: x >= 0, w = A^T (b - A x) <= 0, w_j = 0 where x_j > 0.
        let a = DMatrix::from_row_slice(
            4,
            3,
            &[1.0, 0.9, 0.1, 0.5, 1.0, 0.2, 0.1, 0.3, 1.0, 1.0, 1.0, 1.0],
        );
        let b = DVector::from_row_slice(&[1.0, -0.5, 0.3, 0.2]);
        let x = nnls(&a, &b);
        let w = a.transpose() * (&b - &a * &x);
        for j in 0..3 {
            assert!(x[j] >= 0.0);
            assert!(w[j] <= 1e-12);
            if x[j] > 0.0 {
                assert!(w[j].abs() < 1e-12, "{w}");
            }
        }
        assert!(x.iter().any(|&v| v == 0.0));
        let exact = lstsq_qr(&a, &(&a * DVector::from_row_slice(&[0.3, 0.2, 0.1]))).unwrap();
        assert!((exact - DVector::from_row_slice(&[0.3, 0.2, 0.1])).amax() < 1e-14);
    }
}
