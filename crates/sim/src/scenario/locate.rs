//! Parse errors of scenario text, pointed at the offending key.
//!
//! The `kind`-tagged tables and those read part by part ([`super::kind`]) take their whole
//! table before they check a key, so the parser blames the table: its span is the table's
//! header. When the message names (in backquotes) a key that the table gives, the error is
//! moved to that key's line and column instead; otherwise it stays where the parser put it.

use std::ops::Range;

use toml_edit::{ImDocument, Item, Table, Value};

use super::MAX_ECHO;
use crate::error::SimError;

/// The error `e` of parsing `text` (from `origin`) as the scenario error: the parser's
/// message with its excerpt, at the offending key's line when the parser blamed its table.
pub(super) fn parse_error(text: &str, origin: &str, e: &toml::de::Error) -> SimError {
    let located = e
        .span()
        .and_then(|span| key_span(text, span, e.message()))
        .map(|span| render(text, &span, e.message()));
    // a table the document lacks has no line: the message alone (not the document's first
    // line, which may be a comment)
    let missing_table = missing_table(text, e.message());
    let (message, start) = match (located, missing_table) {
        (Some((message, start)), _) => (message, Some(start)),
        (None, Some(table)) => (
            format!(
                "{}: the scenario has no [{table}] table (required)",
                e.message()
            ),
            None,
        ),
        (None, None) => (e.to_string(), e.span().map(|s| s.start)),
    };
    // the parser quotes the line: its control characters escaped, a long line cut around the
    // error's column
    let column = start.map_or(1, |start| {
        let before = text.get(..start).unwrap_or("");
        let line = before.rfind('\n').map_or(0, |i| i + 1);
        before[line..].chars().count() + 1
    });
    let message = fractrack_formats::escape_controls(message.trim_end());
    SimError::ParseScenario {
        origin: fractrack_formats::escape_controls(origin),
        message: fractrack_formats::shorten_lines(&message, column, MAX_ECHO),
    }
}

/// The keys that `message` names in backquotes (`` `kp` ``, or `` `kp = 2` `` with its
/// value), in order.
fn named_keys(message: &str) -> impl Iterator<Item = &str> {
    message
        .split('`')
        .skip(1)
        .step_by(2)
        .filter_map(|quoted| quoted.split([' ', '=']).next())
}

/// The span of the key of the table at `span` that `message` names first, if the parser
/// blamed a table (its header, or an inline table) and the message names one of its keys.
fn key_span(text: &str, span: Range<usize>, message: &str) -> Option<Range<usize>> {
    let doc = ImDocument::parse(text).ok()?;
    let mut tables = Vec::new();
    find_tables(doc.as_item(), &span, &mut tables);
    // the innermost table that gives the key
    named_keys(message).find_map(|name| tables.iter().rev().find_map(|t| t.key_span(name)))
}

/// The scenario's tables (the top-level keys of [`super::Scenario`]).
const TABLES: [&str; 7] = [
    "robot",
    "trajectory",
    "controller",
    "simulation",
    "disturbances",
    "limits",
    "sensing",
];

/// The table that `message` says is missing (`missing field `controller``) when the
/// document lacks it: that error has no line of its own.
fn missing_table<'m>(text: &str, message: &'m str) -> Option<&'m str> {
    let name = message.strip_prefix("missing field `")?.strip_suffix('`')?;
    let doc = ImDocument::parse(text).ok()?;
    (TABLES.contains(&name) && !doc.as_table().contains_key(name)).then_some(name)
}

/// A table or an inline table, for looking up a key's span.
enum AnyTable<'a> {
    Table(&'a Table),
    Inline(&'a toml_edit::InlineTable),
}

impl AnyTable<'_> {
    fn key_span(&self, name: &str) -> Option<Range<usize>> {
        match self {
            AnyTable::Table(t) => t.key(name)?.span(),
            AnyTable::Inline(t) => t.key(name)?.span(),
        }
    }
}

/// The tables whose span (a header, or a whole inline table) starts where `span` starts,
/// outermost first (the document and a header on its first line both start at 0).
fn find_tables<'a>(item: &'a Item, span: &Range<usize>, found: &mut Vec<AnyTable<'a>>) {
    match item {
        Item::Table(t) => find_in_table(t, span, found),
        Item::Value(v) => find_in_value(v, span, found),
        Item::ArrayOfTables(a) => a.iter().for_each(|t| find_in_table(t, span, found)),
        Item::None => {}
    }
}

fn find_in_table<'a>(t: &'a Table, span: &Range<usize>, found: &mut Vec<AnyTable<'a>>) {
    if t.span().is_some_and(|s| s.start == span.start) {
        found.push(AnyTable::Table(t));
    }
    t.iter()
        .for_each(|(_, item)| find_tables(item, span, found));
}

fn find_in_value<'a>(v: &'a Value, span: &Range<usize>, found: &mut Vec<AnyTable<'a>>) {
    match v {
        Value::InlineTable(t) => {
            if t.span().is_some_and(|s| s.start == span.start) {
                found.push(AnyTable::Inline(t));
            }
            t.iter().for_each(|(_, v)| find_in_value(v, span, found));
        }
        Value::Array(a) => a.iter().for_each(|v| find_in_value(v, span, found)),
        _ => {}
    }
}

/// The parser's message form (`TOML parse error at line L, column C`, the line, a caret
/// under the key, the message) for `span`, and where it starts.
fn render(text: &str, span: &Range<usize>, message: &str) -> (String, usize) {
    let before = text.get(..span.start).unwrap_or("");
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    let line = before.matches('\n').count() + 1;
    let column = before[line_start..].chars().count();
    let content = text[line_start..].split('\n').next().unwrap_or("");
    let content = content.strip_suffix('\r').unwrap_or(content);
    let width = text
        .get(span.clone())
        .map_or(1, |k| k.chars().count().max(1));
    let gutter = " ".repeat(line.to_string().len() + 1);
    (
        format!(
            "TOML parse error at line {line}, column {}\n{gutter}|\n{line} | {content}\n{gutter}|{}{}\n{message}\n",
            column + 1,
            " ".repeat(column + 1),
            "^".repeat(width)
        ),
        span.start,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keys_named_in_backquotes() {
        let keys: Vec<&str> =
            named_keys("unknown field `kq`, expected one of `kx`, `ky = 2`").collect();
        assert_eq!(keys, ["kq", "kx", "ky"]);
    }

    #[test]
    fn a_header_span_moves_to_the_key() {
        let text = "# c\n[controller]\nkind = \"pid\"\n\nkd = 1\nkp = \"x\"\n";
        let header = text.find("[controller]").unwrap();
        let span = key_span(text, header..header + 12, "invalid type in `kp`").unwrap();
        assert_eq!(&text[span.clone()], "kp");
        let (message, _) = render(text, &span, "invalid type in `kp`");
        assert!(
            message
                .starts_with("TOML parse error at line 6, column 1\n  |\n6 | kp = \"x\"\n  | ^^\n"),
            "{message}"
        );
        // a key the table does not give (a missing one) stays with the table
        assert_eq!(
            key_span(text, header..header + 12, "missing field `ki`"),
            None
        );
    }

    #[test]
    fn an_inline_table_span_moves_to_the_key() {
        let text = "controller = { kind = \"pid\", kp = \"x\" }\n";
        let start = text.find('{').unwrap();
        let span = key_span(text, start..text.len() - 1, "in `kp`").unwrap();
        assert_eq!(&text[span], "kp");
    }
}
