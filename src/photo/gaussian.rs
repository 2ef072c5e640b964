//! Gaussian filter with a full-width kernel (Section 2.5.1, sigma 0.9).

use super::GrayF32;

/// Normalised 1-D Gaussian kernel of standard deviation `sigma` px with radius
/// `ceil(4 sigma)` (at least 1): "full width", the truncation of
/// scikit-image's `gaussian` (`truncate = 4`), where the dropped tail is below
/// 4e-4 of the peak. (`imageproc::filter::gaussian_blur_f32` truncates at
/// 2 sigma, which cuts 5 % of the weight; hence this kernel.)
pub fn gaussian_kernel(sigma: f32) -> Vec<f32> {
    let r = (4.0 * sigma).ceil().max(1.0) as i32;
    let mut k: Vec<f32> = (-r..=r)
        .map(|i| (-(i * i) as f32 / (2.0 * sigma * sigma)).exp())
        .collect();
    let s: f32 = k.iter().sum();
    k.iter_mut().for_each(|v| *v /= s);
    k
}

/// Separable Gaussian filter (Section 2.5.1, paper sigma = 0.9 px) with the
/// kernel of [`gaussian_kernel`]; borders by repeating the edge pixel
/// (scikit-image's `mode = 'nearest'`). `sigma <= 0` returns a copy.
pub fn gaussian(img: &GrayF32, sigma: f32) -> GrayF32 {
    if sigma <= 0.0 {
        return img.clone();
    }
    let (w, h) = img.dimensions();
    let (wu, hu) = (w as usize, h as usize);
    let k = gaussian_kernel(sigma);
    let r = k.len() / 2;
    let src = img.as_raw();
    // Horizontal pass through a padded line buffer.
    let mut tmp = vec![0f32; wu * hu];
    let mut line = vec![0f32; wu + 2 * r];
    for y in 0..hu {
        let row = &src[y * wu..(y + 1) * wu];
        for (i, v) in line.iter_mut().enumerate() {
            let x = (i as i64 - r as i64).clamp(0, wu as i64 - 1) as usize;
            *v = row[x];
        }
        // Tap-major order (each output still sums its taps in the order
        // j = 0, 1, ..., so the result is the same to the bit), which lets
        // the inner loop run over contiguous pixels.
        let o = &mut tmp[y * wu..(y + 1) * wu];
        for (j, &kv) in k.iter().enumerate() {
            for (ov, &v) in o.iter_mut().zip(&line[j..j + wu]) {
                *ov += kv * v;
            }
        }
    }
    // Vertical pass: accumulate whole rows (cache friendly).
    let mut out = vec![0f32; wu * hu];
    for y in 0..hu {
        let o = &mut out[y * wu..(y + 1) * wu];
        for (j, &kv) in k.iter().enumerate() {
            let yy = (y as i64 + j as i64 - r as i64).clamp(0, hu as i64 - 1) as usize;
            let row = &tmp[yy * wu..(yy + 1) * wu];
            for (ov, &v) in o.iter_mut().zip(row) {
                *ov += kv * v;
            }
        }
    }
    GrayF32::from_raw(w, h, out).expect("size matches")
}

/// Gaussian along rows only (horizontal), edges clamped.
pub fn gaussian_rows(img: &GrayF32, sigma: f32) -> GrayF32 {
    let k = gaussian_kernel(sigma);
    let r = (k.len() / 2) as i64;
    let (w, h) = (img.width() as i64, img.height() as i64);
    let s = img.as_raw();
    let mut out = vec![0f32; s.len()];
    for y in 0..h {
        let row = &s[(y * w) as usize..((y + 1) * w) as usize];
        for x in 0..w {
            let mut acc = 0.0;
            for (j, &kv) in k.iter().enumerate() {
                let xx = (x + j as i64 - r).clamp(0, w - 1);
                acc += kv * row[xx as usize];
            }
            out[(y * w + x) as usize] = acc;
        }
    }
    GrayF32::from_raw(w as u32, h as u32, out).expect("size matches")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn kernel_is_normalised_symmetric_with_radius_4_sigma() {
        let k = gaussian_kernel(0.9);
        assert_eq!(k.len(), 2 * 4 + 1);
        assert!((k.iter().sum::<f32>() - 1.0).abs() < 1e-6);
        for i in 0..4 {
            assert!((k[i] - k[8 - i]).abs() < 1e-9);
        }
        // Discrete variance close to sigma^2.
        let var: f32 = k
            .iter()
            .enumerate()
            .map(|(i, v)| v * (i as f32 - 4.0).powi(2))
            .sum();
        assert!((var - 0.81).abs() < 1e-3, "{var}");
    }

    #[test]
    fn impulse_response_is_the_outer_product_and_constants_are_kept() {
        let mut img = GrayF32::new(21, 21);
        img.put_pixel(10, 10, image::Luma([1.0]));
        let g = gaussian(&img, 1.5);
        let k = gaussian_kernel(1.5);
        let r = k.len() / 2;
        for dy in 0..k.len() {
            for dx in 0..k.len() {
                let v = g.get_pixel((10 + dx - r) as u32, (10 + dy - r) as u32)[0];
                assert!((v - k[dx] * k[dy]).abs() < 1e-7);
            }
        }
        let flat = GrayF32::from_pixel(7, 4, image::Luma([0.42]));
        assert!(gaussian(&flat, 0.9)
            .as_raw()
            .iter()
            .all(|v| (v - 0.42).abs() < 1e-6));
    }

    #[test]
    fn blurred_step_follows_the_normal_cdf() {
        // A step at x = 19.5 blurred with sigma 2: value at x is Phi((x - 19.5)/2).
        let img = GrayF32::from_fn(40, 3, |c, _| image::Luma([if c < 20 { 0.0 } else { 1.0 }]));
        let g = gaussian(&img, 2.0);
        let phi = |z: f64| 0.5 * (1.0 + erf(z / 2f64.sqrt()));
        let k = gaussian_kernel(2.0);
        let r = (k.len() / 2) as i64;
        for c in 14..26i64 {
            let v = g.get_pixel(c as u32, 1)[0] as f64;
            // Exactly the sum of the kernel weights that fall on the bright side...
            let discrete: f64 = (-r..=r)
                .filter(|j| c + j >= 20)
                .map(|j| k[(j + r) as usize] as f64)
                .sum();
            assert!((v - discrete).abs() < 1e-6, "{c}: {v} vs {discrete}");
            // ...and close to the continuous normal cdf (sampling error of the kernel).
            let expect = phi((c as f64 - 19.5) / 2.0);
            assert!((v - expect).abs() < 5e-3, "{c}: {v} vs {expect}");
        }
    }

    /// Abramowitz-Stegun 7.1.26 (|error| < 1.5e-7).
    fn erf(x: f64) -> f64 {
        let t = 1.0 / (1.0 + 0.3275911 * x.abs());
        let y = 1.0
            - (((((1.061405429 * t - 1.453152027) * t) + 1.421413741) * t - 0.284496736) * t
                + 0.254829592)
                * t
                * (-x * x).exp();
        if x >= 0.0 {
            y
        } else {
            -y
        }
    }
}
