//! What the cylinders move: a mechanism, in piston coordinates.
//!
//! A mechanism owns the bodies and their geometry: a mass per axis
//! ([`super::masses`]), the paper's two-link arm ([`super::two_link`]), a
//! three-link arm ([`super::three_link`]). Given its state and the force
//! each piston pushes with, it gives the rates of its state and each
//! piston's acceleration:
//!
//! ```text
//! masses:  m_i x_i'' = F_i - F_L,i - k_s,i x_i - F_s0,i
//! arm:     M(q) q'' + c(q, q') + g(q) = tau,  tau_i = r_i(q_i) F_i,  x_i' = r_i q_i'
//! ```
//!
//! Its state comes first in the plant's state vector; the hydraulic axes
//! and the supply follow ([`super::assembly`]).

use crate::error::SimError;
use crate::plant::traits::AxisLoad;

/// A mechanism driven by `A` cylinders.
pub trait Mechanism<const A: usize>: Clone + std::fmt::Debug {
    /// Number of its states.
    const STATES: usize;
    /// What one evaluation computes once from the state (the pose).
    type Pose: Copy;

    /// The pose at state `x` (the mechanism's states first) at time `t`.
    fn pose(&self, t: f64, x: &[f64]) -> Self::Pose;

    /// Piston position \[m\] and velocity \[m/s\] of axis `i`.
    fn piston(&self, x: &[f64], pose: &Self::Pose, i: usize) -> (f64, f64);

    /// Writes the rates of the mechanism's states into `dx`, each piston
    /// pushing with `force[i]` \[N\], and returns the pistons' accelerations
    /// \[m/s^2\].
    fn rates(&self, t: f64, x: &[f64], pose: &Self::Pose, force: &[f64; A], dx: &mut [f64]) -> [f64; A];

    /// Writes into `x` the state at rest with the pistons at `positions`
    /// \[m\] and moving at `velocities` \[m/s\]; returns the force each piston
    /// must push with to hold the mechanism still there \[N\].
    fn start(&self, t: f64, positions: &[f64; A], velocities: &[f64; A], x: &mut [f64]) -> [f64; A];

    /// Mass and static load each piston sees at rest at `positions` at time `t`.
    fn loads(&self, t: f64, positions: &[f64; A]) -> [AxisLoad; A];

    /// Indices of axis `i`'s position and rate states.
    fn axis_states(&self, i: usize) -> (usize, usize);

    /// Name and unit of state `k`.
    fn state_name(&self, k: usize) -> String;

    /// Typical magnitude of state `k`, the cylinders' `strokes` given.
    fn state_scale(&self, k: usize, strokes: &[f64; A]) -> f64;

    /// What axis `i`'s static load at `x_p` \[m\] comes from, in errors.
    fn load_name(&self, i: usize, x_p: f64) -> String;

    /// Checks the parameters for cylinders of `strokes` \[m\]; errors name the field.
    fn validate(&self, strokes: &[f64; A]) -> Result<(), SimError>;

    /// Payload steps `(t [s], added mass [kg])`, where the mechanism has a payload.
    fn payload_steps(&self) -> &[(f64, f64)] {
        &[]
    }
}

/// The state of an arm of `A` joints, `[x_1 .. x_A, q_1' .. q_A']`: each
/// piston's position, then each joint's rate.
pub(crate) mod joint_space {
    /// Indices of axis `i`'s position and rate states.
    pub(crate) const fn axis_states<const A: usize>(i: usize) -> (usize, usize) {
        (i, A + i)
    }

    /// Name and unit of state `k`.
    pub(crate) fn state_name<const A: usize>(k: usize) -> String {
        if k < A { format!("x{} [m]", k + 1) } else { format!("q{}_rate [rad/s]", k - A + 1) }
    }

    /// Typical magnitude of state `k`: the stroke, or 1 rad/s for a joint
    /// rate (the reference sweep peaks near it).
    pub(crate) fn state_scale<const A: usize>(k: usize, strokes: &[f64; A]) -> f64 {
        if k < A { strokes[k] } else { 1.0 }
    }
}
