//! The FIS reader: the text is cut into sections first, then each section is read by its
//! own function, and the rules last (they need every variable).

use crate::prelude::*;

use fractrack_fuzzy::{
    Conclusion, Engine, Expression, Hedge, InputVariable, OutputVariable, Proposition, Rule,
    RuleBlock, SNorm, TNorm, Term, VariableRef,
};

use super::{FORMAT, codes, defuzzifier, snorm_name, tnorm_name, types};
use crate::context::Context;
use crate::error::FormatError;
use crate::terms;
use crate::text::{column_of, parse_num};

/// Reads a FIS text. `file` names it in errors.
pub(crate) fn read(text: &str, file: &str) -> Result<Engine, FormatError> {
    let cx = Context::new(file, FORMAT);
    let sections = sections(&cx, text)?;
    let mut engine = Engine::new("");
    let mut methods = Methods::default();
    let mut rules_section = None;
    let mut saw_system = false;
    for s in &sections {
        match s.kind {
            Kind::System => {
                saw_system = true;
                system(&cx, s, &mut engine, &mut methods)?;
            }
            Kind::Input => {
                let v = variable(&cx, s, true)?;
                engine.inputs.push(v.into_input());
            }
            Kind::Output => {
                let v = variable(&cx, s, false)?;
                engine.outputs.push(v.into_output());
            }
            Kind::Rules => rules_section = Some(s),
        }
    }
    if !saw_system {
        return Err(cx.invalid(1, "no [System] section".to_string()));
    }
    check_counts(
        &cx,
        &engine,
        &methods,
        rules_section.map_or(0, |s| s.lines.len()),
    )?;
    configure(&cx, &mut engine, &mut methods)?;
    if let Some(s) = rules_section {
        rules(&cx, s, &mut engine, &methods)?;
    } else {
        engine.rule_blocks.push(block("", &methods));
    }
    engine.validate().map_err(|e| cx.engine(0, e))?;
    Ok(engine)
}

/// Cuts the text into its sections; `# RuleBlock NAME` comments in `[Rules]` are kept as
/// block markers, other comments dropped.
fn sections<'t>(cx: &Context<'_>, text: &'t str) -> Result<Vec<Section<'t>>, FormatError> {
    let mut sections: Vec<Section<'_>> = Vec::new();
    for (index, raw) in text.lines().enumerate() {
        let n = index + 1;
        let trimmed_raw = raw.trim();
        if trimmed_raw.starts_with('%') {
            continue;
        }
        if let Some(rest) = trimmed_raw.strip_prefix('#') {
            let rest = rest.trim();
            if let Some(name) = rest.strip_prefix("RuleBlock") {
                if let Some(s) = sections.last_mut() {
                    if matches!(s.kind, Kind::Rules) {
                        s.blocks.push((s.lines.len(), name.trim().to_string()));
                    }
                }
            }
            continue;
        }
        let body = strip_comment(raw);
        let text = body.trim();
        if text.is_empty() {
            continue;
        }
        let col = column_of(body, body.len() - body.trim_start().len());
        if text.starts_with('[') {
            let kind = header(cx, &sections, n, col, text)?;
            sections.push(Section {
                kind,
                lines: Vec::new(),
                blocks: Vec::new(),
            });
            continue;
        }
        match sections.last_mut() {
            Some(s) => s.lines.push(Line { n, text, col }),
            None => return Err(cx.syntax(n, col, "a section header such as [System]", text)),
        }
    }
    Ok(sections)
}

/// The kind of section header `text` (line `n`); `[Input1]`, `[Input2]`… and `[Output1]`…
/// are numbered in order, from 1, after the `sections` before it.
fn header(
    cx: &Context<'_>,
    sections: &[Section<'_>],
    n: usize,
    col: usize,
    text: &str,
) -> Result<Kind, FormatError> {
    let kind = if text.starts_with("[System]") {
        Kind::System
    } else if text.starts_with("[Input") {
        Kind::Input
    } else if text.starts_with("[Output") {
        Kind::Output
    } else if text.starts_with("[Rules]") {
        Kind::Rules
    } else {
        return Err(cx.syntax(n, col, "[System], [InputK], [OutputK] or [Rules]", text));
    };
    let numbered = match kind {
        Kind::Input => Some("Input"),
        Kind::Output => Some("Output"),
        _ => None,
    };
    if let Some(word) = numbered {
        let k = 1 + sections
            .iter()
            .filter(|s| core::mem::discriminant(&s.kind) == core::mem::discriminant(&kind))
            .count();
        let header = text.split(']').next().unwrap_or(text);
        if format!("{header}]") != format!("[{word}{k}]") {
            return Err(cx.syntax(n, col, &format!("[{word}{k}]"), text));
        }
    }
    Ok(kind)
}

/// `NumInputs`, `NumOutputs`, `NumRules` against what the file has: fewer than declared is
/// an error (the file is cut short or broken); more is accepted, as fuzzylite reads what is
/// there (the corpus has AllTerms.fis with NumRules=16 and 20 rules).
fn check_counts(
    cx: &Context<'_>,
    engine: &Engine,
    methods: &Methods,
    rule_lines: usize,
) -> Result<(), FormatError> {
    if engine.inputs.is_empty() && engine.outputs.is_empty() && methods.num_inputs.is_none() {
        // (a file cut short after its first lines)
        return Err(cx.invalid(
            1,
            "the file defines no variables: no NumInputs in [System], no [InputK] or [OutputK] \
             section"
                .to_string(),
        ));
    }
    for (count, key, found, what) in [
        (
            methods.num_inputs,
            "NumInputs",
            engine.inputs.len(),
            "[InputK] sections",
        ),
        (
            methods.num_outputs,
            "NumOutputs",
            engine.outputs.len(),
            "[OutputK] sections",
        ),
        (
            methods.num_rules,
            "NumRules",
            rule_lines,
            "rule lines in [Rules]",
        ),
    ] {
        if let Some((n, declared)) = count {
            if declared > found {
                return Err(cx.invalid(
                    n,
                    format!("{key}={declared}, but the file has only {found} {what}"),
                ));
            }
        }
    }
    Ok(())
}

/// Resolves the methods of `[System]` and gives every output its defuzzifier.
fn configure(cx: &Context<'_>, engine: &mut Engine, m: &mut Methods) -> Result<(), FormatError> {
    m.and_n = parse_tnorm(cx, &m.and, "AndMethod")?;
    m.or_n = parse_snorm(cx, &m.or, "OrMethod")?;
    m.imp_n = parse_tnorm(cx, &m.imp, "ImpMethod")?;
    m.agg_n = parse_snorm(cx, &m.agg, "AggMethod")?;
    m.integral = defuzzifier::assign(cx, &m.defuzz, &mut engine.outputs, m.agg_n)?;
    Ok(())
}

/// A line of a section: number, text (comment removed, trimmed), column of the text's start.
struct Line<'a> {
    n: usize,
    text: &'a str,
    col: usize,
}

enum Kind {
    System,
    Input,
    Output,
    Rules,
}

struct Section<'a> {
    kind: Kind,
    lines: Vec<Line<'a>>,
    /// `# RuleBlock NAME` markers in `[Rules]`: (index of the next rule line, name)
    blocks: Vec<(usize, String)>,
}

fn strip_comment(line: &str) -> &str {
    let mut end = line.len();
    if let Some(i) = line.find("//") {
        end = end.min(i);
    }
    if let Some(i) = line.find('#') {
        end = end.min(i);
    }
    line.get(..end).unwrap_or("")
}

/// [`unquote`], refusing a quote that is opened and not closed (or closed and not opened):
/// `Name='ev` is an error at `col`, not a variable named `'ev`.
fn quoted<'s>(cx: &Context<'_>, n: usize, col: usize, s: &'s str) -> Result<&'s str, FormatError> {
    let t = s.trim();
    let opens = t.starts_with('\'');
    let closes = t.len() > 1 && t.ends_with('\'') || !opens && t.ends_with('\'');
    if opens != closes {
        let what = if opens {
            "a closing `'`"
        } else {
            "an opening `'`"
        };
        return Err(cx.syntax(n, col, what, t));
    }
    Ok(unquote(t))
}

fn unquote(s: &str) -> &str {
    let t = s.trim();
    t.strip_prefix('\'')
        .and_then(|u| u.strip_suffix('\''))
        .unwrap_or(t)
}

#[derive(Default)]
struct Methods {
    and: Option<(usize, String)>,
    or: Option<(usize, String)>,
    imp: Option<(usize, String)>,
    agg: Option<(usize, String)>,
    defuzz: Option<(usize, String)>,
    and_n: Option<TNorm>,
    or_n: Option<SNorm>,
    imp_n: Option<TNorm>,
    agg_n: Option<SNorm>,
    /// the system has at least one output with an integral defuzzifier
    integral: bool,
    /// `NumInputs`, `NumOutputs`, `NumRules` of [System]: (line, value)
    num_inputs: Option<(usize, usize)>,
    num_outputs: Option<(usize, usize)>,
    num_rules: Option<(usize, usize)>,
}

/// A `NumInputs`/`NumOutputs`/`NumRules`/`NumMFs` value: a non-negative integer.
fn count(
    cx: &Context<'_>,
    l: &Line<'_>,
    key: &str,
    col: usize,
    value: &str,
) -> Result<usize, FormatError> {
    unquote(value).parse::<usize>().map_err(|_| {
        cx.syntax(
            l.n,
            col,
            &format!("a count (non-negative integer) for {key}"),
            value,
        )
    })
}

fn key_value<'a>(cx: &Context<'_>, l: &Line<'a>) -> Result<(&'a str, &'a str, usize), FormatError> {
    let Some(eq) = l.text.find('=') else {
        return Err(cx.syntax(l.n, l.col, "`Key=value`", l.text));
    };
    let key = l.text[..eq].trim();
    let value = l.text[eq + 1..].trim();
    let vcol = l.col + l.text[..eq + 1].chars().count();
    Ok((key, value, vcol))
}

fn system(
    cx: &Context<'_>,
    s: &Section<'_>,
    engine: &mut Engine,
    m: &mut Methods,
) -> Result<(), FormatError> {
    for l in &s.lines {
        let (key, value, vcol) = key_value(cx, l)?;
        let v = quoted(cx, l.n, vcol, value)?.to_string();
        match key {
            "Name" => engine.name = v,
            "NumInputs" => m.num_inputs = Some((l.n, count(cx, l, key, vcol, value)?)),
            "NumOutputs" => m.num_outputs = Some((l.n, count(cx, l, key, vcol, value)?)),
            "NumRules" => m.num_rules = Some((l.n, count(cx, l, key, vcol, value)?)),
            "Type" => {
                // MATLAB's two, and the two more that fuzzylite (and this crate) write
                if !["mamdani", "sugeno", "tsukamoto", "hybrid"]
                    .iter()
                    .any(|t| t.eq_ignore_ascii_case(&v))
                {
                    return Err(cx.syntax(
                        l.n,
                        vcol,
                        "Type 'mamdani' or 'sugeno' (or fuzzylite's 'tsukamoto', 'hybrid')",
                        value,
                    ));
                }
            }
            "AndMethod" => m.and = Some((l.n, v)),
            "OrMethod" => m.or = Some((l.n, v)),
            "ImpMethod" => m.imp = Some((l.n, v)),
            "AggMethod" => m.agg = Some((l.n, v)),
            "DefuzzMethod" => m.defuzz = Some((l.n, v)),
            "Version" | "NumMFs" => {}
            "Description" => engine.description = v,
            _ => {
                return Err(cx.syntax(
                    l.n,
                    l.col,
                    "Name, Type, Version, NumInputs, NumOutputs, NumRules, AndMethod, OrMethod, \
                     ImpMethod, AggMethod or DefuzzMethod",
                    key,
                ));
            }
        }
    }
    Ok(())
}

fn parse_tnorm(
    cx: &Context<'_>,
    m: &Option<(usize, String)>,
    key: &str,
) -> Result<Option<TNorm>, FormatError> {
    let Some((n, name)) = m else { return Ok(None) };
    if name.is_empty() || name == "none" {
        return Ok(None);
    }
    TNorm::ALL
        .into_iter()
        .find(|t| tnorm_name(*t) == name || t.name() == name)
        .map(Some)
        .ok_or_else(|| {
            cx.invalid(
                *n,
                format!(
                    "{key} `{name}`: expected min, prod, bounded_difference, drastic_product, \
                     einstein_product, hamacher_product or nilpotent_minimum"
                ),
            )
        })
}

fn parse_snorm(
    cx: &Context<'_>,
    m: &Option<(usize, String)>,
    key: &str,
) -> Result<Option<SNorm>, FormatError> {
    let Some((n, name)) = m else { return Ok(None) };
    if name.is_empty() || name == "none" {
        return Ok(None);
    }
    SNorm::ALL
        .into_iter()
        .find(|s| snorm_name(*s) == name || s.name() == name)
        .map(Some)
        .ok_or_else(|| {
            cx.invalid(
                *n,
                format!(
                    "{key} `{name}`: expected max, probor, sum, bounded_sum, drastic_sum, \
                     einstein_sum, hamacher_sum, normalized_sum or nilpotent_maximum"
                ),
            )
        })
}

/// A variable while it is read (inputs and outputs share the syntax).
struct Var {
    name: String,
    min: f64,
    max: f64,
    enabled: bool,
    lock_range: bool,
    lock_previous: bool,
    default_value: f64,
    terms: Vec<Term>,
}

impl Var {
    fn into_input(self) -> InputVariable {
        let mut v = InputVariable::new(self.name, self.min, self.max);
        v.enabled = self.enabled;
        v.lock_range = self.lock_range;
        v.terms = self.terms;
        v
    }
    fn into_output(self) -> OutputVariable {
        let mut v = OutputVariable::new(self.name, self.min, self.max);
        v.enabled = self.enabled;
        v.lock_range = self.lock_range;
        v.lock_previous = self.lock_previous;
        v.default_value = self.default_value;
        v.terms = self.terms;
        v
    }
}

fn flag(cx: &Context<'_>, l: &Line<'_>, col: usize, value: &str) -> Result<bool, FormatError> {
    match parse_num(unquote(value)) {
        Some(1.0) => Ok(true),
        Some(0.0) => Ok(false),
        _ => match unquote(value) {
            "true" => Ok(true),
            "false" => Ok(false),
            other => Err(cx.syntax(l.n, col, "1 or 0", other)),
        },
    }
}

fn variable(cx: &Context<'_>, s: &Section<'_>, input: bool) -> Result<Var, FormatError> {
    let mut v = Var {
        name: String::new(),
        min: f64::NAN,
        max: f64::NAN,
        enabled: true,
        lock_range: false,
        lock_previous: false,
        default_value: f64::NAN,
        terms: Vec::new(),
    };
    let mut first_line = 0;
    let mut num_mfs = None;
    for l in &s.lines {
        if first_line == 0 {
            first_line = l.n;
        }
        let (key, value, vcol) = key_value(cx, l)?;
        match key {
            "Name" => v.name = quoted(cx, l.n, vcol, value)?.to_string(),
            "Range" => (v.min, v.max) = range(cx, l, vcol, value)?,
            "NumMFs" => num_mfs = Some((l.n, count(cx, l, key, vcol, value)?)),
            "Enabled" => v.enabled = flag(cx, l, vcol, value)?,
            "LockRange" => v.lock_range = flag(cx, l, vcol, value)?,
            "LockPrevious" if !input => v.lock_previous = flag(cx, l, vcol, value)?,
            "Default" if !input => {
                v.default_value = parse_num(unquote(value))
                    .ok_or_else(|| cx.syntax(l.n, vcol, "a number or NaN", value))?;
            }
            k if k.starts_with("MF") => {
                // MF1, MF2…: taken in file order, as fuzzylite and real files need (the
                // corpus has `MF1 MF2 MF2` in slcp1.fis); the number must be a number
                let digits = &k[2..];
                if digits.is_empty() || !digits.bytes().all(|b| b.is_ascii_digit()) {
                    return Err(cx.syntax(l.n, l.col, "`MFk=` with k = 1, 2, …", k));
                }
                v.terms.push(mf(cx, l, value, vcol)?);
            }
            _ => {
                let expected = if input {
                    "Name, Range, NumMFs, MFk, Enabled or LockRange"
                } else {
                    "Name, Range, NumMFs, MFk, Enabled, LockRange, LockPrevious or Default"
                };
                return Err(cx.syntax(l.n, l.col, expected, key));
            }
        }
    }
    if v.name.is_empty() {
        return Err(cx.invalid(
            first_line,
            format!(
                "{} section without a Name",
                if input { "[Input]" } else { "[Output]" }
            ),
        ));
    }
    if v.min.is_nan() {
        return Err(cx.invalid(first_line, format!("variable `{}` has no Range", v.name)));
    }
    if let Some((n, declared)) = num_mfs {
        // fewer MFk lines than declared: the file is cut short or broken; more is accepted
        // (fuzzylite reads every MFk line; the corpus has AllTerms.fis with NumMFs=16 and 20)
        if declared > v.terms.len() {
            return Err(cx.invalid(
                n,
                format!(
                    "variable `{}`: NumMFs={declared}, but the section has only {} MFk lines",
                    v.name,
                    v.terms.len()
                ),
            ));
        }
    }
    Ok(v)
}

/// `Range=[min max]`, `value` after the `=` at column `vcol`.
fn range(
    cx: &Context<'_>,
    l: &Line<'_>,
    vcol: usize,
    value: &str,
) -> Result<(f64, f64), FormatError> {
    let inner = value
        .trim()
        .strip_prefix('[')
        .and_then(|x| x.strip_suffix(']'))
        .ok_or_else(|| cx.syntax(l.n, vcol, "`[min max]`", value))?;
    let nums: Vec<&str> = inner
        .split(|c: char| c.is_whitespace() || c == ',')
        .filter(|x| !x.is_empty())
        .collect();
    if nums.len() != 2 {
        return Err(cx.syntax(l.n, vcol, "two numbers `[min max]`", value));
    }
    let number = |x: &str| matlab_num(x).ok_or_else(|| cx.syntax(l.n, vcol, "a number", x));
    Ok((number(nums[0])?, number(nums[1])?))
}

/// `'name':'type',[p1 p2 …]`
fn mf(cx: &Context<'_>, l: &Line<'_>, value: &str, vcol: usize) -> Result<Term, FormatError> {
    let Some(colon) = value.find(':') else {
        return Err(cx.syntax(l.n, vcol, "`'name':'type',[parameters]`", value));
    };
    let name = quoted(cx, l.n, vcol, &value[..colon])?.to_string();
    let rest = &value[colon + 1..];
    let Some(comma) = rest.find(',') else {
        return Err(cx.syntax(l.n, vcol + colon + 1, "`'type',[parameters]`", rest));
    };
    let kind = quoted(cx, l.n, vcol + colon + 1, &rest[..comma])?;
    let pcol = vcol + colon + 1 + comma + 1;
    let ptext = rest[comma + 1..].trim();
    let inner = ptext
        .strip_prefix('[')
        .and_then(|x| x.strip_suffix(']'))
        .ok_or_else(|| cx.syntax(l.n, pcol, "`[parameters]`", ptext))?;
    if kind == "function" {
        return terms::function(&name, inner.trim()).map_err(|e| cx.engine(l.n, e));
    }
    let mut p = Vec::new();
    for tok in inner
        .split(|c: char| c.is_whitespace() || c == ',')
        .filter(|x| !x.is_empty())
    {
        p.push(matlab_num(tok).ok_or_else(|| cx.syntax(l.n, pcol, "numeric parameters", tok))?);
    }
    let Some(ty) = types::by_matlab(kind) else {
        return Err(cx.syntax(l.n, vcol + colon + 1, types::EXPECTED, kind));
    };
    // Old MATLAB files pad the parameters with zeros to a common length: drop the padding
    // of MATLAB's own types (one extra non-zero parameter is fuzzylite's height).
    if let Some(count) = ty.count {
        while p.len() > count && p.last() == Some(&0.0) {
            p.pop();
        }
    }
    ty.to_fuzzylite(&mut p);
    terms::from_fuzzylite(&name, ty.class, &p).map_err(|e| cx.engine(l.n, e))
}

/// A number, or a constant MATLAB expression such as `-pi/4` (MATLAB evaluates the brackets).
fn matlab_num(tok: &str) -> Option<f64> {
    if let Some(x) = parse_num(tok) {
        return Some(x);
    }
    if crate::text::too_deep(tok).is_some() {
        return None;
    }
    let f = fractrack_fuzzy::Formula::parse(tok).ok()?;
    if !f.names().is_empty() {
        return None;
    }
    let x = f.eval(0.0, fractrack_fuzzy::Vars::EMPTY);
    x.is_finite().then_some(x)
}

/// A rule block named `name` with the methods of `[System]` (no implication when no output
/// integrates).
fn block(name: &str, m: &Methods) -> RuleBlock {
    RuleBlock::new(
        name,
        m.and_n,
        m.or_n,
        if m.integral { m.imp_n } else { None },
    )
}

#[allow(clippy::type_complexity)]
fn decode(
    cx: &Context<'_>,
    l: &Line<'_>,
    col: usize,
    tok: &str,
    var: &str,
    nterms: usize,
) -> Result<Option<(Vec<Hedge>, Option<usize>)>, FormatError> {
    let code = parse_num(tok).ok_or_else(|| cx.syntax(l.n, col, "a numeric rule code", tok))?;
    if !code.is_finite() {
        return Err(cx.syntax(l.n, col, "a finite rule code", tok));
    }
    if code == 0.0 {
        return Ok(None);
    }
    let a = code.abs();
    // round to the nearest 1e-6 so that 1.2 gives integer 1 and fraction 0.2
    let int = libm::floor(a + 1e-9);
    let frac = a - int;
    let Some(mut hedges) = codes::hedges_of(frac) else {
        return Err(cx.syntax(
            l.n,
            col,
            "a term index with an optional hedge fraction (.01 .05 .2 .3 .4 .99)",
            tok,
        ));
    };
    if code < 0.0 {
        hedges.insert(0, Hedge::Not);
    }
    let any = hedges.last() == Some(&Hedge::Any);
    if int < 1.0 {
        if any {
            return Ok(Some((hedges, None)));
        }
        return Err(cx.syntax(l.n, col, "a term index ≥ 1 or 0", tok));
    }
    if int > nterms as f64 {
        return Err(cx.invalid(
            l.n,
            format!("rule code {tok}: variable `{var}` has only {nterms} terms"),
        ));
    }
    let index = int as usize - 1;
    if any {
        return Ok(Some((hedges, None)));
    }
    Ok(Some((hedges, Some(index))))
}

/// Whitespace-separated tokens with their columns.
fn tokens(s: &str, col0: usize) -> Vec<(usize, &str)> {
    crate::text::words(s, col0 - 1)
        .into_iter()
        .map(|w| (w.column, w.text))
        .collect()
}

/// `[Rules]`: one rule a line, split into blocks at the `# RuleBlock NAME` markers.
fn rules(
    cx: &Context<'_>,
    s: &Section<'_>,
    engine: &mut Engine,
    m: &Methods,
) -> Result<(), FormatError> {
    let mut markers = s.blocks.iter().peekable();
    for (k, l) in s.lines.iter().enumerate() {
        while let Some((at, name)) = markers.peek() {
            if *at <= k {
                engine.rule_blocks.push(block(name, m));
                markers.next();
            } else {
                break;
            }
        }
        if engine.rule_blocks.is_empty() {
            engine.rule_blocks.push(block("", m));
        }
        let rule = rule(cx, l, engine)?;
        if let Some(b) = engine.rule_blocks.last_mut() {
            b.rules.push(rule);
        }
    }
    // markers after the last rule still create (empty) blocks
    for (_, name) in markers {
        engine.rule_blocks.push(block(name, m));
    }
    Ok(())
}

/// The parts of a rule line: `inputs, outputs (weight) : connective`.
struct RuleLine<'t> {
    ins: Vec<(usize, &'t str)>,
    outs: Vec<(usize, &'t str)>,
    weight: f64,
    and: bool,
}

/// Cuts rule line `l` of a system of `ni` inputs and `no` outputs into its parts.
fn split_rule<'t>(
    cx: &Context<'_>,
    l: &Line<'t>,
    (ni, no): (usize, usize),
) -> Result<RuleLine<'t>, FormatError> {
    let t = l.text;
    let Some(comma) = t.find(',') else {
        return Err(cx.syntax(l.n, l.col, "`inputs, outputs (weight) : connective`", t));
    };
    let Some(colon) = t.rfind(':').filter(|&c| c > comma) else {
        return Err(cx.syntax(l.n, l.col + t.len(), "`: 1` or `: 2` after the weight", ""));
    };
    let ins = tokens(&t[..comma], l.col);
    let mid = &t[comma + 1..colon];
    let mid_col = l.col + t[..comma + 1].chars().count();
    let (outs_text, weight_text, wcol) = match mid.find('(') {
        Some(p) => (&mid[..p], &mid[p..], mid_col + mid[..p].chars().count()),
        None => (mid, "", mid_col + mid.chars().count()),
    };
    let outs = tokens(outs_text, mid_col);
    let after = &t[colon + 1..];
    let connective = after.trim();
    let ccol = l.col + t[..colon + 1].chars().count() + after.len() - after.trim_start().len();
    if ins.len() != ni {
        return Err(cx.invalid(
            l.n,
            format!(
                "rule has {} input codes, the system has {ni} inputs",
                ins.len()
            ),
        ));
    }
    if outs.len() != no {
        return Err(cx.invalid(
            l.n,
            format!(
                "rule has {} output codes, the system has {no} outputs",
                outs.len()
            ),
        ));
    }
    let weight = if weight_text.is_empty() {
        1.0
    } else {
        let w = weight_text
            .trim()
            .strip_prefix('(')
            .and_then(|x| x.strip_suffix(')'))
            .ok_or_else(|| cx.syntax(l.n, wcol, "`(weight)`", weight_text.trim()))?;
        // MATLAB requires a rule weight in [0, 1]
        parse_num(w)
            .filter(|w| (0.0..=1.0).contains(w))
            .ok_or_else(|| cx.syntax(l.n, wcol, "a weight in [0, 1]", w.trim()))?
    };
    let and = match connective {
        "1" => true,
        "2" => false,
        other => return Err(cx.syntax(l.n, ccol, "connective 1 (and) or 2 (or)", other)),
    };
    Ok(RuleLine {
        ins,
        outs,
        weight,
        and,
    })
}

/// One rule line.
fn rule(cx: &Context<'_>, l: &Line<'_>, engine: &Engine) -> Result<Rule, FormatError> {
    let sizes = (engine.inputs.len(), engine.outputs.len());
    let RuleLine {
        ins,
        outs,
        weight,
        and,
    } = split_rule(cx, l, sizes)?;
    let antecedent = antecedent(cx, l, engine, &ins, and)?;
    let mut consequent = Vec::new();
    for (j, (col, tok)) in outs.iter().enumerate() {
        let v = &engine.outputs[j];
        if let Some((hedges, term)) = decode(cx, l, *col, tok, &v.name, v.terms.len())? {
            let Some(term) = term else {
                return Err(cx.syntax(l.n, *col, "a term index (not `any`) for an output", tok));
            };
            consequent.push(Conclusion {
                output: j,
                hedges,
                term,
            });
        }
    }
    if consequent.is_empty() {
        return Err(cx.invalid(l.n, "rule concludes about no output (all codes 0)".into()));
    }
    let mut rule = Rule::new(antecedent, consequent);
    rule.weight = weight;
    Ok(rule)
}

/// The antecedent of the input codes `ins`, joined by `and` or `or`.
fn antecedent(
    cx: &Context<'_>,
    l: &Line<'_>,
    engine: &Engine,
    ins: &[(usize, &str)],
    and: bool,
) -> Result<Expression, FormatError> {
    let mut props = Vec::new();
    for (i, (col, tok)) in ins.iter().enumerate() {
        let v = &engine.inputs[i];
        if let Some((hedges, term)) = decode(cx, l, *col, tok, &v.name, v.terms.len())? {
            props.push(Expression::Proposition(Proposition {
                variable: VariableRef::Input(i),
                hedges,
                term,
            }));
        }
    }
    if props.len() > fractrack_fuzzy::MAX_ANTECEDENT_DEPTH + 1 {
        return Err(cx.invalid(
            l.n,
            format!(
                "rule names {} inputs; a rule may combine at most {} propositions",
                props.len(),
                fractrack_fuzzy::MAX_ANTECEDENT_DEPTH + 1
            ),
        ));
    }
    let mut it = props.into_iter();
    let Some(first) = it.next() else {
        // every input is "don't care": MATLAB's degree is 1 for AND, 0 for OR
        if ins.is_empty() {
            return Err(cx.invalid(l.n, "a rule needs at least one input".to_string()));
        }
        let hedges = if and {
            vec![Hedge::Any]
        } else {
            vec![Hedge::Not, Hedge::Any]
        };
        return Ok(Expression::Proposition(Proposition {
            variable: VariableRef::Input(0),
            hedges,
            term: None,
        }));
    };
    Ok(it.fold(first, |e, p| {
        if and {
            Expression::And(Box::new(e), Box::new(p))
        } else {
            Expression::Or(Box::new(e), Box::new(p))
        }
    }))
}
