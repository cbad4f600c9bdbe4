//! The study report (docs/studies.md §2, "What the report contains"): its sentences carry the
//! numbers of ranking.csv and summary.csv, its sections appear when the data allows them
//! (a torque limit, 20 or more replicates, the paper's four controllers), one replicate says
//! that there are no intervals, failed runs are listed, and the report is the same bytes
//! whether the study ran whole or in shards merged.

use std::fs;
use std::path::{Path, PathBuf};

mod common;
use common::{fractrack, ok};

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

const BASE: &str = r#"
[trajectory]
kind = "circle"

[controller]
kind = "pid"

[simulation]
duration = 0.3

[disturbances.measurement_noise]
x = 0.001
"#;

/// The four paper controllers on the circle with a torque limit, `replicates` replicates,
/// a random mass from `mass_low` (below 0 some runs fail) to 12 kg and a random initial
/// offset.
fn study(
    dir: &Path,
    replicates: u32,
    timeseries: &str,
    controllers: &str,
    mass_low: f64,
) -> PathBuf {
    fs::write(dir.join("base.toml"), BASE).unwrap();
    let text = format!(
        r#"[study]
name = "report"
seed = 11
replicates = {replicates}
timeseries = "{timeseries}"
base = "base.toml"

[grid]
controller = [{controllers}]
"controller.torque_limit" = [3.0]

[random]
"robot.initial.y" = {{ dist = "normal", mean = 0.0, sd = 0.02 }}
"robot.mass" = {{ dist = "uniform", low = {mass_low:?}, high = 12.0 }}
"#
    );
    let path = dir.join("study.toml");
    fs::write(&path, text).unwrap();
    path
}

const FOUR: &str = r#""pid", "fopid", "fuzzy-pid", "fuzzy-fopidf""#;

/// The rows of a CSV file as maps from header to field.
fn rows(path: &Path) -> Vec<Vec<(String, String)>> {
    let mut r = csv::Reader::from_path(path).unwrap();
    let header: Vec<String> = r.headers().unwrap().iter().map(str::to_owned).collect();
    r.records()
        .map(|rec| {
            let rec = rec.unwrap();
            header
                .iter()
                .cloned()
                .zip(rec.iter().map(str::to_owned))
                .collect()
        })
        .collect()
}

fn field<'a>(row: &'a [(String, String)], key: &str) -> &'a str {
    row.iter()
        .find(|(k, _)| k == key)
        .map(|(_, v)| v.as_str())
        .unwrap_or_else(|| panic!("no column {key}"))
}

fn num(row: &[(String, String)], key: &str) -> f64 {
    field(row, key).parse().unwrap()
}

/// Written independently of the report's code: a number with the decimals that show the
/// interval's half-width to one significant digit and the mean to two, `−` for minus.
fn fixed(v: f64, mean: f64, low: f64, high: f64) -> String {
    let half = 0.5 * (high - low).abs();
    let d = (-half.log10().floor())
        .max(1.0 - mean.abs().log10().floor())
        .clamp(0.0, 12.0) as usize;
    format!("{v:.d$}").replace('-', "−")
}

/// The page's text with HTML's escapes undone.
fn unescape(html: &str) -> String {
    html.replace("&lt;", "<")
        .replace("&gt;", ">")
        .replace("&quot;", "\"")
        .replace("&#39;", "'")
        .replace("&amp;", "&")
}

fn label(name: &str) -> &str {
    match name {
        "pid" => "PID",
        "fopid" => "FOPID",
        "fuzzy-pid" => "Fuzzy-PID",
        "fuzzy-fopidf" => "Fuzzy-FOPIDF",
        other => other,
    }
}

/// Every file under `dir/figures` and `dir/report.html`, relative path → bytes.
fn report_tree(dir: &Path) -> Vec<(String, Vec<u8>)> {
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
    let mut out = vec![(
        "report.html".to_owned(),
        fs::read(dir.join("report.html")).unwrap(),
    )];
    walk(dir, &dir.join("figures"), &mut out);
    out.sort();
    out
}

#[test]
fn the_report_states_the_ranking_in_words_with_the_tables_numbers() {
    let t = tempfile::tempdir().unwrap();
    let file = study(t.path(), 20, "representative", FOUR, -2.0);
    let whole = t.path().join("whole");
    ok(&["study", s(&file), "--out", s(&whole)]);
    let html = unescape(&fs::read_to_string(whole.join("report.html")).unwrap());

    // failures are listed
    let failures = rows(&whole.join("failures.csv"));
    assert!(!failures.is_empty(), "the study should have failed runs");
    assert!(
        html.contains(&format!(
            "{} run(s) diverged or failed (failures.csv)",
            failures.len()
        )),
        "failures"
    );

    // one sentence per controller against the best, with ranking.csv's numbers
    let ranking = rows(&whole.join("ranking.csv"));
    let runs = rows(&whole.join("runs.csv"));
    let best = ranking
        .iter()
        .find(|r| field(r, "mean_diff_vs_best") == "0" && field(r, "wilcoxon_p").is_empty())
        .expect("a best row");
    let best_name = field(best, "controller");
    let iae = |name: &str, rep: &str| -> Option<f64> {
        runs.iter()
            .find(|r| field(r, "controller") == name && field(r, "replicate") == rep)
            .filter(|r| field(r, "status") == "ok")
            .and_then(|r| field(r, "iae").parse::<f64>().ok())
    };
    let mut checked = 0;
    for r in ranking.iter().filter(|r| !std::ptr::eq(*r, best)) {
        let name = field(r, "controller");
        let (d, lo, hi) = (
            num(r, "mean_diff_vs_best"),
            num(r, "diff_ci95_low"),
            num(r, "diff_ci95_high"),
        );
        let p = num(r, "wilcoxon_p_holm");
        let pairs: Vec<(f64, f64)> = (0..20)
            .filter_map(|k| {
                let k = k.to_string();
                Some((iae(best_name, &k)?, iae(name, &k)?))
            })
            .collect();
        let better = pairs.iter().filter(|(b, o)| b < o).count();
        let share = format!("{:.0} %", 100.0 * better as f64 / pairs.len() as f64);
        let p_text = if p < 0.001 {
            "p < 0.001".to_owned()
        } else {
            format!("p = {p:.3}")
        };
        let (b, o) = (label(best_name), label(name));
        let sentence = format!(
            "{b} is better than {o} on circle in {share} of {} replicates; mean IAE difference \
             ({b} − {o}) {} m·s, 95 % CI [{}, {}], {p_text} (Wilcoxon, Holm-adjusted): ",
            pairs.len(),
            fixed(-d, d, lo, hi),
            fixed(-hi, d, lo, hi),
            fixed(-lo, d, lo, hi),
        );
        assert!(
            html.contains(&sentence),
            "missing sentence:\n{sentence}\nin the report's list:\n{}",
            html.lines()
                .filter(|l| l.contains("is better than"))
                .collect::<Vec<_>>()
                .join("\n")
        );
        let supported = p < 0.05 && (hi < 0.0 || lo > 0.0);
        let verdict = if supported {
            format!("{sentence}a difference this data supports.")
        } else {
            format!("{sentence}{b} is not distinguishable from {o} with this data.")
        };
        assert!(html.contains(&verdict), "{verdict}");
        checked += 1;
    }
    assert_eq!(checked, 3);

    // the sections the data allows
    for section in [
        "<h2>The paper's claims under these conditions</h2>",
        "<h3>Distribution of IAE over the replicates</h3>",
        "<h3>Torque used against the limit</h3>",
        "<h3>The worst 5 % of runs by IAE</h3>",
        "<h3>The paper's claims here</h3>",
        "<h3>Representative runs: each controller's median run by IAE</h3>",
    ] {
        assert!(html.contains(section), "{section}");
    }
    // the 95 % percentile of each controller is summary.csv's
    for r in rows(&whole.join("summary.csv"))
        .iter()
        .filter(|r| field(r, "metric") == "iae")
    {
        let p95: f64 = num(r, "p95");
        let text = format!(
            "{}: 95 % of its ok runs have IAE ≤ {}",
            label(field(r, "controller")),
            fractrack_report::format_value(p95).replace('-', "−")
        );
        assert!(html.contains(&text), "{text}");
    }
    assert!(!html.contains("NaN"), "a NaN reached the page");
    for stem in [
        "iae-box",
        "iae-ecdf",
        "circle-path",
        "circle-error",
        "circle-torque",
    ] {
        for ext in ["svg", "png"] {
            let p = whole
                .join("figures")
                .join("g0")
                .join(format!("{stem}.{ext}"));
            assert!(p.is_file(), "{}", p.display());
        }
    }
    // self-contained: nothing loaded from elsewhere
    let raw = fs::read_to_string(whole.join("report.html")).unwrap();
    for bad in ["<script", "<link", "<img", "http://", "https://"] {
        assert!(!raw.contains(bad), "{bad}");
    }

    // two shards merged: the same report, byte for byte
    let shards: Vec<PathBuf> = (0..2).map(|k| t.path().join(format!("s{k}"))).collect();
    for (k, d) in shards.iter().enumerate() {
        ok(&[
            "study",
            s(&file),
            "--shard",
            &format!("{k}/2"),
            "--out",
            s(d),
        ]);
        assert!(!d.join("report.html").exists(), "a shard has no report");
    }
    let merged = t.path().join("merged");
    ok(&[
        "study",
        "merge",
        s(&shards[0]),
        s(&shards[1]),
        "--out",
        s(&merged),
    ]);
    assert!(
        report_tree(&merged) == report_tree(&whole),
        "merged report differs"
    );

    // --no-report
    let bare = t.path().join("bare");
    ok(&["study", s(&file), "--out", s(&bare), "--no-report"]);
    assert!(bare.join("ranking.csv").is_file());
    assert!(!bare.join("report.html").exists());
    assert!(!bare.join("figures").exists());
    // a report.html that fractrack did not write stops the study before any run
    fs::write(bare.join("report.html"), "mine").unwrap();
    fs::remove_file(bare.join("runs.csv")).unwrap();
    let refused = fractrack(&["study", s(&file), "--out", s(&bare)]);
    assert!(!refused.status.success());
    let err = String::from_utf8_lossy(&refused.stderr);
    assert!(err.contains("report.html"), "{err}");
    assert!(!bare.join("runs.csv").exists(), "a run started");
    assert_eq!(
        fs::read_to_string(bare.join("report.html")).unwrap(),
        "mine"
    );
    // an earlier report of fractrack's goes when the study is re-run without one
    ok(&["study", s(&file), "--out", s(&merged), "--no-report"]);
    assert!(!merged.join("report.html").exists());
}

#[test]
fn one_replicate_says_there_is_no_interval_and_draws_the_papers_figures() {
    let t = tempfile::tempdir().unwrap();
    let file = study(t.path(), 1, "all", r#""pid", "fuzzy-fopidf""#, 9.0);
    let out = t.path().join("out");
    ok(&["study", s(&file), "--out", s(&out)]);
    let html = unescape(&fs::read_to_string(out.join("report.html")).unwrap());
    assert!(html.contains("One replicate per cell:</b> there are no intervals and no tests"));
    assert!(html.contains("One replicate: no interval and no test"));
    assert!(html.contains("<h3>The paper's figures (the one replicate)</h3>"));
    // no distribution, no worst 5 %, no claims (two of the paper's four controllers)
    for absent in ["Distribution of", "The worst 5 %", "The paper's claims"] {
        assert!(!html.contains(absent), "{absent}");
    }
    for stem in ["path", "x", "y", "error", "torque", "gains"] {
        let p = out
            .join("figures")
            .join("g0")
            .join(format!("circle-{stem}.svg"));
        assert!(p.is_file(), "{}", p.display());
    }
}

#[test]
fn a_drive_limit_is_the_limit_and_no_time_series_says_how_to_get_one() {
    let t = tempfile::tempdir().unwrap();
    fs::write(t.path().join("base.toml"), BASE).unwrap();
    let file = t.path().join("drive.toml");
    fs::write(
        &file,
        r#"[study]
name = "drive"
replicates = 2
timeseries = "none"
base = "base.toml"

[grid]
controller = ["pid", "fuzzy-fopidf"]
"limits.torque_max" = [2.5]
"#,
    )
    .unwrap();
    let out = t.path().join("out");
    ok(&["study", s(&file), "--out", s(&out)]);
    let html = unescape(&fs::read_to_string(out.join("report.html")).unwrap());
    assert!(html.contains("<h3>Torque used against the limit</h3>"));
    assert!(
        html.contains("PID: the commanded torque reaches the 2.500 N·m limit in "),
        "{}",
        html.lines()
            .filter(|l| l.contains("commanded torque"))
            .collect::<Vec<_>>()
            .join("\n")
    );
    assert!(html.contains("No time series of these runs in this directory"));
    assert!(html.contains("fractrack study STUDY.toml --run K"));
    // two replicates: intervals, a distribution, but no worst 5 %
    assert!(html.contains("Distribution of IAE"));
    assert!(!html.contains("The worst 5 %"));
}

#[test]
fn controller_files_are_named_by_their_stem_and_their_kind_checks_the_claims() {
    let t = tempfile::tempdir().unwrap();
    fs::write(t.path().join("base.toml"), BASE).unwrap();
    for dir in ["tuned", "other"] {
        fs::create_dir_all(t.path().join(dir)).unwrap();
    }
    fs::write(
        t.path().join("tuned/pid.toml"),
        "[controller]\nkind = \"pid\"\ntorque_limit = 2.0\n",
    )
    .unwrap();
    fs::write(
        t.path().join("other/pid.toml"),
        "[controller]\nkind = \"pid\"\n",
    )
    .unwrap();
    let file = t.path().join("files.toml");
    fs::write(
        &file,
        r#"[study]
name = "files"
replicates = 2
timeseries = "none"
base = "base.toml"

[grid]
controller = ["tuned/pid.toml", "other/pid.toml", "fopid"]
"#,
    )
    .unwrap();
    let out = t.path().join("out");
    ok(&["study", s(&file), "--out", s(&out)]);
    let html = unescape(&fs::read_to_string(out.join("report.html")).unwrap());
    // the same stem twice: named with their folder; the limit of one of them is shown
    assert!(html.contains(">tuned/pid</td>"), "tuned/pid");
    assert!(html.contains(">other/pid</td>"), "other/pid");
    assert!(html.contains("tuned/pid: the commanded torque reaches the 2.000 N·m limit"));
    assert!(html.contains("<td>other/pid</td><td>none</td>"));
    // two replicates cannot reach p < 0.05
    assert!(html.contains("2 replicates:</b> the smallest two-sided exact signed-rank p-value"));
    // two runs of kind pid: not the paper's four controllers, no claims
    assert!(!html.contains("The paper's claims"));
}

#[test]
fn a_rank_by_metric_that_is_never_reached_ranks_nothing_and_says_so() {
    let t = tempfile::tempdir().unwrap();
    fs::write(t.path().join("base.toml"), BASE).unwrap();
    let file = t.path().join("never.toml");
    // 0.3 s from the circle's offset start: the error never settles within 1 cm
    fs::write(
        &file,
        r#"[study]
name = "never"
replicates = 3
rank_by = "convergence_time_1cm"
timeseries = "none"
base = "base.toml"

[grid]
controller = ["pid", "fopid"]
"#,
    )
    .unwrap();
    let out = t.path().join("out");
    ok(&["study", s(&file), "--out", s(&out)]);
    let summary = rows(&out.join("summary.csv"));
    assert!(
        summary
            .iter()
            .filter(|r| field(r, "metric") == "convergence_time_1cm")
            .all(|r| field(r, "n") == "0")
    );
    let html = unescape(&fs::read_to_string(out.join("report.html")).unwrap());
    assert!(
        html.contains("No run of this group is ok with a value of t conv. 1 cm: nothing to rank.")
    );
    assert!(!html.contains("is better than"));
    assert!(!html.contains("NaN"));
}

/// A two-controller study of three replicates in `dir`, its scenario's `timeseries_format`
/// `format` (none: the default, CSV), run with `extra` arguments; its output directory.
fn formatted_study(dir: &Path, format: Option<&str>, extra: &[&str]) -> PathBuf {
    fs::create_dir_all(dir).unwrap();
    let key = format.map_or(String::new(), |f| format!("timeseries_format = \"{f}\"\n"));
    let base = BASE.replace(
        "[simulation]\nduration = 0.3\n",
        &format!("[simulation]\nduration = 0.3\n{key}"),
    );
    fs::write(dir.join("base.toml"), base).unwrap();
    let file = dir.join("study.toml");
    fs::write(
        &file,
        "[study]\nname = \"fmt\"\nreplicates = 3\ntimeseries = \"representative\"\n\
         base = \"base.toml\"\n\n[grid]\ncontroller = [\"pid\", \"fuzzy-pid\"]\n",
    )
    .unwrap();
    let out = dir.join("out");
    let mut args = vec!["study", s(&file), "--out", s(&out)];
    args.extend_from_slice(extra);
    ok(&args);
    out
}

/// The representative runs' directories of a study's output.
fn representative_dirs(out: &Path) -> Vec<PathBuf> {
    let mut dirs: Vec<PathBuf> = fs::read_dir(out.join("runs"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    dirs.sort();
    assert_eq!(dirs.len(), 2, "one representative run per controller");
    dirs
}

#[test]
fn representative_runs_in_parquet_and_mcap_are_drawn_like_csv_ones() {
    let t = tempfile::tempdir().unwrap();
    let mut drawn = Vec::new();
    for (format, file) in [
        ("csv", "timeseries.csv"),
        ("parquet", "timeseries.parquet"),
        ("mcap", "run.mcap"),
    ] {
        let out = formatted_study(&t.path().join(format), Some(format), &[]);
        for rep in representative_dirs(&out) {
            assert!(rep.join(file).is_file(), "{}", rep.display());
        }
        let html = fs::read_to_string(out.join("report.html")).unwrap();
        assert!(!html.contains("Without a time series"), "{format}");
        assert!(!html.contains("No time series of these runs"), "{format}");
        let svg = fs::read(out.join("figures/g0/circle-path.svg")).unwrap();
        drawn.push((format, svg));
    }
    // the same samples, read from any format: the same figure
    for (format, svg) in &drawn[1..] {
        assert!(
            *svg == drawn[0].1,
            "the {format} runs are drawn differently"
        );
    }
}

/// `fractrack study … --format mcap`: the representative runs are `run.mcap` files (and
/// nothing else), and the report draws them as it draws the CSV runs of the same study.
#[test]
fn a_study_run_with_format_mcap_reports_its_representative_runs() {
    let t = tempfile::tempdir().unwrap();
    let csv = formatted_study(&t.path().join("csv"), None, &[]);
    let mcap = formatted_study(&t.path().join("mcap"), None, &["--format", "mcap"]);
    for rep in representative_dirs(&mcap) {
        assert!(rep.join("run.mcap").is_file(), "{}", rep.display());
        assert!(!rep.join("timeseries.csv").exists(), "{}", rep.display());
        let scenario = fs::read_to_string(rep.join("scenario.toml")).unwrap();
        assert!(
            scenario.contains("timeseries_format = \"mcap\""),
            "{scenario}"
        );
    }
    let html = fs::read_to_string(mcap.join("report.html")).unwrap();
    assert!(!html.contains("Without a time series"), "{html}");
    for fig in ["circle-path.svg", "circle-error.svg", "circle-torque.svg"] {
        assert!(
            fs::read(csv.join("figures/g0").join(fig)).unwrap()
                == fs::read(mcap.join("figures/g0").join(fig)).unwrap(),
            "{fig} differs between the CSV and the MCAP runs"
        );
    }
}

/// A study whose scenario says `timeseries_format = "mcap"`, run in two shards and merged:
/// the representative runs are re-run as `run.mcap` (not CSV), byte for byte the whole
/// study's, and the report is the whole study's.
#[test]
fn merged_shards_of_an_mcap_study_write_its_representative_runs_as_mcap() {
    let t = tempfile::tempdir().unwrap();
    let whole = formatted_study(&t.path().join("whole"), Some("mcap"), &[]);
    let file = t.path().join("whole/study.toml");
    let shards: Vec<PathBuf> = (0..2).map(|k| t.path().join(format!("s{k}"))).collect();
    for (k, d) in shards.iter().enumerate() {
        ok(&[
            "study",
            s(&file),
            "--shard",
            &format!("{k}/2"),
            "--out",
            s(d),
        ]);
    }
    let merged = t.path().join("merged");
    ok(&[
        "study",
        "merge",
        s(&shards[0]),
        s(&shards[1]),
        "--out",
        s(&merged),
    ]);
    for rep in representative_dirs(&whole) {
        let name = rep.file_name().unwrap();
        let twin = merged.join("runs").join(name);
        assert!(!twin.join("timeseries.csv").exists(), "{}", twin.display());
        assert!(
            fs::read(rep.join("run.mcap")).unwrap() == fs::read(twin.join("run.mcap")).unwrap(),
            "{}",
            twin.display()
        );
    }
    assert!(
        report_tree(&merged) == report_tree(&whole),
        "merged report differs"
    );
}

#[test]
fn identical_replicates_are_called_deterministic_not_supported() {
    // a new user's study: 4 replicates, nothing drawn (no [random] keys, no noise)
    let t = tempfile::tempdir().unwrap();
    fs::write(
        t.path().join("base.toml"),
        "[trajectory]\nkind = \"circle\"\n\n[controller]\nkind = \"pid\"\n\n[simulation]\nduration = 0.3\n",
    )
    .unwrap();
    let file = t.path().join("same.toml");
    fs::write(
        &file,
        "[study]\nname = \"same\"\nreplicates = 4\ntimeseries = \"none\"\nbase = \"base.toml\"\n\n\
         [grid]\ncontroller = [\"pid\", \"fopid\"]\n",
    )
    .unwrap();
    let out = t.path().join("out");
    ok(&["study", s(&file), "--out", s(&out)]);
    // the premise: every replicate of a controller has the same IAE
    let runs = rows(&out.join("runs.csv"));
    for name in ["pid", "fopid"] {
        let iae: Vec<&str> = runs
            .iter()
            .filter(|r| field(r, "controller") == name)
            .map(|r| field(r, "iae"))
            .collect();
        assert_eq!(iae.len(), 4);
        assert!(iae.iter().all(|v| *v == iae[0]), "{name}: {iae:?}");
    }
    // the tables keep scipy's numbers: a p-value of four tied differences
    let ranking = rows(&out.join("ranking.csv"));
    assert!(ranking.iter().any(|r| !field(r, "wilcoxon_p").is_empty()));
    let html = unescape(&fs::read_to_string(out.join("report.html")).unwrap());
    assert!(
        html.contains("<b>The replicates are identical</b> — no uncertainty was drawn"),
        "the note"
    );
    let sentence = html
        .lines()
        .find(|l| l.contains("in each of 4 replicates"))
        .unwrap_or_else(|| panic!("no sentence for the comparison in\n{html}"));
    assert!(
        sentence.ends_with(
            "the replicates are identical — no uncertainty was drawn; the difference is \
             deterministic, not a statistical finding.</li>"
        ),
        "{sentence}"
    );
    for claim in [
        "a difference this data supports",
        "Holm-adjusted):",
        "4 replicates:</b>",
    ] {
        assert!(!html.contains(claim), "{claim}");
    }
}
