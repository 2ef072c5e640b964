//! The crate's one deterministic pseudo-random generator.
//!
//! SplitMix64 (Steele, Lea & Flood 2014) is written out here instead of adding
//! a crate: the generator only has to be reproducible across platforms and
//! releases (the committed samples must regenerate byte for byte), fast, and
//! of decent statistical quality for textures, sensor noise, RANSAC samples
//! and test data; SplitMix64 is twelve lines and has no version drift. Every
//! stage may use it (it depends on nothing).
//!
//! Two ways to start a stream, the same generator afterwards:
//! - [`Rng::new`] / [`Rng::derive`] hash the seed first, so that nearby seeds
//!   (1, 2, 3 ...) and (seed, stream) pairs give unrelated streams (the
//!   synthetic scenes);
//! - [`Rng::from_state`] starts from the raw state, as the reference
//!   SplitMix64 does: the first output is `mix64(state + 0x9E37_79B9_7F4A_7C15)`
//!   (RANSAC, ORB's sampling pattern, noisy test data).

/// The SplitMix64 finaliser: a bijective 64-bit mixing function, also used as
/// the lattice hash of the synthetic scenes' procedural textures.
#[inline]
pub fn mix64(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// The SplitMix64 increment (2^64 / golden ratio, odd).
const GOLDEN_GAMMA: u64 = 0x9E37_79B9_7F4A_7C15;

/// SplitMix64 stream.
#[derive(Debug, Clone)]
pub struct Rng {
    state: u64,
}

impl Rng {
    /// A stream for `seed` (hashed, see the module documentation).
    pub fn new(seed: u64) -> Self {
        Rng::from_state(mix64(seed ^ 0x6A09_E667_F3BC_C909))
    }

    /// An independent stream for (`seed`, `stream`), e.g. one per photo or
    /// per purpose, so that adding draws to one purpose does not shift another.
    pub fn derive(seed: u64, stream: u64) -> Self {
        Rng::new(mix64(
            seed ^ mix64(stream.wrapping_add(0x3C6E_F372_FE94_F82B)),
        ))
    }

    /// The stream that starts from the raw SplitMix64 `state` (no hashing).
    pub fn from_state(state: u64) -> Self {
        Rng { state }
    }

    /// Next 64 random bits.
    #[inline]
    pub fn next_u64(&mut self) -> u64 {
        self.state = self.state.wrapping_add(GOLDEN_GAMMA);
        mix64(self.state)
    }

    /// Uniform in [0, 1): the top 53 bits of the next draw, times 2^-53.
    #[inline]
    pub fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// Uniform in [a, b).
    #[inline]
    pub fn range(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.uniform()
    }

    /// Uniform integer in [0, n), as `floor(uniform() n)`.
    #[inline]
    pub fn below(&mut self, n: usize) -> usize {
        ((self.uniform() * n as f64) as usize).min(n.saturating_sub(1))
    }

    /// Integer in [0, n) as the remainder `next_u64() mod n` (bias below
    /// n / 2^64, immaterial for the small n of sample indices).
    #[inline]
    pub fn below_mod(&mut self, n: usize) -> usize {
        (self.next_u64() % n as u64) as usize
    }

    /// Standard normal deviate (Box-Muller, exact).
    pub fn normal(&mut self) -> f64 {
        let u1 = 1.0 - self.uniform();
        let u2 = self.uniform();
        (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
    }

    /// Approximately standard normal deviate from one 64-bit draw: the sum of
    /// four 16-bit uniforms (Irwin-Hall, n = 4), centred and scaled to unit
    /// variance. Tails end at +-3.46 sigma and the kurtosis is 2.7 instead of
    /// 3; that is immaterial for sensor noise and four times cheaper than
    /// Box-Muller, which matters at 26 million samples per 8 MP photo.
    #[inline]
    pub fn normal_fast(&mut self) -> f32 {
        let r = self.next_u64();
        let s = (r & 0xFFFF) + ((r >> 16) & 0xFFFF) + ((r >> 32) & 0xFFFF) + (r >> 48);
        // mean 4 * 32767.5, variance 4 * (65536^2 - 1) / 12
        (s as f32 - 131_070.0) * (1.0 / 37_837.23)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn moments_of_the_deviates() {
        let mut r = Rng::new(7);
        let n = 200_000;
        let (mut s1, mut s2, mut f1, mut f2, mut u1) = (0.0, 0.0, 0.0, 0.0, 0.0);
        for _ in 0..n {
            let z = r.normal();
            s1 += z;
            s2 += z * z;
            let f = r.normal_fast() as f64;
            f1 += f;
            f2 += f * f;
            u1 += r.uniform();
        }
        let n = n as f64;
        assert!((s1 / n).abs() < 0.01 && (s2 / n - 1.0).abs() < 0.01);
        assert!((f1 / n).abs() < 0.01 && (f2 / n - 1.0).abs() < 0.01);
        assert!((u1 / n - 0.5).abs() < 0.005);
        let a: Vec<u64> = (0..4).map(|_| Rng::new(1).next_u64()).collect();
        assert!(a.iter().all(|&x| x == a[0]));
        assert_ne!(Rng::new(1).next_u64(), Rng::new(2).next_u64());
        assert_ne!(Rng::derive(1, 0).next_u64(), Rng::derive(1, 1).next_u64());
    }

    /// The raw-state stream is the reference SplitMix64: the first outputs
    /// for state 1234567 of Vigna's `splitmix64.c`.
    #[test]
    fn raw_state_stream_is_the_reference_splitmix64() {
        let mut r = Rng::from_state(1_234_567);
        let v: Vec<u64> = (0..3).map(|_| r.next_u64()).collect();
        assert_eq!(
            v,
            [
                6_457_827_717_110_365_317,
                3_203_168_211_198_807_973,
                9_817_491_932_198_370_423
            ]
        );
        let mut r = Rng::from_state(9);
        let mut s = Rng::from_state(9);
        assert_eq!(r.below_mod(10), (s.next_u64() % 10) as usize);
        assert!((0..1000).all(|_| r.below(7) < 7 && r.below_mod(7) < 7));
    }
}
