//! The built-in plants: every assembly of a mechanism, a number of axes and
//! a supply that the simulator is compiled for, and the one `match` on them.
//!
//! Each is a concrete type with a fixed state size, so the inner loop is
//! static and allocation-free: a mass per axis for 1 to [`MAX_MASS_AXES`]
//! axes, the two-link arm, the three-link arm, each fed at constant
//! pressure or by a pump.

use super::actuator::Actuator;
use super::assembly::Assembly;
use super::masses::Masses;
use super::supply::{ConstantSupply, PumpSupply, Supply};
use super::three_link::ThreeLinkArm;
use super::traits::{Plant, PlantVisitor};
use super::two_link::TwoLinkArm;

/// Most axes on masses that a plant can have (each count is compiled once).
pub const MAX_MASS_AXES: usize = 4;

/// Declares [`AnyPlant`], one variant per assembly, and its dispatch.
macro_rules! plants {
    ($($variant:ident($mechanism:ty, $supply:ty, $axes:literal, $states:literal): $doc:literal),* $(,)?) => {
        /// A plant of one of the built-in assemblies. Everything else goes
        /// through [`AnyPlant::visit`] or the methods here.
        #[derive(Debug, Clone, PartialEq)]
        pub enum AnyPlant {
            $(
                #[doc = $doc]
                $variant(Box<Assembly<$mechanism, $supply, $axes, $states>>),
            )*
        }

        $(impl From<Assembly<$mechanism, $supply, $axes, $states>> for AnyPlant {
            fn from(p: Assembly<$mechanism, $supply, $axes, $states>) -> Self {
                AnyPlant::$variant(Box::new(p))
            }
        })*

        impl AnyPlant {
            /// Runs `visitor` on the concrete plant.
            pub fn visit<V: PlantVisitor>(&self, visitor: V) -> V::Output {
                match self { $(AnyPlant::$variant(p) => visitor.visit(p.as_ref()),)* }
            }

            /// Number of axes (valve-controlled cylinders).
            pub fn axes(&self) -> usize {
                match self { $(AnyPlant::$variant(_) => $axes,)* }
            }

            /// The cylinder of axis `axis`.
            pub fn actuator(&self, axis: usize) -> &Actuator {
                match self { $(AnyPlant::$variant(p) => p.actuator(axis),)* }
            }

            /// Payload steps `(t [s], added mass [kg])`; none without a payload.
            pub fn payload_steps(&self) -> &[(f64, f64)] {
                match self { $(AnyPlant::$variant(p) => p.payload_steps(),)* }
            }

            /// The supply pressures a design assumes.
            pub fn nominal_supply(&self) -> Supply {
                match self { $(AnyPlant::$variant(p) => p.nominal_supply(),)* }
            }

            /// Whether the supply has a state of its own (a pump).
            pub fn supply_has_state(&self) -> bool {
                match self { $(AnyPlant::$variant(p) => !p.supply_states().is_empty(),)* }
            }
        }
    };
}

plants! {
    Mass1(Masses<1>, ConstantSupply, 1, 6): "One cylinder on a mass, constant supply.",
    Mass2(Masses<2>, ConstantSupply, 2, 12): "Two cylinders on masses, constant supply.",
    Mass3(Masses<3>, ConstantSupply, 3, 18): "Three cylinders on masses, constant supply.",
    Mass4(Masses<4>, ConstantSupply, 4, 24): "Four cylinders on masses, constant supply.",
    Mass1Pump(Masses<1>, PumpSupply, 1, 8): "One cylinder on a mass, fed by a pump.",
    Mass2Pump(Masses<2>, PumpSupply, 2, 14): "Two cylinders on masses, fed by a pump.",
    Mass3Pump(Masses<3>, PumpSupply, 3, 20): "Three cylinders on masses, fed by a pump.",
    Mass4Pump(Masses<4>, PumpSupply, 4, 26): "Four cylinders on masses, fed by a pump.",
    Robot(TwoLinkArm, ConstantSupply, 2, 12): "The two-link arm with two cylinders, constant supply.",
    RobotPump(TwoLinkArm, PumpSupply, 2, 14): "The two-link arm, fed by a pump.",
    ThreeLink(ThreeLinkArm, ConstantSupply, 3, 18): "The three-link arm with three cylinders, constant supply.",
    ThreeLinkPump(ThreeLinkArm, PumpSupply, 3, 20): "The three-link arm, fed by a pump.",
}

impl AnyPlant {
    /// The two-link robot at constant supply, when the plant is one.
    pub fn robot(&self) -> Option<&Assembly<TwoLinkArm, ConstantSupply, 2, 12>> {
        match self {
            AnyPlant::Robot(r) => Some(r),
            _ => None,
        }
    }

    /// The two-link arm, whatever its supply.
    pub fn two_link_arm(&self) -> Option<&TwoLinkArm> {
        match self {
            AnyPlant::Robot(r) => Some(&r.mechanism),
            AnyPlant::RobotPump(r) => Some(&r.mechanism),
            _ => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plant::assembly::ActuatorOnMass;
    use crate::reference;

    #[test]
    fn a_robot_has_two_axes_and_its_payload_steps() {
        let mut robot = reference::robot();
        robot.mechanism.payload.steps = vec![(6.0, 50.0)];
        let plant = AnyPlant::from(robot);
        assert_eq!(plant.axes(), 2);
        assert_eq!(plant.payload_steps(), &[(6.0, 50.0)]);
        assert_eq!(plant.robot().map(|r| r.mechanism.payload.initial_mass), Some(reference::PAYLOAD));
        assert_eq!(plant.actuator(1).cylinder.stroke, 0.12);
        assert!(!plant.supply_has_state());
    }

    #[test]
    fn a_single_actuator_has_one_axis_and_no_payload() {
        let plant = AnyPlant::from(ActuatorOnMass::new(reference::actuator(0), 680.0, 0.0));
        assert_eq!(plant.axes(), 1);
        assert!(plant.payload_steps().is_empty());
        assert!(plant.robot().is_none());
        assert_eq!(plant.actuator(0).cylinder.stroke, 0.25);
    }
}
