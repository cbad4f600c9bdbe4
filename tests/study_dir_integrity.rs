//! A study directory equals an uninterrupted run's, or says why not (hardening, third round):
//! one writer per directory, an interruption at any instant that `--resume` makes good, a
//! full disk that stops the study instead of failing runs, a refused merge that changes
//! nothing, files written in place never reached through a planted link, and merged Parquet
//! shards whose representative runs are Parquet as the whole study's are.

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

use common::{bin, no_panic, stderr, write};

mod common;

const BASE: &str = "[trajectory]\nkind = \"circle\"\n[controller]\nkind = \"pid\"\n\
                    [simulation]\nduration = 0.3\n";

/// 40 runs, every one writing its directory (`timeseries = "all"`).
const STUDY: &str = "[study]\nname = \"k\"\nseed = 3\nreplicates = 10\ntimeseries = \"all\"\n\
                     base = \"base.toml\"\n[grid]\ncontroller = [\"pid\", \"fopid\"]\n\
                     simulation.duration = [0.5, 2.0]\n";

fn setup(study: &str) -> tempfile::TempDir {
    let t = tempfile::tempdir().unwrap();
    write(t.path(), "base.toml", BASE);
    write(t.path(), "study.toml", study);
    t
}

fn study_cmd(dir: &Path, out: &str, extra: &[&str]) -> Command {
    let mut c = bin();
    c.current_dir(dir)
        .args([
            "study",
            "study.toml",
            "--out",
            out,
            "--no-report",
            "--threads",
            "1",
        ])
        .args(extra);
    c
}

fn study(dir: &Path, out: &str, extra: &[&str]) -> Output {
    let o = study_cmd(dir, out, extra).output().unwrap();
    no_panic(&o);
    o
}

#[track_caller]
fn ok(o: &Output) {
    assert!(o.status.success(), "{}", stderr(o));
}

/// Every file below `dir` that is not hidden (fractrack's bookkeeping: the manifest, the lock
/// file), by relative path, with its bytes.
fn visible_files(dir: &Path) -> Vec<(PathBuf, Vec<u8>)> {
    fn walk(root: &Path, dir: &Path, out: &mut Vec<(PathBuf, Vec<u8>)>) {
        for e in std::fs::read_dir(dir).unwrap() {
            let e = e.unwrap();
            let p = e.path();
            if e.file_name().to_string_lossy().starts_with('.') {
                continue;
            }
            if e.file_type().unwrap().is_dir() {
                walk(root, &p, out);
            } else {
                let rel = p.strip_prefix(root).unwrap().to_path_buf();
                out.push((rel, std::fs::read(&p).unwrap()));
            }
        }
    }
    let mut v = Vec::new();
    walk(dir, dir, &mut v);
    v.sort();
    v
}

/// The hidden files below `dir` other than the manifests and the lock file: temporaries left
/// behind.
fn litter(dir: &Path) -> Vec<PathBuf> {
    fn walk(dir: &Path, out: &mut Vec<PathBuf>) {
        for e in std::fs::read_dir(dir).unwrap() {
            let e = e.unwrap();
            let name = e.file_name().to_string_lossy().into_owned();
            if e.file_type().unwrap().is_dir() {
                walk(&e.path(), out);
            } else if name.starts_with('.')
                && name != fractrack_results::manifest::MANIFEST_FILE
                && name != fractrack_results::lock::LOCK_FILE
            {
                out.push(e.path());
            }
        }
    }
    let mut v = Vec::new();
    walk(dir, &mut v);
    v
}

#[track_caller]
fn same_files(a: &Path, b: &Path) {
    let (fa, fb) = (visible_files(a), visible_files(b));
    let names = |f: &[(PathBuf, Vec<u8>)]| f.iter().map(|(p, _)| p.clone()).collect::<Vec<_>>();
    assert_eq!(names(&fa), names(&fb), "{} vs {}", a.display(), b.display());
    for ((p, x), (_, y)) in fa.iter().zip(&fb) {
        assert!(x == y, "{} differs", p.display());
    }
}

fn signal(pid: u32, sig: &str) {
    let _ = Command::new("kill").args([sig, &pid.to_string()]).status();
}

#[test]
fn a_second_writer_is_refused_naming_the_holder_and_the_lock_goes_with_the_first() {
    let t = setup(STUDY);
    let d = t.path();
    let mut first = study_cmd(d, "out", &[])
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // once the first holds the directory (it writes runs.csv's header right after the lock)
    let start = Instant::now();
    while !d.join("out").join("runs.csv").exists() && start.elapsed() < Duration::from_secs(60) {
        std::thread::sleep(Duration::from_millis(5));
    }
    let pid = first.id();
    let second = study(d, "out", &[]);
    let resumed = study(d, "out", &["--resume"]);
    // (where the first ended before the others started, they ran on their own, as a lock
    // must allow; while it runs, they are refused)
    let still_running = first.try_wait().unwrap().is_none();
    let done = first.wait_with_output().unwrap();
    ok(&done);
    for o in [&second, &resumed] {
        if still_running || !o.status.success() {
            assert!(!o.status.success(), "a second writer ran beside the first");
            let e = stderr(o);
            assert!(
                e.contains("is in use by another fractrack process")
                    && e.contains(&format!("(pid {pid})")),
                "{e}"
            );
        }
    }
    // the first was not disturbed, and the lock went with it
    let runs = std::fs::read_to_string(d.join("out").join("runs.csv")).unwrap();
    assert_eq!(runs.lines().count(), 41);
    ok(&study(d, "out", &["--resume"]));
}

#[test]
fn a_directory_held_by_a_live_process_is_refused_before_anything_is_written() {
    // a process of the test holds the lock, as a running study would
    let t = setup(STUDY);
    let d = t.path();
    std::fs::create_dir(d.join("held")).unwrap();
    let lock = fractrack_results::lock::DirLock::acquire(&d.join("held")).unwrap();
    // a study, and every other command that writes into a directory: run, study --run K, tune
    write(d, "a.toml", BASE);
    write(
        d,
        "tune.toml",
        "[tune]\ncontrollers = [\"pid\"]\nbudget = 8\nseed = 3\ntraining = [\"a.toml\"]\n\
         held_out = [\"a.toml\"]\n",
    );
    for args in [
        &["study", "study.toml", "--out", "held", "--no-report"][..],
        &["run", "a.toml", "--out", "held", "--no-figures"][..],
        &[
            "study",
            "study.toml",
            "--run",
            "0",
            "--out",
            "held",
            "--no-figures",
        ][..],
        &["tune", "tune.toml", "--out", "held"][..],
    ] {
        let o = bin().current_dir(d).args(args).output().unwrap();
        no_panic(&o);
        assert!(!o.status.success(), "{args:?} wrote into a held directory");
        let e = stderr(&o);
        assert!(
            e.contains("is in use by another fractrack process")
                && e.contains(&format!("(pid {})", std::process::id())),
            "{args:?}: {e}"
        );
    }
    let mut left: Vec<_> = common::names(&d.join("held"));
    left.retain(|n| n != fractrack_results::manifest::MANIFEST_FILE);
    assert_eq!(
        left,
        [fractrack_results::lock::LOCK_FILE],
        "nothing written"
    );
    drop(lock);
    ok(&study(d, "held", &[]));
}

#[test]
fn an_interruption_at_any_instant_resumes_to_the_bytes_of_an_uninterrupted_run() {
    let t = setup(STUDY);
    let d = t.path();
    let start = Instant::now();
    ok(&study(d, "whole", &[]));
    // kill points spread over the uninterrupted run's own duration (where they land does not
    // matter: every one must resume to the same bytes)
    let whole = start.elapsed().max(Duration::from_millis(200));
    const POINTS: u32 = 14;
    let mut interrupted = 0;
    for i in 0..POINTS {
        let out = format!("cut-{i}");
        let mut child = study_cmd(d, &out, &[])
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .unwrap();
        std::thread::sleep(whole * i / POINTS);
        if i % 2 == 0 {
            signal(child.id(), "-INT");
        } else {
            let _ = child.kill(); // SIGKILL: no handler runs
        }
        let status = child.wait().unwrap();
        if !status.success() {
            interrupted += 1;
        }
        if !d.join(&out).exists() {
            continue; // stopped before it made its directory
        }
        let resumed = study(d, &out, &["--resume"]);
        ok(&resumed);
        same_files(&d.join("whole"), &d.join(&out));
        assert_eq!(litter(&d.join(&out)), Vec::<PathBuf>::new(), "{out}");
    }
    assert!(interrupted > 0, "no kill point interrupted the study");
}

#[test]
fn a_full_disk_stops_the_study_naming_the_file_and_resume_completes_it() {
    // the file-size limit of the process stands in for a full disk: a write beyond it fails
    // (EFBIG, with SIGXFSZ ignored) as one on a full file system does (ENOSPC)
    let study_text = "[study]\nname = \"f\"\nseed = 1\nreplicates = 2\ntimeseries = \"all\"\n\
                      base = \"base.toml\"\n[grid]\nsimulation.duration = [0.02, 1.0]\n";
    let t = setup(study_text);
    let d = t.path();
    ok(&study(d, "whole", &[]));
    // 64 blocks of 512 bytes: the short runs' time series fit, the long ones' do not
    let o = Command::new("sh")
        .current_dir(d)
        .arg("-c")
        .arg("ulimit -f 64 && trap '' XFSZ && exec \"$0\" \"$@\"")
        .arg(env!("CARGO_BIN_EXE_fractrack"))
        .args([
            "study",
            "study.toml",
            "--out",
            "full",
            "--no-report",
            "--threads",
            "1",
        ])
        .output()
        .unwrap();
    no_panic(&o);
    assert!(!o.status.success(), "the study went on: {}", stderr(&o));
    let e = stderr(&o);
    assert!(
        e.contains("run 2") && e.contains("cannot write") && e.contains("timeseries.csv"),
        "{e}"
    );
    assert!(!e.contains("cannot read"), "{e}");
    assert!(e.contains("--resume"), "{e}");
    // the runs before it are recorded, none of them failed, the run it stopped is not
    let runs = std::fs::read_to_string(d.join("full").join("runs.csv")).unwrap();
    assert_eq!(runs.lines().count(), 1 + 2, "{runs}");
    assert!(!runs.contains("failed"), "{runs}");
    // space freed: the resume re-runs what was not written, to the whole study's bytes
    ok(&study(d, "full", &["--resume"]));
    same_files(&d.join("whole"), &d.join("full"));
    assert_eq!(litter(&d.join("full")), Vec::<PathBuf>::new());
}

fn shards(d: &Path, n: u32, extra: &[&str]) -> Vec<String> {
    (0..n)
        .map(|k| {
            let out = format!("s{k}");
            let shard = format!("{k}/{n}");
            let mut args = vec!["--shard", shard.as_str()];
            args.extend_from_slice(extra);
            ok(&study(d, &out, &args));
            out
        })
        .collect()
}

fn merge(d: &Path, shards: &[String], out: &str, extra: &[&str]) -> Output {
    let o = bin()
        .current_dir(d)
        .args(["study", "merge"])
        .args(shards)
        .args(["--out", out, "--no-report"])
        .args(extra)
        .output()
        .unwrap();
    no_panic(&o);
    o
}

const SMALL: &str = "[study]\nname = \"m\"\nseed = 2\nreplicates = 3\n\
                     base = \"base.toml\"\n[grid]\ncontroller = [\"pid\", \"fopid\"]\n";

#[test]
fn a_refused_merge_changes_nothing() {
    let t = setup(SMALL);
    let d = t.path();
    let s = shards(d, 2, &[]);
    // another study, finished, in the directory the merge is pointed at
    write(
        d,
        "other.toml",
        &SMALL
            .replace("seed = 2", "seed = 9")
            .replace("\"m\"", "\"o\""),
    );
    let o = bin()
        .current_dir(d)
        .args(["study", "other.toml", "--out", "finished", "--no-report"])
        .output()
        .unwrap();
    ok(&o);
    let before = visible_files(&d.join("finished"));
    // a shard that lost its last row: found only while the rows are merged
    let runs = d.join("s1").join("runs.csv");
    let text = std::fs::read_to_string(&runs).unwrap();
    let cut: String = text
        .lines()
        .take(text.lines().count() - 1)
        .map(|l| format!("{l}\n"))
        .collect();
    std::fs::write(&runs, cut).unwrap();
    let o = merge(d, &s, "finished", &[]);
    assert!(!o.status.success());
    assert!(stderr(&o).contains("lacks run"), "{}", stderr(&o));
    assert!(
        visible_files(&d.join("finished")) == before,
        "the finished directory changed"
    );
    assert_eq!(litter(&d.join("finished")), Vec::<PathBuf>::new());
    // its own --resume still takes it
    let o = bin()
        .current_dir(d)
        .args([
            "study",
            "other.toml",
            "--out",
            "finished",
            "--no-report",
            "--resume",
        ])
        .output()
        .unwrap();
    ok(&o);
    // a fresh --out is not even made
    let o = merge(d, &s, "fresh", &[]);
    assert!(!o.status.success());
    assert!(
        !d.join("fresh").exists(),
        "{:?}",
        common::names(&d.join("fresh"))
    );
    // a shard twice, a shard of another study: refused the same way
    let o = merge(d, &[s[0].clone(), s[0].clone()], "fresh", &[]);
    assert!(!o.status.success());
    assert!(!d.join("fresh").exists());
}

#[test]
fn merged_parquet_shards_write_the_representative_runs_in_parquet() {
    let study_text = SMALL.replace("base = ", "timeseries = \"representative\"\nbase = ");
    let t = setup(&study_text);
    let d = t.path();
    ok(&study(d, "whole", &["--format", "parquet"]));
    let s = shards(d, 2, &["--format", "parquet"]);
    ok(&merge(d, &s, "merged", &[]));
    same_files(&d.join("whole"), &d.join("merged"));
    let reps: Vec<_> = std::fs::read_dir(d.join("merged").join("runs"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    assert!(!reps.is_empty());
    for r in reps {
        assert!(r.join("timeseries.parquet").is_file(), "{}", r.display());
        assert!(!r.join("timeseries.csv").exists(), "{}", r.display());
    }
}

#[cfg(unix)]
#[test]
fn resume_never_writes_through_a_planted_link() {
    let t = setup(SMALL);
    let d = t.path();
    ok(&study(d, "out", &[]));
    for file in ["runs.csv", "failures.csv", "warnings.csv"] {
        let p = d.join("out").join(file);
        let saved = std::fs::read(&p).unwrap();
        // another directory's copy of the same table: a resume reading it finds its rows
        let victim = d.join("victim.csv");
        std::fs::write(&victim, &saved).unwrap();
        std::fs::remove_file(&p).unwrap();
        std::os::unix::fs::symlink(&victim, &p).unwrap();
        let o = study(d, "out", &["--resume"]);
        assert!(!o.status.success(), "{file}: resumed through the link");
        let e = stderr(&o);
        assert!(e.contains(file), "{file}: {e}");
        assert!(
            std::fs::read(&victim).unwrap() == saved,
            "{file}: written through"
        );
        std::fs::remove_file(&p).unwrap();
        std::fs::write(&p, saved).unwrap();
        ok(&study(d, "out", &["--resume"]));
    }
    // a link is not even read through (its target's bytes never reach a message), whatever
    // the target holds
    let victim = write(d, "victim.csv", "VICTIM-contents\n");
    for file in ["runs.csv", "failures.csv", "warnings.csv"] {
        let p = d.join("out").join(file);
        let saved = std::fs::read(&p).unwrap();
        std::fs::remove_file(&p).unwrap();
        std::os::unix::fs::symlink(&victim, &p).unwrap();
        let o = study(d, "out", &["--resume"]);
        let e = stderr(&o);
        assert!(!o.status.success(), "{file}: resumed through the link: {e}");
        assert!(
            e.contains("symbolic link") && e.contains(file),
            "{file}: {e}"
        );
        assert!(!e.contains("VICTIM"), "{file}: {e}");
        assert_eq!(
            std::fs::read_to_string(&victim).unwrap(),
            "VICTIM-contents\n"
        );
        std::fs::remove_file(&p).unwrap();
        std::fs::write(&p, saved).unwrap();
    }
    // a table that is not the study's own is refused, not silently started over
    let runs = d.join("out").join("runs.csv");
    let saved = std::fs::read(&runs).unwrap();
    std::fs::write(&runs, "GARBAGE\n").unwrap();
    let o = study(d, "out", &["--resume"]);
    assert!(!o.status.success(), "started over on a garbage runs.csv");
    assert!(
        stderr(&o).contains("is not this study's header"),
        "{}",
        stderr(&o)
    );
    std::fs::write(&runs, saved).unwrap();
    ok(&study(d, "out", &["--resume"]));
    // files the manifest does not list are not fractrack's to append to or cut
    std::fs::remove_file(
        d.join("out")
            .join(fractrack_results::manifest::MANIFEST_FILE),
    )
    .unwrap();
    let o = study(d, "out", &["--resume"]);
    assert!(!o.status.success(), "resumed into files it did not write");
    assert!(stderr(&o).contains("did not write it"), "{}", stderr(&o));
}

#[test]
fn ctrl_c_stops_a_study_cleanly_saying_what_is_recorded_and_how_to_go_on() {
    let t = setup(STUDY);
    let d = t.path();
    let child = study_cmd(d, "out", &[])
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // once a few runs are recorded
    let runs = d.join("out").join("runs.csv");
    let start = Instant::now();
    while std::fs::read_to_string(&runs).map_or(0, |t| t.lines().count()) < 4
        && start.elapsed() < Duration::from_secs(60)
    {
        std::thread::sleep(Duration::from_millis(5));
    }
    signal(child.id(), "-INT");
    let o = child.wait_with_output().unwrap();
    no_panic(&o);
    let e = stderr(&o);
    if o.status.success() {
        return; // it ended before the signal came (a fast machine)
    }
    assert_eq!(o.status.code(), Some(130), "{e}");
    let recorded = std::fs::read_to_string(&runs).unwrap().lines().count() - 1;
    assert!(
        e.contains(&format!(
            "interrupted: {recorded} of the 40 runs are recorded in out"
        )),
        "{e}"
    );
    assert!(
        e.contains(&format!(
            "`fractrack study study.toml --out out --resume` runs the other {}",
            40 - recorded
        )),
        "{e}"
    );
    assert_eq!(litter(&d.join("out")), Vec::<PathBuf>::new());
    ok(&study(d, "out", &["--resume"]));
}
