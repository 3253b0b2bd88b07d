//! The worker threads a command renders on.

use crate::Failure;
use illume_scene::InputError;

/// Runs `f` on a pool of `threads` workers, or on the global pool.
pub fn with_threads<T: Send>(threads: Option<usize>, f: impl FnOnce() -> T + Send) -> Result<T, Failure> {
    match threads {
        None => Ok(f()),
        Some(0) => Err(InputError::at_key("--threads", "must be at least 1").into()),
        Some(n) if n > max_threads() => Err(InputError::at_key(
            "--threads",
            format!("must be at most {} (4 × the {} cores), not {n}", max_threads(), max_threads() / 4),
        )
        .into()),
        Some(n) => {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(n)
                .stack_size(illume_raster::THREAD_STACK)
                .build()
                .map_err(|e| Failure::Other(format!("cannot start {n} threads: {e}")))?;
            Ok(pool.install(f))
        }
    }
}

/// The most worker threads `--threads` may ask for: 4 × the cores (threads beyond the cores
/// only wait, and thousands of them exhaust the system).
pub fn max_threads() -> usize {
    4 * std::thread::available_parallelism().map_or(1, |n| n.get())
}

/// Gives rayon's global pool (the default `--threads`) workers stacks of
/// [`illume_raster::THREAD_STACK`]; called first thing in `main`, before anything starts the
/// pool.
pub fn init_global_pool() {
    // Fails only if the pool is already running, which then keeps its stacks.
    let _ = rayon::ThreadPoolBuilder::new().stack_size(illume_raster::THREAD_STACK).build_global();
}
