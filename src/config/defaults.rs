//! The paper's values used when an input leaves a key out, written once
//! (Hartung et al. 2021; collected in `parameters.toml` of the paper folder).

use super::campaign::{Block, Rig};
use crate::fe::TestProgram;

/// The paper's block (Sections 2.1, 2.5.2, 3.2, 3.3): 30 x 20 x 11.245 mm,
/// density 1.12e-3 g/mm³.
pub const BLOCK: Block = Block {
    length_mm: 30.0,
    width_mm: 20.0,
    height_mm: 11.245,
    density_g_per_mm3: 1.12e-3,
};

/// The paper's rig (Sections 2.1-2.2, Table 4): 200 mm of grit-60 sand paper
/// per run, a ramp at a = 5 g = 49 050 mm/s², μ = 0.35 on the aluminium
/// run-up sheet of 100 mm.
pub const RIG: Rig = Rig {
    abrasive_track_mm: 200.0,
    acceleration_mm_s2: 49050.0,
    mu_aluminium: 0.35,
    aluminium_track_mm: 100.0,
};

/// Step 1 (contact) of Table 4 as a force-controlled approach: the counter
/// surface, starting in touch with the block's lowest node, is pressed on
/// with a force that ramps from 0 to this fraction of the target p·A, so
/// that it is in contact without loading the block. Table 4 writes the step
/// as a lift u_v = 1 mm "to ensure contact"; as a displacement from touch
/// that lift overloaded the block to 3.6-11.6 x p·A before Step 2 unloaded
/// it, and the viscoelastic memory of the overload stayed in the loading
/// (see `fe::steps`). 2 %: a small fraction that puts the lowest nodes in
/// contact and leaves Step 2 to apply the load.
pub const CONTACT_PRELOAD: f64 = 0.02;
/// Table 4: time step of the contact step (s).
pub const CONTACT_DT_S: f64 = 1.0e-2;
/// Table 4: duration of the loading step (s).
pub const LOADING_DT_S: f64 = 1.0;
/// Sliding distance (mm) over which μ changes from aluminium to sand paper
/// at the start of Step 5: 0.5 % of the abrasive track. Instantaneous in
/// Table 4; a jump would be a finite load step that no cut-back resolves
/// (see `fe::steps`), and the steady state is unaffected.
pub const MU_TRANSITION_MM: f64 = 1.0;

/// The five steps of Table 4 at (p, v) on `rig` with the sand-paper friction
/// `mu_sp`, with the paper's step settings above; `area_mm` (the loaded
/// length) is 0 until the model is built.
pub fn program(rig: &Rig, pressure_mpa: f64, velocity_mm_s: f64, mu_sp: f64) -> TestProgram {
    TestProgram {
        pressure_mpa,
        velocity_mm_s,
        area_mm: 0.0,
        contact_preload: CONTACT_PRELOAD,
        contact_dt_s: CONTACT_DT_S,
        loading_dt_s: LOADING_DT_S,
        acceleration_mm_s2: rig.acceleration_mm_s2,
        mu_alu: rig.mu_aluminium,
        mu_sp,
        aluminium_track_mm: rig.aluminium_track_mm,
        abrasive_track_mm: rig.abrasive_track_mm,
        mu_transition_mm: MU_TRANSITION_MM,
    }
}
