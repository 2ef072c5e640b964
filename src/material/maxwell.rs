//! Generalized Maxwell viscoelasticity at finite strain (Hartung et al. 2021,
//! Eq. 7-14; Kaliske & Rothert 1997).

use super::error::{positive, ParamError};
use super::law::{Material, TimeStep};
use super::voigt::{assemble, from_voigt, Kinematics};
use super::yeoh::{Yeoh, PAPER_C10, PAPER_C20, PAPER_C30, PAPER_NU};
use nalgebra::{Matrix3, Matrix6, Vector6};

/// A Prony series: normalised stiffness factors `γ_k = E_k / E0` and
/// relaxation times `τ_k` (s) of the Maxwell branches, `γ∞ = 1 - Σ γ_k`
/// (Eq. 7-8). The τ_k are stored in descending order, as in Table 2.
#[derive(Debug, Clone, PartialEq)]
pub struct Prony {
    gamma: Vec<f64>,
    tau: Vec<f64>,
}

impl Prony {
    /// Validated Prony series: equal lengths, every `γ_k` finite and > 0,
    /// `Σ γ_k < 1`, every `τ_k` finite and > 0, strictly descending.
    pub fn new(gamma: Vec<f64>, tau: Vec<f64>) -> Result<Self, ParamError> {
        if gamma.len() != tau.len() {
            return Err(ParamError::new(
                "maxwell.tau_s",
                format!("{} values", tau.len()),
                format!(
                    "must have as many entries as maxwell.gamma ({})",
                    gamma.len()
                ),
            ));
        }
        for (k, &g) in gamma.iter().enumerate() {
            positive(&format!("maxwell.gamma[{k}]"), g)?;
        }
        let sum: f64 = gamma.iter().sum();
        if sum >= 1.0 {
            return Err(ParamError::new(
                "maxwell.gamma",
                format!("sum {sum}"),
                "the sum of the gamma_k must be < 1 (gamma_inf = 1 - sum > 0)",
            ));
        }
        for (k, &t) in tau.iter().enumerate() {
            positive(&format!("maxwell.tau_s[{k}]"), t)?;
            if k > 0 && t >= tau[k - 1] {
                return Err(ParamError::new(
                    format!("maxwell.tau_s[{k}]"),
                    t,
                    format!(
                        "relaxation times must be strictly descending (as in Table 2); previous is {}",
                        tau[k - 1]
                    ),
                ));
            }
        }
        Ok(Prony { gamma, tau })
    }

    /// Table 2 of the paper (n = 15).
    pub fn paper() -> Self {
        Prony::new(PAPER_GAMMA.to_vec(), PAPER_TAU.to_vec()).expect("Table 2 is valid")
    }

    /// `γ_k`.
    pub fn gamma(&self) -> &[f64] {
        &self.gamma
    }

    /// `τ_k` in s (descending).
    pub fn tau(&self) -> &[f64] {
        &self.tau
    }

    /// Number of branches n.
    pub fn len(&self) -> usize {
        self.gamma.len()
    }

    /// True without branches.
    pub fn is_empty(&self) -> bool {
        self.gamma.is_empty()
    }

    /// `γ∞ = 1 - Σ γ_k`.
    pub fn gamma_inf(&self) -> f64 {
        1.0 - self.gamma.iter().sum::<f64>()
    }

    /// Storage and loss moduli (Eq. 7-8) at angular frequency `omega` (rad/s)
    /// for the instantaneous modulus `e0`.
    pub fn moduli(&self, e0: f64, omega: f64) -> (f64, f64) {
        let mut e1 = self.gamma_inf();
        let mut e2 = 0.0;
        for (&g, &t) in self.gamma.iter().zip(&self.tau) {
            let wt = omega * t;
            let d = 1.0 + wt * wt;
            e1 += g * wt * wt / d;
            e2 += g * wt / d;
        }
        (e0 * e1, e0 * e2)
    }

    /// Normalised relaxation function `g(t) = γ∞ + Σ γ_k exp(-t/τ_k)`.
    pub fn relaxation(&self, t: f64) -> f64 {
        self.gamma_inf()
            + self
                .gamma
                .iter()
                .zip(&self.tau)
                .map(|(g, tau)| g * (-t / tau).exp())
                .sum::<f64>()
    }
}

/// Table 2, γ_k.
pub const PAPER_GAMMA: [f64; 15] = [
    0.02301, 0.01429, 0.01326, 0.01520, 0.01613, 0.01923, 0.02194, 0.02132, 0.02575, 0.03220,
    0.03083, 0.04522, 0.08282, 0.06142, 0.55373,
];
/// Table 2, τ_k in s.
pub const PAPER_TAU: [f64; 15] = [
    8.01352e2, 9.67013e1, 1.97988e1, 4.05365e0, 7.76879e-1, 1.59060e-1, 2.67096e-2, 5.84217e-3,
    1.04805e-3, 2.00858e-4, 3.15716e-5, 9.60953e-6, 1.23883e-6, 3.77065e-7, 3.73187e-8,
];

/// Finite-strain generalized Maxwell model of Fig. 4 with Yeoh springs.
///
/// **Reading of the γ normalisation.** The paper normalises `γ_k = E_k/E0`
/// by the *instantaneous* modulus (`γ∞ + Σγ_k = 1`, Eq. 7-8), fits the Yeoh
/// parameters of Table 1 to the fully relaxed (long-term) response
/// (Section 2.3.1), and ties both together by `γ∞ E0 = 4 C10 (1 + ν)`
/// (Eq. 39). We read it as follows:
///
/// * Table 1 is the long-term energy `Ψ_eq = Ψ_YEOH(Ī1)`; the instantaneous
///   isochoric energy is `Ψ_0 = Ψ_eq / γ∞`, with stress `S_0 = S_eq / γ∞`.
/// * The equilibrium branch carries `γ∞ S_0 = S_eq`; Maxwell branch k
///   carries `γ_k S_0 = (γ_k/γ∞) S_eq` (the spring of branch k has modulus
///   `γ_k E0`, as in Eq. 7-8). Eq. 13 is applied with `S_0` as the driving
///   stress:
///
///   S_neq,k(t_{j+1}) = e_k S_neq,k(t_j) + γ_k g_k [S_0(t_{j+1}) - S_0(t_j)],
///   e_k = exp(-Δt/τ_k), g_k = (1 - e_k) / (Δt/τ_k),
///
///   i.e. `(γ_k/γ∞) g_k [S_eq(t_{j+1}) - S_eq(t_j)]`. (Read literally with
///   the long-term `S_eq`, Eq. 13 would give branch moduli `γ_k γ∞ E0` and
///   miss Eq. 7-8 by the factor γ∞ ≈ 0.024 of Table 2.)
/// * Total stress (Eq. 10): `S = S_vol + S_eq + Σ S_neq,k`; the algorithmic
///   tangent (Eq. 14) is exact for this recurrence:
///   `ℂ = ℂ_vol + [1 + Σ (γ_k/γ∞) g_k] ℂ_eq`. (Eq. 14 as printed lacks the
///   factor γ_k/γ∞ in the sum; without it the tangent would not be the
///   derivative of Eq. 13.)
/// * κ0 follows Eq. 19 with this γ∞, i.e. it belongs to E0 and ν.
///
/// The small-strain consequence, checked by the harmonic test in
/// `tests/material_viscoelastic.rs`: in shear, `G*(ω) = 2 C10/γ∞ (γ∞ + Σ γ_k
/// iωτ_k/(1 + iωτ_k))`, i.e. `E* = 2(1 + ν) G*` is Eq. 7-8 with
/// `E∞ = γ∞ E0 = 4 C10 (1 + ν)` (Eq. 39).
///
/// **History** per Gauss point (`6 (n + 1)` values): the branch stresses
/// `S_neq,k` (Voigt, tensor components) for k = 1..n, then `S_eq` of the
/// previous step. The initial history (all zeros) is the undeformed,
/// relaxed state. `energy` is the long-term energy `Ψ_eq + Ψ_vol`.
#[derive(Debug, Clone, PartialEq)]
pub struct Viscoelastic {
    eq: Yeoh,
    prony: Prony,
    /// γ_k / γ∞.
    ratio: Vec<f64>,
}

impl Viscoelastic {
    /// Long-term Yeoh parameters (Table 1 meaning), Poisson's ratio for κ0
    /// (Eq. 19) and the Prony series.
    pub fn new(c10: f64, c20: f64, c30: f64, nu: f64, prony: Prony) -> Result<Self, ParamError> {
        let gamma_inf = prony.gamma_inf();
        let eq = Yeoh::from_poisson(c10, c20, c30, nu, gamma_inf)?;
        let ratio = prony.gamma().iter().map(|g| g / gamma_inf).collect();
        Ok(Viscoelastic { eq, prony, ratio })
    }

    /// The paper's rubber: Table 1, Table 2, ν = 0.49.
    pub fn paper() -> Self {
        Viscoelastic::new(PAPER_C10, PAPER_C20, PAPER_C30, PAPER_NU, Prony::paper())
            .expect("paper parameters are valid")
    }

    /// The long-term (equilibrium) law, including the volumetric part.
    pub fn long_term(&self) -> &Yeoh {
        &self.eq
    }

    /// The Prony series.
    pub fn prony(&self) -> &Prony {
        &self.prony
    }

    /// Instantaneous Young's modulus `E0 = 4 C10 (1 + ν) / γ∞` at small
    /// strain, computed from the Yeoh C10 and κ0 (`E0 = 9 κ0 G0 / (3 κ0 + G0)`,
    /// `G0 = 2 C10 / γ∞`).
    pub fn e0(&self) -> f64 {
        let g0 = 2.0 * self.eq.c10 / self.prony.gamma_inf();
        let k = self.eq.vol.kappa0;
        9.0 * k * g0 / (3.0 * k + g0)
    }

    /// Instantaneous energy `Ψ_eq/γ∞ + Ψ_vol` (the response to a sudden
    /// deformation from the relaxed undeformed state).
    #[allow(non_snake_case)]
    pub fn instantaneous_energy(&self, C: &Matrix3<f64>) -> f64 {
        let k = Kinematics::new(C);
        self.eq.iso_energy(k.I1_bar) / self.prony.gamma_inf() + self.eq.vol.energy(k.J)
    }
}

impl Material for Viscoelastic {
    fn history_len(&self) -> usize {
        6 * (self.prony.len() + 1)
    }

    #[allow(non_snake_case)]
    fn energy(&self, C: &Matrix3<f64>) -> f64 {
        self.eq.energy(C)
    }

    #[allow(non_snake_case)]
    fn update(
        &self,
        C: &Matrix3<f64>,
        dt: f64,
        h_n: &[f64],
        h_new: &mut [f64],
    ) -> (Matrix3<f64>, Matrix6<f64>) {
        let mut prepared = Vec::with_capacity(2 * self.prony.len());
        self.prepare(dt, &mut prepared);
        self.update_prepared(
            C,
            &TimeStep {
                dt,
                prepared: &prepared,
            },
            h_n,
            h_new,
        )
    }

    /// `[e_1, (γ_1/γ∞) g_1, e_2, (γ_2/γ∞) g_2, ...]` of Eq. 13 for `dt`.
    fn prepare(&self, dt: f64, out: &mut Vec<f64>) {
        out.clear();
        for (&tau, &r) in self.prony.tau.iter().zip(&self.ratio) {
            let x = dt / tau;
            // e_k = exp(-x), g_k = (1 - e_k)/x; below x = 1e-3 the Taylor
            // series (error < x⁴/120 ≈ 1e-14) avoids the cancellation in 1 - e_k.
            let e = (-x).exp();
            let g = if x > 1e-3 {
                (1.0 - e) / x
            } else {
                1.0 - x * (0.5 - x * (1.0 / 6.0 - x / 24.0))
            };
            out.push(e);
            out.push(r * g);
        }
    }

    #[allow(non_snake_case)]
    fn update_prepared(
        &self,
        C: &Matrix3<f64>,
        step: &TimeStep,
        h_n: &[f64],
        h_new: &mut [f64],
    ) -> (Matrix3<f64>, Matrix6<f64>) {
        let n = self.prony.len();
        if step.prepared.len() != 2 * n {
            return self.update(C, step.dt, h_n, h_new);
        }
        debug_assert!(h_n.len() == 6 * (n + 1) && h_new.len() == 6 * (n + 1));
        debug_assert!(step.dt >= 0.0);
        let k = Kinematics::new(C);
        let (s_eq, a, coef) = self.eq.iso_parts(&k);
        let (s_vol, [gv, dv]) = self.eq.vol.parts(&k);
        let s_eq_n = Vector6::from_column_slice(&h_n[6 * n..6 * n + 6]);
        let ds = s_eq - s_eq_n;
        let mut s = s_eq + s_vol;
        let mut factor = 1.0;
        for (b, eg) in step.prepared.chunks_exact(2).enumerate() {
            let (e, rg) = (eg[0], eg[1]);
            let off = 6 * b;
            for i in 0..6 {
                let v = e * h_n[off + i] + rg * ds[i];
                h_new[off + i] = v;
                s[i] += v;
            }
            factor += rg;
        }
        h_new[6 * n..6 * n + 6].copy_from_slice(s_eq.as_slice());
        let [al, be, ga, de] = coef;
        let d = assemble(
            &k,
            &a,
            factor * al,
            factor * be,
            factor * ga + gv,
            factor * de + dv,
        );
        (from_voigt(&s), d)
    }
}
