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
        /// Time at which the state was found non-finite \[s\].
        t_s: f64,
        /// Name of the first non-finite state variable.
        variable: String,
        /// Its value (NaN or ±inf).
        value: f64,
    },
    /// A control law's command or one of its internal signals became NaN
    /// or infinite: its gains or its adaptation are unstable as discretised.
    #[error(
        "axis {axis}'s {law} law became non-finite at t = {t_s} s ({channel} = {value}): \
         its gains or its adaptation rates are too large for the sample rate"
    )]
    ControlNonFinite {
        /// Time of the sample \[s\].
        t_s: f64,
        /// The axis, from 1.
        axis: usize,
        /// The law's short name (`PID`, `AFLSC`).
        law: &'static str,
        /// The command `u` or the name of the law's channel (`d_term`, `a2`).
        channel: &'static str,
        /// Its value (NaN or ±inf).
        value: f64,
    },
    /// The adaptive integrator gave up (step size collapsed, too many steps).
    #[error("the integrator failed at t = {t_s} s: {reason}")]
    Integrator {
        /// Time at which the integrator stopped \[s\].
        t_s: f64,
        /// What the integrator reported.
        reason: String,
    },
}

impl SimError {
    /// Shorthand for [`SimError::InvalidParameter`].
    ///
    /// A number the value's `Display` spells out in more than 17 characters
    /// (`1e-300` has 300 digits in positional form) is written in exponent
    /// form; trailing spaces of the range (a unitless key) are trimmed.
    pub fn invalid(key: impl Into<String>, value: impl ToString, allowed: impl Into<String>) -> Self {
        let mut value = value.to_string();
        if value.len() > 17
            && let Ok(v) = value.parse::<f64>()
        {
            value = short(v);
        }
        let allowed = allowed.into().trim_end().to_string();
        SimError::InvalidParameter { key: key.into(), value, allowed }
    }
}

impl SimError {
    /// The same error with its key inside `prefix` (a table or a field
    /// path): a library error names the field of the struct it checked,
    /// `lambda`, and the caller says where that struct sits,
    /// `hss1.control.lambda`. Other errors are returned as they are.
    pub fn within(self, prefix: &str) -> Self {
        match self {
            SimError::InvalidParameter { key, value, allowed } if !prefix.is_empty() => {
                SimError::InvalidParameter { key: format!("{prefix}.{key}"), value, allowed }
            }
            other => other,
        }
    }

    /// The same error with its key replaced by `key` (a load that is the sum
    /// of several fields, named by its sources).
    pub fn renamed(self, key: impl Into<String>) -> Self {
        match self {
            SimError::InvalidParameter { value, allowed, .. } => {
                SimError::InvalidParameter { key: key.into(), value, allowed }
            }
            other => other,
        }
    }
}

/// `v` in short form: its shortest round-trip digits, in exponent form
/// outside [1e-4, 1e15) (`1e-300`, `2.5e20`), positional inside (`0.002`).
pub fn short(v: f64) -> String {
    if v == 0.0 {
        return "0".into();
    }
    if !v.is_finite() || (1e-4..1e15).contains(&v.abs()) { format!("{v}") } else { format!("{v:e}") }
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_in_messages_are_short() {
        assert_eq!(short(1e-300), "1e-300");
        assert_eq!(short(1e300), "1e300");
        assert_eq!(short(-2.5e20), "-2.5e20");
        assert_eq!(short(0.002), "0.002");
        assert_eq!(short(350.0), "350");
        assert_eq!((short(0.0), short(-0.0)), ("0".to_string(), "0".to_string()));
        assert_eq!(short(f64::NEG_INFINITY), "-inf");
        let e = require_positive("plant.mass", -1e-300, "kg").unwrap_err().to_string();
        assert_eq!(e, "plant.mass = -1e-300: must be finite and > 0 kg");
        // A unitless key: no trailing space.
        let e = require_in("hss1.valve.spool_damping", 1e300, 0.0, 10.0, "").unwrap_err().to_string();
        assert_eq!(e, "hss1.valve.spool_damping = 1e300: must be in [0, 10]");
        assert_eq!(require_finite("plant.load", -2.5, "N"), Ok(-2.5));
        let e = require_finite("plant.load", f64::NAN, "N").unwrap_err().to_string();
        assert_eq!(e, "plant.load = NaN: must be a finite number N");
        // Zero is not positive, but it is not negative either.
        assert!(require_positive("plant.mass", 0.0, "kg").is_err());
        assert_eq!(require_positive("plant.mass", 5e-324, "kg"), Ok(5e-324));
        assert_eq!(require_non_negative("plant.leakage", 0.0, ""), Ok(0.0));
        assert!(require_non_negative("plant.leakage", -5e-324, "").is_err());
        // Seventeen characters are still written out; eighteen are not.
        let e = SimError::invalid("k", 12345678901234568.0, "in [0, 1]").to_string();
        assert_eq!(e, "k = 12345678901234568: must be in [0, 1]");
        let e = SimError::invalid("k", 123456789012345680.0, "in [0, 1]").to_string();
        assert_eq!(e, "k = 1.2345678901234568e17: must be in [0, 1]");
        // Text that is not a number is left as it is.
        let e = SimError::invalid("kind", "\"a very long kind name here\"", "one of \"x\"").to_string();
        assert_eq!(e, "kind = \"a very long kind name here\": must be one of \"x\"");
    }
}
