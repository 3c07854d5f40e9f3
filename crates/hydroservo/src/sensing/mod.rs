//! Measurement models: what the controller gets to see of the plant.
//!
//! - [`SensorModel::Ideal`] ("simulation"): the exact position, velocity,
//!   acceleration and pressures at each sample.

use crate::control::Measurement;
use crate::plant::CylinderSignals;

/// How the plant's true signals become measurements.
#[derive(Debug, Clone, PartialEq)]
pub enum SensorModel {
    /// Exact signals, acceleration included.
    Ideal,
}

/// The sensors' memory between samples (filters, noise generator).
#[derive(Debug, Clone)]
pub struct SensorState<const A: usize> {
    _private: (),
}

impl SensorModel {
    /// Whether the model delivers the piston acceleration.
    pub fn provides_acceleration(&self) -> bool {
        matches!(self, SensorModel::Ideal)
    }

    /// Sensor state at the start of a run, settled on the initial `truth`.
    pub fn initial_state<const A: usize>(
        &self,
        _truth: &[CylinderSignals; A],
        _seed: u64,
    ) -> SensorState<A> {
        SensorState { _private: () }
    }

    /// Measurements at one sample. Allocation-free.
    pub fn measure<const A: usize>(
        &self,
        _state: &mut SensorState<A>,
        truth: &[CylinderSignals; A],
        _dt: f64,
    ) -> [Measurement; A] {
        match self {
            SensorModel::Ideal => truth.map(|s| Measurement {
                position: s.position,
                velocity: s.velocity,
                acceleration: Some(s.acceleration),
                pressure_a: s.pressure_a,
                pressure_b: s.pressure_b,
            }),
        }
    }
}
