//! Controllers: what turns measurements and a reference into valve commands.
//!
//! Every law implements [`ControlLaw`]: it has its own state type (the
//! adaptive integral of AFLSC, nothing for the others) that the simulator
//! advances and logs, declares the signals it needs, and publishes its
//! internals (the virtual input `nu`, the estimates `a^`) as named
//! [`Channel`]s. A law sees only a [`Measurement`], the reference and its
//! own estimates ([`AxisModel`]), never the plant.
//!
//! [`Controller`] is the enum of the built-in laws: static dispatch in the
//! inner loop, one registration line per law. A law of your own works with
//! the simulator directly: `simulate` is generic over `ControlLaw`.
//!
//! ```text
//! (state_k, measurement_k, reference_k) -> (state_k+1, u_k, channels_k)
//! ```

pub mod aflsc;
pub mod design;
pub mod flpc;
pub mod flsc;
pub mod linear;
pub mod linearised;
pub mod model;
pub mod open_loop;
pub mod pid;
pub mod poles;

use crate::error::SimError;
use crate::signals::{Measurement, RefSample, SignalSet};

pub use model::{AxisModel, SupplySource};

/// What a controller returns at one sample: the command (the simulator
/// saturates it to [-1, 1] and turns a non-finite one into 0) and the
/// values of the law's [`ControlLaw::channels`], in their order, the rest 0.
/// The type the target form of every law returns.
pub use hydroservo_control::{MAX_CHANNELS, Output as ControlOutput};

/// Everything a controller may use at one sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ControlInput {
    /// Sample time \[s\].
    pub t: f64,
    /// Sample period \[s\].
    pub dt: f64,
    /// Reference and its derivatives, when the axis has one.
    pub reference: Option<RefSample>,
    /// Measured signals.
    pub measured: Measurement,
}

impl ControlInput {
    /// The reference, or (for an axis without one) the measured position
    /// held still.
    #[inline]
    pub fn reference_or_hold(&self) -> RefSample {
        self.reference.unwrap_or(RefSample { position: self.measured.position, ..Default::default() })
    }

    /// The measurement and the reference (or the hold) as a law's target
    /// form takes them.
    #[inline]
    pub fn target(&self) -> (hydroservo_control::Measurement, hydroservo_control::Reference) {
        ((&self.measured).into(), self.reference_or_hold().into())
    }
}

/// An internal signal of a law, logged at every sample.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Channel {
    /// Short name, the stem of its column: `nu` gives `nu1`, `a1` gives `a1_1`.
    pub name: &'static str,
    /// Unit, `""` for none.
    pub unit: &'static str,
    /// What it is, in words.
    pub description: &'static str,
}

/// What a law needs to run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Needs {
    /// A reference trajectory to track.
    pub reference: bool,
    /// Measured signals beyond position and velocity.
    pub signals: SignalSet,
}

/// A designed parameter of a law (a gain, an estimate), for reports.
#[derive(Debug, Clone, PartialEq)]
pub struct Parameter {
    /// Its name, with the paper's symbol (`k_v`, `a^1(0)`).
    pub name: String,
    /// Its value, SI.
    pub value: f64,
    /// Its unit, `""` for none.
    pub unit: &'static str,
}

impl Parameter {
    /// A parameter.
    pub fn new(name: impl Into<String>, value: f64, unit: &'static str) -> Self {
        Parameter { name: name.into(), value, unit }
    }
}

/// A discrete-time control law for one axis.
///
/// `step` must be allocation-free: it runs at every sample.
pub trait ControlLaw {
    /// The law's memory between samples.
    type State: Copy + std::fmt::Debug + PartialEq;

    /// Short name for tables and titles.
    fn name(&self) -> &'static str;

    /// The signals the law needs.
    fn needs(&self) -> Needs;

    /// The internal signals the law publishes, in the order of
    /// [`ControlOutput::channels`].
    fn channels(&self) -> &'static [Channel] {
        &[]
    }

    /// The designed gains and estimates, for reports.
    fn parameters(&self) -> Vec<Parameter> {
        Vec::new()
    }

    /// The state a run starts from.
    fn initial_state(&self) -> Self::State;

    /// Checks what a caller built; errors name the field. The simulator
    /// calls it before a run.
    fn validate(&self) -> Result<(), SimError> {
        Ok(())
    }

    /// The coefficients `[k_{n-1}, ..., k_0]` of the error dynamics the
    /// law imposes, `e^(n) + k_{n-1} e^(n-1) + ... + k_0 e = 0`, for a law
    /// that places them (the feedback-linearising laws); `None` for others.
    fn error_polynomial(&self) -> Option<Vec<f64>> {
        None
    }

    /// The law as it runs on a rig (`hydroservo-control`), for code
    /// generation; `None` for a law that has no target form (open loop, a
    /// law of your own). A law that has one steps it in [`ControlLaw::step`].
    fn target(&self) -> Option<hydroservo_control::Law> {
        None
    }

    /// One control sample: the next state and the output.
    fn step(&self, state: &Self::State, input: &ControlInput) -> (Self::State, ControlOutput);
}

/// Checks that a law gets what it needs: a reference when it tracks one,
/// and the signals the sensors provide. `key` names the law in the error.
pub fn check_pairing<C: ControlLaw>(
    key: &str,
    law: &C,
    has_reference: bool,
    provided: SignalSet,
) -> Result<(), SimError> {
    let needs = law.needs();
    let missing = if needs.reference && !has_reference {
        Some("a reference to track")
    } else if needs.signals.acceleration && !provided.acceleration {
        Some("sensors that measure the piston acceleration it needs")
    } else if needs.signals.pressures && !provided.pressures {
        Some("sensors that measure the chamber pressures it needs")
    } else {
        None
    };
    match missing {
        None => Ok(()),
        Some(what) => Err(SimError::invalid(key, law.name(), format!("given {what}"))),
    }
}

/// Declares [`Controller`] and [`ControllerState`], the enums over the
/// built-in laws, and delegates [`ControlLaw`] to the law inside.
macro_rules! register_controllers {
    ($($variant:ident($law:ty)),* $(,)?) => {
        /// One axis's control law, one of the built-in ones.
        #[derive(Debug, Clone, PartialEq)]
        pub enum Controller {
            $(
                #[doc = concat!("[`", stringify!($law), "`].")]
                $variant($law),
            )*
        }

        /// The state of a [`Controller`].
        #[derive(Debug, Clone, Copy, PartialEq)]
        pub enum ControllerState {
            $(
                #[doc = concat!("The state of [`", stringify!($law), "`].")]
                $variant(<$law as ControlLaw>::State),
            )*
        }

        $(impl From<$law> for Controller {
            fn from(law: $law) -> Self {
                Controller::$variant(law)
            }
        })*

        impl ControlLaw for Controller {
            type State = ControllerState;

            fn name(&self) -> &'static str {
                match self { $(Controller::$variant(law) => law.name(),)* }
            }

            fn needs(&self) -> Needs {
                match self { $(Controller::$variant(law) => law.needs(),)* }
            }

            fn channels(&self) -> &'static [Channel] {
                match self { $(Controller::$variant(law) => law.channels(),)* }
            }

            fn parameters(&self) -> Vec<Parameter> {
                match self { $(Controller::$variant(law) => law.parameters(),)* }
            }

            fn validate(&self) -> Result<(), SimError> {
                match self { $(Controller::$variant(law) => law.validate(),)* }
            }

            fn error_polynomial(&self) -> Option<Vec<f64>> {
                match self { $(Controller::$variant(law) => law.error_polynomial(),)* }
            }

            fn target(&self) -> Option<hydroservo_control::Law> {
                match self { $(Controller::$variant(law) => law.target(),)* }
            }

            fn initial_state(&self) -> ControllerState {
                match self { $(Controller::$variant(law) => ControllerState::$variant(law.initial_state()),)* }
            }

            /// A state of another law (never made by `initial_state`) is
            /// replaced by this law's initial state.
            #[inline]
            fn step(&self, state: &ControllerState, input: &ControlInput) -> (ControllerState, ControlOutput) {
                match (self, state) {
                    $((Controller::$variant(law), ControllerState::$variant(s)) => {
                        let (next, out) = law.step(s, input);
                        (ControllerState::$variant(next), out)
                    })*
                    #[allow(unreachable_patterns)]
                    (law, _) => law.step(&law.initial_state(), input),
                }
            }
        }
    };
}

register_controllers! {
    OpenLoop(open_loop::OpenLoop),
    Linear(linear::Linear),
    Flpc(flpc::Flpc),
    Flsc(flsc::Flsc),
    Aflsc(aflsc::Aflsc),
    Pid(pid::Pid),
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Without a reference an axis holds where it is measured, at rest.
    #[test]
    fn an_axis_without_a_reference_holds_its_measured_position() {
        let measured = Measurement { position: 0.0731, velocity: 0.2, ..Default::default() };
        let input = ControlInput { t: 1.0, dt: 1e-3, reference: None, measured };
        assert_eq!(input.reference_or_hold(), RefSample { position: 0.0731, ..Default::default() });
        let tracking = RefSample { position: 0.1, velocity: -0.3, ..Default::default() };
        assert_eq!(ControlInput { reference: Some(tracking), ..input }.reference_or_hold(), tracking);
    }
}
