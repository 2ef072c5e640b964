//! Load steps of the test program (Table 4).
//!
//! A [`Step`] prescribes, as functions of the step time τ ∈ [0, duration],
//! the counter surface's vertical control (position or force), its horizontal
//! position x_s(τ) = x0 + d (v0 τ + a τ²/2) and the friction coefficient
//! μ(τ), linear from `mu.0` to `mu.1`.
//!
//! **Direction.** v0 and a are taken along the sliding direction d = ±1,
//! which the solver derives from the mesh ([`crate::fe::Model::sliding_direction`]):
//! the counter surface moves from the block's leading side towards its
//! trailing side, so surface material enters the contact at the leading edge.
//! Table 4's "negative x-direction" is d = −1, the paper's figures having the
//! leading edge at max x (Sec. 3.3.1, Fig. 18: "leading edge (23 mm < x < 25 mm)");
//! our photos and meshes usually have it at min x, so there d = +1.
//!
//! Choices where Table 4 leaves room (stated and tested):
//! * Step 1 (contact): Table 4 "counter surface is lifted to ensure contact
//!   between rubber block and bottom rigid surface", Δt = 10⁻² s, u_v = 1 mm.
//!   We read it as *bringing the surface into contact*, not as loading the
//!   block: the surface starts touching the lowest candidate node and is
//!   pressed on under force control, the vertical force ramping from 0 to a
//!   small preload F₁ = `contact_preload`·p·A (default 2 %,
//!   [`crate::config::defaults::CONTACT_PRELOAD`]) in Δt = 10⁻² s; the lift
//!   it takes is an outcome, not an input. The earlier reading, a 1 mm lift
//!   from touch under displacement control, pressed the 30 x 11.245 mm block
//!   to F_N = 3.6-3.9 x p·A at p = 1.2 MPa and 11-12 x at p = 0.4 MPa
//!   before Step 2 unloaded it (`tests/fe_loading.rs` before this change),
//!   and the viscoelastic memory of that overload (Eq. 13) added ~28 % to
//!   the end-of-loading compression. In the paper the surface starts 1 mm
//!   away and the lift closes the gap ("to improve the convergence"), which
//!   is a contact search that our start in touch makes unnecessary.
//!   `tests/fe_loading.rs` checks F_N ≤ 1.05 p·A throughout Steps 1-2.
//! * Step 2 (loading): the vertical force is ramped linearly from the
//!   preload at the end of Step 1 to F = p·A (A = top length, per mm of
//!   width) in 1 s; the surface's height is an unknown with ΣN = F as its
//!   equation (load control) from Step 1 on, held in Steps 3-5.
//! * Steps 1-2 are frictionless (μ = 0, the ramp of Step 3 starts at 0).
//! * The change from μ_alu to μ_sp at the start of Step 5, instantaneous in
//!   Table 4, is spread linearly over the first `mu_transition_mm` of sliding
//!   (default 1 mm, 0.5 % of the abrasive track; the block itself needs its
//!   whole length to move onto the sand paper). A jump would be a finite load
//!   step that no cut-back can resolve; the steady state is unaffected.

/// Vertical control of the counter surface.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub enum Vertical {
    /// Surface height y_s moves linearly by `lift` mm (relative to the step start).
    Lift { lift_mm: f64 },
    /// Vertical force ramps linearly from the step-start reaction to `to` (N per mm)
    /// (Steps 1 and 2 of Table 4).
    ForceRamp { to_n: f64 },
    /// Vertical force held at `n` (N per mm).
    Force { n: f64 },
}

/// One load step.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Step {
    /// Name (Table 4).
    pub name: String,
    /// Step duration (s).
    pub duration_s: f64,
    /// Vertical control.
    pub vertical: Vertical,
    /// Counter-surface velocity at the step start (mm/s, along the sliding
    /// direction: positive from leading to trailing).
    pub v0_mm_s: f64,
    /// Counter-surface acceleration (mm/s², along the sliding direction).
    pub a_mm_s2: f64,
    /// Friction coefficient at step start and after `mu_ramp_s` (linear in between).
    pub mu: (f64, f64),
    /// Time over which μ goes from `mu.0` to `mu.1` (s).
    pub mu_ramp_s: f64,
    /// First increment as a fraction of the duration.
    pub first_increment: f64,
}

impl Step {
    /// Displacement of the counter surface along the sliding direction during
    /// the step at τ (the solver moves it by d times this in x).
    pub fn x_shift(&self, tau: f64) -> f64 {
        self.v0_mm_s * tau + 0.5 * self.a_mm_s2 * tau * tau
    }
    /// Friction coefficient at τ.
    pub fn mu_at(&self, tau: f64) -> f64 {
        let r = if self.mu_ramp_s > 0.0 {
            (tau / self.mu_ramp_s).clamp(0.0, 1.0)
        } else {
            1.0
        };
        self.mu.0 + (self.mu.1 - self.mu.0) * r
    }
}

/// The test program of one run: the inputs of Table 4.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct TestProgram {
    /// Nominal pressure p (MPa).
    pub pressure_mpa: f64,
    /// Sliding velocity v (mm/s).
    pub velocity_mm_s: f64,
    /// Loaded area A: in 2D the top length (mm; forces per mm of width).
    pub area_mm: f64,
    /// Preload of Step 1 as a fraction of p·A (the force its ramp ends at).
    pub contact_preload: f64,
    /// Duration of Step 1 (s).
    pub contact_dt_s: f64,
    /// Duration of Step 2 (s).
    pub loading_dt_s: f64,
    /// Acceleration a of Step 3 (mm/s²).
    pub acceleration_mm_s2: f64,
    /// Friction on the aluminium run-up sheet.
    pub mu_alu: f64,
    /// Friction on the sand paper (μ_sp(p, v)).
    pub mu_sp: f64,
    /// Aluminium track L_alu including the ramp (mm).
    pub aluminium_track_mm: f64,
    /// Abrasive track L_sp (mm).
    pub abrasive_track_mm: f64,
    /// Sliding distance over which μ changes from μ_alu to μ_sp (mm).
    pub mu_transition_mm: f64,
}

/// Names of the five steps (Table 4), in order.
pub const STEP_NAMES: [&str; 5] = [
    "contact",
    "loading",
    "ramping",
    "sliding-on-aluminum",
    "sliding-on-sandpaper",
];

impl TestProgram {
    /// The five steps of Table 4. Speeds and the acceleration are positive:
    /// the counter surface moves along the sliding direction (leading ->
    /// trailing; d·x with the d of the mesh, Table 4's −x for the paper's
    /// orientation).
    /// If the ramp distance v²/2a exceeds L_alu, Step 4 is dropped (zero
    /// length) and the ramp ends at speed v all the same.
    pub fn steps(&self) -> Vec<Step> {
        let v = self.velocity_mm_s;
        let a = self.acceleration_mm_s2;
        let f = self.pressure_mpa * self.area_mm;
        let t_ramp = v / a;
        let l_alu = (self.aluminium_track_mm - v * v / (2.0 * a)).max(0.0);
        // Steps 3-5 hold the normal force F = p·A and move the surface.
        let under_load = |name: usize, duration_s: f64, v0_mm_s: f64, a_mm_s2: f64| Step {
            name: STEP_NAMES[name].into(),
            duration_s,
            vertical: Vertical::Force { n: f },
            v0_mm_s,
            a_mm_s2,
            mu: (0.0, 0.0),
            mu_ramp_s: 0.0,
            first_increment: 0.1,
        };
        let mut s = vec![
            Step {
                vertical: Vertical::ForceRamp {
                    to_n: self.contact_preload * f,
                },
                first_increment: 0.25,
                ..under_load(0, self.contact_dt_s, 0.0, 0.0)
            },
            Step {
                vertical: Vertical::ForceRamp { to_n: f },
                ..under_load(1, self.loading_dt_s, 0.0, 0.0)
            },
            Step {
                mu: (0.0, self.mu_alu),
                mu_ramp_s: t_ramp,
                ..under_load(2, t_ramp, 0.0, a)
            },
        ];
        if l_alu > 0.0 {
            s.push(Step {
                mu: (self.mu_alu, self.mu_alu),
                first_increment: 0.05,
                ..under_load(3, l_alu / v, v, 0.0)
            });
        }
        s.push(Step {
            mu: (self.mu_alu, self.mu_sp),
            mu_ramp_s: self.mu_transition_mm.max(0.0) / v,
            first_increment: 0.002,
            ..under_load(4, self.abrasive_track_mm / v, v, 0.0)
        });
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table4_durations_and_track_lengths() {
        let p = TestProgram {
            area_mm: 30.0,
            ..crate::config::defaults::program(&crate::config::defaults::RIG, 1.2, 100.0, 1.0)
        };
        let s = p.steps();
        assert_eq!(s.len(), 5);
        // ramp + aluminium = L_alu, sand paper = L_sp
        let d: Vec<f64> = s.iter().map(|st| st.x_shift(st.duration_s)).collect();
        assert!((d[2] + d[3] - 100.0).abs() < 1e-9);
        assert!((d[4] - 200.0).abs() < 1e-9);
        assert!((s[2].duration_s - 100.0 / 49050.0).abs() < 1e-15);
        assert_eq!(s[2].mu_at(s[2].duration_s), 0.35);
        assert_eq!(s[2].mu_at(0.0), 0.0);
    }
}
