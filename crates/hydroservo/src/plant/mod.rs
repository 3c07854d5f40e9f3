//! The plant: servo valves, cylinder chambers, friction, end stops, and the
//! two-link arm they drive.
//!
//! A plant is logic, its state a value: every model here is an immutable
//! parameter set with pure functions of the state. [`Plant`] is what the
//! simulator needs of one.

pub mod actuator;
pub mod arm;
pub mod cylinder;
pub mod friction;
pub mod mount;
pub mod robot;
pub mod valve;

use crate::error::SimError;
use crate::math::StateVec;

/// The true signals of one cylinder at one instant: what an ideal sensor
/// would read. Controllers never get this; sensors turn it into measurements.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct CylinderSignals {
    /// Piston position x_p [m], 0 at the retracted end.
    pub position: f64,
    /// Piston velocity x_p' [m/s].
    pub velocity: f64,
    /// Piston acceleration x_p'' [m/s^2].
    pub acceleration: f64,
    /// Chamber A pressure p_A [Pa, absolute].
    pub pressure_a: f64,
    /// Chamber B pressure p_B [Pa, absolute].
    pub pressure_b: f64,
    /// Spool position the flow law sees, in [-1, 1].
    pub spool: f64,
}

/// A plant with `N` states and `A` valve-controlled cylinders (axes).
///
/// `x' = f(t, x, u_c)` with `u_c` the valve commands, held constant by the
/// simulator between control samples.
pub trait Plant<const N: usize, const A: usize> {
    /// State derivative `x' = f(t, x, u_c)`. Allocation-free.
    fn derivatives(&self, t: f64, x: &StateVec<N>, u_cmd: &[f64; A]) -> StateVec<N>;

    /// True signals of every cylinder at `(t, x)` under command `u_cmd`.
    fn signals(&self, t: f64, x: &StateVec<N>, u_cmd: &[f64; A]) -> [CylinderSignals; A];

    /// Names of the state variables with their units (for error messages).
    fn state_names(&self) -> &'static [&'static str; N];

    /// Typical magnitude of each state variable, for absolute tolerances.
    fn state_scales(&self) -> [f64; N];

    /// The state at rest at piston `positions` [m], pressures in static
    /// balance (`A_p p_L` carries the load, `p_A + p_B = p_S + p_T`) and the
    /// spool centred.
    fn rest_state(&self, t: f64, positions: &[f64; A]) -> Result<StateVec<N>, SimError>;

    /// Stroke of each cylinder [m].
    fn strokes(&self) -> [f64; A];
}
