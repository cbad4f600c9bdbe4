//! The inner-loop candidates' outputs, byte for byte: a tiny PID and Fuzzy-PID tuning (budget
//! 8, 0.4 s scenarios) against golden files written before the tuning learnt trackers, so
//! that adding tracker candidates provably leaves the controllers' tuning unchanged.
//!
//! Regenerate (only for an intended change of the controllers' tuning):
//! `FRACTRACK_BLESS=1 cargo test -p fractrack-tune --test controller_golden`.

use std::path::Path;

use fractrack_tune::tune_file::TuneFile;

const FILES: [&str; 5] = [
    "pid.toml",
    "fuzzy-pid.toml",
    "convergence.csv",
    "scores.csv",
    "summary.csv",
];

fn setup(dir: &Path) -> TuneFile {
    for (name, kind) in [("train.toml", "circle"), ("held.toml", "line")] {
        std::fs::write(
            dir.join(name),
            format!(
                "[trajectory]\nkind = \"{kind}\"\n\n[simulation]\nduration = 0.4\n\n\
                 [controller]\nkind = \"pid\"\n"
            ),
        )
        .unwrap();
    }
    let text = "[tune]\nname = \"golden\"\ncontrollers = [\"pid\", \"fuzzy-pid\"]\nbudget = 8\n\
                seed = 7\ntraining = [\"train.toml\"]\nheld_out = [\"held.toml\"]\n\n\
                [controller]\ntorque_limit = 3.0\n";
    let path = dir.join("tune.toml");
    std::fs::write(&path, text).unwrap();
    TuneFile::from_file(&path).unwrap()
}

#[test]
fn controller_outputs_are_unchanged() {
    let dir = tempfile::tempdir().unwrap();
    let file = setup(dir.path());
    let tuned = fractrack_tune::tune(&file, |_| {}).unwrap();
    let out = dir.path().join("out");
    std::fs::create_dir_all(&out).unwrap();
    fractrack_tune::output::write(&out, &file, &tuned).unwrap();
    let golden = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/golden/controllers");
    for f in FILES {
        let got = std::fs::read_to_string(out.join(f)).unwrap();
        if std::env::var_os("FRACTRACK_BLESS").is_some() {
            std::fs::write(golden.join(f), &got).unwrap();
            continue;
        }
        let want = std::fs::read_to_string(golden.join(f)).unwrap();
        assert_eq!(got, want, "{f} changed");
    }
}
