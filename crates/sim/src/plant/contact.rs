//! Traction and friction forces of the contact laws (docs/model.md §7).

use super::params::{ContactLaw, RobotParams};

/// Beyond this `|x|`, `tanh x` rounds to `±1` in f64: `1 − tanh x < 2 e^{−2x} ≤ 5.2·10⁻¹⁷`,
/// below half an ulp under 1 (`2⁻⁵⁴ ≈ 5.55·10⁻¹⁷`).
const TANH_IS_ONE: f64 = 19.1;

/// `libm::tanh(x)`, bit for bit, answering `|x| > 19.1` (where it is exactly `±1`, a test checks
/// libm there) without evaluating it: libm itself short-cuts only beyond 20 and computes an
/// `expm1` in between. The friction laws' arguments (`ρ̇/ε` with `ε = 0.01 m/s`) are mostly
/// there: a wheel faster than 0.191 m/s.
#[inline]
pub(crate) fn tanh(x: f64) -> f64 {
    if x > TANH_IS_ONE {
        1.0
    } else if x < -TANH_IS_ONE {
        -1.0
    } else {
        libm::tanh(x)
    }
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
            ContactLaw::PaperCoulomb => {
                let k = 1.0 / self.epsilon;
                ContactForces {
                    long_r: -self.f_long_r * tanh(sigma_r * k),
                    long_l: -self.f_long_l * tanh(sigma_l * k),
                    lat_r: -self.f_lat_r * tanh(eta_dot_r * k),
                    lat_l: -self.f_lat_l * tanh(eta_dot_l * k),
                    ..ContactForces::default()
                }
            }
            ContactLaw::None => ContactForces::default(),
        };
        if self.contact.has_rolling_resistance() {
            let k = 1.0 / self.epsilon;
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

    /// The short-cut is libm's value wherever it applies, and libm's own value elsewhere.
    #[test]
    fn tanh_is_libm_bit_for_bit() {
        for i in 0..=200_000 {
            let x = 25.0 * f64::from(i) / 200_000.0;
            assert_eq!(tanh(x).to_bits(), libm::tanh(x).to_bits(), "{x}");
            assert_eq!(tanh(-x).to_bits(), libm::tanh(-x).to_bits(), "{x}");
        }
        for x in [
            TANH_IS_ONE,
            f64::from_bits(TANH_IS_ONE.to_bits() + 1),
            1e300,
            f64::INFINITY,
        ] {
            assert_eq!(tanh(x), libm::tanh(x));
            assert_eq!(tanh(-x), libm::tanh(-x));
        }
        assert!(tanh(f64::NAN).is_nan());
        assert_eq!(tanh(-0.0).to_bits(), (-0.0_f64).to_bits());
    }
}
