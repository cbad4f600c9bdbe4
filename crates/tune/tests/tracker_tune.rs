//! Tuning trackers end to end on the line (3.4 m of path): the same budget as the controllers,
//! deterministic re-tuning (twice, and with 1 and 2 threads), the `[tracker]` table read back
//! as a scenario's, and errors naming key and value.

use std::path::Path;

use fractrack_tune::Section;
use fractrack_tune::tune_file::TuneFile;

/// A tuning file of `trackers` on the lagged unicycle (`inner` None) or over a PID inner
/// loop on the full robot, trained on the line (the robot at the origin, π/4 off its
/// heading), budget `budget`.
fn setup(dir: &Path, trackers: &str, inner: bool, budget: usize) -> TuneFile {
    let (base, inner_key) = if inner {
        std::fs::write(
            dir.join("pid.toml"),
            "[controller]\nkind = \"pid\"\nkp = 1.27\nki = 48.2\nkd = 0.669\n",
        )
        .unwrap();
        (
            "[controller]\nkind = \"pid\"\n[limits]\nprofile = \"pioneer-3dx\"\n",
            "inner = \"pid.toml\"\n",
        )
    } else {
        ("[robot]\nmodel = \"lagged-unicycle\"\n", "")
    };
    std::fs::write(dir.join("base.toml"), base).unwrap();
    let text = format!(
        "[tune]\ntrackers = [{trackers}]\n{inner_key}budget = {budget}\nseed = 3\n\
         base = \"base.toml\"\ntraining = [\"line\"]\nheld_out = []\n"
    );
    let path = dir.join("tune.toml");
    std::fs::write(&path, text).unwrap();
    TuneFile::from_file(&path).unwrap()
}

fn tune_with(file: &TuneFile, threads: usize) -> Vec<fractrack_tune::Tuned> {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
        .install(|| fractrack_tune::tune(file, |_| {}).unwrap())
}

/// The tuned tables are written and read back as a scenario's `[tracker]`.
fn reads_back(dir: &Path, file: &TuneFile, tuned: &[fractrack_tune::Tuned], base: &str) {
    let out = dir.join("out");
    std::fs::create_dir_all(&out).unwrap();
    fractrack_tune::output::write(&out, file, tuned).unwrap();
    for t in tuned {
        assert_eq!(t.section, Section::Tracker);
        let text = std::fs::read_to_string(out.join(format!("{}.toml", t.name))).unwrap();
        assert!(
            text.starts_with("# produced by: fractrack tune tune.toml\n")
                && text.contains("[tracker]\n")
                && text.contains("period = 0.05")
                && text.contains("speed = 0.5"),
            "{text}"
        );
        let scenario = format!("{base}[trajectory]\nkind = \"line\"\n{text}");
        let s = fractrack_sim::scenario::Scenario::from_toml_str(&scenario, "test").unwrap();
        let tracker = s.tracker.as_ref().unwrap();
        assert_eq!(tracker.name(), t.name);
        assert_eq!(tracker.period, Some(0.05));
    }
    let summary = std::fs::read_to_string(out.join("summary.csv")).unwrap();
    assert_eq!(summary.lines().count(), 1 + tuned.len(), "{summary}");
}

#[test]
fn lagged_unicycle_tuning_is_deterministic_and_reads_back() {
    let dir = tempfile::tempdir().unwrap();
    let file = setup(dir.path(), "\"pure-pursuit\", \"lqr\"", false, 16);
    let a = tune_with(&file, 2);
    for t in &a {
        // the same budget as the controllers: two generations of 8
        assert_eq!(t.minimum.evaluations, 16, "{}", t.name);
        assert!(
            t.minimum.value <= fractrack_tune::objective::mean(&t.start_training) + 1e-15,
            "{}: the best is no worse than the defaults",
            t.name
        );
        assert_eq!(
            t.minimum.value,
            fractrack_tune::objective::mean(&t.training)
        );
        // the defaults reach the goal of this short path
        assert_eq!(t.start_training[0].status, "ok", "{:?}", t.start_training);
    }
    // compared as text: a tracker's `effort` is NaN, which no NaN equals
    let text = |t: &[fractrack_tune::Tuned]| format!("{t:?}");
    assert_eq!(text(&a), text(&tune_with(&file, 2)), "twice");
    assert_eq!(text(&a), text(&tune_with(&file, 1)), "1 vs 2 threads");
    reads_back(
        dir.path(),
        &file,
        &a,
        "[robot]\nmodel = \"lagged-unicycle\"\n",
    );
}

#[test]
fn full_robot_tuning_over_the_inner_loop_is_deterministic_and_reads_back() {
    let dir = tempfile::tempdir().unwrap();
    let file = setup(dir.path(), "\"pure-pursuit\"", true, 16);
    let a = tune_with(&file, 2);
    let t = &a[0];
    assert_eq!(t.minimum.evaluations, 16);
    assert!(t.minimum.value <= fractrack_tune::objective::mean(&t.start_training) + 1e-15);
    assert_eq!(t.start_training[0].status, "ok", "{:?}", t.start_training);
    let text = |t: &[fractrack_tune::Tuned]| format!("{t:?}");
    assert_eq!(text(&a), text(&tune_with(&file, 1)), "1 vs 2 threads");
    reads_back(
        dir.path(),
        &file,
        &a,
        "[controller]\nkind = \"pid\"\nkp = 1.27\nki = 48.2\nkd = 0.669\n\
         [limits]\nprofile = \"pioneer-3dx\"\n",
    );
    let header = std::fs::read_to_string(dir.path().join("out/pure-pursuit.toml")).unwrap();
    assert!(
        header.contains("# over the inner loop pid.toml"),
        "{header}"
    );
}

#[test]
fn bad_tracker_keys_are_named() {
    let dir = tempfile::tempdir().unwrap();
    let file = setup(dir.path(), "\"lqr\"", false, 16);
    let path = file.path.clone();
    for (text, want) in [
        (
            "[tune]\ntrackers = [\"lqr\"]\nbase = \"base.toml\"\ninner = \"pid.toml\"\n",
            "[tune] inner = \"pid.toml\": the base scenario's robot is the lagged unicycle",
        ),
        (
            "[tune]\ntrackers = [\"rpp\"]\n",
            "[tune] trackers = [\"rpp\"]: needs [tune] inner",
        ),
        (
            "[tune]\ntrackers = \"rpp\"\n",
            "[tune] trackers = \"rpp\": must be a list of tracker kinds",
        ),
    ] {
        let e = TuneFile::parse(text, &path).unwrap_err().to_string();
        assert!(e.contains(want), "{text:?}: {e}");
    }
    // a shared [tracker] key the kind does not have: the scenario's error, before any search
    let text = "[tune]\ntrackers = [\"lqr\"]\nbudget = 8\nbase = \"base.toml\"\n\
                training = [\"line\"]\nheld_out = []\n[tracker]\nlookahead = 1.0\n";
    let f = TuneFile::parse(text, &path).unwrap();
    let e = fractrack_tune::tune(&f, |_| {}).unwrap_err().to_string();
    assert!(e.contains("lookahead"), "{e}");
}
