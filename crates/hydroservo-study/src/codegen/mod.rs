//! `hydroservo codegen`: C for a scenario's designed controllers, the code
//! a rig runs, and a replay that proves it is the simulator's.
//!
//! ```text
//! scenario --resolve, design--> [Law; A] --init--> params.h
//! DIR/ = hydroservo_control.h (the C ABI) + params.h + replay.c + Makefile
//! replay trajectory.csv:  u_k = hs_controller_step(law, measured_k, reference_k)  ==  u_k of the log, bit for bit
//! ```
//!
//! `params.h` holds each axis's law in its target form (the numbers
//! `ControlLaw::target` gives, exactly as the simulator steps them), the
//! sample period, the estimator's coefficients where the scenario has
//! laboratory sensors, and which columns of `trajectory.csv` hold what
//! each controller got: the measured or estimated signals, the reference
//! with its derivatives, the command.

pub mod init;

use std::fmt::Write;
use std::path::Path;

use anyhow::anyhow;
use hydroservo::control::ControlLaw;
use hydroservo::plant::{Plant, PlantVisitor};
use hydroservo::sensing::kalman::KinematicKalman;
use hydroservo::sensing::{Estimator, SensorModel, filter};

use crate::error::Error;
use crate::scenario::Scenario;
use crate::staging::{Staged, prepare_out_dir};
use crate::table::Quantity;

/// The C header of hydroservo-control's ABI, as checked in.
pub const HEADER: &str = include_str!("../../../hydroservo-control/include/hydroservo_control.h");
/// The replay program, the same for every scenario.
pub const REPLAY_C: &str = include_str!("replay.c");
/// Its Makefile.
pub const MAKEFILE: &str = include_str!("Makefile.in");

/// The files `codegen` writes, name and text.
pub fn files(s: &Scenario, origin: &str) -> Result<Vec<(&'static str, String)>, Error> {
    Ok(vec![
        ("hydroservo_control.h", HEADER.to_string()),
        ("params.h", params_h(s, origin)?),
        ("replay.c", REPLAY_C.to_string()),
        ("Makefile", MAKEFILE.to_string()),
    ])
}

/// Writes the files into `out`, all or none; returns their names.
pub fn write(s: &Scenario, origin: &str, out: &Path) -> Result<Vec<&'static str>, Error> {
    let files = files(s, origin)?;
    let _lock = prepare_out_dir(out)?;
    let mut staged = Staged::default();
    for (name, text) in &files {
        staged.write(&out.join(name), text.as_bytes()).map_err(Error::Run)?;
    }
    staged.commit().map_err(Error::Run)?;
    Ok(files.iter().map(|(n, _)| *n).collect())
}

/// Whether the plant's supply has a state of its own (and `trajectory.csv` a `pS`).
struct SupplyState;

impl PlantVisitor for SupplyState {
    type Output = bool;
    fn visit<P: Plant<N, A>, const N: usize, const A: usize>(self, plant: &P) -> bool {
        !plant.supply_states().is_empty()
    }
}

/// `{"x1_meas", NULL}`: one column name per axis, or NULL.
fn names(columns: &[Option<String>]) -> String {
    let items: Vec<String> = columns.iter().map(|c| c.as_ref().map_or("NULL".into(), |n| format!("{n:?}"))).collect();
    format!("{{{}}}", items.join(", "))
}

/// The text of `params.h` for `s`, loaded from `origin` (a file or `preset NAME`).
pub fn params_h(s: &Scenario, origin: &str) -> Result<String, Error> {
    let axes = s.axes.len();
    let mut laws = Vec::with_capacity(axes);
    for a in &s.axes {
        let law = a.axis.controller.target().ok_or_else(|| {
            Error::Input(anyhow!(
                "scenario {}: {}.control is {}: it has no control law to generate C for; \
                 choose one (linear, pid, flpc, flsc, aflsc)",
                s.name,
                a.key,
                a.axis.controller.name()
            ))
        })?;
        laws.push(law);
    }
    let fs = s.config.sample_rate;
    let mut h = String::new();
    let _ = writeln!(h, "/*");
    let _ = writeln!(h, " * params.h: the designed controllers of scenario `{}` ({origin}),", s.name);
    let _ = writeln!(h, " * written by hydroservo {} codegen. {}", env!("CARGO_PKG_VERSION"), s.description);
    let _ = writeln!(h, " *");
    let _ = writeln!(h, " * Every number is the simulator's to the bit: the shortest decimal that reads");
    let _ = writeln!(h, " * back exactly. Units are SI, named beside each field.");
    if s.record_every != 1 {
        let _ = writeln!(h, " *");
        let _ = writeln!(h, " * This scenario's trajectory.csv keeps every {}th sample: replay needs", s.record_every);
        let _ = writeln!(h, " * every one (record_every = 1).");
    }
    let _ = writeln!(h, " */");
    let _ = writeln!(h, "#ifndef HYDROSERVO_PARAMS_H\n#define HYDROSERVO_PARAMS_H\n");
    let _ = writeln!(h, "#include <math.h>\n#include <stddef.h>\n\n#include \"hydroservo_control.h\"\n");
    let _ = writeln!(h, "/* The scenario the controllers were designed for. */");
    let _ = writeln!(h, "#define HS_SCENARIO {:?}\n", s.name);
    let _ = writeln!(h, "/* Sample period T [s]: {fs} Hz. */");
    let _ = writeln!(h, "#define HS_SAMPLE_PERIOD {}\n", init::number(1.0 / fs));
    let _ = writeln!(h, "/* Axes, in the plant's order. */");
    let _ = writeln!(h, "#define HS_AXES {axes}\n");
    let _ = writeln!(h, "/* Each axis's law in its target form. */");
    let _ = writeln!(h, "static const HsLaw HS_LAWS[HS_AXES] = {{");
    for (a, law) in s.axes.iter().zip(&laws) {
        let _ = writeln!(h, "    /* {}: {} */", a.name, a.axis.controller.name());
        let _ = writeln!(h, "    {},", init::law(law, 1));
    }
    let _ = writeln!(h, "}};\n");
    let law_names: Vec<Option<String>> = s.axes.iter().map(|a| Some(a.axis.controller.name().to_string())).collect();
    let _ = writeln!(h, "/* The laws' names, for messages. */");
    let _ = writeln!(h, "static const char *const HS_LAW_NAMES[HS_AXES] = {};\n", names(&law_names));
    estimator(&mut h, &s.sensors, fs)?;
    columns(&mut h, s, s.plant.visit(SupplyState));
    let _ = writeln!(h, "#endif /* HYDROSERVO_PARAMS_H */");
    Ok(h)
}

/// The laboratory estimator's coefficients, designed as the simulator does.
fn estimator(h: &mut String, sensors: &SensorModel, fs: f64) -> Result<(), Error> {
    let SensorModel::Laboratory(lab) = sensors else {
        let _ = writeln!(h, "/* Ideal sensors: the controllers get the true signals, no estimator. */\n");
        return Ok(());
    };
    let design = |e: hydroservo::error::SimError| Error::Input(anyhow!("measurement: {e}"));
    match lab.estimator {
        Estimator::Butterworth => {
            let _ = writeln!(h, "/* The position estimator: Butterworth low-pass {} Hz, backward", lab.filter_cutoff);
            let _ =
                writeln!(h, " * difference, velocity low-pass {} Hz (hs_chain_step). */", lab.velocity_filter_cutoff);
            let p = filter::butterworth_lowpass(lab.filter_cutoff, fs).map_err(design)?;
            let v = filter::butterworth_lowpass(lab.velocity_filter_cutoff, fs).map_err(design)?;
            let chain = hydroservo_control::filter::ButterworthChain { position: p, velocity: v };
            let _ = writeln!(h, "#define HS_ESTIMATOR_BUTTERWORTH 1");
            let _ = writeln!(h, "static const HsButterworthChain HS_POSITION_CHAIN = {};\n", init::chain(&chain));
        }
        Estimator::Kalman { process_noise } => {
            let k = KinematicKalman::steady_state(process_noise, lab.position_variance(), 1.0 / fs).map_err(design)?;
            let _ = writeln!(h, "/* The position estimator: steady-state Kalman filter, jerk density");
            let _ = writeln!(h, " * {process_noise} m^2/s^5 (hs_kalman_step). */");
            let _ = writeln!(h, "#define HS_ESTIMATOR_KALMAN 1");
            let _ = writeln!(h, "static const HsKalman HS_KALMAN = {};\n", init::kalman(&k.target_form()));
        }
    }
    if lab.pressure_filter_cutoff > 0.0 {
        let p = filter::butterworth_lowpass(lab.pressure_filter_cutoff, fs).map_err(design)?;
        let _ = writeln!(h, "/* The pressure filters: Butterworth low-pass {} Hz. */", lab.pressure_filter_cutoff);
        let _ = writeln!(h, "#define HS_HAS_PRESSURE_FILTER 1");
        let _ = writeln!(h, "static const HsBiquad HS_PRESSURE_FILTER = {};\n", init::biquad(&p));
    }
    Ok(())
}

/// Which columns of `trajectory.csv` hold each controller's inputs.
fn columns(h: &mut String, s: &Scenario, supply_state: bool) {
    let axes = s.axes.len();
    let (x, v, a, p) = match &s.sensors {
        SensorModel::Ideal => (Quantity::Position, Quantity::Velocity, Some(Quantity::Acceleration), None),
        s if s.estimates_state() => (
            Quantity::EstimatedPosition,
            Quantity::EstimatedVelocity,
            Some(Quantity::EstimatedAcceleration),
            Some((Quantity::MeasuredPressureA, Quantity::MeasuredPressureB)),
        ),
        _ => (
            Quantity::MeasuredPosition,
            Quantity::MeasuredVelocity,
            None,
            Some((Quantity::MeasuredPressureA, Quantity::MeasuredPressureB)),
        ),
    };
    let (pa, pb) = p.unwrap_or((Quantity::PressureA, Quantity::PressureB));
    let supply = match (supply_state, &s.sensors) {
        (false, _) => None,
        (true, SensorModel::Ideal) => Some(Quantity::SupplyPressure.column(0)),
        (true, _) => Some(Quantity::MeasuredSupplyPressure.column(0)),
    };
    let each = |q: Quantity| -> Vec<Option<String>> { (0..axes).map(|i| Some(q.column(i))).collect() };
    let referenced = |q: Quantity| -> Vec<Option<String>> {
        (0..axes).map(|i| s.axes[i].axis.reference.as_ref().map(|_| q.column(i))).collect()
    };
    let rows: [(&str, Vec<Option<String>>, &str); 11] = [
        ("POSITION", each(x), "position [m]"),
        ("VELOCITY", each(v), "velocity [m/s]"),
        ("ACCELERATION", a.map_or_else(|| vec![None; axes], each), "acceleration [m/s^2], NULL: none"),
        ("PRESSURE_A", each(pa), "chamber A pressure [Pa]"),
        ("PRESSURE_B", each(pb), "chamber B pressure [Pa]"),
        ("SUPPLY_PRESSURE", vec![supply; axes], "supply pressure [Pa], NULL: none"),
        ("REFERENCE", referenced(Quantity::Reference), "reference [m], NULL: hold the measured position"),
        ("REFERENCE_VELOCITY", referenced(Quantity::ReferenceVelocity), "[m/s]"),
        ("REFERENCE_ACCELERATION", referenced(Quantity::ReferenceAcceleration), "[m/s^2]"),
        ("REFERENCE_JERK", referenced(Quantity::ReferenceJerk), "[m/s^3]"),
        ("COMMAND", each(Quantity::Command), "the valve command the simulator applied"),
    ];
    let _ = writeln!(h, "/* The columns of trajectory.csv that hold what each controller got. */");
    for (name, cols, what) in rows {
        let _ = writeln!(h, "/* {what} */");
        let _ = writeln!(h, "static const char *const HS_COL_{name}[HS_AXES] = {};", names(&cols));
    }
    let _ = writeln!(h);
}
