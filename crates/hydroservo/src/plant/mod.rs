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
use crate::signals::CylinderSignals;
use actuator::{Actuator, ActuatorOnMass};
use robot::Robot;

/// What one axis carries at an operating point: the mass it moves and the
/// static force it holds, both seen at its piston.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AxisLoad {
    /// Equivalent moving mass M_eq [kg].
    pub mass: f64,
    /// Static load F_L [N], positive opposing extension.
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

    /// Where axis `axis`'s quantities sit in the state vector.
    fn axis_states(&self, axis: usize) -> AxisStates;

    /// The valve-controlled cylinder of axis `axis` (0-based, `< A`).
    fn actuator(&self, axis: usize) -> &Actuator;

    /// Mass and static load each piston sees at rest at `positions` [m] at
    /// time `t` (the payload in effect then).
    fn axis_loads(&self, t: f64, positions: &[f64; A]) -> [AxisLoad; A];

    /// Stroke of each cylinder [m].
    fn strokes(&self) -> [f64; A] {
        std::array::from_fn(|i| self.actuator(i).cylinder.stroke)
    }

    /// Mid-stroke positions [m], the operating point of nominal designs.
    fn mid_stroke(&self) -> [f64; A] {
        self.strokes().map(|s| 0.5 * s)
    }
}

/// Something to do with a plant of any kind, generic over its state size:
/// the static dispatch over [`AnyPlant`].
pub trait PlantVisitor {
    /// What the visit returns.
    type Output;
    /// Called with the concrete plant.
    fn visit<P: Plant<N, A>, const N: usize, const A: usize>(self, plant: &P) -> Self::Output;
}

/// A plant of one of the built-in kinds. The one place that matches on the
/// plant kind: everything else goes through [`AnyPlant::visit`] or the
/// methods here.
#[derive(Debug, Clone, PartialEq)]
pub enum AnyPlant {
    /// The two-link arm with two cylinders.
    Robot(Box<Robot>),
    /// One cylinder on a mass.
    Actuator(Box<ActuatorOnMass>),
}

impl AnyPlant {
    /// Runs `visitor` on the concrete plant.
    pub fn visit<V: PlantVisitor>(&self, visitor: V) -> V::Output {
        match self {
            AnyPlant::Robot(r) => visitor.visit(r.as_ref()),
            AnyPlant::Actuator(a) => visitor.visit(a.as_ref()),
        }
    }

    /// Number of axes (valve-controlled cylinders).
    pub fn axes(&self) -> usize {
        match self {
            AnyPlant::Robot(_) => 2,
            AnyPlant::Actuator(_) => 1,
        }
    }

    /// The cylinder of axis `axis`.
    pub fn actuator(&self, axis: usize) -> &Actuator {
        match self {
            AnyPlant::Robot(r) => r.actuator(axis),
            AnyPlant::Actuator(a) => a.actuator(axis),
        }
    }

    /// The robot, when the plant is one.
    pub fn robot(&self) -> Option<&Robot> {
        match self {
            AnyPlant::Robot(r) => Some(r),
            AnyPlant::Actuator(_) => None,
        }
    }

    /// Payload steps `(t [s], added mass [kg])`; none on a single actuator.
    pub fn payload_steps(&self) -> &[(f64, f64)] {
        self.robot().map_or(&[], |r| r.payload.steps.as_slice())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::reference;

    #[test]
    fn a_robot_has_two_axes_and_its_payload_steps() {
        let mut robot = reference::robot();
        robot.payload.steps = vec![(6.0, 50.0)];
        let plant = AnyPlant::Robot(Box::new(robot));
        assert_eq!(plant.axes(), 2);
        assert_eq!(plant.payload_steps(), &[(6.0, 50.0)]);
        assert_eq!(plant.robot().map(|r| r.payload.initial_mass), Some(reference::PAYLOAD));
        assert_eq!(plant.actuator(1).cylinder.stroke, 0.12);
    }

    #[test]
    fn a_single_actuator_has_one_axis_and_no_payload() {
        let plant = AnyPlant::Actuator(Box::new(ActuatorOnMass::new(reference::actuator(0), 680.0, 0.0)));
        assert_eq!(plant.axes(), 1);
        assert!(plant.payload_steps().is_empty());
        assert!(plant.robot().is_none());
        assert_eq!(plant.actuator(0).cylinder.stroke, 0.25);
    }
}
