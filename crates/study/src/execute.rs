//! The one executor of a study's runs: in parallel on rayon's thread pool, written in run
//! order as they finish, memory bounded.
//!
//! Each run is a pure function of its [`RunSpec`] (its scenario and seed), so the records,
//! and the files, do not depend on the number of threads. Workers take the next run number
//! and send its record to the calling thread, which writes records in run order; a worker
//! waits rather than run more than [`WINDOW_PER_THREAD`] × threads runs ahead of the last
//! one written, so at most that many records are held, however many runs the study has. A
//! run that panics is recorded as `failed` with the panic's message, and the study goes on. A
//! run whose outputs cannot be written ([`StudyError::RunOutput`]) stops the study with that
//! error: it and every later run go unrecorded, so the directory holds a prefix that
//! `--resume` completes.

use std::collections::BTreeMap;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::{Condvar, Mutex, mpsc};

use crate::error::StudyError;
use crate::output::Writer;
use crate::plan::{Plan, RunSpec};
pub use crate::record::Counts;
use crate::record::RunRecord;
use fractrack_results::study::Status;

/// What one run gives the study's writer: its record, `None` when a cancel flag interrupted
/// it (not recorded), or an error that stops the study (its outputs could not be written).
pub type RunResult = Result<Option<RunRecord>, StudyError>;

/// How many runs per thread may be ahead of the last one written.
pub const WINDOW_PER_THREAD: usize = 8;

/// How a study's execution ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StudyTermination {
    /// every pending run was run and written
    Finished,
    /// a cancel flag stopped it: the runs written form a prefix of the pending ones (the
    /// interrupted runs are not recorded), so `--resume` continues it
    Interrupted,
}

struct Progress {
    taken: usize,
    written: usize,
    stop: bool,
}

/// Runs the writer's pending runs with `run_one` on the current rayon pool, writing each
/// record in run order; `on_written` is called after each run is written (for a progress
/// bar). A run for which `run_one` gives `Ok(None)` (interrupted) stops the study, and one
/// for which it gives an error stops it with that error: it and every later run go
/// unwritten. Returns the counts of the runs written now and how it ended.
///
/// The writing happens on a thread of its own (not one of the pool's), so that the pool's
/// threads all run simulations and a pool of one thread cannot wait for itself.
pub fn execute<F>(
    plan: &Plan,
    writer: &mut Writer<'_>,
    run_one: F,
    mut on_written: impl FnMut(&RunRecord) + Send,
) -> Result<(Counts, StudyTermination), StudyError>
where
    F: Fn(&RunSpec) -> RunResult + Sync,
{
    let total = usize::try_from(writer.pending()).unwrap_or(usize::MAX);
    let first = writer.pending_run(0);
    let step = if total > 1 {
        writer.pending_run(1) - first
    } else {
        1
    };
    let threads = rayon::current_num_threads().max(1);
    let window = WINDOW_PER_THREAD * threads;
    let state = Mutex::new(Progress {
        taken: 0,
        written: 0,
        stop: false,
    });
    let turn = Condvar::new();
    let (tx, rx) = mpsc::channel::<(usize, RunResult)>();
    std::thread::scope(|threads_scope| {
        let (state, turn) = (&state, &turn);
        let writing = threads_scope.spawn(move || {
            let mut counts = Counts::default();
            let mut result = Ok(());
            let mut termination = StudyTermination::Finished;
            let mut waiting: BTreeMap<usize, RunResult> = BTreeMap::new();
            let mut next = 0;
            for (i, record) in rx.iter() {
                waiting.insert(i, record);
                while let Some(record) = waiting.remove(&next) {
                    let going = result.is_ok() && termination == StudyTermination::Finished;
                    match record {
                        Ok(Some(record)) if going => {
                            result = writer.write(&record);
                            counts.add(record.status);
                            on_written(&record);
                        }
                        Ok(None) if going => termination = StudyTermination::Interrupted,
                        Err(e) if going => result = Err(e),
                        _ => {}
                    }
                    next += 1;
                    let mut g = state.lock().unwrap_or_else(|e| e.into_inner());
                    g.written = next;
                    g.stop |= result.is_err() || termination == StudyTermination::Interrupted;
                    turn.notify_all();
                }
            }
            result.map(|()| (counts, termination))
        });
        rayon::scope(|scope| {
            for _ in 0..threads.min(total) {
                let tx = tx.clone();
                let run_one = &run_one;
                scope.spawn(move |_| {
                    loop {
                        let i = {
                            let mut g = state.lock().unwrap_or_else(|e| e.into_inner());
                            while !g.stop && g.taken < total && g.taken >= g.written + window {
                                g = turn.wait(g).unwrap_or_else(|e| e.into_inner());
                            }
                            if g.stop || g.taken >= total {
                                break;
                            }
                            g.taken += 1;
                            g.taken - 1
                        };
                        let record = one(plan, first + i as u64 * step, run_one);
                        if tx.send((i, record)).is_err() {
                            break;
                        }
                    }
                });
            }
        });
        drop(tx);
        writing.join().unwrap_or(Err(StudyError::WriterPanicked))
    })
}

/// One run, a panic turned into a `failed` record.
fn one<F>(plan: &Plan, run: u64, run_one: &F) -> RunResult
where
    F: Fn(&RunSpec) -> RunResult + Sync,
{
    let failed = |message: String| {
        Ok(Some(RunRecord {
            run,
            status: Status::Failed,
            metrics: Vec::new(),
            message,
            scheduler_idle: false,
            gain_warnings: Vec::new(),
        }))
    };
    let Some(spec) = plan.run(run) else {
        return failed(format!("run {run} is not in the study"));
    };
    match catch_unwind(AssertUnwindSafe(|| run_one(&spec))) {
        Ok(r) => r,
        Err(p) => {
            let what = p
                .downcast_ref::<&str>()
                .map(|s| (*s).to_owned())
                .or_else(|| p.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "unknown".to_owned());
            failed(format!("the run panicked: {what}"))
        }
    }
}
