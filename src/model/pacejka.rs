//! The Pacejka "magic formula" static map, as the paper writes it in Section 2.1.

use super::params::Pacejka;

/// `μ(s) = D sin(C atan(B s − E (B s − atan(B s))))`, i.e. `F(s) = c1 sin(c2 atan(c3 s − c4 (c3 s
/// − atan(c3 s))))` with `c1 = D·Fn, c2 = C, c3 = B, c4 = E`. Odd in `s`, so a signed slip gives a
/// force signed like `v_r`.
#[inline]
pub fn mu(p: &Pacejka, s: f64) -> f64 {
    let bs = p.b * s;
    p.d * (p.c * (bs - p.e * (bs - bs.atan())).atan()).sin()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn magic_formula_is_odd_and_starts_with_slope_bcd() {
        let p = Pacejka::DRY;
        for &s in &[0.01, 0.1, 0.3, 1.0] {
            assert!((mu(&p, s) + mu(&p, -s)).abs() < 1e-15);
        }
        let h = 1e-7;
        let slope = mu(&p, h) / h;
        assert!((slope - p.b * p.c * p.d).abs() < 1e-4, "slope {slope}");
        assert_eq!(mu(&p, 0.0), 0.0);
    }
}
