//! Special functions behind the t-interval and the Wilcoxon normal approximation: the
//! regularized incomplete beta function `I_x(a, b)`, the log of the gamma-function ratio
//! `Γ(a + ½)/Γ(a)` that the Student-t density needs, and the standard normal tail.
//!
//! `I_x(a, b) = x^a (1 − x)^b / (a B(a, b)) · K(x)` with `K` the continued fraction
//!
//! ```text
//!        1    d₁   d₂
//! K = ─── ─── ─── …,   d₂ₘ₊₁ = −(a + m)(a + b + m) x / ((a + 2m)(a + 2m + 1)),
//!      1+  1+  1+      d₂ₘ   = m (b − m) x / ((a + 2m − 1)(a + 2m)),
//! ```
//!
//! evaluated by the modified Lentz method; it converges fast for `x < (a + 1)/(a + b + 2)`,
//! and `I_x(a, b) = 1 − I_{1−x}(b, a)` covers the rest. Both `x` and `1 − x` are passed in, so
//! that a caller who knows `1 − x` more accurately than `1 − x` computes (the t tail:
//! `1 − x = t²/(ν + t²)`) loses nothing.
//!
//! For large arguments `ln Γ(a + ½) − ln Γ(a)` is not taken as the difference of two large
//! `lgamma` values (which would lose `|ln Γ(a)|·ε`, about 1e-11 at `a = 5000`) but from
//! Stirling's series term by term (see [`ln_gamma_half_ratio`]).

/// `ln Γ(a + ½) − ln Γ(a)` for `a > 0`, to about 1e-16 relative.
///
/// For `a ≥ 20` it uses Stirling's series `ln Γ(z) = (z − ½) ln z − z + ½ ln 2π + Σ B₂ₖ /
/// (2k(2k − 1) z^{2k−1})` for both arguments, with the leading terms combined as
/// `a·ln(1 + 1/(2a)) + ½ ln a − ½` (computed with `ln_1p`), so that nothing large cancels;
/// below it, `lgamma(a + ½) − lgamma(a)`, whose values are small enough not to lose digits.
pub fn ln_gamma_half_ratio(a: f64) -> f64 {
    if a < 20.0 {
        return libm::lgamma(a + 0.5) - libm::lgamma(a);
    }
    // Stirling corrections 1/(12z) − 1/(360z³) + 1/(1260z⁵) − 1/(1680z⁷) + 1/(1188z⁹)
    let series = |z: f64| {
        let z2 = z * z;
        (1.0 / 12.0
            - (1.0 / 360.0 - (1.0 / 1260.0 - (1.0 / 1680.0 - 1.0 / (1188.0 * z2)) / z2) / z2) / z2)
            / z
    };
    // (a)·ln(a + ½) − (a − ½)·ln a − ½ = a·ln(1 + 1/(2a)) + ½ ln a − ½
    let lead = a * (0.5 / a).ln_1p() - 0.5 + 0.5 * a.ln();
    lead + (series(a + 0.5) - series(a))
}

/// `ln B(a, b) = ln Γ(a) + ln Γ(b) − ln Γ(a + b)`, accurate for large `a` when `b = ½` (the
/// Student-t case) through [`ln_gamma_half_ratio`].
fn ln_beta(a: f64, b: f64) -> f64 {
    const LN_SQRT_PI: f64 = 0.572_364_942_924_700_1; // ln Γ(½)
    if b == 0.5 {
        LN_SQRT_PI - ln_gamma_half_ratio(a)
    } else if a == 0.5 {
        LN_SQRT_PI - ln_gamma_half_ratio(b)
    } else {
        libm::lgamma(a) + libm::lgamma(b) - libm::lgamma(a + b)
    }
}

/// The continued fraction `K` of `I_x(a, b)` (modified Lentz); `None` if it has not converged
/// after 100 000 terms (it does, in `O(√max(a, b))` terms, for the `x` it is called with).
fn beta_continued_fraction(a: f64, b: f64, x: f64) -> Option<f64> {
    const TINY: f64 = 1e-300;
    const EPS: f64 = 1e-16;
    let guard = |v: f64| if v.abs() < TINY { TINY } else { v };
    let (qab, qap, qam) = (a + b, a + 1.0, a - 1.0);
    let mut c = 1.0;
    let mut d = 1.0 / guard(1.0 - qab * x / qap);
    let mut h = d;
    for m in 1..=100_000u32 {
        let m = f64::from(m);
        let m2 = 2.0 * m;
        let aa = m * (b - m) * x / ((qam + m2) * (a + m2));
        d = 1.0 / guard(1.0 + aa * d);
        c = guard(1.0 + aa / c);
        h *= d * c;
        let aa = -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2));
        d = 1.0 / guard(1.0 + aa * d);
        c = guard(1.0 + aa / c);
        let delta = d * c;
        h *= delta;
        if (delta - 1.0).abs() <= EPS {
            return Some(h);
        }
    }
    None
}

/// The regularized incomplete beta function `I_x(a, b)` for `a, b > 0` and `0 ≤ x ≤ 1`, given
/// both `x` and `y = 1 − x` (see the module docs). `None` for arguments outside that domain or
/// if the continued fraction does not converge.
pub fn regularized_incomplete_beta(a: f64, b: f64, x: f64, y: f64) -> Option<f64> {
    if !(a > 0.0 && b > 0.0 && (0.0..=1.0).contains(&x) && (0.0..=1.0).contains(&y)) {
        return None;
    }
    if x == 0.0 {
        return Some(0.0);
    }
    if y == 0.0 {
        return Some(1.0);
    }
    // ln x from whichever of x, 1 − x is small, so that x near 1 keeps its digits
    let ln_x = if x > 0.5 { (-y).ln_1p() } else { x.ln() };
    let ln_y = if y > 0.5 { (-x).ln_1p() } else { y.ln() };
    let front = (a * ln_x + b * ln_y - ln_beta(a, b)).exp();
    if x < (a + 1.0) / (a + b + 2.0) {
        Some(front * beta_continued_fraction(a, b, x)? / a)
    } else {
        Some(1.0 - front * beta_continued_fraction(b, a, y)? / b)
    }
}

/// The standard normal upper tail `1 − Φ(z) = ½ erfc(z/√2)`, accurate far into the tail
/// (no `1 − Φ` cancellation).
pub fn normal_sf(z: f64) -> f64 {
    0.5 * libm::erfc(z / core::f64::consts::SQRT_2)
}

/// The standard normal density `φ(z) = e^{−z²/2}/√(2π)`.
pub fn normal_density(z: f64) -> f64 {
    (-0.5 * z * z).exp() / (2.0 * core::f64::consts::PI).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn half_ratio_branches_agree_at_the_switch() {
        // Below and above a = 20 the two formulas must describe the same function.
        for a in [19.0, 20.0, 21.0, 25.0] {
            let lg = libm::lgamma(a + 0.5) - libm::lgamma(a);
            let st = ln_gamma_half_ratio(a.max(20.0));
            if a >= 20.0 {
                assert!((lg - st).abs() < 1e-14, "a = {a}: {lg} vs {st}");
            }
        }
    }

    #[test]
    fn half_ratio_known_values() {
        // Γ(3/2)/Γ(1) = √π/2
        let v = ln_gamma_half_ratio(1.0);
        assert!((v - (core::f64::consts::PI.sqrt() / 2.0).ln()).abs() < 1e-15);
        // Γ(a + ½)/Γ(a) → √a (1 − 1/(8a)) for large a
        let a: f64 = 1e8;
        let approx = 0.5 * a.ln() + (-1.0 / (8.0 * a)).ln_1p();
        assert!((ln_gamma_half_ratio(a) - approx).abs() < 1e-15);
    }

    #[test]
    fn incomplete_beta_closed_forms() {
        // I_x(1, 1) = x; I_x(a, 1) = x^a; I_x(½, ½) = (2/π) asin √x
        for x in [0.0, 0.1, 0.5, 0.9, 1.0] {
            let y = 1.0 - x;
            assert!((regularized_incomplete_beta(1.0, 1.0, x, y).unwrap() - x).abs() < 1e-15);
            let v = regularized_incomplete_beta(3.0, 1.0, x, y).unwrap();
            assert!((v - x * x * x).abs() < 1e-15);
            let v = regularized_incomplete_beta(0.5, 0.5, x, y).unwrap();
            let exact = 2.0 / core::f64::consts::PI * x.sqrt().asin();
            assert!((v - exact).abs() < 1e-15, "x = {x}: {v} vs {exact}");
        }
        assert_eq!(regularized_incomplete_beta(-1.0, 1.0, 0.5, 0.5), None);
        assert_eq!(regularized_incomplete_beta(1.0, 1.0, 1.5, -0.5), None);
    }

    #[test]
    fn normal_tail() {
        assert_eq!(normal_sf(0.0), 0.5);
        // 1 − Φ(1.959963984540054) = 0.025
        assert!((normal_sf(1.959_963_984_540_054) - 0.025).abs() < 1e-16);
        assert!(normal_sf(30.0) > 0.0);
    }
}
