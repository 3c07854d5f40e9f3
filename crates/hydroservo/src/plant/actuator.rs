//! One valve-controlled cylinder: the hydraulic half of an axis (paper
//! Eqs. 1-4). The mechanism it drives and the supply it draws from are the
//! plant's ([`super::assembly`]).
//!
//! ```text
//! F_p = A_A p_A - A_B p_B - B_t x_p' - F_c(x_p') + F_stop
//! state [p_A, p_B, u, u']   (the spool states move only with spool dynamics)
//! ```

use crate::error::SimError;
use crate::plant::cylinder::CylinderParams;
use crate::plant::friction::{EndStopParams, FrictionParams};
use crate::plant::supply::Supply;
use crate::plant::valve::Valve;

/// A servo valve feeding a cylinder: the hydraulic half of an axis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Actuator {
    /// Cylinder geometry, fluid and cavitation.
    pub cylinder: CylinderParams,
    /// Servo valve (build it with [`Valve::new`]).
    pub valve: Valve,
    /// Piston friction.
    pub friction: FrictionParams,
    /// End stops at 0 and S.
    pub end_stop: EndStopParams,
}

impl Actuator {
    /// Checks every part (errors name `cylinder.stroke`, `valve.lap`, ...),
    /// and a laminar region inside the pressure range of `supply`.
    pub fn validate(&self, supply: &Supply) -> Result<(), SimError> {
        self.cylinder.validate().map_err(|e| e.within("cylinder"))?;
        self.valve.params.validate().map_err(|e| e.within("valve"))?;
        self.friction.validate().map_err(|e| e.within("friction"))?;
        self.end_stop.validate().map_err(|e| e.within("end_stop"))?;
        let span = supply.span();
        if self.valve.params.transition_pressure >= span {
            return Err(SimError::invalid(
                "valve.transition_pressure",
                self.valve.params.transition_pressure,
                format!("< p_S - p_T = {span} Pa"),
            ));
        }
        Ok(())
    }

    /// Spool position seen by the flow law, and the spool state's rates, for
    /// spool state `(s, s')` and command `u_cmd`. Without spool dynamics the
    /// spool is the (clamped) command and its state does not move.
    #[inline]
    pub fn spool(&self, s: f64, s_dot: f64, u_cmd: f64) -> (f64, f64, f64) {
        match &self.valve.params.spool {
            None => (u_cmd.clamp(-1.0, 1.0), 0.0, 0.0),
            Some(sp) => {
                let (ds, dds) = sp.derivatives(s, s_dot, u_cmd);
                (s.clamp(-1.0, 1.0), ds, dds)
            }
        }
    }

    /// Rates `(p_A', p_B')` \[Pa/s\] of the chamber states at spool position
    /// `u`, fed from `supply`.
    #[inline]
    pub fn pressure_rates(&self, x_p: f64, v: f64, p_a: f64, p_b: f64, u: f64, supply: &Supply) -> (f64, f64) {
        let (seen_a, seen_b) = self.cylinder.seen_pressures(p_a, p_b);
        let (q_a, q_b) = self.valve.flows(u, seen_a, seen_b, supply);
        self.cylinder.pressure_rates(x_p, v, p_a, p_b, q_a, q_b)
    }

    /// Piston force `F_p = A_A p_A - A_B p_B - B_t v - F_c(v) + F_stop` \[N\].
    #[inline]
    pub fn piston_force(&self, x_p: f64, v: f64, p_a: f64, p_b: f64) -> f64 {
        self.cylinder.hydraulic_force(p_a, p_b) - self.friction.force(v)
            + self.end_stop.force(x_p, v, self.cylinder.stroke)
    }

    /// Chamber pressures that hold a piston at rest against `force` \[N\]
    /// ([`CylinderParams::balanced_pressures`]) between the pressures of
    /// `supply`. Fails when that needs a pressure outside \[p_T, p_S\]; `key`
    /// names the load in the error.
    pub fn balanced_pressures(&self, key: &str, force: f64, supply: &Supply) -> Result<(f64, f64), SimError> {
        let (ps, pt) = (supply.supply_pressure, supply.tank_pressure);
        let (p_a, p_b) = self.cylinder.balanced_pressures(force, ps, pt);
        if !(p_a >= pt && p_b >= pt && p_a <= ps && p_b <= ps) {
            let c = &self.cylinder;
            let (lo, hi) = (c.hydraulic_force(pt, ps), c.hydraulic_force(ps, pt));
            let allowed = if c.area_a == c.area_b {
                format!(
                    "within ±{hi} N, the force A_p (p_S - p_T) the supply can hold on the piston area A_p (area_a, area_b)"
                )
            } else {
                format!(
                    "in [{lo}, {hi}] N, the forces A_A p_A - A_B p_B the supply can hold on the piston areas (area_a, area_b)"
                )
            };
            return Err(SimError::invalid(key, format!("{force} N"), allowed));
        }
        Ok((p_a, p_b))
    }
}
