//! A biquad in transposed direct form II, the estimators' low-pass filter,
//! and the paper's position chain built of two of them (the coefficients,
//! second-order Butterworth, are designed by the simulator,
//! `hydroservo::sensing::filter`).
//!
//! ```text
//! H(z) = (b0 + b1 z^-1 + b2 z^-2) / (1 + a1 z^-1 + a2 z^-2)
//! y_k = b0 x_k + z1;  z1 = b1 x_k - a1 y_k + z2;  z2 = b2 x_k - a2 y_k
//! chain:  x^_k = H_x(x_k),   v^_k = H_v((x^_k - x^_{k-1}) / T)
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

/// The paper's position estimator: the position low-passed, differentiated
/// by the backward difference and low-passed again; no acceleration.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ButterworthChain {
    /// The position filter.
    pub position: Biquad,
    /// The velocity filter.
    pub velocity: Biquad,
}

/// The memory of a [`ButterworthChain`].
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ChainState {
    /// The position filter's memory.
    pub position: BiquadState,
    /// The velocity filter's memory.
    pub velocity: BiquadState,
    /// The filtered position of the previous sample \[m\].
    pub last_position: f64,
}

impl ButterworthChain {
    /// The state at rest at position `x` \[m\] moving at `v` \[m/s\].
    pub fn settled(&self, x: f64, v: f64) -> ChainState {
        ChainState { position: self.position.settled(x), velocity: self.velocity.settled(v), last_position: x }
    }

    /// One position sample `x` \[m\], `dt` \[s\] after the previous one:
    /// the estimated position and velocity.
    #[inline]
    pub fn step(&self, s: &mut ChainState, x: f64, dt: f64) -> (f64, f64) {
        let xf = self.position.step(&mut s.position, x);
        let v_raw = (xf - s.last_position) / dt;
        s.last_position = xf;
        (xf, self.velocity.step(&mut s.velocity, v_raw))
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

    /// With pass-through filters the chain's velocity is the backward
    /// difference: (0.3 - 0.1) / 0.5 = 0.4.
    #[test]
    fn the_chain_differentiates_its_filtered_position() {
        let through = Biquad { b: [1.0, 0.0, 0.0], a: [0.0, 0.0] };
        let chain = ButterworthChain { position: through, velocity: through };
        let mut s = chain.settled(0.1, 0.0);
        let (x, v) = chain.step(&mut s, 0.3, 0.5);
        assert_eq!(x, 0.3);
        assert!((v - 0.4).abs() < 1e-15);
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
