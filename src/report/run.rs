//! The reports of `treadwear run`: `report.html` per test and `index.html`
//! per campaign. Each is one self-contained file (figures as inline SVG,
//! photos as inline JPEG data), no script, no network, the same style on
//! every page.

use super::plot::{Plot, Scale, Series, Style, PALETTE};
use crate::geometry::Contour;
use crate::mesh::QuadMesh;
use crate::pipeline::run::{CampaignSummary, TestSummary};
use base64::Engine as _;

fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

const STYLE: &str = "<style>body{font-family:system-ui,sans-serif;max-width:1200px;margin:1em auto;padding:0 1em;color:#222}\
h1{font-size:1.5em}h2{font-size:1.2em;border-bottom:1px solid #ccc;padding-bottom:2px;margin-top:1.6em}\
table{border-collapse:collapse;margin:0.5em 0}td,th{padding:3px 10px;text-align:left;border-bottom:1px solid #eee}\
th{background:#f4f4f4}td.n{text-align:right;font-variant-numeric:tabular-nums}\
figure{margin:0.8em 1em 0.8em 0;display:inline-block;vertical-align:top}figcaption{font-size:0.9em;color:#555;max-width:540px}\
img{max-width:100%;border:1px solid #ccc}.fail{color:#b00}.ok{color:#070}</style>";

fn page(title: &str, body: &str) -> String {
    format!(
        "<!doctype html><html lang=\"en\"><head><meta charset=\"utf-8\"><title>{}</title>{STYLE}</head><body>{body}</body></html>\n",
        esc(title)
    )
}

fn series(label: &str, points: Vec<(f64, f64)>, style: Style, color: usize) -> Series {
    Series {
        label: label.into(),
        points,
        style,
        color: PALETTE[color % PALETTE.len()].into(),
    }
}

fn figure(svg: String, caption: &str) -> String {
    format!(
        "<figure>{svg}<figcaption>{}</figcaption></figure>",
        esc(caption)
    )
}

fn plot(title: &str, x: &str, y: &str, s: Vec<Series>) -> String {
    Plot {
        title: title.into(),
        x_label: x.into(),
        y_label: y.into(),
        x_scale: Scale::Linear,
        y_scale: Scale::Linear,
        series: s,
    }
    .to_svg(540.0, 340.0)
}

/// The mesh as SVG (equal axes).
pub fn mesh_svg(mesh: &QuadMesh, width: f64) -> String {
    let (mut x0, mut y0, mut x1, mut y1) = (
        f64::INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::NEG_INFINITY,
    );
    for p in &mesh.nodes {
        x0 = x0.min(p[0]);
        x1 = x1.max(p[0]);
        y0 = y0.min(p[1]);
        y1 = y1.max(p[1]);
    }
    let pad = 10.0;
    let s = (width - 2.0 * pad) / (x1 - x0).max(1e-9);
    let height = (y1 - y0) * s + 2.0 * pad;
    let mut out = format!(
        r##"<svg xmlns="http://www.w3.org/2000/svg" width="{width:.0}" height="{height:.0}" viewBox="0 0 {width:.0} {height:.0}"><g fill="#dde8f4" stroke="#1f4e79" stroke-width="0.6">"##
    );
    for el in &mesh.elements {
        let pts: Vec<String> = el
            .iter()
            .map(|&n| {
                let p = mesh.nodes[n];
                format!("{:.1},{:.1}", pad + (p[0] - x0) * s, pad + (y1 - p[1]) * s)
            })
            .collect();
        out.push_str(&format!(r#"<polygon points="{}"/>"#, pts.join(" ")));
    }
    out.push_str("</g></svg>");
    out
}

/// A PNG (file bytes) as an inline JPEG `<img>` at most `max_w` px wide.
pub fn inline_image(png: &[u8], max_w: u32, alt: &str) -> Option<String> {
    let img = image::load_from_memory(png).ok()?.to_rgb8();
    let img = if img.width() > max_w {
        let h = (img.height() as f64 * max_w as f64 / img.width() as f64).round() as u32;
        image::imageops::resize(&img, max_w, h.max(1), image::imageops::FilterType::Triangle)
    } else {
        img
    };
    let mut buf = Vec::new();
    image::codecs::jpeg::JpegEncoder::new_with_quality(&mut buf, 82)
        .encode_image(&img)
        .ok()?;
    Some(format!(
        "<img alt=\"{}\" width=\"{}\" src=\"data:image/jpeg;base64,{}\">",
        esc(alt),
        img.width(),
        base64::engine::general_purpose::STANDARD.encode(&buf)
    ))
}

fn row(h: &mut String, k: &str, v: String) {
    h.push_str(&format!("<tr><th>{}</th><td>{}</td></tr>", esc(k), esc(&v)));
}

fn opt(v: Option<f64>, unit: &str) -> String {
    v.map_or("n/a".into(), |x| format!("{x:+.2} {unit}"))
}

/// Nodal rows `(run, x, power, depth, pressure)` of `nodal_power.csv`.
fn nodal_rows(csv: &str) -> Vec<(usize, f64, f64, f64, f64)> {
    csv.lines()
        .skip(1)
        .filter_map(|l| {
            let c: Vec<&str> = l.split(',').collect();
            Some((
                c.first()?.parse().ok()?,
                c.get(1)?.parse().ok()?,
                c.get(2)?.parse().ok()?,
                c.get(3)?.parse().ok()?,
                c.get(4).and_then(|v| v.parse().ok()).unwrap_or(f64::NAN),
            ))
        })
        .collect()
}

/// `report.html` of one test. `images`: (caption, PNG bytes) of the stage
/// images; `nodal_csv`: the wear stage's `nodal_power.csv`.
pub fn test_report_html(
    s: &TestSummary,
    sim_before: &Contour,
    sim_after: &Contour,
    mesh: &QuadMesh,
    images: &[(String, Vec<u8>)],
    nodal_csv: &str,
) -> String {
    let c = &s.compare;
    let cc = &c.contour;
    let m = &c.mass;
    let mut h = format!(
        "<h1>treadwear: {} / {}</h1><p>p = {} MPa, v = {} mm/s, {} runs ({} re-meshing), wear law k_w = {:.4e}, a_w = {} ({}); μ_sp = {:.3}.</p>",
        esc(&s.campaign),
        esc(&s.test),
        s.photos.pressure_mpa,
        s.photos.velocity_mm_s,
        s.wear.runs,
        match s.wear.algorithm {
            crate::wear::Algorithm::PostProcessing => "post-processing".to_string(),
            crate::wear::Algorithm::Adaptive { update_every } =>
                format!("adaptive, every {update_every} increments"),
        },
        s.wear.k_w,
        s.wear.a_w,
        esc(&s.wear.law_source),
        s.wear.mu_sp
    );
    // Key figures.
    h.push_str("<h2>Experiment vs simulation</h2><table>");
    row(
        &mut h,
        "worn profile: RMS / max / bias (sim − photo)",
        format!(
            "{:.4} / {:.4} / {:+.4} mm",
            cc.profile_rms_mm, cc.profile_max_mm, cc.profile_bias_mm
        ),
    );
    for r in &cc.regions {
        row(
            &mut h,
            &format!(
                "  {} third ({:.1}..{:.1} mm)",
                r.name, r.x_from_mm, r.x_to_mm
            ),
            format!(
                "RMS {:.4} mm, bias {:+.4} mm (photo {:.4}, sim {:.4} mm mean wear)",
                r.rms_mm, r.bias_mm, r.photo_mean_mm, r.sim_mean_mm
            ),
        );
    }
    row(
        &mut h,
        "Hausdorff distance of the worn bottoms",
        format!("{:.4} mm", cc.hausdorff_mm),
    );
    row(
        &mut h,
        "signed area ∫(h_sim − h_photo) dx",
        format!("{:+.4} mm²", cc.signed_area_mm2),
    );
    row(
        &mut h,
        "flagged (particles), excluded",
        format!(
            "{} sections, {:.2} mm",
            cc.flagged.len(),
            cc.flagged_length_mm
        ),
    );
    row(
        &mut h,
        "simulated mass loss",
        format!("{:.2} mg", m.simulated_mg),
    );
    row(
        &mut h,
        "weighed mass loss",
        m.weighed_mg.map_or("n/a".into(), |w| format!("{w:.2} mg")),
    );
    row(
        &mut h,
        "photo-derived mass loss",
        format!("{:.2} mg", m.photo_mg),
    );
    row(
        &mut h,
        "simulated vs weighed",
        opt(m.simulated_vs_weighed_pct, "%"),
    );
    row(&mut h, "photo vs weighed", opt(m.photo_vs_weighed_pct, "%"));
    for r in &m.reasons {
        row(&mut h, "  gap", r.clone());
    }
    h.push_str("</table>");

    // Fig. 20: contours with a magnified wear axis.
    let pr = &cc.profile;
    let pts =
        |y: &[f64]| -> Vec<(f64, f64)> { pr.x_mm.iter().copied().zip(y.iter().copied()).collect() };
    h.push_str("<h2>Worn contours (Fig. 20) and their difference (Fig. 21)</h2>");
    h.push_str(&figure(
        plot(
            "Bottom of the block (wear axis magnified)",
            "x (mm)",
            "y (mm)",
            vec![
                series(
                    "before (photo)",
                    pts(&pr.before_bottom_mm),
                    Style::Dashed,
                    0,
                ),
                series("after (photo)", pts(&pr.photo_bottom_mm), Style::Line, 1),
                series("after (simulation)", pts(&pr.sim_bottom_mm), Style::Line, 2),
            ],
        ),
        "Lowest point of the contour along x; the y axis spans only the worn band.",
    ));
    let diff: Vec<(f64, f64)> = (0..pr.x_mm.len())
        .map(|i| (pr.x_mm[i], pr.sim_mm[i] - pr.photo_raw_mm[i]))
        .collect();
    let flagged: Vec<(f64, f64)> = diff
        .iter()
        .zip(&pr.flagged)
        .filter(|(_, &f)| f)
        .map(|(p, _)| *p)
        .collect();
    let mut ds = vec![
        series("h_sim − h_photo", diff, Style::Line, 0),
        series(
            "zero",
            vec![(pr.x_mm[0], 0.0), (*pr.x_mm.last().unwrap_or(&0.0), 0.0)],
            Style::Dashed,
            5,
        ),
    ];
    if !flagged.is_empty() {
        ds.push(series("flagged (particle)", flagged, Style::Markers, 1));
    }
    h.push_str(&figure(
        plot("Difference of the wear profiles", "x (mm)", "difference (mm)", ds),
        "Positive: the simulation removed more material than the photo shows. Flagged points are left out of the figures above.",
    ));
    h.push_str(&figure(
        plot(
            "Wear profiles",
            "x (mm)",
            "wear depth (mm)",
            vec![
                series("photo", pts(&pr.photo_raw_mm), Style::Line, 1),
                series("simulation", pts(&pr.sim_mm), Style::Line, 2),
            ],
        ),
        "h(x) = y_bottom(after) − y_bottom(before), each against its own before contour.",
    ));

    // Fig. 19: cumulative mass loss.
    let sim: Vec<(f64, f64)> = s
        .simulated_mass_mg
        .iter()
        .enumerate()
        .map(|(k, &v)| ((k + 1) as f64, v))
        .collect();
    let weighed: Vec<(f64, f64)> = s
        .weighed_mass_mg
        .iter()
        .map(|&(r, v)| (r as f64, v))
        .collect();
    let mut ms = vec![
        series(
            "simulation",
            std::iter::once((0.0, 0.0)).chain(sim).collect(),
            Style::Line,
            2,
        ),
        series("weighed", weighed, Style::Markers, 0),
    ];
    ms.push(series(
        "photo-derived",
        vec![(s.wear.runs as f64, m.photo_mg)],
        Style::Markers,
        1,
    ));
    h.push_str("<h2>Mass loss (Fig. 19) and frictional power (Fig. 18)</h2>");
    h.push_str(&figure(
        plot("Cumulative mass loss", "run", "mass loss (mg)", ms),
        "Simulated after every run, weighed at the runs of mass.csv, photo-derived after the last run.",
    ));
    let rows = nodal_rows(nodal_csv);
    let last_run = rows.iter().map(|r| r.0).max().unwrap_or(0);
    let mut fs = Vec::new();
    for (k, run) in [1, last_run].into_iter().enumerate() {
        if run == 0 || (k == 1 && last_run == 1) {
            continue;
        }
        fs.push(series(
            &format!("run {run}"),
            rows.iter()
                .filter(|r| r.0 == run)
                .map(|r| (r.1, r.2))
                .collect(),
            Style::Line,
            k + 3,
        ));
    }
    h.push_str(&figure(
        plot(
            "Nodal frictional power, sand-paper step",
            "x (mm)",
            "power (N mm/s per mm)",
            fs,
        ),
        "Frictional power of the contact nodes (Eq. 49) in the first and the last run.",
    ));
    let mut ps = Vec::new();
    for (k, run) in [1, last_run].into_iter().enumerate() {
        if run == 0 || (k == 1 && last_run == 1) {
            continue;
        }
        ps.push(series(
            &format!("run {run}"),
            rows.iter()
                .filter(|r| r.0 == run && r.4.is_finite())
                .map(|r| (r.1, r.4))
                .collect(),
            Style::Line,
            k + 3,
        ));
    }
    h.push_str(&figure(
        plot(
            "Contact pressure, end of the sand-paper step",
            "x (mm)",
            "pressure (MPa)",
            ps,
        ),
        "Nodal contact pressure of the last increment of the sand-paper step, first and last run.",
    ));

    // Stages.
    h.push_str("<h2>Stages</h2>");
    for (cap, png) in images {
        if let Some(img) = inline_image(png, 900, cap) {
            h.push_str(&format!(
                "<figure>{img}<figcaption>{}</figcaption></figure>",
                esc(cap)
            ));
        }
    }
    h.push_str(&figure(mesh_svg(mesh, 900.0), &format!(
        "Mesh of the before contour: {} elements, min scaled Jacobian {:.3}; the simulated worn outline has {} points (before: {}).",
        s.mesh.elements, s.mesh.min_scaled_jacobian, sim_after.points.len(), sim_before.points.len()
    )));
    h.push_str("<table>");
    row(&mut h, "scale", format!("{:.3} px/mm", s.photos.px_per_mm));
    row(
        &mut h,
        "alignment",
        format!(
            "{} inliers, residual {:.3} px, rotation {:.3}°",
            s.photos.alignment.inliers,
            s.photos.alignment.residual_px,
            s.photos.alignment.rotation_deg
        ),
    );
    row(&mut h, "leading edge", s.mesh.leading.reason.clone());
    row(
        &mut h,
        "wear test",
        format!(
            "{} runs, {} increments, max wear depth of the last run {:.4} mm, min scaled Jacobian {:.3}",
            s.wear.runs, s.wear.increments, s.wear.max_wear_depth_mm, s.wear.min_scaled_jacobian
        ),
    );
    for (k, v) in &s.stage_wall_s {
        row(&mut h, &format!("wall {k}"), format!("{v:.2} s"));
    }
    row(&mut h, "wall total", format!("{:.2} s", s.total_wall_s));
    for n in &s.photos.notes {
        row(&mut h, "note", n.clone());
    }
    h.push_str("</table><p>Files: <code>photos/</code>, <code>mesh/</code>, <code>wear/</code> (open <code>mesh_runs.pvd</code> in ParaView), <code>compare/compare.json</code>, <code>compare/profile.csv</code>.</p>");
    page(&format!("treadwear {}", s.test), &h)
}

/// `index.html` of a campaign.
pub fn campaign_index_html(s: &CampaignSummary) -> String {
    let mut h = format!(
        "<h1>treadwear: {}</h1><p>{} tests, {} failed, {} at once, {:.1} s.</p><table><tr><th>test</th><th>status</th><th>profile RMS (mm)</th><th>bias (mm)</th><th>Hausdorff (mm)</th><th>simulated (mg)</th><th>weighed (mg)</th><th>photo (mg)</th><th>sim vs weighed</th><th>photo vs weighed</th><th>wall (s)</th></tr>",
        esc(&s.campaign),
        s.tests.len(),
        s.failed,
        s.jobs,
        s.total_wall_s
    );
    let f = |v: Option<f64>, d: usize| v.map_or("–".into(), |x| format!("{x:.d$}"));
    for t in &s.tests {
        let name = if t.status == "completed" {
            format!("<a href=\"{0}/report.html\">{0}</a>", esc(&t.test))
        } else {
            esc(&t.test)
        };
        let status = match &t.error {
            None => "<span class=\"ok\">completed</span>".to_string(),
            Some(e) => format!("<span class=\"fail\">failed: {}</span>", esc(e)),
        };
        h.push_str(&format!(
            "<tr><td>{name}</td><td>{status}</td><td class=\"n\">{}</td><td class=\"n\">{}</td><td class=\"n\">{}</td><td class=\"n\">{}</td><td class=\"n\">{}</td><td class=\"n\">{}</td><td class=\"n\">{}</td><td class=\"n\">{}</td><td class=\"n\">{:.1}</td></tr>",
            f(t.profile_rms_mm, 4),
            f(t.profile_bias_mm, 4),
            f(t.hausdorff_mm, 4),
            f(t.simulated_mg, 2),
            f(t.weighed_mg, 2),
            f(t.photo_mg, 2),
            opt(t.simulated_vs_weighed_pct, "%"),
            opt(t.photo_vs_weighed_pct, "%"),
            t.wall_s
        ));
    }
    h.push_str("</table>");
    match (&s.loop_verdict, &s.loop_error) {
        (Some(v), _) => h.push_str(&format!(
            "<h2>What the wear law misses</h2><p>{} <a href=\"loop/loop.html\">The discrepancy loop</a> (residual against every candidate covariate, ranking).</p>",
            esc(v)
        )),
        (None, Some(e)) => h.push_str(&format!(
            "<h2>What the wear law misses</h2><p class=\"fail\">The discrepancy loop could not run: {}</p>",
            esc(e)
        )),
        _ => {}
    }
    // Mass figure across tests.
    if !s.details.is_empty() {
        let mut ser = Vec::new();
        for (k, d) in s.details.iter().enumerate() {
            ser.push(series(
                &format!("{} simulated", d.test),
                std::iter::once((0.0, 0.0))
                    .chain(
                        d.simulated_mass_mg
                            .iter()
                            .enumerate()
                            .map(|(i, &v)| ((i + 1) as f64, v)),
                    )
                    .collect(),
                Style::Line,
                k,
            ));
            ser.push(series(
                &format!("{} weighed", d.test),
                d.weighed_mass_mg
                    .iter()
                    .map(|&(r, v)| (r as f64, v))
                    .collect(),
                Style::Markers,
                k,
            ));
        }
        h.push_str(&figure(
            plot("Cumulative mass loss", "run", "mass loss (mg)", ser),
            "Simulated (lines) and weighed (markers) per test.",
        ));
    }
    page(&format!("treadwear {}", s.campaign), &h)
}
