//! Names that reach paths: the one rule for a user's name used as a path component
//! ([`check_component`]), the one derivation of a file name from a user's name
//! ([`file_stem`], [`file_stems`]), and the one rule for what a report calls files
//! ([`shortest_unique_suffixes`]).
//!
//! # A name as a path component
//!
//! A name that becomes one component of a path (`[study] name` → `study-<name>/`) must be
//! exactly one component: not empty, at most [`MAX_NAME_BYTES`] bytes, not `.` or `..`, no
//! `/` or `\`, no control character (NUL, newline, ESC, …). A file whose name breaks the rule
//! is refused; nothing is "fixed" silently.
//!
//! # A file name derived from a name
//!
//! Where a name only *labels* a file (a figure of a fuzzy variable, of a controller), the
//! file's stem is derived instead: ASCII letters, digits, `-`, `_` and `.` are kept, anything
//! else becomes `_`, leading dots are dropped; a stem longer than [`MAX_NAME_BYTES`] is cut and
//! ends in `-` and 8 hex digits of a hash of the whole name (FNV-1a, the same on every
//! machine). Among a set of names ([`file_stems`]), an altered stem that two names share also
//! takes its name's hash, so that no file is written over another; a name that is already a
//! fit stem keeps it exactly.

use std::fmt;

/// The longest name (in bytes) taken as a path component, and the longest file stem derived.
pub const MAX_NAME_BYTES: usize = 100;

/// Why a name cannot be a path component.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum NameProblem {
    /// empty, or only white space
    Empty,
    /// longer than [`MAX_NAME_BYTES`] bytes
    TooLong {
        /// its length in bytes
        bytes: usize,
    },
    /// `.` or `..`
    Dots,
    /// holds `/` or `\`
    Separator,
    /// holds a control character (NUL, newline, ESC, …)
    Control,
}

impl fmt::Display for NameProblem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let rule = "a name is one path component: 1 to 100 bytes, not `.` or `..`, no `/` \
                    or `\\`, no control character";
        match self {
            Self::Empty => write!(f, "is empty ({rule})"),
            Self::TooLong { bytes } => write!(f, "is {bytes} bytes long ({rule})"),
            Self::Dots => write!(f, "is a relative directory ({rule})"),
            Self::Separator => write!(f, "holds a path separator ({rule})"),
            Self::Control => write!(f, "holds a control character ({rule})"),
        }
    }
}

/// Checks that `name` can be used as one path component (see the module docs).
///
/// # Example
/// ```
/// use fractrack_results::name::{NameProblem, check_component};
/// assert!(check_component("mass-robustness").is_ok());
/// assert_eq!(check_component("x/../../elsewhere"), Err(NameProblem::Separator));
/// assert_eq!(check_component(".."), Err(NameProblem::Dots));
/// ```
pub fn check_component(name: &str) -> Result<(), NameProblem> {
    if name.trim().is_empty() {
        Err(NameProblem::Empty)
    } else if name.len() > MAX_NAME_BYTES {
        Err(NameProblem::TooLong { bytes: name.len() })
    } else if name == "." || name == ".." {
        Err(NameProblem::Dots)
    } else if name.contains(['/', '\\']) {
        Err(NameProblem::Separator)
    } else if name.chars().any(char::is_control) {
        Err(NameProblem::Control)
    } else {
        Ok(())
    }
}

/// 8 hex digits of the 64-bit FNV-1a hash of `s`: short, and the same on every machine.
pub fn short_hash(s: &str) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in s.bytes() {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0100_0000_01b3);
    }
    format!("{:08x}", (h >> 32) ^ (h & 0xffff_ffff))
}

/// A character as a derived file name keeps it (A-Z a-z 0-9 . _ -, else `_`).
fn safe_char(c: char) -> char {
    if c.is_ascii_alphanumeric() || matches!(c, '.' | '_' | '-') {
        c
    } else {
        '_'
    }
}

/// `stem` cut so that `-<hash of name>` fits in [`MAX_NAME_BYTES`], with it.
fn with_hash(stem: &str, name: &str) -> String {
    let keep = MAX_NAME_BYTES - 9;
    // the stem is ASCII: any byte is a character boundary
    format!("{}-{}", &stem[..stem.len().min(keep)], short_hash(name))
}

/// The sanitised stem of `name`, and whether it had to be cut.
fn sanitised(name: &str, fallback: &str) -> (String, bool) {
    let s: String = name.chars().map(safe_char).collect();
    let s = s.trim_start_matches('.');
    let s = if s.is_empty() { fallback } else { s };
    (s.to_owned(), s.len() > MAX_NAME_BYTES)
}

/// The file stem derived from `name` (see the module docs); `fallback` when nothing of it
/// is left.
///
/// # Example
/// ```
/// use fractrack_results::name::{MAX_NAME_BYTES, file_stem};
/// assert_eq!(file_stem("fuzzy-pid", "x"), "fuzzy-pid");
/// assert_eq!(file_stem("tuned pid", "x"), "tuned_pid");
/// assert_eq!(file_stem("../..", "x"), "_.."); // no separator, no leading dot
/// assert_eq!(file_stem("", "controller"), "controller");
/// assert_eq!(file_stem(&"a".repeat(300), "x").len(), MAX_NAME_BYTES);
/// ```
pub fn file_stem(name: &str, fallback: &str) -> String {
    match sanitised(name, fallback) {
        (s, true) => with_hash(&s, name),
        (s, false) => s,
    }
}

/// The file stems of `names`, each as [`file_stem`] derives it and all different: a stem
/// that was altered and that another name shares ends in its name's hash; equal names (or a
/// hash that meets a name) are told apart by `-2`, `-3`, … in order.
///
/// # Example
/// ```
/// use fractrack_results::name::{file_stems, short_hash};
/// let stems = file_stems(&["a b", "a_b", "c"], "x");
/// assert_eq!(stems, ["a_b-".to_owned() + &short_hash("a b"), "a_b".to_owned(), "c".to_owned()]);
/// ```
pub fn file_stems<S: AsRef<str>>(names: &[S], fallback: &str) -> Vec<String> {
    let first: Vec<(String, bool)> = names
        .iter()
        .map(|n| sanitised(n.as_ref(), fallback))
        .collect();
    let mut stems: Vec<String> = names
        .iter()
        .zip(&first)
        .map(|(n, (s, cut))| {
            let n = n.as_ref();
            let shared = first
                .iter()
                .zip(names)
                .any(|((t, _), m)| t == s && m.as_ref() != n);
            if *cut || (shared && s != n) {
                with_hash(s, n)
            } else {
                s.clone()
            }
        })
        .collect();
    let mut seen = std::collections::HashSet::new();
    for s in &mut stems {
        let base = s.clone();
        let mut k = 2;
        while !seen.insert(s.clone()) {
            let tail = format!("-{k}");
            *s = format!(
                "{}{tail}",
                &base[..base.len().min(MAX_NAME_BYTES - tail.len())]
            );
            k += 1;
        }
    }
    stems
}

/// The components of a path as a report names it: `/` and `\` separate, empty and `.`
/// components are dropped, and the last loses a `.toml` extension.
fn label_components(path: &str) -> Vec<&str> {
    let mut parts: Vec<&str> = path
        .split(['/', '\\'])
        .filter(|c| !c.is_empty() && *c != ".")
        .collect();
    if let Some(last) = parts.last_mut()
        && let Some(stem) = last.strip_suffix(".toml").filter(|s| !s.is_empty())
    {
        *last = stem;
    }
    parts
}

/// What a report calls each of `paths`: the shortest suffix of its components (the last
/// without `.toml`) that no other path of the set ends in, joined by `/`; a path that is a
/// suffix of another, or that is given twice, is named whole.
///
/// # Example
/// ```
/// use fractrack_results::name::shortest_unique_suffixes;
/// assert_eq!(shortest_unique_suffixes(&["a/x/pid.toml", "b/x/pid.toml"]), ["a/x/pid", "b/x/pid"]);
/// assert_eq!(shortest_unique_suffixes(&["a/pid.toml", "b/fopid.toml"]), ["pid", "fopid"]);
/// assert_eq!(shortest_unique_suffixes(&["pid", "tuned/pid.toml"]), ["pid", "tuned/pid"]);
/// ```
pub fn shortest_unique_suffixes<S: AsRef<str>>(paths: &[S]) -> Vec<String> {
    let parts: Vec<Vec<&str>> = paths.iter().map(|p| label_components(p.as_ref())).collect();
    parts
        .iter()
        .enumerate()
        .map(|(i, own)| {
            let ends_in = |other: &[&str], k: usize| {
                other.len() >= k && other[other.len() - k..] == own[own.len() - k..]
            };
            let k = (1..=own.len())
                .find(|&k| {
                    parts
                        .iter()
                        .enumerate()
                        .all(|(j, other)| j == i || !ends_in(other, k))
                })
                .unwrap_or(own.len());
            own[own.len() - k..].join("/")
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_component_is_one_component() {
        for ok in [
            "s",
            "mass-robustness",
            "a.b",
            "tuned pid",
            "é",
            &"x".repeat(100),
        ] {
            assert_eq!(check_component(ok), Ok(()), "{ok:?}");
        }
        let bad: [(&str, NameProblem); 10] = [
            ("", NameProblem::Empty),
            ("  ", NameProblem::Empty),
            (".", NameProblem::Dots),
            ("..", NameProblem::Dots),
            ("x/../../elsewhere", NameProblem::Separator),
            ("/etc", NameProblem::Separator),
            ("a\\b", NameProblem::Separator),
            ("a\0b", NameProblem::Control),
            ("a\nb", NameProblem::Control),
            ("\u{1b}[31m", NameProblem::Control),
        ];
        for (name, problem) in bad {
            assert_eq!(check_component(name), Err(problem), "{name:?}");
        }
        assert_eq!(
            check_component(&"x".repeat(101)),
            Err(NameProblem::TooLong { bytes: 101 })
        );
    }

    #[test]
    fn derived_stems_are_safe_bounded_and_stable() {
        assert_eq!(file_stem("pid", "x"), "pid");
        assert_eq!(file_stem(".hidden", "x"), "hidden");
        assert_eq!(file_stem("a/../b", "x"), "a_.._b");
        assert_eq!(file_stem("\u{1b}[31m", "x"), "__31m");
        let long = "s".repeat(300);
        let stem = file_stem(&long, "x");
        assert_eq!(stem.len(), MAX_NAME_BYTES);
        assert!(stem.ends_with(&format!("-{}", short_hash(&long))));
        assert_eq!(short_hash("abc"), short_hash("abc"));
        assert_ne!(short_hash("abc"), short_hash("abd"));
        // cut names with the same beginning stay apart
        let other = format!("{}t", "s".repeat(299));
        assert_ne!(file_stem(&long, "x"), file_stem(&other, "x"));
    }

    #[test]
    fn stems_of_a_set_are_unique_and_fit_names_kept() {
        let names = ["a.b", "a_b", "a b", "a?b", "a_b", "c"];
        let stems = file_stems(&names, "x");
        assert_eq!(stems[0], "a.b");
        assert_eq!(stems[1], "a_b");
        assert_eq!(stems[5], "c");
        let set: std::collections::HashSet<&String> = stems.iter().collect();
        assert_eq!(set.len(), names.len(), "{stems:?}");
        for s in &stems {
            assert!(
                s.len() <= MAX_NAME_BYTES && check_component(s).is_ok(),
                "{s}"
            );
        }
        // ordinary names are left exactly as they are
        assert_eq!(file_stems(&["pid", "fopid"], "x"), ["pid", "fopid"]);
    }

    #[test]
    fn labels_are_the_shortest_unique_suffixes() {
        assert_eq!(
            shortest_unique_suffixes(&["a/x/pid.toml", "b/x/pid.toml"]),
            ["a/x/pid", "b/x/pid"]
        );
        assert_eq!(
            shortest_unique_suffixes(&["a/pid.toml", "b/fopid.toml"]),
            ["pid", "fopid"]
        );
        assert_eq!(
            shortest_unique_suffixes(&["/r/a/x/pid.toml", "/r/x/pid.toml"]),
            ["a/x/pid", "r/x/pid"]
        );
        assert_eq!(
            shortest_unique_suffixes(&["x/pid", "pid"]),
            ["x/pid", "pid"]
        );
        assert_eq!(shortest_unique_suffixes(&["p.toml", "p.toml"]), ["p", "p"]);
        assert_eq!(shortest_unique_suffixes(&["pid"]), ["pid"]);
    }
}
