//! `--format mcap` on the command line: `fractrack run` and `fractrack study --run K` write
//! `DIR/run.mcap` beside `metrics.json` and `scenario.toml` through the one time-series
//! writer, and the filled-in scenario re-runs to the same bytes; `fractrack paper --format
//! mcap` (ignored in the debug suite: `cargo test --release --test mcap_cli -- --ignored`)
//! writes one per run. The contents, message by message against the CSV, are checked in
//! crates/sim/tests/mcap.rs and by the Python readers (crates/python/tests/test_mcap.py).

use std::fs;
use std::path::Path;

mod common;
use common::ok;

const SCENARIO: &str = r#"
[trajectory]
kind = "circle"

[controller]
kind = "fuzzy-fopidf"

[simulation]
duration = 0.4
"#;

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// The topics of an MCAP file, from its summary, sorted.
fn topics(bytes: &[u8]) -> Vec<String> {
    let summary = mcap::Summary::read(bytes).unwrap().expect("a summary");
    let mut t: Vec<String> = summary.channels.values().map(|c| c.topic.clone()).collect();
    t.sort();
    t
}

const CLOSED_TOPICS: [&str; 8] = [
    "/cmd_vel",
    "/fractrack/signals",
    "/ground_truth/odom",
    "/joint_states",
    "/odom",
    "/plan",
    "/reference",
    "/tf",
];

#[test]
fn run_writes_run_mcap_and_its_scenario_reruns_to_the_same_bytes() {
    let t = tempfile::tempdir().unwrap();
    let scenario = t.path().join("s.toml");
    fs::write(&scenario, SCENARIO).unwrap();
    let out = t.path().join("out");
    let o = ok(&["run", s(&scenario), "--format", "mcap", "--out", s(&out)]);
    let stdout = String::from_utf8(o.stdout).unwrap();
    assert!(stdout.contains("run.mcap"), "{stdout}");
    let bytes = fs::read(out.join("run.mcap")).unwrap();
    assert_eq!(topics(&bytes), CLOSED_TOPICS);
    assert!(out.join("metrics.json").is_file() && out.join("scenario.toml").is_file());
    assert!(!out.join("timeseries.csv").exists());
    // the figures are drawn from the run in memory, whatever the file format
    assert!(out.join("figures").join("circle-path.svg").is_file());
    // the filled-in scenario says mcap and re-runs to the same file
    let again = t.path().join("again");
    ok(&[
        "run",
        s(&out.join("scenario.toml")),
        "--out",
        s(&again),
        "--no-figures",
    ]);
    assert!(fs::read(again.join("run.mcap")).unwrap() == bytes);
    // CSV into the same directory replaces it
    ok(&[
        "run",
        s(&scenario),
        "--format",
        "csv",
        "--out",
        s(&out),
        "--no-figures",
    ]);
    assert!(out.join("timeseries.csv").is_file() && !out.join("run.mcap").exists());
}

#[test]
fn study_run_k_writes_the_run_as_mcap() {
    let t = tempfile::tempdir().unwrap();
    fs::write(t.path().join("base.toml"), SCENARIO).unwrap();
    let study = t.path().join("study.toml");
    fs::write(
        &study,
        "[study]\nname = \"m\"\nseed = 3\nreplicates = 2\nbase = \"base.toml\"\n\
         [grid]\ncontroller = [\"pid\", \"fopid\"]\n\
         [random]\n\"robot.initial.y\" = { dist = \"normal\", mean = 0.0, sd = 0.02 }\n",
    )
    .unwrap();
    let dir = t.path().join("run3");
    ok(&[
        "study",
        s(&study),
        "--run",
        "3",
        "--format",
        "mcap",
        "--no-figures",
        "--out",
        s(&dir),
    ]);
    let bytes = fs::read(dir.join("run.mcap")).unwrap();
    assert_eq!(topics(&bytes), CLOSED_TOPICS);
    // `fractrack run` of the run's filled-in scenario writes the same file
    let rerun = t.path().join("rerun");
    ok(&[
        "run",
        s(&dir.join("scenario.toml")),
        "--no-figures",
        "--out",
        s(&rerun),
    ]);
    assert!(fs::read(rerun.join("run.mcap")).unwrap() == bytes);
}

#[test]
#[ignore = "runs the whole comparison; in CI with --release"]
fn paper_writes_every_run_as_mcap() {
    let t = tempfile::tempdir().unwrap();
    let out = t.path().join("paper");
    ok(&["paper", "--format", "mcap", "--out", s(&out)]);
    let mut files = 0;
    for trajectory in ["line", "l-shape", "sinusoid", "circle", "lemniscate"] {
        for controller in ["pid", "fopid", "fuzzy-pid", "fuzzy-fopidf"] {
            let run = out.join(trajectory).join(controller);
            let bytes = fs::read(run.join("run.mcap")).unwrap();
            assert_eq!(topics(&bytes), CLOSED_TOPICS, "{trajectory}/{controller}");
            assert!(!run.join("timeseries.parquet").exists());
            assert!(run.join("metrics.json").is_file());
            files += 1;
        }
    }
    assert_eq!(files, 20);
    assert!(out.join("report.html").is_file());
}

/// `fractrack run --format mcap` of a lagged-unicycle scenario: `run.mcap` (docs/interop.md
/// §1.6) instead of `timeseries.csv`, every value of the CSV run's time series read back bit
/// for bit, the same `metrics.json`; its filled-in scenario says mcap and re-runs to the same
/// bytes; a run in CSV into the same directory removes the MCAP file.
#[test]
fn a_tracker_run_writes_run_mcap_holding_its_csv_values() {
    use fractrack_results::mcap_read::read_mcap;
    use fractrack_results::signal::TRACKER_SIGNALS;
    let t = tempfile::tempdir().unwrap();
    let scenario = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("scenarios/trackers/s-curve-lyapunov-legged.toml");
    let (csv, out) = (t.path().join("csv"), t.path().join("mcap"));
    ok(&["run", s(&scenario), "--out", s(&csv)]);
    ok(&["run", s(&scenario), "--format", "mcap", "--out", s(&out)]);
    assert!(!out.join("timeseries.csv").exists());
    assert_eq!(
        fs::read(csv.join("metrics.json")).unwrap(),
        fs::read(out.join("metrics.json")).unwrap()
    );
    let bytes = fs::read(out.join("run.mcap")).unwrap();
    assert_eq!(
        topics(&bytes),
        ["/cmd_vel", "/fractrack/signals", "/odom", "/plan", "/tf"]
    );
    let got = read_mcap(&out.join("run.mcap"), &TRACKER_SIGNALS).unwrap();
    let text = fs::read_to_string(csv.join("timeseries.csv")).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(
        got.columns().map(|(c, _)| c.name).collect::<Vec<_>>(),
        header
    );
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    assert_eq!(got.len(), rows.len());
    for (j, (sig, values)) in got.columns().enumerate() {
        for (k, v) in values.iter().enumerate() {
            assert!(v.to_bits() == rows[k][j].to_bits(), "row {k} {}", sig.name);
        }
    }
    let filled = fs::read_to_string(out.join("scenario.toml")).unwrap();
    assert!(filled.contains("timeseries_format = \"mcap\""), "{filled}");
    let again = t.path().join("again");
    ok(&["run", s(&out.join("scenario.toml")), "--out", s(&again)]);
    assert!(fs::read(again.join("run.mcap")).unwrap() == bytes);
    ok(&["run", s(&scenario), "--format", "csv", "--out", s(&out)]);
    assert!(out.join("timeseries.csv").is_file() && !out.join("run.mcap").exists());
}
