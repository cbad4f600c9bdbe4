//! Pictures of a fuzzy inference system, as MATLAB's `plotmf` / `gensurf` and scikit-fuzzy's
//! `.view()` draw them: the terms of every variable, and the control surface of every output
//! over every pair of inputs, with the operating points of runs marked on it.
//!
//! # Membership functions
//!
//! One figure per variable (inputs first): every term's `μ(x)` over the variable's range
//! (universe), sampled at [`FuzzyPlotOptions::mf_samples`] points plus every term's own
//! breakpoints (so corners are exact), each term named at its peak. Takagi–Sugeno output
//! terms are not membership functions: a `Constant` is drawn as a stem at its value, `Linear`
//! and `Function` terms are listed in the caption.
//!
//! # Control surfaces
//!
//! For inputs `a < b` and every output `o`, the system is built once ([`Engine::build`]) and
//! evaluated on a `grid × grid` lattice of `(x_a, x_b)` spanning both ranges, every other input
//! held at the middle of its range (stated in the title), with the system's own operators
//! and defuzzifier (`reset` before each point, so `lock_previous` plays no part). The surface
//! is drawn as a heat map in bands between contour levels (a "nice" step, about
//! [`FuzzyPlotOptions::levels`] levels over the values reached), with the contour lines
//! (marching squares, linear interpolation) and a colour bar. Grid points where no rule fired
//! take the output's default (grey if NaN) and are counted in the caption.
//!
//! # Operating points
//!
//! [`OperatingPoints`] are `(x_a, x_b)` pairs visited during runs (e.g. the scheduler's
//! `(e_v, e_ω)` at every stored sample). They are binned on the surface's grid and drawn as
//! white discs whose area grows with the count; points beyond a range are drawn on its edge.
//! [`saturation`] counts the samples at or beyond the ends of the ranges — where the outer
//! shoulder terms are flat and the surface no longer changes — and the caption states those
//! fractions.

use std::collections::HashMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use fractrack_fuzzy::{Engine, FuzzySystem, Term, TermKind, Vars};
use plotters::coord::Shift;
use plotters::prelude::*;
use rayon::prelude::*;

use crate::ReportError;
use crate::figures::{ensure_font, text_style};
use crate::palette::{self, REFERENCE_COLOR};

/// Size and resolution of the fuzzy figures.
#[derive(Debug, Clone, PartialEq)]
pub struct FuzzyPlotOptions {
    /// figure width, px
    pub width: u32,
    /// figure height, px
    pub height: u32,
    /// grid points per input axis of a surface (≥ 3)
    pub grid: usize,
    /// about this many contour levels (≥ 2)
    pub levels: usize,
    /// samples per term over a variable's range (≥ 16), besides the terms' breakpoints
    pub mf_samples: usize,
    /// also write PNG files (SVG is always produced)
    pub png: bool,
    /// `(variable, unit)` pairs; a variable not listed takes the unit its description ends
    /// with (`…, m/s`), if any
    pub units: Vec<(String, String)>,
}

impl Default for FuzzyPlotOptions {
    fn default() -> Self {
        Self {
            width: 760,
            height: 560,
            grid: 81,
            levels: 10,
            mf_samples: 401,
            png: true,
            units: Vec::new(),
        }
    }
}

impl FuzzyPlotOptions {
    fn validate(&self) -> Result<(), ReportError> {
        let bad = |option, value: String, reason| {
            Err(ReportError::InvalidOption {
                option,
                value,
                reason,
            })
        };
        if !(400..=8000).contains(&self.width) {
            return bad("width", self.width.to_string(), "must be 400 to 8000 px");
        }
        if !(300..=8000).contains(&self.height) {
            return bad("height", self.height.to_string(), "must be 300 to 8000 px");
        }
        if !(3..=1001).contains(&self.grid) {
            return bad("grid", self.grid.to_string(), "must be 3 to 1001 points");
        }
        if !(2..=50).contains(&self.levels) {
            return bad("levels", self.levels.to_string(), "must be 2 to 50");
        }
        if !(16..=100_000).contains(&self.mf_samples) {
            return bad(
                "mf_samples",
                self.mf_samples.to_string(),
                "must be 16 to 100000",
            );
        }
        Ok(())
    }

    /// The unit of a variable: from [`Self::units`], else the `, UNIT` its description ends
    /// with (a word of 1 to 12 characters without spaces), else `None`.
    pub fn unit_of(&self, name: &str, description: &str) -> Option<String> {
        if let Some((_, u)) = self.units.iter().find(|(n, _)| n == name) {
            return Some(u.clone());
        }
        let (_, tail) = description.rsplit_once(", ")?;
        let tail = tail.trim();
        (!tail.is_empty() && tail.chars().count() <= 12 && !tail.contains(char::is_whitespace))
            .then(|| tail.to_string())
    }
}

/// Which picture of a system.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum FuzzyFigureKind {
    /// the terms of input variable `index`
    Input {
        /// input index in the engine
        index: usize,
    },
    /// the terms of output variable `index`
    Output {
        /// output index in the engine
        index: usize,
    },
    /// output `output` over inputs `x` (horizontal) and `y` (vertical)
    Surface {
        /// input on the horizontal axis
        x: usize,
        /// input on the vertical axis
        y: usize,
        /// the output drawn
        output: usize,
    },
}

/// One picture of a fuzzy system, drawn as SVG.
#[derive(Debug, Clone, PartialEq)]
pub struct FuzzyFigure {
    /// which picture
    pub kind: FuzzyFigureKind,
    /// file stem, `<system>-mf-<variable>` or `<system>-surface-<output>-<x>-<y>`
    pub stem: String,
    /// the figure's title (drawn in the figure)
    pub title: String,
    /// what the figure shows in numbers (grid, held inputs, saturation), for a caption
    pub caption: String,
    /// the SVG document
    pub svg: String,
}

/// The files of one fuzzy figure.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct FuzzyFigureFiles {
    /// file stem
    pub stem: String,
    /// the SVG file
    pub svg: PathBuf,
    /// the PNG file, if PNGs were asked for
    pub png: Option<PathBuf>,
}

/// Input pairs visited during runs, to mark on the surfaces over those two inputs.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct OperatingPoints {
    /// what the points are, e.g. `Fuzzy-PID and Fuzzy-FOPIDF, 5 trajectories`
    pub label: String,
    /// the input on the horizontal axis (a name of the engine's inputs)
    pub x_input: String,
    /// the input on the vertical axis
    pub y_input: String,
    /// `(x, y)` samples; non-finite pairs are skipped
    pub points: Vec<(f64, f64)>,
}

/// How often operating points sit at or beyond the ends of the input ranges.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Saturation {
    /// finite samples counted
    pub samples: usize,
    /// fraction of samples with `x ≤ x_min` or `x ≥ x_max`
    pub x: f64,
    /// fraction with `y ≤ y_min` or `y ≥ y_max`
    pub y: f64,
    /// fraction with either
    pub either: f64,
}

/// Counts the finite samples at or beyond the ends of `x_range` and `y_range` (NaN fractions
/// for no samples).
///
/// # Example
/// ```
/// let s = fractrack_report::saturation(&[(0.0, 0.0), (1.5, 0.0), (0.2, -2.0), (f64::NAN, 0.0)],
///                                       (-1.0, 1.0), (-2.0, 2.0));
/// assert_eq!(s.samples, 3);
/// assert!((s.x - 1.0 / 3.0).abs() < 1e-12 && (s.either - 2.0 / 3.0).abs() < 1e-12);
/// ```
pub fn saturation(points: &[(f64, f64)], x_range: (f64, f64), y_range: (f64, f64)) -> Saturation {
    let (mut n, mut nx, mut ny, mut ne) = (0usize, 0usize, 0usize, 0usize);
    for &(x, y) in points {
        if !(x.is_finite() && y.is_finite()) {
            continue;
        }
        n += 1;
        let sx = x <= x_range.0 || x >= x_range.1;
        let sy = y <= y_range.0 || y >= y_range.1;
        nx += usize::from(sx);
        ny += usize::from(sy);
        ne += usize::from(sx || sy);
    }
    let f = |k: usize| {
        if n == 0 {
            f64::NAN
        } else {
            k as f64 / n as f64
        }
    };
    Saturation {
        samples: n,
        x: f(nx),
        y: f(ny),
        either: f(ne),
    }
}

/// One output over a grid of two inputs.
#[derive(Debug, Clone, PartialEq)]
pub struct Surface {
    /// input on the horizontal axis
    pub x_input: usize,
    /// input on the vertical axis
    pub y_input: usize,
    /// the output
    pub output: usize,
    /// grid abscissae (the x input's range, `grid` points)
    pub xs: Vec<f64>,
    /// grid ordinates (the y input's range)
    pub ys: Vec<f64>,
    /// `z[j·xs.len() + i]` = the output at `(xs[i], ys[j])`
    pub z: Vec<f64>,
    /// grid points where no rule fired for the output (its default was used)
    pub fell_back: usize,
    /// every other input and the value it was held at
    pub held: Vec<(usize, f64)>,
}

/// The grid `lo, …, hi` with `n` points.
fn linspace(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| {
            if i + 1 == n {
                hi
            } else {
                lo + (hi - lo) * i as f64 / (n - 1) as f64
            }
        })
        .collect()
}

fn finite_range(
    engine: &Engine,
    what: &str,
    name: &str,
    lo: f64,
    hi: f64,
) -> Result<(), ReportError> {
    if lo.is_finite() && hi.is_finite() && lo < hi {
        Ok(())
    } else {
        Err(ReportError::InvalidData {
            what: format!("fuzzy system {}: {what} {name} range", engine.name),
            value: format!("[{lo}, {hi}]"),
            reason: "a plotted variable needs a finite range with min < max",
        })
    }
}

/// Every output over inputs `x_input` (horizontal) and `y_input` (vertical) on a
/// `grid × grid` lattice, the other inputs held at the middle of their ranges; evaluated with
/// the engine's own operators and defuzzifiers. One surface per output, in output order.
pub fn surfaces_over(
    engine: &Engine,
    x_input: usize,
    y_input: usize,
    grid: usize,
) -> Result<Vec<Surface>, ReportError> {
    let n_in = engine.inputs.len();
    if x_input >= n_in || y_input >= n_in || x_input == y_input || grid < 2 {
        return Err(ReportError::InvalidData {
            what: format!("fuzzy system {}: surface inputs", engine.name),
            value: format!("({x_input}, {y_input}) of {n_in}, grid {grid}"),
            reason: "two different input indices and a grid of at least 2 points",
        });
    }
    let xv = &engine.inputs[x_input];
    let yv = &engine.inputs[y_input];
    finite_range(engine, "input", &xv.name, xv.min, xv.max)?;
    finite_range(engine, "input", &yv.name, yv.min, yv.max)?;
    let mut inputs: Vec<f64> = engine
        .inputs
        .iter()
        .map(|v| 0.5 * (v.min + v.max))
        .collect();
    for (i, v) in engine.inputs.iter().enumerate() {
        if i != x_input && i != y_input {
            finite_range(engine, "input", &v.name, v.min, v.max)?;
        }
    }
    let held: Vec<(usize, f64)> = inputs
        .iter()
        .enumerate()
        .filter(|(i, _)| *i != x_input && *i != y_input)
        .map(|(i, v)| (i, *v))
        .collect();
    let fuzzy = |source| ReportError::Fuzzy {
        system: engine.name.clone(),
        source,
    };
    let mut system = engine.clone().build().map_err(fuzzy)?;
    let xs = linspace(xv.min, xv.max, grid);
    let ys = linspace(yv.min, yv.max, grid);
    let n_out = engine.outputs.len();
    let mut out = vec![0.0; n_out];
    let mut z = vec![Vec::with_capacity(grid * grid); n_out];
    let mut fell_back = vec![0usize; n_out];
    for &y in &ys {
        for &x in &xs {
            inputs[x_input] = x;
            inputs[y_input] = y;
            system.reset();
            let status = system.evaluate(&inputs, &mut out).map_err(fuzzy)?;
            for (j, count) in fell_back.iter_mut().enumerate() {
                *count += usize::from(status.fell_back(j));
            }
            for (zj, v) in z.iter_mut().zip(&out) {
                zj.push(*v);
            }
        }
    }
    Ok(z.into_iter()
        .zip(fell_back)
        .enumerate()
        .map(|(output, (z, fell_back))| Surface {
            x_input,
            y_input,
            output,
            xs: xs.clone(),
            ys: ys.clone(),
            z,
            fell_back,
            held: held.clone(),
        })
        .collect())
}

// ---------------------------------------------------------------------------------------------
// Contours

/// A step of 1, 2, 2.5 or 5 × 10^k close to `span / count`.
pub(crate) fn nice_step(span: f64, count: usize) -> f64 {
    let raw = span / count.max(1) as f64;
    if !(raw.is_finite() && raw > 0.0) {
        return 1.0;
    }
    let mag = 10f64.powf(raw.log10().floor());
    let f = raw / mag;
    let m = if f <= 1.0 {
        1.0
    } else if f <= 2.0 {
        2.0
    } else if f <= 2.5 {
        2.5
    } else if f <= 5.0 {
        5.0
    } else {
        10.0
    };
    m * mag
}

/// Contour levels strictly inside `(lo, hi)` at multiples of a nice step.
pub(crate) fn contour_levels(lo: f64, hi: f64, count: usize) -> Vec<f64> {
    if !(lo.is_finite() && hi.is_finite() && hi > lo) {
        return Vec::new();
    }
    let step = nice_step(hi - lo, count);
    let mut k = (lo / step).floor() as i64 + 1;
    let mut out = Vec::new();
    loop {
        let v = k as f64 * step;
        if v >= hi || out.len() > 200 {
            break;
        }
        if v > lo {
            out.push(v);
        }
        k += 1;
    }
    out
}

/// The contour lines of `z` (row-major over `xs × ys`) at `level`, as polylines (marching
/// squares, linear interpolation on the cell edges, saddles resolved by the cell mean).
pub fn contour_lines(xs: &[f64], ys: &[f64], z: &[f64], level: f64) -> Vec<Vec<(f64, f64)>> {
    let nx = xs.len();
    let ny = ys.len();
    if nx < 2 || ny < 2 || z.len() != nx * ny {
        return Vec::new();
    }
    let v = |i: usize, j: usize| z[j * nx + i];
    // edge ids: horizontal (i,j)-(i+1,j) = 2(j·nx+i), vertical (i,j)-(i,j+1) = 2(j·nx+i)+1
    let h = |i: usize, j: usize| 2 * (j * nx + i);
    let vt = |i: usize, j: usize| 2 * (j * nx + i) + 1;
    let cross = |a: f64, b: f64| a.is_finite() && b.is_finite() && ((a >= level) != (b >= level));
    let point = |edge: usize| -> (f64, f64) {
        let node = edge / 2;
        let (i, j) = (node % nx, node / nx);
        let (a, (i2, j2)) = (
            v(i, j),
            if edge % 2 == 0 {
                (i + 1, j)
            } else {
                (i, j + 1)
            },
        );
        let b = v(i2, j2);
        let f = ((level - a) / (b - a)).clamp(0.0, 1.0);
        (xs[i] + f * (xs[i2] - xs[i]), ys[j] + f * (ys[j2] - ys[j]))
    };
    let mut segments: Vec<(usize, usize)> = Vec::new();
    for j in 0..ny - 1 {
        for i in 0..nx - 1 {
            let (a, b, c, d) = (v(i, j), v(i + 1, j), v(i + 1, j + 1), v(i, j + 1));
            // edges in order bottom, right, top, left
            let edges = [
                (cross(a, b), h(i, j)),
                (cross(b, c), vt(i + 1, j)),
                (cross(d, c), h(i, j + 1)),
                (cross(a, d), vt(i, j)),
            ];
            let hits: Vec<usize> = edges.iter().filter(|e| e.0).map(|e| e.1).collect();
            match hits.len() {
                2 => segments.push((hits[0], hits[1])),
                4 => {
                    let centre = 0.25 * (a + b + c + d);
                    if (centre >= level) == (a >= level) {
                        // a's region joins the centre: cut off b and d
                        segments.push((hits[0], hits[1]));
                        segments.push((hits[2], hits[3]));
                    } else {
                        segments.push((hits[0], hits[3]));
                        segments.push((hits[1], hits[2]));
                    }
                }
                _ => {}
            }
        }
    }
    // chain segments through shared edges
    let mut at: HashMap<usize, Vec<usize>> = HashMap::new();
    for (k, (p, q)) in segments.iter().enumerate() {
        at.entry(*p).or_default().push(k);
        at.entry(*q).or_default().push(k);
    }
    let mut used = vec![false; segments.len()];
    let mut lines = Vec::new();
    for start in 0..segments.len() {
        if used[start] {
            continue;
        }
        used[start] = true;
        let (p, q) = segments[start];
        let mut chain = std::collections::VecDeque::from([p, q]);
        for forward in [true, false] {
            loop {
                let end = if forward {
                    chain.back().copied()
                } else {
                    chain.front().copied()
                };
                let Some(end) = end else { break };
                let next = at
                    .get(&end)
                    .and_then(|ks| ks.iter().copied().find(|k| !used[*k]));
                let Some(k) = next else { break };
                used[k] = true;
                let (a, b) = segments[k];
                let other = if a == end { b } else { a };
                if forward {
                    chain.push_back(other);
                } else {
                    chain.push_front(other);
                }
            }
        }
        lines.push(chain.into_iter().map(point).collect());
    }
    lines
}

// ---------------------------------------------------------------------------------------------
// Figure descriptions

#[derive(Debug, Clone)]
struct Curve {
    name: String,
    points: Vec<(f64, f64)>,
    /// a Takagi–Sugeno constant drawn as a stem at this value
    stem: Option<f64>,
}

#[derive(Debug, Clone)]
enum Spec {
    Variable {
        x_desc: String,
        range: (f64, f64),
        curves: Vec<Curve>,
    },
    Surface {
        surface: Box<Surface>,
        x_desc: String,
        y_desc: String,
        z_desc: String,
        levels: Vec<f64>,
        z_range: (f64, f64),
        /// binned operating points: (x, y, count), and the largest count
        bins: Vec<(f64, f64, usize)>,
        max_bin: usize,
    },
}

#[derive(Debug, Clone)]
struct FigSpec {
    kind: FuzzyFigureKind,
    stem: String,
    title: String,
    caption: String,
    spec: Spec,
}

fn file_safe(name: &str) -> String {
    let s: String = name
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect();
    if s.is_empty() { "fis".to_string() } else { s }
}

fn with_unit(name: &str, unit: &Option<String>) -> String {
    match unit {
        Some(u) => format!("{name} [{u}]"),
        None => name.to_string(),
    }
}

fn term_curve(term: &Term, lo: f64, hi: f64, samples: usize) -> Curve {
    if let TermKind::Constant { value } = term.kind {
        return Curve {
            name: term.name.clone(),
            points: Vec::new(),
            stem: Some(value),
        };
    }
    let mut xs = linspace(lo, hi, samples);
    term.kind.breakpoints(&mut |x| {
        if x > lo && x < hi {
            xs.push(x);
        }
    });
    xs.sort_by(f64::total_cmp);
    xs.dedup();
    let points = xs
        .into_iter()
        .map(|x| (x, term.membership(x, Vars::EMPTY)))
        .filter(|(_, m)| m.is_finite())
        .collect();
    Curve {
        name: term.name.clone(),
        points,
        stem: None,
    }
}

/// At most 4 significant digits, no trailing zeros, no `-0`: `-1`, `0.175`, `18.33`.
pub(crate) fn fmt_num(v: f64) -> String {
    if !v.is_finite() {
        return v.to_string();
    }
    if v == 0.0 {
        return "0".to_string();
    }
    let digits = (3 - v.abs().log10().floor() as i32).clamp(0, 12) as usize;
    let mut t = format!("{v:.digits$}");
    if t.contains('.') {
        t = t.trim_end_matches('0').trim_end_matches('.').to_string();
    }
    if t == "-0" { "0".to_string() } else { t }
}

fn variable_specs(engine: &Engine, opts: &FuzzyPlotOptions) -> Result<Vec<FigSpec>, ReportError> {
    let sys = file_safe(&engine.name);
    let mut out = Vec::new();
    let vars = engine
        .inputs
        .iter()
        .enumerate()
        .map(|(i, v)| {
            (
                FuzzyFigureKind::Input { index: i },
                "input",
                &v.name,
                &v.description,
                v.min,
                v.max,
                &v.terms,
            )
        })
        .chain(engine.outputs.iter().enumerate().map(|(i, v)| {
            (
                FuzzyFigureKind::Output { index: i },
                "output",
                &v.name,
                &v.description,
                v.min,
                v.max,
                &v.terms,
            )
        }));
    for (kind, role, name, description, lo, hi, terms) in vars {
        finite_range(engine, role, name, lo, hi)?;
        let unit = opts.unit_of(name, description);
        let mut curves = Vec::new();
        let mut not_drawn = Vec::new();
        for t in terms {
            match t.kind {
                TermKind::Linear { .. } | TermKind::Function { .. } => {
                    not_drawn.push(t.name.clone())
                }
                _ => curves.push(term_curve(t, lo, hi, opts.mf_samples)),
            }
        }
        let unit_text = unit.as_ref().map_or(String::new(), |u| format!(" {u}"));
        let title = format!(
            "{}: {role} {name}, {} terms over [{}, {}]{unit_text}",
            engine.name,
            terms.len(),
            fmt_num(lo),
            fmt_num(hi)
        );
        let mut caption = format!(
            "The terms of the {role} variable {name} over its range [{}, {}]{unit_text}: {}.",
            fmt_num(lo),
            fmt_num(hi),
            terms
                .iter()
                .map(|t| format!("{} ({})", t.name, t.kind_name()))
                .collect::<Vec<_>>()
                .join(", ")
        );
        if !not_drawn.is_empty() {
            let _ = write!(
                caption,
                " Not drawn (functions of the inputs, not membership functions): {}.",
                not_drawn.join(", ")
            );
        }
        out.push(FigSpec {
            kind,
            stem: format!("{sys}-mf-{}", file_safe(name)),
            title,
            caption,
            spec: Spec::Variable {
                x_desc: with_unit(name, &unit),
                range: (lo, hi),
                curves,
            },
        });
    }
    Ok(out)
}

trait KindName {
    fn kind_name(&self) -> &'static str;
}

impl KindName for Term {
    fn kind_name(&self) -> &'static str {
        self.kind.fuzzylite_name()
    }
}

fn bin_points(s: &Surface, points: &[(f64, f64)]) -> (Vec<(f64, f64, usize)>, usize) {
    let nx = s.xs.len();
    let ny = s.ys.len();
    let (x0, x1) = (s.xs[0], s.xs[nx - 1]);
    let (y0, y1) = (s.ys[0], s.ys[ny - 1]);
    let mut counts = vec![0usize; nx * ny];
    for &(x, y) in points {
        if !(x.is_finite() && y.is_finite()) {
            continue;
        }
        let fi = ((x - x0) / (x1 - x0) * (nx - 1) as f64).round();
        let fj = ((y - y0) / (y1 - y0) * (ny - 1) as f64).round();
        let i = fi.clamp(0.0, (nx - 1) as f64) as usize;
        let j = fj.clamp(0.0, (ny - 1) as f64) as usize;
        counts[j * nx + i] += 1;
    }
    let max = counts.iter().copied().max().unwrap_or(0);
    let bins = counts
        .iter()
        .enumerate()
        .filter(|(_, c)| **c > 0)
        .map(|(k, c)| (s.xs[k % nx], s.ys[k / nx], *c))
        .collect();
    (bins, max)
}

fn pct(f: f64) -> String {
    if f.is_nan() {
        "n/a".to_string()
    } else {
        format!("{:.1} %", 100.0 * f)
    }
}

fn surface_specs(
    engine: &Engine,
    overlay: Option<&OperatingPoints>,
    opts: &FuzzyPlotOptions,
) -> Result<Vec<FigSpec>, ReportError> {
    let sys = file_safe(&engine.name);
    let n = engine.inputs.len();
    if let Some(o) = overlay {
        for name in [&o.x_input, &o.y_input] {
            if engine.input_index(name).is_none() {
                return Err(ReportError::InvalidData {
                    what: format!("operating points of fuzzy system {}: input", engine.name),
                    value: name.clone(),
                    reason: "is not an input variable of the system",
                });
            }
        }
    }
    let defuzz_of = |j: usize| engine.outputs[j].defuzzifier.fuzzylite_name();
    let mut out = Vec::new();
    for a in 0..n {
        for b in a + 1..n {
            // the overlay's axis order, if it names this pair
            let (x, y, points) = match overlay {
                Some(o) => {
                    let (ox, oy) = (
                        engine.input_index(&o.x_input),
                        engine.input_index(&o.y_input),
                    );
                    if (ox, oy) == (Some(a), Some(b)) {
                        (a, b, Some(o))
                    } else if (ox, oy) == (Some(b), Some(a)) {
                        (b, a, Some(o))
                    } else {
                        (a, b, None)
                    }
                }
                None => (a, b, None),
            };
            let xv = &engine.inputs[x];
            let yv = &engine.inputs[y];
            for s in surfaces_over(engine, x, y, opts.grid)? {
                let ov = &engine.outputs[s.output];
                let finite = s.z.iter().copied().filter(|v| v.is_finite());
                let (lo, hi) = finite.fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), v| {
                    (l.min(v), h.max(v))
                });
                let z_range = if lo.is_finite() && hi > lo {
                    (lo, hi)
                } else if lo.is_finite() {
                    (lo - 0.5, hi + 0.5)
                } else {
                    (ov.min, ov.max)
                };
                let levels = contour_levels(z_range.0, z_range.1, opts.levels);
                let held_text = if s.held.is_empty() {
                    String::new()
                } else {
                    format!(
                        ", {} held at mid-range",
                        s.held
                            .iter()
                            .map(|(i, v)| format!("{} = {}", engine.inputs[*i].name, fmt_num(*v)))
                            .collect::<Vec<_>>()
                            .join(", ")
                    )
                };
                let title = format!(
                    "{}: {} over {} and {}{held_text}",
                    engine.name, ov.name, xv.name, yv.name
                );
                let x_unit = opts.unit_of(&xv.name, &xv.description);
                let y_unit = opts.unit_of(&yv.name, &yv.description);
                let z_unit = opts.unit_of(&ov.name, &ov.description);
                let mut caption = format!(
                    "The control surface of {} over {} ∈ [{}, {}] and {} ∈ [{}, {}]{held_text}: \
                     the system evaluated with its own operators and its {} defuzzifier on a \
                     {g}×{g} grid; {} from {} to {} on the grid, contours every {}.",
                    ov.name,
                    xv.name,
                    fmt_num(xv.min),
                    fmt_num(xv.max),
                    yv.name,
                    fmt_num(yv.min),
                    fmt_num(yv.max),
                    defuzz_of(s.output),
                    ov.name,
                    fmt_num(z_range.0),
                    fmt_num(z_range.1),
                    levels
                        .windows(2)
                        .next()
                        .map_or("n/a".to_string(), |w| fmt_num(w[1] - w[0])),
                    g = opts.grid,
                );
                if s.fell_back > 0 {
                    let _ = write!(
                        caption,
                        " At {} of {} grid points no rule fired and the output took its default ({}).",
                        s.fell_back,
                        s.z.len(),
                        fmt_num(ov.default_value)
                    );
                }
                let (bins, max_bin) = match points {
                    Some(o) => {
                        // the points in this surface's (x, y) order
                        let pts: Vec<(f64, f64)> = if engine.input_index(&o.x_input) == Some(x) {
                            o.points.clone()
                        } else {
                            o.points.iter().map(|(p, q)| (*q, *p)).collect()
                        };
                        let sat = saturation(&pts, (xv.min, xv.max), (yv.min, yv.max));
                        let _ = write!(
                            caption,
                            " White discs: the operating points of {} ({} samples, disc area ∝ \
                             samples per grid cell, points beyond a range drawn on its edge). At \
                             or beyond the ends of the input ranges, where the outer terms \
                             saturate: {} {} of the samples, {} {}, either {}.",
                            o.label,
                            sat.samples,
                            xv.name,
                            pct(sat.x),
                            yv.name,
                            pct(sat.y),
                            pct(sat.either)
                        );
                        bin_points(&s, &pts)
                    }
                    None => (Vec::new(), 0),
                };
                out.push(FigSpec {
                    kind: FuzzyFigureKind::Surface {
                        x,
                        y,
                        output: s.output,
                    },
                    stem: format!(
                        "{sys}-surface-{}-{}-{}",
                        file_safe(&ov.name),
                        file_safe(&xv.name),
                        file_safe(&yv.name)
                    ),
                    title,
                    caption,
                    spec: Spec::Surface {
                        surface: Box::new(s),
                        x_desc: with_unit(&xv.name, &x_unit),
                        y_desc: with_unit(&yv.name, &y_unit),
                        z_desc: with_unit(&ov.name, &z_unit),
                        levels,
                        z_range,
                        bins,
                        max_bin,
                    },
                });
            }
        }
    }
    Ok(out)
}

fn specs(
    engine: &Engine,
    overlay: Option<&OperatingPoints>,
    opts: &FuzzyPlotOptions,
) -> Result<Vec<FigSpec>, ReportError> {
    opts.validate()?;
    ensure_font()?;
    let mut out = variable_specs(engine, opts)?;
    out.extend(surface_specs(engine, overlay, opts)?);
    Ok(out)
}

// ---------------------------------------------------------------------------------------------
// Drawing

type Drawn = Result<(), String>;

const COLORBAR_WIDTH: u32 = 110;

fn term_color(k: usize) -> RGBColor {
    const C: [RGBColor; 7] = [
        palette::BLUE,
        palette::ORANGE,
        palette::GREEN,
        palette::VERMILLION,
        palette::PURPLE,
        palette::SKY_BLUE,
        RGBColor(0, 0, 0),
    ];
    C[k % C.len()]
}

fn draw<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, f: &FigSpec) -> Drawn {
    let s = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    root.fill(&WHITE).map_err(s)?;
    let body = root.titled(&f.title, text_style(15)).map_err(s)?;
    match &f.spec {
        Spec::Variable {
            x_desc,
            range,
            curves,
        } => {
            let mut chart = ChartBuilder::on(&body)
                .margin(12)
                .x_label_area_size(44)
                .y_label_area_size(56)
                .build_cartesian_2d(range.0..range.1, -0.02..1.12)
                .map_err(s)?;
            chart
                .configure_mesh()
                .label_style(text_style(13))
                .axis_desc_style(text_style(14))
                .max_light_lines(1)
                .light_line_style(RGBColor(242, 242, 242))
                .bold_line_style(RGBColor(215, 215, 215))
                .x_desc(x_desc.as_str())
                .y_desc("membership μ")
                .draw()
                .map_err(s)?;
            for (k, c) in curves.iter().enumerate() {
                let color = term_color(k);
                let style = color.stroke_width(2);
                let label_at = if let Some(v) = c.stem {
                    let v = v.clamp(range.0, range.1);
                    chart
                        .draw_series(LineSeries::new([(v, 0.0), (v, 1.0)], style))
                        .map_err(s)?;
                    Some((v, 1.0))
                } else {
                    if c.points.len() >= 2 {
                        if k % 2 == 1 {
                            chart
                                .draw_series(DashedLineSeries::new(
                                    c.points.iter().copied(),
                                    10,
                                    4,
                                    style,
                                ))
                                .map_err(s)?;
                        } else {
                            chart
                                .draw_series(LineSeries::new(c.points.iter().copied(), style))
                                .map_err(s)?;
                        }
                    }
                    // the middle of the plateau of the largest membership
                    let max = c
                        .points
                        .iter()
                        .map(|p| p.1)
                        .fold(f64::NEG_INFINITY, f64::max);
                    let top: Vec<f64> = c
                        .points
                        .iter()
                        .filter(|p| p.1 >= max - 1e-9)
                        .map(|p| p.0)
                        .collect();
                    (!top.is_empty()).then(|| (0.5 * (top[0] + top[top.len() - 1]), max))
                };
                if let Some((x, y)) = label_at {
                    let w = 9 * c.name.chars().count() as i32;
                    // keep the label inside the plot at the range's ends
                    let (px0, px1) = (
                        chart.backend_coord(&(range.0, 0.0)).0,
                        chart.backend_coord(&(range.1, 0.0)).0,
                    );
                    let px = chart.backend_coord(&(x, 0.0)).0;
                    let dx = (-w / 2).clamp(px0 - px + 2, px1 - px - w - 2);
                    chart
                        .draw_series(std::iter::once(
                            EmptyElement::at((x, y.min(1.0)))
                                + Text::new(
                                    c.name.clone(),
                                    (dx, -20),
                                    text_style(14).color(&color),
                                ),
                        ))
                        .map_err(s)?;
                }
            }
        }
        Spec::Surface {
            surface,
            x_desc,
            y_desc,
            z_desc,
            levels,
            z_range,
            bins,
            max_bin,
        } => {
            let (w, _) = body.dim_in_pixel();
            let (plot, bar) = body.split_horizontally(w.saturating_sub(COLORBAR_WIDTH));
            let xs = &surface.xs;
            let ys = &surface.ys;
            let nx = xs.len();
            let (x0, x1) = (xs[0], xs[nx - 1]);
            let (y0, y1) = (ys[0], ys[ys.len() - 1]);
            let mut chart = ChartBuilder::on(&plot)
                .margin(12)
                .x_label_area_size(44)
                .y_label_area_size(60)
                .build_cartesian_2d(x0..x1, y0..y1)
                .map_err(s)?;
            // bands between levels, one colour per band, merged along rows
            let band = |v: f64| -> Option<usize> {
                v.is_finite()
                    .then(|| levels.iter().filter(|l| v >= **l).count())
            };
            let edges: Vec<f64> = std::iter::once(z_range.0)
                .chain(levels.iter().copied())
                .chain(std::iter::once(z_range.1))
                .collect();
            let band_color = |b: Option<usize>| match b {
                Some(b) => {
                    let mid = 0.5 * (edges[b] + edges[b + 1]);
                    palette::sequential((mid - z_range.0) / (z_range.1 - z_range.0))
                }
                None => palette::sequential(f64::NAN),
            };
            let half = |v: &[f64], i: usize| -> (f64, f64) {
                let lo = if i == 0 {
                    v[0]
                } else {
                    0.5 * (v[i - 1] + v[i])
                };
                let hi = if i + 1 == v.len() {
                    v[i]
                } else {
                    0.5 * (v[i] + v[i + 1])
                };
                (lo, hi)
            };
            let mut rects = Vec::new();
            for j in 0..ys.len() {
                let (ylo, yhi) = half(ys, j);
                let mut i = 0;
                while i < nx {
                    let b = band(surface.z[j * nx + i]);
                    let mut k = i + 1;
                    while k < nx && band(surface.z[j * nx + k]) == b {
                        k += 1;
                    }
                    let (xlo, _) = half(xs, i);
                    let (_, xhi) = half(xs, k - 1);
                    rects.push(Rectangle::new(
                        [(xlo, ylo), (xhi, yhi)],
                        band_color(b).filled(),
                    ));
                    i = k;
                }
            }
            chart.draw_series(rects).map_err(s)?;
            chart
                .configure_mesh()
                .disable_mesh()
                .label_style(text_style(13))
                .axis_desc_style(text_style(14))
                .x_desc(x_desc.as_str())
                .y_desc(y_desc.as_str())
                .draw()
                .map_err(s)?;
            for level in levels {
                for line in contour_lines(xs, ys, &surface.z, *level) {
                    if line.len() < 2 {
                        continue;
                    }
                    chart
                        .draw_series(LineSeries::new(
                            line.iter().copied(),
                            RGBColor(20, 20, 20).stroke_width(1),
                        ))
                        .map_err(s)?;
                    if line.len() >= 12 {
                        let p = line[line.len() / 2];
                        let text = fmt_num(*level);
                        let w = 7 * text.chars().count() as i32;
                        chart
                            .draw_series(std::iter::once(
                                EmptyElement::at(p)
                                    + Rectangle::new(
                                        [(-w / 2 - 2, -8), (w / 2 + 2, 7)],
                                        WHITE.mix(0.75).filled(),
                                    )
                                    + Text::new(text, (-w / 2, -7), text_style(11)),
                            ))
                            .map_err(s)?;
                    }
                }
            }
            if *max_bin > 0 {
                let (pw, _) = chart.plotting_area().dim_in_pixel();
                let cell = (f64::from(pw) / nx as f64).max(2.0);
                let r_max = (0.5 * cell).clamp(2.0, 6.0);
                chart
                    .draw_series(bins.iter().map(|(x, y, c)| {
                        let r = (r_max * (*c as f64 / *max_bin as f64).sqrt()).max(1.5);
                        Circle::new((*x, *y), r.round() as i32, WHITE.mix(0.9).filled())
                    }))
                    .map_err(s)?;
                chart
                    .draw_series(bins.iter().map(|(x, y, c)| {
                        let r = (r_max * (*c as f64 / *max_bin as f64).sqrt()).max(1.5);
                        Circle::new((*x, *y), r.round() as i32, REFERENCE_COLOR.stroke_width(1))
                    }))
                    .map_err(s)?;
            }
            // colour bar
            let mut cb = ChartBuilder::on(&bar)
                .margin_top(12)
                .margin_bottom(56)
                .margin_right(8)
                .y_label_area_size(58)
                .build_cartesian_2d(0.0..1.0, z_range.0..z_range.1)
                .map_err(s)?;
            cb.draw_series((0..edges.len() - 1).map(|b| {
                Rectangle::new(
                    [(0.0, edges[b]), (1.0, edges[b + 1])],
                    band_color(Some(b)).filled(),
                )
            }))
            .map_err(s)?;
            cb.configure_mesh()
                .disable_mesh()
                .disable_x_axis()
                .label_style(text_style(12))
                .axis_desc_style(text_style(13))
                .y_desc(z_desc.as_str())
                .draw()
                .map_err(s)?;
        }
    }
    root.present().map_err(s)?;
    Ok(())
}

fn render_svg(f: &FigSpec, opts: &FuzzyPlotOptions) -> Result<String, ReportError> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (opts.width, opts.height)).into_drawing_area();
        draw(&root, f).map_err(|message| ReportError::Plot {
            figure: f.stem.clone(),
            message,
        })?;
    }
    Ok(svg)
}

fn render_png(f: &FigSpec, opts: &FuzzyPlotOptions, path: &Path) -> Result<(), ReportError> {
    crate::figures::write_png(path, (opts.width, opts.height), &f.stem, |root| {
        draw(root, f)
    })
}

fn figure_of(f: FigSpec, svg: String) -> FuzzyFigure {
    FuzzyFigure {
        kind: f.kind,
        stem: f.stem,
        title: f.title,
        caption: f.caption,
        svg,
    }
}

/// Draws every picture of `engine` as SVG: one figure per variable (inputs, then outputs),
/// then for every pair of inputs every output's surface; `overlay`'s points are marked on the
/// surfaces over its two inputs.
///
/// # Example
/// ```
/// use fractrack_fuzzy::*;
/// let tri = |n: &str, a, b, c| Term::new(n, TermKind::Triangle { a, b, c });
/// let mut e = Engine::new("demo");
/// for name in ["a", "b"] {
///     e.inputs.push(InputVariable::new(name, 0.0, 1.0)
///         .with_term(tri("lo", -1.0, 0.0, 1.0)).with_term(tri("hi", 0.0, 1.0, 2.0)));
/// }
/// e.outputs.push(OutputVariable::new("z", 0.0, 1.0)
///     .with_term(tri("lo", -1.0, 0.0, 1.0)).with_term(tri("hi", 0.0, 1.0, 2.0)));
/// e.rule_blocks.push(RuleBlock::mamdani(""));
/// e.add_rule(0, "if a is lo and b is lo then z is lo").unwrap();
/// e.add_rule(0, "if a is hi or b is hi then z is hi").unwrap();
/// let opts = fractrack_report::FuzzyPlotOptions { grid: 21, png: false, ..Default::default() };
/// let figs = fractrack_report::fuzzy_figures(&e, None, &opts).unwrap();
/// assert_eq!(figs.len(), 3 + 1); // a, b, z, and z over (a, b)
/// assert!(figs[3].svg.contains("<rect"));
/// ```
pub fn fuzzy_figures(
    engine: &Engine,
    overlay: Option<&OperatingPoints>,
    opts: &FuzzyPlotOptions,
) -> Result<Vec<FuzzyFigure>, ReportError> {
    let mut out = Vec::new();
    for f in specs(engine, overlay, opts)? {
        let svg = render_svg(&f, opts)?;
        out.push(figure_of(f, svg));
    }
    Ok(out)
}

/// Draws every picture as [`fuzzy_figures`] does and writes `<dir>/<stem>.svg` and (if
/// [`FuzzyPlotOptions::png`]) `<dir>/<stem>.png`, each atomically; creates `dir`.
pub fn write_fuzzy_figures(
    engine: &Engine,
    overlay: Option<&OperatingPoints>,
    dir: &Path,
    opts: &FuzzyPlotOptions,
) -> Result<(Vec<FuzzyFigure>, Vec<FuzzyFigureFiles>), ReportError> {
    let all = specs(engine, overlay, opts)?;
    std::fs::create_dir_all(dir).map_err(|e| ReportError::io(dir, e))?;
    // drawn in parallel, returned (and the first error reported) in order
    let drawn: Vec<Result<(FuzzyFigure, FuzzyFigureFiles), ReportError>> = all
        .into_par_iter()
        .map(|f| {
            let svg = render_svg(&f, opts)?;
            let svg_path = dir.join(format!("{}.svg", f.stem));
            fractrack_results::writer::write_file(&svg_path, svg.as_bytes())?;
            let png = if opts.png {
                let p = dir.join(format!("{}.png", f.stem));
                render_png(&f, opts, &p)?;
                Some(p)
            } else {
                None
            };
            let files = FuzzyFigureFiles {
                stem: f.stem.clone(),
                svg: svg_path,
                png,
            };
            Ok((figure_of(f, svg), files))
        })
        .collect();
    let mut figures = Vec::with_capacity(drawn.len());
    let mut files = Vec::with_capacity(drawn.len());
    for d in drawn {
        let (figure, file) = d?;
        figures.push(figure);
        files.push(file);
    }
    Ok((figures, files))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_are_short() {
        assert_eq!(fmt_num(-1.0), "-1");
        assert_eq!(fmt_num(0.175), "0.175");
        assert_eq!(fmt_num(55.0 / 3.0), "18.33");
        assert_eq!(fmt_num(-1e-9), "-0.000000001");
        assert_eq!(fmt_num(2000.0), "2000");
    }

    #[test]
    fn nice_levels() {
        assert_eq!(nice_step(10.0, 10), 1.0);
        assert_eq!(nice_step(16.67, 10), 2.0);
        assert_eq!(
            contour_levels(1.667, 18.333, 10),
            vec![2.0, 4.0, 6.0, 8.0, 10.0, 12.0, 14.0, 16.0, 18.0]
        );
        assert!(contour_levels(1.0, 1.0, 10).is_empty());
    }

    #[test]
    fn contour_of_a_plane_is_one_straight_line() {
        let xs = linspace(0.0, 1.0, 11);
        let ys = linspace(0.0, 1.0, 11);
        let z: Vec<f64> = ys
            .iter()
            .flat_map(|y| xs.iter().map(move |x| x + y))
            .collect();
        let lines = contour_lines(&xs, &ys, &z, 0.95);
        assert_eq!(lines.len(), 1, "{lines:?}");
        for (x, y) in &lines[0] {
            assert!((x + y - 0.95).abs() < 1e-12);
        }
        // from one edge of the square to the other
        let (a, b) = (lines[0][0], *lines[0].last().unwrap());
        assert!(
            a.0.min(a.1).abs() < 1e-12 && b.0.min(b.1).abs() < 1e-12,
            "{a:?} {b:?}"
        );
    }

    #[test]
    fn contour_of_a_cone_is_closed() {
        let xs = linspace(-1.0, 1.0, 41);
        let ys = xs.clone();
        let z: Vec<f64> = ys
            .iter()
            .flat_map(|y| xs.iter().map(move |x| (x * x + y * y).sqrt()))
            .collect();
        let lines = contour_lines(&xs, &ys, &z, 0.5);
        assert_eq!(lines.len(), 1);
        let l = &lines[0];
        assert_eq!(l.first(), l.last(), "a closed ring");
        for (x, y) in l {
            assert!(((x * x + y * y).sqrt() - 0.5).abs() < 0.01);
        }
    }

    #[test]
    fn units_from_options_or_description() {
        let o = FuzzyPlotOptions {
            units: vec![("k_p".into(), "N·m/(m/s)".into())],
            ..Default::default()
        };
        assert_eq!(o.unit_of("k_p", "gain").as_deref(), Some("N·m/(m/s)"));
        assert_eq!(
            o.unit_of("e_v", "velocity error e_v = v_ref - v, m/s")
                .as_deref(),
            Some("m/s")
        );
        assert_eq!(o.unit_of("k_i", "integral gain K_I"), None);
        assert_eq!(o.unit_of("x", "a, b c"), None);
    }
}
