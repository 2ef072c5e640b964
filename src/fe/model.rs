//! The FE model of the block (Fig. 16): mesh, material, supports, contact
//! candidates and the mount face; and the sliding direction it implies.

use super::element::Quad4;
use super::error::FeError;
use crate::material::Material;
use crate::mesh::QuadMesh;

/// A supported dof: node and direction (0 = x, 1 = y).
pub type Support = (usize, usize);

/// The FE model: mesh, material, supports and contact candidates.
pub struct Model<'a> {
    /// The block mesh.
    pub mesh: &'a QuadMesh,
    /// Material at every Gauss point.
    pub material: &'a dyn Material,
    /// Element formulation.
    pub element: Quad4,
    /// Fixed dofs (zero displacement).
    pub supports: Vec<Support>,
    /// Counter-surface contact candidates (node ids).
    pub candidates: Vec<usize>,
    /// Frictionless mount face height (block below it), acting on the candidates.
    pub mount_y: Option<f64>,
}

impl<'a> Model<'a> {
    /// The block of Fig. 16: `top` nodes glued (fixed), every `free` node a
    /// candidate for the counter surface and for the frictionless mount face
    /// at the top height.
    pub fn block(mesh: &'a QuadMesh, material: &'a dyn Material) -> Result<Self, FeError> {
        let top = mesh
            .node_set("top")
            .filter(|s| !s.is_empty())
            .ok_or(FeError::NoContactSet { set: "top".into() })?;
        let free = mesh
            .node_set("free")
            .filter(|s| !s.is_empty())
            .ok_or(FeError::NoContactSet { set: "free".into() })?;
        let y_top = top
            .iter()
            .map(|&n| mesh.nodes[n][1])
            .fold(f64::NEG_INFINITY, f64::max);
        Ok(Model {
            mesh,
            material,
            element: Quad4::default(),
            supports: top.iter().flat_map(|&n| [(n, 0), (n, 1)]).collect(),
            candidates: free.to_vec(),
            mount_y: Some(y_top),
        })
    }

    /// Sign d = ±1 of the counter surface's motion along x: from the side
    /// node set `leading` towards `trailing`, d = sign(x̄_trailing − x̄_leading)
    /// with x̄ the mean reference x of a set.
    ///
    /// Convention (README "Conventions"): the leading edge is the side face
    /// that the counter surface reaches first; surface material enters the
    /// contact there and leaves it at the trailing edge. It is a property of
    /// the mesh, not a separate flag: a mesh with `leading` at min x (our
    /// photos, `QuadMesh::rectangle`) slides with d = +1, the paper's
    /// orientation (leading edge at max x, Sec. 3.3.1, Fig. 18) gives d = −1,
    /// the "negative x-direction" of Table 4 (Sec. 3.3.1).
    pub fn sliding_direction(&self) -> Result<f64, FeError> {
        let mean_x = |name: &str| -> Result<f64, FeError> {
            let set = self
                .mesh
                .node_set(name)
                .filter(|s| !s.is_empty())
                .ok_or_else(|| FeError::NoSlidingDirection {
                    reason: format!("node set '{name}' is missing or empty"),
                })?;
            Ok(set.iter().map(|&n| self.mesh.nodes[n][0]).sum::<f64>() / set.len() as f64)
        };
        let (xl, xt) = (mean_x("leading")?, mean_x("trailing")?);
        let scale = (self.mesh.area() / self.mesh.elements.len().max(1) as f64).sqrt();
        if (xt - xl).abs().is_nan() || (xt - xl).abs() <= 1e-9 * scale {
            return Err(FeError::NoSlidingDirection {
                reason: format!(
                    "the node sets 'leading' (mean x {xl} mm) and 'trailing' (mean x {xt} mm) are not on opposite sides"
                ),
            });
        }
        Ok((xt - xl).signum())
    }

    /// Length of the top (glued) face: A of F = p·A in 2D (mm).
    pub fn top_length(&self) -> f64 {
        let top = self.mesh.node_set("top").unwrap_or(&[]);
        let xs: Vec<f64> = top.iter().map(|&n| self.mesh.nodes[n][0]).collect();
        let max = xs.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
        let min = xs.iter().cloned().fold(f64::INFINITY, f64::min);
        if xs.is_empty() {
            0.0
        } else {
            max - min
        }
    }
}
