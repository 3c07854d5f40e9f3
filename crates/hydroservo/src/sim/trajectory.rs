//! Reference trajectories `x_d(t)` with their analytic derivatives
//! (model.md section 3).
//!
//! ```text
//! x_d(t) = x_mid - x_amp cos(2 pi t / T)
//! ```
//!
//! With `x_mid = S/2`, `x_amp = 0.45 S` each cylinder goes from one end to the
//! other and back in `T`, keeping 5 % of the stroke clear of each end stop.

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
        }
    }

    /// Lowest and highest position the reference reaches [m].
    pub fn range(&self) -> Option<(f64, f64)> {
        match *self {
            Reference::None => None,
            Reference::Cosine { centre, amplitude, .. } => Some((centre - amplitude.abs(), centre + amplitude.abs())),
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
    fn sweep_keeps_five_percent_clear() {
        let r = Reference::sweep(0.25, 3.0);
        let (lo, hi) = r.range().unwrap();
        assert!((lo - 0.0125).abs() < 1e-15 && (hi - 0.2375).abs() < 1e-15);
        assert!((r.sample(0.0).unwrap().position - lo).abs() < 1e-15);
        assert!((r.sample(1.5).unwrap().position - hi).abs() < 1e-15);
    }
}
