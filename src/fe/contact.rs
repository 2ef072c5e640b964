//! Node-to-rigid-surface contact: the counter surface (frictional) and the
//! mount (frictionless), Section 3.3.1 and Fig. 16.
//!
//! **Normal contact, augmented Lagrangian** (Simo & Laursen 1992). For a
//! candidate node i with nodal reference area A_i (tributary length of its
//! free boundary edges, per mm of width) and gap g_i (positive = open), the
//! normal nodal force is
//!
//!   N_i = max(0, Λ_i − ε_N A_i g_i),
//!
//! with the penalty ε_N (MPa/mm) and the multiplier Λ_i held fixed during a
//! Newton solve. After Newton has converged, the Uzawa update Λ_i ← N_i is
//! applied and equilibrium is solved again until the largest penetration is
//! below the gap tolerance, so the constraint g_i ≥ 0 is met to that
//! tolerance whatever the penalty.
//!
//! **Friction, regularised Coulomb** (Eq. 44-46). The slip of node i relative
//! to the counter surface (which is translated by x_s(t)) is
//! s_i = x_i − x_s, the slip increment Δg_T = s_i(t_{n+1}) − s_i(t_n) (Eq. 48).
//!
//! * Bilinear (Eq. 45): φ₁ = ‖g_T‖/g_crit below g_crit, else 1, where g_T is
//!   read as the *elastic* (recoverable) slip: it is a history variable per
//!   contact node, updated by the return mapping g_T ← g_T,n + Δg_T and
//!   clipped to ‖g_T‖ ≤ g_crit. This makes Eq. 45 path-consistent for long
//!   slides (a total-slip reading would never re-stick).
//! * Tanh (Eq. 46) read, as in the regularisations reviewed in the paper's
//!   ref. [22], with the slip *velocity*: φ₂ = tanh(‖Δg_T/Δt‖ / ε_v).
//!
//! The tangential nodal force is T_i = −μ N_i φ sign(g_T) (on the block).

/// Friction regularisation (Eq. 45 or Eq. 46).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub enum FrictionLaw {
    /// Eq. 45: elastic slip up to `g_crit_mm`, then sliding.
    Bilinear { g_crit_mm: f64 },
    /// Eq. 46: tanh of the slip velocity with scale `eps_mm_s`.
    Tanh { eps_mm_s: f64 },
}

/// Default: bilinear with g_crit = 0.05 mm (the paper gives no value; 0.05 mm
/// is 4 % of the 25 x 9 mesh's element length and makes the stick-slip
/// transitions resolvable with few cut-backs; steady sliding is independent of it).
impl Default for FrictionLaw {
    fn default() -> Self {
        FrictionLaw::Bilinear { g_crit_mm: 5e-2 }
    }
}

/// Committed state of one contact node (history, rolled back on a cut-back).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct NodeContactState {
    /// Augmented-Lagrangian multiplier of the counter surface (N per mm width).
    pub lambda: f64,
    /// Multiplier of the mount face.
    pub lambda_mount: f64,
    /// Elastic slip g_T of the bilinear law (mm).
    pub g_el: f64,
    /// Slip coordinate s = x − x_s at the last converged increment (mm).
    pub s: f64,
}

/// Contact response of one node to the counter surface.
#[derive(Debug, Clone, Copy, Default)]
pub struct NodeResponse {
    /// Normal force N ≥ 0 (on the block, +y).
    pub n: f64,
    /// Tangential force T (on the block, x).
    pub t: f64,
    /// dN/dy_node (= −dN/dy_s).
    pub dn_dy: f64,
    /// dT/dx_node.
    pub dt_dx: f64,
    /// dT/dN.
    pub dt_dn: f64,
    /// Trial elastic slip (bilinear).
    pub g_el: f64,
    /// Slip increment Δg_T.
    pub dg: f64,
    /// Gap (mm, positive open).
    pub gap: f64,
}

/// Evaluate the counter-surface contact of one node.
///
/// `y` node height, `ys` surface height, `s_rel = x − x_s` now, `k = ε_N A_i`,
/// `mu` the current friction coefficient, `dt` the time increment.
#[allow(clippy::too_many_arguments)]
pub fn counter_surface(
    y: f64,
    ys: f64,
    s_rel: f64,
    st: &NodeContactState,
    k: f64,
    mu: f64,
    law: FrictionLaw,
    dt: f64,
) -> NodeResponse {
    let gap = y - ys;
    let dg = s_rel - st.s;
    let trial = st.lambda - k * gap;
    if trial <= 0.0 {
        return NodeResponse {
            gap,
            dg,
            ..Default::default()
        };
    }
    let n = trial;
    let mut r = NodeResponse {
        n,
        dn_dy: -k,
        gap,
        dg,
        ..Default::default()
    };
    if mu == 0.0 {
        return r;
    }
    match law {
        FrictionLaw::Bilinear { g_crit_mm } => {
            let g = st.g_el + dg;
            if g.abs() <= g_crit_mm {
                r.t = -mu * n * g / g_crit_mm;
                r.dt_dx = -mu * n / g_crit_mm;
                r.dt_dn = -mu * g / g_crit_mm;
                r.g_el = g;
            } else {
                let sg = g.signum();
                r.t = -mu * n * sg;
                r.dt_dn = -mu * sg;
                r.g_el = g_crit_mm * sg;
            }
        }
        FrictionLaw::Tanh { eps_mm_s } => {
            let z = dg / (dt * eps_mm_s);
            let th = z.tanh();
            r.t = -mu * n * th;
            r.dt_dn = -mu * th;
            r.dt_dx = -mu * n * (1.0 - th * th) / (dt * eps_mm_s);
        }
    }
    r
}

/// Frictionless mount face at `y_mount` (block below it): returns the
/// downward normal force M ≥ 0 and dM/dy.
pub fn mount(y: f64, y_mount: f64, lambda: f64, k: f64) -> (f64, f64) {
    let trial = lambda + k * (y - y_mount);
    if trial <= 0.0 {
        (0.0, 0.0)
    } else {
        (trial, k)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bilinear_tangent_matches_finite_differences() {
        let st = NodeContactState {
            lambda: 0.5,
            g_el: 0.003,
            s: 1.0,
            ..Default::default()
        };
        let law = FrictionLaw::Bilinear { g_crit_mm: 0.01 };
        for &x in &[1.002, 1.02, 0.98] {
            let r = counter_surface(-0.01, 0.0, x, &st, 100.0, 0.8, law, 0.1);
            let h = 1e-7;
            let rp = counter_surface(-0.01, 0.0, x + h, &st, 100.0, 0.8, law, 0.1);
            let rm = counter_surface(-0.01, 0.0, x - h, &st, 100.0, 0.8, law, 0.1);
            assert!(((rp.t - rm.t) / (2.0 * h) - r.dt_dx).abs() < 1e-5);
            let ry = counter_surface(-0.01 + h, 0.0, x, &st, 100.0, 0.8, law, 0.1);
            let dtdy = (ry.t - r.t) / h;
            assert!((dtdy - r.dt_dn * r.dn_dy).abs() < 1e-4 * (1.0 + dtdy.abs()));
            assert!(r.t.abs() <= 0.8 * r.n + 1e-12);
        }
    }

    #[test]
    fn tanh_tangent_matches_finite_differences() {
        let st = NodeContactState {
            lambda: 0.5,
            s: 1.0,
            ..Default::default()
        };
        let law = FrictionLaw::Tanh { eps_mm_s: 0.5 };
        let x = 1.03;
        let r = counter_surface(-0.01, 0.0, x, &st, 100.0, 0.8, law, 0.1);
        let h = 1e-7;
        let rp = counter_surface(-0.01, 0.0, x + h, &st, 100.0, 0.8, law, 0.1);
        let rm = counter_surface(-0.01, 0.0, x - h, &st, 100.0, 0.8, law, 0.1);
        assert!(((rp.t - rm.t) / (2.0 * h) - r.dt_dx).abs() < 1e-5 * r.dt_dx.abs().max(1.0));
    }

    #[test]
    fn open_gap_carries_no_force() {
        let st = NodeContactState::default();
        let r = counter_surface(0.1, 0.0, 0.0, &st, 100.0, 1.0, FrictionLaw::default(), 1.0);
        assert_eq!((r.n, r.t), (0.0, 0.0));
        assert_eq!(mount(-0.1, 0.0, 0.0, 100.0), (0.0, 0.0));
    }
}
