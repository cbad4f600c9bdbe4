//! How the study report writes numbers in sentences: a minus sign for negatives, estimates
//! with their interval at the interval's precision, p-values, shares in percent.

use fractrack_results::stats::verdict::{Evidence, Verdict};

use crate::table::format_value;

/// `-` as the minus sign `−`.
pub(crate) fn minus(text: &str) -> String {
    text.replace('-', "−")
}

/// A value with its unit, four significant digits (as the tables), e.g. `0.01234 m·s`.
pub(crate) fn quantity(v: f64, unit: &str) -> String {
    let v = minus(&format_value(v));
    if unit.is_empty() || unit == "1" {
        v
    } else {
        format!("{v} {unit}")
    }
}

/// Decimals that show the half-width of `[low, high]` to one significant digit and `mean`
/// to at least two.
fn decimals(mean: f64, low: f64, high: f64) -> usize {
    let half = 0.5 * (high - low).abs();
    if !(half.is_finite() && half > 0.0) {
        return 4;
    }
    let of_half = -half.log10().floor();
    let of_mean = if mean.is_finite() && mean != 0.0 {
        1.0 - mean.abs().log10().floor()
    } else {
        0.0
    };
    of_half.max(of_mean).clamp(0.0, 12.0) as usize
}

/// A number with `d` decimals and a proper minus (no `−0`).
fn fixed(v: f64, d: usize) -> String {
    let t = format!("{v:.d$}");
    if t.starts_with('-') && t[1..].chars().all(|c| c == '0' || c == '.') {
        t[1..].to_owned()
    } else {
        minus(&t)
    }
}

/// `mean unit, 95 % CI [low, high]` at the interval's precision, or `mean unit` alone when
/// there is no interval.
pub(crate) fn estimate(mean: f64, low: Option<f64>, high: Option<f64>, unit: &str) -> String {
    let u = if unit.is_empty() || unit == "1" {
        String::new()
    } else {
        format!(" {unit}")
    };
    match (low, high) {
        (Some(l), Some(h)) if l.is_finite() && h.is_finite() => {
            let d = decimals(mean, l, h);
            format!(
                "{}{u}, 95 % CI [{}, {}]",
                fixed(mean, d),
                fixed(l, d),
                fixed(h, d)
            )
        }
        _ => quantity(mean, unit),
    }
}

/// `p = 0.002`, `p < 0.001`, or `no p-value`.
pub(crate) fn p_text(p: Option<f64>) -> String {
    match p {
        Some(p) if p < 0.001 => "p < 0.001".to_owned(),
        Some(p) => format!("p = {p:.3}"),
        None => "no p-value".to_owned(),
    }
}

/// The p-value a comparison's verdict rests on, in words: `p = 0.002 (Wilcoxon,
/// Holm-adjusted)`; where the tables carry scipy's normal approximation but the exact value is
/// known (ties or zeros, n′ ≤ 20), the exact one with scipy's beside it; `no test` where the
/// verdict made none (identical values or replicates, no pair).
pub(crate) fn p_words(e: &Evidence, v: &Verdict) -> String {
    match v.p() {
        None => "no test".to_owned(),
        Some(p) if e.approximated() => format!(
            "{} (exact signed-rank permutation test, Holm-adjusted; scipy's normal approximation \
             in the tables, unreliable with ties or zeros at n′ = {}, gives {} unadjusted)",
            p_text(Some(p)),
            e.n_nonzero,
            p_text(e.scipy.map(|s| s.p))
        ),
        Some(p) => format!("{} (Wilcoxon, Holm-adjusted)", p_text(Some(p))),
    }
}

/// A share as a whole percentage, `83 %`.
pub(crate) fn percent(share: f64) -> String {
    format!("{:.0} %", 100.0 * share)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn estimates_read_like_the_paper_would() {
        assert_eq!(
            estimate(-0.0102, Some(-0.0131), Some(-0.0071), "m·s"),
            "−0.010 m·s, 95 % CI [−0.013, −0.007]"
        );
        assert_eq!(estimate(-0.0102, None, None, "m·s"), "−0.01020 m·s");
        assert_eq!(
            estimate(12.3, Some(1.0), Some(23.0), "s"),
            "12 s, 95 % CI [1, 23]"
        );
        assert_eq!(fixed(-0.0001, 2), "0.00");
        assert_eq!(p_text(Some(0.0021)), "p = 0.002");
        assert_eq!(p_text(Some(0.0002)), "p < 0.001");
        assert_eq!(p_text(None), "no p-value");
        assert_eq!(percent(0.8333), "83 %");
        assert_eq!(quantity(3.0, "N·m"), "3.000 N·m");
    }

    #[test]
    fn the_exact_p_value_stands_beside_the_approximation() {
        use fractrack_results::stats::verdict::judge;
        let tied = Evidence::of(&[(1.0, 1.5), (2.0, 2.5), (3.0, 3.5), (4.0, 4.5)]);
        let v = judge(std::slice::from_ref(&tied))[0];
        assert_eq!(
            p_words(&tied, &v),
            "p = 0.125 (exact signed-rank permutation test, Holm-adjusted; scipy's normal \
             approximation in the tables, unreliable with ties or zeros at n′ = 4, gives p = \
             0.046 unadjusted)"
        );
        let same = Evidence::of(&[(1.0, 2.0); 4]);
        assert_eq!(
            p_words(&same, &judge(std::slice::from_ref(&same))[0]),
            "no test"
        );
        let untied = Evidence::of(&[(0.0, 1.0), (0.0, 2.0)]);
        let v = judge(std::slice::from_ref(&untied))[0];
        assert_eq!(p_words(&untied, &v), "p = 0.500 (Wilcoxon, Holm-adjusted)");
    }
}
