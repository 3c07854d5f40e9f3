//! How a call runs: on a worker thread with the GIL released, while the
//! calling thread waits in slices of [`POLL`] and lets Python handle its
//! signals between them. Ctrl-C (`KeyboardInterrupt`) then stops the call
//! within a slice and the runs' next check ([`interrupt`]): the call's
//! partial files are removed as on any failure, and the exception is
//! raised.
//!
//! What remains to clean up after [`GRACE`] (the kept trajectories of a
//! large sweep) goes on in the background; the next call and the
//! interpreter's exit wait for it.
//!
//! SIGTERM, which Python leaves to the system by default (the process ends
//! at once, leaving whatever a call was writing), is caught for the
//! duration of a call on the main thread: the call stops and cleans up as
//! for Ctrl-C, then the default action is restored and the signal raised
//! again, so the process still ends by SIGTERM. A handler of the user's
//! own is left alone.

use std::sync::{Mutex, mpsc};
use std::thread::JoinHandle;
use std::time::Duration;

use hydroservo_study::interrupt;
use pyo3::prelude::*;

use crate::error::{Error, guarded};

/// How long the calling thread waits before it looks at Python's signals.
const POLL: Duration = Duration::from_millis(20);

/// How long an interrupted call waits for its worker to clean up before it
/// raises: the runs stop within a millisecond, but removing the kept
/// trajectories of a sweep (hundreds of megabytes still being written
/// back) can take a second, and Ctrl-C should answer at once.
const GRACE: Duration = Duration::from_millis(50);

/// Stack of the worker thread: the main thread's usual 8 MiB, for deeply
/// nested input.
const STACK: usize = 8 << 20;

/// Workers of interrupted calls still removing their partial files. The
/// next call, and the interpreter's exit ([`join_pending`], registered
/// with `atexit`), wait for them, so that no partial file outlives the
/// process and no interruption reaches the next call.
static PENDING: Mutex<Vec<JoinHandle<()>>> = Mutex::new(Vec::new());

/// Waits, the GIL released, for the workers of interrupted calls.
pub fn join_pending(py: Python<'_>) {
    let pending = std::mem::take(&mut *PENDING.lock().unwrap_or_else(|p| p.into_inner()));
    py.detach(move || {
        for worker in pending {
            let _ = worker.join();
        }
    });
}

/// Runs `f` on a worker thread, the GIL released and panics caught; a
/// signal that Python turns into an exception stops it. Errors become
/// exceptions once the GIL is back.
pub fn detached<T: Send + 'static>(
    py: Python<'_>,
    f: impl FnOnce() -> Result<T, Error> + Send + 'static,
) -> PyResult<T> {
    join_pending(py);
    // Opened here and closed by the worker when it is done: an interrupted
    // call's request holds until its worker has stopped.
    let scope = interrupt::Scope::open();
    let sigterm = SigtermGuard::install(py)?;
    let (tx, rx) = mpsc::channel();
    let worker = std::thread::Builder::new().stack_size(STACK).spawn(move || {
        let result = guarded(f);
        drop(scope);
        let _ = tx.send(result);
    });
    let worker = match worker {
        Ok(w) => w,
        Err(e) => return sigterm.restore(py, Err(Error::Failed(format!("cannot start a thread: {e}")).into_py(py))),
    };
    let result = wait(py, rx, worker, &sigterm);
    sigterm.restore(py, result)
}

/// The worker's result, or the exception of a signal that came first.
fn wait<T: Send + 'static>(
    py: Python<'_>,
    mut rx: mpsc::Receiver<Result<T, Error>>,
    worker: JoinHandle<()>,
    sigterm: &SigtermGuard,
) -> PyResult<T> {
    loop {
        // The receiver moves through the detached closure and back: it is
        // Send, not Sync.
        let (received, back) = py.detach(move || (rx.recv_timeout(POLL), rx));
        rx = back;
        match received {
            Ok(r) => {
                let _ = worker.join();
                return r.map_err(|e| e.into_py(py));
            }
            Err(mpsc::RecvTimeoutError::Timeout) => {
                let Err(signal) = py.check_signals() else { continue };
                interrupt::request();
                // SIGTERM ends the process right after: clean up first. Else
                // answer within the grace time and let the rest go on.
                let cleaned = if sigterm.is_terminated(py, &signal) {
                    py.detach(move || rx.recv().is_ok())
                } else {
                    py.detach(move || rx.recv_timeout(GRACE).is_ok())
                };
                if cleaned {
                    let _ = worker.join();
                } else {
                    PENDING.lock().unwrap_or_else(|p| p.into_inner()).push(worker);
                }
                return Err(signal);
            }
            Err(mpsc::RecvTimeoutError::Disconnected) => {
                let _ = worker.join();
                return Err(Error::Panic("the worker thread ended without a result".into()).into_py(py));
            }
        }
    }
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

    /// Whether `e` is the exception of this handler.
    fn is_terminated(&self, py: Python<'_>, e: &PyErr) -> bool {
        self.installed
            && py
                .import("hydroservo._signals")
                .and_then(|m| m.getattr("Terminated"))
                .is_ok_and(|terminated| e.get_type(py).is(&terminated))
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
        if let Err(e) = &result
            && self.is_terminated(py, e)
        {
            let os = py.import("os")?;
            os.call_method1("kill", (os.call_method0("getpid")?, &sigterm))?;
        }
        result
    }
}
