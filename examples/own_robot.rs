//! Putting the Fuzzy-FOPIDF controller on your own robot: the library API without scenario files.
//!
//! A robot's control task does, once per control period: read the pose and body twist of the
//! axle midpoint, sample the reference trajectory, step the controller, send the torques. This
//! example builds that controller from the library's parts — the paper's fuzzy scheduler
//! (`fis/fuzzy-fopidf.fll`), the FOPIDF inner loop, the Lyapunov outer loop — and, in place of
//! a real robot, closes the loop around the simulated slip plant with an RK4 step.
//!
//! ```sh
//! cargo run --release --example own_robot
//! ```

use fractrack_control::trajectory::{Lemniscate, Trajectory};
use fractrack_control::{
    Controller, FuzzyScheduler, InnerLoop, KinematicController, KinematicGains, Pose2, Preset,
    TrackingPoint, TwoLoopController,
};
use fractrack_sim::integrate::Rk4;
use fractrack_sim::plant::{Plant, RobotParams, SlipPlant};

fn main() -> anyhow::Result<()> {
    let dt = 0.001; // control period, s
    let trajectory = Lemniscate::new(1.0, 50.0)?; // A = 1 m, P = 50 s
    let duration = 20.0; // s

    // The controller: built once, validated once; `step` cannot fail and does not allocate.
    let fis = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("fis/fuzzy-fopidf.fll");
    let system = fractrack_formats::read_path(&fis)?.build()?; // buffers sized here, once
    let scheduler = FuzzyScheduler::new(system)?;
    let inner = InnerLoop::builder(Preset::FuzzyFopidf)
        .dt(dt)
        .horizon(duration)
        .scheduler(scheduler)
        .torque_limit(Some(5.0)) // N·m per wheel, with conditional-integration anti-windup
        .build()?;
    let outer = KinematicController::new(KinematicGains::PAPER)?;
    let mut controller = TwoLoopController::new(outer, inner, TrackingPoint::AxleMidpoint)?;

    // The "robot": the slip model with Table II parameters, at rest at the origin.
    let plant = SlipPlant::new(RobotParams::default())?;
    let mut state = plant.initial_state(Pose2::default());

    let n = (duration / dt).round() as usize;
    let mut worst_last_half: f64 = 0.0;
    for k in 0..=n {
        let t = k as f64 * dt; // a product, never an accumulated sum
        let pose = plant.reference_pose(&state); // measured pose of the axle midpoint
        let twist = plant.body_twist(&state); // measured (v, ω)
        let out = controller.step(t, &pose, &twist, &trajectory.sample(t));
        if k >= n / 2 {
            worst_last_half = worst_last_half.max(out.error.distance());
        }
        if k % 5000 == 0 {
            println!(
                "t = {t:5.1} s  e = {:.4} m  v_ref = {:+.3} m/s  ω_ref = {:+.3} rad/s  \
                 K_P = {:.2}  τ = ({:+.3}, {:+.3}) N·m",
                out.error.distance(),
                out.reference.v,
                out.reference.omega,
                out.inner.gains.kp,
                out.inner.torques.right,
                out.inner.torques.left,
            );
        }
        if k < n {
            // hold the torques over [t_k, t_k+1) and advance the robot
            let torques = out.inner.torques;
            Rk4::step(
                &mut |tt, s: &_, d: &mut _| plant.rhs(tt, s, torques, d),
                t,
                dt,
                &mut state,
            );
        }
    }
    println!("largest position error over the last half: {worst_last_half:.4} m");
    Ok(())
}
