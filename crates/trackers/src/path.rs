//! A path: a polyline of poses `(x_i, y_i, φ_i)` with its cumulative arc length `s_i` (docs/trackers.md §1).
//!
//! ```text
//! s_0 = 0,   s_{i+1} = s_i + |(x_{i+1} − x_i, y_{i+1} − y_i)|
//! ```
//!
//! The poses keep the headings they were given (a benchmark path's goal may turn in place);
//! for interpolation the headings are unwrapped along the path, `φ̃_0 = φ_0`, `φ̃_{i+1} = φ̃_i +
//! wrap(φ_{i+1} − φ̃_i)`, so that a heading never jumps by 2π between two poses.
//!
//! **The point at arc length `s`** ([`Path::point_at`]) on the segment `s_i ≤ s < s_{i+1}`: the
//! position interpolated linearly, the heading linearly between `φ̃_i` and `φ̃_{i+1}`, and the
//! curvature the segment's heading change over its length, `κ = (φ̃_{i+1} − φ̃_i) / (s_{i+1} −
//! s_i)` (rad/m). Before the start it is the first pose, from the end on the last pose, with the
//! curvature of the first or last segment.
//!
//! **The time-indexed reference** ([`Path::reference_at`]) of the trackers that follow a
//! reference moving at `v_d` (Lyapunov, LQR, MPC): the point at `s = v_d t` with speed `v_r =
//! v_d` and yaw rate `κ v_d`; past the end (`v_d t ≥ s_n`) the last pose with `v_r = κ_r = 0`.

use alloc::vec::Vec;

use fractrack_control::{Pose2, wrap_angle};

use crate::error::TrackerError;

/// A polyline of at least two poses, every one finite, no two successive ones at the same
/// position.
#[derive(Debug, Clone, PartialEq)]
pub struct Path {
    poses: Vec<Pose2>,
    /// cumulative arc length at each pose, m
    s: Vec<f64>,
    /// the headings unwrapped along the path, rad
    unwrapped: Vec<f64>,
}

/// A point of a path at some arc length.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PathPoint {
    /// position and heading (unwrapped along the path), m, m, rad
    pub pose: Pose2,
    /// curvature of the segment the point lies on, rad/m (positive turning left)
    pub kappa: f64,
    /// the index `i` of that segment `[pose_i, pose_{i+1}]`
    pub segment: usize,
}

/// The reference of a time-indexed tracker at a time `t`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TimedReference {
    /// the reference pose `(x_r, y_r, φ_r)`, heading unwrapped along the path, m, m, rad
    pub pose: Pose2,
    /// reference forward speed `v_r`, m/s (0 past the end)
    pub v: f64,
    /// reference curvature `κ_r`, rad/m (0 past the end)
    pub kappa: f64,
    /// the segment the reference lies on
    pub segment: usize,
    /// whether the reference has reached the end of the path
    pub past_end: bool,
}

impl TimedReference {
    /// The feed-forward yaw rate `κ_r v_r`, rad/s.
    pub fn omega(&self) -> f64 {
        self.kappa * self.v
    }
}

impl Path {
    /// A path through `poses` (m, m, rad).
    ///
    /// # Errors
    /// Fewer than two poses, a non-finite one, or two successive ones at the same position.
    ///
    /// # Example
    /// ```
    /// use fractrack_control::Pose2;
    /// use fractrack_trackers::Path;
    /// let p = Path::new(vec![Pose2::new(0.0, 0.0, 0.0), Pose2::new(3.0, 4.0, 0.0)]).unwrap();
    /// assert_eq!(p.length(), 5.0);
    /// assert!(Path::new(vec![Pose2::default()]).is_err());
    /// ```
    pub fn new(poses: Vec<Pose2>) -> Result<Self, TrackerError> {
        if poses.len() < 2 {
            return Err(TrackerError::TooFewPoses { count: poses.len() });
        }
        let mut s = Vec::with_capacity(poses.len());
        let mut unwrapped = Vec::with_capacity(poses.len());
        let mut prev: Option<(Pose2, f64, f64)> = None;
        for (index, p) in poses.iter().enumerate() {
            if !(p.x.is_finite() && p.y.is_finite() && p.phi.is_finite()) {
                return Err(TrackerError::NonFinitePose {
                    index,
                    x: p.x,
                    y: p.y,
                    phi: p.phi,
                });
            }
            let (si, ui) = match prev {
                None => (0.0, p.phi),
                Some((q, sq, uq)) => {
                    let d = libm::hypot(p.x - q.x, p.y - q.y);
                    if d == 0.0 {
                        return Err(TrackerError::RepeatedPose {
                            index: index - 1,
                            x: p.x,
                            y: p.y,
                        });
                    }
                    (sq + d, uq + wrap_angle(p.phi - uq))
                }
            };
            s.push(si);
            unwrapped.push(ui);
            prev = Some((*p, si, ui));
        }
        Ok(Self {
            poses,
            s,
            unwrapped,
        })
    }

    /// The poses, as given.
    pub fn poses(&self) -> &[Pose2] {
        &self.poses
    }

    /// The cumulative arc length at each pose, m (`s_0 = 0`).
    pub fn arc_lengths(&self) -> &[f64] {
        &self.s
    }

    /// The headings unwrapped along the path, rad.
    pub fn unwrapped_headings(&self) -> &[f64] {
        &self.unwrapped
    }

    /// The number of poses (≥ 2).
    pub fn len(&self) -> usize {
        self.poses.len()
    }

    /// Always false: a path has at least two poses.
    pub fn is_empty(&self) -> bool {
        false
    }

    /// The length of the polyline `s_n`, m.
    pub fn length(&self) -> f64 {
        self.s.last().copied().unwrap_or(0.0)
    }

    /// The first pose.
    pub fn first(&self) -> Pose2 {
        self.poses.first().copied().unwrap_or_default()
    }

    /// The last pose.
    pub fn last(&self) -> Pose2 {
        self.poses.last().copied().unwrap_or_default()
    }

    /// The segment `i` with `s_i ≤ s < s_{i+1}`, clamped to `[0, n − 2]` (binary search,
    /// no allocation).
    pub fn segment_at(&self, s: f64) -> usize {
        let last_segment = self.poses.len() - 2;
        // the number of poses with s_i <= s, minus one
        let count = self.s.partition_point(|&si| si <= s);
        count.saturating_sub(1).min(last_segment)
    }

    /// The point at arc length `s` (module docs): interpolated on its segment, the first pose
    /// before the start, the last pose from the end on. A NaN `s` gives the first pose.
    pub fn point_at(&self, s: f64) -> PathPoint {
        self.point_on(self.segment_at(s), s)
    }

    /// [`Path::segment_at`] found from `hint`, a segment no further than `s`'s (e.g. the
    /// answer for an earlier, smaller `s`): walked forward from it (constant time on average
    /// for an `s` that grows in small steps), by binary search when `hint` lies past `s` (or
    /// `s` is NaN). The same segment as [`Path::segment_at`]: the arc lengths do not decrease.
    pub fn segment_from(&self, s: f64, hint: usize) -> usize {
        let last_segment = self.poses.len() - 2;
        match self.s.get(hint) {
            Some(&sh) if hint <= last_segment && sh <= s => {
                let mut i = hint;
                while i < last_segment && self.s.get(i + 1).is_some_and(|&si| si <= s) {
                    i += 1;
                }
                i
            }
            _ => self.segment_at(s),
        }
    }

    /// [`Path::point_at`] with its segment found from `hint` ([`Path::segment_from`]): the
    /// same point.
    pub fn point_at_from(&self, s: f64, hint: usize) -> PathPoint {
        self.point_on(self.segment_from(s, hint), s)
    }

    /// The point at arc length `s` on segment `i` (`segment_at(s)`, so `i ≤ n − 2`).
    fn point_on(&self, i: usize, s: f64) -> PathPoint {
        let (p0, p1) = (self.poses[i], self.poses[i + 1]);
        let (s0, s1) = (self.s[i], self.s[i + 1]);
        let (u0, u1) = (self.unwrapped[i], self.unwrapped[i + 1]);
        let len = s1 - s0;
        let kappa = (u1 - u0) / len;
        let f = if s >= s1 {
            1.0
        } else if s > s0 {
            (s - s0) / len
        } else {
            0.0
        };
        PathPoint {
            pose: Pose2::new(
                p0.x + f * (p1.x - p0.x),
                p0.y + f * (p1.y - p0.y),
                u0 + f * (u1 - u0),
            ),
            kappa,
            segment: i,
        }
    }

    /// The reference at time `t` (s) of a tracker that follows the path at `v_d` (m/s): the
    /// point at `s = v_d t` (module docs); past the end, the last pose with `v_r = κ_r = 0`.
    ///
    /// # Example
    /// ```
    /// use fractrack_control::Pose2;
    /// use fractrack_trackers::Path;
    /// let p = Path::new(vec![Pose2::new(0.0, 0.0, 0.0), Pose2::new(1.0, 0.0, 0.0)]).unwrap();
    /// let r = p.reference_at(1.0, 0.5);
    /// assert_eq!((r.pose.x, r.v, r.past_end), (0.5, 0.5, false));
    /// let end = p.reference_at(3.0, 0.5);
    /// assert_eq!((end.pose.x, end.v, end.kappa, end.past_end), (1.0, 0.0, 0.0, true));
    /// ```
    pub fn reference_at(&self, t: f64, v_d: f64) -> TimedReference {
        self.reference_on(v_d * t, v_d, self.segment_at(v_d * t))
    }

    /// [`Path::reference_at`] with its segment found from `hint` ([`Path::segment_from`];
    /// e.g. the previous reference's `segment` when `t` grows): the same reference.
    pub fn reference_at_from(&self, t: f64, v_d: f64, hint: usize) -> TimedReference {
        self.reference_on(v_d * t, v_d, self.segment_from(v_d * t, hint))
    }

    /// The reference at arc length `s` on its segment `i`.
    fn reference_on(&self, s: f64, v_d: f64, i: usize) -> TimedReference {
        let p = self.point_on(i, s);
        if s >= self.length() {
            TimedReference {
                pose: p.pose,
                v: 0.0,
                kappa: 0.0,
                segment: p.segment,
                past_end: true,
            }
        } else {
            TimedReference {
                pose: p.pose,
                v: v_d,
                kappa: p.kappa,
                segment: p.segment,
                past_end: false,
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The hinted searches give the segment, point and reference of the binary search bit
    /// for bit, from every hint, over growing and shrinking arc lengths and NaN.
    #[test]
    fn hinted_searches_are_the_binary_search() {
        let p = square();
        let n = p.poses().len();
        let mut hint = 0;
        for k in -20..=500 {
            let s = k as f64 * 0.0071;
            let i = p.segment_from(s, hint);
            assert_eq!(i, p.segment_at(s), "s {s} hint {hint}");
            hint = i;
            for h in 0..n + 2 {
                assert_eq!(p.segment_from(s, h), p.segment_at(s), "s {s} hint {h}");
                assert_eq!(p.point_at_from(s, h), p.point_at(s));
                assert_eq!(
                    p.reference_at_from(s / 0.5, 0.5, h),
                    p.reference_at(s / 0.5, 0.5)
                );
            }
        }
        for h in 0..n {
            assert_eq!(p.segment_from(f64::NAN, h), p.segment_at(f64::NAN));
        }
    }
    use alloc::vec;
    use core::f64::consts::PI;

    fn square() -> Path {
        Path::new(vec![
            Pose2::new(0.0, 0.0, 0.0),
            Pose2::new(1.0, 0.0, PI / 2.0),
            Pose2::new(1.0, 1.0, PI),
            Pose2::new(0.0, 1.0, -PI / 2.0),
        ])
        .unwrap()
    }

    #[test]
    fn arc_lengths_and_unwrapping() {
        let p = square();
        assert_eq!(p.arc_lengths(), &[0.0, 1.0, 2.0, 3.0]);
        // −π/2 after π unwraps to 3π/2
        assert_eq!(p.unwrapped_headings(), &[0.0, PI / 2.0, PI, 3.0 * PI / 2.0]);
        assert_eq!(p.length(), 3.0);
    }

    #[test]
    fn points_and_segments() {
        let p = square();
        assert_eq!(p.segment_at(-1.0), 0);
        assert_eq!(p.segment_at(0.0), 0);
        assert_eq!(p.segment_at(1.0), 1);
        assert_eq!(p.segment_at(2.5), 2);
        assert_eq!(p.segment_at(3.0), 2);
        assert_eq!(p.segment_at(f64::NAN), 0);
        let q = p.point_at(1.5);
        assert_eq!((q.pose.x, q.pose.y, q.segment), (1.0, 0.5, 1));
        assert_eq!(q.pose.phi, 0.75 * PI);
        assert_eq!(q.kappa, PI / 2.0);
        assert_eq!(p.point_at(10.0).pose, Pose2::new(0.0, 1.0, 1.5 * PI));
        assert_eq!(p.point_at(-10.0).pose, Pose2::new(0.0, 0.0, 0.0));
    }

    #[test]
    fn bad_paths_are_refused() {
        assert_eq!(
            Path::new(vec![Pose2::default()]),
            Err(TrackerError::TooFewPoses { count: 1 })
        );
        assert!(matches!(
            Path::new(vec![Pose2::default(), Pose2::new(f64::NAN, 0.0, 0.0)]),
            Err(TrackerError::NonFinitePose { index: 1, .. })
        ));
        assert!(matches!(
            Path::new(vec![Pose2::default(), Pose2::new(0.0, 0.0, 1.0)]),
            Err(TrackerError::RepeatedPose { index: 0, .. })
        ));
    }
}
