//! The linear baseline: proportional position control with optional
//! velocity feed-forward, its gain set from a gain margin on the linearised
//! plant.
//!
//! ```text
//! u = K_p (x_d - x_p) + K_ff x_d'
//! ```
//!
//! **Linearised plant** (valve at null, mid stroke): with the flow gain
//! `K_q = K_v sqrt((p_S - p_T) / 2)`, the flow-pressure coefficient
//! `K_ce = K_c + C_L` (`K_c = 0` for a critically centred valve at null) and
//! `k = beta (1/V_A + 1/V_B)`, the continuity and force equations give
//!
//! ```text
//! x_p / u = A_p k K_q / ( s (M s^2 + (B_t + M k K_ce) s + k (A_p^2 + B_t K_ce)) )
//! ```
//!
//! a pure integrator times the hydraulic resonance
//! `w_h^2 = k (A_p^2 + B_t K_ce) / M`. Its phase crosses -180 deg at `w_h`,
//! where the loop gain is `K_p A_p k K_q / ((B_t + M k K_ce) w_h^2)`. A gain
//! margin `GM` therefore gives
//!
//! ```text
//! K_p = (B_t + M k K_ce) w_h^2 / (GM A_p k K_q)
//! ```
//!
//! The hydraulic damping is tiny (B_t and leakage only), which is why the
//! gain is small: the conservative linear design of the paper's premise.
//! The feed-forward `K_ff = A_p / K_q` makes the valve deliver the
//! reference's displacement flow at the nominal pressure drop.

use crate::control::{AxisModel, ControlInput, ControlLaw, ControlOutput, Needs, Parameter};
use crate::error::SimError;

/// Gains of the linear baseline.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinearGains {
    /// Proportional gain K_p [1/m].
    pub k_p: f64,
    /// Velocity feed-forward gain K_ff [s/m]; 0 for pure P control.
    pub k_ff: f64,
}

/// How the proportional gain is chosen.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ProportionalGain {
    /// `K_p` that leaves this gain margin (a factor > 1; 2 is 6 dB) at mid stroke.
    GainMargin(f64),
    /// `K_p` as given [1/m].
    Fixed(f64),
}

/// The linear baseline: its gains and the linearisation they were designed on.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Linear {
    /// The gains in use.
    pub gains: LinearGains,
    /// The controller's model linearised at mid stroke.
    pub plant: LinearisedAxis,
}

impl Linear {
    /// Designs the baseline on `model` at mid stroke; `key` names the
    /// controller's table in errors (`{key}.gain_margin`, `{key}.k_p`).
    pub fn design(
        key: &str,
        model: &AxisModel,
        gain: ProportionalGain,
        velocity_feedforward: bool,
    ) -> Result<Self, SimError> {
        let plant = LinearisedAxis::at(model, 0.5 * model.cylinder.stroke);
        let k_p = match gain {
            ProportionalGain::Fixed(k_p) => crate::error::require_positive(&format!("{key}.k_p"), k_p, "1/m")?,
            ProportionalGain::GainMargin(gm) => {
                if !(gm.is_finite() && gm > 1.0) {
                    return Err(SimError::invalid(format!("{key}.gain_margin"), gm, "> 1 (a factor; 2 is 6 dB)"));
                }
                plant.gain_for_margin(gm)
            }
        };
        let k_ff = if velocity_feedforward { plant.feedforward_gain() } else { 0.0 };
        Ok(Linear { gains: LinearGains { k_p, k_ff }, plant })
    }
}

impl ControlLaw for Linear {
    type State = ();

    fn name(&self) -> &'static str {
        "linear P"
    }

    fn needs(&self) -> Needs {
        Needs { reference: true, ..Default::default() }
    }

    fn parameters(&self) -> Vec<Parameter> {
        vec![
            Parameter::new("K_p", self.gains.k_p, "1/m"),
            Parameter::new("K_ff", self.gains.k_ff, "s/m"),
            Parameter::new("gain margin", self.plant.gain_margin(self.gains.k_p), ""),
            Parameter::new("w_h", self.plant.natural_frequency(), "rad/s"),
            Parameter::new("zeta_h", self.plant.damping_ratio(), ""),
        ]
    }

    fn initial_state(&self) {}

    #[inline]
    fn step(&self, _state: &(), input: &ControlInput) -> ((), ControlOutput) {
        let r = input.reference_or_hold();
        ((), ControlOutput::command(self.gains.command(input.measured.position, r.position, r.velocity)))
    }
}

/// The linearised valve-cylinder-mass plant at one operating point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinearisedAxis {
    /// Piston area A_p [m^2].
    pub area: f64,
    /// Moving mass M [kg].
    pub mass: f64,
    /// Viscous friction B_t [N s/m].
    pub viscous: f64,
    /// Flow gain K_q [m^3/s per unit u].
    pub flow_gain: f64,
    /// Flow-pressure coefficient K_ce [m^3/(s Pa)].
    pub flow_pressure: f64,
    /// Compliance factor k = beta (1/V_A + 1/V_B) [Pa/m^3].
    pub compliance: f64,
}

impl LinearisedAxis {
    /// The model's axis linearised at the valve null and piston position `x_p`.
    pub fn at(model: &AxisModel, x_p: f64) -> Self {
        let c = &model.cylinder;
        let (v_a, v_b) = c.volumes(x_p);
        let span = model.pressure_span();
        LinearisedAxis {
            area: c.area_a,
            mass: model.mass,
            viscous: model.viscous,
            flow_gain: model.valve.k_v() * (0.5 * span).sqrt(),
            flow_pressure: c.leakage,
            compliance: c.bulk_modulus * (1.0 / v_a + 1.0 / v_b),
        }
    }

    /// Hydraulic natural frequency w_h [rad/s].
    pub fn natural_frequency(&self) -> f64 {
        (self.compliance * (self.area * self.area + self.viscous * self.flow_pressure) / self.mass).sqrt()
    }

    /// Damping ratio of the hydraulic resonance [-].
    pub fn damping_ratio(&self) -> f64 {
        let c = (self.viscous + self.mass * self.compliance * self.flow_pressure) / self.mass;
        c / (2.0 * self.natural_frequency())
    }

    /// Gain margin [-] (a factor, not dB) of the loop under `K_p` [1/m].
    pub fn gain_margin(&self, k_p: f64) -> f64 {
        let w = self.natural_frequency();
        (self.viscous + self.mass * self.compliance * self.flow_pressure) * w * w
            / (k_p * self.area * self.compliance * self.flow_gain)
    }

    /// The `K_p` [1/m] that leaves gain margin `margin` (a factor > 1).
    pub fn gain_for_margin(&self, margin: f64) -> f64 {
        self.gain_margin(1.0) / margin
    }

    /// Feed-forward gain `A_p / K_q` [s/m].
    pub fn feedforward_gain(&self) -> f64 {
        self.area / self.flow_gain
    }

    /// Open-loop frequency response `x_p / u` at `w` [rad/s] as `(re, im)`.
    pub fn response(&self, w: f64) -> (f64, f64) {
        // Denominator s (M s^2 + c1 s + c0) at s = jw: -c1 w^2 + j (c0 w - M w^3)
        let c1 = self.viscous + self.mass * self.compliance * self.flow_pressure;
        let c0 = self.compliance * (self.area * self.area + self.viscous * self.flow_pressure);
        let (dr, di) = (-c1 * w * w, c0 * w - self.mass * w * w * w);
        let n = self.area * self.compliance * self.flow_gain;
        let d2 = dr * dr + di * di;
        (n * dr / d2, -n * di / d2)
    }
}

impl LinearGains {
    /// `u = K_p (x_d - x_p) + K_ff x_d'`, saturated to [-1, 1].
    #[inline]
    pub fn command(&self, position: f64, reference_position: f64, reference_velocity: f64) -> f64 {
        (self.k_p * (reference_position - position) + self.k_ff * reference_velocity).clamp(-1.0, 1.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::reference;

    fn hss1() -> LinearisedAxis {
        let model = AxisModel::nominal_models(&reference::robot())[0];
        LinearisedAxis::at(&model, 0.5 * model.cylinder.stroke)
    }

    #[test]
    fn hand_computed_gain_for_hss1() {
        // Mid stroke: V_A = V_B = 5e-5 + 2e-3 * 0.125 = 3e-4 m^3, k = 1e9 * 2 / 3e-4.
        let k = 1.0e9 * 2.0 / 3.0e-4;
        let k_q = (40.0 / 60_000.0) / (35.0e5f64).sqrt() * (0.5 * 119.0e5f64).sqrt();
        let (b, m, a, k_ce) = (2000.0, hss1().mass, 2.0e-3, 1.0e-13);
        let w2 = k * (a * a + b * k_ce) / m;
        let k_p = (b + m * k * k_ce) * w2 / (2.0 * a * k * k_q);
        let lin = hss1();
        assert!((lin.compliance - k).abs() < 1e-9 * k);
        assert!((lin.flow_gain - k_q).abs() < 1e-12 * k_q);
        assert!((lin.gain_for_margin(2.0) - k_p).abs() < 1e-9 * k_p, "{} vs {k_p}", lin.gain_for_margin(2.0));
        // About 4.2 /m: the conservative gain of the paper's premise.
        assert!((4.0..4.3).contains(&k_p), "{k_p}");
        assert!((lin.feedforward_gain() - a / k_q).abs() < 1e-12);
    }

    #[test]
    fn the_frequency_response_has_the_stated_gain_margin() {
        // Find the phase crossover (-180 deg) of K_p G(jw) by bisection and
        // read the gain there: it must be 1 / GM.
        let lin = hss1();
        let k_p = lin.gain_for_margin(2.0);
        let phase = |w: f64| {
            let (re, im) = lin.response(w);
            im.atan2(re) // in (-pi, pi]; the integrator starts at -pi/2
        };
        let (mut lo, mut hi) = (0.5 * lin.natural_frequency(), 2.0 * lin.natural_frequency());
        // Below the crossover the phase is in (-pi, -pi/2), above it has wrapped to (0, pi).
        assert!(phase(lo) < 0.0 && phase(hi) > 0.0);
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if phase(mid) < 0.0 { lo = mid } else { hi = mid }
        }
        let (re, im) = lin.response(lo);
        let gain = k_p * (re * re + im * im).sqrt();
        assert!((gain - 0.5).abs() < 1e-6, "loop gain at the phase crossover {gain}");
        assert!((lo - lin.natural_frequency()).abs() < 1e-6 * lo);
    }
}
