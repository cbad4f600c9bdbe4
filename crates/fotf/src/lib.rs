//! Fractional-order transfer functions: their exact frequency response, margins and stability,
//! their time responses through the project's exact operators, and FOPID design to frequency
//! specifications — what MATLAB's FOMCON does, for any fractional-order system and for the
//! robot's own loops.
//!
//! # The maths
//!
//! A system is
//!
//! ```text
//!          Σᵢ bᵢ s^βᵢ
//! G(s) = ───────────── · e^(−L s)
//!          Σⱼ aⱼ s^αⱼ
//! ```
//!
//! with real coefficients, real orders `≥ 0` and a dead time `L ≥ 0` ([`Fotf`]; numerator and
//! denominator are [`QuasiPoly`] sums of [`Term`]s `c s^α e^(−L s)`, so that a feedback loop
//! around a dead time is a system too). On the imaginary axis every factor is known in closed
//! form, so the frequency response is exact — no approximation:
//!
//! ```text
//! (jω)^α = ω^α (cos(απ/2) + j sin(απ/2)),      e^(−jωL) = cos(ωL) − j sin(ωL).
//! ```
//!
//! The phase of `G(jω)` is made continuous in ω along a frequency grid ([`LogGrid`]): it starts
//! from its principal value at the lowest frequency, each next point takes the branch nearest
//! the previous one, and a dead time contributes exactly `−ωL` (it is never unwrapped from
//! samples).
//!
//! # Systems as text and as files
//!
//! A system is written in FOMCON's notation — `1/(0.8s^2.2+0.5s^0.9+1)`,
//! `(2s^0.5+1)/(s^1.3+3)*exp(-0.1s)` — and read with [`Fotf::parse`] (or `str::parse`). The
//! grammar: a monomial `c s^a` (`2s^0.5`, `2*s^0.5`, `s`, `2`, `s^-1.0`, `s^(0.5)`) is a factor;
//! `*` and `/` bind tighter than `+` and `-`, all four left to right; factors side by side
//! multiply (`(s+1)(s+2)`); parentheses group; a sign applies after the power (`-s^2 = −s²`);
//! `exp(-Ls)` (`exp(-L*s)`, `exp(-s)`) is the dead time `e^(−Ls)`, `L ≥ 0`, a factor of a
//! product. Operators between whole systems are the connections [`Fotf::series`],
//! [`Fotf::parallel`], [`Fotf::minus`] and [`Fotf::divide`], so `1/(s+1) - 1/(s+2)` is a
//! system. The parser refuses, naming the 1-based character position and what it expected:
//! a malformed text, a number that is not finite, a sum of terms with different dead times,
//! a division by a dead time (`e^(+Ls)` is not causal) or by an identically zero system.
//! [`Fotf::to_text`] writes the canonical text `(N)/(D)*exp(-Ls)`, which reads back to the
//! identical system, bit for bit.
//!
//! A TOML file holds one system, as `system = "…"` or as the tables `[num]` and `[den]` of
//! `coefs` and `orders` with an optional `delay` ([`Fotf::from_toml_str`]); [`read_system`]
//! reads a command-line `SYSTEM` argument: a path when it ends in `.toml`, a text otherwise.
//! # Analysis
//!
//! [`Fotf::margins`] takes a system as an open loop `L` and finds, on a [`LogGrid`], every
//! gain crossover `|L| = 1` and every phase crossover `∠L = −180° (mod 360°)`, each refined
//! by Brent's method to 1e-12 relative in ω; the phase margin of smallest magnitude, the gain
//! margin of smallest magnitude in dB, the delay margin, the peaks of `|S|` and `|T|` and the
//! phase slope at the crossover ([`Margins`]; a margin not within the grid is
//! [`Measured::Missing`] with the reason).
//!
//! [`Fotf::poles_stability`] (the zeros of `D`) and [`Fotf::closed_loop_stability`] (the
//! zeros of `D + N`) decide stability by Matignon's theorem when the orders are commensurate
//! (`q = 1/m`, `m ≤ 1000`: every root of the polynomial in `λ = s^q`, found by Aberth–Ehrlich
//! iteration, must have `|arg λ| > qπ/2`), and otherwise by the argument principle on the exact
//! response, `Z = α/2 − Δ_{ω:0→∞} arg F(jω)/π` right-half-plane zeros ([`stability`]).
//!
//! ```
//! use fractrack_fotf::{Fotf, LogGrid, Method, Term};
//! // L = 10 / s^1.5: ω_c = 10^(2/3), PM = 180° − 135° = 45°, a flat phase
//! let l = Fotf::new(vec![Term::new(10.0, 0.0)], vec![Term::new(1.0, 1.5)])?;
//! let m = l.margins(&LogGrid::default());
//! let c = m.phase_margin.value().expect("one gain crossover");
//! assert!((c.omega - 10f64.powf(2.0 / 3.0)).abs() < 1e-11 * c.omega);
//! assert!((c.phase_margin_deg - 45.0).abs() < 1e-10);
//! assert!(m.gain_margin.value().is_none(), "the phase never reaches −180°");
//! // the closed loop s^1.5 + 10: λ = s^0.5, λ³ = −10, every |arg λ| ≥ π/3 > π/4
//! let s = l.closed_loop_stability()?;
//! assert!(s.stable);
//! assert_eq!((s.method, s.q, s.roots.len()), (Method::Matignon, Some(0.5), 3));
//! # Ok::<(), fractrack_fotf::FotfError>(())
//! ```
//!
//! # Example
//! ```
//! use fractrack_fotf::{Fotf, Term};
//! // G(s) = 1 / (0.8 s^2.2 + 0.5 s^0.9 + 1)
//! let g = Fotf::new(
//!     vec![Term::new(1.0, 0.0)],
//!     vec![Term::new(0.8, 2.2), Term::new(0.5, 0.9), Term::new(1.0, 0.0)],
//! )?;
//! // at ω = 1: 1 / (0.8 e^(j 1.1π) + 0.5 e^(j 0.45π) + 1)
//! let value = g.at_omega(1.0);
//! let expected = 1.0
//!     / (num_complex::Complex64::from_polar(0.8, 1.1 * std::f64::consts::PI)
//!         + num_complex::Complex64::from_polar(0.5, 0.45 * std::f64::consts::PI)
//!         + 1.0);
//! assert!((value - expected).norm() < 1e-15);
//! # Ok::<(), fractrack_fotf::FotfError>(())
//! ```
//!
//! # Time responses
//!
//! [`step`], [`impulse`] and [`lsim`] step the system's equation `D(s) Y = N(s) U` with the
//! implicit Grünwald–Letnikov scheme (any orders, dead times on either side, zero initial
//! history; first-order accurate in `dt`, `O(n²)` for `n` samples of a fractional system; see
//! [`time`]; [`step_extrapolated`] is second order where the response is smooth);
//! [`closed_loop_step`] and its siblings do the same for `C G/(1 + C G)`. The
//! project's controllers are systems too ([`controllers`]).
//!
//! ```
//! use fractrack_fotf::{Fotf, Term, step};
//! // 1/(s^0.5 + 1): step response 1 − E_{1/2}(−t^{1/2}) = 1 − e^t erfc(√t), 0.572417 at t = 1
//! let g = Fotf::new(vec![Term::new(1.0, 0.0)], vec![Term::new(1.0, 0.5), Term::new(1.0, 0.0)])?;
//! let r = step(&g, 1e-3, 1.0)?;
//! assert!((r.last().unwrap() - 0.572417).abs() < 5e-3);
//! # Ok::<(), fractrack_fotf::FotfError>(())
//! ```
#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod controllers;
pub mod design;
mod error;
mod grid;
mod margins;
mod quasi_poly;
mod refine;
mod response;
pub mod stability;
mod system;
pub mod system_file;
mod system_ops;
mod term;
pub mod text;
pub mod time;

pub use error::FotfError;
pub use grid::{
    DEFAULT_OMEGA_MAX, DEFAULT_OMEGA_MIN, DEFAULT_POINTS_PER_DECADE, LogGrid, MAX_GRID_POINTS,
};
pub use margins::{
    DelayMargin, GainCrossover, MAX_CROSSINGS, Margins, Measured, Peak, PhaseCrossover,
};
pub use num_complex::Complex64;
pub use quasi_poly::{QuasiPoly, Reduced};
pub use refine::OMEGA_REL_TOL;
pub use response::{ResponsePoint, nearest_branch_deg, principal_deg};
pub use stability::{Method, NyquistCount, Stability, stability_of};
pub use system::Fotf;
pub use system_file::{MAX_SYSTEM_FILE_BYTES, read_system};
pub use term::Term;
pub use text::{MAX_TEXT_DEPTH, MAX_TEXT_EXPANSION, MAX_TEXT_TERMS};
pub use time::{
    GainStep, MAX_TIME_SAMPLES, TimeResponse, closed_loop_control_step, closed_loop_lsim,
    closed_loop_step, closed_loop_steps_at_gains, impulse, lsim, overshoot_percent, step,
    step_extrapolated,
};
