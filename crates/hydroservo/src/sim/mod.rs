//! The simulator: reference trajectories, integrators, the discrete-time
//! closed loop, and error metrics.

pub mod closed_loop;
pub mod integrator;
pub mod metrics;
pub mod replay;
