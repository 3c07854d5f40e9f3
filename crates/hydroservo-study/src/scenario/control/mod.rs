//! `[axis.NAME.control]` and `[axis.NAME.control.model]`: each control kind's keys,
//! and how its table becomes a library controller.
//!
//! - [`kinds`]: the registry of control kinds, and the checks every design passes;
//! - [`context`]: what a design knows of its axis; [`checks`]: the design rules' warnings;
//! - [`laws`]: the closed-loop kinds (linear, FLPC, FLSC, AFLSC, PID);
//! - [`open_loop`]: the open-loop signals;
//! - [`model`]: the controller's own model of its axis.

pub mod checks;
pub mod context;
pub mod kinds;
pub mod laws;
pub mod model;
pub mod open_loop;

pub use context::AxisContext;
pub use kinds::{CONTROL_KINDS, resolve};
