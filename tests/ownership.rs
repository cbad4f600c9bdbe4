//! Which files a command may replace or remove (issue 13 §1): only those fractrack wrote, as
//! recorded in each output directory's manifest; anything else is refused, naming the file,
//! before any work, unless `--force`. A command killed outright leaves temporaries behind,
//! which the next command into the directory removes — those it can prove are its own.

use std::path::Path;
use std::process::{Output, Stdio};

use common::{CLOSED, bin, names, no_panic, run_cmd, stderr, wait_for, write};
use fractrack_results::manifest::MANIFEST_FILE;

mod common;

/// An open-loop run without a reference: it writes no metrics.json, and removes an earlier
/// run's (which would describe another run).
const OPEN: &str = r#"
[controller]
kind = "open-loop"
torques = [0.1, 0.08]

[simulation]
duration = 0.2
"#;

fn run(scenario: &Path, out: &Path, extra: &[&str]) -> Output {
    let o = run_cmd(scenario, out, extra).output().unwrap();
    no_panic(&o);
    o
}

#[test]
fn a_file_fractrack_did_not_write_is_refused_before_any_work_unless_forced() {
    let dir = tempfile::tempdir().unwrap();
    let s = write(dir.path(), "s.toml", CLOSED);
    let out = dir.path().join("out");
    std::fs::create_dir(&out).unwrap();
    write(&out, "metrics.json", "the user's notes");
    let o = run(&s, &out, &[]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let e = stderr(&o);
    assert!(
        e.contains("metrics.json")
            && e.contains("fractrack did not write it")
            && e.contains("--force"),
        "{e}"
    );
    assert_eq!(
        std::fs::read_to_string(out.join("metrics.json")).unwrap(),
        "the user's notes"
    );
    // nothing else was written (the refusal comes before the run)
    assert!(!out.join("timeseries.csv").exists(), "{:?}", names(&out));
    assert!(!out.join("scenario.toml").exists(), "{:?}", names(&out));

    let o = run(&s, &out, &["--force"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        std::fs::read_to_string(out.join("metrics.json"))
            .unwrap()
            .contains("\"runs\"")
    );
    // from now on the files are fractrack's: a second run replaces them without --force
    let o = run(&s, &out, &[]);
    assert!(o.status.success(), "{}", stderr(&o));
    let manifest = std::fs::read_to_string(out.join(MANIFEST_FILE)).unwrap();
    for f in ["metrics.json", "scenario.toml", "timeseries.csv"] {
        assert!(manifest.contains(&format!("file {f}\n")), "{manifest}");
    }
}

#[test]
fn an_open_loop_run_removes_only_its_own_earlier_metrics() {
    let dir = tempfile::tempdir().unwrap();
    let closed = write(dir.path(), "closed.toml", CLOSED);
    let open = write(dir.path(), "open.toml", OPEN);

    // a metrics.json the user put there stays, and the run is refused
    let mine = dir.path().join("mine");
    std::fs::create_dir(&mine).unwrap();
    write(&mine, "metrics.json", "keep");
    let o = run(&open, &mine, &[]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("metrics.json"), "{}", stderr(&o));
    assert_eq!(
        std::fs::read_to_string(mine.join("metrics.json")).unwrap(),
        "keep"
    );
    assert!(!mine.join("timeseries.csv").exists());

    // an earlier fractrack run's metrics.json goes (it does not describe the new run)
    let ours = dir.path().join("ours");
    assert!(run(&closed, &ours, &[]).status.success());
    assert!(ours.join("metrics.json").exists());
    let o = run(&open, &ours, &[]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(!ours.join("metrics.json").exists(), "{:?}", names(&ours));
    let manifest = std::fs::read_to_string(ours.join(MANIFEST_FILE)).unwrap();
    assert!(!manifest.contains("file metrics.json"), "{manifest}");
}

#[test]
fn paper_refuses_a_report_it_did_not_write_before_running_anything() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("paper");
    std::fs::create_dir(&out).unwrap();
    write(&out, "report.html", "<p>my own report</p>");
    let o = bin()
        .args(["paper", "--out", out.to_str().unwrap()])
        .stdout(Stdio::null())
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("report.html"), "{}", stderr(&o));
    assert_eq!(
        std::fs::read_to_string(out.join("report.html")).unwrap(),
        "<p>my own report</p>"
    );
    assert_eq!(names(&out), ["report.html"]);
}

/// SIGKILL runs no handler: the temporary being written stays. The next command into the
/// directory removes it (the manifest recorded it, for a process that no longer runs), and
/// leaves alone a look-alike file that no manifest names.
#[cfg(target_os = "linux")]
#[test]
fn a_killed_runs_temporaries_are_removed_by_the_next_run() {
    let dir = tempfile::tempdir().unwrap();
    let long = write(
        dir.path(),
        "long.toml",
        &CLOSED.replace("duration = 0.2", "duration = 600"),
    );
    let short = write(dir.path(), "short.toml", CLOSED);
    let out = dir.path().join("out");
    std::fs::create_dir(&out).unwrap();
    let look_alike = write(&out, ".timeseries.csv.abcdef.tmp", "not fractrack's");
    let mut child = run_cmd(&long, &out, &[])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let temporary =
        |n: &str| n.starts_with(".timeseries.csv.") && n != ".timeseries.csv.abcdef.tmp";
    let temporaries =
        |out: &Path| -> Vec<String> { names(out).into_iter().filter(|n| temporary(n)).collect() };
    wait_for(&out, temporary);
    std::thread::sleep(std::time::Duration::from_millis(100));
    child.kill().unwrap(); // SIGKILL
    child.wait().unwrap();
    let left = temporaries(&out);
    assert!(!left.is_empty(), "{:?}", names(&out));

    let o = run(&short, &out, &[]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(temporaries(&out).is_empty(), "{:?}", names(&out));
    assert_eq!(
        std::fs::read_to_string(&look_alike).unwrap(),
        "not fractrack's"
    );
    let manifest = std::fs::read_to_string(out.join(MANIFEST_FILE)).unwrap();
    assert!(!manifest.contains("tmp "), "{manifest}");
}
