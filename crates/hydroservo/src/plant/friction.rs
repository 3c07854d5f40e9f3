//! Piston friction and end stops (paper Eq. 1 plus the contact at the ends).
//!
//! ```text
//! F_p = A_p p_L - B_t x_p' - F_c0 tanh(x_p' / v_s) + F_stop(x_p, x_p')
//! ```
//!
//! The Coulomb term is smoothed with `tanh` over the velocity scale `v_s`, so
//! that the right-hand side stays Lipschitz. The end stops at `x_p = 0` and
//! `x_p = S` are Kelvin-Voigt contacts: over a penetration `d > 0` they push
//! back with `max(0, k d + c d')`, and never pull.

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
        let coulomb = if self.coulomb == 0.0 { 0.0 } else { self.coulomb * (v / self.coulomb_velocity).tanh() };
        self.viscous * v + coulomb
    }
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
