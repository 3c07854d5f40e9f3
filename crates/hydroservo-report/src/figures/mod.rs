//! The reproduction's figures: each run's error, position, pressures and
//! command, and the comparisons across runs ([`run`]); one zoom per claim
//! ([`claims`]); the estimator comparison beyond the paper ([`beyond`]);
//! each run's interactive chart ([`run_chart`]).

pub mod beyond;
pub mod claims;
pub mod run;
pub mod run_chart;
