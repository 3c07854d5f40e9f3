//! Piston friction and end stops (paper Eq. 1 plus the contact at the ends).
//!
//! ```text
//! F_p = A_p p_L - B_t x_p' - F_c0 tanh(x_p' / v_s) + F_stop(x_p, x_p')
//! ```
//!
//! The Coulomb term is smoothed with `tanh` over the velocity scale `v_s`, so
//! that the right-hand side stays Lipschitz. It is evaluated at every stage
//! of every step, so this module computes it from `exp` (see its `tanh`).
//! The end stops at `x_p = 0` and `x_p = S` are Kelvin-Voigt contacts: over
//! a penetration `d > 0` they push back with `max(0, k d + c d')`, and never
//! pull.

use crate::error::{SimError, require_non_negative, require_positive};

/// Viscous and Coulomb friction of one piston.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrictionParams {
    /// Viscous friction coefficient B_t \[N s/m\].
    pub viscous: f64,
    /// Coulomb friction level F_c0 \[N\]. Zero in "simulation" scenarios.
    pub coulomb: f64,
    /// Velocity scale v_s of the tanh smoothing \[m/s\]. Default 1 mm/s.
    pub coulomb_velocity: f64,
}

impl FrictionParams {
    /// Checks the parameters: viscous and Coulomb levels >= 0, `v_s > 0`.
    pub fn validate(&self) -> Result<(), SimError> {
        require_non_negative("viscous", self.viscous, "N s/m")?;
        require_non_negative("coulomb", self.coulomb, "N")?;
        require_positive("coulomb_velocity", self.coulomb_velocity, "m/s")?;
        Ok(())
    }
}

/// Spring-damper contact at both ends of the stroke.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EndStopParams {
    /// Contact stiffness k \[N/m\]. Default 1e8 N/m (1 mm of penetration
    /// carries 100 kN, far above any force the reference robot's cylinders
    /// can produce).
    pub stiffness: f64,
    /// Contact damping c \[N s/m\]. Default 2e5 N s/m: damping ratio about 0.4
    /// on the reference robot's equivalent masses.
    pub damping: f64,
}

impl EndStopParams {
    /// Checks the parameters: stiffness > 0, damping >= 0.
    pub fn validate(&self) -> Result<(), SimError> {
        require_positive("stiffness", self.stiffness, "N/m")?;
        require_non_negative("damping", self.damping, "N s/m")?;
        Ok(())
    }
}

impl FrictionParams {
    /// Friction force `B_t v + F_c0 tanh(v / v_s)` \[N\], opposing `v`.
    #[inline]
    pub fn force(&self, v: f64) -> f64 {
        let coulomb = if self.coulomb == 0.0 { 0.0 } else { self.coulomb * tanh(v / self.coulomb_velocity) };
        self.viscous * v + coulomb
    }
}

/// Where `tanh` rounds to ±1: `1 - tanh(x) ≈ 2 e^(-2x)` is below half an
/// ulp of 1 (`2^-54`) from `x = 19.06` on.
const TANH_IS_ONE: f64 = 19.1;

/// `tanh(x)` as `1 - 2 / (e^(2|x|) + 1)` with the sign of `x`, for
/// `1 <= |x| < 19.1`; the library's `tanh` below, exactly ±1 above.
///
/// This is the formula the C library uses there, with `exp` in place of
/// `expm1` (`e^(2|x|) + 1 = expm1(2|x|) + 2`). There is no cancellation: the
/// result is at least 0.76 in size, and it is within one ulp of the
/// library's (a test checks it). It takes half the time: the C library's
/// `tanh` and `expm1` were a tenth of a sweep of the laboratory robot,
/// whose Coulomb scale is 1 mm/s.
///
/// Not inlined: inlined, the compiler computes the `exp` before the tests
/// that make it unneeded (`exp` has no side effects), and a run without
/// Coulomb friction paid for it at every stage (1.45 times the time of a
/// pump-servo run).
#[inline(never)]
fn tanh(x: f64) -> f64 {
    let size = x.abs();
    if size < 1.0 {
        // Here `1 - 2 / (e + 1)` would cancel; the library's `expm1` form does not.
        return x.tanh();
    }
    if size >= TANH_IS_ONE {
        return 1f64.copysign(x);
    }
    (1.0 - 2.0 / ((2.0 * size).exp() + 1.0)).copysign(x)
}

impl EndStopParams {
    /// Contact force \[N\] on the piston at `x_p`, `v` for a stroke `stroke`:
    /// positive (extending) at the retracted end, negative at the extended end.
    #[inline]
    pub fn force(&self, x_p: f64, v: f64, stroke: f64) -> f64 {
        if x_p < 0.0 {
            (self.stiffness * -x_p - self.damping * v).max(0.0)
        } else if x_p > stroke {
            -(self.stiffness * (x_p - stroke) + self.damping * v).max(0.0)
        } else {
            0.0
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Within one ulp of the C library's `tanh` everywhere, and the same
    /// bits below 1 and from 19.1 on (where the library gives exactly ±1).
    #[test]
    fn tanh_is_the_library_tanh_within_one_ulp() {
        let ulps = |a: f64, b: f64| (a.to_bits() as i64 - b.to_bits() as i64).abs();
        let mut differ = 0;
        let n = 2_000_000;
        for i in 0..=n {
            let x = -25.0 + 50.0 * i as f64 / n as f64;
            let (ours, library) = (tanh(x), x.tanh());
            assert!(ulps(ours, library) <= 1, "tanh({x}) = {ours:e}, the library's {library:e}");
            if x.abs() < 1.0 || x.abs() >= TANH_IS_ONE {
                assert_eq!(ours.to_bits(), library.to_bits(), "tanh({x})");
            }
            assert_eq!(tanh(-x), -ours);
            differ += usize::from(ours != library);
        }
        // Most values are the same bits; the rest differ by the last one.
        assert!(differ < n / 100, "{differ} of {n} differ");
        // The library's own tanh reaches 1 just past 19.06, below the threshold.
        assert_eq!(19.05f64.tanh(), 1.0 - f64::EPSILON / 2.0);
        assert_eq!(19.07f64.tanh(), 1.0);
    }

    #[test]
    fn friction_opposes_motion_and_is_odd() {
        let f = FrictionParams { viscous: 2000.0, coulomb: 200.0, coulomb_velocity: 1e-3 };
        for &v in &[1e-5, 1e-3, 0.1, 1.0] {
            assert!(f.force(v) > 0.0);
            assert_eq!(f.force(-v), -f.force(v));
        }
        assert_eq!(f.force(0.0), 0.0);
        // Far above v_s the Coulomb part is its full level.
        assert!((f.force(0.1) - (200.0 + 200.0)).abs() < 1e-9);
    }

    #[test]
    fn end_stops_push_back_and_never_pull() {
        let s = EndStopParams { stiffness: 1e8, damping: 2e5 };
        assert_eq!(s.force(0.1, 0.3, 0.25), 0.0);
        assert!((s.force(-1e-3, 0.0, 0.25) - 1e5).abs() < 1e-6);
        assert!((s.force(0.251, 0.0, 0.25) + 1e5).abs() < 1e-6);
        // Leaving the low stop fast: damping would pull, the clamp stops that.
        assert_eq!(s.force(-1e-6, 10.0, 0.25), 0.0);
        assert_eq!(s.force(0.25 + 1e-6, -10.0, 0.25), 0.0);
    }

    #[test]
    fn contact_needs_a_penetration() {
        // Only a penetration d > 0 makes contact: on the stop faces themselves, even
        // moving into the stop at 0.1 m/s, no force (c d' alone would be 2e4 N).
        let s = EndStopParams { stiffness: 1e8, damping: 2e5 };
        assert_eq!(s.force(0.0, -0.1, 0.25), 0.0);
        assert_eq!(s.force(0.25, 0.1, 0.25), 0.0);
        // 1 um in at 0.1 m/s: k d + c d' = 100 + 2e4 N.
        assert!((s.force(-1e-6, -0.1, 0.25) - 20_100.0).abs() < 1e-6);
        assert!((s.force(0.25 + 1e-6, 0.1, 0.25) + 20_100.0).abs() < 1e-6);
    }
}
