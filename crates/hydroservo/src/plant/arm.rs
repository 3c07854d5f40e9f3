//! The planar two-link arm in a vertical plane (model.md section 1.4).
//!
//! ```text
//! M(q) q'' + c(q, q') + g(q) = tau
//! M11 = I1 + m1 lc1^2 + I2 + m2 (l1^2 + lc2^2 + 2 l1 lc2 cos q2) + m_p (l1^2 + l2^2 + 2 l1 l2 cos q2)
//! M12 = I2 + m2 (lc2^2 + l1 lc2 cos q2) + m_p (l2^2 + l1 l2 cos q2)
//! M22 = I2 + m2 lc2^2 + m_p l2^2
//! h   = (m2 l1 lc2 + m_p l1 l2) sin q2
//! c   = [ -h (2 q1' q2' + q2'^2),  h q1'^2 ]
//! g1  = (m1 lc1 + (m2 + m_p) l1) g cos q1 + (m2 lc2 + m_p l2) g cos(q1 + q2)
//! g2  = (m2 lc2 + m_p l2) g cos(q1 + q2)
//! ```
//!
//! `q1` is link 1 from the horizontal, `q2` link 2 relative to link 1; `m_p`
//! is a point payload at the tool centre point (end of link 2). Functions take
//! the cosines and sines of the pose ([`ArmTrig`]) so that a caller that
//! already has them computes no trigonometry here.

use crate::error::SimError;
use crate::math::{Mat2, Vec2};

/// Links of the arm.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ArmParams {
    /// Length of link 1, l1 \[m\].
    pub l1: f64,
    /// Length of link 2, l2 \[m\].
    pub l2: f64,
    /// Mass of link 1, m1 \[kg\].
    pub m1: f64,
    /// Mass of link 2, m2 \[kg\].
    pub m2: f64,
    /// Joint 1 to the centre of mass of link 1, lc1 \[m\].
    pub lc1: f64,
    /// Joint 2 to the centre of mass of link 2, lc2 \[m\].
    pub lc2: f64,
    /// Inertia of link 1 about its centre of mass, I1 \[kg m^2\].
    pub i1: f64,
    /// Inertia of link 2 about its centre of mass, I2 \[kg m^2\].
    pub i2: f64,
    /// Gravitational acceleration g \[m/s^2\], along -y.
    pub gravity: f64,
}

impl ArmParams {
    /// Checks the parameters: lengths and masses > 0, centres of mass on
    /// their links, inertias and gravity >= 0.
    pub fn validate(&self) -> Result<(), SimError> {
        for (name, v, unit) in
            [("l1", self.l1, "m"), ("l2", self.l2, "m"), ("m1", self.m1, "kg"), ("m2", self.m2, "kg")]
        {
            crate::error::require_positive(name, v, unit)?;
        }
        crate::error::require_in("lc1", self.lc1, 0.0, self.l1, "m (along link 1)")?;
        crate::error::require_in("lc2", self.lc2, 0.0, self.l2, "m (along link 2)")?;
        for (name, v, unit) in
            [("i1", self.i1, "kg m^2"), ("i2", self.i2, "kg m^2"), ("gravity", self.gravity, "m/s^2")]
        {
            crate::error::require_non_negative(name, v, unit)?;
        }
        Ok(())
    }
}

/// Cosines and sines of a pose `q = (q1, q2)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ArmTrig {
    /// cos q1
    pub c1: f64,
    /// sin q1
    pub s1: f64,
    /// cos q2
    pub c2: f64,
    /// sin q2
    pub s2: f64,
}

impl ArmTrig {
    /// From the joint angles (two `sin_cos`).
    pub fn from_angles(q: Vec2) -> Self {
        let (s1, c1) = q[0].sin_cos();
        let (s2, c2) = q[1].sin_cos();
        ArmTrig { c1, s1, c2, s2 }
    }
    /// cos(q1 + q2)
    #[inline]
    pub fn c12(&self) -> f64 {
        self.c1 * self.c2 - self.s1 * self.s2
    }
    /// sin(q1 + q2)
    #[inline]
    pub fn s12(&self) -> f64 {
        self.s1 * self.c2 + self.c1 * self.s2
    }
}

impl ArmParams {
    /// Mass matrix M(q) \[kg m^2\] with payload `m_p` \[kg\].
    #[inline]
    pub fn mass_matrix(&self, t: &ArmTrig, m_p: f64) -> Mat2 {
        let (l1, l2, lc2) = (self.l1, self.l2, self.lc2);
        let m22 = self.i2 + self.m2 * lc2 * lc2 + m_p * l2 * l2;
        let m12 = m22 + (self.m2 * lc2 + m_p * l2) * l1 * t.c2;
        let m11 = self.i1
            + self.m1 * self.lc1 * self.lc1
            + self.i2
            + self.m2 * (l1 * l1 + lc2 * lc2 + 2.0 * l1 * lc2 * t.c2)
            + m_p * (l1 * l1 + l2 * l2 + 2.0 * l1 * l2 * t.c2);
        Mat2::new(m11, m12, m12, m22)
    }

    /// Coriolis and centrifugal torques c(q, q') \[N m\].
    #[inline]
    pub fn coriolis(&self, t: &ArmTrig, qd: Vec2, m_p: f64) -> Vec2 {
        let h = (self.m2 * self.lc2 + m_p * self.l2) * self.l1 * t.s2;
        Vec2::new(-h * (2.0 * qd[0] * qd[1] + qd[1] * qd[1]), h * qd[0] * qd[0])
    }

    /// Gravity torques g(q) \[N m\].
    #[inline]
    pub fn gravity_torque(&self, t: &ArmTrig, m_p: f64) -> Vec2 {
        let g = self.gravity;
        let outer = (self.m2 * self.lc2 + m_p * self.l2) * g * t.c12();
        Vec2::new((self.m1 * self.lc1 + (self.m2 + m_p) * self.l1) * g * t.c1 + outer, outer)
    }

    /// Joint accelerations `q'' = M^-1 (tau - c - g)` \[rad/s^2\].
    #[inline]
    pub fn acceleration(&self, t: &ArmTrig, qd: Vec2, tau: Vec2, m_p: f64) -> Vec2 {
        let m = self.mass_matrix(t, m_p);
        let rhs = tau - self.coriolis(t, qd, m_p) - self.gravity_torque(t, m_p);
        // M is symmetric positive definite: det > 0 for any pose.
        let inv_det = 1.0 / (m[(0, 0)] * m[(1, 1)] - m[(0, 1)] * m[(0, 1)]);
        Vec2::new(
            (m[(1, 1)] * rhs[0] - m[(0, 1)] * rhs[1]) * inv_det,
            (m[(0, 0)] * rhs[1] - m[(0, 1)] * rhs[0]) * inv_det,
        )
    }

    /// Potential energy \[J\], zero with both links horizontal.
    pub fn potential_energy(&self, t: &ArmTrig, m_p: f64) -> f64 {
        let g = self.gravity;
        let y1 = self.l1 * t.s1;
        g * (self.m1 * self.lc1 * t.s1 + self.m2 * (y1 + self.lc2 * t.s12()) + m_p * (y1 + self.l2 * t.s12()))
    }

    /// Kinetic plus potential energy \[J\].
    pub fn energy(&self, t: &ArmTrig, qd: Vec2, m_p: f64) -> f64 {
        0.5 * qd.dot(&(self.mass_matrix(t, m_p) * qd)) + self.potential_energy(t, m_p)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn arm() -> ArmParams {
        ArmParams {
            l1: 0.6,
            l2: 0.4,
            m1: 15.0,
            m2: 8.0,
            lc1: 0.3,
            lc2: 0.2,
            i1: 15.0 * 0.36 / 12.0,
            i2: 8.0 * 0.16 / 12.0,
            gravity: 9.81,
        }
    }

    #[test]
    fn gravity_is_the_gradient_of_potential_energy() {
        let a = arm();
        let h = 1e-6;
        for &(q1, q2) in &[(0.0, 0.0), (0.3, -0.4), (-0.6, 0.7)] {
            let g = a.gravity_torque(&ArmTrig::from_angles(Vec2::new(q1, q2)), 20.0);
            let v = |q1: f64, q2: f64| a.potential_energy(&ArmTrig::from_angles(Vec2::new(q1, q2)), 20.0);
            let d1 = (v(q1 + h, q2) - v(q1 - h, q2)) / (2.0 * h);
            let d2 = (v(q1, q2 + h) - v(q1, q2 - h)) / (2.0 * h);
            assert!((g[0] - d1).abs() < 1e-6 && (g[1] - d2).abs() < 1e-6);
        }
    }

    #[test]
    fn mass_matrix_is_symmetric_and_the_hessian_of_kinetic_energy() {
        let a = arm();
        let t = ArmTrig::from_angles(Vec2::new(0.2, 0.5));
        let m = a.mass_matrix(&t, 20.0);
        assert_eq!(m[(0, 1)], m[(1, 0)]);
        let ke = |qd: Vec2| a.energy(&t, qd, 20.0) - a.potential_energy(&t, 20.0);
        let h = 1e-3;
        for i in 0..2 {
            for j in 0..2 {
                let e = |si: f64, sj: f64| {
                    let mut qd = Vec2::zeros();
                    qd[i] += si * h;
                    qd[j] += sj * h;
                    ke(qd)
                };
                let fd = (e(1.0, 1.0) - e(1.0, -1.0) - e(-1.0, 1.0) + e(-1.0, -1.0)) / (4.0 * h * h);
                assert!((fd - m[(i, j)]).abs() < 1e-6 * m[(0, 0)], "M{i}{j}: {fd} vs {}", m[(i, j)]);
            }
        }
    }

    #[test]
    fn coriolis_matches_christoffel_symbols_of_the_mass_matrix() {
        // c_i = sum_jk (dM_ij/dq_k - 1/2 dM_jk/dq_i) qd_j qd_k, by finite differences.
        let a = arm();
        let q = Vec2::new(0.1, 0.7);
        let qd = Vec2::new(0.8, -1.3);
        let h = 1e-6;
        let dm = |k: usize| {
            let mut qp = q;
            let mut qm = q;
            qp[k] += h;
            qm[k] -= h;
            (a.mass_matrix(&ArmTrig::from_angles(qp), 20.0) - a.mass_matrix(&ArmTrig::from_angles(qm), 20.0))
                / (2.0 * h)
        };
        let d = [dm(0), dm(1)];
        let c = a.coriolis(&ArmTrig::from_angles(q), qd, 20.0);
        for i in 0..2 {
            let mut ci = 0.0;
            for j in 0..2 {
                for k in 0..2 {
                    ci += (d[k][(i, j)] - 0.5 * d[i][(j, k)]) * qd[j] * qd[k];
                }
            }
            assert!((ci - c[i]).abs() < 1e-6, "c{i}: {ci} vs {}", c[i]);
        }
    }
}
