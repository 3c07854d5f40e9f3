//! The controller's own model of one axis: its estimates, not the truth.
//!
//! A copy made when the controller is designed; nothing links it to the
//! plant afterwards. Its nominal values are those of the plant's cylinder,
//! valve and supply, with the equivalent mass `M_eq = M_ii / r_i^2` and the
//! static load `F_L = g_i / r_i` that the axis sees with every piston at mid
//! stroke and the payload of t = 0.

use crate::plant::actuator::Actuator;
use crate::plant::cylinder::CylinderParams;
use crate::plant::supply::Supply;
use crate::plant::valve::Valve;
use crate::plant::{AxisLoad, Plant};

/// Where a law takes the supply pressure p_S from: the measured one where
/// the supply has a sensor (the default), or the model's constant.
pub use hydroservo_control::SupplySource;

/// The controller's model of one axis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AxisModel {
    /// Cylinder geometry, bulk modulus and leakage, as the controller believes them.
    pub cylinder: CylinderParams,
    /// The valve's flow law as the controller believes it (its spool
    /// dynamics, if any, are not used by the laws).
    pub valve: Valve,
    /// Supply and tank pressures.
    pub supply: Supply,
    /// Equivalent moving mass M^_eq \[kg\].
    pub mass: f64,
    /// Viscous friction B^_t \[N s/m\].
    pub viscous: f64,
    /// Static load F^_L \[N\] (positive opposes extension).
    pub load_force: f64,
    /// Where the law takes p_S from.
    pub supply_source: SupplySource,
}

impl AxisModel {
    /// The nominal model of `actuator` fed by `supply`, carrying `load`.
    pub fn nominal(actuator: &Actuator, supply: Supply, load: AxisLoad) -> Self {
        AxisModel {
            cylinder: actuator.cylinder,
            valve: actuator.valve,
            supply,
            mass: load.mass,
            viscous: actuator.friction.viscous,
            load_force: load.force,
            supply_source: SupplySource::Measured,
        }
    }

    /// The nominal models of every axis of `plant`: all pistons at mid
    /// stroke, the payload of t = 0.
    pub fn nominal_models<P: Plant<N, A>, const N: usize, const A: usize>(plant: &P) -> [AxisModel; A] {
        let loads = plant.axis_loads(0.0, &plant.mid_stroke());
        let supply = plant.nominal_supply();
        std::array::from_fn(|i| AxisModel::nominal(plant.actuator(i), supply, loads[i]))
    }

    /// The valve as the law's target form sees it.
    #[inline]
    pub fn target_valve(&self) -> hydroservo_control::valve::ValveModel {
        self.valve.controller_model()
    }

    /// Supply minus tank pressure `p_S - p_T` \[Pa\].
    #[inline]
    pub fn pressure_span(&self) -> f64 {
        self.supply.supply_pressure - self.supply.tank_pressure
    }
}
