//! Voigt notation helpers for symmetric 3x3 tensors and the fourth-order
//! tensors that map them (order (11, 22, 33, 12, 23, 13), see the module doc).

use nalgebra::{Matrix3, Matrix6, Vector6};

/// Index pairs (i, j) of the Voigt slots.
pub const VOIGT: [(usize, usize); 6] = [(0, 0), (1, 1), (2, 2), (0, 1), (1, 2), (0, 2)];

/// Identity tensor in Voigt form.
pub fn identity() -> Vector6<f64> {
    Vector6::new(1.0, 1.0, 1.0, 0.0, 0.0, 0.0)
}

/// Symmetric tensor -> Voigt vector (tensor components, no factor 2).
#[allow(non_snake_case)]
pub fn to_voigt(A: &Matrix3<f64>) -> Vector6<f64> {
    Vector6::new(
        A[(0, 0)],
        A[(1, 1)],
        A[(2, 2)],
        A[(0, 1)],
        A[(1, 2)],
        A[(0, 2)],
    )
}

/// Voigt vector (tensor components) -> symmetric tensor.
pub fn from_voigt(v: &Vector6<f64>) -> Matrix3<f64> {
    Matrix3::new(v[0], v[3], v[5], v[3], v[1], v[4], v[5], v[4], v[2])
}

/// Voigt matrix of the symmetrised product
/// `(A ⊙ A)_ijkl = ½ (A_ik A_jl + A_il A_jk)` of a symmetric tensor `A`
/// (for `A = C⁻¹` this is `-∂C⁻¹/∂C`).
#[allow(non_snake_case)]
pub fn sym_product(A: &Matrix3<f64>) -> Matrix6<f64> {
    let mut m = Matrix6::zeros();
    for (r, &(i, j)) in VOIGT.iter().enumerate() {
        for (c, &(k, l)) in VOIGT.iter().enumerate().skip(r) {
            let v = 0.5 * (A[(i, k)] * A[(j, l)] + A[(i, l)] * A[(j, k)]);
            m[(r, c)] = v;
            m[(c, r)] = v;
        }
    }
    m
}

/// Invariants and inverse of a right Cauchy-Green tensor, computed once per
/// Gauss point and shared by the isochoric and volumetric parts.
#[allow(non_snake_case)]
#[derive(Debug, Clone)]
pub struct Kinematics {
    /// `J = det F = sqrt(det C)` (NaN if `det C <= 0`).
    pub J: f64,
    /// `C⁻¹`.
    pub Cinv: Matrix3<f64>,
    /// `C⁻¹` in Voigt form.
    pub cinv: Vector6<f64>,
    /// `I1 = tr C`.
    pub I1: f64,
    /// `J^(-2/3)`.
    pub Jm23: f64,
    /// Isochoric first invariant `Ī1 = J^(-2/3) I1 = tr C̄` (Eq. 17).
    pub I1_bar: f64,
}

impl Kinematics {
    /// Kinematics of a symmetric `C`. A `C` with `det C <= 0` (inverted
    /// element) yields NaN values, which the solver sees in its residual.
    #[allow(non_snake_case)]
    pub fn new(C: &Matrix3<f64>) -> Self {
        let det = C.determinant();
        let J = if det > 0.0 { det.sqrt() } else { f64::NAN };
        let Cinv = C
            .try_inverse()
            .unwrap_or_else(|| Matrix3::from_element(f64::NAN));
        let I1 = C.trace();
        let Jm23 = 1.0 / det.cbrt();
        Kinematics {
            J,
            Cinv,
            cinv: to_voigt(&Cinv),
            I1,
            Jm23,
            I1_bar: Jm23 * I1,
        }
    }
}

/// Tangent of the form
/// `D = α a⊗a + β (1⊗c + c⊗1) + γ c⊗c + δ C⁻¹⊙C⁻¹` (`c = C⁻¹` in Voigt
/// form), which covers the isochoric and volumetric parts of the Yeoh law;
/// assembled in one pass over the upper triangle (it is symmetric).
pub fn assemble(
    k: &Kinematics,
    a: &Vector6<f64>,
    alpha: f64,
    beta: f64,
    gamma: f64,
    delta: f64,
) -> Matrix6<f64> {
    let c = &k.cinv;
    let ci = &k.Cinv;
    let one = [1.0, 1.0, 1.0, 0.0, 0.0, 0.0];
    let mut m = Matrix6::zeros();
    // With C13 = C23 = 0 (plane strain, as in every 2D model) the entries
    // coupling the slots (11, 22, 33, 12) with (23, 13) are exactly zero
    // (a, c and the products of C⁻¹ vanish there), so only the two diagonal
    // blocks are computed: 13 entries instead of 21, the same values.
    let plane = ci[(0, 2)] == 0.0 && ci[(1, 2)] == 0.0 && a[4] == 0.0 && a[5] == 0.0;
    let mut entry = |r: usize, col: usize| {
        let ((i, j), (p, q)) = (VOIGT[r], VOIGT[col]);
        let sym = 0.5 * (ci[(i, p)] * ci[(j, q)] + ci[(i, q)] * ci[(j, p)]);
        let v = alpha * a[r] * a[col]
            + beta * (one[r] * c[col] + c[r] * one[col])
            + gamma * c[r] * c[col]
            + delta * sym;
        m[(r, col)] = v;
        m[(col, r)] = v;
    };
    if plane {
        for r in 0..4 {
            for col in r..4 {
                entry(r, col);
            }
        }
        for r in 4..6 {
            for col in r..6 {
                entry(r, col);
            }
        }
    } else {
        for r in 0..6 {
            for col in r..6 {
                entry(r, col);
            }
        }
    }
    m
}
