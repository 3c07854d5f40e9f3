//! Measurement models: what the controller gets to see of the plant
//! (model.md section 5).
//!
//! - [`SensorModel::Ideal`] ("simulation"): the exact position, velocity,
//!   acceleration and pressures at each sample.
//! - [`SensorModel::Laboratory`]: the paper's lab. Position with Gaussian
//!   noise and quantisation, pressures with Gaussian noise, each through a
//!   second-order Butterworth low-pass; velocity from differentiating the
//!   filtered position (backward difference), filtered again; no
//!   acceleration. The noise comes from ChaCha8 seeded by the scenario, a
//!   portable generator: the same seed gives the same noise everywhere and
//!   bit-identical runs on a given platform.
//!
//! The plant-side parts of the lab (spool dynamics, the true bulk modulus,
//! Coulomb friction) belong to the plant's parameters, not to the sensors.

pub mod filter;

use rand::RngExt;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;

use crate::error::SimError;
use crate::signals::{CylinderSignals, Measurement, SignalSet};
use filter::{Biquad, BiquadState};

/// The laboratory's sensors.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LabSensors {
    /// Position noise, one standard deviation [m]. Lab: 5 um.
    pub position_noise: f64,
    /// Position quantisation step [m]; 0 for none. Lab: 1 um.
    pub position_resolution: f64,
    /// Pressure noise, one standard deviation [Pa]. Lab: 0.3 bar.
    pub pressure_noise: f64,
    /// Cut-off of the position and pressure filters [Hz]. Lab: 100 Hz.
    pub filter_cutoff: f64,
    /// Cut-off of the velocity filter [Hz]. Lab: 100 Hz.
    pub velocity_filter_cutoff: f64,
}

impl LabSensors {
    /// The values of model.md section 5.
    pub fn paper() -> Self {
        LabSensors {
            position_noise: 5e-6,
            position_resolution: 1e-6,
            pressure_noise: 0.3e5,
            filter_cutoff: 100.0,
            velocity_filter_cutoff: 100.0,
        }
    }
}

/// How the plant's true signals become measurements.
#[derive(Debug, Clone, PartialEq)]
pub enum SensorModel {
    /// Exact signals, acceleration included.
    Ideal,
    /// Noisy, quantised, filtered; no acceleration.
    Laboratory(LabSensors),
}

/// Filter memories of one axis.
#[derive(Debug, Clone, Copy, PartialEq)]
struct AxisFilters {
    position: BiquadState,
    pressure_a: BiquadState,
    pressure_b: BiquadState,
    velocity: BiquadState,
    last_position: f64,
}

/// The sensors' memory between samples: filter states and the noise generator.
#[derive(Debug, Clone)]
pub struct SensorState<const A: usize> {
    rng: ChaCha8Rng,
    signal_filter: Biquad,
    velocity_filter: Biquad,
    axes: [AxisFilters; A],
}

impl SensorModel {
    /// The signals the model delivers beyond position and velocity.
    pub fn provides(&self) -> SignalSet {
        SignalSet { acceleration: matches!(self, SensorModel::Ideal), pressures: true }
    }

    /// Sensor state at the start of a run: filters settled on the initial
    /// `truth`, noise generator seeded with `seed`. Fails when a filter's
    /// cut-off is not below the Nyquist frequency of `sample_rate`.
    pub fn initial_state<const A: usize>(
        &self,
        truth: &[CylinderSignals; A],
        seed: u64,
        sample_rate: f64,
    ) -> Result<SensorState<A>, SimError> {
        let (cut, vcut) = match self {
            SensorModel::Ideal => (0.25 * sample_rate, 0.25 * sample_rate),
            SensorModel::Laboratory(l) => (l.filter_cutoff, l.velocity_filter_cutoff),
        };
        let signal_filter = Biquad::butterworth_lowpass(cut, sample_rate)?;
        let velocity_filter = Biquad::butterworth_lowpass(vcut, sample_rate)?;
        let axes = truth.map(|s| AxisFilters {
            position: signal_filter.settled(s.position),
            pressure_a: signal_filter.settled(s.pressure_a),
            pressure_b: signal_filter.settled(s.pressure_b),
            velocity: velocity_filter.settled(s.velocity),
            last_position: s.position,
        });
        Ok(SensorState { rng: ChaCha8Rng::seed_from_u64(seed), signal_filter, velocity_filter, axes })
    }

    /// Measurements at one sample, `dt` after the previous one. Allocation-free.
    pub fn measure<const A: usize>(
        &self,
        state: &mut SensorState<A>,
        truth: &[CylinderSignals; A],
        dt: f64,
    ) -> [Measurement; A] {
        match self {
            SensorModel::Ideal => truth.map(|s| Measurement {
                position: s.position,
                velocity: s.velocity,
                acceleration: Some(s.acceleration),
                pressure_a: s.pressure_a,
                pressure_b: s.pressure_b,
            }),
            SensorModel::Laboratory(lab) => {
                let mut out = [Measurement::default(); A];
                for (i, s) in truth.iter().enumerate() {
                    let noise_x: f64 = state.rng.sample(StandardNormal);
                    let noise_a: f64 = state.rng.sample(StandardNormal);
                    let noise_b: f64 = state.rng.sample(StandardNormal);
                    let mut x = s.position + lab.position_noise * noise_x;
                    if lab.position_resolution > 0.0 {
                        x = (x / lab.position_resolution).round() * lab.position_resolution;
                    }
                    let f = &mut state.axes[i];
                    let xf = state.signal_filter.step(&mut f.position, x);
                    let v_raw = (xf - f.last_position) / dt;
                    f.last_position = xf;
                    out[i] = Measurement {
                        position: xf,
                        velocity: state.velocity_filter.step(&mut f.velocity, v_raw),
                        acceleration: None,
                        pressure_a: state
                            .signal_filter
                            .step(&mut f.pressure_a, s.pressure_a + lab.pressure_noise * noise_a),
                        pressure_b: state
                            .signal_filter
                            .step(&mut f.pressure_b, s.pressure_b + lab.pressure_noise * noise_b),
                    };
                }
                out
            }
        }
    }
}
