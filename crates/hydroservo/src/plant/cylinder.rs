//! Cylinder chambers: the continuity equations (paper Eqs. 3-4).
//!
//! ```text
//! V_A = V_A0 + A_A x_p              V_B = V_B0 + A_B (S - x_p)
//! p_A' = beta_A / V_A (Q_A - A_A x_p' - C_L p_L)
//! p_B' = beta_B / V_B (A_B x_p' - Q_B + C_L p_L)        p_L = p_A - p_B
//! F_h  = A_A p_A - A_B p_B
//! ```
//!
//! Piston area `A_A` on the cap side, `A_B` on the rod side: the paper's
//! double-rod cylinder has `A_A = A_B = A_p` ([`CylinderParams::double_rod`]).
//! `x_p` in [0, S] from the fully retracted end, absolute pressures.
//!
//! **Cavitation.** Real oil does not hold a negative absolute pressure: below
//! a few bar dissolved air comes out and the mixture turns soft. The
//! effective bulk modulus of a chamber whose pressure is *falling* is
//! `beta_A = beta * phi(p_A)`, with `phi` the C1 smoothstep that is 0 at
//! 0 Pa and exactly 1 from [`CAVITATION_PRESSURE`] (10 bar) up:
//! `phi = 3 z^2 - 2 z^3`, `z = p / p_cav`. A rising pressure always sees the
//! full `beta` (released gas is re-compressed at once), so a chamber at 0 Pa
//! refills instead of sticking. Near 0 Pa a falling pressure obeys
//! `p' ~ -c p^2`, which approaches zero without crossing it; above 10 bar the
//! model is the paper's, unchanged.

/// Pressure from which the effective bulk modulus equals `beta` exactly [Pa]
/// (10 bar). Below it, a falling pressure sees the cavitation softening.
pub const CAVITATION_PRESSURE: f64 = 10.0e5;

/// Smallest chamber volume the model uses, as a fraction of the dead volume.
/// Only reached when an end stop is penetrated far beyond any physical
/// contact; it keeps `beta / V` finite.
pub const MIN_VOLUME_FRACTION: f64 = 0.01;

/// Geometry and fluid of one cylinder.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CylinderParams {
    /// Piston area of chamber A (cap side) A_A [m^2].
    pub area_a: f64,
    /// Piston area of chamber B (rod side) A_B [m^2]; `A_A` for a double-rod cylinder.
    pub area_b: f64,
    /// Stroke S [m].
    pub stroke: f64,
    /// Dead volume of chamber A at x_p = 0, V_A0 [m^3] (hoses included).
    pub dead_volume_a: f64,
    /// Dead volume of chamber B at x_p = S, V_B0 [m^3].
    pub dead_volume_b: f64,
    /// Effective bulk modulus of the oil beta [Pa]. Reference robot: 1.0e9.
    pub bulk_modulus: f64,
    /// Internal leakage coefficient C_L [m^3/(s Pa)], flow A -> B per p_L.
    pub leakage: f64,
}

/// Effective-bulk-modulus factor `phi(p)` in [0, 1] for a falling pressure.
#[inline]
pub fn cavitation_factor(p: f64) -> f64 {
    if p >= CAVITATION_PRESSURE {
        1.0
    } else if p <= 0.0 {
        0.0
    } else {
        let z = p / CAVITATION_PRESSURE;
        z * z * (3.0 - 2.0 * z)
    }
}

/// Pressure rate `beta_eff / V * q_net` of one chamber, with the cavitation
/// softening applied only while the pressure falls.
#[inline]
fn chamber_rate(beta_over_volume: f64, p: f64, q_net: f64) -> f64 {
    let softening = if q_net < 0.0 { cavitation_factor(p) } else { 1.0 };
    softening * beta_over_volume * q_net
}

impl CylinderParams {
    /// A double-rod cylinder: piston area `piston_area` [m^2] on both sides.
    pub fn double_rod(
        piston_area: f64,
        stroke: f64,
        dead_volume_a: f64,
        dead_volume_b: f64,
        bulk_modulus: f64,
        leakage: f64,
    ) -> Self {
        CylinderParams {
            area_a: piston_area,
            area_b: piston_area,
            stroke,
            dead_volume_a,
            dead_volume_b,
            bulk_modulus,
            leakage,
        }
    }

    /// Hydraulic force on the piston `A_A p_A - A_B p_B` [N], written as
    /// `A_A p_L + (A_A - A_B) p_B` so that equal areas give `A_p p_L` exactly.
    #[inline]
    pub fn hydraulic_force(&self, p_a: f64, p_b: f64) -> f64 {
        self.area_a * (p_a - p_b) + (self.area_a - self.area_b) * p_b
    }

    /// Chamber volumes `(V_A, V_B)` [m^3] at piston position `x_p`, never
    /// below [`MIN_VOLUME_FRACTION`] of the dead volumes.
    #[inline]
    pub fn volumes(&self, x_p: f64) -> (f64, f64) {
        let v_a = (self.dead_volume_a + self.area_a * x_p).max(MIN_VOLUME_FRACTION * self.dead_volume_a);
        let v_b =
            (self.dead_volume_b + self.area_b * (self.stroke - x_p)).max(MIN_VOLUME_FRACTION * self.dead_volume_b);
        (v_a, v_b)
    }

    /// Pressure rates `(p_A', p_B')` [Pa/s] (Eqs. 3-4) for valve flows
    /// `q_a` (into A) and `q_b` (out of B) at piston position `x_p` and
    /// velocity `v`.
    #[inline]
    pub fn pressure_rates(&self, x_p: f64, v: f64, p_a: f64, p_b: f64, q_a: f64, q_b: f64) -> (f64, f64) {
        let (v_a, v_b) = self.volumes(x_p);
        // One division for both chambers: 1/V_A = V_B / (V_A V_B).
        let beta_over = self.bulk_modulus / (v_a * v_b);
        let leak = self.leakage * (p_a - p_b);
        (
            chamber_rate(beta_over * v_b, p_a, q_a - self.area_a * v - leak),
            chamber_rate(beta_over * v_a, p_b, self.area_b * v - q_b + leak),
        )
    }

    /// Hydraulic stiffness `beta (A_A^2 / V_A + A_B^2 / V_B)` [N/m] at `x_p`.
    pub fn hydraulic_stiffness(&self, x_p: f64) -> f64 {
        let (v_a, v_b) = self.volumes(x_p);
        self.bulk_modulus * (self.area_a.powi(2) / v_a + self.area_b.powi(2) / v_b)
    }

    /// Chamber pressures `(p_A, p_B)` that carry the piston force `force`
    /// [N] with `p_A + p_B = p_sum` (static balance of a double-rod
    /// cylinder: `A_A p_L = force`).
    pub fn balanced_pressures(&self, force: f64, p_sum: f64) -> (f64, f64) {
        let p_l = force / self.area_a;
        (0.5 * (p_sum + p_l), 0.5 * (p_sum - p_l))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cylinder() -> CylinderParams {
        CylinderParams::double_rod(2.0e-3, 0.25, 5.0e-5, 5.0e-5, 1.0e9, 0.0)
    }

    #[test]
    fn blocked_piston_under_constant_flow() {
        // v = 0, no leakage: p' = beta Q / V in each chamber.
        let c = cylinder();
        let x = 0.1;
        let (v_a, v_b) = c.volumes(x);
        let q = 1.0e-4;
        let (dpa, dpb) = c.pressure_rates(x, 0.0, 50e5, 50e5, q, q);
        assert!((dpa - c.bulk_modulus * q / v_a).abs() < 1e-9 * dpa.abs());
        assert!((dpb + c.bulk_modulus * q / v_b).abs() < 1e-9 * dpb.abs());
    }

    #[test]
    fn static_balance_gives_zero_rates() {
        let mut c = cylinder();
        c.leakage = 1e-13;
        let (pa, pb) = c.balanced_pressures(1500.0, 121e5);
        assert!((c.hydraulic_force(pa, pb) - 1500.0).abs() < 1e-9);
        // With the leakage flow supplied by the valve the rates vanish too.
        let leak = c.leakage * (pa - pb);
        assert_eq!(c.pressure_rates(0.12, 0.0, pa, pb, leak, leak), (0.0, 0.0));
        c.leakage = 0.0;
        assert_eq!(c.pressure_rates(0.12, 0.0, pa, pb, 0.0, 0.0), (0.0, 0.0));
    }

    #[test]
    fn bulk_modulus_is_exact_above_ten_bar() {
        assert_eq!(cavitation_factor(10.0e5), 1.0);
        assert_eq!(cavitation_factor(150e5), 1.0);
        assert!(cavitation_factor(9.99e5) > 0.999);
        assert_eq!(cavitation_factor(0.0), 0.0);
        assert_eq!(cavitation_factor(-1.0), 0.0);
        // Monotone in between.
        let mut last = 0.0;
        for i in 1..=100 {
            let f = cavitation_factor(i as f64 * 1e4);
            assert!(f >= last);
            last = f;
        }
    }

    #[test]
    fn an_empty_chamber_refills() {
        let c = cylinder();
        let (dpa, _) = c.pressure_rates(0.1, 0.0, 0.0, 50e5, 1e-5, 0.0);
        assert!(dpa > 0.0);
        let (dpa, _) = c.pressure_rates(0.1, 0.0, 0.0, 50e5, -1e-5, 0.0);
        assert_eq!(dpa, 0.0);
    }
}
