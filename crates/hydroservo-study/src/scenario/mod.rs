//! Scenario files: TOML text → a validated [`Scenario`], every default
//! written out in the resolved scenario that `run` saves as `scenario.toml`
//! (and accepts as is).
//!
//! Every key is declared once ([`keys`]: name, unit, range, default, one
//! line of description), in the module of the part it sets:
//! [`resolve`] the top level and the axes, [`numerics`] the integrator,
//! [`plant`] the plant kinds, [`hydraulics`] cylinders, valves, supply and
//! mounts, [`sensors`] the measurement, [`references`] the references,
//! [`control`] the controllers. Tables with a `kind` dispatch through a
//! registry ([`keys::Kinds`]). From the declarations come the parsing
//! ([`document`], [`table`]: unknown keys and wrong types with their line
//! and column), the range checks and their messages, and the generated
//! reference of every key ([`reference_page`]); [`lookup`] finds a dotted
//! key's declaration (its unit) in a resolved scenario.
//!
//! Units are SI unless the key names another (`supply_pressure_bar`,
//! `rated_flow_lpm`, `phi_deg`, `position_noise_um`, `filter_cutoff_hz`).

pub mod arms;
pub mod control;
pub mod document;
pub mod hydraulics;
pub mod keys;
pub mod load;
pub mod lookup;
pub mod numerics;
pub mod plant;
pub mod reference_page;
pub mod references;
pub mod resolve;
pub mod sensors;
pub mod spelling;
pub mod supply;
pub mod table;
pub mod validated;

pub use crate::error::{InputError, Res};
pub use load::{description, from_text, load, load_file, load_preset, to_toml};
pub use validated::{AxisSpec, Scenario};
