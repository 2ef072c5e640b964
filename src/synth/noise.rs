//! Procedural textures evaluated in scene millimetres.
//!
//! Every texture is a pure function of the scene point (x, y) in mm and a
//! seed, so the board, the mount and the rubber look identical in both photos
//! up to the camera, the lighting and the sensor noise: that is what makes the
//! photo pair alignable, as a real board is.

use crate::rng::mix64;

/// Lattice hash in [-1, 1).
#[inline]
fn lattice(ix: i64, iy: i64, seed: u64) -> f32 {
    let h = mix64(
        seed ^ (ix as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15)
            ^ (iy as u64).wrapping_mul(0xC2B2_AE3D_27D4_EB4F),
    );
    (h >> 40) as f32 * (2.0 / (1u64 << 24) as f32) - 1.0
}

/// floor(x) as an integer without a libm call (baseline x86-64 has no
/// rounding instruction, and this runs tens of millions of times per photo).
#[inline]
pub fn floor_i64(x: f64) -> i64 {
    let i = x as i64;
    if (i as f64) > x {
        i - 1
    } else {
        i
    }
}

/// Value noise in [-1, 1]: hashed lattice values blended with the quintic
/// fade 6t^5 - 15t^4 + 10t^3 (C2 continuous, so no grid creases appear
/// under the edge filters of the contour stage).
#[inline]
pub fn value_noise(x: f64, y: f64, seed: u64) -> f32 {
    let ix = floor_i64(x);
    let iy = floor_i64(y);
    let xf = ix as f64;
    let yf = iy as f64;
    let tx = (x - xf) as f32;
    let ty = (y - yf) as f32;
    let fx = tx * tx * tx * (tx * (tx * 6.0 - 15.0) + 10.0);
    let fy = ty * ty * ty * (ty * (ty * 6.0 - 15.0) + 10.0);
    let a = lattice(ix, iy, seed);
    let b = lattice(ix + 1, iy, seed);
    let c = lattice(ix, iy + 1, seed);
    let d = lattice(ix + 1, iy + 1, seed);
    let ab = a + (b - a) * fx;
    let cd = c + (d - c) * fx;
    ab + (cd - ab) * fy
}

/// One octave of an anisotropic noise sum.
#[derive(Debug, Clone, Copy)]
pub struct Octave {
    /// Lattice spacing along x, mm.
    pub sx_mm: f64,
    /// Lattice spacing along y, mm.
    pub sy_mm: f64,
    /// Amplitude.
    pub amp: f32,
    /// Seed of this octave.
    pub seed: u64,
}

impl Octave {
    /// Isotropic octave.
    pub fn iso(scale_mm: f64, amp: f32, seed: u64) -> Self {
        Octave {
            sx_mm: scale_mm,
            sy_mm: scale_mm,
            amp,
            seed,
        }
    }
}

/// Sum of octaves, with each octave faded out when its finest lattice
/// spacing falls below ~3 pixels (`footprint_mm` = size of one pixel in the
/// scene). Detail the camera cannot resolve is removed before sampling
/// instead of aliasing differently in the two photos (a level-of-detail
/// pre-filter, as a lens would).
#[inline]
pub fn fbm(octaves: &[Octave], x: f64, y: f64, footprint_mm: f64) -> f32 {
    let mut s = 0.0;
    for o in octaves {
        let r = o.sx_mm.min(o.sy_mm) / footprint_mm;
        let w = ((r - 1.5) / 1.5).clamp(0.0, 1.0) as f32;
        if w > 0.0 {
            s += w * o.amp * value_noise(x / o.sx_mm, y / o.sy_mm, o.seed);
        }
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn value_noise_is_bounded_continuous_and_seeded() {
        let mut max_jump: f32 = 0.0;
        let mut prev = value_noise(0.0, 0.3, 5);
        for i in 1..10_000 {
            let x = i as f64 * 1e-3;
            let v = value_noise(x, 0.3, 5);
            assert!((-1.0..=1.0).contains(&v));
            max_jump = max_jump.max((v - prev).abs());
            prev = v;
        }
        // the quintic fade has max slope 1.875 per lattice cell, value range 2
        assert!(max_jump < 2.0 * 1.875 * 1e-3 + 1e-6, "{max_jump}");
        assert_ne!(value_noise(0.5, 0.5, 1), value_noise(0.5, 0.5, 2));
        // level of detail: an octave finer than 1.5 px is removed entirely
        let o = [Octave::iso(0.01, 1.0, 3)];
        assert_eq!(fbm(&o, 0.37, 0.21, 0.05), 0.0);
    }
}
