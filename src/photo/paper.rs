//! The literal image-processing chain of Section 2.5.1 (Fig. 9a-f).

use super::draw;
use super::{
    equalize, flood_fill, gaussian, gray_of, invert, marching_squares, point_in_polygon,
    remove_background, sobel, to_gray, ContourError, ContourOutput, ContourParams, PixelContour,
};
use image::RgbImage;

/// Section 2.5.1 as written: histogram equalization (Fig. 9a), colour
/// inversion (9b), background deletion at a minimal blue of `blue_min` (9c),
/// Sobel (9d), flood fill of the Sobel magnitude from the seed with
/// `flood_tolerance` (the "flood tool"), the grey original with the flooded
/// pixels set to white, Gaussian of `gaussian_sigma` (9e) and marching squares
/// at `contour_level` (9f). Of the iso-contours the one that encloses the seed
/// with the largest area is the block.
///
/// The seed is `seed_px` or, as the paper picks it by hand, the automatic seed
/// of the robust chain ([`super::detect_block`]). The top surface row is
/// `top_y_px` or the topmost contour row (the paper sets it by hand,
/// Section 2.5.2).
pub(crate) fn contour_paper(
    img: &RgbImage,
    p: &ContourParams,
    on_step: &mut dyn FnMut(&str),
) -> Result<ContourOutput, ContourError> {
    let (w, h) = img.dimensions();
    let mut stages = Vec::new();
    let mut lap = |name: &str| on_step(name);
    let seed = match p.seed_px {
        Some(s) => {
            if !(s[0] >= 0.0 && s[1] >= 0.0 && s[0] < w as f64 && s[1] < h as f64) {
                return Err(ContourError::SeedOutsideBlock {
                    col: s[0],
                    row: s[1],
                    reason: format!("it is outside the {w} x {h} image"),
                });
            }
            s
        }
        None => super::detect_block(img, &p.robust)?.seed_px,
    };
    lap("seed");
    let eq = equalize(img);
    if p.debug_images {
        stages.push(("equalized".to_string(), draw::rgbf_to_u8(&eq)));
    }
    let inv = invert(&eq);
    drop(eq);
    if p.debug_images {
        stages.push(("inverted".to_string(), draw::rgbf_to_u8(&inv)));
    }
    lap("equalize_invert");
    let bg = remove_background(&inv, p.blue_min);
    drop(inv);
    if p.debug_images {
        stages.push(("background_removed".to_string(), draw::rgbf_to_u8(&bg)));
    }
    lap("background");
    let g = to_gray(&bg);
    drop(bg);
    let s = sobel(&g);
    drop(g);
    if p.debug_images {
        let max = s.as_raw().iter().cloned().fold(0f32, f32::max).max(1e-6);
        stages.push(("sobel".to_string(), draw::gray_to_rgb(&s, 0.0, max, true)));
    }
    lap("sobel");
    let seed_u = (seed[0].round() as u32, seed[1].round() as u32);
    let flood = flood_fill(&s, seed_u, p.flood_tolerance);
    drop(s);
    let filled = flood.as_raw().iter().filter(|&&v| v > 0).count();
    lap("flood");
    let mut gray = gray_of(img);
    for (v, &f) in gray.iter_mut().zip(flood.as_raw()) {
        if f > 0 {
            *v = 1.0;
        }
    }
    let gs = gaussian(&gray, p.gaussian_sigma);
    drop(gray);
    if p.debug_images {
        stages.push((
            "flood_gaussian".to_string(),
            draw::gray_to_rgb(&gs, 0.0, 1.0, false),
        ));
    }
    lap("gaussian");
    let contours = marching_squares(&gs, p.contour_level);
    drop(gs);
    let best = contours
        .into_iter()
        .filter(|c| point_in_polygon(seed, c))
        .map(|c| {
            let a = -super::signed_area_image(&c);
            (a, c)
        })
        .filter(|(a, _)| *a > 0.0)
        .max_by(|a, b| a.0.partial_cmp(&b.0).unwrap_or(std::cmp::Ordering::Equal));
    let Some((area, poly)) = best else {
        return Err(ContourError::PaperChain {
            reason: format!(
                "no iso-contour at level {} encloses the seed ({:.0}, {:.0}) (flood fill with tolerance {} covered {} px)",
                p.contour_level, seed[0], seed[1], p.flood_tolerance, filled
            ),
        });
    };
    if area < 0.001 * (w as f64 * h as f64) {
        return Err(ContourError::PaperChain {
            reason: format!(
                "the contour around the seed encloses only {area:.0} px^2 (flood fill with tolerance {} covered {filled} px): the block was not segmented",
                p.flood_tolerance
            ),
        });
    }
    lap("marching_squares");
    let pixel = PixelContour::new(poly);
    let (mut b, mut rmin) = ([f64::INFINITY, f64::INFINITY, 0f64, 0f64], f64::INFINITY);
    for q in &pixel.points {
        b[0] = b[0].min(q[0]);
        b[1] = b[1].min(q[1]);
        b[2] = b[2].max(q[0]);
        b[3] = b[3].max(q[1]);
        rmin = rmin.min(q[1]);
    }
    if p.debug_images {
        let mut im = img.clone();
        draw::polyline(&mut im, &pixel.points, [255, 60, 0], true);
        draw::cross(&mut im, seed, 6.0, [0, 255, 0]);
        stages.push(("contour".to_string(), im));
    }
    let bbox = [
        b[0].floor().max(0.0) as u32,
        b[1].floor().max(0.0) as u32,
        b[2].ceil().min(w as f64 - 1.0) as u32,
        b[3].ceil().min(h as f64 - 1.0) as u32,
    ];
    Ok(ContourOutput {
        pixel,
        stages,
        stage_wall_s: Vec::new(),
        block_mask_bbox: bbox,
        top_y_px: p.top_y_px.unwrap_or(rmin),
        top_slope: 0.0,
        top_col_px: 0.5 * (b[0] + b[2]),
        seed_px: seed,
        edge_se_px: Vec::new(),
        edge_se_corr_px: f64::NAN,
    })
}
