//! PID position control with a filtered derivative and anti-windup by
//! conditional integration (clamping). The output is the valve command.
//!
//! ```text
//! e   = x_d - x_p                                  (positive e extends)
//! u   = K_p e + I + D
//! I_k = I_{k-1} + K_i e_k T          unless the command is saturated and e_k
//!                                     drives it further into saturation
//! D_k = (T_f D_{k-1} + K_d (e_k - e_{k-1})) / (T_f + T)
//! ```
//!
//! `D` is `K_d s / (T_f s + 1)` applied to `e`, discretised by the backward
//! difference (stable for any `T_f >= 0`; `T_f = 0` is the plain backward
//! difference). The first sample takes `e_{-1} = e_0`, so a run does not
//! start with a derivative kick. The integral is the rectangle rule at the
//! sample period `T`.
//!
//! **Anti-windup.** While the valve is saturated (`|u| > 1` before the
//! valve's clamp) and `e` has the sign of `u`, integrating would only wind
//! the integral up; it is held instead, and resumes as soon as the error
//! turns or the command leaves saturation. Without it (`anti_windup =
//! false`) the integral grows during a long saturated transient and the
//! step overshoots by as much as it wound up.

use crate::signals::{Measurement, Output, Reference};

/// The PID gains.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pid {
    /// Proportional gain K_p \[1/m\].
    pub k_p: f64,
    /// Integral gain K_i \[1/(m s)\].
    pub k_i: f64,
    /// Derivative gain K_d \[s/m\].
    pub k_d: f64,
    /// Derivative filter time constant T_f \[s\].
    pub derivative_filter: f64,
    /// Conditional integration while saturated.
    pub anti_windup: bool,
}

/// The memory of [`Pid`].
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PidState {
    /// Integral term I \[-\].
    pub integral: f64,
    /// Filtered derivative term D \[-\].
    pub derivative: f64,
    /// Error of the previous sample \[m\].
    pub last_error: f64,
    /// Whether a sample has been taken.
    pub started: bool,
}

impl Pid {
    /// One sample of period `dt` \[s\]: the next state, the command and
    /// the channels `I`, `D`.
    #[inline]
    pub fn step(&self, state: &PidState, meas: &Measurement, r: &Reference, dt: f64) -> (PidState, Output) {
        let e = r.position - meas.position;
        let last = if state.started { state.last_error } else { e };
        let t_f = self.derivative_filter;
        let derivative = (t_f * state.derivative + self.k_d * (e - last)) / (t_f + dt);
        let proportional = self.k_p * e;
        let mut integral = state.integral + self.k_i * e * dt;
        let u = proportional + integral + derivative;
        if self.anti_windup && u.abs() > 1.0 && e * u > 0.0 {
            integral = state.integral;
        }
        let u = proportional + integral + derivative;
        let next = PidState { integral, derivative, last_error: e, started: true };
        (next, Output::with_channels(u, &[integral, derivative]))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn at(x: f64) -> Measurement {
        Measurement::new(x, 0.0, 0.0, 0.0)
    }

    #[test]
    fn hand_computed_samples() {
        let pid = Pid { k_p: 10.0, k_i: 50.0, k_d: 0.2, derivative_filter: 4e-3, anti_windup: true };
        let r = Reference::hold(0.11);
        // First sample: e = 0.01, no derivative kick, I = 50 * 0.01 * 1e-3.
        let (s1, o1) = pid.step(&PidState::default(), &at(0.10), &r, 1e-3);
        assert!((o1.u - (0.1 + 5e-4)).abs() < 1e-15, "{}", o1.u);
        assert_eq!(s1.derivative, 0.0);
        // Second: e = 0.008, D = (0 + 0.2 (0.008 - 0.01)) / (4e-3 + 1e-3) = -0.08.
        let (s2, o2) = pid.step(&s1, &at(0.102), &r, 1e-3);
        assert!((s2.derivative + 0.08).abs() < 1e-12);
        assert!((s2.integral - (5e-4 + 4e-4)).abs() < 1e-15);
        assert!((o2.u - (0.08 + 9e-4 - 0.08)).abs() < 1e-12);
    }

    /// K_p = 100 at e = +-0.05 m: u = +-5 and the integral holds at both rails.
    #[test]
    fn anti_windup_holds_the_integral_at_both_rails() {
        let pid = Pid { k_p: 100.0, k_i: 50.0, k_d: 0.0, derivative_filter: 0.0, anti_windup: true };
        for side in [1.0, -1.0] {
            let (s, o) = pid.step(&PidState::default(), &at(0.0), &Reference::hold(side * 0.05), 1e-3);
            assert_eq!((s.integral, o.u), (0.0, side * 5.0));
        }
    }
}
