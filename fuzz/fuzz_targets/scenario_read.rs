//! The scenario reader and builder on arbitrary bytes: parse the TOML, validate and build the
//! simulation (no step is run). Errors are fine; a panic, hang or unbounded allocation is a bug.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data) {
        if let Ok(scenario) = fractrack_sim::scenario::Scenario::from_toml_str(text, "fuzz.toml") {
            let _ = scenario.build();
        }
    }
});
