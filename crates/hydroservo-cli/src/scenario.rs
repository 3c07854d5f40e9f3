//! Scenario files: raw TOML structs, then validated library objects.
//!
//! Parsing ([`RawScenario`]) only checks syntax and key names; [`resolve`]
//! is the one place where every default is filled in and every range is
//! checked, with the key, the value and the allowed range in the message.
//! It also returns the fully resolved raw scenario, every default written
//! out, which `run` saves as `scenario.toml` and which `run` accepts as is.
//!
//! Units are SI unless the key names another (`supply_pressure_bar`,
//! `rated_flow_lpm`, `phi_deg`, `position_noise_um`, `filter_cutoff_hz`).

use std::f64::consts::TAU;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use hydroservo::control::aflsc::Aflsc;
use hydroservo::control::flpc::Flpc;
use hydroservo::control::flsc::{Flsc, FlscLaw};
use hydroservo::control::linear::{LinearGains, LinearisedAxis};
use hydroservo::control::poles::{characteristic_coefficients, parse_pole};
use hydroservo::control::signal::Signal;
use hydroservo::control::{AxisModel, Controller};
use hydroservo::error::{SimError, require_finite, require_in, require_non_negative, require_positive};
use hydroservo::math::{BAR, LITRE_PER_MINUTE, UM};
use hydroservo::plant::Plant;
use hydroservo::plant::actuator::{Actuator, ActuatorOnMass};
use hydroservo::plant::arm::ArmParams;
use hydroservo::plant::cylinder::CylinderParams;
use hydroservo::plant::friction::{EndStopParams, FrictionParams};
use hydroservo::plant::mount::MountParams;
use hydroservo::plant::robot::{Payload, Robot};
use hydroservo::plant::valve::{SpoolParams, Supply, Valve, ValveParams};
use hydroservo::reference;
use hydroservo::sensing::{LabSensors, SensorModel};
use hydroservo::sim::closed_loop::{Axis, SimConfig};
use hydroservo::sim::integrator::Integrator;
use hydroservo::sim::metrics::Window;
use hydroservo::sim::trajectory::Reference;

/// Bad input: a message that names the key, the value and the allowed range.
#[derive(Debug, Clone, PartialEq)]
pub struct InputError(pub String);

impl std::fmt::Display for InputError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for InputError {}

impl From<SimError> for InputError {
    fn from(e: SimError) -> Self {
        InputError(e.to_string())
    }
}

type Res<T> = Result<T, InputError>;

fn bad(key: &str, value: impl std::fmt::Display, allowed: impl std::fmt::Display) -> InputError {
    SimError::invalid(key, value, allowed.to_string()).into()
}

// ---------------------------------------------------------------- raw input
//
// Every key is an `Option`: absent in the file, filled by `resolve`. The
// TOML writer leaves out a `None`, so keys that do not apply to a kind are
// not written either.

/// A scenario file as written: every key optional.
#[derive(Debug, Clone, Default, PartialEq, Deserialize, Serialize)]
#[serde(default, deny_unknown_fields)]
pub struct RawScenario {
    pub name: Option<String>,
    pub description: Option<String>,
    /// [s]
    pub duration: Option<f64>,
    /// [Hz]
    pub sample_rate: Option<f64>,
    pub seed: Option<i64>,
    pub integrator: Option<RawIntegrator>,
    pub plant: Option<RawPlant>,
    pub measurement: Option<RawMeasurement>,
    pub metrics: Option<RawMetrics>,
    pub hss1: Option<RawAxis>,
    pub hss2: Option<RawAxis>,
}

#[derive(Debug, Clone, Default, PartialEq, Deserialize, Serialize)]
#[serde(default, deny_unknown_fields)]
pub struct RawIntegrator {
    /// "rk4" or "dopri5"
    pub method: Option<String>,
    pub substeps: Option<i64>,
    pub rtol: Option<f64>,
}

#[derive(Debug, Clone, Default, PartialEq, Deserialize, Serialize)]
#[serde(default, deny_unknown_fields)]
pub struct RawPlant {
    /// "robot" or "actuator"
    pub kind: Option<String>,
    pub supply_pressure_bar: Option<f64>,
    pub tank_pressure_bar: Option<f64>,
    /// actuator: moving mass [kg]
    pub mass: Option<f64>,
    /// actuator: constant load [N]
    pub load_force: Option<f64>,
    pub arm: Option<RawArm>,
    pub payload_steps: Option<Vec<RawPayloadStep>>,
}

#[derive(Debug, Clone, Default, PartialEq, Deserialize, Serialize)]
#[serde(default, deny_unknown_fields)]
pub struct RawArm {
    pub l1: Option<f64>,
    pub l2: Option<f64>,
    pub m1: Option<f64>,
    pub m2: Option<f64>,
    pub lc1: Option<f64>,
    pub lc2: Option<f64>,
    pub i1: Option<f64>,
    pub i2: Option<f64>,
    pub gravity: Option<f64>,
    pub payload: Option<f64>,
}

#[derive(Debug, Clone, Default, PartialEq, Deserialize, Serialize)]
#[serde(default, deny_unknown_fields)]
pub struct RawPayloadStep {
    pub time: Option<f64>,
    pub mass: Option<f64>,
}

#[derive(Debug, Clone, Default, PartialEq, Deserialize, Serialize)]
#[serde(default, deny_unknown_fields)]
pub struct RawMeasurement {
    /// "ideal" or "laboratory"
    pub kind: Option<String>,
    pub position_noise_um: Option<f64>,
    pub position_resolution_um: Option<f64>,
    pub pressure_noise_bar: Option<f64>,
    pub filter_cutoff_hz: Option<f64>,
    pub velocity_filter_cutoff_hz: Option<f64>,
}

#[derive(Debug, Clone, Default, PartialEq, Deserialize, Serialize)]
#[serde(default, deny_unknown_fields)]
pub struct RawMetrics {
    pub windows: Option<Vec<RawWindow>>,
}

#[derive(Debug, Clone, Default, PartialEq, Deserialize, Serialize)]
#[serde(default, deny_unknown_fields)]
pub struct RawWindow {
    pub name: Option<String>,
    pub start: Option<f64>,
    pub end: Option<f64>,
}

#[derive(Debug, Clone, Default, PartialEq, Deserialize, Serialize)]
#[serde(default, deny_unknown_fields)]
pub struct RawAxis {
    /// Piston position at t = 0 [m]
    pub initial_position: Option<f64>,
    pub cylinder: Option<RawCylinder>,
    pub valve: Option<RawValve>,
    pub mount: Option<RawMount>,
    pub reference: Option<RawReference>,
    pub control: Option<RawControl>,
}

#[derive(Debug, Clone, Default, PartialEq, Deserialize, Serialize)]
#[serde(default, deny_unknown_fields)]
pub struct RawCylinder {
    pub piston_area: Option<f64>,
    pub stroke: Option<f64>,
    pub dead_volume_a: Option<f64>,
    pub dead_volume_b: Option<f64>,
    pub bulk_modulus: Option<f64>,
    pub leakage: Option<f64>,
    pub viscous_friction: Option<f64>,
    pub coulomb_friction: Option<f64>,
    pub coulomb_velocity: Option<f64>,
    pub end_stop_stiffness: Option<f64>,
    pub end_stop_damping: Option<f64>,
}

#[derive(Debug, Clone, Default, PartialEq, Deserialize, Serialize)]
#[serde(default, deny_unknown_fields)]
pub struct RawValve {
    pub rated_flow_lpm: Option<f64>,
    pub rated_drop_bar: Option<f64>,
    pub transition_pressure_bar: Option<f64>,
    pub spool_dynamics: Option<bool>,
    pub spool_frequency_hz: Option<f64>,
    pub spool_damping: Option<f64>,
}

#[derive(Debug, Clone, Default, PartialEq, Deserialize, Serialize)]
#[serde(default, deny_unknown_fields)]
pub struct RawMount {
    pub a: Option<f64>,
    pub b: Option<f64>,
    pub phi_deg: Option<f64>,
    pub l_min: Option<f64>,
}

#[derive(Debug, Clone, Default, PartialEq, Deserialize, Serialize)]
#[serde(default, deny_unknown_fields)]
pub struct RawReference {
    /// "sweep" or "none"
    pub kind: Option<String>,
    pub centre: Option<f64>,
    pub amplitude: Option<f64>,
    pub period: Option<f64>,
}

#[derive(Debug, Clone, Default, PartialEq, Deserialize, Serialize)]
#[serde(default, deny_unknown_fields)]
pub struct RawControl {
    /// "open-loop", "linear", "flpc", "flsc" or "aflsc"
    pub kind: Option<String>,
    // open loop
    /// "constant", "step", "sine", "chirp" or "csv"
    pub signal: Option<String>,
    pub value: Option<f64>,
    pub time: Option<f64>,
    pub initial: Option<f64>,
    #[serde(rename = "final")]
    pub final_value: Option<f64>,
    pub amplitude: Option<f64>,
    pub frequency: Option<f64>,
    pub phase_deg: Option<f64>,
    pub offset: Option<f64>,
    pub f0: Option<f64>,
    pub f1: Option<f64>,
    pub sweep_time: Option<f64>,
    pub file: Option<String>,
    // linear
    pub gain_margin: Option<f64>,
    pub k_p: Option<f64>,
    pub velocity_feedforward: Option<bool>,
    // feedback linearisation
    pub poles: Option<Vec<String>>,
    pub lambda: Option<f64>,
    pub gamma: Option<Vec<f64>>,
    pub alpha: Option<Vec<f64>>,
    pub model: Option<RawModel>,
}

/// The controller's own model of its axis (estimates, not the truth).
#[derive(Debug, Clone, Default, PartialEq, Deserialize, Serialize)]
#[serde(default, deny_unknown_fields)]
pub struct RawModel {
    pub piston_area: Option<f64>,
    pub stroke: Option<f64>,
    pub dead_volume_a: Option<f64>,
    pub dead_volume_b: Option<f64>,
    pub bulk_modulus: Option<f64>,
    pub leakage: Option<f64>,
    pub rated_flow_lpm: Option<f64>,
    pub rated_drop_bar: Option<f64>,
    pub transition_pressure_bar: Option<f64>,
    pub supply_pressure_bar: Option<f64>,
    pub tank_pressure_bar: Option<f64>,
    pub mass: Option<f64>,
    pub viscous_friction: Option<f64>,
    pub load_force: Option<f64>,
}

/// Parses scenario text; syntax errors and unknown keys name the line and column.
pub fn parse(text: &str, origin: &str) -> Res<RawScenario> {
    toml::from_str(text).map_err(|e| InputError(format!("{origin}: {e}")))
}

// ---------------------------------------------------------------- validated

/// The plant of a scenario.
#[derive(Debug, Clone)]
pub enum PlantSpec {
    /// The two-link arm with two cylinders.
    Robot(Box<Robot>),
    /// One cylinder on a mass.
    Actuator(ActuatorOnMass),
}

/// A validated scenario, ready to run.
#[derive(Debug, Clone)]
pub struct Scenario {
    /// Identifier (file stem or preset name).
    pub name: String,
    /// One line on what it shows.
    pub description: String,
    /// The plant.
    pub plant: PlantSpec,
    /// One axis per cylinder.
    pub axes: Vec<Axis>,
    /// Piston positions at t = 0 [m].
    pub initial_positions: Vec<f64>,
    /// Sensor model.
    pub sensors: SensorModel,
    /// Timing and numerics.
    pub config: SimConfig,
    /// Windows for the error metrics, `whole run` first.
    pub windows: Vec<(String, Window)>,
    /// Derived gains and estimates per axis, for reports.
    pub derived: Vec<Vec<Derived>>,
    /// The scenario with every default written out.
    pub resolved: RawScenario,
}

/// A parameter derived from the scenario (a gain, an estimate), for reports.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Derived {
    pub name: String,
    pub value: f64,
    pub unit: String,
}

fn derived(name: &str, value: f64, unit: &str) -> Derived {
    Derived { name: name.into(), value, unit: unit.into() }
}

/// Everything a control law's resolution needs to know about its axis.
struct AxisContext<'a> {
    key: String,
    model: AxisModel,
    has_reference: bool,
    base_dir: &'a Path,
    duration: f64,
}

fn take<T: Clone>(slot: &mut Option<T>, default: T) -> T {
    slot.get_or_insert(default).clone()
}

fn check_positive(key: &str, v: f64, unit: &str) -> Res<f64> {
    Ok(require_positive(key, v, unit)?)
}

fn check_non_negative(key: &str, v: f64, unit: &str) -> Res<f64> {
    Ok(require_non_negative(key, v, unit)?)
}

fn check_finite(key: &str, v: f64, unit: &str) -> Res<f64> {
    Ok(require_finite(key, v, unit)?)
}

fn check_in(key: &str, v: f64, lo: f64, hi: f64, unit: &str) -> Res<f64> {
    Ok(require_in(key, v, lo, hi, unit)?)
}

/// A unit at the edge of the scenario file: its name and its size in SI.
#[derive(Debug, Clone, Copy)]
struct Unit(&'static str, f64);

/// An SI unit, by name.
const fn si(name: &'static str) -> Unit {
    Unit(name, 1.0)
}

const IN_BAR: Unit = Unit("bar", BAR);
const IN_LPM: Unit = Unit("L/min", LITRE_PER_MINUTE);
const IN_UM: Unit = Unit("um", UM);

/// The keys of one table, `prefix.name`: each takes its value from the file
/// or its default (given in SI), checks it in the file's unit, returns SI.
struct Keys<'a>(&'a str);

impl Keys<'_> {
    fn key(&self, name: &str) -> String {
        format!("{}.{name}", self.0)
    }

    fn positive(&self, name: &str, slot: &mut Option<f64>, default: f64, unit: Unit) -> Res<f64> {
        check_positive(&self.key(name), take(slot, default / unit.1), unit.0).map(|v| v * unit.1)
    }

    fn non_negative(&self, name: &str, slot: &mut Option<f64>, default: f64, unit: Unit) -> Res<f64> {
        check_non_negative(&self.key(name), take(slot, default / unit.1), unit.0).map(|v| v * unit.1)
    }

    fn finite(&self, name: &str, slot: &mut Option<f64>, default: f64, unit: Unit) -> Res<f64> {
        check_finite(&self.key(name), take(slot, default / unit.1), unit.0).map(|v| v * unit.1)
    }

    /// Supply and tank pressures (`supply_pressure_bar`, `tank_pressure_bar`).
    fn supply(&self, supply: &mut Option<f64>, tank: &mut Option<f64>, d: &Supply) -> Res<Supply> {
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
    fn cylinder(&self, slots: [&mut Option<f64>; 6], d: &CylinderParams) -> Res<CylinderParams> {
        let [area, stroke, va, vb, beta, leak] = slots;
        Ok(CylinderParams {
            piston_area: self.positive("piston_area", area, d.piston_area, si("m^2"))?,
            stroke: self.positive("stroke", stroke, d.stroke, si("m"))?,
            dead_volume_a: self.positive("dead_volume_a", va, d.dead_volume_a, si("m^3"))?,
            dead_volume_b: self.positive("dead_volume_b", vb, d.dead_volume_b, si("m^3"))?,
            bulk_modulus: self.positive("bulk_modulus", beta, d.bulk_modulus, si("Pa"))?,
            leakage: self.non_negative("leakage", leak, d.leakage, si("m^3/(s Pa)"))?,
        })
    }
}

/// Rejects the keys of `table` that `kind` does not take.
fn only_keys<T: Serialize>(key: &str, kind: &str, raw: &T, allowed: &[&str]) -> Res<()> {
    let table = toml::Table::try_from(raw).map_err(|e| InputError(format!("{key}: {e}")))?;
    for k in table.keys() {
        if !allowed.contains(&k.as_str()) {
            return Err(InputError(format!("{key}.{k} is not a key of {kind} (its keys: {})", allowed.join(", "))));
        }
    }
    Ok(())
}

fn choice<'a>(key: &str, v: &str, options: &[&'a str]) -> Res<&'a str> {
    options.iter().find(|o| **o == v).copied().ok_or_else(|| {
        bad(
            key,
            format!("{v:?}"),
            format!("one of {}", options.iter().map(|o| format!("{o:?}")).collect::<Vec<_>>().join(", ")),
        )
    })
}

/// Validates `raw` and fills in every default. `name` is the scenario's
/// identifier when the file does not give one; `base_dir` anchors relative
/// paths (CSV inputs).
pub fn resolve(mut raw: RawScenario, name: &str, base_dir: &Path) -> Res<Scenario> {
    let name = take(&mut raw.name, name.to_string());
    let description = take(&mut raw.description, String::new());
    let duration = check_positive("duration", take(&mut raw.duration, 12.0), "s")?;
    let sample_rate = check_positive("sample_rate", take(&mut raw.sample_rate, 1000.0), "Hz")?;
    let intervals = duration * sample_rate;
    if !(1.0..=1.0e8).contains(&intervals) {
        return Err(bad("duration * sample_rate", intervals, "between 1 and 1e8 samples"));
    }
    let seed = take(&mut raw.seed, 0);
    if seed < 0 {
        return Err(bad("seed", seed, ">= 0"));
    }
    let integrator = resolve_integrator(raw.integrator.get_or_insert_with(Default::default))?;
    let config = SimConfig { sample_rate, duration, integrator, seed: seed as u64 };

    let plant_raw = raw.plant.get_or_insert_with(Default::default);
    let kind = choice("plant.kind", &take(&mut plant_raw.kind, "robot".into()), &["robot", "actuator"])?;
    let n_axes = if kind == "robot" { 2 } else { 1 };
    if n_axes == 1 && raw.hss2.is_some() {
        return Err(InputError("hss2: the actuator plant has one cylinder, hss1; remove the [hss2] section".into()));
    }
    let supply = Keys("plant").supply(
        &mut plant_raw.supply_pressure_bar,
        &mut plant_raw.tank_pressure_bar,
        &reference::supply(),
    )?;

    let mut axes_raw: Vec<RawAxis> = Vec::new();
    for i in 0..n_axes {
        let slot = if i == 0 { &mut raw.hss1 } else { &mut raw.hss2 };
        axes_raw.push(slot.take().unwrap_or_default());
    }
    let mut actuators = Vec::new();
    for (i, a) in axes_raw.iter_mut().enumerate() {
        actuators.push(resolve_actuator(&format!("hss{}", i + 1), i, a, supply)?);
    }

    let plant = if kind == "robot" {
        only_keys(
            "plant",
            "plant kind \"robot\"",
            plant_raw,
            &["kind", "supply_pressure_bar", "tank_pressure_bar", "arm", "payload_steps"],
        )?;
        let (arm, payload) = resolve_arm(plant_raw, duration)?;
        let mut mounts = Vec::new();
        for (i, a) in axes_raw.iter_mut().enumerate() {
            mounts.push(resolve_mount(
                &format!("hss{}.mount", i + 1),
                i,
                a.mount.get_or_insert_with(Default::default),
            )?);
        }
        PlantSpec::Robot(Box::new(Robot::new(arm, payload, [(mounts[0], actuators[0]), (mounts[1], actuators[1])])?))
    } else {
        only_keys(
            "plant",
            "plant kind \"actuator\"",
            plant_raw,
            &["kind", "supply_pressure_bar", "tank_pressure_bar", "mass", "load_force"],
        )?;
        if axes_raw[0].mount.is_some() {
            return Err(InputError(
                "hss1.mount: the actuator plant has no mount; remove the [hss1.mount] section".into(),
            ));
        }
        // HSS 1's equivalent mass on the reference robot at mid stroke.
        let default_mass = reference::robot().axis_models()[0].mass;
        let mass = check_positive("plant.mass", take(&mut plant_raw.mass, default_mass), "kg")?;
        let load_force = check_finite("plant.load_force", take(&mut plant_raw.load_force, 0.0), "N")?;
        PlantSpec::Actuator(ActuatorOnMass { actuator: actuators[0], mass, load_force })
    };

    let strokes: Vec<f64> = actuators.iter().map(|a| a.cylinder.stroke).collect();
    let nominal: Vec<AxisModel> = match &plant {
        PlantSpec::Robot(r) => r.axis_models().to_vec(),
        PlantSpec::Actuator(a) => vec![AxisModel::nominal(&a.actuator, a.mass, a.load_force)],
    };

    let sensors = resolve_measurement(raw.measurement.get_or_insert_with(Default::default), sample_rate)?;

    let mut axes = Vec::new();
    let mut initial_positions = Vec::new();
    let mut derived = Vec::new();
    for (i, a) in axes_raw.iter_mut().enumerate() {
        let key = format!("hss{}", i + 1);
        let reference = resolve_reference(
            &format!("{key}.reference"),
            a.reference.get_or_insert_with(Default::default),
            strokes[i],
        )?;
        let control_raw = a.control.get_or_insert_with(Default::default);
        let ctx = AxisContext {
            key: format!("{key}.control"),
            model: nominal[i],
            has_reference: reference != Reference::None,
            base_dir,
            duration,
        };
        let (controller, gains) = resolve_control(control_raw, &ctx)?;
        if controller.needs_acceleration() && !sensors.provides_acceleration() {
            return Err(InputError(format!(
                "{key}.control.kind = {:?} needs the piston acceleration, which measurement.kind = {:?} does not provide (only \"ideal\" does)",
                control_raw.kind.as_deref().unwrap_or(""),
                raw.measurement.as_ref().and_then(|m| m.kind.clone()).unwrap_or_default()
            )));
        }
        let default_start = reference.sample(0.0).map(|r| r.position).unwrap_or(0.5 * strokes[i]);
        let start = take(&mut a.initial_position, default_start);
        check_in(&format!("{key}.initial_position"), start, 0.0, strokes[i], "m (the stroke)")?;
        initial_positions.push(start);
        axes.push(Axis { controller, reference });
        derived.push(gains);
    }

    // The initial state must exist (static balance within the supply).
    match &plant {
        PlantSpec::Robot(r) => {
            r.rest_state(0.0, &[initial_positions[0], initial_positions[1]])?;
        }
        PlantSpec::Actuator(a) => {
            a.rest_state(0.0, &[initial_positions[0]])?;
        }
    }

    let windows = resolve_windows(raw.metrics.get_or_insert_with(Default::default), duration)?;

    raw.hss1 = axes_raw.first().cloned();
    raw.hss2 = axes_raw.get(1).cloned();
    Ok(Scenario { name, description, plant, axes, initial_positions, sensors, config, windows, derived, resolved: raw })
}

fn resolve_integrator(r: &mut RawIntegrator) -> Res<Integrator> {
    let method = choice("integrator.method", &take(&mut r.method, "rk4".into()), &["rk4", "dopri5"])?;
    if method == "rk4" {
        only_keys("integrator", "integrator method \"rk4\"", r, &["method", "substeps"])?;
        let n = take(&mut r.substeps, 10);
        if !(1..=100_000).contains(&n) {
            return Err(bad("integrator.substeps", n, "an integer in [1, 100000]"));
        }
        Ok(Integrator::Rk4 { substeps: n as usize })
    } else {
        only_keys("integrator", "integrator method \"dopri5\"", r, &["method", "rtol"])?;
        let rtol = take(&mut r.rtol, 1e-8);
        if !(1e-14..1.0).contains(&rtol) {
            return Err(bad("integrator.rtol", rtol, "in [1e-14, 1)"));
        }
        Ok(Integrator::Dopri5 { rtol })
    }
}

fn resolve_actuator(key: &str, i: usize, a: &mut RawAxis, supply: Supply) -> Res<Actuator> {
    let d = reference::actuator(i);
    let c = a.cylinder.get_or_insert_with(Default::default);
    let key_cylinder = format!("{key}.cylinder");
    let k = Keys(&key_cylinder);
    let slots = [
        &mut c.piston_area,
        &mut c.stroke,
        &mut c.dead_volume_a,
        &mut c.dead_volume_b,
        &mut c.bulk_modulus,
        &mut c.leakage,
    ];
    let cylinder = k.cylinder(slots, &d.cylinder)?;
    let friction = FrictionParams {
        viscous: k.non_negative("viscous_friction", &mut c.viscous_friction, d.friction.viscous, si("N s/m"))?,
        coulomb: k.non_negative("coulomb_friction", &mut c.coulomb_friction, d.friction.coulomb, si("N"))?,
        coulomb_velocity: k.positive(
            "coulomb_velocity",
            &mut c.coulomb_velocity,
            d.friction.coulomb_velocity,
            si("m/s"),
        )?,
    };
    let end_stop = EndStopParams {
        stiffness: k.positive("end_stop_stiffness", &mut c.end_stop_stiffness, d.end_stop.stiffness, si("N/m"))?,
        damping: k.non_negative("end_stop_damping", &mut c.end_stop_damping, d.end_stop.damping, si("N s/m"))?,
    };
    let v = a.valve.get_or_insert_with(Default::default);
    let key_valve = format!("{key}.valve");
    let k = Keys(&key_valve);
    let dv = d.valve.params;
    let spool = reference::lab_spool();
    let dynamics = take(&mut v.spool_dynamics, false);
    let spool_frequency =
        k.positive("spool_frequency_hz", &mut v.spool_frequency_hz, spool.natural_frequency, Unit("Hz", TAU))?;
    let spool_damping = k.positive("spool_damping", &mut v.spool_damping, spool.damping, si(""))?;
    let valve = ValveParams {
        rated_flow: k.positive("rated_flow_lpm", &mut v.rated_flow_lpm, dv.rated_flow, IN_LPM)?,
        rated_drop: k.positive("rated_drop_bar", &mut v.rated_drop_bar, dv.rated_drop, IN_BAR)?,
        transition_pressure: k.positive(
            "transition_pressure_bar",
            &mut v.transition_pressure_bar,
            dv.transition_pressure,
            IN_BAR,
        )?,
        spool: dynamics.then_some(SpoolParams { natural_frequency: spool_frequency, damping: spool_damping }),
    };
    Ok(Actuator { cylinder, valve: Valve::new(valve), supply, friction, end_stop })
}

fn resolve_mount(key: &str, i: usize, m: &mut RawMount) -> Res<MountParams> {
    let d = reference::mount(i);
    Ok(MountParams {
        a: check_positive(&format!("{key}.a"), take(&mut m.a, d.a), "m")?,
        b: check_positive(&format!("{key}.b"), take(&mut m.b, d.b), "m")?,
        phi: check_in(&format!("{key}.phi_deg"), take(&mut m.phi_deg, d.phi.to_degrees()), -180.0, 180.0, "deg")?
            .to_radians(),
        l_min: check_positive(&format!("{key}.l_min"), take(&mut m.l_min, d.l_min), "m")?,
    })
}

fn resolve_arm(p: &mut RawPlant, duration: f64) -> Res<(ArmParams, Payload)> {
    let d = reference::arm();
    let a = p.arm.get_or_insert_with(Default::default);
    let k = |f: &str| format!("plant.arm.{f}");
    let l1 = check_positive(&k("l1"), take(&mut a.l1, d.l1), "m")?;
    let l2 = check_positive(&k("l2"), take(&mut a.l2, d.l2), "m")?;
    let m1 = check_positive(&k("m1"), take(&mut a.m1, d.m1), "kg")?;
    let m2 = check_positive(&k("m2"), take(&mut a.m2, d.m2), "kg")?;
    let arm = ArmParams {
        l1,
        l2,
        m1,
        m2,
        lc1: check_in(&k("lc1"), take(&mut a.lc1, d.lc1), 0.0, l1, "m (along link 1)")?,
        lc2: check_in(&k("lc2"), take(&mut a.lc2, d.lc2), 0.0, l2, "m (along link 2)")?,
        i1: check_non_negative(&k("i1"), take(&mut a.i1, m1 * l1 * l1 / 12.0), "kg m^2")?,
        i2: check_non_negative(&k("i2"), take(&mut a.i2, m2 * l2 * l2 / 12.0), "kg m^2")?,
        gravity: check_non_negative(&k("gravity"), take(&mut a.gravity, d.gravity), "m/s^2")?,
    };
    let initial_mass = check_non_negative(&k("payload"), take(&mut a.payload, reference::PAYLOAD), "kg")?;
    let mut steps = Vec::new();
    let mut total = initial_mass;
    for (j, s) in p.payload_steps.get_or_insert_with(Vec::new).iter_mut().enumerate() {
        let key = format!("plant.payload_steps[{j}]");
        let time = s.time.ok_or_else(|| InputError(format!("{key}.time is missing (the time of the step, s)")))?;
        let mass = s.mass.ok_or_else(|| InputError(format!("{key}.mass is missing (the mass added, kg)")))?;
        check_in(&format!("{key}.time"), time, 0.0, duration, "s (the run)")?;
        total += check_finite(&format!("{key}.mass"), mass, "kg")?;
        if total < 0.0 {
            return Err(bad(
                &format!("{key}.mass"),
                mass,
                format!(">= {} kg, so that the payload stays >= 0", mass - total),
            ));
        }
        steps.push((time, mass));
    }
    Ok((arm, Payload { initial_mass, steps }))
}

fn resolve_measurement(m: &mut RawMeasurement, sample_rate: f64) -> Res<SensorModel> {
    let kind = choice("measurement.kind", &take(&mut m.kind, "ideal".into()), &["ideal", "laboratory"])?;
    if kind == "ideal" {
        only_keys("measurement", "measurement kind \"ideal\"", m, &["kind"])?;
        return Ok(SensorModel::Ideal);
    }
    let d = LabSensors::paper();
    let nyquist = 0.5 * sample_rate;
    let cutoff = |key: &str, v: f64| {
        if v.is_finite() && v > 0.0 && v < nyquist {
            Ok(v)
        } else {
            Err(bad(
                key,
                v,
                format!("in (0, {nyquist}) Hz, below the Nyquist frequency of sample_rate = {sample_rate} Hz"),
            ))
        }
    };
    let k = Keys("measurement");
    Ok(SensorModel::Laboratory(LabSensors {
        position_noise: k.non_negative("position_noise_um", &mut m.position_noise_um, d.position_noise, IN_UM)?,
        position_resolution: k.non_negative(
            "position_resolution_um",
            &mut m.position_resolution_um,
            d.position_resolution,
            IN_UM,
        )?,
        pressure_noise: k.non_negative("pressure_noise_bar", &mut m.pressure_noise_bar, d.pressure_noise, IN_BAR)?,
        filter_cutoff: cutoff("measurement.filter_cutoff_hz", take(&mut m.filter_cutoff_hz, d.filter_cutoff))?,
        velocity_filter_cutoff: cutoff(
            "measurement.velocity_filter_cutoff_hz",
            take(&mut m.velocity_filter_cutoff_hz, d.velocity_filter_cutoff),
        )?,
    }))
}

fn resolve_reference(key: &str, r: &mut RawReference, stroke: f64) -> Res<Reference> {
    let kind = choice(&format!("{key}.kind"), &take(&mut r.kind, "sweep".into()), &["sweep", "none"])?;
    if kind == "none" {
        only_keys(key, "reference kind \"none\"", r, &["kind"])?;
        return Ok(Reference::None);
    }
    let Reference::Cosine { centre, amplitude, period } = Reference::sweep(stroke, reference::SWEEP_PERIOD) else {
        unreachable!("a sweep is a cosine")
    };
    let centre = check_in(&format!("{key}.centre"), take(&mut r.centre, centre), 0.0, stroke, "m")?;
    let amplitude = check_non_negative(&format!("{key}.amplitude"), take(&mut r.amplitude, amplitude), "m")?;
    let period = check_positive(&format!("{key}.period"), take(&mut r.period, period), "s")?;
    if centre - amplitude < 0.0 || centre + amplitude > stroke {
        return Err(bad(
            &format!("{key}.amplitude"),
            amplitude,
            format!("<= {} m, so that the reference stays in the stroke [0, {stroke}] m", centre.min(stroke - centre)),
        ));
    }
    Ok(Reference::Cosine { centre, amplitude, period })
}

fn resolve_windows(m: &mut RawMetrics, duration: f64) -> Res<Vec<(String, Window)>> {
    let mut out = vec![("whole run".to_string(), Window { start: 0.0, end: duration })];
    for (j, w) in m.windows.get_or_insert_with(Vec::new).iter_mut().enumerate() {
        let key = format!("metrics.windows[{j}]");
        let start = check_in(&format!("{key}.start"), take(&mut w.start, 0.0), 0.0, duration, "s")?;
        let end = check_in(&format!("{key}.end"), take(&mut w.end, duration), 0.0, duration, "s")?;
        if end <= start {
            return Err(bad(&format!("{key}.end"), end, format!("> {key}.start = {start} s")));
        }
        let name = take(&mut w.name, format!("[{start}, {end}] s"));
        out.push((name, Window { start, end }));
    }
    Ok(out)
}

fn resolve_control(c: &mut RawControl, ctx: &AxisContext) -> Res<(Controller, Vec<Derived>)> {
    let default_kind = if ctx.has_reference { "linear" } else { "open-loop" };
    let kind = choice(
        &format!("{}.kind", ctx.key),
        &take(&mut c.kind, default_kind.into()),
        &["open-loop", "linear", "flpc", "flsc", "aflsc"],
    )?;
    if kind != "open-loop" && !ctx.has_reference {
        return Err(InputError(format!(
            "{}.kind = {kind:?} tracks a reference, but the axis's reference.kind is \"none\"",
            ctx.key
        )));
    }
    match kind {
        "open-loop" => resolve_signal(c, ctx).map(|s| (Controller::OpenLoop(s), Vec::new())),
        "linear" => resolve_linear(c, ctx),
        "flpc" => resolve_flpc(c, ctx),
        _ => resolve_flsc(c, ctx, kind == "aflsc"),
    }
}

/// Default poles: model.md section 6's simulation scenarios.
const FLPC_POLES: [&str; 3] = ["-150", "-100+40i", "-100-40i"];
const FLSC_POLES: [&str; 2] = ["-100+40i", "-100-40i"];
/// Default pressure feedback lambda [m/(s Pa)] (model.md section 4).
const LAMBDA: f64 = 1e-8;
/// Default adaptation gains (model.md section 6's starting point).
const GAMMA: [f64; 3] = [10.0, 1000.0, 1000.0];

/// Parses `poles` and turns them into the `N` gains of `prod (s - p_i)`.
fn gains_from_poles<const N: usize>(key: &str, poles: &[String]) -> Res<[f64; N]> {
    if poles.len() != N {
        return Err(bad(
            key,
            format!("{poles:?}"),
            format!("a list of {N} poles (the error equation is of order {N})"),
        ));
    }
    let mut parsed = Vec::with_capacity(N);
    for p in poles {
        parsed.push(
            parse_pole(p).ok_or_else(|| {
                bad(key, format!("{p:?}"), "a pole written like \"-150\", \"-100+40i\" or \"-100-40i\"")
            })?,
        );
    }
    let k = characteristic_coefficients(key, &parsed)?;
    Ok(std::array::from_fn(|i| k[i]))
}

fn resolve_flpc(c: &mut RawControl, ctx: &AxisContext) -> Res<(Controller, Vec<Derived>)> {
    let key = &ctx.key;
    only_keys(key, "control kind \"flpc\"", c, &["kind", "poles", "model"])?;
    let poles = take(&mut c.poles, FLPC_POLES.iter().map(|p| p.to_string()).collect());
    let gains: [f64; 3] = gains_from_poles(&format!("{key}.poles"), &poles)?;
    let model = resolve_model(&format!("{key}.model"), c.model.get_or_insert_with(Default::default), &ctx.model)?;
    let derived = vec![
        derived("k_a", gains[0], "1/s"),
        derived("k_v", gains[1], "1/s^2"),
        derived("k_p", gains[2], "1/s^3"),
        derived("M^_eq", model.mass, "kg"),
        derived("B^_t", model.viscous, "N s/m"),
        derived("beta^", model.cylinder.bulk_modulus, "Pa"),
    ];
    Ok((Controller::Flpc(Flpc::new(model, gains)), derived))
}

fn resolve_flsc(c: &mut RawControl, ctx: &AxisContext, adaptive: bool) -> Res<(Controller, Vec<Derived>)> {
    let key = &ctx.key;
    if adaptive {
        only_keys(key, "control kind \"aflsc\"", c, &["kind", "poles", "lambda", "gamma", "alpha", "model"])?;
    } else {
        only_keys(key, "control kind \"flsc\"", c, &["kind", "poles", "lambda", "model"])?;
    }
    let poles = take(&mut c.poles, FLSC_POLES.iter().map(|p| p.to_string()).collect());
    let gains: [f64; 2] = gains_from_poles(&format!("{key}.poles"), &poles)?;
    let lambda = check_non_negative(&format!("{key}.lambda"), take(&mut c.lambda, LAMBDA), "m/(s Pa)")?;
    let model = resolve_model(&format!("{key}.model"), c.model.get_or_insert_with(Default::default), &ctx.model)?;
    let law = FlscLaw { model, gains, lambda };
    let a0 = law.nominal_estimates();
    let mut derived = vec![
        derived("k_v", gains[0], "1/s"),
        derived("k_p", gains[1], "1/s^2"),
        derived("lambda", lambda, "m/(s Pa)"),
        derived("a^1(0)", a0[0], "s"),
        derived("a^2(0)", a0[1], ""),
        derived("a^3(0)", a0[2], "m/s"),
    ];
    if !adaptive {
        return Ok((Controller::Flsc(Flsc::new(law)), derived));
    }
    let triple = |name: &str, slot: &mut Option<Vec<f64>>, default: [f64; 3]| -> Res<[f64; 3]> {
        let k = format!("{key}.{name}");
        let v = take(slot, default.to_vec());
        if v.len() != 3 {
            return Err(bad(&k, format!("{v:?}"), "a list of 3 gains, for a^1, a^2, a^3"));
        }
        for x in &v {
            check_non_negative(&k, *x, "")?;
        }
        Ok([v[0], v[1], v[2]])
    };
    let gamma = triple("gamma", &mut c.gamma, GAMMA)?;
    let alpha = triple("alpha", &mut c.alpha, [0.0; 3])?;
    for j in 0..3 {
        derived.push(self::derived(&format!("gamma_{}", j + 1), gamma[j], ""));
    }
    for j in 0..3 {
        derived.push(self::derived(&format!("alpha_{}", j + 1), alpha[j], ""));
    }
    Ok((Controller::Aflsc(Aflsc::new(law, gamma, alpha)), derived))
}

fn resolve_signal(c: &mut RawControl, ctx: &AxisContext) -> Res<Signal> {
    let key = &ctx.key;
    let k = |f: &str| format!("{key}.{f}");
    let signal =
        choice(&k("signal"), &take(&mut c.signal, "constant".into()), &["constant", "step", "sine", "chirp", "csv"])?;
    let kind = format!("signal {signal:?}");
    let command = |name: &str, v: f64| check_in(&k(name), v, -1.0, 1.0, "(normalised spool command)");
    Ok(match signal {
        "constant" => {
            only_keys(key, &kind, c, &["kind", "signal", "value"])?;
            Signal::Constant { value: command("value", take(&mut c.value, 0.0))? }
        }
        "step" => {
            only_keys(key, &kind, c, &["kind", "signal", "time", "initial", "final"])?;
            Signal::Step {
                time: check_finite(&k("time"), take(&mut c.time, 0.0), "s")?,
                initial: command("initial", take(&mut c.initial, 0.0))?,
                final_value: command("final", take(&mut c.final_value, 0.1))?,
            }
        }
        "sine" => {
            only_keys(key, &kind, c, &["kind", "signal", "amplitude", "frequency", "phase_deg", "offset"])?;
            Signal::Sine {
                amplitude: command("amplitude", take(&mut c.amplitude, 0.1))?,
                frequency: check_non_negative(&k("frequency"), take(&mut c.frequency, 1.0), "Hz")?,
                phase: check_finite(&k("phase_deg"), take(&mut c.phase_deg, 0.0), "deg")?.to_radians(),
                offset: command("offset", take(&mut c.offset, 0.0))?,
            }
        }
        "chirp" => {
            only_keys(key, &kind, c, &["kind", "signal", "amplitude", "f0", "f1", "sweep_time", "offset"])?;
            Signal::Chirp {
                amplitude: command("amplitude", take(&mut c.amplitude, 0.1))?,
                f0: check_non_negative(&k("f0"), take(&mut c.f0, 0.1), "Hz")?,
                f1: check_non_negative(&k("f1"), take(&mut c.f1, 10.0), "Hz")?,
                duration: check_positive(&k("sweep_time"), take(&mut c.sweep_time, ctx.duration), "s")?,
                offset: command("offset", take(&mut c.offset, 0.0))?,
            }
        }
        _ => {
            only_keys(key, &kind, c, &["kind", "signal", "file"])?;
            let file = c
                .file
                .clone()
                .ok_or_else(|| InputError(format!("{} is missing: the CSV file of (t, u) rows", k("file"))))?;
            let path = ctx.base_dir.join(&file);
            let (t, u) = read_signal_csv(&path, &k("file"))?;
            Signal::Table { t, u }
        }
    })
}

/// Reads a CSV of `(t [s], u [-])` rows; a header row is allowed.
fn read_signal_csv(path: &PathBuf, key: &str) -> Res<(Vec<f64>, Vec<f64>)> {
    let text =
        std::fs::read_to_string(path).map_err(|e| InputError(format!("{key}: cannot read {}: {e}", path.display())))?;
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(false)
        .trim(csv::Trim::All)
        .comment(Some(b'#'))
        .from_reader(text.as_bytes());
    let (mut t, mut u) = (Vec::new(), Vec::new());
    for (line, rec) in reader.records().enumerate() {
        let rec = rec.map_err(|e| InputError(format!("{}: {e}", path.display())))?;
        let at = |i: usize| rec.get(i).map(str::parse::<f64>);
        match (at(0), at(1)) {
            (Some(Ok(ti)), Some(Ok(ui))) => {
                let loc = format!("{}, row {}", path.display(), line + 1);
                check_finite(&format!("{loc}: t"), ti, "s")?;
                check_in(&format!("{loc}: u"), ui, -1.0, 1.0, "")?;
                if let Some(&last) = t.last()
                    && ti <= last
                {
                    return Err(bad(&format!("{loc}: t"), ti, format!("> {last} s (times strictly increasing)")));
                }
                t.push(ti);
                u.push(ui);
            }
            _ if line == 0 => {} // header
            _ => {
                return Err(InputError(format!("{}, row {}: expected two numbers `t, u`", path.display(), line + 1)));
            }
        }
    }
    if t.is_empty() {
        return Err(InputError(format!("{key}: {} holds no (t, u) rows", path.display())));
    }
    Ok((t, u))
}

fn resolve_linear(c: &mut RawControl, ctx: &AxisContext) -> Res<(Controller, Vec<Derived>)> {
    let key = &ctx.key;
    only_keys(key, "control kind \"linear\"", c, &["kind", "gain_margin", "k_p", "velocity_feedforward", "model"])?;
    let model = resolve_model(&format!("{key}.model"), c.model.get_or_insert_with(Default::default), &ctx.model)?;
    let lin = LinearisedAxis::at(&model, 0.5 * model.cylinder.stroke);
    let k_p = match (c.k_p, c.gain_margin) {
        (Some(_), Some(_)) => {
            return Err(InputError(format!("{key}: give either k_p or gain_margin, not both")));
        }
        (Some(k_p), None) => check_positive(&format!("{key}.k_p"), k_p, "1/m")?,
        (None, gm) => {
            let gm = take(&mut c.gain_margin, gm.unwrap_or(2.0));
            if !(gm.is_finite() && gm > 1.0) {
                return Err(bad(&format!("{key}.gain_margin"), gm, "> 1 (a factor; 2 is 6 dB)"));
            }
            lin.gain_for_margin(gm)
        }
    };
    let ff = take(&mut c.velocity_feedforward, true);
    let gains = LinearGains { k_p, k_ff: if ff { lin.feedforward_gain() } else { 0.0 } };
    let derived = vec![
        derived("K_p", gains.k_p, "1/m"),
        derived("K_ff", gains.k_ff, "s/m"),
        derived("gain margin", lin.gain_margin(gains.k_p), ""),
        derived("w_h", lin.natural_frequency(), "rad/s"),
        derived("zeta_h", lin.damping_ratio(), ""),
    ];
    Ok((Controller::Linear(gains), derived))
}

/// The controller's model: the nominal plant values unless overridden.
fn resolve_model(key: &str, m: &mut RawModel, nominal: &AxisModel) -> Res<AxisModel> {
    let k = Keys(key);
    // The nominal valve coefficient is reported as the rated flow at 35 bar.
    let rated_drop = k.positive("rated_drop_bar", &mut m.rated_drop_bar, 35.0 * BAR, IN_BAR)?;
    let rated_flow =
        k.positive("rated_flow_lpm", &mut m.rated_flow_lpm, nominal.valve_coefficient * rated_drop.sqrt(), IN_LPM)?;
    let slots = [
        &mut m.piston_area,
        &mut m.stroke,
        &mut m.dead_volume_a,
        &mut m.dead_volume_b,
        &mut m.bulk_modulus,
        &mut m.leakage,
    ];
    Ok(AxisModel {
        cylinder: k.cylinder(slots, &nominal.cylinder)?,
        valve_coefficient: rated_flow / rated_drop.sqrt(),
        transition_pressure: k.positive(
            "transition_pressure_bar",
            &mut m.transition_pressure_bar,
            nominal.transition_pressure,
            IN_BAR,
        )?,
        supply: k.supply(&mut m.supply_pressure_bar, &mut m.tank_pressure_bar, &nominal.supply)?,
        mass: k.positive("mass", &mut m.mass, nominal.mass, si("kg"))?,
        viscous: k.non_negative("viscous_friction", &mut m.viscous_friction, nominal.viscous, si("N s/m"))?,
        load_force: k.finite("load_force", &mut m.load_force, nominal.load_force, si("N"))?,
    })
}

/// Writes the resolved scenario as TOML.
pub fn to_toml(raw: &RawScenario) -> String {
    let body = toml::to_string(raw).expect("a scenario of plain numbers, strings and tables serialises");
    format!("# Resolved hydroservo scenario: every default written out.\n{body}")
}
