//! A gas-charged accumulator on a supply line: a gas volume `V_g0` at its
//! precharge `p_0`, compressed polytropically by the oil that flows in.
//!
//! ```text
//! p V_g^n = p_0 V_g0^n
//! V_g(p)  = V_g0 (p_0 / p)^(1/n)   for p > p_0, else V_g0   empty below precharge
//! oil     = V_g0 - V_g(p)
//! C_g(p)  = -dV_g/dp = V_g(p) / (n p)                      its compliance
//! ```
//!
//! `n` is 1 for slow (isothermal) and 1.4 for fast (adiabatic) charging.
//! [`PumpSupply`](crate::plant::supply::PumpSupply) adds its compliance to
//! the line's.

use crate::error::{SimError, require_positive};

/// A gas-charged accumulator on the supply line.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Accumulator {
    /// Precharge pressure p_0 of the gas \[Pa, absolute\].
    pub precharge: f64,
    /// Gas volume V_g0 at the precharge, the accumulator empty of oil \[m^3\].
    pub gas_volume: f64,
    /// Polytropic exponent n: 1 isothermal (slow), 1.4 adiabatic (fast).
    pub polytropic_exponent: f64,
}

impl Accumulator {
    /// Gas volume at pressure `p` \[m^3\]: `V_g0 (p_0 / p)^(1/n)` above
    /// the precharge, `V_g0` at or below it (no oil in the accumulator).
    #[inline]
    pub fn gas_volume_at(&self, p: f64) -> f64 {
        if p > self.precharge {
            self.gas_volume * (self.precharge / p).powf(1.0 / self.polytropic_exponent)
        } else {
            self.gas_volume
        }
    }

    /// Oil held at pressure `p` \[m^3\]: `V_g0 - V_g(p)`.
    #[inline]
    pub fn oil_volume_at(&self, p: f64) -> f64 {
        self.gas_volume - self.gas_volume_at(p)
    }

    /// Compliance `-dV_g/dp = V_g / (n p)` \[m^3/Pa\] above the precharge, 0 below.
    #[inline]
    pub fn compliance(&self, p: f64) -> f64 {
        if p > self.precharge { self.gas_volume_at(p) / (self.polytropic_exponent * p) } else { 0.0 }
    }

    /// The gas pressure once `oil` \[m^3\] has flowed in from empty:
    /// `p_0 (V_g0 / (V_g0 - oil))^n`.
    pub fn pressure_with_oil(&self, oil: f64) -> f64 {
        self.precharge * (self.gas_volume / (self.gas_volume - oil)).powf(self.polytropic_exponent)
    }

    /// Checks the parameters: precharge and gas volume > 0, `n` in [1, 2].
    pub(crate) fn validate(&self) -> Result<(), SimError> {
        require_positive("precharge", self.precharge, "Pa")?;
        require_positive("gas_volume", self.gas_volume, "m^3")?;
        if !(self.polytropic_exponent.is_finite() && (1.0..=2.0).contains(&self.polytropic_exponent)) {
            return Err(SimError::invalid(
                "polytropic_exponent",
                self.polytropic_exponent,
                "in [1, 2] (1 isothermal, 1.4 adiabatic)",
            ));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::BAR;

    /// Precharge 50 bar in 1 L of gas, n = 1.4: 0.2 L of oil in compresses
    /// the gas to 0.8 L at 50 (1 / 0.8)^1.4 = 50 exp(1.4 ln 1.25) = 68.3351 bar;
    /// back from that pressure the gas volume is 0.8 L.
    #[test]
    fn the_accumulator_follows_its_polytropic_law() {
        let a = Accumulator { precharge: 50.0 * BAR, gas_volume: 1e-3, polytropic_exponent: 1.4 };
        let p = a.pressure_with_oil(0.2e-3);
        assert!((p / BAR - 68.335_1).abs() < 1e-4, "{} bar", p / BAR);
        assert!((a.gas_volume_at(p) - 0.8e-3).abs() < 1e-12 * 0.8e-3);
        assert!((a.oil_volume_at(p) - 0.2e-3).abs() < 1e-12 * 0.2e-3);
        // Below the precharge it holds no oil and adds no compliance.
        assert_eq!((a.oil_volume_at(40.0 * BAR), a.compliance(40.0 * BAR)), (0.0, 0.0));
        // Its compliance is -dV_g/dp, by central differences.
        let h = 1.0;
        let dv = (a.gas_volume_at(p - h) - a.gas_volume_at(p + h)) / (2.0 * h);
        assert!((a.compliance(p) - dv).abs() < 1e-9 * dv, "{} against {dv}", a.compliance(p));
    }
}
