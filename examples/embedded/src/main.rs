//! The paper's Fuzzy-FOPIDF controller on a Cortex-M4F microcontroller.
//!
//! At start-up the firmware builds the built-in gain scheduler (the FLL text of
//! `fis/fuzzy-fopidf.fll`, read by the `no_std` FLL reader into a heap of 64 KiB) and the
//! two-loop controller; then it runs the control loop, allocation-free: each period it reads
//! the robot's pose and twist, and writes the wheel torques. Here the "robot" is a simple
//! stand-in driven by the torques ([`Robot`]), so that the loop is closed and the example is
//! self-contained; on a real robot `measure` and `apply` are the sensor and motor drivers.
//!
//! Build (from this directory):
//!
//! ```text
//! rustup target add thumbv7em-none-eabihf
//! cargo build --locked --release --target thumbv7em-none-eabihf
//! ```
#![no_std]
#![no_main]

use core::mem::MaybeUninit;

use cortex_m_rt::entry;
use embedded_alloc::LlffHeap as Heap;
use panic_halt as _;

use fractrack_control::trajectory::{Lemniscate, Trajectory};
use fractrack_control::{
    Controller, InnerLoop, KinematicController, Pose2, Preset, TrackingPoint, Twist,
    TwoLoopController, WheelTorques, builtin,
};

#[global_allocator]
static HEAP: Heap = Heap::empty();

/// Bytes of heap for building the scheduler and the controller.
const HEAP_SIZE: usize = 64 * 1024;

/// The control period, s (1 kHz).
const DT: f64 = 0.001;

/// Whatever goes wrong at start-up: stop here (a debugger shows where).
fn halt() -> ! {
    loop {
        cortex_m::asm::bkpt();
    }
}

#[entry]
fn main() -> ! {
    {
        static mut HEAP_MEMORY: [MaybeUninit<u8>; HEAP_SIZE] = [MaybeUninit::uninit(); HEAP_SIZE];
        // SAFETY: called once, before anything allocates; the buffer is used by the heap only
        unsafe { HEAP.init(&raw mut HEAP_MEMORY as usize, HEAP_SIZE) }
    }
    let Ok(scheduler) = builtin::scheduler() else {
        halt()
    };
    let Ok(inner) = InnerLoop::builder(Preset::FuzzyFopidf)
        .dt(DT)
        .scheduler(scheduler)
        .build()
    else {
        halt()
    };
    let Ok(mut controller) = TwoLoopController::new(
        KinematicController::default(),
        inner,
        TrackingPoint::default(),
    ) else {
        halt()
    };
    let path = Lemniscate::default();
    let mut robot = Robot::default();
    let mut k: u32 = 0;
    loop {
        let t = f64::from(k) * DT;
        let (pose, twist) = robot.measure();
        let out = controller.step(t, &pose, &twist, &path.sample(t));
        // the motor driver's register, in effect: the compiler must compute the torques
        robot.apply(&core::hint::black_box(out.torques));
        k = k.wrapping_add(1);
    }
}

/// A stand-in for the robot: unicycle kinematics whose speeds follow the torques,
/// `v̇ = (τ_r + τ_l)/M − v/T`, `ω̇ = (τ_r − τ_l)/J − ω/T` (M = 10, J = 1, T = 0.5 s, in the
/// units that make them a plausible small robot), integrated with Euler steps of `DT`.
#[derive(Default)]
struct Robot {
    pose: Pose2,
    twist: Twist,
}

impl Robot {
    fn measure(&self) -> (Pose2, Twist) {
        (self.pose, self.twist)
    }

    fn apply(&mut self, tau: &WheelTorques) {
        const M: f64 = 10.0;
        const J: f64 = 1.0;
        const T: f64 = 0.5;
        let tw = &mut self.twist;
        tw.v += DT * ((tau.right + tau.left) / M - tw.v / T);
        tw.omega += DT * ((tau.right - tau.left) / J - tw.omega / T);
        let (s, c) = libm::sincos(self.pose.phi);
        self.pose.x += DT * tw.v * c;
        self.pose.y += DT * tw.v * s;
        self.pose.phi += DT * tw.omega;
    }
}
