//! What the simulator needs of a plant ([`Plant`]), what one axis of it
//! carries ([`AxisLoad`]) and where its states sit ([`AxisStates`]), and
//! the static dispatch over plants of any state size ([`PlantVisitor`]).

use super::actuator::Actuator;
use super::supply::Supply;
use crate::error::SimError;
use crate::math::StateVec;
use crate::signals::CylinderSignals;

/// What one axis carries at an operating point: the mass it moves and the
/// static force it holds, both seen at its piston.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AxisLoad {
    /// Equivalent moving mass M_eq \[kg\].
    pub mass: f64,
    /// Static load F_L \[N\], positive opposing extension.
    pub force: f64,
}

/// Where one axis's quantities sit in a plant's state vector.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct AxisStates {
    /// Piston position x_p.
    pub position: usize,
    /// The axis's rate state (the piston velocity, or the joint rate of a robot).
    pub rate: usize,
    /// Chamber A pressure.
    pub pressure_a: usize,
    /// Chamber B pressure.
    pub pressure_b: usize,
    /// Spool position (its rate follows); it only moves with spool dynamics.
    pub spool: usize,
}

/// How one axis starts: its piston position and velocity, and its chamber
/// pressures when they are not the static balance's.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct AxisStart {
    /// Piston position x_p \[m\].
    pub position: f64,
    /// Piston velocity x_p' \[m/s\].
    pub velocity: f64,
    /// Chamber A pressure \[Pa\]; `None` for the static balance.
    pub pressure_a: Option<f64>,
    /// Chamber B pressure \[Pa\]; `None` for the static balance.
    pub pressure_b: Option<f64>,
}

impl AxisStart {
    /// At rest at `position` \[m\], pressures in static balance.
    pub fn at_rest(position: f64) -> Self {
        AxisStart { position, ..Default::default() }
    }
}

/// A plant with `N` states and `A` valve-controlled cylinders (axes).
///
/// `x' = f(t, x, u_c)` with `u_c` the valve commands, held constant by the
/// simulator between control samples.
pub trait Plant<const N: usize, const A: usize> {
    /// Checks what a caller built: every parameter in its physical range,
    /// errors naming the field (`actuator.cylinder.stroke`). The simulator
    /// calls it before a run.
    fn validate(&self) -> Result<(), SimError> {
        Ok(())
    }

    /// State derivative `x' = f(t, x, u_c)`. Allocation-free.
    fn derivatives(&self, t: f64, x: &StateVec<N>, u_cmd: &[f64; A]) -> StateVec<N>;

    /// True signals of every cylinder at `(t, x)` under command `u_cmd`.
    fn signals(&self, t: f64, x: &StateVec<N>, u_cmd: &[f64; A]) -> [CylinderSignals; A];

    /// The true supply pressure p_S \[Pa\] at state `x`, where the supply
    /// has a state of its own; `None` for a constant supply.
    fn supply_pressure(&self, _x: &StateVec<N>) -> Option<f64> {
        None
    }

    /// Name and unit of state variable `k` (for error messages).
    fn state_name(&self, k: usize) -> String;

    /// Typical magnitude of each state variable, for absolute tolerances.
    fn state_scales(&self) -> [f64; N];

    /// The state at `starts`: each piston at its position and velocity,
    /// the chamber pressures given or in static balance (`A_p p_L` carries
    /// the load, `p_A + p_B = p_S + p_T`), the spools centred, the supply at
    /// rest. Fails when the balance needs a pressure the supply cannot give.
    fn start_state(&self, t: f64, starts: &[AxisStart; A]) -> Result<StateVec<N>, SimError>;

    /// The state at rest at piston `positions` \[m\]: [`Plant::start_state`]
    /// at rest in static balance.
    fn rest_state(&self, t: f64, positions: &[f64; A]) -> Result<StateVec<N>, SimError> {
        self.start_state(t, &positions.map(AxisStart::at_rest))
    }

    /// Where axis `axis`'s quantities sit in the state vector.
    fn axis_states(&self, axis: usize) -> AxisStates;

    /// Where the supply's states sit in the state vector (empty for a
    /// constant supply).
    fn supply_states(&self) -> std::ops::Range<usize> {
        N..N
    }

    /// Puts the supply's states of `x` at rest under the valve commands
    /// `u_cmd` (the supply making up what the valves draw); nothing for a
    /// constant supply.
    fn rest_supply(&self, _x: &mut StateVec<N>, _u_cmd: &[f64; A]) -> Result<(), SimError> {
        Ok(())
    }

    /// The valve-controlled cylinder of axis `axis` (0-based, `< A`).
    fn actuator(&self, axis: usize) -> &Actuator;

    /// The supply pressures a design assumes: the supply at rest.
    fn nominal_supply(&self) -> Supply;

    /// Payload steps `(t [s], added mass [kg])`; none for a plant without a payload.
    fn payload_steps(&self) -> &[(f64, f64)] {
        &[]
    }

    /// Mass and static load each piston sees at rest at `positions` \[m\] at
    /// time `t` (the payload in effect then).
    fn axis_loads(&self, t: f64, positions: &[f64; A]) -> [AxisLoad; A];

    /// Stroke of each cylinder \[m\].
    fn strokes(&self) -> [f64; A] {
        std::array::from_fn(|i| self.actuator(i).cylinder.stroke)
    }

    /// Mid-stroke positions \[m\], the operating point of nominal designs.
    fn mid_stroke(&self) -> [f64; A] {
        self.strokes().map(|s| 0.5 * s)
    }
}

/// Something to do with a plant of any kind, generic over its state size:
/// the static dispatch over [`AnyPlant`](crate::plant::AnyPlant).
pub trait PlantVisitor {
    /// What the visit returns.
    type Output;
    /// Called with the concrete plant.
    fn visit<P: Plant<N, A>, const N: usize, const A: usize>(self, plant: &P) -> Self::Output;
}
