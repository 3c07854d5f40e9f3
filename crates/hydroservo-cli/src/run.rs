//! Running a validated scenario and turning its records into columns and
//! metrics.

use std::time::{Duration, Instant};

use serde::Serialize;

use hydroservo::control::{ControlLaw, Controller};
use hydroservo::error::SimError;
use hydroservo::plant::{Plant, PlantVisitor};
use hydroservo::sensing::SensorModel;
use hydroservo::sim::closed_loop::{Axis, AxisRecord, Record, simulate};
use hydroservo::sim::metrics::error_stats;

use crate::scenario::Scenario;
use crate::table::{Quantity, Table};

/// Error statistics of one axis in one window, in metres and millimetres.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct AxisStats {
    pub axis: String,
    pub rms_m: Option<f64>,
    pub max_abs_m: Option<f64>,
    pub rms_mm: Option<f64>,
    pub max_abs_mm: Option<f64>,
    pub samples: usize,
}

/// One metrics window.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct WindowStats {
    pub name: String,
    pub start_s: f64,
    pub end_s: f64,
    pub axes: Vec<AxisStats>,
}

/// A designed parameter of a controller, for reports.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Derived {
    pub name: String,
    pub value: f64,
    pub unit: String,
}

/// A controller channel and the column that holds it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ChannelInfo {
    pub name: String,
    pub column: String,
    pub unit: String,
    pub description: String,
}

/// One axis's description in the metrics.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct AxisInfo {
    pub axis: String,
    pub controller: String,
    pub derived: Vec<Derived>,
    pub channels: Vec<ChannelInfo>,
}

/// `metrics.json`.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct Metrics {
    pub scenario: String,
    pub samples: usize,
    pub sample_rate_hz: f64,
    pub duration_s: f64,
    pub rhs_evaluations: usize,
    pub axes: Vec<AxisInfo>,
    pub windows: Vec<WindowStats>,
}

/// A finished run.
#[derive(Debug, Clone)]
pub struct RunOutput {
    pub table: Table,
    pub metrics: Metrics,
    pub elapsed: Duration,
}

/// Runs `s` to the end, or to the first failure.
pub fn run(s: &Scenario) -> Result<RunOutput, SimError> {
    let start = Instant::now();
    let (table, metrics) = s.plant.visit(Runner(s))?;
    Ok(RunOutput { table, metrics, elapsed: start.elapsed() })
}

/// Runs a scenario on its concrete plant.
struct Runner<'a>(&'a Scenario);

impl PlantVisitor for Runner<'_> {
    type Output = Result<(Table, Metrics), SimError>;

    fn visit<P: Plant<N, A>, const N: usize, const A: usize>(self, plant: &P) -> Self::Output {
        let s = self.0;
        let axes: [Axis; A] = std::array::from_fn(|i| s.axes[i].axis.clone());
        let start: [f64; A] = std::array::from_fn(|i| s.axes[i].initial_position);
        let x0 = plant.rest_state(0.0, &start)?;
        let out = simulate(plant, x0, &axes, &s.sensors, &s.config)?;
        Ok((columns(&out.records, &axes, &s.sensors), metrics(s, &out.records, out.evaluations)))
    }
}

/// Builds the columns of a table from the records.
struct Columns<'a, const A: usize> {
    records: &'a [Record<A>],
    table: Table,
}

impl<const A: usize> Columns<'_, A> {
    fn add(&mut self, quantity: Quantity, axis: Option<usize>, f: impl Fn(&Record<A>) -> f64) {
        self.table.push(quantity, axis, self.records.iter().map(f).collect());
    }

    /// One column of `quantity` per axis for which `keep(i)`.
    fn per_axis(&mut self, quantity: Quantity, keep: impl Fn(usize) -> bool, f: impl Fn(&AxisRecord) -> f64 + Copy) {
        for i in (0..A).filter(|&i| keep(i)) {
            self.add(quantity, Some(i), move |r| f(&r.axes[i]));
        }
    }
}

/// The columns of `trajectory.csv`, in order: time; true positions,
/// velocities, pressures (A and B per axis) and commands; reference and
/// error of the axes that have one; spool and acceleration; with
/// laboratory sensors what the controller saw (`_meas`, or `_est` for the
/// Kalman estimator's position, velocity and acceleration); the controllers' channels,
/// one channel at a time across the axes.
fn columns<const A: usize>(records: &[Record<A>], axes: &[Axis; A], sensors: &SensorModel) -> Table {
    let mut c = Columns { records, table: Table::default() };
    let all = |_| true;
    c.add(Quantity::Time, None, |r| r.t);
    c.per_axis(Quantity::Position, all, |a| a.truth.position);
    c.per_axis(Quantity::Velocity, all, |a| a.truth.velocity);
    for i in 0..A {
        c.add(Quantity::PressureA, Some(i), move |r| r.axes[i].truth.pressure_a);
        c.add(Quantity::PressureB, Some(i), move |r| r.axes[i].truth.pressure_b);
    }
    c.per_axis(Quantity::Command, all, |a| a.control.u);
    for (i, axis) in axes.iter().enumerate() {
        if axis.reference.range().is_some() {
            c.add(Quantity::Reference, Some(i), move |r| r.axes[i].reference.map_or(f64::NAN, |x| x.position));
            c.add(Quantity::Error, Some(i), move |r| r.axes[i].error.unwrap_or(f64::NAN));
        }
    }
    c.per_axis(Quantity::Spool, all, |a| a.truth.spool);
    c.per_axis(Quantity::Acceleration, all, |a| a.truth.acceleration);
    if sensors.estimates_state() {
        c.per_axis(Quantity::EstimatedPosition, all, |a| a.measured.position);
        c.per_axis(Quantity::EstimatedVelocity, all, |a| a.measured.velocity);
        c.per_axis(Quantity::EstimatedAcceleration, all, |a| a.measured.acceleration.unwrap_or(f64::NAN));
        c.per_axis(Quantity::MeasuredPressureA, all, |a| a.measured.pressure_a);
        c.per_axis(Quantity::MeasuredPressureB, all, |a| a.measured.pressure_b);
    } else if *sensors != SensorModel::Ideal {
        c.per_axis(Quantity::MeasuredPosition, all, |a| a.measured.position);
        c.per_axis(Quantity::MeasuredVelocity, all, |a| a.measured.velocity);
        c.per_axis(Quantity::MeasuredPressureA, all, |a| a.measured.pressure_a);
        c.per_axis(Quantity::MeasuredPressureB, all, |a| a.measured.pressure_b);
    }
    for name in channel_names(axes) {
        for (i, axis) in axes.iter().enumerate() {
            if let Some(j) = axis.controller.channels().iter().position(|ch| ch.name == name) {
                c.add(Quantity::Channel(name), Some(i), move |r| r.axes[i].control.channels[j]);
            }
        }
    }
    c.table
}

/// The channel names of all axes, each once, in order of first appearance.
fn channel_names(axes: &[Axis]) -> Vec<&'static str> {
    let mut names: Vec<&'static str> = Vec::new();
    for ch in axes.iter().flat_map(|a| a.controller.channels()) {
        if !names.contains(&ch.name) {
            names.push(ch.name);
        }
    }
    names
}

fn axis_info(name: &str, axis: usize, controller: &Controller) -> AxisInfo {
    AxisInfo {
        axis: name.to_string(),
        controller: controller.name().to_string(),
        derived: controller
            .parameters()
            .into_iter()
            .map(|p| Derived { name: p.name, value: p.value, unit: p.unit.to_string() })
            .collect(),
        channels: controller
            .channels()
            .iter()
            .map(|ch| ChannelInfo {
                name: ch.name.to_string(),
                column: Quantity::Channel(ch.name).column(axis),
                unit: ch.unit.to_string(),
                description: ch.description.to_string(),
            })
            .collect(),
    }
}

fn metrics<const A: usize>(s: &Scenario, records: &[Record<A>], evaluations: usize) -> Metrics {
    let windows = s
        .windows
        .iter()
        .map(|(name, w)| WindowStats {
            name: name.clone(),
            start_s: w.start,
            end_s: w.end,
            axes: s
                .axes
                .iter()
                .enumerate()
                .map(|(i, a)| {
                    let st = error_stats(records, i, *w);
                    AxisStats {
                        axis: a.name.clone(),
                        rms_m: st.map(|x| x.rms),
                        max_abs_m: st.map(|x| x.max_abs),
                        rms_mm: st.map(|x| x.rms * 1e3),
                        max_abs_mm: st.map(|x| x.max_abs * 1e3),
                        samples: st.map_or(0, |x| x.samples),
                    }
                })
                .collect(),
        })
        .collect();
    Metrics {
        scenario: s.name.clone(),
        samples: records.len(),
        sample_rate_hz: s.config.sample_rate,
        duration_s: s.config.duration,
        rhs_evaluations: evaluations,
        axes: s.axes.iter().enumerate().map(|(i, a)| axis_info(&a.name, i, &a.axis.controller)).collect(),
        windows,
    }
}
