//! A scenario file → validated library objects: the top-level keys, the
//! axes, and the order in which the parts are resolved (timing, integrator,
//! plant, sensors, the RK4 step, each axis's reference and controller, the
//! rest state, the windows). Every key of every part is declared once, in
//! the part's module; this module only puts them together.

use std::cell::RefCell;
use std::path::Path;

use hydroservo::control::{AxisModel, ControlLaw};
use hydroservo::error::{require_in, require_positive, short};
use hydroservo::math::UM;
use hydroservo::plant::kinds::MAX_MASS_AXES;
use hydroservo::plant::{AxisStart, Plant, PlantVisitor};
use hydroservo::reference;
use hydroservo::sensing::SensorModel;
use hydroservo::sim::closed_loop::{Axis, SimConfig};
use hydroservo::sim::metrics::Window;
use hydroservo::time_signal::Signal;

use super::control::{self, AxisContext, CONTROL_KINDS};
use super::document::{Document, Path as KeyPath};
use super::hydraulics::{self, CYLINDER, MOUNT, VALVE};
use super::keys::{DefaultValue::*, IN_BAR, Key, Range::*, TableSpec, si};
use super::numerics::{INTEGRATOR_KINDS, check_step};
use super::plant::{AXIS_NAMES, LOAD, PLANT_KINDS, PlantKind};
use super::references::REFERENCE_KINDS;
use super::sensors::MEASUREMENT_KINDS;
use super::supply::{SUPPLY_KINDS, SupplyChoice};
use super::table::{Table, bad};
use super::validated::{AxisSpec, Scenario};
use crate::error::{InputError, Res};

/// `[axis.NAME]` (or, in the earlier form, `[hss1]` and `[hss2]`): one
/// cylinder, its valve, mount or load, how it starts, its reference and its
/// controller.
pub const AXIS: TableSpec = TableSpec {
    path: "axis.NAME",
    defaults: None,
    doc: "one axis: a valve-controlled cylinder, how it starts, its reference and its controller",
    groups: &[&[
        Key::number(
            "initial_position",
            si("m"),
            Depends("in [0, S], the stroke"),
            Computed("the reference at t = 0, mid stroke without one"),
            "piston position at t = 0",
        ),
        Key::number("initial_velocity", si("m/s"), Finite, Si(0.0), "piston velocity at t = 0"),
        Key::number(
            "initial_pressure_a_bar",
            IN_BAR,
            NonNegative,
            Absent("static balance: A_A p_A - A_B p_B carries the load, p_A + p_B = p_S + p_T"),
            "chamber A pressure at t = 0, absolute",
        ),
        Key::number(
            "initial_pressure_b_bar",
            IN_BAR,
            NonNegative,
            Absent("static balance"),
            "chamber B pressure at t = 0, absolute",
        ),
        Key::table("cylinder", &CYLINDER, "the cylinder"),
        Key::table("valve", &VALVE, "the servo valve"),
        Key::table("mount", &MOUNT, "the mount on the arm (robot and three-link)"),
        Key::table("load", &LOAD, "the body the axis moves (masses plant only)"),
        Key::kinds("reference", &REFERENCE_KINDS, "the reference the axis tracks"),
        Key::kinds("control", &CONTROL_KINDS, "the axis's controller"),
    ]],
};

/// `[[metrics.windows]]`.
pub const WINDOW: TableSpec = TableSpec {
    path: "metrics.windows",
    defaults: None,
    doc: "a window for the error metrics of metrics.json (any number; the whole run is always one)",
    groups: &[&[
        Key::text("name", Computed("\"[start, end] s\""), "its name in metrics.json"),
        Key::number("start", si("s"), Depends("in [0, duration]"), Si(0.0), "start of the window"),
        Key::number("end", si("s"), Depends("in (start, duration]"), Computed("the duration"), "end of the window"),
    ]],
};

/// `[metrics]`.
pub const METRICS: TableSpec = TableSpec {
    path: "metrics",
    defaults: None,
    doc: "the error metrics",
    groups: &[&[Key::tables("windows", &WINDOW, "windows besides the whole run")]],
};

/// The scenario file's top level.
pub const SCENARIO: TableSpec = TableSpec {
    path: "",
    defaults: None,
    doc: "the scenario: timing, numerics, plant, sensors, axes and metrics",
    groups: &[&[
        Key::text("name", Computed("the file's name"), "the scenario's name in outputs"),
        Key::text("description", Text(""), "one line on what it shows"),
        Key::number("duration", si("s"), Depends("> 0, a whole number of samples"), Si(12.0), "simulated time"),
        Key::number(
            "sample_rate",
            si("Hz"),
            Positive,
            Si(1000.0),
            "the controllers' rate f_s (zero-order hold between samples)",
        ),
        Key::integer(
            "record_every",
            Depends("in [1, samples]"),
            Si(1.0),
            "a row of trajectory.csv every this many samples, and the last; the metrics see every sample",
        ),
        Key::integer(
            "seed",
            Depends(">= 0"),
            Si(0.0),
            "seed of the sensor noise: the same seed gives the same run bit for bit",
        ),
        Key::kinds("integrator", &INTEGRATOR_KINDS, "how the plant is integrated between samples"),
        Key::kinds("plant", &PLANT_KINDS, "the plant"),
        Key::kinds("supply", &SUPPLY_KINDS, "what feeds the valves"),
        Key::kinds("measurement", &MEASUREMENT_KINDS, "what the controllers see"),
        Key::table("metrics", &METRICS, "the error metrics"),
        Key::named("axis", &AXIS, "the axes, one [axis.NAME] each, in the plant's order (joint 1 first)"),
        Key::table("hss1", &AXIS, "axis 1 in the earlier form of the robot and actuator plants, for [axis.hss1]"),
        Key::table("hss2", &AXIS, "axis 2 in the earlier form (robot), for [axis.hss2]"),
    ]],
};

/// Validates the document and fills in every default. `name` is the
/// scenario's identifier when the file does not give one; `base_dir`
/// anchors relative paths (CSV inputs).
pub fn resolve(doc: &Document, name: &str, base_dir: &Path) -> Res<Scenario> {
    let mut top = Table::of(doc, KeyPath::root(), &SCENARIO, "a scenario")?;
    let name = top.text_or("name", name);
    let description = top.text_or("description", "");
    let duration = require_positive("duration", top.number_unchecked("duration", 12.0), "s")?;
    let sample_rate = top.number("sample_rate")?;
    let intervals = duration * sample_rate;
    if !(1.0..=1.0e8).contains(&intervals) {
        return Err(bad("duration * sample_rate", intervals, "between 1 and 1e8 samples"));
    }
    // The run ends on a sample: a duration between two would end on the next.
    if (intervals - intervals.round()).abs() > 1e-9 * intervals {
        let (below, above) = (intervals.floor() / sample_rate, intervals.ceil() / sample_rate);
        return Err(bad(
            "duration",
            duration,
            format!("a whole number of samples at sample_rate = {sample_rate} Hz (e.g. {below} s or {above} s)"),
        ));
    }
    let samples = intervals.round() as i64;
    let record_every = top.integer("record_every")?;
    if !(1..=samples).contains(&record_every) {
        return Err(bad(
            "record_every",
            record_every,
            format!("a whole number of samples in [1, {samples}] (the run)"),
        ));
    }
    let seed = top.integer("seed")?;
    if seed < 0 {
        return Err(bad("seed", seed, ">= 0"));
    }
    let (mut t, method, _) = top.kind_table("integrator", &INTEGRATOR_KINDS, "rk4")?;
    let integrator = (method.resolve)(&mut t)?;
    top.put_table("integrator", t);
    let config = SimConfig { sample_rate, duration, integrator, seed: seed as u64 };

    let (mut p, kind, _) = top.kind_table("plant", &PLANT_KINDS, "robot")?;
    let (mut axes_t, legacy) = axis_tables(&mut top, kind.name, &kind.resolve)?;
    let paths: Vec<String> = axes_t.iter().map(|(_, a)| a.path().to_string()).collect();
    let supply = resolve_supply(&mut top, &mut p, &kind.resolve, legacy)?;
    let plant = (kind.resolve.build)(&mut p, &mut axes_t, &supply, duration)?;
    top.put_table("plant", p);
    let n_axes = axes_t.len();

    let nominal = plant.visit(NominalModels);
    let (mut m, sensors_kind, estimator) = top.kind_table("measurement", &MEASUREMENT_KINDS, "ideal")?;
    let sensors = (sensors_kind.resolve)(&mut m, sample_rate, estimator)?;
    top.put_table("measurement", m);
    if let SensorModel::Laboratory(lab) = &sensors {
        let stroke = (0..n_axes).map(|i| plant.actuator(i).cylinder.stroke).fold(f64::INFINITY, f64::min);
        for (key, v) in [("position_noise_um", lab.position_noise), ("position_resolution_um", lab.position_resolution)]
        {
            if v >= stroke {
                return Err(bad(
                    &format!("measurement.{key}"),
                    short(v / UM),
                    format!(
                        "< the shortest stroke, {} um: the sensor would not see the piston move",
                        short(stroke / UM)
                    ),
                ));
            }
        }
    }

    let warnings = RefCell::new(Vec::new());
    check_step(&nominal, &paths, kind.resolve.mass_from, sample_rate, config.integrator)?;
    let mut axes = Vec::new();
    for (i, (name, a)) in axes_t.iter_mut().enumerate() {
        let key = a.path().to_string();
        let stroke = plant.actuator(i).cylinder.stroke;
        let (mut r, reference_kind, _) = a.kind_table("reference", &REFERENCE_KINDS, "sweep")?;
        let reference = (reference_kind.resolve)(&mut r, stroke, sample_rate)?;
        a.put_table("reference", r);
        // A step the run never reaches is legal but surely not meant.
        if let Some(Signal::Step { time, .. } | Signal::SmoothStep { time, .. }) = reference
            && time >= duration
        {
            warnings.borrow_mut().push(format!(
                "{key}.reference.time = {}: at or after the end of the run (duration = {} s), so the step never happens",
                short(time),
                short(duration)
            ));
        }
        let ctx = AxisContext {
            model: nominal[i],
            has_reference: reference.is_some(),
            base_dir,
            duration,
            sample_rate,
            warnings: &warnings,
        };
        let (controller, control_kind) = control::resolve(a, &ctx)?;
        if controller.needs().signals.acceleration && !sensors.provides().acceleration {
            return Err(InputError::Message(format!(
                "{key}.control.kind = {:?} needs the piston acceleration, which measurement.kind = {:?} does not provide (only \"ideal\" does)",
                control_kind, sensors_kind.name
            )));
        }
        let start = axis_start(a, reference.as_ref().map_or(0.5 * stroke, |r| r.sample(0.0).position), stroke)?;
        axes.push(AxisSpec { name: name.clone(), key, axis: Axis { controller, reference }, start });
    }

    // The initial state must exist (static balance within the supply).
    let starts: Vec<AxisStart> = axes.iter().map(|a| a.start).collect();
    plant.visit(StartState(&starts)).map_err(|e| match e {
        InputError::Invalid(e) => InputError::Invalid((kind.resolve.keys)(e, &paths)),
        other => other,
    })?;

    let mut metrics = top.table("metrics")?;
    let windows = resolve_windows(&mut metrics, duration)?;
    top.put_table("metrics", metrics);
    if legacy {
        for (name, a) in axes_t {
            top.put_table(&name, a);
        }
    } else {
        top.put_named("axis", axes_t);
    }
    Ok(Scenario {
        name,
        description,
        plant,
        axes,
        sensors,
        config,
        record_every: record_every as usize,
        windows,
        warnings: warnings.into_inner(),
        resolved: top.finish(),
    })
}

/// The controllers' nominal models of every axis.
struct NominalModels;

impl PlantVisitor for NominalModels {
    type Output = Vec<AxisModel>;
    fn visit<P: Plant<N, A>, const N: usize, const A: usize>(self, plant: &P) -> Vec<AxisModel> {
        AxisModel::nominal_models(plant).to_vec()
    }
}

/// Whether the plant can start as the axes say.
struct StartState<'a>(&'a [AxisStart]);

impl PlantVisitor for StartState<'_> {
    type Output = Res<()>;
    fn visit<P: Plant<N, A>, const N: usize, const A: usize>(self, plant: &P) -> Res<()> {
        let starts: [AxisStart; A] = std::array::from_fn(|i| self.0[i]);
        plant.start_state(0.0, &starts)?;
        Ok(())
    }
}

/// The longest name an axis takes.
const MAX_AXIS_NAME: usize = 24;

/// The axes' tables with their names, and whether the file names them in
/// the earlier form (`[hss1]`, `[hss2]`).
fn axis_tables<'d>(top: &mut Table<'d>, plant: &str, kind: &PlantKind) -> Res<(Vec<(String, Table<'d>)>, bool)> {
    let named = top.has("axis");
    let legacy: Vec<&str> = AXIS_NAMES.iter().copied().filter(|n| top.has(n)).collect();
    if named && !legacy.is_empty() {
        return Err(InputError::Message(format!(
            "[{}] and [axis.*] both given: name the axes one way, [axis.NAME] ([{0}] is the earlier form of [axis.{0}])",
            legacy[0]
        )));
    }
    if named {
        let axes = top.named("axis")?;
        for (name, _) in &axes {
            let ok = name.len() <= MAX_AXIS_NAME
                && name.starts_with(|c: char| c.is_ascii_alphabetic())
                && name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-');
            if !ok {
                return Err(bad(
                    &format!("axis.{name:?}"),
                    format!("{name:?}"),
                    format!(
                        "an axis name: a letter, then letters, digits, '_' or '-', at most {MAX_AXIS_NAME} characters"
                    ),
                ));
            }
        }
        let n = axes.len();
        match kind.axes {
            Some(want) if n != want => {
                return Err(InputError::Message(format!(
                    "plant.kind = {plant:?} drives {want} axes; the file gives {n}: {}",
                    axes.iter().map(|(name, _)| format!("[axis.{name}]")).collect::<Vec<_>>().join(", ")
                )));
            }
            None if !(1..=MAX_MASS_AXES).contains(&n) => {
                return Err(InputError::Message(format!(
                    "plant.kind = {plant:?} takes 1 to {MAX_MASS_AXES} axes; the file gives {n}"
                )));
            }
            _ => {}
        }
        return Ok((axes, false));
    }
    let Some(want) = kind.axes.filter(|_| kind.legacy_supply) else {
        return Err(InputError::Message(match legacy.first() {
            Some(old) => format!("plant.kind = {plant:?} names its axes [axis.NAME]: write [{old}] as [axis.{old}]"),
            None => format!(
                "plant.kind = {plant:?} needs its axes: an [axis.NAME] table each ({}), in the plant's order",
                kind.axes.map_or(format!("1 to {MAX_MASS_AXES}"), |n| n.to_string())
            ),
        }));
    };
    if let Some(extra) = AXIS_NAMES[want..].iter().find(|n| legacy.contains(n)) {
        return Err(InputError::Message(format!(
            "{extra}: the {plant} plant has {} cylinder{}, {}; remove the [{extra}] section",
            ["no", "one", "two"].get(want).copied().unwrap_or("more"),
            if want == 1 { "" } else { "s" },
            AXIS_NAMES[..want].join(", ")
        )));
    }
    let axes = AXIS_NAMES[..want].iter().map(|n| Ok((n.to_string(), top.table(n)?))).collect::<Res<Vec<_>>>()?;
    Ok((axes, true))
}

/// The supply: `[supply]`, or the constant pressures in `[plant]` of the
/// earlier form (the robot's and actuator's), not both.
fn resolve_supply(top: &mut Table, p: &mut Table, kind: &PlantKind, legacy: bool) -> Res<SupplyChoice> {
    let given = top.has("supply");
    if kind.legacy_supply {
        let in_plant: Vec<&str> =
            ["supply_pressure_bar", "tank_pressure_bar"].into_iter().filter(|k| p.has(k)).collect();
        if given && !in_plant.is_empty() {
            return Err(InputError::Message(format!(
                "{} and [supply] both given: give the supply once, in [supply] (kind = \"constant\", supply_pressure_bar, tank_pressure_bar)",
                p.key_name(in_plant[0])
            )));
        }
        if !in_plant.is_empty() || (legacy && !given) {
            return Ok(SupplyChoice::Constant(hydraulics::supply(p, &reference::supply())?));
        }
    }
    let (mut t, supply_kind, _) = top.kind_table("supply", &SUPPLY_KINDS, "constant")?;
    let supply = (supply_kind.resolve)(&mut t)?;
    top.put_table("supply", t);
    Ok(supply)
}

/// How axis table `a` starts: `default_position` without an
/// `initial_position`, at rest in static balance unless it says otherwise.
fn axis_start(a: &mut Table, default_position: f64, stroke: f64) -> Res<AxisStart> {
    let position = a.number_unchecked("initial_position", default_position);
    require_in(&a.key_name("initial_position"), position, 0.0, stroke, "m (the stroke)")?;
    let velocity = a.number("initial_velocity")?;
    let pressure_a = a.optional_number("initial_pressure_a_bar")?;
    let pressure_b = a.optional_number("initial_pressure_b_bar")?;
    Ok(AxisStart { position, velocity, pressure_a, pressure_b })
}

/// Longest window name, in characters.
const WINDOW_NAME_CHARS: usize = 80;

/// A window's name is part of the metric columns' names (`hss1/NAME/rms_mm`
/// in `samples.csv`, a sweep limit's `metrics`) and of the sweep's figure
/// names: one line of at most [`WINDOW_NAME_CHARS`] characters, with no `/`
/// (which separates the parts of a metric's name). `run` and `sweep` read
/// windows here, so both accept the same names.
fn check_window_name(key: &str, name: &str) -> Res<()> {
    let allowed = format!("1 to {WINDOW_NAME_CHARS} characters, no '/' and no control character such as a newline");
    if name.is_empty()
        || name.chars().count() > WINDOW_NAME_CHARS
        || name.contains('/')
        || name.chars().any(char::is_control)
    {
        let shown: String = name.chars().take(WINDOW_NAME_CHARS).collect();
        let more = if shown.len() < name.len() { "…" } else { "" };
        return Err(bad(key, format!("{shown:?}{more}"), allowed));
    }
    Ok(())
}

fn resolve_windows(m: &mut Table, duration: f64) -> Res<Vec<(String, Window)>> {
    let mut out = vec![("whole run".to_string(), Window { start: 0.0, end: duration })];
    let mut tables = m.tables("windows")?;
    for w in &mut tables {
        let key = w.path().to_string();
        let start = w.number_in("start", 0.0, 0.0, duration, "s")?;
        let end = w.number_in("end", duration, 0.0, duration, "s")?;
        if end <= start {
            return Err(bad(&w.key_name("end"), end, format!("> {key}.start = {start} s")));
        }
        let name = w.text_or("name", &format!("[{start}, {end}] s"));
        check_window_name(&w.key_name("name"), &name)?;
        if let Some((_, other)) = out.iter().find(|(n, _)| *n == name) {
            let what = if name == out[0].0 {
                "the built-in window of the whole run".to_string()
            } else {
                format!("another window, [{}, {}] s", other.start, other.end)
            };
            return Err(bad(
                &w.key_name("name"),
                format!("{name:?}"),
                format!("a name not already taken ({what} is called so)"),
            ));
        }
        out.push((name, Window { start, end }));
    }
    m.put_tables("windows", tables);
    Ok(out)
}
