//! The paper's two-link arm as a mechanism: the links of [`super::arm`]
//! moved by two cylinders through the mounts of [`super::mount`].
//!
//! ```text
//! M(q) q'' + c(q, q') + g(q) = tau,   tau_i = r_i F_i
//! x_p,i = L_i(q_i) - L_min,i,   x_p,i' = r_i q_i',   x_p,i'' = r_i q_i'' + r_i' q_i'^2
//! ```
//!
//! **State.** `[x1, x2, q1', q2']`: piston positions and joint rates. It is
//! model.md's `[q1, q2, q1', q2']` with the joint angles replaced by the
//! piston positions, a one-to-one change of variables over the stroke
//! (`q_i = psi_i(x_p,i) - phi_i`). From piston positions the mounts and the
//! arm's cosines follow with square roots only, no trigonometry; keeping the
//! joint rates (not the piston velocities) means no division by the moment
//! arm either: `x_p' = r q'` and `q'' = M^-1 (r F_p - c - g)` directly.

use crate::error::SimError;
use crate::math::Vec2;
use crate::plant::arm::{ArmParams, ArmTrig};
use crate::plant::mechanism::{Mechanism, joint_space};
use crate::plant::mount::{Mount, MountParams, MountPose};
use crate::plant::traits::AxisLoad;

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

    /// Checks the payload: >= 0 from the start and after every step.
    pub fn validate(&self) -> Result<(), SimError> {
        crate::error::require_non_negative("initial_mass", self.initial_mass, "kg")?;
        let mut total = self.initial_mass;
        for (k, &(t, dm)) in self.steps.iter().enumerate() {
            crate::error::require_finite(&format!("steps[{k}].time"), t, "s")?;
            total += crate::error::require_finite(&format!("steps[{k}].mass"), dm, "kg")?;
            if total < 0.0 {
                return Err(SimError::invalid(format!("steps[{k}].mass"), dm, format!(">= {} kg", dm - total)));
            }
        }
        Ok(())
    }
}

/// The two-link arm and its two mounts.
#[derive(Debug, Clone, PartialEq)]
pub struct TwoLinkArm {
    /// Links of the arm.
    pub arm: ArmParams,
    /// Tool payload.
    pub payload: Payload,
    /// The mount of each joint's cylinder, with its constants precomputed.
    pub mounts: [Mount; 2],
}

/// The arm at one pose: the mounts and the arm's trigonometry, and the
/// payload then.
#[derive(Debug, Clone, Copy)]
pub struct ArmPose {
    mounts: [MountPose; 2],
    trig: ArmTrig,
    payload: f64,
}

impl TwoLinkArm {
    /// The arm with mounts `mounts`.
    pub fn new(arm: ArmParams, payload: Payload, mounts: [MountParams; 2]) -> Self {
        TwoLinkArm { arm, payload, mounts: mounts.map(Mount::new) }
    }

    #[inline]
    fn trig(&self, x1: f64, x2: f64) -> ([MountPose; 2], ArmTrig) {
        let p1 = self.mounts[0].pose_from_piston(x1);
        let p2 = self.mounts[1].pose_from_piston(x2);
        ([p1, p2], ArmTrig { c1: p1.cos_q, s1: p1.sin_q, c2: p2.cos_q, s2: p2.sin_q })
    }

    /// Kinetic plus potential energy of the arm \[J\] at mechanism state `x`.
    pub fn mechanical_energy(&self, t: f64, x: &[f64]) -> f64 {
        let (_, trig) = self.trig(x[0], x[1]);
        self.arm.energy(&trig, Vec2::new(x[2], x[3]), self.payload.mass(t))
    }

    /// Joint angles `[q1, q2]` \[rad\] at mechanism state `x`.
    pub fn joint_angles(&self, x: &[f64]) -> [f64; 2] {
        [0, 1].map(|i| self.mounts[i].joint_angle(x[i]))
    }

    /// Static piston forces \[N\] that hold the arm at rest at piston
    /// positions `x` with payload `m_p`: `F_i = g_i(q) / r_i`.
    pub fn static_forces(&self, m_p: f64, x: [f64; 2]) -> [f64; 2] {
        let (mounts, trig) = self.trig(x[0], x[1]);
        let g = self.arm.gravity_torque(&trig, m_p);
        [g[0] / mounts[0].moment_arm, g[1] / mounts[1].moment_arm]
    }

    /// Equivalent masses `M_eq,i = M_ii / r_i^2` \[kg\] seen by each piston
    /// at piston positions `x` with payload `m_p`.
    pub fn equivalent_masses(&self, m_p: f64, x: [f64; 2]) -> [f64; 2] {
        let (mounts, trig) = self.trig(x[0], x[1]);
        let m = self.arm.mass_matrix(&trig, m_p);
        [0, 1].map(|i| m[(i, i)] / mounts[i].moment_arm.powi(2))
    }
}

impl Mechanism<2> for TwoLinkArm {
    const STATES: usize = 4;
    type Pose = ArmPose;

    #[inline(always)]
    fn pose(&self, t: f64, x: &[f64]) -> ArmPose {
        let (mounts, trig) = self.trig(x[0], x[1]);
        ArmPose { mounts, trig, payload: self.payload.mass(t) }
    }

    #[inline(always)]
    fn piston(&self, x: &[f64], pose: &ArmPose, i: usize) -> (f64, f64) {
        (x[i], pose.mounts[i].moment_arm * x[2 + i])
    }

    #[inline(always)]
    fn rates(&self, _t: f64, x: &[f64], pose: &ArmPose, force: &[f64; 2], dx: &mut [f64]) -> [f64; 2] {
        let r = [pose.mounts[0].moment_arm, pose.mounts[1].moment_arm];
        let tau = Vec2::new(r[0] * force[0], r[1] * force[1]);
        let qd = Vec2::new(x[2], x[3]);
        let qdd = self.arm.acceleration(&pose.trig, qd, tau, pose.payload);
        dx[0] = r[0] * x[2];
        dx[1] = r[1] * x[3];
        dx[2] = qdd[0];
        dx[3] = qdd[1];
        let p = &pose.mounts;
        [
            p[0].moment_arm * qdd[0] + p[0].moment_arm_rate * qd[0] * qd[0],
            p[1].moment_arm * qdd[1] + p[1].moment_arm_rate * qd[1] * qd[1],
        ]
    }

    fn start(&self, t: f64, positions: &[f64; 2], velocities: &[f64; 2], x: &mut [f64]) -> [f64; 2] {
        let (mounts, _) = self.trig(positions[0], positions[1]);
        for i in 0..2 {
            x[i] = positions[i];
            x[2 + i] = velocities[i] / mounts[i].moment_arm;
        }
        self.static_forces(self.payload.mass(t), *positions)
    }

    fn loads(&self, t: f64, positions: &[f64; 2]) -> [AxisLoad; 2] {
        let m_p = self.payload.mass(t);
        let mass = self.equivalent_masses(m_p, *positions);
        let force = self.static_forces(m_p, *positions);
        [0, 1].map(|i| AxisLoad { mass: mass[i], force: force[i] })
    }

    fn axis_states(&self, i: usize) -> (usize, usize) {
        joint_space::axis_states::<2>(i)
    }

    fn state_name(&self, k: usize) -> String {
        joint_space::state_name::<2>(k)
    }

    fn state_scale(&self, k: usize, strokes: &[f64; 2]) -> f64 {
        joint_space::state_scale(k, strokes)
    }

    fn load_name(&self, i: usize, x_p: f64) -> String {
        format!("joints[{i}] static load at x = {} m (from arm: m1, m2, payload, gravity)", crate::error::short(x_p))
    }

    fn validate(&self, strokes: &[f64; 2]) -> Result<(), SimError> {
        self.arm.validate().map_err(|e| e.within("arm"))?;
        self.payload.validate().map_err(|e| e.within("payload"))?;
        for (i, m) in self.mounts.iter().enumerate() {
            m.params.validate(strokes[i]).map_err(|e| e.within(&format!("joints[{i}].mount")))?;
        }
        Ok(())
    }

    fn payload_steps(&self) -> &[(f64, f64)] {
        &self.payload.steps
    }
}
