//! The one rule that decides whether a paired difference is one *this data supports*
//! (docs/studies.md §3, "When the report calls a difference supported"). The tables keep
//! scipy's numbers ([`super::ranking`]); every sentence of a report that calls a difference
//! supported, or not, takes its word from [`judge`].
//!
//! A comparison is a set of pairs `(x_first,r, x_second,r)` over the replicates where both
//! values are finite, `d_r = x_second,r − x_first,r` ([`Evidence::of`]). A family of
//! comparisons (a group's controllers against its best, or a claim's comparisons) is judged
//! together ([`judge`]), each comparison by the first rule that applies:
//!
//! 1. no pair → [`Verdict::NoPairs`];
//! 2. every `d_r` is 0 → [`Verdict::Identical`]: the two are equal in every replicate;
//! 3. two or more pairs and each side's values all equal (the replicates are identical, as in
//!    a study without `[random]` keys) → [`Verdict::Deterministic`]: no uncertainty was
//!    drawn, so nothing is tested;
//! 4. otherwise the signed-rank test. Its p-value is the exact permutation p-value
//!    ([`exact_permutation`]: midranks, all `2ⁿ′` sign flips) when `n′ ≤ 20` non-zero
//!    differences are left — equal to scipy's exact value without ties or zeros, and in place
//!    of the normal approximation, which is unreliable there, with them — and scipy's value
//!    ([`signed_rank`]) above 20. These p-values are Holm-adjusted over the family's tested
//!    comparisons (those of rule 4);
//! 5. `n′ < 6` → [`Verdict::TooFew`]: the two-sided exact test cannot reach p < 0.05 (its
//!    smallest p-value is `2/2ⁿ′`, 0.0625 for `n′ = 5`, ties or not);
//! 6. the adjusted p-value below [`ALPHA`] and the 95 % t-interval of the mean difference
//!    excluding 0 → [`Verdict::Supported`]; otherwise [`Verdict::NotSupported`].

use super::holm::holm;
use super::summary::MeanInterval;
use super::wilcoxon::{Method, SignedRank, exact_permutation, signed_rank};

/// The significance level of every statement that a difference is supported.
pub const ALPHA: f64 = 0.05;

/// The fewest non-zero differences with which a two-sided exact signed-rank p-value can be
/// below [`ALPHA`]: `2/2⁶ = 0.031`, while `2/2⁵ = 0.0625`.
pub const MIN_NONZERO: usize = 6;

/// Whether all of `values` are equal (`==`; true for none or one): a cell whose metric does
/// not vary over its replicates.
pub fn constant(values: &[f64]) -> bool {
    values.windows(2).all(|w| w[0] == w[1])
}

/// What one comparison's numbers are: the pairs' differences, their interval, scipy's and
/// the exact p-value.
#[derive(Debug, Clone, PartialEq)]
pub struct Evidence {
    /// `x_second − x_first` per pair, in replicate order
    pub d: Vec<f64>,
    /// mean, sd and 95 % t-interval of `d`
    pub interval: MeanInterval,
    /// scipy's signed-rank test of `d` (the tables' `wilcoxon_p`)
    pub scipy: Option<SignedRank>,
    /// the exact permutation p-value of `d` (`n′ ≤ 20`)
    pub exact: Option<f64>,
    /// the number of non-zero differences `n′`
    pub n_nonzero: usize,
    /// two or more pairs and each side's values all equal
    pub replicates_identical: bool,
}

impl Evidence {
    /// The evidence of `pairs` (`(x_first, x_second)` per replicate); a pair with a value
    /// that is not finite is left out.
    pub fn of(pairs: &[(f64, f64)]) -> Self {
        let kept: Vec<(f64, f64)> = pairs
            .iter()
            .copied()
            .filter(|(a, b)| a.is_finite() && b.is_finite())
            .collect();
        let d: Vec<f64> = kept.iter().map(|(a, b)| b - a).collect();
        let first: Vec<f64> = kept.iter().map(|p| p.0).collect();
        let second: Vec<f64> = kept.iter().map(|p| p.1).collect();
        Self {
            interval: MeanInterval::of(&d),
            scipy: signed_rank(&d),
            exact: exact_permutation(&d),
            n_nonzero: d.iter().filter(|x| **x != 0.0).count(),
            replicates_identical: kept.len() >= 2 && constant(&first) && constant(&second),
            d,
        }
    }

    /// The p-value the rule uses, before adjustment: the exact one where there is one,
    /// scipy's otherwise.
    pub fn p(&self) -> Option<f64> {
        self.exact.or(self.scipy.map(|s| s.p))
    }

    /// Whether the tables' p-value is scipy's normal approximation where the exact one is
    /// known (ties or zeros, `n′ ≤ 20`): there the two differ, and the words use the exact.
    pub fn approximated(&self) -> bool {
        self.exact.is_some() && self.scipy.is_some_and(|s| s.method == Method::Asymptotic)
    }

    /// Whether rule 4 applies: a test is made.
    fn tested(&self) -> bool {
        !self.d.is_empty() && self.n_nonzero > 0 && !self.replicates_identical
    }

    /// `+1` when the mean difference is positive, `−1` when negative, 0 otherwise.
    pub fn sign(&self) -> i8 {
        match self.interval.mean {
            Some(m) if m > 0.0 => 1,
            Some(m) if m < 0.0 => -1,
            _ => 0,
        }
    }
}

/// What the data says about one comparison, and why.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Verdict {
    /// no replicate where both values are finite
    NoPairs,
    /// every difference is 0
    Identical,
    /// the replicates are identical: every pair is the same, no test
    Deterministic {
        /// the one difference `x_second − x_first`
        difference: f64,
    },
    /// too few non-zero differences for the test to reach [`ALPHA`]
    TooFew {
        /// the non-zero differences `n′`
        n_nonzero: usize,
        /// how many are needed ([`MIN_NONZERO`])
        needed: usize,
        /// the Holm-adjusted p-value (exact)
        p: f64,
    },
    /// a difference this data supports
    Supported {
        /// the Holm-adjusted p-value
        p: f64,
    },
    /// the data cannot tell the two apart
    NotSupported {
        /// the Holm-adjusted p-value
        p: f64,
    },
}

impl Verdict {
    /// Whether the data supports the difference.
    pub fn supported(&self) -> bool {
        matches!(self, Self::Supported { .. })
    }

    /// The Holm-adjusted p-value of a tested comparison.
    pub fn p(&self) -> Option<f64> {
        match *self {
            Self::TooFew { p, .. } | Self::Supported { p } | Self::NotSupported { p } => Some(p),
            _ => None,
        }
    }

    /// Why, in words (the report's, for every claim it makes).
    pub fn reason(&self) -> String {
        match self {
            Self::NoPairs => "no replicate where both have a value: no comparison".to_owned(),
            Self::Identical => "the two are equal in every replicate: no difference".to_owned(),
            Self::Deterministic { .. } => "the replicates are identical — no uncertainty was \
                                           drawn; the difference is deterministic, not a \
                                           statistical finding"
                .to_owned(),
            Self::TooFew {
                n_nonzero, needed, ..
            } => format!(
                "{n_nonzero} non-zero difference{}: the two-sided exact signed-rank test cannot \
                 reach p < {ALPHA} with fewer than {needed}, so this data cannot support a \
                 difference",
                if *n_nonzero == 1 { "" } else { "s" }
            ),
            Self::Supported { .. } => "a difference this data supports".to_owned(),
            Self::NotSupported { .. } => "not distinguishable with this data".to_owned(),
        }
    }
}

/// Judges a family of comparisons together (the module's rule); one verdict per comparison,
/// in the order given.
pub fn judge(family: &[Evidence]) -> Vec<Verdict> {
    let p: Vec<Option<f64>> = family
        .iter()
        .map(|e| if e.tested() { e.p() } else { None })
        .collect();
    let adjusted = holm(&p);
    family
        .iter()
        .zip(adjusted)
        .map(|(e, adj)| {
            if e.d.is_empty() {
                return Verdict::NoPairs;
            }
            if e.n_nonzero == 0 {
                return Verdict::Identical;
            }
            if e.replicates_identical {
                return Verdict::Deterministic { difference: e.d[0] };
            }
            // a tested comparison has a p-value (its values are finite, one is non-zero)
            let p = adj.unwrap_or(1.0);
            if e.n_nonzero < MIN_NONZERO {
                return Verdict::TooFew {
                    n_nonzero: e.n_nonzero,
                    needed: MIN_NONZERO,
                    p,
                };
            }
            let m = &e.interval;
            let excludes_zero = m.low.is_some_and(|l| l > 0.0) || m.high.is_some_and(|h| h < 0.0);
            if p < ALPHA && excludes_zero {
                Verdict::Supported { p }
            } else {
                Verdict::NotSupported { p }
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn one(pairs: &[(f64, f64)]) -> (Evidence, Verdict) {
        let e = Evidence::of(pairs);
        let v = judge(std::slice::from_ref(&e))[0];
        (e, v)
    }

    #[test]
    fn no_pair_and_one_pair() {
        assert_eq!(one(&[]).1, Verdict::NoPairs);
        assert_eq!(one(&[(1.0, f64::NAN)]).1, Verdict::NoPairs);
        // n = 1: one non-zero difference, p = 1 exactly
        let (e, v) = one(&[(1.0, 2.0)]);
        assert_eq!(
            v,
            Verdict::TooFew {
                n_nonzero: 1,
                needed: 6,
                p: 1.0
            }
        );
        assert!(!e.replicates_identical);
        assert_eq!(one(&[(1.0, 1.0)]).1, Verdict::Identical);
    }

    #[test]
    fn two_pairs() {
        let (_, v) = one(&[(1.0, 2.0), (1.5, 2.7)]);
        assert_eq!(
            v,
            Verdict::TooFew {
                n_nonzero: 2,
                needed: 6,
                p: 0.5
            }
        );
    }

    #[test]
    fn four_replicates_with_ties_are_too_few_whatever_the_approximation_says() {
        // the differences are all 0.5 while the replicates vary: tested, all tied
        let pairs = [(1.0, 1.5), (2.0, 2.5), (3.0, 3.5), (4.0, 4.5)];
        let (e, v) = one(&pairs);
        assert!(e.approximated());
        assert!(
            e.scipy.unwrap().p < ALPHA,
            "the approximation claims too much"
        );
        assert_eq!(e.exact, Some(0.125));
        assert_eq!(
            v,
            Verdict::TooFew {
                n_nonzero: 4,
                needed: 6,
                p: 0.125
            }
        );
        assert!(!v.supported());
        assert!(
            v.reason()
                .contains("cannot reach p < 0.05 with fewer than 6")
        );
    }

    #[test]
    fn identical_replicates_are_deterministic_not_tested() {
        // the new user's study: 4 replicates, no random keys
        let (e, v) = one(&[(20.136, 20.5); 4]);
        assert!(e.replicates_identical);
        assert_eq!(
            v,
            Verdict::Deterministic {
                difference: 20.5 - 20.136
            }
        );
        assert_eq!(v.p(), None);
        assert!(
            v.reason()
                .starts_with("the replicates are identical — no uncertainty was drawn")
        );
        // also with many replicates: still not a statistical finding
        let (_, v) = one(&[(1.0, 2.0); 30]);
        assert!(matches!(v, Verdict::Deterministic { .. }));
        // identical replicates of equal controllers: identical
        assert_eq!(one(&[(1.0, 1.0); 4]).1, Verdict::Identical);
        // a cell that does not vary against one that does: tested
        let (e, _) = one(&[(1.0, 2.0), (1.0, 3.0)]);
        assert!(!e.replicates_identical);
        assert!(constant(&[]) && constant(&[3.0]) && !constant(&[3.0, 3.5]));
    }

    #[test]
    fn ten_clearly_separated_replicates_are_supported() {
        let pairs: Vec<(f64, f64)> = (0..10)
            .map(|r| {
                let x = 1.0 + 0.01 * r as f64;
                (x, x + 0.5 + 0.003 * r as f64)
            })
            .collect();
        let (e, v) = one(&pairs);
        // untied: the exact and scipy's exact p-value, 2/2¹⁰
        assert!(!e.approximated());
        assert_eq!(e.scipy.unwrap().p, 2.0 / 1024.0);
        assert_eq!(v, Verdict::Supported { p: 2.0 / 1024.0 });
        assert_eq!(e.sign(), 1);
        // and mixed signs: not supported
        let noisy: Vec<(f64, f64)> = (0..10)
            .map(|r| {
                (
                    1.0,
                    1.0 + if r % 2 == 0 { 0.1 } else { -0.1 } * (1.0 + r as f64),
                )
            })
            .collect();
        assert!(matches!(one(&noisy).1, Verdict::NotSupported { .. }));
    }

    #[test]
    fn the_family_is_holm_adjusted_over_its_tests() {
        let sep: Vec<(f64, f64)> = (0..6)
            .map(|r| (r as f64, r as f64 + 1.0 + 0.1 * r as f64))
            .collect();
        let fam = [
            Evidence::of(&sep),
            Evidence::of(&sep),
            Evidence::of(&[(1.0, 2.0); 6]), // deterministic: not in the family
        ];
        let v = judge(&fam);
        // 2/64 each, two tests: 4/64 = 0.0625, not below 0.05
        assert_eq!(v[0], Verdict::NotSupported { p: 0.0625 });
        assert_eq!(v[1], Verdict::NotSupported { p: 0.0625 });
        assert!(matches!(v[2], Verdict::Deterministic { .. }));
        let alone = judge(&fam[..1]);
        assert_eq!(alone[0], Verdict::Supported { p: 2.0 / 64.0 });
    }
}
