//! `fractrack run`'s outputs beyond the files of one run: the time series in Parquet (read
//! back with the `parquet` crate's reader, the same values as the CSV, bit for bit),
//! decimation from the command line, the metrics table on stdout and the figures.

use std::path::Path;
use std::process::Output;

use parquet::column::reader::ColumnReader;
use parquet::file::reader::{FileReader, SerializedFileReader};

mod common;
use common::fractrack;

fn run(scenario: &Path, out: &Path, extra: &[&str]) -> Output {
    let mut args = vec![
        "run",
        scenario.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    let o = fractrack(&args);
    assert!(
        o.status.success(),
        "fractrack run {extra:?}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    o
}

/// A fuzzy run (scheduled gains), short enough for the debug suite.
const FUZZY: &str = r#"
[trajectory]
kind = "lemniscate"

[controller]
kind = "fuzzy-fopidf"

[simulation]
duration = 0.6
"#;

fn scenario(dir: &Path) -> std::path::PathBuf {
    let p = dir.join("fuzzy.toml");
    std::fs::write(&p, FUZZY).unwrap();
    p
}

type Columns = (Vec<String>, Vec<Vec<f64>>);

fn read_csv(path: &Path) -> Columns {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let names: Vec<String> = lines
        .next()
        .unwrap()
        .split(',')
        .map(str::to_owned)
        .collect();
    let mut columns = vec![Vec::new(); names.len()];
    for line in lines {
        for (c, v) in columns.iter_mut().zip(line.split(',')) {
            c.push(v.parse::<f64>().unwrap());
        }
    }
    (names, columns)
}

/// The columns of a Parquet file through the `parquet` crate's reader, and the unit of each.
fn read_parquet(path: &Path) -> (Columns, Vec<String>) {
    let reader = SerializedFileReader::new(std::fs::File::open(path).unwrap()).unwrap();
    let meta = reader.metadata().file_metadata();
    let names: Vec<String> = meta
        .schema_descr()
        .columns()
        .iter()
        .map(|c| c.name().to_owned())
        .collect();
    let kv = meta.key_value_metadata().unwrap();
    let units = names
        .iter()
        .map(|n| {
            kv.iter()
                .find(|k| k.key == format!("unit.{n}"))
                .and_then(|k| k.value.clone())
                .unwrap_or_else(|| panic!("no unit for {n}"))
        })
        .collect();
    let mut columns = vec![Vec::new(); names.len()];
    for g in 0..reader.num_row_groups() {
        let group = reader.get_row_group(g).unwrap();
        let rows = group.metadata().num_rows() as usize;
        for (j, column) in columns.iter_mut().enumerate() {
            let ColumnReader::DoubleColumnReader(mut r) = group.get_column_reader(j).unwrap()
            else {
                panic!("column {j} is not DOUBLE");
            };
            let mut values = Vec::new();
            r.read_records(rows, None, None, &mut values).unwrap();
            column.extend(values);
        }
    }
    ((names, columns), units)
}

fn assert_same(a: &Columns, b: &Columns) {
    assert_eq!(a.0, b.0);
    for ((name, x), y) in a.0.iter().zip(&a.1).zip(&b.1) {
        assert_eq!(x.len(), y.len(), "{name}");
        for (k, (u, v)) in x.iter().zip(y).enumerate() {
            assert!(
                u.to_bits() == v.to_bits() || (u.is_nan() && v.is_nan()),
                "{name}[{k}]: {u:e} vs {v:e}"
            );
        }
    }
}

#[test]
fn parquet_holds_the_csv_values_exactly_and_replaces_it() {
    let dir = tempfile::tempdir().unwrap();
    let s = scenario(dir.path());
    let (csv_dir, pq_dir) = (dir.path().join("csv"), dir.path().join("pq"));
    run(&s, &csv_dir, &["--no-figures"]);
    run(&s, &pq_dir, &["--no-figures", "--format", "parquet"]);
    let csv = read_csv(&csv_dir.join("timeseries.csv"));
    let (pq, units) = read_parquet(&pq_dir.join("timeseries.parquet"));
    assert_eq!(csv.1[0].len(), 601);
    assert_same(&pq, &csv);
    for (name, unit) in pq.0.iter().zip(&units) {
        let signal = fractrack_results::signal::Signal::named(name).unwrap();
        assert_eq!(unit, signal.unit, "{name}");
    }
    assert!(!pq_dir.join("timeseries.csv").exists());
    // the filled-in scenario says parquet and re-runs to the same bytes
    let filled = std::fs::read_to_string(pq_dir.join("scenario.toml")).unwrap();
    assert!(
        filled.contains("timeseries_format = \"parquet\""),
        "{filled}"
    );
    let again = dir.path().join("again");
    run(&pq_dir.join("scenario.toml"), &again, &["--no-figures"]);
    assert!(
        std::fs::read(again.join("timeseries.parquet")).unwrap()
            == std::fs::read(pq_dir.join("timeseries.parquet")).unwrap()
    );
    // into the CSV run's directory: the CSV that fractrack wrote there goes
    run(&s, &csv_dir, &["--no-figures", "--format", "parquet"]);
    assert!(!csv_dir.join("timeseries.csv").exists());
    assert!(csv_dir.join("timeseries.parquet").is_file());
}

#[test]
fn output_every_decimates_and_keeps_the_last_sample() {
    let dir = tempfile::tempdir().unwrap();
    let s = scenario(dir.path());
    let (all, some) = (dir.path().join("all"), dir.path().join("some"));
    run(&s, &all, &["--no-figures"]);
    run(&s, &some, &["--no-figures", "--output-every", "7"]);
    let (_, every) = read_csv(&all.join("timeseries.csv"));
    let (_, decimated) = read_csv(&some.join("timeseries.csv"));
    let keep: Vec<usize> = (0..601).filter(|k| k % 7 == 0 || *k == 600).collect();
    assert_eq!(decimated[0].len(), keep.len());
    for (c, column) in decimated.iter().enumerate() {
        for (i, k) in keep.iter().enumerate() {
            assert_eq!(column[i].to_bits(), every[c][*k].to_bits());
        }
    }
    // the metrics see every sample whatever the decimation
    assert_eq!(
        std::fs::read(all.join("metrics.json")).unwrap(),
        std::fs::read(some.join("metrics.json")).unwrap()
    );
    let filled = std::fs::read_to_string(some.join("scenario.toml")).unwrap();
    assert!(filled.contains("output_every = 7"), "{filled}");
}

#[test]
fn bad_format_and_stride_are_named() {
    let dir = tempfile::tempdir().unwrap();
    let s = scenario(dir.path());
    let out = dir.path().join("out");
    for (flag, value) in [("--format", "feather"), ("--output-every", "0")] {
        let o = fractrack(&[
            "run",
            s.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            flag,
            value,
        ]);
        assert_eq!(o.status.code(), Some(2));
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains(flag) && err.contains(value), "{err}");
        assert!(!out.exists());
    }
}

#[test]
fn run_prints_the_paper_table_and_draws_the_paper_figures() {
    let dir = tempfile::tempdir().unwrap();
    let s = scenario(dir.path());
    let out = dir.path().join("out");
    let o = run(&s, &out, &[]);
    let stdout = String::from_utf8(o.stdout).unwrap();
    assert!(
        stdout.contains("Fuzzy-FOPIDF") && stdout.contains("IAE") && stdout.contains("lemniscate"),
        "{stdout}"
    );
    assert!(stdout.contains("figures"), "{stdout}");
    for kind in ["path", "x", "y", "error", "torque", "gains"] {
        for ext in ["svg", "png"] {
            let p = out.join("figures").join(format!("lemniscate-{kind}.{ext}"));
            assert!(p.is_file(), "missing {}", p.display());
        }
    }
    let bare = dir.path().join("bare");
    let o = run(&s, &bare, &["--no-figures"]);
    assert!(!bare.join("figures").exists());
    let stdout = String::from_utf8(o.stdout).unwrap();
    assert!(stdout.contains("Fuzzy-FOPIDF"), "{stdout}");
}
