//! The ranking of the controllers of one group (docs/studies.md §3), from the `rank_by` value
//! of each controller in each replicate.
//!
//! - per replicate, [`average_ranks`] (missing values last) and [`best_credit`];
//!   `mean_rank` and `p_best` are their means over the replicates;
//! - the *best* controller has the lowest `mean_rank`; ties go to the lowest mean of its
//!   present values, then to the lowest name (a controller without any present value counts
//!   as `+∞` there);
//! - for every other controller `c`, the paired differences `d_r = x_c,r − x_best,r` over the
//!   replicates where both are present give `mean_diff_vs_best` and its 95 % t-interval
//!   ([`MeanInterval`]) and the [`signed_rank`] p-value; the group's p-values are adjusted
//!   together by [`holm`]. The best's own row has difference 0 and nothing else.
//!
//! "Present" means an `ok` run with a finite value; the caller passes `None` otherwise.

use super::holm::holm;
use super::rank::{average_ranks, best_credit};
use super::summary::MeanInterval;
use super::wilcoxon::signed_rank;

/// One controller's row of `ranking.csv`.
#[derive(Debug, Clone, PartialEq)]
pub struct RankRow {
    /// mean over the replicates of the controller's rank (1 = best)
    pub mean_rank: f64,
    /// share of the replicates in which the controller was best (ties shared)
    pub p_best: f64,
    /// whether this is the group's best controller
    pub is_best: bool,
    /// mean of the paired differences to the best (0 for the best; `None` with no pair)
    pub mean_diff_vs_best: Option<f64>,
    /// lower end of the 95 % t-interval of the mean difference
    pub diff_ci95_low: Option<f64>,
    /// upper end of the 95 % t-interval of the mean difference
    pub diff_ci95_high: Option<f64>,
    /// two-sided Wilcoxon signed-rank p-value of the paired differences
    pub wilcoxon_p: Option<f64>,
    /// Holm-adjusted `wilcoxon_p` within the group
    pub wilcoxon_p_holm: Option<f64>,
}

/// Ranks a group: `values[c][r]` is controller `c`'s value in replicate `r` (`None` = not
/// present), `names[c]` its name (the last tie-break). Every `values[c]` has the same length
/// (the replicates). Returns one row per controller, in the order given.
pub fn rank_group(names: &[&str], values: &[Vec<Option<f64>>]) -> Vec<RankRow> {
    let k = values.len();
    if k == 0 {
        return Vec::new();
    }
    let replicates = values[0].len();
    let mut rank_sum = vec![0.0; k];
    let mut credit_sum = vec![0.0; k];
    let mut column = vec![None; k];
    for r in 0..replicates {
        for c in 0..k {
            column[c] = values[c].get(r).copied().flatten();
        }
        for (c, x) in average_ranks(&column).into_iter().enumerate() {
            rank_sum[c] += x;
        }
        for (c, x) in best_credit(&column).into_iter().enumerate() {
            credit_sum[c] += x;
        }
    }
    let reps = replicates as f64;
    let mean_rank: Vec<f64> = rank_sum.iter().map(|s| s / reps).collect();
    let p_best: Vec<f64> = credit_sum.iter().map(|s| s / reps).collect();
    let present = |c: usize| values[c].iter().filter_map(|v| v.filter(|x| x.is_finite()));
    let mean_value: Vec<f64> = (0..k)
        .map(|c| {
            let v: Vec<f64> = present(c).collect();
            MeanInterval::of(&v).mean.unwrap_or(f64::INFINITY)
        })
        .collect();
    let best = (0..k)
        .min_by(|&a, &b| {
            mean_rank[a]
                .total_cmp(&mean_rank[b])
                .then(mean_value[a].total_cmp(&mean_value[b]))
                .then(names[a].cmp(names[b]))
        })
        .unwrap_or(0);
    let mut rows: Vec<RankRow> = (0..k)
        .map(|c| {
            let mut row = RankRow {
                mean_rank: mean_rank[c],
                p_best: p_best[c],
                is_best: c == best,
                mean_diff_vs_best: None,
                diff_ci95_low: None,
                diff_ci95_high: None,
                wilcoxon_p: None,
                wilcoxon_p_holm: None,
            };
            if c == best {
                row.mean_diff_vs_best = Some(0.0);
                return row;
            }
            let d: Vec<f64> = values[c]
                .iter()
                .zip(&values[best])
                .filter_map(|(x, b)| match (x, b) {
                    (Some(x), Some(b)) if x.is_finite() && b.is_finite() => Some(x - b),
                    _ => None,
                })
                .collect();
            let mi = MeanInterval::of(&d);
            row.mean_diff_vs_best = mi.mean;
            row.diff_ci95_low = mi.low;
            row.diff_ci95_high = mi.high;
            row.wilcoxon_p = signed_rank(&d).map(|w| w.p);
            row
        })
        .collect();
    let adjusted = holm(&rows.iter().map(|r| r.wilcoxon_p).collect::<Vec<_>>());
    for (row, a) in rows.iter_mut().zip(adjusted) {
        row.wilcoxon_p_holm = a;
    }
    rows
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn best_by_mean_rank_then_mean_then_name() {
        // b is better than a in every replicate
        let rows = rank_group(
            &["a", "b"],
            &[vec![Some(2.0), Some(3.0)], vec![Some(1.0), Some(1.0)]],
        );
        assert!(rows[1].is_best && !rows[0].is_best);
        assert_eq!((rows[0].mean_rank, rows[1].mean_rank), (2.0, 1.0));
        assert_eq!((rows[0].p_best, rows[1].p_best), (0.0, 1.0));
        assert_eq!(rows[0].mean_diff_vs_best, Some(1.5));
        assert_eq!(rows[1].mean_diff_vs_best, Some(0.0));
        assert_eq!(rows[1].wilcoxon_p, None);
        // equal mean ranks: lower mean wins
        let rows = rank_group(
            &["a", "b"],
            &[vec![Some(1.0), Some(10.0)], vec![Some(2.0), Some(3.0)]],
        );
        assert!(rows[1].is_best);
        // identical values: name order, and the shared best splits p_best
        let rows = rank_group(&["z", "y"], &[vec![Some(1.0)], vec![Some(1.0)]]);
        assert!(rows[1].is_best);
        assert_eq!((rows[0].p_best, rows[1].p_best), (0.5, 0.5));
        assert_eq!(rows[0].wilcoxon_p, None); // only a zero difference
    }

    #[test]
    fn failed_runs_rank_last_and_drop_out_of_pairs() {
        let rows = rank_group(
            &["a", "b", "c"],
            &[
                vec![Some(1.0), None, Some(1.0)],
                vec![Some(2.0), Some(2.0), None],
                vec![None, None, None],
            ],
        );
        // replicate 1: b = 1, a and c tie at 2.5; replicate 2: a = 1, b and c 2.5
        assert_eq!(rows[0].mean_rank, (1.0 + 2.5 + 1.0) / 3.0);
        assert_eq!(rows[2].mean_rank, 2.5 + 1.0 / 6.0);
        assert!(rows[0].is_best);
        assert_eq!(rows[1].mean_diff_vs_best, Some(1.0)); // one pair only
        assert_eq!(rows[1].diff_ci95_low, None);
        assert_eq!(rows[2].mean_diff_vs_best, None);
        assert_eq!(rows[2].p_best, 0.0);
    }
}
