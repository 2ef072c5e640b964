//! Text outputs of a simulation: VTK XML unstructured grids (`.vtu`) per
//! frame with a ParaView collection (`.pvd`), and the contact history as CSV.
//! Pure functions returning strings; the pipeline writes the files. The
//! frames use the mesh stage's VTU writer.

use super::state::{ContactHistory, Frame};
use crate::mesh::QuadMesh;
use std::fmt::Write;

/// One frame as a `.vtu` document: points in the current configuration,
/// quads (VTK type 9), point data `displacement` (3 components, z = 0) and
/// `contact_pressure` (MPa), written by [`crate::mesh::write_vtu_fields`].
pub fn frame_vtu(mesh: &QuadMesh, frame: &Frame) -> String {
    let n = mesh.nodes.len();
    let current: Vec<[f64; 2]> = (0..n)
        .map(|i| {
            let p = mesh.nodes[i];
            [p[0] + frame.u[2 * i], p[1] + frame.u[2 * i + 1]]
        })
        .collect();
    let displacement = (0..n)
        .flat_map(|i| [frame.u[2 * i], frame.u[2 * i + 1], 0.0])
        .collect();
    crate::mesh::write_vtu_fields(
        mesh,
        &current,
        &[
            crate::mesh::PointField {
                name: "displacement",
                components: 3,
                values: displacement,
            },
            crate::mesh::PointField {
                name: "contact_pressure",
                components: 1,
                values: frame.pressure.clone(),
            },
        ],
    )
}

/// The `.pvd` collection for frames written as `frames/frame_NNNN.vtu`.
pub fn pvd(frames: &[Frame], name: impl Fn(usize) -> String) -> String {
    let mut s = String::from(
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n<Collection>\n",
    );
    for (i, f) in frames.iter().enumerate() {
        let _ = writeln!(
            s,
            r#"<DataSet timestep="{}" group="" part="0" file="{}"/>"#,
            f.time_s,
            name(i)
        );
    }
    s.push_str("</Collection>\n</VTKFile>\n");
    s
}

/// Header of [`contact_csv`].
pub const CONTACT_CSV_HEADER: &str = "increment,step,time_s,dt_s,xs_mm,ys_mm,mu,node,x_mm,y_mm,area_ref_mm,area_cur_mm,normal_force_n,pressure_mpa,tangential_force_n,traction_mpa,slip_increment_mm,gap_mm,mount_force_n";

/// The contact history as CSV: one row per increment and candidate node
/// (forces per mm of block width).
pub fn contact_csv(h: &ContactHistory) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "# contact nodes per converged increment; forces in N per mm of block width, areas in mm^2 per mm width"
    );
    let _ = writeln!(s, "{CONTACT_CSV_HEADER}");
    for (k, inc) in h.increments.iter().enumerate() {
        let step = &h.step_names[inc.step];
        for n in &inc.nodes {
            let _ = writeln!(
                s,
                "{k},{step},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}",
                inc.time_s,
                inc.dt_s,
                inc.xs_mm,
                inc.ys_mm,
                inc.mu,
                n.node,
                n.x_mm,
                n.y_mm,
                n.area_ref_mm,
                n.area_cur_mm,
                n.normal_force_n,
                n.pressure_mpa,
                n.tangential_force_n,
                n.traction_mpa,
                n.slip_increment_mm,
                n.gap_mm,
                n.mount_force_n
            );
        }
    }
    s
}

/// Per-increment totals as CSV.
pub fn increments_csv(h: &ContactHistory) -> String {
    let mut s = String::from("increment,step,time_s,dt_s,xs_mm,ys_mm,mu,normal_force_n,tangential_force_n,effective_mu,reaction_x_n,reaction_y_n,mount_force_n,newton_iterations,augmentations,max_penetration_mm\n");
    for (k, i) in h.increments.iter().enumerate() {
        let _ = writeln!(
            s,
            "{k},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}",
            h.step_names[i.step],
            i.time_s,
            i.dt_s,
            i.xs_mm,
            i.ys_mm,
            i.mu,
            i.normal_force_n,
            i.tangential_force_n,
            i.effective_mu,
            i.reaction_n[0],
            i.reaction_n[1],
            i.mount_force_n,
            i.newton_iterations,
            i.augmentations,
            i.max_penetration_mm
        );
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn vtu_has_counts_and_current_coordinates() {
        let m = QuadMesh::rectangle(2.0, 1.0, 2, 1);
        let mut u = vec![0.0; 12];
        u[1] = 0.5;
        let f = Frame {
            time_s: 0.5,
            step: 0,
            u,
            pressure: vec![0.0; 6],
            surface: [0.0, 0.0],
        };
        let v = frame_vtu(&m, &f);
        assert!(v.contains(r#"NumberOfPoints="6" NumberOfCells="2""#));
        assert!(v.contains("\n0 -0.5 0\n"));
        let p = pvd(&[f], |i| format!("frames/frame_{i:04}.vtu"));
        assert!(p.contains(r#"timestep="0.5""#) && p.contains("frame_0000.vtu"));
    }
}
