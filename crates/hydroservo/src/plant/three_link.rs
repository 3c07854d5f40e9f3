//! A planar three-link arm in a vertical plane, each joint driven by a
//! cylinder mounted like the paper's (`super::mount`), a payload at the tip.
//!
//! ```text
//! M(q) q'' + c(q, q') + g(q) = tau,   tau_i = r_i F_i
//! theta_i = q_1 + ... + q_i,   e_i = (cos theta_i, sin theta_i)
//! ```
//!
//! `q_1` is link 1 from the horizontal, `q_i` link i relative to link
//! i - 1. The dynamics come from the recursive Newton-Euler equations of
//! the planar chain, gravity as an upward acceleration of the base:
//!
//! ```text
//! omega_i = theta_i',  alpha_i = theta_i''
//! a_o,1 = (0, g),  a_o,i+1 = a_o,i + l_i (alpha_i e_i^perp - omega_i^2 e_i)
//! a_c,i = a_o,i + lc_i (alpha_i e_i^perp - omega_i^2 e_i)                 (centre of mass)
//! f_i = m_i a_c,i + f_i+1                                                 (force from link i - 1)
//! tau_i = I_i alpha_i + tau_i+1 + l_i e_i x f_i+1 + lc_i e_i x m_i a_c,i  (moment about joint i)
//! ```
//!
//! with the payload a point mass at `l_3 e_3` on link 3. `c + g` is one pass
//! with `q'' = 0`; column k of `M` one pass with `q' = 0`, `q'' = e_k` and
//! no gravity. The 3 x 3 mass matrix is solved by its Cholesky factor.
//! State `[x1, x2, x3, q1', q2', q3']`, as the two-link arm's.

use nalgebra::{Matrix3, Vector3};

use crate::error::SimError;
use crate::plant::mechanism::{Mechanism, joint_space};
use crate::plant::mount::{Mount, MountParams, MountPose};
use crate::plant::traits::AxisLoad;
use crate::plant::two_link::Payload;

/// One link of the arm.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Link {
    /// Length l \[m\], joint to joint.
    pub length: f64,
    /// Mass m \[kg\].
    pub mass: f64,
    /// Joint to its centre of mass, lc \[m\].
    pub centre: f64,
    /// Inertia about its centre of mass, I \[kg m^2\].
    pub inertia: f64,
}

/// The three-link arm and its three mounts.
#[derive(Debug, Clone, PartialEq)]
pub struct ThreeLinkArm {
    /// Links 1 to 3, from the base.
    pub links: [Link; 3],
    /// Gravitational acceleration g \[m/s^2\], along -y.
    pub gravity: f64,
    /// Point payload at the tip of link 3.
    pub payload: Payload,
    /// The mount of each joint's cylinder.
    pub mounts: [Mount; 3],
}

/// The arm at one pose.
#[derive(Debug, Clone, Copy)]
pub struct ArmPose3 {
    mounts: [MountPose; 3],
    /// cos and sin of the absolute link angles theta_i.
    e: [(f64, f64); 3],
    payload: f64,
}

/// The planar cross product `a x b` of two vectors of the plane.
#[inline]
fn cross(a: (f64, f64), b: (f64, f64)) -> f64 {
    a.0 * b.1 - a.1 * b.0
}

impl ThreeLinkArm {
    /// The arm with mounts `mounts`.
    pub fn new(links: [Link; 3], gravity: f64, payload: Payload, mounts: [MountParams; 3]) -> Self {
        ThreeLinkArm { links, gravity, payload, mounts: mounts.map(Mount::new) }
    }

    /// Mount poses and the absolute angles' cosines and sines at pistons `x`.
    #[inline]
    fn geometry(&self, x: &[f64]) -> ([MountPose; 3], [(f64, f64); 3]) {
        let p = [0, 1, 2].map(|i| self.mounts[i].pose_from_piston(x[i]));
        // theta_i = q_1 + ... + q_i, by the angle-sum formulas.
        let mut e = [(p[0].cos_q, p[0].sin_q); 3];
        for i in 1..3 {
            let (c, s) = e[i - 1];
            e[i] = (c * p[i].cos_q - s * p[i].sin_q, s * p[i].cos_q + c * p[i].sin_q);
        }
        (p, e)
    }

    /// Joint torques for joint rates `qd` and accelerations `qdd` at the
    /// pose `e`, with payload `m_p` and gravity `g` (recursive Newton-Euler).
    pub fn inverse_dynamics(&self, e: &[(f64, f64); 3], qd: [f64; 3], qdd: [f64; 3], m_p: f64, g: f64) -> [f64; 3] {
        let mut omega = [0.0; 3];
        let mut alpha = [0.0; 3];
        let (mut w, mut a) = (0.0, 0.0);
        for i in 0..3 {
            w += qd[i];
            a += qdd[i];
            omega[i] = w;
            alpha[i] = a;
        }
        // The acceleration of a point at distance d along link i from its joint.
        let along = |a_o: (f64, f64), i: usize, d: f64| {
            let (c, s) = e[i];
            (
                a_o.0 + d * (-alpha[i] * s - omega[i] * omega[i] * c),
                a_o.1 + d * (alpha[i] * c - omega[i] * omega[i] * s),
            )
        };
        let mut a_joint = [(0.0, g); 3];
        let mut a_centre = [(0.0, 0.0); 3];
        for i in 0..3 {
            a_centre[i] = along(a_joint[i], i, self.links[i].centre);
            if i < 2 {
                a_joint[i + 1] = along(a_joint[i], i, self.links[i].length);
            }
        }
        let a_tip = along(a_joint[2], 2, self.links[2].length);
        // Backwards from the tip: the force each link takes from the one
        // before, and the moment about its joint. The payload is the last
        // body, a point at the tip: it takes m_p a_tip and no moment.
        let mut f_next = (m_p * a_tip.0, m_p * a_tip.1);
        let mut tau_next = 0.0;
        let mut tau = [0.0; 3];
        for i in (0..3).rev() {
            let link = &self.links[i];
            let (c, s) = e[i];
            let inertial = (link.mass * a_centre[i].0, link.mass * a_centre[i].1);
            let to_centre = (link.centre * c, link.centre * s);
            let to_end = (link.length * c, link.length * s);
            tau[i] = link.inertia * alpha[i] + tau_next + cross(to_end, f_next) + cross(to_centre, inertial);
            f_next = (f_next.0 + inertial.0, f_next.1 + inertial.1);
            tau_next = tau[i];
        }
        tau
    }

    /// Mass matrix M(q) \[kg m^2\] at the pose `e` with payload `m_p`.
    pub fn mass_matrix(&self, e: &[(f64, f64); 3], m_p: f64) -> Matrix3<f64> {
        let mut m = Matrix3::zeros();
        for k in 0..3 {
            let mut unit = [0.0; 3];
            unit[k] = 1.0;
            let col = self.inverse_dynamics(e, [0.0; 3], unit, m_p, 0.0);
            for i in 0..3 {
                m[(i, k)] = col[i];
            }
        }
        m
    }

    /// Joint angles `[q1, q2, q3]` \[rad\] at mechanism state `x`.
    pub fn joint_angles(&self, x: &[f64]) -> [f64; 3] {
        [0, 1, 2].map(|i| self.mounts[i].joint_angle(x[i]))
    }

    /// Kinetic plus potential energy \[J\] at mechanism state `x`.
    pub fn mechanical_energy(&self, t: f64, x: &[f64]) -> f64 {
        let (_, e) = self.geometry(x);
        let m_p = self.payload.mass(t);
        let qd = Vector3::new(x[3], x[4], x[5]);
        let kinetic = 0.5 * qd.dot(&(self.mass_matrix(&e, m_p) * qd));
        let mut y = 0.0;
        let mut potential = 0.0;
        for i in 0..3 {
            let link = &self.links[i];
            potential += link.mass * (y + link.centre * e[i].1);
            y += link.length * e[i].1;
        }
        potential += m_p * y;
        kinetic + self.gravity * potential
    }

    /// Static piston forces \[N\] at piston positions `x` with payload
    /// `m_p`: `F_i = g_i(q) / r_i`.
    pub fn static_forces(&self, m_p: f64, x: &[f64; 3]) -> [f64; 3] {
        let (p, e) = self.geometry(x);
        let g = self.inverse_dynamics(&e, [0.0; 3], [0.0; 3], m_p, self.gravity);
        [0, 1, 2].map(|i| g[i] / p[i].moment_arm)
    }

    /// Equivalent masses `M_ii / r_i^2` \[kg\] at piston positions `x`.
    pub fn equivalent_masses(&self, m_p: f64, x: &[f64; 3]) -> [f64; 3] {
        let (p, e) = self.geometry(x);
        let m = self.mass_matrix(&e, m_p);
        [0, 1, 2].map(|i| m[(i, i)] / p[i].moment_arm.powi(2))
    }
}

impl Mechanism<3> for ThreeLinkArm {
    const STATES: usize = 6;
    type Pose = ArmPose3;

    #[inline]
    fn pose(&self, t: f64, x: &[f64]) -> ArmPose3 {
        let (mounts, e) = self.geometry(x);
        ArmPose3 { mounts, e, payload: self.payload.mass(t) }
    }

    #[inline]
    fn piston(&self, x: &[f64], pose: &ArmPose3, i: usize) -> (f64, f64) {
        (x[i], pose.mounts[i].moment_arm * x[3 + i])
    }

    #[inline]
    fn rates(&self, _t: f64, x: &[f64], pose: &ArmPose3, force: &[f64; 3], dx: &mut [f64]) -> [f64; 3] {
        let qd = [x[3], x[4], x[5]];
        let bias = self.inverse_dynamics(&pose.e, qd, [0.0; 3], pose.payload, self.gravity);
        let m = self.mass_matrix(&pose.e, pose.payload);
        let rhs = Vector3::from_fn(|i, _| pose.mounts[i].moment_arm * force[i] - bias[i]);
        // M is symmetric positive definite for any pose.
        let qdd = m.cholesky().map_or(Vector3::from_element(f64::NAN), |c| c.solve(&rhs));
        let mut acc = [0.0; 3];
        for i in 0..3 {
            let p = &pose.mounts[i];
            dx[i] = p.moment_arm * qd[i];
            dx[3 + i] = qdd[i];
            acc[i] = p.moment_arm * qdd[i] + p.moment_arm_rate * qd[i] * qd[i];
        }
        acc
    }

    fn start(&self, t: f64, positions: &[f64; 3], velocities: &[f64; 3], x: &mut [f64]) -> [f64; 3] {
        let (p, _) = self.geometry(positions);
        for i in 0..3 {
            x[i] = positions[i];
            x[3 + i] = velocities[i] / p[i].moment_arm;
        }
        self.static_forces(self.payload.mass(t), positions)
    }

    fn loads(&self, t: f64, positions: &[f64; 3]) -> [AxisLoad; 3] {
        let m_p = self.payload.mass(t);
        let mass = self.equivalent_masses(m_p, positions);
        let force = self.static_forces(m_p, positions);
        [0, 1, 2].map(|i| AxisLoad { mass: mass[i], force: force[i] })
    }

    fn axis_states(&self, i: usize) -> (usize, usize) {
        joint_space::axis_states::<3>(i)
    }

    fn state_name(&self, k: usize) -> String {
        joint_space::state_name::<3>(k)
    }

    fn state_scale(&self, k: usize, strokes: &[f64; 3]) -> f64 {
        joint_space::state_scale(k, strokes)
    }

    fn load_name(&self, i: usize, x_p: f64) -> String {
        format!(
            "joints[{i}] static load at x = {} m (from arm: the links' masses, payload, gravity)",
            crate::error::short(x_p)
        )
    }

    fn validate(&self, strokes: &[f64; 3]) -> Result<(), SimError> {
        for (i, l) in self.links.iter().enumerate() {
            let at = |f: &str| format!("links[{i}].{f}");
            crate::error::require_positive(&at("length"), l.length, "m")?;
            crate::error::require_positive(&at("mass"), l.mass, "kg")?;
            crate::error::require_in(&at("centre"), l.centre, 0.0, l.length, "m (along the link)")?;
            crate::error::require_non_negative(&at("inertia"), l.inertia, "kg m^2")?;
        }
        crate::error::require_non_negative("gravity", self.gravity, "m/s^2")?;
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
