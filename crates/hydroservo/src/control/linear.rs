//! The linear baseline: proportional position control with optional
//! velocity feed-forward, its gain set from a gain margin on the linearised
//! plant.
//!
//! ```text
//! u = K_p (x_d - x_p) + K_ff x_d'
//! ```
//!
//! The gain comes from the frequency response of the controller's model
//! linearised at mid stroke ([`LinearisedAxis`]): `K_p` is the gain that
//! leaves the margin asked for at the phase crossover. The hydraulic
//! damping is tiny (B_t and leakage only), which is why the gain is small:
//! the conservative linear design of the paper's premise. The feed-forward
//! `K_ff = A_A / K_qA` makes the valve deliver the reference's displacement
//! flow into chamber A at the no-load pressure drop.

use crate::control::linearised::LinearisedAxis;
use crate::control::{AxisModel, ControlInput, ControlLaw, ControlOutput, Needs, Parameter};
use crate::error::SimError;

/// Gains of the linear baseline, `K_p` \[1/m\] and `K_ff` \[s/m\]; the
/// law's target form, the code a rig runs.
pub use hydroservo_control::linear::LinearGains;

/// How the proportional gain is chosen.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ProportionalGain {
    /// `K_p` that leaves this gain margin (a factor > 1; 2 is 6 dB) at mid stroke.
    GainMargin(f64),
    /// `K_p` as given \[1/m\].
    Fixed(f64),
}

/// The linear baseline: its gains and the linearisation they were designed on.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Linear {
    /// The gains in use.
    pub gains: LinearGains,
    /// The controller's model linearised at mid stroke.
    pub plant: LinearisedAxis,
    /// The gain margin the gain was designed for (a factor), `None` for a given `K_p`.
    pub design_gain_margin: Option<f64>,
}

impl Linear {
    /// Designs the baseline on `model` at mid stroke; errors name the
    /// field (`gain_margin`, `k_p`).
    pub fn design(model: &AxisModel, gain: ProportionalGain, velocity_feedforward: bool) -> Result<Self, SimError> {
        let plant = LinearisedAxis::at(model, 0.5 * model.cylinder.stroke);
        let k_p = match gain {
            ProportionalGain::Fixed(k_p) => crate::error::require_positive("k_p", k_p, "1/m")?,
            ProportionalGain::GainMargin(gm) => {
                if !(gm.is_finite() && gm > 1.0) {
                    return Err(SimError::invalid("gain_margin", gm, "> 1 (a factor; 2 is 6 dB)"));
                }
                let k_p = plant.gain_for_margin(gm);
                // Without damping the resonance is infinitely high, so no
                // gain leaves a margin (K_p = 0); without a phase crossover
                // any gain does (K_p = inf). Neither is a design.
                if !(k_p.is_finite() && k_p > 0.0) {
                    let (w_h, zeta) = (plant.natural_frequency(), plant.damping_ratio());
                    let why = if zeta.abs() < 1e-9 {
                        "its hydraulic mode is undamped (no viscous friction, leakage or valve flow-pressure \
                         slope), so no gain leaves a margin"
                            .to_string()
                    } else {
                        format!(
                            "its hydraulic mode is at {} rad/s with damping ratio {} (mass {} kg): not a drive's",
                            crate::error::short(w_h),
                            crate::error::short(zeta),
                            crate::error::short(model.mass)
                        )
                    };
                    return Err(SimError::invalid(
                        "gain_margin",
                        gm,
                        format!(
                            "a margin the model at mid stroke can give, but {why}: the design gives K_p = {k_p}; \
                             set k_p instead, or give the model damping (its viscous_friction or leakage > 0)"
                        ),
                    ));
                }
                k_p
            }
        };
        let k_ff = if velocity_feedforward { plant.feedforward_gain() } else { 0.0 };
        let design_gain_margin = match gain {
            ProportionalGain::GainMargin(gm) => Some(gm),
            ProportionalGain::Fixed(_) => None,
        };
        Ok(Linear { gains: LinearGains { k_p, k_ff }, plant, design_gain_margin })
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
            Parameter::new("w_h formula", self.plant.textbook_frequency(), "rad/s"),
            Parameter::new("zeta_h", self.plant.damping_ratio(), ""),
        ]
    }

    fn target(&self) -> Option<hydroservo_control::Law> {
        Some(hydroservo_control::Law::Linear(self.gains))
    }

    fn initial_state(&self) {}

    #[inline]
    fn step(&self, _state: &(), input: &ControlInput) -> ((), ControlOutput) {
        let (m, r) = input.target();
        ((), self.gains.step(&m, &r))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plant::assembly::ActuatorOnMass;
    use crate::reference;

    #[test]
    fn the_design_linearises_at_mid_stroke() {
        // HSS 1 on 680 kg at x_p = S / 2 = 0.125 m: V_A = V_B = 5e-5 + 2e-3 * 0.125 = 3e-4 m^3,
        // w_h = sqrt(beta A^2 (1 / V_A + 1 / V_B) / M) = sqrt(1e9 * 4e-6 * 6666.7 / 680) = 198.030 rad/s.
        let p = ActuatorOnMass::new(reference::actuator(0), 680.0, 0.0);
        let model = AxisModel::nominal_models(&p)[0];
        let l = Linear::design(&model, ProportionalGain::Fixed(10.0), false).unwrap();
        let w = l.plant.textbook_frequency();
        assert!((w - 198.030).abs() < 1e-3, "w_h = {w} rad/s");
    }

    #[test]
    fn command_by_hand() {
        // u = K_p e + K_ff x_d' = 20 * 0.01 + 5 * 0.05 = 0.45; e = 0.1 m saturates (2.25 -> 1).
        let g = LinearGains { k_p: 20.0, k_ff: 5.0 };
        assert!((g.command(0.10, 0.11, 0.05) - 0.45).abs() < 1e-15);
        assert_eq!(g.command(0.0, 0.1, 0.05), 1.0);
        assert_eq!(g.command(0.1, 0.0, -0.05), -1.0);
    }

    #[test]
    fn the_report_lists_the_design() {
        // K_ff = A_A / K_qA, K_qA = K_v sqrt((p_S - p_T) / 2) for equal areas:
        // K_v = (40 L/min) / sqrt(35 bar) = 3.56348e-7, K_qA = 3.56348e-7 * sqrt(59.5e5) = 8.69227e-4 m^3/s,
        // K_ff = 2e-3 / 8.69227e-4 = 2.30089 s/m.
        let p = ActuatorOnMass::new(reference::actuator(0), 680.0, 0.0);
        let model = AxisModel::nominal_models(&p)[0];
        let l = Linear::design(&model, ProportionalGain::GainMargin(2.0), true).unwrap();
        assert!((l.gains.k_ff - 2.30089).abs() < 1e-5, "K_ff = {}", l.gains.k_ff);
        let listed = |name: &str| l.parameters().iter().find(|q| q.name == name).map(|q| q.value);
        assert_eq!(listed("K_p"), Some(l.gains.k_p));
        assert_eq!(listed("K_ff"), Some(l.gains.k_ff));
        assert!((listed("gain margin").unwrap() - 2.0).abs() < 1e-9);
        assert!((listed("w_h formula").unwrap() - 198.030).abs() < 1e-3); // the mid-stroke value above
        // A position loop: it needs the reference and no pressure or acceleration signal.
        let needs = l.needs();
        assert!(needs.reference && !needs.signals.pressures && !needs.signals.acceleration);
        assert_eq!(l.name(), "linear P");
    }

    #[test]
    fn a_gain_margin_is_a_finite_factor_above_one() {
        // A margin of 1 is the stability limit itself; below it, or not finite, is no margin.
        let p = ActuatorOnMass::new(reference::actuator(0), 680.0, 0.0);
        let model = AxisModel::nominal_models(&p)[0];
        for gm in [1.0, 0.5, f64::INFINITY, f64::NAN] {
            let e = Linear::design(&model, ProportionalGain::GainMargin(gm), false).unwrap_err().to_string();
            assert!(e.starts_with("gain_margin = "), "{gm}: {e}");
        }
        assert!(Linear::design(&model, ProportionalGain::GainMargin(2.0), false).is_ok());
    }
}
