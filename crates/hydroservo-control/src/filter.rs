//! A biquad in transposed direct form II: the estimators' low-pass filters
//! (the second-order Butterworth of the paper's chain; its coefficients are
//! designed by the simulator, `hydroservo::sensing::filter`).
//!
//! ```text
//! H(z) = (b0 + b1 z^-1 + b2 z^-2) / (1 + a1 z^-1 + a2 z^-2)
//! y_k = b0 x_k + z1;  z1 = b1 x_k - a1 y_k + z2;  z2 = b2 x_k - a2 y_k
//! ```

/// Coefficients of a biquad.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Biquad {
    /// Numerator `[b0, b1, b2]`.
    pub b: [f64; 3],
    /// Denominator without the leading 1: `[a1, a2]`.
    pub a: [f64; 2],
}

/// The filter's memory.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct BiquadState {
    /// First delay.
    pub z1: f64,
    /// Second delay.
    pub z2: f64,
}

impl Biquad {
    /// The state in which a constant input `x` gives the output `x` (for a
    /// filter of unit DC gain).
    pub fn settled(&self, x: f64) -> BiquadState {
        BiquadState { z1: x * (1.0 - self.b[0]), z2: x * (self.b[2] - self.a[1]) }
    }

    /// Filters one sample.
    #[inline]
    pub fn step(&self, s: &mut BiquadState, x: f64) -> f64 {
        let y = self.b[0] * x + s.z1;
        s.z1 = self.b[1] * x - self.a[0] * y + s.z2;
        s.z2 = self.b[2] * x - self.a[1] * y;
        y
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The impulse response of b = [1, 2, 1] / 4, a = [0, 0] is 1/4, 1/2, 1/4, 0.
    #[test]
    fn impulse_response_by_hand() {
        let f = Biquad { b: [0.25, 0.5, 0.25], a: [0.0, 0.0] };
        let mut s = BiquadState::default();
        let y: [f64; 4] = core::array::from_fn(|k| f.step(&mut s, if k == 0 { 1.0 } else { 0.0 }));
        assert_eq!(y, [0.25, 0.5, 0.25, 0.0]);
    }

    #[test]
    fn a_settled_filter_holds_a_constant() {
        let f = Biquad { b: [0.2, 0.4, 0.2], a: [-0.5, 0.3] };
        let mut s = f.settled(3.0);
        for _ in 0..5 {
            assert!((f.step(&mut s, 3.0) - 3.0).abs() < 1e-15);
        }
    }
}
