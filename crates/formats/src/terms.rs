//! Term construction shared by the readers.

use crate::prelude::*;

use fractrack_fuzzy::{Formula, FuzzyError, Term, TermKind};

/// A `Function` term with formula `text` (parentheses nested at most
/// [`crate::text::MAX_NESTING`] deep).
pub(crate) fn function(name: &str, text: &str) -> Result<Term, FuzzyError> {
    if let Some(col) = crate::text::too_deep(text) {
        return Err(FuzzyError::Formula {
            formula: text.chars().take(80).collect(),
            message: format!(
                "parentheses nested deeper than {} at character {col}",
                crate::text::MAX_NESTING
            ),
        });
    }
    Ok(Term::new(
        name,
        TermKind::Function {
            formula: Formula::parse(text)?,
        },
    ))
}

/// Whether fuzzylite's notation of this kind takes a trailing height parameter (for
/// `Discrete`: an odd number of values, the last being the height).
pub(crate) fn has_height(kind: &TermKind) -> bool {
    !matches!(
        kind,
        TermKind::Constant { .. } | TermKind::Linear { .. } | TermKind::Function { .. }
    )
}

/// [`Term::from_fuzzylite`], plus fuzzylite's height of a `Discrete` term (an odd number of
/// values: the last is the height).
pub(crate) fn from_fuzzylite(name: &str, class: &str, p: &[f64]) -> Result<Term, FuzzyError> {
    if class == "Discrete" && p.len() % 2 == 1 && p.len() >= 3 {
        let (height, pairs) = match p.split_last() {
            Some((h, rest)) => (*h, rest),
            None => (1.0, p),
        };
        return Ok(Term::from_fuzzylite(name, class, pairs)?.with_height(height));
    }
    Term::from_fuzzylite(name, class, p)
}
