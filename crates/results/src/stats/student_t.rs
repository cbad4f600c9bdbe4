//! Student's t distribution with `ν > 0` degrees of freedom: upper tail and quantile, for the
//! 95 % t-intervals `mean ∓ t₀.₉₇₅,ₙ₋₁ · sd/√n` (docs/studies.md §3).
//!
//! For `t ≥ 0` the upper tail is `P(T > t) = ½ I_x(ν/2, ½)` with `x = ν/(ν + t²)` and
//! `1 − x = t²/(ν + t²)` ([`regularized_incomplete_beta`]); the density is
//! `f(t) = Γ((ν + 1)/2) / (√(νπ) Γ(ν/2)) · (1 + t²/ν)^{−(ν+1)/2}`. The quantile solves
//! `P(T > t) = 1 − p` by Newton's method inside a bisection bracket, to the last bit or two.
//!
//! Beyond `ν = 1000` (where the continued fraction needs many terms and its rounding grows,
//! to about 1e-13 at `ν = 10⁵`) the quantile is the Cornish–Fisher expansion around the
//! normal quantile `z`, `t = z + g₁/ν + g₂/ν² + g₃/ν³ + g₄/ν⁴` with `g₁ = (z³ + z)/4`,
//! `g₂ = (5z⁵ + 16z³ + 3z)/96`, `g₃ = (3z⁷ + 19z⁵ + 17z³ − 15z)/384`,
//! `g₄ = (79z⁹ + 776z⁷ + 1482z⁵ − 1920z³ − 945z)/92160`; at `ν = 1000` and `p = 0.975` it is
//! within 2e-16 of the exact quantile (checked with 40-digit arithmetic), and better beyond.

use super::special::{ln_gamma_half_ratio, normal_density, normal_sf, regularized_incomplete_beta};

/// Above this many degrees of freedom the quantile is the Cornish–Fisher expansion.
const CORNISH_FISHER_NU: f64 = 1000.0;

/// `P(T > t)` for `t ≥ 0` (`None` for `t < 0`, a non-finite `t` other than `+∞`, or `ν ≤ 0`).
pub fn upper_tail(t: f64, nu: f64) -> Option<f64> {
    if nu.is_nan() || nu <= 0.0 || t.is_nan() || t < 0.0 {
        return None;
    }
    if t == f64::INFINITY {
        return Some(0.0);
    }
    let t2 = t * t;
    let x = nu / (nu + t2);
    let y = t2 / (nu + t2);
    Some(0.5 * regularized_incomplete_beta(0.5 * nu, 0.5, x, y)?)
}

/// The density `f(t)`.
pub fn density(t: f64, nu: f64) -> f64 {
    let ln = ln_gamma_half_ratio(0.5 * nu)
        - 0.5 * (nu * core::f64::consts::PI).ln()
        - 0.5 * (nu + 1.0) * (t * t / nu).ln_1p();
    ln.exp()
}

/// The `p` quantile of Student's t with `ν` degrees of freedom, for `0 < p < 1` and `ν > 0`
/// (`None` otherwise). `quantile(0.975, 1) = 12.706…`, `quantile(0.975, ∞) → 1.95996…`.
pub fn quantile(p: f64, nu: f64) -> Option<f64> {
    let valid = p > 0.0 && p < 1.0 && nu > 0.0;
    if !valid {
        return None;
    }
    if p == 0.5 {
        return Some(0.0);
    }
    let (q, sign) = if p < 0.5 { (p, -1.0) } else { (1.0 - p, 1.0) };
    let t = if nu > CORNISH_FISHER_NU {
        let z = solve_tail(q, |z| Some(normal_sf(z)), normal_density)?;
        let (z2, inv) = (z * z, 1.0 / nu);
        let g1 = (z2 + 1.0) * z / 4.0;
        let g2 = ((5.0 * z2 + 16.0) * z2 + 3.0) * z / 96.0;
        let g3 = (((3.0 * z2 + 19.0) * z2 + 17.0) * z2 - 15.0) * z / 384.0;
        let g4 = ((((79.0 * z2 + 776.0) * z2 + 1482.0) * z2 - 1920.0) * z2 - 945.0) * z / 92160.0;
        z + inv * (g1 + inv * (g2 + inv * (g3 + inv * g4)))
    } else {
        solve_tail(q, |t| upper_tail(t, nu), |t| density(t, nu))?
    };
    Some(sign * t)
}

/// The `t ≥ 0` with `tail(t) = q`, `0 < q < ½`, for a decreasing `tail` with derivative
/// `−density`.
fn solve_tail(
    q: f64,
    tail: impl Fn(f64) -> Option<f64>,
    density: impl Fn(f64) -> f64,
) -> Option<f64> {
    let f = |t: f64| tail(t).map(|v| v - q);
    // bracket: f(lo) > 0 ≥ f(hi)
    let (mut lo, mut hi) = (0.0_f64, 1.0_f64);
    while f(hi)? > 0.0 {
        lo = hi;
        hi *= 2.0;
        if !hi.is_finite() {
            return None;
        }
    }
    let mut t = 0.5 * (lo + hi);
    for _ in 0..200 {
        let v = f(t)?;
        if v == 0.0 {
            return Some(t);
        }
        if v > 0.0 {
            lo = t;
        } else {
            hi = t;
        }
        // Newton: d/dt P(T > t) = −f(t)
        let newton = t + v / density(t);
        let next = if newton > lo && newton < hi {
            newton
        } else {
            0.5 * (lo + hi)
        };
        if (next - t).abs() <= 4.0 * f64::EPSILON * t || hi - lo <= 2.0 * f64::EPSILON * hi {
            return Some(next);
        }
        t = next;
    }
    Some(t)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn closed_forms() {
        // ν = 1 (Cauchy): t_p = tan(π (p − ½)); ν = 2: t_p = (2p − 1)/√(2p(1 − p))
        for p in [0.6, 0.9, 0.975, 0.995] {
            let cauchy = (core::f64::consts::PI * (p - 0.5)).tan();
            let t = quantile(p, 1.0).unwrap();
            assert!(
                (t - cauchy).abs() <= 1e-13 * cauchy,
                "ν=1 p={p}: {t} vs {cauchy}"
            );
            let two = (2.0 * p - 1.0) / (2.0 * p * (1.0 - p)).sqrt();
            let t = quantile(p, 2.0).unwrap();
            assert!((t - two).abs() <= 1e-14 * two, "ν=2 p={p}: {t} vs {two}");
        }
    }

    #[test]
    fn symmetric_and_rejects_bad_input() {
        // 0.975 = 1 − 0.025 only to an ulp, so the two quantiles agree to a few ulps
        let (lo, hi) = (quantile(0.025, 7.0).unwrap(), quantile(0.975, 7.0).unwrap());
        assert!((lo + hi).abs() < 4e-15, "{lo} {hi}");
        assert_eq!(quantile(0.5, 3.0), Some(0.0));
        assert_eq!(quantile(0.0, 3.0), None);
        assert_eq!(quantile(1.0, 3.0), None);
        assert_eq!(quantile(0.9, 0.0), None);
        assert_eq!(quantile(f64::NAN, 3.0), None);
        assert_eq!(upper_tail(-1.0, 3.0), None);
        assert_eq!(upper_tail(f64::INFINITY, 3.0), Some(0.0));
    }

    #[test]
    fn large_nu_tends_to_the_normal() {
        let t = quantile(0.975, 1e12).unwrap();
        assert!((t - 1.959_963_984_540_054).abs() < 1e-11, "{t}");
        // both sides of the switch to Cornish–Fisher agree
        let below = quantile(0.975, CORNISH_FISHER_NU).unwrap();
        let above = quantile(0.975, CORNISH_FISHER_NU * (1.0 + 1e-12)).unwrap();
        assert!((below - above).abs() < 1e-14, "{below} {above}");
    }
}
