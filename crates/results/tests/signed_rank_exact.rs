//! The exact permutation p-value of the signed-rank statistic with midranks
//! ([`exact_permutation`], docs/studies.md §3) against scipy 1.17's `permutation_test` and an
//! independent enumeration (`tools/signed_rank_reference.py` →
//! `tests/fixtures/signed_rank_exact.json`), and against scipy's exact `wilcoxon` where it
//! applies. Every p-value is a count over `2ⁿ′` and so an exact binary fraction: against the
//! count of extreme sign patterns (an integer in the fixture) the comparison is exact; against
//! the fixture's floating-point p-values within [`ULP_TOL`] (serde_json's default parser is
//! not always correctly rounded, one unit in the last place off). Also: the tables' value
//! stays scipy's normal approximation ([`signed_rank`]), to 1e-13.

/// The largest difference allowed from a p-value parsed from the fixture: a few units in the
/// last place of a p-value at most 1.
const ULP_TOL: f64 = 1e-15;

use fractrack_results::stats::wilcoxon::{exact_permutation, signed_rank};
use serde_json::Value;

fn cases() -> Vec<Value> {
    let text = include_str!("fixtures/signed_rank_exact.json");
    let v: Value = serde_json::from_str(text).unwrap();
    v["cases"].as_array().unwrap().clone()
}

#[test]
fn the_exact_p_value_counts_the_sign_patterns_of_scipys_permutation_test() {
    let cases = cases();
    assert!(cases.len() >= 50, "{} cases", cases.len());
    let mut worst = 0.0_f64;
    let (mut tied, mut permutation, mut scipy_exact) = (0, 0, 0);
    for c in &cases {
        let d: Vec<f64> = c["d"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect();
        let got = exact_permutation(&d).unwrap_or_else(|| panic!("no exact p for {d:?}"));
        let n = c["n_nonzero"].as_u64().unwrap();
        let count = c["extreme_patterns"].as_u64().unwrap();
        assert_eq!(got * (1u64 << n) as f64, count as f64, "{d:?}");
        let enumerated = c["p_enumerated"].as_f64().unwrap();
        worst = worst.max((got - enumerated).abs());
        if let Some(p) = c["p_permutation"].as_f64() {
            worst = worst.max((got - p).abs());
            permutation += 1;
        }
        if let Some(p) = c["p_scipy_exact"].as_f64() {
            worst = worst.max((got - p).abs());
            scipy_exact += 1;
        }
        let r = signed_rank(&d).unwrap();
        assert_eq!(r.n_nonzero as u64, n);
        if c["p_scipy_exact"].is_null() {
            tied += 1;
            let want = c["p_asymptotic"].as_f64().unwrap();
            assert!(
                (r.p - want).abs() <= 1e-13 * want,
                "{d:?}: {} vs {want}",
                r.p
            );
        }
    }
    eprintln!("largest |p − reference|: {worst:e}");
    assert!(
        worst <= ULP_TOL,
        "largest difference from the reference {worst:e}"
    );
    assert!(tied >= 30 && permutation >= 50 && scipy_exact >= 4);
}
