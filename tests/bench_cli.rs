//! End-to-end: `fractrack bench nav2` on a small selection (one path, one plant, two trackers;
//! docs/trackers.md §5): the summary's columns, each run's files, determinism whatever the
//! thread count, and a golden summary (regenerate with `FRACTRACK_BLESS=1 cargo test --test
//! bench_cli`).

use std::path::Path;

mod common;
use common::fractrack;

const COLUMNS: &str = "path,plant,controller,success,rms_cte,max_cte,time,final_xy_error,\
                       final_yaw_error,start_overshoot,goal_overshoot,goal_rotation_reversals";

fn bench(out: &Path, threads: &str, extra: &[&str]) -> String {
    let mut args = vec![
        "bench",
        "nav2",
        "--out",
        out.to_str().unwrap(),
        "--path",
        "s_curve",
        "--plant",
        "legged",
        "--controller",
        "pure-pursuit",
        "--controller",
        "comp_L0.3",
        "--no-png",
        "--threads",
        threads,
    ];
    args.extend_from_slice(extra);
    let o = fractrack(&args);
    let stdout = String::from_utf8_lossy(&o.stdout).into_owned();
    assert!(
        o.status.success(),
        "{stdout}\n{}",
        String::from_utf8_lossy(&o.stderr)
    );
    stdout
}

fn read(p: &Path) -> Vec<u8> {
    std::fs::read(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

#[test]
fn a_small_benchmark_writes_its_files_deterministically() {
    let dir = tempfile::tempdir().unwrap();
    let (a, b) = (dir.path().join("a"), dir.path().join("b"));
    let stdout = bench(&a, "1", &[]);
    bench(&b, "2", &["--no-timing"]);
    // the table on stdout has the summary's columns
    let header: Vec<&str> = stdout.lines().next().unwrap().split_whitespace().collect();
    assert_eq!(header.join(","), COLUMNS, "{stdout}");
    assert!(stdout.contains("comp_L0.3") && stdout.contains("2 runs (0 ended"));
    // summary.csv: exactly the §3 columns, one row per run, in the plan's order
    let summary = String::from_utf8(read(&a.join("summary.csv"))).unwrap();
    let lines: Vec<&str> = summary.lines().collect();
    assert_eq!(lines.len(), 3, "{summary}");
    assert_eq!(lines[0], COLUMNS);
    assert!(lines[1].starts_with("s_curve,legged,pure-pursuit,"));
    assert!(lines[2].starts_with("s_curve,legged,comp_L0.3,true,"));
    for l in &lines[1..] {
        assert_eq!(l.split(',').count(), 12, "{l}");
    }
    // each run's files, byte-identical on 1 and 2 threads
    for c in ["pure-pursuit", "comp_L0.3"] {
        let run = Path::new("runs/s_curve/legged").join(c);
        for f in ["timeseries.csv", "metrics.json", "scenario.toml"] {
            assert_eq!(
                read(&a.join(&run).join(f)),
                read(&b.join(&run).join(f)),
                "{c}/{f}"
            );
        }
        let ts = String::from_utf8(read(&a.join(&run).join("timeseries.csv"))).unwrap();
        assert!(ts.starts_with("t,x,y,yaw,v,w,cmd_v,cmd_w,cte\n"));
    }
    assert_eq!(read(&a.join("summary.csv")), read(&b.join("summary.csv")));
    // the figures, the timing (only when asked) and the report
    for f in [
        "figures/s_curve-legged-path.svg",
        "figures/s_curve-legged-cte.svg",
        "report.md",
    ] {
        assert!(a.join(f).exists() && b.join(f).exists(), "{f}");
    }
    assert!(a.join("timing.csv").exists() && !b.join("timing.csv").exists());
    let timing = String::from_utf8(read(&a.join("timing.csv"))).unwrap();
    assert_eq!(timing.lines().count(), 3, "{timing}");
    let report = String::from_utf8(read(&a.join("report.md"))).unwrap();
    assert!(
        report.contains("Nav2's README")
            && report.contains("| s_curve | legged | `comp_L0.3` | `rms_cte` | 0.9 cm |"),
        "{report}"
    );
    // the golden summary
    let golden =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/golden/bench-nav2-s_curve-legged.csv");
    if std::env::var_os("FRACTRACK_BLESS").is_some() {
        std::fs::write(&golden, &summary).unwrap();
    }
    assert_eq!(summary, String::from_utf8(read(&golden)).unwrap());
}

#[test]
fn an_unknown_name_is_refused_before_anything_is_written() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let o = fractrack(&[
        "bench",
        "nav2",
        "--out",
        out.to_str().unwrap(),
        "--plant",
        "moon",
    ]);
    assert!(!o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("unknown plant `moon`") && err.contains("legged"),
        "{err}"
    );
    assert!(!out.exists());
}

/// `--format mcap`: each run is a `run.mcap` (and no `timeseries.csv`) holding every value of
/// the run's CSV time series, bit for bit, read back by the results layer's reader; the files
/// are byte-identical on 1 and 2 threads.
#[test]
fn bench_runs_in_mcap_read_back_as_their_csv() {
    use fractrack_results::mcap_read::read_mcap;
    use fractrack_results::signal::TRACKER_SIGNALS;
    let dir = tempfile::tempdir().unwrap();
    let (csv, m1, m2) = (
        dir.path().join("csv"),
        dir.path().join("m1"),
        dir.path().join("m2"),
    );
    bench(&csv, "1", &["--no-timing"]);
    bench(&m1, "1", &["--no-timing", "--format", "mcap"]);
    bench(&m2, "2", &["--no-timing", "--format", "mcap"]);
    assert_eq!(
        read(&csv.join("summary.csv")),
        read(&m1.join("summary.csv"))
    );
    for c in ["pure-pursuit", "comp_L0.3"] {
        let run = Path::new("runs/s_curve/legged").join(c);
        let file = m1.join(&run).join("run.mcap");
        assert_eq!(read(&file), read(&m2.join(&run).join("run.mcap")), "{c}");
        assert!(!m1.join(&run).join("timeseries.csv").exists(), "{c}");
        for f in ["metrics.json", "scenario.toml"] {
            assert_eq!(read(&csv.join(&run).join(f)), read(&m1.join(&run).join(f)));
        }
        let got = read_mcap(&file, &TRACKER_SIGNALS).unwrap();
        let text = String::from_utf8(read(&csv.join(&run).join("timeseries.csv"))).unwrap();
        let mut lines = text.lines();
        let header: Vec<&str> = lines.next().unwrap().split(',').collect();
        let names: Vec<&str> = got.columns().map(|(s, _)| s.name).collect();
        assert_eq!(names, header, "{c}: the columns and their order");
        let rows: Vec<Vec<f64>> = lines
            .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
            .collect();
        assert_eq!(got.len(), rows.len(), "{c}");
        assert!(rows.len() > 100, "{c}: {} rows", rows.len());
        for (j, (sig, values)) in got.columns().enumerate() {
            for (k, (a, row)) in values.iter().zip(&rows).enumerate() {
                assert!(
                    a.to_bits() == row[j].to_bits(),
                    "{c} row {k} {}: mcap {a:e}, csv {:e}",
                    sig.name,
                    row[j]
                );
            }
        }
        // what Foxglove and rosbag2 look for
        let bytes = read(&file);
        let summary = mcap::Summary::read(&bytes).unwrap().unwrap();
        let mut topics: Vec<&str> = summary
            .channels
            .values()
            .map(|c| c.topic.as_str())
            .collect();
        topics.sort_unstable();
        assert_eq!(
            topics,
            ["/cmd_vel", "/fractrack/signals", "/odom", "/plan", "/tf"]
        );
        assert_eq!(summary.attachment_indexes.len(), 1);
        assert_eq!(summary.metadata_indexes.len(), 1);
    }
}
