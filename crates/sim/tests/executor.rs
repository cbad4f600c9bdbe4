//! The executor with controllers and observers plugged in from outside, and the scenario
//! schema's round trip.

use fractrack_control::{Pose2, WheelTorques};
use fractrack_sim::SimError;
use fractrack_sim::integrate::Dopri5Options;
use fractrack_sim::observer::{Observer, Recorder};
use fractrack_sim::plant::{ContactLaw, NoSlipPlant, RobotParams, SlipPlant};
use fractrack_sim::run::{IntegratorChoice, Measurement, OpenLoop, Sample, Simulation};
use fractrack_sim::scenario::Scenario;
use proptest::prelude::*;

/// A feedback law written as a closure goes through the same executor: a proportional speed
/// and yaw-rate loop holds v = 0.3 m/s, ω = 0 against the unequal rolling resistance and the
/// open-loop yaw divergence.
#[test]
fn closure_controller_closes_the_loop() {
    let plant = SlipPlant::new(RobotParams::default()).unwrap();
    let sim = Simulation::new(
        plant,
        Pose2::default(),
        1e-3,
        5000,
        IntegratorChoice::default(),
    )
    .unwrap();
    let mut ctl = |_t: f64, m: &Measurement| {
        let u_v = 10.0 * (0.3 - m.twist.v);
        let u_w = 1.0 * (0.0 - m.twist.omega);
        WheelTorques::new(u_v + u_w, u_v - u_w)
    };
    let mut rec = Recorder::default();
    sim.run(&mut ctl, &mut [&mut rec]).unwrap();
    let last = rec.samples.last().unwrap();
    // a P loop leaves a small steady error against the rolling resistance
    assert!((last.outputs.twist.v - 0.3).abs() < 2e-3, "{last:?}");
    assert!(last.outputs.twist.omega.abs() < 0.02, "{last:?}");
}

/// Observers see every sample once, in order, then `finish`.
#[test]
fn observers_see_every_sample_in_order() {
    #[derive(Default)]
    struct Counter {
        next: usize,
        finished: bool,
    }
    impl Observer for Counter {
        fn observe(&mut self, s: &Sample) -> Result<(), SimError> {
            assert_eq!(s.k, self.next);
            assert_eq!(s.t, s.k as f64 * 0.002);
            self.next += 1;
            Ok(())
        }
        fn finish(&mut self) -> Result<(), SimError> {
            self.finished = true;
            Ok(())
        }
    }
    let plant = NoSlipPlant::new(RobotParams::default()).unwrap();
    let sim = Simulation::new(
        plant,
        Pose2::new(1.0, 2.0, 0.5),
        0.002,
        250,
        Default::default(),
    )
    .unwrap();
    let (mut a, mut b) = (Counter::default(), Counter::default());
    let summary = sim
        .run(
            &mut OpenLoop::new(WheelTorques::new(0.1, 0.1)),
            &mut [&mut a, &mut b],
        )
        .unwrap();
    assert_eq!((a.next, b.next, summary.steps), (251, 251, 250));
    assert!(a.finished && b.finished);
    assert_eq!(summary.final_time, 0.5);
}

/// An observer's failure stops the run with that error.
#[test]
fn observer_errors_stop_the_run() {
    struct Failing;
    impl Observer for Failing {
        fn observe(&mut self, s: &Sample) -> Result<(), SimError> {
            if s.k == 10 {
                Err(std::io::Error::other("disk full").into())
            } else {
                Ok(())
            }
        }
    }
    let plant = SlipPlant::new(RobotParams::default()).unwrap();
    let sim = Simulation::new(plant, Pose2::default(), 1e-3, 100, Default::default()).unwrap();
    let e = sim
        .run(
            &mut OpenLoop::new(WheelTorques::default()),
            &mut [&mut Failing],
        )
        .unwrap_err();
    assert!(e.to_string().contains("disk full"), "{e}");
}

/// The adaptive integrator with a minimum step above what the stiff slip poles need reports
/// the collapse with the time instead of looping or returning NaN.
#[test]
fn adaptive_step_collapse_is_an_error_with_the_time() {
    let plant = SlipPlant::new(RobotParams {
        c_long: 1e5,
        c_lat: 1e5,
        ..RobotParams::default()
    })
    .unwrap();
    let sim = Simulation::new(
        plant,
        Pose2::default(),
        1e-3,
        1000,
        IntegratorChoice::Dopri5(Dopri5Options {
            h_min: 1e-4,
            ..Dopri5Options::default()
        }),
    )
    .unwrap();
    match sim.run(&mut OpenLoop::new(WheelTorques::new(0.5, 0.1)), &mut []) {
        Err(SimError::StepSizeTooSmall { time, step }) => {
            assert!((0.0..1.0).contains(&time) && step < 1e-4, "{time} {step}")
        }
        other => panic!("{other:?}"),
    }
}

/// Every contact law runs through a scenario; the filled-in file re-runs bit for bit.
#[test]
fn every_contact_law_runs_from_a_scenario() {
    for law in [
        "linear-rolling",
        "linear",
        "saturating",
        "paper-coulomb",
        "none",
    ] {
        for model in ["slip", "no-slip"] {
            let text = format!(
                "[robot]\ncontact = \"{law}\"\nmodel = \"{model}\"\nlateral_disturbance = true\n\
                 [controller]\nkind = \"open-loop\"\ntorques = [0.1, 0.05]\n\
                 [simulation]\nduration = 0.2\n"
            );
            let s = Scenario::from_toml_str(&text, "t").unwrap();
            let mut a = Recorder::default();
            s.build().unwrap().run(&mut [&mut a]).unwrap();
            let again = Scenario::from_toml_str(&s.to_toml_string().unwrap(), "t").unwrap();
            let mut b = Recorder::default();
            again.build().unwrap().run(&mut [&mut b]).unwrap();
            assert_eq!(a.samples, b.samples, "{law} {model}");
            assert_eq!(a.samples.len(), 201);
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]
    /// Any valid parameter set survives the write-back exactly (shortest round-trip floats).
    #[test]
    fn filled_scenario_round_trips_exactly(
        mass in 0.1f64..100.0,
        a in -0.3f64..0.3,
        c in 1.0f64..1e6,
        eps in 1e-6f64..1.0,
        dt in 1e-5f64..1e-2,
        tau in prop::array::uniform2(-1.0f64..1.0),
        phi in -10.0f64..10.0,
        law in 0usize..5,
    ) {
        let law = ContactLaw::ALL[law];
        let law = toml::Value::try_from(law).unwrap();
        let text = format!(
            "[robot]\nmass = {mass:?}\naxle_offset = {a:?}\nc_long = {c:?}\nepsilon = {eps:?}\n\
             contact = {law}\n[robot.initial]\nphi = {phi:?}\n\
             [controller]\nkind = \"open-loop\"\ntorques = [{:?}, {:?}]\n\
             [simulation]\nduration = 1.0\ndt = {dt:?}\n",
            tau[0], tau[1]
        );
        let s = Scenario::from_toml_str(&text, "p").unwrap();
        prop_assert_eq!(s.robot.params.mass, mass);
        prop_assert_eq!(s.robot.initial.phi, phi);
        let back = Scenario::from_toml_str(&s.to_toml_string().unwrap(), "p").unwrap();
        prop_assert_eq!(&back, &s);
        prop_assert!(s.build().is_ok());
    }
}

#[test]
fn a_set_cancel_flag_interrupts_the_run_and_writes_no_file() {
    use fractrack_sim::termination::Termination;
    use std::sync::atomic::AtomicBool;
    let text = "[trajectory]\nkind = \"line\"\n[controller]\nkind = \"pid\"\n\
                [simulation]\nduration = 3.0\n";
    let built = fractrack_sim::scenario::Scenario::from_toml_str(text, "t")
        .unwrap()
        .build()
        .unwrap();
    let dir = tempfile::tempdir().unwrap();
    let stop = AtomicBool::new(true);
    let out = fractrack_sim::study::Run::of(&built)
        .cancel_on(&stop)
        .into_dir(dir.path())
        .execute()
        .unwrap();
    // the flag is seen at the first sample
    assert_eq!(out.termination, Termination::Interrupted { time: 0.0 });
    assert_eq!(out.termination.incomplete(), None);
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
    // an unset flag changes nothing
    let go = AtomicBool::new(false);
    let a = fractrack_sim::study::Run::of(&built)
        .cancel_on(&go)
        .execute()
        .unwrap();
    let b = fractrack_sim::study::Run::of(&built).execute().unwrap();
    assert_eq!(a, b);
    assert!(a.termination.is_finished());
}
