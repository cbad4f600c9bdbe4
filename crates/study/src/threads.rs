//! The worker threads of a study or a tuning: one pool, sized once.
//!
//! A study's files do not depend on the number of threads (docs/studies.md §4), so more
//! threads than the machine has cores only cost memory and switching: a request beyond
//! [`std::thread::available_parallelism`] is clamped to it, and the pool says so
//! ([`WorkerPool::clamped_from`]) for the front-end to tell the user.

use crate::error::StudyError;

/// A rayon pool for a study's runs.
#[derive(Debug)]
pub struct WorkerPool {
    /// the pool
    pub pool: rayon::ThreadPool,
    /// its number of threads
    pub threads: usize,
    /// the number requested, when it was more than the machine's cores and so clamped
    pub clamped_from: Option<usize>,
}

/// The machine's cores (1 when the system cannot say).
pub fn cores() -> usize {
    std::thread::available_parallelism().map_or(1, usize::from)
}

/// A pool of `requested` threads (`None`: `RAYON_NUM_THREADS`, else one per core), at most
/// one per core; 0 is an error naming the value.
pub fn worker_pool(requested: Option<usize>) -> Result<WorkerPool, StudyError> {
    let cores = cores();
    let (threads, clamped_from) = match requested {
        Some(0) => {
            return Err(StudyError::Threads {
                value: 0,
                message: "must be at least 1".to_owned(),
            });
        }
        Some(n) if n > cores => (Some(cores), Some(n)),
        Some(n) => (Some(n), None),
        None => (None, None),
    };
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
        assert_eq!(p.clamped_from, Some(100_000));
        let one = worker_pool(Some(1)).unwrap();
        assert_eq!((one.threads, one.clamped_from), (1, None));
    }
}
