//! The worker threads a command renders on.

use crate::Failure;
use illume_scene::InputError;

/// Runs `f` on a pool of `threads` workers, or on the global pool.
pub fn with_threads<T: Send>(threads: Option<usize>, f: impl FnOnce() -> T + Send) -> Result<T, Failure> {
    match threads {
        None => Ok(f()),
        Some(0) => Err(InputError::at_key("--threads", "must be at least 1").into()),
        Some(n) => {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(n)
                .build()
                .map_err(|e| Failure::Other(format!("cannot start {n} threads: {e}")))?;
            Ok(pool.install(f))
        }
    }
}
