//! The part of a scenario an FMU holds, and its variables as an importer
//! sees them: name, type, causality, unit, start value.
//!
//! - `closed-loop`: the whole scenario, reference and noise as in `run`;
//!   outputs are `trajectory.csv`'s columns.
//! - `plant`: the plant and its sensors; inputs are the valve commands
//!   `u<i>`, outputs the true signals and what the sensors read
//!   (`x<i>_meas`, ...).
//! - `controller`: each axis's law; inputs are the measured signals and
//!   the references, outputs the commands `u<i>` and the laws' channels.

use std::fmt;

/// The part of a scenario an FMU holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Part {
    /// The whole closed loop.
    ClosedLoop,
    /// The plant with its sensors.
    Plant,
    /// Each axis's control law.
    Controller,
}

impl Part {
    /// Every part, in the order of the command line's help.
    pub const ALL: [Part; 3] = [Part::ClosedLoop, Part::Plant, Part::Controller];

    /// Its name on the command line and in `resources/part`.
    pub fn name(self) -> &'static str {
        match self {
            Part::ClosedLoop => "closed-loop",
            Part::Plant => "plant",
            Part::Controller => "controller",
        }
    }

    /// The part called `name`; the error names the key, the value and the
    /// allowed values.
    pub fn parse(name: &str) -> Result<Part, String> {
        Part::ALL.into_iter().find(|p| p.name() == name.trim()).ok_or_else(|| {
            let allowed: Vec<&str> = Part::ALL.iter().map(|p| p.name()).collect();
            format!("part = {name:?} is not a part: allowed are {}", allowed.join(", "))
        })
    }
}

impl fmt::Display for Part {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// Who sets a variable.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Causality {
    /// A scenario key, set before initialisation.
    Parameter,
    /// Set by the importer at every communication point.
    Input,
    /// Computed by the FMU.
    Output,
}

/// A variable's type.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum VarType {
    /// A number.
    Real,
    /// A whole number (integer scenario keys: `integrator.substeps`).
    Integer,
    /// A flag.
    Boolean,
}

/// One variable of the FMU; its value reference is its index in the list.
#[derive(Debug, Clone, PartialEq)]
pub struct Variable {
    /// Flat name: a trajectory column (`x1`, `pA2_meas`) or a dotted
    /// scenario key (`hss1.cylinder.bulk_modulus`).
    pub name: String,
    /// Its type.
    pub kind: VarType,
    /// Who sets it.
    pub causality: Causality,
    /// Its unit (the scenario file's for a parameter), `""` for none.
    pub unit: String,
    /// What it is, in one line.
    pub description: String,
    /// Its start value: a parameter's value in the exported scenario, an
    /// input's value before the importer sets one.
    pub start: f64,
}
