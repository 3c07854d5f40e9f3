//! The frequency response of the nonlinear plant, measured by simulation:
//! a sine-dwell. One valve gets `u = u* + delta sin(w t)` about its holding
//! command `u*` (the others hold theirs); once the transient has died out,
//! the piston velocity's fundamental over whole periods,
//!
//! ```text
//! V = (2 / K) sum_k v_k exp(-j w t_k),   G(jw) = V / (-j delta)
//! ```
//!
//! is the plant's `x_p' / u` at `w`, to compare with the linearisation.
//! Velocity rather than position: the plant integrates, and the position
//! would drift with any offset. An overlapped valve is driven on its
//! opening `o = o* + delta sin(w t)`, the command compensated for the lap
//! ([`OpenLoop::lap_compensation`]), as the linearisation's `B` is taken;
//! `delta` is then the opening's amplitude.

use std::f64::consts::TAU;

use nalgebra::Complex;

use crate::analysis::operating_point::OperatingPoint;
use crate::control::Controller;
use crate::control::open_loop::OpenLoop;
use crate::error::SimError;
use crate::plant::Plant;
use crate::sensing::SensorModel;
use crate::sim::closed_loop::{Axis, SimConfig, simulate};
use crate::sim::integrator::Integrator;
use crate::time_signal::Signal;

/// How a sine-dwell is run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DwellSettings {
    /// Amplitude of the command sine delta \[-\].
    pub amplitude: f64,
    /// Simulated time before measuring \[s\].
    pub settle: f64,
    /// Least time measured, rounded up to whole periods \[s\].
    pub measure: f64,
    /// Sample rate of the simulation \[Hz\].
    pub sample_rate: f64,
}

impl Default for DwellSettings {
    fn default() -> Self {
        DwellSettings { amplitude: 0.02, settle: 1.5, measure: 0.5, sample_rate: 10_000.0 }
    }
}

/// `x_p' / u` of axis `axis` at `w` \[rad/s\], measured on the nonlinear plant.
pub fn velocity_response<P: Plant<N, A>, const N: usize, const A: usize>(
    plant: &P,
    op: &OperatingPoint<N, A>,
    axis: usize,
    w: f64,
    settings: &DwellSettings,
) -> Result<Complex<f64>, SimError> {
    let period = TAU / w;
    let periods = (settings.measure / period).ceil().max(1.0);
    // Start and end on whole samples: the dwell is a whole number of periods
    // long only up to one sample, which the window below accounts for.
    let duration = settings.settle + periods * period;
    let valve = plant.actuator(axis).valve;
    let lap = valve.params.lap.max(0.0);
    let opening = valve.opening_of_command(op.commands[axis]);
    let axes: [Axis; A] = std::array::from_fn(|i| {
        let (signal, lap_compensation) = if i == axis {
            (Signal::Sine { amplitude: settings.amplitude, frequency: w / TAU, phase: 0.0, offset: opening }, lap)
        } else {
            (Signal::Constant { value: op.commands[i] }, 0.0)
        };
        Axis { controller: Controller::OpenLoop(OpenLoop { signal, lap_compensation }), reference: None }
    });
    let config =
        SimConfig { sample_rate: settings.sample_rate, duration, integrator: Integrator::Rk4 { substeps: 2 }, seed: 0 };
    let out = simulate(plant, op.state, &axes, &SensorModel::Ideal, &config)?;
    let start = duration - periods * period;
    // The command held over [t_k, t_k+1) is the sine at t_k; its fundamental
    // lags the sine by half a sample, which the ZOH-free linear model does
    // not have: measure against the held command's own phasor.
    let samples: Vec<_> = out.records.iter().filter(|r| r.t >= start - 1e-12).collect();
    let k = samples.len() as f64;
    let (mut v, mut u) = (Complex::new(0.0, 0.0), Complex::new(0.0, 0.0));
    let half = 0.5 / settings.sample_rate;
    for r in &samples {
        let rotor = Complex::from_polar(1.0, -w * r.t);
        v += rotor * r.axes[axis].truth.velocity;
        let o = valve.opening_of_command(r.axes[axis].control.u);
        u += Complex::from_polar(1.0, -w * (r.t + half)) * (o - opening);
    }
    Ok((v * (2.0 / k)) / (u * (2.0 / k)))
}
