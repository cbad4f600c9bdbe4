//! The slip model in its explicit matrix form (docs/model.md §4, §6): `M`, `C`, `B`, `F`, `A`, `S`,
//! `Ṡ` as plain arrays, and the reduced dynamics
//! `SᵀMS ν̇ = Sᵀ(Bτ + F − C − MṠν)` solved by Gaussian elimination.
//!
//! This is a slow reference implementation, independent of the closed form of
//! [`SlipPlant`](super::SlipPlant): the tests check that both agree, and the benchmarks use it
//! as a baseline. Index order of `q`: `[x, y, phi, eta_r, eta_l, rho_r, rho_l, theta_r,
//! theta_l]`.

use fractrack_control::WheelTorques;

use super::{RobotParams, SlipState};

/// The diagonal mass matrix `M = diag(m_r, m_r, I_rz + 2 I_wz, m_w, m_w, m_w, m_w, I_wy, I_wy)`.
pub fn mass_matrix(p: &RobotParams) -> [[f64; 9]; 9] {
    let d = [
        p.mass,
        p.mass,
        p.i_phi(),
        p.wheel_mass,
        p.wheel_mass,
        p.wheel_mass,
        p.wheel_mass,
        p.wheel_spin_inertia,
        p.wheel_spin_inertia,
    ];
    let mut m = [[0.0; 9]; 9];
    for i in 0..9 {
        m[i][i] = d[i];
    }
    m
}

/// The constraint matrix `A(q)`, 4×9 (docs/model.md §4): `A(q) q̇ = 0`.
pub fn constraint_matrix(p: &RobotParams, phi: f64) -> [[f64; 9]; 4] {
    let (s, c) = phi.sin_cos();
    let (a, b) = (p.axle_offset, p.half_track);
    [
        [c, s, b, 0.0, 0.0, -1.0, 0.0, 0.0, 0.0],
        [c, s, -b, 0.0, 0.0, 0.0, -1.0, 0.0, 0.0],
        [-s, c, a, -1.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        [-s, c, a, 0.0, -1.0, 0.0, 0.0, 0.0, 0.0],
    ]
}

/// The null-space basis `S(q)`, 9×5 (docs/model.md §4): `q̇ = S(q) ν`.
pub fn null_space(p: &RobotParams, phi: f64) -> [[f64; 5]; 9] {
    let (s, c) = phi.sin_cos();
    let (a, b) = (p.axle_offset, p.half_track);
    let k = 1.0 / (2.0 * b);
    [
        [-s, (b * c + a * s) * k, (b * c - a * s) * k, 0.0, 0.0],
        [c, (b * s - a * c) * k, (b * s + a * c) * k, 0.0, 0.0],
        [0.0, k, -k, 0.0, 0.0],
        [1.0, 0.0, 0.0, 0.0, 0.0],
        [1.0, 0.0, 0.0, 0.0, 0.0],
        [0.0, 1.0, 0.0, 0.0, 0.0],
        [0.0, 0.0, 1.0, 0.0, 0.0],
        [0.0, 0.0, 0.0, 1.0, 0.0],
        [0.0, 0.0, 0.0, 0.0, 1.0],
    ]
}

/// `Ṡ = (∂S/∂φ) φ̇`, 9×5: only the first two rows are nonzero.
pub fn null_space_dot(p: &RobotParams, phi: f64, phi_dot: f64) -> [[f64; 5]; 9] {
    let (s, c) = phi.sin_cos();
    let (a, b) = (p.axle_offset, p.half_track);
    let k = phi_dot / (2.0 * b);
    let mut sd = [[0.0; 5]; 9];
    sd[0] = [
        -c * phi_dot,
        (-b * s + a * c) * k,
        (-b * s - a * c) * k,
        0.0,
        0.0,
    ];
    sd[1] = [
        -s * phi_dot,
        (b * c + a * s) * k,
        (b * c - a * s) * k,
        0.0,
        0.0,
    ];
    sd
}

/// The gyroscopic vector `C(q, q̇) = [0, 0, 0, m_w φ̇ ρ̇_r, m_w φ̇ ρ̇_l, −m_w φ̇ η̇_r, −m_w φ̇ η̇_l, 0, 0]`.
pub fn gyroscopic(p: &RobotParams, qd: &[f64; 9]) -> [f64; 9] {
    let mw = p.wheel_mass;
    let w = qd[2];
    [
        0.0,
        0.0,
        0.0,
        mw * w * qd[5],
        mw * w * qd[6],
        -mw * w * qd[3],
        -mw * w * qd[4],
        0.0,
        0.0,
    ]
}

/// The input matrix `B`, 9×2: `B[7][0] = B[8][1] = 1`.
pub fn input_matrix() -> [[f64; 2]; 9] {
    let mut b = [[0.0; 2]; 9];
    b[7][0] = 1.0;
    b[8][1] = 1.0;
    b
}

/// The contact-force vector `F(q̇)` (docs/model.md §6, §7):
/// `[0, 0, 0, F_lat,r, F_lat,l, F_long,r − R_r, F_long,l − R_l, −r F_long,r, −r F_long,l]`,
/// where the rolling resistance `R_i` acts on the wheel centres (the ρ rows) only.
pub fn contact_vector(p: &RobotParams, qd: &[f64; 9]) -> [f64; 9] {
    let r = p.wheel_radius;
    let f = p.contact_forces(
        qd[5] - r * qd[7],
        qd[6] - r * qd[8],
        qd[3],
        qd[4],
        qd[5],
        qd[6],
    );
    [
        0.0,
        0.0,
        0.0,
        f.lat_r,
        f.lat_l,
        f.long_r - f.rolling_r,
        f.long_l - f.rolling_l,
        -r * f.long_r,
        -r * f.long_l,
    ]
}

/// `SᵀMS` computed from the matrices, 5×5.
pub fn reduced_inertia(p: &RobotParams, phi: f64) -> [[f64; 5]; 5] {
    let s = null_space(p, phi);
    let m = mass_matrix(p);
    let mut h = [[0.0; 5]; 5];
    for (i, hi) in h.iter_mut().enumerate() {
        for (j, hij) in hi.iter_mut().enumerate() {
            let mut acc = 0.0;
            for k in 0..9 {
                for l in 0..9 {
                    acc += s[k][i] * m[k][l] * s[l][j];
                }
            }
            *hij = acc;
        }
    }
    h
}

/// Solves `a x = b` (5×5) by Gaussian elimination with partial pivoting.
pub fn solve5(mut a: [[f64; 5]; 5], mut b: [f64; 5]) -> [f64; 5] {
    for col in 0..5 {
        let mut piv = col;
        for row in col + 1..5 {
            if a[row][col].abs() > a[piv][col].abs() {
                piv = row;
            }
        }
        a.swap(col, piv);
        b.swap(col, piv);
        for row in col + 1..5 {
            let f = a[row][col] / a[col][col];
            let pivot_row = a[col];
            for (ark, ack) in a[row].iter_mut().zip(pivot_row).skip(col) {
                *ark -= f * ack;
            }
            b[row] -= f * b[col];
        }
    }
    let mut x = [0.0; 5];
    for row in (0..5).rev() {
        let mut acc = b[row];
        for k in row + 1..5 {
            acc -= a[row][k] * x[k];
        }
        x[row] = acc / a[row][row];
    }
    x
}

/// The state derivative from the matrix form: `q̇ = Sν`,
/// `ν̇ = (SᵀMS)⁻¹ Sᵀ(Bτ + F − C − MṠν)`.
pub fn rhs(p: &RobotParams, state: &SlipState, torques: WheelTorques) -> SlipState {
    let phi = state.phi();
    let nu = state.nu();
    let s = null_space(p, phi);
    let mut qd = [0.0; 9];
    for (i, qdi) in qd.iter_mut().enumerate() {
        *qdi = (0..5).map(|j| s[i][j] * nu[j]).sum();
    }
    let m = mass_matrix(p);
    let sd = null_space_dot(p, phi, qd[2]);
    let c = gyroscopic(p, &qd);
    let f = contact_vector(p, &qd);
    let bm = input_matrix();
    let tau = [torques.right, torques.left];
    let mut rhs9 = [0.0; 9];
    for i in 0..9 {
        let sdnu: f64 = (0..5).map(|j| sd[i][j] * nu[j]).sum();
        let msd: f64 = m[i][i] * sdnu;
        rhs9[i] = bm[i][0] * tau[0] + bm[i][1] * tau[1] + f[i] - c[i] - msd;
    }
    let mut g = [0.0; 5];
    for (j, gj) in g.iter_mut().enumerate() {
        *gj = (0..9).map(|i| s[i][j] * rhs9[i]).sum();
    }
    let nud = solve5(reduced_inertia(p, phi), g);
    SlipState::from_parts(qd, nud)
}
