//! Traction and friction forces of the contact laws (docs/model.md §7).

use super::params::{ContactLaw, RobotParams};

/// Beyond this `|x|`, `tanh x` rounds to `±1` in f64: `1 − tanh x < 2 e^{−2x} ≤ 5.2·10⁻¹⁷`,
/// below half an ulp under 1 (`2⁻⁵⁴ ≈ 5.55·10⁻¹⁷`).
const TANH_IS_ONE: f64 = 19.1;

/// Below this `|x|`, [`tanh`] is libm's (`log(3)/2`, where libm switches formulas too).
const TANH_EXP_FORM: f64 = 0.549_306_144_334_054_8;

/// `tanh x`, for the friction laws: `±1` exactly for `|x| > 19.1` (where it rounds to `±1`;
/// libm computes an `expm1` up to 20), `(1 − e)/(1 + e)` with `e = e^{−2|x|}` from
/// [`exp_neg`] for `0.5493 < |x| ≤ 19.1`, libm below.
///
/// Error in the middle range: `e ≤ 1/3`, its relative error `≤ 2` ulp (a test checks
/// [`exp_neg`] against libm) enters `tanh` multiplied by `2e/(1 − e²) ≤ 3/4`, plus three
/// roundings: within 3 ulp of `libm::tanh` (the test measures at most 2.7). The friction laws'
/// arguments (`ρ̇/ε` with `ε = 0.01 m/s`) are mostly beyond 19.1: a wheel faster than
/// 0.191 m/s.
#[inline]
pub(crate) fn tanh(x: f64) -> f64 {
    let a = libm::fabs(x);
    let t = if a > TANH_IS_ONE {
        1.0
    } else if a > TANH_EXP_FORM {
        let e = exp_neg(2.0 * a);
        (1.0 - e) / (1.0 + e)
    } else {
        // also NaN
        return libm::tanh(x);
    };
    if x < 0.0 { -t } else { t }
}

/// `ln 2` rounded to 32 significant bits (libm's `ln2_hi`, 0.693147180369…): `m ln2_hi` is
/// exact for `|m| < 2²¹`
const LN2_HI: f64 = f64::from_bits(0x3fe6_2e42_fee0_0000);
/// `ln 2 − ln2_hi` (libm's `ln2_lo`, 1.9082149292705877e-10)
const LN2_LO: f64 = f64::from_bits(0x3dea_39ef_3579_3c76);

/// `e^{−y}` for `1 ≤ y ≤ 40`: `y = m ln 2 − r` with `m = round(y / ln 2)` (so `|r| ≤ ln 2 / 2`,
/// `m ln 2` split in two parts as in libm, the first exact), `e^{−y} = 2^{−m} e^{r}`, and
/// `e^{r}` by its Taylor polynomial of degree 13 (first omitted term
/// `(ln 2/2)¹⁴/14! ≈ 4.3·10⁻¹⁸`, 0.03 ulp) evaluated by Estrin's scheme. Within 2 ulp of
/// `libm::exp(−y)` (tested over the range).
#[inline]
fn exp_neg(y: f64) -> f64 {
    // y ∈ [1, 40]: m ∈ [1, 58], an exact i32 and an exact 2^{-m}
    let m = (y * core::f64::consts::LOG2_E + 0.5) as i32;
    let mf = f64::from(m);
    let r = (mf * LN2_HI - y) + mf * LN2_LO;
    let r2 = r * r;
    let r4 = r2 * r2;
    let r8 = r4 * r4;
    let p01 = 1.0 + r;
    let p23 = 1.0 / 2.0 + r * (1.0 / 6.0);
    let p45 = 1.0 / 24.0 + r * (1.0 / 120.0);
    let p67 = 1.0 / 720.0 + r * (1.0 / 5_040.0);
    let p89 = 1.0 / 40_320.0 + r * (1.0 / 362_880.0);
    let p1011 = 1.0 / 3_628_800.0 + r * (1.0 / 39_916_800.0);
    let p1213 = 1.0 / 479_001_600.0 + r * (1.0 / 6_227_020_800.0);
    let lo = (p01 + r2 * p23) + r4 * (p45 + r2 * p67);
    let hi = (p89 + r2 * p1011) + r4 * p1213;
    let scale = f64::from_bits(((1023 - m) as u64) << 52);
    (lo + r8 * hi) * scale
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

    /// Within 3 ulp of libm everywhere, libm's own value below 0.5493, exactly ±1 beyond 19.1
    /// (where libm is ±1 too).
    #[test]
    fn tanh_is_within_3_ulp_of_libm() {
        let mut worst = 0;
        for i in 0..=400_000 {
            let x = 25.0 * f64::from(i) / 400_000.0;
            for x in [x, -x] {
                let (t, l) = (tanh(x), libm::tanh(x));
                worst = worst.max(ulps(t, l));
                if x.abs() <= TANH_EXP_FORM {
                    assert_eq!(t.to_bits(), l.to_bits(), "{x}");
                }
                if x.abs() > TANH_IS_ONE {
                    assert_eq!(l.abs(), 1.0, "{x}");
                }
            }
        }
        assert!(worst <= 3, "{worst}");
        for x in [TANH_IS_ONE, TANH_EXP_FORM, 1e300, f64::INFINITY] {
            assert!(ulps(tanh(x), libm::tanh(x)) <= 3, "{x}");
            assert!(ulps(tanh(-x), libm::tanh(-x)) <= 3, "{x}");
        }
        assert!(tanh(f64::NAN).is_nan());
        assert_eq!(tanh(-0.0).to_bits(), (-0.0_f64).to_bits());
    }

    #[test]
    fn exp_neg_is_within_2_ulp_of_libm() {
        let mut worst = 0;
        for i in 0..=1_000_000 {
            let y = 1.0 + 39.0 * f64::from(i) / 1_000_000.0;
            worst = worst.max(ulps(exp_neg(y), libm::exp(-y)));
        }
        assert!(worst <= 2, "{worst}");
    }
}
