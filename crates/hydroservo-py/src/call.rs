//! How a call runs: on a worker thread with the GIL released, while the
//! calling thread waits in slices of [`POLL`] and lets Python handle its
//! signals between them. Ctrl-C (`KeyboardInterrupt`) then stops the call
//! within a slice and the runs' next check ([`interrupt`]): the call's
//! partial files are removed as on any failure, and the exception is
//! raised.
//!
//! SIGTERM, which Python leaves to the system by default (the process ends
//! at once, leaving whatever a call was writing), is caught for the
//! duration of a call on the main thread: the call stops and cleans up as
//! for Ctrl-C, then the default action is restored and the signal raised
//! again, so the process still ends by SIGTERM. A handler of the user's
//! own is left alone.

use std::sync::mpsc;
use std::time::Duration;

use hydroservo_study::interrupt;
use pyo3::prelude::*;

use crate::error::{Error, guarded};

/// How long the calling thread waits before it looks at Python's signals.
const POLL: Duration = Duration::from_millis(20);

/// Stack of the worker thread: the main thread's usual 8 MiB, for deeply
/// nested input.
const STACK: usize = 8 << 20;

/// Runs `f` on a worker thread, the GIL released and panics caught; a
/// signal that Python turns into an exception stops it. Errors become
/// exceptions once the GIL is back.
pub fn detached<T: Send>(py: Python<'_>, f: impl FnOnce() -> Result<T, Error> + Send) -> PyResult<T> {
    let _scope = interrupt::Scope::open();
    let sigterm = SigtermGuard::install(py)?;
    let result = std::thread::scope(|scope| {
        let (tx, rx) = mpsc::channel();
        let worker = std::thread::Builder::new().stack_size(STACK).spawn_scoped(scope, move || {
            let _ = tx.send(guarded(f));
        });
        if let Err(e) = worker {
            return Err(Error::Failed(format!("cannot start a thread: {e}")).into_py(py));
        }
        let mut rx = rx;
        loop {
            // The receiver moves through the detached closure and back: it
            // is Send, not Sync.
            let (received, back) = py.detach(move || (rx.recv_timeout(POLL), rx));
            rx = back;
            match received {
                Ok(r) => return r.map_err(|e| e.into_py(py)),
                Err(mpsc::RecvTimeoutError::Timeout) => {
                    if let Err(signal) = py.check_signals() {
                        interrupt::request();
                        // The worker stops at its next check and cleans up.
                        let _ = py.detach(move || rx.recv());
                        return Err(signal);
                    }
                }
                Err(mpsc::RecvTimeoutError::Disconnected) => {
                    return Err(Error::Panic("the worker thread ended without a result".into()).into_py(py));
                }
            }
        }
    });
    sigterm.restore(py, result)
}

/// The SIGTERM handler of a call on the main thread, when Python has none.
struct SigtermGuard {
    installed: bool,
}

impl SigtermGuard {
    fn install(py: Python<'_>) -> PyResult<SigtermGuard> {
        let threading = py.import("threading")?;
        let main = threading.call_method0("current_thread")?.is(&threading.call_method0("main_thread")?);
        if !main {
            return Ok(SigtermGuard { installed: false });
        }
        let signal = py.import("signal")?;
        let sigterm = signal.getattr("SIGTERM")?;
        let current = signal.call_method1("getsignal", (&sigterm,))?;
        if !current.is(&signal.getattr("SIG_DFL")?) {
            return Ok(SigtermGuard { installed: false });
        }
        let handler = py.import("hydroservo._signals")?.getattr("on_sigterm")?;
        signal.call_method1("signal", (&sigterm, handler))?;
        Ok(SigtermGuard { installed: true })
    }

    /// Puts the default back; a call that SIGTERM stopped then ends the
    /// process by SIGTERM, its files cleaned up.
    fn restore<T>(self, py: Python<'_>, result: PyResult<T>) -> PyResult<T> {
        if !self.installed {
            return result;
        }
        let signal = py.import("signal")?;
        let sigterm = signal.getattr("SIGTERM")?;
        signal.call_method1("signal", (&sigterm, signal.getattr("SIG_DFL")?))?;
        if let Err(e) = &result {
            let terminated = py.import("hydroservo._signals")?.getattr("Terminated")?;
            if e.get_type(py).is(&terminated) {
                let os = py.import("os")?;
                os.call_method1("kill", (os.call_method0("getpid")?, &sigterm))?;
            }
        }
        result
    }
}
