//! Step 5 of the robust chain: particles stuck to the bottom.

use image::GrayImage;

/// Remove particles stuck to the bottom (step 5): flat 1-D opening of the
/// bottom profile with half-width `radius_px`; bumps lowered by at least
/// `min_height_px` are cut off. Returns the cleaned mask and, per column, whether
/// the column's bottom edge was occluded by a particle (with a 2 px margin).
pub fn remove_bottom_particles(
    mask: &GrayImage,
    radius_px: usize,
    min_height_px: f64,
) -> (GrayImage, Vec<bool>) {
    let (w, h) = mask.dimensions();
    let (wu, hu) = (w as usize, h as usize);
    let m = mask.as_raw();
    let mut bottom = vec![-1i64; wu];
    for r in 0..hu {
        for c in 0..wu {
            if m[r * wu + c] > 0 {
                bottom[c] = r as i64;
            }
        }
    }
    let cols: Vec<usize> = (0..wu).filter(|&c| bottom[c] >= 0).collect();
    let mut out = mask.clone();
    let mut occluded = vec![false; wu];
    if cols.is_empty() {
        return (out, occluded);
    }
    let (ca, cb) = (cols[0], *cols.last().expect("non-empty"));
    let n = cb - ca + 1;
    // Columns without region inside [ca, cb] act as very high (removed) values.
    let prof: Vec<i64> = (ca..=cb).map(|c| bottom[c].max(-1)).collect();
    let rad = radius_px.max(1);
    let ero: Vec<i64> = (0..n)
        .map(|i| {
            let (lo, hi) = (i.saturating_sub(rad), (i + rad).min(n - 1));
            *prof[lo..=hi].iter().min().expect("non-empty")
        })
        .collect();
    let opened: Vec<i64> = (0..n)
        .map(|i| {
            let (lo, hi) = (i.saturating_sub(rad), (i + rad).min(n - 1));
            *ero[lo..=hi].iter().max().expect("non-empty")
        })
        .collect();
    let diff: Vec<i64> = (0..n).map(|i| prof[i] - opened[i]).collect();
    let mut i = 0;
    let o = out.as_mut();
    while i < n {
        if diff[i] <= 0 {
            i += 1;
            continue;
        }
        let s = i;
        while i < n && diff[i] > 0 {
            i += 1;
        }
        let e = i; // run [s, e)
        let peak = diff[s..e].iter().max().copied().unwrap_or(0);
        if (peak as f64) < min_height_px {
            continue;
        }
        for (k, &op) in opened.iter().enumerate().take(e).skip(s) {
            let c = ca + k;
            for r in (op + 1).max(0) as usize..hu {
                o[r * wu + c] = 0;
            }
        }
        // Occluded: the columns where the bump is at least the minimal
        // height (not the 1 px jags of the run around it), and beyond them
        // about the bump's height, which the blurred flanks of a round
        // particle reach.
        let mut k = s;
        while k < e {
            if (diff[k] as f64) < min_height_px {
                k += 1;
                continue;
            }
            let k0 = k;
            while k < e && (diff[k] as f64) >= min_height_px {
                k += 1;
            }
            let sub_peak = diff[k0..k].iter().max().copied().unwrap_or(0);
            let margin = 2 + sub_peak.max(0) as usize;
            let (o0, o1) = ((ca + k0).saturating_sub(margin), (ca + k + margin).min(wu));
            occluded[o0..o1].iter_mut().for_each(|v| *v = true);
        }
    }
    (out, occluded)
}
