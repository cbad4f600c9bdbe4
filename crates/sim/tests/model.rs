//! The verification checks of docs/model.md §10 and the numbers of §9, on the Rust implementation.
//!
//! Heavy checks are `#[ignore]`d; run them with
//! `cargo test -p fractrack-sim --release --test model -- --ignored --nocapture`.
#![allow(clippy::needless_range_loop)]

mod common;

use common::{generalized_sym_eigenvalues, sym_eigenvalues};
use fractrack_control::{Pose2, WheelTorques};
use fractrack_sim::integrate::{Dopri5, Dopri5Options, OdeState, Rk4};
use fractrack_sim::plant::{
    ContactLaw, NoSlipPlant, NoSlipState, Plant, RobotParams, SlipPlant, SlipState, matrix_form,
};
use proptest::prelude::*;

fn params(contact: ContactLaw) -> RobotParams {
    RobotParams {
        contact,
        ..RobotParams::default()
    }
}

fn plant(contact: ContactLaw) -> SlipPlant {
    SlipPlant::new(params(contact)).unwrap()
}

// ---------------------------------------------------------------- constraints and inertia

proptest! {
    /// A(q) S(q) = 0 at any heading and any geometry.
    #[test]
    fn constraints_annihilate_null_space(
        phi in -20.0f64..20.0,
        a in -0.3f64..0.3,
        b in 0.05f64..0.6,
    ) {
        let p = RobotParams { axle_offset: a, half_track: b, ..RobotParams::default() };
        let am = matrix_form::constraint_matrix(&p, phi);
        let s = matrix_form::null_space(&p, phi);
        for row in am.iter() {
            for j in 0..5 {
                let v: f64 = (0..9).map(|k| row[k] * s[k][j]).sum();
                prop_assert!(v.abs() <= 1e-15, "A S = {v}");
            }
        }
    }

    /// The closed-form right-hand side equals the matrix form
    /// `(SᵀMS)⁻¹ Sᵀ(Bτ + F − C − MṠν)` on random states, for every contact law.
    #[test]
    fn closed_form_equals_matrix_form(
        q in prop::array::uniform9(-3.0f64..3.0),
        nu in prop::array::uniform5(-1.0f64..1.0),
        tau in prop::array::uniform2(-0.5f64..0.5),
        law in 0usize..5,
        disturbance in any::<bool>(),
    ) {
        let mut nu = nu;
        nu[3] *= 10.0; // wheel spin rates, rad/s
        nu[4] *= 10.0;
        let p = RobotParams {
            contact: ContactLaw::ALL[law],
            lateral_disturbance: disturbance,
            ..RobotParams::default()
        };
        let plant = SlipPlant::new(p).unwrap();
        let s = SlipState::from_parts(q, nu);
        let t = WheelTorques::new(tau[0], tau[1]);
        let mut closed = SlipState::zeros();
        plant.rhs(0.0, &s, t, &mut closed);
        let reference = matrix_form::rhs(&p, &s, t);
        let scale_q = reference.0[..9].iter().fold(1.0f64, |m, v| m.max(v.abs()));
        let scale_nu = reference.0[9..].iter().fold(1.0f64, |m, v| m.max(v.abs()));
        for i in 0..14 {
            let scale = if i < 9 { scale_q } else { scale_nu };
            let d = (closed.0[i] - reference.0[i]).abs() / scale;
            prop_assert!(d <= 1e-13, "{}: {} vs {} ({d:e})", SlipState::NAMES[i], closed.0[i], reference.0[i]);
        }
    }

    /// The gyroscopic term is power-neutral: νᵀ n(ν) = 0.
    #[test]
    fn gyroscopic_term_is_power_neutral(nu in prop::array::uniform5(-2.0f64..2.0)) {
        let plant = plant(ContactLaw::None);
        let s = SlipState::from_parts([0.0; 9], nu);
        let (_q, n) = plant.q_and_n(&s, WheelTorques::default());
        let p: f64 = (0..5).map(|i| nu[i] * n[i]).sum();
        let scale: f64 = (0..5).map(|i| (nu[i] * n[i]).abs()).sum::<f64>() + 1e-300;
        prop_assert!(p.abs() <= 1e-14 * scale.max(1.0), "ν·n = {p}");
    }
}

/// H is symmetric positive definite and equal to SᵀMS computed from the matrices, at every
/// heading and for several geometries and wheel masses (docs/model.md §10).
#[test]
fn reduced_inertia_is_constant_spd_and_equals_stms() {
    let mut min_eig = f64::INFINITY;
    let (mut asym, mut diff) = (0.0f64, 0.0f64);
    for a in [-0.1, 0.0, 0.05, 0.2] {
        for mw in [0.05, 0.25] {
            let p = RobotParams {
                axle_offset: a,
                wheel_mass: mw,
                ..RobotParams::default()
            };
            let h = SlipPlant::new(p).unwrap().reduced_inertia();
            for k in 0..73 {
                let phi = -std::f64::consts::PI + k as f64 * std::f64::consts::TAU / 72.0;
                let hm = matrix_form::reduced_inertia(&p, phi);
                for i in 0..5 {
                    for j in 0..5 {
                        asym = asym.max((hm[i][j] - hm[j][i]).abs());
                        diff = diff.max((hm[i][j] - h[i][j]).abs() / (1.0 + h[i][j].abs()));
                    }
                }
            }
            let ev = sym_eigenvalues(h);
            min_eig = min_eig.min(ev[0]);
        }
    }
    println!(
        "SᵀMS over 73 headings × 8 geometries: asymmetry {asym:.2e}, |SᵀMS − H| / (1 + |H|) {diff:.2e}, min eig {min_eig}"
    );
    assert!(asym <= 1e-14, "asymmetry {asym}");
    assert!(diff <= 1e-14, "difference {diff}");
    assert!((min_eig - 0.0023).abs() < 1e-12, "min eig {min_eig}");
}

/// eig(H) with Table II values (docs/model.md §6).
#[test]
fn table_ii_eigenvalues_of_h() {
    let h = plant(ContactLaw::LinearRolling).reduced_inertia();
    let ev = sym_eigenvalues(h);
    let expect = [0.0023, 0.0023, 4.59783, 8.55, 17.60165];
    for (e, x) in ev.iter().zip(expect) {
        assert!((e - x).abs() < 1e-5, "{ev:?}");
    }
}

// ---------------------------------------------------------------- §9 numbers

/// The holding torques of docs/model.md §9 at 0.3 m/s are an exact equilibrium of `linear-rolling`
/// (with the steady slip σ_i = −f_long,i / C_long that transmits them), and zero torque holds
/// the speed with `linear`.
#[test]
fn holding_torques_are_exact_equilibria() {
    let p = params(ContactLaw::LinearRolling);
    let r = p.wheel_radius;
    let plant = SlipPlant::new(p).unwrap();
    let v = 0.3;
    let nu = [
        0.0,
        v,
        v,
        (v + p.f_long_r / p.c_long) / r,
        (v + p.f_long_l / p.c_long) / r,
    ];
    let s = SlipState::from_parts([0.0, 0.0, 0.4, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0], nu);
    let tau = WheelTorques::new(r * p.f_long_r, r * p.f_long_l);
    assert!((tau.right - 0.001995).abs() < 1e-9 && (tau.left - 0.014250).abs() < 1e-9);
    let mut d = SlipState::zeros();
    plant.rhs(0.0, &s, tau, &mut d);
    for i in 9..14 {
        assert!(d.0[i].abs() < 5e-13, "{}: {}", SlipState::NAMES[i], d.0[i]);
    }
    // linear: zero torque, zero slip
    let plant = SlipPlant::new(params(ContactLaw::Linear)).unwrap();
    let s = SlipState::from_parts([0.0; 9], [0.0, v, v, v / r, v / r]);
    plant.rhs(0.0, &s, WheelTorques::default(), &mut d);
    for i in 9..14 {
        assert!(d.0[i].abs() < 5e-13, "{}: {}", SlipState::NAMES[i], d.0[i]);
    }
}

/// Jacobian ∂ν̇/∂ν at a state by central differences.
fn velocity_jacobian(plant: &SlipPlant, s: &SlipState, tau: WheelTorques) -> [[f64; 5]; 5] {
    let mut j = [[0.0; 5]; 5];
    let h = 1e-7;
    for col in 0..5 {
        let mut sp = *s;
        let mut sm = *s;
        sp.0[9 + col] += h;
        sm.0[9 + col] -= h;
        let (mut dp, mut dm) = (SlipState::zeros(), SlipState::zeros());
        plant.rhs(0.0, &sp, tau, &mut dp);
        plant.rhs(0.0, &sm, tau, &mut dm);
        for row in 0..5 {
            j[row][col] = (dp.0[9 + row] - dm.0[9 + row]) / (2.0 * h);
        }
    }
    j
}

/// Open-loop eigenvalues at rest (docs/model.md §9 table): `linear` −2067.8, −2020.4, −62.8, 0, 0;
/// `linear-rolling` −2067.9, −2020.5, −62.9, −2.27, −0.29. At rest the Jacobian is `H⁻¹K` with
/// `K = ∂Q/∂ν` symmetric, so its eigenvalues are those of `L⁻¹KL⁻ᵀ`.
#[test]
fn eigenvalues_at_rest() {
    for (law, expect, tol) in [
        (
            ContactLaw::Linear,
            [-2067.8, -2020.4, -62.8, 0.0, 0.0],
            [0.05, 0.05, 0.05, 1e-6, 1e-6],
        ),
        (
            ContactLaw::LinearRolling,
            [-2067.9, -2020.5, -62.9, -2.27, -0.29],
            [0.05, 0.05, 0.05, 0.005, 0.005],
        ),
    ] {
        let plant = plant(law);
        let h = plant.reduced_inertia();
        let j = velocity_jacobian(&plant, &SlipState::zeros(), WheelTorques::default());
        // K = H J
        let mut k = [[0.0; 5]; 5];
        for r in 0..5 {
            for c in 0..5 {
                k[r][c] = (0..5).map(|m| h[r][m] * j[m][c]).sum();
            }
        }
        let ev = generalized_sym_eigenvalues(&h, &k);
        println!("{law:?}: eigenvalues at rest {ev:?}");
        for i in 0..5 {
            assert!((ev[i] - expect[i]).abs() <= tol[i], "{law:?}: {ev:?}");
        }
    }
}

/// The yaw divergence of straight cruise at 0.3 m/s (docs/model.md §9: +0.411 1/s, close to
/// `m_r a u / I_eq`): a tiny yaw-rate perturbation of the exact `linear-rolling` cruise
/// equilibrium grows at that rate.
#[test]
fn cruise_yaw_divergence_rate() {
    let p = params(ContactLaw::LinearRolling);
    let r = p.wheel_radius;
    let plant = SlipPlant::new(p).unwrap();
    let v = 0.3;
    let dv = 1e-9;
    let mut y = SlipState::from_parts(
        [0.0; 9],
        [
            0.0,
            v + dv,
            v - dv,
            (v + dv + p.f_long_r / p.c_long) / r,
            (v - dv + p.f_long_l / p.c_long) / r,
        ],
    );
    let tau = WheelTorques::new(r * p.f_long_r, r * p.f_long_l);
    let dt: f64 = 1e-3;
    let mut f = |t: f64, s: &SlipState, d: &mut SlipState| plant.rhs(t, s, tau, d);
    let omega_at = |y: &SlipState| plant.body_twist(y).omega;
    let mut w2 = 0.0;
    for k in 0..4000 {
        if k == 2000 {
            w2 = omega_at(&y);
        }
        Rk4::step(&mut f, k as f64 * dt, dt, &mut y);
    }
    let rate = (omega_at(&y) / w2).ln() / 2.0;
    let noslip = p.mass * p.axle_offset * v / p.i_eq();
    println!("cruise yaw divergence rate {rate:.4} 1/s (no-slip m_r a u / I_eq = {noslip:.4})");
    assert!((rate - 0.411).abs() < 0.005, "{rate}");
}

// ---------------------------------------------------------------- energy balance

/// The slip state with the torque work W and the contact work D appended as quadrature states.
#[derive(Debug, Clone, Copy)]
struct Augmented([f64; 16]);

impl OdeState for Augmented {
    fn zeros() -> Self {
        Augmented([0.0; 16])
    }
    fn as_slice(&self) -> &[f64] {
        &self.0
    }
    fn as_mut_slice(&mut self) -> &mut [f64] {
        &mut self.0
    }
}

fn torques_at(t: f64) -> WheelTorques {
    WheelTorques::new(0.1 + 0.3 * (2.0 * t).sin(), -0.05 + 0.2 * (3.0 * t).cos())
}

/// Integrates 5 s with time-varying torques from a moving, slipping initial state and returns
/// `(max_t |T(t) − T(0) − W(t) − D(t)|, ΔT)`, sampled every 1 ms. The integration is Dopri5
/// with rtol 1e-12, atol 1e-14 (fixed-step RK4 shows the same balance, with the residual
/// falling as h⁴: 1.6e-7, 8.9e-9, 5.2e-10, 3.2e-11 J for h = 200, 100, 50, 25 µs with `linear`,
/// which is truncation error, not model error).
fn energy_residual(law: ContactLaw) -> (f64, f64) {
    let dt: f64 = 1e-3;
    let plant = plant(law);
    let r = plant.params().wheel_radius;
    let s0 = SlipState::from_parts(
        [0.1, -0.2, 0.3, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        [0.02, 0.4, 0.2, 4.0, 2.5],
    );
    let mut y = Augmented([0.0; 16]);
    y.0[..14].copy_from_slice(&s0.0);
    let mut f = |t: f64, a: &Augmented, d: &mut Augmented| {
        let mut s = SlipState::zeros();
        s.0.copy_from_slice(&a.0[..14]);
        let tau = torques_at(t);
        let mut ds = SlipState::zeros();
        plant.rhs(t, &s, tau, &mut ds);
        d.0[..14].copy_from_slice(&ds.0);
        d.0[14] = tau.right * s.theta_dot_r() + tau.left * s.theta_dot_l();
        let fc = plant.contact_forces(&s);
        d.0[15] = fc.power(
            [
                s.rho_dot_r() - r * s.theta_dot_r(),
                s.rho_dot_l() - r * s.theta_dot_l(),
            ],
            [s.eta_dot(), s.eta_dot()],
            [s.rho_dot_r(), s.rho_dot_l()],
        );
    };
    let n = (5.0 / dt).round() as usize;
    let mut worst = 0.0f64;
    let t0 = plant.kinetic_energy(&s0);
    let mut dt_energy = 0.0;
    let mut dp = Dopri5::new(Dopri5Options {
        rtol: 1e-12,
        atol: 1e-14,
        ..Dopri5Options::default()
    })
    .unwrap();
    for k in 0..n {
        dp.integrate(&mut f, k as f64 * dt, (k + 1) as f64 * dt, &mut y)
            .unwrap();
        let mut s = SlipState::zeros();
        s.0.copy_from_slice(&y.0[..14]);
        let tk = plant.kinetic_energy(&s);
        worst = worst.max((tk - t0 - y.0[14] - y.0[15]).abs());
        dt_energy = tk - t0;
    }
    (worst, dt_energy)
}

/// With `none`, the kinetic energy changes exactly by the work of the torques.
#[test]
fn energy_balance_without_contact() {
    let (res, de) = energy_residual(ContactLaw::None);
    println!("energy, contact none: residual {res:.3e} J, ΔT = {de:.4} J");
    assert!(res <= 1e-9, "{res}");
    assert!(de.abs() > 1.0);
}

/// With `linear`, by torque work plus the (negative) contact dissipation.
#[test]
fn energy_balance_with_linear_contact() {
    let (res, de) = energy_residual(ContactLaw::Linear);
    println!("energy, contact linear: residual {res:.3e} J, ΔT = {de:.4} J");
    assert!(res <= 1e-9, "{res}");
}

/// The same with rolling resistance and the saturating law (their dissipation included).
#[test]
fn energy_balance_with_rolling_resistance() {
    for law in [ContactLaw::LinearRolling, ContactLaw::Saturating] {
        let (res, de) = energy_residual(law);
        println!("energy, contact {law:?}: residual {res:.3e} J, ΔT = {de:.4} J");
        assert!(res <= 1e-9, "{law:?}: {res}");
    }
}

// ---------------------------------------------------------------- no-slip limit

/// The arc test: from rest with P0 at the origin, constant torques (0.1, 0.08) N·m for 3 s,
/// `linear` contact with C_long = C_lat = C. Returns the largest difference of (x, y, φ) of the
/// centre of mass between the slip and the no-slip model over the samples every 1 ms.
fn arc_error(c: f64) -> f64 {
    arc_error_with(c, ContactLaw::Linear, WheelTorques::new(0.1, 0.08))
}

fn arc_error_with(c: f64, law: ContactLaw, tau: WheelTorques) -> f64 {
    let p = RobotParams {
        contact: law,
        c_long: c,
        c_lat: c,
        ..RobotParams::default()
    };
    let slip = SlipPlant::new(p).unwrap();
    let noslip = NoSlipPlant::new(p).unwrap();
    // well inside RK4's stability limit 2.785 / (4.14 C)
    let sub = ((4.14 * c * 1e-3) / 0.7).ceil().max(1.0) as usize;
    let h = 1e-3 / sub as f64;
    let mut ys = slip.initial_state(Pose2::default());
    let mut yn = noslip.initial_state(Pose2::default());
    let mut fs = |t: f64, s: &SlipState, d: &mut SlipState| slip.rhs(t, s, tau, d);
    let mut fnn = |t: f64, s: &NoSlipState, d: &mut NoSlipState| noslip.rhs(t, s, tau, d);
    let mut err = 0.0f64;
    for k in 0..3000 {
        for j in 0..sub {
            let t = k as f64 * 1e-3 + j as f64 * h;
            Rk4::step(&mut fs, t, h, &mut ys);
            Rk4::step(&mut fnn, t, h, &mut yn);
        }
        let (a, b) = (slip.com_pose(&ys), noslip.com_pose(&yn));
        err = err
            .max((a.x - b.x).abs())
            .max((a.y - b.y).abs())
            .max((a.phi - b.phi).abs());
    }
    err
}

/// As C grows the slip model converges to the no-slip model with error ∝ 1/C.
#[test]
fn no_slip_limit_first_order_in_one_over_c() {
    let e2 = arc_error(1e2);
    let e3 = arc_error(1e3);
    println!("arc test: C = 1e2: {e2:.3e}, 1e3: {e3:.3e}");
    let ratio = e2 / e3;
    assert!((8.0..12.0).contains(&ratio), "ratio {ratio}");
    // docs/model.md §10's independent implementation: 1.16e-2 and 1.30e-3
    assert!((e2 / 1.16e-2 - 1.0).abs() < 0.01, "{e2}");
    assert!((e3 / 1.30e-3 - 1.0).abs() < 0.01, "{e3}");
}

/// The full table C = 1e2 … 1e5 (slow in debug: C = 1e5 needs 4 µs steps).
/// `cargo test -p fractrack-sim --release --test model -- --ignored no_slip_limit_table --nocapture`
#[test]
#[ignore]
fn no_slip_limit_table() {
    let errs: Vec<f64> = [1e2, 1e3, 1e4, 1e5].iter().map(|&c| arc_error(c)).collect();
    for (c, e) in [1e2, 1e3, 1e4, 1e5].iter().zip(&errs) {
        println!(
            "arc test C = {c:e}: max |Δ(x, y, φ)| = {e:.3e}  (C·err = {:.4})",
            c * e
        );
    }
    for (e, m) in errs.iter().zip([1.16e-2, 1.30e-3, 1.31e-4, 1.32e-5]) {
        assert!((e / m - 1.0).abs() < 0.01, "{e} vs docs/model.md {m}");
    }
    // first order in 1/C: the ratio tends to 10 (docs/model.md's own table: 8.9, 9.9, 9.9)
    for w in errs.windows(2) {
        let ratio = w[0] / w[1];
        assert!((8.0..11.0).contains(&ratio), "ratio {ratio}");
    }
}

// ---------------------------------------------------------------- symmetry

fn run_slip(plant: &SlipPlant, tau: WheelTorques, seconds: f64) -> Vec<SlipState> {
    let dt: f64 = 1e-3;
    let mut y = plant.initial_state(Pose2::default());
    let mut f = |t: f64, s: &SlipState, d: &mut SlipState| plant.rhs(t, s, tau, d);
    let n = (seconds / dt).round() as usize;
    let mut out = vec![y];
    for k in 0..n {
        Rk4::step(&mut f, k as f64 * dt, dt, &mut y);
        out.push(y);
    }
    out
}

/// With `linear`, equal torques drive dead straight.
#[test]
fn equal_torques_drive_straight() {
    let plant = plant(ContactLaw::Linear);
    let path = run_slip(&plant, WheelTorques::new(0.1, 0.1), 5.0);
    for s in &path {
        let p0 = plant.reference_pose(s);
        assert!(p0.y.abs() <= 1e-15 && p0.phi.abs() <= 1e-15, "{p0:?}");
    }
    let end = plant.reference_pose(path.last().unwrap());
    assert!(end.x > 1.0, "{end:?}");
}

/// Mirrored torques give the mirrored path (x same, y and φ negated). For the laws that use
/// the Table II friction levels, which differ left and right, those are made equal first.
#[test]
fn mirrored_torques_mirror_the_path() {
    for law in [
        ContactLaw::Linear,
        ContactLaw::LinearRolling,
        ContactLaw::Saturating,
        ContactLaw::PaperCoulomb,
    ] {
        let plant = SlipPlant::new(RobotParams {
            contact: law,
            f_long_l: 0.021,
            f_lat_l: 0.1545,
            ..RobotParams::default()
        })
        .unwrap();
        let a = run_slip(&plant, WheelTorques::new(0.12, 0.08), 4.0);
        let b = run_slip(&plant, WheelTorques::new(0.08, 0.12), 4.0);
        for (sa, sb) in a.iter().zip(&b) {
            let (pa, pb) = (plant.reference_pose(sa), plant.reference_pose(sb));
            let tol = 1e-12 * (1.0 + pa.x.abs() + pa.y.abs());
            assert!((pa.x - pb.x).abs() <= tol, "{law:?} x {pa:?} {pb:?}");
            assert!((pa.y + pb.y).abs() <= tol, "{law:?} y {pa:?} {pb:?}");
            assert!((pa.phi + pb.phi).abs() <= tol, "{law:?} phi {pa:?} {pb:?}");
        }
        let end = plant.reference_pose(a.last().unwrap());
        assert!(end.phi > 0.0, "{law:?} turns left: {end:?}");
    }
}

// ---------------------------------------------------------------- RK4 order

/// Final slip state after `seconds` with smooth time-varying torques and RK4 step `h`.
fn smooth_run(plant: &SlipPlant, h: f64, seconds: f64) -> SlipState {
    let mut y = SlipState::from_parts(
        [0.0, 0.0, 0.2, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        [0.02, 0.3, 0.25, 3.0, 2.5],
    );
    let mut f = |t: f64, s: &SlipState, d: &mut SlipState| plant.rhs(t, s, torques_at(t), d);
    let n = (seconds / h).round() as usize;
    for k in 0..n {
        Rk4::step(&mut f, k as f64 * h, h, &mut y);
    }
    y
}

fn state_error(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

/// Halving the step divides the error (max over all 14 state entries after 1 s) by ~16: slip
/// model, `linear-rolling`, C = 50 N·s/m so that the steps are well inside the asymptotic
/// range of the slip poles (≈ 200 1/s). With the default C = 500 the ratios for
/// h = 1, 0.5, 0.25, 0.125 ms are 31, 20, 18 (not yet asymptotic: λh up to 2).
#[test]
fn rk4_converges_at_fourth_order_on_the_slip_model() {
    let plant = SlipPlant::new(RobotParams {
        c_long: 50.0,
        c_lat: 50.0,
        ..RobotParams::default()
    })
    .unwrap();
    let t = 1.0;
    let reference = smooth_run(&plant, 2e-5, t);
    let err = |h: f64| state_error(&smooth_run(&plant, h, t).0, &reference.0);
    let (e1, e2, e3) = (err(1e-3), err(5e-4), err(2.5e-4));
    println!(
        "RK4 slip model (C = 50): errors {e1:.3e} {e2:.3e} {e3:.3e}, ratios {:.2} {:.2}",
        e1 / e2,
        e2 / e3
    );
    assert!((14.0..19.0).contains(&(e1 / e2)), "{}", e1 / e2);
    assert!((14.0..19.0).contains(&(e2 / e3)), "{}", e2 / e3);
}

/// The same on the non-stiff no-slip model with large steps (`linear`: no rolling resistance,
/// whose `tanh(ρ̇/ε)` with ε = 1 cm/s is too sharp for 10 ms steps when a wheel reverses).
#[test]
fn rk4_converges_at_fourth_order_on_the_no_slip_model() {
    let plant = NoSlipPlant::new(params(ContactLaw::Linear)).unwrap();
    let run = |h: f64| {
        let mut y = plant.initial_state(Pose2::default());
        y.0[NoSlipState::U] = 0.3;
        let mut f =
            |t: f64, s: &NoSlipState, d: &mut NoSlipState| plant.rhs(t, s, torques_at(t), d);
        let n = (4.0 / h).round() as usize;
        for k in 0..n {
            Rk4::step(&mut f, k as f64 * h, h, &mut y);
        }
        y
    };
    let reference = run(1e-4);
    let err = |h: f64| state_error(&run(h).0, &reference.0);
    let (e1, e2, e3) = (err(0.04), err(0.02), err(0.01));
    println!(
        "RK4 no-slip model: errors {e1:.3e} {e2:.3e} {e3:.3e}, ratios {:.2} {:.2}",
        e1 / e2,
        e2 / e3
    );
    assert!((13.0..19.0).contains(&(e1 / e2)), "{}", e1 / e2);
    assert!((13.0..19.0).contains(&(e2 / e3)), "{}", e2 / e3);
}

proptest! {
    /// The no-slip plant is the projection of the slip model on the no-slip manifold
    /// `ν = Λ θ̇` (docs/model.md §8): `ΛᵀHΛ θ̈ = Λᵀ(Q − n)(Λθ̇)`, with the rolling resistance kept and
    /// the traction forces vanishing (σ = 0, η̇ = 0).
    #[test]
    fn no_slip_plant_is_the_projection_of_the_slip_model(
        u in -1.0f64..1.0,
        w in -2.0f64..2.0,
        phi in -4.0f64..4.0,
        tau in prop::array::uniform2(-0.5f64..0.5),
        rolling in any::<bool>(),
    ) {
        let law = if rolling { ContactLaw::LinearRolling } else { ContactLaw::Linear };
        let p = params(law);
        let (r, b) = (p.wheel_radius, p.half_track);
        let slip = SlipPlant::new(p).unwrap();
        let noslip = NoSlipPlant::new(p).unwrap();
        let td = [(u + b * w) / r, (u - b * w) / r];
        let nu = [0.0, r * td[0], r * td[1], td[0], td[1]];
        let s = SlipState::from_parts([0.0, 0.0, phi, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0], nu);
        let torques = WheelTorques::new(tau[0], tau[1]);
        let (q, n) = slip.q_and_n(&s, torques);
        let h = slip.reduced_inertia();
        // Λ columns: (0, r, 0, 1, 0) and (0, 0, r, 0, 1)
        let lam = [[0.0, 0.0], [r, 0.0], [0.0, r], [1.0, 0.0], [0.0, 1.0]];
        let mut m = [[0.0; 2]; 2];
        let mut g = [0.0; 2];
        for i in 0..2 {
            for k in 0..5 {
                g[i] += lam[k][i] * (q[k] - n[k]);
                for l in 0..5 {
                    for j in 0..2 {
                        m[i][j] += lam[k][i] * h[k][l] * lam[l][j];
                    }
                }
            }
        }
        let det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
        let tdd = [
            (m[1][1] * g[0] - m[0][1] * g[1]) / det,
            (m[0][0] * g[1] - m[1][0] * g[0]) / det,
        ];
        let (udot, wdot) = (r * (tdd[0] + tdd[1]) / 2.0, r * (tdd[0] - tdd[1]) / (2.0 * b));
        let mut y = noslip.initial_state(Pose2::new(0.0, 0.0, phi));
        y.0[NoSlipState::U] = u;
        y.0[NoSlipState::OMEGA] = w;
        let mut d = NoSlipState::zeros();
        noslip.rhs(0.0, &y, torques, &mut d);
        prop_assert!((d.0[NoSlipState::U] - udot).abs() <= 1e-12 * (1.0 + udot.abs()), "{} vs {udot}", d.0[5]);
        prop_assert!((d.0[NoSlipState::OMEGA] - wdot).abs() <= 1e-12 * (1.0 + wdot.abs()), "{} vs {wdot}", d.0[6]);
        // the kinematics agree too: the slip model's q̇ at the same ν
        let mut ds = SlipState::zeros();
        slip.rhs(0.0, &s, torques, &mut ds);
        for i in 0..3 {
            prop_assert!((ds.0[i] - d.0[i]).abs() <= 1e-14, "q̇[{i}]");
        }
    }
}
