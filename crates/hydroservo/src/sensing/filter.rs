//! Second-order Butterworth low-pass filter, discretised by the bilinear
//! transform with frequency pre-warping, run as a biquad in transposed
//! direct form II.
//!
//! ```text
//! K = tan(pi f_c / f_s),   n = 1 / (1 + sqrt(2) K + K^2)
//! b0 = b2 = K^2 n,  b1 = 2 b0,  a1 = 2 (K^2 - 1) n,  a2 = (1 - sqrt(2) K + K^2) n
//! y_k = b0 x_k + z1;  z1 = b1 x_k - a1 y_k + z2;  z2 = b2 x_k - a2 y_k
//! ```
//!
//! The same coefficients as `scipy.signal.butter(2, 2 f_c / f_s)`. The
//! design (with `tan`) is done here, once; the step runs as the target's.

use std::f64::consts::{PI, SQRT_2};

use crate::error::SimError;

/// Coefficients of a biquad `(b0 + b1 z^-1 + b2 z^-2) / (1 + a1 z^-1 + a2 z^-2)`
/// and its memory; the filter's step is the one a rig runs
/// (`hydroservo_control::filter`).
pub use hydroservo_control::filter::{Biquad, BiquadState};

/// Second-order Butterworth low-pass at `cutoff` \[Hz\] for sample rate
/// `sample_rate` \[Hz\]; the cutoff must lie below the Nyquist frequency.
pub fn butterworth_lowpass(cutoff: f64, sample_rate: f64) -> Result<Biquad, SimError> {
    if !(cutoff > 0.0 && cutoff < 0.5 * sample_rate) {
        return Err(SimError::invalid(
            "filter cutoff",
            format!("{cutoff} Hz"),
            format!(
                "in (0, {}) Hz, below the Nyquist frequency of the {sample_rate} Hz sample rate",
                0.5 * sample_rate
            ),
        ));
    }
    let k = (PI * cutoff / sample_rate).tan();
    let n = 1.0 / (1.0 + SQRT_2 * k + k * k);
    let b0 = k * k * n;
    Ok(Biquad { b: [b0, 2.0 * b0, b0], a: [2.0 * (k * k - 1.0) * n, (1.0 - SQRT_2 * k + k * k) * n] })
}

/// Gain |H(e^{jw})| of `filter` at frequency `f` \[Hz\].
pub fn gain(filter: &Biquad, f: f64, sample_rate: f64) -> f64 {
    let w = 2.0 * PI * f / sample_rate;
    let z = |c: [f64; 3]| {
        let re = c[0] + c[1] * w.cos() + c[2] * (2.0 * w).cos();
        let im = -c[1] * w.sin() - c[2] * (2.0 * w).sin();
        (re * re + im * im).sqrt()
    };
    z(filter.b) / z([1.0, filter.a[0], filter.a[1]])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn coefficients_match_scipy_butter() {
        // scipy.signal.butter(2, 0.2): 100 Hz at 1 kHz.
        let f = butterworth_lowpass(100.0, 1000.0).unwrap();
        let b = [0.0674552738890719, 0.1349105477781438, 0.0674552738890719];
        let a = [-1.1429805025399011, 0.41280159809618877];
        for i in 0..3 {
            assert!((f.b[i] - b[i]).abs() < 1e-12, "b{i} {}", f.b[i]);
        }
        for i in 0..2 {
            assert!((f.a[i] - a[i]).abs() < 1e-12, "a{} {}", i + 1, f.a[i]);
        }
    }

    #[test]
    fn gain_is_minus_three_db_at_cutoff_and_one_at_dc() {
        for (fc, fs) in [(100.0, 1000.0), (100.0, 5000.0), (30.0, 2000.0)] {
            let f = butterworth_lowpass(fc, fs).unwrap();
            assert!((gain(&f, 0.0, fs) - 1.0).abs() < 1e-12);
            assert!((gain(&f, fc, fs) - std::f64::consts::FRAC_1_SQRT_2).abs() < 1e-9);
            assert!(gain(&f, 0.45 * fs, fs) < 0.05);
        }
    }

    #[test]
    fn settled_state_holds_a_constant_and_a_step_settles() {
        let f = butterworth_lowpass(100.0, 1000.0).unwrap();
        let mut s = f.settled(3.5);
        for _ in 0..10 {
            assert!((f.step(&mut s, 3.5) - 3.5).abs() < 1e-12);
        }
        let mut s = BiquadState::default();
        let mut y = 0.0;
        for _ in 0..200 {
            y = f.step(&mut s, 1.0);
        }
        assert!((y - 1.0).abs() < 1e-9);
    }

    #[test]
    fn a_cutoff_above_nyquist_is_rejected() {
        assert!(butterworth_lowpass(600.0, 1000.0).is_err());
        assert!(butterworth_lowpass(0.0, 1000.0).is_err());
    }
}
