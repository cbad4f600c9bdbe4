//! The tuning-file reader (`fractrack_tune::tune_file::TuneFile::parse`) on arbitrary text:
//! an error is fine, a panic, hang or unbounded allocation is a bug. A file that reads is
//! within the bounds the optimiser takes (population, budget).
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data) {
        if let Ok(file) = fractrack_tune::tune_file::TuneFile::parse(
            text,
            std::path::Path::new("/nonexistent/fuzz/tune.toml"),
        ) {
            let o = file.optimiser;
            assert!(o.population >= 2 && o.population <= fractrack_tune::optimise::MAX_POPULATION);
            assert!(o.budget >= o.population && o.budget <= fractrack_tune::optimise::MAX_BUDGET);
            assert!(!file.spaces.is_empty());
        }
    }
});
