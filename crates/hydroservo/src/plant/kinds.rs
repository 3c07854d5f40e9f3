//! The built-in plant kinds: the one place that matches on the kind.

use super::actuator::{Actuator, ActuatorOnMass};
use super::robot::Robot;
use super::traits::{Plant, PlantVisitor};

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
