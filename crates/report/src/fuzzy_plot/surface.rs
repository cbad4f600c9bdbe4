//! A control surface: one output of a system evaluated on a grid over two of its inputs.

use fractrack_fuzzy::{Engine, FuzzySystem};

use super::layout::{finite_range, linspace};
use crate::ReportError;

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
