//! Measurement models: what the controller gets to see of the plant
//! (model.md section 5).
//!
//! - [`SensorModel::Ideal`] ("simulation"): the exact position, velocity,
//!   acceleration and pressures at each sample.
//! - [`SensorModel::Laboratory`]: the paper's lab. Position with Gaussian
//!   noise and quantisation, pressures with Gaussian noise. The position
//!   goes to an estimator: [`Estimator::Butterworth`] (the paper's chain: a
//!   second-order Butterworth low-pass; velocity from differentiating the
//!   filtered position, backward difference, filtered again; no
//!   acceleration) or [`Estimator::Kalman`] (the steady-state Kalman filter
//!   of [`kalman`]: position, velocity and acceleration without lag). The
//!   pressures go through their own Butterworth low-pass, or raw with a
//!   cut-off of 0. The noise comes from ChaCha8 seeded by the scenario, a
//!   portable generator: the same seed gives the same noise everywhere and
//!   bit-identical runs on a given platform.
//!
//! The plant-side parts of the lab (spool dynamics, the true bulk modulus,
//! Coulomb friction) belong to the plant's parameters, not to the sensors.

pub mod filter;
pub mod kalman;

use rand::RngExt;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;

use crate::error::SimError;
use crate::signals::{CylinderSignals, Measurement, SignalSet};
use filter::{Biquad, BiquadState};
use hydroservo_control::filter::{ButterworthChain, ChainState};
use kalman::KinematicKalman;

/// The laboratory's sensors.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LabSensors {
    /// Position noise, one standard deviation \[m\]. Lab: 5 um.
    pub position_noise: f64,
    /// Position quantisation step \[m\]; 0 for none. Lab: 1 um.
    pub position_resolution: f64,
    /// Pressure noise, one standard deviation \[Pa\]. Lab: 0.3 bar.
    pub pressure_noise: f64,
    /// Cut-off of the position filter of the Butterworth chain \[Hz\]. Lab: 100 Hz.
    pub filter_cutoff: f64,
    /// Cut-off of the velocity filter of the Butterworth chain \[Hz\]. Lab: 100 Hz.
    pub velocity_filter_cutoff: f64,
    /// Cut-off of the pressure filters \[Hz\]; 0 passes the pressures raw. Lab: 100 Hz.
    pub pressure_filter_cutoff: f64,
    /// What turns the position samples into position, velocity (and acceleration).
    pub estimator: Estimator,
}

/// The laboratory's position estimator.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Estimator {
    /// The paper's chain: filtered position, differentiated and filtered velocity.
    Butterworth,
    /// The steady-state Kalman filter of a constant-acceleration model.
    Kalman {
        /// Jerk spectral density q \[m^2/s^5\].
        process_noise: f64,
    },
}

impl LabSensors {
    /// The values of model.md section 5. The noise is `5 UM`, as a scenario
    /// file's `position_noise_um = 5` gives it (one bit above `5e-6`).
    pub fn paper() -> Self {
        LabSensors {
            position_noise: 5.0 * crate::math::UM,
            position_resolution: 1e-6,
            pressure_noise: 0.3e5,
            filter_cutoff: 100.0,
            velocity_filter_cutoff: 100.0,
            pressure_filter_cutoff: 100.0,
            estimator: Estimator::Butterworth,
        }
    }

    /// Variance of one position sample \[m^2\]: noise plus quantisation,
    /// `sigma^2 + Delta^2 / 12`.
    pub fn position_variance(&self) -> f64 {
        self.position_noise.powi(2) + self.position_resolution.powi(2) / 12.0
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
    chain: ChainState,
    pressure_a: BiquadState,
    pressure_b: BiquadState,
    kalman: [f64; 3],
}

/// The sensors' memory between samples: filter states and the noise generator.
#[derive(Debug, Clone)]
pub struct SensorState<const A: usize> {
    rng: ChaCha8Rng,
    chain: ButterworthChain,
    pressure_filter: Option<Biquad>,
    kalman: Option<KinematicKalman>,
    axes: [AxisFilters; A],
    /// The supply pressure sensor's filter memory.
    supply: BiquadState,
}

impl SensorModel {
    /// The signals the model delivers beyond position and velocity.
    pub fn provides(&self) -> SignalSet {
        let acceleration = match self {
            SensorModel::Ideal => true,
            SensorModel::Laboratory(l) => matches!(l.estimator, Estimator::Kalman { .. }),
        };
        SignalSet { acceleration, pressures: true }
    }

    /// Whether the controller sees a state estimate (position, velocity,
    /// acceleration of the Kalman filter) rather than filtered samples.
    pub fn estimates_state(&self) -> bool {
        matches!(self, SensorModel::Laboratory(LabSensors { estimator: Estimator::Kalman { .. }, .. }))
    }

    /// Sensor state at the start of a run: filters settled on the initial
    /// `truth`, noise generator seeded with `seed`. Fails when a filter's
    /// cut-off is not below the Nyquist frequency of `sample_rate`.
    pub fn initial_state<const A: usize>(
        &self,
        truth: &[CylinderSignals; A],
        supply: Option<f64>,
        seed: u64,
        sample_rate: f64,
    ) -> Result<SensorState<A>, SimError> {
        let (cut, vcut, pcut) = match self {
            SensorModel::Ideal => (0.25 * sample_rate, 0.25 * sample_rate, 0.25 * sample_rate),
            SensorModel::Laboratory(l) => (l.filter_cutoff, l.velocity_filter_cutoff, l.pressure_filter_cutoff),
        };
        let signal_filter = filter::butterworth_lowpass(cut, sample_rate)?;
        let velocity_filter = filter::butterworth_lowpass(vcut, sample_rate)?;
        let pressure_filter = if pcut > 0.0 { Some(filter::butterworth_lowpass(pcut, sample_rate)?) } else { None };
        let kalman = match self {
            SensorModel::Laboratory(l) => match l.estimator {
                Estimator::Kalman { process_noise } => {
                    Some(KinematicKalman::steady_state(process_noise, l.position_variance(), 1.0 / sample_rate)?)
                }
                Estimator::Butterworth => None,
            },
            SensorModel::Ideal => None,
        };
        let pressure = pressure_filter.unwrap_or(signal_filter);
        let chain = ButterworthChain { position: signal_filter, velocity: velocity_filter };
        let axes = truth.map(|s| AxisFilters {
            chain: chain.settled(s.position, s.velocity),
            pressure_a: pressure.settled(s.pressure_a),
            pressure_b: pressure.settled(s.pressure_b),
            kalman: KinematicKalman::settled(s.position, s.velocity),
        });
        Ok(SensorState {
            rng: ChaCha8Rng::seed_from_u64(seed),
            chain,
            pressure_filter,
            kalman,
            axes,
            supply: pressure.settled(supply.unwrap_or(0.0)),
        })
    }

    /// Measurements at one sample, `dt` after the previous one; `supply`
    /// is the true supply pressure where the supply has a state (its sensor
    /// then adds noise and filtering like the chamber pressures', drawn
    /// after the axes', so that a constant supply leaves the noise of the
    /// axes as it was). Allocation-free.
    pub fn measure<const A: usize>(
        &self,
        state: &mut SensorState<A>,
        truth: &[CylinderSignals; A],
        supply: Option<f64>,
        dt: f64,
    ) -> [Measurement; A] {
        match self {
            SensorModel::Ideal => truth.map(|s| Measurement {
                position: s.position,
                velocity: s.velocity,
                acceleration: Some(s.acceleration),
                pressure_a: s.pressure_a,
                pressure_b: s.pressure_b,
                supply_pressure: supply,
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
                    let (position, velocity, acceleration) = match &state.kalman {
                        Some(k) => {
                            k.step(&mut f.kalman, x);
                            (f.kalman[0], f.kalman[1], Some(f.kalman[2]))
                        }
                        None => {
                            let (xf, v) = state.chain.step(&mut f.chain, x, dt);
                            (xf, v, None)
                        }
                    };
                    let (p_a, p_b) =
                        (s.pressure_a + lab.pressure_noise * noise_a, s.pressure_b + lab.pressure_noise * noise_b);
                    let (pressure_a, pressure_b) = match &state.pressure_filter {
                        Some(pf) => (pf.step(&mut f.pressure_a, p_a), pf.step(&mut f.pressure_b, p_b)),
                        None => (p_a, p_b),
                    };
                    out[i] =
                        Measurement { position, velocity, acceleration, pressure_a, pressure_b, supply_pressure: None };
                }
                if let Some(p) = supply {
                    let noise: f64 = state.rng.sample(StandardNormal);
                    let p = p + lab.pressure_noise * noise;
                    let measured = match &state.pressure_filter {
                        Some(pf) => pf.step(&mut state.supply, p),
                        None => p,
                    };
                    for m in &mut out {
                        m.supply_pressure = Some(measured);
                    }
                }
                out
            }
        }
    }
}
