//! Observers: what the executor hands every sample to (argmin's pattern), each with an
//! [`ObserverMode`] saying which samples it sees. The CLI plugs in a [`CsvWriter`]; tests plug
//! in a [`Recorder`] or nothing; metrics plug in their own.

use std::io::Write;

use crate::error::SimError;
use crate::metrics::MetricsAccumulator;
use crate::sample::Sample;
use crate::signal::value;
use fractrack_results::metric::Metrics;
use fractrack_results::signal::{Series, Signal};

/// Something that watches a run sample by sample.
pub trait Observer {
    /// Called once per sample `k = 0 … n`, in order.
    fn observe(&mut self, sample: &Sample) -> Result<(), SimError>;
    /// Called once after the last sample of a run: a successful one, or one stopped by
    /// divergence (so that the observer can write what it has).
    fn finish(&mut self) -> Result<(), SimError> {
        Ok(())
    }
}

impl<O: Observer + ?Sized> Observer for &mut O {
    #[inline]
    fn observe(&mut self, sample: &Sample) -> Result<(), SimError> {
        (**self).observe(sample)
    }
    fn finish(&mut self) -> Result<(), SimError> {
        (**self).finish()
    }
}

/// Keeps every sample in memory (tests, small runs).
#[derive(Debug, Clone, Default)]
pub struct Recorder {
    /// the samples, in order
    pub samples: Vec<Sample>,
}

impl Observer for Recorder {
    fn observe(&mut self, sample: &Sample) -> Result<(), SimError> {
        self.samples.push(*sample);
        Ok(())
    }
}

/// Which samples an observer is handed (argmin's observer modes). The one decimation of the
/// executor: an observer itself sees only the samples its mode lets through.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ObserverMode {
    /// every sample
    #[default]
    Always,
    /// the samples with `k % n == 0`, and always the last (`Every(0)` and `Every(1)` are
    /// every sample)
    Every(usize),
    /// none (the observer is only told that the run finished)
    Never,
}

impl ObserverMode {
    /// Whether the sample `k` (the last one if `last`) goes to the observer.
    #[inline]
    pub fn admits(self, k: usize, last: bool) -> bool {
        match self {
            ObserverMode::Always => true,
            ObserverMode::Every(n) => n <= 1 || k.is_multiple_of(n) || last,
            ObserverMode::Never => false,
        }
    }
}

/// An observer with its [`ObserverMode`]: hands on the samples the mode admits, and every
/// `finish`.
#[derive(Debug)]
pub struct Moded<O> {
    /// the observer
    pub inner: O,
    /// which samples it sees
    pub mode: ObserverMode,
}

impl<O: Observer> Observer for Moded<O> {
    #[inline]
    fn observe(&mut self, sample: &Sample) -> Result<(), SimError> {
        if self.mode.admits(sample.k, sample.last) {
            self.inner.observe(sample)
        } else {
            Ok(())
        }
    }
    fn finish(&mut self) -> Result<(), SimError> {
        self.inner.finish()
    }
}

/// Writes the header, then one CSV row per sample it is handed — the values of its
/// [`Signal`]s, in order ([`CLOSED_LOOP_SIGNALS`](fractrack_results::signal::CLOSED_LOOP_SIGNALS) or
/// [`OPEN_LOOP_SIGNALS`](fractrack_results::signal::OPEN_LOOP_SIGNALS)) —
/// numbers in Rust's shortest round-trip form, so a re-run is byte-identical. Decimate with
/// [`ObserverMode::Every`].
#[derive(Debug)]
pub struct CsvWriter<W: Write> {
    out: W,
    signals: &'static [Signal],
    header_written: bool,
    rows: usize,
    line: Vec<u8>,
}

impl<W: Write> CsvWriter<W> {
    /// A writer of the columns `signals`.
    pub fn new(out: W, signals: &'static [Signal]) -> Self {
        Self {
            out,
            signals,
            header_written: false,
            rows: 0,
            line: Vec::with_capacity(512),
        }
    }

    /// The columns.
    pub fn signals(&self) -> &'static [Signal] {
        self.signals
    }

    /// Number of data rows written so far.
    pub fn rows(&self) -> usize {
        self.rows
    }

    /// The underlying writer.
    pub fn into_inner(self) -> W {
        self.out
    }

    fn header(&mut self) -> Result<(), SimError> {
        let line = &mut self.line;
        line.clear();
        for (i, sig) in self.signals.iter().enumerate() {
            if i > 0 {
                line.push(b',');
            }
            line.extend_from_slice(sig.name.as_bytes());
        }
        line.push(b'\n');
        self.out.write_all(line)?;
        self.header_written = true;
        Ok(())
    }
}

impl<W: Write> Observer for CsvWriter<W> {
    fn observe(&mut self, s: &Sample) -> Result<(), SimError> {
        if !self.header_written {
            self.header()?;
        }
        // one row in a reused buffer, one write
        let line = &mut self.line;
        line.clear();
        let mut buf = ryu::Buffer::new();
        for (i, sig) in self.signals.iter().enumerate() {
            if i > 0 {
                line.push(b',');
            }
            line.extend_from_slice(format_number(&mut buf, value(sig, s)).as_bytes());
        }
        line.push(b'\n');
        self.out.write_all(line)?;
        self.rows += 1;
        Ok(())
    }

    fn finish(&mut self) -> Result<(), SimError> {
        if !self.header_written {
            self.header()?;
        }
        self.out.flush()?;
        Ok(())
    }
}

/// Accumulates the metrics of a run (docs/scenarios.md §4) from its samples: the true position error
/// `e` of the tracked point, the true heading error and the commanded torques. Samples without
/// a reference are skipped (an open-loop run without a trajectory has no metrics).
#[derive(Debug, Clone, PartialEq)]
pub struct MetricsObserver {
    acc: MetricsAccumulator,
}

impl MetricsObserver {
    /// For a run of `n` control steps of `dt` seconds (errors name `dt` or `n`).
    pub fn new(dt: f64, n: usize) -> Result<Self, SimError> {
        Ok(Self {
            acc: MetricsAccumulator::new(dt, n)?,
        })
    }

    /// The metrics over the samples seen so far (`None` before the first one with a
    /// reference); for a run that stopped early they cover the samples it has.
    pub fn metrics(&self) -> Option<Metrics> {
        self.acc.finish()
    }

    /// Whether every planned sample was seen.
    pub fn is_complete(&self) -> bool {
        self.acc.is_complete()
    }

    /// The accumulator.
    pub fn accumulator(&self) -> &MetricsAccumulator {
        &self.acc
    }
}

impl Observer for MetricsObserver {
    fn observe(&mut self, s: &Sample) -> Result<(), SimError> {
        if let (Some(e), Some(e_phi)) = (s.e, s.heading_error()) {
            self.acc.push(e, e_phi, s.torques);
        }
        Ok(())
    }
}

/// Counts, over a run, the samples at which a gain scheduler ran and those at which one of its
/// rules fired ([`fractrack_control::Scheduled::fired`]). A scheduled controller whose rules
/// never fire gives constant gains — a fixed PID in disguise — which [`Self::idle`] reports
/// (and `metrics.json` flags as `"scheduler_idle": true`, docs/scenarios.md §4).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct SchedulerActivity {
    /// samples whose controller has a gain scheduler
    pub scheduled: usize,
    /// of those, the samples at which a rule of the scheduler fired
    pub fired: usize,
}

impl SchedulerActivity {
    /// Whether the run had a scheduler and none of its rules ever fired.
    pub fn idle(&self) -> bool {
        self.scheduled > 0 && self.fired == 0
    }
}

impl Observer for SchedulerActivity {
    fn observe(&mut self, s: &Sample) -> Result<(), SimError> {
        let fired = s
            .telemetry
            .as_ref()
            .and_then(|t| t.control.as_ref())
            .and_then(|c| c.inner.scheduler_fired);
        if let Some(fired) = fired {
            self.scheduled += 1;
            self.fired += usize::from(fired);
        }
        Ok(())
    }
}

/// Writes `v` in the shortest form that parses back to the same `f64` (Ryū): plain decimals
/// for moderate magnitudes (`0.5`, `12.25`, `0.001`; integers without `.0`: `0`, `-3`),
/// scientific notation otherwise (`1.5e-8`, `3e20`); `NaN`, `inf`, `-inf` for the non-finite.
pub fn write_number<W: Write>(out: &mut W, v: f64) -> std::io::Result<()> {
    let mut buf = ryu::Buffer::new();
    out.write_all(format_number(&mut buf, v).as_bytes())
}

/// [`write_number`] into a Ryū buffer, returning the text.
pub fn format_number(buf: &mut ryu::Buffer, v: f64) -> &str {
    if v.is_nan() {
        return "NaN";
    }
    if v.is_infinite() {
        return if v > 0.0 { "inf" } else { "-inf" };
    }
    let s = buf.format_finite(v);
    s.strip_suffix(".0").unwrap_or(s)
}

/// Records a [`Series`] of the given signals in memory, one row per sample it is handed
/// (plug it in with [`ObserverMode::Every`](ObserverMode::Every) to
/// decimate).
#[derive(Debug, Clone, Default)]
pub struct SeriesRecorder {
    /// what has been recorded
    pub series: Series,
}

impl SeriesRecorder {
    /// A recorder of `signals`.
    pub fn new(signals: &[Signal]) -> Self {
        Self {
            series: Series::new(signals),
        }
    }
}

impl Observer for SeriesRecorder {
    fn observe(&mut self, s: &Sample) -> Result<(), SimError> {
        self.series.push_row(|sig| value(sig, s));
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_round_trip_in_short_form() {
        for v in [
            0.0, -0.0, 0.1, 1.0, -2.5e-8, 1e-300, 3.0e20, 12345.678, 1e-5, 9.99e-6,
        ] {
            let mut buf = Vec::new();
            write_number(&mut buf, v).unwrap();
            let s = String::from_utf8(buf).unwrap();
            assert!(s.len() <= 24, "{s}");
            assert_eq!(s.parse::<f64>().unwrap().to_bits(), v.to_bits(), "{s}");
        }
        let text = |v: f64| {
            let mut b = ryu::Buffer::new();
            format_number(&mut b, v).to_owned()
        };
        assert_eq!(text(0.0), "0");
        assert_eq!(text(-3.0), "-3");
        assert_eq!(text(0.5), "0.5");
        assert_eq!(text(1.5e-8), "1.5e-8");
        assert_eq!(text(f64::NAN), "NaN");
        assert_eq!(text(f64::NEG_INFINITY), "-inf");
        assert_eq!(text(6.123233995736766e-17), "6.123233995736766e-17");
    }

    proptest::proptest! {
        #[test]
        fn every_finite_number_round_trips(bits in proptest::prelude::any::<u64>()) {
            let v = f64::from_bits(bits);
            let mut b = ryu::Buffer::new();
            let s = format_number(&mut b, v);
            if v.is_finite() {
                proptest::prop_assert_eq!(s.parse::<f64>().unwrap().to_bits(), v.to_bits());
                proptest::prop_assert!(s.len() <= 24);
            }
        }
    }
}
