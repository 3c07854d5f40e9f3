//! Steady-state Kalman filter of one piston's motion from its position
//! samples: a constant-acceleration (white-jerk) model.
//!
//! ```text
//! s_k = [x, v, a]_k,   s_k = F s_{k-1} + w_k,   z_k = x_k + n_k
//! F = [[1, T, T^2/2], [0, 1, T], [0, 0, 1]]
//! Q = q [[T^5/20, T^4/8, T^3/6], [T^4/8, T^3/3, T^2/2], [T^3/6, T^2/2, T]]
//! R = sigma^2 + Delta^2 / 12            (noise sigma, quantisation step Delta)
//! s_k = F s_{k-1} + K (z_k - [1 0 0] F s_{k-1})
//! ```
//!
//! `q` \[m^2/s^5\] is the spectral density of the jerk. The gain `K` is the
//! steady state of the Riccati recursion `P- = F P F' + Q`,
//! `K = P- H' / (H P- H' + R)`, `P = (I - K H) P-`, iterated to convergence
//! once, when the sensors are set up: the filter then costs one 3x3
//! multiply per sample. Unlike the Butterworth chain it has no lag on a
//! trajectory of degree 2 (the model propagates it exactly), and it
//! estimates the acceleration that FLPC needs.

use nalgebra::{Matrix3, Vector3};

use crate::error::SimError;

/// The filter of one piston: transition, gain and the sample period.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KinematicKalman {
    /// F for the sample period.
    pub transition: Matrix3<f64>,
    /// Steady-state gain K \[-, 1/s, 1/s^2\].
    pub gain: Vector3<f64>,
}

/// Iterations of the Riccati recursion before giving up.
const MAX_RICCATI_ITERATIONS: usize = 1_000_000;

impl KinematicKalman {
    /// The steady-state filter for jerk density `process_noise` \[m^2/s^5\],
    /// measurement variance `measurement_variance` \[m^2\] and sample period
    /// `period` \[s\].
    pub fn steady_state(process_noise: f64, measurement_variance: f64, period: f64) -> Result<Self, SimError> {
        let t = period;
        let transition = Matrix3::new(1.0, t, 0.5 * t * t, 0.0, 1.0, t, 0.0, 0.0, 1.0);
        let (t2, t3, t4, t5) = (t * t, t.powi(3), t.powi(4), t.powi(5));
        let q = process_noise
            * Matrix3::new(t5 / 20.0, t4 / 8.0, t3 / 6.0, t4 / 8.0, t3 / 3.0, t2 / 2.0, t3 / 6.0, t2 / 2.0, t);
        let r = measurement_variance;
        let mut p = Matrix3::from_diagonal_element(r);
        let mut gain = Vector3::zeros();
        for _ in 0..MAX_RICCATI_ITERATIONS {
            let prior = transition * p * transition.transpose() + q;
            let next = prior.column(0) / (prior[(0, 0)] + r);
            p = prior - next * prior.row(0);
            let converged = (next - gain).iter().zip(next.iter()).all(|(d, k)| d.abs() <= 1e-14 * k.abs());
            gain = next;
            if converged {
                return Ok(KinematicKalman { transition, gain });
            }
        }
        Err(SimError::invalid(
            "measurement.process_noise",
            process_noise,
            "a value for which the Kalman gain converges (the Riccati recursion did not settle)",
        ))
    }

    /// The state at rest at position `x` \[m\] moving at `v` \[m/s\].
    pub fn settled(x: f64, v: f64) -> [f64; 3] {
        [x, v, 0.0]
    }

    /// The filter as it runs (`hydroservo_control::kalman`): F by rows and K.
    #[inline]
    pub fn target_form(&self) -> hydroservo_control::kalman::Kalman {
        let f = &self.transition;
        hydroservo_control::kalman::Kalman {
            transition: std::array::from_fn(|i| std::array::from_fn(|j| f[(i, j)])),
            gain: [self.gain[0], self.gain[1], self.gain[2]],
        }
    }

    /// One sample: predict, then correct with position sample `z` \[m\].
    #[inline]
    pub fn step(&self, state: &mut [f64; 3], z: f64) {
        self.target_form().step(state, z);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gain_of_the_laboratory_filter() {
        // q = 300 m^2/s^5, sigma = 5 um, Delta = 1 um, T = 1 ms; the numbers
        // of an independent Riccati iteration, which agrees to 2e-14. Checked to
        // 1e-12: the gain hardly depends on Q's velocity-acceleration entry
        // q T^2 / 2 (making it q / 2 moves K by 4e-12 to 1.4e-11 only).
        let k = KinematicKalman::steady_state(300.0, 25e-12 + 1e-12 / 12.0, 1e-3).unwrap();
        for (got, want) in k.gain.iter().zip([0.615_737_271_947_283_8, 288.937_417_078_276_4, 67_792.575_495_586_88]) {
            assert!((got - want).abs() < 1e-12 * want, "{got} vs {want}");
        }
        // And the study's rounded values.
        assert!(
            (k.gain[0] - 0.6157).abs() < 1e-4 && (k.gain[1] - 288.9).abs() < 0.1 && (k.gain[2] - 6.779e4).abs() < 10.0
        );
    }

    #[test]
    fn the_settled_state_starts_a_ramp_without_a_transient() {
        // At rest on x = 0.1 m + 0.2 m/s t the prediction F s is the next sample exactly,
        // the innovation is zero, and every estimate is the ramp from the first sample on.
        let k = KinematicKalman::steady_state(300.0, 25e-12, 1e-3).unwrap();
        let mut s = KinematicKalman::settled(0.1, 0.2);
        for i in 1..=5 {
            k.step(&mut s, 0.1 + 0.2 * i as f64 * 1e-3);
            assert!((s[0] - (0.1 + 0.2 * i as f64 * 1e-3)).abs() < 1e-15, "x at sample {i}: {}", s[0]);
            assert!((s[1] - 0.2).abs() < 1e-12 && s[2].abs() < 1e-9, "v, a at sample {i}: {} {}", s[1], s[2]);
        }
    }

    #[test]
    fn without_process_noise_the_gain_never_settles() {
        // q = 0 trusts the model for ever: the filter is a growing least-squares fit of a
        // parabola, its position gain about 3 / k after k samples. The relative step 1 / k
        // is still 1e-6 after the recursion's 1e6 iterations, far from settling: refused.
        let e = KinematicKalman::steady_state(0.0, 25e-12, 1e-3).unwrap_err().to_string();
        assert!(e.contains("measurement.process_noise"), "{e}");
    }

    #[test]
    fn no_lag_on_a_quadratic_trajectory() {
        let k = KinematicKalman::steady_state(300.0, 25e-12, 1e-3).unwrap();
        let (c0, c1, c2) = (0.1, 0.2, -0.7);
        let x = |t: f64| c0 + c1 * t + c2 * t * t;
        let mut s = KinematicKalman::settled(x(0.0), c1);
        for i in 1..=3000 {
            k.step(&mut s, x(i as f64 * 1e-3));
        }
        let t = 3.0;
        assert!((s[0] - x(t)).abs() < 1e-12, "position lag {:e} m", s[0] - x(t));
        assert!((s[1] - (c1 + 2.0 * c2 * t)).abs() < 1e-9, "velocity {:e}", s[1] - (c1 + 2.0 * c2 * t));
        assert!((s[2] - 2.0 * c2).abs() < 1e-6, "acceleration {}", s[2]);
    }
}
