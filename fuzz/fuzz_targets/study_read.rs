//! The study-file reader (`fractrack_study::study_file::StudyFile::parse`) on arbitrary text:
//! an error is fine, a panic, hang or unbounded allocation is a bug.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data) {
        let _ = fractrack_study::study_file::StudyFile::parse(
            text,
            std::path::Path::new("/nonexistent/fuzz/study.toml"),
        );
    }
});
