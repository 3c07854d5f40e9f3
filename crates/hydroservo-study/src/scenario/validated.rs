//! A validated scenario, ready to run: the plant, the axes with their
//! controllers and references, the sensors, the numerics and the windows.

use hydroservo::plant::{AnyPlant, AxisStart};
use hydroservo::sensing::SensorModel;
use hydroservo::sim::closed_loop::{Axis, SimConfig};
use hydroservo::sim::metrics::Window;

/// One controlled cylinder of a scenario.
#[derive(Debug, Clone)]
pub struct AxisSpec {
    /// Its name in the file and the outputs: `hss1`, `boom`.
    pub name: String,
    /// Its table in the file, as keys in messages begin: `hss1`, `axis.boom`.
    pub key: String,
    /// Control law and reference.
    pub axis: Axis,
    /// How it starts: piston position and velocity, chamber pressures.
    pub start: AxisStart,
}

/// A validated scenario, ready to run.
#[derive(Debug, Clone)]
pub struct Scenario {
    /// Identifier (file stem or preset name).
    pub name: String,
    /// One line on what it shows.
    pub description: String,
    /// The plant.
    pub plant: AnyPlant,
    /// One per cylinder, in the plant's order.
    pub axes: Vec<AxisSpec>,
    /// Sensor model.
    pub sensors: SensorModel,
    /// Timing and numerics.
    pub config: SimConfig,
    /// `trajectory.csv` gets a row every this many samples, and the last;
    /// the metrics see every sample.
    pub record_every: usize,
    /// Windows for the error metrics, `whole run` first.
    pub windows: Vec<(String, Window)>,
    /// The scenario with every default written out.
    pub resolved: toml::Table,
    /// Legal but suspicious choices, printed on stderr by `run`.
    pub warnings: Vec<String>,
}
