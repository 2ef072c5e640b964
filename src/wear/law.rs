//! The frictional-power wear law (Hartung et al. 2021, Eq. 42) and its
//! units, stated once.
//!
//! **Block law.** `V̇ = k_w Ḋ^a_w` is identified on whole-block quantities
//! (Section 3.2, Eq. 59-60): `Ḋ = μ p A v` in N mm/s with `A` the block's
//! top area (length x width, mm²), `V̇` in mm³/s; `k_w` is in
//! mm³/s per (N mm/s)^a_w (mm²/N for a_w = 1). `basis = "block"` in a
//! `[wear]` table means these units.
//!
//! **Nodal form.** The 2D solver gives the nodal frictional power per unit
//! width `P_i` (N mm/s per mm, Eq. 47-49). With `A0_i` the node's fixed
//! reference tributary length (mm, Eq. 50) the local frictional power
//! density is `q_i = P_i / A0_i` (N mm/s per mm²), and the wear height rate
//! ([`NodalLaw::Density`], the default) is
//!
//!   ḣ_i = k_w · A^(a_w − 1) · q_i^a_w        (mm/s)
//!
//! which reproduces the block law exactly under uniform contact
//! (`q = μ p v`, `V̇ = ḣ A = k_w (μ p v A)^a_w`) and, being a density, does
//! not change with the mesh. The paper's literal form
//! ([`NodalLaw::Paper`], as in its discussion of Fig. 18) applies Eq. 42 to
//! the node's whole-width power `w P_i`: `V̇_i = k_w (w P_i)^a_w`,
//! `ḣ_i = V̇_i / (w A0_i)`. Both agree for a_w = 1; for a_w ≠ 1 the paper's
//! form depends on how much power one node collects, i.e. on the mesh
//! (`tests/wear_law.rs` shows by how much).

use serde::Serialize;

/// How the block law is applied at a contact node (module doc).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum NodalLaw {
    /// `ḣ_i = k_w A^(a_w−1) (P_i/A0_i)^a_w`: mesh-independent.
    Density,
    /// `ḣ_i = k_w (w P_i)^a_w / (w A0_i)`: Eq. 42 per node, as printed.
    Paper,
}

/// The wear law with the block it was identified on.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct WearLaw {
    /// k_w, mm³/s per (N mm/s)^a_w.
    pub k_w: f64,
    /// a_w (1 for the linear law).
    pub a_w: f64,
    /// Block top area A = length x width (mm²) of Eq. 59.
    pub block_area_mm2: f64,
    /// Block width w (mm): the 2D model is per mm of width.
    pub width_mm: f64,
    /// Nodal form.
    pub nodal_law: NodalLaw,
}

/// A wear law that cannot be used.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("wear law: {name} = {value} {reason}")]
pub struct WearLawError {
    /// Parameter.
    pub name: &'static str,
    /// Its value.
    pub value: f64,
    /// What is wrong.
    pub reason: &'static str,
}

impl WearLaw {
    /// Validated law: k_w > 0, a_w > 0, area and width > 0, all finite.
    pub fn new(
        k_w: f64,
        a_w: f64,
        block_area_mm2: f64,
        width_mm: f64,
        nodal_law: NodalLaw,
    ) -> Result<Self, WearLawError> {
        for (name, value) in [
            ("k_w", k_w),
            ("a_w", a_w),
            ("block area (mm^2)", block_area_mm2),
            ("block width (mm)", width_mm),
        ] {
            if !(value > 0.0 && value.is_finite()) {
                return Err(WearLawError {
                    name,
                    value,
                    reason: "must be finite and > 0",
                });
            }
        }
        Ok(WearLaw {
            k_w,
            a_w,
            block_area_mm2,
            width_mm,
            nodal_law,
        })
    }

    /// Whole-block wear rate V̇ = k_w Ḋ^a_w (mm³/s) at frictional power Ḋ
    /// (N mm/s, Eq. 42/59).
    pub fn block_rate(&self, power_n_mm_s: f64) -> f64 {
        self.k_w * power_n_mm_s.max(0.0).powf(self.a_w)
    }

    /// Wear height rate ḣ_i (mm/s) of a node with frictional power per unit
    /// width `p_i` (N mm/s per mm) and reference tributary length `a0_i` (mm).
    pub fn height_rate(&self, p_i: f64, a0_i: f64) -> f64 {
        if p_i <= 0.0 || a0_i <= 0.0 {
            return 0.0;
        }
        match self.nodal_law {
            NodalLaw::Density => {
                self.k_w * self.block_area_mm2.powf(self.a_w - 1.0) * (p_i / a0_i).powf(self.a_w)
            }
            NodalLaw::Paper => {
                self.k_w * (self.width_mm * p_i).powf(self.a_w) / (self.width_mm * a0_i)
            }
        }
    }

    /// Wear volume per unit width (mm²) of a node that dissipated the
    /// frictional energy `d_i` (N mm per mm) at a constant rate over `t_s`
    /// seconds (Eq. 49: Ṗ_i = D_i / t): `V_i = ḣ_i(D_i/t) A0_i t`. For
    /// a_w = 1 this is `k_w D_i` whatever `t` and `A0_i`.
    pub fn volume_per_width(&self, d_i: f64, a0_i: f64, t_s: f64) -> f64 {
        if d_i <= 0.0 || t_s <= 0.0 {
            return 0.0;
        }
        if self.a_w == 1.0 {
            // Exact bookkeeping: no division and multiplication by t and A0.
            return self.k_w * d_i;
        }
        self.height_rate(d_i / t_s, a0_i) * a0_i * t_s
    }
}
