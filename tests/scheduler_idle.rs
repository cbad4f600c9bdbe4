//! A gain scheduler whose rules never fire during a run gives constant gains: the run is a
//! fixed-gain run in disguise. `fractrack run` says so on stderr and flags it in
//! `metrics.json` (`"scheduler_idle": true`, a key present only then), and the metrics-file
//! reader accepts the flag while still refusing unknown keys.

use std::path::Path;
use std::process::Output;

use common::{bin, idle_fll, stderr, write};
use fractrack_results::metrics_json::read_metrics_json;

mod common;

fn run(dir: &Path, fll: Option<&str>) -> (Output, String) {
    let fis = match fll {
        Some(text) => {
            write(dir, "idle.fll", text);
            "fis = \"idle.fll\"\n"
        }
        None => "",
    };
    let scenario = write(
        dir,
        "s.toml",
        &format!(
            "[trajectory]\nkind = \"circle\"\n[controller]\nkind = \"fuzzy-fopidf\"\n{fis}\
             [simulation]\nduration = 0.2\n"
        ),
    );
    let out = dir.join("out");
    let output = bin()
        .args(["run", scenario.to_str().unwrap(), "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(output.status.success(), "{}", stderr(&output));
    let json = std::fs::read_to_string(out.join("metrics.json")).unwrap();
    (output, json)
}

#[test]
fn a_scheduler_that_never_fires_is_warned_about_and_flagged() {
    // a finite default (a fixed PID with K = 1) and a NaN one (the fallback gains held)
    for default in ["1.0", "nan"] {
        let dir = tempfile::tempdir().unwrap();
        let (output, json) = run(dir.path(), Some(&idle_fll(default)));
        let e = stderr(&output);
        assert!(
            e.contains("warning: the gain scheduler")
                && e.contains("never fired a rule")
                && e.contains("s.toml"),
            "default {default}: {e}"
        );
        assert!(json.contains("\"scheduler_idle\": true"), "{json}");
        let runs = read_metrics_json(&json).unwrap();
        assert_eq!(runs.len(), 1);
        assert!(runs[0].scheduler_idle);
        assert!(runs[0].metrics.is_some());
    }
}

#[test]
fn a_scheduler_that_fires_leaves_no_flag_and_no_warning() {
    let dir = tempfile::tempdir().unwrap();
    let (output, json) = run(dir.path(), None);
    let e = stderr(&output);
    assert!(!e.contains("warning"), "{e}");
    assert!(!json.contains("scheduler_idle"), "{json}");
    assert!(!read_metrics_json(&json).unwrap()[0].scheduler_idle);
}

#[test]
fn the_metrics_reader_accepts_the_flag_and_refuses_unknown_keys() {
    let entry = |extra: &str| {
        format!(
            "{{\"runs\": [{{\"trajectory\": \"line\", \"controller\": \"fuzzy-pid\", \
             \"metrics\": null{extra}}}]}}"
        )
    };
    assert!(read_metrics_json(&entry(", \"scheduler_idle\": true")).unwrap()[0].scheduler_idle);
    assert!(!read_metrics_json(&entry("")).unwrap()[0].scheduler_idle);
    let err = read_metrics_json(&entry(", \"scheduler_idel\": true"))
        .unwrap_err()
        .to_string();
    assert!(err.contains("scheduler_idel"), "{err}");
    let err = read_metrics_json("{\"runs\": [], \"extra\": 1}")
        .unwrap_err()
        .to_string();
    assert!(err.contains("extra"), "{err}");
    // an unknown metric inside "metrics" is refused too
    let bad_metric = entry("").replace("null", "{\"iea\": 1.0}");
    let err = read_metrics_json(&bad_metric).unwrap_err().to_string();
    assert!(err.contains("\"iea\""), "{err}");
}
