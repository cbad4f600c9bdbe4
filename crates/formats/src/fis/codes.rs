//! FIS rule codes: the term index of a proposition, negative for `not`, with a fractional
//! part for a hedge (fuzzylite's extension, also Octave's). One table, read and written.

use crate::prelude::*;

use fractrack_fuzzy::Hedge;

use super::FORMAT;
use crate::context::unrepresentable;
use crate::error::FormatError;

/// The fractional part of a code and the hedges it stands for.
const HEDGES: [(f64, &[Hedge]); 6] = [
    (0.01, &[Hedge::Seldom]),
    (0.05, &[Hedge::Somewhat]),
    (0.2, &[Hedge::Very]),
    (0.3, &[Hedge::Extremely]),
    (0.4, &[Hedge::Very, Hedge::Very]),
    (0.99, &[Hedge::Any]),
];

/// Hedges encoded by the fractional part of a rule code.
pub(super) fn hedges_of(frac: f64) -> Option<Vec<Hedge>> {
    let eq = |x: f64| (frac - x).abs() < 1e-6;
    if eq(0.0) || eq(1.0) {
        return Some(vec![]);
    }
    HEDGES
        .iter()
        .find(|(f, _)| eq(*f))
        .map(|(_, hedges)| hedges.to_vec())
}

/// The code of a proposition with `hedges` (`not` first) on term `term` (`None`: no term,
/// `any`).
pub(super) fn code(hedges: &[Hedge], term: Option<usize>) -> Result<f64, FormatError> {
    let (not, rest) = match hedges.split_first() {
        Some((Hedge::Not, rest)) => (true, rest),
        _ => (false, hedges),
    };
    let frac = if rest.is_empty() {
        0.0
    } else if let Some((f, _)) = HEDGES.iter().find(|(_, h)| *h == rest) {
        *f
    } else {
        let names: Vec<&str> = hedges.iter().map(|h| h.name()).collect();
        return Err(unrepresentable(
            FORMAT,
            format!("hedges `{}` have no FIS code", names.join(" ")),
        ));
    };
    let index = match term {
        Some(t) => t as f64 + 1.0,
        None => 0.0,
    };
    let c = index + frac;
    Ok(if not { -c } else { c })
}

/// A code as written: at most two decimals, exactly.
pub(super) fn text(c: f64) -> String {
    let s = format!("{c:.2}");
    let s = s.trim_end_matches('0').trim_end_matches('.').to_string();
    if s.is_empty() || s == "-" {
        "0".to_string()
    } else {
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_hedge_code_reads_back() {
        for (frac, hedges) in HEDGES {
            let c = code(hedges, Some(1)).unwrap();
            assert_eq!(c, 2.0 + frac);
            assert_eq!(hedges_of(c - 2.0).unwrap(), hedges.to_vec());
            let not: Vec<Hedge> = [Hedge::Not].iter().chain(hedges).copied().collect();
            assert_eq!(code(&not, Some(1)).unwrap(), -c);
        }
        assert_eq!(code(&[], Some(0)).unwrap(), 1.0);
        assert_eq!(text(-2.2), "-2.2");
        assert_eq!(text(0.0), "0");
        assert!(code(&[Hedge::Very, Hedge::Somewhat], Some(0)).is_err());
    }
}
