//! Open-loop valve commands: `u(t)` as a function of time only.

use std::f64::consts::TAU;

/// An open-loop command `u(t)`, saturated to [-1, 1] by the caller.
#[derive(Debug, Clone, PartialEq)]
pub enum Signal {
    /// `u = value`.
    Constant {
        /// Command [-].
        value: f64,
    },
    /// `u = initial` before `time`, `final_value` from `time` on.
    Step {
        /// Switching time [s].
        time: f64,
        /// Command before the step [-].
        initial: f64,
        /// Command after the step [-].
        final_value: f64,
    },
    /// `u = offset + amplitude sin(2 pi f t + phase)`.
    Sine {
        /// Amplitude [-].
        amplitude: f64,
        /// Frequency f [Hz].
        frequency: f64,
        /// Phase [rad].
        phase: f64,
        /// Offset [-].
        offset: f64,
    },
    /// Linear chirp from `f0` to `f1` over `duration`:
    /// `u = offset + amplitude sin(2 pi (f0 t + (f1 - f0) t^2 / (2 duration)))`,
    /// holding `f1` after `duration`.
    Chirp {
        /// Amplitude [-].
        amplitude: f64,
        /// Start frequency [Hz].
        f0: f64,
        /// End frequency [Hz].
        f1: f64,
        /// Sweep time [s].
        duration: f64,
        /// Offset [-].
        offset: f64,
    },
    /// Samples `(t, u)`, linearly interpolated, held at the ends. Times
    /// strictly increasing.
    Table {
        /// Times [s].
        t: Vec<f64>,
        /// Commands [-].
        u: Vec<f64>,
    },
}

impl Signal {
    /// The command at time `t`.
    pub fn value(&self, t: f64) -> f64 {
        match self {
            Signal::Constant { value } => *value,
            Signal::Step { time, initial, final_value } => {
                if t >= *time {
                    *final_value
                } else {
                    *initial
                }
            }
            Signal::Sine { amplitude, frequency, phase, offset } => {
                offset + amplitude * (TAU * frequency * t + phase).sin()
            }
            Signal::Chirp { amplitude, f0, f1, duration, offset } => {
                let tc = t.min(*duration);
                let phase = TAU * (f0 * tc + (f1 - f0) * tc * tc / (2.0 * duration)) + TAU * f1 * (t - tc);
                offset + amplitude * phase.sin()
            }
            Signal::Table { t: ts, u } => {
                let i = ts.partition_point(|&ti| ti <= t);
                if i == 0 {
                    u[0]
                } else if i == ts.len() {
                    u[ts.len() - 1]
                } else {
                    let w = (t - ts[i - 1]) / (ts[i] - ts[i - 1]);
                    u[i - 1] + w * (u[i] - u[i - 1])
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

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
}
