//! FLPC: input-output linearisation of the pressure dynamics with the
//! piston force as output (paper Eq. 22, corrected by model.md errata 2-4),
//! in its target form. The derivation is the simulator's
//! (`hydroservo::control::flpc`).
//!
//! ```text
//! L_f h = -beta A_A (1/V_A + alpha/V_B)(A_A x_p' + C_L p_L) - beta A_A alpha (A_B - A_A) x_p' / V_B
//! L_g h =  beta A_A K_v (s_A / V_A + alpha s_B / V_B)     (edge roots of the branch sign(nu - L_f h))
//! nu    = M^_eq (x_d''' - k_a e'' - k_v e' - k_p e) + B^_t x_p'' + K^
//! u     = (nu - L_f h) / max(L_g h, floor)
//! ```
//!
//! **Guards.** The chamber volumes use the measured position clamped to
//! the stroke; `L_g h` is floored (`lgh_floor`, designed as a small
//! fraction of its value at the valve's null) so that a measured pressure
//! beyond supply or tank saturates the command instead of flipping it.

use crate::cylinder::CylinderModel;
use crate::signals::{Measurement, Output, Reference, Supply, SupplySource};
use crate::valve::ValveModel;

/// FLPC with its gains and its model of the axis.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Flpc {
    /// `[k_a, k_v, k_p]` \[1/s, 1/s^2, 1/s^3\] of `s^3 + k_a s^2 + k_v s + k_p`.
    pub gains: [f64; 3],
    /// Disturbance force-rate estimate K^ \[N/s\].
    pub k_hat: f64,
    /// Floor of `L_g h` \[N/s per unit u\].
    pub lgh_floor: f64,
    /// Equivalent moving mass M^_eq \[kg\].
    pub mass: f64,
    /// Viscous friction B^_t \[N s/m\].
    pub viscous: f64,
    /// The chambers.
    pub cylinder: CylinderModel,
    /// The valve.
    pub valve: ValveModel,
    /// Supply and tank pressure of the model.
    pub supply: Supply,
    /// Where p_S comes from.
    pub supply_source: SupplySource,
}

/// `L_f h` at a state and the chamber volumes there, which `L_g h` shares.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Drift {
    /// `L_f h` \[N/s\].
    pub lf_h: f64,
    /// V_A \[m^3\].
    pub v_a: f64,
    /// V_B \[m^3\].
    pub v_b: f64,
}

impl Flpc {
    /// `L_f h` and the chamber volumes at a state.
    #[inline]
    pub fn drift(&self, x_p: f64, v: f64, p_a: f64, p_b: f64) -> Drift {
        let c = &self.cylinder;
        let (v_a, v_b) = c.volumes(x_p.clamp(0.0, c.stroke));
        let ba = c.bulk_modulus * c.area_a;
        let alpha = c.area_ratio();
        let p_l = p_a - p_b;
        let lf_h = -ba * (1.0 / v_a + alpha / v_b) * (c.area_a * v + c.leakage * p_l)
            - ba * alpha * (c.area_b - c.area_a) * v / v_b;
        Drift { lf_h, v_a, v_b }
    }

    /// `L_g h` (unguarded) on the valve's branch `extending`, at the volumes of `d`.
    #[inline]
    pub fn input_gain(&self, d: &Drift, p_a: f64, p_b: f64, extending: bool, supply: &Supply) -> f64 {
        let c = &self.cylinder;
        let (h, i) = self.valve.edge_roots(extending, p_a, p_b, supply);
        c.bulk_modulus * c.area_a * self.valve.k_v * (h / d.v_a + c.area_ratio() * i / d.v_b)
    }

    /// `nu = M^ (x_d''' - k_a e'' - k_v e' - k_p e) + B^ x_p'' + K^` \[N/s\].
    #[inline]
    pub fn virtual_input(&self, meas: &Measurement, r: &Reference) -> f64 {
        let [k_a, k_v, k_p] = self.gains;
        let acceleration = meas.acceleration_or_zero();
        let e = meas.position - r.position;
        let de = meas.velocity - r.velocity;
        let dde = acceleration - r.acceleration;
        self.mass * (r.jerk - k_a * dde - k_v * de - k_p * e) + self.viscous * acceleration + self.k_hat
    }

    /// `(u, nu)`: the command saturated to [-1, 1] and the virtual input.
    #[inline]
    pub fn command(&self, meas: &Measurement, r: &Reference) -> (f64, f64) {
        let nu = self.virtual_input(meas, r);
        let supply = self.supply.seen(self.supply_source, meas);
        let (x, v, p_a, p_b) = (meas.position, meas.velocity, meas.pressure_a, meas.pressure_b);
        // The drift first: its sign with nu chooses the valve's branch.
        let drift = self.drift(x, v, p_a, p_b);
        let demand = nu - drift.lf_h;
        let lg_h = self.input_gain(&drift, p_a, p_b, demand >= 0.0, &supply).max(self.lgh_floor);
        (self.valve.command_for_opening(demand / lg_h).clamp(-1.0, 1.0), nu)
    }

    /// One sample: the command and the channel `nu`.
    #[inline]
    pub fn step(&self, meas: &Measurement, r: &Reference) -> Output {
        let (u, nu) = self.command(meas, r);
        Output::with_channels(u, &[nu])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn flpc() -> Flpc {
        Flpc {
            gains: [350.0, 41600.0, 1.74e6],
            k_hat: 0.0,
            lgh_floor: 1.0,
            mass: 200.0,
            viscous: 2000.0,
            cylinder: CylinderModel {
                area_a: 1e-3,
                area_b: 1e-3,
                stroke: 0.2,
                dead_volume_a: 1e-4,
                dead_volume_b: 1e-4,
                bulk_modulus: 1e9,
                leakage: 0.0,
            },
            valve: ValveModel::new(1e-7, 0.0, 1e5),
            supply: Supply { supply_pressure: 120e5, tank_pressure: 1e5 },
            supply_source: SupplySource::Model,
        }
    }

    /// Equal areas at mid stroke, v = 0.1 m/s, no leakage: V = 2e-4 m^3
    /// each, L_f h = -beta A (2 / V) A v = -1e9 1e-3 1e4 1e-4 = -1e6 N/s.
    #[test]
    fn the_drift_by_hand() {
        let d = flpc().drift(0.1, 0.1, 60e5, 60e5);
        assert!((d.v_a - 2e-4).abs() < 1e-18 && (d.v_b - 2e-4).abs() < 1e-18);
        assert!((d.lf_h + 1e6).abs() < 1e-6, "{}", d.lf_h);
    }

    /// The law makes the modelled force rate L_f h + L_g h u equal nu
    /// (inside saturation).
    #[test]
    fn the_command_cancels_the_drift() {
        let f = flpc();
        let mut m = Measurement::new(0.1, 0.01, 70e5, 50e5);
        m.acceleration = 0.0;
        let r = Reference { position: 0.1, velocity: 0.01, acceleration: 0.0, jerk: 50.0 };
        let (u, nu) = f.command(&m, &r);
        let d = f.drift(0.1, 0.01, 70e5, 50e5);
        let lg = f.input_gain(&d, 70e5, 50e5, u >= 0.0, &f.supply);
        assert!(u.abs() < 1.0);
        assert!((d.lf_h + lg * u - nu).abs() < 1e-9 * nu.abs().max(1.0), "{} vs {nu}", d.lf_h + lg * u);
    }
}
