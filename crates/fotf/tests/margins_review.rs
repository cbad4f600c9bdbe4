//! Regressions of the adversarial review of the margins: long dead times, resonances between
//! grid points, `|L|` within rounding of 1, closed-loop poles on the axis, overflow, and the
//! grid's messages.

use std::time::{Duration, Instant};

use fractrack_fotf::{Fotf, LogGrid};

fn sys(text: &str) -> Fotf {
    Fotf::parse(text).unwrap()
}

/// Finding 1: a dead time so long that `ω·L` exceeds what f64 resolves used to loop ~10¹³
/// Brent solves; the margins now return at once, missing with the reason.
#[test]
fn a_dead_time_beyond_f64_resolution_returns_missing_at_once() {
    let cases = [
        ("exp(-1e20s)/(s+1)", LogGrid::default()),
        ("exp(-1e300s)/(s+1)", LogGrid::default()),
        ("exp(-1e12s)/(s+1)", LogGrid::new(1e3, 1e4, 200).unwrap()),
    ];
    for (text, grid) in cases {
        let start = Instant::now();
        let m = sys(text).margins(&grid);
        assert!(
            start.elapsed() < Duration::from_secs(5),
            "{text} took {:?}",
            start.elapsed()
        );
        for (key, reason) in m.missing() {
            assert!(
                reason.contains("not resolvable in f64"),
                "{text}: {key}: {reason}"
            );
        }
        assert_eq!(m.missing().len(), 10, "{text}: {:?}", m.to_json());
        // the Bode data of it returns too
        assert_eq!(sys(text).response(&grid).len(), grid.len());
    }
}

/// Finding 1: the crossing candidates of one interval are counted before any is solved; a
/// count beyond the cap is reported, not looped over.
#[test]
fn more_crossing_candidates_than_the_cap_are_refused_before_solving() {
    // ω·L up to 1e9 (resolvable), but ~1.6e8 crossings over the grid: beyond 100 000
    let start = Instant::now();
    let m = sys("exp(-1e5s)/(s+1)").margins(&LogGrid::default());
    assert!(
        start.elapsed() < Duration::from_secs(20),
        "{:?}",
        start.elapsed()
    );
    let reason = m.gain_margin.reason().unwrap();
    assert!(
        reason.contains("more than 100000 crossing candidates"),
        "{reason}"
    );
    assert!(m.phase_crossovers.len() <= 100_000);
}

/// Finding 5: two coincident lightly damped pole pairs turn the phase by 360° between two grid
/// points; the continued phase follows it (to −360° at high frequency) and the phase crossover
/// at the resonance is found (python-control: ω = 1.005, GM = −127.79 dB).
#[test]
fn a_double_resonance_between_grid_points_keeps_its_phase_turn() {
    let g = sys("10/(s^2+0.00201s+1.010025)/(s^2+0.00201s+1.010025)");
    let grid = LogGrid::default();
    let r = g.response(&grid);
    assert_eq!(r.len(), grid.len());
    for (p, w) in r.iter().zip(grid.omegas()) {
        assert_eq!(p.omega, w);
    }
    let end = r.last().unwrap().phase_deg;
    assert!((end + 360.0).abs() < 1e-3, "{end}");
    // the continued phase never jumps by more than 180° between grid points
    let m = g.margins(&grid);
    let gm = m
        .gain_margin
        .value()
        .expect("a phase crossover at the resonance");
    assert!((gm.omega - 1.005).abs() < 1e-9, "{}", gm.omega);
    assert!(
        (gm.gain_margin_db + 127.79).abs() < 0.01,
        "{}",
        gm.gain_margin_db
    );
}

/// The same with a damping ratio of 10⁻⁶ (the former subdivision by halving saw no turn
/// below about 10⁻⁴): the walk of the phase in proved steps follows the 360° turn, and the
/// phase crossover at `ω_n = 1.005` has `GM = −20 log10 (10 / (c² ω_n²))`, `c = 2ζω_n`.
#[test]
fn a_double_resonance_of_damping_one_in_a_million_keeps_its_phase_turn() {
    let g = sys("10/(s^2+0.00000201s+1.010025)/(s^2+0.00000201s+1.010025)");
    let grid = LogGrid::default();
    let end = g.response(&grid).last().unwrap().phase_deg;
    assert!((end + 360.0).abs() < 1e-3, "{end}");
    let m = g.margins(&grid);
    let gm = m
        .gain_margin
        .value()
        .expect("a phase crossover at the resonance");
    assert!((gm.omega - 1.005).abs() < 1e-9, "{}", gm.omega);
    let c: f64 = 0.000_002_01;
    let want = -20.0 * (10.0 / (c * c * 1.010_025)).log10();
    assert!(
        (gm.gain_margin_db - want).abs() < 0.01,
        "{} vs {want}",
        gm.gain_margin_db
    );
}

/// Finding 6: `|L|` below 1 everywhere but within rounding of 1 at low frequency has no gain
/// crossover; `|L| ≡ 1` has none either (with its reason), and no −0.0 is reported.
#[test]
fn a_magnitude_within_rounding_of_one_is_no_crossover() {
    let grid = LogGrid::new(1e-9, 1e4, 200).unwrap();
    for text in ["1/(s+1)", "(s+2)/(s+1)/2"] {
        let m = sys(text).margins(&grid);
        assert!(
            m.gain_crossovers.is_empty(),
            "{text}: {:?}",
            m.gain_crossovers
        );
        assert!(
            m.phase_margin
                .reason()
                .unwrap()
                .contains("no gain crossover")
        );
    }
    let m = sys("exp(-0.5s)").margins(&LogGrid::default());
    assert!(m.gain_crossovers.is_empty(), "{:?}", m.gain_crossovers);
    assert_eq!(
        m.phase_margin.reason(),
        Some("|L| = 1 at every frequency within rounding")
    );
    let json = m.to_json().to_string();
    assert!(!json.contains("-0.0"), "{json}");
    let gm = m.gain_margin.value().unwrap();
    assert!(gm.gain_margin_db.is_sign_positive() && gm.gain_margin_db.abs() < 1e-12);
}

/// Finding 7: a closed loop with a pole on the imaginary axis has no finite peak: missing,
/// not a huge number.
#[test]
fn a_closed_loop_pole_on_the_axis_has_no_peak() {
    for (text, at) in [
        ("1/(s^2+1)", 2f64.sqrt()),
        ("2s s", 0.5f64.sqrt()),
        ("exp(-s)", std::f64::consts::PI),
        ("exp(-0.5s)", 2.0 * std::f64::consts::PI),
    ] {
        let m = sys(text).margins(&LogGrid::default());
        for peak in [&m.ms, &m.mt] {
            let reason = peak.reason().unwrap_or_else(|| panic!("{text}: {peak:?}"));
            assert!(
                reason.contains("pole on the imaginary axis"),
                "{text}: {reason}"
            );
            let w: f64 = reason
                .split("ω = ")
                .nth(1)
                .and_then(|r| r.split(' ').next())
                .and_then(|r| r.parse().ok())
                .unwrap();
            // e^(−s) = −1 at every ω = (2k + 1)π: any of them
            let k = ((w / at - 1.0) / 2.0).round();
            let nearest = at * (2.0 * k + 1.0);
            assert!((w - nearest).abs() < 1e-6 * nearest, "{text}: {w}");
        }
    }
    // a sharp but genuine peak is still found
    let m = sys("1/(s^2+0.002s+1)").margins(&LogGrid::default());
    assert!(m.ms.value().is_some(), "{:?}", m.ms);
}

/// Finding 8: an overflow (inf/inf) is told from a zero of 1 + L.
#[test]
fn an_overflowing_response_says_so() {
    let m = sys("s^1e6+1").margins(&LogGrid::default());
    let reason = m.mt.reason().unwrap();
    assert!(reason.contains("overflows f64 beyond ω = "), "{reason}");
    assert!(!reason.contains("pole"), "{reason}");
}

/// The grid's messages write numbers readably, and a range whose ratio overflows says so.
#[test]
fn the_grid_messages_write_numbers_readably() {
    let e = LogGrid::new(1e-300, 1e-301, 200).unwrap_err().to_string();
    assert!(e.contains("1e-301") && e.contains("1e-300"), "{e}");
    assert!(e.len() < 200, "{e}");
    let e = LogGrid::new(1e-300, 1e300, 200).unwrap_err().to_string();
    assert!(e.contains("overflows"), "{e}");
    assert!(!e.contains("inf decades"), "{e}");
}
