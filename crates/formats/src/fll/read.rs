//! The FLL reader: one function per section's properties.

use crate::prelude::*;

use fractrack_fuzzy::{
    Activation, Engine, FuzzyError, InputVariable, OutputVariable, RuleBlock, SNorm, TNorm, Term,
};

use super::{FORMAT, defuzzifier};
use crate::context::Context;
use crate::error::FormatError;
use crate::terms;
use crate::text::{Word, parse_num, too_deep, words};
use crate::variable::SharedMut;

#[derive(Clone, Copy, PartialEq, Eq)]
enum Section {
    None,
    Engine,
    Input,
    Output,
    Block,
}

/// A `key: value` line.
struct Property<'t> {
    /// 1-based line
    n: usize,
    /// column of the key
    key_col: usize,
    /// column of the value's first character (after the colon)
    col: usize,
    key: &'t str,
    /// the value, trimmed
    value: &'t str,
    /// the value as written after the colon
    raw: &'t str,
    /// the value's words with their columns
    words: Vec<Word<'t>>,
}

struct Reader<'a> {
    cx: Context<'a>,
    engine: Engine,
    section: Section,
    /// rules to parse once every variable is known: (block, line number, text)
    rules: Vec<(usize, usize, String)>,
}

/// Reads an FLL text. `file` names it in errors.
pub(crate) fn read(text: &str, file: &str) -> Result<Engine, FormatError> {
    let mut r = Reader {
        cx: Context::new(file, FORMAT),
        engine: Engine::new(""),
        section: Section::None,
        rules: Vec::new(),
    };
    for (index, raw) in text.lines().enumerate() {
        if let Some(p) = r.split(index + 1, raw)? {
            r.property(&p)?;
        }
    }
    r.finish()
}

impl<'a> Reader<'a> {
    /// Line `n` as a property, `None` for a blank or comment line.
    fn split<'t>(&self, n: usize, raw: &'t str) -> Result<Option<Property<'t>>, FormatError> {
        let line = raw.split('#').next().unwrap_or("");
        let trimmed = line.trim_start();
        if trimmed.trim().is_empty() {
            return Ok(None);
        }
        let indent = line.chars().count() - trimmed.chars().count();
        let Some(colon) = trimmed.find(':') else {
            let w = words(trimmed, indent);
            let first = w.first().map_or("", |w| w.text);
            return Err(self.cx.syntax(n, indent + 1, "`key: value`", first));
        };
        let col = indent + trimmed[..colon + 1].chars().count() + 1;
        let raw = &trimmed[colon + 1..];
        Ok(Some(Property {
            n,
            key_col: indent + 1,
            col,
            key: trimmed[..colon].trim(),
            value: raw.trim(),
            raw,
            words: words(raw, col - 1),
        }))
    }

    fn property(&mut self, p: &Property<'_>) -> Result<(), FormatError> {
        if self.section_header(p) {
            return Ok(());
        }
        let known = match self.section {
            Section::None | Section::Engine => self.engine_property(p),
            Section::Input => self.variable_property(p)?,
            Section::Output => self.variable_property(p)? || self.output_property(p)?,
            Section::Block => self.block_property(p)?,
        };
        if known {
            Ok(())
        } else {
            Err(self.misplaced(p))
        }
    }

    fn misplaced(&self, p: &Property<'_>) -> FormatError {
        let place = match self.section {
            Section::None => "before any section",
            Section::Engine => "in the Engine section",
            Section::Input => "in an InputVariable",
            Section::Output => "in an OutputVariable",
            Section::Block => "in a RuleBlock",
        };
        self.cx.syntax(
            p.n,
            p.key_col,
            &format!("a property allowed {place}"),
            p.key,
        )
    }

    /// `Engine:`, `InputVariable:`, `OutputVariable:`, `RuleBlock:` open a section; `false`
    /// for any other key.
    fn section_header(&mut self, p: &Property<'_>) -> bool {
        let e = &mut self.engine;
        self.section = match p.key {
            "Engine" => {
                e.name = p.value.to_string();
                Section::Engine
            }
            "InputVariable" => {
                e.inputs.push(InputVariable::new(
                    p.value,
                    f64::NEG_INFINITY,
                    f64::INFINITY,
                ));
                Section::Input
            }
            "OutputVariable" => {
                e.outputs.push(OutputVariable::new(
                    p.value,
                    f64::NEG_INFINITY,
                    f64::INFINITY,
                ));
                Section::Output
            }
            "RuleBlock" => {
                e.rule_blocks
                    .push(RuleBlock::new(p.value, None, None, None));
                Section::Block
            }
            _ => return false,
        };
        true
    }

    fn engine_property(&mut self, p: &Property<'_>) -> bool {
        if p.key != "description" {
            return false;
        }
        self.engine.description = p.value.to_string();
        true
    }

    /// The variable of the current section (the last input or output).
    fn variable(&mut self) -> Option<SharedMut<'_>> {
        match self.section {
            Section::Input => self.engine.inputs.last_mut().map(SharedMut::from),
            Section::Output => self.engine.outputs.last_mut().map(SharedMut::from),
            _ => None,
        }
    }

    /// The properties inputs and outputs share; `false` for another key.
    fn variable_property(&mut self, p: &Property<'_>) -> Result<bool, FormatError> {
        match p.key {
            "description" => {
                if let Some(v) = self.variable() {
                    *v.description = p.value.to_string();
                }
            }
            "enabled" => {
                let on = parse_bool(&self.cx, p)?;
                if let Some(v) = self.variable() {
                    *v.enabled = on;
                }
            }
            "range" => {
                let [min, max] = self.parse_range(p)?;
                if let Some(v) = self.variable() {
                    *v.min = min;
                    *v.max = max;
                }
            }
            "lock-range" => {
                let on = parse_bool(&self.cx, p)?;
                if let Some(v) = self.variable() {
                    *v.lock_range = on;
                }
            }
            "term" => {
                let term = self.parse_term(p)?;
                if let Some(v) = self.variable() {
                    v.terms.push(term);
                }
            }
            _ => return Ok(false),
        }
        Ok(true)
    }

    /// The properties of outputs only; `false` for another key.
    fn output_property(&mut self, p: &Property<'_>) -> Result<bool, FormatError> {
        let cx = self.cx;
        let (n, col, value) = (p.n, p.col, p.value);
        let Some(o) = self.engine.outputs.last_mut() else {
            return Ok(false);
        };
        match p.key {
            "aggregation" | "accumulation" => o.aggregation = parse_snorm(&cx, p)?,
            "defuzzifier" => o.defuzzifier = defuzzifier::parse(&cx, n, &p.words)?,
            "default" => {
                o.default_value = parse_num(value)
                    .ok_or_else(|| cx.syntax(n, col, "a number or `nan`", value))?;
            }
            "lock-previous" | "lock-valid" => o.lock_previous = parse_bool(&cx, p)?,
            _ => return Ok(false),
        }
        Ok(true)
    }

    /// The properties of rule blocks; `false` for another key.
    fn block_property(&mut self, p: &Property<'_>) -> Result<bool, FormatError> {
        let cx = self.cx;
        if p.key == "rule" {
            if let Some(c) = too_deep(p.raw) {
                return Err(cx.too_deep(p.n, p.col + c - 1));
            }
            let block = self.engine.rule_blocks.len().saturating_sub(1);
            self.rules.push((block, p.n, p.value.to_string()));
            return Ok(true);
        }
        let Some(b) = self.engine.rule_blocks.last_mut() else {
            return Ok(false);
        };
        match p.key {
            "description" => b.description = p.value.to_string(),
            "enabled" => b.enabled = parse_bool(&cx, p)?,
            "conjunction" => b.conjunction = parse_tnorm(&cx, p)?,
            "disjunction" => b.disjunction = parse_snorm(&cx, p)?,
            "implication" => b.implication = parse_tnorm(&cx, p)?,
            "activation" => activation(&cx, p, b)?,
            _ => return Ok(false),
        }
        Ok(true)
    }

    /// `range: min max`
    fn parse_range(&self, p: &Property<'_>) -> Result<[f64; 2], FormatError> {
        let w = &p.words;
        if w.len() != 2 {
            let at = w.get(2).map_or(p.col, |w| w.column);
            let got = w.get(2).map_or("", |w| w.text);
            return Err(self.cx.syntax(p.n, at, "two numbers `min max`", got));
        }
        let mut bounds = [0.0; 2];
        for (b, w) in bounds.iter_mut().zip(w) {
            *b = parse_num(w.text)
                .ok_or_else(|| self.cx.syntax(p.n, w.column, "a number", w.text))?;
        }
        Ok(bounds)
    }

    /// `term: NAME CLASS PARAMETERS…` or `term: NAME Function FORMULA`
    fn parse_term(&self, p: &Property<'_>) -> Result<Term, FormatError> {
        let (cx, n, w) = (&self.cx, p.n, &p.words);
        let Some(name) = w.first() else {
            return Err(cx.syntax(n, p.col, "a term name", ""));
        };
        let Some(class) = w.get(1) else {
            let end = p.col + p.raw.trim_end().chars().count();
            return Err(cx.syntax(n, end, "a term class", ""));
        };
        if class.text == "Function" {
            // the formula is the rest of the line (it may contain spaces)
            let text = w[2..].iter().map(|w| w.text).collect::<Vec<_>>().join(" ");
            return terms::function(name.text, &text).map_err(|e| cx.engine(n, e));
        }
        let mut params = Vec::with_capacity(w.len().saturating_sub(2));
        for q in &w[2..] {
            params
                .push(parse_num(q.text).ok_or_else(|| cx.syntax(n, q.column, "a number", q.text))?);
        }
        terms::from_fuzzylite(name.text, class.text, &params).map_err(|e| match e {
            FuzzyError::UnknownName { .. } => {
                cx.syntax(n, class.column, "a term class", class.text)
            }
            other => cx.engine(n, other),
        })
    }

    /// Parses the rules (now that every variable is known) and validates the engine.
    fn finish(self) -> Result<Engine, FormatError> {
        self.cx
            .finish(self.engine, self.rules, |text, _| text.to_string())
    }
}

/// `activation: CLASS PARAMETERS…`; fuzzylite 5 used the key for the implication T-norm.
fn activation(cx: &Context<'_>, p: &Property<'_>, b: &mut RuleBlock) -> Result<(), FormatError> {
    let class = p.words.first().map_or("", |w| w.text);
    if let Some(t) = TNorm::from_name(class) {
        b.implication = Some(t);
        return Ok(());
    }
    if class.is_empty() || class == "none" {
        b.activation = Activation::General;
        return Ok(());
    }
    let params: Vec<&str> = p.words.iter().skip(1).map(|w| w.text).collect();
    b.activation =
        Activation::from_fuzzylite(class, &params.join(" ")).map_err(|e| cx.engine(p.n, e))?;
    Ok(())
}

fn parse_bool(cx: &Context<'_>, p: &Property<'_>) -> Result<bool, FormatError> {
    match p.value {
        "true" => Ok(true),
        "false" => Ok(false),
        other => Err(cx.syntax(p.n, p.col, "`true` or `false`", other)),
    }
}

fn parse_tnorm(cx: &Context<'_>, p: &Property<'_>) -> Result<Option<TNorm>, FormatError> {
    if p.value.is_empty() || p.value == "none" {
        return Ok(None);
    }
    TNorm::from_name(p.value)
        .map(Some)
        .ok_or_else(|| cx.syntax(p.n, p.col, "a T-norm class name or `none`", p.value))
}

fn parse_snorm(cx: &Context<'_>, p: &Property<'_>) -> Result<Option<SNorm>, FormatError> {
    if p.value.is_empty() || p.value == "none" {
        return Ok(None);
    }
    SNorm::from_name(p.value)
        .map(Some)
        .ok_or_else(|| cx.syntax(p.n, p.col, "an S-norm class name or `none`", p.value))
}
