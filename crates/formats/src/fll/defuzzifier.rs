//! FLL's `defuzzifier:` property, read and written: the one place of the format that knows
//! the defuzzifiers (`Centroid 200`, `WeightedAverage TakagiSugeno`).

use crate::prelude::*;

use fractrack_fuzzy::{Defuzzifier, MAX_RESOLUTION, WeightedKind};

use crate::context::Context;
use crate::error::FormatError;
use crate::text::Word;

/// The defuzzifier of the words after `defuzzifier:` on line `n`: a class name and, for the
/// weighted ones, an optional kind, for the others an optional resolution.
pub(super) fn parse(
    cx: &Context<'_>,
    n: usize,
    w: &[Word<'_>],
) -> Result<Defuzzifier, FormatError> {
    let Some(class) = w.first() else {
        return Err(cx.invalid(n, "an output needs a defuzzifier".to_string()));
    };
    let arg = w.get(1);
    if let Some(extra) = w.get(2) {
        return Err(cx.syntax(n, extra.column, "the end of the line", extra.text));
    }
    match class.text {
        "WeightedAverage" | "WeightedSum" => Defuzzifier::from_fuzzylite(
            class.text,
            None,
            arg.map(|a| a.text),
        )
        .map_err(|e| match arg {
            Some(a) => cx.syntax(n, a.column, "Automatic, TakagiSugeno or Tsukamoto", a.text),
            None => cx.engine(n, e),
        }),
        _ => {
            let resolution = match arg {
                None => None,
                Some(a) => Some(
                    a.text
                        .parse::<usize>()
                        .ok()
                        .filter(|k| (1..=MAX_RESOLUTION).contains(k))
                        .ok_or_else(|| {
                            cx.syntax(
                                n,
                                a.column,
                                &format!("an integer resolution from 1 to {MAX_RESOLUTION}"),
                                a.text,
                            )
                        })?,
                ),
            };
            Defuzzifier::from_fuzzylite(class.text, resolution, None)
                .map_err(|_| cx.syntax(n, class.column, "a defuzzifier class name", class.text))
        }
    }
}

/// fuzzylite's text of a defuzzifier (`Centroid 200`, `WeightedAverage TakagiSugeno`).
pub(super) fn text(d: &Defuzzifier) -> String {
    match d {
        Defuzzifier::WeightedAverage(k) | Defuzzifier::WeightedSum(k) => {
            if *k == WeightedKind::Automatic {
                format!("{} Automatic", d.fuzzylite_name())
            } else {
                format!("{} {}", d.fuzzylite_name(), k.name())
            }
        }
        _ => match d.resolution() {
            Some(res) => format!("{} {res}", d.fuzzylite_name()),
            None => d.fuzzylite_name().to_string(),
        },
    }
}
