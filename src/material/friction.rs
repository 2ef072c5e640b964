//! The quasi-steady friction characteristic μ_sp(p, v) of the rubber on the
//! counter surface (Section 2.2, Fig. 6): measured at a grid of pressures
//! and velocities, interpolated bilinearly in p and ln v.

/// μ_sp over a measured (p, v) grid.
///
/// Between the grid lines
///   μ(p, v) = (1-t_p)(1-t_v) μ00 + t_p (1-t_v) μ10 + (1-t_p) t_v μ01 + t_p t_v μ11,
///   t_p = (p - p0) / (p1 - p0),   t_v = (ln v - ln v0) / (ln v1 - ln v0),
/// where p0 ≤ p ≤ p1 and v0 ≤ v ≤ v1 are the neighbouring measured values
/// (the velocity axis is logarithmic, as the grid spans 10 to 3000 mm/s).
/// (p, v) outside the grid is clamped to its edge, with a note.
#[derive(Debug, Clone, PartialEq)]
pub struct FrictionMap {
    /// Measured conditions (p MPa, v mm/s, μ).
    points: Vec<[f64; 3]>,
    /// Sorted distinct pressures.
    ps: Vec<f64>,
    /// Sorted distinct velocities.
    vs: Vec<f64>,
    /// Where the points come from (names the file in notes).
    source: String,
}

/// Result of [`FrictionMap::mu_sp`]: the value and a note when (p, v) lies
/// outside the measured grid and was clamped to it.
#[derive(Debug, Clone, PartialEq)]
pub struct Interpolated {
    /// μ_sp.
    pub mu: f64,
    /// Clamping note, if any.
    pub note: Option<String>,
}

/// The grid does not hold what an interpolation needs.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FrictionError {
    /// No measured condition at all.
    #[error("no measured (p, v, μ) condition in {origin}")]
    Empty { origin: String },
    /// A corner of the grid cell around (p, v) was not measured.
    #[error("interpolating μ at (p = {p}, v = {v}) needs the condition (p = {p_node}, v = {v_node}), which is missing: add that row or a full (p, v) grid")]
    MissingCondition {
        p: f64,
        v: f64,
        p_node: f64,
        v_node: f64,
    },
}

impl FrictionMap {
    /// The map of measured `(p, v, μ)` points; `source` names them in notes.
    /// The points need not form a full grid: a missing corner is an error
    /// only when an interpolation needs it.
    pub fn new(points: Vec<[f64; 3]>, source: impl Into<String>) -> Result<Self, FrictionError> {
        let source = source.into();
        if points.is_empty() {
            return Err(FrictionError::Empty { origin: source });
        }
        let axis = |k: usize| {
            let mut g: Vec<f64> = points.iter().map(|q| q[k]).collect();
            g.sort_by(f64::total_cmp);
            g.dedup();
            g
        };
        Ok(FrictionMap {
            ps: axis(0),
            vs: axis(1),
            points,
            source,
        })
    }

    /// μ_sp(p, v), bilinear in p and ln v (see the type); clamped to the grid
    /// with a note outside it.
    pub fn mu_sp(&self, p: f64, v: f64) -> Result<Interpolated, FrictionError> {
        let (ps, vs) = (&self.ps, &self.vs);
        let pc = p.clamp(ps[0], ps[ps.len() - 1]);
        let vc = v.clamp(vs[0], vs[vs.len() - 1]);
        let note = (pc != p || vc != v).then(|| {
            format!(
                "(p = {p}, v = {v}) lies outside the measured grid of {}: clamped to (p = {pc}, v = {vc})",
                self.source
            )
        });
        let (i0, i1) = bracket(ps, pc);
        let (j0, j1) = bracket(vs, vc);
        let at = |p_node: f64, v_node: f64| -> Result<f64, FrictionError> {
            self.points
                .iter()
                .find(|q| q[0] == p_node && q[1] == v_node)
                .map(|q| q[2])
                .ok_or(FrictionError::MissingCondition {
                    p,
                    v,
                    p_node,
                    v_node,
                })
        };
        let tp = fraction(ps[i0], ps[i1], pc);
        let tv = fraction(vs[j0].ln(), vs[j1].ln(), vc.ln());
        let m00 = at(ps[i0], vs[j0])?;
        let m10 = at(ps[i1], vs[j0])?;
        let m01 = at(ps[i0], vs[j1])?;
        let m11 = at(ps[i1], vs[j1])?;
        let mu = (1.0 - tp) * (1.0 - tv) * m00
            + tp * (1.0 - tv) * m10
            + (1.0 - tp) * tv * m01
            + tp * tv * m11;
        Ok(Interpolated { mu, note })
    }
}

/// Indices of the grid values around `x` (both 0 on a one-value axis).
fn bracket(g: &[f64], x: f64) -> (usize, usize) {
    if g.len() == 1 {
        return (0, 0);
    }
    let i = g
        .iter()
        .rposition(|&a| a <= x)
        .unwrap_or(0)
        .min(g.len() - 2);
    (i, i + 1)
}

/// Position of `x` between `a` and `b` (0 when they coincide).
fn fraction(a: f64, b: f64, x: f64) -> f64 {
    if a == b {
        0.0
    } else {
        (x - a) / (b - a)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grid() -> FrictionMap {
        FrictionMap::new(
            vec![
                [0.4, 10.0, 1.2],
                [0.4, 100.0, 1.0],
                [1.2, 10.0, 1.1],
                [1.2, 100.0, 0.8],
            ],
            "f.csv",
        )
        .unwrap()
    }

    /// At the grid nodes the map returns the measured values exactly.
    #[test]
    fn exact_at_grid_nodes() {
        let m = grid();
        for q in &m.points {
            let i = m.mu_sp(q[0], q[1]).unwrap();
            assert_eq!(i.mu, q[2]);
            assert!(i.note.is_none());
        }
    }

    /// Linear in p at a fixed grid velocity, linear in ln v at a fixed grid
    /// pressure, and the bilinear blend in the cell centre (p = 0.8,
    /// v = √1000: the middle in ln v).
    #[test]
    fn bilinear_in_p_and_log_v() {
        let m = grid();
        let at = |p: f64, v: f64| m.mu_sp(p, v).unwrap().mu;
        assert!((at(0.6, 10.0) - (0.75 * 1.2 + 0.25 * 1.1)).abs() < 1e-14);
        let v = 10f64.powf(1.25); // a quarter of the way in ln v
        assert!((at(0.4, v) - (0.75 * 1.2 + 0.25 * 1.0)).abs() < 1e-14);
        let centre = (1.2 + 1.0 + 1.1 + 0.8) / 4.0;
        assert!((at(0.8, 1000f64.sqrt()) - centre).abs() < 1e-14);
    }

    /// Outside the grid the value is the edge value, with a note naming the
    /// source and the clamped condition; a missing corner names the condition.
    #[test]
    fn clamps_with_a_note_and_names_a_missing_condition() {
        let m = grid();
        let i = m.mu_sp(2.0, 5.0).unwrap();
        assert_eq!(i.mu, 1.1);
        let note = i.note.unwrap();
        assert!(note.contains("f.csv") && note.contains("clamped to (p = 1.2, v = 10)"));
        let holed = FrictionMap::new(
            vec![[0.4, 10.0, 1.2], [0.4, 100.0, 1.0], [1.2, 10.0, 1.1]],
            "h.csv",
        )
        .unwrap();
        assert_eq!(
            holed.mu_sp(0.8, 50.0),
            Err(FrictionError::MissingCondition {
                p: 0.8,
                v: 50.0,
                p_node: 1.2,
                v_node: 100.0
            })
        );
        assert!(matches!(
            FrictionMap::new(vec![], "e.csv"),
            Err(FrictionError::Empty { .. })
        ));
    }
}
