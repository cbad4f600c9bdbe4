//! Closed-loop costs: one control step (controller + one RK4 step of the slip plant) per
//! preset, and one full paper run per trajectory (Fuzzy-FOPIDF, default duration, metrics
//! only, no output files).
//!
//! `CARGO_TARGET_DIR=... cargo bench -p fractrack-sim --bench closed_loop`
//!
//! Baseline: `plant_rk4_step`, the RK4 step of the slip plant alone under fixed torques; the
//! control steps are reported against it.

use divan::{Bencher, black_box};
use fractrack_control::{Preset, WheelTorques};
use fractrack_sim::integrate::Rk4;
use fractrack_sim::plant::{AnyPlant, Plant, SlipPlant, SlipState};
use fractrack_sim::run::{ControlPolicy, Measurement};
use fractrack_sim::scenario::BuiltScenario;
use fractrack_sim::study::{PAPER_TRAJECTORIES, Run, paper_scenario};

fn main() {
    divan::main();
}

fn built(traj: &str, preset: Preset) -> BuiltScenario {
    paper_scenario(traj, preset)
        .expect("paper scenario")
        .build()
        .expect("valid")
}

fn slip_plant(b: &BuiltScenario) -> SlipPlant {
    match b.simulation.plant() {
        AnyPlant::Slip(p) => p.clone(),
        AnyPlant::NoSlip(_) => unreachable!("the paper runs use the slip model"),
    }
}

/// One closed-loop step: measure, controller update (outer loop, scheduler, two FOPIDF
/// channels), one RK4 step of the slip plant over 1 ms.
fn step(
    plant: &SlipPlant,
    ctl: &mut dyn ControlPolicy,
    y: &mut SlipState,
    k: usize,
    dt: f64,
) -> WheelTorques {
    let t = k as f64 * dt;
    let o = plant.outputs(y);
    let m = Measurement {
        pose: o.pose,
        twist: o.twist,
    };
    let tau = ctl.update(t, &m).torques;
    let mut f = |tt: f64, s: &SlipState, d: &mut SlipState| plant.rhs(tt, s, tau, d);
    Rk4::step(&mut f, t, dt, y);
    tau
}

#[divan::bench]
fn plant_rk4_step(bencher: Bencher) {
    let b = built("lemniscate", Preset::Pid);
    let plant = slip_plant(&b);
    let mut y = plant.initial_state(Default::default());
    let tau = WheelTorques::new(0.3, 0.2);
    bencher.bench_local(|| {
        let mut f = |tt: f64, s: &SlipState, d: &mut SlipState| plant.rhs(tt, s, tau, d);
        Rk4::step(&mut f, 0.0, 1e-3, &mut y);
        if y.0[0] > 1e3 {
            y = plant.initial_state(Default::default());
        }
        black_box(&y);
    });
}

#[divan::bench(args = Preset::ALL)]
fn control_step(bencher: Bencher, preset: Preset) {
    let b = built("lemniscate", preset);
    let plant = slip_plant(&b);
    let mut ctl = b.controller().expect("controller");
    let mut y = plant.initial_state(Default::default());
    // a few seconds of history first: the operators' memory and the robot on its way
    let mut k = 0;
    while k < 3000 {
        step(&plant, ctl.as_mut(), &mut y, k, 1e-3);
        k += 1;
    }
    bencher.bench_local(|| {
        k += 1;
        black_box(step(&plant, ctl.as_mut(), &mut y, k, 1e-3))
    });
}

/// A whole paper run (Fuzzy-FOPIDF, default duration: line 20 s, l-shape 10 s, sinusoid 20 s,
/// circle 4π s, lemniscate 50 s at 1 ms), metrics only.
#[divan::bench(args = PAPER_TRAJECTORIES, sample_count = 5, sample_size = 1)]
fn paper_run(bencher: Bencher, traj: &str) {
    let b = built(traj, Preset::FuzzyFopidf);
    bencher.bench_local(|| black_box(Run::of(&b).execute().expect("runs")));
}
