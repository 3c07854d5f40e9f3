//! The hydraulic keys of an axis: the cylinder (`[axis.NAME.cylinder]`), the
//! valve (`[axis.NAME.valve]`), the supply, and the mount on the arm
//! (`[axis.NAME.mount]`). The cylinder's geometry, the valve's flow law and the
//! supply are groups that the controller's model (`[axis.NAME.control.model]`)
//! shares.

use hydroservo::math::BAR;
use hydroservo::plant::actuator::Actuator;
use hydroservo::plant::cylinder::CylinderParams;
use hydroservo::plant::cylinder::{Cavitation, CavitationModel};
use hydroservo::plant::friction::{EndStopParams, FrictionParams};
use hydroservo::plant::mount::MountParams;
use hydroservo::plant::supply::Supply;
use hydroservo::plant::valve::{SpoolParams, Valve, ValveParams};

use super::keys::{DefaultValue::*, IN_BAR, IN_HZ_AS_RAD, IN_LPM, Key, Range::*, TableSpec, si};
use super::table::{Table, bad};
use crate::error::{InputError, Res};

/// The reference axis's value, for a key that has one per axis: the paper
/// robot's HSS 1 and 2 (later axes of a masses plant take HSS 2's), the
/// three-link arm's on that plant.
const REFERENCE_AXIS: super::keys::DefaultValue =
    Computed("the reference robot's (the three-link arm's on that plant)");

/// The shortest stroke a cylinder may have \[m\].
pub const MIN_STROKE_M: f64 = 1e-3;
/// The longest \[m\].
pub const MAX_STROKE_M: f64 = 100.0;
/// The smallest rod-side annulus as a fraction of the bore's area: below
/// it the rod is as thick as the bore, chamber B holds next to no oil and
/// its pressure rises without bound for the least flow (a real rod leaves
/// a wall and a seal groove, several per cent of the area).
pub const MIN_ANNULUS_FRACTION: f64 = 0.01;

/// The cylinder's geometry and fluid: the piston areas in one of three
/// forms, the stroke, the dead volumes, the bulk modulus and the leakage.
pub const CYLINDER_GEOMETRY: &[Key] = &[
    Key::number(
        "piston_area",
        si("m^2"),
        Positive,
        REFERENCE_AXIS,
        "piston area A_p of a double-rod cylinder (or area_a and area_b, or bore_diameter and rod_diameter)",
    ),
    Key::number("area_a", si("m^2"), Positive, Absent("piston_area"), "cap-side piston area A_A, given with area_b"),
    Key::number(
        "area_b",
        si("m^2"),
        Positive,
        Absent("piston_area"),
        "rod-side annulus area A_B, given with area_a: at most area_a, at least 1 % of it",
    ),
    Key::number("bore_diameter", si("m"), Positive, Absent("piston_area"), "bore D: A_A = pi D^2 / 4"),
    Key::number(
        "rod_diameter",
        si("m"),
        NonNegative,
        Absent("piston_area"),
        "rod d, thin enough that A_B = pi (D^2 - d^2) / 4 is at least 1 % of A_A",
    ),
    // From a 1 mm micro-positioner to a 100 m ship-lift ram: a shorter
    // stroke is a unit slip (mm for m), and it leaves the end stops, the
    // reference and the sensors' resolution nothing to work in.
    Key::number(
        "stroke",
        si("m"),
        Closed(MIN_STROKE_M, MAX_STROKE_M),
        REFERENCE_AXIS,
        "stroke S, x_p from 0 (retracted) to S",
    ),
    Key::number(
        "dead_volume_a",
        si("m^3"),
        Positive,
        REFERENCE_AXIS,
        "dead volume V_A0 of chamber A at x_p = 0, hoses included",
    ),
    Key::number("dead_volume_b", si("m^3"), Positive, REFERENCE_AXIS, "dead volume V_B0 of chamber B at x_p = S"),
    Key::number("bulk_modulus", si("Pa"), Positive, REFERENCE_AXIS, "effective bulk modulus beta of the oil"),
    Key::number(
        "leakage",
        si("m^3/(s Pa)"),
        NonNegative,
        REFERENCE_AXIS,
        "internal leakage coefficient C_L, A to B per p_L",
    ),
];

/// What the chambers do at low pressure (docs/model.md section 11).
const CAVITATION: &[Key] = &[
    Key::text(
        "cavitation",
        Text("deficit"),
        "\"deficit\": a chamber at the floor keeps its gas until the oil has refilled it; \"soft\": the earlier softened bulk modulus below 10 bar",
    ),
    Key::number(
        "cavitation_pressure_bar",
        IN_BAR,
        NonNegative,
        Si(0.0),
        "cavitation floor p_f, absolute: the chambers hold no lower pressure",
    ),
    Key::number(
        "air_fraction",
        si(""),
        Depends("in [0, 0.5)"),
        Si(0.0),
        "free air at atmospheric pressure per volume of oil, softening it isothermally",
    ),
];

/// Friction and end stops of the cylinder.
const FRICTION_AND_STOPS: &[Key] = &[
    Key::number("viscous_friction", si("N s/m"), NonNegative, REFERENCE_AXIS, "viscous friction B_t"),
    Key::number("coulomb_friction", si("N"), NonNegative, Si(0.0), "Coulomb friction F_c0"),
    Key::number("coulomb_velocity", si("m/s"), Positive, Si(1e-3), "velocity v_s of the tanh smoothing of F_c"),
    Key::number("end_stop_stiffness", si("N/m"), Positive, Si(1e8), "stiffness of the end stops at 0 and S"),
    Key::number(
        "end_stop_damping",
        si("N s/m"),
        NonNegative,
        Si(2e5),
        "damping of the end stops (they push, never pull)",
    ),
];

/// The valve's flow law (paper Eq. 2, corrected, with lap).
pub const VALVE_FLOW: &[Key] = &[
    Key::number(
        "rated_flow_lpm",
        IN_LPM,
        Positive,
        REFERENCE_AXIS,
        "rated flow Q_N at full opening and rated_drop_bar per land",
    ),
    Key::number(
        "rated_drop_bar",
        IN_BAR,
        Positive,
        Si(35.0 * BAR),
        "rated pressure drop per land dp_N (a data sheet's 70 bar total valve drop is 35 bar per land)",
    ),
    Key::number(
        "transition_pressure_bar",
        IN_BAR,
        Positive,
        Si(BAR),
        "laminar transition dp_tr, below p_S - p_T: the flow law is linear in dp below it",
    ),
    Key::number(
        "lap",
        si(""),
        Depends("in (-0.5, 0.5)"),
        Si(0.0),
        "lap as a fraction of spool travel: > 0 overlap, < 0 underlap",
    ),
];

/// The valve's spool.
const SPOOL: &[Key] = &[
    Key::flag("spool_dynamics", false, "second-order spool dynamics (else the spool follows its command at once)"),
    Key::number(
        "spool_frequency_hz",
        IN_HZ_AS_RAD,
        Positive,
        Si(std::f64::consts::TAU * 100.0),
        "spool natural frequency w_v",
    ),
    Key::number("spool_damping", si(""), Positive, Si(0.7), "spool damping ratio zeta_v"),
];

/// Supply and tank pressures.
pub const SUPPLY: &[Key] = &[
    Key::number(
        "supply_pressure_bar",
        IN_BAR,
        Positive,
        Si(120.0 * BAR),
        "supply pressure p_S, absolute, above tank_pressure_bar",
    ),
    Key::number("tank_pressure_bar", IN_BAR, NonNegative, Si(BAR), "tank pressure p_T (the return), absolute"),
];

/// `[axis.NAME.cylinder]`.
pub const CYLINDER: TableSpec = TableSpec {
    path: "axis.NAME.cylinder",
    defaults: None,
    doc: "the cylinder: geometry, fluid, friction and end stops",
    groups: &[CYLINDER_GEOMETRY, FRICTION_AND_STOPS, CAVITATION],
};

/// `[axis.NAME.valve]`.
pub const VALVE: TableSpec = TableSpec {
    path: "axis.NAME.valve",
    defaults: None,
    doc: "the servo valve: flow law, lap and spool",
    groups: &[VALVE_FLOW, SPOOL],
};

/// `[axis.NAME.mount]` (the arms).
pub const MOUNT: TableSpec = TableSpec {
    path: "axis.NAME.mount",
    defaults: None,
    doc: "the cylinder's mount on the arm's joint (robot and three-link)",
    groups: &[&[
        Key::number("a", si("m"), Positive, REFERENCE_AXIS, "distance a from the joint to the cylinder's pin"),
        Key::number("b", si("m"), Positive, REFERENCE_AXIS, "distance b from the joint to the rod's pin"),
        Key::number("phi_deg", si("deg"), Closed(-180.0, 180.0), REFERENCE_AXIS, "mounting angle phi"),
        Key::number("l_min", si("m"), Positive, REFERENCE_AXIS, "pin distance L_min at x_p = 0"),
    ]],
};

/// Supply and tank pressures of table `t`, `d` when absent.
pub fn supply(t: &mut Table, d: &Supply) -> Res<Supply> {
    let ps = t.number_or("supply_pressure_bar", d.supply_pressure)?;
    let pt = t.number_or("tank_pressure_bar", d.tank_pressure)?;
    if ps <= pt {
        return Err(t.bad(
            "supply_pressure_bar",
            ps / BAR,
            format!("> {} = {}", t.key_name("tank_pressure_bar"), t.shown("tank_pressure_bar", pt / BAR)),
        ));
    }
    Ok(Supply { supply_pressure: ps, tank_pressure: pt })
}

/// The cylinder geometry of table `t`, `d` for what it leaves out. The
/// areas take one of three forms: `piston_area` (double rod), `area_a` and
/// `area_b`, or `bore_diameter` and `rod_diameter`; with none, the form of
/// `d` is written out.
pub fn cylinder(t: &mut Table, d: &CylinderParams) -> Res<CylinderParams> {
    let (piston, a, b, bore, rod) =
        (t.has("piston_area"), t.has("area_a"), t.has("area_b"), t.has("bore_diameter"), t.has("rod_diameter"));
    let forms =
        [(piston, "piston_area"), (a || b, "area_a and area_b"), (bore || rod, "bore_diameter and rod_diameter")];
    let given: Vec<&str> = forms.iter().filter(|f| f.0).map(|f| f.1).collect();
    if given.len() > 1 {
        return Err(InputError::Message(format!(
            "{}: {} given together; the piston areas take one form: piston_area (double rod), \
             area_a and area_b, or bore_diameter and rod_diameter",
            t.path(),
            given.iter().map(|g| t.key_name(g)).collect::<Vec<_>>().join(" and ")
        )));
    }
    let (area_a, area_b) = if bore || rod {
        if !(bore && rod) {
            return Err(InputError::Message(format!(
                "{}: give both bore_diameter and rod_diameter (m), or piston_area, or area_a and area_b",
                t.path()
            )));
        }
        let bore = t.number_or("bore_diameter", 0.0)?;
        let rod = t.number_or("rod_diameter", 0.0)?;
        let thickest = bore * (1.0 - MIN_ANNULUS_FRACTION).sqrt();
        if rod > thickest {
            return Err(bad(
                &t.key_name("rod_diameter"),
                rod,
                format!(
                    "<= {thickest} m, sqrt(0.99) {} = {bore} m (the annulus at least 1 % of the bore's area)",
                    t.key_name("bore_diameter")
                ),
            ));
        }
        let quarter_pi = 0.25 * std::f64::consts::PI;
        (quarter_pi * bore * bore, quarter_pi * (bore * bore - rod * rod))
    } else if a || b || (!piston && d.area_a != d.area_b) {
        // One area alone would take the other from the reference cylinder,
        // a cylinder the user never described: both or neither.
        if a != b {
            let (given, missing) = if a { ("area_a", "area_b") } else { ("area_b", "area_a") };
            return Err(InputError::Message(format!(
                "{}: {} is given without {}; a single-rod cylinder takes both areas \
                 (area_a the cap side, area_b the annulus), e.g. area_a = 0.0020 and area_b = 0.0012 (m^2), \
                 or piston_area alone for a double rod",
                t.path(),
                t.key_name(given),
                t.key_name(missing)
            )));
        }
        let a = t.number_or("area_a", d.area_a)?;
        let b = t.number_or("area_b", d.area_b)?;
        if b > a {
            return Err(t.bad(
                "area_b",
                b,
                format!(
                    "<= {} = {} (chamber A is the cap side, B the rod side)",
                    t.key_name("area_a"),
                    t.shown("area_a", a)
                ),
            ));
        }
        if b < MIN_ANNULUS_FRACTION * a {
            return Err(bad(
                &t.key_name("area_b"),
                b,
                format!(
                    ">= {} m^2, 1 % of {} = {a} m^2 (a rod as thick as the bore leaves chamber B no oil)",
                    MIN_ANNULUS_FRACTION * a,
                    t.key_name("area_a")
                ),
            ));
        }
        (a, b)
    } else {
        let a = t.number_or("piston_area", d.area_a)?;
        (a, a)
    };
    let mut c = CylinderParams::double_rod(
        area_a,
        t.number_or("stroke", d.stroke)?,
        t.number_or("dead_volume_a", d.dead_volume_a)?,
        t.number_or("dead_volume_b", d.dead_volume_b)?,
        t.number_or("bulk_modulus", d.bulk_modulus)?,
        t.number_or("leakage", d.leakage)?,
    );
    c.area_b = area_b;
    Ok(c)
}

/// The valve's flow law of table `t` (rated flow and drop, transition
/// pressure, lap), `d` for what it leaves out; no spool dynamics.
pub fn valve_flow(t: &mut Table, d: &ValveParams, supply: &Supply) -> Res<ValveParams> {
    let transition = t.number_or("transition_pressure_bar", d.transition_pressure)?;
    let span = supply.supply_pressure - supply.tank_pressure;
    if transition >= span {
        return Err(t.bad(
            "transition_pressure_bar",
            transition / BAR,
            format!("< p_S - p_T = {} bar (the laminar region is a small part of the pressure range)", span / BAR),
        ));
    }
    let lap = t.number_unchecked("lap", d.lap);
    if !(lap.is_finite() && lap > -0.5 && lap < 0.5) {
        return Err(t.bad("lap", lap, "in (-0.5, 0.5) (a fraction of spool travel; > 0 overlap, < 0 underlap)"));
    }
    Ok(ValveParams {
        rated_flow: t.number_or("rated_flow_lpm", d.rated_flow)?,
        rated_drop: t.number_or("rated_drop_bar", d.rated_drop)?,
        transition_pressure: transition,
        lap,
        spool: None,
    })
}

/// The chambers' low-pressure behaviour of table `t`.
fn cavitation(t: &mut Table) -> Res<Cavitation> {
    let model = match t.text_or("cavitation", "deficit").as_str() {
        "deficit" => CavitationModel::Deficit,
        "soft" => CavitationModel::Soft,
        other => return Err(bad(&t.key_name("cavitation"), format!("{other:?}"), "one of \"deficit\", \"soft\"")),
    };
    let floor = t.number("cavitation_pressure_bar")?;
    let air = t.number_unchecked("air_fraction", 0.0);
    if !(air.is_finite() && (0.0..0.5).contains(&air)) {
        return Err(bad(&t.key_name("air_fraction"), air, "in [0, 0.5) (a volume fraction at atmospheric pressure)"));
    }
    Ok(Cavitation { model, floor, air_fraction: air })
}

/// An axis's actuator from its `cylinder` and `valve` tables in the axis
/// table `axis`, `d` for what they leave out, on `supply` (its nominal
/// pressures).
pub fn actuator_from(axis: &mut Table, d: &Actuator, supply: &Supply) -> Res<Actuator> {
    let mut t = axis.table("cylinder")?;
    let mut cylinder = cylinder(&mut t, &d.cylinder)?;
    let friction = FrictionParams {
        viscous: t.number_or("viscous_friction", d.friction.viscous)?,
        coulomb: t.number_or("coulomb_friction", d.friction.coulomb)?,
        coulomb_velocity: t.number_or("coulomb_velocity", d.friction.coulomb_velocity)?,
    };
    let end_stop = EndStopParams {
        stiffness: t.number_or("end_stop_stiffness", d.end_stop.stiffness)?,
        damping: t.number_or("end_stop_damping", d.end_stop.damping)?,
    };
    cylinder.cavitation = cavitation(&mut t)?;
    axis.put_table("cylinder", t);
    let mut t = axis.table("valve")?;
    let spool = hydroservo::reference::lab_spool();
    let dynamics = t.flag("spool_dynamics");
    let natural_frequency = t.number_or("spool_frequency_hz", spool.natural_frequency)?;
    let damping = t.number_or("spool_damping", spool.damping)?;
    let flow = valve_flow(&mut t, &d.valve.params, supply)?;
    let valve = ValveParams { spool: dynamics.then_some(SpoolParams { natural_frequency, damping }), ..flow };
    axis.put_table("valve", t);
    Ok(Actuator { cylinder, valve: Valve::new(valve), friction, end_stop })
}

/// Axis `i`'s mount from its `[axis.NAME.mount]` table in the axis table `axis`;
/// `d` its default.
pub fn mount(axis: &mut Table, d: MountParams) -> Res<MountParams> {
    let mut t = axis.table("mount")?;
    let m = MountParams {
        a: t.number_or("a", d.a)?,
        b: t.number_or("b", d.b)?,
        phi: t.number_or("phi_deg", d.phi.to_degrees())?.to_radians(),
        l_min: t.number_or("l_min", d.l_min)?,
    };
    axis.put_table("mount", t);
    Ok(m)
}
