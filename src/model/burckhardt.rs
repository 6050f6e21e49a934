//! Burckhardt's static map.

use super::numerics::sgn;
use super::params::Burckhardt;

/// `μ(s) = c1 (1 − e^(−c2 s)) − c3 s` for `s ≥ 0`, extended oddly to signed slip.
#[inline]
pub fn mu(p: &Burckhardt, s: f64) -> f64 {
    let a = s.abs();
    sgn(s) * (p.c1 * -(-p.c2 * a).exp_m1() - p.c3 * a)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn burckhardt_dry_asphalt_peaks_near_0_17() {
        let p = Burckhardt::DRY_ASPHALT;
        // dμ/ds = c1 c2 e^(−c2 s) − c3 = 0  →  s* = ln(c1 c2 / c3) / c2
        let s_star = (p.c1 * p.c2 / p.c3).ln() / p.c2;
        assert!((s_star - 0.1700).abs() < 5e-4, "{s_star}");
        let peak = mu(&p, s_star);
        for i in 0..=1000 {
            assert!(mu(&p, f64::from(i) / 1000.0) <= peak + 1e-15);
        }
        assert!((mu(&p, -0.2) + mu(&p, 0.2)).abs() < 1e-15);
        assert_eq!(mu(&p, 0.0), 0.0);
    }
}
