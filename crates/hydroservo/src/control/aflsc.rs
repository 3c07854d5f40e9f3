//! AFLSC: FLSC whose estimates adapt (paper Eqs. 32-33, corrected by
//! model.md erratum 5), in integrated form:
//!
//! ```text
//! a^(t) = a^(0) - gamma * integral_0^t e w dt - alpha * e w      (element-wise)
//! w     = [x_d'' - k_v e' - k_p e, x_p', 1],   sign(1/a1) = +1
//! ```
//!
//! The paper's `d/dt a^ = -gamma e w - alpha d/dt (e w)` integrates to this,
//! so no derivative of `e w` is taken. The integral is the law's state,
//! advanced by the rectangle rule at each sample; with `gamma = alpha = 0`
//! AFLSC is FLSC exactly.

use crate::control::flsc::{FlscLaw, NU};
use crate::control::{Channel, ControlInput, ControlLaw, ControlOutput, Needs, Parameter};
use crate::error::{SimError, require_non_negative};

/// AFLSC: the FLSC law, initial estimates and adaptation gains.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Aflsc {
    /// The law.
    pub law: FlscLaw,
    /// Initial estimates `a^(0)` [s, -, m/s].
    pub a_hat0: [f64; 3],
    /// Integral gains gamma, one per element of `w` (`gamma_j e w_j` has the
    /// unit of `a^j` per second).
    pub gamma: [f64; 3],
    /// Proportional gains alpha, one per element of `w`.
    pub alpha: [f64; 3],
}

impl Aflsc {
    /// AFLSC starting from FLSC's nominal estimates, the gains checked
    /// (finite, >= 0); `key` names the controller's table in errors.
    pub fn design(key: &str, law: FlscLaw, gamma: [f64; 3], alpha: [f64; 3]) -> Result<Self, SimError> {
        for (name, gains) in [("gamma", &gamma), ("alpha", &alpha)] {
            for g in gains {
                require_non_negative(&format!("{key}.{name}"), *g, "")?;
            }
        }
        Ok(Aflsc::new(law, gamma, alpha))
    }

    /// AFLSC starting from FLSC's nominal estimates.
    pub fn new(law: FlscLaw, gamma: [f64; 3], alpha: [f64; 3]) -> Self {
        Aflsc { a_hat0: law.nominal_estimates(), law, gamma, alpha }
    }

    /// The estimates for integral `integral` (including this sample) and the
    /// current `e w`.
    #[inline]
    pub fn estimates(&self, integral: &[f64; 3], e: f64, w: &[f64; 3]) -> [f64; 3] {
        std::array::from_fn(|j| self.a_hat0[j] - self.gamma[j] * integral[j] - self.alpha[j] * e * w[j])
    }
}

/// The channels of [`Aflsc`]: the virtual input and the three estimates.
const AFLSC_CHANNELS: [Channel; 4] = [
    NU,
    Channel { name: "a1", unit: "s", description: "estimate a^1 (M_eq lambda / A_p)" },
    Channel { name: "a2", unit: "", description: "estimate a^2 ((B_t lambda + A_p) / A_p)" },
    Channel { name: "a3", unit: "m/s", description: "estimate a^3 ((F_L lambda + C_L p_L) / A_p)" },
];

impl ControlLaw for Aflsc {
    /// The integral of `e w dt` in the adaptation law.
    type State = [f64; 3];

    fn name(&self) -> &'static str {
        "AFLSC"
    }

    fn needs(&self) -> Needs {
        Needs { reference: true, signals: crate::signals::SignalSet { acceleration: false, pressures: true } }
    }

    fn channels(&self) -> &'static [Channel] {
        &AFLSC_CHANNELS
    }

    fn parameters(&self) -> Vec<Parameter> {
        let mut p = self.law.parameters(&self.a_hat0);
        for (name, gains) in [("gamma", &self.gamma), ("alpha", &self.alpha)] {
            for (j, g) in gains.iter().enumerate() {
                p.push(Parameter::new(format!("{name}_{}", j + 1), *g, ""));
            }
        }
        p
    }

    fn initial_state(&self) -> [f64; 3] {
        [0.0; 3]
    }

    #[inline]
    fn step(&self, integral: &[f64; 3], input: &ControlInput) -> ([f64; 3], ControlOutput) {
        let m = &input.measured;
        let (w, e) = self.law.regressor(m, &input.reference_or_hold());
        let mut next = *integral;
        for j in 0..3 {
            next[j] += e * w[j] * input.dt;
        }
        let a_hat = self.estimates(&next, e, &w);
        let (u, nu) = self.law.command(&a_hat, &w, m);
        (next, ControlOutput::with_channels(u, &[nu, a_hat[0], a_hat[1], a_hat[2]]))
    }
}
