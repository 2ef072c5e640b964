//! The discrete equilibrium system of one increment on the current
//! reference configuration (Section 3.3.1):
//!
//!   R(u, y_s) = f_int(u) − f_contact(u, y_s) = 0,
//!
//! for the free nodal displacements and the counter surface's height y_s.
//! While the surface is under load control its equation is Σ N_i − F(t) = 0
//! (Table 4 Step 2 onwards); under displacement control it is
//! y_s − y_s(t) = 0. [`System::assemble`] evaluates the residual, the
//! internal force and the tangent on the fixed pattern of the [`Topology`].

use super::contact::{counter_surface, mount, NodeContactState, NodeResponse};
use super::element::Element;
use super::model::Model;
use super::params::Params;
use super::reference::Reference;
use super::state::State;
use super::topology::{Topology, NONE};
use crate::material::TimeStep;

/// Vertical control of the counter surface in one increment.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Control {
    /// Σ N_i = F (N per mm).
    Force(f64),
    /// y_s prescribed (mm).
    Position(f64),
}

/// The prescribed loads of one increment.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Loads {
    /// Counter-surface horizontal position x_s (mm).
    pub xs: f64,
    /// Friction coefficient μ.
    pub mu: f64,
    /// Vertical control.
    pub control: Control,
    /// Load of the residual tolerance (N per mm).
    pub load: f64,
    /// Increment size Δt (s).
    pub dt: f64,
}

/// What a Newton solve holds fixed: the increment's loads, the committed
/// state it starts from (material and contact history) and the
/// augmented-Lagrangian multipliers (counter surface, mount face) of the
/// current Uzawa iteration.
#[derive(Clone, Copy)]
pub(crate) struct Held<'a> {
    pub loads: &'a Loads,
    pub base: &'a State,
    pub lambda: &'a [(f64, f64)],
}

/// One evaluation of the system: tangent values on the pattern, residual of
/// the equations, internal force on every dof and the trial material history.
#[derive(Debug, Clone)]
pub(crate) struct Evaluation {
    pub values: Vec<f64>,
    pub res: Vec<f64>,
    pub fint: Vec<f64>,
    pub history: Vec<f64>,
    /// The material's per-increment constants and the Δt they are for.
    prepared: (f64, Vec<f64>),
}

impl Evaluation {
    /// Zeroed arrays for `topology`, the history starting from `history`.
    pub fn new(topology: &Topology, n_dofs: usize, history: &[f64]) -> Self {
        Evaluation {
            values: vec![0.0; topology.pattern.nnz()],
            res: vec![0.0; topology.pattern.n],
            fint: vec![0.0; n_dofs],
            history: history.to_vec(),
            prepared: (f64::NAN, Vec::new()),
        }
    }
}

/// Model, parameters, topology and reference configuration of one run.
pub(crate) struct System<'s> {
    pub model: &'s Model<'s>,
    pub params: &'s Params,
    pub topology: &'s Topology,
    pub reference: &'s Reference,
    /// Material history values per element.
    pub nh: usize,
}

impl<'s> System<'s> {
    pub fn new(
        model: &'s Model<'s>,
        params: &'s Params,
        topology: &'s Topology,
        reference: &'s Reference,
    ) -> Self {
        System {
            model,
            params,
            topology,
            reference,
            nh: model.material.history_len() * model.element.n_gauss(),
        }
    }

    /// Current position x = X + u of `node`.
    pub fn position(&self, u: &[f64], node: usize) -> [f64; 2] {
        let x0 = self.reference.nodes[node];
        [x0[0] + u[2 * node], x0[1] + u[2 * node + 1]]
    }

    /// Response of contact candidate `i`, now at `xy` (current configuration),
    /// to the counter surface at height `ys` and horizontal position `loads.xs`,
    /// from the committed state `base` with the current augmented-Lagrangian
    /// multiplier `lambda_n` (Eq. 44-46).
    pub fn contact_response(
        &self,
        i: usize,
        xy: [f64; 2],
        ys: f64,
        loads: &Loads,
        base: &State,
        lambda_n: f64,
    ) -> NodeResponse {
        counter_surface(
            xy[1],
            ys,
            xy[0] - loads.xs,
            &NodeContactState {
                lambda: lambda_n,
                ..base.contact[i]
            },
            self.reference.penalty[i],
            loads.mu,
            self.params.friction,
            loads.dt,
        )
    }

    /// Residual tolerance: relative to the larger of the applied load and the
    /// largest internal nodal force (which includes the support reactions).
    pub fn tolerance(&self, load: f64, fint: &[f64]) -> f64 {
        (self.params.tol_residual * load.abs().max(norm_inf(fint))).max(1e-10)
    }

    /// Assemble residual, internal force and tangent at (u, y_s) into `ev`,
    /// with the loads, history and multipliers of `held`; returns the first
    /// inverted element and its det F.
    pub fn assemble(
        &self,
        u: &[f64],
        ys: f64,
        held: Held,
        ev: &mut Evaluation,
    ) -> Result<(), (usize, f64)> {
        ev.values.iter_mut().for_each(|v| *v = 0.0);
        ev.res.iter_mut().for_each(|v| *v = 0.0);
        ev.fint.iter_mut().for_each(|v| *v = 0.0);
        self.assemble_elements(u, held.loads.dt, held.base, ev)?;
        self.assemble_contact(u, ys, held, ev);
        Ok(())
    }

    /// Internal forces and element tangents (total Lagrangian, F-bar).
    fn assemble_elements(
        &self,
        u: &[f64],
        dt: f64,
        base: &State,
        ev: &mut Evaluation,
    ) -> Result<(), (usize, f64)> {
        let nodes = &self.reference.nodes;
        let topo = self.topology;
        let mut x0 = [0.0; 8];
        let mut ue = [0.0; 8];
        let mut fe = [0.0; 8];
        let mut ke = [0.0; 64];
        let nh = self.nh;
        if ev.prepared.0 != dt {
            self.model.material.prepare(dt, &mut ev.prepared.1);
            ev.prepared.0 = dt;
        }
        let step = TimeStep {
            dt,
            prepared: &ev.prepared.1,
        };
        for (e, el) in topo.elements.iter().enumerate() {
            for a in 0..4 {
                x0[2 * a] = nodes[el[a]][0];
                x0[2 * a + 1] = nodes[el[a]][1];
                ue[2 * a] = u[2 * el[a]];
                ue[2 * a + 1] = u[2 * el[a] + 1];
            }
            self.model
                .element
                .compute(
                    &x0,
                    &ue,
                    self.model.material,
                    &step,
                    &base.history[e * nh..(e + 1) * nh],
                    &mut ev.history[e * nh..(e + 1) * nh],
                    &mut fe,
                    Some(&mut ke),
                )
                .map_err(|inv| (e, inv.det_f))?;
            for a in 0..4 {
                for d in 0..2 {
                    let dof = 2 * el[a] + d;
                    ev.fint[dof] += fe[2 * a + d];
                    if let Some(q) = topo.eq[dof] {
                        ev.res[q] += fe[2 * a + d];
                    }
                }
            }
            let pos = &topo.elem_pos[e];
            for i in 0..64 {
                if pos[i] != NONE {
                    ev.values[pos[i]] += ke[i];
                }
            }
        }
        Ok(())
    }

    /// Contact forces of the counter surface and the mount face, and the
    /// counter surface's equation (force or position control).
    pub(crate) fn assemble_contact(&self, u: &[f64], ys: f64, held: Held, ev: &mut Evaluation) {
        let Held {
            loads,
            base,
            lambda,
        } = held;
        let topo = self.topology;
        let s = topo.eq_s;
        let pss = topo.pattern.position(s, s);
        let values = &mut ev.values;
        let res = &mut ev.res;
        let mut fsum = 0.0;
        for (i, c) in topo.candidates.iter().enumerate() {
            let [x, y] = self.position(u, c.node);
            let r = self.contact_response(i, [x, y], ys, loads, base, lambda[i].0);
            fsum += r.n;
            if let Some(ex) = c.eqx {
                res[ex] -= r.t;
                values[c.pos[0]] -= r.dt_dx;
                if c.pos[1] != NONE {
                    values[c.pos[1]] -= r.dt_dn * r.dn_dy;
                }
                values[c.pos[2]] += r.dt_dn * r.dn_dy;
            }
            if let Some(ey) = c.eqy {
                res[ey] -= r.n;
                values[c.pos[3]] -= r.dn_dy;
                values[c.pos[4]] += r.dn_dy;
                if let Some(y_m) = self.model.mount_y {
                    let (m, dm) = mount(y, y_m, lambda[i].1, self.reference.penalty[i]);
                    res[ey] += m;
                    values[c.pos[3]] += dm;
                }
            }
            if let Control::Force(_) = loads.control {
                if c.pos[6] != NONE {
                    values[c.pos[6]] += r.dn_dy;
                }
                values[pss] -= r.dn_dy;
            }
        }
        match loads.control {
            Control::Force(f) => res[s] = fsum - f,
            Control::Position(y) => {
                res[s] = ys - y;
                values[pss] += 1.0;
            }
        }
    }
}

/// ‖v‖_∞, NaN if any entry is NaN.
pub(crate) fn norm_inf(v: &[f64]) -> f64 {
    v.iter().fold(
        0.0f64,
        |a, x| if x.is_nan() { f64::NAN } else { a.max(x.abs()) },
    )
}

/// ‖v‖₂.
pub(crate) fn norm2(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}
