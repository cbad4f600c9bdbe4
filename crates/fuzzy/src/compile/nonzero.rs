//! Which terms of an input can be nonzero where: fuzzification evaluates only those.
//!
//! Every term is 0 outside its support `[lo, hi]` ([`TermKind::support`]). Cut the real
//! line at the finite support ends `x₀ < x₁ < … < x_{n−1}` of all the input's terms: on
//! each open interval between two cuts and at each cut, the terms whose support meets it
//! are listed once, at build time. An evaluation finds the place of its input (a scan of
//! the cuts), writes 0 to every term's slot and evaluates the listed terms only — the same
//! memberships, computed by the same [`crate::Term::membership`]. With a partition of
//! triangles and shoulders (the paper's inputs) that is two terms out of five.

use alloc::vec::Vec;

use crate::term::{Term, TermKind};

/// The terms of one input that can be nonzero, per place of the input value.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Places {
    /// the finite support ends of the terms, sorted, without repeats
    cuts: Vec<f64>,
    /// per place `p` (`2k`: the open interval below `cuts[k]`, above `cuts[k − 1]`;
    /// `2k + 1`: the point `cuts[k]`; `2n`: above the last cut), the terms
    /// `terms[starts[p]..starts[p + 1]]`
    terms: Vec<usize>,
    starts: Vec<usize>,
}

/// Most cuts of one input handled by [`Places`] (more: every term is evaluated).
const MAX_CUTS: usize = 64;

impl Places {
    /// The places of the terms `terms`, or `None` when there are too many cuts.
    pub(crate) fn new(terms: &[Term]) -> Option<Places> {
        let support = |k: &TermKind| match k.support() {
            (lo, hi) if lo <= hi && !(lo == hi && lo.is_infinite()) => (lo, hi),
            // an empty, undefined or infinitely far support: evaluated everywhere
            _ => (f64::NEG_INFINITY, f64::INFINITY),
        };
        let mut cuts: Vec<f64> = terms
            .iter()
            .flat_map(|t| {
                let (lo, hi) = support(&t.kind);
                [lo, hi]
            })
            .filter(|x| x.is_finite())
            .collect();
        cuts.sort_unstable_by(f64::total_cmp);
        cuts.dedup();
        if cuts.len() > MAX_CUTS {
            return None;
        }
        let n = cuts.len();
        let at = |k: usize| cuts.get(k).copied();
        let (mut list, mut starts) = (Vec::new(), Vec::with_capacity(2 * n + 2));
        for p in 0..=2 * n {
            starts.push(list.len());
            let k = p / 2;
            let (below, above) = if p % 2 == 0 {
                // the open interval (cuts[k − 1], cuts[k])
                let lo = k.checked_sub(1).and_then(at).unwrap_or(f64::NEG_INFINITY);
                (lo, at(k).unwrap_or(f64::INFINITY))
            } else {
                let x = at(k).unwrap_or(f64::NAN);
                (x, x)
            };
            for (j, t) in terms.iter().enumerate() {
                let (lo, hi) = support(&t.kind);
                let meets = if p % 2 == 0 {
                    lo < above && hi > below
                } else {
                    lo <= below && hi >= above
                };
                if meets {
                    list.push(j);
                }
            }
        }
        starts.push(list.len());
        Some(Places {
            cuts,
            terms: list,
            starts,
        })
    }

    /// The terms that can be nonzero at `x` (not NaN).
    #[inline]
    pub(crate) fn at(&self, x: f64) -> &[usize] {
        let k = self.cuts.iter().take_while(|&&c| c < x).count();
        let p = if self.cuts.get(k) == Some(&x) {
            2 * k + 1
        } else {
            2 * k
        };
        match (self.starts.get(p), self.starts.get(p + 1)) {
            (Some(&s), Some(&e)) => self.terms.get(s..e).unwrap_or(&[]),
            _ => &[],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::formula::Vars;
    use alloc::vec;
    use proptest::prelude::*;

    fn vertex() -> impl Strategy<Value = f64> {
        prop_oneof![
            (-8i32..=8).prop_map(|k| f64::from(k) / 4.0),
            -2.0f64..2.0,
            Just(f64::INFINITY),
            Just(f64::NEG_INFINITY)
        ]
    }

    fn kind() -> impl Strategy<Value = TermKind> {
        let sorted = |n: usize| {
            prop::collection::vec(vertex(), n).prop_map(|mut v| {
                v.sort_by(f64::total_cmp);
                v
            })
        };
        prop_oneof![
            prop::collection::vec(vertex(), 3).prop_map(|v| TermKind::Triangle {
                a: v[0],
                b: v[1],
                c: v[2]
            }),
            prop::collection::vec(vertex(), 4).prop_map(|v| TermKind::Trapezoid {
                a: v[0],
                b: v[1],
                c: v[2],
                d: v[3]
            }),
            sorted(3).prop_map(|v| TermKind::Triangle {
                a: v[0],
                b: v[1],
                c: v[2]
            }),
            sorted(4).prop_map(|v| TermKind::Trapezoid {
                a: v[0],
                b: v[1],
                c: v[2],
                d: v[3]
            }),
            sorted(2).prop_map(|v| TermKind::Rectangle {
                start: v[0],
                end: v[1]
            }),
            (vertex(), vertex()).prop_map(|(start, end)| TermKind::Ramp { start, end }),
            (vertex(), 0.1f64..1.0).prop_map(|(center, width)| TermKind::Cosine { center, width }),
            (-1.0f64..1.0, 0.1f64..1.0).prop_map(|(mean, sd)| TermKind::Gaussian { mean, sd }),
            (vertex(), vertex()).prop_map(|(start, end)| TermKind::SShape { start, end }),
            (vertex(), vertex()).prop_map(|(start, end)| TermKind::ZShape { start, end }),
            prop::collection::vec(vertex(), 4).prop_map(|v| TermKind::PiShape {
                bottom_left: v[0],
                top_left: v[1],
                top_right: v[2],
                bottom_right: v[3],
            }),
        ]
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(2000))]

        /// Every term left out where `x` falls is 0 there, at the cuts too.
        #[test]
        fn terms_left_out_are_zero(
            kinds in prop::collection::vec(kind(), 1..6),
            xs in prop::collection::vec(prop_oneof![vertex(), -3.0f64..3.0], 30),
        ) {
            let terms: Vec<Term> = kinds
                .into_iter()
                .enumerate()
                .map(|(k, kind)| Term::new(alloc::format!("t{k}"), kind))
                .collect();
            let places = Places::new(&terms).unwrap();
            for x in xs {
                let listed = places.at(x);
                for (j, t) in terms.iter().enumerate() {
                    let m = t.membership(x, Vars::EMPTY);
                    prop_assert!(
                        listed.contains(&j) || m == 0.0,
                        "term {:?} is {} at {} but not listed", t.kind, m, x
                    );
                }
            }
        }
    }

    #[test]
    fn a_partition_of_triangles_lists_two_terms_inside_an_interval() {
        let inf = f64::INFINITY;
        let terms = [
            TermKind::Trapezoid {
                a: -inf,
                b: -inf,
                c: -1.0,
                d: -0.5,
            },
            TermKind::Triangle {
                a: -1.0,
                b: -0.5,
                c: 0.0,
            },
            TermKind::Triangle {
                a: -0.5,
                b: 0.0,
                c: 0.5,
            },
        ]
        .map(|k| Term::new("t", k));
        let p = Places::new(&terms).unwrap();
        assert_eq!(p.at(-0.25), &[1, 2]);
        assert_eq!(p.at(-0.5), &[0, 1, 2]);
        assert_eq!(p.at(-7.0), &[0]);
        assert_eq!(p.at(0.7), &[] as &[usize]);
    }
}
