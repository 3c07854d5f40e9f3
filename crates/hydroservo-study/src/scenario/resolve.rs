//! Raw scenario → validated library objects: the one place where every
//! default is filled in (from the reference robot of model.md), every unit
//! at the edge converted to SI, and every range checked.

use std::f64::consts::TAU;
use std::path::Path;

use hydroservo::control::linearised::LinearisedAxis;
use hydroservo::control::{AxisModel, ControlLaw};
use hydroservo::error::{require_finite, require_in, require_positive, short};
use hydroservo::math::UM;
use hydroservo::plant::actuator::{Actuator, ActuatorOnMass};
use hydroservo::plant::arm::ArmParams;
use hydroservo::plant::friction::{EndStopParams, FrictionParams};
use hydroservo::plant::mount::MountParams;
use hydroservo::plant::robot::{Payload, Robot};
use hydroservo::plant::valve::{SpoolParams, Supply, Valve, ValveParams};
use hydroservo::plant::{AnyPlant, Plant, PlantVisitor};
use hydroservo::reference;
use hydroservo::sensing::{Estimator, LabSensors, SensorModel};
use hydroservo::sim::closed_loop::{Axis, SimConfig};
use hydroservo::sim::integrator::Integrator;
use hydroservo::sim::metrics::Window;
use hydroservo::sim::trajectory::Reference;

use super::control::{self, AxisContext};
use super::document::Document;
use super::keys::{IN_BAR, IN_UM, Keys, Unit, bad, choice, kind_of, si, take};
use super::raw::*;
use super::validated::{AxisSpec, Scenario};
use crate::error::{InputError, Res};

/// Default jerk density of the Kalman estimator [m^2/s^5]: the middle of
/// the 100-1000 that suits the laboratory's 5 um noise at 1 kHz.
const KALMAN_PROCESS_NOISE: f64 = 300.0;

/// Validates `raw` and fills in every default. `name` is the scenario's
/// identifier when the file does not give one; `base_dir` anchors relative
/// paths (CSV inputs).
pub fn resolve(mut raw: RawScenario, doc: &Document, name: &str, base_dir: &Path) -> Res<Scenario> {
    let name = take(&mut raw.name, name.to_string());
    let description = take(&mut raw.description, String::new());
    let duration = require_positive("duration", take(&mut raw.duration, 12.0), "s")?;
    let sample_rate = require_positive("sample_rate", take(&mut raw.sample_rate, 1000.0), "Hz")?;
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
    let record_every = take(&mut raw.record_every, 1);
    if !(1..=samples).contains(&record_every) {
        return Err(bad(
            "record_every",
            record_every,
            format!("a whole number of samples in [1, {samples}] (the run)"),
        ));
    }
    let seed = take(&mut raw.seed, 0);
    if seed < 0 {
        return Err(bad("seed", seed, ">= 0"));
    }
    let integrator = resolve_integrator(doc, &mut raw.integrator)?;
    let config = SimConfig { sample_rate, duration, integrator, seed: seed as u64 };

    let plant_kind = kind_of(doc, "plant", "kind", "robot", &["robot", "actuator"])?;
    let n_axes = if plant_kind == "robot" { 2 } else { 1 };
    if n_axes == 1 && raw.hss2.is_some() {
        return Err(InputError::Message(
            "hss2: the actuator plant has one cylinder, hss1; remove the [hss2] section".into(),
        ));
    }
    let mut axes_raw: Vec<RawAxis> =
        [raw.hss1.take(), raw.hss2.take()].into_iter().take(n_axes).map(Option::unwrap_or_default).collect();
    let plant = if plant_kind == "robot" {
        let mut p: RawRobotPlant = doc.table("plant", "plant kind \"robot\"")?;
        p.kind = Some(plant_kind);
        let supply =
            Keys("plant").supply(&mut p.supply_pressure_bar, &mut p.tank_pressure_bar, &reference::supply())?;
        let mut joints = Vec::new();
        for (i, a) in axes_raw.iter_mut().enumerate() {
            let key = format!("hss{}", i + 1);
            let actuator = resolve_actuator(&key, i, a, supply)?;
            let mount = resolve_mount(&format!("{key}.mount"), i, a.mount.get_or_insert_with(Default::default))?;
            joints.push((mount, actuator));
        }
        let (arm, payload) = resolve_arm(&mut p, duration)?;
        raw.plant = Some(to_table(&p));
        let [j1, j2]: [_; 2] = joints.try_into().expect("the robot has two joints");
        AnyPlant::Robot(Box::new(Robot::new(arm, payload, [j1, j2])?))
    } else {
        let mut p: RawActuatorPlant = doc.table("plant", "plant kind \"actuator\"")?;
        p.kind = Some(plant_kind);
        let supply =
            Keys("plant").supply(&mut p.supply_pressure_bar, &mut p.tank_pressure_bar, &reference::supply())?;
        let actuator = resolve_actuator("hss1", 0, &mut axes_raw[0], supply)?;
        if axes_raw[0].mount.is_some() {
            return Err(InputError::Message(
                "hss1.mount: the actuator plant has no mount; remove the [hss1.mount] section".into(),
            ));
        }
        // HSS 1's equivalent mass on the reference robot at mid stroke.
        let default_mass = AxisModel::nominal_models(&reference::robot())[0].mass;
        let k = Keys("plant");
        let plant = ActuatorOnMass {
            actuator,
            mass: k.positive("mass", &mut p.mass, default_mass, si("kg"))?,
            load_force: k.finite("load_force", &mut p.load_force, 0.0, si("N"))?,
            spring_stiffness: k.non_negative("spring_stiffness", &mut p.spring_stiffness, 0.0, si("N/m"))?,
            spring_preload: k.finite("spring_preload", &mut p.spring_preload, 0.0, si("N"))?,
        };
        raw.plant = Some(to_table(&p));
        AnyPlant::Actuator(Box::new(plant))
    };

    let nominal = plant.visit(NominalModels);
    let sensors = resolve_measurement(doc, &mut raw.measurement, sample_rate)?;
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

    let warnings = std::cell::RefCell::new(Vec::new());
    if let Integrator::Rk4 { substeps } = config.integrator {
        check_rk4_step(&nominal, n_axes == 2, sample_rate, substeps)?;
    }
    let mut axes = Vec::new();
    for (i, a) in axes_raw.iter_mut().enumerate() {
        let key = format!("hss{}", i + 1);
        let stroke = plant.actuator(i).cylinder.stroke;
        let reference = resolve_reference(doc, &format!("{key}.reference"), &mut a.reference, stroke, sample_rate)?;
        let ctx = AxisContext {
            key: format!("{key}.control"),
            model: nominal[i],
            has_reference: reference != Reference::None,
            base_dir,
            duration,
            sample_rate,
            warnings: &warnings,
        };
        let (controller, resolved) = control::resolve(doc, &ctx)?;
        a.control = Some(resolved);
        if controller.needs().signals.acceleration && !sensors.provides().acceleration {
            return Err(InputError::Message(format!(
                "{key}.control.kind = {:?} needs the piston acceleration, which measurement.kind = {:?} does not provide (only \"ideal\" does)",
                a.control.as_ref().and_then(|c| c.get("kind")).and_then(|k| k.as_str()).unwrap_or(""),
                raw.measurement.as_ref().and_then(|m| m.get("kind")).and_then(|k| k.as_str()).unwrap_or("")
            )));
        }
        let default_start = reference.sample(0.0).map(|r| r.position).unwrap_or(0.5 * stroke);
        let start = take(&mut a.initial_position, default_start);
        require_in(&format!("{key}.initial_position"), start, 0.0, stroke, "m (the stroke)")?;
        axes.push(AxisSpec { name: key, axis: Axis { controller, reference }, initial_position: start });
    }

    // The initial state must exist (static balance within the supply).
    let starts: Vec<f64> = axes.iter().map(|a| a.initial_position).collect();
    plant.visit(RestState(&starts))?;

    let windows = resolve_windows(raw.metrics.get_or_insert_with(Default::default), duration)?;

    let mut axes_raw = axes_raw.into_iter();
    raw.hss1 = axes_raw.next();
    raw.hss2 = axes_raw.next();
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
        resolved: raw,
    })
}

/// RK4 is stable on a mode `lambda` for `|lambda| h` up to 2.8 (2 sqrt(2)
/// on the imaginary axis, 2.79 on the real one): a mode too fast for the
/// step diverges in the first samples. Checked at mid stroke on the nominal
/// models, with a little margin.
fn check_rk4_step(nominal: &[AxisModel], robot: bool, sample_rate: f64, substeps: usize) -> Res<()> {
    const STABLE: f64 = 2.5;
    for (i, model) in nominal.iter().enumerate() {
        let lin = LinearisedAxis::at(model, 0.5 * model.cylinder.stroke);
        let rate = lin.fastest_rate();
        let h = 1.0 / (sample_rate * substeps as f64);
        if !rate.is_finite() {
            return Err(InputError::Message(format!(
                "hss{}: the plant linearised at mid stroke is not finite: {}; an input is far outside a drive's range",
                i + 1,
                model_inputs(i, model, robot)
            )));
        }
        if rate * h >= STABLE {
            let needed = (rate / (STABLE * sample_rate)).ceil();
            return Err(bad(
                "integrator.substeps",
                substeps,
                format!(
                    "at least {} for hss{}'s fastest mode at mid stroke, {} 1/s ({}; {}): \
                     RK4 needs |lambda| h < {STABLE} with h = 1 / (sample_rate substeps); or use method \"dopri5\"",
                    short(needed),
                    i + 1,
                    short(rate.round()),
                    match lin.natural_frequency() {
                        0.0 => "real modes: friction over mass".to_string(),
                        w_h => format!("w_h = {} rad/s", short(w_h.round())),
                    },
                    model_inputs(i, model, robot)
                ),
            ));
        }
    }
    Ok(())
}

/// The inputs a mode of axis `i` comes from, with the keys that set them.
fn model_inputs(i: usize, m: &AxisModel, robot: bool) -> String {
    let c = &m.cylinder;
    let key = format!("hss{}.cylinder", i + 1);
    let mass_from = if robot {
        "plant.arm: l1, l2, lc1, lc2, m1, m2, i1, i2, payload, and the mounts".to_string()
    } else {
        "plant.mass".to_string()
    };
    format!(
        "{key}: area_a = {} m², area_b = {} m², bulk_modulus = {} Pa, viscous_friction = {} N s/m, \
         leakage = {} m³/(s Pa); equivalent mass {} kg (from {mass_from})",
        short(c.area_a),
        short(c.area_b),
        short(c.bulk_modulus),
        short(m.viscous),
        short(c.leakage),
        short(m.mass)
    )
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

fn resolve_integrator(doc: &Document, slot: &mut Option<toml::Table>) -> Res<Integrator> {
    let method = kind_of(doc, "integrator", "method", "rk4", &["rk4", "dopri5"])?;
    if method == "rk4" {
        let mut r: RawRk4 = doc.table("integrator", "integrator method \"rk4\"")?;
        r.method = Some(method);
        let n = take(&mut r.substeps, 10);
        if !(1..=100_000).contains(&n) {
            return Err(bad("integrator.substeps", n, "an integer in [1, 100000]"));
        }
        *slot = Some(to_table(&r));
        Ok(Integrator::Rk4 { substeps: n as usize })
    } else {
        let mut r: RawDopri5 = doc.table("integrator", "integrator method \"dopri5\"")?;
        r.method = Some(method);
        let rtol = take(&mut r.rtol, 1e-8);
        if !(1e-14..1.0).contains(&rtol) {
            return Err(bad("integrator.rtol", rtol, "in [1e-14, 1)"));
        }
        *slot = Some(to_table(&r));
        Ok(Integrator::Dopri5 { rtol })
    }
}

fn resolve_actuator(key: &str, i: usize, a: &mut RawAxis, supply: Supply) -> Res<Actuator> {
    let d = reference::actuator(i);
    let c = a.cylinder.get_or_insert_with(Default::default);
    let key_cylinder = format!("{key}.cylinder");
    let k = Keys(&key_cylinder);
    let cylinder = k.cylinder(c.cylinder_keys(), &d.cylinder)?;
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
    let spool = reference::lab_spool();
    let dynamics = take(&mut v.spool_dynamics, false);
    let spool_frequency =
        k.positive("spool_frequency_hz", &mut v.spool_frequency_hz, spool.natural_frequency, Unit("Hz", TAU))?;
    let spool_damping = k.positive("spool_damping", &mut v.spool_damping, spool.damping, si(""))?;
    let flow = k.valve_flow(v.valve_flow_keys(), &d.valve.params, &supply)?;
    let valve = ValveParams {
        spool: dynamics.then_some(SpoolParams { natural_frequency: spool_frequency, damping: spool_damping }),
        ..flow
    };
    Ok(Actuator { cylinder, valve: Valve::new(valve), supply, friction, end_stop })
}

fn resolve_mount(key: &str, i: usize, m: &mut RawMount) -> Res<MountParams> {
    let d = reference::mount(i);
    let k = Keys(key);
    Ok(MountParams {
        a: k.positive("a", &mut m.a, d.a, si("m"))?,
        b: k.positive("b", &mut m.b, d.b, si("m"))?,
        phi: k.within("phi_deg", &mut m.phi_deg, d.phi.to_degrees(), -180.0, 180.0, si("deg"))?.to_radians(),
        l_min: k.positive("l_min", &mut m.l_min, d.l_min, si("m"))?,
    })
}

fn resolve_arm(p: &mut RawRobotPlant, duration: f64) -> Res<(ArmParams, Payload)> {
    let d = reference::arm();
    let a = p.arm.get_or_insert_with(Default::default);
    let k = Keys("plant.arm");
    let l1 = k.positive("l1", &mut a.l1, d.l1, si("m"))?;
    let l2 = k.positive("l2", &mut a.l2, d.l2, si("m"))?;
    let m1 = k.positive("m1", &mut a.m1, d.m1, si("kg"))?;
    let m2 = k.positive("m2", &mut a.m2, d.m2, si("kg"))?;
    // The default inertias are those of slender rods, m l^2 / 12: when one
    // overflows, the keys to change are the length and the mass.
    for (i, (l, m), slot) in [(1, (l1, m1), &a.i1), (2, (l2, m2), &a.i2)] {
        if slot.is_none() && !(m * l * l / 12.0).is_finite() {
            return Err(bad(
                &k.key(&format!("l{i}")),
                l,
                format!(
                    "small enough that the default i{i} = m{i} l{i}^2 / 12 is finite (m{i} = {} kg); or give plant.arm.i{i}",
                    hydroservo::error::short(m)
                ),
            ));
        }
    }
    let arm = ArmParams {
        l1,
        l2,
        m1,
        m2,
        lc1: k.within("lc1", &mut a.lc1, d.lc1, 0.0, l1, si("m (along link 1: 0 to plant.arm.l1)"))?,
        lc2: k.within("lc2", &mut a.lc2, d.lc2, 0.0, l2, si("m (along link 2: 0 to plant.arm.l2)"))?,
        i1: k.non_negative("i1", &mut a.i1, m1 * l1 * l1 / 12.0, si("kg m^2"))?,
        i2: k.non_negative("i2", &mut a.i2, m2 * l2 * l2 / 12.0, si("kg m^2"))?,
        gravity: k.non_negative("gravity", &mut a.gravity, d.gravity, si("m/s^2"))?,
    };
    let initial_mass = k.non_negative("payload", &mut a.payload, reference::PAYLOAD, si("kg"))?;
    let mut steps = Vec::new();
    let mut total = initial_mass;
    for (j, s) in p.payload_steps.get_or_insert_with(Vec::new).iter_mut().enumerate() {
        let key = format!("plant.payload_steps[{j}]");
        let time =
            s.time.ok_or_else(|| InputError::Message(format!("{key}.time is missing (the time of the step, s)")))?;
        let mass = s.mass.ok_or_else(|| InputError::Message(format!("{key}.mass is missing (the mass added, kg)")))?;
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
    Ok((arm, Payload { initial_mass, steps }))
}

fn resolve_measurement(doc: &Document, slot: &mut Option<toml::Table>, sample_rate: f64) -> Res<SensorModel> {
    let kind = kind_of(doc, "measurement", "kind", "ideal", &["ideal", "laboratory"])?;
    if kind == "ideal" {
        let mut m: RawIdealSensors = doc.table("measurement", "measurement kind \"ideal\"")?;
        m.kind = Some(kind);
        *slot = Some(to_table(&m));
        return Ok(SensorModel::Ideal);
    }
    let mut m: RawLabSensors = doc.table("measurement", "measurement kind \"laboratory\"")?;
    m.kind = Some(kind);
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
    let estimator_name = take(&mut m.estimator, "butterworth".into());
    let kalman = choice("measurement.estimator", &estimator_name, &["butterworth", "kalman"])? == "kalman";
    let misplaced: &[(&str, bool)] = if kalman {
        &[
            ("filter_cutoff_hz", m.filter_cutoff_hz.is_some()),
            ("velocity_filter_cutoff_hz", m.velocity_filter_cutoff_hz.is_some()),
        ]
    } else {
        &[("process_noise", m.process_noise.is_some())]
    };
    if let Some((key, _)) = misplaced.iter().find(|(_, given)| *given) {
        return Err(InputError::Message(format!(
            "measurement.{key} is not a key of estimator {estimator_name:?} (the Butterworth chain has filter_cutoff_hz and velocity_filter_cutoff_hz, the Kalman filter process_noise)"
        )));
    }
    let position_noise = k.non_negative("position_noise_um", &mut m.position_noise_um, d.position_noise, IN_UM)?;
    let position_resolution =
        k.non_negative("position_resolution_um", &mut m.position_resolution_um, d.position_resolution, IN_UM)?;
    let pressure_noise = k.non_negative("pressure_noise_bar", &mut m.pressure_noise_bar, d.pressure_noise, IN_BAR)?;
    let (estimator, filter_cutoff, velocity_filter_cutoff, default_pressure_cutoff) = if kalman {
        let q = k.positive("process_noise", &mut m.process_noise, KALMAN_PROCESS_NOISE, si("m^2/s^5"))?;
        if position_noise == 0.0 && position_resolution == 0.0 {
            return Err(InputError::Message(
                "measurement.estimator = \"kalman\" needs a noisy or quantised position (position_noise_um or position_resolution_um > 0) to weigh".into(),
            ));
        }
        (Estimator::Kalman { process_noise: q }, d.filter_cutoff, d.velocity_filter_cutoff, 0.0)
    } else {
        let f = cutoff("measurement.filter_cutoff_hz", take(&mut m.filter_cutoff_hz, d.filter_cutoff))?;
        let v = cutoff(
            "measurement.velocity_filter_cutoff_hz",
            take(&mut m.velocity_filter_cutoff_hz, d.velocity_filter_cutoff),
        )?;
        (Estimator::Butterworth, f, v, f)
    };
    let pressure_cutoff = take(&mut m.pressure_filter_cutoff_hz, default_pressure_cutoff);
    let pressure_filter_cutoff =
        if pressure_cutoff == 0.0 { 0.0 } else { cutoff("measurement.pressure_filter_cutoff_hz", pressure_cutoff)? };
    let sensors = LabSensors {
        position_noise,
        position_resolution,
        pressure_noise,
        filter_cutoff,
        velocity_filter_cutoff,
        pressure_filter_cutoff,
        estimator,
    };
    *slot = Some(to_table(&m));
    Ok(SensorModel::Laboratory(sensors))
}

fn resolve_reference(
    doc: &Document,
    path: &str,
    slot: &mut Option<toml::Table>,
    stroke: f64,
    sample_rate: f64,
) -> Res<Reference> {
    let kind = kind_of(doc, path, "kind", "sweep", &["sweep", "step", "smooth-step", "none"])?;
    let k = Keys(path);
    let in_stroke =
        |name: &str, v: &mut Option<f64>, default: f64| k.within(name, v, default, 0.0, stroke, si("m (the stroke)"));
    match kind.as_str() {
        "none" => {
            let mut r: RawNoReference = doc.table(path, "reference kind \"none\"")?;
            r.kind = Some(kind);
            *slot = Some(to_table(&r));
            Ok(Reference::None)
        }
        "step" => {
            let mut r: RawStepReference = doc.table(path, "reference kind \"step\"")?;
            r.kind = Some(kind);
            let reference = Reference::Step {
                initial: in_stroke("initial", &mut r.initial, 0.45 * stroke)?,
                final_value: in_stroke("final", &mut r.final_value, 0.55 * stroke)?,
                time: k.non_negative("time", &mut r.time, 0.0, si("s"))?,
            };
            *slot = Some(to_table(&r));
            Ok(reference)
        }
        "smooth-step" => {
            let mut r: RawSmoothStepReference = doc.table(path, "reference kind \"smooth-step\"")?;
            r.kind = Some(kind);
            let reference = Reference::SmoothStep {
                initial: in_stroke("initial", &mut r.initial, 0.45 * stroke)?,
                final_value: in_stroke("final", &mut r.final_value, 0.55 * stroke)?,
                time: k.non_negative("time", &mut r.time, 0.0, si("s"))?,
                rise_time: k.positive("rise_time", &mut r.rise_time, 0.5, si("s"))?,
            };
            *slot = Some(to_table(&r));
            Ok(reference)
        }
        _ => {
            let mut r: RawSweep = doc.table(path, "reference kind \"sweep\"")?;
            r.kind = Some(kind);
            let Reference::Cosine { centre, amplitude, period } = Reference::sweep(stroke, reference::SWEEP_PERIOD)
            else {
                unreachable!("a sweep is a cosine")
            };
            let centre =
                k.within("centre", &mut r.centre, centre, 0.0, stroke, si("m (0 to the cylinder's stroke)"))?;
            let amplitude = k.non_negative("amplitude", &mut r.amplitude, amplitude, si("m"))?;
            let period = k.positive("period", &mut r.period, period, si("s"))?;
            if period <= 2.0 / sample_rate {
                return Err(bad(
                    &k.key("period"),
                    period,
                    format!(
                        "> 2 / sample_rate = {} s: a cosine at or above the Nyquist frequency of sample_rate = \
                         {sample_rate} Hz is not seen by the sampled loop",
                        short(2.0 / sample_rate)
                    ),
                ));
            }
            if centre - amplitude < 0.0 || centre + amplitude > stroke {
                return Err(bad(
                    &k.key("amplitude"),
                    amplitude,
                    format!(
                        "<= {} m, so that the reference about {} = {} m stays in the stroke [0, {stroke}] m",
                        centre.min(stroke - centre),
                        k.key("centre"),
                        short(centre)
                    ),
                ));
            }
            *slot = Some(to_table(&r));
            Ok(Reference::Cosine { centre, amplitude, period })
        }
    }
}

fn resolve_windows(m: &mut RawMetrics, duration: f64) -> Res<Vec<(String, Window)>> {
    let mut out = vec![("whole run".to_string(), Window { start: 0.0, end: duration })];
    for (j, w) in m.windows.get_or_insert_with(Vec::new).iter_mut().enumerate() {
        let key = format!("metrics.windows[{j}]");
        let k = Keys(&key);
        let start = k.within("start", &mut w.start, 0.0, 0.0, duration, si("s"))?;
        let end = k.within("end", &mut w.end, duration, 0.0, duration, si("s"))?;
        if end <= start {
            return Err(bad(&k.key("end"), end, format!("> {key}.start = {start} s")));
        }
        let name = take(&mut w.name, format!("[{start}, {end}] s"));
        if let Some((_, other)) = out.iter().find(|(n, _)| *n == name) {
            let what = if name == out[0].0 {
                "the built-in window of the whole run".to_string()
            } else {
                format!("another window, [{}, {}] s", other.start, other.end)
            };
            return Err(bad(
                &k.key("name"),
                format!("{name:?}"),
                format!("a name not already taken ({what} is called so)"),
            ));
        }
        out.push((name, Window { start, end }));
    }
    Ok(out)
}
