//! Sampled defuzzification, as other tools do it: fuzzylite's midpoint rule
//! (`x_i = min + (i + ½)·dx`, `dx = (max − min)/R`) and MATLAB's `R` points with both ends,
//! for the centroid, the bisector and the maxima (smallest, mean, largest of maximum).

use crate::model::defuzzifier::Integration;
use crate::norm::{fl_eq, fl_gt, fl_lt};

/// Calls `g` at the sample points of the rule.
pub(crate) fn sample(
    integration: Integration,
    n: usize,
    min: f64,
    max: f64,
    mut g: impl FnMut(f64),
) {
    match integration {
        Integration::Endpoints => {
            let n = n.max(2);
            let dx = (max - min) / (n - 1) as f64;
            for i in 0..n {
                let x = if i == n - 1 { max } else { min + i as f64 * dx };
                g(x);
            }
        }
        _ => {
            let n = n.max(1);
            let dx = (max - min) / n as f64;
            for i in 0..n {
                g(min + (i as f64 + 0.5) * dx);
            }
        }
    }
}

pub(crate) fn bisector(
    integration: Integration,
    n: usize,
    min: f64,
    max: f64,
    f: &dyn Fn(f64) -> f64,
) -> f64 {
    match integration {
        Integration::Endpoints => {
            // MATLAB: first sample at which the running sum reaches half the total
            let mut total = 0.0;
            sample(integration, n, min, max, |x| total += f(x));
            let (mut run, mut out, mut done) = (0.0, f64::NAN, false);
            sample(integration, n, min, max, |x| {
                if !done {
                    run += f(x);
                    if run >= 0.5 * total {
                        out = x;
                        done = true;
                    }
                }
            });
            out
        }
        _ => {
            // fuzzylite: grow the smaller of the left and right areas, one sample at a time
            let n = n.max(1);
            let dx = (max - min) / n as f64;
            let (mut left, mut right) = (0usize, 0usize);
            let (mut la, mut ra) = (0.0, 0.0);
            let (mut xl, mut xr) = (min, max);
            for _ in 0..n {
                if !fl_gt(la, ra) {
                    xl = min + (left as f64 + 0.5) * dx;
                    la += f(xl);
                    left += 1;
                } else {
                    xr = max - (right as f64 + 0.5) * dx;
                    ra += f(xr);
                    right += 1;
                }
            }
            (la * xr + ra * xl) / (la + ra)
        }
    }
}

#[derive(Clone, Copy, PartialEq, Eq)]
pub(crate) enum Which {
    Smallest,
    Mean,
    Largest,
}

pub(crate) fn maximum(
    integration: Integration,
    n: usize,
    min: f64,
    max: f64,
    f: &dyn Fn(f64) -> f64,
    which: Which,
) -> f64 {
    if integration == Integration::Endpoints {
        // MATLAB: all samples equal to the maximum; som/lom pick the smallest/largest |x|
        let mut ymax = f64::NEG_INFINITY;
        sample(integration, n, min, max, |x| ymax = ymax.max(f(x)));
        let (mut sum, mut count) = (0.0, 0usize);
        let (mut small, mut large) = (f64::NAN, f64::NAN);
        sample(integration, n, min, max, |x| {
            if f(x) == ymax {
                sum += x;
                count += 1;
                if small.is_nan() || x.abs() < small.abs() {
                    small = x;
                }
                if large.is_nan() || x.abs() > large.abs() {
                    large = x;
                }
            }
        });
        return match which {
            Which::Smallest => small,
            Which::Largest => large,
            Which::Mean => sum / count as f64,
        };
    }
    let n = n.max(1);
    let dx = (max - min) / n as f64;
    let mut ymax = -1.0;
    let (mut xs, mut xl) = (min, max);
    let mut plateau = false;
    for i in 0..n {
        let x = min + (i as f64 + 0.5) * dx;
        let y = f(x);
        match which {
            Which::Smallest => {
                if fl_gt(y, ymax) {
                    ymax = y;
                    xs = x;
                }
            }
            Which::Largest => {
                if !fl_lt(y, ymax) {
                    ymax = y;
                    xl = x;
                }
            }
            Which::Mean => {
                if fl_gt(y, ymax) {
                    ymax = y;
                    xs = x;
                    xl = x;
                    plateau = true;
                } else if plateau && fl_eq(y, ymax) {
                    xl = x;
                } else if fl_lt(y, ymax) {
                    plateau = false;
                }
            }
        }
    }
    match which {
        Which::Smallest => xs,
        Which::Largest => xl,
        Which::Mean => 0.5 * (xl + xs),
    }
}
