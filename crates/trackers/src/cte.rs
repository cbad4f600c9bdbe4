//! The signed cross-track error: the distance from the robot to the path polyline, positive
//! left of the path (docs/trackers/paths.md).
//!
//! With the robot at `p` and `j` the closest segment of the previous sample (`j = 0` at the
//! start of a run), the segments `[p_i, p_{i+1}]` with `j ≤ i ≤ n − 2` and `s_i − s_j ≤ 1.0`
//! m ([`CTE_SEARCH_DISTANCE`], with the window's 1 nm slack) are searched, and on each the
//! closest point
//!
//! ```text
//! d_i = p_{i+1} − p_i,   τ = clamp((p − p_i)·d_i / |d_i|², 0, 1),   q_i = p_i + τ d_i
//! ```
//!
//! The segment `j⁺` with the smallest `|p − q_i|` (the first of equal ones) is remembered and
//!
//! ```text
//! cte = sign(d_{j⁺} × (p − p_{j⁺})) · |p − q_{j⁺}|     (the sign + where the cross product is 0)
//! ```
//!
//! so `|cte|` is the distance to the polyline's searched part and the sign says on which side
//! of the closest segment the robot is, positive to its left. Searching forward from the last
//! segment keeps the error of a path that passes near itself on the pass the robot is on.
//! [`CrossTrack::update`] costs `O(k)` (`k` the segments within the search, 21 at 0.05 m) and
//! allocates nothing.

use crate::error::TrackerError;
use crate::path::Path;
use crate::window::LENGTH_SLACK;

/// How far ahead of the last closest segment the closest segment is searched, m of path
/// length.
pub const CTE_SEARCH_DISTANCE: f64 = 1.0;

/// The cross-track error of one run: remembers the last closest segment.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CrossTrack {
    search_distance: f64,
    last: usize,
}

/// One cross-track sample.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct CrossTrackSample {
    /// the signed cross-track error, m (positive left of the path)
    pub cte: f64,
    /// the closest segment `[p_i, p_{i+1}]`'s index `i`
    pub segment: usize,
    /// the closest point of the polyline `q`, m
    pub x: f64,
    /// the closest point of the polyline `q`, m
    pub y: f64,
}

impl Default for CrossTrack {
    fn default() -> Self {
        Self::new()
    }
}

impl CrossTrack {
    /// The benchmark's cross-track error: search 1.0 m ahead, from the first segment.
    pub fn new() -> Self {
        Self {
            search_distance: CTE_SEARCH_DISTANCE,
            last: 0,
        }
    }

    /// A cross-track error with another search distance (m of path length).
    ///
    /// # Errors
    /// A distance that is not > 0 and finite (`search_distance`).
    pub fn with_search_distance(search_distance: f64) -> Result<Self, TrackerError> {
        if search_distance.is_finite() && search_distance > 0.0 {
            Ok(Self {
                search_distance,
                last: 0,
            })
        } else {
            Err(TrackerError::Parameter {
                key: "search_distance",
                value: search_distance,
                expected: "must be > 0 and finite",
            })
        }
    }

    /// Back to the first segment (a new run).
    pub fn reset(&mut self) {
        self.last = 0;
    }

    /// The closest segment found last (0 before the first update).
    pub fn segment(&self) -> usize {
        self.last
    }

    /// The signed cross-track error of the robot at `(x, y)` (m) on `path` (module docs); a
    /// non-finite position gives a NaN error and keeps the last segment.
    ///
    /// # Example
    /// ```
    /// use fractrack_control::Pose2;
    /// use fractrack_trackers::{Path, cte::CrossTrack};
    /// let path = Path::new(vec![Pose2::new(0.0, 0.0, 0.0), Pose2::new(1.0, 0.0, 0.0)]).unwrap();
    /// let mut c = CrossTrack::new();
    /// assert_eq!(c.update(&path, 0.5, 0.25).cte, 0.25); // left of the path: positive
    /// assert_eq!(c.update(&path, 0.5, -0.25).cte, -0.25);
    /// assert_eq!(c.update(&path, 2.0, 0.0).cte, 1.0); // past the end: the distance to it
    /// ```
    pub fn update(&mut self, path: &Path, x: f64, y: f64) -> CrossTrackSample {
        let poses = path.poses();
        let s = path.arc_lengths();
        let segments = poses.len().saturating_sub(1);
        let from = self.last.min(segments.saturating_sub(1));
        if !(x.is_finite() && y.is_finite()) {
            return CrossTrackSample {
                cte: f64::NAN,
                segment: from,
                x: f64::NAN,
                y: f64::NAN,
            };
        }
        let s_from = s.get(from).copied().unwrap_or(0.0);
        let mut best = CrossTrackSample {
            cte: f64::INFINITY,
            segment: from,
            x: f64::NAN,
            y: f64::NAN,
        };
        let mut best_d2 = f64::INFINITY;
        // the segments from `from` on, sliced first so that reaching them costs nothing (a
        // `skip` over the zip of a slice with its own `skip(1)` steps through every segment
        // before them: measured, this search's share of a Lyapunov-at-dt run fell from 11.6 %
        // to 8.2 %)
        let poses_from = poses.get(from..).unwrap_or(&[]);
        let s_rest = s.get(from..).unwrap_or(&[]);
        for (k, (pair, &si)) in poses_from.windows(2).zip(s_rest).enumerate() {
            let i = from + k;
            // `windows(2)` gives slices of exactly two poses
            let (a, b) = (&pair[0], &pair[1]);
            if si - s_from > self.search_distance + LENGTH_SLACK {
                break;
            }
            let (dx, dy) = (b.x - a.x, b.y - a.y);
            let (rx, ry) = (x - a.x, y - a.y);
            // |d|² > 0: a path has no two successive poses at the same position
            let tau = ((rx * dx + ry * dy) / (dx * dx + dy * dy)).clamp(0.0, 1.0);
            let (qx, qy) = (a.x + tau * dx, a.y + tau * dy);
            let d2 = (x - qx) * (x - qx) + (y - qy) * (y - qy);
            if d2 < best_d2 {
                best_d2 = d2;
                let side = if dx * ry - dy * rx < 0.0 { -1.0 } else { 1.0 };
                best = CrossTrackSample {
                    cte: side * libm::sqrt(d2),
                    segment: i,
                    x: qx,
                    y: qy,
                };
            }
        }
        self.last = best.segment;
        best
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use alloc::vec::Vec;
    use core::f64::consts::PI;
    use fractrack_control::Pose2;
    use proptest::prelude::*;

    /// The search as first written (an iterator skipped to the last segment), kept as the
    /// oracle of the sliced one: the same samples bit for bit.
    fn update_as_before(c: &mut CrossTrack, path: &Path, x: f64, y: f64) -> CrossTrackSample {
        let poses = path.poses();
        let s = path.arc_lengths();
        let segments = poses.len().saturating_sub(1);
        let from = c.last.min(segments.saturating_sub(1));
        if !(x.is_finite() && y.is_finite()) {
            return CrossTrackSample {
                cte: f64::NAN,
                segment: from,
                x: f64::NAN,
                y: f64::NAN,
            };
        }
        let s_from = s.get(from).copied().unwrap_or(0.0);
        let mut best = CrossTrackSample {
            cte: f64::INFINITY,
            segment: from,
            x: f64::NAN,
            y: f64::NAN,
        };
        let mut best_d2 = f64::INFINITY;
        let starts = poses.iter().zip(poses.iter().skip(1)).zip(s).enumerate();
        for (i, ((a, b), &si)) in starts.skip(from) {
            if si - s_from > c.search_distance + LENGTH_SLACK {
                break;
            }
            let (dx, dy) = (b.x - a.x, b.y - a.y);
            let (rx, ry) = (x - a.x, y - a.y);
            let tau = ((rx * dx + ry * dy) / (dx * dx + dy * dy)).clamp(0.0, 1.0);
            let (qx, qy) = (a.x + tau * dx, a.y + tau * dy);
            let d2 = (x - qx) * (x - qx) + (y - qy) * (y - qy);
            if d2 < best_d2 {
                best_d2 = d2;
                let side = if dx * ry - dy * rx < 0.0 { -1.0 } else { 1.0 };
                best = CrossTrackSample {
                    cte: side * libm::sqrt(d2),
                    segment: i,
                    x: qx,
                    y: qy,
                };
            }
        }
        c.last = best.segment;
        best
    }

    proptest! {
        #[test]
        fn the_sliced_search_gives_the_samples_of_the_first_one(
            turns in proptest::collection::vec(-0.3f64..0.3, 2..200),
            walk in proptest::collection::vec((-0.2f64..0.3, -0.2f64..0.2), 1..300),
        ) {
            // a wiggly path at 0.05 m spacing, and a robot walking along it
            let mut poses = Vec::with_capacity(turns.len());
            let (mut x, mut y, mut phi) = (0.0, 0.0, 0.0);
            for t in &turns {
                poses.push(Pose2::new(x, y, phi));
                phi += t;
                x += 0.05 * libm::cos(phi);
                y += 0.05 * libm::sin(phi);
            }
            let path = Path::new(poses).unwrap();
            let (mut a, mut b) = (CrossTrack::new(), CrossTrack::new());
            let (mut px, mut py) = (0.0, 0.0);
            for (dx, dy) in walk {
                px += dx;
                py += dy;
                let got = a.update(&path, px, py);
                let want = update_as_before(&mut b, &path, px, py);
                prop_assert_eq!(got.segment, want.segment);
                for (g, w) in [(got.cte, want.cte), (got.x, want.x), (got.y, want.y)] {
                    prop_assert_eq!(g.to_bits(), w.to_bits());
                }
            }
        }
    }

    #[test]
    fn on_a_straight_line_the_error_is_y() {
        let path = Path::new(
            (0..=100)
                .map(|i| Pose2::new(0.05 * i as f64, 0.0, 0.0))
                .collect(),
        )
        .unwrap();
        let mut c = CrossTrack::new();
        for k in 0..=160 {
            let x = 0.03 * k as f64;
            let y = 0.4 * (0.7 * x).sin();
            let e = c.update(&path, x, y);
            assert!((e.cte - y).abs() < 1e-15, "x = {x}: {} vs {y}", e.cte);
            assert!((e.x - x).abs() < 1e-12 && e.y == 0.0);
        }
    }

    #[test]
    fn on_a_circle_the_error_is_the_radial_offset_to_the_chords() {
        // counter-clockwise circle of radius r: its inside is to the left
        let r = 1.5;
        let n = 189; // 0.05 m of arc between poses, just over a full turn
        let path = Path::new(
            (0..n)
                .map(|i| {
                    let a = 0.05 * i as f64 / r;
                    Pose2::new(r * a.cos(), r * a.sin(), a + PI / 2.0)
                })
                .collect(),
        )
        .unwrap();
        let step = 0.05 / r;
        // the chords lie r cos(step/2) from the centre at their midpoints
        let apothem = r * (step / 2.0).cos();
        let mut c = CrossTrack::new();
        for k in 0..180 {
            let a = step * (k as f64 + 0.5);
            for rho in [0.5, 1.4, 2.0] {
                let e = c.update(&path, rho * a.cos(), rho * a.sin());
                assert_eq!(e.segment, k);
                // the robot on the chord's mid-normal: the signed error is apothem − ρ
                assert!(
                    (e.cte - (apothem - rho)).abs() < 1e-12,
                    "{k} {rho}: {}",
                    e.cte
                );
            }
        }
    }

    #[test]
    fn the_error_stays_on_the_pass_the_robot_is_on() {
        // out along y = 0, back along y = 0.3 (a hairpin): on the way out, a robot at y = 0.2
        // is 0.2 left of the first pass, not 0.1 right of the second
        let mut poses: Vec<Pose2> = (0..=40)
            .map(|i| Pose2::new(0.05 * i as f64, 0.0, 0.0))
            .collect();
        poses.push(Pose2::new(2.0, 0.3, PI));
        poses.extend((1..=40).map(|i| Pose2::new(2.0 - 0.05 * i as f64, 0.3, PI)));
        let path = Path::new(poses).unwrap();
        let mut c = CrossTrack::new();
        let e = c.update(&path, 0.5, 0.2);
        assert!((e.cte - 0.2).abs() < 1e-15);
        assert_eq!(c.update(&path, f64::NAN, 0.0).segment, e.segment);
        assert!(c.update(&path, f64::NAN, 0.0).cte.is_nan());
        c.reset();
        assert_eq!(c.segment(), 0);
        assert!(CrossTrack::with_search_distance(-1.0).is_err());
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]
        #[test]
        fn the_error_is_at_most_the_distance_to_any_pose_searched(
            turns in proptest::collection::vec(-0.6f64..0.6, 2..120),
            walk in proptest::collection::vec((-2.0f64..4.0, -2.0f64..4.0), 1..40),
        ) {
            let mut poses = Vec::new();
            let (mut x, mut y, mut phi) = (0.0, 0.0, 0.0);
            for t in turns {
                poses.push(Pose2::new(x, y, phi));
                phi += t;
                x += 0.05 * phi.cos();
                y += 0.05 * phi.sin();
            }
            let path = Path::new(poses).unwrap();
            let s = path.arc_lengths();
            let mut c = CrossTrack::new();
            let mut whole = CrossTrack::with_search_distance(1e6).unwrap();
            let mut last = 0;
            for (px, py) in walk {
                let e = c.update(&path, px, py);
                prop_assert!(e.segment >= last && e.segment + 1 < path.len());
                prop_assert!(s[e.segment] - s[last] <= CTE_SEARCH_DISTANCE + LENGTH_SLACK);
                for i in last..path.len() {
                    // every pose of the searched segments is at least |cte| away
                    if i >= 1 && s[i - 1] - s[last] > CTE_SEARCH_DISTANCE + LENGTH_SLACK {
                        break;
                    }
                    let p = path.poses()[i];
                    prop_assert!(e.cte.abs() <= (p.x - px).hypot(p.y - py) + 1e-12);
                }
                // the closest point is on the closest segment, at the error's distance
                prop_assert!(((e.x - px).hypot(e.y - py) - e.cte.abs()).abs() < 1e-12);
                last = e.segment;
                // searching the whole path from the first segment: the distance to the polyline
                whole.reset();
                let all = whole.update(&path, px, py);
                for p in path.poses() {
                    prop_assert!(all.cte.abs() <= (p.x - px).hypot(p.y - py) + 1e-12);
                }
            }
        }
    }
}
