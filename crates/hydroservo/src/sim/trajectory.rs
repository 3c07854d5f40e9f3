//! Reference trajectories `x_d(t)` with their analytic derivatives
//! (model.md section 3).
//!
//! ```text
//! x_d(t) = x_mid - x_amp cos(2 pi t / T)
//! ```
//!
//! With `x_mid = S/2`, `x_amp = 0.45 S` each cylinder goes from one end to the
//! other and back in `T`, keeping 5 % of the stroke clear of each end stop.
//!
//! Besides the sweep: a step (for linear and PID loops; its derivatives are
//! zero) and a smooth step for the feedback-linearising laws, which need
//! `x_d'''`: the quintic `x_d = x_0 + (x_1 - x_0) (10 s^3 - 15 s^4 + 6 s^5)`,
//! `s = (t - t_0) / T_r` clamped to [0, 1], whose velocity and acceleration
//! are zero at both ends and whose jerk is bounded (`60 |x_1 - x_0| / T_r^3`).

use std::f64::consts::TAU;

use crate::signals::RefSample;

/// A reference trajectory for one cylinder.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Reference {
    /// No reference (open-loop runs): no error is computed.
    None,
    /// `x_d = centre - amplitude cos(2 pi t / period)`.
    Cosine {
        /// x_mid [m]
        centre: f64,
        /// x_amp [m]
        amplitude: f64,
        /// T [s]
        period: f64,
    },
    /// `x_d = initial` before `time`, `final_value` from `time` on.
    Step {
        /// Step time t_0 [s].
        time: f64,
        /// x_0 [m]
        initial: f64,
        /// x_1 [m]
        final_value: f64,
    },
    /// The quintic from `initial` to `final_value` over `rise_time` from `time`.
    SmoothStep {
        /// Start t_0 [s].
        time: f64,
        /// x_0 [m]
        initial: f64,
        /// x_1 [m]
        final_value: f64,
        /// Rise time T_r [s], > 0.
        rise_time: f64,
    },
}

/// Fraction of the stroke kept clear of each end stop by [`Reference::sweep`].
pub const END_CLEARANCE: f64 = 0.05;

impl Reference {
    /// model.md's sweep: end to end and back in `period`, 5 % clear of the stops.
    pub fn sweep(stroke: f64, period: f64) -> Self {
        Reference::Cosine { centre: 0.5 * stroke, amplitude: (0.5 - END_CLEARANCE) * stroke, period }
    }

    /// The reference at time `t`, `None` for [`Reference::None`].
    #[inline]
    pub fn sample(&self, t: f64) -> Option<RefSample> {
        match *self {
            Reference::None => None,
            Reference::Cosine { centre, amplitude, period } => {
                let w = TAU / period;
                let (s, c) = (w * t).sin_cos();
                Some(RefSample {
                    position: centre - amplitude * c,
                    velocity: amplitude * w * s,
                    acceleration: amplitude * w * w * c,
                    jerk: -amplitude * w * w * w * s,
                })
            }
            Reference::Step { time, initial, final_value } => {
                Some(RefSample { position: if t >= time { final_value } else { initial }, ..Default::default() })
            }
            Reference::SmoothStep { time, initial, final_value, rise_time } => {
                let s = ((t - time) / rise_time).clamp(0.0, 1.0);
                let inside = if t > time && t < time + rise_time { 1.0 } else { 0.0 };
                let h = final_value - initial;
                let (s2, s3) = (s * s, s * s * s);
                Some(RefSample {
                    position: initial + h * s3 * (10.0 - 15.0 * s + 6.0 * s2),
                    velocity: inside * h * 30.0 * s2 * (1.0 - s) * (1.0 - s) / rise_time,
                    acceleration: inside * h * 60.0 * s * (1.0 - s) * (1.0 - 2.0 * s) / rise_time.powi(2),
                    jerk: inside * h * 60.0 * (1.0 - 6.0 * s + 6.0 * s2) / rise_time.powi(3),
                })
            }
        }
    }

    /// Lowest and highest position the reference reaches [m].
    pub fn range(&self) -> Option<(f64, f64)> {
        match *self {
            Reference::None => None,
            Reference::Cosine { centre, amplitude, .. } => Some((centre - amplitude.abs(), centre + amplitude.abs())),
            Reference::Step { initial, final_value, .. } | Reference::SmoothStep { initial, final_value, .. } => {
                Some((initial.min(final_value), initial.max(final_value)))
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn derivatives_match_finite_differences() {
        let r = Reference::sweep(0.25, 3.0);
        let h = 1e-5;
        for &t in &[0.0, 0.4, 1.1, 2.9] {
            let (a, b, m) = (r.sample(t - h).unwrap(), r.sample(t + h).unwrap(), r.sample(t).unwrap());
            assert!(((b.position - a.position) / (2.0 * h) - m.velocity).abs() < 1e-7);
            assert!(((b.velocity - a.velocity) / (2.0 * h) - m.acceleration).abs() < 1e-6);
            assert!(((b.acceleration - a.acceleration) / (2.0 * h) - m.jerk).abs() < 1e-5);
        }
    }

    #[test]
    fn smooth_step_derivatives_match_finite_differences_and_rest_at_the_ends() {
        let r = Reference::SmoothStep { time: 0.5, initial: 0.1, final_value: 0.3, rise_time: 0.4 };
        let h = 1e-6;
        for &t in &[0.55, 0.7, 0.81, 0.89] {
            let (a, b, m) = (r.sample(t - h).unwrap(), r.sample(t + h).unwrap(), r.sample(t).unwrap());
            assert!(((b.position - a.position) / (2.0 * h) - m.velocity).abs() < 1e-6);
            assert!(((b.velocity - a.velocity) / (2.0 * h) - m.acceleration).abs() < 1e-4);
            assert!(((b.acceleration - a.acceleration) / (2.0 * h) - m.jerk).abs() < 1e-2);
        }
        // Peak velocity 15/8 (x_1 - x_0) / T_r at mid rise; at rest outside.
        assert!((r.sample(0.7).unwrap().velocity - 1.875 * 0.2 / 0.4).abs() < 1e-12);
        for t in [0.0, 0.5, 0.9, 2.0] {
            let s = r.sample(t).unwrap();
            assert_eq!((s.velocity, s.acceleration, s.jerk), (0.0, 0.0, 0.0), "t = {t}");
        }
        assert_eq!(r.sample(0.2).unwrap().position, 0.1);
        assert!((r.sample(1.0).unwrap().position - 0.3).abs() < 1e-15);
        assert_eq!(r.range(), Some((0.1, 0.3)));
    }

    #[test]
    fn sweep_keeps_five_percent_clear() {
        let r = Reference::sweep(0.25, 3.0);
        let (lo, hi) = r.range().unwrap();
        assert!((lo - 0.0125).abs() < 1e-15 && (hi - 0.2375).abs() < 1e-15);
        assert!((r.sample(0.0).unwrap().position - lo).abs() < 1e-15);
        assert!((r.sample(1.5).unwrap().position - hi).abs() < 1e-15);
    }
}
