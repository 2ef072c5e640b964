//! One increment from a committed state: Newton with a backtracking line
//! search inside an augmented-Lagrangian (Uzawa) loop (Section 3.3.1).
//!
//! The material history and the contact state are trial values during the
//! increment; [`Stepper::increment`] returns the converged state and its
//! record, which the driver commits, or the reason it failed, after which
//! the driver retries from the same committed state with a smaller Δt.

use super::assembly::LuWorkspace;
use super::contact::mount;
use super::cursor::{Predictor, StepStart};
use super::record::{converged, Solution};
use super::state::{IncrementRecord, State};
use super::steps::{Step, Vertical};
use super::system::{norm2, norm_inf, Control, Evaluation, Held, Loads, System};

/// Why an increment failed.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Attempt {
    Diverged { residual: f64, iterations: usize },
    Inverted { element: usize, det_f: f64 },
    Singular { iterations: usize },
}

/// A converged increment, not yet committed.
pub(crate) struct Increment {
    pub state: State,
    pub record: IncrementRecord,
    /// The largest Newton iteration count of its solves (one per augmentation).
    pub max_solve_iterations: usize,
}

/// The current Newton iterate.
struct Iterate {
    u: Vec<f64>,
    ys: f64,
}

/// Iteration counts of one increment.
#[derive(Default)]
struct Counts {
    /// Newton iterations over all augmentations.
    iterations: usize,
    /// Augmented-Lagrangian solves.
    augmentations: usize,
}

/// Buffers of the Newton loop, allocated once per run: the LU factor and
/// its scratch memory, the correction and the line-search trial iterate.
pub(crate) struct Workspace {
    pub lu: LuWorkspace,
    du: Vec<f64>,
    ut: Vec<f64>,
    /// What the Newton loop did so far.
    pub counts: SolveCounts,
}

/// What the solver did in a run: the units of work behind its wall time
/// (`treadwear bench fe --profile` multiplies them by the unit costs).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, serde::Serialize)]
pub struct SolveCounts {
    /// Evaluations of residual and tangent (elements and contact).
    pub assemblies: usize,
    /// Numeric LU factorisations (one per Newton iteration).
    pub factorizations: usize,
    /// Of those, the ones that went to the pivoting LU.
    pub pivoting_fallbacks: usize,
    /// Line-search trials that were rejected (an assembly each).
    pub rejected_trials: usize,
    /// Increment attempts that failed and were retried with a smaller Δt.
    pub failed_attempts: usize,
    /// Line searches in which no shorter step decreased the residual, so
    /// that the full Newton step was taken after all.
    pub line_search_fallbacks: usize,
}

impl Workspace {
    /// Buffers for `system`'s topology.
    pub fn new(system: &System) -> Self {
        let topo = system.topology;
        Workspace {
            lu: topo.pattern.workspace(system.params.static_pivots),
            du: vec![0.0; topo.n_equations()],
            ut: vec![0.0; 2 * topo.n_nodes],
            counts: SolveCounts::default(),
        }
    }
}

/// Runs increments of one step on a [`System`].
pub(crate) struct Stepper<'s> {
    pub system: System<'s>,
    /// d = ±1: the counter surface moves in d·x.
    pub direction: f64,
}

impl<'s> Stepper<'s> {
    /// The loads at step time `tau` of `step`, relative to its start values.
    fn loads(&self, step: &Step, start: &StepStart, tau: f64, dt: f64) -> Loads {
        // Step motions are along the sliding direction (leading -> trailing).
        let xs = start.xs + self.direction * step.x_shift(tau);
        let frac = if step.duration_s > 0.0 {
            tau / step.duration_s
        } else {
            1.0
        };
        let f_start = start.normal_force_n;
        let control = match step.vertical {
            Vertical::Lift { lift_mm } => Control::Position(start.ys + lift_mm * frac),
            Vertical::ForceRamp { to_n } => Control::Force(f_start + (to_n - f_start) * frac),
            Vertical::Force { n } => Control::Force(n),
        };
        let load = match control {
            Control::Force(f) => f,
            Control::Position(_) => f_start.max(1e-3),
        };
        Loads {
            xs,
            mu: step.mu_at(tau),
            control,
            load,
            dt,
        }
    }

    /// Starting iterate: the committed state, or (with the predictor) its
    /// linear extrapolation from the previous converged increment, scaled by
    /// Δt/Δt_prev capped at 2. Returns whether it was extrapolated.
    ///
    /// Under load control from a state that carries no contact force (Step 1,
    /// the surface just touching), the surface starts at the penetration
    /// F / k_i of the lowest candidate i instead: at zero force no node is
    /// active and the tangent of ΣN = F in y_s is zero.
    fn predict(&self, base: &State, loads: &Loads, prev: Option<&Predictor>) -> (Iterate, bool) {
        let mut it = Iterate {
            u: base.u.clone(),
            ys: match loads.control {
                Control::Position(y) => y,
                Control::Force(_) => base.ys,
            },
        };
        if let Control::Force(f) = loads.control {
            let carried: f64 = base.contact.iter().map(|c| c.lambda).sum();
            if carried <= 0.0 && f > 0.0 {
                let sys = &self.system;
                let lowest = (0..sys.topology.candidates.len())
                    .map(|i| {
                        let n = sys.topology.candidates[i].node;
                        (i, sys.reference.nodes[n][1] + base.u[2 * n + 1])
                    })
                    .min_by(|a, b| a.1.total_cmp(&b.1));
                if let Some((i, y)) = lowest {
                    it.ys = y + f / sys.reference.penalty[i];
                    return (it, false);
                }
            }
        }
        let prev = prev.filter(|p| self.system.params.predictor && p.dt_s > 0.0);
        let Some(p) = prev else {
            return (it, false);
        };
        let r = (loads.dt / p.dt_s).min(2.0);
        for (ui, pi) in it.u.iter_mut().zip(&p.u) {
            *ui += r * (*ui - pi);
        }
        if let Control::Force(_) = loads.control {
            it.ys += r * (base.ys - p.ys);
        }
        (it, true)
    }

    /// Warm start of the multipliers from the last converged increment; under
    /// load control they are scaled by the change of the applied force, so
    /// that a large load change (Step 2 ramps from the Step-1 preload to p·A)
    /// does not start from multipliers that pull the surface open.
    fn warm_multipliers(&self, base: &State, loads: &Loads) -> Vec<(f64, f64)> {
        let scale = match loads.control {
            Control::Force(f) => {
                let s: f64 = base.contact.iter().map(|c| c.lambda).sum();
                if s > 0.0 && f > 0.0 {
                    f / s
                } else {
                    1.0
                }
            }
            Control::Position(_) => 1.0,
        };
        base.contact
            .iter()
            .map(|c| (c.lambda * scale, c.lambda_mount))
            .collect()
    }

    /// Solve one increment of `step` from the committed state `base` to step
    /// time `tau` (increment `dt`); Newton iterations, also of a failed
    /// attempt, are added to `newton_total`.
    #[allow(clippy::too_many_arguments)]
    pub fn increment(
        &self,
        base: &State,
        step_idx: usize,
        step: &Step,
        start: &StepStart,
        tau: f64,
        dt: f64,
        prev: Option<&Predictor>,
        newton_total: &mut usize,
        ws: &mut Workspace,
    ) -> Result<Increment, Attempt> {
        let sys = &self.system;
        let loads = self.loads(step, start, tau, dt);
        let (mut x, mut predicted) = self.predict(base, &loads, prev);
        let mut ev = Evaluation::new(sys.topology, x.u.len(), &base.history);
        let mut trial = ev.clone();
        let mut lambda = self.warm_multipliers(base, &loads);
        let mut counts = Counts::default();
        let mut max_solve_iterations = 0;
        let max_pen = loop {
            counts.augmentations += 1;
            let held = Held {
                loads: &loads,
                base,
                lambda: &lambda,
            };
            self.assemble_start(&mut x, &mut predicted, held, &mut ev, &mut ws.counts)?;
            let it = self
                .newton(&mut x, &mut ev, &mut trial, held, &mut counts, ws)
                .inspect_err(|_| *newton_total += counts.iterations)?;
            max_solve_iterations = max_solve_iterations.max(it);
            let (pen, new_lambda) = self.uzawa(&x, &lambda);
            if pen <= sys.params.gap_tol_mm {
                break pen;
            }
            if counts.augmentations >= sys.params.max_augmentations {
                *newton_total += counts.iterations;
                return Err(Attempt::Diverged {
                    residual: pen,
                    iterations: counts.iterations,
                });
            }
            lambda = new_lambda;
        };
        *newton_total += counts.iterations;
        let (state, record) = converged(
            sys,
            self.direction,
            base,
            Solution {
                u: x.u,
                ys: x.ys,
                loads,
                lambda: &lambda,
                fint: &ev.fint,
                history: ev.history,
            },
            step_idx,
            counts.iterations,
            counts.augmentations,
            max_pen,
        );
        Ok(Increment {
            state,
            record,
            max_solve_iterations,
        })
    }

    /// First assembly of a Newton solve. A predictor that inverts an element
    /// falls back to the committed state.
    fn assemble_start(
        &self,
        x: &mut Iterate,
        predicted: &mut bool,
        held: Held,
        ev: &mut Evaluation,
        counts: &mut SolveCounts,
    ) -> Result<(), Attempt> {
        let sys = &self.system;
        let (loads, base) = (held.loads, held.base);
        counts.assemblies += 1;
        let mut r = sys.assemble(&x.u, x.ys, held, ev);
        if r.is_err() && *predicted {
            counts.assemblies += 1;
            x.u.copy_from_slice(&base.u);
            if let Control::Force(_) = loads.control {
                x.ys = base.ys;
            }
            r = sys.assemble(&x.u, x.ys, held, ev);
        }
        *predicted = false;
        r.map_err(|(element, det_f)| Attempt::Inverted { element, det_f })?;
        Ok(())
    }

    /// Newton iterations at fixed multipliers until ‖R‖_∞ is below the
    /// tolerance; returns the number of iterations of this solve. `ev` holds
    /// the evaluation at the iterate on entry and on return.
    fn newton(
        &self,
        x: &mut Iterate,
        ev: &mut Evaluation,
        trial: &mut Evaluation,
        held: Held,
        counts: &mut Counts,
        ws: &mut Workspace,
    ) -> Result<usize, Attempt> {
        let sys = &self.system;
        let loads = held.loads;
        let mut rnorm = norm_inf(&ev.res);
        let mut it = 0;
        // After a backtracked step that barely reduced the residual, the
        // next step is taken in full (see `Params::stagnation`).
        let mut force_full = false;
        let stagnation = sys.params.stagnation;
        while rnorm > sys.tolerance(loads.load, &ev.fint) {
            if it >= sys.params.max_newton {
                return Err(Attempt::Diverged {
                    residual: rnorm,
                    iterations: counts.iterations,
                });
            }
            it += 1;
            counts.iterations += 1;
            let mut du = std::mem::take(&mut ws.du);
            for (d, r) in du.iter_mut().zip(&ev.res) {
                *d = -r;
            }
            let fallbacks = ws.lu.fallbacks();
            let solved = sys
                .topology
                .pattern
                .solve_with(&mut ws.lu, &ev.values, &mut du);
            ws.counts.factorizations += 1;
            ws.counts.pivoting_fallbacks += ws.lu.fallbacks() - fallbacks;
            ws.du = du;
            if solved.is_err() {
                return Err(Attempt::Singular {
                    iterations: counts.iterations,
                });
            }
            let r2_before = norm2(&ev.res);
            let alpha = self
                .line_search(
                    x,
                    &ws.du,
                    &mut ws.ut,
                    ev,
                    trial,
                    held,
                    &mut ws.counts,
                    force_full,
                )
                .map_err(|inverted| match inverted {
                    Some((element, det_f)) => Attempt::Inverted { element, det_f },
                    None => Attempt::Diverged {
                        residual: rnorm,
                        iterations: counts.iterations,
                    },
                })?;
            let rn = norm_inf(&ev.res);
            force_full = alpha < 1.0 && norm2(&ev.res) > (1.0 - stagnation) * r2_before;
            // Round-off floor: a correction below 1e-12 of the element size
            // with a residual near the tolerance is converged.
            if alpha == 1.0
                && norm_inf(&ws.du) < 1e-12 * sys.reference.force_scale
                && rn < 1e3 * sys.tolerance(loads.load, &ev.fint)
            {
                break;
            }
            if !rn.is_finite() {
                return Err(Attempt::Diverged {
                    residual: rn,
                    iterations: counts.iterations,
                });
            }
            rnorm = rn;
        }
        Ok(it)
    }

    /// Backtracking line search on ‖R‖₂ along the Newton correction `du`:
    /// the full step is taken unless it raises the residual by more than
    /// `full_step_growth`; otherwise α is halved until the residual
    /// decreases; if none does, the full Newton step (active-set changes may
    /// raise the residual transiently). With `force_full` (the previous
    /// step stagnated, [`super::Params::stagnation`]) the full step is taken
    /// whatever its residual, unless it inverts an element. On acceptance
    /// the iterate and `ev` are updated and α is returned; otherwise the
    /// last inverted element, if any.
    #[allow(clippy::too_many_arguments)]
    fn line_search(
        &self,
        x: &mut Iterate,
        du: &[f64],
        ut: &mut Vec<f64>,
        ev: &mut Evaluation,
        trial: &mut Evaluation,
        held: Held,
        counts: &mut SolveCounts,
        force_full: bool,
    ) -> Result<f64, Option<(usize, f64)>> {
        let sys = &self.system;
        let r2 = norm2(&ev.res);
        let mut alpha = 1.0;
        let mut last_inv = None;
        let n_ls = sys.params.line_search;
        for ls in 0..=n_ls + 1 {
            let fallback = ls == n_ls + 1;
            if fallback {
                alpha = 1.0;
                counts.line_search_fallbacks += 1;
            }
            ut.copy_from_slice(&x.u);
            for (d, e) in sys.topology.eq.iter().enumerate() {
                if let Some(q) = e {
                    ut[d] += alpha * du[*q];
                }
            }
            let yt = x.ys + alpha * du[sys.topology.eq_s];
            counts.assemblies += 1;
            match sys.assemble(ut, yt, held, trial) {
                Ok(()) => {
                    let r2t = norm2(&trial.res);
                    let growth = if ls == 0 {
                        sys.params.full_step_growth
                    } else {
                        1.0
                    };
                    if (r2t < r2 * growth || n_ls == 0 || fallback || force_full) && r2t.is_finite()
                    {
                        std::mem::swap(&mut x.u, ut);
                        x.ys = yt;
                        std::mem::swap(ev, trial);
                        return Ok(alpha);
                    }
                }
                Err(e) => last_inv = Some(e),
            }
            counts.rejected_trials += 1;
            if n_ls == 0 {
                break;
            }
            alpha *= 0.5;
        }
        Err(last_inv)
    }

    /// Uzawa update of the multipliers at the converged iterate: returns the
    /// largest KKT residual |Λ_new − Λ| / k (the penetration of a pressed
    /// node, the opening of a node that still carries multiplier force) and
    /// the updated multipliers Λ ← N (counter surface and mount face).
    fn uzawa(&self, x: &Iterate, lambda: &[(f64, f64)]) -> (f64, Vec<(f64, f64)>) {
        let sys = &self.system;
        let mut pen: f64 = 0.0;
        let mut new_lambda = lambda.to_vec();
        for (i, c) in sys.topology.candidates.iter().enumerate() {
            let k = sys.reference.penalty[i];
            let y = sys.reference.nodes[c.node][1] + x.u[2 * c.node + 1];
            let nforce = (lambda[i].0 - k * (y - x.ys)).max(0.0);
            pen = pen.max((nforce - lambda[i].0).abs() / k);
            new_lambda[i].0 = nforce;
            if let Some(ym) = sys.model.mount_y {
                let (m, _) = mount(y, ym, lambda[i].1, k);
                pen = pen.max((m - lambda[i].1).abs() / k);
                new_lambda[i].1 = m;
            }
        }
        (pen, new_lambda)
    }
}
