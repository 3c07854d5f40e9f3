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
//! **Cavitation** (docs/model.md section 11). Oil does not hold a pressure
//! below its cavitation floor `p_f`: there vapour and released air fill
//! what the oil leaves. A chamber's state is an *extended* pressure `p`:
//! above the floor it is the pressure, below it the chamber sits at `p_f`
//! with a deficit volume `D = (p_f - p) V / beta` of gas. The deficit stays
//! until net inflow has refilled it:
//!
//! ```text
//! p >= p_f:  p' = beta / V (Q - V')                      the oil compressed (Eqs. 3-4)
//! p <  p_f:  p' = beta / V (Q - V') - (p - p_f) V' / V   that is, D' = -(Q - V')
//! ```
//!
//! with `Q` the valve's and the leakage's inflow and `V'` the chamber's
//! volume rate. The oil a chamber holds, `M = V exp((p - p_f) / beta)` above
//! the floor and `V - D` below it, changes by exactly `exp((p - p_f) /
//! beta) Q` (oil-mass conservation, `Q` at the chamber's density): the
//! deficit is oil that has yet to come back. The rate is continuous at the
//! floor. Optional entrained air (`air_fraction`, the volume of free air at
//! atmospheric pressure per volume of mixture) softens the oil
//! isothermally above the floor: `beta_e = beta (1 + eps) / (1 + eps beta / p)`,
//! `eps = x_0 / (1 - x_0) p_atm / p`.
//!
//! The earlier model ([`CavitationModel::Soft`]) is kept for comparison: a
//! falling pressure sees `beta phi(p)`, `phi` the C1 smoothstep from 0 at
//! 0 Pa to exactly 1 from [`CAVITATION_PRESSURE`] (10 bar) up; a rising one
//! the full `beta`, so a chamber at 0 Pa refills at once, as if the missing
//! volume had come back.

use crate::error::{SimError, require_non_negative, require_positive};

/// Pressure from which the effective bulk modulus equals `beta` exactly \[Pa\]
/// (10 bar). Below it, a falling pressure sees the cavitation softening.
pub const CAVITATION_PRESSURE: f64 = 10.0e5;

/// Smallest chamber volume the model uses, as a fraction of the dead volume.
/// Only reached when an end stop is penetrated far beyond any physical
/// contact; it keeps `beta / V` finite. The volume law is the one the
/// controllers' model uses ([`chamber_volumes`]).
pub use hydroservo_control::cylinder::{MIN_VOLUME_FRACTION, chamber_volumes};

/// Atmospheric pressure, where an air fraction is measured \[Pa\].
pub const ATMOSPHERIC_PRESSURE: f64 = 1.013e5;

/// How a chamber behaves at low pressure.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum CavitationModel {
    /// The floor holds a deficit volume until the oil has refilled it.
    #[default]
    Deficit,
    /// The earlier model: a softened bulk modulus on falling pressure
    /// below 10 bar, no memory of a deficit.
    Soft,
}

/// A chamber's low-pressure behaviour.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cavitation {
    /// The model.
    pub model: CavitationModel,
    /// Cavitation floor p_f \[Pa, absolute\] (deficit model).
    pub floor: f64,
    /// Free air at atmospheric pressure per volume of mixture, x_0 \[-\] (deficit model).
    pub air_fraction: f64,
}

impl Default for Cavitation {
    fn default() -> Self {
        Cavitation { model: CavitationModel::Deficit, floor: 0.0, air_fraction: 0.0 }
    }
}

/// Geometry and fluid of one cylinder.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CylinderParams {
    /// Piston area of chamber A (cap side) A_A \[m^2\].
    pub area_a: f64,
    /// Piston area of chamber B (rod side) A_B \[m^2\]; `A_A` for a double-rod cylinder.
    pub area_b: f64,
    /// Stroke S \[m\].
    pub stroke: f64,
    /// Dead volume of chamber A at x_p = 0, V_A0 \[m^3\] (hoses included).
    pub dead_volume_a: f64,
    /// Dead volume of chamber B at x_p = S, V_B0 \[m^3\].
    pub dead_volume_b: f64,
    /// Effective bulk modulus of the oil beta \[Pa\]. Reference robot: 1.0e9.
    pub bulk_modulus: f64,
    /// Internal leakage coefficient C_L \[m^3/(s Pa)\], flow A -> B per p_L.
    pub leakage: f64,
    /// What the chambers do at low pressure.
    pub cavitation: Cavitation,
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

/// The entrained air's softening `beta_e / beta = (1 + eps) / (1 + eps beta /
/// p)` at pressure `p`, air fraction `x0` at atmospheric pressure.
#[inline]
pub fn air_softening(p: f64, x0: f64, beta: f64) -> f64 {
    let p = p.max(1.0);
    let eps = x0 / (1.0 - x0) * ATMOSPHERIC_PRESSURE / p;
    (1.0 + eps) / (1.0 + eps * beta / p)
}

impl Cavitation {
    /// The pressure a chamber at state `p` holds: the floor while it has a deficit.
    #[inline]
    pub fn seen(&self, p: f64) -> f64 {
        match self.model {
            CavitationModel::Deficit => p.max(self.floor),
            CavitationModel::Soft => p,
        }
    }

    /// Rate of a chamber's state `p` \[Pa/s\]: `beta_over_volume` is
    /// `beta / V`, `q_net` the net inflow `Q - V'` \[m^3/s\], `volume_rate`
    /// `V' / V` \[1/s\].
    #[inline]
    pub fn rate(&self, beta_over_volume: f64, p: f64, q_net: f64, volume_rate: f64, beta: f64) -> f64 {
        match self.model {
            CavitationModel::Deficit if p < self.floor => beta_over_volume * q_net - (p - self.floor) * volume_rate,
            CavitationModel::Deficit if self.air_fraction > 0.0 => {
                air_softening(p, self.air_fraction, beta) * beta_over_volume * q_net
            }
            CavitationModel::Deficit => beta_over_volume * q_net,
            CavitationModel::Soft => {
                let softening = if q_net < 0.0 { cavitation_factor(p) } else { 1.0 };
                softening * beta_over_volume * q_net
            }
        }
    }

    /// The deficit volume \[m^3\] of a chamber of volume `volume` at state `p`
    /// and bulk modulus `beta`: `(p_f - p) V / beta` below the floor, else 0.
    #[inline]
    pub fn deficit(&self, p: f64, volume: f64, beta: f64) -> f64 {
        match self.model {
            CavitationModel::Deficit if p < self.floor => (self.floor - p) * volume / beta,
            _ => 0.0,
        }
    }

    /// The oil a chamber holds \[m^3 at the floor's density\]: `V exp((p -
    /// p_f) / beta)` above the floor, `V - D` below it (deficit model, no air).
    pub fn oil(&self, p: f64, volume: f64, beta: f64) -> f64 {
        if p >= self.floor {
            volume * ((p - self.floor) / beta).exp()
        } else {
            volume * (1.0 + (p - self.floor) / beta)
        }
    }

    /// The density of the oil at state `p` relative to the floor's,
    /// `exp((p - p_f) / beta)` above it, 1 below.
    pub fn density(&self, p: f64, beta: f64) -> f64 {
        if p >= self.floor { ((p - self.floor) / beta).exp() } else { 1.0 }
    }

    /// Checks the parameters; errors name the field.
    pub fn validate(&self) -> Result<(), SimError> {
        require_non_negative("floor", self.floor, "Pa")?;
        if !(self.air_fraction.is_finite() && (0.0..0.5).contains(&self.air_fraction)) {
            return Err(SimError::invalid("air_fraction", self.air_fraction, "in [0, 0.5)"));
        }
        Ok(())
    }
}

impl CylinderParams {
    /// A double-rod cylinder: piston area `piston_area` \[m^2\] on both sides.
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
            cavitation: Cavitation::default(),
        }
    }

    /// Checks the parameters: areas > 0 with `A_B <= A_A` (B is the rod
    /// side), stroke, dead volumes and bulk modulus > 0, leakage >= 0, the
    /// cavitation floor >= 0.
    pub fn validate(&self) -> Result<(), SimError> {
        self.cavitation.validate().map_err(|e| e.within("cavitation"))?;
        require_positive("area_a", self.area_a, "m^2")?;
        require_positive("area_b", self.area_b, "m^2")?;
        if self.area_b > self.area_a {
            return Err(SimError::invalid(
                "area_b",
                self.area_b,
                format!("<= area_a = {} m^2 (B is the rod side)", self.area_a),
            ));
        }
        require_positive("stroke", self.stroke, "m")?;
        require_positive("dead_volume_a", self.dead_volume_a, "m^3")?;
        require_positive("dead_volume_b", self.dead_volume_b, "m^3")?;
        require_positive("bulk_modulus", self.bulk_modulus, "Pa")?;
        require_non_negative("leakage", self.leakage, "m^3/(s Pa)")?;
        Ok(())
    }

    /// Hydraulic force on the piston `A_A p_A - A_B p_B` \[N\], written as
    /// `A_A p_L + (A_A - A_B) p_B` so that equal areas give `A_p p_L` exactly.
    #[inline]
    pub fn hydraulic_force(&self, p_a: f64, p_b: f64) -> f64 {
        self.area_a * (p_a - p_b) + (self.area_a - self.area_b) * p_b
    }

    /// Chamber volumes `(V_A, V_B)` \[m^3\] at piston position `x_p`, never
    /// below [`MIN_VOLUME_FRACTION`] of the dead volumes.
    #[inline]
    pub fn volumes(&self, x_p: f64) -> (f64, f64) {
        chamber_volumes(self.dead_volume_a, self.dead_volume_b, self.area_a, self.area_b, self.stroke, x_p)
    }

    /// The chambers as a control law sees them.
    #[inline]
    pub fn controller_model(&self) -> hydroservo_control::cylinder::CylinderModel {
        hydroservo_control::cylinder::CylinderModel {
            area_a: self.area_a,
            area_b: self.area_b,
            stroke: self.stroke,
            dead_volume_a: self.dead_volume_a,
            dead_volume_b: self.dead_volume_b,
            bulk_modulus: self.bulk_modulus,
            leakage: self.leakage,
        }
    }

    /// The pressures `(p_A, p_B)` \[Pa\] chamber states `(p_a, p_b)` hold.
    #[inline]
    pub fn seen_pressures(&self, p_a: f64, p_b: f64) -> (f64, f64) {
        (self.cavitation.seen(p_a), self.cavitation.seen(p_b))
    }

    /// Rates `(p_A', p_B')` \[Pa/s\] of the chamber states `p_a`, `p_b`
    /// (Eqs. 3-4 with the cavitation floor) for valve flows `q_a` (into A)
    /// and `q_b` (out of B) at piston position `x_p` and velocity `v`.
    #[inline]
    pub fn pressure_rates(&self, x_p: f64, v: f64, p_a: f64, p_b: f64, q_a: f64, q_b: f64) -> (f64, f64) {
        let (v_a, v_b) = self.volumes(x_p);
        // One division for both chambers: 1/V_A = V_B / (V_A V_B).
        let beta_over = self.bulk_modulus / (v_a * v_b);
        let (seen_a, seen_b) = self.seen_pressures(p_a, p_b);
        let leak = self.leakage * (seen_a - seen_b);
        let (net_a, net_b) = (q_a - self.area_a * v - leak, self.area_b * v - q_b + leak);
        let cav = &self.cavitation;
        // The common case first, in one test: both chambers above the
        // floor, oil without air (Eqs. 3-4 as they stand).
        if p_a >= cav.floor && p_b >= cav.floor && cav.model == CavitationModel::Deficit && cav.air_fraction == 0.0 {
            return (beta_over * v_b * net_a, beta_over * v_a * net_b);
        }
        // V'/V of each chamber, needed only below the floor.
        let (rate_a, rate_b) = (self.area_a * v / v_a, -self.area_b * v / v_b);
        (
            cav.rate(beta_over * v_b, p_a, net_a, rate_a, self.bulk_modulus),
            cav.rate(beta_over * v_a, p_b, net_b, rate_b, self.bulk_modulus),
        )
    }

    /// Hydraulic stiffness `beta (A_A^2 / V_A + A_B^2 / V_B)` \[N/m\] at `x_p`.
    pub fn hydraulic_stiffness(&self, x_p: f64) -> f64 {
        let (v_a, v_b) = self.volumes(x_p);
        self.bulk_modulus * (self.area_a.powi(2) / v_a + self.area_b.powi(2) / v_b)
    }

    /// Area ratio `alpha = A_B / A_A` \[-\]; 1 for a double-rod cylinder.
    #[inline]
    pub fn area_ratio(&self) -> f64 {
        self.area_b / self.area_a
    }

    /// Chamber pressures `(p_A, p_B)` \[Pa\] that hold the piston at rest
    /// against `force` \[N\] between supply `p_s` and tank `p_t` (model.md
    /// section 9): `A_A p_A - A_B p_B = F` with `p_B - p_T = alpha^2 (p_S - p_A)`,
    /// the balance a small extending command holds (`Q_B / Q_A = alpha`),
    ///
    /// ```text
    /// p_A = (F + A_B (p_T + alpha^2 p_S)) / (A_A + alpha^2 A_B),   p_B = p_T + alpha^2 (p_S - p_A)
    /// ```
    ///
    /// For equal areas this is `A_p p_L = F` with `p_A + p_B = p_S + p_T`,
    /// computed in that form.
    pub fn balanced_pressures(&self, force: f64, p_s: f64, p_t: f64) -> (f64, f64) {
        if self.area_a == self.area_b {
            let p_l = force / self.area_a;
            let p_sum = p_s + p_t;
            return (0.5 * (p_sum + p_l), 0.5 * (p_sum - p_l));
        }
        let a2 = self.area_ratio().powi(2);
        let p_a = (force + self.area_b * (p_t + a2 * p_s)) / (self.area_a + a2 * self.area_b);
        (p_a, p_t + a2 * (p_s - p_a))
    }

    /// The load pressure `p_L = p_A - p_B` \[Pa\] at rest against `force` \[N\]
    /// (the pressure that drives the leakage); `force / A_p` for equal areas.
    pub fn rest_load_pressure(&self, force: f64, p_s: f64, p_t: f64) -> f64 {
        if self.area_a == self.area_b {
            return force / self.area_a;
        }
        let (p_a, p_b) = self.balanced_pressures(force, p_s, p_t);
        p_a - p_b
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
        let (pa, pb) = c.balanced_pressures(1500.0, 120e5, 1e5);
        assert!((c.hydraulic_force(pa, pb) - 1500.0).abs() < 1e-9);
        // With the leakage flow supplied by the valve the rates vanish too.
        let leak = c.leakage * (pa - pb);
        assert_eq!(c.pressure_rates(0.12, 0.0, pa, pb, leak, leak), (0.0, 0.0));
        c.leakage = 0.0;
        assert_eq!(c.pressure_rates(0.12, 0.0, pa, pb, 0.0, 0.0), (0.0, 0.0));
    }

    #[test]
    fn single_rod_rest_state_balances_force_and_flow_ratio() {
        // Bore 63 mm, rod 36 mm: A_A = pi D^2/4, A_B = pi (D^2 - d^2)/4.
        let (d, r) = (0.063f64, 0.036f64);
        let (a_a, a_b) = (std::f64::consts::PI * d * d / 4.0, std::f64::consts::PI * (d * d - r * r) / 4.0);
        let mut c = cylinder();
        (c.area_a, c.area_b) = (a_a, a_b);
        let (ps, pt, f) = (160e5, 1e5, 5000.0);
        let (pa, pb) = c.balanced_pressures(f, ps, pt);
        let alpha = a_b / a_a;
        assert!((c.hydraulic_force(pa, pb) - f).abs() < 1e-9 * f);
        assert!((pb - pt - alpha * alpha * (ps - pa)).abs() < 1e-6);
        // By hand: alpha = 0.673469, alpha^2 = 0.453561, p_A = 50.2404 bar, p_B = 50.7827 bar.
        assert!((pa - 50.2404e5).abs() < 0.001e5, "p_A = {} bar", pa / 1e5);
        assert!((pb - 50.7827e5).abs() < 0.001e5, "p_B = {} bar", pb / 1e5);
        // The load pressure at rest is their difference, -0.5423 bar, not F / A_A = 16.04 bar.
        let p_l = c.rest_load_pressure(f, ps, pt);
        assert!((p_l + 0.5423e5).abs() < 0.001e5, "p_L = {} bar", p_l / 1e5);
        // The general form reduces to the double-rod balance at alpha = 1.
        let e = cylinder();
        let (qa, qb) = e.balanced_pressures(f, ps, pt);
        let a2 = 1.0;
        let pa_general = (f + e.area_b * (pt + a2 * ps)) / (e.area_a + a2 * e.area_b);
        assert!((qa - pa_general).abs() < 1e-9 && (qb - (pt + ps - pa_general)).abs() < 1e-9);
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
    fn a_chamber_at_the_floor_keeps_its_deficit_until_refilled() {
        // Chamber A at the floor (0 Pa) with the piston at rest: inflow
        // raises the pressure as in the compressed oil, p' = beta Q / V_A.
        let c = cylinder();
        let (v_a, _) = c.volumes(0.1);
        let (dpa, _) = c.pressure_rates(0.1, 0.0, 0.0, 50e5, 1e-5, 0.0);
        assert!((dpa - 1e9 * 1e-5 / v_a).abs() < 1e-9 * dpa);
        // Outflow takes the state below the floor: the chamber holds the
        // floor and a deficit that grows at the outflow, D' = -Q.
        let (dpa, _) = c.pressure_rates(0.1, 0.0, 0.0, 50e5, -1e-5, 0.0);
        let deficit_rate = -dpa * v_a / c.bulk_modulus;
        assert!((deficit_rate - 1e-5).abs() < 1e-15, "D' = {deficit_rate}");
        let below = -2.0e5;
        assert_eq!(c.seen_pressures(below, 50e5), (0.0, 50e5));
        assert!((c.cavitation.deficit(below, v_a, c.bulk_modulus) - 2.0e5 * v_a / 1e9).abs() < 1e-18);
        // Moving with a deficit, D' = -(Q - V'): the piston drawing A_A v
        // out of an unfed chamber grows the deficit by A_A v.
        let v = 0.05;
        let (dpa, _) = c.pressure_rates(0.1, v, below, 50e5, 0.0, 0.0);
        let (v_a, _) = c.volumes(0.1);
        let d_rate = -(dpa * v_a + (below - 0.0) * c.area_a * v) / c.bulk_modulus;
        assert!((d_rate - c.area_a * v).abs() < 1e-12 * c.area_a * v, "D' = {d_rate}");
        // The earlier model: a falling pressure at 0 Pa stops; nothing is kept.
        let mut soft = c;
        soft.cavitation.model = CavitationModel::Soft;
        assert_eq!(soft.pressure_rates(0.1, 0.0, 0.0, 50e5, -1e-5, 0.0).0, 0.0);
    }
}
