//! Ranks within one replicate (docs/studies.md §3): lower is better, ties get the average of
//! the ranks they span, and a run that is not `ok` or whose value is not finite ranks after
//! every finite value (ties among those averaged likewise) — `scipy.stats.rankdata(method=
//! "average")` with every missing value replaced by `+∞`. The same average ranks of `|d|` are
//! the Wilcoxon statistic's ([`super::wilcoxon`]).

/// Average ranks (1-based) of `values`; `None` or a non-finite value ranks last. Equal values
/// (`==`, so `-0.0` and `0.0` tie) share the mean of their ranks.
pub fn average_ranks(values: &[Option<f64>]) -> Vec<f64> {
    let key = |i: usize| values[i].filter(|v| v.is_finite());
    let mut order: Vec<usize> = (0..values.len()).collect();
    order.sort_by(|&i, &j| match (key(i), key(j)) {
        (Some(a), Some(b)) => a.total_cmp(&b),
        (Some(_), None) => core::cmp::Ordering::Less,
        (None, Some(_)) => core::cmp::Ordering::Greater,
        (None, None) => core::cmp::Ordering::Equal,
    });
    let mut ranks = vec![0.0; values.len()];
    let mut start = 0;
    while start < order.len() {
        let k0 = key(order[start]);
        let mut end = start + 1;
        while end < order.len() && key(order[end]) == k0 {
            end += 1;
        }
        // positions start..end hold ranks start+1 ..= end
        let rank = (start + 1 + end) as f64 / 2.0;
        for &i in &order[start..end] {
            ranks[i] = rank;
        }
        start = end;
    }
    ranks
}

/// The sizes of the groups of tied values among `values` (all finite), in ascending order of
/// value; a value without a tie is a group of one.
pub fn tie_groups(values: &[f64]) -> Vec<usize> {
    let mut sorted = values.to_vec();
    sorted.sort_by(f64::total_cmp);
    let mut groups = Vec::new();
    let mut start = 0;
    while start < sorted.len() {
        let mut end = start + 1;
        while end < sorted.len() && sorted[end] == sorted[start] {
            end += 1;
        }
        groups.push(end - start);
        start = end;
    }
    groups
}

/// Each controller's share of "best" in one replicate: `1/k` for each of the `k` controllers
/// whose finite value equals the lowest finite value, 0 for the others; all 0 when no value is
/// finite (the replicate credits nobody).
pub fn best_credit(values: &[Option<f64>]) -> Vec<f64> {
    let finite = |v: &Option<f64>| v.filter(|x| x.is_finite());
    let best = values.iter().filter_map(finite).min_by(f64::total_cmp);
    let Some(best) = best else {
        return vec![0.0; values.len()];
    };
    let k = values
        .iter()
        .filter(|v| finite(v).is_some_and(|x| x == best))
        .count();
    values
        .iter()
        .map(|v| {
            if finite(v).is_some_and(|x| x == best) {
                1.0 / k as f64
            } else {
                0.0
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ties_and_failures() {
        let r = average_ranks(&[Some(3.0), Some(1.0), Some(3.0), None, Some(f64::NAN)]);
        assert_eq!(r, vec![2.5, 1.0, 2.5, 4.5, 4.5]);
        assert_eq!(average_ranks(&[None, None]), vec![1.5, 1.5]);
        assert_eq!(average_ranks(&[Some(-0.0), Some(0.0)]), vec![1.5, 1.5]);
        assert!(average_ranks(&[]).is_empty());
    }

    #[test]
    fn groups() {
        assert_eq!(tie_groups(&[2.0, 1.0, 2.0, 3.0, 2.0]), vec![1, 3, 1]);
    }

    #[test]
    fn shared_best() {
        assert_eq!(
            best_credit(&[Some(1.0), Some(1.0), Some(2.0), None]),
            vec![0.5, 0.5, 0.0, 0.0]
        );
        assert_eq!(best_credit(&[None, Some(f64::INFINITY)]), vec![0.0, 0.0]);
        assert_eq!(best_credit(&[Some(4.0), Some(3.0)]), vec![0.0, 1.0]);
    }
}
