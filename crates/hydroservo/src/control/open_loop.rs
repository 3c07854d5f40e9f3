//! Open loop: the valve command is a function of time only.
//!
//! ```text
//! u(t) = signal(t)
//! ```

use crate::control::signal::Signal;
use crate::control::{ControlInput, ControlLaw, ControlOutput, Needs};

/// Open loop: `u = signal(t)`, no feedback.
#[derive(Debug, Clone, PartialEq)]
pub struct OpenLoop {
    /// The command against time.
    pub signal: Signal,
}

impl ControlLaw for OpenLoop {
    type State = ();

    fn name(&self) -> &'static str {
        "open loop"
    }

    fn needs(&self) -> Needs {
        Needs::default()
    }

    fn initial_state(&self) {}

    #[inline]
    fn step(&self, _state: &(), input: &ControlInput) -> ((), ControlOutput) {
        ((), ControlOutput::command(self.signal.value(input.t)))
    }
}
