//! Steady-state extrapolation of the sand-paper step (a speed option of the
//! post-processing wear test, off by default).
//!
//! On the sand paper the block slides at constant speed v under the held
//! normal force (Table 4, step 5): once the start-up is over (the μ ramp of
//! `mu_transition_mm`, the block's shear building up), the nodal frictional
//! power of Eq. 49, `P_i = ΔD_i / Δt` with `ΔD_i` the increment's Eq. 47
//! term `½ (|F_T,i(t_n)| + |F_T,i(t_{n+1})|) |Δg_T,i|` (Eq. 48 for Δg_T),
//! stays the same increment after increment. [`SteadyPower`] watches the
//! nodal power vector of every converged increment of the sand-paper step;
//! when, over a window of at least `window_mm` of sliding and `increments`
//! increments (all after the μ ramp), every increment's power vector lies
//! within `tol` (relative, Euclidean norm) of the latest one, it stops the
//! run ([`Action::Stop`]) and the rest of the step is integrated from the
//! steady power instead of simulated:
//!
//!   D_i(T) = D_i(τ_s) + P̄_i (T − τ_s)
//!
//! with τ_s the step time of the stop, T the step duration and P̄_i the
//! window's mean nodal power (ΔD_i over the window / its duration). The
//! wear of the run then follows from D_i(T) as without the option
//! (Eq. 42 with the power of Eq. 49, [`super::WearLaw::volume_per_width`]).
//! A window that never converges (e.g. `tol = 0`) leaves the run to its
//! end: the full simulation, bit for bit.

use super::energy::FrictionalEnergy;
use crate::fe::{Action, IncrementRecord, Observer, State, Step};
use serde::Serialize;
use std::collections::VecDeque;

/// When the sliding of the sand-paper step counts as steady (module doc).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SteadyWindow {
    /// Sliding distance the window covers at least (mm).
    pub window_mm: f64,
    /// Converged increments the window holds at least (>= 2).
    pub increments: usize,
    /// Steady when every increment of the window has
    /// ‖P_j − P_k‖₂ < tol ‖P_k‖₂, P_k the latest nodal power vector.
    pub tol: f64,
}

impl Default for SteadyWindow {
    /// 5 mm of sliding (2.5 % of the 200 mm track), 3 increments, 1e-3.
    fn default() -> Self {
        SteadyWindow {
            window_mm: 5.0,
            increments: 3,
            tol: 1e-3,
        }
    }
}

impl SteadyWindow {
    /// Why the window cannot be used on `step` (the sand-paper step), if it cannot.
    pub fn check(&self, step: &Step) -> Result<(), String> {
        if !(self.tol >= 0.0 && self.tol.is_finite()) {
            return Err(format!(
                "steady tolerance {} must be finite and >= 0",
                self.tol
            ));
        }
        if !(self.window_mm >= 0.0 && self.window_mm.is_finite()) {
            return Err(format!(
                "steady window {} mm must be finite and >= 0",
                self.window_mm
            ));
        }
        if self.increments < 2 {
            return Err(format!(
                "steady window of {} increments: it needs >= 2 to see a change",
                self.increments
            ));
        }
        if step.a_mm_s2 != 0.0 || step.v0_mm_s.is_nan() || step.v0_mm_s <= 0.0 {
            return Err(format!(
                "steady-state extrapolation needs constant sliding in step {:?} (v0 = {} mm/s, a = {} mm/s^2)",
                step.name, step.v0_mm_s, step.a_mm_s2
            ));
        }
        Ok(())
    }
}

/// One converged increment of the sand-paper step.
struct Entry {
    /// Step time at its start and end (s).
    tau0: f64,
    tau1: f64,
    /// D_i at its start (N mm per mm).
    d0: Vec<f64>,
    /// Its nodal power P_i (N mm/s per mm).
    p: Vec<f64>,
}

/// Where the run was stopped and the steady power found there.
#[derive(Debug, Clone)]
pub struct Steady {
    /// Step time of the stop τ_s (s from the start of the sand-paper step).
    pub from_s: f64,
    /// Mean nodal power over the window P̄_i (N mm/s per mm).
    pub power: Vec<f64>,
}

/// [`FrictionalEnergy`] of the sand-paper step with the steady-state stop
/// (module doc).
pub struct SteadyPower {
    energy: FrictionalEnergy,
    window: SteadyWindow,
    wear_step: usize,
    duration_s: f64,
    window_s: f64,
    ramp_s: f64,
    t0: Option<f64>,
    last: Vec<f64>,
    history: VecDeque<Entry>,
    steady: Option<Steady>,
}

impl SteadyPower {
    /// Watch step `wear_step` (= `step`) with `window`.
    pub fn new(window: SteadyWindow, wear_step: usize, step: &Step) -> Self {
        SteadyPower {
            energy: FrictionalEnergy::for_steps(&[wear_step]),
            window,
            wear_step,
            duration_s: step.duration_s,
            window_s: window.window_mm / step.v0_mm_s,
            ramp_s: step.mu_ramp_s,
            t0: None,
            last: Vec::new(),
            history: VecDeque::new(),
            steady: None,
        }
    }

    /// Where the run was stopped, if it was.
    pub fn steady(&self) -> Option<&Steady> {
        self.steady.as_ref()
    }

    /// D_i over the whole step per contact node (record order): simulated,
    /// plus `P̄_i (T − τ_s)` if the run was stopped.
    pub fn energies(&self) -> Vec<f64> {
        let d = self.energy.per_node().into_iter().map(|(_, d)| d);
        match &self.steady {
            None => d.collect(),
            Some(s) => {
                let rest = self.duration_s - s.from_s;
                d.zip(&s.power).map(|(d, p)| d + p * rest).collect()
            }
        }
    }

    /// Whether the window now shows steady sliding; its mean power if so.
    fn converged(&self) -> Option<Vec<f64>> {
        let (first, last) = (self.history.front()?, self.history.back()?);
        if self.history.len() < self.window.increments
            || last.tau1 - first.tau0 < self.window_s
            || last.tau1 >= self.duration_s * (1.0 - 1e-12)
        {
            return None;
        }
        let norm = |v: &mut dyn Iterator<Item = f64>| v.map(|x| x * x).sum::<f64>().sqrt();
        let nk = norm(&mut last.p.iter().copied());
        if nk.is_nan() || nk <= 0.0 {
            return None;
        }
        let steady = self
            .history
            .iter()
            .all(|e| norm(&mut e.p.iter().zip(&last.p).map(|(a, b)| a - b)) < self.window.tol * nk);
        if !steady {
            return None;
        }
        let span = last.tau1 - first.tau0;
        Some(
            self.last
                .iter()
                .zip(&first.d0)
                .map(|(d1, d0)| (d1 - d0) / span)
                .collect(),
        )
    }
}

impl Observer for SteadyPower {
    fn on_converged(&mut self, record: &IncrementRecord, _state: &State) -> Action {
        self.energy.add(record);
        if record.step != self.wear_step || self.steady.is_some() || record.dt_s <= 0.0 {
            return Action::Continue;
        }
        let d: Vec<f64> = self.energy.per_node().into_iter().map(|(_, d)| d).collect();
        if self.last.is_empty() {
            self.last = vec![0.0; d.len()];
        }
        let t0 = *self.t0.get_or_insert(record.time_s - record.dt_s);
        let tau1 = record.time_s - t0;
        let tau0 = tau1 - record.dt_s;
        let d0 = std::mem::replace(&mut self.last, d);
        // Increments that overlap the μ ramp are start-up, never steady.
        if tau0 >= self.ramp_s * (1.0 - 1e-12) {
            let p = self
                .last
                .iter()
                .zip(&d0)
                .map(|(a, b)| (a - b) / record.dt_s)
                .collect();
            self.history.push_back(Entry { tau0, tau1, d0, p });
        }
        // Keep the shortest tail that still makes a window.
        while self.history.len() > self.window.increments
            && tau1 - self.history[1].tau0 >= self.window_s
        {
            self.history.pop_front();
        }
        match self.converged() {
            Some(power) => {
                self.steady = Some(Steady {
                    from_s: tau1,
                    power,
                });
                Action::Stop
            }
            None => Action::Continue,
        }
    }
}
