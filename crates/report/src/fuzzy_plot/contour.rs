//! Contour levels at a "nice" step, and the contour lines of a surface (marching squares).

use std::collections::HashMap;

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
pub(super) fn contour_levels(lo: f64, hi: f64, count: usize) -> Vec<f64> {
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
            if edge.is_multiple_of(2) {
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

/// A label's box in pixels, `x0..x1` × `y0..y1`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) struct LabelBox {
    pub x0: i32,
    pub y0: i32,
    pub x1: i32,
    pub y1: i32,
}

impl LabelBox {
    /// The box of a `w` × `h` label around `(x, y)`.
    pub fn around((x, y): (i32, i32), (w, h): (i32, i32)) -> Self {
        Self {
            x0: x - w / 2,
            y0: y - h / 2,
            x1: x - w / 2 + w,
            y1: y - h / 2 + h,
        }
    }

    fn intersects(&self, o: &LabelBox) -> bool {
        self.x0 < o.x1 && o.x0 < self.x1 && self.y0 < o.y1 && o.y0 < self.y1
    }

    fn inside(&self, area: &LabelBox) -> bool {
        self.x0 >= area.x0 && self.x1 <= area.x1 && self.y0 >= area.y0 && self.y1 <= area.y1
    }
}

/// A label to place: its candidate centres (pixels, best first) and its box's size.
pub(super) type LabelRequest = (Vec<(i32, i32)>, (i32, i32));

/// Where each line's label goes: the index of the first of its candidate positions (pixels)
/// whose box of the label's size lies inside `area` and overlaps no label placed before it,
/// labels taken in order; `None` where no candidate is free (that label is left out).
pub(super) fn place_labels(labels: &[LabelRequest], area: LabelBox) -> Vec<Option<usize>> {
    let mut placed: Vec<LabelBox> = Vec::new();
    labels
        .iter()
        .map(|(candidates, size)| {
            let chosen = candidates.iter().position(|c| {
                let b = LabelBox::around(*c, *size);
                b.inside(&area) && !placed.iter().any(|p| p.intersects(&b))
            });
            if let Some(i) = chosen {
                placed.push(LabelBox::around(candidates[i], *size));
            }
            chosen
        })
        .collect()
}

/// The points along a polyline a label may sit at, best first: its middle, then its
/// quarters, then its eighths (indexes into the line).
pub(super) fn label_candidates(len: usize) -> Vec<usize> {
    let mut out: Vec<usize> = Vec::new();
    for (num, den) in [(1, 2), (1, 4), (3, 4), (3, 8), (5, 8), (1, 8), (7, 8)] {
        let i = len * num / den;
        if i < len && !out.contains(&i) {
            out.push(i);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fuzzy_plot::layout::linspace;

    #[test]
    fn labels_never_overlap_and_move_along_their_line() {
        let area = LabelBox {
            x0: 0,
            y0: 0,
            x1: 200,
            y1: 100,
        };
        let size = (30, 15);
        // three lines whose middles are 5 px apart: the second label moves along its line to
        // a free spot, the third has none and is left out
        let labels = vec![
            (vec![(100, 50), (50, 50)], size),
            (vec![(105, 52), (150, 52)], size),
            (vec![(102, 48), (148, 49), (95, 55)], size),
        ];
        let placed = place_labels(&labels, area);
        assert_eq!(placed, vec![Some(0), Some(1), None]);
        let boxes: Vec<LabelBox> = labels
            .iter()
            .zip(&placed)
            .filter_map(|((c, s), p)| p.map(|i| LabelBox::around(c[i], *s)))
            .collect();
        for (i, a) in boxes.iter().enumerate() {
            assert!(a.inside(&area));
            for b in &boxes[i + 1..] {
                assert!(!a.intersects(b), "{a:?} {b:?}");
            }
        }
        // a label that would stick out of the plot is not placed there
        assert_eq!(
            place_labels(&[(vec![(5, 50), (60, 50)], size)], area),
            vec![Some(1)]
        );
        assert_eq!(label_candidates(8), vec![4, 2, 6, 3, 5, 1, 7]);
        assert_eq!(label_candidates(1), vec![0]);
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
}
