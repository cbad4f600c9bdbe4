//! A synthetic comparison for demos and tests (no simulation involved): the five trajectories
//! of docs/scenarios.md, four controllers whose position error decays exponentially with a
//! controller-specific time constant and a damped oscillation, the torques a smooth function
//! of the error, scheduled gains for the fuzzy controllers, and metrics computed from these
//! series with the definitions of docs/scenarios.md §4.
//!
//! The numbers mean nothing about the real controllers; they only exercise the report.

use std::f64::consts::PI;

use crate::model::{Comparison, Metrics, RunData, Series, Setup};
use fractrack_results::signal::{self as sig, Signal};

/// Trajectory names and default durations, s (docs/scenarios.md §1).
pub const TRAJECTORIES: [(&str, f64); 5] = [
    ("line", 20.0),
    ("l-shape", 10.0),
    ("sinusoid", 20.0),
    ("circle", 4.0 * PI),
    ("lemniscate", 50.0),
];

/// Controller names of the comparison.
pub const CONTROLLERS: [&str; 4] = ["pid", "fopid", "fuzzy-pid", "fuzzy-fopidf"];

/// The reference position at time `t`, m. The robot starts at (−0.25, 0.2) m.
pub fn reference(trajectory: &str, t: f64) -> (f64, f64) {
    match trajectory {
        "line" => (0.3 * t, 0.3 * t),
        "l-shape" => {
            if t < 3.0 {
                (t, 0.0)
            } else {
                (3.0, t - 3.0)
            }
        }
        "sinusoid" => (t, 0.2 + 0.25 * (0.3 * PI * t).sin()),
        "circle" => ((0.5 * t - PI / 2.0).cos(), (0.5 * t - PI / 2.0).sin()),
        _ => ((2.0 * PI * t / 50.0).sin(), (4.0 * PI * t / 50.0).sin()),
    }
}

/// One synthetic run with `samples` samples (≥ 2) over the trajectory's duration.
/// `time_constant` (s) sets how fast the initial error dies out.
pub fn run(trajectory: &str, controller: &str, time_constant: f64, samples: usize) -> RunData {
    let duration = TRAJECTORIES
        .iter()
        .find(|(n, _)| *n == trajectory)
        .map_or(10.0, |(_, d)| *d);
    let n = samples.max(2) - 1;
    let dt = duration / n as f64;
    let (x0, y0) = reference(trajectory, 0.0);
    let fuzzy = controller.starts_with("fuzzy");
    let mut columns: Vec<(Signal, Vec<f64>)> = [
        sig::T,
        sig::X_D,
        sig::Y_D,
        sig::X,
        sig::Y,
        sig::TAU_R,
        sig::TAU_L,
        sig::K_P,
        sig::K_I,
        sig::K_D,
    ]
    .into_iter()
    .map(|s| (s, Vec::with_capacity(n + 1)))
    .collect();
    for k in 0..=n {
        let t = k as f64 * dt;
        let (xd, yd) = reference(trajectory, t);
        let decay = (-t / time_constant).exp();
        let wobble = (2.0 * t / time_constant).cos();
        // corner of the L-shape: a transient error after t = 3 s
        let corner = if trajectory == "l-shape" && t >= 3.0 {
            0.3 * (-(t - 3.0) / time_constant).exp() * (t - 3.0).min(1.0)
        } else {
            0.0
        };
        // the robot starts at the origin, plus a fixed offset so that every run starts with
        // an error
        let ex = (x0 + 0.25) * decay * wobble + corner;
        let ey = (y0 - 0.2) * decay + 0.02 * decay * (3.0 * t).sin() - corner;
        let e = (ex * ex + ey * ey).sqrt();
        let row = [
            t,
            xd,
            yd,
            xd - ex,
            yd - ey,
            2.0 * e / time_constant + 0.2 * (t).sin(),
            -1.5 * e / time_constant + 0.2 * (t).cos(),
            10.0 + 5.0 * decay,
            1.5 + 0.5 * (1.0 - decay),
            0.35 * (1.0 + decay * wobble),
        ];
        for ((_, col), v) in columns.iter_mut().zip(row) {
            col.push(v);
        }
    }
    if !fuzzy {
        // the fixed-gain controllers have no scheduled gains to draw
        columns.truncate(7);
    }
    let mut s = columns
        .into_iter()
        .fold(Series::default(), |s, (signal, values)| {
            s.with(signal, values)
        });
    // headings: where the robot goes; for the fuzzy runs, scheduler inputs e_v = v_ref − v and
    // e_ω = ω_ref − ω starting beyond the e_v range and decaying (with v = ω = 0)
    let phi = headings(s.values(&sig::X), s.values(&sig::Y));
    s = s.with(sig::PHI, phi);
    if fuzzy {
        let t = s.values(&sig::T).to_vec();
        let e_v = t
            .iter()
            .map(|t| {
                let decay = (-t / time_constant).exp();
                1.4 * decay * (2.0 * t / time_constant).cos() + 0.05 * (0.7 * t).sin()
            })
            .collect();
        let e_w = t
            .iter()
            .map(|t| 2.4 * (-t / time_constant).exp() * (3.0 * t).cos() + 0.1 * (1.3 * t).sin())
            .collect();
        s = s
            .with(sig::V, vec![0.0; t.len()])
            .with(sig::V_REF, e_v)
            .with(sig::OMEGA, vec![0.0; t.len()])
            .with(sig::OMEGA_REF, e_w);
    }
    let metrics = metrics_of(&s);
    RunData {
        trajectory: trajectory.to_string(),
        controller: controller.to_string(),
        series: s,
        metrics,
        incomplete: None,
    }
}

fn trapezoid(t: &[f64], f: impl Fn(usize) -> f64) -> f64 {
    (1..t.len())
        .map(|k| 0.5 * (f(k - 1) + f(k)) * (t[k] - t[k - 1]))
        .sum()
}

/// The metrics of docs/scenarios.md §4 computed from a series (heading IAE is not available: NaN).
pub fn metrics_of(s: &Series) -> Metrics {
    let (x_d, y_d, x, y) = (
        s.values(&sig::X_D),
        s.values(&sig::Y_D),
        s.values(&sig::X),
        s.values(&sig::Y),
    );
    let (tau_r, tau_l) = (s.values(&sig::TAU_R), s.values(&sig::TAU_L));
    let t = s.values(&sig::T);
    let n_rows = [
        x_d.len(),
        y_d.len(),
        x.len(),
        y.len(),
        tau_r.len(),
        tau_l.len(),
    ]
    .into_iter()
    .fold(t.len(), usize::min);
    let e: Vec<f64> = (0..n_rows)
        .map(|k| ((x_d[k] - x[k]).powi(2) + (y_d[k] - y[k]).powi(2)).sqrt())
        .collect();
    let n = e.len().saturating_sub(1);
    if e.is_empty() {
        return Metrics::UNAVAILABLE;
    }
    let t = &t[..n_rows];
    let span = t[n] - t[0];
    let ise = trapezoid(t, |k| e[k] * e[k]);
    let converge = |eps: f64| -> Option<f64> {
        if e[n] > eps {
            return None;
        }
        let mut k = n;
        while k > 0 && e[k - 1] <= eps {
            k -= 1;
        }
        Some(t[k])
    };
    let max = e.iter().copied().fold(0.0, f64::max);
    let k_max = e.iter().position(|v| *v == max).unwrap_or(0);
    let rise = e[k_max..]
        .iter()
        .position(|v| *v <= 0.9 * max)
        .map(|i| i + k_max)
        .and_then(|k90| {
            e[k90 + 1..]
                .iter()
                .position(|v| *v <= 0.1 * max)
                .map(|i| t[i + k90 + 1] - t[k90])
        });
    let steps = n;
    let effort: f64 = (0..steps)
        .map(|k| (tau_r[k].powi(2) + tau_l[k].powi(2)) * (t[k + 1] - t[k]))
        .sum();
    let peak = (0..steps)
        .map(|k| tau_r[k].abs().max(tau_l[k].abs()))
        .fold(0.0, f64::max);
    Metrics {
        iae: trapezoid(t, |k| e[k]),
        ise,
        itae: trapezoid(t, |k| t[k] * e[k]),
        rmse: if span > 0.0 { (ise / span).sqrt() } else { 0.0 },
        max_error: max,
        max_error_last_half: Some(e[n.div_ceil(2)..].iter().copied().fold(0.0, f64::max)),
        final_error: e[n],
        convergence_time_5cm: converge(0.05),
        convergence_time_1cm: converge(0.01),
        rise_time: rise,
        heading_iae: f64::NAN,
        control_effort: effort,
        peak_torque: peak,
    }
}

/// The full synthetic comparison: 5 trajectories × 4 controllers with `samples` samples per
/// run. The time constants make Fuzzy-FOPIDF fastest on most trajectories but not on the
/// sinusoid, so that both outcomes of the claim checks appear.
pub fn comparison(samples: usize) -> Comparison {
    build(|_| samples)
}

/// Like [`comparison`], but each run sampled every `dt` seconds over its trajectory's default
/// duration, as the paper's runs are (`dt = 0.001` gives 10 001 to 50 001 samples per run).
pub fn comparison_sampled(dt: f64) -> Comparison {
    build(|duration| {
        let steps = (duration / dt).round();
        if steps.is_finite() && steps >= 1.0 {
            steps as usize + 1
        } else {
            2
        }
    })
}

fn build(samples_for: impl Fn(f64) -> usize) -> Comparison {
    let mut runs = Vec::new();
    for (traj, duration) in TRAJECTORIES {
        let samples = samples_for(duration);
        for ctrl in CONTROLLERS {
            let tc = match (traj, ctrl) {
                ("sinusoid", "fuzzy-pid") => 0.5,
                (_, "pid") => 1.6,
                (_, "fopid") => 1.2,
                (_, "fuzzy-pid") => 0.9,
                _ => 0.7,
            };
            runs.push(run(traj, ctrl, tc, samples));
        }
    }
    Comparison {
        setup: Setup::new("Synthetic comparison (not a simulation)")
            .with(
                "data",
                "synthetic exponential error decay, fractrack_report::synthetic",
            )
            .with(
                "samples per run",
                format!("{} to {}", runs_min(&runs), runs_max(&runs)),
            )
            .with("robot", "Pioneer 3-DX-like (paper Table II)"),
        runs,
    }
}

fn runs_min(runs: &[RunData]) -> usize {
    runs.iter().map(|r| r.series.len()).min().unwrap_or(0)
}

fn runs_max(runs: &[RunData]) -> usize {
    runs.iter().map(|r| r.series.len()).max().unwrap_or(0)
}

/// Headings along a path, rad: the direction of motion between the neighbouring samples (the
/// synthetic runs have no heading of their own; a differential-drive robot moving forward
/// points where it goes).
pub fn headings(x: &[f64], y: &[f64]) -> Vec<f64> {
    let n = x.len().min(y.len());
    (0..n)
        .map(|i| {
            let (a, b) = (i.saturating_sub(1), (i + 1).min(n - 1));
            (y[b] - y[a]).atan2(x[b] - x[a])
        })
        .collect()
}
