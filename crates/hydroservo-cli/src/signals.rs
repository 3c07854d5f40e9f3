//! Signals: SIGINT and SIGTERM remove this process's partial output files
//! and exit with 128 + the signal (130, 143); SIGPIPE ends the process
//! quietly, as other command-line tools do.

/// Installs the handlers; call before any other thread exists.
pub fn install() {
    #[cfg(unix)]
    {
        // SAFETY: setting a signal's disposition to its default, before any
        // other thread exists. A reader that goes away (`hydroservo list |
        // head -1`) then ends the process instead of failing a print.
        unsafe {
            libc::signal(libc::SIGPIPE, libc::SIG_DFL);
        }
        use signal_hook::consts::{SIGINT, SIGTERM};
        let Ok(mut signals) = signal_hook::iterator::Signals::new([SIGINT, SIGTERM]) else {
            return;
        };
        std::thread::spawn(move || {
            if let Some(signal) = signals.forever().next() {
                // A commit under way finishes first; no new partial file is
                // made once they are removed.
                hydroservo_study::staging::with_partials_removed(|| std::process::exit(128 + signal));
            }
        });
    }
}
