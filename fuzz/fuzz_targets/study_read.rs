//! The study-file reader (`fractrack_study::study_file::StudyFile::parse`) on arbitrary text:
//! an error is fine, a panic, hang or unbounded allocation is a bug. A study that reads is
//! within the size bounds, and its filled-in `study.toml` (what `--resume` and `merge` read
//! back) reads back as the same study, as does its portable form.
#![no_main]

use fractrack_study::study_file::{MAX_CELLS, MAX_RUNS, StudyFile};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let path = std::path::Path::new("/nonexistent/fuzz/study.toml");
    let Ok(study) = StudyFile::parse(text, path) else {
        return;
    };
    assert!(study.cells() <= MAX_CELLS && study.runs() <= MAX_RUNS);
    for d in &study.random {
        assert!(d.dist.check_finite().is_ok(), "{:?}", d.dist);
    }
    let filled = study.filled_toml();
    let again = StudyFile::parse(&filled, path)
        .unwrap_or_else(|e| panic!("study.toml does not read back: {e}\n{filled}"));
    assert_eq!(again.portable_toml(), study.portable_toml(), "{filled}");
    assert!(study.same_study(&filled, path), "{filled}");
});
