//! Where a run stands in its step list: with the committed [`State`] it is
//! everything needed to resume the run exactly where it was stopped (step,
//! step-local time, next increment size, the step's start values, the
//! figures of the last converged increment and the Newton predictor).

use super::params::Params;
use super::state::State;
use super::steps::Step;

/// Values at the start of a step that its loads are relative to.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct StepStart {
    /// Counter-surface horizontal position x_s (mm).
    pub xs: f64,
    /// Counter-surface height y_s (mm).
    pub ys: f64,
    /// Total normal force Σ N_i (N per mm): the start of a force ramp.
    pub normal_force_n: f64,
}

/// The converged increment before the last one, for the Newton predictor
/// ([`Params::predictor`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Predictor {
    /// Its displacements (mm).
    pub u: Vec<f64>,
    /// Its counter-surface height (mm).
    pub ys: f64,
    /// The size of the increment that followed it (s).
    pub dt_s: f64,
}

/// Position of a run in its step list.
#[derive(Debug, Clone, PartialEq)]
pub struct Cursor {
    /// Index of the current step.
    pub step: usize,
    /// Step-local time τ reached (s).
    pub tau_s: f64,
    /// Size of the next increment before it is clipped to the step (s).
    pub dt_s: f64,
    /// Start values of the current step.
    pub start: StepStart,
    /// F_N of the last converged increment (N per mm).
    pub normal_force_n: f64,
    /// F_T of the last converged increment (N per mm).
    pub tangential_force_n: f64,
    /// Contact pressure at the bottom centre node after the last converged
    /// increment (MPa).
    pub centre_pressure_mpa: f64,
    /// Newton predictor, if the current step has two converged increments.
    pub predictor: Option<Predictor>,
}

impl Cursor {
    /// Before the first increment of the first step.
    pub fn new() -> Self {
        Cursor {
            step: 0,
            tau_s: 0.0,
            dt_s: 0.0,
            start: StepStart::default(),
            normal_force_n: 0.0,
            tangential_force_n: 0.0,
            centre_pressure_mpa: 0.0,
            predictor: None,
        }
    }

    /// Enter step `index` from `state`: step time 0, the first increment of
    /// the step, no predictor; the last increment's figures are kept.
    pub fn begin_step(&mut self, index: usize, step: &Step, state: &State) {
        self.step = index;
        self.tau_s = 0.0;
        self.dt_s = (step.first_increment * step.duration_s).max(0.0);
        self.start = StepStart {
            xs: state.xs,
            ys: state.ys,
            normal_force_n: self.normal_force_n,
        };
        self.predictor = None;
    }

    /// Whether the current step has reached its end.
    pub fn step_done(&self, step: &Step) -> bool {
        self.tau_s >= step.duration_s * (1.0 - 1e-12)
    }

    /// Size of the next increment: the current size, clipped to the rest of
    /// the step and to the largest increment, stretched to the step's end
    /// when less than 10⁻⁹ of the step would be left.
    pub fn next_increment(&self, step: &Step, params: &Params) -> f64 {
        let dt_max = params.max_increment * step.duration_s;
        let mut dt = self.dt_s.min(step.duration_s - self.tau_s).min(dt_max);
        if step.duration_s - self.tau_s - dt < 1e-9 * step.duration_s {
            dt = step.duration_s - self.tau_s;
        }
        dt
    }
}

impl Default for Cursor {
    fn default() -> Self {
        Cursor::new()
    }
}
