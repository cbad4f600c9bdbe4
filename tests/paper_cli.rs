//! `fractrack paper`: the shipped scenario files are the paper's scenarios, and the whole
//! comparison is deterministic whatever the number of threads.
//!
//! The end-to-end tests run all 20 paper scenarios (about 112 000 control steps each
//! controller); they are `#[ignore]`d in the default (debug) suite and run in release by CI:
//!
//! ```sh
//! cargo test --release --locked --test paper_cli -- --ignored
//! ```

use std::path::{Path, PathBuf};
use std::process::Command;

use fractrack_control::Preset;
use fractrack_sim::scenario::Scenario;
use fractrack_sim::study::{PAPER_TRAJECTORIES, paper_scenario};

fn shipped(trajectory: &str, preset: Preset) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("scenarios/paper")
        .join(format!("{trajectory}-{}.toml", preset.name()))
}

/// Every file of `scenarios/paper/` is exactly the filled-in paper scenario, so
/// `fractrack run scenarios/paper/<trajectory>-<controller>.toml` repeats one run of
/// `fractrack paper` (regenerate them from `paper-out/<trajectory>/<controller>/scenario.toml`).
#[test]
fn shipped_paper_scenarios_are_the_paper_scenarios() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/paper");
    let count = std::fs::read_dir(&dir).unwrap().count();
    assert_eq!(count, PAPER_TRAJECTORIES.len() * Preset::ALL.len());
    for trajectory in PAPER_TRAJECTORIES {
        for preset in Preset::ALL {
            let path = shipped(trajectory, preset);
            let text = std::fs::read_to_string(&path)
                .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
            let expected = paper_scenario(trajectory, preset)
                .unwrap()
                .build()
                .unwrap()
                .filled_toml()
                .unwrap();
            assert_eq!(
                text,
                expected,
                "{} is not the paper scenario",
                path.display()
            );
            let parsed = Scenario::from_file(&path).unwrap();
            assert_eq!(parsed.build().unwrap().filled_toml().unwrap(), expected);
        }
    }
}

fn paper(out: &Path, threads: Option<usize>) {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_fractrack"));
    cmd.args(["paper", "--out", out.to_str().unwrap()]);
    if let Some(n) = threads {
        cmd.env("RAYON_NUM_THREADS", n.to_string());
    }
    let o = cmd.output().expect("fractrack runs");
    assert!(
        o.status.success(),
        "fractrack paper failed: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    let stdout = String::from_utf8(o.stdout).unwrap();
    for trajectory in PAPER_TRAJECTORIES {
        assert!(stdout.contains(trajectory), "table lacks {trajectory}");
    }
    assert!(stdout.contains("Fuzzy-FOPIDF"));
}

fn read(p: &Path) -> Vec<u8> {
    std::fs::read(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

#[test]
#[ignore = "runs the whole comparison three times; in CI with --release"]
fn paper_is_deterministic_and_complete() {
    let dir = tempfile::tempdir().unwrap();
    let outs = [
        (dir.path().join("a"), None),
        (dir.path().join("b"), None),
        (dir.path().join("one"), Some(1)),
        (dir.path().join("two"), Some(2)),
    ];
    for (out, threads) in &outs {
        paper(out, *threads);
    }
    let first = &outs[0].0;
    let metrics = read(&first.join("metrics.json"));
    for (out, _) in &outs[1..] {
        assert_eq!(
            metrics,
            read(&out.join("metrics.json")),
            "metrics.json differs in {}",
            out.display()
        );
        assert_eq!(
            read(&first.join("metrics.csv")),
            read(&out.join("metrics.csv"))
        );
    }

    // the schema: 20 runs, trajectory-major, 13 metric keys each
    let json: serde_json::Value = serde_json::from_slice(&metrics).unwrap();
    let runs = json["runs"].as_array().unwrap();
    assert_eq!(runs.len(), 20);
    let mut k = 0;
    for trajectory in PAPER_TRAJECTORIES {
        for preset in Preset::ALL {
            let r = &runs[k];
            k += 1;
            assert_eq!(r["trajectory"], trajectory);
            assert_eq!(r["controller"], preset.name());
            assert!(
                r.get("incomplete").is_none(),
                "{trajectory}/{}",
                preset.name()
            );
            let m = r["metrics"].as_object().unwrap();
            assert_eq!(m.len(), 13);
            // the per-run metrics.json holds the same entry
            let own: serde_json::Value = serde_json::from_slice(&read(
                &first
                    .join(trajectory)
                    .join(preset.name())
                    .join("metrics.json"),
            ))
            .unwrap();
            assert_eq!(own["runs"][0], *r);
            // and the shipped scenario file repeats the run's scenario, but for the format of
            // its time series (paper's default is Parquet, a scenario's CSV)
            let run_dir = first.join(trajectory).join(preset.name());
            let shipped_text = String::from_utf8(read(&shipped(trajectory, preset))).unwrap();
            assert_eq!(
                String::from_utf8(read(&run_dir.join("scenario.toml"))).unwrap(),
                shipped_text.replace(
                    "timeseries_format = \"csv\"",
                    "timeseries_format = \"parquet\""
                )
            );
            assert!(run_dir.join("timeseries.parquet").is_file());
            assert!(!run_dir.join("timeseries.csv").exists());
        }
    }
    // the figures and the report
    for trajectory in PAPER_TRAJECTORIES {
        for fig in ["path", "x", "y", "gains"] {
            for ext in ["svg", "png"] {
                let p = first
                    .join("figures")
                    .join(format!("{trajectory}-{fig}.{ext}"));
                assert!(p.is_file(), "missing {}", p.display());
            }
        }
    }
    let html = String::from_utf8(read(&first.join("report.html"))).unwrap();
    assert!(html.contains("<svg") && !html.contains("http://") && !html.contains("https://"));

    // the study files of studies/paper.toml, the same whatever the number of threads, and
    // the runs table holds the metrics of metrics.json
    let study = first.join("study");
    for f in [
        "study.toml",
        "runs.csv",
        "runs.parquet",
        "failures.csv",
        "summary.csv",
        "ranking.csv",
    ] {
        for (out, _) in &outs[1..] {
            assert!(
                read(&study.join(f)) == read(&out.join("study").join(f)),
                "study/{f} differs in {}",
                out.display()
            );
        }
    }
    let table = String::from_utf8(read(&study.join("runs.csv"))).unwrap();
    let mut lines = table.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 20);
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let csv = String::from_utf8(read(&first.join("metrics.csv"))).unwrap();
    let mut csv_lines = csv.lines();
    let csv_header: Vec<&str> = csv_lines.next().unwrap().split(',').collect();
    for (row, line) in rows.iter().zip(csv_lines) {
        let fields: Vec<&str> = line.split(',').collect();
        let field = |name: &str| fields[csv_header.iter().position(|h| *h == name).unwrap()];
        assert_eq!(row[col("trajectory")], field("trajectory"));
        assert_eq!(row[col("controller")], field("controller"));
        assert_eq!(row[col("status")], "ok");
        assert_eq!(
            row[col("seed")],
            "0",
            "every run has the scenarios' default seed"
        );
        for key in ["iae", "rmse", "peak_torque"] {
            let (a, b): (f64, f64) = (row[col(key)].parse().unwrap(), field(key).parse().unwrap());
            assert_eq!(a.to_bits(), b.to_bits(), "{key}: {line}");
        }
    }
    assert_eq!(
        String::from_utf8(read(&study.join("failures.csv")))
            .unwrap()
            .lines()
            .count(),
        1,
        "no run failed"
    );
}

/// `fractrack paper`'s `metrics.json` and `metrics.csv` are byte for byte the committed
/// `tests/golden/paper-metrics.{json,csv}`: the files of the current arithmetic (blessed at the
/// faster step of issue 9, which moved them by at most 1.3e-13 relative from the 12fff28
/// reference values, see the next test; blessed again when a clipped term's flat top became
/// its level exactly, which moved 65 of the 300 metrics by at most 6.4e-14 relative). They change only with the numbers of a run; bless an
/// intended change by copying a release run's files there, after the tolerance test below
/// has passed.
#[test]
#[ignore = "runs the whole comparison; in CI with --release"]
fn paper_metrics_files_are_byte_identical_to_the_golden_files() {
    let dir = tempfile::tempdir().unwrap();
    paper(dir.path(), None);
    let golden = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/golden");
    for (written, fixture) in [
        ("metrics.json", "paper-metrics.json"),
        ("metrics.csv", "paper-metrics.csv"),
    ] {
        assert!(
            read(&dir.path().join(written)) == read(&golden.join(fixture)),
            "{written} differs from tests/golden/{fixture}"
        );
    }
}

/// Largest relative change of a metric of `fractrack paper` against the reference values of
/// `tests/golden/paper-metrics-12fff28.json` (the release binary of 12fff28, the first exact
/// reproduction): the arithmetic may be reordered for speed (partial sums, shared
/// trigonometry), which moves results at the rounding level, never more than this.
const PAPER_RELATIVE_TOLERANCE: f64 = 1e-9;

/// Every metric of `fractrack paper`'s `metrics.json` agrees with the 12fff28 reference values
/// to [`PAPER_RELATIVE_TOLERANCE`] (relative, with an absolute floor of 1e-15 for values near
/// 0); a "never" (null) stays null. Reports the largest deviation on stderr.
#[test]
#[ignore = "runs the whole comparison; in CI with --release"]
fn paper_metrics_agree_with_the_reference_values_to_the_stated_tolerance() {
    let dir = tempfile::tempdir().unwrap();
    paper(dir.path(), None);
    let golden = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/golden");
    let load = |p: &Path| -> serde_json::Value {
        serde_json::from_slice(&read(p)).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
    };
    let (got, want) = (
        load(&dir.path().join("metrics.json")),
        load(&golden.join("paper-metrics-12fff28.json")),
    );
    let (got, want) = (
        got["runs"].as_array().unwrap(),
        want["runs"].as_array().unwrap(),
    );
    assert_eq!(got.len(), want.len(), "number of runs");
    let mut worst = (0.0_f64, String::new());
    for (g, w) in got.iter().zip(want) {
        let name = format!("{}/{}", w["trajectory"], w["controller"]);
        assert_eq!(
            (&g["trajectory"], &g["controller"]),
            (&w["trajectory"], &w["controller"]),
            "run order"
        );
        let (gm, wm) = (
            g["metrics"].as_object().unwrap(),
            w["metrics"].as_object().unwrap(),
        );
        assert_eq!(
            gm.keys().collect::<Vec<_>>(),
            wm.keys().collect::<Vec<_>>(),
            "{name}: metric keys"
        );
        for (key, wv) in wm {
            let gv = &gm[key];
            match (gv.as_f64(), wv.as_f64()) {
                (None, None) => {}
                (Some(a), Some(b)) => {
                    let rel = (a - b).abs()
                        / (a.abs().max(b.abs()).max(1e-15 / PAPER_RELATIVE_TOLERANCE));
                    if rel > worst.0 {
                        worst = (rel, format!("{name} {key}: {a} vs {b}"));
                    }
                    assert!(
                        rel <= PAPER_RELATIVE_TOLERANCE,
                        "{name} {key}: {a} against the reference {b} (relative {rel:e})"
                    );
                }
                _ => panic!("{name} {key}: {gv} against the reference {wv}"),
            }
        }
    }
    eprintln!(
        "largest relative deviation from 12fff28: {:e} ({})",
        worst.0, worst.1
    );
}

/// `fractrack paper >/dev/full` and `fractrack paper | head -0`: every file is written before
/// the table is printed; a full stdout is an error naming it (exit status 1), a reader that
/// went away ends the command quietly (exit status 0); neither panics.
#[cfg(target_os = "linux")]
#[test]
#[ignore = "runs the whole comparison twice; in CI with --release"]
fn paper_writes_everything_before_printing_and_survives_its_stdout() {
    use std::process::Stdio;
    let dir = tempfile::tempdir().unwrap();
    let written = |out: &Path| {
        for f in ["metrics.json", "metrics.csv", "report.html"] {
            assert!(out.join(f).is_file(), "{} missing", out.join(f).display());
        }
    };
    let full = dir.path().join("full");
    let o = Command::new(env!("CARGO_BIN_EXE_fractrack"))
        .args(["paper", "--out", full.to_str().unwrap()])
        .stdout(
            std::fs::OpenOptions::new()
                .write(true)
                .open("/dev/full")
                .unwrap(),
        )
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(
        err.contains("standard output") && !err.contains("panicked"),
        "{err}"
    );
    written(&full);

    let closed = dir.path().join("closed");
    let mut child = Command::new(env!("CARGO_BIN_EXE_fractrack"))
        .args(["paper", "--out", closed.to_str().unwrap()])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let o = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(0), "{err}");
    assert!(!err.contains("panicked"), "{err}");
    written(&closed);
}
