//! Solver state (committed per increment, rolled back on a cut-back) and the
//! per-increment records the wear stage integrates (Eq. 47-49,
//! [`crate::wear::FrictionalEnergy`]).

use super::contact::NodeContactState;
use serde::Serialize;

/// Converged state at the end of an increment.
#[derive(Debug, Clone, PartialEq)]
pub struct State {
    /// Total time (s).
    pub time_s: f64,
    /// Nodal displacements (u_x, u_y per node, mm).
    pub u: Vec<f64>,
    /// Counter-surface height (mm).
    pub ys: f64,
    /// Counter-surface horizontal position (mm; moves in d·x, from the
    /// mesh's `leading` towards its `trailing` side, d = ±1).
    pub xs: f64,
    /// Material history, `n_gauss * history_len` values per element.
    pub history: Vec<f64>,
    /// Contact history per contact candidate node.
    pub contact: Vec<NodeContactState>,
}

/// One contact candidate node at the end of an increment.
///
/// Forces are per mm of block width (2D), areas are lengths (mm² per mm of
/// width). `area_ref_mm` is the node's fixed reference tributary length A0
/// (Eq. 50): half of every boundary edge to an adjacent contact candidate,
/// in reference coordinates, the same in every increment. `area_cur_mm` is
/// the contact area in the current configuration: the half lengths of the
/// node's boundary edges that are in contact (both end nodes carrying
/// normal force; all of its candidate edges if none is).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ContactNodeRecord {
    /// Node id (0-based).
    pub node: usize,
    /// Current position (mm).
    pub x_mm: f64,
    /// Current position (mm).
    pub y_mm: f64,
    /// Fixed reference tributary length A0 (Eq. 50; mm² per mm width = mm).
    pub area_ref_mm: f64,
    /// Contact area in the current configuration (edges in contact, mm);
    /// pressure and traction are per this area.
    pub area_cur_mm: f64,
    /// Normal nodal force N (N per mm width), ≥ 0.
    pub normal_force_n: f64,
    /// Contact pressure N / A_cur (MPa).
    pub pressure_mpa: f64,
    /// Tangential nodal force F_T on the block (x, N per mm width).
    pub tangential_force_n: f64,
    /// Tangential traction F_T / A_cur (MPa).
    pub traction_mpa: f64,
    /// Slip increment Δg_T = Δ(x − x_s) over this increment (Eq. 48, mm).
    pub slip_increment_mm: f64,
    /// Gap to the counter surface (mm, positive open).
    pub gap_mm: f64,
    /// Normal force of the mount face (N per mm width, downward on the block).
    pub mount_force_n: f64,
}

/// One converged increment.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct IncrementRecord {
    /// Step index (0-based into the step list).
    pub step: usize,
    /// Time at the end of the increment (s).
    pub time_s: f64,
    /// Increment size (s).
    pub dt_s: f64,
    /// Counter-surface horizontal position (mm; moves in d·x).
    pub xs_mm: f64,
    /// Counter-surface height (mm).
    pub ys_mm: f64,
    /// Friction coefficient in this increment.
    pub mu: f64,
    /// Total normal force F_N = Σ N_i (N per mm).
    pub normal_force_n: f64,
    /// Friction force F_T = d·Σ T_i (N per mm): the x-forces T_i on the
    /// block projected on the counter surface's direction of motion d·x
    /// (d = ±1, [`crate::fe::Model::sliding_direction`]). In sliding it is
    /// positive: the surface drags the block along and the block's friction
    /// opposes the surface's motion. The x-component on the block is d·F_T.
    pub tangential_force_n: f64,
    /// Effective friction coefficient F_T / F_N.
    pub effective_mu: f64,
    /// Reaction forces at the fixed (top) dofs, sum (x, y), N per mm.
    pub reaction_n: [f64; 2],
    /// Total mount-face force (N per mm).
    pub mount_force_n: f64,
    /// Newton iterations (over all augmentations).
    pub newton_iterations: usize,
    /// Augmented-Lagrangian (Uzawa) solves.
    pub augmentations: usize,
    /// Largest penetration after the last augmentation (mm).
    pub max_penetration_mm: f64,
    /// All contact candidate nodes.
    pub nodes: Vec<ContactNodeRecord>,
}

/// The contact output of a simulation: every converged increment in order.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct ContactHistory {
    /// Step names, indexed by [`IncrementRecord::step`].
    pub step_names: Vec<String>,
    /// Increments in time order.
    pub increments: Vec<IncrementRecord>,
}

/// A frame for visualisation.
#[derive(Debug, Clone, PartialEq)]
pub struct Frame {
    /// Time (s).
    pub time_s: f64,
    /// Step index.
    pub step: usize,
    /// Nodal displacements (u_x, u_y per node).
    pub u: Vec<f64>,
    /// Nodal contact pressure (MPa; 0 off the contact set).
    pub pressure: Vec<f64>,
    /// Counter-surface position (x_s, y_s).
    pub surface: [f64; 2],
}
