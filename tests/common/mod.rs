//! What the command-line integration tests share: the binary, a short closed-loop scenario,
//! and small helpers on outputs and directories. (Each test file uses a part of it.)
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// The `fractrack` binary under test.
pub fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_fractrack"))
}

/// `fractrack ARGS…`, run to its end.
pub fn fractrack(args: &[&str]) -> Output {
    bin()
        .args(args)
        .output()
        .expect("the fractrack binary runs")
}

/// `fractrack ARGS…`, which must succeed (else the test fails with its stderr).
#[track_caller]
pub fn ok(args: &[&str]) -> Output {
    let out = fractrack(args);
    assert!(
        out.status.success(),
        "fractrack {}: {}",
        args.join(" "),
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

/// A 0.2 s PID run on the circle: a closed-loop run that writes all three files.
pub const CLOSED: &str = r#"
[trajectory]
kind = "circle"

[controller]
kind = "pid"

[simulation]
duration = 0.2
"#;

/// `fractrack run SCENARIO --out OUT EXTRA…`, to run or spawn.
pub fn run_cmd(scenario: &Path, out: &Path, extra: &[&str]) -> Command {
    let mut c = bin();
    c.arg("run").arg(scenario).arg("--out").arg(out).args(extra);
    c
}

/// Waits, up to 60 s, until a file of `dir` has a name that `found` accepts (a temporary a
/// running command is writing, say).
pub fn wait_for(dir: &Path, found: impl Fn(&str) -> bool) {
    let start = std::time::Instant::now();
    while !names(dir).iter().any(|n| found(n)) {
        assert!(
            start.elapsed().as_secs() < 60,
            "nothing appeared in {}: {:?}",
            dir.display(),
            names(dir)
        );
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
}

/// Writes `text` to `dir/name` and returns the path.
pub fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

/// The command's stderr as text.
pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Fails if the command panicked (a message, or Rust's exit status 101).
pub fn no_panic(o: &Output) {
    let e = stderr(o);
    assert!(
        !e.contains("panicked") && o.status.code() != Some(101),
        "panicked: {e}"
    );
}

/// The names in `dir`, sorted, the manifest of fractrack's own files included.
pub fn names(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

/// [`names`] but for fractrack's bookkeeping: the manifest and the directory's lock file.
pub fn names_but_manifest(dir: &Path) -> Vec<String> {
    let mut v = names(dir);
    v.retain(|n| {
        n != fractrack_results::manifest::MANIFEST_FILE && n != fractrack_results::lock::LOCK_FILE
    });
    v
}

/// The shipped scheduler with every `e_v` term moved to 50…70 m/s, far beyond any velocity
/// error of a run, and each gain's default set to `default`: no rule ever fires.
pub fn idle_fll(default: &str) -> String {
    let mut out = String::new();
    let mut in_e_v = false;
    for line in fractrack_control::builtin::FLL.lines() {
        let t = line.trim_start();
        if t.starts_with("InputVariable:") || t.starts_with("OutputVariable:") {
            in_e_v = t == "InputVariable: e_v";
        }
        if in_e_v && t.starts_with("term:") {
            let name = t.split_whitespace().nth(1).unwrap();
            out.push_str(&format!("  term: {name} Triangle 50 60 70\n"));
        } else if t.starts_with("default:") {
            out.push_str(&format!("  default: {default}\n"));
        } else {
            out.push_str(line);
            out.push('\n');
        }
    }
    out
}
