//! The fuzzy gain scheduler (docs/control.md §2.2): a fuzzy system evaluated on `(e_v, e_ω)` every
//! step, giving the gains `K_P, K_I, K_D` of both channels.

use crate::error::ControlError;
use alloc::string::{String, ToString};
use alloc::vec::Vec;
use fractrack_fractional::Gains;
use fractrack_fuzzy::{FuzzySystem, OutputStatus, System};

/// Checks that every gain is `>= 0` and finite (errors name `kp`, `ki`, `kd`).
pub fn validate_gains(gains: &Gains) -> Result<(), ControlError> {
    for (name, value) in [("kp", gains.kp), ("ki", gains.ki), ("kd", gains.kd)] {
        if !(value >= 0.0 && value.is_finite()) {
            return Err(ControlError::NegativeGain { name, value });
        }
    }
    Ok(())
}

/// `gains` with `K_P`, `K_I`, `K_D` each multiplied by its factor of `scale`.
#[inline]
fn scaled(gains: Gains, [sp, si, sd]: [f64; 3]) -> Gains {
    Gains {
        kp: gains.kp * sp,
        ki: gains.ki * si,
        kd: gains.kd * sd,
    }
}

/// Names of the scheduler's variables in its fuzzy system.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SchedulerNames {
    /// input variable of the velocity error `e_v`
    pub e_v: String,
    /// input variable of the yaw-rate error `e_ω`
    pub e_omega: String,
    /// output variable of `K_P`
    pub kp: String,
    /// output variable of `K_I`
    pub ki: String,
    /// output variable of `K_D`
    pub kd: String,
}

impl Default for SchedulerNames {
    /// The names of the shipped `fis/fuzzy-fopidf.fll`: `e_v`, `e_omega` → `k_p`, `k_i`, `k_d`.
    fn default() -> Self {
        Self {
            e_v: "e_v".to_string(),
            e_omega: "e_omega".to_string(),
            kp: "k_p".to_string(),
            ki: "k_i".to_string(),
            kd: "k_d".to_string(),
        }
    }
}

/// The gains of one scheduler evaluation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Scheduled {
    /// the gains to use at this step
    pub gains: Gains,
    /// `true` if the system could not give a finite, non-negative gain at this step (an input
    /// was NaN, or no rule fired and the output's default is NaN or negative) and the previous
    /// step's gains (initially the fallback gains) were held instead
    pub held: bool,
    /// `true` if a rule of the system fired for at least one of the three gains at this step
    /// (its value was defuzzified, not the output's default or previous value). A scheduler
    /// that never fires during a run gives constant gains: a fixed PID in disguise.
    pub fired: bool,
}

/// A fuzzy system used as the gain scheduler of the fuzzy presets.
///
/// Built once from a [`fractrack_fuzzy::System`] (e.g. read from `fis/fuzzy-fopidf.fll` by
/// `fractrack-formats`); [`schedule`](Self::schedule) evaluates it without allocating. One
/// scheduler serves both channels: its gains go to the v- and the ω-channel alike.
#[derive(Debug, Clone)]
pub struct FuzzyScheduler {
    system: System,
    /// input buffer in the system's input order
    inputs: Vec<f64>,
    /// output buffer in the system's output order
    outputs: Vec<f64>,
    /// positions of e_v and e_ω in `inputs`
    input_index: [usize; 2],
    /// positions of K_P, K_I, K_D in `outputs`
    output_index: [usize; 3],
    fallback: Gains,
    last: Gains,
    /// factors of K_P, K_I, K_D ([`with_output_max`](Self::with_output_max); 1 by default)
    scale: [f64; 3],
}

impl FuzzyScheduler {
    /// A scheduler on `system` with the default variable names ([`SchedulerNames::default`])
    /// and Table III as the fallback gains.
    pub fn new(system: System) -> Result<Self, ControlError> {
        Self::with_names(system, &SchedulerNames::default(), Gains::TABLE_III)
    }

    /// A scheduler on `system` whose variables are called `names`; `fallback` are the gains
    /// held if the very first evaluation cannot give finite gains.
    pub fn with_names(
        system: System,
        names: &SchedulerNames,
        fallback: Gains,
    ) -> Result<Self, ControlError> {
        validate_gains(&fallback)?;
        let engine = system.engine();
        let input = |name: &str| {
            engine
                .input_index(name)
                .ok_or_else(|| ControlError::SchedulerVariableMissing {
                    kind: "input",
                    name: name.to_string(),
                })
        };
        let output = |name: &str| {
            engine
                .output_index(name)
                .ok_or_else(|| ControlError::SchedulerVariableMissing {
                    kind: "output",
                    name: name.to_string(),
                })
        };
        let input_index = [input(&names.e_v)?, input(&names.e_omega)?];
        let output_index = [output(&names.kp)?, output(&names.ki)?, output(&names.kd)?];
        let n_in = system.input_count();
        if n_in != 2 {
            return Err(ControlError::SchedulerInputCount { count: n_in });
        }
        for (&j, name) in output_index.iter().zip([&names.kp, &names.ki, &names.kd]) {
            let ruled = engine
                .rule_blocks
                .iter()
                .filter(|b| b.enabled)
                .flat_map(|b| &b.rules)
                .any(|r| r.consequent.iter().any(|c| c.output == j));
            if !ruled {
                return Err(ControlError::SchedulerOutputWithoutRules { name: name.clone() });
            }
        }
        let n_out = system.output_count();
        Ok(Self {
            inputs: alloc::vec![0.0; n_in],
            outputs: alloc::vec![0.0; n_out],
            system,
            input_index,
            output_index,
            fallback,
            last: fallback,
            scale: [1.0; 3],
        })
    }

    /// The scheduler with its output sets scaled so that the top of each output range becomes
    /// `max` (`None`: that output as the system has it): output `K` with range `[0, k̄]` and
    /// sets `μ(x)` becomes `[0, max]` with sets `μ(x·k̄/max)`. The centroid of a set scaled by `s`
    /// along its axis is `s` times its centroid, so this multiplies each scheduled gain by
    /// `s = max/k̄` — which is how it is computed, allocation-free. Table I's `K_P ∈ [0, 20]`
    /// with `max = 10` schedules half the gains. The fallback gains are scaled alike. Errors:
    /// a `max` that is not positive and finite (named `kp_max`, `ki_max`, `kd_max`), or an
    /// output whose range does not end above 0.
    pub fn with_output_max(mut self, max: [Option<f64>; 3]) -> Result<Self, ControlError> {
        let engine = self.system.engine();
        for (i, (m, name)) in max
            .into_iter()
            .zip(["kp_max", "ki_max", "kd_max"])
            .enumerate()
        {
            let Some(m) = m else { continue };
            if !(m > 0.0 && m.is_finite()) {
                return Err(ControlError::NonPositiveParameter { name, value: m });
            }
            let top = engine
                .outputs
                .get(self.output_index[i])
                .map_or(f64::NAN, |v| v.max);
            if !(top > 0.0 && top.is_finite()) {
                // the output's range end is what the factor divides by
                return Err(ControlError::NonPositiveParameter {
                    name: "scheduler output range maximum",
                    value: top,
                });
            }
            self.scale[i] = m / top;
        }
        self.fallback = scaled(self.fallback, self.scale);
        self.last = self.fallback;
        Ok(self)
    }

    /// The fuzzy system.
    pub fn system(&self) -> &System {
        &self.system
    }

    /// The gains for the velocity errors `e_v` (m/s) and `e_omega` (rad/s). Allocation-free and
    /// panic-free; a gain that comes out NaN, infinite or negative is replaced by the previous
    /// step's (flagged in [`Scheduled::held`]).
    pub fn schedule(&mut self, e_v: f64, e_omega: f64) -> Scheduled {
        let [iv, iw] = self.input_index;
        if let Some(x) = self.inputs.get_mut(iv) {
            *x = e_v;
        }
        if let Some(x) = self.inputs.get_mut(iw) {
            *x = e_omega;
        }
        let [ip, ii, id] = self.output_index;
        let (ok, fired) = match self.system.evaluate(&self.inputs, &mut self.outputs) {
            Ok(ev) => (
                true,
                [ip, ii, id]
                    .iter()
                    .any(|&j| ev.status().get(j) == Some(&OutputStatus::Defuzzified)),
            ),
            Err(_) => (false, false),
        };
        let read = |outputs: &[f64], i: usize| {
            outputs
                .get(i)
                .copied()
                .filter(|g| ok && g.is_finite() && *g >= 0.0)
        };
        match (
            read(&self.outputs, ip),
            read(&self.outputs, ii),
            read(&self.outputs, id),
        ) {
            (Some(kp), Some(ki), Some(kd)) => {
                self.last = scaled(Gains { kp, ki, kd }, self.scale);
                Scheduled {
                    gains: self.last,
                    held: false,
                    fired,
                }
            }
            _ => Scheduled {
                gains: self.last,
                held: true,
                fired,
            },
        }
    }

    /// Back to the state after [`new`](Self::new).
    pub fn reset(&mut self) {
        self.system.reset();
        self.last = self.fallback;
    }
}

/// The paper's scheduler (docs/control.md §2.2, Table I) built with the fuzzy crate's API, for
/// tests here and in `tests/`.
#[cfg(test)]
pub(crate) mod paper {
    use alloc::format;
    use fractrack_fuzzy::{Engine, InputVariable, OutputVariable, RuleBlock, System, Term};

    const TERMS: [&str; 5] = ["NG", "N", "Z", "P", "PG"];
    /// Table I: `[row e_v][column e_ω]` → (K_P, K_I, K_D) terms.
    const TABLE: [[(&str, &str, &str); 5]; 5] = [
        [
            ("NG", "NG", "PG"),
            ("NG", "NG", "PG"),
            ("NG", "NG", "PG"),
            ("N", "N", "P"),
            ("Z", "Z", "Z"),
        ],
        [
            ("NG", "NG", "PG"),
            ("NG", "NG", "PG"),
            ("N", "N", "P"),
            ("Z", "Z", "Z"),
            ("P", "P", "N"),
        ],
        [
            ("NG", "NG", "PG"),
            ("N", "N", "P"),
            ("Z", "Z", "Z"),
            ("P", "P", "N"),
            ("PG", "PG", "NG"),
        ],
        [
            ("N", "N", "P"),
            ("Z", "Z", "Z"),
            ("P", "P", "N"),
            ("PG", "PG", "NG"),
            ("PG", "PG", "NG"),
        ],
        [
            ("Z", "Z", "Z"),
            ("P", "P", "N"),
            ("PG", "PG", "NG"),
            ("PG", "PG", "NG"),
            ("PG", "PG", "NG"),
        ],
    ];

    fn input(name: &str, half: f64) -> InputVariable {
        let mut v = InputVariable::new(name, -2.0 * half, 2.0 * half);
        let (inf, a, b) = (f64::INFINITY, 2.0 * half, half);
        v = v.with_term(Term::from_fuzzylite("NG", "Trapezoid", &[-inf, -inf, -a, -b]).unwrap());
        v = v.with_term(Term::from_fuzzylite("N", "Triangle", &[-a, -b, 0.0]).unwrap());
        v = v.with_term(Term::from_fuzzylite("Z", "Triangle", &[-b, 0.0, b]).unwrap());
        v = v.with_term(Term::from_fuzzylite("P", "Triangle", &[0.0, b, a]).unwrap());
        v.with_term(Term::from_fuzzylite("PG", "Trapezoid", &[b, a, inf, inf]).unwrap())
    }

    fn output(name: &str, max: f64) -> OutputVariable {
        let mut v = OutputVariable::new(name, 0.0, max);
        let step = max / 4.0;
        for (i, t) in TERMS.iter().enumerate() {
            let peak = step * i as f64;
            v = v.with_term(
                Term::from_fuzzylite(t, "Triangle", &[peak - step, peak, peak + step]).unwrap(),
            );
        }
        v
    }

    pub(crate) fn system() -> System {
        system_with_max([20.0, 3.0, 0.7])
    }

    /// Table I with its output ranges `[0, max]` and the sets spread over them alike.
    pub(crate) fn system_with_max([kp, ki, kd]: [f64; 3]) -> System {
        let mut e = Engine::new("fuzzy_fopidf");
        e.inputs.push(input("e_v", 0.5));
        e.inputs.push(input("e_omega", 1.0));
        e.outputs.push(output("k_p", kp));
        e.outputs.push(output("k_i", ki));
        e.outputs.push(output("k_d", kd));
        e.rule_blocks.push(RuleBlock::mamdani("rules"));
        for (r, row) in TABLE.iter().enumerate() {
            for (c, (p, i, d)) in row.iter().enumerate() {
                let text = format!(
                    "if e_v is {} and e_omega is {} then k_p is {p} and k_i is {i} and k_d is {d}",
                    TERMS[r], TERMS[c]
                );
                e.add_rule(0, &text).unwrap();
            }
        }
        e.build().unwrap()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use fractrack_fuzzy::Term;

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() < 1e-9
    }

    #[test]
    fn zero_errors_give_table_iii() {
        let mut s = FuzzyScheduler::new(paper::system()).unwrap();
        let g = s.schedule(0.0, 0.0);
        assert!(!g.held);
        assert!(
            close(g.gains.kp, 10.0) && close(g.gains.ki, 1.5) && close(g.gains.kd, 0.35),
            "{g:?}"
        );
    }

    #[test]
    fn extreme_errors_give_the_range_ends_centroids() {
        let mut s = FuzzyScheduler::new(paper::system()).unwrap();
        // PG/PG: K_P is PG (the half triangle 15..20: centroid 15 + 2/3·5), K_D is NG (0..0.175)
        for (ev, ew) in [(1.0, 2.0), (5.0, 9.0)] {
            let g = s.schedule(ev, ew).gains;
            assert!(close(g.kp, 15.0 + 10.0 / 3.0), "{g:?}");
            assert!(close(g.ki, 2.25 + 0.5), "{g:?}");
            assert!(close(g.kd, 0.175 / 3.0), "{g:?}");
        }
        let g = s.schedule(-1.0, -2.0).gains;
        assert!(
            close(g.kp, 5.0 / 3.0) && close(g.kd, 0.7 - 0.175 / 3.0),
            "{g:?}"
        );
    }

    #[test]
    fn a_step_says_whether_a_rule_fired() {
        let mut s = FuzzyScheduler::new(paper::system()).unwrap();
        assert!(s.schedule(0.0, 0.0).fired);
        assert!(!s.schedule(f64::NAN, 0.0).fired);
        // every e_v term moved beyond |e_v| = 1.5: at e_v = 0 no rule fires, every gain is
        // its output's default (here 1.0), and the scheduler says so
        let mut e = paper::system().engine().clone();
        for t in &mut e.inputs[0].terms {
            *t = Term::from_fuzzylite(&t.name, "Triangle", &[1.5, 1.75, 2.0]).unwrap();
        }
        for o in &mut e.outputs {
            o.default_value = 1.0;
        }
        let mut idle = FuzzyScheduler::new(e.build().unwrap()).unwrap();
        let g = idle.schedule(0.0, 0.0);
        assert!(!g.fired && !g.held, "{g:?}");
        assert_eq!(
            g.gains,
            Gains {
                kp: 1.0,
                ki: 1.0,
                kd: 1.0
            }
        );
        assert!(idle.schedule(1.75, 0.0).fired);
    }

    #[test]
    fn output_max_is_table_i_with_scaled_sets() {
        let max = [7.0, 0.4, 1.3];
        let mut scaled = FuzzyScheduler::new(paper::system())
            .unwrap()
            .with_output_max(max.map(Some))
            .unwrap();
        let mut built = FuzzyScheduler::new(paper::system_with_max(max)).unwrap();
        for i in -6..=6 {
            for j in -6..=6 {
                let (ev, ew) = (f64::from(i) * 0.2, f64::from(j) * 0.4);
                let (a, b) = (scaled.schedule(ev, ew).gains, built.schedule(ev, ew).gains);
                assert!(
                    close(a.kp, b.kp) && close(a.ki, b.ki) && close(a.kd, b.kd),
                    "{a:?} {b:?}"
                );
            }
        }
        let only_kd = FuzzyScheduler::new(paper::system())
            .unwrap()
            .with_output_max([None, None, Some(0.35)])
            .unwrap()
            .schedule(0.0, 0.0)
            .gains;
        assert!(
            close(only_kd.kp, 10.0) && close(only_kd.kd, 0.175),
            "{only_kd:?}"
        );
        for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            let e = FuzzyScheduler::new(paper::system())
                .unwrap()
                .with_output_max([None, Some(bad), None])
                .unwrap_err();
            assert!(e.to_string().contains("ki_max"), "{e}");
        }
    }

    #[test]
    fn nan_input_holds_the_previous_gains() {
        let mut s = FuzzyScheduler::new(paper::system()).unwrap();
        let first = s.schedule(f64::NAN, 0.0);
        assert!(first.held);
        assert_eq!(first.gains, Gains::TABLE_III);
        let a = s.schedule(0.3, -0.7).gains;
        let b = s.schedule(0.0, f64::NAN);
        assert!(b.held);
        assert_eq!(b.gains, a);
        s.reset();
        assert_eq!(s.schedule(f64::NAN, 0.0).gains, Gains::TABLE_III);
    }

    #[test]
    fn shipped_fll_is_table_i() {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../fis/fuzzy-fopidf.fll");
        let engine = fractrack_formats::read_path(std::path::Path::new(path)).unwrap();
        let mut shipped = FuzzyScheduler::new(engine.build().unwrap()).unwrap();
        let mut table = FuzzyScheduler::new(paper::system()).unwrap();
        let mut worst: f64 = 0.0;
        for i in -12..=12 {
            for j in -12..=12 {
                let (ev, ew) = (f64::from(i) * 0.1, f64::from(j) * 0.2);
                let a = shipped.schedule(ev, ew).gains;
                let b = table.schedule(ev, ew).gains;
                for (x, y, range) in [(a.kp, b.kp, 20.0), (a.ki, b.ki, 3.0), (a.kd, b.kd, 0.7)] {
                    worst = worst.max((x - y).abs() / range);
                }
            }
        }
        // the same system, both with the exact centroid
        assert!(
            worst < 1e-12,
            "largest difference {worst} of the output range"
        );
    }

    #[test]
    fn missing_variables_are_named() {
        let names = SchedulerNames {
            kd: "kd".to_string(),
            ..SchedulerNames::default()
        };
        let err =
            FuzzyScheduler::with_names(paper::system(), &names, Gains::TABLE_III).unwrap_err();
        assert_eq!(
            err,
            ControlError::SchedulerVariableMissing {
                kind: "output",
                name: "kd".to_string()
            }
        );
    }

    #[test]
    fn a_gain_no_rule_concludes_on_is_an_error() {
        // the paper's system with the k_d conclusions dropped: k_d would never be scheduled
        let mut e = paper::system().engine().clone();
        let kd = e.output_index("k_d").unwrap();
        for block in &mut e.rule_blocks {
            for rule in &mut block.rules {
                rule.consequent.retain(|c| c.output != kd);
            }
        }
        let err = FuzzyScheduler::new(e.build().unwrap()).unwrap_err();
        assert_eq!(
            err,
            ControlError::SchedulerOutputWithoutRules {
                name: "k_d".to_string()
            }
        );
    }
}
