//! The two-link hydraulic robot: the arm of [`super::arm`] driven by two
//! valve-controlled cylinders through the mounts of [`super::mount`].
//!
//! ```text
//! M(q) q'' + c(q, q') + g(q) = tau,   tau_i = r_i F_p,i
//! x_p,i = L_i(q_i) - L_min,i,   x_p,i' = r_i q_i',   x_p,i'' = r_i q_i'' + r_i' q_i'^2
//! ```
//!
//! **State.** `[x1, x2, q1', q2', pA1, pB1, pA2, pB2, s1, s1', s2, s2']`:
//! piston positions, joint rates, chamber pressures, spool states. It is
//! model.md's state `[q1, q2, q1', q2', ...]` with the joint angles replaced
//! by the piston positions, a one-to-one change of variables over the stroke
//! (`q_i = psi_i(x_p,i) - phi_i`). From piston positions the mounts and the
//! arm's cosines follow with square roots only, no trigonometry; keeping the
//! joint rates (not the piston velocities) means no division by the moment
//! arm either: `x_p' = r q'` and `q'' = M^-1 (r F_p - c - g)` directly. One
//! right-hand side costs a few tens of nanoseconds. The piston velocity
//! `r q'` and acceleration `r q'' + r' q'^2` are what [`Plant::signals`]
//! reports; [`Robot::joint_angles`] gives the angles.

use crate::error::SimError;
use crate::math::{StateVec, Vec2};
use crate::plant::actuator::Actuator;
use crate::plant::arm::{ArmParams, ArmTrig};
use crate::plant::mount::{Mount, MountParams, MountPose};
use crate::plant::{AxisLoad, AxisStates, Plant};
use crate::signals::CylinderSignals;

/// Number of states of [`Robot`].
pub const ROBOT_STATES: usize = 12;

/// State names of [`Robot`].
pub const ROBOT_STATE_NAMES: [&str; ROBOT_STATES] = [
    "x1 [m]",
    "x2 [m]",
    "q1_rate [rad/s]",
    "q2_rate [rad/s]",
    "pA1 [Pa]",
    "pB1 [Pa]",
    "pA2 [Pa]",
    "pB2 [Pa]",
    "spool1 [-]",
    "spool_rate1 [1/s]",
    "spool2 [-]",
    "spool_rate2 [1/s]",
];

/// A payload at the tool centre point that may step in time.
#[derive(Debug, Clone, PartialEq)]
pub struct Payload {
    /// Payload from t = 0 \[kg\].
    pub initial_mass: f64,
    /// `(t [s], added mass [kg])`: from time t on, the mass is added.
    pub steps: Vec<(f64, f64)>,
}

impl Payload {
    /// Payload mass m_p(t) \[kg\].
    #[inline]
    pub fn mass(&self, t: f64) -> f64 {
        self.steps.iter().fold(self.initial_mass, |m, &(t_step, dm)| if t >= t_step { m + dm } else { m })
    }
}

/// One joint: its mount and the actuator across it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Joint {
    /// Mounting geometry, with its constants precomputed.
    pub mount: Mount,
    /// The valve-controlled cylinder.
    pub actuator: Actuator,
}

/// The two-link arm driven by two cylinders.
#[derive(Debug, Clone, PartialEq)]
pub struct Robot {
    /// Links of the arm.
    pub arm: ArmParams,
    /// Tool payload.
    pub payload: Payload,
    /// Joint 1 (HSS 1) and joint 2 (HSS 2).
    pub joints: [Joint; 2],
}

/// Mechanics at one pose: the mounts and the arm's trigonometry.
struct Pose {
    mounts: [MountPose; 2],
    trig: ArmTrig,
}

impl Robot {
    /// A robot from its parts; fails when a mount cannot reach its stroke.
    pub fn new(arm: ArmParams, payload: Payload, joints: [(MountParams, Actuator); 2]) -> Result<Self, SimError> {
        for (i, (m, a)) in joints.iter().enumerate() {
            m.validate(a.cylinder.stroke).map_err(|e| e.within(&format!("joints[{i}].mount")))?;
        }
        let [(m1, a1), (m2, a2)] = joints;
        Ok(Robot {
            arm,
            payload,
            joints: [Joint { mount: Mount::new(m1), actuator: a1 }, Joint { mount: Mount::new(m2), actuator: a2 }],
        })
    }

    #[inline]
    fn pose(&self, x1: f64, x2: f64) -> Pose {
        let p1 = self.joints[0].mount.pose_from_piston(x1);
        let p2 = self.joints[1].mount.pose_from_piston(x2);
        Pose { trig: ArmTrig { c1: p1.cos_q, s1: p1.sin_q, c2: p2.cos_q, s2: p2.sin_q }, mounts: [p1, p2] }
    }

    /// Kinetic plus potential energy of the arm \[J\] in state `x`.
    pub fn mechanical_energy(&self, t: f64, x: &StateVec<ROBOT_STATES>) -> f64 {
        let pose = self.pose(x[0], x[1]);
        self.arm.energy(&pose.trig, Vec2::new(x[2], x[3]), self.payload.mass(t))
    }

    /// Joint angles `[q1, q2]` \[rad\] of a state.
    pub fn joint_angles(&self, x: &StateVec<ROBOT_STATES>) -> [f64; 2] {
        [0, 1].map(|i| self.joints[i].mount.joint_angle(x[i]))
    }

    /// Static piston forces \[N\] that hold the arm at rest at piston positions
    /// `x` with payload `m_p`: `F_i = g_i(q) / r_i`.
    pub fn static_forces(&self, m_p: f64, x: [f64; 2]) -> [f64; 2] {
        let pose = self.pose(x[0], x[1]);
        let g = self.arm.gravity_torque(&pose.trig, m_p);
        [g[0] / pose.mounts[0].moment_arm, g[1] / pose.mounts[1].moment_arm]
    }

    /// Equivalent masses `M_eq,i = M_ii / r_i^2` \[kg\] seen by each piston at
    /// piston positions `x` with payload `m_p`.
    pub fn equivalent_masses(&self, m_p: f64, x: [f64; 2]) -> [f64; 2] {
        let pose = self.pose(x[0], x[1]);
        let m = self.arm.mass_matrix(&pose.trig, m_p);
        [0, 1].map(|i| m[(i, i)] / pose.mounts[i].moment_arm.powi(2))
    }

    #[inline(always)]
    fn evaluate(
        &self,
        t: f64,
        x: &StateVec<ROBOT_STATES>,
        u_cmd: &[f64; 2],
    ) -> (StateVec<ROBOT_STATES>, [CylinderSignals; 2]) {
        let m_p = self.payload.mass(t);
        let pose = self.pose(x[0], x[1]);
        let mut dx = StateVec::<ROBOT_STATES>::zeros();
        let mut tau = Vec2::zeros();
        let mut spool = [0.0; 2];
        let mut v = [0.0; 2];
        for i in 0..2 {
            let a = &self.joints[i].actuator;
            let r = pose.mounts[i].moment_arm;
            v[i] = r * x[2 + i];
            let (x_p, p_a, p_b) = (x[i], x[4 + 2 * i], x[5 + 2 * i]);
            let (u, ds, dds) = a.spool(x[8 + 2 * i], x[9 + 2 * i], u_cmd[i]);
            let (dpa, dpb) = a.pressure_rates(x_p, v[i], p_a, p_b, u);
            tau[i] = r * a.piston_force(x_p, v[i], p_a, p_b);
            spool[i] = u;
            dx[i] = v[i];
            dx[4 + 2 * i] = dpa;
            dx[5 + 2 * i] = dpb;
            dx[8 + 2 * i] = ds;
            dx[9 + 2 * i] = dds;
        }
        let qd = Vec2::new(x[2], x[3]);
        let qdd = self.arm.acceleration(&pose.trig, qd, tau, m_p);
        dx[2] = qdd[0];
        dx[3] = qdd[1];
        let sig = |i: usize| {
            let p = &pose.mounts[i];
            CylinderSignals {
                position: x[i],
                velocity: v[i],
                acceleration: p.moment_arm * qdd[i] + p.moment_arm_rate * qd[i] * qd[i],
                pressure_a: x[4 + 2 * i],
                pressure_b: x[5 + 2 * i],
                spool: spool[i],
            }
        };
        (dx, [sig(0), sig(1)])
    }
}

impl Plant<ROBOT_STATES, 2> for Robot {
    fn validate(&self) -> Result<(), SimError> {
        self.arm.validate().map_err(|e| e.within("arm"))?;
        crate::error::require_non_negative("payload.initial_mass", self.payload.initial_mass, "kg")?;
        for (i, j) in self.joints.iter().enumerate() {
            j.actuator.validate().map_err(|e| e.within(&format!("joints[{i}].actuator")))?;
            j.mount.params.validate(j.actuator.cylinder.stroke).map_err(|e| e.within(&format!("joints[{i}].mount")))?;
        }
        Ok(())
    }

    // Inlined into the integrators' stages: 10 % of a whole run.
    #[inline(always)]
    fn derivatives(&self, t: f64, x: &StateVec<ROBOT_STATES>, u_cmd: &[f64; 2]) -> StateVec<ROBOT_STATES> {
        self.evaluate(t, x, u_cmd).0
    }

    fn signals(&self, t: f64, x: &StateVec<ROBOT_STATES>, u_cmd: &[f64; 2]) -> [CylinderSignals; 2] {
        self.evaluate(t, x, u_cmd).1
    }

    fn state_names(&self) -> &'static [&'static str; ROBOT_STATES] {
        &ROBOT_STATE_NAMES
    }

    fn state_scales(&self) -> [f64; ROBOT_STATES] {
        let [j1, j2] = &self.joints;
        let (s1, s2) = (j1.actuator.cylinder.stroke, j2.actuator.cylinder.stroke);
        let (p1, p2) = (j1.actuator.supply.supply_pressure, j2.actuator.supply.supply_pressure);
        // Joint rates: the reference sweep peaks near 1 rad/s.
        [s1, s2, 1.0, 1.0, p1, p1, p2, p2, 1.0, 1.0, 1.0, 1.0]
    }

    fn rest_state(&self, t: f64, positions: &[f64; 2]) -> Result<StateVec<ROBOT_STATES>, SimError> {
        let force = self.static_forces(self.payload.mass(t), *positions);
        let mut x = StateVec::<ROBOT_STATES>::zeros();
        for i in 0..2 {
            let key = format!(
                "joints[{i}] static load at x = {} m (from arm: m1, m2, payload, gravity)",
                crate::error::short(positions[i])
            );
            let (p_a, p_b) = self.joints[i].actuator.balanced_pressures(&key, force[i])?;
            x[i] = positions[i];
            x[4 + 2 * i] = p_a;
            x[5 + 2 * i] = p_b;
        }
        Ok(x)
    }

    fn actuator(&self, axis: usize) -> &Actuator {
        &self.joints[axis].actuator
    }

    fn axis_states(&self, axis: usize) -> AxisStates {
        AxisStates {
            position: axis,
            rate: 2 + axis,
            pressure_a: 4 + 2 * axis,
            pressure_b: 5 + 2 * axis,
            spool: 8 + 2 * axis,
        }
    }

    fn axis_loads(&self, t: f64, positions: &[f64; 2]) -> [AxisLoad; 2] {
        let m_p = self.payload.mass(t);
        let mass = self.equivalent_masses(m_p, *positions);
        let force = self.static_forces(m_p, *positions);
        [0, 1].map(|i| AxisLoad { mass: mass[i], force: force[i] })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plant::valve::{Valve, ValveParams};
    use crate::reference;

    /// The reference robot with the laboratory's 100 Hz spool on both valves.
    fn robot_with_spools() -> Robot {
        let mut r = reference::robot();
        for j in &mut r.joints {
            j.actuator.valve =
                Valve::new(ValveParams { spool: Some(reference::lab_spool()), ..j.actuator.valve.params });
        }
        r
    }

    /// A moving state with different numbers on every axis: pistons off
    /// centre, joints turning, pressures off balance, spools on their way.
    fn moving_state(r: &Robot) -> StateVec<ROBOT_STATES> {
        let mut x = r.rest_state(0.0, &[0.07, 0.09]).unwrap();
        x[2] = 0.3;
        x[3] = -0.5;
        x[4] += 4.0e5;
        x[7] -= 2.5e5;
        x[8] = 0.2;
        x[9] = -3.0;
        x[10] = -0.1;
        x[11] = 5.0;
        x
    }

    #[test]
    fn a_payload_step_adds_its_mass_from_its_time_on() {
        let p = Payload { initial_mass: 10.0, steps: vec![(1.0, 5.0), (2.0, -3.0)] };
        for (t, m) in [(0.0, 10.0), (0.999, 10.0), (1.0, 15.0), (1.5, 15.0), (2.0, 12.0), (9.0, 12.0)] {
            assert_eq!(p.mass(t), m, "t = {t}");
        }
    }

    /// Each axis's spool states follow `s'' = w^2 (u_c - s) - 2 zeta w s'`
    /// from its own command, by hand: w = 2 pi 100 rad/s, zeta = 0.7.
    #[test]
    fn each_axis_spool_follows_its_own_command() {
        let r = robot_with_spools();
        let x = moving_state(&r);
        let u_cmd = [0.5, -0.3];
        let dx = r.derivatives(0.0, &x, &u_cmd);
        let w = std::f64::consts::TAU * 100.0;
        for i in 0..2 {
            let (s, s_dot) = (x[8 + 2 * i], x[9 + 2 * i]);
            let dds = w * w * (u_cmd[i] - s) - 2.0 * 0.7 * w * s_dot;
            assert_eq!(dx[8 + 2 * i], s_dot, "axis {i}: s' is the spool rate state");
            assert!((dx[9 + 2 * i] - dds).abs() < 1e-9 * dds.abs(), "axis {i}: s'' = {} against {dds}", dx[9 + 2 * i]);
            // The flow sees the spool, not the command.
            assert_eq!(r.signals(0.0, &x, &u_cmd)[i].spool, s, "axis {i}");
        }
        // The chambers' rates follow each axis's own spool opening: the
        // same state with the spools swapped moves them differently.
        let mut swapped = x;
        swapped.swap_rows(8, 10);
        let dx_swapped = r.derivatives(0.0, &swapped, &u_cmd);
        assert!((dx_swapped[4] - dx[4]).abs() > 1e-3 * dx[4].abs());
    }

    /// `x_p'' = r q'' + r' q'^2` is the rate of the reported piston velocity
    /// `r q'` along the motion: a central difference of the velocity over
    /// +-1 us of the state's own flow.
    #[test]
    fn the_piston_acceleration_is_the_rate_of_its_velocity() {
        for r in [reference::robot(), robot_with_spools()] {
            let x = moving_state(&r);
            let u = [0.4, -0.2];
            let dx = r.derivatives(0.0, &x, &u);
            let h = 1e-6;
            let ahead = r.signals(0.0, &(x + dx * h), &u);
            let behind = r.signals(0.0, &(x - dx * h), &u);
            let now = r.signals(0.0, &x, &u);
            for i in 0..2 {
                let rate = (ahead[i].velocity - behind[i].velocity) / (2.0 * h);
                let a = now[i].acceleration;
                assert!((rate - a).abs() < 1e-6 * a.abs().max(1.0), "axis {i}: dv/dt = {rate}, x_p'' = {a} m/s^2");
                assert!(a.abs() > 0.1, "axis {i} accelerates: {a} m/s^2");
            }
        }
    }

    /// The joint angle from the law of cosines, by hand: `L = l_min + x_p`,
    /// `cos psi = (a^2 + b^2 - L^2) / (2 a b)`, `q = psi - phi`.
    #[test]
    fn joint_angles_follow_the_law_of_cosines() {
        let r = reference::robot();
        let x = moving_state(&r);
        let q = r.joint_angles(&x);
        for i in 0..2 {
            let m = reference::mount(i);
            let l = m.l_min + x[i];
            let psi = ((m.a * m.a + m.b * m.b - l * l) / (2.0 * m.a * m.b)).acos();
            assert!((q[i] - (psi - m.phi)).abs() < 1e-12, "axis {i}: q = {} against {}", q[i], psi - m.phi);
        }
        assert!(q[0] != q[1]);
    }

    #[test]
    fn state_names_units_and_axis_indices_agree() {
        let r = reference::robot();
        let names = r.state_names();
        for axis in 0..2 {
            let s = r.axis_states(axis);
            let n = axis + 1;
            assert_eq!(names[s.position], format!("x{n} [m]"));
            assert_eq!(names[s.rate], format!("q{n}_rate [rad/s]"));
            assert_eq!(names[s.pressure_a], format!("pA{n} [Pa]"));
            assert_eq!(names[s.pressure_b], format!("pB{n} [Pa]"));
            assert_eq!(names[s.spool], format!("spool{n} [-]"));
            assert_eq!(names[s.spool + 1], format!("spool_rate{n} [1/s]"));
        }
    }

    /// Positions scale with the stroke (0.25 and 0.12 m), pressures with the
    /// supply (120 bar), joint rates and spool states with 1.
    #[test]
    fn state_scales_are_the_strokes_the_supply_and_ones() {
        let p = 120.0e5;
        assert_eq!(reference::robot().state_scales(), [0.25, 0.12, 1.0, 1.0, p, p, p, p, 1.0, 1.0, 1.0, 1.0]);
    }
}
