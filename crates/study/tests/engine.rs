//! The executor and the study directory with a made-up run function (no simulation): thread
//! count, shards and merge, resume, and the refusals, all byte for byte.

use std::fs;
use std::path::{Path, PathBuf};

use fractrack_results::study::Status;
use fractrack_study::execute::StudyTermination;
use fractrack_study::execute::execute;
use fractrack_study::output::{self, Writer};
use fractrack_study::plan::{Plan, RunSpec};
use fractrack_study::record::RunRecord;
use fractrack_study::shard::Shard;
use fractrack_study::study_file::StudyFile;

fn plan_with_seed(seed: u64) -> Plan {
    let text = format!(
        "[study]\nseed = {seed}\nreplicates = 7\nbase = \"base.toml\"\n\
         [grid]\ntrajectory = [\"line\", \"circle\"]\ncontroller = [\"pid\", \"fopid\", \"fuzzy-pid\"]\n\
         [random]\n\"disturbances.mismatch.mass\" = {{ dist = \"uniform\", low = 0.9, high = 1.1 }}\n"
    );
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/engine.toml");
    Plan::new(StudyFile::parse(&text, &path).unwrap()).unwrap()
}

fn plan() -> Plan {
    plan_with_seed(11)
}

/// A pure function of the run: failed every 9th, diverged every 10th, "never" rise time, an
/// idle scheduler every 6th.
fn fake(spec: &RunSpec) -> RunRecord {
    let mass = spec.draws[0].as_float().unwrap();
    let x = mass * (1.0 + spec.cell as f64 * 0.1) + (spec.seed % 1000) as f64 * 1e-6;
    let (status, message) = match spec.run {
        r if r % 9 == 4 => (
            Status::Failed,
            format!("run {r}: robot.mass = -1: made up, \"quoted\"\nnewline"),
        ),
        r if r % 10 == 7 => (Status::Diverged, "diverged at t = 1 s".to_owned()),
        _ => (Status::Ok, String::new()),
    };
    let metrics = if status == Status::Failed {
        vec![None; 3]
    } else {
        vec![
            Some(x),
            Some(x * x / 3.0),
            (!spec.run.is_multiple_of(4)).then_some(x * 7.0),
        ]
    };
    RunRecord {
        run: spec.run,
        status,
        metrics,
        message,
        // a warning (warnings.csv) every 6th run, failed runs aside
        scheduler_idle: spec.run % 6 == 1 && status != Status::Failed,
        gain_warnings: Vec::new(),
    }
}

fn run_dir(plan: &Plan, dir: &Path, shard: Option<Shard>, resume: bool, threads: usize) {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| {
        let mut w = Writer::open(plan, dir, shard, resume).unwrap();
        execute(plan, &mut w, |s| Ok(Some(fake(s))), |_| {}).unwrap();
    });
    if shard.is_none() {
        output::finalize(plan, dir).unwrap();
    }
}

fn files(dir: &Path) -> Vec<(String, String)> {
    let mut out: Vec<(String, String)> = fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .map(|p| {
            (
                p.file_name().unwrap().to_string_lossy().into_owned(),
                fs::read_to_string(&p).unwrap(),
            )
        })
        .collect();
    out.sort();
    out
}

fn tmp() -> tempfile::TempDir {
    tempfile::tempdir().unwrap()
}

#[test]
fn thread_count_shards_and_merge_give_the_same_bytes() {
    let p = plan();
    let t = tmp();
    let whole = t.path().join("whole");
    run_dir(&p, &whole, None, false, 1);
    let want = files(&whole);
    let names: Vec<&str> = want.iter().map(|(n, _)| n.as_str()).collect();
    assert_eq!(
        names,
        [
            "failures.csv",
            "ranking.csv",
            "runs.csv",
            "study.toml",
            "summary.csv",
            "warnings.csv"
        ]
    );
    assert_eq!(want[2].1.lines().count(), 1 + 42);
    // runs 1, 7, 19, 25, 37 (13 and 31 failed): the warnings merges and resumes must keep
    assert_eq!(
        want[5].1,
        "run,warning\n1,scheduler_idle\n7,scheduler_idle\n19,scheduler_idle\n\
         25,scheduler_idle\n37,scheduler_idle\n"
    );
    assert!(
        want[0]
            .1
            .contains("\"run 4: robot.mass = -1: made up, \"\"quoted\"\"\nnewline\"")
    );

    let three = t.path().join("three");
    run_dir(&p, &three, None, false, 3);
    assert_eq!(files(&three), want, "1 thread vs 3");

    // three ways, and mixed N
    for cut in [&["0/3", "1/3", "2/3"][..], &["0/2", "1/4", "3/4"][..]] {
        let mut dirs = Vec::new();
        for s in cut {
            let d = t.path().join(format!("shard-{}", s.replace('/', "-")));
            run_dir(&p, &d, Some(Shard::parse(s).unwrap()), false, 2);
            dirs.push(d);
        }
        let merged = t
            .path()
            .join(format!("merged-{}", cut.len() + cut[0].len()));
        output::merge(&p, &dirs, &merged).unwrap();
        assert_eq!(files(&merged), want, "merge of {cut:?}");
    }
}

#[test]
fn resume_after_an_interruption_gives_the_same_files() {
    let p = plan();
    let t = tmp();
    let whole = t.path().join("whole");
    run_dir(&p, &whole, None, false, 2);
    let want = files(&whole);
    // cut runs.csv in the middle of a row (as a kill would), keep all of failures.csv
    let runs = fs::read_to_string(whole.join("runs.csv")).unwrap();
    for cut in [runs.len() / 3, runs.len() / 2 + 7, 20, runs.len() - 1] {
        let d = t.path().join(format!("cut-{cut}"));
        fs::create_dir_all(&d).unwrap();
        for (name, text) in &want {
            if name != "summary.csv" && name != "ranking.csv" {
                fs::write(d.join(name), text).unwrap();
            }
        }
        fs::write(d.join("runs.csv"), &runs[..cut]).unwrap();
        run_dir(&p, &d, None, true, 2);
        assert_eq!(files(&d), want, "cut at byte {cut}");
    }
    // resuming a complete study runs nothing and changes nothing
    run_dir(&p, &whole, None, true, 2);
    assert_eq!(files(&whole), want);
    // --resume on a directory without a study starts one
    let fresh = t.path().join("fresh");
    run_dir(&p, &fresh, None, true, 2);
    assert_eq!(files(&fresh), want);
}

#[test]
fn refusals_name_the_shards() {
    let p = plan();
    let t = tmp();
    let d = |n: &str| t.path().join(n);
    run_dir(&p, &d("a"), Some(Shard::parse("0/2").unwrap()), false, 1);
    run_dir(&p, &d("b"), Some(Shard::parse("1/2").unwrap()), false, 1);
    run_dir(&p, &d("c"), Some(Shard::parse("1/4").unwrap()), false, 1);
    run_dir(
        &plan_with_seed(12),
        &d("other"),
        Some(Shard::parse("1/2").unwrap()),
        false,
        1,
    );
    let merge = |dirs: &[&str]| {
        let dirs: Vec<PathBuf> = dirs.iter().map(|n| d(n)).collect();
        output::merge(&p, &dirs, &d("out"))
            .err()
            .unwrap()
            .to_string()
    };
    let e = merge(&["a", "other"]);
    assert!(e.contains("other belongs to another study"), "{e}");
    let e = merge(&["a"]);
    assert!(
        e.contains("shards missing: 1/") && e.contains("run 1 is in none of"),
        "{e}"
    );
    let e = merge(&["a", "b", "c"]);
    assert!(
        e.contains("shards overlap: run 1 is in both") && e.contains("(shard 1/4)"),
        "{e}"
    );
    // a shard cut short
    let runs = fs::read_to_string(d("b").join("runs.csv")).unwrap();
    let short: String = runs.lines().take(5).map(|l| format!("{l}\n")).collect();
    fs::write(d("b").join("runs.csv"), short).unwrap();
    let e = merge(&["a", "b"]);
    assert!(e.contains("runs.csv lacks run 9 of its shard 1/2"), "{e}");
    // resuming a directory of another study
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    let e = pool.install(|| {
        Writer::open(
            &plan_with_seed(12),
            &d("a"),
            Some(Shard::parse("0/2").unwrap()),
            true,
        )
        .err()
        .unwrap()
        .to_string()
    });
    assert!(e.contains("holds another study"), "{e}");
    let e = Writer::open(&p, &d("a"), Some(Shard::parse("1/2").unwrap()), true)
        .err()
        .unwrap()
        .to_string();
    assert!(e.contains("was written for shard 0/2, not 1/2"), "{e}");
}

#[test]
fn a_panicking_run_is_a_failed_run() {
    let p = plan();
    let t = tmp();
    let mut w = Writer::open(&p, t.path(), None, false).unwrap();
    let (counts, termination) = execute(
        &p,
        &mut w,
        |s: &RunSpec| {
            if s.run == 5 {
                panic!("boom {}", s.run)
            } else {
                Ok(Some(fake(s)))
            }
        },
        |_| {},
    )
    .unwrap();
    assert_eq!(termination, StudyTermination::Finished);
    assert_eq!(counts.ok + counts.diverged + counts.failed, 42);
    let failures = fs::read_to_string(t.path().join("failures.csv")).unwrap();
    assert!(
        failures.contains("5,failed,the run panicked: boom 5"),
        "{failures}"
    );
    output::finalize(&p, t.path()).unwrap();
}

#[test]
fn an_interrupted_run_stops_the_study_at_a_prefix_that_resume_completes() {
    let p = plan();
    let whole = tmp();
    run_dir(&p, whole.path(), None, false, 2);
    let t = tmp();
    for threads in [1, 2] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        let (counts, termination) = pool.install(|| {
            let mut w = Writer::open(&p, t.path(), None, false).unwrap();
            execute(
                &p,
                &mut w,
                |s: &RunSpec| Ok((s.run != 17).then(|| fake(s))),
                |_| {},
            )
            .unwrap()
        });
        assert_eq!(termination, StudyTermination::Interrupted);
        // runs 0 … 16 are recorded, nothing of 17 or after
        assert_eq!(
            counts.ok + counts.diverged + counts.failed,
            17,
            "{threads} threads"
        );
        let runs = fs::read_to_string(t.path().join("runs.csv")).unwrap();
        assert_eq!(runs.lines().count(), 1 + 17, "{threads} threads");
    }
    run_dir(&p, t.path(), None, true, 2);
    for f in ["runs.csv", "failures.csv", "summary.csv", "ranking.csv"] {
        assert_eq!(
            fs::read(whole.path().join(f)).unwrap(),
            fs::read(t.path().join(f)).unwrap(),
            "{f}"
        );
    }
}
