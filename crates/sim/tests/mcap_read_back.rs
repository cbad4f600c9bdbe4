//! The results layer's reader of `run.mcap` (`fractrack_results::mcap_read`) against the
//! simulator's writer: the same run written as `timeseries.csv` and as `run.mcap` reads back
//! into the same columns, in the same order, every value bit for bit (closed loop, the centre
//! of mass tracked, odometry, open loop, decimated); a truncated or damaged file is an error
//! naming the file and what is wrong, never a panic.

use std::path::Path;

use fractrack_results::ResultsError;
use fractrack_results::mcap_read::{read_mcap, read_mcap_bytes};
use fractrack_results::signal::{ALL_SIGNALS, REPORT_SIGNALS, Series, Signal, TimeseriesFormat};
use fractrack_sim::scenario::Scenario;
use fractrack_sim::study::Run;

const CIRCLE: &str = "[trajectory]\nkind = \"circle\"\n[controller]\nkind = \"fuzzy-fopidf\"\n\
                      [simulation]\nduration = 1.5\noutput_every = 7\n";
const COM: &str = "[trajectory]\nkind = \"sinusoid\"\n[controller]\nkind = \"pid\"\n\
                   tracking_point = \"com\"\n[simulation]\nduration = 0.5\n";
const ODOMETRY: &str = "[trajectory]\nkind = \"lemniscate\"\n[controller]\nkind = \"fopid\"\n\
                        [sensing]\nmeasurement = \"odometry\"\ncounts_per_rev = 4096\n\
                        [simulation]\nduration = 0.4\n";
const OPEN: &str = "[controller]\nkind = \"open-loop\"\ntorques = [0.1, 0.08]\n\
                    [simulation]\nduration = 0.3\n";
const SHORT: &str = "[trajectory]\nkind = \"circle\"\n[controller]\nkind = \"pid\"\n\
                     [simulation]\nduration = 0.05\n";

/// Runs `text` in `format` into a new directory.
fn run(text: &str, format: TimeseriesFormat) -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    let mut s = Scenario::from_toml_str(text, "test").unwrap();
    s.simulation.timeseries_format = format;
    let built = s.build().unwrap();
    let out = Run::of(&built).into_dir(dir.path()).execute().unwrap();
    assert!(out.termination.is_finished());
    dir
}

/// `timeseries.csv` as a series, columns in the file's order (every value as Rust parses
/// the CSV's shortest round-trip text).
fn read_csv(path: &Path) -> Series {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header: Vec<Signal> = lines
        .next()
        .unwrap()
        .split(',')
        .map(|n| *Signal::named(n).unwrap_or_else(|| panic!("column {n}")))
        .collect();
    let mut columns = vec![Vec::new(); header.len()];
    for line in lines {
        for (c, v) in columns.iter_mut().zip(line.split(',')) {
            c.push(v.parse::<f64>().unwrap());
        }
    }
    header
        .into_iter()
        .zip(columns)
        .fold(Series::new(&[]), |s, (sig, v)| s.with(sig, v))
}

fn assert_same(mcap: &Series, csv: &Series) {
    let names = |s: &Series| s.columns().map(|(c, _)| c.name).collect::<Vec<_>>();
    assert_eq!(names(mcap), names(csv), "the columns and their order");
    assert_eq!(mcap.len(), csv.len(), "rows");
    for ((sig, m), (_, c)) in mcap.columns().zip(csv.columns()) {
        for (k, (a, b)) in m.iter().zip(c).enumerate() {
            assert!(
                a.to_bits() == b.to_bits(),
                "row {k} column {}: mcap {a:e}, csv {b:e}",
                sig.name
            );
        }
    }
}

#[test]
fn every_column_reads_back_as_the_csv_bit_for_bit() {
    for (name, text) in [
        ("circle", CIRCLE),
        ("com", COM),
        ("odometry", ODOMETRY),
        ("open", OPEN),
    ] {
        let csv = run(text, TimeseriesFormat::Csv);
        let mcap = run(text, TimeseriesFormat::Mcap);
        let want = read_csv(&csv.path().join("timeseries.csv"));
        let got = read_mcap(&mcap.path().join("run.mcap"), &ALL_SIGNALS).unwrap();
        assert!(want.len() > 10, "{name}: {} rows", want.len());
        assert_same(&got, &want);
        // the report's signals alone, in the run's order
        let some = read_mcap(&mcap.path().join("run.mcap"), &REPORT_SIGNALS).unwrap();
        for (sig, v) in some.columns() {
            assert!(REPORT_SIGNALS.contains(sig), "{name}: {}", sig.name);
            assert_eq!(v, want.values(sig), "{name}: {}", sig.name);
        }
    }
}

/// Every truncation of a small run's file, and every single-byte change at a spread of
/// offsets, is an `Err` (a truncation) or an `Ok` (a change in bytes no reader looks at) —
/// never a panic; a truncated file's error names the file.
#[test]
fn a_truncated_or_damaged_file_is_an_error_never_a_panic() {
    let d = run(SHORT, TimeseriesFormat::Mcap);
    let path = d.path().join("run.mcap");
    let bytes = std::fs::read(&path).unwrap();
    assert!(read_mcap_bytes(&bytes, &ALL_SIGNALS).is_ok());
    let step = (bytes.len() / 150).max(1);
    for len in (0..bytes.len()).step_by(step) {
        let e = read_mcap_bytes(&bytes[..len], &ALL_SIGNALS)
            .expect_err(&format!("{len} of {} bytes", bytes.len()));
        assert!(!e.is_empty());
    }
    let mut damaged = bytes.clone();
    for at in (0..bytes.len()).step_by(step) {
        for flip in [0x01u8, 0xff] {
            damaged[at] ^= flip;
            let _ = read_mcap_bytes(&damaged, &ALL_SIGNALS);
            damaged[at] ^= flip;
        }
    }
    // bytes of the summary and the footer, which say where everything is
    let summary_start = usize::try_from(mcap::read::footer(&bytes).unwrap().summary_start).unwrap();
    assert!(summary_start > 0 && summary_start < bytes.len());
    let step = ((bytes.len() - summary_start) / 200).max(1);
    for at in (summary_start..bytes.len()).step_by(step) {
        damaged[at] ^= 0xff;
        let _ = read_mcap_bytes(&damaged, &ALL_SIGNALS);
        damaged[at] ^= 0xff;
    }
    std::fs::write(&path, &bytes[..bytes.len() / 2]).unwrap();
    let e = read_mcap(&path, &ALL_SIGNALS).unwrap_err();
    assert!(matches!(e, ResultsError::Mcap { .. }), "{e:?}");
    let text = e.to_string();
    assert!(
        text.contains("run.mcap") && text.contains("truncated"),
        "{text}"
    );
}

/// A damaged chunk (its compressed bytes changed: the CRC of what it holds no longer
/// matches, or zstd refuses it) is an error that says which chunk.
#[test]
fn a_damaged_chunk_is_an_error_naming_the_chunk() {
    let d = run(SHORT, TimeseriesFormat::Mcap);
    let bytes = std::fs::read(d.path().join("run.mcap")).unwrap();
    let summary = mcap::Summary::read(&bytes).unwrap().unwrap();
    let chunk = &summary.chunk_indexes[0];
    let mut damaged = bytes.clone();
    // the middle of the chunk's compressed data
    let at = usize::try_from(chunk.chunk_start_offset + chunk.chunk_length / 2).unwrap();
    damaged[at] ^= 0x5a;
    let e = read_mcap_bytes(&damaged, &ALL_SIGNALS).unwrap_err();
    assert!(
        e.contains(&format!("the chunk at offset {}", chunk.chunk_start_offset)),
        "{e}"
    );
}

/// A study directory's run with only a `run.mcap` is read as its CSV twin would be (the
/// report's signals); a truncated one is an error naming the file, not a missing run.
#[test]
fn a_study_directory_run_is_read_from_its_mcap() {
    use fractrack_results::study_dir::read_series;
    let csv = run(CIRCLE, TimeseriesFormat::Csv);
    let mcap = run(CIRCLE, TimeseriesFormat::Mcap);
    let study = tempfile::tempdir().unwrap();
    let runs = study.path().join("runs");
    for (k, from) in [(0, csv.path()), (1, mcap.path())] {
        let to = runs.join(k.to_string());
        std::fs::create_dir_all(&to).unwrap();
        for f in ["timeseries.csv", "run.mcap"] {
            if from.join(f).is_file() {
                std::fs::copy(from.join(f), to.join(f)).unwrap();
            }
        }
    }
    let from_csv = read_series(study.path(), 0).unwrap().unwrap();
    let from_mcap = read_series(study.path(), 1).unwrap().unwrap();
    assert_same(&from_mcap, &from_csv);
    assert_eq!(from_mcap.columns().count(), REPORT_SIGNALS.len());
    assert!(read_series(study.path(), 2).unwrap().is_none());
    let file = runs.join("1").join("run.mcap");
    let bytes = std::fs::read(&file).unwrap();
    std::fs::write(&file, &bytes[..bytes.len() - 100]).unwrap();
    let e = read_series(study.path(), 1).unwrap_err().to_string();
    assert!(
        e.contains(&file.display().to_string()) && e.contains("not a complete MCAP file"),
        "{e}"
    );
}
