//! Holm's step-down adjustment of a family of p-values (docs/studies.md §3): with the `m`
//! p-values sorted, `p₍₁₎ ≤ … ≤ p₍ₘ₎`, the adjusted value of the `i`-th (1-based) is
//! `min(1, max_{j ≤ i} (m − j + 1)·p₍ⱼ₎)` — monotone in `p` and capped at 1 (statsmodels'
//! `multipletests(p, method="holm")`). Tied p-values get the same adjusted value.

/// Adjusts the present p-values of `p` as one family (`m` = the number of `Some`); absent
/// entries stay absent.
pub fn holm(p: &[Option<f64>]) -> Vec<Option<f64>> {
    let mut idx: Vec<usize> = (0..p.len()).filter(|&i| p[i].is_some()).collect();
    idx.sort_by(|&i, &j| p[i].unwrap_or(0.0).total_cmp(&p[j].unwrap_or(0.0)));
    let m = idx.len();
    let mut out = vec![None; p.len()];
    let mut running = 0.0_f64;
    for (j, &i) in idx.iter().enumerate() {
        let scaled = (m - j) as f64 * p[i].unwrap_or(0.0);
        running = running.max(scaled);
        out[i] = Some(running.min(1.0));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn textbook() {
        // p = 0.01, 0.04, 0.03 (m = 3): sorted 0.01·3, 0.03·2, 0.04·1 → 0.03, 0.06, 0.06
        let a = holm(&[Some(0.01), Some(0.04), None, Some(0.03)]);
        let want = [Some(0.03), Some(0.06), None, Some(0.06)];
        for (x, y) in a.iter().zip(want) {
            match (x, y) {
                (Some(x), Some(y)) => assert!((x - y).abs() < 1e-15),
                (None, None) => {}
                _ => panic!("{a:?}"),
            }
        }
        assert_eq!(holm(&[Some(0.6), Some(0.7)]), vec![Some(1.0), Some(1.0)]);
        assert_eq!(holm(&[None]), vec![None]);
    }
}
