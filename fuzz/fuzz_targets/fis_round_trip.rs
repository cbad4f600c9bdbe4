//! Fis: parse, write, parse again. Whatever the reader accepts, the writer must write in a form
//! the reader accepts again, and writing that second system gives the same text (a fixed point).
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data) {
        fractrack_fuzz::round_trip(text, fractrack_formats::Format::Fis);
    }
});
