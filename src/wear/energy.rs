//! Frictional energy of the contact nodes, accumulated while the FE run
//! goes (Hartung et al. 2021, Eq. 47), by the trapezoidal rule:
//!
//!   D_i(t_{n+1}) = D_i(t_n) + ½ (|F_T,i(t_n)| + |F_T,i(t_{n+1})|) |Δg_T,i(t_{n+1})|
//!
//! with F_T,i the tangential nodal force and Δg_T,i the slip increment of
//! node i over the increment (Eq. 48). Only running sums are kept: one
//! energy and one previous force per contact node, whatever the number of
//! increments.

use crate::fe::{Action, IncrementRecord, Observer, State};

/// Which increments are integrated.
type Selection = Box<dyn Fn(&IncrementRecord) -> bool>;

/// Streaming accumulator of the nodal frictional energy D_i (Eq. 47).
pub struct FrictionalEnergy {
    select: Selection,
    /// Node id of every contact node, in record order.
    nodes: Vec<usize>,
    /// D_i (N·mm per mm width).
    energy: Vec<f64>,
    /// F_T,i of the last increment seen (N per mm width).
    previous_force: Vec<f64>,
    /// Increments integrated.
    increments: usize,
}

impl FrictionalEnergy {
    /// Integrate every increment.
    pub fn new() -> Self {
        Self::filtered(Box::new(|_| true))
    }

    /// Integrate the increments of the given steps (indices into the step list).
    pub fn for_steps(steps: &[usize]) -> Self {
        let steps = steps.to_vec();
        Self::filtered(Box::new(move |r| steps.contains(&r.step)))
    }

    /// Integrate the increments for which `select` holds. An increment not
    /// selected still provides F_T(t_n) of the next one.
    pub fn filtered(select: Selection) -> Self {
        FrictionalEnergy {
            select,
            nodes: Vec::new(),
            energy: Vec::new(),
            previous_force: Vec::new(),
            increments: 0,
        }
    }

    /// Add one converged increment (the forces before the first increment are zero).
    pub fn add(&mut self, record: &IncrementRecord) {
        if self.nodes.is_empty() {
            self.nodes = record.nodes.iter().map(|n| n.node).collect();
            self.energy = vec![0.0; self.nodes.len()];
            self.previous_force = vec![0.0; self.nodes.len()];
        }
        debug_assert_eq!(record.nodes.len(), self.nodes.len());
        let take = (self.select)(record);
        self.increments += take as usize;
        for (k, n) in record.nodes.iter().enumerate() {
            if take {
                self.energy[k] += 0.5
                    * (self.previous_force[k].abs() + n.tangential_force_n.abs())
                    * n.slip_increment_mm.abs();
            }
            self.previous_force[k] = n.tangential_force_n;
        }
    }

    /// (node id, D_i) per contact node, N·mm per mm width.
    pub fn per_node(&self) -> Vec<(usize, f64)> {
        self.nodes
            .iter()
            .copied()
            .zip(self.energy.iter().copied())
            .collect()
    }

    /// Σ_i D_i (N·mm per mm width).
    pub fn total(&self) -> f64 {
        self.energy.iter().sum()
    }

    /// Number of increments integrated.
    pub fn increments(&self) -> usize {
        self.increments
    }
}

impl Default for FrictionalEnergy {
    fn default() -> Self {
        FrictionalEnergy::new()
    }
}

impl Observer for FrictionalEnergy {
    fn on_converged(&mut self, record: &IncrementRecord, _state: &State) -> Action {
        self.add(record);
        Action::Continue
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fe::ContactNodeRecord;

    fn record(step: usize, forces_and_slips: &[(f64, f64)]) -> IncrementRecord {
        IncrementRecord {
            step,
            time_s: 0.0,
            dt_s: 0.0,
            xs_mm: 0.0,
            ys_mm: 0.0,
            mu: 0.0,
            normal_force_n: 0.0,
            tangential_force_n: 0.0,
            effective_mu: 0.0,
            reaction_n: [0.0; 2],
            mount_force_n: 0.0,
            newton_iterations: 0,
            augmentations: 0,
            max_penetration_mm: 0.0,
            nodes: forces_and_slips
                .iter()
                .enumerate()
                .map(|(i, &(f, dg))| ContactNodeRecord {
                    node: 10 + i,
                    x_mm: 0.0,
                    y_mm: 0.0,
                    area_ref_mm: 0.0,
                    area_cur_mm: 0.0,
                    normal_force_n: 0.0,
                    pressure_mpa: 0.0,
                    tangential_force_n: f,
                    traction_mpa: 0.0,
                    slip_increment_mm: dg,
                    gap_mm: 0.0,
                    mount_force_n: 0.0,
                })
                .collect(),
        }
    }

    /// Eq. 47 by hand, two nodes over three increments (forces in N/mm,
    /// slips in mm; signs must not matter):
    /// node 10: F_T = 2, −4, 4 with |Δg_T| = 0.5, 0.25, 0.1:
    ///   D = ½(0+2)·0.5 + ½(2+4)·0.25 + ½(4+4)·0.1 = 0.5 + 0.75 + 0.4 = 1.65;
    /// node 11: F_T = 1, 1, 0 with Δg_T = −1, 0, 2:
    ///   D = ½(0+1)·1 + 0 + ½(1+0)·2 = 1.5.
    /// With only step 1 selected (the last two increments), the first still
    /// gives F_T(t_n): node 10 0.75 + 0.4 = 1.15, node 11 0 + 1 = 1.
    #[test]
    fn trapezoidal_rule_of_eq_47_by_hand() {
        let records = [
            record(0, &[(2.0, 0.5), (1.0, -1.0)]),
            record(1, &[(-4.0, -0.25), (1.0, 0.0)]),
            record(1, &[(4.0, 0.1), (0.0, 2.0)]),
        ];
        let mut all = FrictionalEnergy::new();
        let mut step1 = FrictionalEnergy::for_steps(&[1]);
        for r in &records {
            all.add(r);
            step1.add(r);
        }
        let close = |a: f64, b: f64| (a - b).abs() < 1e-12;
        let d = all.per_node();
        assert_eq!((d[0].0, d[1].0), (10, 11));
        assert!(close(d[0].1, 1.65) && close(d[1].1, 1.5), "{d:?}");
        assert!(close(all.total(), 3.15));
        assert_eq!(all.increments(), 3);
        let d = step1.per_node();
        assert!(close(d[0].1, 1.15) && close(d[1].1, 1.0), "{d:?}");
        assert_eq!(step1.increments(), 2);
    }
}
