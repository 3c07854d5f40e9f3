//! FLSC: the simplified feedback-linearising controller with pressure
//! feedback (paper Eq. 31, for unequal areas as in model.md section 9), in
//! its target form. The derivation and the design are the simulator's
//! (`hydroservo::control::flsc`).
//!
//! ```text
//! w  = [x_d'' - k_v e' - k_p e, x_p', 1],   e = x_p - x_d,   nu = a^ . w
//! p_F = p_A - alpha p_B,   alpha = A_B / A_A
//! u  = sqrt(1 + alpha^3) A_A (nu - lambda p_F) / (K_v sqrt(r))
//! r  = p_S - alpha p_T - p_F  (nu - lambda p_F >= 0),   alpha p_S - p_T + p_F  (< 0)
//! ```
//!
//! At `alpha = 1` this is the paper's `sqrt(2) A_p (nu - lambda p_L) / (K_v sqrt(p_S - p_T -+ p_L))`.
//! An overlapped valve gets its lap added ([`ValveModel::command_for_opening`]).
//!
//! **Guard.** The radicand `r` is floored at [`RADICAND_FLOOR_FRACTION`]
//! of `p_S - p_T`: at a load pressure the valve cannot overcome in that
//! direction the command saturates instead of dividing by zero.

use crate::signals::{Measurement, Output, Reference, Supply, SupplySource};
use crate::valve::ValveModel;

/// Smallest radicand, as a fraction of `p_S - p_T`.
pub const RADICAND_FLOOR_FRACTION: f64 = 1e-3;

/// `1` for `x >= 0` (zero included), `-1` below.
#[inline]
fn sign_nonneg(x: f64) -> f64 {
    if x >= 0.0 { 1.0 } else { -1.0 }
}

/// The FLSC law: gains, pressure feedback and what it inverts of the axis.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlscLaw {
    /// `[k_v, k_p]` \[1/s, 1/s^2\] of `s^2 + k_v s + k_p`.
    pub gains: [f64; 2],
    /// Pressure feedback lambda \[m/(s Pa)\].
    pub lambda: f64,
    /// Piston area A_A \[m^2\].
    pub area_a: f64,
    /// Area ratio alpha = A_B / A_A \[-\].
    pub area_ratio: f64,
    /// The valve.
    pub valve: ValveModel,
    /// Supply and tank pressure of the model.
    pub supply: Supply,
    /// Where p_S comes from.
    pub supply_source: SupplySource,
}

impl FlscLaw {
    /// The regressor `w = [x_d'' - k_v e' - k_p e, x_p', 1]` and the error `e`.
    #[inline]
    pub fn regressor(&self, meas: &Measurement, r: &Reference) -> ([f64; 3], f64) {
        let [k_v, k_p] = self.gains;
        let e = meas.position - r.position;
        let de = meas.velocity - r.velocity;
        ([r.acceleration - k_v * de - k_p * e, meas.velocity, 1.0], e)
    }

    /// `(u, nu)` for estimates `a_hat`, regressor `w` and the measured
    /// pressures: the command saturated to [-1, 1] and the virtual input
    /// `nu = a^ . w`.
    #[inline]
    pub fn command(&self, a_hat: &[f64; 3], w: &[f64; 3], meas: &Measurement) -> (f64, f64) {
        let alpha = self.area_ratio;
        let supply = self.supply.seen(self.supply_source, meas);
        let (ps, pt) = (supply.supply_pressure, supply.tank_pressure);
        let p_f = meas.pressure_a - alpha * meas.pressure_b;
        let nu = a_hat[0] * w[0] + a_hat[1] * w[1] + a_hat[2] * w[2];
        let demand = nu - self.lambda * p_f;
        let span = ps - pt;
        let radicand = if sign_nonneg(demand) > 0.0 { (ps - alpha * pt) - p_f } else { (alpha * ps - pt) + p_f };
        let radicand = radicand.max(RADICAND_FLOOR_FRACTION * span);
        let opening =
            libm::sqrt(1.0 + alpha * alpha * alpha) * self.area_a * demand / (self.valve.k_v * libm::sqrt(radicand));
        (self.valve.command_for_opening(opening).clamp(-1.0, 1.0), nu)
    }
}

/// FLSC: [`FlscLaw`] with fixed estimates.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Flsc {
    /// The law.
    pub law: FlscLaw,
    /// The estimates `[a^1, a^2, a^3]` \[s, -, m/s\].
    pub a_hat: [f64; 3],
}

impl Flsc {
    /// One sample: the command and the channel `nu`.
    #[inline]
    pub fn step(&self, meas: &Measurement, r: &Reference) -> Output {
        let (w, _) = self.law.regressor(meas, r);
        let (u, nu) = self.law.command(&self.a_hat, &w, meas);
        Output::with_channels(u, &[nu])
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// The reference robot's HSS 1 as FLSC sees it: A = 1.2566e-3 m^2
    /// (40 mm bore), K_v = Q_N / sqrt(35 bar), p_S = 120 bar.
    pub(crate) fn law() -> FlscLaw {
        FlscLaw {
            gains: [40.0, 800.0],
            lambda: 1e-8,
            area_a: 1.2566e-3,
            area_ratio: 1.0,
            valve: ValveModel::new(4e-4 / libm::sqrt(35e5), 0.0, 1e5),
            supply: Supply { supply_pressure: 120e5, tank_pressure: 1e5 },
            supply_source: SupplySource::Measured,
        }
    }

    /// By hand at p_A = 60 bar, p_B = 55 bar (p_L = 5 bar), nu = 0.01 m/s:
    /// demand = 0.01 - 1e-8 * 5e5 = 0.005, r = 120 - 1 - 5 = 114 bar,
    /// u = sqrt(2) A 0.005 / (K_v sqrt(114e5)).
    #[test]
    fn one_command_by_hand() {
        let l = law();
        let m = Measurement::new(0.1, 0.0, 60e5, 55e5);
        let (u, nu) = l.command(&[0.0, 0.0, 0.01], &[0.0, 0.0, 1.0], &m);
        assert_eq!(nu, 0.01);
        let want = 2f64.sqrt() * 1.2566e-3 * 0.005 / (l.valve.k_v * 114e5f64.sqrt());
        assert!((u - want).abs() < 1e-15, "{u} vs {want}");
    }

    /// A load pressure beyond what the valve can overcome floors the radicand
    /// at 1e-3 (p_S - p_T): the command saturates, finite.
    #[test]
    fn the_radicand_guard_saturates_instead_of_dividing_by_zero() {
        let m = Measurement::new(0.1, 0.0, 125e5, 1e5);
        let (u, _) = law().command(&[0.0, 0.0, 1.0], &[0.0, 0.0, 1.0], &m);
        assert_eq!(u, 1.0);
    }
}
