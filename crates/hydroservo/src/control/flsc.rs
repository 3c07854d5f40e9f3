//! FLSC: the simplified feedback-linearising controller with pressure
//! feedback (paper Eq. 31), and the estimates of paper Eq. 27.
//!
//! ```text
//! u  = sqrt(2) A_p (nu - lambda p_L) / (K_v sqrt(p_S - p_T - sign(u) p_L))
//! nu = a^1 (x_d'' - k_v e' - k_p e) + a^2 x_p' + a^3,    sign(u) = sign(nu - lambda p_L)
//! a1 = M_eq lambda / A_p,  a2 = (B_t lambda + A_p) / A_p,  a3 = (F_L lambda + C_L p_L) / A_p
//! ```
//!
//! **Unequal areas** (model.md section 9). With `alpha = A_B / A_A` the
//! force-equivalent pressure `p_F = p_A - alpha p_B` takes the place of
//! `p_L` (`A_A p_F` is the hydraulic force), the law commands the flow into
//! chamber A, `Q_A = A_A (nu - lambda p_F)`, and the quasi-static balance of
//! the two chambers (`Q_B = alpha Q_A`, so `p_B - p_T = alpha^2 (p_S - p_A)`
//! extending and `p_S - p_B = alpha^2 (p_A - p_T)` retracting) gives the
//! drop across the metering edge from `p_F` alone:
//!
//! ```text
//! u = sqrt(1 + alpha^3) A_A (nu - lambda p_F) / (K_v sqrt(r)),
//! r = p_S - alpha p_T - p_F  (u >= 0),   r = alpha p_S - p_T + p_F  (u < 0)
//! a1 = M_eq lambda / A_A,  a2 = (B_t lambda + A_A) / A_A,  a3 = (F_L lambda + C_L p_L0) / A_A
//! ```
//!
//! with `p_L0` the load pressure at rest against `F_L`. At `alpha = 1` this is
//! the paper's law term by term (`sqrt(1 + alpha^3) = sqrt(2)`, `p_F = p_L`,
//! `r = p_S - p_T -+ p_L`). An overlapped valve gets its lap added to the
//! command, as in FLPC.
//!
//! Neglecting the pressure dynamics (the valve's load flow equals the
//! displacement plus leakage flow, Eq. 23) and feeding back `lambda p_L`, the
//! motion obeys `nu = a1 x_p'' + a2 x_p' + a3` (Eq. 27); with exact `a^` the
//! error then follows `e'' + k_v e' + k_p e = 0`. `lambda` \[m/(s Pa)\] acts
//! as a flow-pressure coefficient `A_p lambda` and damps the hydraulic
//! resonance.
//!
//! **Guard.** The radicand `r` is floored at
//! [`RADICAND_FLOOR_FRACTION`] of `p_S - p_T`: at a load pressure the valve
//! cannot overcome in that direction, the command saturates instead of
//! dividing by zero.
//!
//! The law is designed here, on the controller's [`AxisModel`]; it runs as
//! its target form ([`FlscLaw::target_form`], `hydroservo_control::flsc`),
//! the code a rig runs.

use nalgebra::Complex;

use crate::control::poles::gains_from_poles;
use crate::control::{AxisModel, Channel, ControlInput, ControlLaw, ControlOutput, Needs, Parameter};
use crate::error::{SimError, require_non_negative};
use crate::signals::{Measurement, RefSample, SignalSet};

/// Smallest radicand, as a fraction of `p_S - p_T`.
pub use hydroservo_control::flsc::RADICAND_FLOOR_FRACTION;

/// The FLSC law: gains, pressure feedback and the model it inverts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlscLaw {
    /// The controller's model of the axis.
    pub model: AxisModel,
    /// `[k_v, k_p]` \[1/s, 1/s^2\] of `s^2 + k_v s + k_p`.
    pub gains: [f64; 2],
    /// Pressure feedback lambda \[m/(s Pa)\].
    pub lambda: f64,
}

impl FlscLaw {
    /// The law for `model` with error poles `poles` (two) and pressure
    /// feedback `lambda` \[m/(s Pa)\]; errors name the field
    /// (`poles`, `lambda`).
    pub fn design(model: AxisModel, poles: &[Complex<f64>], lambda: f64) -> Result<Self, SimError> {
        let gains = gains_from_poles("poles", poles)?;
        let lambda = require_non_negative("lambda", lambda, "m/(s Pa)")?;
        Ok(FlscLaw { model, gains, lambda })
    }

    /// Gains, pressure feedback and the given initial estimates, for reports.
    pub fn parameters(&self, a_hat0: &[f64; 3]) -> Vec<Parameter> {
        vec![
            Parameter::new("k_v", self.gains[0], "1/s"),
            Parameter::new("k_p", self.gains[1], "1/s^2"),
            Parameter::new("lambda", self.lambda, "m/(s Pa)"),
            Parameter::new("a^1(0)", a_hat0[0], "s"),
            Parameter::new("a^2(0)", a_hat0[1], ""),
            Parameter::new("a^3(0)", a_hat0[2], "m/s"),
        ]
    }

    /// The nominal estimates `[a1, a2, a3]` of Eq. 27, with `p_L` in `a3` the
    /// static load pressure `F_L / A_p`.
    pub fn nominal_estimates(&self) -> [f64; 3] {
        let m = &self.model;
        let a = m.cylinder.area_a;
        let p_l = m.cylinder.rest_load_pressure(m.load_force, m.supply.supply_pressure, m.supply.tank_pressure);
        [
            m.mass * self.lambda / a,
            (m.viscous * self.lambda + a) / a,
            (m.load_force * self.lambda + m.cylinder.leakage * p_l) / a,
        ]
    }

    /// The law as it runs: gains, lambda and what it inverts of the model.
    #[inline]
    pub fn target_form(&self) -> hydroservo_control::flsc::FlscLaw {
        let m = &self.model;
        hydroservo_control::flsc::FlscLaw {
            gains: self.gains,
            lambda: self.lambda,
            area_a: m.cylinder.area_a,
            area_ratio: m.cylinder.area_ratio(),
            valve: m.target_valve(),
            supply: m.supply.into(),
            supply_source: m.supply_source,
        }
    }

    /// The regressor `w = [x_d'' - k_v e' - k_p e, x_p', 1]` and the error `e`.
    #[inline]
    pub fn regressor(&self, meas: &Measurement, r: &RefSample) -> ([f64; 3], f64) {
        self.target_form().regressor(&meas.into(), &(*r).into())
    }

    /// `(u, nu)` for estimates `a_hat`, regressor `w` and the measured
    /// pressures: the command saturated to [-1, 1] and the virtual input
    /// `nu = a^ . w`.
    #[inline]
    pub fn command(&self, a_hat: &[f64; 3], w: &[f64; 3], meas: &Measurement) -> (f64, f64) {
        self.target_form().command(a_hat, w, &meas.into())
    }
}

/// FLSC: [`FlscLaw`] with fixed estimates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Flsc {
    /// The law.
    pub law: FlscLaw,
    /// The estimates `[a^1, a^2, a^3]` \[s, -, m/s\].
    pub a_hat: [f64; 3],
}

impl Flsc {
    /// FLSC with the nominal estimates of Eq. 27.
    pub fn new(law: FlscLaw) -> Self {
        Flsc { a_hat: law.nominal_estimates(), law }
    }

    /// The law as it runs.
    #[inline]
    pub fn target_form(&self) -> hydroservo_control::flsc::Flsc {
        hydroservo_control::flsc::Flsc { law: self.law.target_form(), a_hat: self.a_hat }
    }
}

/// The channel FLSC and AFLSC share: the virtual input.
pub(crate) const NU: Channel = Channel { name: "nu", unit: "m/s", description: "virtual input nu = a^ . w" };

impl ControlLaw for Flsc {
    type State = ();

    fn name(&self) -> &'static str {
        "FLSC"
    }

    fn needs(&self) -> Needs {
        Needs { reference: true, signals: SignalSet { acceleration: false, pressures: true } }
    }

    fn channels(&self) -> &'static [Channel] {
        std::slice::from_ref(&NU)
    }

    fn parameters(&self) -> Vec<Parameter> {
        self.law.parameters(&self.a_hat)
    }

    fn error_polynomial(&self) -> Option<Vec<f64>> {
        Some(self.law.gains.to_vec())
    }

    fn target(&self) -> Option<hydroservo_control::Law> {
        Some(hydroservo_control::Law::Flsc(self.target_form()))
    }

    fn initial_state(&self) {}

    #[inline]
    fn step(&self, _state: &(), input: &ControlInput) -> ((), ControlOutput) {
        let (m, r) = input.target();
        ((), self.target_form().step(&m, &r))
    }
}
