//! Functions of time: the references an axis tracks and the commands an
//! open-loop axis gets, with their analytic derivatives up to the jerk
//! (the feedback-linearising laws need `x_d'''`).
//!
//! ```text
//! Cosine:     x = centre - amplitude cos(2 pi t / period)             (model.md section 3)
//! Step:       x = initial before time, final_value from then on
//! SmoothStep: x = x_0 + (x_1 - x_0) (10 s^3 - 15 s^4 + 6 s^5),  s = (t - t_0) / T_r in [0, 1]
//! Sine:       x = offset + amplitude sin(2 pi f t + phase)
//! Chirp:      x = offset + amplitude sin(2 pi (f0 t + (f1 - f0) t^2 / (2 T))), f1 held after T
//! Table:      samples (t, x), linearly interpolated, the first and last held
//! ```
//!
//! With `centre = S/2`, `amplitude = 0.45 S` the cosine goes from one end
//! of the stroke to the other and back in `period`, keeping 5 % of the
//! stroke clear of each end stop ([`Signal::sweep`]). The smooth step's
//! velocity and acceleration are zero at both ends and its jerk is bounded
//! (`60 |x_1 - x_0| / T_r^3`).

use std::f64::consts::TAU;

use crate::error::{SimError, require_finite, require_non_negative, require_positive};
use crate::signals::RefSample;

/// A function of time: a reference position \[m\] or a valve command \[-\].
#[derive(Debug, Clone, PartialEq)]
pub enum Signal {
    /// `x = value`.
    Constant {
        /// The value.
        value: f64,
    },
    /// `x = initial` before `time`, `final_value` from `time` on.
    Step {
        /// Step time t_0 \[s\].
        time: f64,
        /// Value before the step.
        initial: f64,
        /// Value from the step on.
        final_value: f64,
    },
    /// The quintic from `initial` to `final_value` over `rise_time` from `time`.
    SmoothStep {
        /// Start t_0 \[s\].
        time: f64,
        /// x_0.
        initial: f64,
        /// x_1.
        final_value: f64,
        /// Rise time T_r \[s\], > 0.
        rise_time: f64,
    },
    /// `x = offset + amplitude sin(2 pi frequency t + phase)`.
    Sine {
        /// Amplitude.
        amplitude: f64,
        /// Frequency f \[Hz\].
        frequency: f64,
        /// Phase \[rad\].
        phase: f64,
        /// Offset.
        offset: f64,
    },
    /// `x = centre - amplitude cos(2 pi t / period)`: the paper's sweep.
    Cosine {
        /// x_mid.
        centre: f64,
        /// x_amp.
        amplitude: f64,
        /// T \[s\].
        period: f64,
    },
    /// A linear chirp from `f0` to `f1` over `duration`, holding `f1` after it.
    Chirp {
        /// Amplitude.
        amplitude: f64,
        /// Start frequency \[Hz\].
        f0: f64,
        /// End frequency \[Hz\].
        f1: f64,
        /// Sweep time T \[s\].
        duration: f64,
        /// Offset.
        offset: f64,
    },
    /// Samples `(t, x)`, linearly interpolated, held at the ends; times
    /// strictly increasing.
    Table {
        /// Times \[s\].
        t: Vec<f64>,
        /// Values, one per time.
        u: Vec<f64>,
    },
}

/// The chirp's phase `2 pi (f0 t_c + (f1 - f0) t_c^2 / (2 T)) + 2 pi f1 (t - t_c)`,
/// `t_c = min(t, T)` \[rad\].
fn chirp_phase(f0: f64, f1: f64, duration: f64, t: f64) -> f64 {
    let tc = t.min(duration);
    TAU * (f0 * tc + (f1 - f0) * tc * tc / (2.0 * duration)) + TAU * f1 * (t - tc)
}

/// Fraction of the stroke kept clear of each end stop by [`Signal::sweep`].
pub const END_CLEARANCE: f64 = 0.05;

impl Signal {
    /// model.md's sweep: end to end and back in `period`, 5 % clear of the stops.
    pub fn sweep(stroke: f64, period: f64) -> Self {
        Signal::Cosine { centre: 0.5 * stroke, amplitude: (0.5 - END_CLEARANCE) * stroke, period }
    }

    /// Checks what a caller built: finite numbers, positive periods, rise
    /// and sweep times, a table with at least one sample, as many values as
    /// times and times strictly increasing. Errors name the field.
    pub fn validate(&self) -> Result<(), SimError> {
        match self {
            Signal::Constant { value } => {
                require_finite("value", *value, "")?;
            }
            Signal::Step { time, initial, final_value } => {
                require_finite("time", *time, "s")?;
                require_finite("initial", *initial, "")?;
                require_finite("final_value", *final_value, "")?;
            }
            Signal::SmoothStep { time, initial, final_value, rise_time } => {
                require_finite("time", *time, "s")?;
                require_finite("initial", *initial, "")?;
                require_finite("final_value", *final_value, "")?;
                require_positive("rise_time", *rise_time, "s")?;
            }
            Signal::Sine { amplitude, frequency, phase, offset } => {
                require_finite("amplitude", *amplitude, "")?;
                require_non_negative("frequency", *frequency, "Hz")?;
                require_finite("phase", *phase, "rad")?;
                require_finite("offset", *offset, "")?;
            }
            Signal::Cosine { centre, amplitude, period } => {
                require_finite("centre", *centre, "")?;
                require_finite("amplitude", *amplitude, "")?;
                require_positive("period", *period, "s")?;
            }
            Signal::Chirp { amplitude, f0, f1, duration, offset } => {
                require_finite("amplitude", *amplitude, "")?;
                require_non_negative("f0", *f0, "Hz")?;
                require_non_negative("f1", *f1, "Hz")?;
                require_positive("duration", *duration, "s")?;
                require_finite("offset", *offset, "")?;
            }
            Signal::Table { t, u } => {
                if t.is_empty() {
                    return Err(SimError::invalid("t", "[]", "at least one sample"));
                }
                if u.len() != t.len() {
                    return Err(SimError::invalid(
                        "u",
                        format!("{} values", u.len()),
                        format!("{} values, one per time", t.len()),
                    ));
                }
                for (k, (ti, ui)) in t.iter().zip(u).enumerate() {
                    require_finite(&format!("t[{k}]"), *ti, "s")?;
                    require_finite(&format!("u[{k}]"), *ui, "")?;
                    if k > 0 && *ti <= t[k - 1] {
                        return Err(SimError::invalid(
                            format!("t[{k}]"),
                            ti,
                            format!("> t[{}] = {} s (times strictly increasing)", k - 1, t[k - 1]),
                        ));
                    }
                }
            }
        }
        Ok(())
    }

    /// The value at time `t` (0 for an empty table, which
    /// [`Signal::validate`] refuses).
    pub fn value(&self, t: f64) -> f64 {
        match self {
            Signal::Sine { amplitude, frequency, phase, offset } => {
                offset + amplitude * (TAU * frequency * t + phase).sin()
            }
            Signal::Chirp { amplitude, f0, f1, duration, offset } => {
                offset + amplitude * chirp_phase(*f0, *f1, *duration, t).sin()
            }
            Signal::Table { t: ts, u } => {
                let i = ts.partition_point(|&ti| ti <= t);
                match (ts.len(), i) {
                    (0, _) => 0.0,
                    (_, 0) => u[0],
                    (n, i) if i == n => u[n - 1],
                    (_, i) => {
                        let w = (t - ts[i - 1]) / (ts[i] - ts[i - 1]);
                        u[i - 1] + w * (u[i] - u[i - 1])
                    }
                }
            }
            other => other.sample(t).position,
        }
    }

    /// The value and its first three derivatives at time `t`.
    #[inline]
    pub fn sample(&self, t: f64) -> RefSample {
        match *self {
            Signal::Constant { value } => RefSample { position: value, ..Default::default() },
            Signal::Cosine { centre, amplitude, period } => {
                let w = TAU / period;
                let (s, c) = (w * t).sin_cos();
                RefSample {
                    position: centre - amplitude * c,
                    velocity: amplitude * w * s,
                    acceleration: amplitude * w * w * c,
                    jerk: -amplitude * w * w * w * s,
                }
            }
            Signal::Step { time, initial, final_value } => {
                RefSample { position: if t >= time { final_value } else { initial }, ..Default::default() }
            }
            Signal::SmoothStep { time, initial, final_value, rise_time } => {
                let s = ((t - time) / rise_time).clamp(0.0, 1.0);
                let inside = if t > time && t < time + rise_time { 1.0 } else { 0.0 };
                let h = final_value - initial;
                let (s2, s3) = (s * s, s * s * s);
                RefSample {
                    position: initial + h * s3 * (10.0 - 15.0 * s + 6.0 * s2),
                    velocity: inside * h * 30.0 * s2 * (1.0 - s) * (1.0 - s) / rise_time,
                    acceleration: inside * h * 60.0 * s * (1.0 - s) * (1.0 - 2.0 * s) / rise_time.powi(2),
                    jerk: inside * h * 60.0 * (1.0 - 6.0 * s + 6.0 * s2) / rise_time.powi(3),
                }
            }
            Signal::Sine { amplitude, frequency, phase, .. } => {
                let w = TAU * frequency;
                let (s, c) = (w * t + phase).sin_cos();
                RefSample {
                    position: self.value(t),
                    velocity: amplitude * w * c,
                    acceleration: -amplitude * w * w * s,
                    jerk: -amplitude * w * w * w * c,
                }
            }
            Signal::Chirp { amplitude, f0, f1, duration, .. } => {
                // theta' = 2 pi f(t), f rising linearly to f1 at the end of the sweep.
                let sweeping = t < duration;
                let f = if sweeping { f0 + (f1 - f0) * t / duration } else { f1 };
                let (w, dw) = (TAU * f, if sweeping { TAU * (f1 - f0) / duration } else { 0.0 });
                let (s, c) = chirp_phase(f0, f1, duration, t).sin_cos();
                RefSample {
                    position: self.value(t),
                    velocity: amplitude * c * w,
                    acceleration: amplitude * (c * dw - s * w * w),
                    jerk: -amplitude * (3.0 * s * w * dw + c * w * w * w),
                }
            }
            Signal::Table { t: ref ts, ref u } => {
                let i = ts.partition_point(|&ti| ti <= t);
                let slope = if i == 0 || i >= ts.len() { 0.0 } else { (u[i] - u[i - 1]) / (ts[i] - ts[i - 1]) };
                RefSample { position: self.value(t), velocity: slope, ..Default::default() }
            }
        }
    }

    /// Lowest and highest value the signal reaches.
    pub fn range(&self) -> (f64, f64) {
        match self {
            Signal::Constant { value } => (*value, *value),
            Signal::Cosine { centre, amplitude, .. } => (centre - amplitude.abs(), centre + amplitude.abs()),
            Signal::Step { initial, final_value, .. } | Signal::SmoothStep { initial, final_value, .. } => {
                (initial.min(*final_value), initial.max(*final_value))
            }
            Signal::Sine { amplitude, offset, .. } | Signal::Chirp { amplitude, offset, .. } => {
                (offset - amplitude.abs(), offset + amplitude.abs())
            }
            Signal::Table { u, .. } => {
                u.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &x| (lo.min(x), hi.max(x)))
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn derivatives_match_finite_differences() {
        let r = Signal::sweep(0.25, 3.0);
        let h = 1e-5;
        for &t in &[0.0, 0.4, 1.1, 2.9] {
            let (a, b, m) = (r.sample(t - h), r.sample(t + h), r.sample(t));
            assert!(((b.position - a.position) / (2.0 * h) - m.velocity).abs() < 1e-7);
            assert!(((b.velocity - a.velocity) / (2.0 * h) - m.acceleration).abs() < 1e-6);
            assert!(((b.acceleration - a.acceleration) / (2.0 * h) - m.jerk).abs() < 1e-5);
        }
    }

    #[test]
    fn smooth_step_derivatives_match_finite_differences_and_rest_at_the_ends() {
        let r = Signal::SmoothStep { time: 0.5, initial: 0.1, final_value: 0.3, rise_time: 0.4 };
        let h = 1e-6;
        for &t in &[0.55, 0.7, 0.81, 0.89] {
            let (a, b, m) = (r.sample(t - h), r.sample(t + h), r.sample(t));
            assert!(((b.position - a.position) / (2.0 * h) - m.velocity).abs() < 1e-6);
            assert!(((b.velocity - a.velocity) / (2.0 * h) - m.acceleration).abs() < 1e-4);
            assert!(((b.acceleration - a.acceleration) / (2.0 * h) - m.jerk).abs() < 1e-2);
        }
        // Peak velocity 15/8 (x_1 - x_0) / T_r at mid rise; at rest outside.
        assert!((r.sample(0.7).velocity - 1.875 * 0.2 / 0.4).abs() < 1e-12);
        for t in [0.0, 0.5, 0.9, 2.0] {
            let s = r.sample(t);
            assert_eq!((s.velocity, s.acceleration, s.jerk), (0.0, 0.0, 0.0), "t = {t}");
        }
        assert_eq!(r.sample(0.2).position, 0.1);
        assert!((r.sample(1.0).position - 0.3).abs() < 1e-15);
        assert_eq!(r.range(), (0.1, 0.3));
    }

    #[test]
    fn sweep_keeps_five_percent_clear() {
        let r = Signal::sweep(0.25, 3.0);
        let (lo, hi) = r.range();
        assert!((lo - 0.0125).abs() < 1e-15 && (hi - 0.2375).abs() < 1e-15);
        assert!((r.sample(0.0).position - lo).abs() < 1e-15);
        assert!((r.sample(1.5).position - hi).abs() < 1e-15);
    }

    #[test]
    fn table_interpolates_and_holds() {
        let s = Signal::Table { t: vec![0.0, 1.0, 2.0], u: vec![0.0, 0.5, -0.5] };
        assert_eq!(s.value(-1.0), 0.0);
        assert_eq!(s.value(0.5), 0.25);
        assert_eq!(s.value(1.0), 0.5);
        assert_eq!(s.value(1.5), 0.0);
        assert_eq!(s.value(5.0), -0.5);
        // Unequal intervals: the weight is the fraction of each.
        let s = Signal::Table { t: vec![0.0, 0.5, 2.0], u: vec![0.0, 1.0, -2.0] };
        assert_eq!(s.value(0.25), 0.5);
        assert_eq!(s.value(1.25), -0.5);
    }

    #[test]
    fn chirp_frequency_sweeps() {
        // f(t) = 1 + t Hz over 10 s: the phase advances by 2 pi (f0 T + (f1 - f0) T / 2)
        // = 2 pi * 60, so sin crosses zero 120 times; within [4.9, 5.1] s the phase
        // / pi = 2 t + t^2 goes from 33.81 to 36.21 (3 crossings); after the sweep
        // 2 f1 = 22 times per second.
        let s = Signal::Chirp { amplitude: 2.0, f0: 1.0, f1: 11.0, duration: 10.0, offset: 0.5 };
        let crossings = |from: f64, to: f64| {
            let dt = 1e-5;
            let n = ((to - from) / dt).round() as usize;
            (0..n)
                .filter(|&k| {
                    let (a, b) = (s.value(from + k as f64 * dt) - 0.5, s.value(from + (k + 1) as f64 * dt) - 0.5);
                    a * b < 0.0
                })
                .count()
        };
        // Starts at the offset (phase 0) and rises at 2 pi f0 A.
        assert_eq!(s.value(0.0), 0.5);
        assert!(((s.value(1e-6) - 0.5) / 1e-6 - TAU * 2.0).abs() < 1e-3);
        // The k-th crossing where t + t^2 / 2 = k / 2: k = 1 at t = sqrt(2) - 1,
        // k = 120 at t = 10; the next at 10 + 1 / 22 s.
        assert_eq!(crossings(1e-3, 10.02), 120);
        assert_eq!(crossings(0.001, 0.4142), 0);
        assert_eq!(crossings(0.001, 0.4143), 1);
        assert_eq!(crossings(4.9, 5.1), 3);
        assert_eq!(crossings(10.0 + 1e-3, 11.0 + 1e-3), 22);
        assert!((s.value(10.0 - 1e-9) - s.value(10.0 + 1e-9)).abs() < 1e-6);
    }

    /// `offset + amplitude sin(2 pi f t + phase)`: at t = 0.125 s, 1 Hz and a
    /// phase of pi / 4 the argument is pi / 2.
    #[test]
    fn a_sine_with_phase_and_offset() {
        let s = Signal::Sine { amplitude: 0.2, frequency: 1.0, phase: std::f64::consts::FRAC_PI_4, offset: 0.1 };
        assert!((s.value(0.125) - 0.3).abs() < 1e-15);
        assert!((s.value(0.0) - (0.1 + 0.2 * std::f64::consts::FRAC_1_SQRT_2)).abs() < 1e-15);
    }

    #[test]
    fn sine_and_step() {
        let s = Signal::Sine { amplitude: 0.2, frequency: 0.5, phase: 0.0, offset: 0.0 };
        assert!((s.value(0.5) - 0.2).abs() < 1e-15);
        let st = Signal::Step { time: 1.0, initial: 0.0, final_value: 0.3 };
        assert_eq!((st.value(0.999), st.value(1.0)), (0.0, 0.3));
    }

    /// Each derivative is the rate of the one before, by central
    /// differences, for every signal with derivatives.
    #[test]
    fn sine_chirp_and_table_derivatives_match_finite_differences() {
        let signals = [
            Signal::Sine { amplitude: 0.2, frequency: 1.5, phase: 0.3, offset: 0.1 },
            Signal::Chirp { amplitude: 0.3, f0: 0.5, f1: 4.0, duration: 2.0, offset: -0.1 },
            Signal::Table { t: vec![0.0, 1.0, 2.5], u: vec![0.0, 0.4, -0.2] },
        ];
        let h = 1e-6;
        for s in &signals {
            for &t in &[0.13, 0.9, 1.7, 2.4, 3.1] {
                let (a, b, m) = (s.sample(t - h), s.sample(t + h), s.sample(t));
                assert_eq!(m.position, s.value(t), "{s:?} at {t}");
                let tol = |x: f64| 1e-5 * x.abs().max(1.0);
                assert!(((b.position - a.position) / (2.0 * h) - m.velocity).abs() < tol(m.velocity), "{s:?} v at {t}");
                assert!(
                    ((b.velocity - a.velocity) / (2.0 * h) - m.acceleration).abs() < tol(m.acceleration),
                    "{s:?} a at {t}"
                );
                assert!(
                    ((b.acceleration - a.acceleration) / (2.0 * h) - m.jerk).abs() < 10.0 * tol(m.jerk),
                    "{s:?} j at {t}"
                );
            }
        }
    }

    /// What a caller builds is checked, with the field named; an empty
    /// table is refused instead of panicking, and reads 0 if used anyway.
    #[test]
    fn invalid_signals_are_refused_with_the_field() {
        let e = |s: Signal| s.validate().unwrap_err().to_string();
        assert!(e(Signal::Table { t: vec![], u: vec![] }).starts_with("t = []: must be at least one sample"));
        assert!(e(Signal::Table { t: vec![0.0, 1.0], u: vec![0.0] }).starts_with("u = 1 values"));
        assert!(e(Signal::Table { t: vec![0.0, 0.0], u: vec![0.0, 1.0] }).contains("t[1] = 0: must be > t[0]"));
        assert!(e(Signal::Cosine { centre: 0.1, amplitude: 0.05, period: 0.0 }).starts_with("period = 0"));
        assert!(
            e(Signal::SmoothStep { time: 0.0, initial: 0.0, final_value: f64::NAN, rise_time: 1.0 })
                .starts_with("final_value = NaN")
        );
        assert!(Signal::sweep(0.25, 3.0).validate().is_ok());
        assert_eq!(Signal::Table { t: vec![], u: vec![] }.value(1.0), 0.0);
    }
}
