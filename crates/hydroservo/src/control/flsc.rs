//! FLSC: the simplified feedback-linearising controller with pressure
//! feedback (paper Eq. 31), and the estimates of paper Eq. 27.
//!
//! ```text
//! u  = sqrt(2) A_p (nu - lambda p_L) / (K_v sqrt(p_S - p_T - sign(u) p_L))
//! nu = a^1 (x_d'' - k_v e' - k_p e) + a^2 x_p' + a^3,    sign(u) = sign(nu - lambda p_L)
//! a1 = M_eq lambda / A_p,  a2 = (B_t lambda + A_p) / A_p,  a3 = (F_L lambda + C_L p_L) / A_p
//! ```
//!
//! Neglecting the pressure dynamics (the valve's load flow equals the
//! displacement plus leakage flow, Eq. 23) and feeding back `lambda p_L`, the
//! motion obeys `nu = a1 x_p'' + a2 x_p' + a3` (Eq. 27); with exact `a^` the
//! error then follows `e'' + k_v e' + k_p e = 0`. `lambda` [m/(s Pa)] acts
//! as a flow-pressure coefficient `A_p lambda` and damps the hydraulic
//! resonance.
//!
//! **Guard.** The radicand `p_S - p_T - sign(u) p_L` is floored at
//! [`RADICAND_FLOOR_FRACTION`] of `p_S - p_T`: at a load pressure the valve
//! cannot overcome in that direction, the command saturates instead of
//! dividing by zero.

use crate::control::AxisModel;
use crate::math::sign_nonneg;

/// Smallest radicand, as a fraction of `p_S - p_T`.
pub const RADICAND_FLOOR_FRACTION: f64 = 1e-3;

/// The FLSC law: gains, pressure feedback and the model it inverts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlscLaw {
    /// The controller's model of the axis.
    pub model: AxisModel,
    /// `[k_v, k_p]` [1/s, 1/s^2] of `s^2 + k_v s + k_p`.
    pub gains: [f64; 2],
    /// Pressure feedback lambda [m/(s Pa)].
    pub lambda: f64,
}

/// The measured signals FLSC uses.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlscInput {
    /// x_p [m]
    pub position: f64,
    /// x_p' [m/s]
    pub velocity: f64,
    /// p_L = p_A - p_B [Pa]
    pub load_pressure: f64,
}

impl From<&crate::control::Measurement> for FlscInput {
    fn from(m: &crate::control::Measurement) -> Self {
        FlscInput { position: m.position, velocity: m.velocity, load_pressure: m.pressure_a - m.pressure_b }
    }
}

impl FlscLaw {
    /// The nominal estimates `[a1, a2, a3]` of Eq. 27, with `p_L` in `a3` the
    /// static load pressure `F_L / A_p`.
    pub fn nominal_estimates(&self) -> [f64; 3] {
        let m = &self.model;
        let a = m.cylinder.piston_area;
        let p_l = m.load_force / a;
        [
            m.mass * self.lambda / a,
            (m.viscous * self.lambda + a) / a,
            (m.load_force * self.lambda + m.cylinder.leakage * p_l) / a,
        ]
    }

    /// The regressor `w = [x_d'' - k_v e' - k_p e, x_p', 1]` and the error `e`.
    #[inline]
    pub fn regressor(&self, meas: &FlscInput, r: &crate::sim::trajectory::RefSample) -> ([f64; 3], f64) {
        let [k_v, k_p] = self.gains;
        let e = meas.position - r.position;
        let de = meas.velocity - r.velocity;
        ([r.acceleration - k_v * de - k_p * e, meas.velocity, 1.0], e)
    }

    /// `(u, nu)` for estimates `a_hat` and regressor `w`: the command
    /// saturated to [-1, 1] and the virtual input `nu = a^ . w`.
    #[inline]
    pub fn command(&self, a_hat: &[f64; 3], w: &[f64; 3], load_pressure: f64) -> (f64, f64) {
        let m = &self.model;
        let nu = a_hat[0] * w[0] + a_hat[1] * w[1] + a_hat[2] * w[2];
        let demand = nu - self.lambda * load_pressure;
        let span = m.supply.supply_pressure - m.supply.tank_pressure;
        let radicand = (span - sign_nonneg(demand) * load_pressure).max(RADICAND_FLOOR_FRACTION * span);
        let u = std::f64::consts::SQRT_2 * m.cylinder.piston_area * demand / (m.valve_coefficient * radicand.sqrt());
        (u.clamp(-1.0, 1.0), nu)
    }
}

/// FLSC: [`FlscLaw`] with fixed estimates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Flsc {
    /// The law.
    pub law: FlscLaw,
    /// The estimates `[a^1, a^2, a^3]` [s, -, m/s].
    pub a_hat: [f64; 3],
}

impl Flsc {
    /// FLSC with the nominal estimates of Eq. 27.
    pub fn new(law: FlscLaw) -> Self {
        Flsc { a_hat: law.nominal_estimates(), law }
    }
}
