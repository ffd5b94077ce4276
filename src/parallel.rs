//! The thread pool batches run on, and the interruption check every long computation makes.
//!
//! **Fork.** rayon's global pool is built once per process; after `fork()` the child inherits
//! the pool's bookkeeping but not its threads, so a batch that hands work to it waits forever.
//! denavit therefore never uses the global pool: [`install`] runs a parallel computation in a
//! pool that belongs to the current process id, and builds a fresh one in a forked child (the
//! parent's pool is leaked in the child, never dropped: its threads do not exist there).
//!
//! **Interruption.** A long computation calls [`Interrupt::poll`] at least every few
//! milliseconds of work (per batch row, per IK restart, per integration step). The poll is an
//! atomic load, plus, at most every [`POLL_PERIOD`] on a thread that is not a pool worker, a
//! call of the hook a host installs with [`set_hook`] (the Python bindings check for a pending
//! signal there). When the hook says stop, every computation that started before is told so
//! through a shared epoch counter and returns [`Error::Interrupted`]; rayon workers see the
//! counter too, so a batch stops within a row of work on every thread. Without a hook (plain
//! Rust use) nothing is ever interrupted.
//!
//! What does not live here: the per-row work itself (`algorithm::batch`), the Python signal
//! check (`python::errors`).

use crate::error::{Error, Result};
use std::sync::atomic::{AtomicPtr, AtomicU64, Ordering};
use std::sync::OnceLock;
use std::time::{Duration, Instant};

/// A pool and the process id it was built in.
struct Pool {
    pid: u32,
    pool: rayon::ThreadPool,
}

static POOL: AtomicPtr<Pool> = AtomicPtr::new(std::ptr::null_mut());

/// The pool of this process: the existing one, or a new one (first use, or first use after a
/// `fork`). `None` when no thread can be started (then the work runs on the calling thread).
fn pool() -> Option<&'static rayon::ThreadPool> {
    let pid = std::process::id();
    let cur = POOL.load(Ordering::Acquire);
    // SAFETY: pools are leaked (never freed), so a non-null pointer is always valid.
    if let Some(p) = unsafe { cur.as_ref() } {
        if p.pid == pid {
            return Some(&p.pool);
        }
    }
    let pool = rayon::ThreadPoolBuilder::new()
        .build()
        .or_else(|_| rayon::ThreadPoolBuilder::new().num_threads(1).build())
        .ok()?;
    let new = Box::into_raw(Box::new(Pool { pid, pool }));
    match POOL.compare_exchange(cur, new, Ordering::AcqRel, Ordering::Acquire) {
        // the parent's pool (if any) stays allocated: its threads are gone, dropping it would
        // wait for them
        Ok(_) => unsafe { new.as_ref().map(|p| &p.pool) },
        Err(other) => {
            // another thread of this process installed one first: use that, drop ours
            // SAFETY: `new` came from Box::into_raw above and was never shared.
            drop(unsafe { Box::from_raw(new) });
            // SAFETY: as above, non-null pointers in POOL are leaked pools.
            let p = unsafe { other.as_ref() }?;
            if p.pid == pid {
                Some(&p.pool)
            } else {
                None
            }
        }
    }
}

/// Run `f` (which may use rayon's parallel iterators) in this process's pool; on the calling
/// thread when no pool can be had. Safe to call in a forked child after the parent ran batches.
pub fn install<R: Send>(f: impl FnOnce() -> R + Send) -> R {
    match pool() {
        Some(p) => p.install(f),
        None => f(),
    }
}

/// Threads in this process's pool (1 when none can be started).
pub fn num_threads() -> usize {
    pool().map(|p| p.current_num_threads()).unwrap_or(1)
}

/// How often (at most) a poll on a non-worker thread calls the host's hook.
pub const POLL_PERIOD: Duration = Duration::from_millis(20);

static EPOCH: AtomicU64 = AtomicU64::new(0);
static HOOK: OnceLock<fn() -> bool> = OnceLock::new();

/// Install the host's check for "stop now" (returns true to interrupt); once per process.
pub fn set_hook(hook: fn() -> bool) {
    let _ = HOOK.set(hook);
}

/// Whether a host hook is installed (a batch then watches for interruption while it runs).
pub fn has_hook() -> bool {
    HOOK.get().is_some()
}

/// Tell every running computation to stop (as if the hook had said so).
pub fn interrupt_all() {
    EPOCH.fetch_add(1, Ordering::AcqRel);
}

thread_local! {
    static LAST_POLL: std::cell::Cell<Option<Instant>> = const { std::cell::Cell::new(None) };
}

/// The interruption state of one computation: made when it starts, polled while it runs.
#[derive(Debug, Clone, Copy)]
pub struct Interrupt {
    start: u64,
}

impl Default for Interrupt {
    fn default() -> Self {
        Self::new()
    }
}

impl Interrupt {
    /// A computation starting now.
    pub fn new() -> Self {
        Self {
            start: EPOCH.load(Ordering::Acquire),
        }
    }

    /// `Err(Interrupted)` when an interruption was asked for since this computation started
    /// (one atomic load: cheap enough per batch row).
    ///
    /// # Errors
    /// [`Error::Interrupted`], as above.
    #[inline]
    pub fn check(&self) -> Result<()> {
        if EPOCH.load(Ordering::Relaxed) != self.start {
            Err(Error::Interrupted)
        } else {
            Ok(())
        }
    }

    /// [`Self::check`], and on a thread that is not a pool worker, at most every
    /// [`POLL_PERIOD`], ask the host's hook (which may then interrupt everything).
    ///
    /// # Errors
    /// [`Error::Interrupted`] when interrupted, or when the host's hook asks for it.
    #[inline]
    pub fn poll(&self) -> Result<()> {
        self.check()?;
        if let Some(hook) = HOOK.get() {
            if rayon::current_thread_index().is_none() && due() && hook() {
                interrupt_all();
                return Err(Error::Interrupted);
            }
        }
        Ok(())
    }

    /// Run `work` (typically a parallel batch, whose calling thread would otherwise only wait)
    /// while this thread keeps polling the host's hook; `work` should [`Self::check`] often.
    /// Without a hook, `work` just runs.
    pub fn watch<R: Send>(&self, work: impl FnOnce() -> R + Send) -> R {
        if !has_hook() || rayon::current_thread_index().is_some() {
            return work();
        }
        let Some(pool) = pool() else {
            return work();
        };
        let me = std::thread::current();
        let done = std::sync::atomic::AtomicBool::new(false);
        let mut result = None;
        {
            let (slot, done, me) = (&mut result, &done, &me);
            // the work goes to the pool; this thread stays free to poll until it is done
            pool.in_place_scope(|s| {
                s.spawn(move |_| {
                    *slot = Some(work());
                    done.store(true, Ordering::Release);
                    me.unpark();
                });
                while !done.load(Ordering::Acquire) {
                    std::thread::park_timeout(POLL_PERIOD);
                    if !done.load(Ordering::Acquire) && self.check().is_ok() {
                        if let Some(hook) = HOOK.get() {
                            if hook() {
                                interrupt_all();
                            }
                        }
                    }
                }
            });
        }
        match result {
            Some(r) => r,
            // the scope re-raises a panic of the work, so the slot is always filled here
            None => unreachable!("the watched work neither returned nor panicked"),
        }
    }
}

/// Whether this thread's last hook call is at least [`POLL_PERIOD`] ago (and start the next
/// period if so).
fn due() -> bool {
    LAST_POLL.with(|c| {
        let now = Instant::now();
        match c.get() {
            Some(t) if now.duration_since(t) < POLL_PERIOD => false,
            _ => {
                c.set(Some(now));
                true
            }
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use rayon::prelude::*;

    #[test]
    fn install_runs_parallel_work_and_returns_its_value() {
        let s: u64 = install(|| (0..10_000u64).into_par_iter().sum());
        assert_eq!(s, 10_000 * 9_999 / 2);
        assert!(num_threads() >= 1);
    }

    #[test]
    fn interrupt_is_seen_by_computations_started_before_only() {
        let before = Interrupt::new();
        assert!(before.check().is_ok());
        interrupt_all();
        assert_eq!(before.check(), Err(Error::Interrupted));
        assert!(Interrupt::new().check().is_ok());
    }
}
