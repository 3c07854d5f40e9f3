//! The controller's model of the cylinder's chambers: what FLPC's Lie
//! derivatives need (the plant's chambers, `hydroservo::plant::cylinder`,
//! use the same volume law).
//!
//! ```text
//! V_A = max(V_0A + A_A x_p, f V_0A),   V_B = max(V_0B + A_B (S - x_p), f V_0B),   f = MIN_VOLUME_FRACTION
//! alpha = A_B / A_A
//! ```
//!
//! The floor is only reached when a position lies far beyond the stroke;
//! it keeps `beta / V` finite.

/// Smallest chamber volume, as a fraction of its dead volume.
pub const MIN_VOLUME_FRACTION: f64 = 0.01;

/// Chamber volumes `(V_A, V_B)` \[m^3\] at piston position `x_p` \[m\] of a
/// cylinder with dead volumes `dead_volume_a`, `dead_volume_b` \[m^3\],
/// areas `area_a`, `area_b` \[m^2\] and stroke `stroke` \[m\].
#[inline]
pub fn chamber_volumes(
    dead_volume_a: f64,
    dead_volume_b: f64,
    area_a: f64,
    area_b: f64,
    stroke: f64,
    x_p: f64,
) -> (f64, f64) {
    let v_a = (dead_volume_a + area_a * x_p).max(MIN_VOLUME_FRACTION * dead_volume_a);
    let v_b = (dead_volume_b + area_b * (stroke - x_p)).max(MIN_VOLUME_FRACTION * dead_volume_b);
    (v_a, v_b)
}

/// The cylinder as a law sees it, SI.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CylinderModel {
    /// Piston area on side A, A_A \[m^2\].
    pub area_a: f64,
    /// Annulus area on side B, A_B \[m^2\].
    pub area_b: f64,
    /// Stroke S \[m\].
    pub stroke: f64,
    /// Dead volume of chamber A at x_p = 0, V_0A \[m^3\].
    pub dead_volume_a: f64,
    /// Dead volume of chamber B at x_p = S, V_0B \[m^3\].
    pub dead_volume_b: f64,
    /// Effective bulk modulus beta \[Pa\].
    pub bulk_modulus: f64,
    /// Internal leakage coefficient C_L \[m^3/(s Pa)\].
    pub leakage: f64,
}

impl CylinderModel {
    /// Chamber volumes `(V_A, V_B)` \[m^3\] at piston position `x_p` \[m\].
    #[inline]
    pub fn volumes(&self, x_p: f64) -> (f64, f64) {
        chamber_volumes(self.dead_volume_a, self.dead_volume_b, self.area_a, self.area_b, self.stroke, x_p)
    }

    /// Area ratio `alpha = A_B / A_A`; 1 for a double-rod cylinder.
    #[inline]
    pub fn area_ratio(&self) -> f64 {
        self.area_b / self.area_a
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A_A = 10 cm^2, A_B = 5 cm^2, S = 0.2 m, V_0 = 0.1 L each: at
    /// x_p = 0.05 m, V_A = 1e-4 + 5e-5 and V_B = 1e-4 + 7.5e-5; far below
    /// the stroke the floor 1e-6 holds.
    #[test]
    fn volumes_by_hand_and_their_floor() {
        let c = CylinderModel {
            area_a: 1e-3,
            area_b: 5e-4,
            stroke: 0.2,
            dead_volume_a: 1e-4,
            dead_volume_b: 1e-4,
            bulk_modulus: 1e9,
            leakage: 0.0,
        };
        let (va, vb) = c.volumes(0.05);
        assert!((va - 1.5e-4).abs() < 1e-18 && (vb - 1.75e-4).abs() < 1e-18);
        assert_eq!(c.volumes(-1.0).0, MIN_VOLUME_FRACTION * 1e-4);
        assert_eq!(c.area_ratio(), 0.5);
    }
}
