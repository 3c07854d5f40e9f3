//! The hydraulic supply: the pressure every valve's P port sees, and the
//! tank its T port returns to.
//!
//! A **constant** supply holds `p_S` and `p_T` fixed, the paper's ideal
//! power unit. A **pump** supply is a fixed-displacement pump into a supply
//! volume `V_S` (hoses, manifold), held by a pressure-relief valve, with an
//! optional gas-charged accumulator; all valves draw from it:
//!
//! ```text
//! C(p_S) p_S' = Q_pump - Q_relief - sum_i Q_P,i
//! C(p)        = V_S / beta + V_g(p) / (n p)                  the node's compliance
//! V_g(p)      = V_g0 (p_0 / p)^(1/n)  for p > p_0, else V_g0  p V^n = p_0 V_g0^n, empty below precharge
//! Q_relief    = G max(0, p_S - p_crack),  G = Q_full / (p_full - p_crack)   static characteristic
//! T_r Q_r'    = Q_relief(p_S) - Q_r                          optional first-order relief dynamics
//! ```
//!
//! The oil the node holds, `W(p) = V_S p / beta + V_g0 - V_g(p)`, changes by
//! exactly the net inflow: `dW/dt = C(p) p' = Q_pump - Q_relief - sum Q_P`
//! (the supply's mass balance). Return flows go to the tank, which stays at
//! `p_T`. The pump's state is `[p_S, Q_r]`; without relief dynamics `Q_r`
//! is not used and stays put.

use crate::error::{SimError, require_finite, require_non_negative, require_positive};
pub use crate::plant::accumulator::Accumulator;

/// The two pressures every valve sees at an instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Supply {
    /// Supply pressure p_S \[Pa, absolute\]. Reference robot: 120 bar.
    pub supply_pressure: f64,
    /// Tank (return) pressure p_T \[Pa, absolute\]. Reference robot: 1 bar.
    pub tank_pressure: f64,
}

impl Supply {
    /// Checks the pressures: `p_S > p_T >= 0`.
    pub fn validate(&self) -> Result<(), SimError> {
        require_non_negative("tank_pressure", self.tank_pressure, "Pa")?;
        require_positive("supply_pressure", self.supply_pressure, "Pa")?;
        if self.supply_pressure <= self.tank_pressure {
            return Err(SimError::invalid(
                "supply_pressure",
                self.supply_pressure,
                format!("> tank_pressure = {} Pa", self.tank_pressure),
            ));
        }
        Ok(())
    }

    /// Supply minus tank pressure `p_S - p_T` \[Pa\].
    #[inline]
    pub fn span(&self) -> f64 {
        self.supply_pressure - self.tank_pressure
    }
}

impl From<Supply> for hydroservo_control::Supply {
    fn from(s: Supply) -> Self {
        hydroservo_control::Supply { supply_pressure: s.supply_pressure, tank_pressure: s.tank_pressure }
    }
}

/// What the plant needs of a supply, whatever its kind: its states, its
/// pressures at a state, and their rates given the valves' draw.
pub trait SupplyModel: Clone + std::fmt::Debug {
    /// Number of states.
    const STATES: usize;
    /// Whether the valves' P-port flows are needed (only a supply with a
    /// state uses them: the constant supply skips computing them).
    const DRAWN: bool;

    /// The pressures at supply state `x`.
    fn pressures(&self, x: &[f64]) -> Supply;

    /// Writes the rates of the supply state into `dx`, the valves drawing
    /// `draw` \[m^3/s\] from the P port in all.
    fn rates(&self, x: &[f64], draw: f64, dx: &mut [f64]);

    /// The pressures a design assumes: the supply at rest.
    fn nominal(&self) -> Supply;

    /// Writes the state at rest into `x`: the valves drawing `draw`
    /// \[m^3/s\] (the leakage they make up), the pump's flow balanced by the
    /// relief.
    fn rest(&self, draw: f64, x: &mut [f64]) -> Result<(), SimError>;

    /// Writes the state at t = 0 into `x`: [`SupplyModel::rest`] unless the
    /// supply is told to start elsewhere.
    fn start(&self, draw: f64, x: &mut [f64]) -> Result<(), SimError> {
        self.rest(draw, x)
    }

    /// Name and unit of state `k`.
    fn state_name(&self, k: usize) -> String;

    /// Typical magnitude of state `k`, for absolute tolerances.
    fn state_scale(&self, k: usize) -> f64;

    /// Checks the parameters; errors name the field.
    fn validate(&self) -> Result<(), SimError>;
}

/// The ideal power unit: `p_S` and `p_T` fixed, no state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConstantSupply(pub Supply);

impl SupplyModel for ConstantSupply {
    const STATES: usize = 0;
    const DRAWN: bool = false;

    #[inline(always)]
    fn pressures(&self, _x: &[f64]) -> Supply {
        self.0
    }

    #[inline(always)]
    fn rates(&self, _x: &[f64], _draw: f64, _dx: &mut [f64]) {}

    fn nominal(&self) -> Supply {
        self.0
    }

    fn rest(&self, _draw: f64, _x: &mut [f64]) -> Result<(), SimError> {
        Ok(())
    }

    fn state_name(&self, k: usize) -> String {
        format!("supply state {k} (none)")
    }

    fn state_scale(&self, _k: usize) -> f64 {
        1.0
    }

    fn validate(&self) -> Result<(), SimError> {
        self.0.validate()
    }
}

/// A pressure-relief valve: shut below its cracking pressure, opening
/// linearly to its full flow.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReliefValve {
    /// Cracking pressure p_crack \[Pa, absolute\].
    pub cracking_pressure: f64,
    /// Pressure p_full at which it passes `full_flow` \[Pa, absolute\].
    pub full_flow_pressure: f64,
    /// Flow Q_full at `full_flow_pressure` \[m^3/s\].
    pub full_flow: f64,
    /// Time constant T_r of its opening \[s\]; 0 for a valve that follows at once.
    pub time_constant: f64,
}

impl ReliefValve {
    /// Its pressure-flow gradient `G = Q_full / (p_full - p_crack)` \[m^3/(s Pa)\].
    #[inline]
    pub fn gradient(&self) -> f64 {
        self.full_flow / (self.full_flow_pressure - self.cracking_pressure)
    }

    /// Static flow at pressure `p`: `G max(0, p - p_crack)` \[m^3/s\].
    #[inline]
    pub fn static_flow(&self, p: f64) -> f64 {
        self.gradient() * (p - self.cracking_pressure).max(0.0)
    }

    /// The pressure at which it passes `flow` \[m^3/s\] statically \[Pa\].
    pub fn pressure_for(&self, flow: f64) -> f64 {
        self.cracking_pressure + flow.max(0.0) / self.gradient()
    }

    fn validate(&self) -> Result<(), SimError> {
        require_positive("cracking_pressure", self.cracking_pressure, "Pa")?;
        require_positive("full_flow", self.full_flow, "m^3/s")?;
        if !(self.full_flow_pressure.is_finite() && self.full_flow_pressure > self.cracking_pressure) {
            return Err(SimError::invalid(
                "full_flow_pressure",
                self.full_flow_pressure,
                format!("> cracking_pressure = {} Pa", self.cracking_pressure),
            ));
        }
        require_non_negative("time_constant", self.time_constant, "s")?;
        Ok(())
    }
}

/// The parameters of a fixed-displacement pump into a supply volume, held
/// by a relief valve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PumpParams {
    /// The pump's flow Q_pump \[m^3/s\] (displacement times speed).
    pub pump_flow: f64,
    /// Oil volume V_S of the supply line and manifold \[m^3\].
    pub volume: f64,
    /// Bulk modulus beta of that oil \[Pa\].
    pub bulk_modulus: f64,
    /// Tank pressure p_T \[Pa, absolute\].
    pub tank_pressure: f64,
    /// The relief valve.
    pub relief: ReliefValve,
    /// An accumulator on the line, if any.
    pub accumulator: Option<Accumulator>,
    /// p_S at t = 0 \[Pa\]; `None` for the rest state, where the relief
    /// passes what the valves do not draw. The design's nominal p_S is the
    /// rest state's either way.
    pub initial_pressure: Option<f64>,
}

/// A pump supply with the constants of its rates computed once: the line's
/// compliance `V_S / beta`, its inverse and the relief's gradient `G`. The
/// right-hand side of a line without an accumulator then multiplies by
/// `beta / V_S` where it divided three times; `p_S'` is on the dependent
/// chain from one stage to the next, and a division costs several times a
/// multiplication. The parameters are read-only, so that the constants
/// stay in step with them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PumpSupply {
    params: PumpParams,
    line_compliance: f64,
    line_stiffness: f64,
    relief_gradient: f64,
}

impl PumpSupply {
    /// Precomputes the constants of `params` (checked with the plant,
    /// [`SupplyModel::validate`]).
    pub fn new(params: PumpParams) -> Self {
        PumpSupply {
            params,
            line_compliance: params.volume / params.bulk_modulus,
            line_stiffness: params.bulk_modulus / params.volume,
            relief_gradient: params.relief.gradient(),
        }
    }

    /// The pump's parameters.
    #[inline]
    pub fn params(&self) -> &PumpParams {
        &self.params
    }

    /// The node's compliance `C(p) = V_S / beta + V_g(p) / (n p)` \[m^3/Pa\].
    #[inline]
    pub fn compliance(&self, p: f64) -> f64 {
        let line = self.line_compliance;
        match &self.params.accumulator {
            Some(a) => line + a.compliance(p),
            None => line,
        }
    }

    /// The oil the node holds at pressure `p`, `W(p) = V_S p / beta + V_g0 -
    /// V_g(p)` \[m^3\], up to a constant: its rate is the net inflow.
    pub fn stored_oil(&self, p: f64) -> f64 {
        self.params.volume * p / self.params.bulk_modulus + self.params.accumulator.map_or(0.0, |a| a.oil_volume_at(p))
    }

    /// The relief's flow at supply state `x` \[m^3/s\]: its state with
    /// dynamics, its static characteristic without.
    #[inline]
    pub fn relief_flow(&self, x: &[f64]) -> f64 {
        if self.params.relief.time_constant > 0.0 { x[1] } else { self.relief_static_flow(x[0]) }
    }

    /// [`ReliefValve::static_flow`] with the gradient computed once.
    #[inline]
    fn relief_static_flow(&self, p: f64) -> f64 {
        self.relief_gradient * (p - self.params.relief.cracking_pressure).max(0.0)
    }
}

impl SupplyModel for PumpSupply {
    const STATES: usize = 2;
    const DRAWN: bool = true;

    #[inline]
    fn pressures(&self, x: &[f64]) -> Supply {
        Supply { supply_pressure: x[0], tank_pressure: self.params.tank_pressure }
    }

    #[inline]
    fn rates(&self, x: &[f64], draw: f64, dx: &mut [f64]) {
        let p = x[0];
        let relief = self.relief_flow(x);
        let net = self.params.pump_flow - relief - draw;
        dx[0] = match &self.params.accumulator {
            None => net * self.line_stiffness,
            Some(_) => net / self.compliance(p),
        };
        dx[1] = if self.params.relief.time_constant > 0.0 {
            (self.relief_static_flow(p) - x[1]) / self.params.relief.time_constant
        } else {
            0.0
        };
    }

    fn nominal(&self) -> Supply {
        Supply {
            supply_pressure: self.params.relief.pressure_for(self.params.pump_flow),
            tank_pressure: self.params.tank_pressure,
        }
    }

    fn rest(&self, draw: f64, x: &mut [f64]) -> Result<(), SimError> {
        let spare = self.params.pump_flow - draw;
        if spare < 0.0 {
            return Err(SimError::invalid(
                "pump_flow",
                self.params.pump_flow,
                format!(">= {draw} m^3/s, the leakage the valves make up at rest"),
            ));
        }
        x[0] = self.params.relief.pressure_for(spare);
        x[1] = spare;
        Ok(())
    }

    fn start(&self, draw: f64, x: &mut [f64]) -> Result<(), SimError> {
        self.rest(draw, x)?;
        if let Some(p) = self.params.initial_pressure {
            x[0] = p;
            x[1] = self.params.relief.static_flow(p);
        }
        Ok(())
    }

    fn state_name(&self, k: usize) -> String {
        if k == 0 { "pS [Pa]".into() } else { "relief_flow [m^3/s]".into() }
    }

    fn state_scale(&self, k: usize) -> f64 {
        if k == 0 {
            self.params.relief.cracking_pressure
        } else {
            self.params.pump_flow.max(self.params.relief.full_flow)
        }
    }

    fn validate(&self) -> Result<(), SimError> {
        require_non_negative("pump_flow", self.params.pump_flow, "m^3/s")?;
        require_positive("volume", self.params.volume, "m^3")?;
        require_positive("bulk_modulus", self.params.bulk_modulus, "Pa")?;
        require_non_negative("tank_pressure", self.params.tank_pressure, "Pa")?;
        self.params.relief.validate().map_err(|e| e.within("relief"))?;
        if self.params.relief.cracking_pressure <= self.params.tank_pressure {
            return Err(SimError::invalid(
                "relief.cracking_pressure",
                self.params.relief.cracking_pressure,
                format!("> tank_pressure = {} Pa", self.params.tank_pressure),
            ));
        }
        if let Some(a) = &self.params.accumulator {
            a.validate().map_err(|e| e.within("accumulator"))?;
        }
        if let Some(p) = self.params.initial_pressure {
            require_finite("initial_pressure", p, "Pa")?;
            if p <= self.params.tank_pressure {
                return Err(SimError::invalid(
                    "initial_pressure",
                    p,
                    format!("> tank_pressure = {} Pa", self.params.tank_pressure),
                ));
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::{BAR, LITRE_PER_MINUTE};

    fn relief() -> ReliefValve {
        ReliefValve {
            cracking_pressure: 100.0 * BAR,
            full_flow_pressure: 110.0 * BAR,
            full_flow: 20.0 * LITRE_PER_MINUTE,
            time_constant: 0.0,
        }
    }

    /// Shut to the cracking pressure, then 20 L/min over 10 bar: 2 L/min per
    /// bar, so 2 L/min at 101 bar, 10 at 105, 20 at 110, 30 at 115.
    #[test]
    fn the_relief_valve_opens_linearly_from_its_cracking_pressure() {
        let r = relief();
        for (p_bar, q_lpm) in [(50.0, 0.0), (100.0, 0.0), (101.0, 2.0), (105.0, 10.0), (110.0, 20.0), (115.0, 30.0)] {
            let q = r.static_flow(p_bar * BAR) / LITRE_PER_MINUTE;
            assert!((q - q_lpm).abs() < 1e-9, "{p_bar} bar: {q} L/min, by hand {q_lpm}");
        }
        assert!((r.pressure_for(10.0 * LITRE_PER_MINUTE) - 105.0 * BAR).abs() < 1e-6);
    }

    /// 12 L/min into 1 L of line at 1.5e9 Pa, held by [`relief`].
    fn pump() -> PumpParams {
        PumpParams {
            pump_flow: 12.0 * LITRE_PER_MINUTE,
            volume: 1e-3,
            bulk_modulus: 1.5e9,
            tank_pressure: BAR,
            relief: relief(),
            accumulator: None,
            initial_pressure: None,
        }
    }

    /// At rest the relief passes the pump's flow less the valves' draw, at
    /// the pressure its characteristic gives; the rates there vanish.
    #[test]
    fn the_pump_rests_where_the_relief_passes_the_spare_flow() {
        let s = PumpSupply::new(pump());
        let mut x = [0.0; 2];
        s.rest(2.0 * LITRE_PER_MINUTE, &mut x).unwrap();
        assert!((x[0] - 105.0 * BAR).abs() < 1e-6, "{} bar", x[0] / BAR);
        let mut dx = [1.0; 2];
        s.rates(&x, 2.0 * LITRE_PER_MINUTE, &mut dx);
        assert!(dx[0].abs() < 1e-6 && dx[1] == 0.0, "{dx:?}");
        assert!(s.rest(13.0 * LITRE_PER_MINUTE, &mut x).is_err());
    }

    /// Off rest, by hand: at 107 bar the relief passes 2 L/min per bar over
    /// 100 bar, 14 L/min; with 12 L/min pumped and 2 drawn the line loses
    /// 4 L/min = 6.667e-5 m^3/s, which on its stiffness beta / V_S =
    /// 1.5e9 / 1e-3 Pa/m^3 is -1e8 Pa/s. An accumulator adds its
    /// compliance `V_g(p) / (n p)` to the line's `V_S / beta`.
    #[test]
    fn the_supply_pressure_falls_by_the_net_outflow_over_the_compliance() {
        let params = pump();
        let mut dx = [0.0; 2];
        PumpSupply::new(params).rates(&[107.0 * BAR, 0.0], 2.0 * LITRE_PER_MINUTE, &mut dx);
        assert!((dx[0] + 1e8).abs() < 1e-6 * 1e8, "{} Pa/s, by hand -1e8", dx[0]);
        let a = Accumulator { precharge: 50.0 * BAR, gas_volume: 1e-3, polytropic_exponent: 1.4 };
        let with = PumpSupply::new(PumpParams { accumulator: Some(a), ..params });
        with.rates(&[107.0 * BAR, 0.0], 2.0 * LITRE_PER_MINUTE, &mut dx);
        let c = 1e-3 / 1.5e9 + a.gas_volume_at(107.0 * BAR) / (1.4 * 107.0 * BAR);
        let by_hand = -4.0 * LITRE_PER_MINUTE / c;
        assert!((dx[0] - by_hand).abs() < 1e-12 * by_hand.abs(), "{} Pa/s, by hand {by_hand}", dx[0]);
    }
}
