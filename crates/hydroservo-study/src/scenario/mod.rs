//! Scenario files: TOML text → raw structs → a validated [`Scenario`].
//!
//! - [`raw`]: the schema, every key optional (syntax, types, key names);
//! - [`document`]: tables with a `kind`, read at their path with positions;
//! - [`resolve`]: the one place where defaults are filled, units converted
//!   and every range checked, with the key, the value and the allowed range
//!   in the message; it also returns the fully resolved raw scenario, every
//!   default written out, which `run` saves as `scenario.toml` and accepts
//!   as is;
//! - [`load`]: from text, a file or a preset; [`validated`]: the result;
//! - [`control`]: the control kinds, each a raw table designed into a
//!   library controller (the gains come from the library's design
//!   functions, so a library user gets the same gains).
//!
//! Units are SI unless the key names another (`supply_pressure_bar`,
//! `rated_flow_lpm`, `phi_deg`, `position_noise_um`, `filter_cutoff_hz`).

pub mod control;
pub mod document;
pub mod keys;
pub mod load;
pub mod raw;
pub mod resolve;
pub mod validated;

pub use crate::error::{InputError, Res};
pub use load::{description, from_text, load, load_file, load_preset};
pub use raw::{RawScenario, to_toml};
pub use validated::{AxisSpec, Scenario};
