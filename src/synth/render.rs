//! Rendering of the before/after photo pair.
//!
//! The shading of rows runs on up to four threads (bands of rows); noise
//! and everything else is sequential, so the output is the same for any
//! number of threads.
//!
//! Every pixel of both photos is the same scene seen through that photo's
//! camera: the pixel centre is mapped back to scene millimetres, the board,
//! mount and glue are evaluated there, and the rubber is blended in with the
//! exact area coverage of the block outline (plus stuck particles in the
//! after photo). Then, in the order light and sensor see it: uneven lighting
//! (a one-sided gradient fixed to the rig, vignetting fixed to the lens),
//! defocus, sensor noise with 8-bit quantisation, and an optional JPEG round
//! trip.
//!
//! Cameras: the before camera is level with the rig (the top surface is a
//! row, as Section 2.5.2 assumes) with `px_per_mm` pixels per mm; the block
//! centre sits slightly below the image centre so mount, ruler and board
//! are all in view. The after camera is the before camera followed by the
//! similarity `before_to_after` about the image centre (the block was
//! dismounted and remounted, Section 2.5.1).

use super::imaging;
use super::nuisance::{expose, gaussian_blur_rgb, jpeg_round_trip};
use super::raster::coverage;
use super::scene::Scene;
use super::shape::{block_shapes, Bottom, ShapeParams};
use super::spec::{CaseSpec, FIELD_MM};
use super::transform::{apply, mat_inv, mat_mul, similarity_about, Mat3};
use super::truth::Truth;
use crate::error::{Error, Result};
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

/// Render the pair and its truth. Deterministic for a given spec.
pub fn render_pair(spec: &CaseSpec) -> Result<SynthPair> {
    spec.validate()?;
    let shapes = block_shapes(&ShapeParams {
        length_mm: spec.block_length_mm,
        height_mm: spec.block_height_mm,
        wear_depth_mm: spec.wear_depth_mm,
        particles: spec.particles,
        seed: spec.seed,
    })?;
    let to_before = before_camera(spec);
    let b2a = camera_change(spec);
    let to_after = mat_mul(&b2a, &to_before);
    let scene = Scene::new(spec, &shapes);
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
    };
    Ok(SynthPair {
        before,
        after,
        truth,
    })
}

/// Soft shadow factor on the board under the block's bottom: the lamp is
/// above and in front, so the block throws a dark band (75 % darker at the
/// bottom edge) that fades over ~1.5 mm below its bottom and ~0.8 mm beyond
/// its ends. It makes the board next to the contact edge almost as dark as
/// the rubber, which defeats a global threshold.
#[inline]
fn shadow_factor(bottom: &(Bottom, f64), len: f64, x: f64, y: f64) -> f32 {
    if !(-3.0..=len + 3.0).contains(&x) || y > 0.0 {
        return 1.0;
    }
    let (b, shift) = bottom;
    let xc = x.clamp(0.6, len - 0.6);
    let yb = b.y(xc - shift);
    let dy = (yb - y).max(0.0);
    let out = (x - xc).abs();
    let taper = (-(out / 0.8).powi(2)).exp();
    1.0 - (0.75 * (-dy / 1.5).exp() * taper) as f32
}

fn render_photo(
    spec: &CaseSpec,
    scene: &Scene,
    polys_px: &[Vec<[f64; 2]>],
    bottom: (Bottom, f64),
    block_to_px: &Mat3,
    photo: u64,
) -> Result<RgbImage> {
    let PhotoFrame {
        w,
        h,
        cov,
        inv,
        fw,
        cc,
        r2max,
        field_x0,
    } = PhotoFrame::new(spec, polys_px, block_to_px)?;
    let (vig, grad) = (spec.vignetting as f32, spec.gradient);
    let len = spec.block_length_mm;
    let shade_row = |r: usize, row: &mut [f32]| {
        let p0 = apply(&inv, [0.0, r as f64]);
        let (dx, dy) = (inv[0][0], inv[1][0]);
        let dr2 = (r as f64 - cc[1]).powi(2);
        for c in 0..w {
            let x = p0[0] + dx * c as f64;
            let y = p0[1] + dy * c as f64;
            let shadow = if spec.shadow {
                shadow_factor(&bottom, len, x, y)
            } else {
                1.0
            };
            let mut col = scene.background(x, y, fw, shadow);
            let k = cov[r * w + c];
            if k > 0.0 {
                let rb = scene.rubber(x, y, fw);
                for ch in 0..3 {
                    col[ch] += (rb[ch] - col[ch]) * k;
                }
            }
            let mut light = 1.0f32;
            if vig > 0.0 {
                let rho2 = (((c as f64 - cc[0]).powi(2) + dr2) / r2max) as f32;
                light *= 1.0 - vig * rho2;
            }
            if grad > 0.0 {
                let u = ((x - field_x0) / FIELD_MM[0]).clamp(0.0, 1.0);
                light *= (1.0 - grad * (1.0 - u)) as f32;
            }
            let o = &mut row[3 * c..3 * c + 3];
            o[0] = col[0] * light;
            o[1] = col[1] * light;
            o[2] = col[2] * light;
        }
    };
    let mut buf = shade_rows(w, h, &shade_row);
    drop(cov);
    gaussian_blur_rgb(&mut buf, w, h, spec.defocus_px);
    let mut rng = Rng::derive(spec.seed, 10 + photo);
    let img = expose(&buf, w, h, spec.noise_sigma, &mut rng);
    drop(buf);
    match spec.jpeg_quality {
        Some(q) => jpeg_round_trip(&img, q),
        None => Ok(img),
    }
}

/// A `w` x `h` interleaved RGB float image shaded row by row by `shade_row`
/// (row index, row buffer of `3 w` values). Rows are independent pure
/// functions of the scene, so they are shaded in parallel bands; the result
/// does not depend on the thread count.
pub(super) fn shade_rows(
    w: usize,
    h: usize,
    shade_row: &(dyn Fn(usize, &mut [f32]) + Sync),
) -> Vec<f32> {
    let mut buf = vec![0.0f32; 3 * w * h];
    let threads = std::thread::available_parallelism()
        .map(|n| n.get())
        .unwrap_or(1)
        .clamp(1, 4);
    let band = h.div_ceil(threads).max(1);
    std::thread::scope(|sc| {
        for (b, chunk) in buf.chunks_mut(3 * w * band).enumerate() {
            sc.spawn(move || {
                for (i, row) in chunk.chunks_mut(3 * w).enumerate() {
                    shade_row(b * band + i, row);
                }
            });
        }
    });
    buf
}

/// What both imaging chains derive from the case and the camera before
/// shading: the photo size `w` x `h`, the block's pixel coverage, the
/// pixel -> scene map `inv`, the pixel size in the scene `fw` (mm; a
/// similarity has the same in x and y), the image centre `cc` and its
/// squared half diagonal `r2max` (vignetting), and the left end of the
/// lighting gradient `field_x0` (mm).
pub(super) struct PhotoFrame {
    pub w: usize,
    pub h: usize,
    pub cov: Vec<f32>,
    pub inv: Mat3,
    pub fw: f64,
    pub cc: [f64; 2],
    pub r2max: f64,
    pub field_x0: f64,
}

impl PhotoFrame {
    pub(super) fn new(
        spec: &CaseSpec,
        polys_px: &[Vec<[f64; 2]>],
        block_to_px: &Mat3,
    ) -> Result<PhotoFrame> {
        let [w, h] = spec.image_size();
        let (w, h) = (w as usize, h as usize);
        let cov = coverage(polys_px, w, h)?;
        let inv = mat_inv(block_to_px).ok_or_else(|| Error::stage("synth camera", "singular"))?;
        let fw = (inv[0][0].powi(2) + inv[1][0].powi(2)).sqrt();
        let cc = [(w as f64 - 1.0) / 2.0, (h as f64 - 1.0) / 2.0];
        let r2max = cc[0] * cc[0] + cc[1] * cc[1];
        let field_x0 = 0.5 * spec.block_length_mm - 0.5 * FIELD_MM[0];
        Ok(PhotoFrame {
            w,
            h,
            cov,
            inv,
            fw,
            cc,
            r2max,
            field_x0,
        })
    }
}
