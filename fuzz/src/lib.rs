//! What the fuzz targets share: read a fuzzy system and evaluate it, and the
//! parse → write → parse round trip. Each function panics only on a real bug (a reader
//! that panics, or a writer whose output its own reader refuses), which libFuzzer reports.

use fractrack_formats::{Format, parse, write};
use fractrack_fuzzy::FuzzySystem;

/// Reads `text` as `format`; a system that reads and builds is evaluated once at each
/// input's midpoint and at both ends of its range.
pub fn read_and_evaluate(text: &str, format: Format) {
    let Ok(engine) = parse(text, format) else {
        return;
    };
    let lo: Vec<f64> = engine.inputs.iter().map(|v| v.min).collect();
    let hi: Vec<f64> = engine.inputs.iter().map(|v| v.max).collect();
    let mid: Vec<f64> = lo.iter().zip(&hi).map(|(a, b)| 0.5 * a + 0.5 * b).collect();
    let outputs = engine.outputs.len();
    let Ok(mut system) = engine.build() else {
        return;
    };
    let mut y = vec![0.0; outputs];
    for x in [&lo, &mid, &hi] {
        let _ = system.evaluate(x, &mut y);
    }
}

/// Parse, write, parse again, write again: the second text must read, and equal the first.
pub fn round_trip(text: &str, format: Format) {
    let Ok(engine) = parse(text, format) else {
        return;
    };
    let Ok(first) = write(&engine, format) else {
        return;
    };
    let again = match parse(&first, format) {
        Ok(e) => e,
        Err(e) => panic!("the writer's output does not read back: {e}\n--- written ---\n{first}"),
    };
    let second = write(&again, format).expect("a system that wrote once writes again");
    assert_eq!(first, second, "writing is not a fixed point");
}
