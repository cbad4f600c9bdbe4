//! `fractrack paper` end to end: the release binary, run as a user runs it, writing the whole
//! comparison (20 runs' time series, metrics, table, figures, report, study files) into a
//! fresh directory, with the time series in Parquet (the default), as MCAP of ROS 2 messages
//! (`--format mcap`) and in CSV (`--format csv`).
//!
//! `cargo bench --bench paper` (benches/README.md has the numbers)
//!
//! Baseline: `write_outputs_only`, writing the same number of bytes into the same number of
//! files as one `fractrack paper` does (the output's I/O floor on this machine), measured in
//! the same run; the end-to-end time is reported against it.
//!
//! The compressor's floor under MCAP: `mcap_chunks_zstd_only` compresses, with the writer's
//! zstd level and one call per chunk, exactly the chunk records (uncompressed) that one
//! `fractrack paper --format mcap` writes (taken from its 20 `run.mcap` files once, outside the
//! timings). It is work the MCAP run cannot avoid, beyond the Parquet run's: whatever else
//! the writer costs comes on top.

use std::fs;
use std::path::Path;
use std::process::Command;

use divan::Bencher;

fn main() {
    divan::main();
}

fn paper(out: &Path, format: &str) {
    let status = Command::new(env!("CARGO_BIN_EXE_fractrack"))
        .arg("paper")
        .arg("--out")
        .arg(out)
        .arg("--format")
        .arg(format)
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .status()
        .expect("fractrack starts");
    assert!(status.success(), "fractrack paper failed: {status}");
}

/// Every file under `dir`, at any depth.
fn files_under(dir: &Path) -> Vec<std::path::PathBuf> {
    let mut files = Vec::new();
    for entry in fs::read_dir(dir).expect("readable output").flatten() {
        let path = entry.path();
        if path.is_dir() {
            files.extend(files_under(&path));
        } else {
            files.push(path);
        }
    }
    files
}

/// Sizes of every file one `fractrack paper` writes (measured once, outside the timings).
fn output_sizes() -> Vec<u64> {
    let dir = tempfile::tempdir().expect("temporary directory");
    paper(dir.path(), "parquet");
    files_under(dir.path())
        .iter()
        .filter_map(|f| fs::metadata(f).ok().map(|m| m.len()))
        .collect()
}

#[divan::bench(args = ["parquet", "mcap", "csv"], sample_count = 5, sample_size = 1)]
fn paper_end_to_end(bencher: Bencher, format: &str) {
    bencher
        .with_inputs(|| tempfile::tempdir().expect("temporary directory"))
        .bench_local_values(|dir| {
            paper(dir.path(), format);
            dir
        });
}

#[divan::bench(sample_count = 5, sample_size = 1)]
fn write_outputs_only(bencher: Bencher) {
    let sizes = output_sizes();
    let largest = sizes.iter().copied().max().unwrap_or(0) as usize;
    let bytes = vec![b'0'; largest];
    bencher
        .with_inputs(|| tempfile::tempdir().expect("temporary directory"))
        .bench_local_values(|dir| {
            for (i, &n) in sizes.iter().enumerate() {
                let slice = bytes.get(..n as usize).unwrap_or(&bytes);
                fs::write(dir.path().join(format!("{i}.out")), slice).expect("writable");
            }
            dir
        });
}

/// The uncompressed records of every chunk of every `run.mcap` one `fractrack paper --format
/// mcap` writes (measured once, outside the timings).
fn mcap_chunk_records() -> Vec<Vec<u8>> {
    let dir = tempfile::tempdir().expect("temporary directory");
    paper(dir.path(), "mcap");
    let files: Vec<_> = files_under(dir.path())
        .into_iter()
        .filter(|f| f.extension().is_some_and(|e| e == "mcap"))
        .collect();
    assert_eq!(files.len(), 20, "one run.mcap per run");
    let mut chunks = Vec::new();
    for f in files {
        let bytes = fs::read(&f).expect("readable run.mcap");
        for record in mcap::read::LinearReader::new(&bytes).expect("an MCAP file") {
            if let mcap::records::Record::Chunk { header, data } = record.expect("a record") {
                assert_eq!(header.compression, "zstd");
                chunks.push(zstd::decode_all(&*data).expect("a zstd frame"));
            }
        }
    }
    chunks
}

#[divan::bench(sample_count = 5, sample_size = 1)]
fn mcap_chunks_zstd_only(bencher: Bencher) {
    let chunks = mcap_chunk_records();
    let level = fractrack_sim::mcap_writer::ZSTD_LEVEL;
    bencher.bench_local(|| {
        let mut compressor = zstd::bulk::Compressor::new(level).expect("a zstd level");
        chunks
            .iter()
            .map(|c| compressor.compress(c).expect("compressed").len())
            .sum::<usize>()
    });
}
