//! Rendering of the before/after photo pair.
//!
//! Every pixel of both photos is the same scene seen through that photo's
//! camera ([`super::shading`]: the board, mount and glue at the pixel
//! centre's scene point, the rubber blended in with the exact area coverage
//! of the block outline, plus stuck particles in the after photo, uneven
//! lighting). Then, in the order light and sensor see it, the standard
//! chain adds defocus, sensor noise with 8-bit quantisation, and an optional
//! JPEG round trip; the holdout cases go through [`super::imaging`] instead.
//! Noise and everything after shading is sequential, so the output is the
//! same for any number of threads.
//!
//! Cameras: the before camera is level with the rig (the top surface is a
//! row, as Section 2.5.2 assumes) with `px_per_mm` pixels per mm; the block
//! centre sits slightly below the image centre so mount, ruler and board
//! are all in view. The after camera is the before camera followed by the
//! similarity `before_to_after` about the image centre (the block was
//! dismounted and remounted, Section 2.5.1).

use super::imaging;
use super::nuisance::{expose, gaussian_blur_rgb, jpeg_round_trip};
use super::scene::Scene;
use super::shading::{shade_photo, Shaded, Shading};
use super::shape::{block_shapes, polygon_area, BlockShapes, Bottom, ShapeParams};
use super::spec::CaseSpec;
use super::transform::{apply, mat_mul, similarity_about, Mat3};
use super::truth::Truth;
use crate::error::Result;
use crate::rng::Rng;
use image::RgbImage;

/// A rendered pair with its truth.
#[derive(Debug, Clone)]
pub struct SynthPair {
    /// Photo after pre-conditioning.
    pub before: RgbImage,
    /// Photo after the wear test.
    pub after: RgbImage,
    /// Ground truth.
    pub truth: Truth,
}

/// Vertical position of the image centre in the block frame, mm.
const VIEW_CENTRE_Y_MM: f64 = -3.0;

/// Block mm -> before pixel: x right, y up mapped to rows down. With a
/// holdout camera roll or block offset, that picture is then turned about
/// the image centre and shifted (`similarity_about`).
fn before_camera(spec: &CaseSpec) -> Mat3 {
    let [w, h] = spec.image_size();
    let s = spec.px_per_mm;
    let cc = [(w as f64 - 1.0) / 2.0, (h as f64 - 1.0) / 2.0];
    let x0 = 0.5 * spec.block_length_mm;
    let level = [
        [s, 0.0, cc[0] - s * x0],
        [0.0, -s, cc[1] + s * VIEW_CENTRE_Y_MM],
        [0.0, 0.0, 1.0],
    ];
    match &spec.imaging {
        Some(im) if im.roll_deg != 0.0 || im.offset_px != [0.0, 0.0] => mat_mul(
            &similarity_about(cc, 1.0, im.roll_deg, im.offset_px),
            &level,
        ),
        _ => level,
    }
}

/// Before pixel -> after pixel.
fn camera_change(spec: &CaseSpec) -> Mat3 {
    let [w, h] = spec.image_size();
    let cc = [(w as f64 - 1.0) / 2.0, (h as f64 - 1.0) / 2.0];
    similarity_about(
        cc,
        spec.after_scale,
        spec.after_rotation_deg,
        spec.after_shift_px,
    )
}

/// The analytic outlines of `spec` ([`block_shapes`] with the spec's
/// length, height, wear scale, particles and seed).
pub fn spec_shapes(spec: &CaseSpec) -> Result<BlockShapes> {
    block_shapes(&ShapeParams {
        length_mm: spec.block_length_mm,
        height_mm: spec.block_height_mm,
        wear_depth_mm: spec.wear_depth_mm,
        particles: spec.particles,
        seed: spec.seed,
    })
}

/// Render the pair and its truth. Deterministic for a given spec.
pub fn render_pair(spec: &CaseSpec) -> Result<SynthPair> {
    spec.validate()?;
    let shapes = spec_shapes(spec)?;
    render_shapes(spec, &shapes)
}

/// Render the pair with a given worn outline instead of the analytic one:
/// the before photo is exactly that of [`render_pair`] (same scene, camera,
/// nuisances and seed), the after photo shows `after_mm` (a closed
/// counter-clockwise polyline in the block frame, mm) through the same
/// after camera and imaging chain, without stuck particles. The truth's
/// `after_contour_mm` is `after_mm`, its worn area and mass loss are from
/// the exact before area minus the polygon area of `after_mm`, and the
/// weighed mass loss is that mass (no centre excess).
///
/// This is how the synthetic experiment with a known answer is made
/// ([`super::experiment`]): `after_mm` is the worn outline of the
/// project's own wear simulation, so the photo chain sees exactly the
/// simulated wear (Section 3.3.3 compares exactly these two).
///
/// Refused: a spec with `particles > 0` (the crumbs sit on the analytic
/// worn bottom), a non-zero `center_excess` (there is no centre in a
/// simulated 2D profile) or `shadow` (the shadow follows the analytic
/// bottom).
pub fn render_pair_with_after(spec: &CaseSpec, after_mm: &[[f64; 2]]) -> Result<SynthPair> {
    spec.validate()?;
    let refuse = |name: &str, value: String, reason: &str| {
        Err(crate::error::Error::Argument {
            name: name.into(),
            value,
            reason: format!("case '{}': {reason}", spec.name),
        })
    };
    if spec.particles > 0 {
        return refuse(
            "particles",
            spec.particles.to_string(),
            "must be 0 with a given worn outline (particles sit on the analytic worn bottom)",
        );
    }
    if spec.center_excess != 0.0 {
        return refuse(
            "center_excess",
            spec.center_excess.to_string(),
            "must be 0 with a given worn outline",
        );
    }
    if spec.shadow {
        return refuse(
            "shadow",
            "true".into(),
            "must be off with a given worn outline (the shadow follows the analytic bottom)",
        );
    }
    if after_mm.len() < 3 || after_mm.iter().flatten().any(|v| !v.is_finite()) {
        return refuse(
            "after outline",
            format!("{} points", after_mm.len()),
            "needs at least 3 finite points",
        );
    }
    let mut shapes = spec_shapes(spec)?;
    let area = polygon_area(after_mm);
    if area <= 0.0 {
        return refuse(
            "after outline",
            format!("signed area {area}"),
            "must be counter-clockwise (positive area)",
        );
    }
    shapes.after_poly = after_mm.to_vec();
    shapes.after_area = area;
    shapes.particles.clear();
    render_shapes(spec, &shapes)
}

/// Render both photos of `shapes` (before outline, after outline and
/// particles as polylines; the exact areas as given) and the truth.
fn render_shapes(spec: &CaseSpec, shapes: &BlockShapes) -> Result<SynthPair> {
    let to_before = before_camera(spec);
    let b2a = camera_change(spec);
    let to_after = mat_mul(&b2a, &to_before);
    let scene = Scene::new(spec, shapes);
    // the lens distorts where the edges are in the photos (holdout only)
    let lens = spec
        .imaging
        .as_ref()
        .and_then(|im| im.lens(spec.image_size()));
    let to_px = |m: &Mat3, p: [f64; 2]| -> [f64; 2] {
        match &lens {
            Some(l) => l.distort(apply(m, p)),
            None => apply(m, p),
        }
    };
    let px = |m: &Mat3, poly: &[[f64; 2]]| -> Vec<[f64; 2]> {
        poly.iter().map(|&p| to_px(m, p)).collect()
    };
    let before_px = px(&to_before, &shapes.before_poly);
    let after_px = px(&to_after, &shapes.after_poly);
    let mut after_polys = vec![after_px.clone()];
    for p in &shapes.particles {
        after_polys.push(px(&to_after, &p.polygon));
    }
    let photo =
        |polys: &[Vec<[f64; 2]>], bottom: (Bottom, f64), m: &Mat3, k: u64| match &spec.imaging {
            Some(im) => imaging::render_photo(spec, im, &scene, polys, bottom, m, lens.as_ref(), k),
            None => render_photo(spec, &scene, polys, bottom, m, k),
        };
    let before = photo(
        std::slice::from_ref(&before_px),
        shapes.before_bottom,
        &to_before,
        0,
    )?;
    let after = photo(&after_polys, shapes.after_bottom, &to_after, 1)?;
    let round6 = |v: Vec<[f64; 2]>| -> Vec<[f64; 2]> {
        v.into_iter()
            .map(|p| [(p[0] * 1e6).round() / 1e6, (p[1] * 1e6).round() / 1e6])
            .collect()
    };
    let centre = [0.5 * shapes.length_mm, 0.0];
    let area_between = shapes.before_area - shapes.after_area;
    let mass = area_between * spec.block_width_mm * spec.density_g_per_mm3 * 1000.0;
    let truth = Truth {
        px_per_mm: spec.px_per_mm,
        length_mm: shapes.length_mm,
        width_mm: spec.block_width_mm,
        density_g_per_mm3: spec.density_g_per_mm3,
        before_contour_mm: shapes.before_poly.clone(),
        after_contour_mm: shapes.after_poly.clone(),
        before_contour_px: round6(before_px),
        after_contour_px: round6(after_px),
        top_y_px: [to_px(&to_before, centre)[1], to_px(&to_after, centre)[1]],
        block_to_before_px: to_before,
        block_to_after_px: to_after,
        before_to_after: b2a,
        area_between_mm2: area_between,
        mass_loss_mg: mass,
        mass_loss_weighed_mg: mass * (1.0 + spec.center_excess),
        center_excess: spec.center_excess,
        particles_mm: shapes
            .particles
            .iter()
            .map(|p| [p.centre[0], p.centre[1], p.radius])
            .collect(),
        image_size_px: spec.image_size(),
        spec: spec.clone(),
        lens,
        simulation: None,
    };
    Ok(SynthPair {
        before,
        after,
        truth,
    })
}

/// One photo through the standard chain: shading with
/// [`Shading::STANDARD`], Gaussian defocus on display values, sensor noise
/// with 8-bit quantisation, optional JPEG.
fn render_photo(
    spec: &CaseSpec,
    scene: &Scene,
    polys_px: &[Vec<[f64; 2]>],
    bottom: (Bottom, f64),
    block_to_px: &Mat3,
    photo: u64,
) -> Result<RgbImage> {
    let Shaded { w, h, rgb: mut buf } = shade_photo(
        spec,
        scene,
        polys_px,
        bottom,
        block_to_px,
        &Shading::STANDARD,
    )?;
    gaussian_blur_rgb(&mut buf, w, h, spec.defocus_px);
    let mut rng = Rng::derive(spec.seed, 10 + photo);
    let img = expose(&buf, w, h, spec.noise_sigma, &mut rng);
    drop(buf);
    match spec.jpeg_quality {
        Some(q) => jpeg_round_trip(&img, q),
        None => Ok(img),
    }
}
