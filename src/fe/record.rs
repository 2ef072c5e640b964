//! Contact post-processing of a converged increment: the committed contact
//! state of every candidate and the increment's [`IncrementRecord`] (nodal
//! forces, fixed tributary lengths A0 (Eq. 50) and contact areas, pressures, tractions, slip
//! increments Δg_T of Eq. 48, totals F_N and F_T), the input of the wear
//! stage's frictional energy (Eq. 47).

use super::contact::{mount, NodeContactState, NodeResponse};
use super::state::{ContactNodeRecord, IncrementRecord, State};
use super::system::{Loads, System};

/// The converged solution of an increment, before it is committed.
pub(crate) struct Solution<'a> {
    /// Displacements (mm).
    pub u: Vec<f64>,
    /// Counter-surface height (mm).
    pub ys: f64,
    /// The increment's loads.
    pub loads: Loads,
    /// Final multipliers (counter surface, mount face).
    pub lambda: &'a [(f64, f64)],
    /// Internal force on every dof (N per mm).
    pub fint: &'a [f64],
    /// Material history at the solution.
    pub history: Vec<f64>,
}

/// One candidate's response at the solution.
struct NodeForces {
    response: NodeResponse,
    mount: f64,
    xy: [f64; 2],
}

/// Commit the solution: the new state and the increment's record.
#[allow(clippy::too_many_arguments)]
pub(crate) fn converged(
    sys: &System,
    direction: f64,
    base: &State,
    sol: Solution,
    step: usize,
    newton_iterations: usize,
    augmentations: usize,
    max_penetration_mm: f64,
) -> (State, IncrementRecord) {
    let cands = &sys.topology.candidates;
    let mut contact = base.contact.clone();
    let mut forces = Vec::with_capacity(cands.len());
    for (i, c) in cands.iter().enumerate() {
        let [x, y] = sys.position(&sol.u, c.node);
        let r = sys.contact_response(i, [x, y], sol.ys, &sol.loads, base, sol.lambda[i].0);
        let k = sys.reference.penalty[i];
        let m = sys
            .model
            .mount_y
            .map(|ym| mount(y, ym, sol.lambda[i].1, k).0)
            .unwrap_or(0.0);
        contact[i] = NodeContactState {
            lambda: r.n,
            lambda_mount: m,
            g_el: if r.n > 0.0 { r.g_el } else { 0.0 },
            s: x - sol.loads.xs,
        };
        forces.push(NodeForces {
            response: r,
            mount: m,
            xy: [x, y],
        });
    }
    let nodes = node_records(sys, &forces);
    let (mut ft, mut fn_, mut fm) = (0.0, 0.0, 0.0);
    for f in &forces {
        // F_T: friction on the block along the surface's motion (d·x).
        ft += direction * f.response.t;
        fn_ += f.response.n;
        fm += f.mount;
    }
    let mut reaction = [0.0; 2];
    for &(nd, d) in &sys.topology.supports {
        reaction[d] += sol.fint[2 * nd + d];
    }
    let loads = sol.loads;
    let state = State {
        time_s: base.time_s + loads.dt,
        u: sol.u,
        ys: sol.ys,
        xs: loads.xs,
        history: sol.history,
        contact,
    };
    let record = IncrementRecord {
        step,
        time_s: state.time_s,
        dt_s: loads.dt,
        xs_mm: loads.xs,
        ys_mm: sol.ys,
        mu: loads.mu,
        normal_force_n: fn_,
        tangential_force_n: ft,
        effective_mu: if fn_ > 0.0 { ft / fn_ } else { 0.0 },
        reaction_n: reaction,
        mount_force_n: fm,
        newton_iterations,
        augmentations,
        max_penetration_mm,
        nodes,
    };
    (state, record)
}

/// Per-candidate records. `area_ref_mm` is the node's fixed reference
/// tributary length A0_i of Eq. 50 ([`super::Reference::a0_mm`]: half of
/// every boundary edge to an adjacent candidate, reference coordinates,
/// independent of the contact state). `area_cur_mm` is the contact area of
/// the current configuration: the half lengths of the node's boundary edges
/// whose both end nodes carry normal force, or of all its candidate edges
/// if none does; pressure N/A_cur, traction T/A_cur.
fn node_records(sys: &System, forces: &[NodeForces]) -> Vec<ContactNodeRecord> {
    let cands = &sys.topology.candidates;
    let half_length =
        |p: [f64; 2], q: [f64; 2]| 0.5 * ((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2)).sqrt();
    let active = |i: usize| forces[i].response.n > 0.0;
    cands
        .iter()
        .enumerate()
        .map(|(i, c)| {
            let f = &forces[i];
            let mut acur = 0.0;
            let touching = c.neighbours.iter().any(|&j| active(i) && active(j));
            for &j in &c.neighbours {
                if !touching || (active(i) && active(j)) {
                    acur += half_length(f.xy, forces[j].xy);
                }
            }
            let r = f.response;
            let press = if acur > 0.0 { r.n / acur } else { 0.0 };
            ContactNodeRecord {
                node: c.node,
                x_mm: f.xy[0],
                y_mm: f.xy[1],
                area_ref_mm: sys.reference.a0_mm[i],
                area_cur_mm: acur,
                normal_force_n: r.n,
                pressure_mpa: press,
                tangential_force_n: r.t,
                traction_mpa: if acur > 0.0 { r.t / acur } else { 0.0 },
                slip_increment_mm: r.dg,
                gap_mm: r.gap,
                mount_force_n: f.mount,
            }
        })
        .collect()
}
