//! End-to-end tests of `fractrack fis eval | show | convert`.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_fractrack"))
}

fn shipped(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("fis").join(name)
}

fn run(args: &[&str]) -> Output {
    bin().args(args).output().expect("run fractrack")
}

/// `fractrack fis eval SYSTEM --inputs INPUTS EXTRA…`.
fn eval(system: &Path, inputs: &Path, extra: &[&str]) -> Output {
    bin()
        .args(["fis", "eval"])
        .arg(system)
        .arg("--inputs")
        .arg(inputs)
        .args(extra)
        .output()
        .expect("run fractrack")
}

fn text(o: &[u8]) -> String {
    String::from_utf8_lossy(o).into_owned()
}

fn write(dir: &Path, name: &str, content: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, content).unwrap();
    p
}

/// Parses the CSV printed by `eval` into (header, rows).
fn table(stdout: &str) -> (Vec<String>, Vec<Vec<f64>>) {
    let mut lines = stdout.lines();
    let header = lines
        .next()
        .unwrap()
        .split(',')
        .map(str::to_string)
        .collect();
    let rows = lines
        .map(|l| l.split(',').map(|v| v.parse::<f64>().unwrap()).collect())
        .collect();
    (header, rows)
}

#[test]
fn eval_prints_inputs_then_outputs_in_the_systems_order() {
    let dir = tempfile::tempdir().unwrap();
    // columns in another order than the system's inputs
    let inputs = write(dir.path(), "in.csv", "e_omega,e_v\n0,0\n-5,-3\n2,1\n");
    for system in ["fuzzy-fopidf.fll", "fuzzy-fopidf.fis"] {
        let sys = shipped(system);
        let o = eval(&sys, &inputs, &[]);
        assert!(o.status.success(), "{}", text(&o.stderr));
        let (header, rows) = table(&text(&o.stdout));
        assert_eq!(header, ["e_v", "e_omega", "k_p", "k_i", "k_d"]);
        assert_eq!(rows.len(), 3);
        // at the origin only Z/Z/Z fires: the Z peaks, Table III's PID gains
        let r = &rows[0];
        assert_eq!(&r[..2], &[0.0, 0.0]);
        assert!(
            (r[2] - 10.0).abs() < 1e-12
                && (r[3] - 1.5).abs() < 1e-12
                && (r[4] - 0.35).abs() < 1e-12
        );
        // far beyond the ranges: the shoulders give NG/NG/PG, centroids 20/12, 3/12, 0.7·11/12
        let r = &rows[1];
        assert_eq!(&r[..2], &[-3.0, -5.0]);
        assert!((r[2] - 20.0 / 12.0).abs() < 1e-12, "{r:?}");
        assert!((r[3] - 0.25).abs() < 1e-12, "{r:?}");
        assert!((r[4] - 0.7 * 11.0 / 12.0).abs() < 1e-12, "{r:?}");
    }
}

#[test]
fn eval_sampled_centroids_on_request() {
    let dir = tempfile::tempdir().unwrap();
    let inputs = write(dir.path(), "in.csv", "e_v,e_omega\n0.37,-0.7\n");
    let sys = shipped("fuzzy-fopidf.fll");
    let mut got = Vec::new();
    for mode in [
        "exact",
        "fuzzylite",
        "fuzzylite:1000",
        "matlab",
        "matlab:101",
    ] {
        let o = eval(&sys, &inputs, &["--centroid", mode]);
        assert!(o.status.success(), "{mode}: {}", text(&o.stderr));
        got.push(table(&text(&o.stdout)).1[0][2]);
    }
    // the file states Centroid 1000: `fuzzylite` and `fuzzylite:1000` agree; so do the
    // two MATLAB spellings; sampling moves the value away from the exact one
    assert_eq!(got[1], got[2]);
    assert_eq!(got[3], got[4]);
    assert!(got[0] != got[1] && got[0] != got[3], "{got:?}");
    assert!((got[0] - got[1]).abs() < 1e-3 * 20.0 && (got[0] - got[3]).abs() < 1e-2 * 20.0);
    let o = eval(&sys, &inputs, &["--centroid", "simpson"]);
    assert!(!o.status.success());
    assert!(text(&o.stderr).contains("simpson"), "{}", text(&o.stderr));
}

#[test]
fn eval_refuses_bad_inputs_naming_them() {
    let dir = tempfile::tempdir().unwrap();
    let sys = shipped("fuzzy-fopidf.fll");
    let cases = [
        ("e_v\n0\n", "lacks input variable(s) `e_omega`"),
        (
            "e_v,e_omega,speed\n0,0,1\n",
            "`speed` are not input variables",
        ),
        (
            "e_v,e_omega\n0,zero\n",
            "line 2, column `e_omega`: `zero` is not a number",
        ),
        (
            "e_v,e_omega\n0,0\nnan,0\n",
            "line 3, column `e_v`: NaN input",
        ),
        ("e_v,e_v,e_omega\n0,0,0\n", "column `e_v` appears twice"),
        ("e_v,e_omega\n0,0,7\n", "line 2"),
    ];
    for (k, (csv, want)) in cases.iter().enumerate() {
        let p = write(dir.path(), &format!("bad{k}.csv"), csv);
        let o = eval(&sys, &p, &[]);
        assert!(!o.status.success(), "case {k} succeeded");
        let err = text(&o.stderr);
        assert!(err.contains(want), "case {k}: {err}");
        assert!(
            err.contains(&format!("bad{k}.csv")),
            "case {k} does not name the file: {err}"
        );
    }
    let o = eval(&sys, Path::new("/nonexistent/in.csv"), &[]);
    assert!(!o.status.success());
    assert!(text(&o.stderr).contains("/nonexistent/in.csv"));
}

#[test]
fn eval_prints_nan_when_no_rule_fires_and_says_so() {
    let dir = tempfile::tempdir().unwrap();
    let sys = write(
        dir.path(),
        "gap.fll",
        "Engine: gap\nInputVariable: x\n  range: 0 1\n  term: low Triangle 0 0.25 0.5\n\
         OutputVariable: y\n  range: 0 1\n  aggregation: Maximum\n  defuzzifier: Centroid 100\n\
           default: nan\n  term: a Triangle 0 0.5 1\n\
         RuleBlock: r\n  conjunction: Minimum\n  implication: Minimum\n  rule: if x is low then y is a\n",
    );
    let inputs = write(dir.path(), "in.csv", "x\n0.25\n0.9\n");
    let o = eval(&sys, &inputs, &[]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let out = text(&o.stdout);
    assert_eq!(out.lines().nth(2), Some("0.9,nan"), "{out}");
    assert!(
        text(&o.stderr).contains("output `y`: no rule fired in 1 row"),
        "{}",
        text(&o.stderr)
    );
}

#[test]
fn show_lists_variables_terms_and_rules() {
    let sys = shipped("fuzzy-fopidf.fll");
    let o = run(&["fis", "show", sys.to_str().unwrap()]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let s = text(&o.stdout);
    for want in [
        "System fuzzy_fopidf",
        "e_v  range [-1, 1]",
        "e_omega  range [-2, 2]",
        "NG = Trapezoid -inf -inf -1 -0.5",
        "k_d  range [0, 0.7]  defuzzifier Centroid (exact)",
        "PG = Triangle 0.525 0.7 0.875",
        "and Minimum, or Maximum, implication Minimum, activation General",
        "(25 rules)",
        " 25. if e_v is PG and e_omega is PG then k_p is PG and k_i is PG and k_d is NG",
    ] {
        assert!(s.contains(want), "missing {want:?} in\n{s}");
    }
}

#[test]
fn convert_between_formats_keeps_the_system() {
    let dir = tempfile::tempdir().unwrap();
    let fll = shipped("fuzzy-fopidf.fll");
    let fis = dir.path().join("s.fis");
    let fcl = dir.path().join("s.fcl");
    let back = dir.path().join("s.fll");
    for (from, to) in [(&fll, &fis), (&fis, &fcl), (&fcl, &back)] {
        let o = run(&[
            "fis",
            "convert",
            from.to_str().unwrap(),
            to.to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{}", text(&o.stderr));
    }
    assert!(std::fs::read_to_string(&fis).unwrap().contains("[Rules]"));
    assert!(
        std::fs::read_to_string(&fcl)
            .unwrap()
            .contains("END_FUNCTION_BLOCK")
    );
    let inputs = write(
        dir.path(),
        "in.csv",
        "e_v,e_omega\n-1.2,2.5\n-0.3,0.2\n0.25,-1.5\n0.9,1.3\n",
    );
    let outputs: Vec<String> = [&fll, &fis, &fcl, &back]
        .iter()
        .map(|s| {
            let o = eval(s, &inputs, &[]);
            assert!(o.status.success(), "{}", text(&o.stderr));
            text(&o.stdout)
        })
        .collect();
    for o in &outputs[1..] {
        assert_eq!(o, &outputs[0]);
    }
}

#[test]
fn bad_system_files_are_reported_with_file_and_line() {
    let dir = tempfile::tempdir().unwrap();
    let broken = write(
        dir.path(),
        "broken.fll",
        "Engine: e\nInputVariable: x\n  range: 0 1\n  term: a Triangle 0 0.5\n",
    );
    let o = run(&["fis", "show", broken.to_str().unwrap()]);
    assert!(!o.status.success());
    let err = text(&o.stderr);
    assert!(err.contains("broken.fll:4"), "{err}");
    assert!(err.contains("Triangle"), "{err}");

    let o = run(&["fis", "show", "system.json"]);
    assert!(!o.status.success());
    assert!(text(&o.stderr).contains("expected .fll, .fis or .fcl"));

    // a chained system cannot be written as FIS
    let chained = write(
        dir.path(),
        "chained.fll",
        "Engine: c\nInputVariable: x\n  range: 0 1\n  term: a Triangle 0 0.5 1\n\
         OutputVariable: y\n  range: 0 1\n  aggregation: Maximum\n  defuzzifier: Centroid 100\n\
           term: b Triangle 0 0.5 1\n\
         OutputVariable: z\n  range: 0 1\n  aggregation: Maximum\n  defuzzifier: Centroid 100\n\
           term: c Triangle 0 0.5 1\n\
         RuleBlock: r\n  conjunction: Minimum\n  implication: Minimum\n\
           rule: if x is a then y is b\n  rule: if y is b then z is c\n",
    );
    let out = dir.path().join("chained.fis");
    let o = run(&[
        "fis",
        "convert",
        chained.to_str().unwrap(),
        out.to_str().unwrap(),
    ]);
    assert!(!o.status.success());
    assert!(
        text(&o.stderr).contains("chained system"),
        "{}",
        text(&o.stderr)
    );
}

#[test]
fn convert_refuses_a_rule_chain_too_long_instead_of_overflowing() {
    let dir = tempfile::tempdir().unwrap();
    let mut fll = std::fs::read_to_string(shipped("fuzzy-fopidf.fll")).unwrap();
    let chain = vec!["e_v is NG"; 100_000].join(" and ");
    fll.push_str(&format!("  rule: if {chain} then k_p is NG\n"));
    let line = fll.lines().count();
    let sys = write(dir.path(), "chain.fll", &fll);
    for ext in ["fll", "fis", "fcl"] {
        let to = dir.path().join(format!("out.{ext}"));
        let o = run(&[
            "fis",
            "convert",
            sys.to_str().unwrap(),
            to.to_str().unwrap(),
        ]);
        assert_eq!(o.status.code(), Some(1), "{ext}: {:?}", o.status);
        let err = text(&o.stderr);
        assert!(err.contains(&format!("chain.fll:{line}:")), "{err:.400}");
        assert!(err.contains("deeper than 1000 operators"), "{err:.400}");
    }
}

#[test]
fn eval_with_a_big_rule_table_sizes_its_buffers_from_the_terms() {
    let dir = tempfile::tempdir().unwrap();
    let mut fis = std::fs::read_to_string(shipped("fuzzy-fopidf.fis")).unwrap();
    fis = fis.replace("NumRules=25", "NumRules=40025");
    for _ in 0..40_000 {
        fis.push_str("1 1, 1 1 5 (1) : 1\n");
    }
    let sys = write(dir.path(), "big.fis", &fis);
    let inputs = write(dir.path(), "in.csv", "e_v,e_omega\n0,0\n-5,-3\n0.37,-0.7\n");
    let o = eval(&sys, &inputs, &[]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let plain = eval(&shipped("fuzzy-fopidf.fis"), &inputs, &[]);
    let (_, big) = table(&text(&o.stdout));
    let (_, small) = table(&text(&plain.stdout));
    // the extra rules (NG NG → NG NG PG) fire only where NG/NG already does, with the
    // same conclusions: Maximum aggregation merges them, the outputs are unchanged
    assert_eq!(big, small);
}

#[test]
fn eval_refuses_resolutions_beyond_the_maximum() {
    let dir = tempfile::tempdir().unwrap();
    let inputs = write(dir.path(), "in.csv", "e_v,e_omega\n0.37,-0.7\n");
    let sys = shipped("fuzzy-fopidf.fll");
    for mode in [
        "fuzzylite:1000000000000",
        "matlab:100000000000",
        "fuzzylite:18446744073709551615",
    ] {
        let o = eval(&sys, &inputs, &["--centroid", mode]);
        assert_eq!(o.status.code(), Some(2), "{mode}: {}", text(&o.stderr));
        let err = text(&o.stderr);
        assert!(
            err.contains("10000000") && err.contains(&mode[mode.find(':').unwrap() + 1..]),
            "{err}"
        );
        assert!(o.stdout.is_empty());
    }
    let fll = std::fs::read_to_string(&sys)
        .unwrap()
        .replace("Centroid 1000", "Centroid 1000000000000");
    let big = write(dir.path(), "big.fll", &fll);
    let o = eval(&big, &inputs, &["--centroid", "fuzzylite"]);
    assert_eq!(o.status.code(), Some(1));
    let err = text(&o.stderr);
    assert!(
        err.contains("big.fll:") && err.contains("1000000000000"),
        "{err}"
    );
}

#[test]
fn system_errors_are_printed_once() {
    let dir = tempfile::tempdir().unwrap();
    let fll = std::fs::read_to_string(shipped("fuzzy-fopidf.fll"))
        .unwrap()
        .replace("term: Z Triangle -0.5 0 0.5", "term: Z Triangle -0.5 0 nan");
    let sys = write(dir.path(), "tri_nan.fll", &fll);
    let o = run(&["fis", "show", sys.to_str().unwrap()]);
    assert!(!o.status.success());
    let err = text(&o.stderr);
    assert_eq!(err.matches("must not be NaN").count(), 1, "{err}");
    assert!(err.contains("tri_nan.fll: FLL: variable `e_v`"), "{err}");
    assert!(!err.contains(":0:"), "{err}");
}

#[test]
fn a_failing_eval_prints_nothing_on_stdout() {
    let dir = tempfile::tempdir().unwrap();
    let sys = shipped("fuzzy-fopidf.fll");
    for (k, csv) in [
        "e_v,e_omega\n0,0\n0.5,0.5\n0,zero\n",
        "e_v,e_omega\n0,0\nnan,0\n",
        "e_v,e_omega\n0,0\n0,0,7\n",
    ]
    .iter()
    .enumerate()
    {
        let p = write(dir.path(), &format!("bad{k}.csv"), csv);
        let o = eval(&sys, &p, &[]);
        assert_eq!(o.status.code(), Some(1), "case {k}");
        assert!(o.stdout.is_empty(), "case {k}: {}", text(&o.stdout));
    }
}

#[test]
fn plot_draws_every_variable_and_surface_of_a_fis_file() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("plots");
    let o = bin()
        .args(["fis", "plot"])
        .arg(shipped("fuzzy-fopidf.fis"))
        .arg("--out")
        .arg(&out)
        .output()
        .expect("run fractrack");
    assert!(o.status.success(), "{}", text(&o.stderr));
    let printed: Vec<String> = text(&o.stdout).lines().map(str::to_string).collect();
    // 2 inputs + 3 outputs, and 3 surfaces over (e_v, e_omega); SVG and PNG each
    assert_eq!(printed.len(), 16, "{printed:?}");
    for p in &printed {
        assert!(std::fs::metadata(p).unwrap().len() > 1000, "{p}");
    }
    assert!(
        out.join("fuzzy_fopidf-surface-k_p-e_v-e_omega.svg")
            .exists()
    );
    let missing = run(&["fis", "plot", "no-such.fll"]);
    assert!(!missing.status.success());
    assert!(
        text(&missing.stderr).contains("no-such.fll"),
        "{}",
        text(&missing.stderr)
    );
}
