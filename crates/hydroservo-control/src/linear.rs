//! The linear baseline: proportional position control with optional
//! velocity feed-forward. Its gain is designed by the simulator on the
//! linearised axis (`hydroservo::control::linear`).
//!
//! ```text
//! u = clamp(K_p (x_d - x_p) + K_ff x_d', -1, 1)
//! ```

use crate::signals::{Measurement, Output, Reference};

/// Gains of the linear baseline.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinearGains {
    /// Proportional gain K_p \[1/m\].
    pub k_p: f64,
    /// Velocity feed-forward gain K_ff \[s/m\]; 0 for pure P control.
    pub k_ff: f64,
}

impl LinearGains {
    /// `u = K_p (x_d - x_p) + K_ff x_d'`, saturated to [-1, 1].
    #[inline]
    pub fn command(&self, position: f64, reference_position: f64, reference_velocity: f64) -> f64 {
        (self.k_p * (reference_position - position) + self.k_ff * reference_velocity).clamp(-1.0, 1.0)
    }

    /// One sample.
    #[inline]
    pub fn step(&self, meas: &Measurement, r: &Reference) -> Output {
        Output::command(self.command(meas.position, r.position, r.velocity))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn proportional_with_feedforward_by_hand() {
        let g = LinearGains { k_p: 20.0, k_ff: 2.0 };
        // 20 (0.11 - 0.10) + 2 * 0.05 = 0.3.
        assert!((g.command(0.10, 0.11, 0.05) - 0.3).abs() < 1e-15);
        assert_eq!(g.command(0.0, 1.0, 0.0), 1.0);
    }
}
