//! The one error context of the readers: which file, in which format. Every reader error is
//! made here, so that each names the file, the format and the line the same way.

use crate::prelude::*;

use fractrack_fuzzy::{Engine, FuzzyError, Rule};

use crate::Format;
use crate::error::FormatError;
use crate::text::found;

/// The file being read (as errors name it) and its format.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Context<'a> {
    /// the file, `"<text>"` when the text did not come from a file
    pub file: &'a str,
    /// the format being read
    pub format: Format,
}

impl<'a> Context<'a> {
    /// The context of reading `file` in `format`.
    pub fn new(file: &'a str, format: Format) -> Self {
        Self { file, format }
    }

    /// [`FormatError::Syntax`]: `expected` was expected at `line:column`, `got` was found.
    pub fn syntax(&self, line: usize, column: usize, expected: &str, got: &str) -> FormatError {
        FormatError::Syntax {
            file: self.file.to_string(),
            format: self.format,
            line,
            column,
            expected: expected.to_string(),
            found: found(got),
        }
    }

    /// [`FormatError::Invalid`]: the definition at `line` is well formed but wrong.
    pub fn invalid(&self, line: usize, message: String) -> FormatError {
        FormatError::Invalid {
            file: self.file.to_string(),
            format: self.format,
            line,
            message,
        }
    }

    /// [`FormatError::Engine`]: the fuzzy engine refused the definition at `line` (0: the
    /// system as a whole).
    pub fn engine(&self, line: usize, error: FuzzyError) -> FormatError {
        FormatError::Engine {
            file: self.file.to_string(),
            format: self.format,
            line,
            error,
        }
    }

    /// [`Context::syntax`] for parentheses nested deeper than [`crate::text::MAX_NESTING`].
    pub fn too_deep(&self, line: usize, column: usize) -> FormatError {
        self.syntax(
            line,
            column,
            &format!(
                "parentheses nested at most {} deep",
                crate::text::MAX_NESTING
            ),
            "(",
        )
    }
}

/// A rule read before every variable was known: (rule block, line, text).
pub(crate) type PendingRule = (usize, usize, String);

impl Context<'_> {
    /// The end of FLL's and FCL's readers: checks the names (a duplicated variable is
    /// reported as such, before rules resolve names), parses the pending rules (their text
    /// passed through `normalise` first) into their blocks, validates the engine.
    pub fn finish(
        &self,
        mut engine: Engine,
        rules: Vec<PendingRule>,
        normalise: impl Fn(&str, &Engine) -> String,
    ) -> Result<Engine, FormatError> {
        engine.validate_names().map_err(|e| self.engine(0, e))?;
        for (block, n, text) in rules {
            let text = normalise(&text, &engine);
            let rule = Rule::parse(&text, &engine.inputs, &engine.outputs).map_err(|e| {
                let name = engine
                    .rule_blocks
                    .get(block)
                    .map_or("", |b| b.name.as_str());
                self.engine(n, e.in_block(name))
            })?;
            // MATLAB's FIS and IEC 61131-7's FCL (`WITH w`) weigh a rule in [0, 1]
            if self.format != Format::Fll && !(0.0..=1.0).contains(&rule.weight) {
                return Err(
                    self.invalid(n, format!("rule weight {} must lie in [0, 1]", rule.weight))
                );
            }
            if let Some(b) = engine.rule_blocks.get_mut(block) {
                b.rules.push(rule);
            }
        }
        engine.validate().map_err(|e| self.engine(0, e))?;
        Ok(engine)
    }
}

/// [`FormatError::Unrepresentable`]: `format` cannot express what `reason` says.
pub(crate) fn unrepresentable(format: Format, reason: String) -> FormatError {
    FormatError::Unrepresentable { format, reason }
}
