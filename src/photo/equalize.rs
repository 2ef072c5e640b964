//! Histogram equalization (Section 2.5.1, first step; Fig. 9a -> input of 9b).

use super::RgbF32;
use image::RgbImage;

/// Global histogram equalization, as scikit-image's `exposure.equalize_hist`
/// applied to the photo (the paper's reference [24]): one histogram of all
/// channel values (256 bins), every value `v` mapped to the cumulative
/// fraction `cdf(v) = #{values <= v} / #{values}`. Pooling the three channels
/// keeps their order (a yellowish pixel stays yellowish), so that after
/// [`super::invert`] the dark yellowish board turns into shades of blue as in
/// Fig. 9b. Output channels are in `(0, 1]`.
pub fn equalize(img: &RgbImage) -> RgbF32 {
    let mut hist = [0u64; 256];
    for &v in img.as_raw() {
        hist[v as usize] += 1;
    }
    let total = img.as_raw().len().max(1) as f64;
    let mut cdf = [0f32; 256];
    let mut acc = 0u64;
    for (i, &h) in hist.iter().enumerate() {
        acc += h;
        cdf[i] = (acc as f64 / total) as f32;
    }
    let (w, h) = img.dimensions();
    let data = img.as_raw().iter().map(|&v| cdf[v as usize]).collect();
    RgbF32::from_raw(w, h, data).expect("size matches")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn equalized_values_are_the_cumulative_fractions() {
        // 4 pixels x 3 channels = 12 values: six 10s, three 50s, three 200s.
        let mut img = RgbImage::new(2, 2);
        img.put_pixel(0, 0, image::Rgb([10, 10, 10]));
        img.put_pixel(1, 0, image::Rgb([10, 10, 10]));
        img.put_pixel(0, 1, image::Rgb([50, 50, 50]));
        img.put_pixel(1, 1, image::Rgb([200, 200, 200]));
        let e = equalize(&img);
        assert!((e.get_pixel(0, 0)[0] - 0.5).abs() < 1e-6);
        assert!((e.get_pixel(0, 1)[1] - 0.75).abs() < 1e-6);
        assert!((e.get_pixel(1, 1)[2] - 1.0).abs() < 1e-6);
    }

    #[test]
    fn equalization_flattens_the_histogram_of_a_ramp_with_gaps() {
        // Values 0, 4, 8, ... 252 equally often: the cdf is uniform.
        let mut img = RgbImage::new(64, 1);
        for c in 0..64 {
            let v = (c * 4) as u8;
            img.put_pixel(c, 0, image::Rgb([v, v, v]));
        }
        let e = equalize(&img);
        for c in 0..64u32 {
            let expect = (c + 1) as f32 / 64.0;
            assert!((e.get_pixel(c, 0)[0] - expect).abs() < 1e-6);
        }
    }
}
