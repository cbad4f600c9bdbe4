//! Trackers in scenarios (docs/trackers.md §6): the lagged unicycle driven by a tracker or by
//! a command file, under the benchmark's protocol; a tracker over the inner loop of the full
//! robot; the keys refused with their names; scenarios without a tracker as before.

use std::path::Path;

use fractrack_results::path_metric::{PATH_METRICS, read_path_metrics};
use fractrack_results::signal::{self, TRACKER_SIGNALS};
use fractrack_sim::SimError;
use fractrack_sim::scenario::Scenario;
use fractrack_sim::tracking::output::{metrics_text, series_csv};

fn parse(text: &str) -> Scenario {
    Scenario::from_toml_str(text, "t.toml").unwrap()
}

const LAGGED: &str = "[robot]\nmodel = \"lagged-unicycle\"\n[robot.response]\npreset = \"legged\"\n\
                      [trajectory]\nkind = \"s_curve\"\n[tracker]\nkind = \"lyapunov\"\n\
                      [disturbances]\nseed = 1\n";

#[test]
fn the_shipped_scenario_runs_to_the_goal() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../scenarios/trackers/s-curve-lyapunov-legged.toml");
    let built = Scenario::from_file(&path)
        .unwrap()
        .build_tracker_run()
        .unwrap();
    assert_eq!(
        (built.path_name(), built.plant_name(), built.tracker_name()),
        ("s_curve", "legged", "lyapunov")
    );
    let out = built.execute().unwrap();
    let m = out.metrics.unwrap();
    // the paper's gains at 20 Hz behind 0.3 s of delay: it reaches the goal (at 28.4 s),
    // swinging about the path (rms cte 0.25 m, max 0.70 m as measured)
    assert!(m.success, "{m:?}");
    assert!(m.rms_cte <= m.max_cte && m.max_cte < 1.0, "{m:?}");
    assert!(m.final_xy_error.is_finite() && m.final_yaw_error <= std::f64::consts::PI);
    // the rows: t from 0 by the period, 40 settling rows after the goal
    let t = out.series.values(&signal::T);
    assert_eq!(t[0], 0.0);
    assert!((t[1] - 0.05).abs() < 1e-15);
    assert!(
        (t[t.len() - 1] - (m.time + 2.0)).abs() < 1e-9,
        "{} vs {}",
        t[t.len() - 1],
        m.time
    );
    // the files' text
    let csv = series_csv(&out.series);
    assert!(
        csv.starts_with("t,x,y,yaw,v,w,cmd_v,cmd_w,cte\n0,0,0,0,0,0,"),
        "{}",
        &csv[..80]
    );
    assert_eq!(csv.lines().count(), out.series.len() + 1);
    let json = metrics_text(&built, &out);
    for metric in &PATH_METRICS {
        assert!(
            json.contains(&format!("\n  \"{}\": ", metric.key)),
            "{}: {json}",
            metric.key
        );
    }
    // (serde_json reads decimals to within an ulp or so, not always back to the same bits)
    let back = read_path_metrics(&json).unwrap().unwrap();
    for metric in &PATH_METRICS {
        let (a, b) = (metric.of(&back), metric.of(&m));
        assert!(
            (a - b).abs() <= 1e-14 * b.abs(),
            "{}: {a} vs {b}",
            metric.key
        );
    }
    // the filled-in scenario re-runs to the same bytes
    let again = parse(&built.filled_toml().unwrap())
        .build_tracker_run()
        .unwrap();
    let out2 = again.execute().unwrap();
    assert_eq!(series_csv(&out2.series), csv);
    assert_eq!(metrics_text(&again, &out2), json);
}

/// Scenarios that would allocate terabytes or run for days are refused before any work, the
/// error naming the key and the value (found by the adversarial review of issue 19).
#[test]
fn runs_too_large_to_allocate_or_finish_are_refused_before_any_work() {
    let with = |tracker: &str, response: &str| {
        LAGGED
            .replace("kind = \"lyapunov\"", tracker)
            .replace("preset = \"legged\"", response)
    };
    for (text, needle) in [
        // 1e9 × 56 rollout points: 448 GB of noise (it aborted on the allocation)
        (
            with(
                "kind = \"mppi\"\nbatch_size = 1000000000",
                "preset = \"legged\"",
            ),
            "tracker: tracker parameter `batch_size` = 1000000000",
        ),
        (
            with(
                "kind = \"mppi\"\ntime_steps = 1000000000",
                "preset = \"legged\"",
            ),
            "tracker: tracker parameter `batch_size` = 1000",
        ),
        // 1e9 iterations of the whole optimisation every period (it never ended)
        (
            with(
                "kind = \"mppi\"\niteration_count = 1000000000",
                "preset = \"legged\"",
            ),
            "tracker: tracker parameter `iteration_count` = 1000000000",
        ),
        // a prediction over 1e9 s of delay, 1e11 model substeps every period (it never ended)
        (
            with(
                "kind = \"rpp\"\n[tracker.latency_compensation]\nenabled = true",
                "linear_delay = 1e9\nangular_delay = 1e9",
            ),
            "tracker: tracker parameter `latency_compensation.angular_delay` = 1000000000",
        ),
        (
            with(
                "kind = \"mpc\"\ndelay_aware = true",
                "linear_delay = 1e9\nangular_delay = 1e9",
            ),
            "tracker: tracker parameter `delay_aware` = 1000000000",
        ),
        // 1e9 plant substeps per period (it never ended)
        (
            with("kind = \"lyapunov\"", "substeps = 1000000000"),
            "robot.response.substeps = 1000000000: ",
        ),
    ] {
        let e = parse(&text).build_tracker_run().unwrap_err().to_string();
        assert!(e.starts_with(needle), "{needle}: {e}");
    }
    // 2e8 periods: the error names the duration, not the substeps
    let long = format!("{LAGGED}[simulation]\nprotocol = \"duration\"\nduration = 1e7\n");
    let e = parse(&long).build_tracker_run().unwrap_err().to_string();
    assert!(
        e.starts_with("simulation.duration = 10000000 at tracker.period = 0.05: "),
        "{e}"
    );
    // a period of 1 ns: 2e9 settling periods (the path's own are capped)
    let fine = LAGGED.replace("kind = \"lyapunov\"", "kind = \"lyapunov\"\nperiod = 1e-9");
    let e = parse(&fine).build_tracker_run().unwrap_err().to_string();
    assert!(e.starts_with("tracker.period = 1e-9 on a path "), "{e}");
    // the budget is lifted by simulation.allow_expensive, as on the full robot
    let expensive = format!(
        "{}[simulation]\nallow_expensive = true\n",
        with("kind = \"lyapunov\"", "substeps = 1000000000")
    );
    assert!(parse(&expensive).build_tracker_run().is_ok());
    // a plant delay the trackers do not predict over still runs (the command never arrives)
    let long_delay = with("kind = \"lyapunov\"", "linear_delay = 1e9");
    assert!(parse(&long_delay).build_tracker_run().is_ok());
}

#[test]
fn the_seed_moves_the_noise() {
    let run = |seed: u64| {
        let text = LAGGED.replace("seed = 1", &format!("seed = {seed}"));
        parse(&text).build_tracker_run().unwrap().execute().unwrap()
    };
    let (a, b) = (run(1), run(2));
    assert_ne!(a.series.values(&signal::X), b.series.values(&signal::X));
    assert_eq!(a.series.columns().count(), TRACKER_SIGNALS.len());
}

#[test]
fn keys_that_do_not_apply_are_named() {
    for (text, needle) in [
        (
            format!("{LAGGED}[controller]\nkind = \"pid\"\n"),
            "controller (kind = \"pid\"): the lagged unicycle has no inner loop",
        ),
        (
            LAGGED.replace("preset = \"legged\"", "linear_delay = -1"),
            "robot.response: tracker parameter `linear_delay` = -1",
        ),
        (
            LAGGED.replace("kind = \"lyapunov\"", "kind = \"lyapunov\"\nky = 0"),
            "tracker: tracker parameter `ky` = 0",
        ),
        (
            LAGGED.replace("kind = \"lyapunov\"", "kind = \"lyapunov\"\nperiod = -0.05"),
            "tracker.period = -0.05",
        ),
        (
            format!("{LAGGED}[sensing]\nmeasurement = \"odometry\"\n"),
            "sensing:",
        ),
    ] {
        let e = parse(&text).build_tracker_run().unwrap_err().to_string();
        assert!(e.starts_with(needle), "{needle}: {e}");
    }
    // a lagged unicycle without a tracker, a response on the full robot, a protocol without
    // a tracker
    let e = parse("[robot]\nmodel = \"lagged-unicycle\"\n[trajectory]\nkind = \"swath\"\n")
        .build_tracker_run()
        .unwrap_err();
    assert!(
        matches!(&e, SimError::MissingKey { name, .. } if name == "tracker"),
        "{e}"
    );
    let e = parse("[robot.response]\npreset = \"legged\"\n[trajectory]\nkind = \"line\"\n[controller]\nkind = \"pid\"\n")
        .build()
        .unwrap_err()
        .to_string();
    assert!(e.starts_with("robot.response: only with"), "{e}");
    let e = parse("[trajectory]\nkind = \"line\"\n[controller]\nkind = \"pid\"\n[simulation]\nprotocol = \"path\"\n")
        .build()
        .unwrap_err()
        .to_string();
    assert!(e.contains("only with a [tracker]"), "{e}");
    // a benchmark path without a tracker
    let e = parse("[trajectory]\nkind = \"swath\"\n[controller]\nkind = \"pid\"\n")
        .build()
        .unwrap_err()
        .to_string();
    assert!(e.contains("followed by a [tracker]"), "{e}");
}

#[test]
fn open_loop_commands_drive_the_lagged_unicycle() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("cmd.csv"), "t,v,w\n0,0.4,0\n1,0.4,0.5\n").unwrap();
    let text = "[robot]\nmodel = \"lagged-unicycle\"\n[trajectory]\nkind = \"s_curve\"\n\
                [tracker]\nkind = \"open-loop\"\ncommands = \"cmd.csv\"\n\
                [simulation]\nduration = 2.0\n";
    let s = Scenario::from_toml_str_at(text, &dir.path().join("s.toml")).unwrap();
    let built = s.build_tracker_run().unwrap();
    let out = built.execute().unwrap();
    assert_eq!(out.series.len(), 41);
    assert!(out.metrics.is_none());
    let w = out.series.values(&signal::CMD_W);
    assert_eq!((w[19], w[20]), (0.0, 0.5));
    // the filled-in scenario names the file absolutely and the protocol
    let filled = built.filled_toml().unwrap();
    assert!(
        filled.contains("protocol = \"duration\"") && filled.contains("cmd.csv"),
        "{filled}"
    );
    // the ideal plant: 1 s straight at 0.4 m/s, then an arc of radius 0.8 m for 1 s
    let p = out.state.pose;
    let (r, a) = (0.8, 0.5);
    let (x, y) = (0.4 + r * f64::sin(a), r * (1.0 - f64::cos(a)));
    assert!(
        (p.x - x).abs() < 2e-3 && (p.y - y).abs() < 2e-3,
        "{p:?} vs ({x}, {y})"
    );
}

#[test]
fn a_tracker_over_the_inner_loop_of_the_full_robot() {
    let text = "[trajectory]\nkind = \"circle\"\n[controller]\nkind = \"pid\"\n\
                [tracker]\nkind = \"lyapunov\"\nperiod = 0.01\nspeed = 0.5\n\
                [simulation]\nduration = 4.0\n";
    let built = parse(text).build().unwrap();
    assert!(built.has_reference());
    let mut rec = fractrack_sim::observer::Recorder::default();
    built.run(&mut [&mut rec]).unwrap();
    // the tracker's command is held for 10 steps of 1 ms
    let v: Vec<f64> = rec
        .samples
        .iter()
        .map(|s| s.telemetry.unwrap().control.unwrap().reference.v)
        .collect();
    assert!(v[..10].iter().all(|x| *x == v[0]));
    assert!(v[10] != v[0], "{:?}", &v[..12]);
    // the period must be a whole number of steps
    let e = parse(&text.replace("period = 0.01", "period = 0.0105"))
        .build()
        .unwrap_err()
        .to_string();
    assert!(e.starts_with("tracker.period = 0.0105"), "{e}");
}

#[test]
fn scenarios_without_a_tracker_write_what_they_wrote() {
    // the filled-in scenario of today's kinds has none of the tracker keys (the goldens of
    // `paper` and `circle-pid-1s` check the bytes of the runs)
    let s = parse("[trajectory]\nkind = \"circle\"\n[controller]\nkind = \"pid\"\n");
    let filled = s.build().unwrap().filled_toml().unwrap();
    for key in ["tracker", "protocol", "response"] {
        assert!(!filled.contains(key), "{key}: {filled}");
    }
}

#[test]
fn a_waypoint_file_is_followed_as_its_polyline() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("wp.csv"), "t,x,y\n0,0,0\n4,2,0\n8,2,2\n").unwrap();
    let text = "[robot]\nmodel = \"lagged-unicycle\"\n[trajectory]\nkind = \"waypoints\"\n\
                file = \"wp.csv\"\n[tracker]\nkind = \"lyapunov\"\n";
    let s = Scenario::from_toml_str_at(text, &dir.path().join("s.toml")).unwrap();
    let built = s.build_tracker_run().unwrap();
    // the three waypoints' polyline, not the spline through them, with a pose every 0.05 m
    // (40 on each 2 m segment, then the last)
    let path = &built.run.path;
    let poses = path.poses();
    assert_eq!(poses.len(), 81);
    assert_eq!((poses[40].x, poses[40].y), (2.0, 0.0));
    assert_eq!(poses[40].phi, std::f64::consts::FRAC_PI_2);
    assert_eq!((poses[80].x, poses[80].y), (2.0, 2.0));
    assert!((path.length() - 4.0).abs() < 1e-12);
    assert_eq!(built.run.goal, path.last());
}

/// The warehouse path of `studies/fair` (its segments 1.13–1.5 m long, each longer than the
/// 1.0 m the benchmark's searches look ahead): before its polyline had a pose every 0.05 m,
/// the local window and the goal check's progress never left the first segment and no run
/// reached the goal (issue 19). Every tracker on the ideal plant now does, long before the
/// period limit (107 s).
#[test]
fn every_tracker_reaches_the_goal_of_a_waypoint_path_with_long_segments() {
    let dir = tempfile::tempdir().unwrap();
    let warehouse = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../studies/fair/warehouse.csv");
    std::fs::copy(warehouse, dir.path().join("wp.csv")).unwrap();
    for kind in ["lyapunov", "pure-pursuit", "rpp", "lqr", "mpc", "mppi"] {
        let text = format!(
            "[robot]\nmodel = \"lagged-unicycle\"\n[robot.initial]\ny = 0.2\n\
             [trajectory]\nkind = \"waypoints\"\nfile = \"wp.csv\"\n\
             [tracker]\nkind = \"{kind}\"\n[disturbances]\nseed = 3\n"
        );
        let s = Scenario::from_toml_str_at(&text, &dir.path().join("s.toml")).unwrap();
        let built = s.build_tracker_run().unwrap();
        let out = built.execute().unwrap();
        let m = out.metrics.unwrap();
        assert!(m.success && m.time < 60.0, "{kind}: {m:?}");
        assert!(
            m.final_xy_error <= 0.25 && m.final_yaw_error <= 0.25,
            "{kind}: {m:?}"
        );
    }
}
