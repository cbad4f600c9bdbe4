//! The one escaping rule per format for a user's text written into a file fractrack or
//! another program reads back:
//!
//! - a TOML string: the `toml` crate's serialisation (`toml::Value::String(s).to_string()`,
//!   or `toml::to_string` of a table), never `format!`; where it must stay on one line (a key,
//!   a value quoted in an error message: the serialiser writes a multi-line `"""` string for
//!   text with a line break), [`toml_one_line`];
//! - a TOML (or CSV, or any `#`) comment: [`one_line`], one line whatever the text holds (also a figure's title);
//! - a CSV field: the `csv` crate's writer, or [`csv_field`] (the same quoting) for a table
//!   written a field at a time;
//! - HTML and SVG: the report's `escape_html`, and for text a figure draws, [`visible`] (XML
//!   1.0 allows no control character but tab and line ends, so they are written as `\u{1b}`);
//! - a terminal: `fractrack_formats::escape_controls`.

use std::fmt::Write as _;

/// `text` fit for a comment that ends at the end of the line: every control character (the
/// line feed and carriage return too, which would end the comment and make the rest live
/// text) written as its Rust escape, `\u{a}`.
///
/// # Example
/// ```
/// use fractrack_results::escape::one_line;
/// assert_eq!(one_line("fair\n[controller]\nkp = 1"), "fair\\u{a}[controller]\\u{a}kp = 1");
/// assert_eq!(one_line("plain # text"), "plain # text");
/// ```
pub fn one_line(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        if c.is_control() {
            let _ = write!(out, "{}", c.escape_unicode());
        } else {
            out.push(c);
        }
    }
    out
}

/// `text` with every control character written out as `\u{…}` (tab and line ends too):
/// what a label or title that a figure draws, or that markup holds, shows of a user's text.
pub fn visible(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        if c.is_control() {
            out.extend(c.escape_unicode());
        } else {
            out.push(c);
        }
    }
    out
}

/// A path as a message shows it: [`visible`] of its display form, so that a file name holding a
/// line break or an escape sequence stays on its line of the terminal.
pub fn shown(path: &std::path::Path) -> String {
    visible(&path.display().to_string())
}

/// `text` as a one-line TOML basic string, quotes included: `\\`, `\"`, `\n`, `\t`, `\r` and
/// `\uXXXX` for the other control characters, everything else as it is. It reads back as
/// `text` both as a value and as a quoted key (a multi-line or literal string is not a key).
pub fn toml_one_line(text: &str) -> String {
    let mut out = String::with_capacity(text.len() + 2);
    out.push('"');
    for c in text.chars() {
        match c {
            '\\' => out.push_str("\\\\"),
            '"' => out.push_str("\\\""),
            '\n' => out.push_str("\\n"),
            '\t' => out.push_str("\\t"),
            '\r' => out.push_str("\\r"),
            c if c.is_control() => out.push_str(&format!("\\u{:04X}", u32::from(c))),
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

/// `field` as one CSV field, quoted exactly as the `csv` crate (which writes the study's
/// tables) quotes it: when it holds a comma, a quote, a line feed or a carriage return (its
/// quotes doubled), else as it is — so every CSV fractrack writes follows one rule.
///
/// # Example
/// ```
/// use fractrack_results::escape::csv_field;
/// assert_eq!(csv_field("line"), "line");
/// assert_eq!(csv_field(""), "");
/// assert_eq!(csv_field("a,\"b\""), "\"a,\"\"b\"\"\"");
/// ```
pub fn csv_field(field: &str) -> String {
    if field.is_empty() {
        // (alone on a record, the csv crate writes `""`; as one field of many, nothing)
        return String::new();
    }
    let mut w = csv::WriterBuilder::new()
        .terminator(csv::Terminator::Any(b'\n'))
        .from_writer(Vec::new());
    let written = w
        .write_record([field])
        .and_then(|()| w.flush().map_err(csv::Error::from))
        .ok()
        .and_then(|()| w.into_inner().ok())
        .and_then(|bytes| String::from_utf8(bytes).ok());
    match written {
        Some(mut text) => {
            text.pop(); // the record's terminator
            text
        }
        // (writing to memory does not fail)
        None => format!("\"{}\"", field.replace('"', "\"\"")),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const HOSTILE: [&str; 10] = [
        "new\nline",
        "carriage\rreturn",
        "quote\"d",
        "back\\slash",
        "\"\"\"",
        "# hash",
        "a,b",
        "<script>alert(1)</script>",
        "\u{1b}[31mred",
        "",
    ];

    #[test]
    fn a_comment_is_one_line() {
        for h in HOSTILE.iter().chain(&["nul\0byte"]) {
            let c = one_line(h);
            assert!(!c.chars().any(char::is_control), "{c:?}");
            let doc = format!("# {c}\nkey = 1\n");
            let parsed: toml::Table = toml::from_str(&doc).unwrap();
            assert_eq!(parsed.len(), 1, "{doc}");
        }
    }

    #[test]
    fn csv_fields_read_back_as_written() {
        let row: Vec<String> = HOSTILE.iter().map(|h| csv_field(h)).collect();
        let text = format!("{}\n", row.join(","));
        let mut r = csv::ReaderBuilder::new()
            .has_headers(false)
            .from_reader(text.as_bytes());
        let back: Vec<String> = r
            .records()
            .next()
            .unwrap()
            .unwrap()
            .iter()
            .map(str::to_owned)
            .collect();
        assert_eq!(back, HOSTILE);
    }

    #[test]
    fn a_toml_string_on_one_line_reads_back_as_value_and_key() {
        for text in [
            "plain",
            "a.b",
            "two\nlines",
            "q\"uote\\",
            "tab\tcr\r",
            "esc\u{1b}[31m",
            "\u{7f}",
            "é ≤ 1",
        ] {
            let quoted = toml_one_line(text);
            assert!(!quoted.contains('\n'), "{quoted}");
            let doc: toml::Table =
                toml::from_str(&format!("v = {quoted}\n{quoted} = 1\n")).unwrap();
            assert_eq!(doc["v"].as_str(), Some(text));
            assert_eq!(doc[text].as_integer(), Some(1));
        }
    }

    #[test]
    fn visible_text_holds_no_control_character() {
        assert_eq!(visible("a\u{1b}[31mb\nc"), "a\\u{1b}[31mb\\u{a}c");
        assert_eq!(visible("pid ≤ 3"), "pid ≤ 3");
    }
}
