//! A trajectory sampled once on a run's time grid and shared by every run that needs the same
//! samples (a study's runs of one trajectory: docs/studies.md).
//!
//! The executor samples the reference at `t_k = k · dt`, `k = 0 … n` (a product, never
//! accumulated; [`crate::run`]). Those `n + 1` samples depend only on the trajectory, `dt` and
//! `n`, so a [`TrajectoryTable`] computes them once — `table[k] = trajectory.sample(k as f64 *
//! dt)`, the executor's own expression, so a looked-up sample is bit for bit the one the
//! trajectory would give — and every run with the same three shares them read-only. Any
//! other time (not on the grid, or beyond it) is sampled from the trajectory itself.
//!
//! [`TrajectoryTables`] keeps the most recent tables of whoever owns it — a study's runner, a
//! tuning, `fractrack paper` — (at most [`MAX_SHARED_SAMPLES`] samples in all, each table at
//! most [`MAX_TABLE_SAMPLES`]: bounded memory whatever the number of runs), so the runs it
//! hands it to, on any thread, find the table the first of them made; it goes when its owner
//! is done. A run without one tabulates its own.
//!
//! # Example
//! ```
//! use fractrack_control::trajectory::{AnyTrajectory, Lemniscate, Trajectory};
//! use fractrack_sim::trajectory_table::TrajectoryTables;
//! let lemniscate = AnyTrajectory::Lemniscate(Lemniscate::default());
//! let tables = TrajectoryTables::new();
//! let table = tables.get(&lemniscate, 0.001, 50_000);
//! let t = 1234.0 * 0.001;
//! assert_eq!(table.sample(t), lemniscate.sample(t)); // from the table
//! assert_eq!(table.sample(0.0005), lemniscate.sample(0.0005)); // off the grid: computed
//! ```

use std::cell::Cell;
use std::sync::{Arc, Mutex};

use fractrack_control::trajectory::{AnyTrajectory, Reference, Trajectory};

/// The most samples a [`TrajectoryTables`] keeps in all its tables together (72 bytes
/// each: 18.9 MB; the oldest tables are dropped first). Five 50 s runs at 1 ms fit.
pub const MAX_SHARED_SAMPLES: usize = 1 << 18;

/// The most samples a shared table holds (`n + 1`; 9.4 MB): a longer run samples its
/// trajectory directly.
pub const MAX_TABLE_SAMPLES: usize = 1 << 17;

/// A trajectory with its samples on the grid `t_k = k · dt`, `k = 0 … n` (see the module
/// docs). Cloning shares the samples.
#[derive(Debug, Clone)]
pub struct TrajectoryTable {
    trajectory: AnyTrajectory,
    dt: f64,
    samples: Arc<[Reference]>,
    /// the grid index after the last one looked up: the executor asks for `t_0, t_1, …` in
    /// order, so the next time is checked first, without a division
    next: Cell<usize>,
}

/// The recent tables of a study (or a tuning, a comparison), most recent last: shared by the
/// runs it is handed to, dropped with it.
#[derive(Debug, Default)]
pub struct TrajectoryTables {
    tables: Mutex<Vec<TrajectoryTable>>,
}

impl TrajectoryTable {
    /// The samples of `trajectory` at `k · dt`, `k = 0 … steps` (none if there would be more
    /// than [`MAX_TABLE_SAMPLES`], or `dt` is not positive and finite).
    pub fn new(trajectory: &AnyTrajectory, dt: f64, steps: usize) -> Self {
        let samples: Arc<[Reference]> = if dt > 0.0 && dt.is_finite() && steps < MAX_TABLE_SAMPLES {
            (0..=steps)
                .map(|k| trajectory.sample(k as f64 * dt))
                .collect()
        } else {
            Arc::new([])
        };
        Self {
            trajectory: trajectory.clone(),
            dt,
            samples,
            next: Cell::new(0),
        }
    }

    /// A clone that shares the samples, looking up from `t_0` again.
    fn fresh(&self) -> Self {
        let t = self.clone();
        t.next.set(0);
        t
    }

    /// The trajectory.
    pub fn trajectory(&self) -> &AnyTrajectory {
        &self.trajectory
    }

    /// Number of tabulated samples (`n + 1`, or 0 for a run too long to tabulate).
    pub fn len(&self) -> usize {
        self.samples.len()
    }

    /// Whether nothing is tabulated.
    pub fn is_empty(&self) -> bool {
        self.samples.is_empty()
    }
}

impl TrajectoryTables {
    /// No table yet.
    pub fn new() -> Self {
        Self::default()
    }

    /// [`TrajectoryTable::new`], shared: the table of an earlier call with the same
    /// trajectory, `dt` and `steps` if it still keeps it (it keeps the most recent ones,
    /// [`MAX_SHARED_SAMPLES`] samples in all), else a new one, which it keeps.
    pub fn get(&self, trajectory: &AnyTrajectory, dt: f64, steps: usize) -> TrajectoryTable {
        let matches = |t: &TrajectoryTable| {
            t.dt.to_bits() == dt.to_bits()
                && t.samples.len() == steps + 1
                && t.trajectory == *trajectory
        };
        if steps >= MAX_TABLE_SAMPLES {
            return TrajectoryTable::new(trajectory, dt, steps);
        }
        // a poisoned lock only means another thread panicked while holding it: the tables
        // are whole (they are pushed and removed whole), so go on with them
        let lock = || self.tables.lock().unwrap_or_else(|e| e.into_inner());
        if let Some(t) = lock().iter().find(|t| matches(t)) {
            return t.fresh();
        }
        // computed outside the lock; a thread that raced us made the same samples
        let table = TrajectoryTable::new(trajectory, dt, steps);
        let mut tables = lock();
        if let Some(t) = tables.iter().find(|t| matches(t)) {
            return t.fresh();
        }
        while !tables.is_empty()
            && tables.iter().map(TrajectoryTable::len).sum::<usize>() + table.len()
                > MAX_SHARED_SAMPLES
        {
            tables.remove(0);
        }
        tables.push(table.clone());
        table
    }
}

impl Trajectory for TrajectoryTable {
    /// The tabulated sample when `t` is exactly a grid time `k as f64 * dt`, else the
    /// trajectory's own.
    #[inline]
    fn sample(&self, t: f64) -> Reference {
        let next = self.next.get();
        let k = if next as f64 * self.dt == t {
            next
        } else {
            let k = libm::round(t / self.dt);
            if !(k >= 0.0 && k < self.samples.len() as f64 && k * self.dt == t) {
                return self.trajectory.sample(t);
            }
            k as usize
        };
        match self.samples.get(k) {
            Some(r) => {
                self.next.set(k + 1);
                *r
            }
            None => self.trajectory.sample(t),
        }
    }
    fn default_duration(&self) -> f64 {
        self.trajectory.default_duration()
    }
    fn name(&self) -> &'static str {
        self.trajectory.name()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use fractrack_control::trajectory::{Circle, Lemniscate, Sinusoid};

    /// Every grid sample is the trajectory's, bit for bit; off-grid and beyond-grid times too.
    #[test]
    fn samples_are_the_trajectorys() {
        for (tr, dt, n) in [
            (
                AnyTrajectory::Lemniscate(Lemniscate::default()),
                0.001,
                50_000,
            ),
            (AnyTrajectory::Circle(Circle::default()), 0.003, 7_000),
            (AnyTrajectory::Sinusoid(Sinusoid), 0.01, 2_000),
        ] {
            let table = TrajectoryTable::new(&tr, dt, n);
            assert_eq!(table.len(), n + 1);
            for k in 0..=n + 10 {
                let t = k as f64 * dt;
                assert_eq!(table.sample(t), tr.sample(t), "{k}");
            }
            // out of order, repeated, off the grid: still the trajectory's
            for k in [7, 7, 3, n, 0, n + 1, 5] {
                let t = k as f64 * dt;
                assert_eq!(table.sample(t), tr.sample(t), "{k}");
            }
            for t in [0.5 * dt, -dt, 1e300, f64::NAN] {
                let (a, b) = (table.sample(t), tr.sample(t));
                assert!(a == b || (a.x.is_nan() && b.x.is_nan()), "{t}");
            }
            assert_eq!(table.name(), tr.name());
            assert_eq!(table.default_duration(), tr.default_duration());
        }
    }

    #[test]
    fn shared_tables_are_shared_and_bounded() {
        let tr = AnyTrajectory::Circle(Circle::new(0.3, 0.7).unwrap());
        let tables = TrajectoryTables::new();
        let a = tables.get(&tr, 0.002, 1_000);
        let b = tables.get(&tr, 0.002, 1_000);
        assert!(Arc::ptr_eq(&a.samples, &b.samples));
        // another dt, n or trajectory is another table
        let c = tables.get(&tr, 0.001, 1_000);
        let d = tables.get(&tr, 0.002, 999);
        assert!(!Arc::ptr_eq(&a.samples, &c.samples) && d.len() == 1_000);
        // too long a run is not tabulated, and still samples right
        let long = tables.get(&tr, 0.001, MAX_TABLE_SAMPLES);
        assert!(long.is_empty());
        assert_eq!(long.sample(0.25), tr.sample(0.25));
        let kept = || -> usize {
            tables
                .tables
                .lock()
                .unwrap()
                .iter()
                .map(TrajectoryTable::len)
                .sum()
        };
        assert!(kept() <= MAX_SHARED_SAMPLES);
        // filling the store drops old tables and stays bounded
        for i in 0..3 {
            let big = tables.get(&tr, 0.004 + f64::from(i) * 1e-4, 100_000);
            assert_eq!(big.len(), 100_001);
            assert!(kept() <= MAX_SHARED_SAMPLES, "{}", kept());
        }
        assert!(TrajectoryTable::new(&tr, f64::NAN, 10).is_empty());
        // another owner's tables are its own
        let other = TrajectoryTables::new();
        assert!(!Arc::ptr_eq(
            &other.get(&tr, 0.002, 1_000).samples,
            &a.samples
        ));
    }
}
