//! Colour inversion (Section 2.5.1, Fig. 9b).

use super::RgbF32;

/// Colour-space inversion `v -> 1 - v` of every channel (Fig. 9b): the black
/// block turns white, the dark yellowish board blue.
pub fn invert(img: &RgbF32) -> RgbF32 {
    let (w, h) = img.dimensions();
    let data = img.as_raw().iter().map(|&v| 1.0 - v).collect();
    RgbF32::from_raw(w, h, data).expect("size matches")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inversion_maps_each_channel_to_one_minus_value_and_is_an_involution() {
        let img = RgbF32::from_raw(2, 1, vec![0.0, 0.25, 1.0, 0.5, 0.9, 0.1]).unwrap();
        let inv = invert(&img);
        let expect = [1.0, 0.75, 0.0, 0.5, 0.1, 0.9];
        for (v, e) in inv.as_raw().iter().zip(expect) {
            assert!((v - e).abs() < 1e-6);
        }
        for (v, e) in invert(&inv).as_raw().iter().zip(img.as_raw()) {
            assert!((v - e).abs() < 1e-6);
        }
    }
}
