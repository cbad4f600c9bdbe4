//! The local path a tracker sees: from the pose closest to the robot onward, cut at a length
//! (docs/trackers/paths.md).
//!
//! Every control period, with the robot at `p` and `c` the closest pose of the previous period
//! (`c = 0` at the start of a run), the new closest pose is
//!
//! ```text
//! c⁺ = argmin { |p − p_i| : c ≤ i ≤ n − 2,  s_i − s_c ≤ 1.0 m }     (the first of equal ones)
//! ```
//!
//! — searched only **ahead** of the last one, within 1.0 m of path length ([`SEARCH_DISTANCE`]),
//! and never the last pose `n − 1`, so the local path always has a segment. The local path is
//! the poses `c⁺ ..= e`, `e` the last pose with `s_e − s_{c⁺} ≤ 4.0 m` ([`CUT_LENGTH`]), at
//! least `c⁺ + 1`. The lengths are compared with a slack of [`LENGTH_SLACK`] (1 nm), so that a
//! pose exactly 1.0 m ahead on a path of 0.05 m spacing, whose summed length may be a few ULP
//! above 1.0, is inside.
//!
//! Because the search runs forward from the last closest pose the progress `c` never
//! decreases, and a path that passes near itself (the swath's straights 2 m apart, a figure
//! eight's crossing) does not make the robot jump to a later or earlier pass.
//! [`LocalWindow::update`] is `O(k + log n)` (`k` the poses within the search distance, 21 at
//! 0.05 m) and allocates nothing.

use crate::error::TrackerError;
use crate::path::Path;
use crate::tracker::Window;

/// How far ahead of the last closest pose the closest pose is searched, m of path length.
pub const SEARCH_DISTANCE: f64 = 1.0;
/// The length at which the local path is cut, m of path length from the closest pose.
pub const CUT_LENGTH: f64 = 4.0;
/// The slack of the length comparisons, m.
pub const LENGTH_SLACK: f64 = 1e-9;

/// The local-path window of one run: remembers the last closest pose.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LocalWindow {
    search_distance: f64,
    cut_length: f64,
    last: usize,
}

impl Default for LocalWindow {
    fn default() -> Self {
        Self::new()
    }
}

/// `value` when it is > 0 and finite, else the error naming `key`.
fn positive(key: &'static str, value: f64) -> Result<f64, TrackerError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(TrackerError::Parameter {
            key,
            value,
            expected: "must be > 0 and finite",
        })
    }
}

impl LocalWindow {
    /// The benchmark's window: search 1.0 m ahead, cut at 4.0 m, from the first pose.
    pub fn new() -> Self {
        Self {
            search_distance: SEARCH_DISTANCE,
            cut_length: CUT_LENGTH,
            last: 0,
        }
    }

    /// A window with other distances (m of path length).
    ///
    /// # Errors
    /// A distance that is not > 0 and finite (`search_distance`, `cut_length`).
    pub fn with_distances(search_distance: f64, cut_length: f64) -> Result<Self, TrackerError> {
        Ok(Self {
            search_distance: positive("search_distance", search_distance)?,
            cut_length: positive("cut_length", cut_length)?,
            last: 0,
        })
    }

    /// Back to the first pose (a new run).
    pub fn reset(&mut self) {
        self.last = 0;
    }

    /// The closest pose found last (0 before the first update).
    pub fn closest(&self) -> usize {
        self.last
    }

    /// The local path for the robot at `(x, y)` (m) on `path`, and the closest pose remembered
    /// for the next period (module docs). A non-finite position keeps the last closest pose.
    ///
    /// # Example
    /// ```
    /// use fractrack_control::Pose2;
    /// use fractrack_trackers::{Path, window::LocalWindow};
    /// let poses = (0..=200).map(|i| Pose2::new(0.05 * i as f64, 0.0, 0.0)).collect();
    /// let path = Path::new(poses).unwrap();
    /// let mut w = LocalWindow::new();
    /// let win = w.update(&path, 0.51, 0.3);
    /// assert_eq!((win.start, win.end), (10, 90)); // 0.50 m is closest; 4.0 m further on
    /// // 3 m ahead is beyond the search: the closest pose is 1 m ahead of the last one
    /// assert_eq!(w.update(&path, 3.5, 0.0).start, 30);
    /// ```
    pub fn update(&mut self, path: &Path, x: f64, y: f64) -> Window {
        let poses = path.poses();
        let s = path.arc_lengths();
        // a path has at least two poses: the last pose that may be closest is n − 2
        let last_candidate = poses.len().saturating_sub(2);
        let from = self.last.min(last_candidate);
        let s_from = s.get(from).copied().unwrap_or(0.0);
        let mut best = from;
        if x.is_finite() && y.is_finite() {
            let mut best_d2 = f64::INFINITY;
            // the candidates from `from` on, sliced first (as the cross-track search is)
            let poses_from = poses.get(from..=last_candidate).unwrap_or(&[]);
            let s_from_on = s.get(from..).unwrap_or(&[]);
            for (k, (p, &si)) in poses_from.iter().zip(s_from_on).enumerate() {
                let i = from + k;
                if si - s_from > self.search_distance + LENGTH_SLACK {
                    break;
                }
                let d2 = (p.x - x) * (p.x - x) + (p.y - y) * (p.y - y);
                if d2 < best_d2 {
                    best_d2 = d2;
                    best = i;
                }
            }
        }
        self.last = best;
        let s_best = s.get(best).copied().unwrap_or(0.0);
        let within = s.get(best..).map_or(1, |rest| {
            rest.partition_point(|&si| si - s_best <= self.cut_length + LENGTH_SLACK)
        });
        let end = (best + within.saturating_sub(1).max(1)).min(poses.len().saturating_sub(1));
        Window { start: best, end }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use alloc::vec::Vec;
    use core::f64::consts::PI;
    use fractrack_control::Pose2;
    use proptest::prelude::*;

    /// The search as first written (an iterator skipped to the last closest pose), kept as
    /// the oracle of the sliced one: the same windows.
    fn update_as_before(w: &mut LocalWindow, path: &Path, x: f64, y: f64) -> Window {
        let poses = path.poses();
        let s = path.arc_lengths();
        let last_candidate = poses.len().saturating_sub(2);
        let from = w.last.min(last_candidate);
        let s_from = s.get(from).copied().unwrap_or(0.0);
        let mut best = from;
        if x.is_finite() && y.is_finite() {
            let mut best_d2 = f64::INFINITY;
            let candidates = poses.iter().zip(s).enumerate();
            for (i, (p, &si)) in candidates.skip(from).take(last_candidate + 1 - from) {
                if si - s_from > w.search_distance + LENGTH_SLACK {
                    break;
                }
                let d2 = (p.x - x) * (p.x - x) + (p.y - y) * (p.y - y);
                if d2 < best_d2 {
                    best_d2 = d2;
                    best = i;
                }
            }
        }
        w.last = best;
        let s_best = s.get(best).copied().unwrap_or(0.0);
        let within = s.get(best..).map_or(1, |rest| {
            rest.partition_point(|&si| si - s_best <= w.cut_length + LENGTH_SLACK)
        });
        let end = (best + within.saturating_sub(1).max(1)).min(poses.len().saturating_sub(1));
        Window { start: best, end }
    }

    proptest! {
        #[test]
        fn the_sliced_search_gives_the_windows_of_the_first_one(
            turns in proptest::collection::vec(-0.3f64..0.3, 2..200),
            walk in proptest::collection::vec((-0.2f64..0.3, -0.2f64..0.2), 1..300),
        ) {
            let mut poses = Vec::with_capacity(turns.len());
            let (mut x, mut y, mut phi) = (0.0, 0.0, 0.0);
            for t in &turns {
                poses.push(Pose2::new(x, y, phi));
                phi += t;
                x += 0.05 * libm::cos(phi);
                y += 0.05 * libm::sin(phi);
            }
            let path = Path::new(poses).unwrap();
            let (mut a, mut b) = (LocalWindow::new(), LocalWindow::new());
            let (mut px, mut py) = (0.0, 0.0);
            for (dx, dy) in walk {
                px += dx;
                py += dy;
                prop_assert_eq!(a.update(&path, px, py), update_as_before(&mut b, &path, px, py));
            }
        }
    }

    fn line(n: usize, spacing: f64) -> Path {
        Path::new(
            (0..n)
                .map(|i| Pose2::new(spacing * i as f64, 0.0, 0.0))
                .collect(),
        )
        .unwrap()
    }

    fn circle(r: f64, n: usize) -> Path {
        // n poses a full turn and a bit around a circle of radius r about the origin
        Path::new(
            (0..n)
                .map(|i| {
                    let a = 0.05 * i as f64 / r;
                    Pose2::new(r * a.cos(), r * a.sin(), a + PI / 2.0)
                })
                .collect(),
        )
        .unwrap()
    }

    #[test]
    fn on_a_straight_line_the_closest_pose_is_the_rounded_abscissa() {
        let path = line(401, 0.05);
        let mut w = LocalWindow::new();
        for k in 0..300 {
            let x = 0.0127 * k as f64;
            let win = w.update(&path, x, 0.2);
            assert_eq!(win.start, (x / 0.05).round() as usize, "x = {x}");
            // 4.0 m is 80 poses on, or the path's end
            assert_eq!(win.end, (win.start + 80).min(400));
        }
        // far ahead: at most 1 m (20 poses) of progress per update, and never the last pose
        let mut last = w.closest();
        for _ in 0..20 {
            let win = w.update(&path, 50.0, 0.0);
            assert_eq!(win.start, (last + 20).min(399));
            last = win.start;
        }
        assert_eq!(
            w.update(&path, 50.0, 0.0),
            Window {
                start: 399,
                end: 400
            }
        );
    }

    #[test]
    fn a_long_segment_still_gives_a_segment() {
        let path = line(3, 10.0);
        let mut w = LocalWindow::new();
        assert_eq!(w.update(&path, 1.0, 0.0), Window { start: 0, end: 1 });
        // pose 1 is 10 m ahead: beyond the 1 m search, the closest stays 0
        assert_eq!(w.update(&path, 10.0, 0.0), Window { start: 0, end: 1 });
        let mut far = LocalWindow::with_distances(20.0, 4.0).unwrap();
        assert_eq!(far.update(&path, 10.0, 0.0), Window { start: 1, end: 2 });
    }

    #[test]
    fn on_a_circle_the_closest_pose_follows_the_polar_angle() {
        let r = 1.0;
        let path = circle(r, 200); // 9.95 m: more than one and a half turns
        let mut w = LocalWindow::new();
        for k in 0..150 {
            let a = 0.05 * k as f64 / r + 0.01;
            let win = w.update(&path, 1.3 * a.cos(), 1.3 * a.sin());
            assert_eq!(win.start, k, "a = {a}");
            assert_eq!(win.end, (k + 80).min(199));
        }
        // the circle's second pass (pose k + 126 lies at the same angle as pose k) is never
        // taken: the search starts from the last closest pose
        w.reset();
        let win = w.update(&path, 1.0, 0.0);
        assert_eq!(win.start, 0);
    }

    #[test]
    fn exactly_one_metre_ahead_is_inside() {
        let path = line(100, 0.05);
        let mut w = LocalWindow::new();
        assert_eq!(w.update(&path, 5.0, 0.0).start, 20);
        assert_eq!(w.update(&path, 5.0, 0.0).start, 40);
        // a NaN position keeps the last one
        assert_eq!(w.update(&path, f64::NAN, 0.0).start, 40);
    }

    #[test]
    fn bad_distances_are_named() {
        assert!(matches!(
            LocalWindow::with_distances(0.0, 4.0),
            Err(TrackerError::Parameter {
                key: "search_distance",
                ..
            })
        ));
        assert!(matches!(
            LocalWindow::with_distances(1.0, f64::INFINITY),
            Err(TrackerError::Parameter {
                key: "cut_length",
                ..
            })
        ));
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]
        #[test]
        fn progress_is_monotone_and_the_window_well_formed(
            turns in proptest::collection::vec(-0.5f64..0.5, 2..200),
            walk in proptest::collection::vec((-3.0f64..6.0, -3.0f64..6.0), 1..60),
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
            let mut w = LocalWindow::new();
            let mut last = 0;
            for (px, py) in walk {
                let win = w.update(&path, px, py);
                prop_assert!(win.start >= last);
                prop_assert!(s[win.start] - s[last] <= SEARCH_DISTANCE + LENGTH_SLACK);
                prop_assert!(win.start + 2 <= path.len());
                prop_assert!(win.end > win.start && win.end < path.len());
                prop_assert!(
                    win.end == win.start + 1
                        || s[win.end] - s[win.start] <= CUT_LENGTH + LENGTH_SLACK
                );
                // cut as late as allowed
                prop_assert!(
                    win.end + 1 == path.len()
                        || s[win.end + 1] - s[win.start] > CUT_LENGTH + LENGTH_SLACK
                );
                // no pose in the searched range is closer
                let d = |i: usize| {
                    let p = path.poses()[i];
                    (p.x - px).hypot(p.y - py)
                };
                for i in last..=path.len() - 2 {
                    if s[i] - s[last] > SEARCH_DISTANCE + LENGTH_SLACK {
                        break;
                    }
                    prop_assert!(d(i) >= d(win.start));
                }
                last = win.start;
            }
        }
    }
}
