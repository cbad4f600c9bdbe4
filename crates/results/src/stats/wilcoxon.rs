//! The two-sided Wilcoxon signed-rank test of paired differences `d₁ … dₙ` (docs/studies.md
//! §3), as `scipy.stats.wilcoxon(d, zero_method="wilcox", correction=False,
//! alternative="two-sided")` computes it with `method="exact"` or `method="asymptotic"`; which
//! one is fixed here, not by scipy's `"auto"` (scipy ≥ 1.15 turns `"auto"` with ties or zeros
//! into a permutation test for `n ≤ 13`):
//!
//! - **exact** when no `dᵢ` is zero, no two `|dᵢ|` are equal and `n ≤ 50`. `W⁺` is the sum of
//!   the ranks of the positive differences; under the null hypothesis each of the `2ⁿ` sign
//!   patterns is equally likely, so `P(W⁺ = w) = c_n(w)/2ⁿ` with `c_n(w)` the number of subsets
//!   of `{1 … n}` summing to `w` (`c_k(w) = c_{k−1}(w) + c_{k−1}(w − k)`). The counts are
//!   integers below `2⁵⁰`, so every probability is an exact binary fraction and
//!   `p = min(1, 2·min(P(W⁺ ≤ w), P(W⁺ ≥ w)))` equals scipy's bit for bit.
//! - **asymptotic** otherwise: zeros are dropped (`n′` left), `|d|` ranked with ties averaged,
//!   `z = (W⁺ − n′(n′+1)/4)/σ`, `σ² = n′(n′+1)(2n′+1)/24 − Σ(t³ − t)/48` over the tie groups,
//!   no continuity correction, `p = 2·(1 − Φ(|z|))`, evaluated as `erfc(|z|/√2)` (scipy:
//!   `2·ndtr(−|z|)`), which keeps its digits far in the tail.
//!
//! No p-value when no non-zero difference is left.
//!
//! [`exact_permutation`] is the exact p-value *with* ties and zeros, which the tables do not
//! carry (they keep scipy's numbers) but the report's words use ([`super::verdict`]): zeros
//! dropped, `|d|` midranked, and all `2ⁿ′` sign flips of the midranks enumerated.

use super::rank::{average_ranks, tie_groups};
use super::special::normal_sf;

/// Largest `n` with the exact null distribution.
pub const EXACT_MAX_N: usize = 50;

/// Which null distribution gave the p-value.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Method {
    /// the exact distribution of `W⁺`
    Exact,
    /// the tie-corrected normal approximation
    Asymptotic,
}

/// The outcome of [`signed_rank`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SignedRank {
    /// two-sided p-value
    pub p: f64,
    /// `W⁺`, the sum of the ranks of the positive differences (zeros dropped)
    pub w_plus: f64,
    /// the number of non-zero differences `n′`
    pub n_nonzero: usize,
    /// which distribution gave `p`
    pub method: Method,
}

/// The two-sided signed-rank test of `d` (finite values); `None` when no difference is
/// non-zero (or a value is not finite).
pub fn signed_rank(d: &[f64]) -> Option<SignedRank> {
    if d.iter().any(|x| !x.is_finite()) {
        return None;
    }
    let nonzero: Vec<f64> = d.iter().copied().filter(|&x| x != 0.0).collect();
    let n = nonzero.len();
    if n == 0 {
        return None;
    }
    let abs: Vec<f64> = nonzero.iter().map(|x| x.abs()).collect();
    let ranks = average_ranks(&abs.iter().map(|&a| Some(a)).collect::<Vec<_>>());
    let w_plus: f64 = nonzero
        .iter()
        .zip(&ranks)
        .filter(|(x, _)| **x > 0.0)
        .map(|(_, r)| r)
        .sum();
    let groups = tie_groups(&abs);
    let has_ties = groups.iter().any(|&t| t > 1);
    let has_zeros = n < d.len();
    if !has_zeros && !has_ties && n <= EXACT_MAX_N {
        let w = w_plus as usize; // an integer: distinct ranks 1 … n
        return Some(SignedRank {
            p: exact_two_sided(n, w),
            w_plus,
            n_nonzero: n,
            method: Method::Exact,
        });
    }
    let nf = n as f64;
    let ties: f64 = groups
        .iter()
        .map(|&t| {
            let t = t as f64;
            t * t * t - t
        })
        .sum();
    let mean = nf * (nf + 1.0) * 0.25;
    let se = ((nf * (nf + 1.0) * (2.0 * nf + 1.0) - ties / 2.0) / 24.0).sqrt();
    let z = (w_plus - mean) / se;
    Some(SignedRank {
        p: 2.0 * normal_sf(z.abs()),
        w_plus,
        n_nonzero: n,
        method: Method::Asymptotic,
    })
}

/// Largest `n′` for which [`exact_permutation`] enumerates the sign flips (above it the
/// normal approximation is close enough for the report's one decision).
pub const PERMUTATION_MAX_N: usize = 20;

/// The exact two-sided permutation p-value of the signed-rank statistic of `d`, ties and
/// zeros allowed: zeros dropped (`n′` left, as [`signed_rank`]), `|d|` given midranks
/// `r₁ … rₙ′`, `W⁺ = Σ rᵢ` over the positive `dᵢ`, and under the null hypothesis each of the
/// `2ⁿ′` sign patterns equally likely. With `E = n′(n′+1)/4` (the mean of `W⁺`, about which
/// its null distribution is symmetric),
///
/// `p = #{patterns with |W⁺ − E| ≥ |w_obs − E|} / 2ⁿ′`,
///
/// which for a symmetric distribution equals `min(1, 2·min(P(W⁺ ≤ w), P(W⁺ ≥ w)))`, the
/// definition of the exact branch of [`signed_rank`] (so without ties the two agree bit for
/// bit). Midranks are multiples of ½, so the count runs over the integers `2rᵢ`: exact, and
/// every p an exact binary fraction. `None` when no difference is non-zero, `n′` exceeds
/// [`PERMUTATION_MAX_N`], or a value is not finite.
pub fn exact_permutation(d: &[f64]) -> Option<f64> {
    if d.iter().any(|x| !x.is_finite()) {
        return None;
    }
    let nonzero: Vec<f64> = d.iter().copied().filter(|&x| x != 0.0).collect();
    let n = nonzero.len();
    if n == 0 || n > PERMUTATION_MAX_N {
        return None;
    }
    let abs: Vec<Option<f64>> = nonzero.iter().map(|x| Some(x.abs())).collect();
    // twice the midranks: integers 2 … 2n
    let doubled: Vec<usize> = average_ranks(&abs)
        .iter()
        .map(|r| (2.0 * r).round() as usize)
        .collect();
    let total: usize = doubled.iter().sum(); // n(n + 1)
    let observed: usize = nonzero
        .iter()
        .zip(&doubled)
        .filter(|(x, _)| **x > 0.0)
        .map(|(_, r)| r)
        .sum();
    // counts[s]: sign patterns whose doubled W⁺ is s
    let mut counts = vec![0u64; total + 1];
    counts[0] = 1;
    let mut reach = 0;
    for &r in &doubled {
        reach += r;
        for s in (r..=reach).rev() {
            counts[s] += counts[s - r];
        }
    }
    // |W⁺ − E| ≥ |w − E| in doubled units: |2s − total| ≥ |2·observed − total|
    let far = (2 * observed).abs_diff(total);
    let extreme: u64 = counts
        .iter()
        .enumerate()
        .filter(|(s, _)| (2 * s).abs_diff(total) >= far)
        .map(|(_, c)| c)
        .sum();
    Some(extreme as f64 / (1u64 << n) as f64)
}

/// `min(1, 2·min(P(W⁺ ≤ w), P(W⁺ ≥ w)))` under the exact null distribution for `n ≤ 50`.
fn exact_two_sided(n: usize, w: usize) -> f64 {
    let max = n * (n + 1) / 2;
    let mut counts = vec![0u64; max + 1];
    counts[0] = 1;
    for k in 1..=n {
        let top = k * (k + 1) / 2;
        for s in (k..=top).rev() {
            counts[s] += counts[s - k];
        }
    }
    let below: u64 = counts[..=w.min(max)].iter().sum();
    let above: u64 = counts[w.min(max)..].iter().sum();
    let total = (1u64 << n) as f64;
    let tail = below.min(above) as f64 / total;
    (2.0 * tail).min(1.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exact_small() {
        // n = 1: W⁺ ∈ {0, 1}, each with probability ½ → p = 1
        assert_eq!(signed_rank(&[1.0]).unwrap().p, 1.0);
        // n = 5 all positive: W⁺ = 15, P(W⁺ ≥ 15) = 1/32 → p = 1/16
        let r = signed_rank(&[1.0, 2.0, 3.0, 4.0, 5.0]).unwrap();
        assert_eq!((r.p, r.w_plus, r.method), (0.0625, 15.0, Method::Exact));
    }

    #[test]
    fn distribution_sums_to_one() {
        for n in [1, 7, 50] {
            assert_eq!(exact_two_sided(n, n * (n + 1) / 4), 1.0);
        }
    }

    #[test]
    fn zeros_and_ties_go_asymptotic() {
        let r = signed_rank(&[0.0, 1.0, 2.0]).unwrap();
        assert_eq!((r.method, r.n_nonzero), (Method::Asymptotic, 2));
        let r = signed_rank(&[1.0, -1.0, 2.0]).unwrap();
        assert_eq!(r.method, Method::Asymptotic);
        assert_eq!(signed_rank(&[0.0, 0.0]), None);
        assert_eq!(signed_rank(&[]), None);
        assert_eq!(signed_rank(&[f64::NAN, 1.0]), None);
    }

    #[test]
    fn permutation_agrees_with_the_exact_branch_without_ties() {
        for d in [
            vec![1.0],
            vec![1.0, 2.0, 3.0, 4.0, 5.0],
            vec![-0.3, 1.2, 2.5, -4.0, 5.5, 6.1, -0.1, 8.0],
            (1..=20)
                .map(|k| k as f64 * if k % 3 == 0 { -1.0 } else { 1.0 })
                .collect(),
        ] {
            let r = signed_rank(&d).unwrap();
            assert_eq!(r.method, Method::Exact);
            assert_eq!(exact_permutation(&d), Some(r.p), "{d:?}");
        }
    }

    #[test]
    fn permutation_with_ties_and_zeros() {
        // four equal differences: only the all-positive and all-negative patterns are as far
        // from E as the observed one → 2/16, where the normal approximation says 0.046
        let d = [0.5; 4];
        assert_eq!(exact_permutation(&d), Some(0.125));
        let scipy = signed_rank(&d).unwrap();
        assert_eq!(scipy.method, Method::Asymptotic);
        assert!((scipy.p - 0.0455).abs() < 1e-3, "{}", scipy.p);
        // zeros are dropped first: the same as the three non-zero ones alone
        assert_eq!(exact_permutation(&[0.0, 1.0, 1.0, 1.0]), Some(0.25));
        // midranks 1.5, 1.5, 3, W⁺ = 4.5: |W⁺ − 3| = 1.5 is reached by W⁺ ∈ {0, 1.5, 4.5, 6}
        // in 1 + 2 + 2 + 1 = 6 of 8 patterns
        assert_eq!(exact_permutation(&[1.0, -1.0, 2.0]), Some(0.75));
        assert_eq!(exact_permutation(&[0.0, 0.0]), None);
        assert_eq!(exact_permutation(&[]), None);
        assert_eq!(exact_permutation(&[f64::INFINITY, 1.0]), None);
        assert_eq!(exact_permutation(&[1.0; 21]), None);
        assert_eq!(
            exact_permutation(&[1.0; 20]),
            Some(2.0 / (1u64 << 20) as f64)
        );
    }
}
