//! The key/unit toolkit of the scenario file: each key takes its value
//! from the file or its default, is checked in the file's unit and returned
//! in SI; kinds are chosen from a list.

use hydroservo::error::{SimError, require_finite, require_in, require_non_negative, require_positive};
use hydroservo::math::{BAR, LITRE_PER_MINUTE, UM};
use hydroservo::plant::cylinder::CylinderParams;
use hydroservo::plant::valve::{Supply, ValveParams};

use super::document::Document;
use super::raw::{CylinderSlots, ValveFlowSlots};
use crate::error::{InputError, Res};

/// A value outside its range, as an input error.
pub fn bad(key: &str, value: impl std::fmt::Display, allowed: impl std::fmt::Display) -> InputError {
    SimError::invalid(key, value, allowed.to_string()).into()
}

/// The value in `slot`, or `default` written into it.
pub fn take<T: Clone>(slot: &mut Option<T>, default: T) -> T {
    slot.get_or_insert(default).clone()
}

/// A unit at the edge of the scenario file: its name and its size in SI.
#[derive(Debug, Clone, Copy)]
pub struct Unit(pub &'static str, pub f64);

/// An SI unit, by name.
pub const fn si(name: &'static str) -> Unit {
    Unit(name, 1.0)
}

/// Pressure in bar.
pub const IN_BAR: Unit = Unit("bar", BAR);
/// Flow in L/min.
pub const IN_LPM: Unit = Unit("L/min", LITRE_PER_MINUTE);
/// Length in micrometres.
pub const IN_UM: Unit = Unit("um", UM);

/// `si` [SI] in `unit`, as the shortest decimal that converts back to `si`
/// exactly: the resolved scenario reads `position_noise_um = 5.0`, not
/// `5.000000000000001`, and a rerun gets the same SI value bit for bit.
pub fn in_unit(si: f64, unit: Unit) -> f64 {
    let plain = si / unit.1;
    if unit.1 == 1.0 || !plain.is_finite() {
        return plain;
    }
    (1..=17)
        .filter_map(|digits| format!("{plain:.*e}", digits - 1).parse::<f64>().ok())
        .find(|&x| x * unit.1 == si)
        .unwrap_or(plain)
}

/// The keys of one table, `prefix.name`: each takes its value from the file
/// or its default (given in SI, written in the file's unit by [`in_unit`]),
/// checks it in the file's unit, returns SI.
pub struct Keys<'a>(pub &'a str);

impl Keys<'_> {
    /// `prefix.name`.
    pub fn key(&self, name: &str) -> String {
        format!("{}.{name}", self.0)
    }

    /// A value > 0.
    pub fn positive(&self, name: &str, slot: &mut Option<f64>, default: f64, unit: Unit) -> Res<f64> {
        Ok(require_positive(&self.key(name), take(slot, in_unit(default, unit)), unit.0)? * unit.1)
    }

    /// A value >= 0.
    pub fn non_negative(&self, name: &str, slot: &mut Option<f64>, default: f64, unit: Unit) -> Res<f64> {
        Ok(require_non_negative(&self.key(name), take(slot, in_unit(default, unit)), unit.0)? * unit.1)
    }

    /// A finite value.
    pub fn finite(&self, name: &str, slot: &mut Option<f64>, default: f64, unit: Unit) -> Res<f64> {
        Ok(require_finite(&self.key(name), take(slot, in_unit(default, unit)), unit.0)? * unit.1)
    }

    /// A value in `[lo, hi]` (in the file's unit).
    pub fn within(&self, name: &str, slot: &mut Option<f64>, default: f64, lo: f64, hi: f64, unit: Unit) -> Res<f64> {
        Ok(require_in(&self.key(name), take(slot, in_unit(default, unit)), lo, hi, unit.0)? * unit.1)
    }

    /// Supply and tank pressures (`supply_pressure_bar`, `tank_pressure_bar`).
    pub fn supply(&self, supply: &mut Option<f64>, tank: &mut Option<f64>, d: &Supply) -> Res<Supply> {
        let ps = self.positive("supply_pressure_bar", supply, d.supply_pressure, IN_BAR)?;
        let pt = self.non_negative("tank_pressure_bar", tank, d.tank_pressure, IN_BAR)?;
        if ps <= pt {
            return Err(bad(
                &self.key("supply_pressure_bar"),
                ps / BAR,
                format!("> {} = {} bar", self.key("tank_pressure_bar"), pt / BAR),
            ));
        }
        Ok(Supply { supply_pressure: ps, tank_pressure: pt })
    }

    /// The cylinder keys shared by `[hssN.cylinder]` and `[hssN.control.model]`.
    /// The areas take one of three forms: `piston_area` (double rod),
    /// `area_a` and `area_b`, or `bore_diameter` and `rod_diameter`; with
    /// none, the form of the default `d` is written out.
    pub fn cylinder(&self, s: CylinderSlots, d: &CylinderParams) -> Res<CylinderParams> {
        let forms = [
            (s.piston_area.is_some(), "piston_area"),
            (s.area_a.is_some() || s.area_b.is_some(), "area_a and area_b"),
            (s.bore_diameter.is_some() || s.rod_diameter.is_some(), "bore_diameter and rod_diameter"),
        ];
        let given: Vec<&str> = forms.iter().filter(|f| f.0).map(|f| f.1).collect();
        if given.len() > 1 {
            return Err(InputError::Message(format!(
                "{}: {} given together; the piston areas take one form: piston_area (double rod), \
                 area_a and area_b, or bore_diameter and rod_diameter",
                self.0,
                given.iter().map(|g| self.key(g)).collect::<Vec<_>>().join(" and ")
            )));
        }
        let m2 = si("m^2");
        let (area_a, area_b) = if s.bore_diameter.is_some() || s.rod_diameter.is_some() {
            let (Some(_), Some(_)) = (*s.bore_diameter, *s.rod_diameter) else {
                return Err(InputError::Message(format!(
                    "{}: give both bore_diameter and rod_diameter (m), or piston_area, or area_a and area_b",
                    self.0
                )));
            };
            let bore = self.positive("bore_diameter", s.bore_diameter, 0.0, si("m"))?;
            let rod = self.non_negative("rod_diameter", s.rod_diameter, 0.0, si("m"))?;
            if rod >= bore {
                return Err(bad(&self.key("rod_diameter"), rod, format!("< {} = {bore} m", self.key("bore_diameter"))));
            }
            let quarter_pi = 0.25 * std::f64::consts::PI;
            (quarter_pi * bore * bore, quarter_pi * (bore * bore - rod * rod))
        } else if s.area_a.is_some() || s.area_b.is_some() || d.area_a != d.area_b {
            let a = self.positive("area_a", s.area_a, d.area_a, m2)?;
            let b = self.positive("area_b", s.area_b, d.area_b, m2)?;
            if b > a {
                return Err(bad(
                    &self.key("area_b"),
                    b,
                    format!("<= {} = {a} m^2 (chamber A is the cap side, B the rod side)", self.key("area_a")),
                ));
            }
            (a, b)
        } else {
            let a = self.positive("piston_area", s.piston_area, d.area_a, m2)?;
            (a, a)
        };
        let mut c = CylinderParams::double_rod(
            area_a,
            self.positive("stroke", s.stroke, d.stroke, si("m"))?,
            self.positive("dead_volume_a", s.dead_volume_a, d.dead_volume_a, si("m^3"))?,
            self.positive("dead_volume_b", s.dead_volume_b, d.dead_volume_b, si("m^3"))?,
            self.positive("bulk_modulus", s.bulk_modulus, d.bulk_modulus, si("Pa"))?,
            self.non_negative("leakage", s.leakage, d.leakage, si("m^3/(s Pa)"))?,
        );
        c.area_b = area_b;
        Ok(c)
    }

    /// The valve keys shared by `[hssN.valve]` and `[hssN.control.model]`:
    /// rated flow and drop, transition pressure, lap. No spool dynamics.
    pub fn valve_flow(&self, s: ValveFlowSlots, d: &ValveParams, supply: &Supply) -> Res<ValveParams> {
        let transition =
            self.positive("transition_pressure_bar", s.transition_pressure_bar, d.transition_pressure, IN_BAR)?;
        let span = supply.supply_pressure - supply.tank_pressure;
        if transition >= span {
            return Err(bad(
                &self.key("transition_pressure_bar"),
                transition / BAR,
                format!("< p_S - p_T = {} bar (the laminar region is a small part of the pressure range)", span / BAR),
            ));
        }
        let lap = take(s.lap, d.lap);
        if !(lap.is_finite() && lap > -0.5 && lap < 0.5) {
            return Err(bad(
                &self.key("lap"),
                lap,
                "in (-0.5, 0.5) (a fraction of spool travel; > 0 overlap, < 0 underlap)",
            ));
        }
        Ok(ValveParams {
            rated_flow: self.positive("rated_flow_lpm", s.rated_flow_lpm, d.rated_flow, IN_LPM)?,
            rated_drop: self.positive("rated_drop_bar", s.rated_drop_bar, d.rated_drop, IN_BAR)?,
            transition_pressure: transition,
            lap,
            spool: None,
        })
    }
}

/// The kind of the table at `path` (its `kind`, or `key`), one of `options`,
/// `default` when absent.
pub fn kind_of(doc: &Document, path: &str, key: &str, default: &str, options: &[&str]) -> Res<String> {
    let kind = doc.string(path, key)?.unwrap_or_else(|| default.to_string());
    choice(&format!("{path}.{key}"), &kind, options).map(str::to_string)
}

/// `v` if it is one of `options`.
pub fn choice<'a>(key: &str, v: &str, options: &[&'a str]) -> Res<&'a str> {
    options.iter().find(|o| **o == v).copied().ok_or_else(|| {
        bad(
            key,
            format!("{v:?}"),
            format!("one of {}", options.iter().map(|o| format!("{o:?}")).collect::<Vec<_>>().join(", ")),
        )
    })
}
