//! A fuzzy system read from FLL, FIS or FCL ([`fractrack_formats`]) and evaluated on many
//! points at once: in parallel chunks (rayon), each chunk on its own clone of the compiled
//! [`System`] (allocation-free per point), sequentially when an output keeps its previous value
//! (`lock_previous`), whose result depends on the order of the points.

use std::path::Path;

use fractrack_formats::{Format, parse_named, read_path, write};
use fractrack_fuzzy::{CentroidMode, Engine, FuzzySystem, System};
use rayon::prelude::*;

use crate::error::Error;

/// Points per parallel chunk.
pub const CHUNK: usize = 4096;

/// A loaded, compiled system.
#[derive(Debug, Clone)]
pub struct Loaded {
    /// the model as read (and as the writers write it)
    pub engine: Engine,
    /// the compiled system
    pub system: System,
}

/// Reads `path` (the format from its extension), sets how integral defuzzifiers integrate
/// (`centroid`: `exact`, `fuzzylite`, `fuzzylite:R`, `matlab`, `matlab:N`; `None` leaves the
/// file's choice) and builds it.
pub fn load(path: &Path, centroid: Option<&str>) -> Result<Loaded, Error> {
    build(read_path(path)?, centroid)
}

/// Reads a system from `text` in `format` (errors name it `name` and the line), then as
/// [`load`].
pub fn parse(
    text: &str,
    format: Format,
    name: &str,
    centroid: Option<&str>,
) -> Result<Loaded, Error> {
    build(parse_named(text, format, name)?, centroid)
}

/// The format of a system's text from its first keyword: `Engine:` (FLL), `[System]` (FIS),
/// `FUNCTION_BLOCK` (FCL), after blank lines and comments (`#` FLL, `%` FIS, `//` and `(*`
/// FCL); `None` when it starts with none of them.
pub fn sniff(text: &str) -> Option<Format> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let mut in_block_comment = false;
    for line in text.lines() {
        let mut l = line.trim();
        if in_block_comment {
            match l.find("*)") {
                Some(i) => {
                    in_block_comment = false;
                    l = l[i + 2..].trim();
                }
                None => continue,
            }
        }
        if let Some(rest) = l.strip_prefix("(*") {
            match rest.find("*)") {
                Some(i) => l = rest[i + 2..].trim(),
                None => {
                    in_block_comment = true;
                    continue;
                }
            }
        }
        if l.is_empty() || l.starts_with('#') || l.starts_with('%') || l.starts_with("//") {
            continue;
        }
        return if l.starts_with("Engine:") {
            Some(Format::Fll)
        } else if l.starts_with("[System]") {
            Some(Format::Fis)
        } else if l.starts_with("FUNCTION_BLOCK") {
            Some(Format::Fcl)
        } else {
            None
        };
    }
    None
}

fn build(mut engine: Engine, centroid: Option<&str>) -> Result<Loaded, Error> {
    if let Some(c) = centroid {
        let mode: CentroidMode = c
            .parse()
            .map_err(|m: String| Error::argument("centroid", format!("{c:?}"), m))?;
        engine.set_centroid_mode(mode);
    }
    let system = engine.clone().build()?;
    Ok(Loaded { engine, system })
}

impl Loaded {
    /// The model as text in `format`.
    pub fn to_text(&self, format: Format) -> Result<String, Error> {
        Ok(write(&self.engine, format)?)
    }

    /// Evaluates the system at `n` points: `inputs[i][p]` is input variable `i` at point `p`.
    /// Returns `outputs[j][p]` and, per output, how many points took its default (no rule
    /// fired). A NaN input is an error naming the variable and the point.
    pub fn evaluate(
        &self,
        inputs: &[&[f64]],
        n: usize,
    ) -> Result<(Vec<Vec<f64>>, Vec<usize>), Error> {
        let n_in = self.engine.inputs.len();
        let n_out = self.engine.outputs.len();
        if inputs.len() != n_in {
            return Err(Error::argument(
                "inputs",
                inputs.len(),
                format!("the system has {n_in} input variables"),
            ));
        }
        if let Some(i) = inputs.iter().position(|x| x.len() != n) {
            return Err(Error::argument(
                &self.engine.inputs[i].name,
                format!("{} values", inputs[i].len()),
                format!("expected {n}"),
            ));
        }
        let sequential = self.engine.outputs.iter().any(|v| v.lock_previous);
        let chunk = if sequential { n.max(1) } else { CHUNK };
        let starts: Vec<usize> = (0..n).step_by(chunk).collect();
        let one = |&start: &usize| -> Result<(Vec<f64>, Vec<usize>), Error> {
            let end = (start + chunk).min(n);
            let mut sys = self.system.clone();
            let mut out = vec![0.0; (end - start) * n_out];
            let mut fell = vec![0usize; n_out];
            let mut x = vec![0.0; n_in];
            for p in start..end {
                for (xi, col) in x.iter_mut().zip(inputs) {
                    *xi = col[p];
                }
                let row = &mut out[(p - start) * n_out..(p - start + 1) * n_out];
                let ev = sys.evaluate(&x, row).map_err(|e| {
                    let bad = x.iter().position(|v| v.is_nan());
                    match bad {
                        Some(i) => Error::argument(
                            &self.engine.inputs[i].name,
                            "nan",
                            format!("at point {p} (flat index): a value is required"),
                        ),
                        None => Error::from(e),
                    }
                })?;
                for (j, f) in fell.iter_mut().enumerate() {
                    if ev.fell_back(j) {
                        *f += 1;
                    }
                }
            }
            Ok((out, fell))
        };
        let parts: Vec<(Vec<f64>, Vec<usize>)> = if sequential {
            starts.iter().map(one).collect::<Result<_, _>>()?
        } else {
            starts.par_iter().map(one).collect::<Result<_, _>>()?
        };
        let mut outputs = vec![Vec::with_capacity(n); n_out];
        let mut fell = vec![0usize; n_out];
        for (rows, f) in parts {
            for row in rows.chunks_exact(n_out.max(1)) {
                for (o, v) in outputs.iter_mut().zip(row) {
                    o.push(*v);
                }
            }
            for (a, b) in fell.iter_mut().zip(f) {
                *a += b;
            }
        }
        Ok((outputs, fell))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn paper() -> std::path::PathBuf {
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fis/fuzzy-fopidf.fll")
    }

    #[test]
    fn batches_equal_point_by_point() {
        let l = load(&paper(), None).unwrap();
        let n = 3 * CHUNK + 17;
        let ev: Vec<f64> = (0..n).map(|i| -1.0 + 2.0 * i as f64 / n as f64).collect();
        let ew: Vec<f64> = (0..n).map(|i| (i as f64 * 0.37).sin()).collect();
        let (out, _) = l.evaluate(&[&ev, &ew], n).unwrap();
        let mut s = l.system.clone();
        let mut y = vec![0.0; out.len()];
        for p in [0, 1, CHUNK, 2 * CHUNK + 5, n - 1] {
            s.evaluate(&[ev[p], ew[p]], &mut y).unwrap();
            for (j, o) in out.iter().enumerate() {
                assert_eq!(o[p].to_bits(), y[j].to_bits());
            }
        }
    }

    #[test]
    fn nan_and_bad_modes_are_named() {
        let l = load(&paper(), None).unwrap();
        let e = l.evaluate(&[&[0.0, f64::NAN], &[0.0, 0.0]], 2).unwrap_err();
        assert!(e.to_string().contains("point 1"), "{e}");
        let e = load(&paper(), Some("midpoint")).unwrap_err();
        assert!(e.to_string().contains("centroid"), "{e}");
    }

    #[test]
    fn text_equals_the_file_and_its_format_is_sniffed() {
        let text = std::fs::read_to_string(paper()).unwrap();
        assert_eq!(sniff(&text), Some(Format::Fll));
        let from_text = parse(&text, Format::Fll, "<text>", None).unwrap();
        // (the engines hold NaN defaults: compared as their FLL text)
        let from_file = load(&paper(), None).unwrap();
        assert_eq!(
            from_text.to_text(Format::Fll).unwrap(),
            from_file.to_text(Format::Fll).unwrap()
        );
        let fis = from_text.to_text(Format::Fis).unwrap();
        assert_eq!(sniff(&fis), Some(Format::Fis));
        let fcl = from_text.to_text(Format::Fcl).unwrap();
        assert_eq!(sniff(&fcl), Some(Format::Fcl));
        assert_eq!(
            sniff("(* a\n comment *)\n  FUNCTION_BLOCK x"),
            Some(Format::Fcl)
        );
        assert_eq!(sniff("fis/fuzzy-fopidf.fll"), None);
        assert_eq!(sniff(""), None);
        let e = parse(
            "Engine: x\nInputVariable: 1a\n",
            Format::Fll,
            "<text>",
            None,
        )
        .unwrap_err();
        assert!(e.to_string().contains("<text>"), "{e}");
    }
}
