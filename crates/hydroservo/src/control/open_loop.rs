//! Open loop: the valve command is a function of time only.
//!
//! ```text
//! u(t) = signal(t)
//! ```

use crate::control::{ControlInput, ControlLaw, ControlOutput, Needs};
use crate::error::SimError;
use crate::time_signal::Signal;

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

    fn validate(&self) -> Result<(), SimError> {
        self.signal.validate().map_err(|e| e.within("signal"))
    }

    fn initial_state(&self) {}

    #[inline]
    fn step(&self, _state: &(), input: &ControlInput) -> ((), ControlOutput) {
        ((), ControlOutput::command(self.signal.value(input.t)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::signals::Measurement;

    /// The command is the signal at the sample's time, whatever is measured;
    /// the law needs no reference and no signal beyond position and velocity.
    #[test]
    fn the_command_is_the_signal_at_the_sample_time() {
        let law = OpenLoop { signal: Signal::Step { time: 0.5, initial: -0.25, final_value: 0.75 } };
        assert_eq!(law.name(), "open loop");
        assert_eq!(law.needs(), Needs { reference: false, signals: Default::default() });
        let at = |t: f64| {
            let input = ControlInput {
                t,
                dt: 1e-3,
                reference: None,
                measured: Measurement { position: 0.2, velocity: 1.0, ..Default::default() },
            };
            law.step(&(), &input).1.u
        };
        assert_eq!((at(0.499), at(0.5), at(3.0)), (-0.25, 0.75, 0.75));
    }
}
