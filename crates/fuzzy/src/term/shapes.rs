//! The shapes' formulas, one function each, as the table of the [module docs](crate::term)
//! gives them (without the height).

/// The sigmoid `1/(1 + exp(−slope·(x − inflection)))`.
#[inline]
pub(super) fn sigmoid(x: f64, slope: f64, inflection: f64) -> f64 {
    1.0 / (1.0 + libm::exp(-slope * (x - inflection)))
}

/// S-shape: the quadratic spline from 0 at `start` to 1 at `end`.
#[inline]
pub(super) fn sshape(x: f64, start: f64, end: f64) -> f64 {
    if x <= start {
        0.0
    } else if x <= 0.5 * (start + end) {
        let t = (x - start) / (end - start);
        2.0 * t * t
    } else if x < end {
        let t = (x - end) / (end - start);
        1.0 - 2.0 * t * t
    } else {
        1.0
    }
}

/// Z-shape: 1 − S-shape.
#[inline]
pub(super) fn zshape(x: f64, start: f64, end: f64) -> f64 {
    if x <= start {
        1.0
    } else if x <= 0.5 * (start + end) {
        let t = (x - start) / (end - start);
        1.0 - 2.0 * t * t
    } else if x < end {
        let t = (x - end) / (end - start);
        2.0 * t * t
    } else {
        0.0
    }
}

/// Triangle: 0 outside `[a, c]`, 1 at `b`, linear between; a shoulder when `a = −∞` or `c = +∞`.
#[inline]
pub(super) fn triangle(x: f64, a: f64, b: f64, c: f64) -> f64 {
    if x < a || x > c {
        0.0
    } else if x == b {
        1.0
    } else if x < b {
        if a == f64::NEG_INFINITY {
            1.0
        } else {
            (x - a) / (b - a)
        }
    } else if c == f64::INFINITY {
        1.0
    } else {
        (c - x) / (c - b)
    }
}

/// Trapezoid: 0 outside `[a, d]`, 1 on `[b, c]`, linear between; shoulders at infinite ends.
#[inline]
pub(super) fn trapezoid(x: f64, a: f64, b: f64, c: f64, d: f64) -> f64 {
    if x < a || x > d {
        0.0
    } else if x < b {
        if a == f64::NEG_INFINITY {
            1.0
        } else {
            (x - a) / (b - a)
        }
    } else if x <= c {
        1.0
    } else if x < d {
        if d == f64::INFINITY {
            1.0
        } else {
            (d - x) / (d - c)
        }
    } else if d == f64::INFINITY {
        1.0
    } else {
        0.0
    }
}

/// Rectangle: 1 on `[start, end]`, else 0.
#[inline]
pub(super) fn rectangle(x: f64, start: f64, end: f64) -> f64 {
    if start <= x && x <= end { 1.0 } else { 0.0 }
}

/// Gaussian: `exp(−(x − mean)²/(2σ²))`.
#[inline]
pub(super) fn gaussian(x: f64, mean: f64, sd: f64) -> f64 {
    let t = x - mean;
    libm::exp(-(t * t) / (2.0 * sd * sd))
}

/// Gaussian product: the left Gaussian below `mean_a` times the right one above `mean_b`, 1 between.
#[inline]
pub(super) fn gaussian_product(x: f64, mean_a: f64, sd_a: f64, mean_b: f64, sd_b: f64) -> f64 {
    let a = if x < mean_a {
        let t = x - mean_a;
        libm::exp(-(t * t) / (2.0 * sd_a * sd_a))
    } else {
        1.0
    };
    let b = if x > mean_b {
        let t = x - mean_b;
        libm::exp(-(t * t) / (2.0 * sd_b * sd_b))
    } else {
        1.0
    };
    a * b
}

/// Ramp: 0 before `start`, 1 after `end`, linear between (decreasing when `end < start`).
#[inline]
pub(super) fn ramp(x: f64, start: f64, end: f64) -> f64 {
    if start == end {
        0.0
    } else if start < end {
        if x <= start {
            0.0
        } else if x >= end {
            1.0
        } else {
            (x - start) / (end - start)
        }
    } else if x >= start {
        0.0
    } else if x <= end {
        1.0
    } else {
        (start - x) / (start - end)
    }
}

/// Pi shape: S-shape up to `top_left`, 1 to `top_right`, Z-shape after.
#[inline]
pub(super) fn pi_shape(
    x: f64,
    bottom_left: f64,
    top_left: f64,
    top_right: f64,
    bottom_right: f64,
) -> f64 {
    if x <= top_left {
        sshape(x, bottom_left, top_left)
    } else if x <= top_right {
        1.0
    } else {
        zshape(x, top_right, bottom_right)
    }
}

/// Cosine: `(1 + cos(2π(x − center)/width))/2` on `[center − width/2, center + width/2]`, else 0.
#[inline]
pub(super) fn cosine(x: f64, center: f64, width: f64) -> f64 {
    if x < center - 0.5 * width || x > center + 0.5 * width {
        0.0
    } else {
        0.5 * (1.0 + libm::cos(2.0 / width * core::f64::consts::PI * (x - center)))
    }
}

/// Concave: `(end − i)/(2·end − i − x)` below `end` when `i ≤ end`, mirrored when `i > end`.
#[inline]
pub(super) fn concave(x: f64, inflection: f64, end: f64) -> f64 {
    if inflection <= end {
        if x < end {
            (end - inflection) / (2.0 * end - inflection - x)
        } else {
            1.0
        }
    } else if x > end {
        (inflection - end) / (inflection - 2.0 * end + x)
    } else {
        1.0
    }
}

/// Binary: 1 on the side of `start` towards `direction`, else 0.
#[inline]
pub(super) fn binary(x: f64, start: f64, direction: f64) -> f64 {
    if (direction > start && x >= start) || (direction < start && x <= start) {
        1.0
    } else {
        0.0
    }
}

/// Discrete: linear interpolation of the points, the end values held outside.
pub(super) fn discrete(points: &[(f64, f64)], x: f64) -> f64 {
    let (Some(first), Some(last)) = (points.first(), points.last()) else {
        return f64::NAN;
    };
    if x <= first.0 {
        return first.1;
    }
    if x >= last.0 {
        return last.1;
    }
    // first index with points[k].0 >= x; 1 ≤ k < len here
    let k = points.partition_point(|p| p.0 < x);
    match (points.get(k.wrapping_sub(1)), points.get(k)) {
        (Some(&(x0, y0)), Some(&(x1, y1))) => {
            if x1 == x0 {
                y1
            } else {
                y0 + (y1 - y0) * (x - x0) / (x1 - x0)
            }
        }
        _ => f64::NAN,
    }
}

/// Linear: `Σ cᵢ·inputᵢ`, plus the constant `k` after one coefficient per input.
pub(super) fn linear(coefficients: &[f64], inputs: &[f64]) -> f64 {
    let mut s = 0.0;
    for (c, v) in coefficients.iter().zip(inputs) {
        s += c * v;
    }
    if coefficients.len() > inputs.len() {
        if let Some(k) = coefficients.last() {
            s += k;
        }
    }
    s
}
