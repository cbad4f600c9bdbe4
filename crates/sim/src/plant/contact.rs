//! Traction and friction forces of the contact laws (docs/model.md §7).

use super::params::{ContactLaw, RobotParams};

/// Beyond this `|x|`, `tanh x` rounds to `±1` in f64: `1 − tanh x < 2 e^{−2x} ≤ 5.2·10⁻¹⁷`,
/// below half an ulp under 1 (`2⁻⁵⁴ ≈ 5.55·10⁻¹⁷`).
const TANH_IS_ONE: f64 = 19.1;

/// Below this `|x|`, [`tanh`] is libm's (`log(3)/2`, where libm switches formulas too).
const TANH_EXP_FORM: f64 = 0.549_306_144_334_054_8;

/// `tanh x`, for the friction laws: `±1` exactly for `|x| > 19.1` (where it rounds to `±1`;
/// libm computes an `expm1` up to 20), `(1 − e)/(1 + e)` with `e = e^{−2|x|}` from
/// `f64::exp` for `0.5493 < |x| ≤ 19.1`, libm below.
///
/// `f64::exp`, the platform's C library's `exp` (glibc's on Linux, under 1 ulp): measured
/// (24 December 2026, `fractrack study` of the Monte Carlo's PID runs) about 15 % faster in a
/// whole run than the pure-Rust `libm::exp`, and faster than the hand-written exponential it
/// replaced. Its last bit may differ between platforms' C libraries, so results agree across
/// platforms to the rounding level, not bit for bit (on one platform they are deterministic,
/// whatever the threads or shards).
///
/// Error in the middle range: `e ≤ 1/3`, its relative error (`exp`, under 1 ulp) enters
/// `tanh` multiplied by `2e/(1 − e²) ≤ 3/4`, plus three roundings, and libm's `tanh` has its
/// own: within 3 ulp of `libm::tanh` by that bound. Measured with glibc's `exp` (24 December
/// 2026): at most 2 ulp (12 615 of the 40 000 002 points, 0.03 %; 0 or 1 ulp for the others)
/// on a grid of 20 000 001 points of `[0, 25]` and one of 20 000 001 points of the middle
/// range (the hand-written exponential this replaced reached 3 ulp there, `libm::exp` 2 ulp
/// on under 0.05 % of them); the test checks at most 2 ulp on 4 000 002
/// grid points of `[−25, 25]` and 1 000 000 random points of the middle range. The friction
/// laws' arguments (`ρ̇/ε` with `ε = 0.01 m/s`) are mostly beyond 19.1: a wheel faster than
/// 0.191 m/s.
#[inline]
pub(crate) fn tanh(x: f64) -> f64 {
    let a = libm::fabs(x);
    let t = if a > TANH_IS_ONE {
        1.0
    } else if a > TANH_EXP_FORM {
        let e = (-2.0 * a).exp();
        (1.0 - e) / (1.0 + e)
    } else {
        // also NaN
        return libm::tanh(x);
    };
    if x < 0.0 { -t } else { t }
}

/// Ground-on-wheel forces of both wheels at one instant, N.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ContactForces {
    /// longitudinal (`x_b`) traction force on the right wheel `F_long,r`, N
    pub long_r: f64,
    /// longitudinal traction force on the left wheel `F_long,l`, N
    pub long_l: f64,
    /// lateral (`y_b`) force on the right wheel `F_lat,r`, N
    pub lat_r: f64,
    /// lateral force on the left wheel `F_lat,l`, N
    pub lat_l: f64,
    /// rolling resistance on the right wheel centre, `f_longr tanh(rho_dot_r / epsilon)`
    /// (opposes the motion: it is subtracted from `Q_2`), N
    pub rolling_r: f64,
    /// rolling resistance on the left wheel centre, N
    pub rolling_l: f64,
}

impl ContactForces {
    /// The power of all contact forces (traction and rolling resistance), W: always `<= 0`
    /// except for the lateral-disturbance part, which is not dissipative.
    ///
    /// `sigma_i` are the longitudinal slip velocities, `eta_dot_i` the lateral slip velocities,
    /// `rho_dot_i` the wheel-centre longitudinal speeds, m/s.
    pub fn power(&self, sigma: [f64; 2], eta_dot: [f64; 2], rho_dot: [f64; 2]) -> f64 {
        self.long_r * sigma[0]
            + self.long_l * sigma[1]
            + self.lat_r * eta_dot[0]
            + self.lat_l * eta_dot[1]
            - self.rolling_r * rho_dot[0]
            - self.rolling_l * rho_dot[1]
    }
}

impl RobotParams {
    /// The contact forces of the robot's contact law for the slip velocities `sigma_r`,
    /// `sigma_l` (longitudinal), `eta_dot_r`, `eta_dot_l` (lateral) and the wheel-centre speeds
    /// `rho_dot_r`, `rho_dot_l`, all m/s (docs/model.md §7).
    #[inline]
    #[allow(clippy::too_many_arguments)]
    pub fn contact_forces(
        &self,
        sigma_r: f64,
        sigma_l: f64,
        eta_dot_r: f64,
        eta_dot_l: f64,
        rho_dot_r: f64,
        rho_dot_l: f64,
    ) -> ContactForces {
        self.contact_forces_with(
            1.0 / self.epsilon,
            [sigma_r, sigma_l],
            [eta_dot_r, eta_dot_l],
            [rho_dot_r, rho_dot_l],
        )
    }

    /// [`RobotParams::contact_forces`] with `1/ε` (1/(m/s)) precomputed by the caller.
    #[inline(always)]
    pub(crate) fn contact_forces_with(
        &self,
        inv_epsilon: f64,
        [sigma_r, sigma_l]: [f64; 2],
        [eta_dot_r, eta_dot_l]: [f64; 2],
        [rho_dot_r, rho_dot_l]: [f64; 2],
    ) -> ContactForces {
        let k = inv_epsilon;
        let mut f = match self.contact {
            ContactLaw::LinearRolling | ContactLaw::Linear => ContactForces {
                long_r: -self.c_long * sigma_r,
                long_l: -self.c_long * sigma_l,
                lat_r: -self.c_lat * eta_dot_r,
                lat_l: -self.c_lat * eta_dot_l,
                ..ContactForces::default()
            },
            ContactLaw::Saturating => {
                let fmax = self.f_max();
                let sat = |c: f64, s: f64| -fmax * tanh(c * s / fmax);
                ContactForces {
                    long_r: sat(self.c_long, sigma_r),
                    long_l: sat(self.c_long, sigma_l),
                    lat_r: sat(self.c_lat, eta_dot_r),
                    lat_l: sat(self.c_lat, eta_dot_l),
                    ..ContactForces::default()
                }
            }
            ContactLaw::PaperCoulomb => ContactForces {
                long_r: -self.f_long_r * tanh(sigma_r * k),
                long_l: -self.f_long_l * tanh(sigma_l * k),
                lat_r: -self.f_lat_r * tanh(eta_dot_r * k),
                lat_l: -self.f_lat_l * tanh(eta_dot_l * k),
                ..ContactForces::default()
            },
            ContactLaw::None => ContactForces::default(),
        };
        if self.contact.has_rolling_resistance() {
            f.rolling_r = self.f_long_r * tanh(rho_dot_r * k);
            f.rolling_l = self.f_long_l * tanh(rho_dot_l * k);
        }
        if self.lateral_disturbance {
            f.lat_r += self.f_lat_r;
            f.lat_l += self.f_lat_l;
        }
        f
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// ulp distance of two finite doubles of the same sign
    fn ulps(a: f64, b: f64) -> u64 {
        (a.to_bits() as i64 - b.to_bits() as i64).unsigned_abs()
    }

    /// Within 2 ulp of libm at every point tried (the bound of [`tanh`]'s docs is 3; the worst
    /// measured, printed, is 2), libm's own value below 0.5493, exactly ±1 beyond 19.1 (where
    /// libm is ±1 too).
    #[test]
    fn tanh_is_within_2_ulp_of_libm() {
        let mut worst = (0, 0.0);
        let mut check = |x: f64| {
            let (t, l) = (tanh(x), libm::tanh(x));
            let d = ulps(t, l);
            if d > worst.0 {
                worst = (d, x);
            }
            if libm::fabs(x) <= TANH_EXP_FORM {
                assert_eq!(t.to_bits(), l.to_bits(), "{x}");
            }
            if libm::fabs(x) > TANH_IS_ONE {
                assert_eq!(l.abs(), 1.0, "{x}");
            }
        };
        for i in 0..=2_000_000 {
            let x = 25.0 * f64::from(i) / 2_000_000.0;
            check(x);
            check(-x);
        }
        // random points of the middle range (a fixed xorshift stream)
        let mut state = 0x9e37_79b9_7f4a_7c15_u64;
        for _ in 0..1_000_000 {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            let u = (state >> 11) as f64 / (1u64 << 53) as f64;
            check(TANH_EXP_FORM + (TANH_IS_ONE - TANH_EXP_FORM) * u);
        }
        eprintln!(
            "tanh: at most {} ulp from libm::tanh (at {})",
            worst.0, worst.1
        );
        assert!(worst.0 <= 2, "{worst:?}");
        for x in [TANH_IS_ONE, TANH_EXP_FORM, 1e300, f64::INFINITY] {
            assert!(ulps(tanh(x), libm::tanh(x)) <= 2, "{x}");
            assert!(ulps(tanh(-x), libm::tanh(-x)) <= 2, "{x}");
        }
        assert!(tanh(f64::NAN).is_nan());
        assert_eq!(tanh(-0.0).to_bits(), (-0.0_f64).to_bits());
    }
}
