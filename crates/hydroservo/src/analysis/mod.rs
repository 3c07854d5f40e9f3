//! Analysis of a drive before tuning it: the operating point that holds
//! the pistons at rest, the plant linearised there, its hydraulic modes,
//! the frequency responses and margins of linear loops around it, and a
//! check of the linearisation against the nonlinear plant.
//!
//! - [`operating_point`]: pressures and valve commands that hold given
//!   piston positions at rest (Newton on the right-hand side);
//! - [`linear_model`]: `x' = A x + B u`, `y = C x` by central differences of
//!   the plant's right-hand side and signals, and its modes;
//! - [`loop_response`]: one axis's loop in discrete time (the exact
//!   zero-order-hold model of [`LinearisedAxis`](crate::control::linearised::LinearisedAxis)),
//!   gain and phase margins, crossovers, bandwidth, step response, for the
//!   linear laws (P with feed-forward, PID), as one discrete state space;
//! - [`margins`]: gain and phase margins, bandwidth and the closed loop's
//!   poles of such a loop;
//! - [`state_space`]: the discrete single-input system those loops are,
//!   its response, poles, step and step characteristics;
//! - [`sine_dwell`]: the frequency response of the nonlinear plant, measured
//!   by simulation.

pub mod linear_model;
pub mod loop_response;
pub mod margins;
pub mod operating_point;
pub mod sine_dwell;
pub mod state_space;
