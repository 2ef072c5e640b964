//! Step 6 preparation: the region's bottom pulled out of a dark shadow.

use crate::photo::GrayF32;

/// Bottom of the region out of a dark shadow: per column (profile averaged
/// over 7 columns), the rubber level `R` and spread `sigma` (median and
/// median absolute deviation of the rows a quarter to an eighth of the
/// block height above the region's bottom) and the brightest value `B` within 60 px below; the onset of the
/// rise is the first row below those where the profile exceeds
/// `R + max(0.1 (B - R), 6 sigma)`. If the region reaches more than 2 px past
/// that onset (a shadow as dark as the threshold joined it), it is cut 2 px
/// below the onset, so that the edge fits start near the real edge. A clean
/// edge has its onset about one blur width inside the region's bottom and is
/// left alone.
pub(super) fn pull_bottom_out_of_shadow(
    region: &mut [bool],
    smooth: &GrayF32,
    w: usize,
    h: usize,
    top: f64,
) {
    let s = smooth.as_raw();
    let mut bottom = vec![-1i64; w];
    for r in 0..h {
        for c in 0..w {
            if region[r * w + c] {
                bottom[c] = r as i64;
            }
        }
    }
    let prof = |r: i64, c: usize| -> f64 {
        let (c0, c1) = (c.saturating_sub(3), (c + 3).min(w - 1));
        (c0..=c1)
            .map(|cc| s[r as usize * w + cc] as f64)
            .sum::<f64>()
            / (c1 - c0 + 1) as f64
    };
    for c in 0..w {
        let b = bottom[c];
        // Inside rows: a quarter to an eighth of the block height above b.
        let l_in = ((b as f64 - top) * 0.25) as i64;
        if b < 0 || l_in < 16 || b + 1 >= h as i64 {
            continue;
        }
        let mut inside: Vec<f64> = (b - l_in..=b - l_in / 2).map(|r| prof(r, c)).collect();
        inside.sort_by(|x, y| x.partial_cmp(y).unwrap_or(std::cmp::Ordering::Equal));
        let rr = inside[inside.len() / 2];
        let mut dev: Vec<f64> = inside.iter().map(|v| (v - rr).abs()).collect();
        dev.sort_by(|x, y| x.partial_cmp(y).unwrap_or(std::cmp::Ordering::Equal));
        let sigma = crate::photo::MAD_TO_SD * dev[dev.len() / 2];
        let lo_end = (b + 60).min(h as i64 - 1);
        let bb = (b..=lo_end)
            .map(|r| prof(r, c))
            .fold(f64::NEG_INFINITY, f64::max);
        if bb <= rr {
            continue;
        }
        let thr = rr + (0.1 * (bb - rr)).max(6.0 * sigma);
        if let Some(onset) = (b - l_in / 2..=lo_end).find(|&r| prof(r, c) > thr) {
            if onset + 2 < b {
                for r in (onset + 2 + 1) as usize..=b as usize {
                    region[r * w + c] = false;
                }
            }
        }
    }
}
