//! Running a validated scenario and turning its records into columns and
//! metrics.

use std::time::{Duration, Instant};

use serde::Serialize;

use hydroservo::error::SimError;
use hydroservo::plant::Plant;
use hydroservo::sensing::SensorModel;
use hydroservo::sim::closed_loop::{Axis, AxisRecord, Record, simulate};
use hydroservo::sim::metrics::error_stats;

use crate::scenario::{Derived, PlantSpec, Scenario};

/// Named columns of equal length: the trajectory.
#[derive(Debug, Clone, Default)]
pub struct Table {
    /// `(name, values)` in output order.
    pub columns: Vec<(String, Vec<f64>)>,
}

impl Table {
    /// The column called `name`.
    pub fn get(&self, name: &str) -> Option<&[f64]> {
        self.columns.iter().find(|(n, _)| n == name).map(|(_, v)| v.as_slice())
    }

    /// Number of rows.
    pub fn rows(&self) -> usize {
        self.columns.first().map_or(0, |(_, v)| v.len())
    }
}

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

/// One axis's description in the metrics.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct AxisInfo {
    pub axis: String,
    pub controller: String,
    pub derived: Vec<Derived>,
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
    let (table, metrics) = match &s.plant {
        PlantSpec::Robot(r) => run_plant::<_, 12, 2>(r.as_ref(), s)?,
        PlantSpec::Actuator(a) => run_plant::<_, 6, 1>(a, s)?,
    };
    Ok(RunOutput { table, metrics, elapsed: start.elapsed() })
}

fn run_plant<P, const N: usize, const A: usize>(plant: &P, s: &Scenario) -> Result<(Table, Metrics), SimError>
where
    P: Plant<N, A>,
{
    let axes: [Axis; A] = std::array::from_fn(|i| s.axes[i].clone());
    let start: [f64; A] = std::array::from_fn(|i| s.initial_positions[i]);
    let x0 = plant.rest_state(0.0, &start)?;
    let out = simulate(plant, x0, &axes, &s.sensors, &s.config)?;
    let table = columns(&out.records, &axes, &s.sensors);
    let metrics = metrics(s, &out.records, out.evaluations);
    Ok((table, metrics))
}

/// Builds the columns of a table from the records.
struct Columns<'a, const A: usize> {
    records: &'a [Record<A>],
    out: Vec<(String, Vec<f64>)>,
}

impl<const A: usize> Columns<'_, A> {
    fn add(&mut self, name: String, f: impl Fn(&Record<A>) -> f64) {
        self.out.push((name, self.records.iter().map(f).collect()));
    }

    /// One column per axis for which `keep(i)`, named `{stem}{i+1}{suffix}`.
    fn per_axis(
        &mut self,
        stem: &str,
        suffix: &str,
        keep: impl Fn(usize) -> bool,
        f: impl Fn(&AxisRecord) -> f64 + Copy,
    ) {
        for i in (0..A).filter(|&i| keep(i)) {
            self.add(format!("{stem}{}{suffix}", i + 1), move |r| f(&r.axes[i]));
        }
    }
}

fn columns<const A: usize>(records: &[Record<A>], axes: &[Axis; A], sensors: &SensorModel) -> Table {
    let mut c = Columns { records, out: Vec::new() };
    let all = |_| true;
    c.add("t".into(), |r| r.t);
    c.per_axis("x", "", all, |a| a.truth.position);
    c.per_axis("v", "", all, |a| a.truth.velocity);
    for i in 0..A {
        c.add(format!("pA{}", i + 1), move |r| r.axes[i].truth.pressure_a);
        c.add(format!("pB{}", i + 1), move |r| r.axes[i].truth.pressure_b);
    }
    c.per_axis("u", "", all, |a| a.control.u);
    for (i, axis) in axes.iter().enumerate() {
        if axis.reference.range().is_some() {
            c.add(format!("x{}_ref", i + 1), move |r| r.axes[i].reference.map_or(f64::NAN, |x| x.position));
            c.add(format!("e{}", i + 1), move |r| r.axes[i].error.unwrap_or(f64::NAN));
        }
    }
    c.per_axis("spool", "", all, |a| a.truth.spool);
    c.per_axis("a", "", all, |a| a.truth.acceleration);
    if *sensors != SensorModel::Ideal {
        c.per_axis("x", "_meas", all, |a| a.measured.position);
        c.per_axis("v", "_meas", all, |a| a.measured.velocity);
        c.per_axis("pA", "_meas", all, |a| a.measured.pressure_a);
        c.per_axis("pB", "_meas", all, |a| a.measured.pressure_b);
    }
    c.per_axis("nu", "", |i| axes[i].controller.logs_nu(), |a| a.control.nu);
    for (i, axis) in axes.iter().enumerate() {
        if axis.controller.is_adaptive() {
            for j in 0..3 {
                c.add(format!("a{}_{}", j + 1, i + 1), move |r| r.axes[i].control.a_hat[j]);
            }
        }
    }
    Table { columns: c.out }
}

fn metrics<const A: usize>(s: &Scenario, records: &[Record<A>], evaluations: usize) -> Metrics {
    let axis_name = |i: usize| format!("hss{}", i + 1);
    let windows = s
        .windows
        .iter()
        .map(|(name, w)| WindowStats {
            name: name.clone(),
            start_s: w.start,
            end_s: w.end,
            axes: (0..A)
                .map(|i| {
                    let st = error_stats(records, i, *w);
                    AxisStats {
                        axis: axis_name(i),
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
        axes: (0..A)
            .map(|i| AxisInfo {
                axis: axis_name(i),
                controller: s.axes[i].controller.name().to_string(),
                derived: s.derived[i].clone(),
            })
            .collect(),
        windows,
    }
}
