//! The caller's hook into a run: an [`Observer`] sees every converged
//! increment as it is committed and tells the driver how to go on.

use super::state::{IncrementRecord, State};

/// What the driver does after a converged increment.
#[derive(Debug, Clone, PartialEq)]
pub enum Action {
    /// Go on with the next increment.
    Continue,
    /// Move the reference coordinates X of the nodes by the given
    /// displacement (one `[ΔX, ΔY]` per node, mm) before the next increment
    /// (the adaptive meshing of the wear stage, Eq. 57-58).
    ///
    /// The displacements u are kept, so the current configuration x = X + u
    /// moves with the reference. The Gauss-point history (Maxwell internal
    /// variables) is kept as it is, attached to its element; the contact
    /// history is carried over by [`super::Topology::carry_contact_over`]
    /// (multipliers and elastic slip kept, the slip origin moved with the
    /// node, so the move itself is no slip). Tributary lengths, penalties
    /// and the force scale are recomputed on the moved reference
    /// ([`super::Reference::moved`]); the topology, its pattern and its
    /// symbolic factorisation are reused.
    MoveReference(Vec<[f64; 2]>),
    /// End the run here; it can be resumed from the returned state and cursor.
    Stop,
}

/// Sees every converged increment of a run.
pub trait Observer {
    /// Called after every converged increment, with its record and the
    /// committed state.
    fn on_converged(&mut self, record: &IncrementRecord, state: &State) -> Action;
}

/// Any closure `FnMut(&IncrementRecord, &State) -> Action` is an observer.
impl<F: FnMut(&IncrementRecord, &State) -> Action> Observer for F {
    fn on_converged(&mut self, record: &IncrementRecord, state: &State) -> Action {
        self(record, state)
    }
}
