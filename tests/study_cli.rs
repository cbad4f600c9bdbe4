//! End-to-end tests of `fractrack study`: shards and merge, an interrupted study resumed,
//! `--run K` against row K, thread counts, and a bad study file.

use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

mod common;
use common::{fractrack, ok};

const BASE: &str = r#"
[trajectory]
kind = "circle"

[controller]
kind = "pid"

[simulation]
duration = 0.3

[disturbances]
seed = 9

[disturbances.measurement_noise]
x = 0.001
"#;

/// 2 trajectories × 2 controllers × `replicates`, with a random initial offset and mass.
fn study(dir: &Path, replicates: u32, timeseries: &str) -> PathBuf {
    fs::write(dir.join("base.toml"), BASE).unwrap();
    let text = format!(
        r#"[study]
name = "cli"
seed = 4
replicates = {replicates}
timeseries = "{timeseries}"
base = "base.toml"

[grid]
trajectory = ["circle", "line"]
controller = ["pid", "fuzzy-fopidf"]
"simulation.duration" = [0.3]

[random]
"robot.initial.y" = {{ dist = "normal", mean = 0.0, sd = 0.02 }}
"disturbances.mismatch.mass" = {{ dist = "uniform", low = 0.9, high = 1.1 }}
"#
    );
    let path = dir.join("study.toml");
    fs::write(&path, text).unwrap();
    path
}

/// [`study`] with a base scenario whose time series are Parquet
/// (`simulation.timeseries_format = "parquet"`), so that the study writes `runs.parquet`.
fn parquet_study(dir: &Path, replicates: u32, timeseries: &str) -> PathBuf {
    let path = study(dir, replicates, timeseries);
    let base = BASE.replace(
        "duration = 0.3\n",
        "duration = 0.3\ntimeseries_format = \"parquet\"\n",
    );
    assert_ne!(base, BASE);
    fs::write(dir.join("base.toml"), base).unwrap();
    path
}

/// `dir/runs.parquet` read back with the `parquet` crate holds `dir/runs.csv`, cell for cell:
/// the same column names in order; `run`, `replicate`, `seed` unsigned 64-bit integers; a
/// number as the CSV writes it (shortest round trip), an empty CSV field as null; text as is.
fn assert_runs_parquet_is_runs_csv(dir: &Path) {
    use parquet::basic::LogicalType;
    use parquet::file::reader::{FileReader, SerializedFileReader};
    use parquet::record::Field;
    let text = fs::read_to_string(dir.join("runs.csv")).unwrap();
    let mut csv = csv::Reader::from_reader(text.as_bytes());
    let header: Vec<String> = csv.headers().unwrap().iter().map(str::to_owned).collect();
    let rows: Vec<Vec<String>> = csv
        .records()
        .map(|r| r.unwrap().iter().map(str::to_owned).collect())
        .collect();
    let reader =
        SerializedFileReader::new(fs::File::open(dir.join("runs.parquet")).unwrap()).unwrap();
    let meta = reader.metadata().file_metadata();
    let names: Vec<&str> = meta
        .schema_descr()
        .columns()
        .iter()
        .map(|c| c.name())
        .collect();
    assert_eq!(names, header);
    for c in &meta.schema_descr().columns()[..3] {
        assert_eq!(
            c.logical_type_ref(),
            Some(&LogicalType::integer(64, false)),
            "{}",
            c.name()
        );
    }
    let kv = meta.key_value_metadata().unwrap();
    assert!(
        kv.iter()
            .any(|k| k.key == "unit.iae" && k.value.as_deref() == Some("m·s"))
    );
    assert_eq!(meta.num_rows() as usize, rows.len());
    let mut n = 0;
    for (row, want) in reader.get_row_iter(None).unwrap().zip(&rows) {
        let row = row.unwrap();
        let cells: Vec<&Field> = row.get_column_iter().map(|(_, f)| f).collect();
        assert_eq!(cells.len(), want.len());
        for ((field, text), name) in cells.iter().zip(want).zip(&header) {
            let got = match field {
                Field::ULong(u) => u.to_string(),
                Field::Long(i) => i.to_string(),
                Field::Double(x) => format!("{x}"),
                Field::Bool(b) => b.to_string(),
                Field::Str(s) => s.clone(),
                Field::Null => String::new(),
                other => panic!("{name}: unexpected {other:?}"),
            };
            assert_eq!(&got, text, "run {} column {name}", want[0]);
            let kind_ok = match name.as_str() {
                "run" | "replicate" | "seed" => matches!(field, Field::ULong(_)),
                "trajectory" | "controller" | "status" => matches!(field, Field::Str(_)),
                _ => matches!(field, Field::Double(_) | Field::Null),
            };
            assert!(kind_ok, "{name}: {field:?}");
        }
        n += 1;
    }
    assert_eq!(n, rows.len());
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// Every file under `dir`, relative path → bytes.
fn tree(dir: &Path) -> Vec<(String, Vec<u8>)> {
    fn walk(root: &Path, dir: &Path, out: &mut Vec<(String, Vec<u8>)>) {
        for e in fs::read_dir(dir).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                walk(root, &p, out);
            } else {
                let rel = p.strip_prefix(root).unwrap().display().to_string();
                out.push((rel, fs::read(&p).unwrap()));
            }
        }
    }
    let mut out = Vec::new();
    walk(dir, dir, &mut out);
    out.sort();
    out
}

#[test]
fn three_shards_merge_to_the_unsharded_study_and_threads_do_not_matter() {
    let t = tempfile::tempdir().unwrap();
    // Parquet time series (from the base scenario): runs.parquet too
    let file = parquet_study(t.path(), 3, "representative");
    let whole = t.path().join("whole");
    ok(&["study", s(&file), "--out", s(&whole), "--threads", "2"]);
    let want = tree(&whole);
    let names: Vec<&str> = want.iter().map(|(n, _)| n.as_str()).collect();
    for f in [
        "runs.csv",
        "runs.parquet",
        "summary.csv",
        "ranking.csv",
        "failures.csv",
        "study.toml",
    ] {
        assert!(names.contains(&f), "{names:?}");
    }
    // one representative run per cell, with what `fractrack run` writes
    assert_eq!(
        names.iter().filter(|n| n.ends_with("metrics.json")).count(),
        4
    );
    assert_eq!(
        names
            .iter()
            .filter(|n| n.ends_with("timeseries.parquet"))
            .count(),
        4
    );
    assert_runs_parquet_is_runs_csv(&whole);

    let one = t.path().join("one");
    ok(&["study", s(&file), "--out", s(&one), "--threads", "1"]);
    assert_eq!(tree(&one), want, "1 thread vs 2");

    let shards: Vec<PathBuf> = (0..3).map(|k| t.path().join(format!("shard{k}"))).collect();
    for (k, d) in shards.iter().enumerate() {
        ok(&[
            "study",
            s(&file),
            "--shard",
            &format!("{k}/3"),
            "--out",
            s(d),
        ]);
    }
    let merged = t.path().join("merged");
    let mut args = vec!["study", "merge"];
    args.extend(shards.iter().map(|d| s(d)));
    args.extend(["--out", s(&merged)]);
    ok(&args);
    assert_eq!(tree(&merged), want, "merge of three shards");
    for d in &shards {
        assert!(d.join("runs.parquet").exists(), "{}", d.display());
        assert_runs_parquet_is_runs_csv(d);
    }

    // shards run with different time-series formats are refused, naming one of each
    fs::remove_file(shards[1].join("runs.parquet")).unwrap();
    let out = fractrack(&[&args[..args.len() - 1], &[s(&t.path().join("mixed"))]].concat());
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("shard0 holds runs.parquet and") && err.contains("shard1 does not"),
        "{err}"
    );

    // a missing shard is refused, naming it
    let out = fractrack(&[
        "study",
        "merge",
        s(&shards[0]),
        s(&shards[2]),
        "--out",
        s(&t.path().join("bad")),
    ]);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("shards missing: 1/3") && err.contains("run 1 is in none of"),
        "{err}"
    );
    // one shard twice: named, with both places, not "missing"
    let out = fractrack(&[
        "study",
        "merge",
        s(&shards[0]),
        s(&shards[0]),
        "--out",
        s(&t.path().join("bad")),
    ]);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("is given twice"), "{err}");
}

#[test]
fn run_k_reproduces_row_k() {
    let t = tempfile::tempdir().unwrap();
    let file = study(t.path(), 2, "none");
    let out = t.path().join("out");
    ok(&["study", s(&file), "--out", s(&out)]);
    let runs = fs::read_to_string(out.join("runs.csv")).unwrap();
    let header: Vec<&str> = runs.lines().next().unwrap().split(',').collect();
    let at = header.iter().position(|h| *h == "iae").unwrap();
    for k in [0, 5] {
        let dir = t.path().join(format!("run{k}"));
        ok(&["study", s(&file), "--run", &k.to_string(), "--out", s(&dir)]);
        let row: Vec<&str> = runs.lines().nth(k + 1).unwrap().split(',').collect();
        // the numbers as metrics.json writes them (parsed with Rust's exact parser)
        let json = fs::read_to_string(dir.join("metrics.json")).unwrap();
        for (i, key) in header[at..].iter().enumerate() {
            let pat = format!("\"{key}\": ");
            let from = json.find(&pat).unwrap_or_else(|| panic!("{key} in {json}")) + pat.len();
            let token = json[from..].split([',', '\n']).next().unwrap().trim();
            let csv = row[at + i];
            if token == "null" {
                assert_eq!(csv, "", "run {k} {key}");
            } else {
                let v: f64 = token.parse().unwrap();
                assert_eq!(csv.parse::<f64>().unwrap(), v, "run {k} {key}");
            }
        }
        assert!(dir.join("timeseries.csv").exists() && dir.join("scenario.toml").exists());
        // the full outputs of `fractrack run`: its figures too
        let figures: Vec<String> = fs::read_dir(dir.join("figures"))
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        assert!(
            figures.iter().any(|f| f.ends_with("-path.svg"))
                && figures.iter().any(|f| f.ends_with("-path.png")),
            "{figures:?}"
        );
    }
    // and without them when asked
    let dir = t.path().join("bare");
    ok(&[
        "study",
        s(&file),
        "--run",
        "0",
        "--out",
        s(&dir),
        "--no-figures",
    ]);
    assert!(!dir.join("figures").exists());
}

#[test]
fn a_killed_study_resumes_to_the_same_files() {
    let t = tempfile::tempdir().unwrap();
    let file = study(t.path(), 15, "none");
    let whole = t.path().join("whole");
    // Parquet from the command line: runs.parquet too
    let parquet = ["--format", "parquet"];
    ok(&[
        &["study", s(&file), "--out", s(&whole), "--threads", "2"][..],
        &parquet,
    ]
    .concat());
    let want = tree(&whole);
    assert_runs_parquet_is_runs_csv(&whole);

    let cut = t.path().join("cut");
    let mut child = Command::new(env!("CARGO_BIN_EXE_fractrack"))
        .args(["study", s(&file), "--out", s(&cut), "--threads", "1"])
        .args(parquet)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    // kill it once a few runs are recorded (or give up waiting after 60 s)
    let start = Instant::now();
    loop {
        let rows = fs::read_to_string(cut.join("runs.csv")).map_or(0, |t| t.lines().count());
        if rows >= 4 || start.elapsed() > Duration::from_secs(60) {
            break;
        }
        std::thread::sleep(Duration::from_millis(5));
    }
    let _ = child.kill();
    let _ = child.wait();
    let recorded = fs::read_to_string(cut.join("runs.csv"))
        .unwrap()
        .lines()
        .count();
    assert!(
        recorded < 61,
        "the study ended before it was killed ({recorded} lines)"
    );
    assert!(!cut.join("summary.csv").exists() && !cut.join("runs.parquet").exists());
    ok(&[
        "study",
        s(&file),
        "--out",
        s(&cut),
        "--resume",
        "--threads",
        "2",
        "--format",
        "parquet",
    ]);
    assert_eq!(tree(&cut), want, "resumed");
    // resumed once more as CSV: runs.parquet goes, the rest stays
    ok(&["study", s(&file), "--out", s(&cut), "--resume"]);
    assert!(!cut.join("runs.parquet").exists());
    assert_eq!(
        fs::read(cut.join("runs.csv")).unwrap(),
        fs::read(whole.join("runs.csv")).unwrap()
    );
}

#[test]
fn a_bad_study_file_runs_nothing_and_names_the_key() {
    let t = tempfile::tempdir().unwrap();
    let file = study(t.path(), 2, "none");
    let text = fs::read_to_string(&file)
        .unwrap()
        .replace("sd = 0.02", "sd = -0.02");
    fs::write(&file, text).unwrap();
    let out_dir = t.path().join("out");
    let out = fractrack(&["study", s(&file), "--out", s(&out_dir)]);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("[random] robot.initial.y = ") && err.contains("sd = -0.02: must be ≥ 0"),
        "{err}"
    );
    assert!(!out_dir.exists());
    let out = fractrack(&["study", s(&file), "--shard", "3/3"]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        !out.status.success() && err.contains("--shard 3/3: need 0 ≤ K < N"),
        "{err}"
    );
}

/// A study whose controller axis names a file, under `root/proj/`.
fn file_axis_study(root: &Path) -> PathBuf {
    let proj = root.join("proj");
    fs::create_dir_all(proj.join("ctl")).unwrap();
    fs::write(proj.join("base.toml"), BASE).unwrap();
    fs::write(
        proj.join("ctl/tuned.toml"),
        "[controller]\nkind = \"pid\"\nkp = 2.0\n",
    )
    .unwrap();
    let path = proj.join("study.toml");
    fs::write(
        &path,
        "[study]\nname = \"moved\"\nseed = 2\nreplicates = 2\ntimeseries = \"none\"\n\
         base = \"base.toml\"\n[grid]\ncontroller = [\"pid\", \"ctl/tuned.toml\"]\n",
    )
    .unwrap();
    path
}

#[test]
fn a_merge_on_another_machine_plans_from_the_local_study_file() {
    let t = tempfile::tempdir().unwrap();
    // "machine A" runs the whole study and its shards where the files are
    let a = t.path().join("a");
    let file = file_axis_study(&a);
    let whole = t.path().join("whole");
    ok(&["study", s(&file), "--out", s(&whole), "--no-report"]);
    let shards: Vec<PathBuf> = (0..2)
        .map(|k| {
            let d = t.path().join(format!("shard{k}"));
            ok(&[
                "study",
                s(&file),
                "--shard",
                &format!("{k}/2"),
                "--out",
                s(&d),
            ]);
            d
        })
        .collect();
    // on "machine B" the project sits elsewhere: the first shard's absolute paths are gone
    let b = t.path().join("b");
    fs::rename(&a, &b).unwrap();
    let moved = b.join("proj/study.toml");
    let mut args: Vec<&str> = vec!["study", "merge"];
    args.extend(shards.iter().map(|d| s(d)));
    let out = t.path().join("merged");
    args.extend(["--out", s(&out), "--no-report"]);
    let failed = fractrack(&args);
    assert!(
        !failed.status.success(),
        "merge read files that were moved away"
    );
    let err = String::from_utf8_lossy(&failed.stderr);
    assert!(
        err.contains("cannot read") && err.contains("/a/proj/"),
        "{err}"
    );
    // with --study, the local file plans it: the same tables as the whole study
    args.extend(["--study", s(&moved)]);
    ok(&args);
    for f in ["runs.csv", "failures.csv", "summary.csv", "ranking.csv"] {
        assert_eq!(
            fs::read(whole.join(f)).unwrap(),
            fs::read(out.join(f)).unwrap(),
            "{f}"
        );
    }
    // a study file of another study is refused, naming the shard
    let other = b.join("proj/other.toml");
    fs::write(
        &other,
        fs::read_to_string(&moved)
            .unwrap()
            .replace("seed = 2", "seed = 3"),
    )
    .unwrap();
    let mut args2: Vec<&str> = vec!["study", "merge"];
    args2.extend(shards.iter().map(|d| s(d)));
    args2.extend(["--out", s(&out), "--force", "--study", s(&other)]);
    let refused = fractrack(&args2);
    assert!(!refused.status.success());
    let err = String::from_utf8_lossy(&refused.stderr);
    assert!(err.contains("another study"), "{err}");
}

/// A base scenario without `[controller]` under the Pioneer 3-DX profile, the controller axis
/// giving the paper's gains and a tuned table: `warnings.csv` has the paper run's gain
/// warnings (and none for the tuned one), the report and stderr say so.
#[test]
fn a_study_reports_runs_whose_gains_do_not_suit_the_robot() {
    let dir = tempfile::tempdir().unwrap();
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    fs::write(
        dir.path().join("base.toml"),
        "# no [controller]: the axis gives it\n[trajectory]\nkind = \"line\"\n\
         [simulation]\nduration = 8.0\n[limits]\nprofile = \"pioneer-3dx\"\n",
    )
    .unwrap();
    let tuned = root.join("studies/fair/pid.toml");
    let study = dir.path().join("study.toml");
    fs::write(
        &study,
        format!(
            "[study]\nbase = \"base.toml\"\n[grid]\ncontroller = [\"pid\", {}]\n",
            toml::Value::String(s(&tuned).to_owned())
        ),
    )
    .unwrap();
    let out = dir.path().join("out");
    let o = ok(&["study", s(&study), "--out", s(&out)]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(
        fs::read_to_string(out.join("warnings.csv")).unwrap(),
        "run,warning\n0,drive_saturated\n0,off_path\n"
    );
    assert!(
        err.contains("1 runs spent most control steps at the torque limit")
            && err.contains("studies/fair/"),
        "{err}"
    );
    let report = fs::read_to_string(out.join("report.html")).unwrap();
    assert!(
        report.contains("Runs whose gains look unsuited to the robot")
            && report.contains("drive_saturated: run 0")
            && report.contains("off_path: run 0")
            && report.contains("more than 50 % of the control steps"),
        "report"
    );
}

#[test]
fn a_lagged_unicycle_study_ranks_by_rms_cte_and_run_k_writes_fractrack_runs_files() {
    let t = tempfile::tempdir().unwrap();
    fs::write(
        t.path().join("lagged.toml"),
        "[robot]\nmodel = \"lagged-unicycle\"\n[robot.response]\npreset = \"legged\"\n\
         [trajectory]\nkind = \"s_curve\"\n[tracker]\nkind = \"pure-pursuit\"\n\
         [disturbances]\nseed = 2\n",
    )
    .unwrap();
    let file = t.path().join("lagged-study.toml");
    fs::write(
        &file,
        "[study]\nreplicates = 2\nrank_by = \"rms_cte\"\ntimeseries = \"none\"\n\
         base = \"lagged.toml\"\n\
         [grid]\ncontroller = [{ tracker = \"pure-pursuit\" }, { tracker = \"lqr\" }]\n\
         [random]\n\"robot.initial.y\" = { dist = \"uniform\", low = -0.05, high = 0.05 }\n",
    )
    .unwrap();
    let out = t.path().join("out");
    ok(&["study", s(&file), "--out", s(&out)]);
    let ranking = fs::read_to_string(out.join("ranking.csv")).unwrap();
    assert!(
        ranking.lines().next().unwrap().ends_with(",success_rate"),
        "{ranking}"
    );
    assert!(out.join("report.html").is_file());
    let runs = fs::read_to_string(out.join("runs.csv")).unwrap();
    let header: Vec<&str> = runs.lines().next().unwrap().split(',').collect();
    let at = header.iter().position(|h| *h == "rms_cte").unwrap();
    let dir = t.path().join("run1");
    ok(&["study", s(&file), "--run", "1", "--out", s(&dir)]);
    let json = fs::read_to_string(dir.join("metrics.json")).unwrap();
    let pm = fractrack_results::path_metric::read_path_metrics(&json)
        .unwrap()
        .unwrap();
    let row: Vec<&str> = runs.lines().nth(2).unwrap().split(',').collect();
    assert_eq!(row[at].parse::<f64>().unwrap(), pm.rms_cte);
    assert!(dir.join("timeseries.csv").is_file() && dir.join("scenario.toml").is_file());
}
