//! Small numerically careful helpers shared by the closed forms.
//!
//! The distributed steady state (12) and the matched κ of the average lumped model contain
//! `(1 − e^(−x))/x` and `(x − 1 + e^(−x))/x²`, which lose every digit at small `x` when written
//! naively. These helpers evaluate them to full precision on `[0, ∞]`.

/// Below this argument the `φ₂` series is used instead of the direct formula, whose cancellation
/// costs about `2ε/x` relative.
const PHI2_SERIES_BELOW: f64 = 1.0;
/// Terms of the `φ₂` series: the first omitted one is below `1/18! ≈ 1.6e-16` on `[0, 1)`.
const PHI2_SERIES_TERMS: u32 = 16;

/// `φ₁(x) = (1 − e^(−x)) / x`, with `φ₁(0) = 1` and `φ₁(∞) = 0`. Defined for `x ≥ 0`.
#[inline]
pub fn phi1(x: f64) -> f64 {
    if x == 0.0 {
        1.0
    } else if x.is_infinite() {
        0.0
    } else {
        -(-x).exp_m1() / x
    }
}

/// `φ₂(x) = (x − 1 + e^(−x)) / x²`, with `φ₂(0) = 1/2` and `φ₂(∞) = 0`. Defined for `x ≥ 0`.
#[inline]
pub fn phi2(x: f64) -> f64 {
    if x < PHI2_SERIES_BELOW {
        // Σ_k (−x)^k / (k + 2)!, by Horner from the last term
        // = (1/2)(1 − (x/3)(1 − (x/4)(1 − …)))
        let mut t = 1.0;
        for j in (1..PHI2_SERIES_TERMS).rev() {
            t = 1.0 - x * t / f64::from(j + 2);
        }
        t / 2.0
    } else if x.is_infinite() {
        0.0
    } else {
        let q = -(-x).exp_m1();
        (x - q) / (x * x)
    }
}

/// The sign of `x` as `−1, 0, +1` (unlike `f64::signum`, zero maps to zero).
#[inline]
pub fn sgn(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `φ₁` and `φ₂` by a long series in exact-ish arithmetic, for comparison.
    fn series(x: f64, skip: u32) -> f64 {
        // Σ_{k≥0} (−x)^k / (k + skip)!  (skip = 1 gives φ₁, skip = 2 gives φ₂)
        let mut term = 1.0;
        for j in 1..=skip {
            term /= f64::from(j);
        }
        let mut sum = 0.0;
        for k in 0..60 {
            sum += term;
            term *= -x / f64::from(k + skip + 1);
        }
        sum
    }

    #[test]
    fn phi_functions_match_their_series_and_limits() {
        for &x in &[
            0.0, 1e-12, 1e-8, 1e-4, 5e-3, 0.0101, 0.1, 0.5, 0.999, 1.0, 1.001, 3.0,
        ] {
            let (p1, p2) = (phi1(x), phi2(x));
            assert!((p1 - series(x, 1)).abs() <= 4e-16, "phi1({x}) = {p1}");
            assert!((p2 - series(x, 2)).abs() <= 4e-16, "phi2({x}) = {p2}");
        }
        assert_eq!(phi1(f64::INFINITY), 0.0);
        assert_eq!(phi2(f64::INFINITY), 0.0);
        assert!((phi2(1e9) / (1e-9 - 1e-18) - 1.0).abs() < 1e-15);
    }

    #[test]
    fn sgn_of_zero_is_zero() {
        assert_eq!(sgn(0.0), 0.0);
        assert_eq!(sgn(-0.0), 0.0);
        assert_eq!(sgn(-3.0), -1.0);
        assert_eq!(sgn(2.0), 1.0);
    }
}
