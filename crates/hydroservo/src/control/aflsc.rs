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
//!
//! **Bounded adaptation** (beyond the paper; off by default). Over long runs
//! with noisy measurements the estimates drift. Two standard remedies, in
//! the same integrated form:
//!
//! - sigma-modification, `d/dt a^ = -gamma e w - sigma (a^ - a^(0))`, a
//!   leakage towards the initial estimates. With `a^ = a^(0) - gamma I` it is
//!   `I' = e w - sigma I`, so the state stays the integral `I` and
//!   `sigma = 0` is the paper's law bit for bit;
//! - projection of `a^(0) - gamma I` onto bounds `[a_min, a_max]`: where an
//!   update would carry an estimate past a bound, the integral is set so
//!   that it sits on the bound, and the estimate leaves it as soon as the
//!   adaptation turns.

use crate::control::flsc::{FlscLaw, NU};
use crate::control::{Channel, ControlInput, ControlLaw, ControlOutput, Needs, Parameter};
use crate::error::{SimError, require_non_negative};

/// AFLSC: the FLSC law, initial estimates and adaptation gains.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Aflsc {
    /// The law.
    pub law: FlscLaw,
    /// Initial estimates `a^(0)` \[s, -, m/s\].
    pub a_hat0: [f64; 3],
    /// Integral gains gamma, one per element of `w` (`gamma_j e w_j` has the
    /// unit of `a^j` per second).
    pub gamma: [f64; 3],
    /// Proportional gains alpha, one per element of `w`.
    pub alpha: [f64; 3],
    /// sigma-modification rates sigma \[1/s\], one per estimate; 0 for the paper's law.
    pub sigma: [f64; 3],
    /// Bounds `(a_min, a_max)` of the integrated estimates, if any.
    pub bounds: Option<([f64; 3], [f64; 3])>,
}

impl Aflsc {
    /// AFLSC starting from FLSC's nominal estimates, the gains checked
    /// (finite, >= 0); errors name the field.
    pub fn design(law: FlscLaw, gamma: [f64; 3], alpha: [f64; 3]) -> Result<Self, SimError> {
        for (name, gains) in [("gamma", &gamma), ("alpha", &alpha)] {
            for g in gains {
                require_non_negative(name, *g, "")?;
            }
        }
        Ok(Aflsc::new(law, gamma, alpha))
    }

    /// AFLSC starting from FLSC's nominal estimates.
    pub fn new(law: FlscLaw, gamma: [f64; 3], alpha: [f64; 3]) -> Self {
        Aflsc { a_hat0: law.nominal_estimates(), law, gamma, alpha, sigma: [0.0; 3], bounds: None }
    }

    /// This law with sigma-modification `sigma` \[1/s\] and bounds; errors
    /// name the field. The bounds must hold the
    /// initial estimates.
    pub fn bounded(mut self, sigma: [f64; 3], bounds: Option<([f64; 3], [f64; 3])>) -> Result<Self, SimError> {
        for s in sigma {
            require_non_negative("sigma", s, "1/s")?;
        }
        if let Some((lo, hi)) = bounds {
            for j in 0..3 {
                let a0 = self.a_hat0[j];
                if !(lo[j].is_finite() && hi[j].is_finite() && lo[j] <= a0 && a0 <= hi[j]) {
                    return Err(SimError::invalid(
                        "a_min / a_max",
                        format!("[{}, {}] for a^{}", lo[j], hi[j], j + 1),
                        format!("finite bounds around the initial estimate a^{}(0) = {a0}", j + 1),
                    ));
                }
            }
        }
        self.sigma = sigma;
        self.bounds = bounds;
        Ok(self)
    }

    /// The estimates for integral `integral` (including this sample) and the
    /// current `e w`.
    #[inline]
    pub fn estimates(&self, integral: &[f64; 3], e: f64, w: &[f64; 3]) -> [f64; 3] {
        self.target_form().estimates(integral, e, w)
    }

    /// The law as it runs (`hydroservo_control::aflsc`): the update above,
    /// the projection and the FLSC command.
    #[inline]
    pub fn target_form(&self) -> hydroservo_control::aflsc::Aflsc {
        let (a_min, a_max) = self.bounds.unwrap_or(([0.0; 3], [0.0; 3]));
        hydroservo_control::aflsc::Aflsc {
            law: self.law.target_form(),
            a_hat0: self.a_hat0,
            gamma: self.gamma,
            alpha: self.alpha,
            sigma: self.sigma,
            bounded: self.bounds.is_some(),
            a_min,
            a_max,
        }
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
        if self.sigma != [0.0; 3] {
            for (j, s) in self.sigma.iter().enumerate() {
                p.push(Parameter::new(format!("sigma_{}", j + 1), *s, "1/s"));
            }
        }
        if let Some((lo, hi)) = &self.bounds {
            for j in 0..3 {
                p.push(Parameter::new(format!("a^{}_min", j + 1), lo[j], ""));
                p.push(Parameter::new(format!("a^{}_max", j + 1), hi[j], ""));
            }
        }
        p
    }

    fn error_polynomial(&self) -> Option<Vec<f64>> {
        Some(self.law.gains.to_vec())
    }

    fn target(&self) -> Option<hydroservo_control::Law> {
        Some(hydroservo_control::Law::Aflsc(self.target_form()))
    }

    fn initial_state(&self) -> [f64; 3] {
        [0.0; 3]
    }

    #[inline]
    fn step(&self, integral: &[f64; 3], input: &ControlInput) -> ([f64; 3], ControlOutput) {
        let (m, r) = input.target();
        self.target_form().step(integral, &m, &r, input.dt)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::control::AxisModel;
    use crate::reference;
    use crate::signals::{Measurement, RefSample};

    fn law() -> FlscLaw {
        FlscLaw { model: AxisModel::nominal_models(&reference::robot())[0], gains: [40.0, 800.0], lambda: 1e-8 }
    }

    fn input(x: f64, xd: f64) -> ControlInput {
        ControlInput {
            t: 0.0,
            dt: 1e-3,
            reference: Some(RefSample { position: xd, ..Default::default() }),
            measured: Measurement {
                position: x,
                velocity: 0.1,
                pressure_a: 60e5,
                pressure_b: 55e5,
                ..Default::default()
            },
        }
    }

    #[test]
    fn one_adaptation_step_by_hand() {
        // e = 2 mm, w = [-k_v e' - k_p e, v, 1] with e' = 0.1 m/s.
        let a = Aflsc::new(law(), [10.0, 1000.0, 1000.0], [0.5, 0.0, 0.0]);
        let (next, out) = a.step(&[0.0; 3], &input(0.102, 0.1));
        let e: f64 = 0.002;
        let w = [-40.0 * 0.1 - 800.0 * e, 0.1, 1.0];
        for j in 0..3 {
            assert!((next[j] - e * w[j] * 1e-3).abs() < 1e-18);
        }
        let a1 = a.a_hat0[0] - 10.0 * e * w[0] * 1e-3 - 0.5 * e * w[0];
        assert!((out.channels[1] - a1).abs() < 1e-15, "{} vs {a1}", out.channels[1]);
        assert!((out.channels[3] - (a.a_hat0[2] - 1000.0 * e * 1e-3)).abs() < 1e-15);
    }

    #[test]
    fn sigma_modification_leaks_the_integral_and_zero_sigma_is_the_paper_law() {
        let paper = Aflsc::new(law(), [10.0, 1000.0, 1000.0], [0.0; 3]);
        let leaky = paper.bounded([0.0, 0.2, 0.0], None).unwrap();
        let i0 = [1e-4, 2e-4, -3e-4];
        // At zero error the integral decays by sigma dt per sample.
        let (next, _) = leaky.step(&i0, &input(0.1, 0.1));
        assert_eq!(next[0], i0[0]);
        assert!((next[1] - i0[1] * (1.0 - 0.2e-3)).abs() < 1e-18);
        let same = paper.bounded([0.0; 3], None).unwrap();
        let inp = input(0.1023, 0.1);
        assert_eq!(same.step(&i0, &inp), paper.step(&i0, &inp));
    }

    #[test]
    fn projection_keeps_the_estimates_in_their_bounds() {
        let a0 = Aflsc::new(law(), [10.0, 1000.0, 1000.0], [0.0; 3]).a_hat0;
        let lo = [0.9 * a0[0], 0.99 * a0[1], a0[2] - 1e-3];
        let hi = [1.1 * a0[0], 1.01 * a0[1], a0[2] + 1e-3];
        let a = Aflsc::new(law(), [10.0, 1000.0, 1000.0], [0.0; 3]).bounded([0.0; 3], Some((lo, hi))).unwrap();
        // A persistent error drives every estimate to a bound and holds it there.
        let mut s = [0.0; 3];
        let mut out = ControlOutput::default();
        for _ in 0..20_000 {
            (s, out) = a.step(&s, &input(0.11, 0.1));
        }
        for j in 0..3 {
            let est = out.channels[j + 1];
            assert!(est >= lo[j] - 1e-15 && est <= hi[j] + 1e-15, "a^{} = {est}", j + 1);
        }
        assert!((out.channels[3] - lo[2]).abs() < 1e-12 || (out.channels[3] - hi[2]).abs() < 1e-12);
        // The error turns: the estimate leaves the bound at once.
        let (_, back) = a.step(&s, &input(0.09, 0.1));
        assert_ne!(back.channels[3], out.channels[3]);
        assert!(a.bounded([0.0; 3], Some((hi, lo))).is_err());
    }
}
