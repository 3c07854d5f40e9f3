//! `[plant]`: the mechanism the axes drive, each kind with its keys and how
//! its table, the axes' tables and the supply become the library's plant.
//!
//! - `robot`: the paper's two-link arm, exactly two axes;
//! - `three-link`: a three-link arm, exactly three axes;
//! - `masses`: a mass per axis (`[axis.NAME.load]`), 1 to 4 axes;
//! - `actuator`: one cylinder on a mass whose keys sit in `[plant]`, as
//!   the earlier single-actuator files have them.

use hydroservo::control::AxisModel;
use hydroservo::error::SimError;
use hydroservo::plant::AnyPlant;
use hydroservo::plant::actuator::Actuator;
use hydroservo::plant::assembly::Assembly;
use hydroservo::plant::kinds::MAX_MASS_AXES;
use hydroservo::plant::masses::{Body, Masses};
use hydroservo::plant::mechanism::Mechanism;
use hydroservo::plant::mount::MountParams;
use hydroservo::plant::supply::{ConstantSupply, PumpSupply};
use hydroservo::plant::three_link::ThreeLinkArm;
use hydroservo::plant::two_link::TwoLinkArm;
use hydroservo::reference;

use super::arms::{self, ARM, ARM3, PAYLOAD_STEP};
use super::hydraulics::{self, SUPPLY};
use super::keys::{DefaultValue::*, Key, KindSpec, Kinds, MASS, Range::*, TableSpec, si};
use super::supply::SupplyChoice;
use super::table::Table;
use crate::error::{InputError, Res};

/// The legacy names of the axes' tables, `[hss1]` and `[hss2]`.
pub const AXIS_NAMES: [&str; 2] = ["hss1", "hss2"];

/// Builds a plant from its `[plant]` table, the axes' tables with their
/// names, the supply and the run's duration \[s\].
pub type BuildPlant = fn(&mut Table, &mut [(String, Table)], &SupplyChoice, f64) -> Res<AnyPlant>;

/// How a plant kind is built.
#[derive(Debug, Clone, Copy)]
pub struct PlantKind {
    /// Its number of axes; `None` for any from 1 to [`MAX_MASS_AXES`].
    pub axes: Option<usize>,
    /// Whether its `[plant]` table holds a constant supply's pressures.
    pub legacy_supply: bool,
    /// Builds the plant from its `[plant]` table, the axes' tables (their
    /// names beside), the supply and the run's duration \[s\].
    pub build: BuildPlant,
    /// Names the plant's fields in an error by the file's keys (`joints[0]`
    /// is the first axis's table, `arm` is `plant.arm`), given the axes'
    /// tables (`hss1`, `axis.boom`).
    pub keys: fn(SimError, &[String]) -> SimError,
    /// The keys an axis's moving mass comes from, for messages (`AXIS` the
    /// axis's table).
    pub mass_from: &'static str,
}

/// `[axis.NAME.load]`: what a mass-per-axis plant's body is.
pub const LOAD: TableSpec = TableSpec {
    path: "axis.NAME.load",
    defaults: None,
    doc: "the body the axis moves, on a `masses` plant",
    groups: &[&[
        Key::number(
            "mass",
            si("kg"),
            MASS,
            Computed("HSS 1's equivalent mass on the reference robot at mid stroke"),
            "moving mass M_eq",
        ),
        Key::number("load_force", si("N"), Finite, Si(0.0), "constant load F_L, opposing extension when positive"),
        Key::number("spring_stiffness", si("N/m"), NonNegative, Si(0.0), "spring stiffness k_s, relaxed at x_p = 0"),
        Key::number(
            "spring_preload",
            si("N"),
            Finite,
            Si(0.0),
            "spring preload F_s0 at x_p = 0, opposing extension when positive",
        ),
    ]],
};

/// The plant kinds.
pub static PLANT_KINDS: Kinds<PlantKind> = Kinds {
    choose: Key::text("kind", Text("robot"), "the mechanism the cylinders drive"),
    what: "plant kind",
    kinds: &[
        KindSpec {
            name: "robot",
            spec: TableSpec {
                path: "plant",
                defaults: None,
                doc: "the reference robot: a two-link arm driven by two cylinders",
                groups: &[
                    SUPPLY,
                    &[
                        Key::table("arm", &ARM, "the arm's links"),
                        Key::tables("payload_steps", &PAYLOAD_STEP, "steps of the payload"),
                    ],
                ],
            },
            sub: None,
            resolve: PlantKind {
                axes: Some(2),
                legacy_supply: true,
                build: robot,
                keys: joint_keys,
                mass_from: "plant.arm: l1, l2, lc1, lc2, m1, m2, i1, i2, payload, and the mounts",
            },
        },
        KindSpec {
            name: "actuator",
            spec: TableSpec {
                path: "plant",
                defaults: None,
                doc: "one cylinder on a mass against a load and a spring, the mass's keys here",
                groups: &[
                    SUPPLY,
                    &[
                        Key::number(
                            "mass",
                            si("kg"),
                            MASS,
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
            resolve: PlantKind {
                axes: Some(1),
                legacy_supply: true,
                build: actuator,
                keys: actuator_keys,
                mass_from: "plant.mass",
            },
        },
        KindSpec {
            name: "masses",
            spec: TableSpec {
                path: "plant",
                defaults: None,
                doc: "a mass per axis, each in its [axis.NAME.load]; the axes meet only through the supply",
                groups: &[],
            },
            sub: None,
            resolve: PlantKind {
                axes: None,
                legacy_supply: false,
                build: masses,
                keys: body_keys,
                mass_from: "AXIS.load.mass",
            },
        },
        KindSpec {
            name: "three-link",
            spec: TableSpec {
                path: "plant",
                defaults: None,
                doc: "a three-link arm in a vertical plane, each joint driven by a cylinder",
                groups: &[&[
                    Key::table("arm", &ARM3, "the arm's links"),
                    Key::tables("payload_steps", &PAYLOAD_STEP, "steps of the payload"),
                ]],
            },
            sub: None,
            resolve: PlantKind {
                axes: Some(3),
                legacy_supply: false,
                build: three_link,
                keys: joint_keys,
                mass_from: "plant.arm: the links, payload and gravity, and the mounts",
            },
        },
    ],
};

/// An error's key renamed by `rename`.
fn renamed_key(e: SimError, rename: impl Fn(String) -> String) -> SimError {
    match e {
        SimError::InvalidParameter { key, value, allowed } => {
            SimError::InvalidParameter { key: rename(key), value, allowed }
        }
        other => other,
    }
}

/// The library's names of an assembly's parts by the file's keys: axis `i`
/// (`axes[i]`, `joints[i]`) is its table, `bodies[i]` is `body(i)`, the
/// arm is `[plant.arm]`.
fn file_keys(key: String, axes: &[String], body: impl Fn(usize) -> String) -> String {
    let mut key = key.replace("(from arm:", "(from plant.arm:");
    for (i, axis) in axes.iter().enumerate() {
        key = key.replace(&format!("axes[{i}]"), axis).replace(&format!("joints[{i}]"), axis);
        key = key.replace(&format!("bodies[{i}]"), &body(i));
    }
    key
}

/// An arm's fields by the file's keys.
fn joint_keys(e: SimError, axes: &[String]) -> SimError {
    renamed_key(e, |key| file_keys(key, axes, |i| axes[i].clone()))
}

/// The masses' fields by the file's keys: body `i` is `[axis.NAME.load]`.
fn body_keys(e: SimError, axes: &[String]) -> SimError {
    renamed_key(e, |key| file_keys(key, axes, |i| format!("{}.load", axes[i])))
}

/// The single actuator's body is `[plant]`.
fn actuator_keys(e: SimError, axes: &[String]) -> SimError {
    renamed_key(e, |key| file_keys(key, axes, |_| "plant".to_string()))
}

/// The tables of `axes`, as keys in messages begin.
fn paths(axes: &[(String, Table)]) -> Vec<String> {
    axes.iter().map(|(_, a)| a.path().to_string()).collect()
}

/// Each axis's actuator from its tables, on the nominal supply.
fn actuators(
    axes: &mut [(String, Table)],
    supply: &SupplyChoice,
    defaults: fn(usize) -> Actuator,
) -> Res<Vec<Actuator>> {
    let nominal = supply.nominal();
    axes.iter_mut().enumerate().map(|(i, (_, a))| hydraulics::actuator_from(a, &defaults(i), &nominal)).collect()
}

/// Each axis's mount, checked against its stroke.
fn mounts(
    axes: &mut [(String, Table)],
    actuators: &[Actuator],
    defaults: fn(usize) -> MountParams,
) -> Res<Vec<MountParams>> {
    axes.iter_mut()
        .enumerate()
        .map(|(i, (_, a))| {
            let m = hydraulics::mount(a, defaults(i))?;
            m.validate(actuators[i].cylinder.stroke).map_err(|e| e.within(&a.key_name("mount")))?;
            Ok(m)
        })
        .collect()
}

/// Refuses a `[axis.NAME.load]` on a plant whose mechanism is not a mass per axis.
fn no_load(axes: &mut [(String, Table)], kind: &str) -> Res<()> {
    for (_, a) in axes.iter_mut() {
        if a.has("load") {
            return Err(InputError::Message(format!(
                "{}: the {kind} plant's loads come from its mechanism; remove the [{}] section",
                a.key_name("load"),
                a.key_name("load")
            )));
        }
    }
    Ok(())
}

/// Refuses a `[axis.NAME.mount]` on a plant without mounts.
fn no_mount(axes: &mut [(String, Table)], kind: &str) -> Res<()> {
    for (_, a) in axes.iter_mut() {
        if a.has("mount") {
            return Err(InputError::Message(format!(
                "{}: the {kind} plant has no mount; remove the [{}] section",
                a.key_name("mount"),
                a.key_name("mount")
            )));
        }
    }
    Ok(())
}

/// The plant of mechanism `m`, `axes` and `supply`, as its variant: `N0`
/// states at constant supply, `NP` fed by a pump.
fn assemble<M: Mechanism<A>, const A: usize, const N0: usize, const NP: usize>(
    m: M,
    axes: Vec<Actuator>,
    supply: &SupplyChoice,
) -> Res<AnyPlant>
where
    AnyPlant: From<Assembly<M, ConstantSupply, A, N0>> + From<Assembly<M, PumpSupply, A, NP>>,
{
    let axes: [Actuator; A] = axes.try_into().map_err(|_| InputError::Message("the plant's axes".into()))?;
    Ok(match supply {
        SupplyChoice::Constant(s) => Assembly::<M, ConstantSupply, A, N0>::of(m, axes, ConstantSupply(*s))?.into(),
        SupplyChoice::Pump(p) => Assembly::<M, PumpSupply, A, NP>::of(m, axes, *p)?.into(),
    })
}

fn robot(p: &mut Table, axes: &mut [(String, Table)], supply: &SupplyChoice, duration: f64) -> Res<AnyPlant> {
    no_load(axes, "robot")?;
    let actuators = actuators(axes, supply, reference::actuator)?;
    let mounts = mounts(axes, &actuators, reference::mount)?;
    let (arm, payload) = arms::arm(p, duration)?;
    let names = paths(axes);
    let arm = TwoLinkArm::new(arm, payload, [mounts[0], mounts[1]]);
    assemble::<TwoLinkArm, 2, 12, 14>(arm, actuators, supply).map_err(|e| map_invalid(e, |e| joint_keys(e, &names)))
}

fn three_link(p: &mut Table, axes: &mut [(String, Table)], supply: &SupplyChoice, duration: f64) -> Res<AnyPlant> {
    no_load(axes, "three-link")?;
    let actuators = actuators(axes, supply, reference::three_link_actuator)?;
    let mounts = mounts(axes, &actuators, reference::three_link_mount)?;
    let (links, gravity, payload) = arms::arm3(p, duration)?;
    let names = paths(axes);
    let arm = ThreeLinkArm::new(links, gravity, payload, [mounts[0], mounts[1], mounts[2]]);
    assemble::<ThreeLinkArm, 3, 18, 20>(arm, actuators, supply).map_err(|e| map_invalid(e, |e| joint_keys(e, &names)))
}

/// HSS 1's equivalent mass on the reference robot at mid stroke \[kg\].
fn default_mass() -> f64 {
    AxisModel::nominal_models(&reference::robot())[0].mass
}

fn masses(_p: &mut Table, axes: &mut [(String, Table)], supply: &SupplyChoice, _duration: f64) -> Res<AnyPlant> {
    no_mount(axes, "masses")?;
    let actuators = actuators(axes, supply, |i| reference::actuator(i.min(1)))?;
    let mut bodies = Vec::new();
    for (_, a) in axes.iter_mut() {
        let mut t = a.table("load")?;
        bodies.push(Body {
            mass: t.number_or("mass", default_mass())?,
            load_force: t.number("load_force")?,
            spring_stiffness: t.number("spring_stiffness")?,
            spring_preload: t.number("spring_preload")?,
        });
        a.put_table("load", t);
    }
    let names = paths(axes);
    macro_rules! of {
        ($a:literal, $n0:literal, $np:literal) => {
            assemble::<Masses<$a>, $a, $n0, $np>(
                Masses { bodies: bodies.try_into().expect("one body per axis") },
                actuators,
                supply,
            )
            .map_err(|e| map_invalid(e, |e| body_keys(e, &names)))
        };
    }
    match axes.len() {
        1 => of!(1, 6, 8),
        2 => of!(2, 12, 14),
        3 => of!(3, 18, 20),
        4 => of!(4, 24, 26),
        n => Err(InputError::Message(format!("the masses plant has {n} axes: it takes 1 to {MAX_MASS_AXES}"))),
    }
}

fn actuator(p: &mut Table, axes: &mut [(String, Table)], supply: &SupplyChoice, _duration: f64) -> Res<AnyPlant> {
    let actuators = actuators(axes, supply, reference::actuator)?;
    no_mount(axes, "actuator")?;
    no_load(axes, "actuator")?;
    let body = Body {
        mass: p.number_or("mass", default_mass())?,
        load_force: p.number("load_force")?,
        spring_stiffness: p.number("spring_stiffness")?,
        spring_preload: p.number("spring_preload")?,
    };
    let names = paths(axes);
    assemble::<Masses<1>, 1, 6, 8>(Masses { bodies: [body] }, actuators, supply)
        .map_err(|e| map_invalid(e, |e| actuator_keys(e, &names)))
}

/// An input error with its invalid parameter renamed by `f`.
fn map_invalid(e: InputError, f: impl Fn(SimError) -> SimError) -> InputError {
    match e {
        InputError::Invalid(e) => InputError::Invalid(f(e)),
        other => other,
    }
}
