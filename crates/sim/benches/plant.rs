//! Plant right-hand side and integrator step costs.
//!
//! `CARGO_TARGET_DIR=/work/target-plant cargo bench -p fractrack-sim --bench plant`
//!
//! Baseline: `matrix_form_rhs`, the explicit `(SᵀMS)⁻¹ Sᵀ(Bτ + F − C − MṠν)` with 9×9 and 9×5
//! matrices and a 5×5 Gaussian elimination; the closed form should be far cheaper. Goal: the
//! closed-form rhs ≤ 0.1 µs.

use divan::{Bencher, black_box};
use fractrack_control::{Pose2, WheelTorques};
use fractrack_sim::integrate::{Dopri5Options, OdeState, Rk4};
use fractrack_sim::plant::{
    ContactLaw, NoSlipPlant, NoSlipState, Plant, RobotParams, SlipPlant, SlipState, matrix_form,
};
use fractrack_sim::run::{IntegratorChoice, OpenLoop, Simulation};

fn main() {
    divan::main();
}

fn moving_state() -> SlipState {
    SlipState::from_parts(
        [0.3, -0.1, 0.7, 0.001, 0.001, 0.2, 0.21, 2.0, 2.1],
        [0.003, 0.31, 0.29, 3.2, 3.0],
    )
}

fn plant(law: ContactLaw) -> SlipPlant {
    SlipPlant::new(RobotParams {
        contact: law,
        ..RobotParams::default()
    })
    .unwrap()
}

const LAWS: [ContactLaw; 5] = ContactLaw::ALL;

/// Closed-form slip rhs, one evaluation, per contact law.
#[divan::bench(args = LAWS)]
fn slip_rhs(bencher: Bencher, law: ContactLaw) {
    let p = plant(law);
    let s = moving_state();
    let tau = WheelTorques::new(0.1, 0.08);
    let mut d = SlipState::zeros();
    bencher.bench_local(|| {
        p.rhs(0.0, black_box(&s), black_box(tau), &mut d);
        black_box(&d);
    });
}

/// Baseline: the matrix form of the same rhs (default contact law).
#[divan::bench]
fn matrix_form_rhs(bencher: Bencher) {
    let p = RobotParams::default();
    let s = moving_state();
    let tau = WheelTorques::new(0.1, 0.08);
    bencher.bench_local(|| {
        black_box(matrix_form::rhs(
            black_box(&p),
            black_box(&s),
            black_box(tau),
        ))
    });
}

/// No-slip rhs, one evaluation.
#[divan::bench]
fn no_slip_rhs(bencher: Bencher) {
    let p = NoSlipPlant::new(RobotParams::default()).unwrap();
    let mut s = p.initial_state(Pose2::new(0.1, 0.2, 0.3));
    s.0[NoSlipState::U] = 0.3;
    s.0[NoSlipState::OMEGA] = 0.2;
    let tau = WheelTorques::new(0.1, 0.08);
    let mut d = NoSlipState::zeros();
    bencher.bench_local(|| {
        p.rhs(0.0, black_box(&s), black_box(tau), &mut d);
        black_box(&d);
    });
}

/// One RK4 step of the slip model (4 rhs evaluations), default contact law.
#[divan::bench]
fn slip_rk4_step(bencher: Bencher) {
    let p = plant(ContactLaw::LinearRolling);
    let tau = WheelTorques::new(0.1, 0.08);
    let y0 = moving_state();
    bencher.bench_local(|| {
        let mut y = black_box(y0);
        let mut f = |t: f64, s: &SlipState, d: &mut SlipState| p.rhs(t, s, tau, d);
        Rk4::step(&mut f, 0.0, black_box(1e-3), &mut y);
        black_box(y)
    });
}

/// The slip model's own RK4 step (`Plant::rk4_step`, what the executor uses): the same
/// stages, the heading's trigonometry from one `sincos` by angle addition (here the sincos is
/// included).
#[divan::bench]
fn slip_rk4_step_fused(bencher: Bencher) {
    let p = plant(ContactLaw::LinearRolling);
    let tau = WheelTorques::new(0.1, 0.08);
    let y0 = moving_state();
    bencher.bench_local(|| {
        let mut y = black_box(y0);
        let heading = p.heading_sin_cos(&y);
        p.rk4_step(0.0, black_box(1e-3), &mut y, heading, tau);
        black_box(y)
    });
}

/// One RK4 step of the no-slip model.
#[divan::bench]
fn no_slip_rk4_step(bencher: Bencher) {
    let p = NoSlipPlant::new(RobotParams::default()).unwrap();
    let tau = WheelTorques::new(0.1, 0.08);
    let mut y0 = p.initial_state(Pose2::new(0.1, 0.2, 0.3));
    y0.0[NoSlipState::U] = 0.3;
    y0.0[NoSlipState::OMEGA] = 0.2;
    bencher.bench_local(|| {
        let mut y = black_box(y0);
        let mut f = |t: f64, s: &NoSlipState, d: &mut NoSlipState| p.rhs(t, s, tau, d);
        Rk4::step(&mut f, 0.0, black_box(1e-3), &mut y);
        black_box(y)
    });
}

/// A whole open-loop second (1000 control steps at 1 ms) through the executor, no observers.
#[divan::bench]
fn executor_one_second(bencher: Bencher) {
    let sim = Simulation::new(
        plant(ContactLaw::LinearRolling),
        Pose2::default(),
        1e-3,
        1000,
        Default::default(),
    )
    .unwrap();
    bencher.bench_local(|| {
        let mut ctl = OpenLoop::new(WheelTorques::new(0.1, 0.08));
        black_box(sim.run(&mut ctl, &mut []).unwrap());
    });
}

/// The same second with adaptive Dopri5 (rtol 1e-9, atol 1e-12) over each control period.
#[divan::bench]
fn executor_one_second_dopri5(bencher: Bencher) {
    let sim = Simulation::new(
        plant(ContactLaw::LinearRolling),
        Pose2::default(),
        1e-3,
        1000,
        IntegratorChoice::Dopri5(Dopri5Options::default()),
    )
    .unwrap();
    bencher.bench_local(|| {
        let mut ctl = OpenLoop::new(WheelTorques::new(0.1, 0.08));
        black_box(sim.run(&mut ctl, &mut []).unwrap());
    });
}
