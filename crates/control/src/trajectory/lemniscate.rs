//! The figure-eight (lemniscate of Gerono) `x_d = A sin(2πt/P)`, `y_d = A sin(4πt/P)`
//! (paper eq. 18, with the doubled frequency in `y` that a figure-eight needs).

use super::{Reference, Trajectory};
use crate::error::ControlError;
use core::f64::consts::PI;

/// The figure-eight `x_d = A sin(2πt/P)`, `y_d = A sin(4πt/P)`.
///
/// With `θ = 2πt/P` the velocity points along `(cos θ, 2 cos 2θ)`, which never vanishes
/// (`cos θ = 0` forces `cos 2θ = −1`). The heading turns one way on one lobe and back on the
/// other, so the unwrapped `φ_d` is periodic: on the right lobe (`cos θ ≥ 0`) it is the
/// principal `atan2(2 cos 2θ, cos θ)`, on the left lobe (θ' = θ − π) it is the mirror image
/// `−π − atan2(2 cos 2θ', cos θ')`, and the two pieces meet continuously at `θ = ±π/2`.
/// Default duration one period `P` (50 s).
///
/// # Example
/// ```
/// use fractrack_control::trajectory::{Lemniscate, Trajectory};
/// let l = Lemniscate::default(); // A = 1 m, P = 50 s
/// let r = l.sample(0.0);
/// assert_eq!((r.x, r.y), (0.0, 0.0));
/// assert!((r.phi - 2.0_f64.atan()).abs() < 1e-15);
/// assert_eq!(l.default_duration(), 50.0);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lemniscate {
    a: f64,
    p: f64,
}

impl Lemniscate {
    /// Default amplitude `A`, m.
    pub const DEFAULT_A: f64 = 1.0;
    /// Default period `P`, s.
    pub const DEFAULT_P: f64 = 50.0;

    /// A figure-eight of amplitude `a` (scenario key `A`, m, > 0) and period `p` (`P`, s, > 0).
    pub fn new(a: f64, p: f64) -> Result<Self, ControlError> {
        if !(a > 0.0 && a.is_finite()) {
            return Err(ControlError::NonPositiveParameter {
                name: "A",
                value: a,
            });
        }
        if !(p > 0.0 && p.is_finite()) {
            return Err(ControlError::NonPositiveParameter {
                name: "P",
                value: p,
            });
        }
        Ok(Self { a, p })
    }

    /// Amplitude `A`, m.
    pub fn amplitude(&self) -> f64 {
        self.a
    }

    /// Period `P`, s.
    pub fn period(&self) -> f64 {
        self.p
    }
}

impl Default for Lemniscate {
    fn default() -> Self {
        Self {
            a: Self::DEFAULT_A,
            p: Self::DEFAULT_P,
        }
    }
}

/// The unwrapped heading of the direction `(cos θ, 2 cos 2θ)`, continuous and 2π-periodic in θ,
/// from `c1 = cos θ` and `c2 = cos 2θ`: on the right lobe (`cos θ ≥ 0`, θ ∈ [−π/2, π/2] mod
/// 2π) `atan2(2 c2, c1)`, on the left one `−π − atan2(2 c2, −c1)` (θ' = θ − π has
/// `cos θ' = −c1`, `cos 2θ' = c2`). At `cos θ = 0` both give `−π/2`.
fn heading(c1: f64, c2: f64) -> f64 {
    if c1 >= 0.0 {
        libm::atan2(2.0 * c2, c1)
    } else {
        -PI - libm::atan2(2.0 * c2, -c1)
    }
}

impl Trajectory for Lemniscate {
    /// One `sincos(θ)` (`θ = 2πt/P`), the double angle by `sin 2θ = 2 sin θ cos θ`,
    /// `cos 2θ = (cos θ − sin θ)(cos θ + sin θ)`, and one `atan2` for the heading.
    fn sample(&self, t: f64) -> Reference {
        let w = 2.0 * PI / self.p;
        let a = self.a;
        let (s1, c1) = libm::sincos(w * t);
        let (s2, c2) = (2.0 * s1 * c1, (c1 - s1) * (c1 + s1));
        Reference::from_derivatives(
            a * s1,
            a * s2,
            a * w * c1,
            2.0 * a * w * c2,
            -a * w * w * s1,
            -4.0 * a * w * w * s2,
            heading(c1, c2),
        )
    }
    fn default_duration(&self) -> f64 {
        self.p
    }
    fn name(&self) -> &'static str {
        "lemniscate"
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::trajectory::testing::check_derivatives;
    use proptest::prelude::*;

    #[test]
    fn derivatives_match_finite_differences() {
        check_derivatives(&Lemniscate::default(), -10.0, 110.0, &[], 1e-7);
        check_derivatives(&Lemniscate::new(2.5, 7.0).unwrap(), 0.0, 14.0, &[], 1e-6);
    }

    #[test]
    fn heading_is_periodic_with_zero_net_turn() {
        let l = Lemniscate::default();
        for t in [0.0, 3.0, 12.5, 20.0, 37.5] {
            assert!((l.sample(t).phi - l.sample(t + 50.0).phi).abs() < 1e-12);
        }
    }

    #[test]
    fn bad_parameters_are_named() {
        assert_eq!(
            Lemniscate::new(0.0, 50.0),
            Err(ControlError::NonPositiveParameter {
                name: "A",
                value: 0.0
            })
        );
        assert_eq!(
            Lemniscate::new(1.0, -1.0),
            Err(ControlError::NonPositiveParameter {
                name: "P",
                value: -1.0
            })
        );
    }

    /// The heading at θ, as `sample` computes it.
    fn heading_at(theta: f64) -> f64 {
        let (s1, c1) = libm::sincos(theta);
        heading(c1, (c1 - s1) * (c1 + s1))
    }

    /// The double-angle formulas agree with libm at θ and 2θ to a few ulp of 1.
    #[test]
    fn double_angle_matches_libm() {
        for i in 0..=100_000 {
            let theta = -20.0 + 40.0 * f64::from(i) / 100_000.0;
            let (s1, c1) = libm::sincos(theta);
            let (s2, c2) = libm::sincos(2.0 * theta);
            assert!((2.0 * s1 * c1 - s2).abs() < 4e-15, "{theta}");
            assert!(((c1 - s1) * (c1 + s1) - c2).abs() < 4e-15, "{theta}");
        }
    }

    proptest! {
        #[test]
        fn heading_matches_direction_and_is_continuous(theta in -20.0f64..20.0) {
            let phi = heading_at(theta);
            let (dx, dy) = (theta.cos(), 2.0 * (2.0 * theta).cos());
            let v = (dx * dx + dy * dy).sqrt();
            prop_assert!((phi.cos() - dx / v).abs() < 1e-12);
            prop_assert!((phi.sin() - dy / v).abs() < 1e-12);
            let h = 1e-6;
            prop_assert!((heading_at(theta + h) - phi).abs() < 1e-4);
        }
    }

    /// Across the lobes' junctions (cos θ = 0) the heading is continuous: −π/2 on both sides.
    #[test]
    fn heading_is_continuous_across_the_lobes() {
        for k in -3..=3 {
            let theta = core::f64::consts::FRAC_PI_2 + f64::from(k) * PI;
            for d in [-1e-9, 0.0, 1e-9] {
                let phi = heading_at(theta + d);
                let turns = (phi + core::f64::consts::FRAC_PI_2) / (2.0 * PI);
                assert!(
                    (turns - libm::round(turns)).abs() < 1e-8,
                    "{theta} {d}: {phi}"
                );
            }
            let jump = heading_at(theta + 1e-9) - heading_at(theta - 1e-9);
            assert!(jump.abs() < 1e-7, "{theta}: {jump}");
        }
    }
}
