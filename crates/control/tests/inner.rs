//! The inner loop: the PID preset against an independent integer-order PID (docs/control.md §2.1
//! formulas), reset, the torque limit and the anti-windup.

use fractrack_control::{ControlError, Gains, InnerLoop, Preset, Twist};

/// xorshift64*: a seeded, dependency-free random sequence in [-1, 1).
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let x = self.0.wrapping_mul(0x2545_F491_4F6C_DD1D);
        (x >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    }
}

/// The integer-order PID of docs/control.md §2.1, written out independently:
/// `I_k = I_{k−1} + h (e_k + e_{k−1})/2`, `F_k = (F_{k−1} + N (w_k − w_{k−1}))/(1 + N h)` with
/// `w_k = e_k − e_0`, `u_k = K_P e_k + K_I I_k + K_D F_k`.
struct OraclePid {
    g: Gains,
    n: f64,
    h: f64,
    e0: Option<f64>,
    e_prev: f64,
    w_prev: f64,
    i: f64,
    f: f64,
}

impl OraclePid {
    fn new(g: Gains, n: f64, h: f64) -> Self {
        Self {
            g,
            n,
            h,
            e0: None,
            e_prev: 0.0,
            w_prev: 0.0,
            i: 0.0,
            f: 0.0,
        }
    }
    fn step(&mut self, e: f64) -> f64 {
        match self.e0 {
            None => {
                self.e0 = Some(e);
                self.i = 0.0;
                self.f = 0.0;
                self.w_prev = 0.0;
            }
            Some(e0) => {
                let w = e - e0;
                self.i += self.h * (e + self.e_prev) / 2.0;
                self.f = (self.f + self.n * (w - self.w_prev)) / (1.0 + self.n * self.h);
                self.w_prev = w;
            }
        }
        self.e_prev = e;
        self.g.kp * e + self.g.ki * self.i + self.g.kd * self.f
    }
}

#[test]
fn pid_preset_equals_an_independent_integer_order_pid() {
    let h = 1e-3;
    let mut inner = InnerLoop::builder(Preset::Pid).dt(h).build().unwrap();
    let mut v = OraclePid::new(Gains::TABLE_III, 100.0, h);
    let mut w = OraclePid::new(Gains::TABLE_III, 100.0, h);
    let mut rng = Rng(0x9E37_79B9_7F4A_7C15);
    let mut worst = 0.0f64;
    for _ in 0..5000 {
        let reference = Twist::new(rng.next(), 2.0 * rng.next());
        let measured = Twist::new(0.3 * rng.next(), 0.5 * rng.next());
        let out = inner.step(&reference, &measured);
        let uv = v.step(reference.v - measured.v);
        let uw = w.step(reference.omega - measured.omega);
        for (got, want) in [(out.torques.right, uv + uw), (out.torques.left, uv - uw)] {
            worst = worst.max((got - want).abs() / (1.0 + want.abs()));
        }
        assert_eq!(out.gains, Gains::TABLE_III);
    }
    assert!(worst <= 1e-12, "largest relative difference {worst}");
}

#[test]
fn derivative_branch_is_bumpless_at_the_start() {
    let mut inner = InnerLoop::builder(Preset::Pid).build().unwrap();
    // a large initial error: the first torque is K_P e only (no derivative kick, I_0 = 0)
    let out = inner.step(&Twist::new(2.0, -1.0), &Twist::default());
    assert!((out.u[0] - 10.0 * 2.0).abs() < 1e-12, "{:?}", out.u);
    assert!((out.u[1] + 10.0).abs() < 1e-12, "{:?}", out.u);
}

fn run_sequence(inner: &mut InnerLoop, seed: u64, steps: usize) -> Vec<(f64, f64)> {
    let mut rng = Rng(seed);
    (0..steps)
        .map(|_| {
            let out = inner.step(
                &Twist::new(rng.next(), rng.next()),
                &Twist::new(rng.next(), rng.next()),
            );
            (out.torques.right, out.torques.left)
        })
        .collect()
}

#[test]
fn reset_returns_to_the_initial_state() {
    for preset in [Preset::Pid, Preset::Fopid] {
        let mut inner = InnerLoop::builder(preset)
            .torque_limit(Some(3.0))
            .build()
            .unwrap();
        let first = run_sequence(&mut inner, 7, 800);
        inner.reset();
        let again = run_sequence(&mut inner, 7, 800);
        assert_eq!(first, again, "{preset:?}");
        let mut fresh = InnerLoop::builder(preset)
            .torque_limit(Some(3.0))
            .build()
            .unwrap();
        assert_eq!(run_sequence(&mut fresh, 7, 800), first);
    }
}

#[test]
fn torque_limit_is_respected() {
    for preset in [Preset::Pid, Preset::Fopid] {
        for anti_windup in [true, false] {
            let mut inner = InnerLoop::builder(preset)
                .torque_limit(Some(0.75))
                .anti_windup(anti_windup)
                .build()
                .unwrap();
            let mut rng = Rng(11);
            let mut clipped = 0;
            for _ in 0..3000 {
                let out = inner.step(
                    &Twist::new(3.0 * rng.next(), 3.0 * rng.next()),
                    &Twist::default(),
                );
                assert!(out.torques.right.abs() <= 0.75 && out.torques.left.abs() <= 0.75);
                clipped += usize::from(out.saturated);
            }
            assert!(clipped > 100, "the limit was never active");
        }
    }
}

/// Closed loop on an idealised robot: `v̇ = c_v (τ_r + τ_l)`, `ω̇ = c_ω (τ_r − τ_l)` (the
/// no-slip model's acceleration gains, docs/model.md §9), a step of the speed reference, a torque
/// limit that makes the start saturate. Returns the peak speed.
fn step_response_peak(anti_windup: bool, preset: Preset) -> f64 {
    let dt = 1e-3;
    let mut inner = InnerLoop::builder(preset)
        .dt(dt)
        .gains(Gains {
            kp: 2.0,
            ki: 8.0,
            kd: 0.0,
        })
        .torque_limit(Some(0.2))
        .anti_windup(anti_windup)
        .build()
        .unwrap();
    let (c_v, c_w) = (0.597757, 4.095720);
    let mut twist = Twist::default();
    let reference = Twist::new(1.0, 0.0);
    let mut peak = 0.0f64;
    for _ in 0..30_000 {
        let out = inner.step(&reference, &twist);
        let (tr, tl) = (out.torques.right, out.torques.left);
        twist.v += dt * c_v * (tr + tl);
        twist.omega += dt * c_w * (tr - tl);
        peak = peak.max(twist.v);
    }
    eprintln!(
        "{preset:?} anti-windup {anti_windup}: peak {peak}, final {}",
        twist.v
    );
    if anti_windup {
        assert!(
            (twist.v - 1.0).abs() < 0.02,
            "did not settle: v = {}",
            twist.v
        );
    }
    peak
}

#[test]
fn anti_windup_reduces_overshoot() {
    for preset in [Preset::Pid, Preset::Fopid] {
        let with = step_response_peak(true, preset);
        let without = step_response_peak(false, preset);
        assert!(
            with - 1.0 < 0.5 * (without - 1.0),
            "{preset:?}: overshoot with anti-windup {with}, without {without}"
        );
    }
}

#[test]
fn parameters_are_validated_by_name() {
    let err = |b: fractrack_control::InnerLoopBuilder| b.build().unwrap_err();
    assert_eq!(
        err(InnerLoop::builder(Preset::Fopid).lambda(1.2)),
        ControlError::InvalidOrder {
            name: "lambda",
            value: 1.2
        }
    );
    assert_eq!(
        err(InnerLoop::builder(Preset::Fopid).mu(0.0)),
        ControlError::InvalidOrder {
            name: "mu",
            value: 0.0
        }
    );
    assert_eq!(
        err(InnerLoop::builder(Preset::Fopid).lambda_f(-0.5)),
        ControlError::InvalidOrder {
            name: "lambda_f",
            value: -0.5
        }
    );
    assert_eq!(
        err(InnerLoop::builder(Preset::Pid).filter_n(0.0)),
        ControlError::NonPositiveParameter {
            name: "n",
            value: 0.0
        }
    );
    // non-finite orders and N, and the first bad one of several is the one named
    assert_eq!(
        err(InnerLoop::builder(Preset::Fopid).lambda(f64::INFINITY)),
        ControlError::InvalidOrder {
            name: "lambda",
            value: f64::INFINITY
        }
    );
    assert!(matches!(
        err(InnerLoop::builder(Preset::Fopid).mu(f64::NAN)),
        ControlError::InvalidOrder { name: "mu", value } if value.is_nan()
    ));
    assert_eq!(
        err(InnerLoop::builder(Preset::Pid).filter_n(f64::INFINITY)),
        ControlError::NonPositiveParameter {
            name: "n",
            value: f64::INFINITY
        }
    );
    assert!(matches!(
        err(InnerLoop::builder(Preset::Pid).filter_n(f64::NAN)),
        ControlError::NonPositiveParameter { name: "n", value } if value.is_nan()
    ));
    assert_eq!(
        err(InnerLoop::builder(Preset::Fopid)
            .lambda_f(2.0)
            .mu(0.0)
            .filter_n(-1.0)),
        ControlError::InvalidOrder {
            name: "mu",
            value: 0.0
        }
    );
    assert_eq!(
        err(InnerLoop::builder(Preset::Pid).dt(-1e-3)),
        ControlError::NonPositiveParameter {
            name: "dt",
            value: -1e-3
        }
    );
    assert_eq!(
        err(InnerLoop::builder(Preset::Pid).torque_limit(Some(0.0))),
        ControlError::NonPositiveParameter {
            name: "torque_limit",
            value: 0.0
        }
    );
    assert_eq!(
        err(InnerLoop::builder(Preset::Pid).gains(Gains {
            kp: 1.0,
            ki: -2.0,
            kd: 0.0
        })),
        ControlError::NegativeGain {
            name: "ki",
            value: -2.0
        }
    );
    assert_eq!(
        err(InnerLoop::builder(Preset::FuzzyFopidf)),
        ControlError::MissingScheduler {
            preset: "fuzzy-fopidf"
        }
    );
    assert!(matches!(
        err(InnerLoop::builder(Preset::Pid).gains(Gains {
            kp: f64::NAN,
            ki: 1.0,
            kd: 0.0
        })),
        ControlError::NegativeGain { name: "kp", .. }
    ));
}
