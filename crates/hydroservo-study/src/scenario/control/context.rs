//! What a control kind's design knows of its axis, and how a design's
//! message names the controller's model.

use std::cell::RefCell;
use std::path::Path;

use hydroservo::control::AxisModel;
use hydroservo::error::short;

/// Everything a control kind's resolution needs to know about its axis.
pub struct AxisContext<'a> {
    /// The nominal model of the axis (the plant's values at mid stroke).
    pub model: AxisModel,
    /// Whether the axis has a reference.
    pub has_reference: bool,
    /// Directory that relative paths start from.
    pub base_dir: &'a Path,
    /// Duration of the run \[s\].
    pub duration: f64,
    /// Control sample rate \[Hz\].
    pub sample_rate: f64,
    /// Legal but suspicious choices, for stderr.
    pub warnings: &'a RefCell<Vec<String>>,
}

/// The controller's model, with the keys that set each of its values.
pub fn model_inputs(key: &str, m: &AxisModel) -> String {
    let c = &m.cylinder;
    format!(
        "the controller's model {key}.model (area_a = {} m², area_b = {} m², bulk_modulus = {} Pa, \
         leakage = {} m³/(s Pa), viscous_friction = {} N s/m, mass = {} kg, the valve's k_v = {} m³/(s √Pa) \
         from rated_flow_lpm and rated_drop_bar)",
        short(c.area_a),
        short(c.area_b),
        short(c.bulk_modulus),
        short(c.leakage),
        short(m.viscous),
        short(m.mass),
        short(m.valve.k_v()),
    )
}
