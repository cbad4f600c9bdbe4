//! Angles: wrapping to (−π, π], and the sine and cosine of an angle a small step away from one
//! whose sine and cosine are known (what a fixed-step integrator needs for the heading at its
//! stages, docs/model.md §6).

use core::f64::consts::PI;

/// The largest `|δ|` (rad) for which [`sin_cos_small`] is used: `2⁻⁵ = 0.03125`.
///
/// On `|δ| ≤ 2⁻⁵` the truncated Taylor series of [`sin_cos_small`] are exact to far below
/// rounding: the first omitted terms are `|δ|⁹/9! ≤ 2⁻⁴⁵/362 880 ≈ 7.8·10⁻²⁰` for the sine
/// (relative `|δ|⁸/9! ≤ 2.5·10⁻¹⁸`, 0.011 ulp) and `δ¹⁰/10! ≤ 2.5·10⁻²²` for the cosine, so each
/// result is within 1 ulp of the exact value (the rounding of the Horner evaluation, whose
/// correction terms are at most `δ²/6 ≤ 1.7·10⁻⁴` relative). A test compares it with `libm`
/// over the whole range.
pub const SMALL_ANGLE_MAX: f64 = 0.031_25;

/// `(sin δ, cos δ)` for a small angle `|δ| ≤` [`SMALL_ANGLE_MAX`] (rad) by the Taylor series
/// `sin δ = δ − δ³/3! + δ⁵/5! − δ⁷/7!`, `cos δ = 1 − δ²/2! + δ⁴/4! − δ⁶/6! + δ⁸/8!`, each
/// within 1 ulp there (see [`SMALL_ANGLE_MAX`]). Outside that range it is not accurate: use
/// [`sin_cos_offset`], which checks.
#[inline]
pub fn sin_cos_small(delta: f64) -> (f64, f64) {
    let z = delta * delta;
    let s = delta + delta * z * (-1.0 / 6.0 + z * (1.0 / 120.0 + z * (-1.0 / 5040.0)));
    let c = 1.0 - z * (0.5 - z * (1.0 / 24.0 - z * (1.0 / 720.0 - z * (1.0 / 40_320.0))));
    (s, c)
}

/// `(sin a, cos a)`: [`sin_cos_small`] for `|a| ≤` [`SMALL_ANGLE_MAX`] (within 1 ulp of libm
/// there), `libm::sincos` otherwise. For an angle that is usually small, such as a tracking
/// controller's heading error.
#[inline]
pub fn sin_cos(a: f64) -> (f64, f64) {
    if libm::fabs(a) <= SMALL_ANGLE_MAX {
        sin_cos_small(a)
    } else {
        libm::sincos(a)
    }
}

/// `(sin(φ + δ), cos(φ + δ))` from `(sin φ, cos φ)` (`sin_cos_phi`) and the step `δ` (rad) by
/// the angle-addition formulas, with `sin δ, cos δ` from [`sin_cos_small`] when
/// `|δ| ≤` [`SMALL_ANGLE_MAX`]; otherwise (or for a non-finite `δ`) `libm::sincos(φ + δ)`.
///
/// Within the small range the result differs from `libm::sincos(φ + δ)` by a few ulp of 1
/// (the rounding of the given `sin φ, cos φ`, of two products and a sum; a test bounds it by
/// `4·2⁻⁵³`): an absolute error, not a relative one, which is what a rotation needs.
///
/// # Example
/// ```
/// use fractrack_control::angle::sin_cos_offset;
/// let (phi, delta) = (2.0_f64, 1e-3);
/// let (s, c) = sin_cos_offset(phi, phi.sin_cos(), delta);
/// assert!((s - (phi + delta).sin()).abs() < 1e-15 && (c - (phi + delta).cos()).abs() < 1e-15);
/// ```
#[inline]
pub fn sin_cos_offset(phi: f64, sin_cos_phi: (f64, f64), delta: f64) -> (f64, f64) {
    if libm::fabs(delta) <= SMALL_ANGLE_MAX {
        let (s, c) = sin_cos_phi;
        let (sd, cd) = sin_cos_small(delta);
        (s * cd + c * sd, c * cd - s * sd)
    } else {
        libm::sincos(phi + delta)
    }
}

/// Wraps an angle to (−π, π], rad.
///
/// Angles already in (−π, π] are returned unchanged (bit for bit, so a small error keeps its
/// full precision); −π maps to π. Non-finite input gives NaN.
///
/// # Example
/// ```
/// use fractrack_control::wrap_angle;
/// use core::f64::consts::PI;
/// assert_eq!(wrap_angle(-PI), PI);
/// assert!((wrap_angle(3.0 * PI / 2.0) + PI / 2.0).abs() < 1e-15);
/// assert_eq!(wrap_angle(1e-20), 1e-20);
/// ```
pub fn wrap_angle(a: f64) -> f64 {
    if a > -PI && a <= PI {
        return a;
    }
    let two_pi = 2.0 * PI;
    let mut r = libm::fmod(a + PI, two_pi); // in (−2π, 2π)
    if r <= 0.0 {
        r += two_pi; // in (0, 2π]
    }
    r - PI
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn edges() {
        assert_eq!(wrap_angle(PI), PI);
        assert_eq!(wrap_angle(-PI), PI);
        assert_eq!(wrap_angle(3.0 * PI), PI);
        assert_eq!(wrap_angle(0.0), 0.0);
        assert!(wrap_angle(f64::NAN).is_nan());
        assert!(wrap_angle(f64::INFINITY).is_nan());
    }

    /// ulp distance of two finite doubles of the same sign (or both zero)
    fn ulps(a: f64, b: f64) -> u64 {
        (a.to_bits() as i64 - b.to_bits() as i64).unsigned_abs()
    }

    /// The small-angle series against libm over the whole validated range: within 1 ulp.
    #[test]
    fn small_angle_series_is_within_one_ulp_of_libm() {
        let n = 200_000;
        let mut worst = (0, 0);
        for i in -n..=n {
            let d = SMALL_ANGLE_MAX * f64::from(i) / f64::from(n);
            let (s, c) = sin_cos_small(d);
            let (ls, lc) = libm::sincos(d);
            worst = (worst.0.max(ulps(s, ls)), worst.1.max(ulps(c, lc)));
        }
        // the very smallest angles, where sin δ = δ
        for d in [
            1e-300,
            -1e-300,
            1e-20,
            f64::MIN_POSITIVE,
            0.0,
            SMALL_ANGLE_MAX,
        ] {
            let (s, c) = sin_cos_small(d);
            assert!(
                ulps(s, libm::sin(d)) <= 1 && ulps(c, libm::cos(d)) <= 1,
                "{d}"
            );
        }
        assert!(worst.0 <= 1 && worst.1 <= 1, "{worst:?}");
        for a in [0.5, -0.04, 3.0, 1e6] {
            assert_eq!(sin_cos(a), libm::sincos(a));
        }
        assert_eq!(sin_cos(0.01), sin_cos_small(0.01));
        assert!(sin_cos(f64::NAN).0.is_nan() && sin_cos(f64::INFINITY).1.is_nan());
    }

    /// The offset rotation is within 4·2⁻⁵³ of libm (plus the rounding of `φ + δ` that libm
    /// is handed: half an ulp of `φ`), and falls back to libm beyond the range.
    #[test]
    fn offset_agrees_with_libm() {
        let mut worst = 0.0_f64;
        for i in 0..20_000 {
            let phi = -40.0 + 80.0 * f64::from(i) / 20_000.0;
            for j in -8..=8 {
                let d = SMALL_ANGLE_MAX * f64::from(j) / 8.0;
                let (s, c) = sin_cos_offset(phi, libm::sincos(phi), d);
                let (ls, lc) = libm::sincos(phi + d);
                let half_ulp = f64::EPSILON / 2.0 * libm::fabs(phi + d);
                worst = worst.max(((s - ls).abs()).max((c - lc).abs()) - half_ulp);
            }
        }
        assert!(worst <= 4.0 * f64::EPSILON / 2.0, "{worst:e}");
        for d in [0.04, -1.0, 10.0] {
            assert_eq!(sin_cos_offset(1.0, (0.0, 0.0), d), libm::sincos(1.0 + d));
        }
        assert!(sin_cos_offset(1.0, libm::sincos(1.0), f64::NAN).0.is_nan());
    }

    proptest! {
        #[test]
        fn lands_in_range_and_differs_by_whole_turns(a in -1e4f64..1e4) {
            let w = wrap_angle(a);
            prop_assert!(w > -PI && w <= PI);
            let turns = (a - w) / (2.0 * PI);
            prop_assert!((turns - turns.round()).abs() < 1e-9);
        }
    }
}
