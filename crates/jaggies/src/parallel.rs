//! Running work on a chosen number of threads: a thread count is part of every long operation's
//! options, and the result never depends on it (every parallel reduction in the library is
//! deterministic).

use crate::error::Error;

/// The cores this process may use (1 if the system will not say).
pub fn cores() -> usize {
    std::thread::available_parallelism().map_or(1, |c| c.get())
}

/// The most threads an operation takes, `max(256, 4 × cores)`: more only cost time to start
/// (100,000 took minutes and then aborted).
pub fn max_threads() -> usize {
    (4 * cores()).max(256)
}

/// Runs `work` on the current rayon pool (`None`: all cores, unless the caller chose a pool), or
/// on a new pool of exactly `threads` threads; [`Error::InvalidArgument`] named `threads` for 0 or
/// more than [`max_threads`]. Front ends use it to run a whole command on the user's thread count.
///
/// ```
/// use jaggies::parallel::with_threads;
///
/// assert_eq!(with_threads(Some(2), rayon_threads).unwrap(), 2);
/// assert!(with_threads(Some(0), rayon_threads).is_err());
/// # fn rayon_threads() -> usize { rayon::current_num_threads() }
/// ```
pub fn with_threads<T: Send>(threads: Option<usize>, work: impl FnOnce() -> T + Send) -> Result<T, Error> {
    match threads {
        None => Ok(work()),
        Some(0) => Err(Error::InvalidArgument { name: "threads", message: "must be at least 1".into() }),
        Some(t) if t > max_threads() => Err(Error::InvalidArgument {
            name: "threads",
            message: format!("{t} is too many: at most {} (this machine has {} cores)", max_threads(), cores()),
        }),
        Some(t) => {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(t)
                .build()
                .map_err(|e| Error::System(format!("cannot start {t} threads: {e}")))?;
            Ok(pool.install(work))
        }
    }
}
