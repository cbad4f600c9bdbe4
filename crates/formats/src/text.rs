//! Small text helpers shared by the readers and writers: numbers, words with their columns.

use crate::prelude::*;
use core::fmt::Write as _;

/// Formats a number so that reading it back gives the same `f64` (shortest round-trip form),
/// without a trailing `.0` on integers; `nan`, `inf`, `-inf` for the special values.
pub(crate) fn num(x: f64) -> String {
    if x.is_nan() {
        "nan".to_string()
    } else if x.is_infinite() {
        if x > 0.0 { "inf" } else { "-inf" }.to_string()
    } else if x == libm::trunc(x) && x.abs() < 1e15 {
        // integral: no exponent, no ".0"; keep the sign of -0
        if x == 0.0 && x.is_sign_negative() {
            "-0".to_string()
        } else {
            format!("{x:.0}")
        }
    } else {
        // Debug prints the shortest representation that round-trips, with an exponent for
        // very large or small magnitudes.
        format!("{x:?}")
    }
}

/// Parses a number as the formats write them: decimal or exponent notation, `nan`, `inf`,
/// `Inf`, `-Inf`, `infinity` (any case).
pub(crate) fn parse_num(s: &str) -> Option<f64> {
    let t = s.trim();
    if t.is_empty() {
        return None;
    }
    t.parse::<f64>().ok()
}

/// A word of a line with its 1-based column (in characters).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Word<'a> {
    pub text: &'a str,
    pub column: usize,
}

/// Splits `line` at whitespace, remembering each word's column. `offset` is the column of
/// `line`'s first character minus 1.
pub(crate) fn words(line: &str, offset: usize) -> Vec<Word<'_>> {
    let mut out = Vec::new();
    let mut start: Option<(usize, usize)> = None; // (byte index, column)
    let mut col = offset;
    for (i, ch) in line.char_indices() {
        col += 1;
        if ch.is_whitespace() {
            if let Some((b, c)) = start.take() {
                out.push(Word {
                    text: &line[b..i],
                    column: c,
                });
            }
        } else if start.is_none() {
            start = Some((i, col));
        }
    }
    if let Some((b, c)) = start {
        out.push(Word {
            text: &line[b..],
            column: c,
        });
    }
    out
}

/// Column (1-based, in characters) of byte index `byte` of `line`.
pub(crate) fn column_of(line: &str, byte: usize) -> usize {
    line.get(..byte).map_or(1, |s| s.chars().count() + 1)
}

/// Deepest parenthesis nesting the readers hand to the engine's rule and formula parsers
/// (which recurse on parentheses).
pub(crate) const MAX_NESTING: usize = 64;

/// The 1-based column where `s`'s parentheses nest deeper than [`MAX_NESTING`], if they do.
pub(crate) fn too_deep(s: &str) -> Option<usize> {
    let mut depth = 0usize;
    for (k, c) in s.chars().enumerate() {
        match c {
            '(' => {
                depth += 1;
                if depth > MAX_NESTING {
                    return Some(k + 1);
                }
            }
            ')' => depth = depth.saturating_sub(1),
            _ => {}
        }
    }
    None
}

/// Quotes a found token for an error message (control characters escaped, see
/// [`escape_controls`]).
pub(crate) fn found(s: &str) -> String {
    if s.is_empty() {
        "the end of the line".to_string()
    } else {
        format!("`{}`", escape_controls(s))
    }
}

/// Untrusted text made safe to print on a terminal: every control character (escape
/// sequences, NUL, carriage return, the C1 controls) but the line feed and the tab is written
/// as its Rust escape `\u{1b}`, so a file cannot clear the screen or set the title through an
/// error message. Every command's final error message passes through it.
pub fn escape_controls(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        if c.is_control() && c != '\n' && c != '\t' {
            let _ = write!(out, "{}", c.escape_unicode());
        } else {
            out.push(c);
        }
    }
    out
}

/// Lines of `message` longer than `max` characters cut to `max` characters around `column`
/// (1-based, of the quoted source line; a gutter `N | ` before the text is kept), with `…`
/// where text was cut, so that an error on a 40 kB line stays readable.
pub fn shorten_lines(message: &str, column: usize, max: usize) -> String {
    let mut out = String::with_capacity(message.len().min(4 * max));
    for (k, line) in message.split('\n').enumerate() {
        if k > 0 {
            out.push('\n');
        }
        let n = line.chars().count();
        if n <= max {
            out.push_str(line);
            continue;
        }
        let (gutter, text) = match line.find("| ") {
            Some(g) if g < 12 => line.split_at(g + 2),
            _ => ("", line),
        };
        let chars: Vec<char> = text.chars().collect();
        let start = column.saturating_sub(1 + max / 2).min(chars.len());
        let end = (start + max).min(chars.len());
        out.push_str(gutter);
        if start > 0 {
            out.push('…');
        }
        out.extend(&chars[start..end]);
        if end < chars.len() {
            out.push('…');
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_round_trip() {
        for x in [
            0.0,
            -0.0,
            1.0,
            -2.0,
            0.1,
            1.0 / 3.0,
            1e-300,
            1e300,
            123456789.125,
            5e-324,
            f64::MAX,
            -f64::MIN_POSITIVE,
        ] {
            let s = num(x);
            let y = parse_num(&s).unwrap();
            assert_eq!(x.to_bits(), y.to_bits(), "{x} -> {s}");
        }
        assert_eq!(num(20.0), "20");
        assert_eq!(num(0.175), "0.175");
        assert!(parse_num(&num(f64::NAN)).unwrap().is_nan());
        assert_eq!(parse_num("-Inf"), Some(f64::NEG_INFINITY));
        assert_eq!(parse_num("Inf"), Some(f64::INFINITY));
        assert_eq!(parse_num("NaN").map(f64::is_nan), Some(true));
        assert_eq!(parse_num("x"), None);
    }

    #[test]
    fn words_have_columns() {
        let w = words("  ab  c", 0);
        assert_eq!(
            w[0],
            Word {
                text: "ab",
                column: 3
            }
        );
        assert_eq!(
            w[1],
            Word {
                text: "c",
                column: 7
            }
        );
        assert_eq!(column_of("aé b", 4), 4);
    }

    #[test]
    fn control_characters_are_escaped_and_long_lines_cut_around_the_column() {
        assert_eq!(
            escape_controls("a\u{1b}[2J\0b\r\nc\t"),
            "a\\u{1b}[2J\\u{0}b\\u{d}\nc\t"
        );
        assert_eq!(found("x\u{7}"), "`x\\u{7}`");
        let long = format!("1 | {}X{}", "a".repeat(1000), "b".repeat(1000));
        let caret = format!("  | {}^", " ".repeat(1000));
        let cut = shorten_lines(&format!("head\n{long}\n{caret}"), 1001, 20);
        let lines: Vec<&str> = cut.split('\n').collect();
        assert_eq!(lines[0], "head");
        assert_eq!(
            lines[1],
            format!("1 | …{}X{}…", "a".repeat(10), "b".repeat(9))
        );
        assert_eq!(lines[2], format!("  | …{}^", " ".repeat(10)));
    }
}
