//! A scenario's part as a Functional Mock-up Unit's model: what the FMU's C
//! interface steps, and what its `modelDescription.xml` declares.
//!
//! - [`part`]: the parts (closed loop, plant, controller), the variables;
//! - `columns`: each part's outputs and inputs;
//! - [`units`]: units in SI base units, for `unitDefinitions`;
//! - [`parameters`]: the scenario's keys as parameters;
//! - `state`: a part's state on its concrete plant, stepped;
//! - [`model`]: [`Model`], the variables' values and the communication step.

mod columns;
pub mod model;
pub mod parameters;
pub mod part;
mod state;
pub mod units;

pub use model::{COMMAND_DELAY, Model, REFERENCE_FROM_SCENARIO, Snapshot};
pub use part::{Causality, Part, VarType, Variable};

#[cfg(test)]
mod tests;
