//! Tuning end to end on short scenarios: equal budgets, deterministic re-tuning (twice, and
//! with 1 and 2 threads), the files, and errors naming key and value.

use std::path::Path;

use fractrack_tune::tune_file::TuneFile;

/// A tuning file with a training and a held-out scenario of 0.4 s each (circle, line), PID
/// and Fuzzy-PID, torque limit 3 N·m, budget `budget`.
fn setup(dir: &Path, budget: usize) -> TuneFile {
    for (name, kind) in [("train.toml", "circle"), ("held.toml", "line")] {
        std::fs::write(
            dir.join(name),
            format!(
                "[trajectory]\nkind = \"{kind}\"\n\n[simulation]\nduration = 0.4\n\n\
                 [controller]\nkind = \"pid\"  # replaced by each tuned controller\n"
            ),
        )
        .unwrap();
    }
    let text = format!(
        "[tune]\ncontrollers = [\"pid\", \"fuzzy-pid\"]\nbudget = {budget}\nseed = 5\n\
         training = [\"train.toml\"]\nheld_out = [\"held.toml\"]\n\n\
         [controller]\ntorque_limit = 3.0\n"
    );
    let path = dir.join("tune.toml");
    std::fs::write(&path, text).unwrap();
    TuneFile::from_file(&path).unwrap()
}

#[test]
fn equal_budgets_and_deterministic_retuning() {
    let dir = tempfile::tempdir().unwrap();
    let file = setup(dir.path(), 20);
    let run = |threads| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| fractrack_tune::tune(&file, |_| {}).unwrap())
    };
    let a = run(2);
    // the same budget for both: two generations of 8 (a third would exceed 20)
    for t in &a {
        assert_eq!(t.minimum.evaluations, 16, "{}", t.name);
        assert_eq!(t.minimum.history.len(), 2);
        assert!(t.minimum.value <= crate_mean(&t.start_training) + 1e-15);
        assert_eq!(t.minimum.value, crate_mean(&t.training));
    }
    assert_eq!(a, run(2), "twice");
    assert_eq!(a, run(1), "1 vs 2 threads");

    // the files, and the tuned table read back as a scenario's [controller]
    let out = dir.path().join("out");
    std::fs::create_dir_all(&out).unwrap();
    fractrack_tune::output::write(&out, &file, &a).unwrap();
    for f in [
        "pid.toml",
        "fuzzy-pid.toml",
        "convergence.csv",
        "convergence.svg",
        "scores.csv",
        "summary.csv",
    ] {
        assert!(out.join(f).is_file(), "{f}");
    }
    let table = std::fs::read_to_string(out.join("fuzzy-pid.toml")).unwrap();
    assert!(
        table.contains("kp_max = ") && table.contains("torque_limit = 3.0"),
        "{table}"
    );
    let scenario =
        format!("[trajectory]\nkind = \"circle\"\n[simulation]\nduration = 0.4\n{table}");
    let s = fractrack_sim::scenario::Scenario::from_toml_str(&scenario, "test").unwrap();
    let out_run = fractrack_sim::study::Run::of(&s.build().unwrap())
        .execute()
        .unwrap();
    let t = &a[1];
    let iae_per_t = out_run.metrics.unwrap().iae / 0.4;
    assert!((iae_per_t - t.training[0].mean_error).abs() < 1e-12);
    let summary = std::fs::read_to_string(out.join("summary.csv")).unwrap();
    assert!(
        summary
            .lines()
            .nth(1)
            .unwrap()
            .starts_with("pid,20,8,5,16,2,budget,")
    );
}

fn crate_mean(r: &[fractrack_tune::objective::RunScore]) -> f64 {
    fractrack_tune::objective::mean(r)
}

#[test]
fn a_bad_shared_key_or_scenario_is_named() {
    let dir = tempfile::tempdir().unwrap();
    let _ = setup(dir.path(), 8);
    let path = dir.path().join("bad.toml");
    std::fs::write(&path, "[tune]\ntraining = [\"spiral\"]\n").unwrap();
    let e = fractrack_tune::tune(&TuneFile::from_file(&path).unwrap(), |_| {})
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("\"spiral\"") && e.contains("expected a trajectory"),
        "{e}"
    );
    std::fs::write(
        &path,
        "[tune]\ncontrollers = [\"pid\"]\nbudget = 8\ntraining = [\"train.toml\"]\nheld_out = []\n\
         [controller]\ntorque_limt = 3.0\n",
    )
    .unwrap();
    let e = fractrack_tune::tune(&TuneFile::from_file(&path).unwrap(), |_| {})
        .unwrap_err()
        .to_string();
    assert!(e.contains("torque_limt"), "{e}");
    std::fs::write(
        &path,
        "[tune]\ncontrollers = [\"pid\"]\nbudget = 8\nw_effort = 1.0\ntraining = [\"train.toml\"]\n",
    )
    .unwrap();
    let e = fractrack_tune::tune(&TuneFile::from_file(&path).unwrap(), |_| {})
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("[tune] w_effort = 1") && e.contains("torque limit"),
        "{e}"
    );
}

#[test]
fn output_max_keys_are_read_and_checked() {
    use fractrack_sim::scenario::Scenario;
    let with = |kind: &str, extra: &str| {
        Scenario::from_toml_str(
            &format!("[trajectory]\nkind = \"line\"\n[controller]\nkind = \"{kind}\"\n{extra}"),
            "test",
        )
    };
    let s = with("fuzzy-pid", "kp_max = 12.0\nkd_max = 0.5\n").unwrap();
    let (_, spec) = s.controller.as_ref().and_then(|c| c.two_loop()).unwrap();
    assert_eq!(spec.output_max.as_array(), [Some(12.0), None, Some(0.5)]);
    // written back and read again: the same
    let again = Scenario::from_toml_str(&s.to_toml_string().unwrap(), "again").unwrap();
    assert_eq!(again, s);
    for (kind, extra, want) in [
        (
            "pid",
            "kp_max = 12.0\n",
            "`kp_max = 12` is not a parameter of kind = \"pid\"",
        ),
        (
            "fuzzy-fopidf",
            "ki_max = -1.0\n",
            "`ki_max = -1`: must be positive",
        ),
        ("fuzzy-pid", "kd_max = \"x\"\n", "kd_max"),
    ] {
        let e = with(kind, extra).unwrap_err().to_string();
        assert!(e.contains(want), "{extra}: {e}");
    }
}
