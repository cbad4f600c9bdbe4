//! Hardening, bounds and refusals: every size a user sets is bounded (grid cells counted
//! before any is built, replicates, tune population and budget, threads, encoder
//! resolution), keys that mean the same thing, draws that cannot be finite and bounds of no
//! tuned parameter are refused before anything runs, each naming the key, the value and the
//! bound.

use std::fs;
use std::path::{Path, PathBuf};
use std::process::Output;

mod common;
use common::{bin, fractrack, no_panic, ok, stderr, write};

const BASE: &str = r#"
[trajectory]
kind = "circle"

[controller]
kind = "pid"

[simulation]
duration = 0.1
"#;

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// A study over `base.toml` with `study` and `rest` (its `[grid]`, `[random]`) after the
/// `base` key.
fn study(dir: &Path, study: &str, rest: &str) -> PathBuf {
    write(dir, "base.toml", BASE);
    write(
        dir,
        "study.toml",
        &format!("[study]\nbase = \"base.toml\"\n{study}\n{rest}"),
    )
}

/// `fractrack study FILE --out DIR`, which must fail with exit status 1, not panic, and
/// write no directory; its stderr.
#[track_caller]
fn refused(file: &Path, out: &Path) -> String {
    let o = fractrack(&["study", s(file), "--out", s(out)]);
    refusal(&o, out)
}

#[track_caller]
fn refusal(o: &Output, out: &Path) -> String {
    no_panic(o);
    let e = stderr(o);
    assert_eq!(o.status.code(), Some(1), "{e}");
    assert!(!out.exists(), "{e}");
    e
}

/// `[grid]` of `axes` scenario keys of `len` values each.
fn grid(axes: usize, len: usize) -> String {
    let mut text = String::from("[grid]\n");
    for a in 0..axes {
        let values: Vec<String> = (0..len).map(|i| format!("{}.5", i + 1)).collect();
        text += &format!("\"k{a}.x\" = [{}]\n", values.join(", "));
    }
    text
}

#[test]
fn a_grid_of_1e18_cells_is_refused_from_its_lengths_naming_each_axis() {
    let dir = tempfile::tempdir().unwrap();
    let file = study(dir.path(), "", &grid(6, 1000));
    let e = refused(&file, &dir.path().join("out"));
    assert!(
        e.contains(
            "study.toml: [grid] has 1000000000000000000 cells (k0.x (1000 values) × k1.x (1000 \
             values) × k2.x (1000 values) × k3.x (1000 values) × k4.x (1000 values) × k5.x \
             (1000 values)), more than the 100000 a study may have"
        ),
        "{e}"
    );
}

#[test]
fn a_grid_beyond_64_bits_blames_the_grid_not_replicates() {
    let dir = tempfile::tempdir().unwrap();
    let file = study(dir.path(), "replicates = 5", &grid(7, 1000));
    let e = refused(&file, &dir.path().join("out"));
    assert!(
        e.contains("[grid] has more than 18446744073709551615 cells (k0.x (1000 values)"),
        "{e}"
    );
    assert!(!e.contains("replicates"), "{e}");
}

#[test]
fn replicates_and_runs_are_bounded() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let file = study(dir.path(), "replicates = 1000000000000", "");
    let e = refused(&file, &out);
    assert!(
        e.contains(
            "[study] replicates = 1000000000000: must be an integer from 1 to 1000000000 (the \
             most runs a study may have)"
        ),
        "{e}"
    );
    let file = study(dir.path(), "replicates = 100000000", &grid(1, 20));
    let e = refused(&file, &out);
    assert!(
        e.contains(
            "20 cells × [study] replicates = 100000000 is 2000000000 runs, more than the \
             1000000000 a study may have"
        ),
        "{e}"
    );
}

#[test]
fn a_key_written_twice_is_refused_naming_both_spellings() {
    let dir = tempfile::tempdir().unwrap();
    let file = study(
        dir.path(),
        "",
        "[grid]\n\"robot.mass\" = [10.0]\nrobot.mass = [12.0]\n",
    );
    let e = refused(&file, &dir.path().join("out"));
    assert!(
        e.contains(
            "[grid] robot.mass = [12.0]: robot.mass and \"robot.mass\" are the same key (the \
             scenario key robot.mass, however the dots are written): give it once"
        ),
        "{e}"
    );
    let file = study(
        dir.path(),
        "",
        "[random]\nrobot.mass = { dist = \"uniform\", low = 10.0, high = 11.0 }\n\
         [random.robot]\nmass = { dist = \"uniform\", low = 11.0, high = 12.0 }\n",
    );
    // TOML itself refuses a table defined twice here; either way nothing runs
    let e = refused(&file, &dir.path().join("out"));
    assert!(e.contains("robot"), "{e}");
    let file = study(
        dir.path(),
        "",
        "[random]\nrobot.mass = { dist = \"uniform\", low = 10.0, high = 11.0 }\n\
         \"robot.mass\" = { dist = \"uniform\", low = 11.0, high = 12.0 }\n",
    );
    let e = refused(&file, &dir.path().join("out"));
    assert!(
        e.contains("\"robot.mass\" and robot.mass are the same key"),
        "{e}"
    );
}

#[test]
fn a_bare_dotted_key_writes_a_study_toml_that_resume_and_merge_read() {
    let dir = tempfile::tempdir().unwrap();
    let file = study(
        dir.path(),
        "replicates = 2",
        "[grid]\nrobot.mass = [10.0, 12.0]\n[random]\nrobot.initial.y = { dist = \"normal\", \
         mean = 0.0, sd = 0.01 }\n",
    );
    let out = dir.path().join("out");
    ok(&["study", s(&file), "--out", s(&out)]);
    let written = fs::read_to_string(out.join("study.toml")).unwrap();
    assert_eq!(written.matches("robot.mass").count(), 1, "{written}");
    ok(&["study", s(&file), "--out", s(&out), "--resume"]);
    let (a, b) = (dir.path().join("a"), dir.path().join("b"));
    ok(&["study", s(&file), "--out", s(&a), "--shard", "0/2"]);
    ok(&["study", s(&file), "--out", s(&b), "--shard", "1/2"]);
    let merged = dir.path().join("merged");
    ok(&["study", "merge", s(&a), s(&b), "--out", s(&merged)]);
    assert_eq!(
        fs::read_to_string(merged.join("runs.csv")).unwrap(),
        fs::read_to_string(out.join("runs.csv")).unwrap()
    );
}

#[test]
fn draws_that_cannot_be_finite_are_refused_before_any_run() {
    let dir = tempfile::tempdir().unwrap();
    for (dist, want) in [
        (
            "{ dist = \"uniform\", low = -1.7e308, high = 1.7e308 }",
            "high − low overflows: the draws low + (high − low)·u would be",
        ),
        (
            "{ dist = \"normal\", mean = 1.0, sd = 1e308 }",
            "mean ± 8.6·sd overflows; every run would fail); lower sd",
        ),
    ] {
        let file = study(
            dir.path(),
            "",
            &format!("[random]\n\"robot.mass\" = {dist}\n"),
        );
        let e = refused(&file, &dir.path().join("out"));
        assert!(e.contains("[random] robot.mass = { dist ="), "{e}");
        assert!(e.contains(want), "{e}");
    }
}

#[test]
fn too_many_threads_are_clamped_to_the_cores_whoever_asks() {
    let dir = tempfile::tempdir().unwrap();
    let file = study(dir.path(), "", "");
    let o = ok(&[
        "study",
        s(&file),
        "--out",
        s(&dir.path().join("a")),
        "--threads",
        "100000",
    ]);
    let e = stderr(&o);
    assert!(e.contains("--threads 100000: this machine has"), "{e}");
    let o = bin()
        .args(["study", s(&file), "--out", s(&dir.path().join("b"))])
        .env("RAYON_NUM_THREADS", "100000")
        .output()
        .unwrap();
    let e = stderr(&o);
    assert!(o.status.success(), "{e}");
    assert!(
        e.contains("RAYON_NUM_THREADS 100000: this machine has"),
        "{e}"
    );
}

#[test]
fn an_encoder_resolution_near_2_63_is_refused_and_the_largest_runs() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = |n: u64| {
        write(
            dir.path(),
            "odo.toml",
            // the Pioneer's limits: an unlimited drive on odometry does not settle
            &format!(
                "{BASE}\n[limits]\nprofile = \"pioneer-3dx\"\n[sensing]\nmeasurement = \
                 \"odometry\"\ncounts_per_rev = {n}\n"
            ),
        )
    };
    let out = dir.path().join("out");
    let o = fractrack(&[
        "run",
        s(&scenario(9_223_372_036_854_775_807)),
        "--out",
        s(&out),
    ]);
    let e = refusal(&o, &out);
    assert!(
        e.contains(
            "sensing.counts_per_rev = 9223372036854775807: must be at most 9007199254740992 \
             (2⁵³, the largest count a float holds exactly)"
        ),
        "{e}"
    );
    ok(&["run", s(&scenario(1 << 53)), "--out", s(&out)]);
}

/// A tuning file `text` in `dir`, run: its stderr (the tuning must be refused before any
/// evaluation, so no scenario files are needed).
fn tune_refused(dir: &Path, text: &str) -> String {
    let file = write(dir, "tune.toml", text);
    let out = dir.join("tuned");
    let o = fractrack(&["tune", s(&file), "--out", s(&out)]);
    refusal(&o, &out)
}

#[test]
fn tune_population_and_budget_are_bounded() {
    let dir = tempfile::tempdir().unwrap();
    let e = tune_refused(
        dir.path(),
        "[tune]\npopulation = 1000000000000\nbudget = 1000000000000\n",
    );
    assert!(
        e.contains(
            "[tune] population = 1000000000000: must be at most 1000 (the largest population a \
             tuning may use)"
        ),
        "{e}"
    );
    let e = tune_refused(dir.path(), "[tune]\npopulation = 100000000\n");
    assert!(
        e.contains("[tune] population = 100000000: must be at most 1000"),
        "{e}"
    );
    let e = tune_refused(dir.path(), "[tune]\nbudget = 10000000\n");
    assert!(
        e.contains(
            "[tune] budget = 10000000: must be at most 1000000 (the most objective evaluations \
             per controller a tuning may use)"
        ),
        "{e}"
    );
}

#[test]
fn a_bound_for_a_parameter_no_tuned_controller_has_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let e = tune_refused(
        dir.path(),
        "[tune]\ncontrollers = [\"pid\"]\n[bounds]\nkp_max = [1.0, 50.0]\n",
    );
    assert!(
        e.contains(
            "[bounds] kp_max = [1.0, 50.0]: no tuned controller has kp_max (tuned: pid; kp_max \
             is a parameter of fuzzy-pid, fuzzy-fopidf): the bound would be ignored"
        ),
        "{e}"
    );
}

#[test]
fn a_choice_is_checked_as_a_grid_value_is_before_any_run() {
    // a value of the key's type but out of its range: refused up front, as in [grid], not a
    // failed run later
    let dir = tempfile::tempdir().unwrap();
    for (key, values, want) in [
        (
            "robot.mass",
            "[-5.0, 1.0]",
            "robot.mass = -5: must be positive and finite",
        ),
        (
            "sensing.counts_per_rev",
            "[9223372036854775807]",
            "sensing.counts_per_rev",
        ),
    ] {
        let file = study(
            dir.path(),
            "",
            &format!("[random]\n\"{key}\" = {{ dist = \"choice\", values = {values} }}\n"),
        );
        let e = refused(&file, &dir.path().join("out"));
        assert!(
            e.contains(&format!("[random] {key} = {{ dist = \"choice\"")),
            "{e}"
        );
        assert!(e.contains(want), "{e}");
    }
}
