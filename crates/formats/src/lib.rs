//! Fuzzy-system files: fuzzylite's FLL, MATLAB's FIS and IEC 61131-7 FCL, read into and written
//! from [`fractrack_fuzzy::Engine`].
//!
//! | format | extension | read | write | notes |
//! |--------|-----------|------|-------|-------|
//! | [fuzzylite Language](https://fuzzylite.com) | `.fll` | ✓ | ✓ | every field of the model but the firing threshold (fuzzylite's fixed 1e-6) |
//! | MATLAB Fuzzy Logic Toolbox | `.fis` | ✓ | ✓ | one set of methods per system; fuzzylite's extensions for the terms MATLAB lacks |
//! | IEC 61131-7 Fuzzy Control Language | `.fcl` | ✓ | ✓ | terms as the standard's point lists `(x, μ) …` (written for triangles, trapezoids and their shoulders, so that other FCL tools read them) or fuzzylite's `Triangle 0 0.25 0.5` (the other terms) |
//!
//! Writing then reading gives an equal engine for FLL (numbers are written in their shortest
//! round-trip form); FIS and FCL keep the system's behaviour but not what they cannot express
//! (descriptions; FIS: block names and per-block operators, the resolution of sampled
//! defuzzifiers). What a format cannot express at all (a FIS rule mixing `and` and `or`, a
//! chained rule naming an output in its antecedent, a rule naming the second of two terms of
//! the same name in FLL/FCL) is a [`FormatError::Unrepresentable`] from [`write()`].
//!
//! Errors name the file, the line, the column where it helps, and what was expected. No input
//! text makes a reader panic.
//!
//! Each format is a module with a reader (`read.rs`: one function per section or block) and a
//! writer (`write.rs`), the defuzzifier's notation in its own `defuzzifier.rs`; every reader
//! error is made by one context type that names the file and the format.
//!
//! # `no_std`
//!
//! The crate is `#![no_std]` with `alloc`: every reader and writer works on text in memory
//! ([`parse`], [`parse_named`], [`write()`]), so a microcontroller can read an FLL, FIS or FCL
//! system that its firmware embeds (`include_str!`). The default feature `std` adds what needs
//! an operating system: [`read_path`], [`write_path`], [`Format::from_path`] and the errors
//! that name a path ([`FormatError::Io`], [`FormatError::UnknownExtension`]). Build without it
//! with `default-features = false`.
//!
//! # Example
//! ```
//! use fractrack_formats::{parse, write, Format};
//! let fll = "Engine: dimmer
//! InputVariable: ambient
//!   range: 0 1
//!   term: DARK Triangle 0 0.25 0.5
//!   term: BRIGHT Triangle 0.5 0.75 1
//! OutputVariable: power
//!   range: 0 1
//!   aggregation: Maximum
//!   defuzzifier: Centroid 200
//!   term: LOW Triangle 0 0.25 0.5
//!   term: HIGH Triangle 0.5 0.75 1
//! RuleBlock: rules
//!   conjunction: Minimum
//!   disjunction: Maximum
//!   implication: Minimum
//!   rule: if ambient is DARK then power is HIGH
//!   rule: if ambient is BRIGHT then power is LOW
//! ";
//! let engine = parse(fll, Format::Fll).unwrap();
//! assert_eq!(engine.inputs[0].terms.len(), 2);
//! let fis = write(&engine, Format::Fis).unwrap();
//! assert!(fis.contains("MF1='DARK':'trimf',[0 0.25 0.5]"));
//! let again = parse(&fis, Format::Fis).unwrap();
//! assert_eq!(again.inputs, engine.inputs);
//! ```
#![no_std]
#![forbid(unsafe_code)]
#![warn(missing_docs)]

extern crate alloc;
#[cfg(any(feature = "std", test))]
extern crate std;

mod context;
mod error;
mod fcl;
mod fis;
mod fll;
mod terms;
mod text;
mod variable;

/// What every module of the crate uses from `alloc`.
mod prelude {
    pub(crate) use alloc::boxed::Box;
    pub(crate) use alloc::format;
    pub(crate) use alloc::string::{String, ToString};
    pub(crate) use alloc::vec;
    pub(crate) use alloc::vec::Vec;
}

use core::fmt;
#[cfg(feature = "std")]
use std::path::Path;

pub use error::FormatError;
pub use fractrack_fuzzy::Engine;
pub use text::{escape_controls, shorten_lines};

/// A file format of fuzzy systems.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Format {
    /// fuzzylite Language, `.fll`.
    Fll,
    /// MATLAB Fuzzy Logic Toolbox, `.fis`.
    Fis,
    /// IEC 61131-7 Fuzzy Control Language, `.fcl`.
    Fcl,
}

impl Format {
    /// All formats.
    pub const ALL: [Format; 3] = [Format::Fll, Format::Fis, Format::Fcl];

    /// The usual extension, without the dot.
    pub fn extension(self) -> &'static str {
        match self {
            Format::Fll => "fll",
            Format::Fis => "fis",
            Format::Fcl => "fcl",
        }
    }

    /// The format of an extension (without the dot, any case).
    pub fn from_extension(extension: &str) -> Option<Format> {
        Format::ALL
            .into_iter()
            .find(|f| f.extension().eq_ignore_ascii_case(extension))
    }

    /// The format named by a path's extension (feature `std`).
    ///
    /// # Example
    /// ```
    /// use fractrack_formats::Format;
    /// use std::path::Path;
    /// assert_eq!(Format::from_path(Path::new("fis/fuzzy-fopidf.fll")).unwrap(), Format::Fll);
    /// assert!(Format::from_path(Path::new("system.txt")).is_err());
    /// ```
    #[cfg(feature = "std")]
    pub fn from_path(path: &Path) -> Result<Format, FormatError> {
        let ext = path
            .extension()
            .map(|e| e.to_string_lossy().into_owned())
            .unwrap_or_default();
        Format::from_extension(&ext).ok_or_else(|| FormatError::UnknownExtension {
            file: path.to_path_buf(),
            extension: ext,
        })
    }
}

impl fmt::Display for Format {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Format::Fll => "FLL",
            Format::Fis => "FIS",
            Format::Fcl => "FCL",
        })
    }
}

/// Reads a system from text in `format`; errors name the file as `<text>`.
pub fn parse(text: &str, format: Format) -> Result<Engine, FormatError> {
    parse_named(text, format, "<text>")
}

/// Reads a system from text in `format`; errors name the file as `file`. A leading UTF-8
/// byte-order mark is skipped.
pub fn parse_named(text: &str, format: Format, file: &str) -> Result<Engine, FormatError> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    match format {
        Format::Fll => fll::read(text, file),
        Format::Fis => fis::read(text, file),
        Format::Fcl => fcl::read(text, file),
    }
}

/// Reads a system from a file, in the format its extension names (feature `std`).
///
/// # Example
/// ```
/// use fractrack_fuzzy::FuzzySystem;
/// let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../fis/fuzzy-fopidf.fll");
/// let engine = fractrack_formats::read_path(std::path::Path::new(path)).unwrap();
/// let mut system = engine.build().unwrap();
/// let mut gains = [0.0; 3];
/// system.evaluate(&[0.0, 0.0], &mut gains).unwrap();
/// // at zero error only the rule Z/Z → Z/Z/Z fires: Table III's PID gains
/// assert!((gains[0] - 10.0).abs() < 1e-12 && (gains[2] - 0.35).abs() < 1e-12);
/// ```
#[cfg(feature = "std")]
pub fn read_path(path: &Path) -> Result<Engine, FormatError> {
    let format = Format::from_path(path)?;
    let text = std::fs::read_to_string(path).map_err(|error| FormatError::io(path, &error))?;
    parse_named(
        &text,
        format,
        &alloc::string::ToString::to_string(&path.display()),
    )
}

/// Writes a system as text in `format`. Fails only when the format cannot express the system
/// (see [`FormatError::Unrepresentable`]; FLL and FCL only for a variable with two terms of
/// the same name, which rules could not tell apart).
pub fn write(engine: &Engine, format: Format) -> Result<alloc::string::String, FormatError> {
    match format {
        Format::Fll => fll::write(engine),
        Format::Fis => fis::write(engine),
        Format::Fcl => fcl::write(engine),
    }
}

/// Writes a system to a file, in the format its extension names (feature `std`).
#[cfg(feature = "std")]
pub fn write_path(engine: &Engine, path: &Path) -> Result<(), FormatError> {
    let text = write(engine, Format::from_path(path)?)?;
    std::fs::write(path, text).map_err(|error| FormatError::io(path, &error))
}
