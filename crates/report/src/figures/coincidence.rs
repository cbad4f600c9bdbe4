//! Curves that coincide within a pixel, and the legend notes that say so.

use std::fmt::Write as _;

/// Over which part of a run two curves coincide.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum Span {
    /// every sample
    Whole,
    /// from this time to the end, s
    From(f64),
    /// from the start until this time (the first sample where they part), s
    Until(f64),
}

/// Where two curves on the same time base stay within `tol` of each other: everywhere, or the
/// longer of the common end or the common start if it covers at least a quarter of the run
/// (`None` otherwise, or for different time bases).
fn coincide_span(ta: &[f64], va: &[f64], tb: &[f64], vb: &[f64], tol: f64) -> Option<Span> {
    let n = ta.len();
    if tb.len() != n || n < 2 || ta != tb || va.len() != n || vb.len() != n {
        return None;
    }
    let apart = |k: usize| {
        let (p, q) = (va[k], vb[k]);
        if p.is_finite() && q.is_finite() {
            (p - q).abs() > tol
        } else {
            p.is_finite() != q.is_finite()
        }
    };
    let Some(first) = (0..n).find(|k| apart(*k)) else {
        return Some(Span::Whole);
    };
    let last = (0..n).rev().find(|k| apart(*k)).unwrap_or(first);
    let (t0, t1) = (ta[0], ta[n - 1]);
    let quarter = 0.25 * (t1 - t0);
    let tail = if last + 1 < n {
        t1 - ta[last + 1]
    } else {
        -1.0
    };
    let head = ta[first] - t0;
    if tail >= head && tail >= quarter {
        Some(Span::From(ta[last + 1]))
    } else if head > tail && head >= quarter {
        Some(Span::Until(ta[first]))
    } else {
        None
    }
}

/// Groups of curves that coincide (see [`coincide_span`]): those equal everywhere, those
/// equal at the end (from the latest time of the group) and those equal at the start (until
/// the earliest); singletons are left out.
pub(super) fn coincident(curves: &[(&str, &[f64], &[f64])], tol: f64) -> Vec<(Vec<String>, Span)> {
    fn root(g: &mut [usize], mut i: usize) -> usize {
        while g[i] != i {
            g[i] = g[g[i]];
            i = g[i];
        }
        i
    }
    let n = curves.len();
    let mut spans: Vec<(usize, usize, Span)> = Vec::new();
    for a in 0..n {
        for b in a + 1..n {
            let (_, ta, va) = curves[a];
            let (_, tb, vb) = curves[b];
            if let Some(span) = coincide_span(ta, va, tb, vb, tol) {
                spans.push((a, b, span));
            }
        }
    }
    let mut out = Vec::new();
    for kind in 0..3 {
        let mut group: Vec<usize> = (0..n).collect();
        let mut time: Vec<Option<f64>> = vec![None; n];
        for &(a, b, span) in &spans {
            let t = match (kind, span) {
                (0, Span::Whole) => None,
                (1, Span::From(t)) | (2, Span::Until(t)) => Some(t),
                _ => continue,
            };
            let (ra, rb) = (root(&mut group, a), root(&mut group, b));
            let merged = match (time[ra], time[rb], t) {
                (x, y, Some(t)) => {
                    let all = [x, y, Some(t)].into_iter().flatten();
                    if kind == 1 {
                        all.reduce(f64::max)
                    } else {
                        all.reduce(f64::min)
                    }
                }
                _ => None,
            };
            group[rb] = ra;
            time[ra] = merged;
        }
        let mut roots: Vec<usize> = Vec::new();
        let mut groups: Vec<(Vec<String>, Span)> = Vec::new();
        for (i, (label, _, _)) in curves.iter().enumerate() {
            let r = root(&mut group, i);
            match roots.iter().position(|x| *x == r) {
                Some(k) => groups[k].0.push((*label).to_string()),
                None => {
                    roots.push(r);
                    let span = match (kind, time[r]) {
                        (1, Some(t)) => Span::From(t),
                        (2, Some(t)) => Span::Until(t),
                        _ => Span::Whole,
                    };
                    groups.push((vec![(*label).to_string()], span));
                }
            }
        }
        out.extend(groups.into_iter().filter(|g| g.0.len() > 1));
    }
    out
}

/// Notes "PANEL: A = B from t = 3.10 s" for every group of coinciding curves.
pub(super) fn coincidence_notes(panel: &str, groups: Vec<(Vec<String>, Span)>) -> Vec<String> {
    groups
        .into_iter()
        .map(|(g, span)| {
            let mut text = if panel.is_empty() {
                g.join(" = ")
            } else {
                format!("{panel}: {}", g.join(" = "))
            };
            match span {
                Span::Whole => {}
                Span::From(t) => {
                    let _ = write!(text, " from t = {t:.2} s");
                }
                Span::Until(t) => {
                    let _ = write!(text, " until t = {t:.2} s");
                }
            }
            text
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn coinciding_curves_are_grouped_with_their_span() {
        let t: Vec<f64> = (0..100).map(f64::from).collect();
        let a: Vec<f64> = t.iter().map(|t| t.sin()).collect();
        let b: Vec<f64> = a.iter().map(|v| v + 1e-4).collect();
        let c: Vec<f64> = t
            .iter()
            .map(|t| if *t < 20.0 { 5.0 } else { t.sin() })
            .collect();
        let d: Vec<f64> = t
            .iter()
            .map(|t| if *t < 60.0 { t.sin() } else { 9.0 })
            .collect();
        let e: Vec<f64> = t.iter().map(|t| t.cos()).collect();
        let curves = [
            ("A", &t[..], &a[..]),
            ("B", &t[..], &b[..]),
            ("C", &t[..], &c[..]),
            ("D", &t[..], &d[..]),
            ("E", &t[..], &e[..]),
        ];
        let notes = coincidence_notes("K_P", coincident(&curves, 1e-3));
        assert_eq!(
            notes,
            [
                "K_P: A = B",
                "K_P: A = B = C from t = 20.00 s",
                "K_P: A = B = D until t = 60.00 s",
            ]
        );
        let ab = coincident(&curves[..2], 1e-3);
        assert_eq!(coincidence_notes("", ab), ["A = B"]);
        // parting for good before the last quarter and meeting only briefly: no note
        let f: Vec<f64> = t
            .iter()
            .map(|t| if *t < 90.0 { 7.0 } else { t.sin() })
            .collect();
        assert!(coincident(&[curves[0], ("F", &t[..], &f[..])], 1e-3).is_empty());
    }
}
