//! Hardening of the command-line readers: bounded input, errors at the file's line, no
//! non-finite input evaluated silently.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_fractrack"))
}

fn fis() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("fis/fuzzy-fopidf.fll")
}

fn eval(inputs: &Path) -> Output {
    bin()
        .args(["fis", "eval"])
        .arg(fis())
        .arg("--inputs")
        .arg(inputs)
        .output()
        .unwrap()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

#[cfg(unix)]
#[test]
fn endless_inputs_are_refused_naming_the_file_and_line() {
    let o = eval(Path::new("/dev/zero"));
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{e}");
    assert!(
        e.contains("/dev/zero: line 1: longer than 65536 bytes"),
        "{e}"
    );
    let o = bin()
        .args(["frac", "apply", "--operator", "integral", "--order", "0.5"])
        .args(["--input", "/dev/zero"])
        .output()
        .unwrap();
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{e}");
    assert!(
        e.contains("/dev/zero: line 1: longer than 65536 bytes"),
        "{e}"
    );
}

#[test]
fn fis_eval_names_the_files_line_after_blank_lines_and_refuses_infinite_inputs() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("in.csv");
    std::fs::write(&p, "e_v,e_omega\n0.1,0.2\n\n\n0.3,1e309\n").unwrap();
    let o = eval(&p);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{e}");
    assert!(o.stdout.is_empty());
    assert!(
        e.contains("in.csv: line 5, column `e_omega`: `1e309` is not a finite number"),
        "{e}"
    );
}

#[test]
fn control_characters_of_a_csv_header_reach_stderr_escaped() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("in.csv");
    std::fs::write(&p, "e_v,e_omega,\u{1b}]0;title\u{7}\u{0}\n0,0,0\n").unwrap();
    let o = eval(&p);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{e}");
    assert!(e.contains("\\u{1b}]0;title\\u{7}\\u{0}"), "{e}");
    assert!(!e.chars().any(|c| c.is_control() && c != '\n'), "{e:?}");
}

#[test]
fn frac_apply_with_an_overflowing_time_span_names_the_input() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("in.csv");
    std::fs::write(&p, "t,u\n0,1\n1e308,1\n").unwrap();
    let o = bin()
        .args(["frac", "apply", "--operator", "integral", "--order", "0.5"])
        .arg("--input")
        .arg(&p)
        .output()
        .unwrap();
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{e}");
    assert!(
        e.contains("in.csv: the time span (2 rows × dt = 1e308 s) is not finite"),
        "{e}"
    );
    assert!(!e.contains("horizon"), "{e}");
}
