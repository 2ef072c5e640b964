//! The solver's kernels at one state, one call at a time, so that a caller
//! with a clock (`treadwear bench fe --profile`) can time each unit of work
//! that [`super::SolveCounts`] counts. The solver stage itself keeps no
//! clock.

use super::assembly::LuWorkspace;
use super::solver::Solver;
use super::state::State;
use super::steps::{Step, Vertical};
use super::system::{Control, Evaluation, Held, Loads, System};

/// Assembly and linear-solver kernels at a fixed state and increment.
pub struct Kernels<'s> {
    system: System<'s>,
    base: State,
    loads: Loads,
    lambda: Vec<(f64, f64)>,
    ev: Evaluation,
    static_lu: LuWorkspace,
    pivoting_lu: LuWorkspace,
    rhs: Vec<f64>,
}

impl<'a> Solver<'a> {
    /// The kernels at `state` for an increment `dt` at the end of `step`
    /// (its friction coefficient and vertical load).
    pub fn kernels(&self, state: &State, step: &Step, dt: f64) -> Kernels<'_> {
        let system = self.system(self.reference());
        let control = match step.vertical {
            Vertical::Force { n } | Vertical::ForceRamp { to_n: n } => Control::Force(n),
            Vertical::Lift { .. } => Control::Position(state.ys),
        };
        let loads = Loads {
            xs: state.xs,
            mu: step.mu_at(step.duration_s),
            control,
            load: match control {
                Control::Force(f) => f,
                Control::Position(_) => 1.0,
            },
            dt,
        };
        let ev = Evaluation::new(system.topology, state.u.len(), &state.history);
        let pattern = &system.topology.pattern;
        Kernels {
            static_lu: pattern.workspace(true),
            pivoting_lu: pattern.workspace(false),
            rhs: vec![0.0; pattern.n],
            lambda: state
                .contact
                .iter()
                .map(|c| (c.lambda, c.lambda_mount))
                .collect(),
            base: state.clone(),
            loads,
            ev,
            system,
        }
    }
}

impl Kernels<'_> {
    /// Number of equations.
    pub fn n_equations(&self) -> usize {
        self.system.topology.pattern.n
    }

    /// One assembly of residual and tangent (elements with their material
    /// updates, and contact) at the state's displacements; false if an
    /// element is inverted.
    pub fn assemble(&mut self) -> bool {
        let held = Held {
            loads: &self.loads,
            base: &self.base,
            lambda: &self.lambda,
        };
        self.system
            .assemble(&self.base.u, self.base.ys, held, &mut self.ev)
            .is_ok()
    }

    /// The contact part of an assembly alone.
    pub fn contact(&mut self) {
        let held = Held {
            loads: &self.loads,
            base: &self.base,
            lambda: &self.lambda,
        };
        self.system
            .assemble_contact(&self.base.u, self.base.ys, held, &mut self.ev);
    }

    /// One numeric factorisation and solve of the last assembled tangent
    /// (static pivots first, or the pivoting LU alone); false if singular.
    pub fn factor_solve(&mut self, pivoting: bool) -> bool {
        for (r, v) in self.rhs.iter_mut().zip(&self.ev.res) {
            *r = -v;
        }
        let ws = if pivoting {
            &mut self.pivoting_lu
        } else {
            &mut self.static_lu
        };
        self.system
            .topology
            .pattern
            .solve_with(ws, &self.ev.values, &mut self.rhs)
            .is_ok()
    }

    /// Largest difference between the static-pivot and the pivoting LU
    /// solutions of the last assembled system, relative to the largest
    /// entry of the solution.
    pub fn solver_agreement(&mut self) -> f64 {
        self.factor_solve(false);
        let a = self.rhs.clone();
        self.factor_solve(true);
        let scale = a.iter().fold(0.0f64, |m, v| m.max(v.abs())).max(1e-300);
        a.iter()
            .zip(&self.rhs)
            .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
            / scale
    }

    /// Entries of the static factor L below the diagonal and its
    /// multiply-adds per factorisation.
    pub fn static_factor_size(&self) -> Option<(usize, usize)> {
        self.system.topology.pattern.static_factor_size()
    }
}
