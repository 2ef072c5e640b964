//! Small statistics helpers: permutations, correlation, χ² tail.

use crate::rng::Rng;

/// Fisher-Yates shuffle of `0..n` into `out`.
pub fn permutation(rng: &mut Rng, n: usize, out: &mut Vec<usize>) {
    out.clear();
    out.extend(0..n);
    for i in (1..n).rev() {
        let j = rng.below(i + 1);
        out.swap(i, j);
    }
}

/// Pearson correlation of `a` and `b` (0 when either is constant).
pub fn correlation(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len() as f64;
    let ma = a.iter().sum::<f64>() / n;
    let mb = b.iter().sum::<f64>() / n;
    let (mut sab, mut saa, mut sbb) = (0.0, 0.0, 0.0);
    for (x, y) in a.iter().zip(b) {
        sab += (x - ma) * (y - mb);
        saa += (x - ma) * (x - ma);
        sbb += (y - mb) * (y - mb);
    }
    if saa <= 0.0 || sbb <= 0.0 {
        0.0
    } else {
        sab / (saa * sbb).sqrt()
    }
}

/// Upper tail P(χ²_k ≥ x) by the Wilson-Hilferty cube-root normal
/// approximation (good to about 0.01 in p for k ≥ 3).
pub fn chi2_upper_tail(x: f64, k: f64) -> f64 {
    let z = ((x / k).cbrt() - (1.0 - 2.0 / (9.0 * k))) / (2.0 / (9.0 * k)).sqrt();
    0.5 * erfc(z / std::f64::consts::SQRT_2)
}

/// Complementary error function (Numerical Recipes `erfcc`, relative
/// error below 1.2e-7).
pub fn erfc(x: f64) -> f64 {
    let z = x.abs();
    let t = 1.0 / (1.0 + 0.5 * z);
    let r = t
        * (-z * z - 1.265_512_23
            + t * (1.000_023_68
                + t * (0.374_091_96
                    + t * (0.096_784_18
                        + t * (-0.186_288_06
                            + t * (0.278_868_07
                                + t * (-1.135_203_98
                                    + t * (1.488_515_87
                                        + t * (-0.822_152_23 + t * 0.170_872_77)))))))))
            .exp();
    if x >= 0.0 {
        r
    } else {
        2.0 - r
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn chi2_tail_matches_tables() {
        // χ²_10: P(≥ 18.307) = 0.05; χ²_20: P(≥ 31.410) = 0.05.
        assert!((chi2_upper_tail(18.307, 10.0) - 0.05).abs() < 0.003);
        assert!((chi2_upper_tail(31.410, 20.0) - 0.05).abs() < 0.002);
        assert!((erfc(0.0) - 1.0).abs() < 1e-7);
        assert!((erfc(1.0) - 0.157_299_2).abs() < 1e-6);
    }

    #[test]
    fn permutation_is_a_permutation() {
        let mut rng = Rng::new(3);
        let mut p = Vec::new();
        permutation(&mut rng, 20, &mut p);
        let mut s = p.clone();
        s.sort();
        assert_eq!(s, (0..20).collect::<Vec<_>>());
    }
}
