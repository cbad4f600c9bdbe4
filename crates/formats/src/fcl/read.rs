//! The FCL reader: the text is cut into statements, and each block's statements are read by
//! the block's own function.

use crate::prelude::*;

use fractrack_fuzzy::{
    Engine, InputVariable, OutputVariable, RuleBlock, SNorm, TNorm, Term, TermKind,
};

use super::{FORMAT, defuzzifier, points, snorm_code, tnorm_code};
use crate::context::Context;
use crate::error::FormatError;
use crate::terms;
use crate::text::{parse_num, too_deep, words};
use crate::variable::SharedMut;

#[derive(PartialEq, Clone, Copy)]
enum Block {
    None,
    VarInput,
    VarOutput,
    Fuzzify(usize),
    Defuzzify(usize),
    Rules(usize),
    Options,
}

/// What is known of an output beyond the engine's fields while it is read.
#[derive(Default)]
struct OutputExtra {
    accu_set: bool,
    method_set: bool,
}

/// A statement cut into its keyword (also upper-cased) and the rest.
struct Keyword<'s> {
    st: &'s Stmt,
    word: &'s str,
    upper: String,
    rest: &'s str,
}

struct Reader<'a> {
    cx: Context<'a>,
    engine: Engine,
    /// per output
    extra: Vec<OutputExtra>,
    /// per input and per output: `RANGE`, or the hull of the terms
    input_extent: Vec<Extent>,
    output_extent: Vec<Extent>,
    /// per rule block: its `ACCU`, if given
    block_accu: Vec<Option<Option<SNorm>>>,
    /// rules to parse once every variable is known: (block, line number, text)
    rules: Vec<(usize, usize, String)>,
    block: Block,
    /// the line where the open block started
    block_line: usize,
    in_function_block: bool,
    /// the line of the open `FUNCTION_BLOCK`
    function_block_line: usize,
}

/// Reads an FCL text. `file` names it in errors.
pub(crate) fn read(text: &str, file: &str) -> Result<Engine, FormatError> {
    let cx = Context::new(file, FORMAT);
    let mut r = Reader {
        cx,
        engine: Engine::new(""),
        extra: Vec::new(),
        input_extent: Vec::new(),
        output_extent: Vec::new(),
        block_accu: Vec::new(),
        rules: Vec::new(),
        block: Block::None,
        block_line: 0,
        in_function_block: false,
        function_block_line: 0,
    };
    for st in statements(&cx, text)? {
        let (word, rest) = first_word(&st.text);
        let k = Keyword {
            st: &st,
            word,
            upper: word.to_ascii_uppercase(),
            rest: rest.trim(),
        };
        r.statement(&k)?;
    }
    r.finish()
}

impl Reader<'_> {
    fn statement(&mut self, k: &Keyword<'_>) -> Result<(), FormatError> {
        match self.block {
            Block::None => self.top_level(k),
            Block::VarInput | Block::VarOutput => {
                if k.upper == "END_VAR" {
                    self.block = Block::None;
                    Ok(())
                } else {
                    self.declare(k.st, &k.st.text)
                }
            }
            Block::Fuzzify(i) => self.fuzzify(i, k),
            Block::Defuzzify(j) => self.defuzzify(j, k),
            Block::Rules(b) => self.rule_block(b, k),
            Block::Options => {
                if k.upper == "END_OPTION" {
                    self.block = Block::None;
                }
                Ok(())
            }
        }
    }

    fn open(&mut self, block: Block, n: usize) {
        self.block = block;
        self.block_line = n;
    }

    /// Outside any block: `FUNCTION_BLOCK`, the openings of blocks.
    fn top_level(&mut self, k: &Keyword<'_>) -> Result<(), FormatError> {
        let (cx, n, rest) = (self.cx, k.st.n, k.rest);
        match k.upper.as_str() {
            "FUNCTION_BLOCK" => {
                self.engine.name = rest.to_string();
                self.in_function_block = true;
                self.function_block_line = n;
            }
            "END_FUNCTION_BLOCK" => self.in_function_block = false,
            "VAR_INPUT" | "VAR_OUTPUT" => {
                let block = if k.upper == "VAR_INPUT" {
                    Block::VarInput
                } else {
                    Block::VarOutput
                };
                self.open(block, n);
                if !rest.is_empty() {
                    self.declare(k.st, rest)?;
                }
            }
            "FUZZIFY" => {
                let Some(i) = self.engine.input_index(rest) else {
                    return Err(cx.invalid(
                        n,
                        format!("FUZZIFY `{rest}`: no such variable in VAR_INPUT"),
                    ));
                };
                self.open(Block::Fuzzify(i), n);
            }
            "DEFUZZIFY" => {
                let Some(j) = self.engine.output_index(rest) else {
                    return Err(cx.invalid(
                        n,
                        format!("DEFUZZIFY `{rest}`: no such variable in VAR_OUTPUT"),
                    ));
                };
                self.open(Block::Defuzzify(j), n);
            }
            "RULEBLOCK" => {
                self.engine
                    .rule_blocks
                    .push(RuleBlock::new(rest, None, None, None));
                self.block_accu.push(None);
                self.open(Block::Rules(self.engine.rule_blocks.len() - 1), n);
            }
            "OPTION" => self.open(Block::Options, n),
            _ => {
                let expected = if self.in_function_block {
                    "VAR_INPUT, VAR_OUTPUT, FUZZIFY, DEFUZZIFY, RULEBLOCK or END_FUNCTION_BLOCK"
                } else {
                    "FUNCTION_BLOCK, VAR_INPUT, VAR_OUTPUT, FUZZIFY, DEFUZZIFY or RULEBLOCK"
                };
                return Err(cx.syntax(n, k.st.col, expected, k.word));
            }
        }
        Ok(())
    }

    /// `name : REAL` in VAR_INPUT / VAR_OUTPUT.
    fn declare(&mut self, st: &Stmt, text: &str) -> Result<(), FormatError> {
        let (n, col) = (st.n, st.col);
        let Some(colon) = text.find(':') else {
            return Err(self.cx.syntax(n, col, "`name : REAL`", text));
        };
        let name = text[..colon].trim();
        let ty = text[colon + 1..].trim();
        let tyu = ty
            .split_whitespace()
            .next()
            .unwrap_or("")
            .to_ascii_uppercase();
        if name.is_empty() || !matches!(tyu.as_str(), "REAL" | "LREAL" | "INT" | "DINT") {
            return Err(self.cx.syntax(n, col, "`name : REAL`", text));
        }
        if self.block == Block::VarInput {
            self.engine
                .inputs
                .push(InputVariable::new(name, f64::NEG_INFINITY, f64::INFINITY));
            self.input_extent.push(Extent::default());
        } else {
            let mut o = OutputVariable::new(name, f64::NEG_INFINITY, f64::INFINITY);
            o.aggregation = None;
            self.engine.outputs.push(o);
            self.output_extent.push(Extent::default());
            self.extra.push(OutputExtra::default());
        }
        Ok(())
    }

    /// The statements of `FUZZIFY` input `i`.
    fn fuzzify(&mut self, i: usize, k: &Keyword<'_>) -> Result<(), FormatError> {
        let (cx, st, rest) = (self.cx, k.st, k.rest);
        if k.upper == "END_FUZZIFY" {
            self.block = Block::None;
            return Ok(());
        }
        let (Some(v), Some(extent)) = (self.engine.inputs.get_mut(i), self.input_extent.get_mut(i))
        else {
            return Ok(());
        };
        if shared_statement(&cx, k, (&mut *v).into(), extent)? {
            return Ok(());
        }
        match k.upper.as_str() {
            "LOCK" => v.lock_range = parse_lock(&cx, st, rest)?.1,
            _ => {
                return Err(cx.syntax(
                    st.n,
                    st.col,
                    "TERM, RANGE, ENABLED, LOCK or END_FUZZIFY",
                    k.word,
                ));
            }
        }
        Ok(())
    }

    /// The statements of `DEFUZZIFY` output `j`.
    fn defuzzify(&mut self, j: usize, k: &Keyword<'_>) -> Result<(), FormatError> {
        let (cx, st, rest) = (self.cx, k.st, k.rest);
        if k.upper == "END_DEFUZZIFY" {
            self.block = Block::None;
            return Ok(());
        }
        let (Some(v), Some(x), Some(extent)) = (
            self.engine.outputs.get_mut(j),
            self.extra.get_mut(j),
            self.output_extent.get_mut(j),
        ) else {
            return Ok(());
        };
        if shared_statement(&cx, k, (&mut *v).into(), extent)? {
            return Ok(());
        }
        match k.upper.as_str() {
            "METHOD" => {
                let value = value_after_colon(&cx, st, rest)?;
                v.defuzzifier = defuzzifier::parse(&cx, st.n, st.col, value)?;
                x.method_set = true;
            }
            "ACCU" => {
                v.aggregation = parse_snorm(&cx, st, value_after_colon(&cx, st, rest)?)?;
                x.accu_set = true;
            }
            "DEFAULT" => {
                let (value, nc) = parse_default(&cx, st, rest)?;
                v.default_value = value;
                v.lock_previous |= nc;
            }
            "LOCK" => (v.lock_previous, v.lock_range) = parse_lock(&cx, st, rest)?,
            _ => {
                return Err(cx.syntax(
                    st.n,
                    st.col,
                    "TERM, RANGE, METHOD, ACCU, DEFAULT, LOCK, ENABLED or END_DEFUZZIFY",
                    k.word,
                ));
            }
        }
        Ok(())
    }

    /// The statements of rule block `b`.
    fn rule_block(&mut self, b: usize, k: &Keyword<'_>) -> Result<(), FormatError> {
        let (cx, st, rest) = (self.cx, k.st, k.rest);
        match k.upper.as_str() {
            "END_RULEBLOCK" => self.block = Block::None,
            "RULE" => {
                // `RULE 1 : text` (the number and colon are optional)
                let text = match rest.find(':') {
                    Some(i) if !rest[..i].trim().contains(char::is_whitespace) => &rest[i + 1..],
                    _ => rest,
                };
                if too_deep(text).is_some() {
                    return Err(cx.too_deep(st.n, st.col));
                }
                self.rules.push((b, st.n, text.trim().to_string()));
            }
            "ACCU" => {
                let s = parse_snorm(&cx, st, value_after_colon(&cx, st, rest)?)?;
                if let Some(a) = self.block_accu.get_mut(b) {
                    *a = Some(s);
                }
            }
            _ => {
                let Some(rb) = self.engine.rule_blocks.get_mut(b) else {
                    return Ok(());
                };
                match k.upper.as_str() {
                    "AND" => {
                        rb.conjunction = parse_tnorm(&cx, st, value_after_colon(&cx, st, rest)?)?
                    }
                    "OR" => {
                        rb.disjunction = parse_snorm(&cx, st, value_after_colon(&cx, st, rest)?)?
                    }
                    "ACT" => {
                        rb.implication = parse_tnorm(&cx, st, value_after_colon(&cx, st, rest)?)?
                    }
                    "ENABLED" => rb.enabled = parse_bool(&cx, st, rest)?,
                    _ => {
                        return Err(cx.syntax(
                            st.n,
                            st.col,
                            "AND, OR, ACT, ACCU, ENABLED, RULE or END_RULEBLOCK",
                            k.word,
                        ));
                    }
                }
            }
        }
        Ok(())
    }

    /// Checks that the last block is closed, applies the defaults that depend on whole
    /// blocks, parses the rules and validates the engine.
    fn finish(mut self) -> Result<Engine, FormatError> {
        let cx = self.cx;
        if self.block != Block::None {
            let end = match self.block {
                Block::VarInput | Block::VarOutput => "END_VAR",
                Block::Fuzzify(_) => "END_FUZZIFY",
                Block::Defuzzify(_) => "END_DEFUZZIFY",
                Block::Rules(_) => "END_RULEBLOCK",
                _ => "END_OPTION",
            };
            return Err(cx.invalid(self.block_line, format!("block not closed: expected {end}")));
        }
        // a file cut short (e.g. before its RULEBLOCK) must not run as a system without rules
        if self.in_function_block {
            return Err(cx.invalid(
                self.function_block_line,
                "FUNCTION_BLOCK not closed: expected END_FUNCTION_BLOCK".to_string(),
            ));
        }
        let block_accu = self.block_accu.iter().flatten().next().copied();
        for (j, v) in self.engine.outputs.iter_mut().enumerate() {
            let x = self.extra.get(j);
            defuzzifier::defaults(
                v,
                x.is_some_and(|x| x.method_set),
                x.is_some_and(|x| x.accu_set),
                block_accu,
            );
        }
        for (v, extent) in self.engine.inputs.iter_mut().zip(&self.input_extent) {
            extent.apply(&mut v.min, &mut v.max);
        }
        for (v, extent) in self.engine.outputs.iter_mut().zip(&self.output_extent) {
            extent.apply(&mut v.min, &mut v.max);
        }
        cx.finish(self.engine, self.rules, normalise_rule)
    }
}

/// A statement: its line, the column of its first character, its text (no `;`).
struct Stmt {
    n: usize,
    col: usize,
    text: String,
}

/// Removes `(* … *)` (keeping line breaks), `//` and `#` comments; splits at `;` and lines.
/// An unterminated `(*` is an error at the line where it opens.
fn statements(cx: &Context<'_>, text: &str) -> Result<Vec<Stmt>, FormatError> {
    let mut clean = String::with_capacity(text.len());
    let mut chars = text.chars().peekable();
    // the line and column where the open comment started
    let mut open: Option<(usize, usize)> = None;
    let (mut line, mut col) = (1usize, 0usize);
    while let Some(c) = chars.next() {
        col += 1;
        if open.is_some() {
            if c == '*' && chars.peek() == Some(&')') {
                chars.next();
                col += 1;
                clean.push_str("  ");
                open = None;
            } else if c == '\n' {
                clean.push('\n');
            } else {
                clean.push(' ');
            }
        } else if c == '(' && chars.peek() == Some(&'*') {
            chars.next();
            open = Some((line, col));
            col += 1;
            clean.push_str("  ");
        } else {
            clean.push(c);
        }
        if c == '\n' {
            line += 1;
            col = 0;
        }
    }
    if let Some((n, column)) = open {
        return Err(cx.syntax(n, column, "`*)` closing this comment before the end", "(*"));
    }
    let mut out = Vec::new();
    for (index, line) in clean.lines().enumerate() {
        let mut end = line.len();
        if let Some(i) = line.find("//") {
            end = end.min(i);
        }
        if let Some(i) = line.find('#') {
            end = end.min(i);
        }
        let body = line.get(..end).unwrap_or("");
        let mut start = 0;
        for piece in body.split(';') {
            let lead = piece.len() - piece.trim_start().len();
            let t = piece.trim();
            if !t.is_empty() {
                out.push(Stmt {
                    n: index + 1,
                    col: crate::text::column_of(body, start + lead),
                    text: t.to_string(),
                });
            }
            start += piece.len() + 1;
        }
    }
    Ok(out)
}

fn first_word(s: &str) -> (&str, &str) {
    let t = s.trim_start();
    match t.find(|c: char| c.is_whitespace() || c == ':') {
        Some(i) => (&t[..i], &t[i..]),
        None => (t, ""),
    }
}

/// A variable's `RANGE`, or the hull of its terms' supports while it has none.
struct Extent {
    range_set: bool,
    lo: f64,
    hi: f64,
}

impl Default for Extent {
    fn default() -> Self {
        Self {
            range_set: false,
            lo: f64::INFINITY,
            hi: f64::NEG_INFINITY,
        }
    }
}

impl Extent {
    /// Widens the hull to `[a, b]`.
    fn include(&mut self, (a, b): (f64, f64)) {
        self.lo = self.lo.min(a);
        self.hi = self.hi.max(b);
    }

    /// Without `RANGE`, the range is the hull of the terms' supports (left unchanged if
    /// unbounded).
    fn apply(&self, min: &mut f64, max: &mut f64) {
        if !self.range_set && self.lo.is_finite() && self.hi.is_finite() && self.lo < self.hi {
            *min = self.lo;
            *max = self.hi;
        }
    }
}

/// `TERM`, `RANGE` and `ENABLED`, which `FUZZIFY` and `DEFUZZIFY` share: `false` for
/// another keyword.
fn shared_statement(
    cx: &Context<'_>,
    k: &Keyword<'_>,
    v: SharedMut<'_>,
    extent: &mut Extent,
) -> Result<bool, FormatError> {
    let (st, rest) = (k.st, k.rest);
    match k.upper.as_str() {
        "TERM" => {
            let (t, support) = parse_term(cx, st, rest)?;
            v.terms.push(t);
            extent.include(support);
        }
        "RANGE" => {
            (*v.min, *v.max) = parse_range(cx, st, rest)?;
            extent.range_set = true;
        }
        "ENABLED" => *v.enabled = parse_bool(cx, st, rest)?,
        _ => return Ok(false),
    }
    Ok(true)
}

/// The support of a term for the hull: the abscissae of a point list or `Discrete` term
/// (from the first point to the last), the value of a singleton, else the support.
fn support(t: &Term, points: Option<&[f64]>) -> (f64, f64) {
    let xs = |xy: &mut dyn Iterator<Item = f64>| {
        xy.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), x| {
            (lo.min(x), hi.max(x))
        })
    };
    if let Some(xy) = points {
        return xs(&mut xy.iter().step_by(2).copied());
    }
    match &t.kind {
        TermKind::Discrete { points } => xs(&mut points.iter().map(|p| p.0)),
        TermKind::Constant { value } => (*value, *value),
        k => k.support(),
    }
}

const RULE_KEYWORDS: [&str; 12] = [
    "if",
    "then",
    "is",
    "and",
    "or",
    "with",
    "not",
    "very",
    "somewhat",
    "seldom",
    "extremely",
    "any",
];

/// Lower-cases the rule keywords (FCL writes them in capitals) unless a token is the exact
/// name of a variable or term; separates parentheses.
fn normalise_rule(text: &str, e: &Engine) -> String {
    let spaced = text.replace('(', " ( ").replace(')', " ) ");
    let is_name = |w: &str| {
        e.inputs
            .iter()
            .any(|v| v.name == w || v.terms.iter().any(|t| t.name == w))
            || e.outputs
                .iter()
                .any(|v| v.name == w || v.terms.iter().any(|t| t.name == w))
    };
    let mut out: Vec<String> = Vec::new();
    for w in spaced.split_whitespace() {
        let lower = w.to_ascii_lowercase();
        if RULE_KEYWORDS.contains(&lower.as_str()) && !is_name(w) {
            out.push(lower);
        } else {
            out.push(w.to_string());
        }
    }
    out.join(" ")
}

fn value_after_colon<'a>(
    cx: &Context<'_>,
    st: &Stmt,
    rest: &'a str,
) -> Result<&'a str, FormatError> {
    rest.strip_prefix(':')
        .map(str::trim)
        .ok_or_else(|| cx.syntax(st.n, st.col, "`KEY : VALUE`", &st.text))
}

fn parse_bool(cx: &Context<'_>, st: &Stmt, rest: &str) -> Result<bool, FormatError> {
    let v = value_after_colon(cx, st, rest)?;
    match v.to_ascii_uppercase().as_str() {
        "TRUE" => Ok(true),
        "FALSE" => Ok(false),
        _ => Err(cx.syntax(st.n, st.col, "TRUE or FALSE", v)),
    }
}

fn parse_lock(cx: &Context<'_>, st: &Stmt, rest: &str) -> Result<(bool, bool), FormatError> {
    let v = value_after_colon(cx, st, rest)?;
    let (mut previous, mut range) = (false, false);
    for flag in v.split('|') {
        match flag.trim().to_ascii_uppercase().as_str() {
            "PREVIOUS" => previous = true,
            "RANGE" => range = true,
            other => {
                return Err(cx.syntax(st.n, st.col, "PREVIOUS, RANGE or PREVIOUS | RANGE", other));
            }
        }
    }
    Ok((previous, range))
}

fn parse_default(cx: &Context<'_>, st: &Stmt, rest: &str) -> Result<(f64, bool), FormatError> {
    let v = rest
        .strip_prefix(":=")
        .ok_or_else(|| cx.syntax(st.n, st.col, "`DEFAULT := value`", &st.text))?;
    let mut parts = v.split('|');
    let value_text = parts.next().unwrap_or("").trim();
    let value = parse_num(value_text)
        .ok_or_else(|| cx.syntax(st.n, st.col, "a number or nan after DEFAULT :=", value_text))?;
    let nc = match parts.next().map(|s| s.trim().to_ascii_uppercase()) {
        None => false,
        Some(s) if s == "NC" => true,
        Some(s) => return Err(cx.syntax(st.n, st.col, "NC after `|`", &s)),
    };
    Ok((value, nc))
}

fn parse_range(cx: &Context<'_>, st: &Stmt, rest: &str) -> Result<(f64, f64), FormatError> {
    let v = rest
        .strip_prefix(":=")
        .ok_or_else(|| cx.syntax(st.n, st.col, "`RANGE := (min .. max)`", &st.text))?;
    let inner: String = v
        .chars()
        .filter(|c| !matches!(c, '(' | ')' | ' ' | '\t'))
        .collect();
    let Some((a, b)) = inner.split_once("..") else {
        return Err(cx.syntax(st.n, st.col, "`(min .. max)`", v.trim()));
    };
    let lo = parse_num(a).ok_or_else(|| cx.syntax(st.n, st.col, "a number before `..`", a))?;
    let hi = parse_num(b).ok_or_else(|| cx.syntax(st.n, st.col, "a number after `..`", b))?;
    Ok((lo, hi))
}

fn parse_tnorm(cx: &Context<'_>, st: &Stmt, v: &str) -> Result<Option<TNorm>, FormatError> {
    let u = v.to_ascii_uppercase();
    if u == "NONE" || u.is_empty() {
        return Ok(None);
    }
    TNorm::ALL
        .into_iter()
        .find(|t| tnorm_code(*t) == u || t.name() == v)
        .map(Some)
        .ok_or_else(|| {
            cx.syntax(
                st.n,
                st.col,
                "MIN, PROD, BDIF, DPROD, EPROD, HPROD, NMIN or NONE",
                v,
            )
        })
}

fn parse_snorm(cx: &Context<'_>, st: &Stmt, v: &str) -> Result<Option<SNorm>, FormatError> {
    let u = v.to_ascii_uppercase();
    if u == "NONE" || u.is_empty() {
        return Ok(None);
    }
    SNorm::ALL
        .into_iter()
        .find(|s| snorm_code(*s) == u || s.name() == v)
        .map(Some)
        .ok_or_else(|| {
            cx.syntax(
                st.n,
                st.col,
                "MAX, ASUM, BSUM, NSUM, DSUM, ESUM, HSUM, NMAX, SUM or NONE",
                v,
            )
        })
}

const CLASSES: [&str; 20] = [
    "Triangle",
    "Trapezoid",
    "Rectangle",
    "Gaussian",
    "GaussianProduct",
    "Bell",
    "Sigmoid",
    "SigmoidDifference",
    "SigmoidProduct",
    "Ramp",
    "SShape",
    "ZShape",
    "PiShape",
    "Spike",
    "Cosine",
    "Concave",
    "Binary",
    "Discrete",
    "Constant",
    "Linear",
];

/// A point list `(x, μ) (x, μ) …` as `x, μ, x, μ, …`.
fn parse_points(cx: &Context<'_>, st: &Stmt, spec: &str) -> Result<Vec<f64>, FormatError> {
    let mut points = Vec::new();
    let mut s = spec;
    while !s.is_empty() {
        let Some(body) = s.strip_prefix('(') else {
            return Err(cx.syntax(st.n, st.col, "`(x, μ)`", s));
        };
        let Some(close) = body.find(')') else {
            return Err(cx.syntax(st.n, st.col, "`)` closing a point", s));
        };
        let inner = &body[..close];
        let Some((x, y)) = inner.split_once(',') else {
            return Err(cx.syntax(st.n, st.col, "`(x, μ)` with a comma", inner));
        };
        let x = parse_num(x).ok_or_else(|| cx.syntax(st.n, st.col, "a number x", x.trim()))?;
        let y = parse_num(y)
            .filter(|y| (0.0..=1.0).contains(y))
            .ok_or_else(|| cx.syntax(st.n, st.col, "a membership μ in [0, 1]", y.trim()))?;
        points.push(x);
        points.push(y);
        s = body[close + 1..].trim_start();
    }
    Ok(points)
}

/// `name := spec` after `TERM`, and the term's support for the variable's hull.
fn parse_term(cx: &Context<'_>, st: &Stmt, rest: &str) -> Result<(Term, (f64, f64)), FormatError> {
    let Some(assign) = rest.find(":=") else {
        return Err(cx.syntax(st.n, st.col, "`TERM name := definition`", &st.text));
    };
    let name = rest[..assign].trim();
    if name.is_empty() || name.contains(char::is_whitespace) {
        return Err(cx.syntax(st.n, st.col, "a term name before `:=`", name));
    }
    let spec = rest[assign + 2..].trim();
    if spec.is_empty() {
        return Err(cx.syntax(st.n, st.col, "a term definition after `:=`", ""));
    }
    if spec.starts_with('(') {
        let points = parse_points(cx, st, spec)?;
        let t = points::term(name, &points).map_err(|e| cx.engine(st.n, e))?;
        let extent = support(&t, Some(&points));
        return Ok((t, extent));
    }
    let t = parse_notation(cx, st, name, spec)?;
    let extent = support(&t, None);
    Ok((t, extent))
}

/// A term `spec` that is not a point list: a number (a singleton), or a fuzzylite class
/// name and its parameters.
fn parse_notation(
    cx: &Context<'_>,
    st: &Stmt,
    name: &str,
    spec: &str,
) -> Result<Term, FormatError> {
    if let Some(value) = parse_num(spec) {
        return terms::from_fuzzylite(name, "Constant", &[value]).map_err(|e| cx.engine(st.n, e));
    }
    let (class, params) = match spec.split_once(char::is_whitespace) {
        Some((c, p)) => (c, p.trim()),
        None => (spec, ""),
    };
    if class.eq_ignore_ascii_case("Function") {
        return terms::function(name, params).map_err(|e| cx.engine(st.n, e));
    }
    let Some(class) = CLASSES.into_iter().find(|c| c.eq_ignore_ascii_case(class)) else {
        return Err(cx.syntax(
            st.n,
            st.col,
            "a point list, a number or a term class",
            class,
        ));
    };
    let mut p = Vec::new();
    for w in words(&params.replace([',', '(', ')'], " "), 0) {
        p.push(
            parse_num(w.text)
                .ok_or_else(|| cx.syntax(st.n, st.col, "numeric parameters", w.text))?,
        );
    }
    terms::from_fuzzylite(name, class, &p).map_err(|e| cx.engine(st.n, e))
}
