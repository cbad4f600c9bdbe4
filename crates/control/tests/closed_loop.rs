//! The two-loop controller closing the loop on an idealised robot: unicycle kinematics of P0
//! with the no-slip model's acceleration gains (docs/model.md §9), `v̇ = c_v (τ_r + τ_l)`,
//! `ω̇ = c_ω (τ_r − τ_l)`, explicit Euler at 1 ms. Not the plant (that is `fractrack-sim`'s):
//! a check that signs, mixing and composition make every preset track.

use fractrack_control::trajectory::{Circle, LShape, Lemniscate, Line, Sinusoid, Trajectory};
use fractrack_control::{
    Controller, FuzzyScheduler, InnerLoop, KinematicController, Pose2, Preset, TrackingPoint,
    Twist, TwoLoopController,
};

const C_V: f64 = 0.597757;
const C_W: f64 = 4.095720;

fn scheduler() -> FuzzyScheduler {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../fis/fuzzy-fopidf.fll");
    let engine = fractrack_formats::read_path(std::path::Path::new(path)).unwrap();
    FuzzyScheduler::new(engine.build().unwrap()).unwrap()
}

fn controller(preset: Preset, point: TrackingPoint) -> TwoLoopController {
    let mut b = InnerLoop::builder(preset).dt(1e-3).horizon(60.0);
    if preset.is_fuzzy() {
        b = b.scheduler(scheduler());
    }
    TwoLoopController::new(KinematicController::default(), b.build().unwrap(), point).unwrap()
}

/// Runs `duration` s; returns the position error of P0 at the end.
fn final_error(c: &mut dyn Controller, tr: &dyn Trajectory, duration: f64) -> f64 {
    let dt = 1e-3;
    let n = (duration / dt).round() as usize;
    let mut pose = Pose2::default();
    let mut twist = Twist::default();
    for k in 0..n {
        let t = k as f64 * dt;
        let out = c.step(t, &pose, &twist, &tr.sample(t));
        let (tr_, tl) = (out.inner.torques.right, out.inner.torques.left);
        assert!(
            tr_.is_finite() && tl.is_finite(),
            "{}: non-finite torque at t = {t}",
            tr.name()
        );
        pose.x += dt * twist.v * pose.phi.cos();
        pose.y += dt * twist.v * pose.phi.sin();
        pose.phi += dt * twist.omega;
        twist.v += dt * C_V * (tr_ + tl);
        twist.omega += dt * C_W * (tr_ - tl);
    }
    let r = tr.sample(n as f64 * dt);
    (r.x - pose.x).hypot(r.y - pose.y)
}

fn check_tracking(trajectories: &[Box<dyn Trajectory>]) {
    for preset in Preset::ALL {
        for tr in trajectories {
            let mut c = controller(preset, TrackingPoint::AxleMidpoint);
            let e = final_error(&mut c, tr.as_ref(), 10.0);
            eprintln!("{preset:>12} {:>10}: error after 10 s {e:.5} m", tr.name());
            // every trajectory starts 0.2–1 m or π/4 off: a loop that tracks is well inside
            assert!(e < 0.1, "{preset} on {}: final error {e} m", tr.name());
        }
    }
}

#[test]
fn every_preset_tracks_the_corner_and_the_circle() {
    check_tracking(&[Box::new(LShape::new()), Box::new(Circle::default())]);
}

/// The full matrix (about 10 s in a debug build):
/// `cargo test -p fractrack-control --test closed_loop -- --ignored --nocapture`.
#[test]
#[ignore]
fn every_preset_tracks_every_trajectory() {
    check_tracking(&[
        Box::new(Line::new()),
        Box::new(LShape::new()),
        Box::new(Sinusoid::new()),
        Box::new(Circle::default()),
        Box::new(Lemniscate::default()),
    ]);
}

#[test]
fn reset_reproduces_the_run() {
    let circle = Circle::default();
    let mut c = controller(Preset::FuzzyFopidf, TrackingPoint::AxleMidpoint);
    let a = final_error(&mut c, &circle, 2.0);
    c.reset();
    let b = final_error(&mut c, &circle, 2.0);
    assert_eq!(a.to_bits(), b.to_bits());
}

#[test]
fn tracking_the_centre_of_mass_tracks_a_different_point() {
    let a = TrackingPoint::DEFAULT_A;
    let point = TrackingPoint::CenterOfMass { a };
    let g = point.from_p0(&Pose2::new(1.0, 2.0, std::f64::consts::FRAC_PI_2));
    assert!((g.x - 1.0).abs() < 1e-15 && (g.y - (2.0 - a)).abs() < 1e-15);
    // on the circle the CoM tracks the reference, so P0 ends up off it
    let circle = Circle::default();
    let mut c = controller(Preset::Pid, point);
    let e_p0 = final_error(&mut c, &circle, 12.0);
    assert!(e_p0 > 0.01, "P0 error {e_p0} m while tracking the CoM");
    assert!(
        TwoLoopController::new(
            KinematicController::default(),
            InnerLoop::builder(Preset::Pid).build().unwrap(),
            TrackingPoint::CenterOfMass { a: f64::NAN }
        )
        .is_err()
    );
}

#[test]
fn controllers_can_move_between_threads() {
    fn send_sync<T: Send + Sync + Clone>() {}
    send_sync::<TwoLoopController>();
    send_sync::<fractrack_control::trajectory::AnyTrajectory>();
}

/// `step_with_heading` given `libm::sincos` of the measured heading (or nothing) is `step` bit
/// for bit, for both tracking points: one sincos serves the tracked point and its error.
#[test]
fn step_with_the_headings_sincos_is_step() {
    for point in [
        TrackingPoint::AxleMidpoint,
        TrackingPoint::CenterOfMass { a: 0.05 },
    ] {
        for preset in Preset::ALL {
            let (mut a, mut b, mut c) = (
                controller(preset, point),
                controller(preset, point),
                controller(preset, point),
            );
            let tr = Lemniscate::default();
            for k in 0..2000 {
                let t = k as f64 * 1e-3;
                let pose = Pose2::new(0.01 * t, -0.02 * t, 0.4 + 0.7 * t);
                let twist = Twist::new(0.2, 0.3 * libm::sin(t));
                let r = tr.sample(t);
                let want = a.step(t, &pose, &twist, &r);
                let given = b.step_with_heading(t, &pose, Some(libm::sincos(pose.phi)), &twist, &r);
                let none = c.step_with_heading(t, &pose, None, &twist, &r);
                assert_eq!(
                    format!("{want:?}"),
                    format!("{given:?}"),
                    "{preset:?} {point:?} {k}"
                );
                assert_eq!(
                    format!("{want:?}"),
                    format!("{none:?}"),
                    "{preset:?} {point:?} {k}"
                );
            }
        }
    }
}
