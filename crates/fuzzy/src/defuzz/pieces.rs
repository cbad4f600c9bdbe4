//! The straight pieces of piecewise-linear output terms, tabulated once at build time.

use alloc::vec::Vec;

use crate::defuzz::scratch::MAX_SCRATCH;
use crate::formula::Vars;
use crate::term::Term;

/// The straight pieces of every term of a piecewise-linear output, precomputed at build time
/// on the intervals between consecutive breakpoints of all its terms.
#[derive(Debug, Clone)]
pub(crate) struct PlTable {
    /// sorted breakpoints in `[min, max]`, both ends included
    pub(crate) xs: Vec<f64>,
    /// `(value at the interval's left end, slope)` of term `t` on interval `i` at
    /// `[t · (xs.len() − 1) + i]`; `None` where the term is 0
    pub(crate) lines: Vec<Option<(f64, f64)>>,
    /// per term, the intervals `first..end` outside which it is 0
    pub(crate) spans: Vec<(usize, usize)>,
}

impl PlTable {
    pub(crate) fn new(terms: &[Term], min: f64, max: f64) -> Option<PlTable> {
        if !terms.iter().all(|t| t.kind.is_piecewise_linear()) {
            return None;
        }
        let mut xs = alloc::vec![min, max];
        for t in terms {
            t.kind.breakpoints(&mut |x| {
                if x > min && x < max {
                    xs.push(x)
                }
            });
        }
        xs.sort_unstable_by(f64::total_cmp);
        xs.dedup();
        let n = xs.len() - 1;
        if terms.len().saturating_mul(n) > MAX_SCRATCH {
            // too large to tabulate: the integrator finds the lines at evaluation instead
            return None;
        }
        let mut lines = Vec::with_capacity(terms.len() * n);
        for t in terms {
            for w in xs.windows(2) {
                let [a, b] = *w else { continue };
                let (x1, x2) = (a + (b - a) / 3.0, a + 2.0 * (b - a) / 3.0);
                let (y1, y2) = (t.membership(x1, Vars::EMPTY), t.membership(x2, Vars::EMPTY));
                lines.push(if y1 == 0.0 && y2 == 0.0 {
                    None
                } else {
                    let slope = (y2 - y1) / (x2 - x1);
                    Some((y1 - slope * (x1 - a), slope))
                });
            }
        }
        let spans = lines
            .chunks(n.max(1))
            .map(|row| {
                let first = row.iter().position(Option::is_some).unwrap_or(0);
                let end = row.iter().rposition(Option::is_some).map_or(0, |k| k + 1);
                (first, end.max(first))
            })
            .collect();
        Some(PlTable { xs, lines, spans })
    }
}
