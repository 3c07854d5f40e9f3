//! Cylinder mounting geometry: how a joint angle maps to a piston position.
//!
//! ```text
//! psi = q + phi
//! L   = sqrt(a^2 + b^2 - 2 a b cos psi)      x_p  = L - L_min
//! r   = dL/dq = a b sin psi / L              x_p' = r q'
//! r'  = dr/dq = (a b cos psi - r^2) / L      x_p'' = r q'' + r' q'^2
//! ```
//!
//! The cylinder is pinned at distance `a` from the joint on the inner body
//! and at `b` on the outer link; `psi` is the angle between the two mounting
//! rays. The map is inverted without trigonometry, `cos psi = (a^2 + b^2 -
//! L^2) / (2 a b)` and `sin psi = sqrt(1 - cos^2 psi)` (`psi` in (0, pi)),
//! which is why the plant integrates in piston coordinates.

use crate::error::SimError;

/// Mounting of one cylinder across its joint.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MountParams {
    /// Distance a from the joint to the cylinder's pin on the inner body \[m\].
    pub a: f64,
    /// Distance b from the joint to the rod's pin on the outer link \[m\].
    pub b: f64,
    /// Offset phi between the joint angle and the mounting angle psi \[rad\].
    pub phi: f64,
    /// Pin-to-pin length at x_p = 0, L_min \[m\].
    pub l_min: f64,
}

/// Geometry of a mount at one pose: everything the dynamics need.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MountPose {
    /// Pin-to-pin length L \[m\].
    pub length: f64,
    /// Moment arm r = dL/dq \[m\].
    pub moment_arm: f64,
    /// dr/dq \[m/rad\].
    pub moment_arm_rate: f64,
    /// cos q of the joint angle.
    pub cos_q: f64,
    /// sin q of the joint angle.
    pub sin_q: f64,
}

/// A mount with the constants of its geometry computed once, for the
/// right-hand side (no trigonometry per evaluation).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mount {
    /// The mounting parameters.
    pub params: MountParams,
    ab: f64,
    inv_2ab: f64,
    a2_b2: f64,
    cos_phi: f64,
    sin_phi: f64,
}

impl Mount {
    /// Precomputes the constants of `params`.
    pub fn new(params: MountParams) -> Self {
        let (sin_phi, cos_phi) = params.phi.sin_cos();
        Mount {
            params,
            ab: params.a * params.b,
            inv_2ab: 0.5 / (params.a * params.b),
            a2_b2: params.a * params.a + params.b * params.b,
            cos_phi,
            sin_phi,
        }
    }

    /// Pose at piston position `x_p`, computed with one square root.
    #[inline]
    pub fn pose_from_piston(&self, x_p: f64) -> MountPose {
        let length = self.params.l_min + x_p;
        let cos_psi = ((self.a2_b2 - length * length) * self.inv_2ab).clamp(-1.0, 1.0);
        let sin_psi = (1.0 - cos_psi * cos_psi).sqrt();
        self.pose(length, cos_psi, sin_psi)
    }

    /// Pose at joint angle `q` (uses `sin`/`cos`; for set-up and tests).
    pub fn pose_from_joint(&self, q: f64) -> MountPose {
        let (sin_psi, cos_psi) = (q + self.params.phi).sin_cos();
        let length = (self.a2_b2 - 2.0 * self.ab * cos_psi).sqrt();
        self.pose(length, cos_psi, sin_psi)
    }

    #[inline]
    fn pose(&self, length: f64, cos_psi: f64, sin_psi: f64) -> MountPose {
        let inv_length = 1.0 / length;
        let moment_arm = self.ab * sin_psi * inv_length;
        MountPose {
            length,
            moment_arm,
            moment_arm_rate: (self.ab * cos_psi - moment_arm * moment_arm) * inv_length,
            // q = psi - phi
            cos_q: cos_psi * self.cos_phi + sin_psi * self.sin_phi,
            sin_q: sin_psi * self.cos_phi - cos_psi * self.sin_phi,
        }
    }

    /// Piston position x_p \[m\] at joint angle `q` \[rad\].
    pub fn piston_position(&self, q: f64) -> f64 {
        self.pose_from_joint(q).length - self.params.l_min
    }

    /// Joint angle q \[rad\] at piston position `x_p` \[m\].
    pub fn joint_angle(&self, x_p: f64) -> f64 {
        let p = self.pose_from_piston(x_p);
        p.sin_q.atan2(p.cos_q)
    }
}

impl MountParams {
    /// Checks that every piston position in [0, stroke] has a pose with a
    /// positive moment arm: `|a - b| < L < a + b` over the whole stroke.
    /// `key` prefixes the parameter names in the error.
    pub fn validate(&self, stroke: f64) -> Result<(), SimError> {
        for (name, v) in [("a", self.a), ("b", self.b), ("l_min", self.l_min)] {
            crate::error::require_positive(name, v, "m")?;
        }
        crate::error::require_finite("phi", self.phi, "rad")?;
        let (lo, hi) = ((self.a - self.b).abs(), self.a + self.b);
        let l_max = self.l_min + stroke;
        if self.l_min <= lo || l_max >= hi {
            return Err(SimError::invalid(
                "l_min",
                format!("{} m (pin distance {} m to {} m over the stroke)", self.l_min, self.l_min, l_max),
                format!(
                    "such that the pin distance stays inside ({lo:.4} m, {hi:.4} m), the lengths the mount a = {} m, b = {} m can reach",
                    self.a, self.b
                ),
            ));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn params() -> MountParams {
        MountParams { a: 0.25, b: 0.30, phi: std::f64::consts::FRAC_PI_2, l_min: 0.25 }
    }

    fn mount() -> Mount {
        Mount::new(params())
    }

    #[test]
    fn moment_arm_matches_finite_difference() {
        let m = mount();
        for &q in &[-0.5, -0.1, 0.0, 0.3, 0.6] {
            let h = 1e-6;
            let fd = (m.piston_position(q + h) - m.piston_position(q - h)) / (2.0 * h);
            let p = m.pose_from_joint(q);
            assert!((p.moment_arm - fd).abs() < 1e-8, "q={q}: {} vs {fd}", p.moment_arm);
            let fd2 = (m.pose_from_joint(q + h).moment_arm - m.pose_from_joint(q - h).moment_arm) / (2.0 * h);
            assert!((p.moment_arm_rate - fd2).abs() < 1e-7);
        }
    }

    #[test]
    fn piston_and_joint_maps_are_inverse() {
        let m = mount();
        for i in 0..=10 {
            let x = 0.025 * i as f64;
            let q = m.joint_angle(x);
            assert!((m.piston_position(q) - x).abs() < 1e-12);
            let (a, b) = (m.pose_from_piston(x), m.pose_from_joint(q));
            assert!((a.moment_arm - b.moment_arm).abs() < 1e-12);
            assert!((a.cos_q - q.cos()).abs() < 1e-12 && (a.sin_q - q.sin()).abs() < 1e-12);
        }
    }

    #[test]
    fn a_tilted_mount_recovers_the_joint_angle() {
        // phi = 1 rad instead of pi/2 (sin phi = 1 would hide a factor sin phi):
        // q = psi - phi must come back as cos q, sin q and atan2 of the two.
        let m = Mount::new(MountParams { phi: 1.0, ..params() });
        for q in [0.0, 0.3, 0.6, 1.0] {
            let x = m.piston_position(q);
            let p = m.pose_from_piston(x);
            assert!((p.cos_q - q.cos()).abs() < 1e-12 && (p.sin_q - q.sin()).abs() < 1e-12, "q = {q}");
            assert!((m.joint_angle(x) - q).abs() < 1e-12, "q = {q}: {}", m.joint_angle(x));
        }
    }

    #[test]
    fn unreachable_geometry_is_rejected() {
        let mut m = params();
        assert!(m.validate(0.25).is_ok());
        m.l_min = 0.5; // 0.5 + 0.25 > a + b = 0.55
        let e = m.validate(0.25).unwrap_err().to_string();
        assert!(e.starts_with("l_min = 0.5 m"), "{e}");
    }
}
