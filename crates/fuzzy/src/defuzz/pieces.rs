//! The straight pieces of piecewise-linear output terms, tabulated once at build time.

use alloc::vec::Vec;

use crate::defuzz::crossings::crossing;
use crate::defuzz::line::Line;
use crate::defuzz::scratch::MAX_SCRATCH;
use crate::formula::Vars;
use crate::norm::TNorm;
use crate::term::Term;

/// A term's straight line on one interval of a [`PlTable`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Cell {
    /// the term
    pub term: usize,
    /// its value at the interval's left end
    pub y0: f64,
    /// its slope (1 per unit of the output)
    pub slope: f64,
    /// `1/slope`, 0 for a flat line (where a clipping level is reached: one product)
    pub inv: f64,
}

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
    /// the nonzero terms of interval `i`: `cells[starts[i]..starts[i + 1]]`
    pub(crate) cells: Vec<Cell>,
    pub(crate) starts: Vec<usize>,
    /// per interval with two cells, where their lines cross
    /// ([`crate::defuzz::crossings::crossing`]); NaN elsewhere
    pub(crate) cross: Vec<f64>,
    /// per interval with two cells of which one is nonincreasing and the other
    /// nondecreasing, not both flat, and at every point of the interval one of them
    /// nonnegative (the case of [`crate::defuzz::crossings::opposed`]): whether the first is
    /// the nonincreasing one, and where their lines cross (possibly outside the interval);
    /// `None` for the other intervals
    pub(crate) opposed: Vec<Option<(bool, f64)>>,
    /// most terms nonzero on one interval
    pub(crate) max_cells: usize,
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
        let mut cells = Vec::new();
        let mut starts = Vec::with_capacity(n + 1);
        let mut max_cells = 0;
        let mut cross = Vec::with_capacity(n);
        let mut opposed = Vec::with_capacity(n);
        for (i, w) in xs.windows(2).enumerate() {
            let start = cells.len();
            starts.push(start);
            for term in 0..terms.len() {
                if let Some(&Some((y0, slope))) = lines.get(term * n + i) {
                    let inv = if slope != 0.0 { 1.0 / slope } else { 0.0 };
                    cells.push(Cell {
                        term,
                        y0,
                        slope,
                        inv,
                    });
                }
            }
            max_cells = max_cells.max(cells.len() - start);
            let line = |c: &Cell| Line::new(c.y0, c.slope, 0.0, TNorm::Minimum);
            let (cr, opp) = match (w, cells.get(start..)) {
                ([a, b], Some([c0, c1])) => {
                    let x01 = crossing(*a, *b, &line(c0), &line(c1));
                    // the aggregate never needs its floor 0: at every point one of the lines
                    // is nonnegative (their maximum is convex: checked at its corner and ends)
                    let at = |c: &Cell, x: f64| c.y0 + c.slope * (x - a);
                    let floorless = [*a, x01, *b]
                        .iter()
                        .all(|&x| at(c0, x).max(at(c1, x)) >= 0.0);
                    // where the lines (extended) cross: they are not both flat
                    let xc = a + (c1.y0 - c0.y0) / (c0.slope - c1.slope);
                    let opp = if !floorless || (c0.slope == 0.0 && c1.slope == 0.0) {
                        None
                    } else if c0.slope <= 0.0 && c1.slope >= 0.0 {
                        Some((true, xc))
                    } else if c0.slope >= 0.0 && c1.slope <= 0.0 {
                        Some((false, xc))
                    } else {
                        None
                    };
                    (x01, opp)
                }
                _ => (f64::NAN, None),
            };
            cross.push(cr);
            opposed.push(opp);
        }
        starts.push(cells.len());
        Some(PlTable {
            xs,
            lines,
            spans,
            cells,
            starts,
            cross,
            opposed,
            max_cells,
        })
    }
}

impl PlTable {
    /// The nonzero terms of interval `i` (see [`PlTable::cells`]).
    #[inline]
    pub(crate) fn cells(&self, i: usize) -> &[Cell] {
        match (self.starts.get(i), self.starts.get(i + 1)) {
            (Some(&s), Some(&e)) => self.cells.get(s..e).unwrap_or(&[]),
            _ => &[],
        }
    }
}
