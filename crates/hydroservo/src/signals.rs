//! The signals that pass between the layers: what a cylinder does
//! ([`CylinderSignals`], from the plant), what a controller is told
//! ([`Measurement`], from the sensors) and what it is asked to do
//! ([`RefSample`], from the reference trajectory).
//!
//! Every layer speaks these types, and none of them knows another layer's
//! models: the plant produces `CylinderSignals`, the sensors turn them into
//! a `Measurement`, a controller maps a `Measurement` and a `RefSample` to a
//! valve command.

/// The true signals of one cylinder at one instant: what an ideal sensor
/// would read. Controllers never get this; sensors turn it into measurements.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct CylinderSignals {
    /// Piston position x_p \[m\], 0 at the retracted end.
    pub position: f64,
    /// Piston velocity x_p' \[m/s\].
    pub velocity: f64,
    /// Piston acceleration x_p'' \[m/s^2\].
    pub acceleration: f64,
    /// Chamber A pressure p_A \[Pa, absolute\].
    pub pressure_a: f64,
    /// Chamber B pressure p_B \[Pa, absolute\].
    pub pressure_b: f64,
    /// Spool position the flow law sees, in [-1, 1].
    pub spool: f64,
    /// Gas volume D_A in chamber A at the cavitation floor \[m^3\]: the oil
    /// yet to flow back (0 above the floor).
    pub deficit_a: f64,
    /// Gas volume D_B in chamber B at the cavitation floor \[m^3\].
    pub deficit_b: f64,
}

/// What the sensors deliver to a controller at one sample.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Measurement {
    /// Piston position \[m\].
    pub position: f64,
    /// Piston velocity \[m/s\].
    pub velocity: f64,
    /// Piston acceleration \[m/s^2\], when a sensor provides it.
    pub acceleration: Option<f64>,
    /// Chamber A pressure \[Pa\].
    pub pressure_a: f64,
    /// Chamber B pressure \[Pa\].
    pub pressure_b: f64,
    /// Supply pressure p_S \[Pa\], where the supply has a state and a sensor.
    pub supply_pressure: Option<f64>,
}

impl From<&Measurement> for hydroservo_control::Measurement {
    /// The measurement as a control law takes it: an absent signal is NaN.
    #[inline]
    fn from(m: &Measurement) -> Self {
        hydroservo_control::Measurement {
            position: m.position,
            velocity: m.velocity,
            acceleration: m.acceleration.unwrap_or(f64::NAN),
            pressure_a: m.pressure_a,
            pressure_b: m.pressure_b,
            supply_pressure: m.supply_pressure.unwrap_or(f64::NAN),
        }
    }
}

impl From<RefSample> for hydroservo_control::Reference {
    #[inline]
    fn from(r: RefSample) -> Self {
        hydroservo_control::Reference {
            position: r.position,
            velocity: r.velocity,
            acceleration: r.acceleration,
            jerk: r.jerk,
        }
    }
}

impl Measurement {
    /// Load pressure `p_L = p_A - p_B` \[Pa\].
    #[inline]
    pub fn load_pressure(&self) -> f64 {
        self.pressure_a - self.pressure_b
    }
}

/// The reference and its first three derivatives at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RefSample {
    /// x_d \[m\]
    pub position: f64,
    /// x_d' \[m/s\]
    pub velocity: f64,
    /// x_d'' \[m/s^2\]
    pub acceleration: f64,
    /// x_d''' \[m/s^3\]
    pub jerk: f64,
}

/// Which signals a sensor chain delivers, or a control law needs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct SignalSet {
    /// The piston acceleration x_p''.
    pub acceleration: bool,
    /// The chamber pressures p_A, p_B.
    pub pressures: bool,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_load_pressure_is_a_minus_b() {
        let m = Measurement { pressure_a: 80.0e5, pressure_b: 30.0e5, ..Default::default() };
        assert_eq!(m.load_pressure(), 50.0e5);
    }
}
