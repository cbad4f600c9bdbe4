//! Invariants of the statistics on arbitrary inputs.

use fractrack_results::stats::holm::holm;
use fractrack_results::stats::percentile::linear;
use fractrack_results::stats::rank::{average_ranks, best_credit};
use fractrack_results::stats::ranking::rank_group;
use fractrack_results::stats::summary::Summary;
use fractrack_results::stats::wilcoxon::signed_rank;
use proptest::prelude::*;

/// Values with ties (few distinct values) and missing entries.
fn cell() -> impl Strategy<Value = Option<f64>> {
    prop_oneof![
        4 => (0i32..8).prop_map(|v| Some(f64::from(v) * 0.25)),
        1 => Just(None),
        1 => Just(Some(f64::NAN)),
    ]
}

proptest! {
    #[test]
    fn ranks_sum_and_credit(values in prop::collection::vec(cell(), 1..12)) {
        let k = values.len() as f64;
        let r = average_ranks(&values);
        prop_assert_eq!(r.iter().sum::<f64>(), k * (k + 1.0) / 2.0);
        let credit: f64 = best_credit(&values).iter().sum();
        let any = values.iter().any(|v| v.is_some_and(f64::is_finite));
        let want = if any { 1.0 } else { 0.0 };
        prop_assert!((credit - want).abs() < 1e-12);
    }

    #[test]
    fn group_ranking(k in 1usize..5, reps in 1usize..15, seed in prop::collection::vec(cell(), 60)) {
        let values: Vec<Vec<Option<f64>>> =
            (0..k).map(|c| (0..reps).map(|r| seed[(c * 13 + r) % seed.len()]).collect()).collect();
        let names: Vec<String> = (0..k).map(|c| format!("c{c}")).collect();
        let names: Vec<&str> = names.iter().map(String::as_str).collect();
        let rows = rank_group(&names, &values);
        let kf = k as f64;
        let rank_sum: f64 = rows.iter().map(|r| r.mean_rank).sum();
        prop_assert!((rank_sum - kf * (kf + 1.0) / 2.0).abs() < 1e-9);
        prop_assert_eq!(rows.iter().filter(|r| r.is_best).count(), 1);
        let p_best: f64 = rows.iter().map(|r| r.p_best).sum();
        prop_assert!(p_best <= 1.0 + 1e-12);
        for r in &rows {
            if let (Some(p), Some(h)) = (r.wilcoxon_p, r.wilcoxon_p_holm) {
                prop_assert!(p > 0.0 && p <= 1.0 && h >= p && h <= 1.0);
            }
            if let (Some(lo), Some(m), Some(hi)) = (r.diff_ci95_low, r.mean_diff_vs_best, r.diff_ci95_high) {
                prop_assert!(lo <= m && m <= hi);
            }
        }
    }

    #[test]
    fn holm_is_monotone(p in prop::collection::vec(prop::option::of(0.0f64..1.0), 0..10)) {
        let a = holm(&p);
        for (x, y) in p.iter().zip(&a) {
            prop_assert_eq!(x.is_some(), y.is_some());
            if let (Some(x), Some(y)) = (x, y) {
                prop_assert!(*y >= *x && *y <= 1.0);
            }
        }
        for (i, j) in (0..p.len()).flat_map(|i| (0..p.len()).map(move |j| (i, j))) {
            if let (Some(pi), Some(pj), Some(ai), Some(aj)) = (p[i], p[j], a[i], a[j])
                && pi <= pj { prop_assert!(ai <= aj); }
        }
    }

    #[test]
    fn wilcoxon_is_symmetric(d in prop::collection::vec(-20i32..20, 1..70)) {
        let d: Vec<f64> = d.into_iter().map(|x| f64::from(x) * 0.1).collect();
        let neg: Vec<f64> = d.iter().map(|x| -x).collect();
        match (signed_rank(&d), signed_rank(&neg)) {
            (Some(a), Some(b)) => {
                prop_assert!(a.p > 0.0 && a.p <= 1.0);
                prop_assert!((a.p - b.p).abs() <= 1e-12 * a.p, "{} vs {}", a.p, b.p);
            }
            (None, None) => prop_assert!(d.iter().all(|x| *x == 0.0)),
            _ => prop_assert!(false),
        }
    }

    #[test]
    fn summary_bounds(x in prop::collection::vec(-1e3f64..1e3, 1..200)) {
        let s = Summary::of(&x);
        let (lo, hi) = x.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(*v), b.max(*v)));
        for v in [s.mean, s.median, s.p05, s.p95].into_iter().flatten() {
            prop_assert!(v >= lo - 1e-9 && v <= hi + 1e-9);
        }
        prop_assert!(s.p05 <= s.median && s.median <= s.p95);
        if let (Some(a), Some(m), Some(b)) = (s.ci95_low, s.mean, s.ci95_high) {
            prop_assert!(a <= m && m <= b);
        }
        let mut sorted = x.clone();
        sorted.sort_by(f64::total_cmp);
        let mut last = f64::NEG_INFINITY;
        for q in 0..=20 {
            let v = linear(&sorted, f64::from(q) / 20.0).unwrap();
            prop_assert!(v >= last);
            last = v;
        }
    }
}
