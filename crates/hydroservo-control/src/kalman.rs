//! The steady-state Kalman filter of one piston's motion from its position
//! samples (constant-acceleration model), one sample of it. The gain comes
//! from the Riccati recursion, solved once by the simulator
//! (`hydroservo::sensing::kalman`) or offline.
//!
//! ```text
//! s = [x, v, a],   F = [[1, T, T^2/2], [0, 1, T], [0, 0, 1]]
//! s_k = F s_{k-1} + K (z_k - [1 0 0] F s_{k-1})
//! ```

/// The filter of one piston: transition and steady-state gain.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Kalman {
    /// F for the sample period, by rows.
    pub transition: [[f64; 3]; 3],
    /// Steady-state gain K \[-, 1/s, 1/s^2\].
    pub gain: [f64; 3],
}

impl Kalman {
    /// One sample: predict, then correct with position sample `z` \[m\].
    /// The products are summed column by column, `((F_i0 s_0 + F_i1 s_1) + F_i2 s_2)`.
    #[inline]
    pub fn step(&self, state: &mut [f64; 3], z: f64) {
        let f = &self.transition;
        let predicted: [f64; 3] =
            core::array::from_fn(|i| f[i][0] * state[0] + f[i][1] * state[1] + f[i][2] * state[2]);
        let innovation = z - predicted[0];
        *state = core::array::from_fn(|i| predicted[i] + self.gain[i] * innovation);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// With zero gain the filter propagates a constant acceleration
    /// exactly: x = 1/2 a t^2 after t = k T.
    #[test]
    fn with_zero_gain_it_propagates_the_model() {
        let t = 0.5;
        let k = Kalman { transition: [[1.0, t, 0.5 * t * t], [0.0, 1.0, t], [0.0, 0.0, 1.0]], gain: [0.0; 3] };
        let mut s = [0.0, 0.0, 2.0];
        for _ in 0..4 {
            k.step(&mut s, 123.0);
        }
        assert_eq!(s, [4.0, 4.0, 2.0]);
    }

    /// A unit position gain makes the estimate the sample.
    #[test]
    fn a_unit_gain_takes_the_sample() {
        let k = Kalman { transition: [[1.0, 1e-3, 5e-7], [0.0, 1.0, 1e-3], [0.0, 0.0, 1.0]], gain: [1.0, 0.0, 0.0] };
        let mut s = [0.1, 0.2, 0.0];
        k.step(&mut s, 0.25);
        assert_eq!(s[0], 0.25);
    }
}
