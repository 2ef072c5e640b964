//! Continuum elements in the total Lagrangian form.
//!
//! [`Quad4`] is the 4-node plane-strain quadrilateral of the paper's 2D block
//! models (Fig. 12), integrated with 2 x 2 Gauss points. Against volumetric
//! locking of the nearly incompressible rubber (nu = 0.49 instantaneous, Eq. 19;
//! the long-term bulk-to-shear ratio of the paper's compound is about 2000) it
//! uses the **F-bar** method (de Souza Neto et al. 1996) in its variational
//! form: at every Gauss point the in-plane deformation gradient is replaced by
//!
//!   F̄ = (J0 / J)^{1/2} F,   F̄33 = 1,   so that det F̄ = J0,
//!
//! where J0 = det F at the element centre. The internal force and tangent are
//! the first and second derivatives of Π = ∫ W(C̄) dV0 with C̄ = F̄ᵀF̄, so any
//! [`Material`] (which only sees C̄) can be used unchanged. F-bar was chosen
//! over mixed Q1/P0 because Q1/P0 needs the material's volumetric part
//! separately, which the [`Material`] trait does not expose.
//!
//! With the notation g_a = F⁻ᵀ ∇_X N_a (spatial shape gradients at the Gauss
//! point), g0_a the same at the centre, q_a = g0_a − g_a and α² = J0/J:
//!
//!   δĒ = α² (B0 + c qᵀ) δu,   c = (C11/2, C22/2, C12)
//!   f  = ∫ B̄ᵀ S̄ dV0
//!   K  = ∫ B̄ᵀ D̄ B̄ dV0 + ∫ α² [G + q s_Bᵀ + s_B qᵀ + (S̄·c)(q qᵀ − H0 + H)] dV0
//!
//! with G the usual geometric stiffness (∇N_a · S̄ ∇N_b) δ_ij, s_B = B0ᵀ S̄,
//! H_(ai)(bj) = g_b,i g_a,j and H0 the same with g0. The tangent is checked
//! against finite differences of the force in the tests below.
//!
//! The [`Element`] trait is dimension-agnostic (flat coordinate and dof
//! slices), so an 8-node hexahedron for the 3D models of Fig. 13 can be added
//! as another implementation.

use crate::material::{Material, TimeStep};
use nalgebra::Matrix3;

/// An element computation failed because the element is inverted.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Inverted {
    /// Smallest det F found (≤ 0).
    pub det_f: f64,
}

/// A finite element in the total Lagrangian form.
pub trait Element: Send + Sync {
    /// Spatial dimension (2 or 3).
    fn dim(&self) -> usize;
    /// Nodes per element.
    fn n_nodes(&self) -> usize;
    /// Gauss points per element (history is stored per Gauss point).
    fn n_gauss(&self) -> usize;
    /// Internal force `f` (length `dim * n_nodes`) and, if given, the tangent
    /// `k` (row-major, `(dim n_nodes)^2`) at displacement `u`, for reference
    /// coordinates `x0` (flat, node-major), over the time step `step`. `h_n` / `h_new` hold
    /// `n_gauss * material.history_len()` values. Returns the stored energy
    /// (long-term, for diagnostics) or [`Inverted`] when det F ≤ 0 anywhere.
    #[allow(clippy::too_many_arguments)]
    fn compute(
        &self,
        x0: &[f64],
        u: &[f64],
        material: &dyn Material,
        step: &TimeStep,
        h_n: &[f64],
        h_new: &mut [f64],
        f: &mut [f64],
        k: Option<&mut [f64]>,
    ) -> Result<(), Inverted>;
}

/// 4-node plane-strain quadrilateral (unit thickness: forces per mm of width).
#[derive(Debug, Clone, Copy)]
pub struct Quad4 {
    /// F-bar (true, default) or plain full integration (false, locks; kept
    /// for the locking demonstration).
    pub fbar: bool,
}

impl Default for Quad4 {
    fn default() -> Self {
        Quad4 { fbar: true }
    }
}

const XI: [f64; 4] = [-1.0, 1.0, 1.0, -1.0];
const ETA: [f64; 4] = [-1.0, -1.0, 1.0, 1.0];
const G: f64 = 0.577_350_269_189_625_8;
/// Gauss points (ξ, η), weights 1.
const GAUSS: [(f64, f64); 4] = [(-G, -G), (G, -G), (G, G), (-G, G)];

/// Reference shape-function gradients ∇_X N_a and det(∂X/∂ξ) at (ξ, η).
fn grad_ref(x0: &[f64], xi: f64, eta: f64) -> ([[f64; 2]; 4], f64) {
    let mut dn = [[0.0; 2]; 4];
    for a in 0..4 {
        dn[a] = [
            0.25 * XI[a] * (1.0 + ETA[a] * eta),
            0.25 * ETA[a] * (1.0 + XI[a] * xi),
        ];
    }
    // J_ij = Σ X_a,i dN_a/dξ_j
    let mut j = [[0.0; 2]; 2];
    for a in 0..4 {
        for i in 0..2 {
            for jj in 0..2 {
                j[i][jj] += x0[2 * a + i] * dn[a][jj];
            }
        }
    }
    let det = j[0][0] * j[1][1] - j[0][1] * j[1][0];
    let inv = [
        [j[1][1] / det, -j[0][1] / det],
        [-j[1][0] / det, j[0][0] / det],
    ];
    // ∇_X N = J⁻ᵀ ∇_ξ N : (∇_X N)_i = Σ_j inv[j][i] dn_j
    let mut g = [[0.0; 2]; 4];
    for a in 0..4 {
        for i in 0..2 {
            g[a][i] = inv[0][i] * dn[a][0] + inv[1][i] * dn[a][1];
        }
    }
    (g, det)
}

/// In-plane deformation gradient F_ki = δ_ki + Σ u_a,k N_a,i.
fn def_grad(u: &[f64], g: &[[f64; 2]; 4]) -> [[f64; 2]; 2] {
    let mut f = [[1.0, 0.0], [0.0, 1.0]];
    for a in 0..4 {
        for k in 0..2 {
            for i in 0..2 {
                f[k][i] += u[2 * a + k] * g[a][i];
            }
        }
    }
    f
}

fn det2(f: &[[f64; 2]; 2]) -> f64 {
    f[0][0] * f[1][1] - f[0][1] * f[1][0]
}

/// Spatial gradients g_a = F⁻ᵀ ∇_X N_a.
fn spatial(f: &[[f64; 2]; 2], g: &[[f64; 2]; 4]) -> [[f64; 2]; 4] {
    let d = det2(f);
    let inv = [[f[1][1] / d, -f[0][1] / d], [-f[1][0] / d, f[0][0] / d]];
    let mut s = [[0.0; 2]; 4];
    for a in 0..4 {
        for i in 0..2 {
            // (F⁻ᵀ ∇N)_i = Σ_J inv[J][i] ∇N_J
            s[a][i] = inv[0][i] * g[a][0] + inv[1][i] * g[a][1];
        }
    }
    s
}

/// The in-plane right Cauchy-Green tensor C = FᵀF as (C11, C22, C12), and
/// the F-bar tensor the material sees, C̄ = α² C in-plane with C̄33 = 1
/// (plane strain), α² = J0/J.
#[allow(non_snake_case)]
fn modified_cauchy_green(F: &[[f64; 2]; 2], a2: f64) -> ([f64; 3], Matrix3<f64>) {
    let c11 = F[0][0] * F[0][0] + F[1][0] * F[1][0];
    let c22 = F[0][1] * F[0][1] + F[1][1] * F[1][1];
    let c12 = F[0][0] * F[0][1] + F[1][0] * F[1][1];
    let Cb = Matrix3::new(
        a2 * c11,
        a2 * c12,
        0.0,
        a2 * c12,
        a2 * c22,
        0.0,
        0.0,
        0.0,
        1.0,
    );
    ([c11, c22, c12], Cb)
}

impl Quad4 {
    /// Deformation gradient (in-plane 2x2) at the element centre.
    pub fn centre_def_grad(x0: &[f64], u: &[f64]) -> [[f64; 2]; 2] {
        let (g, _) = grad_ref(x0, 0.0, 0.0);
        def_grad(u, &g)
    }
}

impl Element for Quad4 {
    fn dim(&self) -> usize {
        2
    }
    fn n_nodes(&self) -> usize {
        4
    }
    fn n_gauss(&self) -> usize {
        4
    }

    #[allow(non_snake_case)]
    fn compute(
        &self,
        x0: &[f64],
        u: &[f64],
        material: &dyn Material,
        step: &TimeStep,
        h_n: &[f64],
        h_new: &mut [f64],
        f: &mut [f64],
        k: Option<&mut [f64]>,
    ) -> Result<(), Inverted> {
        let nh = material.history_len();
        f[..8].iter_mut().for_each(|v| *v = 0.0);
        // The tangent is accumulated in a fixed-size local array (no bounds
        // checks, kept in cache) and copied out at the end.
        let want_k = k.is_some();
        let mut kl = [0.0f64; 64];
        // Centre quantities for F-bar.
        let (g0r, _) = grad_ref(x0, 0.0, 0.0);
        let F0 = def_grad(u, &g0r);
        let J0 = det2(&F0);
        if J0 <= 0.0 {
            return Err(Inverted { det_f: J0 });
        }
        let g0 = spatial(&F0, &g0r);
        for (gp, &(xi, eta)) in GAUSS.iter().enumerate() {
            let (gr, detj) = grad_ref(x0, xi, eta);
            let w = detj;
            let F = def_grad(u, &gr);
            let J = det2(&F);
            if J <= 0.0 || detj <= 0.0 {
                return Err(Inverted { det_f: J.min(detj) });
            }
            let gs = spatial(&F, &gr);
            let (a2, q) = if self.fbar {
                let mut q = [0.0; 8];
                for a in 0..4 {
                    q[2 * a] = g0[a][0] - gs[a][0];
                    q[2 * a + 1] = g0[a][1] - gs[a][1];
                }
                (J0 / J, q)
            } else {
                (1.0, [0.0; 8])
            };
            let ([c11, c22, c12], Cb) = modified_cauchy_green(&F, a2);
            let hn = &h_n[gp * nh..(gp + 1) * nh];
            let hnew = &mut h_new[gp * nh..(gp + 1) * nh];
            let (S, D) = material.update_prepared(&Cb, step, hn, hnew);
            let s = [S[(0, 0)], S[(1, 1)], S[(0, 1)]];
            let cv = [0.5 * c11, 0.5 * c22, c12];
            // B0 (3 x 8)
            let mut b0 = [[0.0; 8]; 3];
            for a in 0..4 {
                let (n1, n2) = (gr[a][0], gr[a][1]);
                for kk in 0..2 {
                    b0[0][2 * a + kk] = F[kk][0] * n1;
                    b0[1][2 * a + kk] = F[kk][1] * n2;
                    b0[2][2 * a + kk] = F[kk][0] * n2 + F[kk][1] * n1;
                }
            }
            let mut bb = [[0.0; 8]; 3];
            for r in 0..3 {
                for c in 0..8 {
                    bb[r][c] = a2 * (b0[r][c] + cv[r] * q[c]);
                }
            }
            for c in 0..8 {
                f[c] += w * (bb[0][c] * s[0] + bb[1][c] * s[1] + bb[2][c] * s[2]);
            }
            if want_k {
                let idx = [0usize, 1, 3];
                let mut d = [[0.0; 3]; 3];
                for r in 0..3 {
                    for c in 0..3 {
                        d[r][c] = D[(idx[r], idx[c])];
                    }
                }
                // DB = D̄ B̄ (3 x 8)
                let mut db = [[0.0; 8]; 3];
                for r in 0..3 {
                    for c in 0..8 {
                        db[r][c] = d[r][0] * bb[0][c] + d[r][1] * bb[1][c] + d[r][2] * bb[2][c];
                    }
                }
                let mut sb = [0.0; 8];
                for c in 0..8 {
                    sb[c] = b0[0][c] * s[0] + b0[1][c] * s[1] + b0[2][c] * s[2];
                }
                let sc = s[0] * cv[0] + s[1] * cv[1] + s[2] * cv[2];
                let s2 = [[s[0], s[2]], [s[2], s[1]]];
                // ∇N_a · S ∇N_b
                let mut gab = [[0.0; 4]; 4];
                for (a, ga) in gab.iter_mut().enumerate() {
                    for (b, g) in ga.iter_mut().enumerate() {
                        for i in 0..2 {
                            for j in 0..2 {
                                *g += gr[a][i] * s2[i][j] * gr[b][j];
                            }
                        }
                    }
                }
                // Branch-free form over the column dof c = 2b + j, so the
                // inner loop runs on fixed-length arrays (vectorised):
                //   geo_rc = δ_ij G_ab + f [q_c sB_r + sB_c q_r
                //            + (S̄·c)(q_r q_c − g0_b,i g0_a,j + g_b,i g_a,j)],
                // f = 1 with F-bar, 0 without.
                let fb = if self.fbar { 1.0 } else { 0.0 };
                let mut gcol = [[0.0; 8]; 2];
                let mut g0col = [[0.0; 8]; 2];
                let mut gabc = [[[0.0; 8]; 2]; 4];
                for c in 0..8 {
                    let (b, j) = (c / 2, c % 2);
                    for i in 0..2 {
                        gcol[i][c] = gs[b][i];
                        g0col[i][c] = g0[b][i];
                    }
                    for (a, ga) in gabc.iter_mut().enumerate() {
                        ga[j][c] = gab[a][b];
                    }
                }
                let wa2 = w * a2;
                for r in 0..8 {
                    let (a, i) = (r / 2, r % 2);
                    let mut ta = [0.0; 8];
                    let mut t0a = [0.0; 8];
                    for c in 0..8 {
                        ta[c] = gs[a][c % 2];
                        t0a[c] = g0[a][c % 2];
                    }
                    let (w0, w1, w2) = (w * bb[0][r], w * bb[1][r], w * bb[2][r]);
                    let (qr, sbr) = (fb * q[r], fb * sb[r]);
                    let fsc = fb * sc;
                    let row = &mut kl[8 * r..8 * r + 8];
                    for c in 0..8 {
                        let h = gcol[i][c] * ta[c] - g0col[i][c] * t0a[c];
                        let geo = gabc[a][i][c] + q[c] * sbr + sb[c] * qr + fsc * (q[r] * q[c] + h);
                        row[c] += w0 * db[0][c] + w1 * db[1][c] + w2 * db[2][c] + wa2 * geo;
                    }
                }
            }
        }
        if let Some(k) = k {
            k[..64].copy_from_slice(&kl);
        }
        Ok(())
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    pub use crate::material::NeoHooke;

    fn sample_element() -> (Vec<f64>, Vec<f64>) {
        let x0 = vec![0.0, 0.0, 2.0, 0.2, 1.8, 1.5, -0.1, 1.2];
        let u = vec![0.05, -0.02, 0.1, -0.15, 0.02, -0.2, -0.04, 0.03];
        (x0, u)
    }

    fn check_tangent(el: Quad4) {
        let m = NeoHooke::from_e_nu(3.5, 0.49);
        let (x0, u) = sample_element();
        let mut f = [0.0; 8];
        let mut k = [0.0; 64];
        el.compute(
            &x0,
            &u,
            &m,
            &TimeStep::plain(1.0),
            &[],
            &mut [],
            &mut f,
            Some(&mut k),
        )
        .unwrap();
        let h = 1e-6;
        let mut worst: f64 = 0.0;
        let kmax = k.iter().fold(0.0f64, |a, v| a.max(v.abs()));
        for c in 0..8 {
            let mut up = u.clone();
            let mut um = u.clone();
            up[c] += h;
            um[c] -= h;
            let mut fp = [0.0; 8];
            let mut fm = [0.0; 8];
            el.compute(
                &x0,
                &up,
                &m,
                &TimeStep::plain(1.0),
                &[],
                &mut [],
                &mut fp,
                None,
            )
            .unwrap();
            el.compute(
                &x0,
                &um,
                &m,
                &TimeStep::plain(1.0),
                &[],
                &mut [],
                &mut fm,
                None,
            )
            .unwrap();
            for r in 0..8 {
                let fd = (fp[r] - fm[r]) / (2.0 * h);
                worst = worst.max((fd - k[r * 8 + c]).abs() / kmax);
            }
        }
        assert!(
            worst < 1e-6,
            "tangent vs finite differences: rel. error {worst:e}"
        );
    }

    #[test]
    fn fbar_tangent_matches_finite_differences_of_force() {
        check_tangent(Quad4 { fbar: true });
    }

    #[test]
    fn full_integration_tangent_matches_finite_differences_of_force() {
        check_tangent(Quad4 { fbar: false });
    }

    #[test]
    fn force_is_gradient_of_energy() {
        // f = dΠ/du with Π = Σ_gp w W(C̄): central differences of the energy.
        let m = NeoHooke::from_e_nu(3.5, 0.49);
        let el = Quad4::default();
        let (x0, u) = sample_element();
        let energy = |u: &[f64]| {
            let (g0r, _) = grad_ref(&x0, 0.0, 0.0);
            let j0 = det2(&def_grad(u, &g0r));
            GAUSS
                .iter()
                .map(|&(xi, eta)| {
                    let (gr, detj) = grad_ref(&x0, xi, eta);
                    let fm = def_grad(u, &gr);
                    let a2 = j0 / det2(&fm);
                    let (_, c) = modified_cauchy_green(&fm, a2);
                    detj * m.energy(&c)
                })
                .sum::<f64>()
        };
        let mut f = [0.0; 8];
        el.compute(
            &x0,
            &u,
            &m,
            &TimeStep::plain(1.0),
            &[],
            &mut [],
            &mut f,
            None,
        )
        .unwrap();
        for c in 0..8 {
            let h = 1e-6;
            let mut up = u.clone();
            let mut um = u.clone();
            up[c] += h;
            um[c] -= h;
            let fd = (energy(&up) - energy(&um)) / (2.0 * h);
            assert!((fd - f[c]).abs() < 1e-6 * f.iter().fold(0.0f64, |a, v| a.max(v.abs())));
        }
    }

    #[test]
    fn inverted_element_is_reported() {
        let m = NeoHooke::from_e_nu(3.5, 0.3);
        let x0 = [0.0, 0.0, 1.0, 0.0, 1.0, 1.0, 0.0, 1.0];
        let u = [0.0, 0.0, 0.0, 0.0, 0.0, -2.0, 0.0, -2.0];
        let mut f = [0.0; 8];
        let r = Quad4::default().compute(
            &x0,
            &u,
            &m,
            &TimeStep::plain(1.0),
            &[],
            &mut [],
            &mut f,
            None,
        );
        assert!(r.is_err());
    }
}
