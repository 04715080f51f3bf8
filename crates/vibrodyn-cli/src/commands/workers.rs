//! The worker threads of the commands that run independent steady states in parallel.

use crate::error::CliError;

/// A rayon pool of `threads` workers (None: one per core), or the error that names `--threads`.
pub(crate) fn worker_pool(threads: Option<u64>) -> Result<rayon::ThreadPool, CliError> {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads.map_or(0, |n| n as usize))
        .build()
        .map_err(|e| CliError::Argument {
            flag: "threads",
            rule: format!("cannot start the worker threads: {e}"),
        })
}
