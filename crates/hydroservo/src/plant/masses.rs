//! A mass per axis: each cylinder moves its own body against a constant
//! load and a spring.
//!
//! ```text
//! m_i x_i'' = F_i - F_L,i - k_s,i x_i - F_s0,i
//! ```
//!
//! The bodies do not touch: the axes meet only through the supply they
//! share. State `[x_1, v_1, x_2, v_2, ...]`.

use crate::error::{SimError, require_finite, require_non_negative, require_positive};
use crate::plant::mechanism::Mechanism;
use crate::plant::traits::AxisLoad;

/// The body one cylinder moves, and what pushes back.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Body {
    /// Moving mass M_eq \[kg\].
    pub mass: f64,
    /// Constant external load F_L \[N\], opposing extension when positive.
    pub load_force: f64,
    /// Spring stiffness k_s \[N/m\], the spring relaxed at x_p = 0.
    pub spring_stiffness: f64,
    /// Spring preload F_s0 \[N\] at x_p = 0, opposing extension when positive.
    pub spring_preload: f64,
}

impl Body {
    /// A body of `mass` \[kg\] against `load_force` \[N\], no spring.
    pub fn new(mass: f64, load_force: f64) -> Self {
        Body { mass, load_force, spring_stiffness: 0.0, spring_preload: 0.0 }
    }

    /// External force opposing extension at `x_p` \[N\]: `F_L + k_s x_p + F_s0`.
    #[inline]
    pub fn external_force(&self, x_p: f64) -> f64 {
        self.load_force + (self.spring_stiffness * x_p + self.spring_preload)
    }

    fn validate(&self) -> Result<(), SimError> {
        require_positive("mass", self.mass, "kg")?;
        require_finite("load_force", self.load_force, "N")?;
        require_non_negative("spring_stiffness", self.spring_stiffness, "N/m")?;
        require_finite("spring_preload", self.spring_preload, "N")?;
        Ok(())
    }
}

/// `A` bodies, one per axis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Masses<const A: usize> {
    /// The bodies, in the axes' order.
    pub bodies: [Body; A],
}

impl<const A: usize> Mechanism<A> for Masses<A> {
    const STATES: usize = 2 * A;
    type Pose = ();

    #[inline(always)]
    fn pose(&self, _t: f64, _x: &[f64]) {}

    #[inline(always)]
    fn piston(&self, x: &[f64], _pose: &(), i: usize) -> (f64, f64) {
        (x[2 * i], x[2 * i + 1])
    }

    #[inline(always)]
    fn rates(&self, _t: f64, x: &[f64], _pose: &(), force: &[f64; A], dx: &mut [f64]) -> [f64; A] {
        let mut acc = [0.0; A];
        for i in 0..A {
            let b = &self.bodies[i];
            acc[i] = (force[i] - b.external_force(x[2 * i])) / b.mass;
            dx[2 * i] = x[2 * i + 1];
            dx[2 * i + 1] = acc[i];
        }
        acc
    }

    fn start(&self, _t: f64, positions: &[f64; A], velocities: &[f64; A], x: &mut [f64]) -> [f64; A] {
        for i in 0..A {
            x[2 * i] = positions[i];
            x[2 * i + 1] = velocities[i];
        }
        std::array::from_fn(|i| self.bodies[i].external_force(positions[i]))
    }

    fn loads(&self, _t: f64, positions: &[f64; A]) -> [AxisLoad; A] {
        std::array::from_fn(|i| AxisLoad {
            mass: self.bodies[i].mass,
            force: self.bodies[i].external_force(positions[i]),
        })
    }

    fn axis_states(&self, i: usize) -> (usize, usize) {
        (2 * i, 2 * i + 1)
    }

    fn state_name(&self, k: usize) -> String {
        let n = k / 2 + 1;
        if k.is_multiple_of(2) { format!("x{n} [m]") } else { format!("v{n} [m/s]") }
    }

    fn state_scale(&self, k: usize, strokes: &[f64; A]) -> f64 {
        strokes[k / 2]
    }

    fn load_name(&self, i: usize, x_p: f64) -> String {
        let b = &self.bodies[i];
        if b.spring_stiffness == 0.0 && b.spring_preload == 0.0 {
            format!("bodies[{i}].load_force")
        } else {
            format!(
                "bodies[{i}].load_force + spring (spring_stiffness, spring_preload) at x = {} m",
                crate::error::short(x_p)
            )
        }
    }

    fn validate(&self, _strokes: &[f64; A]) -> Result<(), SimError> {
        for (i, b) in self.bodies.iter().enumerate() {
            b.validate().map_err(|e| e.within(&format!("bodies[{i}]")))?;
        }
        Ok(())
    }
}
