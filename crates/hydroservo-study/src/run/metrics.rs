//! `metrics.json`: each axis's error statistics over each window (from every
//! sample), its controller's designed parameters and channels, the share of
//! samples with the valve saturated; and the warnings a finished run gives.

use serde::Serialize;

use hydroservo::control::{ControlLaw, Controller};

use crate::scenario::Scenario;
use crate::table::Quantity;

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
    /// Fraction of the samples at which the valve command was saturated (|u| = 1).
    pub valve_saturated_fraction: f64,
}

/// `metrics.json`.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct Metrics {
    pub scenario: String,
    /// Samples simulated, each seen by the metrics.
    pub samples: usize,
    /// Rows of `trajectory.csv`.
    pub rows: usize,
    /// A row every this many samples, and the last.
    pub record_every: usize,
    pub sample_rate_hz: f64,
    pub duration_s: f64,
    pub rhs_evaluations: usize,
    pub axes: Vec<AxisInfo>,
    pub windows: Vec<WindowStats>,
}

/// Warnings on a finished run: a closed loop's valve saturated for more
/// than 10 % of it.
pub fn warnings(s: &Scenario, m: &Metrics) -> Vec<String> {
    m.axes
        .iter()
        .zip(&s.axes)
        .filter(|(a, spec)| spec.axis.reference.is_some() && a.valve_saturated_fraction > 0.1)
        .map(|(a, _)| a)
        .map(|a| {
            format!(
                "{}: the valve command was saturated for {:.0} % of the run: the loop then runs open, \
                 and the tracking error says more about the valve's size than about the controller",
                a.axis,
                100.0 * a.valve_saturated_fraction
            )
        })
        .collect()
}

pub(crate) fn axis_info(name: &str, axis: usize, controller: &Controller) -> AxisInfo {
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
        valve_saturated_fraction: 0.0,
    }
}
