//! Cost of one operator step per method, and of one full FOPIDF step, at t = 1 s and at
//! t = 3600 s (the default method's cost must not depend on how long the run has been going).
//!
//! `CARGO_TARGET_DIR=… cargo bench -p fractrack-fractional --bench step`

use divan::{Bencher, black_box};
use fractrack_fractional::{
    Fopidf, FopidfOrders, FracOperator, FractionalOperator, Gains, IntegerPidf, Method,
    OperatorSpec, OustaloupBand, Sampling, Start,
};

fn main() {
    divan::main();
}

const DT: f64 = 1e-3;

fn sampling() -> Sampling {
    Sampling::new(DT).unwrap()
}

/// An operator that has already run for `seconds` on a smooth signal.
fn warmed(spec: OperatorSpec, method: Method, seconds: f64) -> (FracOperator, usize) {
    let mut op = FracOperator::new(spec, sampling(), method).unwrap();
    let steps = (seconds / DT) as usize;
    for k in 0..steps {
        op.step((k as f64 * DT).sin());
    }
    (op, steps)
}

fn bench_op(b: Bencher, spec: OperatorSpec, method: Method, seconds: f64) {
    let (mut op, k0) = warmed(spec, method, seconds);
    let mut k = k0;
    b.bench_local(|| {
        k += 1;
        op.step(black_box((k as f64 * DT).sin()))
    });
}

/// Baseline: the signal generation alone (sin of the sample time).
#[divan::bench]
fn baseline_signal_only(b: Bencher) {
    let mut k = 0usize;
    b.bench_local(|| {
        k += 1;
        black_box((k as f64 * DT).sin())
    });
}

const INTEGRAL: OperatorSpec = OperatorSpec::Integral { order: 0.85 };
const DERIVATIVE: OperatorSpec = OperatorSpec::Derivative {
    order: 0.5,
    start: Start::Rest,
};
const FILTER: OperatorSpec = OperatorSpec::Filter {
    order: 0.75,
    n: 100.0,
};
const BRANCH: OperatorSpec = OperatorSpec::FilteredDerivative {
    mu: 0.5,
    lambda_f: 0.75,
    n: 100.0,
    start: Start::Bumpless,
};

#[divan::bench(args = [1.0, 3600.0])]
fn soe_integral(b: Bencher, t: f64) {
    bench_op(b, INTEGRAL, Method::Soe, t);
}

#[divan::bench(args = [1.0, 3600.0])]
fn soe_derivative(b: Bencher, t: f64) {
    bench_op(b, DERIVATIVE, Method::Soe, t);
}

#[divan::bench(args = [1.0, 3600.0])]
fn soe_filter(b: Bencher, t: f64) {
    bench_op(b, FILTER, Method::Soe, t);
}

#[divan::bench(args = [1.0, 3600.0])]
fn soe_derivative_branch(b: Bencher, t: f64) {
    bench_op(b, BRANCH, Method::Soe, t);
}

#[divan::bench(args = [1.0, 3600.0])]
fn oustaloup_integral(b: Bencher, t: f64) {
    bench_op(b, INTEGRAL, Method::Oustaloup(OustaloupBand::default()), t);
}

#[divan::bench(args = [1.0, 3600.0])]
fn oustaloup_filter(b: Bencher, t: f64) {
    bench_op(b, FILTER, Method::Oustaloup(OustaloupBand::default()), t);
}

/// GL short memory, L = 1000 samples (1 s).
#[divan::bench(args = [1.0, 3600.0])]
fn gl_short_1000_integral(b: Bencher, t: f64) {
    bench_op(b, INTEGRAL, Method::GlShort { memory: 1000 }, t);
}

/// GL full memory: the cost grows with t (60 s: 60 000 terms per step).
#[divan::bench(args = [1.0, 60.0])]
fn gl_full_integral(b: Bencher, t: f64) {
    let s = Sampling::new(DT).unwrap().with_horizon(t + 100.0).unwrap();
    let mut op = FracOperator::new(INTEGRAL, s, Method::Gl).unwrap();
    let steps = (t / DT) as usize;
    for k in 0..steps {
        op.step((k as f64 * DT).sin());
    }
    let mut k = steps;
    b.bench_local(|| {
        k += 1;
        op.step(black_box((k as f64 * DT).sin()))
    });
}

/// Full FOPIDF step (both operators and the gains), default method, Table III.
#[divan::bench(args = [1.0, 3600.0])]
fn fopidf_soe_step(b: Bencher, t: f64) {
    let mut law = Fopidf::new(
        FopidfOrders::PAPER,
        Start::Bumpless,
        sampling(),
        Method::Soe,
    )
    .unwrap();
    let steps = (t / DT) as usize;
    for k in 0..steps {
        law.step((k as f64 * DT).sin());
    }
    let gains = Gains::TABLE_III;
    let mut k = steps;
    b.bench_local(|| {
        k += 1;
        law.step(black_box((k as f64 * DT).sin())).combine(&gains)
    });
}

/// The integer-order PID of docs/control.md §2.1, for comparison.
#[divan::bench]
fn integer_pid_step(b: Bencher) {
    let mut pid = IntegerPidf::new(100.0, DT).unwrap();
    let gains = Gains::TABLE_III;
    let mut k = 0usize;
    b.bench_local(|| {
        k += 1;
        pid.step(black_box((k as f64 * DT).sin())).combine(&gains)
    });
}
