//! What passes into and out of a control law at one sample, laid out for C.
//!
//! ```text
//! Measurement (x_p, x_p', x_p'', p_A, p_B, p_S) + Reference (x_d, x_d', x_d'', x_d''') -> Output (u, channels)
//! u_valve = clamp(u, -1, 1),   u_valve = 0 for a non-finite u
//! ```
//!
//! A signal no sensor provides (the acceleration without an estimator that
//! gives it, the supply pressure of a constant supply) is NaN: a sensor that
//! provides it never yields NaN, so NaN means "absent" and nothing else.

/// Most internal signals one law publishes per sample.
pub const MAX_CHANNELS: usize = 6;

/// What the sensors deliver to a law at one sample, SI.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Measurement {
    /// Piston position x_p \[m\], 0 at the retracted end.
    pub position: f64,
    /// Piston velocity x_p' \[m/s\].
    pub velocity: f64,
    /// Piston acceleration x_p'' \[m/s^2\]; NaN when no sensor provides it.
    pub acceleration: f64,
    /// Chamber A pressure p_A \[Pa, absolute\].
    pub pressure_a: f64,
    /// Chamber B pressure p_B \[Pa, absolute\].
    pub pressure_b: f64,
    /// Supply pressure p_S \[Pa\]; NaN where the supply has no sensor.
    pub supply_pressure: f64,
}

impl Measurement {
    /// Position, velocity and chamber pressures; no acceleration, no p_S.
    pub const fn new(position: f64, velocity: f64, pressure_a: f64, pressure_b: f64) -> Self {
        Measurement { position, velocity, acceleration: f64::NAN, pressure_a, pressure_b, supply_pressure: f64::NAN }
    }

    /// The acceleration, 0 when absent (a law that needs it is refused
    /// sensors without it before it runs).
    #[inline]
    pub fn acceleration_or_zero(&self) -> f64 {
        if self.acceleration.is_nan() { 0.0 } else { self.acceleration }
    }
}

/// The reference and its first three derivatives at one sample.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Reference {
    /// x_d \[m\].
    pub position: f64,
    /// x_d' \[m/s\].
    pub velocity: f64,
    /// x_d'' \[m/s^2\].
    pub acceleration: f64,
    /// x_d''' \[m/s^3\].
    pub jerk: f64,
}

impl Reference {
    /// Standing still at `position` \[m\]: what an axis without a reference tracks.
    pub const fn hold(position: f64) -> Self {
        Reference { position, velocity: 0.0, acceleration: 0.0, jerk: 0.0 }
    }
}

/// Supply and tank pressure at the valve's P and T ports \[Pa, absolute\].
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Supply {
    /// p_S \[Pa\].
    pub supply_pressure: f64,
    /// p_T \[Pa\].
    pub tank_pressure: f64,
}

/// Where a law takes the supply pressure p_S from.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum SupplySource {
    /// The measured p_S, where the measurement has one; else the model's.
    #[default]
    Measured = 0,
    /// The model's nominal constant, always.
    Model = 1,
}

impl Supply {
    /// The supply a law computes with: the measured p_S where there is one
    /// and `source` takes it, else this one.
    #[inline]
    pub fn seen(&self, source: SupplySource, meas: &Measurement) -> Supply {
        match source {
            SupplySource::Measured if !meas.supply_pressure.is_nan() => {
                Supply { supply_pressure: meas.supply_pressure, tank_pressure: self.tank_pressure }
            }
            _ => *self,
        }
    }
}

/// What a law returns at one sample.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Output {
    /// The law's command, before [`valve_command`].
    pub u: f64,
    /// The law's internal signals (`nu`, the estimates), in its order; the rest 0.
    pub channels: [f64; MAX_CHANNELS],
}

impl Output {
    /// A command with no channels.
    #[inline]
    pub fn command(u: f64) -> Self {
        Output { u, channels: [0.0; MAX_CHANNELS] }
    }

    /// A command with channel values `values` (at most [`MAX_CHANNELS`]).
    #[inline]
    pub fn with_channels(u: f64, values: &[f64]) -> Self {
        let mut out = Output { u, channels: [0.0; MAX_CHANNELS] };
        let n = values.len().min(MAX_CHANNELS);
        out.channels[..n].copy_from_slice(&values[..n]);
        out
    }
}

/// The command the valve gets: `u` saturated to [-1, 1]; a non-finite
/// command becomes 0, the valve's safe null.
#[inline]
pub fn valve_command(u: f64) -> f64 {
    if u.is_finite() { u.clamp(-1.0, 1.0) } else { 0.0 }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_valve_command_saturates_and_nulls_a_non_finite_command() {
        assert_eq!(valve_command(0.25), 0.25);
        assert_eq!(valve_command(2.6), 1.0);
        assert_eq!(valve_command(-7.0), -1.0);
        assert_eq!(valve_command(f64::NAN), 0.0);
        assert_eq!(valve_command(f64::NEG_INFINITY), 0.0);
    }

    #[test]
    fn a_measured_supply_pressure_is_taken_only_when_present_and_asked_for() {
        let model = Supply { supply_pressure: 120e5, tank_pressure: 1e5 };
        let mut m = Measurement::new(0.1, 0.0, 60e5, 50e5);
        assert_eq!(model.seen(SupplySource::Measured, &m), model);
        m.supply_pressure = 110e5;
        assert_eq!(model.seen(SupplySource::Measured, &m).supply_pressure, 110e5);
        assert_eq!(model.seen(SupplySource::Model, &m), model);
        assert_eq!(m.acceleration_or_zero(), 0.0);
    }
}
