//! Open loop: the valve command is a function of time only.
//!
//! ```text
//! u(t) = signal(t)                                  without lap compensation
//! u(t) = o + l sign(o),  o = signal(t) != 0         across an overlap l > 0
//! ```
//!
//! With lap compensation the signal is the metering edges' opening `o`,
//! and the command jumps across the valve's dead band as a law's inverse
//! does ([`Valve::command_for_opening`]): the sine-dwell of an overlapped
//! valve excites the flow edges, not the closed centre.
//!
//! [`Valve::command_for_opening`]: crate::plant::valve::Valve::command_for_opening

use crate::control::{ControlInput, ControlLaw, ControlOutput, Needs};
use crate::error::SimError;
use crate::time_signal::Signal;

/// Open loop: `u = signal(t)`, no feedback.
#[derive(Debug, Clone, PartialEq)]
pub struct OpenLoop {
    /// The command against time, or the opening with `lap_compensation`.
    pub signal: Signal,
    /// The overlap l \[-\] the command adds across the dead band; 0 for none.
    pub lap_compensation: f64,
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
        let o = self.signal.value(input.t);
        let l = self.lap_compensation;
        ((), ControlOutput::command(if l > 0.0 && o != 0.0 { o + l.copysign(o) } else { o }))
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
        let law =
            OpenLoop { lap_compensation: 0.0, signal: Signal::Step { time: 0.5, initial: -0.25, final_value: 0.75 } };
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

    /// With lap compensation the signal is the opening: the command is
    /// that plus the overlap on its side, and 0 stays 0 (the centre closed).
    #[test]
    fn lap_compensation_crosses_the_dead_band() {
        let input = |t: f64| ControlInput { t, dt: 1e-3, reference: None, measured: Measurement::default() };
        let law =
            OpenLoop { signal: Signal::Step { time: 0.5, initial: -0.25, final_value: 0.5 }, lap_compensation: 0.02 };
        assert_eq!(law.step(&(), &input(0.0)).1.u, -0.27);
        assert_eq!(law.step(&(), &input(1.0)).1.u, 0.52);
        let zero = OpenLoop { signal: Signal::Constant { value: 0.0 }, lap_compensation: 0.02 };
        assert_eq!(zero.step(&(), &input(0.0)).1.u, 0.0);
    }
}
