//! Percentiles by linear interpolation between closest ranks — numpy's default method
//! (`numpy.percentile(x, 100·q)`, `method="linear"`, Hyndman & Fan's type 7).
//!
//! For sorted values `x₀ ≤ … ≤ x_{n−1}` the position is `h = (n − 1)·q`, `j = ⌊h⌋`,
//! `γ = h − j`, and the percentile `x_j + γ (x_{j+1} − x_j)`. The interpolation is written
//! exactly as numpy writes it (`_lerp`): `a + (b − a)·γ` for `γ < ½` and `b − (b − a)(1 − γ)`
//! for `γ ≥ ½`, and a position at or past the last value gives the last value, so the result
//! equals numpy's bit for bit.

/// The `q` quantile (`0 ≤ q ≤ 1`) of `sorted` (ascending, finite); `None` if it is empty.
pub fn linear(sorted: &[f64], q: f64) -> Option<f64> {
    let n = sorted.len();
    if n == 0 {
        return None;
    }
    let h = (n - 1) as f64 * q;
    if h >= (n - 1) as f64 {
        return Some(sorted[n - 1]);
    }
    if h.is_nan() || h < 0.0 {
        return Some(sorted[0]);
    }
    let j = h.floor();
    let gamma = h - j;
    let j = j as usize; // 0 ≤ j < n − 1
    let (a, b) = (sorted[j], sorted[j + 1]);
    let diff = b - a;
    Some(if gamma >= 0.5 {
        b - diff * (1.0 - gamma)
    } else {
        a + diff * gamma
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numpy_examples() {
        // numpy.percentile([1, 2, 3, 4], [5, 50, 95]) = [1.15, 2.5, 3.85]
        let x = [1.0, 2.0, 3.0, 4.0];
        assert_eq!(linear(&x, 0.5), Some(2.5));
        assert!((linear(&x, 0.05).unwrap() - 1.15).abs() < 1e-15);
        assert!((linear(&x, 0.95).unwrap() - 3.85).abs() < 1e-15);
        assert_eq!(linear(&x, 1.0), Some(4.0));
        assert_eq!(linear(&x, 0.0), Some(1.0));
        assert_eq!(linear(&[7.0], 0.95), Some(7.0));
        assert_eq!(linear(&[], 0.5), None);
    }
}
