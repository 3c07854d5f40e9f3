//! The arms' keys: `[plant.arm]` of the two-link robot (docs/model.md
//! section 1.4) and of the three-link arm, and `[[plant.payload_steps]]`.

use hydroservo::error::{require_finite, require_in, short};
use hydroservo::plant::arm::ArmParams;
use hydroservo::plant::three_link::Link;
use hydroservo::plant::two_link::Payload;
use hydroservo::reference;

use super::keys::{DefaultValue::*, Key, MASS, MAX_MASS_KG, PAYLOAD, Range::*, TableSpec, si};
use super::table::{Table, bad};
use crate::error::{InputError, Res};

/// The reference robot's value.
const REFERENCE_ARM: super::keys::DefaultValue = Computed("the reference robot's");

/// The inertias of links 1 and 2, slender rods by default: both arms have them.
const FIRST_INERTIAS: &[Key] = &[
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
];

/// `[plant.arm]`.
pub const ARM: TableSpec = TableSpec {
    path: "plant.arm",
    defaults: None,
    doc: "the two-link arm of plant kind \"robot\" (docs/model.md section 1.4)",
    groups: &[
        &[
            Key::number("l1", si("m"), Positive, REFERENCE_ARM, "length l_1 of link 1"),
            Key::number("l2", si("m"), Positive, REFERENCE_ARM, "length l_2 of link 2"),
            Key::number("m1", si("kg"), MASS, REFERENCE_ARM, "mass m_1 of link 1"),
            Key::number("m2", si("kg"), MASS, REFERENCE_ARM, "mass m_2 of link 2"),
            Key::number("lc1", si("m"), Depends("in [0, l1]"), REFERENCE_ARM, "joint to centre of mass of link 1"),
            Key::number("lc2", si("m"), Depends("in [0, l2]"), REFERENCE_ARM, "joint to centre of mass of link 2"),
        ],
        FIRST_INERTIAS,
        &[
            Key::number("gravity", si("m/s^2"), NonNegative, REFERENCE_ARM, "gravity g"),
            Key::number(
                "payload",
                si("kg"),
                PAYLOAD,
                Si(reference::PAYLOAD),
                "payload at the tool centre point from t = 0",
            ),
        ],
    ],
};

/// `[[plant.payload_steps]]`.
pub const PAYLOAD_STEP: TableSpec = TableSpec {
    path: "plant.payload_steps",
    defaults: None,
    doc: "a step of the payload: mass added from a time on (any number)",
    groups: &[&[
        Key::number("time", si("s"), Depends("in [0, duration]"), Required, "time of the step"),
        Key::number(
            "mass",
            si("kg"),
            Closed(-MAX_MASS_KG, MAX_MASS_KG),
            Required,
            "mass added (negative removes), the payload staying >= 0",
        ),
    ]],
};

/// The three-link arm's value.
const THREE_LINK: super::keys::DefaultValue = Computed("the three-link arm's (docs/model.md section 12)");

/// `[plant.arm]` of the three-link arm.
pub const ARM3: TableSpec = TableSpec {
    path: "plant.arm",
    defaults: None,
    doc: "the three links of plant kind \"three-link\", joint 1 at the base (docs/model.md section 12)",
    groups: &[
        &[
            Key::number("l1", si("m"), Positive, THREE_LINK, "length of link 1"),
            Key::number("l2", si("m"), Positive, THREE_LINK, "length of link 2"),
            Key::number("l3", si("m"), Positive, THREE_LINK, "length of link 3"),
            Key::number("m1", si("kg"), MASS, THREE_LINK, "mass of link 1"),
            Key::number("m2", si("kg"), MASS, THREE_LINK, "mass of link 2"),
            Key::number("m3", si("kg"), MASS, THREE_LINK, "mass of link 3"),
            Key::number("lc1", si("m"), Depends("in [0, l1]"), Computed("l1 / 2"), "joint to centre of mass of link 1"),
            Key::number("lc2", si("m"), Depends("in [0, l2]"), Computed("l2 / 2"), "joint to centre of mass of link 2"),
            Key::number("lc3", si("m"), Depends("in [0, l3]"), Computed("l3 / 2"), "joint to centre of mass of link 3"),
        ],
        FIRST_INERTIAS,
        &[
            Key::number(
                "i3",
                si("kg m^2"),
                NonNegative,
                Computed("m3 l3^2 / 12"),
                "inertia of link 3 about its centre of mass",
            ),
            Key::number("gravity", si("m/s^2"), NonNegative, Si(9.81), "gravity g"),
            Key::number(
                "payload",
                si("kg"),
                PAYLOAD,
                Si(reference::THREE_LINK_PAYLOAD),
                "payload at the tip of link 3 from t = 0",
            ),
        ],
    ],
};

/// The two-link arm and its payload from `[plant.arm]` and
/// `[[plant.payload_steps]]` of the plant table `p`.
pub fn arm(p: &mut Table, duration: f64) -> Res<(ArmParams, Payload)> {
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
    let steps = payload_steps(p, initial_mass, duration)?;
    Ok((arm, Payload { initial_mass, steps }))
}

/// The steps of `[[plant.payload_steps]]` of the plant table `p`, the
/// payload `initial_mass` \[kg\] at t = 0 and never below 0.
fn payload_steps(p: &mut Table, initial_mass: f64, duration: f64) -> Res<Vec<(f64, f64)>> {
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
    Ok(steps)
}

/// The three-link arm's links, gravity and payload from `[plant.arm]` and
/// `[[plant.payload_steps]]` of the plant table `p`.
pub fn arm3(p: &mut Table, duration: f64) -> Res<([Link; 3], f64, Payload)> {
    let d = reference::three_links();
    let mut a = p.table("arm")?;
    let mut links = d;
    for (i, link) in links.iter_mut().enumerate() {
        let n = i + 1;
        link.length = a.number_or(&format!("l{n}"), d[i].length)?;
    }
    for (i, link) in links.iter_mut().enumerate() {
        link.mass = a.number_or(&format!("m{}", i + 1), d[i].mass)?;
    }
    for (i, link) in links.iter_mut().enumerate() {
        let n = i + 1;
        let l = link.length;
        link.centre =
            a.number_in(&format!("lc{n}"), 0.5 * l, 0.0, l, &format!("m (along link {n}: 0 to plant.arm.l{n})"))?;
    }
    for (i, link) in links.iter_mut().enumerate() {
        let n = i + 1;
        let (l, m) = (link.length, link.mass);
        if !a.has(&format!("i{n}")) && !(m * l * l / 12.0).is_finite() {
            return Err(bad(
                &a.key_name(&format!("l{n}")),
                l,
                format!("small enough that the default i{n} = m{n} l{n}^2 / 12 is finite; or give plant.arm.i{n}"),
            ));
        }
        link.inertia = a.number_or(&format!("i{n}"), m * l * l / 12.0)?;
    }
    let gravity = a.number("gravity")?;
    let initial_mass = a.number("payload")?;
    p.put_table("arm", a);
    let steps = payload_steps(p, initial_mass, duration)?;
    Ok((links, gravity, Payload { initial_mass, steps }))
}
