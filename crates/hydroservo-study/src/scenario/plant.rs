//! `[plant]`: the plant kinds, each with its keys and how its table and
//! the axes' tables become the library's plant. `robot` is the paper's
//! two-link arm with two cylinders, `actuator` one cylinder on a mass.

use hydroservo::control::AxisModel;
use hydroservo::error::{SimError, require_finite, require_in, short};
use hydroservo::plant::AnyPlant;
use hydroservo::plant::actuator::ActuatorOnMass;
use hydroservo::plant::arm::ArmParams;
use hydroservo::plant::robot::{Payload, Robot};
use hydroservo::reference;

use super::hydraulics::{self, SUPPLY};
use super::keys::{DefaultValue::*, Key, KindSpec, Kinds, Range::*, TableSpec, si};
use super::table::{Table, bad};
use crate::error::{InputError, Res};

/// The names of the axes' tables, in the plant's order.
pub const AXIS_NAMES: [&str; 2] = ["hss1", "hss2"];

/// How a plant kind is built: its number of axes, and the plant from its
/// `[plant]` table, the axes' tables and the run's duration \[s\].
#[derive(Debug, Clone, Copy)]
pub struct PlantKind {
    /// Cylinders, one table `[hssN]` each.
    pub axes: usize,
    /// Builds the plant.
    pub build: fn(&mut Table, &mut [Table], f64) -> Res<AnyPlant>,
    /// Names the plant's fields in an error by the file's keys
    /// (`joints[0]` is `hss1`, `arm` is `plant.arm`).
    pub keys: fn(SimError) -> SimError,
}

/// The robot's fields by the file's keys: joint `i` is axis `hss{i+1}`,
/// the arm is `[plant.arm]`.
fn robot_keys(e: SimError) -> SimError {
    match e {
        SimError::InvalidParameter { key, value, allowed } => {
            let mut key = key.replace("(from arm:", "(from plant.arm:");
            for (i, name) in AXIS_NAMES.iter().enumerate() {
                key = key.replace(&format!("joints[{i}]"), name);
            }
            SimError::InvalidParameter { key, value, allowed }
        }
        other => other,
    }
}

/// The reference robot's value.
const REFERENCE_ARM: super::keys::DefaultValue = Computed("the reference robot's");

/// `[plant.arm]`.
pub const ARM: TableSpec = TableSpec {
    path: "plant.arm",
    defaults: None,
    doc: "the two-link arm (docs/model.md section 1.4)",
    groups: &[&[
        Key::number("l1", si("m"), Positive, REFERENCE_ARM, "length l_1 of link 1"),
        Key::number("l2", si("m"), Positive, REFERENCE_ARM, "length l_2 of link 2"),
        Key::number("m1", si("kg"), Positive, REFERENCE_ARM, "mass m_1 of link 1"),
        Key::number("m2", si("kg"), Positive, REFERENCE_ARM, "mass m_2 of link 2"),
        Key::number("lc1", si("m"), Depends("in [0, l1]"), REFERENCE_ARM, "joint to centre of mass of link 1"),
        Key::number("lc2", si("m"), Depends("in [0, l2]"), REFERENCE_ARM, "joint to centre of mass of link 2"),
        Key::number(
            "i1",
            si("kg m^2"),
            NonNegative,
            Computed("m1 l1^2 / 12"),
            "inertia of link 1 about its centre of mass",
        ),
        Key::number(
            "i2",
            si("kg m^2"),
            NonNegative,
            Computed("m2 l2^2 / 12"),
            "inertia of link 2 about its centre of mass",
        ),
        Key::number("gravity", si("m/s^2"), NonNegative, REFERENCE_ARM, "gravity g"),
        Key::number(
            "payload",
            si("kg"),
            NonNegative,
            Si(reference::PAYLOAD),
            "payload at the tool centre point from t = 0",
        ),
    ]],
};

/// `[[plant.payload_steps]]`.
pub const PAYLOAD_STEP: TableSpec = TableSpec {
    path: "plant.payload_steps",
    defaults: None,
    doc: "a step of the payload: mass added from a time on (any number)",
    groups: &[&[
        Key::number("time", si("s"), Depends("in [0, duration]"), Required, "time of the step"),
        Key::number("mass", si("kg"), Finite, Required, "mass added (negative removes), the payload staying >= 0"),
    ]],
};

/// The plant kinds.
pub static PLANT_KINDS: Kinds<PlantKind> = Kinds {
    choose: Key::text("kind", Text("robot"), "the plant: the two-link arm or one cylinder on a mass"),
    what: "plant kind",
    kinds: &[
        KindSpec {
            name: "robot",
            spec: TableSpec {
                path: "plant",
                defaults: None,
                doc: "the reference robot: a two-link arm driven by two cylinders, hss1 and hss2",
                groups: &[
                    SUPPLY,
                    &[
                        Key::table("arm", &ARM, "the arm's links"),
                        Key::tables("payload_steps", &PAYLOAD_STEP, "steps of the payload"),
                    ],
                ],
            },
            sub: None,
            resolve: PlantKind { axes: 2, build: robot, keys: robot_keys },
        },
        KindSpec {
            name: "actuator",
            spec: TableSpec {
                path: "plant",
                defaults: None,
                doc: "one cylinder, hss1, on a mass against a load and a spring",
                groups: &[
                    SUPPLY,
                    &[
                        Key::number(
                            "mass",
                            si("kg"),
                            Positive,
                            Computed("HSS 1's equivalent mass on the reference robot at mid stroke"),
                            "moving mass M_eq",
                        ),
                        Key::number(
                            "load_force",
                            si("N"),
                            Finite,
                            Si(0.0),
                            "constant load F_L, opposing extension when positive",
                        ),
                        Key::number(
                            "spring_stiffness",
                            si("N/m"),
                            NonNegative,
                            Si(0.0),
                            "spring stiffness k_s, relaxed at x_p = 0",
                        ),
                        Key::number(
                            "spring_preload",
                            si("N"),
                            Finite,
                            Si(0.0),
                            "spring preload F_s0 at x_p = 0, opposing extension when positive",
                        ),
                    ],
                ],
            },
            sub: None,
            resolve: PlantKind { axes: 1, build: actuator, keys: |e| e.within("plant") },
        },
    ],
};

fn robot(p: &mut Table, axes: &mut [Table], duration: f64) -> Res<AnyPlant> {
    let supply = hydraulics::supply(p, &reference::supply())?;
    let mut joints = Vec::new();
    for (i, a) in axes.iter_mut().enumerate() {
        let actuator = hydraulics::actuator(a, i, supply)?;
        let mount = hydraulics::mount(a, i)?;
        mount.validate(actuator.cylinder.stroke).map_err(|e| e.within(&a.key_name("mount")))?;
        joints.push((mount, actuator));
    }
    let (arm, payload) = arm(p, duration)?;
    let [j1, j2]: [_; 2] = joints.try_into().expect("the robot has two joints");
    Ok(AnyPlant::Robot(Box::new(Robot::new(arm, payload, [j1, j2]).map_err(robot_keys)?)))
}

fn actuator(p: &mut Table, axes: &mut [Table], _duration: f64) -> Res<AnyPlant> {
    let supply = hydraulics::supply(p, &reference::supply())?;
    let axis = &mut axes[0];
    let actuator = hydraulics::actuator(axis, 0, supply)?;
    if axis.has("mount") {
        return Err(InputError::Message(format!(
            "{}: the actuator plant has no mount; remove the [{}] section",
            axis.key_name("mount"),
            axis.key_name("mount")
        )));
    }
    // HSS 1's equivalent mass on the reference robot at mid stroke.
    let default_mass = AxisModel::nominal_models(&reference::robot())[0].mass;
    let plant = ActuatorOnMass {
        actuator,
        mass: p.number_or("mass", default_mass)?,
        load_force: p.number("load_force")?,
        spring_stiffness: p.number("spring_stiffness")?,
        spring_preload: p.number("spring_preload")?,
    };
    Ok(AnyPlant::Actuator(Box::new(plant)))
}

fn arm(p: &mut Table, duration: f64) -> Res<(ArmParams, Payload)> {
    let d = reference::arm();
    let mut a = p.table("arm")?;
    let l1 = a.number_or("l1", d.l1)?;
    let l2 = a.number_or("l2", d.l2)?;
    let m1 = a.number_or("m1", d.m1)?;
    let m2 = a.number_or("m2", d.m2)?;
    // The default inertias are those of slender rods, m l^2 / 12: when one
    // overflows, the keys to change are the length and the mass.
    for (i, (l, m), key) in [(1, (l1, m1), "i1"), (2, (l2, m2), "i2")] {
        if !a.has(key) && !(m * l * l / 12.0).is_finite() {
            return Err(bad(
                &a.key_name(&format!("l{i}")),
                l,
                format!(
                    "small enough that the default i{i} = m{i} l{i}^2 / 12 is finite (m{i} = {} kg); or give plant.arm.i{i}",
                    short(m)
                ),
            ));
        }
    }
    let arm = ArmParams {
        l1,
        l2,
        m1,
        m2,
        lc1: a.number_in("lc1", d.lc1, 0.0, l1, "m (along link 1: 0 to plant.arm.l1)")?,
        lc2: a.number_in("lc2", d.lc2, 0.0, l2, "m (along link 2: 0 to plant.arm.l2)")?,
        i1: a.number_or("i1", m1 * l1 * l1 / 12.0)?,
        i2: a.number_or("i2", m2 * l2 * l2 / 12.0)?,
        gravity: a.number_or("gravity", d.gravity)?,
    };
    let initial_mass = a.number("payload")?;
    p.put_table("arm", a);
    let mut steps = Vec::new();
    let mut total = initial_mass;
    let mut tables = p.tables("payload_steps")?;
    for s in &mut tables {
        let key = s.path().to_string();
        let time = s
            .optional_number("time")?
            .ok_or_else(|| InputError::Message(format!("{key}.time is missing (the time of the step, s)")))?;
        let mass = s
            .optional_number("mass")?
            .ok_or_else(|| InputError::Message(format!("{key}.mass is missing (the mass added, kg)")))?;
        require_in(&format!("{key}.time"), time, 0.0, duration, "s (the run)")?;
        total += require_finite(&format!("{key}.mass"), mass, "kg")?;
        if total < 0.0 {
            return Err(bad(
                &format!("{key}.mass"),
                mass,
                format!(">= {} kg, so that the payload stays >= 0", mass - total),
            ));
        }
        steps.push((time, mass));
    }
    p.put_tables("payload_steps", tables);
    Ok((arm, Payload { initial_mass, steps }))
}
