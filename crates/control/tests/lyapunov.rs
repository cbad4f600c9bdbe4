//! The kinematic law's Lyapunov function (docs/control.md eq. 8) decreases along a no-slip,
//! perfect-inner-loop run: the tracked point moves as a unicycle driven directly by
//! `(v_ref, ω_ref)`, integrated with RK4 at a step far below the loop's time constants.

use fractrack_control::trajectory::{Circle, Lemniscate, Line, Sinusoid, Trajectory, Waypoints};
use fractrack_control::{KinematicController, KinematicGains, Pose2, TrackingError};

/// Unicycle `ẋ = v cos φ, ẏ = v sin φ, φ̇ = ω` with `(v, ω)` from the kinematic law.
fn rate(k: &KinematicController, tr: &dyn Trajectory, t: f64, p: [f64; 3]) -> [f64; 3] {
    let out = k.step(&Pose2::new(p[0], p[1], p[2]), &tr.sample(t));
    let (v, w) = (out.reference.v, out.reference.omega);
    [v * p[2].cos(), v * p[2].sin(), w]
}

fn rk4(k: &KinematicController, tr: &dyn Trajectory, t: f64, h: f64, p: [f64; 3]) -> [f64; 3] {
    let add =
        |p: [f64; 3], d: [f64; 3], s: f64| [p[0] + s * d[0], p[1] + s * d[1], p[2] + s * d[2]];
    let k1 = rate(k, tr, t, p);
    let k2 = rate(k, tr, t + h / 2.0, add(p, k1, h / 2.0));
    let k3 = rate(k, tr, t + h / 2.0, add(p, k2, h / 2.0));
    let k4 = rate(k, tr, t + h, add(p, k3, h));
    [
        p[0] + h / 6.0 * (k1[0] + 2.0 * k2[0] + 2.0 * k3[0] + k4[0]),
        p[1] + h / 6.0 * (k1[1] + 2.0 * k2[1] + 2.0 * k3[1] + k4[1]),
        p[2] + h / 6.0 * (k1[2] + 2.0 * k2[2] + 2.0 * k3[2] + k4[2]),
    ]
}

/// Runs for `duration` s from `start`; asserts V never increases (beyond rounding) and returns
/// (V(0), V(end)).
fn check(gains: KinematicGains, tr: &dyn Trajectory, start: Pose2, duration: f64) -> (f64, f64) {
    let k = KinematicController::new(gains).unwrap();
    let h = 1e-4;
    let steps = (duration / h).round() as usize;
    let mut p = [start.x, start.y, start.phi];
    let v_of = |t: f64, p: [f64; 3]| {
        TrackingError::of(&Pose2::new(p[0], p[1], p[2]), &tr.sample(t)).lyapunov(gains.ky)
    };
    let v0 = v_of(0.0, p);
    let mut prev = v0;
    for i in 0..steps {
        let t = i as f64 * h;
        p = rk4(&k, tr, t, h, p);
        let v = v_of((i + 1) as f64 * h, p);
        assert!(
            v <= prev + 1e-12 * (1.0 + prev),
            "{}: V rose from {prev} to {v} at t = {}",
            tr.name(),
            (i + 1) as f64 * h
        );
        prev = v;
    }
    (v0, prev)
}

#[test]
fn lyapunov_function_decreases_on_several_trajectories_and_initial_errors() {
    let paper = KinematicGains::PAPER;
    let soft = KinematicGains {
        kx: 0.8,
        ky: 5.0,
        kphi: 3.0,
    };
    let waypoints = Waypoints::from_rows(&[
        (0.0, 0.0, 0.0),
        (2.0, 1.0, 0.5),
        (4.0, 1.5, 1.5),
        (6.0, 1.0, 2.5),
        (8.0, 0.0, 3.0),
    ])
    .unwrap();
    let cases: Vec<(KinematicGains, Box<dyn Trajectory>, Pose2)> = vec![
        // the paper's initial states: P0 at the origin heading +x
        (paper, Box::new(Line::new()), Pose2::new(0.0, 0.0, 0.0)),
        (
            paper,
            Box::new(Circle::default()),
            Pose2::new(0.0, 0.0, 0.0),
        ),
        (paper, Box::new(Sinusoid::new()), Pose2::new(0.0, 0.0, 0.0)),
        (
            paper,
            Box::new(Lemniscate::default()),
            Pose2::new(0.0, 0.0, 0.0),
        ),
        // larger errors, heading errors beyond ±π/2, other gains
        (
            paper,
            Box::new(Circle::default()),
            Pose2::new(0.5, 0.3, 2.5),
        ),
        (soft, Box::new(Sinusoid::new()), Pose2::new(-0.5, 1.0, -2.0)),
        (
            soft,
            Box::new(Lemniscate::new(2.0, 30.0).unwrap()),
            Pose2::new(1.0, -1.0, 3.0),
        ),
        (soft, Box::new(waypoints), Pose2::new(0.3, -0.4, 1.0)),
    ];
    for (gains, tr, start) in &cases {
        let (v0, v_end) = check(*gains, tr.as_ref(), *start, 4.0);
        assert!(
            v_end < 0.5 * v0,
            "{}: V only went from {v0} to {v_end}",
            tr.name()
        );
    }
}
