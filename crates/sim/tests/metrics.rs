//! Metrics against hand-computed values on synthetic signals (closed-form trapezoid sums).

use fractrack_control::WheelTorques;
use fractrack_results::metric::{METRICS, Metrics, NoValue};
use fractrack_sim::metrics::MetricsAccumulator;

fn run(dt: f64, errors: &[f64]) -> Metrics {
    let mut m = MetricsAccumulator::new(dt, errors.len() - 1).unwrap();
    for &e in errors {
        m.push(e, 0.0, WheelTorques::default());
    }
    assert!(m.is_complete());
    m.finish().unwrap()
}

fn close(a: f64, b: f64, tol: f64, what: &str) {
    assert!(
        (a - b).abs() <= tol * (1.0 + b.abs()),
        "{what}: got {a}, expected {b}"
    );
}

/// `Σ_{j=0}^{m} j q^j` in closed form.
fn sum_j_qj(q: f64, m: u32) -> f64 {
    let mf = f64::from(m);
    q * (1.0 - (mf + 1.0) * q.powi(m as i32) + mf * q.powi(m as i32 + 1)) / ((1.0 - q) * (1.0 - q))
}

#[test]
fn decaying_exponential() {
    // e(t) = exp(-t), dt = 0.01, n = 500 (T = 5 s)
    let dt = 0.01;
    let n = 500u32;
    let errors: Vec<f64> = (0..=n).map(|k| (-(f64::from(k) * dt)).exp()).collect();
    let m = run(dt, &errors);
    let q = (-dt).exp();
    let nf = f64::from(n);
    // IAE = dt (1 + q)/2 · (1 − q^n)/(1 − q)
    let iae = dt * (1.0 + q) / 2.0 * (1.0 - q.powf(nf)) / (1.0 - q);
    close(m.iae, iae, 1e-12, "iae");
    let q2 = q * q;
    let ise = dt * (1.0 + q2) / 2.0 * (1.0 - q2.powf(nf)) / (1.0 - q2);
    close(m.ise, ise, 1e-12, "ise");
    // ITAE = dt²/2 (Σ_{k=0}^{n-1} k q^k + Σ_{j=1}^{n} j q^j)
    let itae = dt * dt / 2.0 * (sum_j_qj(q, n - 1) + sum_j_qj(q, n));
    close(m.itae, itae, 1e-10, "itae");
    close(m.rmse, (ise / 5.0).sqrt(), 1e-12, "rmse");
    assert_eq!(m.max_error, 1.0);
    assert_eq!(m.max_error_last_half, Some(errors[250]));
    assert_eq!(m.final_error, errors[500]);
    // e <= 0.05 from t >= ln 20 = 2.9957: first grid time 3.00; e <= 0.01 from ln 100 = 4.6052
    close(m.convergence_time_5cm.unwrap(), 3.0, 1e-14, "conv 5cm");
    close(m.convergence_time_1cm.unwrap(), 4.61, 1e-14, "conv 1cm");
    // max at k = 0; t90: e <= 0.9 from ln(1/0.9) = 0.1054 -> 0.11; t10: ln 10 = 2.3026 -> 2.31
    close(m.rise_time.unwrap(), 2.2, 1e-12, "rise");
    assert_eq!(
        (m.heading_iae, m.control_effort, m.peak_torque),
        (0.0, 0.0, 0.0)
    );
}

#[test]
fn triangle_with_maximum_inside_the_run() {
    // up 0 -> 1 over [0, 1], down to 0 over [1, 2], then 0 until 3; dt = 1/8, n = 24
    let errors: Vec<f64> = (0..=24)
        .map(|k: i32| f64::from(if k <= 8 { k } else { (16 - k).max(0) }) / 8.0)
        .collect();
    let m = run(0.125, &errors);
    // kinks on the grid: the trapezoid rule is exact for IAE
    assert_eq!(m.iae, 1.0);
    // ISE: each ramp gives dt/128 · (Σ_{0}^{7} k² + Σ_{1}^{8} k²) = 0.125 · 344 / 128
    close(m.ise, 2.0 * 0.125 * 344.0 / 128.0, 1e-15, "ise");
    // ITAE: up ramp (t·e = t²) as the ISE ramp; down ramp dt/2 · (372 + 308)/64
    close(
        m.itae,
        0.125 * 344.0 / 128.0 + 0.0625 * 680.0 / 64.0,
        1e-15,
        "itae",
    );
    close(m.itae, 1.0, 1e-15, "itae total");
    close(m.rmse, (m.ise / 3.0).sqrt(), 1e-15, "rmse");
    assert_eq!(m.max_error, 1.0);
    assert_eq!(m.max_error_last_half, Some(0.5)); // k >= 12: e_12 = 4/8
    assert_eq!(m.final_error, 0.0);
    // last sample above 5 cm (and 1 cm) is k = 15 (0.125): converged from k = 16, t = 2
    assert_eq!(m.convergence_time_5cm, Some(2.0));
    assert_eq!(m.convergence_time_1cm, Some(2.0));
    // max at k = 8; t90: first k >= 8 with e <= 0.9 is k = 9; t10: first later with e <= 0.1 is 16
    assert_eq!(m.rise_time, Some(7.0 * 0.125));
}

#[test]
fn signal_that_re_crosses_the_tolerance() {
    let m = run(0.5, &[0.2, 0.04, 0.06, 0.03, 0.02]);
    // below 5 cm at k = 1, above again at k = 2, below for good from k = 3
    assert_eq!(m.convergence_time_5cm, Some(1.5));
    // the last sample is above 1 cm: never
    assert_eq!(m.convergence_time_1cm, None);
    // max 0.2 at k = 0, t90 at k = 1 (0.04 <= 0.18), t10 at k = 4 (0.02 <= 0.02)
    assert_eq!(m.rise_time, Some(1.5));
    assert_eq!(m.max_error_last_half, Some(0.06)); // n = 4: k >= 2
}

#[test]
fn rise_time_restarts_at_a_later_larger_maximum() {
    let m = run(1.0, &[0.5, 0.1, 0.04, 1.0, 0.95, 0.85, 0.5, 0.05, 0.2]);
    // the early decay of 0.5 is irrelevant: max 1.0 at k = 3, t90 at k = 5, t10 at k = 7
    assert_eq!(m.rise_time, Some(2.0));
    assert_eq!(m.max_error, 1.0);
    // the maximum repeated later does not move "the first sample at which e attains its max"
    let m = run(1.0, &[1.0, 0.8, 1.0, 0.5, 0.05]);
    assert_eq!(m.rise_time, Some(3.0)); // t90 = k 1, t10 = k 4
}

#[test]
fn rise_time_never() {
    let m = run(1.0, &[0.1, 0.5, 0.45, 0.4]);
    assert_eq!(m.rise_time, None); // t90 at k = 2, never below 0.05
    let m = run(1.0, &[0.1, 0.5, 0.5, 0.5]);
    assert_eq!(m.rise_time, None); // no t90
    assert_eq!(m.convergence_time_5cm, None);
}

#[test]
fn never_above_the_tolerance_converges_at_zero() {
    let m = run(0.1, &[0.001, 0.002, 0.0]);
    assert_eq!(m.convergence_time_1cm, Some(0.0));
    assert_eq!(m.convergence_time_5cm, Some(0.0));
}

#[test]
fn effort_uses_the_torques_of_the_steps_only() {
    let mut m = MetricsAccumulator::new(0.1, 2).unwrap();
    m.push(0.0, 0.0, WheelTorques::new(1.0, -2.0));
    m.push(0.0, 0.0, WheelTorques::new(3.0, 0.0));
    m.push(0.0, 0.0, WheelTorques::new(100.0, -100.0)); // the last sample acts on no step
    let r = m.finish().unwrap();
    close(r.control_effort, 0.1 * (1.0 + 4.0 + 9.0), 1e-15, "effort");
    assert_eq!(r.peak_torque, 3.0);
}

#[test]
fn heading_error_is_wrapped_and_integrated() {
    let tau = std::f64::consts::TAU;
    let mut m = MetricsAccumulator::new(0.5, 2).unwrap();
    for e_phi in [tau + 0.2, -0.4, -tau - 0.1] {
        m.push(0.0, e_phi, WheelTorques::default());
    }
    let r = m.finish().unwrap();
    close(
        r.heading_iae,
        0.25 * (0.2 + 0.4) + 0.25 * (0.4 + 0.1),
        1e-14,
        "heading iae",
    );
}

#[test]
fn odd_n_last_half_starts_after_the_middle() {
    // n = 5: the last half is k >= 2.5, i.e. k = 3, 4, 5
    let m = run(1.0, &[5.0, 4.0, 3.0, 0.3, 0.2, 0.1]);
    assert_eq!(m.max_error_last_half, Some(0.3));
}

#[test]
fn incomplete_run_reports_what_it_has() {
    let mut m = MetricsAccumulator::new(0.5, 10).unwrap();
    assert_eq!(m.finish(), None);
    m.push(0.3, 0.0, WheelTorques::default());
    let one = m.finish().unwrap();
    assert_eq!((one.iae, one.rmse, one.final_error), (0.0, 0.3, 0.3));
    m.push(0.1, 0.0, WheelTorques::default());
    assert!(!m.is_complete());
    let r = m.finish().unwrap();
    assert_eq!(r.max_error_last_half, None);
    close(r.iae, 0.1, 1e-15, "iae");
    close(
        r.rmse,
        (0.25 * (0.09 + 0.01) / 0.5f64).sqrt(),
        1e-15,
        "rmse",
    );
}

#[test]
fn bad_parameters_are_named() {
    let e = MetricsAccumulator::new(0.0, 10).unwrap_err().to_string();
    assert!(e.contains("dt") && e.contains('0'), "{e}");
    let e = MetricsAccumulator::new(0.001, 0).unwrap_err().to_string();
    assert!(e.contains('n'), "{e}");
    assert!(MetricsAccumulator::new(f64::NAN, 1).is_err());
}

/// The one table of metrics is the spec's list (docs/scenarios.md §4), in its order; every other
/// place (metrics.json, metrics.csv, the report's table) reads the keys from the table.
#[test]
fn the_metric_table_is_the_spec_list() {
    let spec = [
        "iae",
        "ise",
        "itae",
        "rmse",
        "max_error",
        "max_error_last_half",
        "final_error",
        "convergence_time_5cm",
        "convergence_time_1cm",
        "rise_time",
        "heading_iae",
        "control_effort",
        "peak_torque",
    ];
    assert_eq!(METRICS.map(|m| m.key), spec);
    // "never" is for the times of events only
    for m in METRICS {
        let never = m.key.starts_with("convergence_time") || m.key == "rise_time";
        assert_eq!(m.none == NoValue::Never, never, "{}", m.key);
        assert!(!m.unit.is_empty() && !m.label.is_empty(), "{}", m.key);
    }
}

#[test]
fn serialises_with_the_table_keys_in_order_and_null_for_never() {
    let m = run(1.0, &[0.1, 0.5, 0.5, 0.5]);
    let text = serde_json::to_string(&m).unwrap();
    let json: serde_json::Value = serde_json::from_str(&text).unwrap();
    let obj = json.as_object().unwrap();
    assert_eq!(obj.len(), METRICS.len());
    let positions: Vec<usize> = METRICS
        .iter()
        .map(|k| text.find(&format!("\"{}\"", k.key)).unwrap())
        .collect();
    assert!(positions.windows(2).all(|w| w[0] < w[1]), "{text}");
    assert!(obj["rise_time"].is_null());
    assert!(obj["convergence_time_5cm"].is_null());
    assert_eq!(obj["max_error"], 0.5);
    let back: Metrics = serde_json::from_value(json).unwrap();
    assert_eq!(back, m);
    // every accessor reads its own field
    for (i, metric) in METRICS.iter().enumerate() {
        let mut x = Metrics::UNAVAILABLE;
        x.set(metric.key, Some(i as f64 + 1.0)).unwrap();
        assert_eq!(metric.of(&x), Some(i as f64 + 1.0), "{}", metric.key);
        assert_eq!(x.get(metric.key), Some(i as f64 + 1.0), "{}", metric.key);
        for other in METRICS.iter().filter(|o| o.key != metric.key) {
            assert!(
                other.of(&x).is_none_or(f64::is_nan),
                "{} set {}",
                metric.key,
                other.key
            );
        }
    }
}

/// A reader of metrics refuses an unknown key, naming it (a renamed metric cannot silently
/// read as "not available"), and a missing or repeated one.
#[test]
fn reading_refuses_unknown_missing_and_repeated_keys() {
    let m = run(1.0, &[0.1, 0.5, 0.5, 0.5]);
    let mut json = serde_json::to_value(m).unwrap();
    let obj = json.as_object_mut().unwrap();
    let v = obj.remove("iae").unwrap();
    obj.insert("iea".into(), v);
    let err = serde_json::from_value::<Metrics>(json.clone())
        .unwrap_err()
        .to_string();
    assert!(err.contains("unknown metric key \"iea\""), "{err}");
    assert!(err.contains("peak_torque"), "{err}");
    json.as_object_mut().unwrap().remove("iea");
    let err = serde_json::from_value::<Metrics>(json)
        .unwrap_err()
        .to_string();
    assert!(err.contains("missing metric key \"iae\""), "{err}");
    let text = serde_json::to_string(&m)
        .unwrap()
        .replacen("{", "{\"ise\":1,", 1);
    let err = serde_json::from_str::<Metrics>(&text)
        .unwrap_err()
        .to_string();
    assert!(err.contains("\"ise\" appears twice"), "{err}");
    let err = Metrics::UNAVAILABLE
        .clone()
        .set("settling", None)
        .unwrap_err();
    assert_eq!(err.key, "settling");
    // null reads back as NaN for a metric a run always has
    let text = serde_json::to_string(&Metrics::UNAVAILABLE).unwrap();
    let back: Metrics = serde_json::from_str(&text).unwrap();
    assert!(back.iae.is_nan() && back.rise_time.is_none());
}
