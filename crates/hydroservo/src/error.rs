//! Errors of the library: invalid parameters and failed runs.

use thiserror::Error;

/// What can go wrong when building or running a simulation.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum SimError {
    /// A parameter outside its physical range.
    #[error("{key} = {value}: must be {allowed}")]
    InvalidParameter {
        /// The parameter's name, as the user spells it.
        key: String,
        /// The offending value, formatted in the user's unit.
        value: String,
        /// The allowed range, in words (`"> 0"`, `"in [0, 0.25] m"`).
        allowed: String,
    },
    /// The state became NaN or infinite: the run diverged.
    #[error("the state became non-finite at t = {t_s} s ({variable} = {value})")]
    NonFinite {
        /// Time at which the state was found non-finite [s].
        t_s: f64,
        /// Name of the first non-finite state variable.
        variable: &'static str,
        /// Its value (NaN or ±inf).
        value: f64,
    },
    /// The adaptive integrator gave up (step size collapsed, too many steps).
    #[error("the integrator failed at t = {t_s} s: {reason}")]
    Integrator {
        /// Time at which the integrator stopped [s].
        t_s: f64,
        /// What the integrator reported.
        reason: String,
    },
}

impl SimError {
    /// Shorthand for [`SimError::InvalidParameter`].
    pub fn invalid(key: impl Into<String>, value: impl ToString, allowed: impl Into<String>) -> Self {
        SimError::InvalidParameter { key: key.into(), value: value.to_string(), allowed: allowed.into() }
    }
}

/// `value` if it is finite and > 0; `unit` completes the allowed range in the error.
pub fn require_positive(key: &str, value: f64, unit: &str) -> Result<f64, SimError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(SimError::invalid(key, value, format!("finite and > 0 {unit}")))
    }
}

/// `value` if it is finite and >= 0.
pub fn require_non_negative(key: &str, value: f64, unit: &str) -> Result<f64, SimError> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(SimError::invalid(key, value, format!("finite and >= 0 {unit}")))
    }
}

/// `value` if it is finite.
pub fn require_finite(key: &str, value: f64, unit: &str) -> Result<f64, SimError> {
    if value.is_finite() { Ok(value) } else { Err(SimError::invalid(key, value, format!("a finite number {unit}"))) }
}

/// `value` if it lies in `[lo, hi]`.
pub fn require_in(key: &str, value: f64, lo: f64, hi: f64, unit: &str) -> Result<f64, SimError> {
    if value.is_finite() && value >= lo && value <= hi {
        Ok(value)
    } else {
        Err(SimError::invalid(key, value, format!("in [{lo}, {hi}] {unit}")))
    }
}
