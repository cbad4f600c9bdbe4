//! The worker threads of a study or a tuning: one pool, sized once.
//!
//! A study's files do not depend on the number of threads (docs/studies.md §4), so more
//! threads than the machine has cores only cost memory and switching. The bound on the
//! number of threads is therefore the machine's cores ([`cores`],
//! [`std::thread::available_parallelism`]): a request beyond it, by `--threads N` or by the
//! `RAYON_NUM_THREADS` variable that rayon reads when `--threads` is not given, is clamped to
//! it, and the pool says so ([`WorkerPool::clamped_from`], [`WorkerPool::requested_by`]) for
//! the front-end to tell the user. No request starts more threads than there are cores.

use crate::error::StudyError;

/// The variable rayon sizes its pools by when no number is given.
pub const THREADS_VARIABLE: &str = "RAYON_NUM_THREADS";

/// A rayon pool for a study's runs.
#[derive(Debug)]
pub struct WorkerPool {
    /// the pool
    pub pool: rayon::ThreadPool,
    /// its number of threads
    pub threads: usize,
    /// the number requested, when it was more than the machine's cores and so clamped
    pub clamped_from: Option<usize>,
    /// who asked for [`WorkerPool::clamped_from`]: `--threads` or [`THREADS_VARIABLE`]
    pub requested_by: &'static str,
}

/// The machine's cores (1 when the system cannot say).
pub fn cores() -> usize {
    std::thread::available_parallelism().map_or(1, usize::from)
}

/// The number of threads to start (`None`: one per core) for `requested` (`--threads`) or,
/// without it, the value of [`THREADS_VARIABLE`] (`variable`; unset, empty, `0` or not a
/// number mean one per core, as rayon reads it), at most `cores`; with the number asked for
/// when it was clamped, and who asked. `--threads 0` is an error naming the value.
fn thread_count(
    requested: Option<usize>,
    variable: Option<&str>,
    cores: usize,
) -> Result<(Option<usize>, Option<usize>, &'static str), StudyError> {
    let (asked, by) = match requested {
        Some(0) => {
            return Err(StudyError::Threads {
                value: 0,
                message: "must be at least 1".to_owned(),
            });
        }
        Some(n) => (Some(n), "--threads"),
        None => (
            variable
                .and_then(|v| v.trim().parse::<usize>().ok())
                .filter(|&n| n > 0),
            THREADS_VARIABLE,
        ),
    };
    Ok(match asked {
        Some(n) if n > cores => (Some(cores), Some(n), by),
        Some(n) => (Some(n), None, by),
        None => (Some(cores), None, by),
    })
}

/// A pool of `requested` threads (`None`: [`THREADS_VARIABLE`], else one per core), at most
/// one per core; 0 is an error naming the value.
pub fn worker_pool(requested: Option<usize>) -> Result<WorkerPool, StudyError> {
    let variable = std::env::var(THREADS_VARIABLE).ok();
    let (threads, clamped_from, requested_by) =
        thread_count(requested, variable.as_deref(), cores())?;
    let mut b = rayon::ThreadPoolBuilder::new();
    if let Some(n) = threads {
        b = b.num_threads(n);
    }
    let pool = b.build().map_err(|e| StudyError::Threads {
        value: threads.unwrap_or(0),
        message: format!("cannot start the worker threads: {e}"),
    })?;
    Ok(WorkerPool {
        threads: pool.current_num_threads(),
        pool,
        clamped_from,
        requested_by,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn zero_is_refused_and_too_many_are_clamped_to_the_cores() {
        let e = worker_pool(Some(0)).unwrap_err().to_string();
        assert!(e.contains("--threads 0") && e.contains("at least 1"), "{e}");
        let p = worker_pool(Some(100_000)).unwrap();
        assert_eq!(p.threads, cores());
        assert_eq!(
            (p.clamped_from, p.requested_by),
            (Some(100_000), "--threads")
        );
        let one = worker_pool(Some(1)).unwrap();
        assert_eq!((one.threads, one.clamped_from), (1, None));
    }

    #[test]
    fn the_variable_is_bounded_by_the_cores_too() {
        let v = THREADS_VARIABLE;
        assert_eq!(
            thread_count(None, Some("100000"), 2).unwrap(),
            (Some(2), Some(100_000), v)
        );
        assert_eq!(
            thread_count(None, Some("1"), 2).unwrap(),
            (Some(1), None, v)
        );
        for unset in [None, Some(""), Some("0"), Some("many"), Some("-3")] {
            assert_eq!(thread_count(None, unset, 4).unwrap(), (Some(4), None, v));
        }
        // --threads wins over the variable
        assert_eq!(
            thread_count(Some(3), Some("100000"), 8).unwrap(),
            (Some(3), None, "--threads")
        );
    }
}
