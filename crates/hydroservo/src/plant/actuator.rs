//! One valve-controlled cylinder, and the single actuator on a mass
//! (paper Eqs. 1-5).
//!
//! ```text
//! M_eq x_p'' = F_p - F_L,    F_p = A_p p_L - B_t x_p' - F_c(x_p') + F_stop
//! x = [x_p, x_p', p_A, p_B]  (+ spool [u, u'] when the valve has dynamics)
//! ```

use crate::error::SimError;
use crate::math::StateVec;
use crate::plant::cylinder::CylinderParams;
use crate::plant::friction::{EndStopParams, FrictionParams};
use crate::plant::valve::{Supply, Valve};
use crate::plant::{AxisLoad, AxisStates, Plant};
use crate::signals::CylinderSignals;

/// A servo valve feeding a cylinder: the hydraulic half of an axis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Actuator {
    /// Cylinder geometry and fluid.
    pub cylinder: CylinderParams,
    /// Servo valve (build it with [`Valve::new`]).
    pub valve: Valve,
    /// Supply and tank pressures.
    pub supply: Supply,
    /// Piston friction.
    pub friction: FrictionParams,
    /// End stops at 0 and S.
    pub end_stop: EndStopParams,
}

impl Actuator {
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

    /// Pressure rates `(p_A', p_B')` [Pa/s] at spool position `u`.
    #[inline]
    pub fn pressure_rates(&self, x_p: f64, v: f64, p_a: f64, p_b: f64, u: f64) -> (f64, f64) {
        let (q_a, q_b) = self.valve.flows(u, p_a, p_b, &self.supply);
        self.cylinder.pressure_rates(x_p, v, p_a, p_b, q_a, q_b)
    }

    /// Piston force `F_p = A_A p_A - A_B p_B - B_t v - F_c(v) + F_stop` [N].
    #[inline]
    pub fn piston_force(&self, x_p: f64, v: f64, p_a: f64, p_b: f64) -> f64 {
        self.cylinder.hydraulic_force(p_a, p_b) - self.friction.force(v)
            + self.end_stop.force(x_p, v, self.cylinder.stroke)
    }

    /// Chamber pressures that hold a piston at rest against `force` [N]
    /// ([`CylinderParams::balanced_pressures`]). Fails when that needs a
    /// pressure outside [p_T, p_S]; `key` names the load in the error.
    pub fn balanced_pressures(&self, key: &str, force: f64) -> Result<(f64, f64), SimError> {
        let (ps, pt) = (self.supply.supply_pressure, self.supply.tank_pressure);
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

/// A single actuator moving a mass against a constant load and a spring:
/// `M_eq x_p'' = F_p - F_L - k_s x_p - F_s0`. State `[x_p, x_p', p_A, p_B, u, u']`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ActuatorOnMass {
    /// The valve-controlled cylinder.
    pub actuator: Actuator,
    /// Moving mass M_eq [kg].
    pub mass: f64,
    /// Constant external load F_L [N], opposing extension when positive.
    pub load_force: f64,
    /// Spring stiffness k_s [N/m], the spring relaxed at x_p = 0.
    pub spring_stiffness: f64,
    /// Spring preload F_s0 [N] at x_p = 0, opposing extension when positive.
    pub spring_preload: f64,
}

/// State names of [`ActuatorOnMass`].
pub const ACTUATOR_STATE_NAMES: [&str; 6] =
    ["x1 [m]", "v1 [m/s]", "pA1 [Pa]", "pB1 [Pa]", "spool1 [-]", "spool_rate1 [1/s]"];

impl ActuatorOnMass {
    /// `actuator` on `mass` [kg] against `load_force` [N], no spring.
    pub fn new(actuator: Actuator, mass: f64, load_force: f64) -> Self {
        ActuatorOnMass { actuator, mass, load_force, spring_stiffness: 0.0, spring_preload: 0.0 }
    }

    /// External force opposing extension at `x_p` [N]: `F_L + k_s x_p + F_s0`.
    #[inline]
    pub fn external_force(&self, x_p: f64) -> f64 {
        self.load_force + (self.spring_stiffness * x_p + self.spring_preload)
    }

    fn evaluate(&self, x: &StateVec<6>, u_cmd: f64) -> (StateVec<6>, CylinderSignals) {
        let a = &self.actuator;
        let (x_p, v, p_a, p_b) = (x[0], x[1], x[2], x[3]);
        let (u, ds, dds) = a.spool(x[4], x[5], u_cmd);
        let acc = (a.piston_force(x_p, v, p_a, p_b) - self.external_force(x_p)) / self.mass;
        let (dpa, dpb) = a.pressure_rates(x_p, v, p_a, p_b, u);
        let sig = CylinderSignals {
            position: x_p,
            velocity: v,
            acceleration: acc,
            pressure_a: p_a,
            pressure_b: p_b,
            spool: u,
        };
        (StateVec::<6>::from([v, acc, dpa, dpb, ds, dds]), sig)
    }
}

impl Plant<6, 1> for ActuatorOnMass {
    #[inline]
    fn derivatives(&self, _t: f64, x: &StateVec<6>, u_cmd: &[f64; 1]) -> StateVec<6> {
        self.evaluate(x, u_cmd[0]).0
    }

    fn signals(&self, _t: f64, x: &StateVec<6>, u_cmd: &[f64; 1]) -> [CylinderSignals; 1] {
        [self.evaluate(x, u_cmd[0]).1]
    }

    fn state_names(&self) -> &'static [&'static str; 6] {
        &ACTUATOR_STATE_NAMES
    }

    fn state_scales(&self) -> [f64; 6] {
        let c = &self.actuator.cylinder;
        let p = self.actuator.supply.supply_pressure;
        [c.stroke, c.stroke, p, p, 1.0, 1.0]
    }

    fn rest_state(&self, _t: f64, positions: &[f64; 1]) -> Result<StateVec<6>, SimError> {
        let force = self.external_force(positions[0]);
        let key = if self.spring_stiffness == 0.0 && self.spring_preload == 0.0 {
            "plant.load_force".to_string()
        } else {
            format!("plant.load_force + spring (spring_stiffness, spring_preload) at x = {} m", positions[0])
        };
        let (p_a, p_b) = self.actuator.balanced_pressures(&key, force)?;
        Ok(StateVec::<6>::from([positions[0], 0.0, p_a, p_b, 0.0, 0.0]))
    }

    fn actuator(&self, _axis: usize) -> &Actuator {
        &self.actuator
    }

    fn axis_states(&self, _axis: usize) -> AxisStates {
        AxisStates { position: 0, rate: 1, pressure_a: 2, pressure_b: 3, spool: 4 }
    }

    fn axis_loads(&self, _t: f64, positions: &[f64; 1]) -> [AxisLoad; 1] {
        [AxisLoad { mass: self.mass, force: self.external_force(positions[0]) }]
    }
}
