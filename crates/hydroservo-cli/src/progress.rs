//! The progress bar on stderr, when stderr is a terminal and not `--quiet`.

use std::io::IsTerminal;

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

use hydroservo_study::progress::Progress;

/// An indicatif bar behind the library's [`Progress`].
pub struct Bar(ProgressBar);

impl Bar {
    /// A bar, hidden when `quiet` or when stderr is not a terminal.
    pub fn new(quiet: bool) -> Self {
        let bar = ProgressBar::new(0);
        if quiet || !std::io::stderr().is_terminal() {
            bar.set_draw_target(ProgressDrawTarget::hidden());
        }
        Bar(bar)
    }
}

impl Progress for Bar {
    fn start(&self, total: u64, what: &str) {
        // A sweep is long enough to be worth its time left.
        let template = if what == "sweep" {
            "{prefix:>8} [{bar:30}] {pos}/{len} {msg} ({eta} left)"
        } else {
            "{prefix:>10} [{bar:30}] {pos}/{len} {msg}"
        };
        if let Ok(style) = ProgressStyle::with_template(template) {
            self.0.set_style(style.progress_chars("=> "));
        }
        self.0.set_prefix(what.to_string());
        self.0.set_length(total);
        self.0.set_position(0);
    }

    fn advance(&self) {
        self.0.inc(1);
    }

    fn message(&self, message: &str) {
        self.0.set_message(message.to_string());
    }

    fn finish(&self) {
        self.0.finish_and_clear();
    }

    // Shown even with --quiet, as `run` shows a scenario's warnings.
    fn warn(&self, warning: &str) {
        self.0.suspend(|| eprintln!("warning: {warning}"));
    }
}
