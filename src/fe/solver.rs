//! The quasi-static solver of one model (Section 3.3.1, Table 4): the model,
//! its parameters, a shared [`Topology`] and the current [`Reference`]
//! configuration. [`Solver::drive`] (in [`super::driver`]) runs the steps
//! with an [`super::Observer`]; [`Solver::run`] is the convenience entry
//! point that collects every increment's contact record (and frames when
//! [`Params::keep_frames`] is set) into a [`Simulation`].
//!
//! Time enters only through the material's Δt (viscoelastic rate
//! dependence, Eq. 13) and the friction law.

use super::contact::NodeContactState;
use super::driver::{RunStatus, StepSummary};
use super::element::Element;
use super::error::FeError;
use super::model::Model;
use super::observer::{Action, Observer};
use super::params::Params;
use super::reference::Reference;
use super::state::{ContactHistory, Frame, IncrementRecord, State};
use super::stepper::SolveCounts;
use super::steps::Step;
use super::system::System;
use super::topology::Topology;
use std::sync::Arc;

/// Result of a simulation: everything up to the last converged increment.
#[derive(Debug, Clone)]
pub struct Simulation {
    /// Per-step summaries (the failed step last, `completed = false`).
    pub steps: Vec<StepSummary>,
    /// Contact output per increment.
    pub history: ContactHistory,
    /// Frames (if kept).
    pub frames: Vec<Frame>,
    /// Last converged state.
    pub state: State,
    /// Why the run stopped early, if it did.
    pub failure: Option<FeError>,
    /// Bottom centre node used for `compression_mm`.
    pub centre_node: usize,
    /// Direction d = ±1 of the counter surface's motion along x
    /// ([`Model::sliding_direction`]).
    pub sliding_direction: f64,
    /// The solver's work in this run.
    pub counts: SolveCounts,
}

impl Simulation {
    /// Completed or failed.
    pub fn status(&self) -> RunStatus {
        match self.failure {
            Some(_) => RunStatus::Failed,
            None => RunStatus::Completed,
        }
    }
}

/// The solver for one model: a topology (pattern and symbolic factorisation,
/// shareable by several solvers of one mesh topology) and a reference configuration.
pub struct Solver<'a> {
    model: &'a Model<'a>,
    params: Params,
    topology: Arc<Topology>,
    reference: Reference,
    /// d = ±1: the counter surface moves in d·x ([`Model::sliding_direction`]).
    direction: f64,
}

impl<'a> Solver<'a> {
    /// Set up equation numbers, the sparsity pattern and the symbolic LU, and
    /// the reference configuration at the mesh's node coordinates.
    pub fn new(model: &'a Model<'a>, params: Params) -> Result<Self, FeError> {
        faer::set_global_parallelism(faer::Par::Seq);
        if model.candidates.is_empty() {
            return Err(FeError::NoContactSet { set: "free".into() });
        }
        let topology = Topology::new(
            &model.mesh.elements,
            model.mesh.nodes.len(),
            &model.supports,
            &model.candidates,
        );
        Self::build(model, params, topology.map(Arc::new))
    }

    /// A solver on an existing topology (which must be the model's: same
    /// connectivity, supports and candidates), with the reference at the
    /// mesh's node coordinates: a re-meshed block with the same connectivity
    /// reuses the pattern and the symbolic factorisation.
    pub fn with_topology(
        model: &'a Model<'a>,
        params: Params,
        topology: Arc<Topology>,
    ) -> Result<Self, FeError> {
        faer::set_global_parallelism(faer::Par::Seq);
        let mesh = model.mesh;
        if !topology.matches(
            &mesh.elements,
            mesh.nodes.len(),
            &model.supports,
            &model.candidates,
        ) {
            return Err(FeError::Invalid {
                name: "topology".into(),
                value: format!(
                    "{} nodes, {} elements, {} candidates",
                    topology.n_nodes,
                    topology.elements.len(),
                    topology.candidates.len()
                ),
                reason: format!(
                    "is not the model's ({} nodes, {} elements, {} candidates, or other connectivity, supports or candidates)",
                    mesh.nodes.len(),
                    mesh.elements.len(),
                    model.candidates.len()
                ),
            });
        }
        Self::build(model, params, Ok(topology))
    }

    fn build(
        model: &'a Model<'a>,
        params: Params,
        topology: Result<Arc<Topology>, FeError>,
    ) -> Result<Self, FeError> {
        let direction = model.sliding_direction()?;
        if params.penalty_mpa_per_mm.is_nan() || params.penalty_mpa_per_mm <= 0.0 {
            return Err(FeError::Invalid {
                name: "penalty_mpa_per_mm".into(),
                value: params.penalty_mpa_per_mm.to_string(),
                reason: "must be > 0".into(),
            });
        }
        let topology = topology?;
        let reference = Reference::new(
            &topology,
            model.mesh.nodes.clone(),
            params.penalty_mpa_per_mm,
        )?;
        Ok(Solver {
            model,
            params,
            topology,
            reference,
            direction,
        })
    }

    /// Number of equations.
    pub fn n_equations(&self) -> usize {
        self.topology.n_equations()
    }

    /// d = ±1: the counter surface moves in d·x, from the mesh's `leading`
    /// towards its `trailing` side ([`Model::sliding_direction`]).
    pub fn sliding_direction(&self) -> f64 {
        self.direction
    }

    /// The parameters.
    pub fn params(&self) -> &Params {
        &self.params
    }

    /// The topology (share it with [`Solver::with_topology`]).
    pub fn topology(&self) -> &Arc<Topology> {
        &self.topology
    }

    /// The reference configuration a run starts from.
    pub fn reference(&self) -> &Reference {
        &self.reference
    }

    /// Replace the reference configuration (between runs, e.g. with the
    /// [`super::RunOutcome::reference`] of a run whose observer moved it).
    pub fn set_reference(&mut self, reference: Reference) -> Result<(), FeError> {
        if reference.nodes.len() != self.topology.n_nodes {
            return Err(FeError::Invalid {
                name: "reference nodes".into(),
                value: reference.nodes.len().to_string(),
                reason: format!("the topology has {} nodes", self.topology.n_nodes),
            });
        }
        self.reference = reference;
        Ok(())
    }

    pub(crate) fn system<'s>(&'s self, reference: &'s Reference) -> System<'s> {
        System::new(self.model, &self.params, &self.topology, reference)
    }

    /// Index of the bottom centre node among the contact candidates.
    pub(crate) fn centre_candidate(&self) -> Option<usize> {
        let centre = self.centre_node();
        self.topology
            .candidates
            .iter()
            .position(|c| c.node == centre)
    }

    /// Initial state: undeformed, relaxed, counter surface touching the
    /// lowest candidate.
    pub fn initial_state(&self) -> State {
        let nodes = &self.reference.nodes;
        let material = self.model.material;
        let nh = material.history_len() * self.model.element.n_gauss();
        let mut history = vec![0.0; nh * self.topology.elements.len()];
        let hl = material.history_len();
        if hl > 0 {
            for h in history.chunks_mut(hl) {
                material.init_history(h);
            }
        }
        let cands = &self.topology.candidates;
        let ys = cands
            .iter()
            .map(|c| nodes[c.node][1])
            .fold(f64::INFINITY, f64::min);
        State {
            time_s: 0.0,
            u: vec![0.0; 2 * nodes.len()],
            ys,
            xs: 0.0,
            history,
            contact: cands
                .iter()
                .map(|c| NodeContactState {
                    s: nodes[c.node][0],
                    ..Default::default()
                })
                .collect(),
        }
    }

    /// Bottom node nearest to the centre of the bottom face (or of the
    /// candidates), in the reference configuration.
    pub fn centre_node(&self) -> usize {
        let nodes = &self.reference.nodes;
        let set: Vec<usize> = match self.model.mesh.node_set("bottom") {
            Some(b) if !b.is_empty() => b.to_vec(),
            _ => self.topology.candidates.iter().map(|c| c.node).collect(),
        };
        let xmin = set
            .iter()
            .map(|&n| nodes[n][0])
            .fold(f64::INFINITY, f64::min);
        let xmax = set
            .iter()
            .map(|&n| nodes[n][0])
            .fold(f64::NEG_INFINITY, f64::max);
        let xc = 0.5 * (xmin + xmax);
        *set.iter()
            .min_by(|&&a, &&b| {
                (nodes[a][0] - xc)
                    .abs()
                    .partial_cmp(&(nodes[b][0] - xc).abs())
                    .unwrap()
            })
            .unwrap()
    }

    /// Run the steps from `state`, keeping every increment's contact record
    /// (and a frame per increment with [`Params::keep_frames`]); progress is
    /// reported through `progress` (step name, time) after every converged
    /// increment.
    pub fn run(
        &self,
        steps: &[Step],
        state: State,
        progress: &mut dyn FnMut(&str, f64),
    ) -> Simulation {
        let mut collector = Collector {
            history: ContactHistory {
                step_names: steps.iter().map(|s| s.name.clone()).collect(),
                increments: Vec::new(),
            },
            frames: Vec::new(),
            keep_frames: self.params.keep_frames,
            n_nodes: self.topology.n_nodes,
            progress,
        };
        if self.params.keep_frames {
            collector.frames.push(Frame {
                time_s: state.time_s,
                step: 0,
                u: state.u.clone(),
                pressure: vec![0.0; self.topology.n_nodes],
                surface: [state.xs, state.ys],
            });
        }
        let out = self.drive(steps, state, None, &mut collector);
        Simulation {
            steps: out.steps,
            history: collector.history,
            frames: collector.frames,
            state: out.state,
            failure: out.failure,
            centre_node: self.centre_node(),
            sliding_direction: self.direction,
            counts: out.counts,
        }
    }
}

/// The observer of [`Solver::run`]: keeps every record and, if asked, a frame per increment.
struct Collector<'p> {
    history: ContactHistory,
    frames: Vec<Frame>,
    keep_frames: bool,
    n_nodes: usize,
    progress: &'p mut dyn FnMut(&str, f64),
}

impl Observer for Collector<'_> {
    fn on_converged(&mut self, record: &IncrementRecord, state: &State) -> Action {
        if self.keep_frames {
            let mut pressure = vec![0.0; self.n_nodes];
            for n in &record.nodes {
                pressure[n.node] = n.pressure_mpa;
            }
            self.frames.push(Frame {
                time_s: state.time_s,
                step: record.step,
                u: state.u.clone(),
                pressure,
                surface: [state.xs, state.ys],
            });
        }
        self.history.increments.push(record.clone());
        (self.progress)(&self.history.step_names[record.step], state.time_s);
        Action::Continue
    }
}
