//! Plausibility of a measured block (docs/photo.md, "Plausibility
//! thresholds"): a photo taken the wrong way (upside down, rotated by 90
//! degrees), at too low a resolution, or scaled with a wrong length gives a
//! contour that looks like a block but is wrong in every number. Each check
//! has a stated threshold and names the value it found.

use crate::polygon::Contour;

/// Plausible length of a tread block, mm. Tyre tread blocks are 10-60 mm
/// long and laboratory specimens of a linear friction tester are of the
/// same size (the paper's: 30 mm); below 2 mm a block is not a block (a
/// length in cm or m by mistake), above 200 mm it does not fit the
/// tester's holder (a length in µm or a typing error such as 1e9).
pub const BLOCK_LENGTH_RANGE_MM: [f64; 2] = [2.0, 200.0];

/// Fewest pixels per mm of a photo. Below it the 0.4-0.7 mm rounded edges
/// of a worn block are 2-3.5 px and a 0.1 mm wear depth is under half a
/// pixel; a 60 x 40 px photo of the sample block (1.2 px/mm) lost 12.6 % of
/// its area. The bundled and generated photos are 20-60 px/mm.
pub const MIN_PX_PER_MM: f64 = 5.0;

/// Largest height / length of a block. Tread blocks are longer than high
/// (the paper: 30 x 11.2 mm; the height is limited to 10-12 mm to limit
/// distortion); a block measured 78 mm high for 30 mm long is a photo
/// rotated by 90 degrees, whose "length" is the block's height.
pub const MAX_HEIGHT_TO_LENGTH: f64 = 1.5;

/// Depth below the top line, as a share of the block height, at which the
/// width of the glued top is measured ([`MAX_TOP_CORNER_DEFICIT`]).
pub const TOP_CORNER_DEPTH_FRACTION: f64 = 0.01;

/// Largest shortfall of the block's width at [`TOP_CORNER_DEPTH_FRACTION`]
/// below the top line, against its full width (the widest row between 5 and
/// 95 % of the height). The top is glued to the mount, so its corners are
/// square and cannot wear: 0.6-0.7 % on the bundled photos (the walls' lean).
/// An upside-down photo puts the worn face, with its rounded edges, at the
/// top: 3.5-10.6 % on the same photos rotated by 180 degrees.
pub const MAX_TOP_CORNER_DEFICIT: f64 = 0.02;

/// Largest relative difference between a measured block height and the
/// `[block] height_mm` of `campaign.toml`. A worn block is lower by the
/// wear (0.05-1 mm of an 11 mm block, under 10 %); a difference above 25 %
/// is another block, or a length that scales the photo wrongly.
pub const MAX_HEIGHT_DEVIATION: f64 = 0.25;

/// Width of a closed contour along the horizontal line at `y` (extreme
/// crossings), 0 if the line misses it.
fn width_at(c: &Contour, y: f64) -> f64 {
    let p = &c.points;
    let n = p.len();
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for i in 0..n {
        let (a, b) = (p[i], p[(i + 1) % n]);
        if (a[1] - y) * (b[1] - y) < 0.0 {
            let x = a[0] + (y - a[1]) * (b[0] - a[0]) / (b[1] - a[1]);
            lo = lo.min(x);
            hi = hi.max(x);
        }
    }
    if hi > lo {
        hi - lo
    } else {
        0.0
    }
}

/// Shortfall of the width at [`TOP_CORNER_DEPTH_FRACTION`] of the height
/// below the top of a levelled contour, as a share of its full width.
pub fn top_corner_deficit(c: &Contour) -> f64 {
    let b = c.bbox();
    let h = b[3] - b[1];
    if h.is_nan() || h <= 0.0 {
        return 0.0;
    }
    let full = (5..=95)
        .map(|k| width_at(c, b[3] - h * k as f64 / 100.0))
        .fold(0.0, f64::max);
    if full.is_nan() || full <= 0.0 {
        return 0.0;
    }
    1.0 - width_at(c, b[3] - TOP_CORNER_DEPTH_FRACTION * h) / full
}

/// The measured `length_mm` is a plausible block length.
pub fn check_length(length_mm: f64) -> Result<(), String> {
    let [lo, hi] = BLOCK_LENGTH_RANGE_MM;
    if !(length_mm.is_finite() && length_mm > 0.0) {
        return Err("must be a positive number of mm".into());
    }
    if !(lo..=hi).contains(&length_mm) {
        return Err(format!(
            "{length_mm} mm is outside the plausible block length {lo}..{hi} mm; give the block's measured length in mm"
        ));
    }
    Ok(())
}

/// Check a block contour in mm (levelled, y = 0 at the top line) scaled at
/// `px_per_mm`: resolution, aspect ratio, orientation of the glued top.
/// The error says what was found, the threshold and what to do.
pub fn check_block(c: &Contour, px_per_mm: f64) -> Result<(), String> {
    if px_per_mm.is_nan() || px_per_mm < MIN_PX_PER_MM {
        return Err(format!(
            "the block is imaged at {px_per_mm:.3} px/mm, below the minimum of {MIN_PX_PER_MM} px/mm: \
             its edges and the wear are not resolved; take the photo closer or at a higher resolution \
             (or check --length-mm)"
        ));
    }
    let b = c.bbox();
    let (l, h) = (b[2] - b[0], b[3] - b[1]);
    if h.is_nan() || h > MAX_HEIGHT_TO_LENGTH * l {
        return Err(format!(
            "the block measures {l:.2} mm long and {h:.2} mm high (height / length {:.2}, limit {MAX_HEIGHT_TO_LENGTH}): \
             a tread block is longer than high, so the photo is probably rotated by 90 degrees; \
             rotate it so that the glued top is up and the worn face down",
            h / l
        ));
    }
    let d = top_corner_deficit(c);
    if d > MAX_TOP_CORNER_DEFICIT {
        return Err(format!(
            "the top corners of the block are rounded: {:.1} % of its width is missing {:.3} mm below the top line \
             (limit {:.0} %; a glued top has square corners): the photo is probably upside down, with the worn face \
             where the glued top should be; rotate it by 180 degrees",
            100.0 * d,
            TOP_CORNER_DEPTH_FRACTION * h,
            100.0 * MAX_TOP_CORNER_DEFICIT
        ));
    }
    Ok(())
}

/// Compare a measured block height with the campaign's `height_mm`.
pub fn check_height(measured_mm: f64, campaign_mm: f64) -> Result<(), String> {
    let dev = (measured_mm - campaign_mm) / campaign_mm;
    if dev.is_nan() || dev.abs() > MAX_HEIGHT_DEVIATION {
        return Err(format!(
            "the block measures {measured_mm:.2} mm high, campaign.toml [block] height_mm = {campaign_mm} \
             ({:+.0} %, limit +-{:.0} %): another block, or a block length that scales the photo wrongly; \
             check the photo and block_length_mm",
            100.0 * dev,
            100.0 * MAX_HEIGHT_DEVIATION
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A block `l` x `h` with the bottom corners rounded by `r`, top at y = 0.
    fn block(l: f64, h: f64, r: f64, upside_down: bool) -> Contour {
        let mut pts = Vec::new();
        let arc = |cx: f64, cy: f64, a0: f64, pts: &mut Vec<[f64; 2]>| {
            for k in 0..=16 {
                let a = a0 + std::f64::consts::FRAC_PI_2 * k as f64 / 16.0;
                pts.push([cx + r * a.cos(), cy + r * a.sin()]);
            }
        };
        pts.push([0.0, 0.0]);
        arc(r, -h + r, std::f64::consts::PI, &mut pts);
        arc(l - r, -h + r, 1.5 * std::f64::consts::PI, &mut pts);
        pts.push([l, 0.0]);
        if upside_down {
            for p in &mut pts {
                p[1] = -h - p[1];
            }
            pts.reverse();
        }
        Contour::new(pts)
    }

    #[test]
    fn a_glued_top_passes_and_an_upside_down_block_is_refused() {
        let up = block(30.0, 11.2, 1.0, false);
        assert!(top_corner_deficit(&up) < 1e-9);
        assert!(check_block(&up, 25.0).is_ok());
        let down = block(30.0, 11.2, 1.0, true);
        let d = top_corner_deficit(&down);
        assert!(d > MAX_TOP_CORNER_DEFICIT, "{d}");
        let e = check_block(&down, 25.0).unwrap_err();
        assert!(e.contains("upside down") && e.contains("limit 2 %"), "{e}");
    }

    #[test]
    fn rotated_tiny_and_mis_scaled_blocks_are_refused() {
        // 90 degrees: 30 mm "long" and 78 mm high.
        let e = check_block(&block(30.0, 78.9, 0.5, false), 9.5).unwrap_err();
        assert!(
            e.contains("rotated by 90") && e.contains("78.90 mm high"),
            "{e}"
        );
        let e = check_block(&block(30.0, 11.2, 0.5, false), 1.2).unwrap_err();
        assert!(
            e.contains("1.200 px/mm") && e.contains("minimum of 5"),
            "{e}"
        );
        assert!(check_block(&block(30.0, 11.2, 0.5, false), 20.0).is_ok());
        assert!(check_length(1e9).unwrap_err().contains("2..200 mm"));
        assert!(check_length(0.03).is_err());
        assert!(check_length(30.0).is_ok());
        assert!(check_height(11.2, 11.245).is_ok());
        assert!(check_height(10.4, 11.245).is_ok());
        assert!(check_height(29.5, 11.245)
            .unwrap_err()
            .contains("limit +-25 %"));
    }
}
