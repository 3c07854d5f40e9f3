//! `[axis.NAME.control.model]`: the controller's own estimates of its axis, not
//! the truth. Every key defaults to the nominal plant: the plant's own
//! cylinder, valve and supply, the mass and static load the axis sees with
//! every piston at mid stroke and the payload of t = 0.

use hydroservo::control::{AxisModel, SupplySource};
use hydroservo::plant::valve::Valve;

use super::super::hydraulics::{self, CYLINDER_GEOMETRY, SUPPLY, VALVE_FLOW};
use super::super::keys::{DefaultValue::*, Key, MASS, Range::*, TableSpec, si};
use super::super::table::{Table, bad};
use crate::error::Res;

/// `[axis.NAME.control.model]`.
pub const MODEL: TableSpec = TableSpec {
    path: "axis.NAME.control.model",
    defaults: Some("the nominal plant's"),
    doc: "the controller's model of its axis; every key defaults to the nominal plant's value",
    groups: &[
        &[
            Key::number(
                "mass",
                si("kg"),
                MASS,
                Computed("M_ii / r_i^2 at mid stroke (the robot), plant.mass (the actuator)"),
                "equivalent moving mass M^_eq",
            ),
            Key::number("viscous_friction", si("N s/m"), NonNegative, Computed("the plant's"), "viscous friction B^_t"),
            Key::number(
                "load_force",
                si("N"),
                Finite,
                Computed("g_i / r_i at mid stroke (the robot), the load and spring at mid stroke (the actuator)"),
                "static load F^_L, opposing extension when positive",
            ),
        ],
        CYLINDER_GEOMETRY,
        VALVE_FLOW,
        SUPPLY,
        &[Key::text(
            "supply_source",
            Text("measured"),
            "where the law takes p_S from: \"measured\" (the supply's pressure sensor, on a supply with a state of its own), \"model\" (supply_pressure_bar, always)",
        )],
    ],
};

/// The controller's model from table `t`: the nominal plant values unless
/// overridden.
pub fn model(t: &mut Table, nominal: &AxisModel) -> Res<AxisModel> {
    let cylinder = hydraulics::cylinder(t, &nominal.cylinder)?;
    let supply = hydraulics::supply(t, &nominal.supply)?;
    // The rated flow defaults to the nominal valve coefficient at the rated drop.
    let rated_drop = t.number_or("rated_drop_bar", nominal.valve.params.rated_drop)?;
    t.number_or("rated_flow_lpm", nominal.valve.k_v() * rated_drop.sqrt())?;
    let flow = hydraulics::valve_flow(t, &nominal.valve.params, &supply)?;
    Ok(AxisModel {
        cylinder,
        valve: Valve::new(flow),
        supply,
        mass: t.number_or("mass", nominal.mass)?,
        viscous: t.number_or("viscous_friction", nominal.viscous)?,
        load_force: t.number_or("load_force", nominal.load_force)?,
        supply_source: match t.text_or("supply_source", "measured").as_str() {
            "measured" => SupplySource::Measured,
            "model" => SupplySource::Model,
            other => {
                return Err(bad(&t.key_name("supply_source"), format!("{other:?}"), "one of \"measured\", \"model\""));
            }
        },
    })
}
