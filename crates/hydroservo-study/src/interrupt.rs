//! Stopping studies from outside the process's signals: a host that keeps
//! its own signal handling (Python, whose Ctrl-C is a `KeyboardInterrupt`
//! raised on its main thread) asks the runs in flight to stop, and each
//! stops at its next check, within a few thousand samples, its partial
//! files removed as on any failure.
//!
//! The command line does not use this: a signal there removes the partial
//! files and ends the process ([`crate::staging::with_partials_removed`]).
//!
//! A request holds while any [`Scope`] is open, and is forgotten when the
//! last one closes, so that the next call starts afresh.

use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, Ordering};

/// Set by [`request`], read by the runs' checks.
static STOP: AtomicBool = AtomicBool::new(false);
/// Open scopes; the last to close clears [`STOP`].
static SCOPES: Mutex<usize> = Mutex::new(0);

/// Samples between two checks of a run: a check is one relaxed load, and
/// 1024 samples take under a millisecond at the presets' sizes.
pub const CHECK_EVERY: usize = 1024;

/// Why a run or a sweep stopped early: a host asked it to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
#[error("interrupted")]
pub struct Interrupted;

/// Asks every run in flight to stop.
pub fn request() {
    STOP.store(true, Ordering::Relaxed);
}

/// Whether a stop was asked for.
#[inline]
pub fn requested() -> bool {
    STOP.load(Ordering::Relaxed)
}

/// Whether `e` (or what it wraps) is an [`Interrupted`].
pub fn is_interrupted(e: &anyhow::Error) -> bool {
    e.chain().any(|c| c.downcast_ref::<Interrupted>().is_some())
}

/// A call during which requests hold; see the module's doc.
#[derive(Debug)]
#[must_use = "requests hold only while the scope is open"]
pub struct Scope(());

impl Scope {
    /// Opens a scope.
    pub fn open() -> Scope {
        *SCOPES.lock().unwrap_or_else(|p| p.into_inner()) += 1;
        Scope(())
    }
}

impl Drop for Scope {
    fn drop(&mut self) {
        let mut open = SCOPES.lock().unwrap_or_else(|p| p.into_inner());
        *open -= 1;
        if *open == 0 {
            STOP.store(false, Ordering::Relaxed);
        }
    }
}
