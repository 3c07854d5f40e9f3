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
    /// Checks every part (errors name `cylinder.stroke`, `valve.lap`, ...),
    /// and a laminar region inside the supply's pressure range.
    pub fn validate(&self) -> Result<(), SimError> {
        self.cylinder.validate().map_err(|e| e.within("cylinder"))?;
        self.valve.params.validate().map_err(|e| e.within("valve"))?;
        self.supply.validate().map_err(|e| e.within("supply"))?;
        self.friction.validate().map_err(|e| e.within("friction"))?;
        self.end_stop.validate().map_err(|e| e.within("end_stop"))?;
        let span = self.supply.supply_pressure - self.supply.tank_pressure;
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

    /// Pressure rates `(p_A', p_B')` \[Pa/s\] at spool position `u`.
    #[inline]
    pub fn pressure_rates(&self, x_p: f64, v: f64, p_a: f64, p_b: f64, u: f64) -> (f64, f64) {
        let (q_a, q_b) = self.valve.flows(u, p_a, p_b, &self.supply);
        self.cylinder.pressure_rates(x_p, v, p_a, p_b, q_a, q_b)
    }

    /// Piston force `F_p = A_A p_A - A_B p_B - B_t v - F_c(v) + F_stop` \[N\].
    #[inline]
    pub fn piston_force(&self, x_p: f64, v: f64, p_a: f64, p_b: f64) -> f64 {
        self.cylinder.hydraulic_force(p_a, p_b) - self.friction.force(v)
            + self.end_stop.force(x_p, v, self.cylinder.stroke)
    }

    /// Chamber pressures that hold a piston at rest against `force` \[N\]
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
    /// Moving mass M_eq \[kg\].
    pub mass: f64,
    /// Constant external load F_L \[N\], opposing extension when positive.
    pub load_force: f64,
    /// Spring stiffness k_s \[N/m\], the spring relaxed at x_p = 0.
    pub spring_stiffness: f64,
    /// Spring preload F_s0 \[N\] at x_p = 0, opposing extension when positive.
    pub spring_preload: f64,
}

/// State names of [`ActuatorOnMass`].
pub const ACTUATOR_STATE_NAMES: [&str; 6] =
    ["x1 [m]", "v1 [m/s]", "pA1 [Pa]", "pB1 [Pa]", "spool1 [-]", "spool_rate1 [1/s]"];

impl ActuatorOnMass {
    /// `actuator` on `mass` \[kg\] against `load_force` \[N\], no spring.
    pub fn new(actuator: Actuator, mass: f64, load_force: f64) -> Self {
        ActuatorOnMass { actuator, mass, load_force, spring_stiffness: 0.0, spring_preload: 0.0 }
    }

    /// External force opposing extension at `x_p` \[N\]: `F_L + k_s x_p + F_s0`.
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
    fn validate(&self) -> Result<(), SimError> {
        self.actuator.validate().map_err(|e| e.within("actuator"))?;
        crate::error::require_positive("mass", self.mass, "kg")?;
        crate::error::require_finite("load_force", self.load_force, "N")?;
        crate::error::require_non_negative("spring_stiffness", self.spring_stiffness, "N/m")?;
        crate::error::require_finite("spring_preload", self.spring_preload, "N")?;
        Ok(())
    }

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
            "load_force".to_string()
        } else {
            format!("load_force + spring (spring_stiffness, spring_preload) at x = {} m", positions[0])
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plant::valve::ValveParams;
    use crate::reference;
    use crate::sim::integrator::rk4_step;

    /// HSS 1 on 680 kg with the laboratory's spool (100 Hz, damping 0.7).
    fn with_spool() -> ActuatorOnMass {
        let mut a = reference::actuator(0);
        a.valve = Valve::new(ValveParams { spool: Some(reference::lab_spool()), ..a.valve.params });
        ActuatorOnMass::new(a, 680.0, 0.0)
    }

    #[test]
    fn piston_force_by_hand() {
        // HSS 1 (A_p = 2e-3 m^2, B_t = 2000 N s/m) with F_c0 = 200 N over v_s = 1 mm/s,
        // 0.1 mm into the low stop at v = 10 mm/s, p_A = 60 bar, p_B = 40 bar:
        // F_p = 2e-3 * 20e5 - 2000 * 0.01 - 200 tanh(10) + (1e8 * 1e-4 - 2e5 * 0.01)
        //     = 4000 - 20 - 199.9999992 + 8000 = 11780.0000008 N.
        let mut a = reference::actuator(0);
        a.friction.coulomb = 200.0;
        let f = a.piston_force(-1e-4, 0.01, 60e5, 40e5);
        assert!((f - 11_780.000_000_8).abs() < 1e-6, "F_p = {f} N");
    }

    #[test]
    fn the_supply_holds_a_load_up_to_its_pressure_limits() {
        // Equal areas: A_p (p_S - p_T) = 2e-3 m^2 * 119 bar = 23800 N either way.
        let a = reference::actuator(0);
        for f in [23_700.0, -23_700.0] {
            let (pa, pb) = a.balanced_pressures("load", f).unwrap();
            assert!((1e5..=120e5).contains(&pa) && (1e5..=120e5).contains(&pb), "{f} N: {pa} {pb}");
        }
        for f in [23_900.0, -23_900.0] {
            let e = a.balanced_pressures("load", f).unwrap_err().to_string();
            assert!(e.contains("load") && e.contains("within ±23800 N"), "{e}");
        }
        // Single rod (bore 63 mm, rod 36 mm, alpha^2 = 0.453561): p_A reaches p_T at
        // F = A_A p_T - A_B (p_T + alpha^2 (p_S - p_T)) = 311.72 - 2.09937e-3 * 54.974e5 = -11229.3 N,
        // while p_B = 54.97 bar is still inside the supply: only p_A >= p_T refuses.
        let mut s = a;
        let (d, r) = (0.063f64, 0.036f64);
        s.cylinder.area_a = std::f64::consts::PI * d * d / 4.0;
        s.cylinder.area_b = std::f64::consts::PI * (d * d - r * r) / 4.0;
        let (pa, _) = s.balanced_pressures("load", -11_200.0).unwrap();
        assert!(pa > 1e5 && pa < 1.1e5, "p_A = {pa} Pa");
        let e = s.balanced_pressures("load", -11_300.0).unwrap_err().to_string();
        assert!(e.contains("the forces A_A p_A - A_B p_B"), "{e}");
    }

    #[test]
    fn an_unholdable_rest_names_the_load_and_the_spring() {
        let mut p = ActuatorOnMass::new(reference::actuator(0), 680.0, 30_000.0);
        let e = p.rest_state(0.0, &[0.1]).unwrap_err().to_string();
        assert!(e.starts_with("load_force = ") && !e.contains("spring"), "{e}");
        // 1000 N of load and 1e5 N/m at 0.25 m: 26000 N, beyond the 23800 N the supply holds.
        (p.load_force, p.spring_stiffness) = (1000.0, 1e5);
        let e = p.rest_state(0.0, &[0.25]).unwrap_err().to_string();
        assert!(e.contains("load_force + spring (spring_stiffness, spring_preload) at x = 0.25 m"), "{e}");
        (p.spring_stiffness, p.spring_preload) = (0.0, 25_000.0);
        let e = p.rest_state(0.0, &[0.25]).unwrap_err().to_string();
        assert!(e.contains("spring"), "{e}");
    }

    #[test]
    fn a_non_finite_state_is_named_with_its_unit() {
        // State [x_p, x_p', p_A, p_B, u, u']: an infinite fourth entry is chamber B's pressure.
        use crate::control::{Controller, open_loop::OpenLoop};
        use crate::sensing::SensorModel;
        use crate::sim::closed_loop::{Axis, SimConfig, simulate};
        use crate::sim::integrator::Integrator;
        use crate::time_signal::Signal;
        let p = ActuatorOnMass::new(reference::actuator(0), 680.0, 0.0);
        let mut x0 = p.rest_state(0.0, &[0.1]).unwrap();
        x0[3] = f64::INFINITY;
        let axes = [Axis {
            controller: Controller::OpenLoop(OpenLoop { signal: Signal::Constant { value: 0.0 } }),
            reference: None,
        }];
        let config =
            SimConfig { sample_rate: 1000.0, duration: 0.01, integrator: Integrator::Rk4 { substeps: 1 }, seed: 0 };
        let e = simulate(&p, x0, &axes, &SensorModel::Ideal, &config).unwrap_err().to_string();
        assert!(e.contains("pB1 [Pa] = inf"), "{e}");
    }

    #[test]
    fn spool_follows_the_second_order_step_response() {
        // From rest under a 0.4 command:
        // u(t) = 0.4 [1 - e^(-zeta w t) (cos w_d t + zeta / sqrt(1 - zeta^2) sin w_d t)],
        // w = 2 pi 100 = 628.32 rad/s, w_d = w sqrt(1 - 0.49) = 448.71 rad/s:
        // u(2 ms) = 0.169321, u(5 ms) = 0.393635.
        let p = with_spool();
        let mut x = p.rest_state(0.0, &[0.125]).unwrap();
        let (h, mut t) = (1e-5, 0.0);
        for (steps, want) in [(200, 0.169_320_85), (300, 0.393_635_00)] {
            for _ in 0..steps {
                x = rk4_step(&p, t, &x, &[0.4], h);
                t += h;
            }
            assert!((x[4] - want).abs() < 1e-6, "u({t} s) = {}, want {want}", x[4]);
        }
        // The flow law sees the spool, not the command: it is still short of 0.4.
        assert!((p.signals(t, &x, &[0.4])[0].spool - x[4]).abs() < 1e-15);
    }

    #[test]
    fn the_flow_law_sees_the_spool_clamped_at_its_stops() {
        let p = with_spool();
        let at = |s: f64| StateVec::<6>::from([0.125, 0.0, 70e5, 50e5, s, 0.0]);
        for (s, seen) in [(0.3, 0.3), (-0.3, -0.3), (1.3, 1.0), (-1.3, -1.0)] {
            assert_eq!(p.signals(0.0, &at(s), &[s])[0].spool, seen, "spool state {s}");
            // At its command and at rest the spool does not move.
            let dx = p.derivatives(0.0, &at(s), &[s]);
            assert_eq!((dx[4], dx[5]), (0.0, 0.0));
        }
        // Past the stop the chambers fill as at full opening: p_A' = beta K_v sqrt(50 bar) / V_A.
        let dx = p.derivatives(0.0, &at(1.3), &[1.3]);
        let k_v = 40.0 / 60_000.0 / (35e5f64).sqrt();
        let v_a = 5e-5 + 2e-3 * 0.125;
        let leak = 1e-13 * 20e5;
        let want = 1e9 * (k_v * (50e5f64).sqrt() - leak) / v_a;
        assert!((dx[2] - want).abs() < 1e-9 * want, "p_A' = {} Pa/s, want {want}", dx[2]);
    }
}
