//! hydroservo: electro-hydraulic servo plants, feedback-linearising
//! controllers and a fast closed-loop simulator.
//!
//! The plant is a servo valve feeding a cylinder (paper Eqs. 1-5,
//! corrected), alone on a mass or driving a two-link arm; the simulator runs
//! the controllers in discrete time with a zero-order hold and integrates the
//! plant between samples with RK4 or an adaptive Dormand-Prince method.
//!
//! Layers import one way: [`signals`] (the types that pass between layers)
//! and [`plant`] ← [`sensing`] ← [`control`] ← [`sim`].
//!
//! ```
//! use hydroservo::prelude::*;
//!
//! // The reference robot, both cylinders tracking model.md's sweep with the
//! // linear baseline (gain margin 2 at mid stroke, velocity feed-forward).
//! let robot = reference::robot();
//! let axes = AxisModel::nominal_models(&robot).map(|model| Axis {
//!     controller: Controller::from(Linear::design(&model, ProportionalGain::GainMargin(2.0), true).unwrap()),
//!     reference: Some(Signal::sweep(model.cylinder.stroke, reference::SWEEP_PERIOD)),
//! });
//! let start = axes.each_ref().map(|a| a.reference.as_ref().unwrap().sample(0.0).position);
//! let x0 = robot.rest_state(0.0, &start).unwrap();
//! let config = SimConfig { sample_rate: 1000.0, duration: 3.0, integrator: Integrator::Rk4 { substeps: 5 }, seed: 0 };
//! let out = simulate(&robot, x0, &axes, &SensorModel::Ideal, &config).unwrap();
//! let stats = error_stats(&out.records, 0, Window { start: 1.0, end: 3.0 }).unwrap();
//! assert!(stats.max_abs < 0.02); // metres
//! ```

#![deny(missing_docs)]

pub mod analysis;
/// The linear algebra the library is written in, for its users.
pub use nalgebra;
pub mod control;
pub mod error;
pub mod math;
pub mod plant;
pub mod reference;
pub mod sensing;
pub mod signals;
pub mod sim;
pub mod time_signal;

/// The types a closed-loop run needs.
pub mod prelude {
    pub use crate::control::linear::{Linear, LinearGains, ProportionalGain};
    pub use crate::control::linearised::LinearisedAxis;
    pub use crate::control::{AxisModel, ControlInput, ControlLaw, ControlOutput, Controller, Needs};
    pub use crate::error::SimError;
    pub use crate::plant::Plant;
    pub use crate::plant::assembly::{ActuatorOnMass, Robot};
    pub use crate::reference;
    pub use crate::sensing::SensorModel;
    pub use crate::signals::{CylinderSignals, Measurement, RefSample};
    pub use crate::sim::closed_loop::{Axis, SimConfig, simulate};
    pub use crate::sim::integrator::Integrator;
    pub use crate::sim::metrics::{Window, error_stats};
    pub use crate::time_signal::Signal;
}
