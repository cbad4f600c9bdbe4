//! The slip model of docs/model.md in closed form.

use fractrack_control::angle::sin_cos_offset;
use fractrack_control::{Pose2, Twist, WheelTorques};

use super::{Plant, PlantOutputs, RobotParams, SlipVelocities, Wrench};
use crate::error::SimError;
use crate::integrate::OdeState;

/// The 14-entry state of the slip model (docs/model.md §3):
/// `[x, y, phi, eta_r, eta_l, rho_r, rho_l, theta_r, theta_l, eta_dot, rho_dot_r, rho_dot_l,
/// theta_dot_r, theta_dot_l]`, i.e. the 9 generalized coordinates `q` (SI: m, m, rad, m, m, m,
/// m, rad, rad) followed by the 5 quasi-velocities `ν` (m/s, m/s, m/s, rad/s, rad/s).
///
/// `(x, y)` is the platform's centre of mass G. Entries are reached by name through the
/// accessors or the index constants ([`SlipState::PHI`], …); [`SlipState::NAMES`] spells them.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SlipState(pub [f64; 14]);

impl SlipState {
    /// index of `x`, world X of the centre of mass G, m
    pub const X: usize = 0;
    /// index of `y`, world Y of G, m
    pub const Y: usize = 1;
    /// index of `phi`, heading, rad
    pub const PHI: usize = 2;
    /// index of `eta_r`, right wheel lateral displacement, m
    pub const ETA_R: usize = 3;
    /// index of `eta_l`, left wheel lateral displacement, m
    pub const ETA_L: usize = 4;
    /// index of `rho_r`, right wheel longitudinal displacement, m
    pub const RHO_R: usize = 5;
    /// index of `rho_l`, left wheel longitudinal displacement, m
    pub const RHO_L: usize = 6;
    /// index of `theta_r`, right wheel spin angle, rad
    pub const THETA_R: usize = 7;
    /// index of `theta_l`, left wheel spin angle, rad
    pub const THETA_L: usize = 8;
    /// index of `eta_dot` (`ν1`), lateral slip velocity, m/s
    pub const ETA_DOT: usize = 9;
    /// index of `rho_dot_r` (`ν2`), right wheel-centre forward speed, m/s
    pub const RHO_DOT_R: usize = 10;
    /// index of `rho_dot_l` (`ν3`), left wheel-centre forward speed, m/s
    pub const RHO_DOT_L: usize = 11;
    /// index of `theta_dot_r` (`ν4`), right wheel spin rate, rad/s
    pub const THETA_DOT_R: usize = 12;
    /// index of `theta_dot_l` (`ν5`), left wheel spin rate, rad/s
    pub const THETA_DOT_L: usize = 13;
    /// The entries' names, in order.
    pub const NAMES: [&'static str; 14] = [
        "x",
        "y",
        "phi",
        "eta_r",
        "eta_l",
        "rho_r",
        "rho_l",
        "theta_r",
        "theta_l",
        "eta_dot",
        "rho_dot_r",
        "rho_dot_l",
        "theta_dot_r",
        "theta_dot_l",
    ];

    /// The generalized coordinates `q` (first 9 entries).
    pub fn q(&self) -> [f64; 9] {
        let mut q = [0.0; 9];
        q.copy_from_slice(&self.0[..9]);
        q
    }
    /// The quasi-velocities `ν = [eta_dot, rho_dot_r, rho_dot_l, theta_dot_r, theta_dot_l]`.
    pub fn nu(&self) -> [f64; 5] {
        let mut nu = [0.0; 5];
        nu.copy_from_slice(&self.0[9..]);
        nu
    }
    /// A state from `q` and `ν`.
    pub fn from_parts(q: [f64; 9], nu: [f64; 5]) -> Self {
        let mut s = [0.0; 14];
        s[..9].copy_from_slice(&q);
        s[9..].copy_from_slice(&nu);
        Self(s)
    }
    /// world X of the centre of mass G, m
    pub fn x(&self) -> f64 {
        self.0[Self::X]
    }
    /// world Y of G, m
    pub fn y(&self) -> f64 {
        self.0[Self::Y]
    }
    /// heading, rad
    pub fn phi(&self) -> f64 {
        self.0[Self::PHI]
    }
    /// right wheel spin angle, rad
    pub fn theta_r(&self) -> f64 {
        self.0[Self::THETA_R]
    }
    /// left wheel spin angle, rad
    pub fn theta_l(&self) -> f64 {
        self.0[Self::THETA_L]
    }
    /// lateral slip velocity, m/s
    pub fn eta_dot(&self) -> f64 {
        self.0[Self::ETA_DOT]
    }
    /// right wheel-centre forward speed, m/s
    pub fn rho_dot_r(&self) -> f64 {
        self.0[Self::RHO_DOT_R]
    }
    /// left wheel-centre forward speed, m/s
    pub fn rho_dot_l(&self) -> f64 {
        self.0[Self::RHO_DOT_L]
    }
    /// right wheel spin rate, rad/s
    pub fn theta_dot_r(&self) -> f64 {
        self.0[Self::THETA_DOT_R]
    }
    /// left wheel spin rate, rad/s
    pub fn theta_dot_l(&self) -> f64 {
        self.0[Self::THETA_DOT_L]
    }
}

impl OdeState for SlipState {
    fn zeros() -> Self {
        Self([0.0; 14])
    }
    #[inline(always)]
    fn as_slice(&self) -> &[f64] {
        &self.0
    }
    #[inline(always)]
    fn as_mut_slice(&mut self) -> &mut [f64] {
        &mut self.0
    }
    fn name(index: usize) -> &'static str {
        Self::NAMES.get(index).copied().unwrap_or("state")
    }
}

/// The slip model of docs/model.md in closed form, with its parameters validated and the inverse
/// of the constant reduced inertia `H` precomputed (a symmetric 3×3 block for
/// `(eta_dot, rho_dot_r, rho_dot_l)` and the scalar `I_wy` for both spins).
///
/// The right-hand side is
/// `q̇ = S(φ) ν` and `ν̇ = H⁻¹ (Q(ν, τ) − n(ν))` with (`u = (ν2+ν3)/2`, `ω = (ν2−ν3)/(2b)`,
/// `w_G = ν1 − a ω`)
///
/// ```text
/// Q = [F_lat,r + F_lat,l, F_long,r − R_r, F_long,l − R_l, τ_r − r F_long,r, τ_l − r F_long,l]
/// n = [(m_r + 2 m_w) ω u,
///      −m_r ω (w_G/2 + a u/(2b)) − m_w ω ν1,
///      −m_r ω (w_G/2 − a u/(2b)) − m_w ω ν1, 0, 0]
/// ```
///
/// where `R_i` is the rolling resistance of the contact law (docs/model.md §6–§7).
#[derive(Debug, Clone, PartialEq)]
pub struct SlipPlant {
    params: RobotParams,
    h: [[f64; 5]; 5],
    /// inverse of the symmetric 3×3 block of H
    hinv: [[f64; 3]; 3],
    /// 1 / I_wy
    inv_iwy: f64,
    inv_2b: f64,
    m_total: f64,
    /// 1 / epsilon, 1/(m/s)
    inv_epsilon: f64,
    /// `[m_r/2 + m_w, m_r a/2, m_r a/(2b)]` of the gyroscopic terms (kg, kg·m, kg)
    gyro: [f64; 3],
}

impl SlipPlant {
    /// Validates the parameters and precomputes `H` and its inverse.
    pub fn new(params: RobotParams) -> Result<Self, SimError> {
        params.validate()?;
        let (a, b) = (params.axle_offset, params.half_track);
        let (mr, mw) = (params.mass, params.wheel_mass);
        let iphi = params.i_phi();
        let h11 = mr + 2.0 * mw;
        let h12 = -mr * a / (2.0 * b);
        let h13 = -h12;
        let h22 = (mr * (a * a + b * b) + iphi) / (4.0 * b * b) + mw;
        let h23 = (mr * (b * b - a * a) - iphi) / (4.0 * b * b);
        let h33 = h22;
        let iwy = params.wheel_spin_inertia;
        let h = [
            [h11, h12, h13, 0.0, 0.0],
            [h12, h22, h23, 0.0, 0.0],
            [h13, h23, h33, 0.0, 0.0],
            [0.0, 0.0, 0.0, iwy, 0.0],
            [0.0, 0.0, 0.0, 0.0, iwy],
        ];
        // cofactors of the symmetric block (so that the inverse is exactly symmetric and the
        // left/right mirror symmetry of the model survives rounding)
        let c11 = h22 * h33 - h23 * h23;
        let c12 = -(h12 * h33 - h23 * h13);
        let c13 = h12 * h23 - h22 * h13;
        let c22 = h11 * h33 - h13 * h13;
        let c23 = -(h11 * h23 - h12 * h13);
        let c33 = h11 * h22 - h12 * h12;
        let det = h11 * c11 + h12 * c12 + h13 * c13;
        if !(det.is_finite() && det > 0.0) {
            // cannot happen in exact arithmetic for validated positive parameters (H = SᵀMS
            // with M > 0, S of full rank): only a value too extreme for f64 gets here, so name
            // the parameter of H farthest from 1 in order of magnitude
            let (name, value) = [
                ("mass", params.mass),
                ("wheel_mass", params.wheel_mass),
                ("yaw_inertia", params.yaw_inertia),
                ("wheel_yaw_inertia", params.wheel_yaw_inertia),
                ("half_track", params.half_track),
                ("axle_offset", params.axle_offset),
            ]
            .into_iter()
            .filter(|(_, v)| *v != 0.0)
            .max_by(|x, y| {
                let magnitude = |v: f64| v.abs().log10().abs();
                magnitude(x.1).total_cmp(&magnitude(y.1))
            })
            .unwrap_or(("mass", params.mass));
            return Err(SimError::InvalidParameter {
                name: name.to_owned(),
                value,
                requirement: "is too extreme for f64: the reduced inertia H it gives is not \
                              positive definite",
            });
        }
        let inv_det = 1.0 / det;
        let hinv = [
            [c11 * inv_det, c12 * inv_det, c13 * inv_det],
            [c12 * inv_det, c22 * inv_det, c23 * inv_det],
            [c13 * inv_det, c23 * inv_det, c33 * inv_det],
        ];
        Ok(Self {
            params,
            h,
            hinv,
            inv_iwy: 1.0 / iwy,
            inv_2b: 1.0 / (2.0 * b),
            m_total: h11,
            inv_epsilon: 1.0 / params.epsilon,
            gyro: [0.5 * mr + mw, 0.5 * mr * a, mr * a / (2.0 * b)],
        })
    }

    /// The robot parameters.
    pub fn params(&self) -> &RobotParams {
        &self.params
    }

    /// The constant reduced inertia `H = SᵀMS` (docs/model.md §6), 5×5, SI units (kg, kg·m, kg·m²).
    pub fn reduced_inertia(&self) -> [[f64; 5]; 5] {
        self.h
    }

    /// The inverse `H⁻¹` of the reduced inertia, 5×5 (the precomputed 3×3 block of
    /// `(eta_dot, rho_dot_r, rho_dot_l)` and `1/I_wy` for both spins), SI units.
    pub fn reduced_inertia_inverse(&self) -> [[f64; 5]; 5] {
        let mut m = [[0.0; 5]; 5];
        for (row, block) in m.iter_mut().zip(&self.hinv) {
            row[..3].copy_from_slice(block);
        }
        m[3][3] = self.inv_iwy;
        m[4][4] = self.inv_iwy;
        m
    }

    /// Kinetic energy `T = ½ νᵀ H ν` of the platform and both wheels, J.
    pub fn kinetic_energy(&self, state: &SlipState) -> f64 {
        let nu = state.nu();
        let mut t = 0.0;
        for (i, row) in self.h.iter().enumerate() {
            for (j, hij) in row.iter().enumerate() {
                t += nu[i] * hij * nu[j];
            }
        }
        0.5 * t
    }

    /// The contact forces at a state (docs/model.md §7).
    pub fn contact_forces(&self, state: &SlipState) -> super::ContactForces {
        let r = self.params.wheel_radius;
        let s = &state.0;
        self.params.contact_forces(
            s[10] - r * s[12],
            s[11] - r * s[13],
            s[9],
            s[9],
            s[10],
            s[11],
        )
    }

    /// The generalized-force and gyroscopic vectors `(Q, n)` of the reduced dynamics at a
    /// state (docs/model.md §6), SI units (N, N·m).
    pub fn q_and_n(&self, state: &SlipState, torques: WheelTorques) -> ([f64; 5], [f64; 5]) {
        let p = &self.params;
        let s = &state.0;
        let (n1, n2, n3) = (s[9], s[10], s[11]);
        let r = p.wheel_radius;
        let a = p.axle_offset;
        let f = self.contact_forces(state);
        let q = [
            f.lat_r + f.lat_l,
            f.long_r - f.rolling_r,
            f.long_l - f.rolling_l,
            torques.right - r * f.long_r,
            torques.left - r * f.long_l,
        ];
        let u = 0.5 * (n2 + n3);
        let w = (n2 - n3) * self.inv_2b;
        let wg = n1 - a * w;
        let mr = p.mass;
        let mw = p.wheel_mass;
        let au = a * u * self.inv_2b;
        let n = [
            self.m_total * w * u,
            -mr * w * (0.5 * wg + au) - mw * w * n1,
            -mr * w * (0.5 * wg - au) - mw * w * n1,
            0.0,
            0.0,
        ];
        (q, n)
    }
}

impl SlipPlant {
    /// The right-hand side with the heading's `(sin φ, cos φ)` given (`rhs` without its one
    /// trigonometric call).
    #[inline(always)]
    fn rhs_with(&self, s: &[f64; 14], (sn, cs): (f64, f64), torques: WheelTorques) -> [f64; 14] {
        let p = &self.params;
        let (n1, n2, n3, n4, n5) = (s[9], s[10], s[11], s[12], s[13]);
        let r = p.wheel_radius;
        let a = p.axle_offset;
        let u = 0.5 * (n2 + n3);
        let w = (n2 - n3) * self.inv_2b;
        let wg = n1 - a * w;
        let f = p.contact_forces_with(
            self.inv_epsilon,
            [n2 - r * n4, n3 - r * n5],
            [n1, n1],
            [n2, n3],
        );
        // the gyroscopic terms m_r ω (w_G/2 ± a u/(2b)) + m_w ω ν1 of Q − n, as
        // ω ((m_r/2 + m_w) ν1 − (m_r a/2) ω ± (m_r a/(2b)) u): a shorter dependency chain
        // from ω, and still exactly mirror-symmetric (ν1, ω → −ν1, −ω swaps g2 and g3)
        let [c1, c2, c3] = self.gyro;
        let common = c1 * n1 - c2 * w;
        let x = c3 * u;
        let g1 = f.lat_r + f.lat_l - self.m_total * w * u;
        let g2 = (f.long_r - f.rolling_r) + w * (common + x);
        let g3 = (f.long_l - f.rolling_l) + w * (common - x);
        let g4 = torques.right - r * f.long_r;
        let g5 = torques.left - r * f.long_l;
        let hi = &self.hinv;
        [
            u * cs - wg * sn,
            u * sn + wg * cs,
            w,
            n1,
            n1,
            n2,
            n3,
            n4,
            n5,
            hi[0][0] * g1 + hi[0][1] * g2 + hi[0][2] * g3,
            hi[1][0] * g1 + hi[1][1] * g2 + hi[1][2] * g3,
            hi[2][0] * g1 + hi[2][1] * g2 + hi[2][2] * g3,
            g4 * self.inv_iwy,
            g5 * self.inv_iwy,
        ]
    }

    /// [`Plant::add_wrench`] with `heading = libm::sincos(φ)` of the state given.
    #[inline(always)]
    fn add_wrench_with(&self, heading: (f64, f64), wrench: &Wrench, dstate: &mut SlipState) {
        let a = self.params.axle_offset;
        let (ff, fl) = wrench.body_force_with(heading);
        let q1 = fl;
        let half = 0.5 * ff;
        let m = (wrench.mz - a * fl) * self.inv_2b;
        let q2 = half + m;
        let q3 = half - m;
        let hi = &self.hinv;
        let d = &mut dstate.0;
        d[9] += hi[0][0] * q1 + hi[0][1] * q2 + hi[0][2] * q3;
        d[10] += hi[1][0] * q1 + hi[1][1] * q2 + hi[1][2] * q3;
        d[11] += hi[2][0] * q1 + hi[2][1] * q2 + hi[2][2] * q3;
    }

    /// [`Plant::reference_pose`] given the heading's `(sin φ, cos φ)`.
    #[inline]
    fn reference_pose_with(&self, state: &SlipState, (sn, cs): (f64, f64)) -> Pose2 {
        let a = self.params.axle_offset;
        Pose2::new(state.x() + a * cs, state.y() + a * sn, state.phi())
    }
}

/// `out = y + c k`, entry by entry.
#[inline(always)]
fn axpy(y: &[f64; 14], c: f64, k: &[f64; 14]) -> [f64; 14] {
    core::array::from_fn(|i| y[i] + c * k[i])
}

impl Plant for SlipPlant {
    type State = SlipState;

    #[inline]
    fn rhs(&self, _t: f64, state: &SlipState, torques: WheelTorques, dstate: &mut SlipState) {
        dstate.0 = self.rhs_with(&state.0, libm::sincos(state.0[2]), torques);
    }

    /// The stages of [`Rk4::step`](crate::integrate::Rk4::step), with the heading's sine and
    /// cosine at each stage from `heading` by angle addition over the stage's heading
    /// increment ([`sin_cos_offset`], within a few ulp of 1 of libm; libm beyond its range).
    #[inline]
    fn rk4_step(
        &self,
        _t: f64,
        h: f64,
        state: &mut SlipState,
        heading: (f64, f64),
        torques: WheelTorques,
    ) {
        let y = &state.0;
        let phi = y[2];
        let half = 0.5 * h;
        let k1 = self.rhs_with(y, heading, torques);
        let d2 = half * k1[2];
        let k2 = self.rhs_with(
            &axpy(y, half, &k1),
            sin_cos_offset(phi, heading, d2),
            torques,
        );
        let d3 = half * k2[2];
        let k3 = self.rhs_with(
            &axpy(y, half, &k2),
            sin_cos_offset(phi, heading, d3),
            torques,
        );
        let d4 = h * k3[2];
        let k4 = self.rhs_with(&axpy(y, h, &k3), sin_cos_offset(phi, heading, d4), torques);
        let h6 = h / 6.0;
        let next: [f64; 14] =
            core::array::from_fn(|i| y[i] + h6 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]));
        state.0 = next;
    }

    /// [`Rk4::step`](crate::integrate::Rk4::step) of [`Plant::rhs`], `m` times, bit for bit:
    /// the same stages (`libm::sincos` of each stage's heading, the first stage's from
    /// `heading`, which is that value) and the same combination, on the state's array.
    #[inline]
    fn rk4_substeps(
        &self,
        _t: f64,
        h: f64,
        m: usize,
        state: &mut SlipState,
        heading: (f64, f64),
        torques: WheelTorques,
    ) {
        let hs = h / m as f64;
        let half = 0.5 * hs;
        let h6 = hs / 6.0;
        for j in 0..m {
            let y = &state.0;
            let first = if j == 0 {
                heading
            } else {
                libm::sincos(y[SlipState::PHI])
            };
            let k1 = self.rhs_with(y, first, torques);
            let y2 = axpy(y, half, &k1);
            let k2 = self.rhs_with(&y2, libm::sincos(y2[SlipState::PHI]), torques);
            let y3 = axpy(y, half, &k2);
            let k3 = self.rhs_with(&y3, libm::sincos(y3[SlipState::PHI]), torques);
            let y4 = axpy(y, hs, &k3);
            let k4 = self.rhs_with(&y4, libm::sincos(y4[SlipState::PHI]), torques);
            let next: [f64; 14] =
                core::array::from_fn(|i| y[i] + h6 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]));
            state.0 = next;
        }
    }

    fn heading_sin_cos(&self, state: &SlipState) -> (f64, f64) {
        libm::sincos(state.phi())
    }

    fn outputs_with(&self, state: &SlipState, heading: (f64, f64)) -> PlantOutputs {
        PlantOutputs {
            pose: self.reference_pose_with(state, heading),
            com: self.com_pose(state),
            twist: self.body_twist(state),
            slip: self.slip(state),
            wheel_speeds: self.wheel_speeds(state),
            wheel_angles: self.wheel_angles(state),
        }
    }

    /// The first three rows of `S(φ)` are the velocity of G and the yaw rate in terms of `ν`
    /// (`u = (ν2+ν3)/2`, `ω = (ν2−ν3)/(2b)`, lateral velocity of G `w_G = ν1 − a ω`):
    ///
    /// ```text
    /// ẋ = u cos φ − w_G sin φ,   ẏ = u sin φ + w_G cos φ,   φ̇ = ω
    /// ```
    ///
    /// so a world-frame force `F` through G and a moment `M_z` do the virtual work
    /// `F·(ẋ, ẏ) + M_z φ̇ = F_f u + F_l w_G + M_z ω` (`F_f, F_l` the body-frame forward and
    /// lateral components of `F`), and the generalized force `Sᵀ[F_x, F_y, M_z, 0, …]` is
    /// (the spins get none):
    ///
    /// ```text
    /// Q_ext = [F_l,  F_f/2 − a F_l/(2b) + M_z/(2b),  F_f/2 + a F_l/(2b) − M_z/(2b),  0,  0]
    /// ```
    ///
    /// whose power `Q_ext · ν = F · v_G + M_z φ̇` is the wrench's power on the platform.
    fn add_wrench(&self, state: &SlipState, wrench: &Wrench, dstate: &mut SlipState) {
        self.add_wrench_with(libm::sincos(state.phi()), wrench, dstate);
    }

    /// One `sincos` of the stage's heading for both the right-hand side and the wrench.
    #[inline]
    fn rhs_with_wrench(
        &self,
        _t: f64,
        state: &SlipState,
        torques: WheelTorques,
        wrench: &Wrench,
        dstate: &mut SlipState,
    ) {
        let heading = libm::sincos(state.0[2]);
        dstate.0 = self.rhs_with(&state.0, heading, torques);
        self.add_wrench_with(heading, wrench, dstate);
    }

    fn initial_state(&self, p0: Pose2) -> SlipState {
        let a = self.params.axle_offset;
        let mut s = SlipState::zeros();
        s.0[0] = p0.x - a * libm::cos(p0.phi);
        s.0[1] = p0.y - a * libm::sin(p0.phi);
        s.0[2] = p0.phi;
        s
    }

    fn reference_pose(&self, state: &SlipState) -> Pose2 {
        self.reference_pose_with(state, libm::sincos(state.phi()))
    }

    fn com_pose(&self, state: &SlipState) -> Pose2 {
        Pose2::new(state.x(), state.y(), state.phi())
    }

    fn body_twist(&self, state: &SlipState) -> Twist {
        let (n2, n3) = (state.rho_dot_r(), state.rho_dot_l());
        Twist::new(0.5 * (n2 + n3), (n2 - n3) * self.inv_2b)
    }

    fn slip(&self, state: &SlipState) -> SlipVelocities {
        let r = self.params.wheel_radius;
        SlipVelocities {
            eta_dot: state.eta_dot(),
            sigma_r: state.rho_dot_r() - r * state.theta_dot_r(),
            sigma_l: state.rho_dot_l() - r * state.theta_dot_l(),
        }
    }

    fn wheel_speeds(&self, state: &SlipState) -> [f64; 2] {
        [state.theta_dot_r(), state.theta_dot_l()]
    }

    fn wheel_angles(&self, state: &SlipState) -> [f64; 2] {
        [state.theta_r(), state.theta_l()]
    }
}

#[cfg(test)]
#[allow(clippy::needless_range_loop)]
mod tests {
    use super::*;

    #[test]
    fn table_ii_reduced_inertia() {
        let p = SlipPlant::new(RobotParams::default()).unwrap();
        let h = p.reduced_inertia();
        assert!((h[0][0] - 17.1).abs() < 1e-12);
        assert!((h[0][1] + 1.770833).abs() < 1e-6);
        assert!((h[0][2] - 1.770833).abs() < 1e-6);
        assert!((h[1][1] - 6.824740).abs() < 1e-6);
        assert!((h[2][2] - 6.824740).abs() < 1e-6);
        assert!((h[1][2] - 1.725260).abs() < 1e-6);
        assert_eq!(h[3][3], 0.0023);
        // the precomputed inverse is the inverse
        for i in 0..3 {
            for j in 0..3 {
                let mut s = 0.0;
                for k in 0..3 {
                    s += h[i][k] * p.hinv[k][j];
                }
                let e = if i == j { 1.0 } else { 0.0 };
                assert!((s - e).abs() < 1e-14, "{i}{j}: {s}");
            }
        }
    }

    /// The fused RK4 step is the generic one up to the rounding of the heading's
    /// trigonometry, for every contact law and for a fast turn (stage increments beyond the
    /// series' range take libm's path).
    #[test]
    fn fused_rk4_step_matches_the_generic_step() {
        use crate::integrate::Rk4;
        let s0 = SlipState::from_parts(
            [0.3, -0.1, 2.7, 0.001, 0.001, 0.2, 0.21, 2.0, 2.1],
            [0.003, 0.31, 0.29, 3.2, 3.0],
        );
        for law in super::super::ContactLaw::ALL {
            let p = SlipPlant::new(RobotParams {
                contact: law,
                ..RobotParams::default()
            })
            .unwrap();
            let tau = WheelTorques::new(0.3, -0.2);
            for (h, spin) in [(1e-3, 0.0), (1e-3, 10.0), (1e-3, 40.0), (2e-4, 4.0)] {
                let mut s = s0;
                s.0[10] += spin * 0.24; // ω = spin rad/s
                s.0[11] -= spin * 0.24;
                let (mut a, mut b) = (s, s);
                for k in 0..50 {
                    let t = k as f64 * h;
                    Rk4::step(&mut |tt, x, d| p.rhs(tt, x, tau, d), t, h, &mut a);
                    let heading = p.heading_sin_cos(&b);
                    p.rk4_step(t, h, &mut b, heading, tau);
                }
                for i in 0..14 {
                    let scale = a.0[i].abs().max(1.0);
                    assert!(
                        (a.0[i] - b.0[i]).abs() <= 1e-13 * scale,
                        "{law:?} h {h} spin {spin} {i}: {} vs {}",
                        a.0[i],
                        b.0[i]
                    );
                }
            }
        }
    }

    /// The slip model's substeps are the generic RK4 step of its right-hand side, repeated,
    /// bit for bit (what the executor ran before them), for every contact law, fast turns
    /// and 1 to 4 substeps.
    #[test]
    fn substeps_are_the_generic_steps_bit_for_bit() {
        use crate::integrate::Rk4;
        let s0 = SlipState::from_parts(
            [0.3, -0.1, 2.7, 0.001, 0.001, 0.2, 0.21, 2.0, 2.1],
            [0.003, 0.31, 0.29, 3.2, 3.0],
        );
        for law in super::super::ContactLaw::ALL {
            let p = SlipPlant::new(RobotParams {
                contact: law,
                ..RobotParams::default()
            })
            .unwrap();
            let tau = WheelTorques::new(0.3, -0.2);
            for (m, spin) in [(1, 0.0), (2, 0.0), (2, 10.0), (3, 40.0), (4, 4.0)] {
                let dt = 1e-3;
                let mut s = s0;
                s.0[10] += spin * 0.24; // ω = spin rad/s
                s.0[11] -= spin * 0.24;
                let (mut a, mut b) = (s, s);
                for k in 0..50 {
                    let (t, t1) = (k as f64 * dt, (k + 1) as f64 * dt);
                    let h = (t1 - t) / m as f64;
                    for j in 0..m {
                        let mut f = |tt, x: &SlipState, d: &mut SlipState| p.rhs(tt, x, tau, d);
                        Rk4::step(&mut f, t + j as f64 * h, h, &mut a);
                    }
                    let heading = p.heading_sin_cos(&b);
                    p.rk4_substeps(t, t1 - t, m, &mut b, heading, tau);
                }
                for i in 0..14 {
                    assert_eq!(
                        a.0[i].to_bits(),
                        b.0[i].to_bits(),
                        "{law:?} m {m} spin {spin} {i}: {} vs {}",
                        a.0[i],
                        b.0[i]
                    );
                }
            }
        }
    }

    /// The right-hand side with a wrench, sharing one sincos of the heading, is the
    /// right-hand side followed by the wrench bit for bit.
    #[test]
    fn rhs_with_wrench_is_rhs_then_wrench_bit_for_bit() {
        let p = SlipPlant::new(RobotParams::default()).unwrap();
        let s = SlipState::from_parts(
            [0.3, -0.1, -2.2, 0.001, 0.001, 0.2, 0.21, 2.0, 2.1],
            [0.003, 0.31, 0.29, 3.2, 3.0],
        );
        let tau = WheelTorques::new(0.3, -0.2);
        let w = Wrench::new(0.5, 1.5, -0.2);
        let (mut a, mut b) = (s, s);
        p.rhs_with_wrench(0.0, &s, tau, &w, &mut a);
        p.rhs(0.0, &s, tau, &mut b);
        p.add_wrench(&s, &w, &mut b);
        assert_eq!(a.0.map(f64::to_bits), b.0.map(f64::to_bits));
    }

    #[test]
    fn invalid_parameters_are_named() {
        let bad = RobotParams {
            half_track: 0.0,
            ..RobotParams::default()
        };
        let e = SlipPlant::new(bad).unwrap_err().to_string();
        assert_eq!(e, "half_track = 0: must be positive and finite");
        let bad = RobotParams {
            axle_offset: f64::NAN,
            ..RobotParams::default()
        };
        let e = SlipPlant::new(bad).unwrap_err().to_string();
        assert_eq!(e, "axle_offset = nan: must be finite");
    }

    #[test]
    fn initial_state_puts_com_behind_axle() {
        let p = SlipPlant::new(RobotParams::default()).unwrap();
        let s = p.initial_state(Pose2::default());
        assert_eq!(s.x(), -0.05);
        let p0 = p.reference_pose(&s);
        assert_eq!((p0.x, p0.y, p0.phi), (0.0, 0.0, 0.0));
    }

    /// A parameter too extreme for f64 is named, not blamed on the mass.
    #[test]
    fn an_overflowing_inertia_names_the_extreme_parameter() {
        for (name, p) in [
            (
                "half_track",
                RobotParams {
                    half_track: 1e308,
                    ..RobotParams::default()
                },
            ),
            (
                "yaw_inertia",
                RobotParams {
                    yaw_inertia: 1e308,
                    ..RobotParams::default()
                },
            ),
        ] {
            match SlipPlant::new(p) {
                Err(SimError::InvalidParameter { name: got, .. }) => assert_eq!(got, name),
                other => panic!("{name}: {other:?}"),
            }
        }
    }
}
