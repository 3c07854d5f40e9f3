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
use hydroservo::plant::{Plant, PlantVisitor};
use hydroservo::sensing::SensorModel;
use hydroservo::sim::closed_loop::{Axis, SimConfig};
use hydroservo::sim::integrator::Integrator;
use hydroservo::sim::metrics::Window;

use super::control::{self, AxisContext, CONTROL_KINDS};
use super::document::{Document, Path as KeyPath};
use super::hydraulics::{CYLINDER, MOUNT, VALVE};
use super::keys::{DefaultValue::*, Key, Range::*, TableSpec, si};
use super::numerics::{INTEGRATOR_KINDS, check_rk4_step};
use super::plant::{AXIS_NAMES, PLANT_KINDS};
use super::references::REFERENCE_KINDS;
use super::sensors::MEASUREMENT_KINDS;
use super::table::{Table, bad};
use super::validated::{AxisSpec, Scenario};
use crate::error::{InputError, Res};

/// `[hssN]`: one cylinder, its valve, mount, reference and controller.
pub const AXIS: TableSpec = TableSpec {
    path: "hssN",
    defaults: None,
    doc: "one axis: a valve-controlled cylinder, its reference and its controller",
    groups: &[&[
        Key::number(
            "initial_position",
            si("m"),
            Depends("in [0, S], the stroke"),
            Computed("the reference at t = 0, mid stroke without one"),
            "piston position at t = 0, at rest in static balance",
        ),
        Key::table("cylinder", &CYLINDER, "the cylinder"),
        Key::table("valve", &VALVE, "the servo valve"),
        Key::table("mount", &MOUNT, "the mount on the arm (robot only)"),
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
        Key::kinds("measurement", &MEASUREMENT_KINDS, "what the controllers see"),
        Key::table("metrics", &METRICS, "the error metrics"),
        Key::table("hss1", &AXIS, "axis 1"),
        Key::table("hss2", &AXIS, "axis 2 (robot only)"),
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
    let n_axes = kind.resolve.axes;
    if let Some(extra) = AXIS_NAMES[n_axes..].iter().find(|n| top.has(n)) {
        return Err(InputError::Message(format!(
            "{extra}: the {} plant has {} cylinder{}, {}; remove the [{extra}] section",
            kind.name,
            ["no", "one", "two"].get(n_axes).copied().unwrap_or("more"),
            if n_axes == 1 { "" } else { "s" },
            AXIS_NAMES[..n_axes].join(", ")
        )));
    }
    let mut axes_t = AXIS_NAMES[..n_axes].iter().map(|n| top.table(n)).collect::<Res<Vec<_>>>()?;
    let plant = (kind.resolve.build)(&mut p, &mut axes_t, duration)?;
    top.put_table("plant", p);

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
    if let Integrator::Rk4 { substeps } = config.integrator {
        check_rk4_step(&nominal, n_axes == 2, sample_rate, substeps)?;
    }
    let mut axes = Vec::new();
    for (i, a) in axes_t.iter_mut().enumerate() {
        let key = AXIS_NAMES[i].to_string();
        let stroke = plant.actuator(i).cylinder.stroke;
        let (mut r, reference_kind, _) = a.kind_table("reference", &REFERENCE_KINDS, "sweep")?;
        let reference = (reference_kind.resolve)(&mut r, stroke, sample_rate)?;
        a.put_table("reference", r);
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
        let default_start = reference.as_ref().map_or(0.5 * stroke, |r| r.sample(0.0).position);
        let start = a.number_unchecked("initial_position", default_start);
        require_in(&a.key_name("initial_position"), start, 0.0, stroke, "m (the stroke)")?;
        axes.push(AxisSpec { name: key, axis: Axis { controller, reference }, initial_position: start });
    }

    // The initial state must exist (static balance within the supply).
    let starts: Vec<f64> = axes.iter().map(|a| a.initial_position).collect();
    plant.visit(RestState(&starts)).map_err(|e| match e {
        InputError::Invalid(e) => InputError::Invalid((kind.resolve.keys)(e)),
        other => other,
    })?;

    let mut metrics = top.table("metrics")?;
    let windows = resolve_windows(&mut metrics, duration)?;
    top.put_table("metrics", metrics);
    for (name, a) in AXIS_NAMES.iter().zip(axes_t) {
        top.put_table(name, a);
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

/// Whether the plant can rest at the given piston positions.
struct RestState<'a>(&'a [f64]);

impl PlantVisitor for RestState<'_> {
    type Output = Res<()>;
    fn visit<P: Plant<N, A>, const N: usize, const A: usize>(self, plant: &P) -> Res<()> {
        let positions: [f64; A] = std::array::from_fn(|i| self.0[i]);
        plant.rest_state(0.0, &positions)?;
        Ok(())
    }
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
