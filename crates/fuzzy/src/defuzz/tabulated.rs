//! The exact integral of the common Mamdani output, straight from its tabulated pieces:
//! piecewise-linear terms, maximum aggregation, and activations that share one implication
//! (`min` or product).
//!
//! Activations of one term merge into the strongest (`max(I(t, w₁), I(t, w₂)) = I(t, max(w₁,
//! w₂))`), kept in a dense per-term array; only the intervals where an activated term is
//! nonzero are visited, and on each the few activated lines go to the closed forms of
//! [`crate::defuzz::crossings`] — no search, no buffer growing; a piece of two opposed terms
//! (one falling, one rising) and a single clipped term take the cheaper closed forms there.
//! The general walk ([`crate::defuzz::exact`]) on the same table integrates the same set,
//! equal to rounding.

use core::cmp::Ordering;

use crate::defuzz::Activated;
use crate::defuzz::crossings::{self, SMALL};
use crate::defuzz::line::Line;
use crate::defuzz::pieces::{Cell, PlTable};
use crate::defuzz::sink::Sink;
use crate::norm::{SNorm, TNorm};

/// Integrates the maximum of the activations `acts` over `table`'s pieces into `sink`, or
/// returns `false` (and does nothing) when this path does not apply: activations with
/// different implications, an implication other than `min` or product, a degree that is not
/// positive (NaN included), or more than [`SMALL`] terms on one interval. `degrees` holds one
/// 0 per term and is left so.
pub(crate) fn maximum(
    sink: &mut impl Sink,
    acts: &[Activated],
    table: &PlTable,
    degrees: &mut [f64],
) -> bool {
    let Some(first) = acts.first() else {
        return true;
    };
    let imp = first.implication;
    let imp_t = match imp {
        None | Some(TNorm::Minimum) => TNorm::Minimum,
        Some(TNorm::AlgebraicProduct) => TNorm::AlgebraicProduct,
        Some(_) => return false,
    };
    // a positive degree marks its term as activated in the dense array (0 = not activated)
    if table.max_cells > SMALL
        || degrees.len() < table.spans.len()
        || acts
            .iter()
            .any(|a| a.implication != imp || a.degree.partial_cmp(&0.0) != Some(Ordering::Greater))
    {
        return false;
    }
    let n = table.xs.len().saturating_sub(1);
    let (mut lo, mut hi) = (n, 0usize);
    for a in acts {
        if let (Some(d), Some(&(s, e))) = (degrees.get_mut(a.term), table.spans.get(a.term)) {
            *d = d.max(a.degree);
            lo = lo.min(s);
            hi = hi.max(e);
        }
    }
    let none = Line::new(0.0, 0.0, 0.0, imp_t);
    // a cell's line activated with degree `w`
    let line = |c: &Cell, w: f64| Line::new(c.y0, c.slope, w, imp_t);
    // one activated term on an interval: clipped (min, the slope's inverse tabulated) or
    // scaled (product)
    let single = |a: f64, b: f64, c: &Cell, w: f64, sink: &mut _| match imp_t {
        TNorm::Minimum => crossings::clipped(a, b, c.y0, c.slope, c.inv, w, sink),
        _ => crossings::one(a, b, &line(c, w), sink),
    };
    let degree = |t: usize| degrees.get(t).copied().unwrap_or(0.0);
    for i in lo..hi {
        let (Some(&a), Some(&b)) = (table.xs.get(i), table.xs.get(i + 1)) else {
            continue;
        };
        match *table.cells(i) {
            [] => {}
            [c] => {
                let w = degree(c.term);
                if w > 0.0 {
                    single(a, b, &c, w, sink);
                }
            }
            // the common case (two overlapping terms), its crossing tabulated
            [c0, c1] => {
                let (w0, w1) = (degree(c0.term), degree(c1.term));
                match (w0 > 0.0, w1 > 0.0) {
                    (true, true) if imp_t == TNorm::Minimum => {
                        let l = |c: &Cell, w: f64| ((c.y0, c.slope, c.inv), w);
                        match table.opposed.get(i).copied().flatten() {
                            Some((true, xc)) => {
                                crossings::opposed(a, b, l(&c0, w0), l(&c1, w1), xc, sink)
                            }
                            Some((false, xc)) => {
                                crossings::opposed(a, b, l(&c1, w1), l(&c0, w0), xc, sink)
                            }
                            None => {
                                let x01 = table.cross.get(i).copied().unwrap_or(f64::NAN);
                                let (l0, l1) = (line(&c0, w0), line(&c1, w1));
                                crossings::two_clipped(a, b, &l0, &l1, x01, sink);
                            }
                        }
                    }
                    (true, true) => crossings::piece(
                        a,
                        b,
                        &[line(&c0, w0), line(&c1, w1)],
                        SNorm::Maximum,
                        sink,
                    ),
                    (true, false) => single(a, b, &c0, w0, sink),
                    (false, true) => single(a, b, &c1, w1, sink),
                    (false, false) => {}
                }
            }
            ref cells => {
                let mut lines = [none; SMALL];
                let mut k = 0usize;
                for c in cells {
                    let w = degree(c.term);
                    // written always, kept when activated: no branch on the data (k stays
                    // below the number of cells, at most SMALL)
                    if let Some(slot) = lines.get_mut(k) {
                        *slot = line(c, w);
                    }
                    k += usize::from(w > 0.0);
                }
                if let Some(lines @ [_, ..]) = lines.get(..k) {
                    crossings::piece(a, b, lines, SNorm::Maximum, sink);
                }
            }
        }
    }
    for a in acts {
        if let Some(d) = degrees.get_mut(a.term) {
            *d = 0.0;
        }
    }
    true
}
