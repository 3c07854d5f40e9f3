//! Controllers: what turns measurements and a reference into valve commands.
//!
//! A controller is logic with its own parameter estimates ([`AxisModel`]);
//! it never sees the plant's state or parameters, only a [`Measurement`].
//! Its memory (the adaptive estimates of AFLSC) is an explicit
//! [`ControllerState`] that the simulator advances and logs.

pub mod aflsc;
pub mod flpc;
pub mod flsc;
pub mod linear;
pub mod poles;
pub mod signal;

use crate::plant::actuator::Actuator;
use crate::plant::cylinder::CylinderParams;
use crate::plant::valve::Supply;
use crate::sim::trajectory::RefSample;
use aflsc::Aflsc;
use flpc::{Flpc, FlpcInput};
use flsc::{Flsc, FlscInput};
use linear::LinearGains;
use signal::Signal;

/// What the sensors deliver to a controller at one sample.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Measurement {
    /// Piston position [m].
    pub position: f64,
    /// Piston velocity [m/s].
    pub velocity: f64,
    /// Piston acceleration [m/s^2], when a sensor provides it.
    pub acceleration: Option<f64>,
    /// Chamber A pressure [Pa].
    pub pressure_a: f64,
    /// Chamber B pressure [Pa].
    pub pressure_b: f64,
}

/// Everything a controller may use at one sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ControlInput {
    /// Sample time [s].
    pub t: f64,
    /// Sample period [s].
    pub dt: f64,
    /// Reference and its derivatives, when the axis has one.
    pub reference: Option<RefSample>,
    /// Measured signals.
    pub measured: Measurement,
}

/// A controller's memory between samples.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ControllerState {
    /// AFLSC: the integral of `e w dt` in its adaptation law. Zero otherwise.
    pub integral: [f64; 3],
}

/// What a controller returns at one sample.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ControlOutput {
    /// Valve command in [-1, 1].
    pub u: f64,
    /// Virtual input nu of the feedback-linearising laws (0 for others).
    pub nu: f64,
    /// Parameter estimates in use (FLSC/AFLSC: a^1, a^2, a^3; 0 for others).
    pub a_hat: [f64; 3],
}

/// The controller's own model of one axis: its estimates, not the truth.
/// A copy made when the controller is designed; nothing links it to the plant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AxisModel {
    /// Cylinder geometry, bulk modulus and leakage, as the controller believes them.
    pub cylinder: CylinderParams,
    /// Valve coefficient K_v [m^3/(s sqrt(Pa))].
    pub valve_coefficient: f64,
    /// Laminar transition pressure of the valve dp_tr [Pa].
    pub transition_pressure: f64,
    /// Supply and tank pressures.
    pub supply: Supply,
    /// Equivalent moving mass M^_eq [kg].
    pub mass: f64,
    /// Viscous friction B^_t [N s/m].
    pub viscous: f64,
    /// Static load F^_L [N] (positive opposes extension).
    pub load_force: f64,
}

impl AxisModel {
    /// The nominal model of `actuator` with mass and load estimates.
    pub fn nominal(actuator: &Actuator, mass: f64, load_force: f64) -> Self {
        AxisModel {
            cylinder: actuator.cylinder,
            valve_coefficient: actuator.valve.k_v(),
            transition_pressure: actuator.valve.params.transition_pressure,
            supply: actuator.supply,
            mass,
            viscous: actuator.friction.viscous,
            load_force,
        }
    }
}

/// One axis's control law.
#[derive(Debug, Clone, PartialEq)]
pub enum Controller {
    /// Open loop: `u = signal(t)`.
    OpenLoop(Signal),
    /// The linear baseline `u = K_p (x_d - x_p) + K_ff x_d'`.
    Linear(LinearGains),
    /// Feedback linearisation of the pressure dynamics (paper Eq. 22).
    Flpc(Flpc),
    /// Simplified feedback linearisation (paper Eq. 31).
    Flsc(Flsc),
    /// Adaptive simplified feedback linearisation (paper Eqs. 32-33).
    Aflsc(Aflsc),
}

impl Controller {
    /// Short name for tables and titles.
    pub fn name(&self) -> &'static str {
        match self {
            Controller::OpenLoop(_) => "open loop",
            Controller::Linear(_) => "linear P",
            Controller::Flpc(_) => "FLPC",
            Controller::Flsc(_) => "FLSC",
            Controller::Aflsc(_) => "AFLSC",
        }
    }

    /// Whether the law tracks a reference.
    pub fn needs_reference(&self) -> bool {
        !matches!(self, Controller::OpenLoop(_))
    }

    /// Whether the law has a virtual input nu worth logging.
    pub fn logs_nu(&self) -> bool {
        matches!(self, Controller::Flpc(_) | Controller::Flsc(_) | Controller::Aflsc(_))
    }

    /// Whether the law adapts its estimates a^ (logged as `a1_i, a2_i, a3_i`).
    pub fn is_adaptive(&self) -> bool {
        matches!(self, Controller::Aflsc(_))
    }

    /// Whether the law needs the piston acceleration.
    pub fn needs_acceleration(&self) -> bool {
        matches!(self, Controller::Flpc(_))
    }

    /// The state a run starts from.
    pub fn initial_state(&self) -> ControllerState {
        ControllerState::default()
    }

    /// One control sample: the command and the next controller state.
    /// Allocation-free; the command is always finite and in [-1, 1].
    ///
    /// A law that tracks a reference holds the measured position when the
    /// input carries none, and FLPC takes a missing acceleration as 0;
    /// [`simulate`](crate::sim::closed_loop::simulate) rejects both pairings
    /// before a run starts.
    pub fn step(&self, state: &ControllerState, input: &ControlInput) -> (ControllerState, ControlOutput) {
        let m = &input.measured;
        let r = input.reference.unwrap_or(RefSample { position: m.position, ..Default::default() });
        let mut next = *state;
        let out = match self {
            Controller::OpenLoop(signal) => ControlOutput { u: signal.value(input.t), ..Default::default() },
            Controller::Linear(gains) => {
                ControlOutput { u: gains.command(m.position, r.position, r.velocity), ..Default::default() }
            }
            Controller::Flpc(f) => {
                let meas = FlpcInput {
                    position: m.position,
                    velocity: m.velocity,
                    acceleration: m.acceleration.unwrap_or(0.0),
                    pressure_a: m.pressure_a,
                    pressure_b: m.pressure_b,
                };
                let (u, nu) = f.command(&meas, &r);
                ControlOutput { u, nu, a_hat: [0.0; 3] }
            }
            Controller::Flsc(f) => {
                let meas = FlscInput::from(m);
                let (w, _) = f.law.regressor(&meas, &r);
                let (u, nu) = f.law.command(&f.a_hat, &w, meas.load_pressure);
                ControlOutput { u, nu, a_hat: f.a_hat }
            }
            Controller::Aflsc(f) => {
                let meas = FlscInput::from(m);
                let (w, e) = f.law.regressor(&meas, &r);
                for j in 0..3 {
                    next.integral[j] += e * w[j] * input.dt;
                }
                let a_hat = f.estimates(&next.integral, e, &w);
                let (u, nu) = f.law.command(&a_hat, &w, meas.load_pressure);
                ControlOutput { u, nu, a_hat }
            }
        };
        (next, finite_command(out))
    }
}

/// Saturates `u` to [-1, 1]; a non-finite command (which only a non-finite
/// measurement can cause) becomes 0, the valve's safe null.
#[inline]
fn finite_command(mut out: ControlOutput) -> ControlOutput {
    out.u = if out.u.is_finite() { out.u.clamp(-1.0, 1.0) } else { 0.0 };
    out
}
