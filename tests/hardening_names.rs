//! Hardening of the names that reach paths and files (docs/studies.md, "Names"): a study's
//! name cannot put its directory elsewhere, a tuning's name cannot inject TOML into the
//! tables studies read, user text reaches CSV, HTML and the terminal escaped, `tune` checks
//! its outputs before any work, figure file names derived from names are safe and unique, and
//! the study report tells controller files apart by their paths.

use std::fs;
use std::path::Path;

mod common;
use common::{bin, fractrack, ok, stderr};

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

const BASE: &str = "[trajectory]\nkind = \"circle\"\n\n[controller]\nkind = \"pid\"\n\n\
                    [simulation]\nduration = 0.2\n";

/// A one-run study named `name` (a TOML string, as written) with a base beside it.
fn tiny_study(dir: &Path, name_toml: &str) -> std::path::PathBuf {
    fs::write(dir.join("base.toml"), BASE).unwrap();
    let path = dir.join("study.toml");
    fs::write(
        &path,
        format!(
            "[study]\nname = {name_toml}\nbase = \"base.toml\"\ntimeseries = \"none\"\n\n\
             [grid]\ncontroller = [\"pid\"]\n"
        ),
    )
    .unwrap();
    path
}

#[test]
fn a_study_name_cannot_put_its_directory_elsewhere() {
    let root = tempfile::tempdir().unwrap();
    let work = root.path().join("a/b");
    fs::create_dir_all(&work).unwrap();
    for name in [
        "\"x/../../elsewhere\"",
        "\"..\"",
        "\"/tmp/abs\"",
        "'a\\b'",
        "\"a\\u001b[31mred\"",
        "\"a\\nb\"",
    ] {
        let study = tiny_study(&work, name);
        let o = bin()
            .current_dir(&work)
            .args(["study", s(&study)])
            .output()
            .unwrap();
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(1), "{name}: {e}");
        assert!(e.contains("[study] name = "), "{name}: {e}");
        assert!(e.contains("one path component"), "{name}: {e}");
        // the value is quoted with its control characters escaped, on one line
        assert!(!e.contains('\u{1b}'), "{e:?}");
        assert_eq!(e.trim_end().lines().count(), 1, "{e:?}");
    }
    // nothing was written, here or above
    assert!(!root.path().join("elsewhere").exists());
    let mut here: Vec<String> = fs::read_dir(&work)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    here.sort();
    assert_eq!(here, ["base.toml", "study.toml"]);
    // an ordinary name still makes study-<name>
    let study = tiny_study(&work, "\"plain\"");
    let o = bin()
        .current_dir(&work)
        .args(["study", s(&study), "--no-report"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(work.join("study-plain/runs.csv").is_file());
}

/// A tuning file of one controller on one scenario, with a tiny budget.
fn tuning(dir: &Path, name_toml: &str) -> std::path::PathBuf {
    fs::write(dir.join("base.toml"), BASE).unwrap();
    fs::write(
        dir.join("a.toml"),
        "[trajectory]\nkind = \"line\"\n[controller]\nkind = \"pid\"\n\
         [simulation]\nduration = 0.2\n",
    )
    .unwrap();
    let path = dir.join("tune.toml");
    fs::write(
        &path,
        format!(
            "[tune]\nname = {name_toml}\ncontrollers = [\"pid\"]\nbudget = 8\nseed = 1\n\
             base = \"base.toml\"\ntraining = [\"a.toml\"]\nheld_out = [\"a.toml\"]\n"
        ),
    )
    .unwrap();
    path
}

/// Every hostile string at once, as one TOML basic string.
const HOSTILE_TOML: &str = "\"evil\\n[controller]\\nkind = \\\"fopid\\\"\\n# \\\"\\\"\\\" \
                            \\\\ , <script>alert(1)</script> \\u001b[31m\\r\"";

#[test]
fn a_tuning_name_cannot_inject_toml_into_the_tuned_table() {
    let dir = tempfile::tempdir().unwrap();
    let plain = tuning(dir.path(), "\"plain\"");
    let out_plain = dir.path().join("plain");
    ok(&["tune", s(&plain), "--out", s(&out_plain), "--threads", "1"]);
    let evil = tuning(dir.path(), HOSTILE_TOML);
    let out_evil = dir.path().join("evil");
    let o = ok(&["tune", s(&evil), "--out", s(&out_evil), "--threads", "1"]);
    assert!(!stderr(&o).contains('\u{1b}'), "{:?}", stderr(&o));
    let text = fs::read_to_string(out_evil.join("pid.toml")).unwrap();
    // the comments stay comments: every line before the table is one
    let table_at = text.find("[controller]").unwrap();
    assert!(
        text[..table_at].lines().all(|l| l.starts_with('#')),
        "{text}"
    );
    assert!(
        !text.chars().any(|c| c.is_control() && c != '\n'),
        "{text:?}"
    );
    // the table read back is the same table as the plainly named tuning's
    let parsed: toml::Table = toml::from_str(&text).unwrap();
    let plain_parsed: toml::Table =
        toml::from_str(&fs::read_to_string(out_plain.join("pid.toml")).unwrap()).unwrap();
    assert_eq!(parsed, plain_parsed);
    assert_eq!(parsed["controller"]["kind"].as_str(), Some("pid"));
    // the CSV files read back with the header's number of fields
    for f in ["scores.csv", "summary.csv", "convergence.csv"] {
        let mut r = csv::Reader::from_path(out_evil.join(f)).unwrap();
        let n = r.headers().unwrap().len();
        for rec in r.records() {
            assert_eq!(rec.unwrap().len(), n, "{f}");
        }
    }
    // the figure's title is escaped text (no raw markup, no control character)
    let svg = fs::read_to_string(out_evil.join("convergence.svg")).unwrap();
    assert!(!svg.contains("<script>"), "raw markup in the SVG");
    assert!(!svg.contains('\u{1b}'));
}

#[test]
fn tune_checks_its_outputs_before_any_evaluation() {
    let dir = tempfile::tempdir().unwrap();
    let file = tuning(dir.path(), "\"t\"");
    // a directory in the way of a table
    let out = dir.path().join("dir-in-the-way");
    fs::create_dir_all(out.join("pid.toml")).unwrap();
    let o = fractrack(&["tune", s(&file), "--out", s(&out), "--threads", "1"]);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{e}");
    assert!(e.contains("pid.toml"), "{e}");
    assert!(!e.contains("J = "), "tuned before finding out: {e}");
    // a file fractrack did not write
    let out = dir.path().join("foreign");
    fs::create_dir_all(&out).unwrap();
    fs::write(out.join("summary.csv"), "mine\n").unwrap();
    let o = fractrack(&["tune", s(&file), "--out", s(&out), "--threads", "1"]);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{e}");
    assert!(e.contains("summary.csv") && e.contains("--force"), "{e}");
    assert!(!e.contains("J = "), "tuned before finding out: {e}");
    assert_eq!(
        fs::read_to_string(out.join("summary.csv")).unwrap(),
        "mine\n"
    );
    // a directory that takes no new file (where permissions hold: not as root)
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        let out = dir.path().join("read-only");
        fs::create_dir_all(&out).unwrap();
        fs::set_permissions(&out, fs::Permissions::from_mode(0o555)).unwrap();
        let enforced = fs::write(out.join("probe"), "").is_err();
        // as root, permissions do not hold: /proc/self takes no new file either
        let unwritable = if enforced {
            Some(out.clone())
        } else {
            Some(Path::new("/proc/self").to_owned()).filter(|p| p.is_dir())
        };
        if let Some(out) = unwritable {
            let o = fractrack(&["tune", s(&file), "--out", s(&out), "--threads", "1"]);
            let e = stderr(&o);
            assert_eq!(o.status.code(), Some(1), "{e}");
            // refused naming the first file it cannot create there: the directory's lock file
            // (taken first), or an output
            assert!(
                e.contains("pid.toml")
                    || e.contains("cannot lock") && e.contains(".fractrack-lock"),
                "{e}"
            );
            assert!(!e.contains("J = "), "tuned before finding out: {e}");
        }
        fs::set_permissions(&out, fs::Permissions::from_mode(0o755)).unwrap();
    }
}

/// The paper's scheduler with its system and variables renamed.
fn renamed_system(dir: &Path, system: &str, e_v: &str, e_omega: &str) -> std::path::PathBuf {
    let fll = Path::new(env!("CARGO_MANIFEST_DIR")).join("fis/fuzzy-fopidf.fll");
    let text = fs::read_to_string(fll)
        .unwrap()
        .replace("Engine: fuzzy_fopidf", &format!("Engine: {system}"))
        .replace("e_omega", e_omega)
        .replace("e_v", e_v);
    let path = dir.join("renamed.fll");
    fs::write(&path, text).unwrap();
    path
}

#[test]
fn fis_plot_file_names_are_bounded_unique_and_listed() {
    let dir = tempfile::tempdir().unwrap();
    let long = "s".repeat(300);
    let sys = renamed_system(dir.path(), &long, "a.b", "a?b");
    let out = dir.path().join("plots");
    let o = ok(&["fis", "plot", s(&sys), "--out", s(&out)]);
    let listed: Vec<String> = String::from_utf8_lossy(&o.stdout)
        .lines()
        .map(str::to_owned)
        .collect();
    let files: Vec<String> = fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    // one file per figure (nothing drawn over another), each listed, none too long
    assert_eq!(files.len(), listed.len(), "{files:?}\n{listed:?}");
    for f in &files {
        assert!(f.len() <= 104, "{f}");
        assert!(
            listed.iter().any(|l| l.ends_with(f.as_str())),
            "{f} not listed"
        );
    }
    // the names that are not their files' names are mapped to them on stderr
    let e = stderr(&o);
    assert!(e.contains("-mf-a?b\" → "), "{e}");

    // `a.b` and `a_b` are two files
    let sys = renamed_system(dir.path(), "sch", "a.b", "a_b");
    let out = dir.path().join("plots2");
    ok(&["fis", "plot", s(&sys), "--out", s(&out)]);
    assert!(out.join("sch-mf-a.b.svg").is_file() && out.join("sch-mf-a_b.svg").is_file());
}

/// A study of two controller files in `proj`, at the given paths under it.
fn study_of_files(proj: &Path, files: [&str; 2]) -> std::path::PathBuf {
    fs::create_dir_all(proj).unwrap();
    fs::write(proj.join("base.toml"), BASE).unwrap();
    for (f, kp) in files.iter().zip([2.0, 3.0]) {
        let p = proj.join(f);
        fs::create_dir_all(p.parent().unwrap()).unwrap();
        fs::write(&p, format!("[controller]\nkind = \"pid\"\nkp = {kp:?}\n")).unwrap();
    }
    let path = proj.join("study.toml");
    fs::write(
        &path,
        format!(
            "[study]\nname = \"labels\"\nbase = \"base.toml\"\n[grid]\ncontroller = [{}]\n",
            files.map(|f| format!("{:?}", f)).join(", ")
        ),
    )
    .unwrap();
    path
}

#[test]
fn the_study_report_tells_controller_files_apart_by_their_paths() {
    let dir = tempfile::tempdir().unwrap();
    let study = study_of_files(&dir.path().join("p"), ["a/x/pid.toml", "b/x/pid.toml"]);
    let out = dir.path().join("out");
    ok(&["study", s(&study), "--out", s(&out)]);
    let html = fs::read_to_string(out.join("report.html")).unwrap();
    assert!(
        html.contains("a/x/pid") && html.contains("b/x/pid"),
        "labels"
    );
    assert!(!html.contains("x/pid is better than x/pid"));

    // a path holding markup reaches the page escaped
    let study = study_of_files(
        &dir.path().join("q"),
        ["<script>alert(1)</pid.toml", "b/pid.toml"],
    );
    let out = dir.path().join("out2");
    ok(&["study", s(&study), "--out", s(&out)]);
    let html = fs::read_to_string(out.join("report.html")).unwrap();
    assert!(!html.contains("<script>alert"), "raw markup in the report");
    assert!(
        html.contains("&lt;script&gt;alert(1)&lt;/pid"),
        "the label, escaped"
    );
}

/// Every file below `dir`, recursively.
fn all_files(dir: &Path) -> Vec<std::path::PathBuf> {
    let mut out = Vec::new();
    for e in fs::read_dir(dir).unwrap().flatten() {
        let p = e.path();
        if p.is_dir() {
            out.extend(all_files(&p));
        } else {
            out.push(p);
        }
    }
    out
}

#[test]
fn control_characters_of_a_path_never_reach_the_report_or_its_figures_raw() {
    // XML 1.0 allows no ESC: a raw one makes the SVGs unreadable and the page invalid
    let dir = tempfile::tempdir().unwrap();
    let proj = dir.path().join("p");
    study_of_files(&proj, ["ctl/esc\u{1b}[31m.toml", "b/pid.toml"]);
    // (the study file in TOML's own escape: Rust's debug quoting is not TOML)
    let study = proj.join("study.toml");
    fs::write(
        &study,
        "[study]\nname = \"labels\"\nbase = \"base.toml\"\n[grid]\n\
         controller = [\"ctl/esc\\u001b[31m.toml\", \"b/pid.toml\"]\n",
    )
    .unwrap();
    let out = dir.path().join("out");
    ok(&["study", s(&study), "--out", s(&out)]);
    let mut checked = 0;
    for f in all_files(&out) {
        let name = f.to_string_lossy().into_owned();
        if name.ends_with(".html") || name.ends_with(".svg") {
            let bytes = fs::read(&f).unwrap();
            let bad = bytes
                .iter()
                .position(|&b| b < 0x20 && !matches!(b, b'\t' | b'\n' | b'\r'));
            assert!(bad.is_none(), "{name}: control byte at {bad:?}");
            checked += 1;
        }
    }
    assert!(checked > 2, "{checked} pages and figures");
    let html = fs::read_to_string(out.join("report.html")).unwrap();
    assert!(
        html.contains("esc\\u{1b}[31m"),
        "the label shows its ESC written out"
    );
}

#[test]
fn fis_names_reach_csv_quoted_and_the_terminal_escaped() {
    let dir = tempfile::tempdir().unwrap();
    let fll = Path::new(env!("CARGO_MANIFEST_DIR")).join("fis/fuzzy-fopidf.fll");
    let text = fs::read_to_string(&fll).unwrap();
    // an output named with a comma and a quote: the table's header reads back as the name
    let sys = dir.path().join("comma.fll");
    fs::write(&sys, text.replace("k_p", "k,\"p")).unwrap();
    let inputs = dir.path().join("in.csv");
    fs::write(&inputs, "e_v,e_omega\n0.1,0.2\n").unwrap();
    let o = ok(&["fis", "eval", s(&sys), "--inputs", s(&inputs)]);
    let mut r = csv::Reader::from_reader(o.stdout.as_slice());
    let header: Vec<String> = r.headers().unwrap().iter().map(str::to_owned).collect();
    assert_eq!(header, ["e_v", "e_omega", "k,\"p", "k_i", "k_d"]);
    assert_eq!(r.records().next().unwrap().unwrap().len(), 5);
    // a control character in a name is refused, and shown escaped
    let sys = dir.path().join("esc.fll");
    fs::write(&sys, text.replace("e_v", "e\u{1b}[2Jv")).unwrap();
    let o = fractrack(&["fis", "show", s(&sys)]);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{e}");
    assert!(
        e.contains("control characters") && e.contains("\\u{1b}"),
        "{e}"
    );
    assert!(!e.contains('\u{1b}'));
    // a description holding one is shown escaped
    let sys = dir.path().join("desc.fll");
    fs::write(
        &sys,
        text.replace("Fuzzy-FOPIDF gain scheduler", "Fuzzy\u{1b}]0;title\u{7}"),
    )
    .unwrap();
    let o = ok(&["fis", "show", s(&sys)]);
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(!out.contains('\u{1b}') && !out.contains('\u{7}'), "{out:?}");
}

#[test]
fn a_path_holding_line_breaks_or_tabs_stays_on_its_line_of_the_terminal() {
    let dir = tempfile::tempdir().unwrap();
    // a study file that exists, whose error names it, and a scenario that does not
    let study = dir.path().join("n\nl\t.toml");
    fs::write(&study, "[study]\nname = \"a/b\"\n").unwrap();
    let scenario = dir.path().join("x\ny\u{1b}[31m.toml");
    for args in [
        vec!["study", s(&study)],
        vec!["run", s(&scenario), "--out", s(&dir.path().join("o"))],
    ] {
        let o = fractrack(&args);
        assert!(!o.status.success());
        let e = stderr(&o);
        assert!(
            !e.contains("n\nl")
                && !e.contains("x\ny")
                && !e.contains('\t')
                && !e.contains('\u{1b}'),
            "{e:?}"
        );
        assert!(e.contains("\\u{a}"), "{e:?}");
    }
}
