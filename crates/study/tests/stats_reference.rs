//! The statistics against numpy 2.4 / scipy 1.17 / statsmodels 0.15 reference values
//! (`tools/study_reference.py` → `tests/fixtures/study_reference.json`).
//!
//! Tolerances (relative, `|a − b| ≤ tol·max(|a|, |b|)`):
//! - bit for bit: percentiles (numpy's `_lerp` written out), the exact Wilcoxon p-values
//!   (exact binary fractions), Holm (the same products and running maximum), `mean_rank`;
//! - 1e-13: Student-t quantiles (scipy uses Boost), sums (numpy sums pairwise, we in order):
//!   means, sd, interval ends, `p_best`, mean differences; asymptotic Wilcoxon p-values
//!   (`erfc` from libm against scipy's `ndtr`).

use fractrack_results::stats::holm::holm;
use fractrack_results::stats::ranking::rank_group;
use fractrack_results::stats::student_t;
use fractrack_results::stats::summary::Summary;
use fractrack_results::stats::wilcoxon::{Method, signed_rank};
use serde_json::Value;

const TOL: f64 = 1e-13;

fn fixture() -> Value {
    let text = include_str!("fixtures/study_reference.json");
    serde_json::from_str(text).unwrap()
}

fn opt(v: &Value) -> Option<f64> {
    v.as_f64()
}

fn floats(v: &Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

/// Relative difference, 0 when both are equal (including both absent); ∞ if only one is.
fn rel(a: Option<f64>, b: Option<f64>) -> f64 {
    match (a, b) {
        (None, None) => 0.0,
        (Some(a), Some(b)) if a == b => 0.0,
        (Some(a), Some(b)) => (a - b).abs() / a.abs().max(b.abs()),
        _ => f64::INFINITY,
    }
}

#[track_caller]
fn check(what: &str, got: Option<f64>, want: Option<f64>, tol: f64, worst: &mut f64) {
    let r = rel(got, want);
    assert!(
        r <= tol,
        "{what}: got {got:?}, scipy/numpy {want:?} (relative {r:e})"
    );
    *worst = worst.max(r);
}

#[test]
fn t_quantiles_match_scipy() {
    let mut worst = 0.0;
    for c in fixture()["t_quantiles"].as_array().unwrap() {
        let (p, df) = (c["p"].as_f64().unwrap(), c["df"].as_f64().unwrap());
        let got = student_t::quantile(p, df);
        check(
            &format!("t.ppf({p}, {df})"),
            got,
            opt(&c["t"]),
            TOL,
            &mut worst,
        );
    }
    eprintln!("t quantiles: worst relative difference {worst:e}");
}

#[test]
fn summaries_match_numpy() {
    let (mut worst, mut exact) = (0.0, 0.0);
    for c in fixture()["summaries"].as_array().unwrap() {
        let x = floats(&c["values"]);
        let s = Summary::of(&x);
        let n = x.len();
        assert_eq!(s.n as u64, c["n"].as_u64().unwrap());
        check(
            &format!("mean n={n}"),
            s.mean,
            opt(&c["mean"]),
            TOL,
            &mut worst,
        );
        check(&format!("sd n={n}"), s.sd, opt(&c["sd"]), TOL, &mut worst);
        check(
            &format!("ci low n={n}"),
            s.ci95_low,
            opt(&c["ci95_low"]),
            TOL,
            &mut worst,
        );
        check(
            &format!("ci high n={n}"),
            s.ci95_high,
            opt(&c["ci95_high"]),
            TOL,
            &mut worst,
        );
        check(
            &format!("median n={n}"),
            s.median,
            opt(&c["median"]),
            0.0,
            &mut exact,
        );
        check(
            &format!("p05 n={n}"),
            s.p05,
            opt(&c["p05"]),
            0.0,
            &mut exact,
        );
        check(
            &format!("p95 n={n}"),
            s.p95,
            opt(&c["p95"]),
            0.0,
            &mut exact,
        );
    }
    eprintln!("summaries: worst relative difference {worst:e} (percentiles exact)");
}

#[test]
fn wilcoxon_matches_scipy() {
    let mut worst = 0.0;
    let mut methods = [0, 0];
    for c in fixture()["wilcoxon"].as_array().unwrap() {
        let d = floats(&c["d"]);
        let got = signed_rank(&d);
        let what = format!("wilcoxon n={} d[0]={:?}", d.len(), d.first());
        match c["method"].as_str() {
            None => assert_eq!(got, None, "{what}"),
            Some(m) => {
                let r = got.unwrap_or_else(|| panic!("{what}: no p-value"));
                assert_eq!(r.w_plus, c["w_plus"].as_f64().unwrap(), "{what}: W+");
                assert_eq!(
                    r.n_nonzero as u64,
                    c["n_nonzero"].as_u64().unwrap(),
                    "{what}"
                );
                let (want_method, tol, slot) = match m {
                    "exact" => (Method::Exact, 0.0, 0),
                    _ => (Method::Asymptotic, 1e-12, 1),
                };
                assert_eq!(r.method, want_method, "{what}");
                methods[slot] += 1;
                check(&what, Some(r.p), opt(&c["p"]), tol, &mut worst);
            }
        }
    }
    assert!(methods[0] >= 5 && methods[1] >= 5, "{methods:?}");
    eprintln!("wilcoxon: worst relative difference {worst:e} (exact ones bit for bit)");
}

#[test]
fn holm_matches_statsmodels() {
    for c in fixture()["holm"].as_array().unwrap() {
        let p: Vec<Option<f64>> = c["p"].as_array().unwrap().iter().map(opt).collect();
        let want: Vec<Option<f64>> = c["adjusted"].as_array().unwrap().iter().map(opt).collect();
        assert_eq!(holm(&p), want, "holm({p:?})");
    }
}

#[test]
fn rankings_match_the_reference() {
    let mut worst = 0.0;
    for (g, c) in fixture()["rankings"].as_array().unwrap().iter().enumerate() {
        let names: Vec<&str> = c["names"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_str().unwrap())
            .collect();
        let values: Vec<Vec<Option<f64>>> = c["values"]
            .as_array()
            .unwrap()
            .iter()
            .map(|row| row.as_array().unwrap().iter().map(opt).collect())
            .collect();
        let rows = rank_group(&names, &values);
        for (row, want) in rows.iter().zip(c["rows"].as_array().unwrap()) {
            let what = |f: &str| format!("group {g} {f}");
            assert_eq!(
                row.is_best,
                want["is_best"].as_bool().unwrap(),
                "{}",
                what("best")
            );
            check(
                &what("mean_rank"),
                Some(row.mean_rank),
                opt(&want["mean_rank"]),
                0.0,
                &mut worst,
            );
            check(
                &what("p_best"),
                Some(row.p_best),
                opt(&want["p_best"]),
                TOL,
                &mut worst,
            );
            check(
                &what("diff"),
                row.mean_diff_vs_best,
                opt(&want["mean_diff_vs_best"]),
                TOL,
                &mut worst,
            );
            check(
                &what("low"),
                row.diff_ci95_low,
                opt(&want["diff_ci95_low"]),
                TOL,
                &mut worst,
            );
            check(
                &what("high"),
                row.diff_ci95_high,
                opt(&want["diff_ci95_high"]),
                TOL,
                &mut worst,
            );
            check(
                &what("p"),
                row.wilcoxon_p,
                opt(&want["wilcoxon_p"]),
                1e-12,
                &mut worst,
            );
            check(
                &what("holm"),
                row.wilcoxon_p_holm,
                opt(&want["wilcoxon_p_holm"]),
                1e-12,
                &mut worst,
            );
        }
    }
    eprintln!("rankings: worst relative difference {worst:e}");
}
