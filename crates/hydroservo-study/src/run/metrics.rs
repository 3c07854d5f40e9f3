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
    /// The axis's name, `hss1` or `hss2`.
    pub axis: String,
    /// RMS of the tracking error e = x_p - x_d (true position) over the
    /// window's samples \[m\]; `None` when the axis has no reference or the
    /// window holds no sample.
    pub rms_m: Option<f64>,
    /// Largest |e| over the window's samples \[m\]; `None` as for `rms_m`.
    pub max_abs_m: Option<f64>,
    /// `rms_m` in millimetres \[mm\].
    pub rms_mm: Option<f64>,
    /// `max_abs_m` in millimetres \[mm\].
    pub max_abs_mm: Option<f64>,
    /// Control samples in the window, its edges included; 0 when the axis has
    /// no reference.
    pub samples: usize,
}

/// One metrics window.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct WindowStats {
    /// The window's name: `whole run`, or the name the scenario's
    /// `[[metrics.windows]]` gives it.
    pub name: String,
    /// Start of the window \[s\].
    pub start_s: f64,
    /// End of the window \[s\]. Samples on either edge count, with a relative
    /// slack of 1e-9 of the end time for the rounding of t.
    pub end_s: f64,
    /// One per cylinder, in the plant's order.
    pub axes: Vec<AxisStats>,
}

/// A designed parameter of a controller, for reports.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Derived {
    /// Its name, with the paper's symbol (`K_p`, `k_v`, `a^1(0)`).
    pub name: String,
    /// Its value, in SI units.
    pub value: f64,
    /// Its unit, empty for none.
    pub unit: String,
}

/// A controller channel and the column that holds it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ChannelInfo {
    /// The channel's short name (`nu`, `a1`), the stem of its column.
    pub name: String,
    /// Its column in `trajectory.csv`: the name and the axis number (`nu1`;
    /// `a1_2` when the name ends in a digit).
    pub column: String,
    /// Its unit, empty for none.
    pub unit: String,
    /// What it is, in words.
    pub description: String,
}

/// One axis's description in the metrics.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct AxisInfo {
    /// The axis's name, `hss1` or `hss2`.
    pub axis: String,
    /// The control law by its short name: `open loop`, `linear P`, `PID`,
    /// `FLPC`, `FLSC` or `AFLSC`.
    pub controller: String,
    /// The gains and estimates the law designed, e.g. `K_p`, `gain margin`
    /// and `w_h` of the linear law.
    pub derived: Vec<Derived>,
    /// The law's signals and their columns in `trajectory.csv`.
    pub channels: Vec<ChannelInfo>,
    /// Fraction of the samples at which the valve command was saturated (|u| = 1).
    pub valve_saturated_fraction: f64,
    /// Time either chamber sat at the cavitation floor, a deficit of oil
    /// in it \[s\]: the samples with `deficit_a` or `deficit_b` above 0,
    /// each counting one sample period `1/f_s`. Always 0 with the soft
    /// cavitation model, which has no floor.
    pub cavitation_s: f64,
}

/// `metrics.json`.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct Metrics {
    /// The scenario's name (file stem or preset name).
    pub scenario: String,
    /// Samples simulated, each seen by the metrics.
    pub samples: usize,
    /// Rows of `trajectory.csv`.
    pub rows: usize,
    /// A row every this many samples, and the last.
    pub record_every: usize,
    /// Control sample rate f_s \[Hz\].
    pub sample_rate_hz: f64,
    /// Simulated duration \[s\].
    pub duration_s: f64,
    /// Evaluations of the plant's right-hand side the integrator spent.
    pub rhs_evaluations: usize,
    /// One per cylinder, in the plant's order.
    pub axes: Vec<AxisInfo>,
    /// `whole run` first, then each window the scenario names.
    pub windows: Vec<WindowStats>,
}

/// The share of a run with the valve saturated above which a closed loop's
/// run is warned of (and a sweep counts the sample in `summary.json`).
pub const VALVE_SATURATION_WARNING: f64 = 0.1;

/// Warnings on a finished run: a closed loop's valve saturated for more
/// than 10 % of it ([`VALVE_SATURATION_WARNING`]).
pub fn warnings(s: &Scenario, m: &Metrics) -> Vec<String> {
    m.axes
        .iter()
        .zip(&s.axes)
        .filter(|(a, spec)| spec.axis.reference.is_some() && a.valve_saturated_fraction > VALVE_SATURATION_WARNING)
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
        cavitation_s: 0.0,
    }
}
