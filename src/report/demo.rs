//! The demo's HTML report: one static page with the figures of every stage
//! and the photo stage's images (like the paper's Figs. 9-11).

use crate::pipeline::demo::DemoSummary;

fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// A static page with the stage images (`images`: file names in the
/// `photos/` sub-folder) and the figures.
pub fn demo_index_html(s: &DemoSummary, images: &[&str]) -> String {
    let mut h = String::new();
    h.push_str("<!doctype html><html><head><meta charset=\"utf-8\"><title>treadwear demo</title>");
    h.push_str("<style>body{font-family:sans-serif;max-width:1100px;margin:auto}img{max-width:100%;border:1px solid #ccc}td,th{padding:2px 8px;text-align:left}</style></head><body>");
    h.push_str(&format!(
        "<h1>treadwear demo: {} / {}</h1>",
        esc(&s.campaign),
        esc(&s.test)
    ));
    let p = &s.photos;
    h.push_str("<h2>Photos: alignment and wear</h2><table>");
    let mut row =
        |k: &str, v: String| h.push_str(&format!("<tr><th>{k}</th><td>{}</td></tr>", esc(&v)));
    row(
        "condition",
        format!(
            "p = {} MPa, v = {} mm/s, {} runs",
            p.pressure_mpa, p.velocity_mm_s, p.runs
        ),
    );
    row("scale", format!("{:.3} px/mm", p.px_per_mm));
    row(
        "alignment",
        format!(
            "scale {:.5}, rotation {:.3} deg, shift ({:.2}, {:.2}) px, {} inliers, residual {:.3} px",
            p.alignment.scale, p.alignment.rotation_deg, p.alignment.tx_px, p.alignment.ty_px, p.alignment.inliers, p.alignment.residual_px
        ),
    );
    row("worn area", format!("{:.4} mm^2", p.area_mm2));
    row(
        "photo-derived mass loss",
        format!("{:.2} mg", p.mass_loss_mg),
    );
    if let Some(w) = p.weighed_mass_loss_mg {
        row("weighed mass loss", format!("{w:.2} mg"));
    }
    let m = &s.mesh;
    row(
        "mesh",
        format!(
            "{} nodes, {} elements, min scaled Jacobian {:.3}, spline RMS deviation {:.4} mm",
            m.nodes, m.elements, m.min_scaled_jacobian, m.spline_rms_dev_mm
        ),
    );
    row("leading edge", m.leading.reason.clone());
    row(
        "counter surface",
        format!("moves in {}", s.simulation.sliding_direction),
    );
    for st in &s.simulation.steps {
        row(
            &format!("step {}", st.name),
            format!(
                "t = {:.4} s, {} increments, {} Newton, F_N = {:.3} N/mm, F_T = {:.3} N/mm, compression {:.4} mm",
                st.end_time_s, st.increments, st.newton_iterations, st.normal_force_n, st.tangential_force_n, st.compression_mm
            ),
        );
    }
    for (k, v) in &s.stage_wall_s {
        row(&format!("wall {k}"), format!("{v:.3} s"));
    }
    h.push_str("</table><h2>Images</h2>");
    let mut imgs = images.to_vec();
    imgs.sort_unstable();
    for n in imgs {
        h.push_str(&format!("<h3>{0}</h3><img src=\"photos/{0}\">", esc(n)));
    }
    h.push_str("<p>Mesh: <code>mesh/mesh.vtu</code>; simulation frames: <code>simulate/</code> (open the .pvd in ParaView).</p></body></html>\n");
    h
}
