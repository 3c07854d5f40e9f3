//! The worker threads of a parallel study.

use anyhow::anyhow;

use crate::error::Error;

/// A pool of `jobs` worker threads, one per core for `None`.
pub fn pool(jobs: Option<usize>) -> Result<rayon::ThreadPool, Error> {
    rayon::ThreadPoolBuilder::new()
        .num_threads(jobs.unwrap_or(0))
        .build()
        .map_err(|e| Error::Run(anyhow!("cannot start the worker threads: {e}")))
}
