//! The input tables of `fis eval --inputs` and `frac apply --input` go through one reader
//! (`fractrack_results::csv_table`): every error names the file, the line (counting every line,
//! CRLF blank lines too) and the column by its header name; a quote is not special.

use std::path::Path;

use common::bin;

mod common;

fn stderr_of(args: &[&str], input: &Path) -> (Option<i32>, String) {
    let o = bin().args(args).arg(input).output().unwrap();
    assert!(
        o.stdout.is_empty(),
        "{}",
        String::from_utf8_lossy(&o.stdout)
    );
    (
        o.status.code(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

fn fis_eval(input: &Path) -> (Option<i32>, String) {
    let fll = concat!(env!("CARGO_MANIFEST_DIR"), "/fis/fuzzy-fopidf.fll");
    stderr_of(&["fis", "eval", fll, "--inputs"], input)
}

fn frac_apply(input: &Path) -> (Option<i32>, String) {
    stderr_of(
        &[
            "frac",
            "apply",
            "--operator",
            "integral",
            "--order",
            "0.5",
            "--input",
        ],
        input,
    )
}

#[test]
fn fis_eval_names_line_and_column_for_every_bad_field() {
    let dir = tempfile::tempdir().unwrap();
    let cases: [(&[u8], &str); 4] = [
        (
            b"e_v,e_omega\n0,\"0\n",
            "in0.csv: line 2, column `e_omega`: `\"0` is not a number",
        ),
        (
            b"e_v,e_omega\n0,0\n0,\xff\n",
            "in1.csv: line 3, column `e_omega`: the value is not UTF-8",
        ),
        (
            b"e_v,e_omega\r\n0,0\r\n\r\n\r\n0,x\r\n",
            "in2.csv: line 5, column `e_omega`: `x` is not a number",
        ),
        (
            b"e_v,e_omega\n\n0,0,0\n",
            "in3.csv: line 3: 3 field(s), but the header has 2 (e_v,e_omega)",
        ),
    ];
    for (k, (text, want)) in cases.iter().enumerate() {
        let p = dir.path().join(format!("in{k}.csv"));
        std::fs::write(&p, text).unwrap();
        let (code, e) = fis_eval(&p);
        assert_eq!(code, Some(1), "{e}");
        assert!(e.contains(want), "case {k}: {e}");
    }
}

#[test]
fn frac_apply_names_line_and_column_and_the_overflowing_row_after_blank_lines() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("in.csv");
    std::fs::write(&p, "t,u\n0,1\n\n0.1,\u{e9}\n").unwrap();
    let (code, e) = frac_apply(&p);
    assert_eq!(code, Some(1), "{e}");
    assert!(
        e.contains("in.csv: line 4, column `u`: `é` is not a number"),
        "{e}"
    );
    // the output overflows at the second row, which is on line 5 (two blank lines before it;
    // counting rows would say line 3)
    std::fs::write(&p, "t,u\n0,0\n\n\n0.1,1e308\n0.2,-1e308\n").unwrap();
    let o = bin()
        .args([
            "frac",
            "apply",
            "--operator",
            "derivative",
            "--order",
            "0.5",
            "--input",
        ])
        .arg(&p)
        .output()
        .unwrap();
    let e = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{e}");
    assert!(
        e.contains("in.csv: line 5: the output at t = 0.1 is inf"),
        "{e}"
    );
}
