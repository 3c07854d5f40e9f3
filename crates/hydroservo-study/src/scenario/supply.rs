//! `[supply]`: what feeds every valve. `constant` is the paper's ideal power
//! unit (and the default); `pump` a fixed-displacement pump into a supply
//! volume, held by a relief valve, with an optional gas-charged
//! accumulator (`[supply.accumulator]`).
//!
//! The paper's presets give the constant supply's pressures in `[plant]`
//! (`supply_pressure_bar`, `tank_pressure_bar`), as before; a file gives
//! them there or in `[supply]`, not both.

use hydroservo::math::{BAR, LITRE_PER_MINUTE};
use hydroservo::plant::supply::{Accumulator, PumpParams, PumpSupply, ReliefValve, Supply};
use hydroservo::reference;

use super::hydraulics::{self, SUPPLY};
use super::keys::{DefaultValue::*, IN_BAR, IN_LPM, Key, KindSpec, Kinds, Range::*, TableSpec, Unit, si};
use super::table::{Table, bad};
use crate::error::{InputError, Res};

/// A resolved supply.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SupplyChoice {
    /// Fixed pressures.
    Constant(Supply),
    /// A pump, a line, a relief valve, maybe an accumulator.
    Pump(PumpSupply),
}

impl SupplyChoice {
    /// The pressures a design assumes: the supply at rest.
    pub fn nominal(&self) -> Supply {
        match self {
            SupplyChoice::Constant(s) => *s,
            SupplyChoice::Pump(p) => {
                use hydroservo::plant::supply::SupplyModel;
                p.nominal()
            }
        }
    }
}

/// Builds a supply from its table.
pub type SupplyKind = fn(&mut Table) -> Res<SupplyChoice>;

/// Displacement in cm^3 per revolution, in m^3/rev.
const IN_CC: Unit = Unit("cm^3/rev", 1e-6);
/// Speed in revolutions per minute, in rev/s.
const IN_RPM: Unit = Unit("rpm", 1.0 / 60.0);

/// `[supply.accumulator]`.
pub const ACCUMULATOR: TableSpec = TableSpec {
    path: "supply.accumulator",
    defaults: None,
    doc: "a gas-charged accumulator on the supply line; present, it is fitted",
    groups: &[&[
        Key::number("precharge_bar", IN_BAR, Positive, Required, "gas precharge pressure p_0, absolute"),
        Key::number(
            "gas_volume",
            si("m^3"),
            Positive,
            Required,
            "gas volume V_g0 at the precharge (the accumulator's size)",
        ),
        Key::number(
            "polytropic_exponent",
            si(""),
            Closed(1.0, 2.0),
            Si(1.4),
            "polytropic exponent n of the gas: 1 isothermal (slow cycles), 1.4 adiabatic (fast)",
        ),
    ]],
};

/// The supply kinds.
pub static SUPPLY_KINDS: Kinds<SupplyKind> = Kinds {
    choose: Key::text("kind", Text("constant"), "the supply: fixed pressures, or a pump with a relief valve"),
    what: "supply kind",
    kinds: &[
        KindSpec {
            name: "constant",
            spec: TableSpec {
                path: "supply",
                defaults: None,
                doc: "fixed supply and tank pressures",
                groups: &[SUPPLY],
            },
            sub: None,
            resolve: |t| Ok(SupplyChoice::Constant(hydraulics::supply(t, &reference::supply())?)),
        },
        KindSpec {
            name: "pump",
            spec: TableSpec {
                path: "supply",
                defaults: None,
                doc: "a fixed-displacement pump into a supply volume, held by a relief valve; p_S is a state",
                groups: &[&[
                    Key::number(
                        "flow_lpm",
                        IN_LPM,
                        NonNegative,
                        Absent("displacement_cc times speed_rpm"),
                        "pump flow Q_pump",
                    ),
                    Key::number(
                        "displacement_cc",
                        IN_CC,
                        Positive,
                        Absent("flow_lpm"),
                        "pump displacement, with speed_rpm",
                    ),
                    Key::number("speed_rpm", IN_RPM, Positive, Absent("flow_lpm"), "pump speed, with displacement_cc"),
                    Key::number(
                        "volume",
                        si("m^3"),
                        Positive,
                        Si(1e-3),
                        "oil volume V_S of the supply line, hoses and manifold",
                    ),
                    Key::number(
                        "bulk_modulus",
                        si("Pa"),
                        Positive,
                        Si(1.0e9),
                        "effective bulk modulus of the line's oil",
                    ),
                    Key::number(
                        "tank_pressure_bar",
                        IN_BAR,
                        NonNegative,
                        Si(BAR),
                        "tank (return) pressure p_T, absolute",
                    ),
                    Key::number(
                        "cracking_pressure_bar",
                        IN_BAR,
                        Positive,
                        Si(120.0 * BAR),
                        "relief valve's cracking pressure p_crack, absolute",
                    ),
                    Key::number(
                        "full_flow_pressure_bar",
                        IN_BAR,
                        Depends("> cracking_pressure_bar"),
                        Computed("cracking_pressure_bar + 10 bar"),
                        "pressure at which the relief passes full_flow_lpm",
                    ),
                    Key::number(
                        "full_flow_lpm",
                        IN_LPM,
                        Positive,
                        Computed("the pump flow"),
                        "relief flow at full_flow_pressure_bar",
                    ),
                    Key::number(
                        "relief_time_constant",
                        si("s"),
                        NonNegative,
                        Si(0.0),
                        "time constant of the relief's opening; 0 follows its characteristic at once",
                    ),
                    Key::number(
                        "initial_pressure_bar",
                        IN_BAR,
                        Depends("> tank_pressure_bar"),
                        Absent("at rest: the relief passes the pump flow"),
                        "p_S at t = 0",
                    ),
                    Key::table("accumulator", &ACCUMULATOR, "a gas-charged accumulator on the line"),
                ]],
            },
            sub: None,
            resolve: pump,
        },
    ],
};

fn pump(t: &mut Table) -> Res<SupplyChoice> {
    let flow = t.optional_number("flow_lpm")?;
    let (displacement, speed) = (t.optional_number("displacement_cc")?, t.optional_number("speed_rpm")?);
    let pump_flow = match (flow, displacement, speed) {
        (Some(q), None, None) => q,
        (None, Some(d), Some(n)) => {
            let q = d * n;
            t.set_number("flow_lpm", q / LITRE_PER_MINUTE);
            q
        }
        (None, None, None) => {
            return Err(InputError::Message(format!(
                "{}: give the pump's flow_lpm, or its displacement_cc and speed_rpm",
                t.path()
            )));
        }
        _ => {
            return Err(InputError::Message(format!(
                "{}: give either flow_lpm or displacement_cc with speed_rpm, not both forms or half of one",
                t.path()
            )));
        }
    };
    let volume = t.number("volume")?;
    let bulk_modulus = t.number("bulk_modulus")?;
    let tank_pressure = t.number("tank_pressure_bar")?;
    let cracking = t.number("cracking_pressure_bar")?;
    if cracking <= tank_pressure {
        return Err(bad(
            &t.key_name("cracking_pressure_bar"),
            cracking / BAR,
            format!("> tank_pressure_bar = {} bar", tank_pressure / BAR),
        ));
    }
    let full_pressure = t.number_unchecked("full_flow_pressure_bar", cracking + 10.0 * BAR) * BAR;
    if !(full_pressure.is_finite() && full_pressure > cracking) {
        return Err(bad(
            &t.key_name("full_flow_pressure_bar"),
            full_pressure / BAR,
            format!("> cracking_pressure_bar = {} bar", cracking / BAR),
        ));
    }
    let full_flow = t.number_or("full_flow_lpm", pump_flow.max(LITRE_PER_MINUTE))?;
    let time_constant = t.number("relief_time_constant")?;
    let initial = t.optional_number("initial_pressure_bar")?;
    if let Some(p) = initial
        && p <= tank_pressure
    {
        return Err(bad(
            &t.key_name("initial_pressure_bar"),
            p / BAR,
            format!("> tank_pressure_bar = {} bar", tank_pressure / BAR),
        ));
    }
    let accumulator = if t.has("accumulator") {
        let mut a = t.table("accumulator")?;
        let key = a.path().to_string();
        let missing = |k: &str| {
            InputError::Message(format!(
                "{key}.{k} is missing: the accumulator's {k} ({})",
                if k == "gas_volume" { "m^3" } else { "bar" }
            ))
        };
        let precharge = a.optional_number("precharge_bar")?.ok_or_else(|| missing("precharge_bar"))?;
        let gas_volume = a.optional_number("gas_volume")?.ok_or_else(|| missing("gas_volume"))?;
        let polytropic_exponent = a.number("polytropic_exponent")?;
        t.put_table("accumulator", a);
        Some(Accumulator { precharge, gas_volume, polytropic_exponent })
    } else {
        None
    };
    Ok(SupplyChoice::Pump(PumpSupply::new(PumpParams {
        pump_flow,
        volume,
        bulk_modulus,
        tank_pressure,
        relief: ReliefValve {
            cracking_pressure: cracking,
            full_flow_pressure: full_pressure,
            full_flow,
            time_constant,
        },
        accumulator,
        initial_pressure: initial,
    })))
}
