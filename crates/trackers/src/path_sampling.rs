//! Paths from the project's trajectories and from waypoint files (docs/trackers/paths.md).
//!
//! **A trajectory sampled in arc length** ([`sample_trajectory`]). A trajectory gives the
//! position `p(t)` and the speed `|ṗ(t)| = v_d(t)` at every time; its arc length is
//!
//! ```text
//! σ(t) = ∫₀ᵗ |ṗ(τ)| dτ,      S = σ(T)
//! ```
//!
//! over the run `[0, T]`. The path's poses are at the stations `σ_k = k s` (`s` = 0.05 m,
//! [`SAMPLING_SPACING`]) for `σ_k ≤ S − s/2`, and at the end `σ = S` (so its last segment is
//! between `s/2` and `3s/2` long and the path ends where the trajectory does); each pose is
//! `(x_d(t_k), y_d(t_k), φ_d(t_k))` at the time `t_k` with `σ(t_k) = σ_k`, the heading the
//! curve's own (unwrapped along it).
//!
//! The integral is adaptive Simpson's rule with Richardson's correction: `[0, T]` is split into
//! 64 equal panels, each bisected until the two-halves estimate agrees with the whole-panel one
//! within `15 ε` (`ε` = 1e-12 m per panel, halved with each bisection; at most 40 levels). The
//! accepted pieces and their cumulative lengths form a table; each station is found in its
//! piece `[a, b]` by a safeguarded Newton iteration on `F(t) = σ(a) + ∫ₐᵗ |ṗ| − σ_k` (`F' =
//! |ṗ(t)|`; a bisection step wherever Newton would leave the bracket, or the speed vanishes),
//! the partial integral by the same adaptive rule, until the bracket is below 1e-14 of `T` or
//! `|F|` below 1e-12 m. The tests measure the result against closed forms: on a line and a
//! circle at constant speed the stations are exact to rounding (2e-16 m), and on a circle
//! traversed from rest with angle `t²` (speed `2Rt`, arc length `R t²`, which Simpson's rule
//! does not integrate exactly) every pose lies within 9.1e-13 m of its exact station (the
//! module's tests assert 1e-11 m).
//!
//! **A waypoint polyline** ([`polyline`]): the points in order, repeated successive points
//! dropped (a timed file may stand still), each pose heading along its segment, the last along
//! the last segment.
//!
//! **A waypoint file's path** ([`waypoint_polyline`], for a waypoint trajectory of either
//! interpolation) is that polyline with each segment of length `L` cut into `n = ⌈L/s − 1e-9⌉`
//! (at least 1) equal pieces, `s` = 0.05 m ([`polyline_at_spacing`]): the same polyline — its
//! corners are poses, the new poses lie on its segments and head along them — with a pose at
//! most `s` (to 1e-9 relative) from the next. The benchmark's searches (the local window's
//! closest pose, the cross-track error's closest segment, and so the goal check's progress)
//! look 1.0 m of path length ahead of the last match, which assumes poses far closer than
//! that: on a waypoint file's bare polyline, whose segments are often longer than 1 m, they
//! could never leave the first segment (no run of a tracker reached the goal).

use alloc::vec::Vec;

use fractrack_control::Pose2;
use fractrack_control::trajectory::{AnyTrajectory, Trajectory};

use crate::error::TrackerError;
use crate::path::Path;

/// The spacing of a trajectory sampled as a path, m of arc length.
pub const SAMPLING_SPACING: f64 = 0.05;
/// The most poses a sampled path may have: 10⁶ (50 km at 0.05 m, about 72 MB).
pub const MAX_PATH_POSES: usize = 1_000_000;

/// Panels of the arc-length integral before adaptive refinement.
const PANELS: usize = 64;
/// Tolerance of one panel's integral, m.
const PANEL_TOLERANCE: f64 = 1e-12;
/// Deepest bisection of a panel.
const MAX_DEPTH: u32 = 40;

/// One accepted piece of the arc-length integral.
#[derive(Debug, Clone, Copy)]
struct Piece {
    a: f64,
    b: f64,
    /// σ(a), m
    s_a: f64,
}

/// Simpson's rule on `[a, b]` with the speed at both ends and the midpoint.
fn simpson(a: f64, b: f64, fa: f64, fm: f64, fb: f64) -> f64 {
    (b - a) / 6.0 * (fa + 4.0 * fm + fb)
}

/// Adaptive Simpson of `speed` on `[a, b]` (whole-interval estimate `whole`); calls `leaf` with
/// every accepted piece in order, and returns the integral.
#[allow(clippy::too_many_arguments)]
fn adaptive<F: Fn(f64) -> f64>(
    speed: &F,
    a: f64,
    b: f64,
    fa: f64,
    fm: f64,
    fb: f64,
    whole: f64,
    eps: f64,
    depth: u32,
    leaf: &mut dyn FnMut(f64, f64, f64),
) -> f64 {
    let m = 0.5 * (a + b);
    let (lm, rm) = (0.5 * (a + m), 0.5 * (m + b));
    let (flm, frm) = (speed(lm), speed(rm));
    let left = simpson(a, m, fa, flm, fm);
    let right = simpson(m, b, fm, frm, fb);
    let delta = left + right - whole;
    if depth >= MAX_DEPTH || libm::fabs(delta) <= 15.0 * eps || !(m > a && m < b) {
        let value = left + right + delta / 15.0;
        leaf(a, b, value);
        return value;
    }
    adaptive(speed, a, m, fa, flm, fm, left, eps / 2.0, depth + 1, leaf)
        + adaptive(speed, m, b, fm, frm, fb, right, eps / 2.0, depth + 1, leaf)
}

/// `∫ₐᵇ speed` by the adaptive rule, without a table.
fn integral<F: Fn(f64) -> f64>(speed: &F, a: f64, b: f64) -> f64 {
    if b <= a {
        return 0.0;
    }
    let (fa, fm, fb) = (speed(a), speed(0.5 * (a + b)), speed(b));
    let whole = simpson(a, b, fa, fm, fb);
    adaptive(
        speed,
        a,
        b,
        fa,
        fm,
        fb,
        whole,
        PANEL_TOLERANCE,
        0,
        &mut |_, _, _| {},
    )
}

/// The time in `[a, b]` at which `s_a + ∫ₐᵗ speed = target` (safeguarded Newton, module docs).
fn station_time<F: Fn(f64) -> f64>(speed: &F, piece: Piece, target: f64) -> f64 {
    let (mut lo, mut hi) = (piece.a, piece.b);
    let span = piece.b - piece.a;
    // start from the linear interpolation's guess, refined from the nearest bracket end
    let mut t = piece.a + 0.5 * span;
    for _ in 0..200 {
        let f = piece.s_a + integral(speed, piece.a, t) - target;
        if libm::fabs(f) < 1e-12 {
            return t;
        }
        if f > 0.0 {
            hi = t;
        } else {
            lo = t;
        }
        if hi - lo <= 1e-14 * (1.0 + libm::fabs(hi)) {
            return 0.5 * (lo + hi);
        }
        let v = speed(t);
        let newton = if v > 0.0 { t - f / v } else { f64::NAN };
        t = if newton > lo && newton < hi {
            newton
        } else {
            0.5 * (lo + hi)
        };
    }
    t
}

/// `value` when > 0 and finite, else the error naming `key`.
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

/// The trajectory over `[0, duration]` (s) sampled every `spacing` (m) of arc length (module
/// docs).
///
/// # Errors
/// A duration or spacing that is not > 0 and finite; a trajectory that does not move (`S <
/// spacing / 2`) or whose samples are not finite; a path of more than [`MAX_PATH_POSES`] poses.
///
/// # Example
/// ```
/// use fractrack_control::trajectory::Circle;
/// use fractrack_trackers::path_sampling::{sample_trajectory, SAMPLING_SPACING};
/// // one lap of a circle of radius 1 m
/// let c = Circle::new(0.5, 0.5).unwrap();
/// let p = sample_trajectory(&c, 4.0 * core::f64::consts::PI, SAMPLING_SPACING).unwrap();
/// assert_eq!(p.len(), 127); // 2π / 0.05 = 125.66: stations 0 … 125, then the end
/// ```
pub fn sample_trajectory<T: Trajectory>(
    trajectory: &T,
    duration: f64,
    spacing: f64,
) -> Result<Path, TrackerError> {
    let duration = positive("duration", duration)?;
    let spacing = positive("spacing", spacing)?;
    let speed = |t: f64| trajectory.sample(t).v;
    // the table of accepted pieces
    let mut pieces: Vec<Piece> = Vec::new();
    let mut total = 0.0;
    for k in 0..PANELS {
        let a = duration * k as f64 / PANELS as f64;
        let b = duration * (k + 1) as f64 / PANELS as f64;
        let (fa, fm, fb) = (speed(a), speed(0.5 * (a + b)), speed(b));
        let whole = simpson(a, b, fa, fm, fb);
        adaptive(
            &speed,
            a,
            b,
            fa,
            fm,
            fb,
            whole,
            PANEL_TOLERANCE,
            0,
            &mut |a, b, value| {
                pieces.push(Piece { a, b, s_a: total });
                total += value;
            },
        );
    }
    if !total.is_finite() {
        return Err(TrackerError::Parameter {
            key: "trajectory",
            value: total,
            expected: "must have a finite speed over the run",
        });
    }
    if total < spacing / 2.0 {
        return Err(TrackerError::Parameter {
            key: "trajectory",
            value: total,
            expected: "must move at least half a path spacing (m of arc length) over the run",
        });
    }
    // stations k s ≤ S − s/2, then the end
    let stations = libm::floor((total - spacing / 2.0) / spacing) + 1.0;
    if stations + 1.0 > MAX_PATH_POSES as f64 {
        return Err(TrackerError::Parameter {
            key: "trajectory",
            value: total,
            expected: "must be at most 1e6 path spacings long (m of arc length)",
        });
    }
    // at most 1e6: the cast is exact
    let stations = stations as usize;
    let mut poses = Vec::with_capacity(stations + 1);
    let pose = |t: f64| {
        let r = trajectory.sample(t);
        Pose2::new(r.x, r.y, r.phi)
    };
    let mut piece = 0;
    for k in 0..stations {
        let target = k as f64 * spacing;
        while pieces.get(piece + 1).is_some_and(|next| next.s_a <= target) {
            piece += 1;
        }
        let t = match pieces.get(piece) {
            Some(&p) if k > 0 => station_time(&speed, p, target),
            _ => 0.0,
        };
        poses.push(pose(t));
    }
    poses.push(pose(duration));
    Path::new(poses)
}

/// The polyline through `points` (m): repeated successive points dropped, each pose heading
/// along its segment (module docs).
///
/// # Errors
/// Fewer than two distinct points, or a point that is not finite.
///
/// # Example
/// ```
/// use fractrack_trackers::path_sampling::polyline;
/// let p = polyline(&[(0.0, 0.0), (1.0, 0.0), (1.0, 0.0), (1.0, 2.0)]).unwrap();
/// assert_eq!(p.len(), 3);
/// assert_eq!(p.length(), 3.0);
/// assert_eq!(p.poses()[1].phi, core::f64::consts::FRAC_PI_2);
/// ```
pub fn polyline(points: &[(f64, f64)]) -> Result<Path, TrackerError> {
    let mut kept: Vec<(f64, f64)> = Vec::with_capacity(points.len());
    for (index, &(x, y)) in points.iter().enumerate() {
        if !(x.is_finite() && y.is_finite()) {
            return Err(TrackerError::NonFinitePose {
                index,
                x,
                y,
                phi: 0.0,
            });
        }
        if kept.last() != Some(&(x, y)) {
            kept.push((x, y));
        }
    }
    if kept.len() < 2 {
        return Err(TrackerError::TooFewPoses { count: kept.len() });
    }
    let mut poses = Vec::with_capacity(kept.len());
    let mut heading = 0.0;
    for (i, &(x, y)) in kept.iter().enumerate() {
        if let Some(&(nx, ny)) = kept.get(i + 1) {
            heading = libm::atan2(ny - y, nx - x);
        }
        poses.push(Pose2::new(x, y, heading));
    }
    Path::new(poses)
}

/// The polyline through `points` (m, [`polyline`]) with each segment of length `L` cut into
/// `n = ⌈L/spacing − 1e-9⌉` (at least 1) equal pieces (module docs): the poses
/// `p_i + (k/n)(p_{i+1} − p_i)`, `k = 0 … n − 1`, heading along the segment, then the last
/// point.
///
/// # Errors
/// As [`polyline`]; a spacing that is not > 0 and finite; more than [`MAX_PATH_POSES`] poses.
///
/// # Example
/// ```
/// use fractrack_trackers::path_sampling::polyline_at_spacing;
/// let p = polyline_at_spacing(&[(0.0, 0.0), (1.0, 0.0), (1.0, 0.12)], 0.05).unwrap();
/// assert_eq!(p.len(), 20 + 3 + 1); // 1 m in 20 pieces, 0.12 m in 3
/// assert!((p.length() - 1.12).abs() < 1e-12);
/// assert_eq!(p.poses()[20].phi, core::f64::consts::FRAC_PI_2); // the corner heads on
/// ```
pub fn polyline_at_spacing(points: &[(f64, f64)], spacing: f64) -> Result<Path, TrackerError> {
    let spacing = positive("spacing", spacing)?;
    let corners = polyline(points)?;
    let corners = corners.poses();
    let pieces = |a: &Pose2, b: &Pose2| {
        let n = libm::ceil(libm::hypot(b.x - a.x, b.y - a.y) / spacing - 1e-9);
        if n.is_finite() {
            n.max(1.0)
        } else {
            f64::INFINITY
        }
    };
    let segments = || {
        corners.windows(2).filter_map(|w| match w {
            [a, b] => Some((a, b)),
            _ => None,
        })
    };
    let total = segments().map(|(a, b)| pieces(a, b)).sum::<f64>() + 1.0;
    if total > MAX_PATH_POSES as f64 {
        return Err(TrackerError::Parameter {
            key: "trajectory",
            value: total,
            expected: "must be at most 1e6 path spacings long (poses of the waypoints' polyline)",
        });
    }
    // at most 1e6: the casts are exact
    let mut poses = Vec::with_capacity(total as usize);
    for (a, b) in segments() {
        let n = pieces(a, b) as usize;
        for k in 0..n {
            let f = k as f64 / n as f64;
            poses.push(Pose2::new(
                a.x + f * (b.x - a.x),
                a.y + f * (b.y - a.y),
                a.phi,
            ));
        }
    }
    if let Some(last) = corners.last() {
        poses.push(*last);
    }
    Path::new(poses)
}

/// The path of a waypoint trajectory (either interpolation): its waypoints' polyline with a
/// pose every at most [`SAMPLING_SPACING`] ([`polyline_at_spacing`], module docs), `None` for
/// the other trajectories.
///
/// # Errors
/// As [`polyline_at_spacing`].
///
/// # Example
/// ```
/// use fractrack_control::trajectory::{AnyTrajectory, Waypoints};
/// use fractrack_trackers::path_sampling::waypoint_polyline;
/// let w = Waypoints::from_csv("t,x,y\n0,0,0\n1,1,0\n2,1,1\n").unwrap();
/// let p = waypoint_polyline(&AnyTrajectory::Waypoints(w)).unwrap().unwrap();
/// assert!((p.length() - 2.0).abs() < 1e-12);
/// assert_eq!(p.len(), 41);
/// ```
pub fn waypoint_polyline(trajectory: &AnyTrajectory) -> Option<Result<Path, TrackerError>> {
    match trajectory {
        AnyTrajectory::Waypoints(w) => {
            let points: Vec<(f64, f64)> = w.positions().collect();
            Some(polyline_at_spacing(&points, SAMPLING_SPACING))
        }
        AnyTrajectory::WaypointPath(w) => Some(polyline_at_spacing(w.points(), SAMPLING_SPACING)),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use fractrack_control::trajectory::{Circle, LShape, Line};

    #[test]
    fn a_line_is_sampled_at_exact_stations() {
        // x = y = 0.3 t: speed 0.3 √2
        let p = sample_trajectory(&Line::new(), 20.0, SAMPLING_SPACING).unwrap();
        let total = 0.3 * 2f64.sqrt() * 20.0;
        assert!((p.length() - total).abs() < 1e-9);
        let n = p.len();
        assert_eq!(n, ((total - 0.025) / 0.05).floor() as usize + 2);
        for (k, q) in p.poses()[..n - 1].iter().enumerate() {
            let d = q.x.hypot(q.y);
            assert!((d - 0.05 * k as f64).abs() < 1e-9, "{k}: {d}");
            assert!((q.phi - core::f64::consts::FRAC_PI_4).abs() < 1e-15);
        }
    }

    #[test]
    fn a_circle_is_sampled_at_exact_angles() {
        let (v0, w0) = (0.5, 0.25); // R = 2 m
        let c = Circle::new(v0, w0).unwrap();
        let t = 2.0 * core::f64::consts::PI / w0;
        let p = sample_trajectory(&c, t, SAMPLING_SPACING).unwrap();
        let r = v0 / w0;
        let mut worst: f64 = 0.0;
        for (k, q) in p.poses()[..p.len() - 1].iter().enumerate() {
            // station k at angle k s / R from (0, −R)
            let a = 0.05 * k as f64 / r - core::f64::consts::FRAC_PI_2;
            worst = worst.max((q.x - r * a.cos()).hypot(q.y - r * a.sin()));
        }
        assert!(worst < 1e-9, "worst station error {worst} m");
        assert!((p.last().y + r).abs() < 1e-12 && p.last().x.abs() < 1e-9);
    }

    /// A circle of radius 1.5 m on which the robot accelerates from rest: angle `t²`, speed
    /// `2 R t`, arc length `R t²` (a closed form the rule does not integrate exactly).
    struct Accelerating;
    impl Trajectory for Accelerating {
        fn sample(&self, t: f64) -> fractrack_control::trajectory::Reference {
            let r = 1.5;
            let a = t * t;
            let (s, c) = a.sin_cos();
            let (w, dw) = (2.0 * t, 2.0);
            fractrack_control::trajectory::Reference::from_derivatives(
                r * c,
                r * s,
                -r * s * w,
                r * c * w,
                -r * c * w * w - r * s * dw,
                -r * s * w * w + r * c * dw,
                a + core::f64::consts::FRAC_PI_2,
            )
        }
        fn default_duration(&self) -> f64 {
            3.0
        }
        fn name(&self) -> &'static str {
            "accelerating"
        }
    }

    #[test]
    fn an_accelerating_circle_is_sampled_at_exact_angles() {
        let p = sample_trajectory(&Accelerating, 3.0, SAMPLING_SPACING).unwrap();
        let r = 1.5;
        // S = R T² = 13.5 m: stations 0 … 269, then the end
        assert_eq!(p.len(), 271);
        let mut worst: f64 = 0.0;
        for (k, q) in p.poses()[..p.len() - 1].iter().enumerate() {
            let a = 0.05 * k as f64 / r;
            worst = worst.max((q.x - r * a.cos()).hypot(q.y - r * a.sin()));
            assert!((q.phi - a - core::f64::consts::FRAC_PI_2).abs() < 1e-9);
        }
        assert!(worst < 1e-11, "worst station error {worst} m");
        // 270 chords of arcs of 0.05 m (the last from 13.45 m to the end at 13.5 m)
        assert!((p.length() - 270.0 * 2.0 * r * (0.025 / r).sin()).abs() < 1e-9);
    }

    #[test]
    fn the_l_shape_corner_is_a_station() {
        let p = sample_trajectory(&LShape::new(), 10.0, SAMPLING_SPACING).unwrap();
        // 3 m along x, then 7 m along y: station 60 is the corner
        let q = p.poses()[60];
        assert!((q.x - 3.0).abs() < 1e-9 && q.y.abs() < 1e-9, "{q:?}");
        assert!((p.poses()[80].y - 1.0).abs() < 1e-9);
        assert_eq!(p.len(), 201);
    }

    #[test]
    fn bad_input_is_named() {
        assert!(matches!(
            sample_trajectory(&Line::new(), 0.0, 0.05),
            Err(TrackerError::Parameter {
                key: "duration",
                ..
            })
        ));
        assert!(matches!(
            sample_trajectory(&Line::new(), 1.0, f64::NAN),
            Err(TrackerError::Parameter { key: "spacing", .. })
        ));
        assert!(matches!(
            sample_trajectory(&Line::new(), 1e-3, 0.05),
            Err(TrackerError::Parameter {
                key: "trajectory",
                ..
            })
        ));
        assert!(matches!(
            sample_trajectory(&Line::new(), 1e9, 0.05),
            Err(TrackerError::Parameter {
                key: "trajectory",
                ..
            })
        ));
        assert_eq!(
            polyline(&[(1.0, 1.0), (1.0, 1.0)]),
            Err(TrackerError::TooFewPoses { count: 1 })
        );
        assert!(matches!(
            polyline(&[(0.0, 0.0), (f64::INFINITY, 1.0)]),
            Err(TrackerError::NonFinitePose { index: 1, .. })
        ));
    }

    /// The distance from `(x, y)` to the polyline through `poses`, over every segment.
    fn distance_to(poses: &[Pose2], x: f64, y: f64) -> f64 {
        poses
            .windows(2)
            .map(|w| {
                let (a, b) = (w[0], w[1]);
                let (dx, dy) = (b.x - a.x, b.y - a.y);
                let tau = (((x - a.x) * dx + (y - a.y) * dy) / (dx * dx + dy * dy)).clamp(0.0, 1.0);
                (x - a.x - tau * dx).hypot(y - a.y - tau * dy)
            })
            .fold(f64::INFINITY, f64::min)
    }

    proptest::proptest! {
        #[test]
        fn the_spaced_polyline_is_the_polyline_with_poses_at_most_the_spacing_apart(
            steps in proptest::collection::vec((-3.0f64..3.0, -3.0f64..3.0), 1..12),
            probes in proptest::collection::vec((-10.0f64..10.0, -10.0f64..10.0), 1..20),
        ) {
            let mut points = vec![(0.0, 0.0)];
            for (dx, dy) in steps {
                let &(x, y) = points.last().unwrap();
                points.push((x + dx, y + dy));
            }
            let Ok(bare) = polyline(&points) else {
                return Ok(()); // all the steps were zero
            };
            let spaced = polyline_at_spacing(&points, SAMPLING_SPACING).unwrap();
            // the same length, the same ends, every corner a pose
            proptest::prop_assert!((spaced.length() - bare.length()).abs() <= 1e-12 * (1.0 + bare.length()));
            proptest::prop_assert_eq!(spaced.first(), bare.first());
            proptest::prop_assert_eq!(spaced.last(), bare.last());
            for c in bare.poses() {
                proptest::prop_assert!(spaced.poses().iter().any(|p| p.x == c.x && p.y == c.y && p.phi == c.phi));
            }
            // no piece longer than the spacing, each pose heading along its piece
            for w in spaced.poses().windows(2) {
                let l = (w[1].x - w[0].x).hypot(w[1].y - w[0].y);
                proptest::prop_assert!(l > 0.0 && l <= SAMPLING_SPACING * (1.0 + 1e-9), "{}", l);
                let heading = (w[1].y - w[0].y).atan2(w[1].x - w[0].x);
                proptest::prop_assert!(fractrack_control::wrap_angle(heading - w[0].phi).abs() < 1e-9);
            }
            // the same set of points: the distance to either is the same
            for (x, y) in probes {
                let (d0, d1) = (distance_to(bare.poses(), x, y), distance_to(spaced.poses(), x, y));
                proptest::prop_assert!((d0 - d1).abs() < 1e-12, "{} {}", d0, d1);
            }
        }
    }

    #[test]
    fn a_waypoint_file_becomes_a_path_its_searches_can_walk() {
        // the warehouse path of studies/fair (segments 1.13–1.5 m, all longer than the 1.0 m
        // the local window and the cross-track error search ahead)
        let points = [
            (0.0, 0.2),
            (1.5, 0.2),
            (2.6, 0.9),
            (2.8, 2.2),
            (1.6, 3.0),
            (0.2, 2.6),
            (-0.4, 1.4),
            (0.4, 0.6),
            (1.8, 0.4),
        ];
        let bare = polyline(&points).unwrap();
        let spaced = polyline_at_spacing(&points, SAMPLING_SPACING).unwrap();
        // a robot driving along the polyline: on the bare one the searches never leave the
        // first segment and pose; on the spaced one they follow it to the end
        let walk = |path: &Path| {
            let (mut window, mut cross) = (crate::LocalWindow::new(), crate::CrossTrack::new());
            let n = 2000;
            let (mut last, mut worst) = ((0, 0), 0.0f64);
            for k in 0..=n {
                let q = bare.point_at(bare.length() * k as f64 / n as f64).pose;
                let w = window.update(path, q.x, q.y);
                let c = cross.update(path, q.x, q.y);
                last = (w.start, c.segment);
                worst = worst.max(c.cte.abs());
            }
            (last, worst)
        };
        let (last, worst) = walk(&bare);
        assert_eq!(last, (0, 0));
        assert!(worst > 1.0, "{worst}");
        let (last, worst) = walk(&spaced);
        assert_eq!(last, (spaced.len() - 2, spaced.len() - 2));
        assert!(worst < 1e-12, "{worst}");
    }
}
