//! The increment loop over the steps of Table 4 with adaptive increments:
//! an easy increment lets the next one grow, a failed one is retried from
//! the committed state with a smaller Δt (cut-back) down to the smallest
//! allowed size. After every converged increment the caller's [`Observer`]
//! sees its record and the committed state, and may move the reference
//! configuration or stop the run. Before that, every converged increment is
//! checked for fold-through (`fold`: the deformed boundary crossing
//! itself, a corner Jacobian turning negative); a folded increment is not
//! committed and the run fails with [`FeError::BoundaryFold`] or
//! [`FeError::FoldedCorner`]. The driver keeps no per-increment history.

use super::cursor::{Cursor, Predictor};
use super::error::FeError;
use super::fold::{self, Fold};
use super::observer::{Action, Observer};
use super::reference::Reference;
use super::solver::Solver;
use super::state::State;
use super::stepper::{Attempt, SolveCounts, Stepper, Workspace};
use super::steps::Step;
use serde::Serialize;
use std::borrow::Cow;

/// Summary of one step (`result.json`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StepSummary {
    /// Step name.
    pub name: String,
    /// Time at the end of the step (s).
    pub end_time_s: f64,
    /// Converged increments.
    pub increments: usize,
    /// Newton iterations (converged increments and failed attempts).
    pub newton_iterations: usize,
    /// Total normal force at the end (N per mm width).
    pub normal_force_n: f64,
    /// Friction force at the end, F_T = d·Σ T_i: on the block along the
    /// counter surface's direction of motion d·x (N per mm width; positive
    /// in sliding, see [`super::IncrementRecord::tangential_force_n`]).
    pub tangential_force_n: f64,
    /// Upward displacement of the bottom centre node (mm).
    pub compression_mm: f64,
    /// Contact pressure at the bottom centre node (MPa).
    pub center_pressure_mpa: f64,
    /// Whether the step reached its end.
    pub completed: bool,
}

/// How a run ended (serialised as "completed", "stopped", "failed").
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum RunStatus {
    /// Every step reached its end.
    Completed,
    /// The observer stopped the run.
    Stopped,
    /// An increment failed at the smallest size, a converged one folded the
    /// block (boundary crossing, corner Jacobian), or a reference move
    /// inverted an element.
    Failed,
}

/// The end of a run driven with an observer.
#[derive(Debug, Clone)]
pub struct RunOutcome {
    /// Per-step summaries (the step the run ended in last). A resumed step
    /// counts only its increments after the resumption.
    pub steps: Vec<StepSummary>,
    /// Last converged state.
    pub state: State,
    /// Where the run ended: with `state`, the point to resume from.
    pub cursor: Cursor,
    /// How it ended.
    pub status: RunStatus,
    /// Why it failed, if it did.
    pub failure: Option<FeError>,
    /// The reference configuration at the end (moved if the observer moved it).
    pub reference: Reference,
    /// The solver's work in this run.
    pub counts: SolveCounts,
}

/// How one step ended, if the run ends with it.
enum StepEnd {
    Stopped,
    Failed(FeError),
}

impl<'a> Solver<'a> {
    /// Run `steps` from `state`, from the start, or from `resume` (the
    /// cursor of a stopped run, with its state); `observer` sees every
    /// converged increment.
    pub fn drive(
        &self,
        steps: &[Step],
        mut state: State,
        resume: Option<Cursor>,
        observer: &mut dyn Observer,
    ) -> RunOutcome {
        let resuming = resume.is_some();
        let mut cursor = resume.unwrap_or_default();
        let mut reference = Cow::Borrowed(self.reference());
        let mut summaries = Vec::new();
        let mut status = RunStatus::Completed;
        let mut failure = None;
        let first = cursor.step;
        let mut ws = Workspace::new(&self.system(&reference));
        for (si, step) in steps.iter().enumerate().skip(first) {
            if !(resuming && si == first) {
                cursor.begin_step(si, step, &state);
            }
            let (increments, newton, end) = self.run_step(
                step,
                &mut state,
                &mut cursor,
                &mut reference,
                observer,
                &mut ws,
            );
            let summary = StepSummary {
                name: step.name.clone(),
                end_time_s: state.time_s,
                increments,
                newton_iterations: newton,
                normal_force_n: cursor.normal_force_n,
                tangential_force_n: cursor.tangential_force_n,
                compression_mm: state.u[2 * self.centre_node() + 1],
                center_pressure_mpa: cursor.centre_pressure_mpa,
                completed: !matches!(end, Some(StepEnd::Failed(_))) && cursor.step_done(step),
            };
            summaries.push(summary);
            match end {
                None => {}
                Some(StepEnd::Stopped) => {
                    status = RunStatus::Stopped;
                    break;
                }
                Some(StepEnd::Failed(e)) => {
                    status = RunStatus::Failed;
                    failure = Some(e);
                    break;
                }
            }
        }
        RunOutcome {
            steps: summaries,
            state,
            cursor,
            status,
            failure,
            reference: reference.into_owned(),
            counts: ws.counts,
        }
    }

    /// The increments of one step from the cursor on; returns the converged
    /// increments, the Newton iterations (also of failed attempts) and how
    /// the step ended if the run ends with it.
    fn run_step(
        &self,
        step: &Step,
        state: &mut State,
        cursor: &mut Cursor,
        reference: &mut Cow<'_, Reference>,
        observer: &mut dyn Observer,
        ws: &mut Workspace,
    ) -> (usize, usize, Option<StepEnd>) {
        let params = self.params();
        let dt_min = params.min_increment * step.duration_s;
        let centre = self.centre_candidate();
        let (mut increments, mut newton) = (0, 0);
        while step.duration_s > 0.0 && !cursor.step_done(step) {
            let dt = cursor.next_increment(step, params);
            cursor.dt_s = dt;
            let stepper = Stepper {
                system: self.system(reference),
                direction: self.sliding_direction(),
            };
            let tau = cursor.tau_s + dt;
            let inc = match stepper.increment(
                state,
                cursor.step,
                step,
                &cursor.start,
                tau,
                dt,
                cursor.predictor.as_ref(),
                &mut newton,
                ws,
            ) {
                Ok(inc) => inc,
                Err(a) => {
                    ws.counts.failed_attempts += 1;
                    cursor.dt_s *= params.cutback;
                    if cursor.dt_s < dt_min {
                        let dt_failed = cursor.dt_s / params.cutback;
                        let e = self.failure(a, step, state.time_s, dt_failed);
                        return (increments, newton, Some(StepEnd::Failed(e)));
                    }
                    continue;
                }
            };
            // Fold-through (boundary crossing, corner Jacobian): the
            // converged state is not committed and the run stops.
            if let Some(f) = fold::first_fold(self.topology(), &reference.nodes, &inc.state.u) {
                let e = self.fold_error(f, step, inc.state.time_s);
                return (increments, newton, Some(StepEnd::Failed(e)));
            }
            cursor.tau_s = tau;
            increments += 1;
            cursor.normal_force_n = inc.record.normal_force_n;
            cursor.tangential_force_n = inc.record.tangential_force_n;
            cursor.centre_pressure_mpa = centre
                .map(|i| inc.record.nodes[i].pressure_mpa)
                .unwrap_or(0.0);
            let old = std::mem::replace(state, inc.state);
            cursor.predictor = Some(Predictor {
                u: old.u,
                ys: old.ys,
                dt_s: dt,
            });
            if inc.max_solve_iterations <= params.easy_iterations {
                cursor.dt_s *= params.growth;
            }
            match observer.on_converged(&inc.record, state) {
                Action::Continue => {}
                Action::Stop => return (increments, newton, Some(StepEnd::Stopped)),
                Action::MoveReference(delta) => {
                    match reference.moved(self.topology(), &delta, params.penalty_mpa_per_mm) {
                        Ok(moved) => {
                            self.topology().carry_contact_over(state, &delta);
                            *reference = Cow::Owned(moved);
                        }
                        Err(e) => {
                            let e = at_step(e, step, state.time_s);
                            return (increments, newton, Some(StepEnd::Failed(e)));
                        }
                    }
                }
            }
        }
        (increments, newton, None)
    }

    /// The error of a converged increment at `time_s` that folds the block.
    fn fold_error(&self, f: Fold, step: &Step, time_s: f64) -> FeError {
        let step = step.name.clone();
        match f {
            Fold::Crossing { a, b } => FeError::BoundaryFold {
                step,
                time_s,
                edge_a: a,
                edge_b: b,
            },
            Fold::Corner {
                element,
                node,
                det_j,
            } => FeError::FoldedCorner {
                step,
                time_s,
                element,
                node,
                det_j,
                nodes: self.topology().elements[element].to_vec(),
            },
        }
    }

    /// The error of an increment that failed at the smallest size `dt_s`.
    fn failure(&self, a: Attempt, step: &Step, time_s: f64, dt_s: f64) -> FeError {
        let step = step.name.clone();
        match a {
            Attempt::Inverted { element, det_f } => FeError::InvertedElement {
                step,
                time_s,
                element,
                det_f,
                nodes: self.topology().elements[element].to_vec(),
            },
            Attempt::Diverged {
                residual,
                iterations,
            } => FeError::Diverged {
                step,
                time_s,
                dt_s,
                residual,
                iterations,
            },
            Attempt::Singular { iterations } => FeError::SingularTangent {
                step,
                time_s,
                dt_s,
                iterations,
            },
        }
    }
}

/// An inverted element of a moved reference, placed at the step and time of the move.
fn at_step(e: FeError, step: &Step, t: f64) -> FeError {
    match e {
        FeError::InvertedElement {
            element,
            det_f,
            nodes,
            ..
        } => FeError::InvertedElement {
            step: step.name.clone(),
            time_s: t,
            element,
            det_f,
            nodes,
        },
        other => other,
    }
}
