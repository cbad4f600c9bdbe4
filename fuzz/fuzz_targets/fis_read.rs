//! The Fis reader on arbitrary bytes: an error is fine, a panic, hang or unbounded allocation
//! is a bug. A successfully read system is also evaluated once at its inputs' midpoints.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data) {
        fractrack_fuzz::read_and_evaluate(text, fractrack_formats::Format::Fis);
    }
});
