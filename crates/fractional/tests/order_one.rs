//! With λ = μ = λf = 1 the fractional FOPIDF must agree with the classical discrete PID of
//! docs/control.md §2.1 (trapezoidal integral; N s/(s + N) by backward Euler on the backward
//! difference) within the methods' stated accuracy.
//!
//! Reading: both discretise the same continuous-time law, so the test compares each with the
//! closed-form continuous response of a smooth error signal with e(0) ≠ 0 (bumpless start) and
//! bounds their difference by the sum of their accuracies: the SOE machinery at order 1 is
//! within 1e-6 of the exact response; the trapezoidal integral within its a-priori bound
//! `t h²/12 · max|e''|`; backward Euler is first order, so its difference from the (exact)
//! fractional filter must be O(N h) and halve when h halves.
//!
//! `Fopidf::new` itself reduces to the classical discretisation at order 1 (the PID presets);
//! the comparison runs the fractional machinery through `Fopidf::with_fractional_operators`.

use fractrack_fractional::{
    Fopidf, FopidfOrders, FracError, FracOperator, FractionalOperator, IntegerPidf, Method,
    OperatorSpec, Sampling, Start,
};

const N: f64 = 100.0;
const OMEGA: f64 = 3.0;

/// e(t) = 1 + 0.5 sin 3t + 0.2 t
fn e(t: f64) -> f64 {
    1.0 + 0.5 * (OMEGA * t).sin() + 0.2 * t
}

/// ∫₀ᵗ e
fn integral_exact(t: f64) -> f64 {
    t + 0.5 * (1.0 - (OMEGA * t).cos()) / OMEGA + 0.1 * t * t
}

/// N s/(s + N) applied to w = e − e(0) (w' = 1.5 cos 3t + 0.2), from rest.
fn derivative_exact(t: f64) -> f64 {
    let (a, b) = (0.5 * OMEGA, 0.2);
    let decay = (-N * t).exp();
    N * (a * (N * (OMEGA * t).cos() + OMEGA * (OMEGA * t).sin() - N * decay)
        / (N * N + OMEGA * OMEGA)
        + b * (1.0 - decay) / N)
}

struct Run {
    max_i: f64,
    max_f: f64,
    frac_i_err: f64,
    frac_f_err: f64,
    diff_i_excess: f64,
    diff_f: f64,
}

fn run(h: f64, seconds: f64) -> Run {
    let sampling = Sampling::new(h).unwrap();
    let mut frac = Fopidf::with_fractional_operators(
        FopidfOrders::INTEGER,
        Start::Bumpless,
        sampling,
        Method::Soe,
    )
    .unwrap();
    let mut pid = IntegerPidf::new(N, h).unwrap();
    let steps = (seconds / h).round() as usize;
    let max_e2 = 0.5 * OMEGA * OMEGA; // max |e''|
    let mut r = Run {
        max_i: 0.0,
        max_f: 0.0,
        frac_i_err: 0.0,
        frac_f_err: 0.0,
        diff_i_excess: f64::MIN,
        diff_f: 0.0,
    };
    for k in 0..=steps {
        let t = k as f64 * h;
        let a = frac.step(e(t));
        let b = pid.step(e(t));
        assert_eq!(a.proportional, b.proportional);
        let (ie, fe) = (integral_exact(t), derivative_exact(t));
        r.max_i = r.max_i.max(ie.abs());
        r.max_f = r.max_f.max(fe.abs());
        r.frac_i_err = r.frac_i_err.max((a.integral - ie).abs());
        r.frac_f_err = r.frac_f_err.max((a.derivative - fe).abs());
        // trapezoid bound t h²/12 max|e''| plus the fractional method's 1e-6
        let allowed = t * h * h / 12.0 * max_e2 + 1e-6 * ie.abs().max(1e-3);
        r.diff_i_excess = r
            .diff_i_excess
            .max((a.integral - b.integral).abs() - allowed);
        r.diff_f = r.diff_f.max((a.derivative - b.derivative).abs());
    }
    r
}

#[test]
fn fractional_fopidf_at_order_one_agrees_with_the_classical_pid() {
    let h = 1e-3;
    let coarse = run(h, 10.0);
    // the fractional machinery at order 1 is (nearly) exact
    assert!(
        coarse.frac_i_err <= 1e-6 * coarse.max_i,
        "integral {:.3e}",
        coarse.frac_i_err / coarse.max_i
    );
    assert!(
        coarse.frac_f_err <= 1e-6 * coarse.max_f,
        "derivative {:.3e}",
        coarse.frac_f_err / coarse.max_f
    );
    // the integrals agree within the trapezoid's own error bound
    assert!(
        coarse.diff_i_excess <= 0.0,
        "integral difference exceeds the trapezoid bound by {:e}",
        coarse.diff_i_excess
    );
    // the filtered derivatives differ by backward Euler's first-order error: O(N h) of the
    // derivative's scale, halving with h
    let max_w1 = 0.5 * OMEGA + 0.2;
    assert!(
        coarse.diff_f <= N * h * max_w1,
        "derivative difference {:.3e}",
        coarse.diff_f
    );
    let fine = run(h / 2.0, 10.0);
    let ratio = coarse.diff_f / fine.diff_f;
    assert!(
        (1.8..=2.2).contains(&ratio),
        "difference does not shrink at first order: ratio {ratio}"
    );
    println!(
        "order 1, h = 1 ms: SOE rel. err integral {:.1e}, derivative {:.1e}; |SOE − BE| max {:.3e} (h/2: {:.3e})",
        coarse.frac_i_err / coarse.max_i,
        coarse.frac_f_err / coarse.max_f,
        coarse.diff_f,
        fine.diff_f
    );
}

/// The bumpless derivative branch ignores e(0): a constant error gives exactly zero, and a
/// signal gives the zero-history response of e − e(0).
#[test]
fn bumpless_derivative_branch_acts_on_e_minus_e0() {
    let s = Sampling::new(1e-3).unwrap();
    let methods = [
        Method::Soe,
        Method::Oustaloup(Default::default()),
        Method::GlShort { memory: 300 },
    ];
    for method in methods {
        for (mu, lf) in [(0.5, 0.75), (1.0, 1.0), (0.5, 1.0), (0.85, 0.5)] {
            let spec = |start| OperatorSpec::FilteredDerivative {
                mu,
                lambda_f: lf,
                n: N,
                start,
            };
            if matches!(method, Method::Oustaloup(_)) && lf == 0.5 {
                // the N = 100 loop through a half-order Oustaloup integrator is unstable at
                // 1 ms (its step response passes 1e12 after 646 steps): refused, not run
                assert!(matches!(
                    FracOperator::new(spec(Start::Bumpless), s, method),
                    Err(FracError::Unstable { .. })
                ));
                continue;
            }
            let mut bumpless = FracOperator::new(spec(Start::Bumpless), s, method).unwrap();
            for _ in 0..500 {
                assert_eq!(bumpless.step(0.7), 0.0, "{method:?} mu={mu} lf={lf}");
            }
            let mut bumpless = FracOperator::new(spec(Start::Bumpless), s, method).unwrap();
            let mut rest = FracOperator::new(spec(Start::Rest), s, method).unwrap();
            for k in 0..500 {
                let t = k as f64 * 1e-3;
                let a = bumpless.step(e(t));
                let b = rest.step(e(t) - e(0.0));
                assert!(
                    (a - b).abs() <= 1e-9 * (1.0 + b.abs()),
                    "{method:?} mu={mu} lf={lf} k={k}: {a} vs {b}"
                );
            }
        }
    }
}

/// Zero history: the integral's output at t = 0 is exactly 0 and the Rest derivative branch
/// answers a unit step like the transfer function (N e^{−N t} at order 1).
#[test]
fn zero_history_step_response_at_order_one() {
    let h = 1e-3;
    let s = Sampling::new(h).unwrap();
    let mut law =
        Fopidf::with_fractional_operators(FopidfOrders::INTEGER, Start::Rest, s, Method::Soe)
            .unwrap();
    for k in 0..=2000 {
        let t = k as f64 * h;
        let b = law.step(1.0);
        assert!((b.integral - t).abs() <= 1e-12 * (1.0 + t), "k={k}");
        let exact = N * (-N * t).exp();
        assert!(
            (b.derivative - exact).abs() <= 1e-9 * N,
            "k={k}: {} vs {exact}",
            b.derivative
        );
    }
}

/// `Fopidf::new` with λ = μ = λf = 1 is docs/control.md's integer-order discretisation, bit for bit,
/// for every method and both starts.
#[test]
fn fopidf_at_order_one_is_the_integer_discretisation() {
    let h = 1e-3;
    let s = Sampling::new(h).unwrap();
    for method in [
        Method::Soe,
        Method::Oustaloup(Default::default()),
        Method::Gl,
    ] {
        for start in [Start::Bumpless, Start::Rest] {
            let mut law = Fopidf::new(FopidfOrders::INTEGER, start, s, method).unwrap();
            let mut pid = IntegerPidf::new(N, h).unwrap().with_start(start);
            for k in 0..3000 {
                let x = e(k as f64 * h);
                assert_eq!(law.step(x), pid.step(x), "{method:?} {start:?} k={k}");
            }
        }
    }
    // the formulas of docs/control.md §2.1 by hand, bumpless
    let mut pid = IntegerPidf::new(N, h).unwrap();
    let (mut i, mut f, mut prev) = (0.0, 0.0, e(0.0));
    let b0 = pid.step(prev);
    assert_eq!((b0.integral, b0.derivative), (0.0, 0.0));
    for k in 1..100 {
        let x = e(k as f64 * h);
        i += h * (x + prev) / 2.0;
        f = (f + N * (x - prev)) / (1.0 + N * h);
        prev = x;
        let b = pid.step(x);
        assert_eq!((b.integral, b.derivative), (i, f));
    }
}
