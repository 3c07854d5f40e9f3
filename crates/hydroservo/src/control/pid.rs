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
//! simulator's clamp) and `e` has the sign of `u`, integrating would only
//! wind the integral up; it is held instead, and resumes as soon as the
//! error turns or the command leaves saturation. Without it (`anti_windup =
//! false`) the integral grows during a long saturated transient and the
//! step overshoots by as much as it wound up.

use crate::control::{Channel, ControlInput, ControlLaw, ControlOutput, Needs, Parameter};
use crate::error::{SimError, require_non_negative};

/// The memory of [`Pid`]: integral and filtered derivative terms, the last
/// error, whether a sample has been taken.
pub use hydroservo_control::pid::PidState;

/// The PID gains.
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

impl Pid {
    /// A PID law, the gains checked (finite, >= 0, not all three 0: such a
    /// law never opens the valve); errors name the field (`k_p`,
    /// `derivative_filter`).
    pub fn design(k_p: f64, k_i: f64, k_d: f64, derivative_filter: f64, anti_windup: bool) -> Result<Self, SimError> {
        if k_p == 0.0 && k_i == 0.0 && k_d == 0.0 {
            return Err(SimError::invalid(
                "k_p",
                k_p,
                "> 0, or k_i or k_d > 0: with every gain 0 the law never opens the valve",
            ));
        }
        Ok(Pid {
            k_p: require_non_negative("k_p", k_p, "1/m")?,
            k_i: require_non_negative("k_i", k_i, "1/(m s)")?,
            k_d: require_non_negative("k_d", k_d, "s/m")?,
            derivative_filter: require_non_negative("derivative_filter", derivative_filter, "s")?,
            anti_windup,
        })
    }
}

impl Pid {
    /// The law as it runs (`hydroservo_control::pid`).
    #[inline]
    pub fn target_form(&self) -> hydroservo_control::pid::Pid {
        hydroservo_control::pid::Pid {
            k_p: self.k_p,
            k_i: self.k_i,
            k_d: self.k_d,
            derivative_filter: self.derivative_filter,
            anti_windup: self.anti_windup,
        }
    }
}

const PID_CHANNELS: [Channel; 2] = [
    Channel { name: "i_term", unit: "", description: "integral term I of the command" },
    Channel { name: "d_term", unit: "", description: "filtered derivative term D of the command" },
];

impl ControlLaw for Pid {
    type State = PidState;

    fn name(&self) -> &'static str {
        "PID"
    }

    fn needs(&self) -> Needs {
        Needs { reference: true, ..Default::default() }
    }

    fn channels(&self) -> &'static [Channel] {
        &PID_CHANNELS
    }

    fn parameters(&self) -> Vec<Parameter> {
        vec![
            Parameter::new("K_p", self.k_p, "1/m"),
            Parameter::new("K_i", self.k_i, "1/(m s)"),
            Parameter::new("K_d", self.k_d, "s/m"),
            Parameter::new("T_f", self.derivative_filter, "s"),
            Parameter::new("anti-windup", if self.anti_windup { 1.0 } else { 0.0 }, ""),
        ]
    }

    fn target(&self) -> Option<hydroservo_control::Law> {
        Some(hydroservo_control::Law::Pid(self.target_form()))
    }

    fn initial_state(&self) -> PidState {
        PidState::default()
    }

    #[inline]
    fn step(&self, state: &PidState, input: &ControlInput) -> (PidState, ControlOutput) {
        let (m, r) = input.target();
        self.target_form().step(state, &m, &r, input.dt)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::signals::{Measurement, RefSample};

    fn input(x: f64, xd: f64) -> ControlInput {
        ControlInput {
            t: 0.0,
            dt: 1e-3,
            reference: Some(RefSample { position: xd, ..Default::default() }),
            measured: Measurement { position: x, ..Default::default() },
        }
    }

    /// Every gain 0 is refused, naming `k_p`; any one gain alone is a law.
    #[test]
    fn a_pid_without_any_gain_is_refused() {
        let e = Pid::design(0.0, 0.0, 0.0, 0.0, true).unwrap_err().to_string();
        assert!(e.contains("k_p = 0") && e.contains("every gain 0"), "{e}");
        for (p, i, d) in [(1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0)] {
            assert!(Pid::design(p, i, d, 0.0, true).is_ok());
        }
    }

    #[test]
    fn hand_computed_samples() {
        let pid = Pid { k_p: 10.0, k_i: 50.0, k_d: 0.2, derivative_filter: 4e-3, anti_windup: true };
        // First sample: e = 0.01, no derivative kick, I = 50 * 0.01 * 1e-3.
        let (s1, o1) = pid.step(&pid.initial_state(), &input(0.10, 0.11));
        assert!((o1.u - (0.1 + 5e-4)).abs() < 1e-15, "{}", o1.u);
        assert_eq!(s1.derivative, 0.0);
        // Second: e = 0.008, D = (0 + 0.2 (0.008 - 0.01)) / (4e-3 + 1e-3) = -0.08.
        let (s2, o2) = pid.step(&s1, &input(0.102, 0.11));
        assert!((s2.derivative + 0.08).abs() < 1e-12);
        assert!((s2.integral - (5e-4 + 4e-4)).abs() < 1e-15);
        assert!((o2.u - (0.08 + 9e-4 - 0.08)).abs() < 1e-12);
    }

    #[test]
    fn a_derivative_kick_into_saturation_holds_the_integral() {
        // K_p = 10, K_i = 50, K_d = 0.2, T_f = 0, T = 1 ms; e goes 0.05 -> 0.06 m:
        // P = 0.6, D = 0.2 * 0.01 / 1e-3 = 2, I would be 50 * 0.06 * 1e-3 = 3e-3:
        // u = 2.603 > 1 with e > 0, so I stays 0 and u = 2.6.
        let pid = Pid { k_p: 10.0, k_i: 50.0, k_d: 0.2, derivative_filter: 0.0, anti_windup: true };
        let before = PidState { last_error: 0.05, started: true, ..Default::default() };
        let (s, o) = pid.step(&before, &input(0.0, 0.06));
        assert_eq!(s.integral, 0.0);
        assert!((o.u - 2.6).abs() < 1e-12, "u = {}", o.u);
    }

    #[test]
    fn a_command_of_exactly_one_is_not_beyond_saturation() {
        // Binary-exact numbers: K_p = 4, e = 0.125 m, K_i = 8, T = 1/16 s, I = 0.4375:
        // P = 0.5, I + K_i e T = 0.4375 + 0.0625 = 0.5, u = 1 exactly: the valve is at its
        // stop, not past it, and the integral integrates.
        let pid = Pid { k_p: 4.0, k_i: 8.0, k_d: 0.0, derivative_filter: 0.0, anti_windup: true };
        let before = PidState { integral: 0.4375, last_error: 0.125, started: true, ..Default::default() };
        let (s, o) = pid.step(&before, &ControlInput { dt: 0.0625, ..input(0.0, 0.125) });
        assert_eq!((s.integral, o.u), (0.5, 1.0));
    }

    #[test]
    fn the_report_lists_the_gains_channels_and_needs() {
        let pid = Pid { k_p: 10.0, k_i: 50.0, k_d: 0.2, derivative_filter: 4e-3, anti_windup: true };
        assert_eq!(pid.name(), "PID");
        let needs = pid.needs();
        assert!(needs.reference && !needs.signals.pressures && !needs.signals.acceleration);
        let listed: Vec<(String, f64)> = pid.parameters().into_iter().map(|q| (q.name, q.value)).collect();
        let want = [("K_p", 10.0), ("K_i", 50.0), ("K_d", 0.2), ("T_f", 4e-3), ("anti-windup", 1.0)];
        assert_eq!(listed, want.map(|(n, v)| (n.to_string(), v)));
        let free = Pid { anti_windup: false, ..pid };
        assert_eq!(free.parameters()[4].value, 0.0);
        // The channels are I and D, in that order: the hand-computed second sample's
        // I = 9e-4 and D = -0.08 (see hand_computed_samples).
        let names: Vec<&str> = pid.channels().iter().map(|c| c.name).collect();
        assert_eq!(names, ["i_term", "d_term"]);
        let (s1, _) = pid.step(&pid.initial_state(), &input(0.10, 0.11));
        let (_, o2) = pid.step(&s1, &input(0.102, 0.11));
        assert!((o2.channels[0] - 9e-4).abs() < 1e-15 && (o2.channels[1] + 0.08).abs() < 1e-12);
    }

    #[test]
    fn the_integral_holds_while_saturated_in_the_error_direction() {
        let pid = Pid { k_p: 100.0, k_i: 50.0, k_d: 0.0, derivative_filter: 0.0, anti_windup: true };
        let (s, o) = pid.step(&pid.initial_state(), &input(0.0, 0.05));
        assert!(o.u > 1.0 && s.integral == 0.0);
        // The same error without anti-windup winds up.
        let free = Pid { anti_windup: false, ..pid };
        assert!(free.step(&free.initial_state(), &input(0.0, 0.05)).0.integral > 0.0);
        // An error that drives the command out of saturation integrates.
        let wound = PidState { integral: 2.0, started: true, ..Default::default() };
        let (s, _) = pid.step(&wound, &input(0.001, 0.0));
        assert!(s.integral < 2.0);
    }

    /// Both rails, by hand (K_p = 100, K_i = 50, T = 1 ms): at e = +0.05 m
    /// the command is +5 and the integral holds; at e = -0.05 m it is -5
    /// and the integral holds too. Leaving either rail integrates at once:
    /// from I = +2 (u = +2 - 0.1) an error of -1 mm gives I = 2 - 5e-5,
    /// and from I = -2 an error of +1 mm gives I = -2 + 5e-5. A law that
    /// clamped one rail only fails here.
    #[test]
    fn anti_windup_holds_at_both_rails_and_releases_at_both() {
        let pid = Pid { k_p: 100.0, k_i: 50.0, k_d: 0.0, derivative_filter: 0.0, anti_windup: true };
        for side in [1.0, -1.0] {
            let (s, o) = pid.step(&pid.initial_state(), &input(0.0, side * 0.05));
            assert_eq!((s.integral, o.u), (0.0, side * 5.0), "rail {side}");
            let wound = PidState { integral: side * 2.0, started: true, last_error: 0.0, ..Default::default() };
            let (s, o) = pid.step(&wound, &input(side * 0.001, 0.0));
            assert!((s.integral - side * (2.0 - 5e-5)).abs() < 1e-15, "rail {side}: I = {}", s.integral);
            assert!((o.u - side * (2.0 - 5e-5 - 0.1)).abs() < 1e-12, "rail {side}: u = {}", o.u);
            // Still saturated but the error now opposes it: integrate (it unwinds).
            let deep = PidState { integral: side * 3.0, started: true, ..Default::default() };
            let (s, o) = pid.step(&deep, &input(side * 0.001, 0.0));
            assert!(side * o.u > 1.0 && (s.integral - side * (3.0 - 5e-5)).abs() < 1e-15, "rail {side}");
        }
    }
}
