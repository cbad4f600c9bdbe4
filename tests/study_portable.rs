//! A study's tables do not depend on where it was run, and they say which runs had a gain
//! scheduler that never fired (docs/studies.md §2, §4):
//!
//! - file-valued grid values (a `controller` file, a `trajectory` waypoint file) appear in
//!   `runs.csv`, `summary.csv` and `ranking.csv` as the study file wrote them, so the same
//!   study written in two directories gives the same tables, and its shards merge;
//! - a study of another seed still refuses to merge;
//! - `warnings.csv` (`run, warning`) lists the runs whose scheduler never fired, the study
//!   says so on stderr naming the cells and runs, their `metrics.json` carries
//!   `"scheduler_idle": true`, the report mentions them, and a merge of shards writes the
//!   same `warnings.csv`.

use std::fs;
use std::path::{Path, PathBuf};

mod common;
use common::{fractrack, idle_fll, ok, stderr};

/// The study in `root`: circle and a waypoint file × PID and a fuzzy controller file whose
/// scheduler never fires (its `.fll` beside it, relative to the controller file), 2 replicates.
fn study(root: &Path, seed: u32) -> PathBuf {
    fs::create_dir_all(root.join("ctl")).unwrap();
    fs::create_dir_all(root.join("paths")).unwrap();
    fs::write(root.join("ctl/idle.fll"), idle_fll("1.0")).unwrap();
    fs::write(
        root.join("ctl/idle.toml"),
        "[controller]\nkind = \"fuzzy-fopidf\"\nfis = \"idle.fll\"\n",
    )
    .unwrap();
    fs::write(
        root.join("paths/wp.csv"),
        "t,x,y\n0,0,0\n1,0.4,0\n2,0.8,0.1\n",
    )
    .unwrap();
    let path = root.join("study.toml");
    fs::write(
        &path,
        format!(
            "[study]\nname = \"portable\"\nseed = {seed}\nreplicates = 2\ntimeseries = \"all\"\n\n\
             [grid]\ntrajectory = [\"circle\", \"paths/wp.csv\"]\n\
             controller = [\"pid\", \"ctl/idle.toml\"]\n\"simulation.duration\" = [0.2]\n"
        ),
    )
    .unwrap();
    path
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

const TABLES: [&str; 5] = [
    "runs.csv",
    "failures.csv",
    "warnings.csv",
    "summary.csv",
    "ranking.csv",
];

fn tables(dir: &Path) -> Vec<(String, String)> {
    TABLES
        .iter()
        .map(|t| {
            let text = fs::read_to_string(dir.join(t)).unwrap_or_else(|e| panic!("{t}: {e}"));
            (t.to_string(), text)
        })
        .collect()
}

#[test]
fn tables_are_the_same_in_any_directory_and_name_idle_schedulers() {
    let t = tempfile::tempdir().unwrap();
    let (a, b) = (t.path().join("machine-a/x"), t.path().join("b"));
    let (sa, sb) = (study(&a, 3), study(&b, 3));

    // the whole study in a: tables with the files as written, a warning for the idle runs
    let out_a = a.join("out");
    let o = ok(&["study", s(&sa), "--out", s(&out_a)]);
    let e = stderr(&o);
    assert!(
        e.contains("warning: in 4 runs the gain scheduler never fired a rule"),
        "{e}"
    );
    assert!(
        e.contains("cell 1 (trajectory = \"circle\", controller = \"ctl/idle.toml\"")
            && e.contains("2 of 2 runs (run 2, 3)")
            && e.contains("cell 3"),
        "{e}"
    );
    let html = fs::read_to_string(out_a.join("report.html")).unwrap();
    assert!(
        html.contains("4 runs had a gain scheduler that never fired a rule</b> (run 2, 3, 6, 7;"),
        "the report does not mention the idle schedulers"
    );
    let runs = fs::read_to_string(out_a.join("runs.csv")).unwrap();
    assert!(runs.contains(",paths/wp.csv,ctl/idle.toml,"), "{runs}");
    for (name, text) in tables(&out_a) {
        assert!(
            !text.contains(s(t.path())),
            "{name} holds an absolute path: {text}"
        );
    }
    assert_eq!(
        fs::read_to_string(out_a.join("warnings.csv")).unwrap(),
        "run,warning\n2,scheduler_idle\n3,scheduler_idle\n4,off_path\n5,off_path\n\
         6,scheduler_idle\n6,off_path\n7,scheduler_idle\n7,off_path\n"
    );
    let json = |k: u32| fs::read_to_string(out_a.join(format!("runs/{k}/metrics.json"))).unwrap();
    assert!(json(2).contains("\"scheduler_idle\": true"), "{}", json(2));
    assert!(!json(0).contains("scheduler_idle"), "{}", json(0));
    // study.toml makes the paths absolute, with the directory they start from
    let filled = fs::read_to_string(out_a.join("study.toml")).unwrap();
    assert!(filled.contains(s(&a.join("ctl/idle.toml"))), "{filled}");

    // the same study in b: the same tables, byte for byte
    let out_b = b.join("out");
    ok(&["study", s(&sb), "--out", s(&out_b), "--no-report"]);
    assert_eq!(tables(&out_a), tables(&out_b));

    // a shard run in a and one run in b merge into the whole study's tables
    let (s0, s1) = (a.join("s0"), b.join("s1"));
    ok(&["study", s(&sa), "--shard", "0/2", "--out", s(&s0)]);
    ok(&["study", s(&sb), "--shard", "1/2", "--out", s(&s1)]);
    let merged = t.path().join("merged");
    let o = ok(&[
        "study",
        "merge",
        s(&s0),
        s(&s1),
        "--out",
        s(&merged),
        "--no-report",
    ]);
    assert!(stderr(&o).contains("warning: in 4 runs"), "{}", stderr(&o));
    assert_eq!(tables(&merged), tables(&out_a));

    // another study (another seed) does not merge with it
    let c = t.path().join("c");
    let sc = study(&c, 4);
    let other = c.join("s1");
    ok(&["study", s(&sc), "--shard", "1/2", "--out", s(&other)]);
    let o = fractrack(&[
        "study",
        "merge",
        s(&s0),
        s(&other),
        "--out",
        s(&t.path().join("refused")),
    ]);
    assert!(!o.status.success());
    assert!(
        stderr(&o).contains("belongs to another study"),
        "{}",
        stderr(&o)
    );

    // --run K re-runs an idle run and says so
    let o = ok(&["study", s(&sa), "--run", "6", "--out", s(&a.join("run6"))]);
    assert!(
        stderr(&o).contains("the gain scheduler of run 6 never fired a rule"),
        "{}",
        stderr(&o)
    );
    let j = fs::read_to_string(a.join("run6/metrics.json")).unwrap();
    assert!(j.contains("\"scheduler_idle\": true"), "{j}");
}
