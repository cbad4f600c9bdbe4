//! End-to-end tests of `fractrack run` on open-loop scenarios.

use std::path::Path;
use std::process::{Command, Output};

mod common;
use common::fractrack;

fn run(scenario: &Path, out: &Path) -> Output {
    fractrack(&[
        "run",
        scenario.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ])
}

const SHORT: &str = r#"
[robot]
contact = "linear-rolling"

[controller]
kind = "open-loop"
torques = [0.1, 0.08]

[simulation]
duration = 0.5
dt = 0.001
"#;

/// The names in `dir`, sorted, but for fractrack's bookkeeping there: the manifest of its own
/// files and the directory's lock file.
fn names(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| {
            n != fractrack_results::manifest::MANIFEST_FILE
                && n != fractrack_results::lock::LOCK_FILE
        })
        .collect();
    names.sort();
    names
}

/// Runs the scenario `text` (written to `dir/diverge.toml`) into `dir/out`: the output
/// directory, the command's output and its stderr.
fn run_text(dir: &Path, text: &str) -> (std::path::PathBuf, Output, String) {
    let scenario = dir.join("diverge.toml");
    std::fs::write(&scenario, text).unwrap();
    let out = dir.join("out");
    let o = run(&scenario, &out);
    let err = String::from_utf8_lossy(&o.stderr).into_owned();
    (out, o, err)
}

fn read_csv(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header: Vec<String> = lines
        .next()
        .unwrap()
        .split(',')
        .map(str::to_owned)
        .collect();
    let rows = lines
        .map(|l| l.split(',').map(|v| v.parse::<f64>().unwrap()).collect())
        .collect();
    (header, rows)
}

#[test]
fn open_loop_run_writes_time_series_and_filled_scenario() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = dir.path().join("s.toml");
    std::fs::write(&scenario, SHORT).unwrap();
    let out = dir.path().join("out");
    let o = run(&scenario, &out);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));

    let (header, rows) = read_csv(&out.join("timeseries.csv"));
    for col in [
        "t", "x", "y", "x_com", "y_com", "phi", "v", "omega", "tau_r", "tau_l", "eta_dot",
        "sigma_r", "sigma_l",
    ] {
        assert!(
            header.iter().any(|h| h == col),
            "missing column {col}: {header:?}"
        );
    }
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    assert_eq!(rows.len(), 501, "n + 1 rows for n = round(0.5 / 0.001)");
    for (k, row) in rows.iter().enumerate() {
        assert_eq!(row.len(), header.len());
        assert_eq!(row[col("t")], k as f64 * 0.001, "t_k = k·dt as a product");
        assert_eq!((row[col("tau_r")], row[col("tau_l")]), (0.1, 0.08));
    }
    // starts at rest with P0 at the origin heading +x, the CoM 5 cm behind
    let first = &rows[0];
    assert_eq!(
        (first[col("x")], first[col("y")], first[col("phi")]),
        (0.0, 0.0, 0.0)
    );
    assert_eq!((first[col("x_com")], first[col("y_com")]), (-0.05, 0.0));
    assert_eq!(first[col("v")], 0.0);
    // accelerates forward and turns left (more torque on the right wheel)
    let last = rows.last().unwrap();
    assert!(last[col("x")] > 0.0 && last[col("v")] > 0.0 && last[col("phi")] > 0.0);

    // the filled-in scenario has every default and re-runs to identical output
    let filled = std::fs::read_to_string(out.join("scenario.toml")).unwrap();
    for key in [
        "wheel_radius",
        "half_track",
        "axle_offset",
        "c_long",
        "epsilon",
        "substeps",
    ] {
        assert!(filled.contains(key), "{key} not filled in:\n{filled}");
    }
    let out2 = dir.path().join("out2");
    let o = run(&out.join("scenario.toml"), &out2);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(
        std::fs::read(out.join("timeseries.csv")).unwrap(),
        std::fs::read(out2.join("timeseries.csv")).unwrap()
    );
    assert_eq!(
        filled,
        std::fs::read_to_string(out2.join("scenario.toml")).unwrap()
    );
    // no temporary files left behind
    assert_eq!(names(&out).len(), 2, "{:?}", names(&out));
}

#[test]
fn shipped_example_runs() {
    let dir = tempfile::tempdir().unwrap();
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    for name in ["open-loop.toml", "open-loop-adaptive.toml"] {
        let out = dir.path().join(name);
        let o = run(&root.join("scenarios").join(name), &out);
        assert!(
            o.status.success(),
            "{name}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        let (_, rows) = read_csv(&out.join("timeseries.csv"));
        let expect = if name == "open-loop.toml" {
            10_001
        } else {
            5_001
        };
        assert_eq!(rows.len(), expect, "{name}");
    }
}

/// The shipped closed-loop example runs as written (the issue's example): 12566 steps.
#[test]
fn shipped_closed_loop_example_runs() {
    let dir = tempfile::tempdir().unwrap();
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let o = run(&root.join("scenarios/closed-loop.toml"), dir.path());
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let (header, rows) = read_csv(&dir.path().join("timeseries.csv"));
    assert_eq!(header[1], "x_d");
    assert_eq!(rows.len(), 12_567);
    assert!(dir.path().join("metrics.json").exists());
}

/// Every shipped example scenario parses and builds (the long ones are not run here).
#[test]
fn every_shipped_scenario_builds() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios");
    let mut n = 0;
    for entry in std::fs::read_dir(&root).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "toml") {
            let s = fractrack_sim::scenario::Scenario::from_file(&path)
                .unwrap_or_else(|e| panic!("{e}"));
            s.build()
                .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
            n += 1;
        }
    }
    assert!(n >= 4, "{n} scenarios");
}

/// Bad scenarios: the error names the key (and the value, for validation errors), and
/// nothing is written.
#[test]
fn bad_scenarios_name_the_key_and_write_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let cases = [
        (
            SHORT.replace("[robot]", "[robot]\nmass = -1"),
            "robot.mass = -1",
        ),
        (
            SHORT.replace("[robot]", "[robot]\nwheel_radius = 0"),
            "robot.wheel_radius = 0",
        ),
        (
            SHORT.replace("dt = 0.001", "dt = -0.001"),
            "simulation.dt = -0.001",
        ),
        (
            SHORT.replace("duration = 0.5", "duration = 0.0001"),
            "simulation.duration = 0.0001",
        ),
        (SHORT.replace("[robot]", "[robot]\nmass_kg = 17"), "mass_kg"),
        (
            SHORT.replace("duration = 0.5", "duration = \"long\""),
            "duration",
        ),
        (SHORT.replace("linear-rolling", "sticky"), "contact"),
        (
            format!("{SHORT}\n[simulation.integrator]\nkind = \"euler\"\n"),
            "euler",
        ),
    ];
    for (i, (text, needle)) in cases.iter().enumerate() {
        let scenario = dir.path().join(format!("bad{i}.toml"));
        std::fs::write(&scenario, text).unwrap();
        let out = dir.path().join(format!("out{i}"));
        let o = run(&scenario, &out);
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(!o.status.success(), "case {i} should fail");
        assert!(err.contains(needle), "case {i}: {needle:?} not in {err}");
        assert!(
            err.contains(&format!("bad{i}.toml")),
            "case {i}: file not named: {err}"
        );
        assert!(!out.exists(), "case {i}: output written");
    }
    // a missing file
    let o = run(&dir.path().join("missing.toml"), &dir.path().join("o"));
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("missing.toml"));
}

/// A run that diverges (a step far past RK4's stability limit for the stiff slip poles) stops
/// with an error naming the time and the quantity, and still writes what it computed: the time
/// series up to the divergence and the filled-in scenario (no metrics: no trajectory), no
/// temporary files.
#[test]
fn diverging_open_loop_run_reports_time_and_quantity_and_keeps_its_series() {
    let dir = tempfile::tempdir().unwrap();
    let text = SHORT
        .replace("duration = 0.5", "duration = 5")
        .replace("dt = 0.001", "dt = 0.01");
    let (out, o, err) = run_text(dir.path(), &text);
    assert!(!o.status.success());
    assert!(
        err.contains("diverged at t = ") && err.contains("is not finite"),
        "{err}"
    );
    assert_eq!(names(&out), ["scenario.toml", "timeseries.csv"]);
    let text = std::fs::read_to_string(out.join("timeseries.csv")).unwrap();
    let rows = text.lines().count() - 1;
    assert!(
        rows > 1 && rows < 501,
        "{rows} rows: stopped before the end"
    );
}

/// The issue's closed-loop example, shortened.
const CLOSED: &str = r#"
[trajectory]
kind = "circle"                # line | l-shape | sinusoid | circle | lemniscate | waypoints

[controller]
kind = "fuzzy-fopidf"          # pid | fopid | fuzzy-pid | fuzzy-fopidf | open-loop

[simulation]
duration = 0.5                 # s; default: the trajectory's default T
dt = 0.001
"#;

const CLOSED_COLUMNS: &str = "t,x_d,y_d,phi_d,v_d,omega_d,x,y,x_com,y_com,phi,v,omega,e_x,e_y,\
                              e_phi,v_ref,omega_ref,tau_r,tau_l,k_p,k_i,k_d,e,eta_dot,sigma_r,\
                              sigma_l,theta_dot_r,theta_dot_l";

fn read(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// Closed loop end to end: the columns of docs/scenarios.md §5 in order, n + 1 rows, metrics.json
/// with the 13 keys, and the filled-in scenario re-running to byte-identical files.
#[test]
fn closed_loop_run_writes_series_metrics_and_a_rerunnable_scenario() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = dir.path().join("closed.toml");
    std::fs::write(&scenario, CLOSED).unwrap();
    let out = dir.path().join("out");
    let o = run(&scenario, &out);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));

    let (header, rows) = read_csv(&out.join("timeseries.csv"));
    assert_eq!(header.join(","), CLOSED_COLUMNS);
    assert_eq!(rows.len(), 501);
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    for (k, row) in rows.iter().enumerate() {
        assert_eq!(row.len(), header.len());
        assert_eq!(row[col("t")], k as f64 * 0.001);
        let e = (row[col("x_d")] - row[col("x")]).hypot(row[col("y_d")] - row[col("y")]);
        assert!(
            (row[col("e")] - e).abs() < 1e-12,
            "e is the tracked point's distance"
        );
        assert!(row[col("k_p")] > 0.0 && row[col("k_i")] > 0.0 && row[col("k_d")] > 0.0);
    }
    // the circle starts 1 m to the right of the robot, which is at rest at the origin
    let first = &rows[0];
    assert_eq!(
        (first[col("x_d")], first[col("y_d")]),
        (6.123233995736766e-17, -1.0)
    );
    assert_eq!((first[col("v_d")], first[col("omega_d")]), (0.5, 0.5));
    assert_eq!((first[col("e_y")], first[col("e")]), (-1.0, 1.0));
    assert_eq!((first[col("x_com")], first[col("v")]), (-0.05, 0.0));

    let json: serde_json::Value = serde_json::from_str(&read(&out.join("metrics.json"))).unwrap();
    let runs = json["runs"].as_array().unwrap();
    assert_eq!(runs.len(), 1);
    assert_eq!(runs[0]["trajectory"], "circle");
    assert_eq!(runs[0]["controller"], "fuzzy-fopidf");
    let metrics = runs[0]["metrics"].as_object().unwrap();
    assert_eq!(metrics.len(), 13);
    assert_eq!(metrics["max_error"], 1.0);
    assert!(
        metrics["convergence_time_5cm"].is_null(),
        "0.5 s is too short to converge"
    );

    let filled = read(&out.join("scenario.toml"));
    assert!(
        filled.contains("fis = \"builtin:fuzzy-fopidf\""),
        "{filled}"
    );
    assert!(filled.contains("v0 = 0.5") && filled.contains("divergence_bound = 100.0"));
    let again = dir.path().join("again");
    let o = run(&out.join("scenario.toml"), &again);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for f in ["timeseries.csv", "metrics.json", "scenario.toml"] {
        assert!(
            read(&out.join(f)) == read(&again.join(f)),
            "{f} differs on the re-run"
        );
    }
}

/// The golden run through the CLI gives the golden metrics.json byte for byte (regenerate
/// with `FRACTRACK_BLESS=1 cargo test -p fractrack-sim --test golden`).
#[test]
fn golden_metrics_json_through_the_cli() {
    let golden = Path::new(env!("CARGO_MANIFEST_DIR")).join("crates/sim/tests/golden");
    let dir = tempfile::tempdir().unwrap();
    let o = run(&golden.join("circle-pid-1s.toml"), dir.path());
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(
        read(&dir.path().join("metrics.json")),
        read(&golden.join("circle-pid-1s.metrics.json"))
    );
}

/// A diverging closed-loop run exits non-zero with the time and what blew up, and still
/// writes its series up to there and its metrics, marked incomplete.
#[test]
fn diverging_closed_loop_run_is_written_and_marked_incomplete() {
    let dir = tempfile::tempdir().unwrap();
    let text = CLOSED
        .replace("kind = \"fuzzy-fopidf\"", "kind = \"pid\"\nkp = 5000")
        .replace("dt = 0.001", "dt = 0.01");
    let (out, o, err) = run_text(dir.path(), &text);
    assert!(!o.status.success());
    assert!(
        err.contains("diverged: position error") && err.contains("> 100 m at t = "),
        "{err}"
    );
    let json: serde_json::Value = serde_json::from_str(&read(&out.join("metrics.json"))).unwrap();
    let why = json["runs"][0]["incomplete"].as_str().unwrap();
    assert!(err.contains(why), "{why} / {err}");
    assert_eq!(json["runs"][0]["metrics"].as_object().unwrap().len(), 13);
    let rows = read(&out.join("timeseries.csv")).lines().count() - 1;
    assert!(rows > 1 && rows < 51, "{rows}");
    assert!(read(&out.join("scenario.toml")).contains("kp = 5000.0"));
    // the figures of what was computed, and no temporary files
    assert_eq!(
        names(&out),
        ["figures", "metrics.json", "scenario.toml", "timeseries.csv"]
    );
    let figures = names(&out.join("figures"));
    assert!(
        figures.iter().all(|n| !n.starts_with('.')) && figures.contains(&"circle-path.svg".into()),
        "{figures:?}"
    );
}

/// Closed-loop configuration errors name the key and write nothing.
#[test]
fn closed_loop_errors_name_the_key_and_write_nothing() {
    let dir = tempfile::tempdir().unwrap();
    for (i, (text, needle)) in [
        (
            CLOSED.replace("dt = 0.001", "dt = 0.001\n[controller.x]"),
            "controller",
        ),
        (CLOSED.replace("[simulation]", "kp = 3\n[simulation]"), "kp"),
        (CLOSED.replace("\"circle\"", "\"lemniscate\"\na = 1"), "a"),
        (
            CLOSED.replace("\"circle\"", "\"circle\"\nomega0 = 0"),
            "omega0",
        ),
        (
            CLOSED.replace("[simulation]", "lambda = 0\n[simulation]"),
            "lambda",
        ),
    ]
    .into_iter()
    .enumerate()
    {
        let scenario = dir.path().join(format!("bad{i}.toml"));
        std::fs::write(&scenario, &text).unwrap();
        let out = dir.path().join(format!("out{i}"));
        let o = run(&scenario, &out);
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(!o.status.success(), "case {i} should fail");
        assert!(err.contains(needle), "case {i}: {needle:?} not in {err}");
        assert!(!out.exists(), "case {i}: output written");
    }
}

/// An open-loop run with a trajectory writes metrics.json; without one it does not.
#[test]
fn open_loop_with_a_trajectory_has_metrics() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = dir.path().join("ol.toml");
    std::fs::write(&scenario, format!("[trajectory]\nkind = \"line\"\n{SHORT}")).unwrap();
    let out = dir.path().join("out");
    let o = run(&scenario, &out);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let json: serde_json::Value = serde_json::from_str(&read(&out.join("metrics.json"))).unwrap();
    assert_eq!(json["runs"][0]["controller"], "open-loop");
    assert_eq!(json["runs"][0]["trajectory"], "line");
    let (header, _) = read_csv(&out.join("timeseries.csv"));
    assert_eq!(header[1], "x", "open-loop columns");
    // without a trajectory: no metrics.json
    std::fs::write(&scenario, SHORT).unwrap();
    let out = dir.path().join("out2");
    assert!(run(&scenario, &out).status.success());
    assert!(!out.join("metrics.json").exists());
    assert!(out.join("timeseries.csv").exists() && out.join("scenario.toml").exists());
}

/// A short closed-loop run (line, PID, 0.5 s).
const SHORT_CLOSED: &str = r#"
[trajectory]
kind = "line"

[controller]
kind = "pid"

[simulation]
duration = 0.5
"#;

/// Runs [`SHORT_CLOSED`] into `dir/out`; returns an open-loop scenario file and `dir/out`.
fn closed_loop_outputs_then_open_loop(dir: &Path) -> (std::path::PathBuf, std::path::PathBuf) {
    let (closed, open) = (dir.join("c.toml"), dir.join("o.toml"));
    std::fs::write(&closed, SHORT_CLOSED).unwrap();
    std::fs::write(&open, SHORT).unwrap();
    let out = dir.join("out");
    assert!(run(&closed, &out).status.success());
    (open, out)
}

#[test]
fn an_open_loop_run_leaves_no_stale_metrics_behind() {
    let dir = tempfile::tempdir().unwrap();
    let (open, out) = closed_loop_outputs_then_open_loop(dir.path());
    assert!(out.join("metrics.json").exists());
    let o = run(&open, &out);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    // the closed-loop run's metrics do not describe the open-loop run now in the directory
    assert!(!out.join("metrics.json").exists());
}

#[test]
fn a_run_that_cannot_put_every_file_in_place_changes_none() {
    let dir = tempfile::tempdir().unwrap();
    let (open, out) = closed_loop_outputs_then_open_loop(dir.path());
    // a directory where the last file would go
    std::fs::remove_file(out.join("scenario.toml")).unwrap();
    std::fs::create_dir_all(out.join("scenario.toml").join("x")).unwrap();
    let before = (
        read(&out.join("timeseries.csv")),
        read(&out.join("metrics.json")),
    );
    let o = run(&open, &out);
    assert!(!o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("scenario.toml is a directory"), "{err}");
    let after = (
        read(&out.join("timeseries.csv")),
        read(&out.join("metrics.json")),
    );
    assert!(before == after, "earlier outputs were changed");
    // and no temporary file is left
    let left = names(&out);
    assert!(left.iter().all(|n| !n.starts_with('.')), "{left:?}");
}

#[test]
fn a_missing_scenario_file_is_named_once() {
    let o = fractrack(&["run", "no-such-scenario.toml", "--out", "unused-out"]);
    assert!(!o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("no-such-scenario.toml"), "{err}");
    // the OS's reason appears once, not once per level of the error chain
    assert_eq!(err.matches("os error 2").count(), 1, "{err}");
}

/// A scenario given by a bare file name (`fractrack run wp.toml`, from its directory) has
/// its waypoint and scheduler files written back as absolute paths, so that the written
/// `scenario.toml` re-runs from any other directory.
#[test]
fn a_scenario_named_by_a_bare_file_name_re_runs_from_another_directory() {
    let dir = tempfile::tempdir().unwrap();
    let here = dir.path().join("here");
    let elsewhere = dir.path().join("elsewhere");
    std::fs::create_dir_all(&here).unwrap();
    std::fs::create_dir_all(&elsewhere).unwrap();
    std::fs::write(
        here.join("square.csv"),
        "t,x,y\n0,0,0\n1,0.5,0\n2,0.5,0.5\n3,0,0.5\n4,0,0\n",
    )
    .unwrap();
    let fll = concat!(env!("CARGO_MANIFEST_DIR"), "/fis/fuzzy-fopidf.fll");
    std::fs::copy(fll, here.join("mine.fll")).unwrap();
    std::fs::write(
        here.join("wp.toml"),
        "[trajectory]\nkind = \"waypoints\"\nfile = \"square.csv\"\n\
         [controller]\nkind = \"fuzzy-pid\"\nfis = \"mine.fll\"\n\
         [simulation]\nduration = 0.05\n",
    )
    .unwrap();
    let first = Command::new(env!("CARGO_BIN_EXE_fractrack"))
        .args(["run", "wp.toml", "--out", "out-wp"])
        .current_dir(&here)
        .output()
        .unwrap();
    assert!(
        first.status.success(),
        "{}",
        String::from_utf8_lossy(&first.stderr)
    );
    let written = here.join("out-wp").join("scenario.toml");
    let text = read(&written);
    for file in ["square.csv", "mine.fll"] {
        let abs = std::path::absolute(here.join(file)).unwrap();
        assert!(
            text.contains(&format!("\"{}\"", abs.display())),
            "{file} not absolute in {text}"
        );
    }
    let again = Command::new(env!("CARGO_BIN_EXE_fractrack"))
        .args(["run", written.to_str().unwrap(), "--out", "out-again"])
        .current_dir(&elsewhere)
        .output()
        .unwrap();
    assert!(
        again.status.success(),
        "{}",
        String::from_utf8_lossy(&again.stderr)
    );
    assert_eq!(
        read(&here.join("out-wp").join("timeseries.csv")),
        read(&elsewhere.join("out-again").join("timeseries.csv"))
    );
}

/// A line under the Pioneer 3-DX profile with the controller `controller` (TOML lines).
fn pioneer_line(controller: &str) -> String {
    format!(
        "[trajectory]\nkind = \"line\"\n\n[controller]\n{controller}\n\n[simulation]\n\
         duration = 8.0\n\n[limits]\nprofile = \"pioneer-3dx\"\n"
    )
}

/// `[controller] file = …` runs a tuned table (relative to the scenario file), the keys
/// beside `file` replacing the table's, and the filled-in scenario holds the keys.
#[test]
fn a_tuned_controller_table_runs_with_a_key_over_it() {
    let dir = tempfile::tempdir().unwrap();
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    std::fs::create_dir(dir.path().join("tuned")).unwrap();
    let table = std::fs::read_to_string(root.join("studies/fair/pid.toml")).unwrap();
    std::fs::write(dir.path().join("tuned/pid.toml"), &table).unwrap();
    let kp_line = table.lines().find(|l| l.starts_with("kp = ")).unwrap();
    let scenario = dir.path().join("s.toml");
    for (keys, kd) in [
        ("file = \"tuned/pid.toml\"", None),
        ("file = \"tuned/pid.toml\"\nkd = 0.6", Some("kd = 0.6")),
    ] {
        std::fs::write(&scenario, pioneer_line(keys)).unwrap();
        let out = dir.path().join("out");
        let o = run(&scenario, &out);
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(o.status.success(), "{err}");
        // the tuned gains track the line: no warning
        assert!(kd.is_some() || !err.contains("warning"), "{err}");
        let filled = read(&out.join("scenario.toml"));
        assert!(
            filled.contains("kind = \"pid\"") && filled.contains(kp_line),
            "{filled}"
        );
        assert!(!filled.contains("\nfile ="), "{filled}");
        let table_kd = table.lines().find(|l| l.starts_with("kd = ")).unwrap();
        assert!(filled.contains(kd.unwrap_or(table_kd)), "{filled}");
    }
    // an override the table's kind does not take names the key and the value
    std::fs::write(
        &scenario,
        pioneer_line("file = \"tuned/pid.toml\"\nfis = \"x.fll\""),
    )
    .unwrap();
    let o = run(&scenario, &dir.path().join("bad"));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        !o.status.success() && err.contains("fis = \"x.fll\""),
        "{err}"
    );
}

/// The paper's gains under the Pioneer 3-DX profile saturate the drive and lose the line:
/// `fractrack run` says so on stderr and points at the tuned tables; the outputs are those of
/// any run (the warning is not in metrics.json).
#[test]
fn the_paper_gains_under_the_pioneer_profile_are_warned_about() {
    let dir = tempfile::tempdir().unwrap();
    let (out, o, err) = run_text(dir.path(), &pioneer_line("kind = \"pid\""));
    assert!(o.status.success(), "{err}");
    assert!(
        err.contains("warning:")
            && err.contains("the torque limit clipped the wheel torques at")
            && err.contains("m off the path")
            && err.contains("studies/fair/")
            && err.contains("studies/fair/pid.toml"),
        "{err}"
    );
    assert!(
        Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("studies/fair/pid.toml")
            .is_file()
    );
    let json = read(&out.join("metrics.json"));
    assert!(
        !json.contains("saturat") && !json.contains("warning"),
        "{json}"
    );
    // an ordinary run (no limits) says nothing
    let (_, o, err) = run_text(
        dir.path(),
        &pioneer_line("kind = \"pid\"").replace("profile = \"pioneer-3dx\"", ""),
    );
    assert!(o.status.success() && !err.contains("warning"), "{err}");
}

/// A bad value several lines below its table's header is reported at its own line.
#[test]
fn a_bad_value_is_reported_at_its_line() {
    let dir = tempfile::tempdir().unwrap();
    let (out, o, err) = run_text(
        dir.path(),
        "# closed loop\n[trajectory]\nkind = \"circle\"\n\n[controller]\nkind = \"pid\"\n\
         kx = 1.5\nky = 20\n\nkp = \"ten\"\n",
    );
    assert!(!o.status.success() && !out.exists(), "{err}");
    assert!(
        err.contains("line 10, column 1")
            && err.contains("10 | kp = \"ten\"")
            && err.contains("`kp`"),
        "{err}"
    );
}

/// A path tracker is not judged by its error to the time-indexed point: RPP on the circle
/// under `protocol = "duration"` (the shipped `studies/ros2/rpp-circle.toml`) follows the
/// path at its own speed and ends 1.38 m from that point, over a quarter of the path's
/// extent, and no warning calls it off the path or blames the inner loop's gains.
#[test]
fn a_path_tracker_is_not_warned_off_the_path() {
    let dir = tempfile::tempdir().unwrap();
    let sc = Path::new(env!("CARGO_MANIFEST_DIR")).join("studies/ros2/rpp-circle.toml");
    let out = dir.path().join("out");
    let o = run(&sc, &out);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{err}");
    assert!(
        !err.contains("off the path") && !err.contains("warning"),
        "{err}"
    );
    let json: serde_json::Value = serde_json::from_str(&read(&out.join("metrics.json"))).unwrap();
    let final_error = json["runs"][0]["metrics"]["final_error"].as_f64().unwrap();
    assert!(final_error > 0.25 * 8.0_f64.sqrt(), "{final_error}");
}
