//! Critically centred, matched 4/3 servo valve (paper Eq. 2, corrected).
//!
//! ```text
//! u >= 0:  Q_A = K_v u s(p_S - p_A)     Q_B = K_v u s(p_B - p_T)
//! u <  0:  Q_A = K_v u s(p_A - p_T)     Q_B = K_v u s(p_S - p_B)
//! ```
//!
//! `Q_A` flows into chamber A, `Q_B` out of chamber B, `u` in [-1, 1] is the
//! normalised spool position and `K_v = Q_N / sqrt(dp_N)`. The paper swaps the
//! `u < 0` branches (erratum 1): for `u < 0` chamber A drains to tank and
//! chamber B fills from supply.
//!
//! `s(dp)` is the signed square root made linear below the transition
//! pressure `dp_tr` (laminar region), so that its slope stays finite at zero
//! pressure drop: `s(dp) = dp / sqrt(dp_tr)` for `|dp| < dp_tr`, else
//! `sign(dp) sqrt(|dp|)`. The two pieces meet at `|dp| = dp_tr` with the same
//! value `sqrt(dp_tr)`.
//!
//! **Lap** (model.md section 9). With lap `l` as a fraction of spool travel
//! (`l > 0` overlap, `l < 0` underlap) each metering edge opens by its own
//! amount and passes `K_v * opening * s(dp)` across its own drop:
//!
//! ```text
//! Q_A = K_v [max(0, u - l) s(p_S - p_A) - max(0, -u - l) s(p_A - p_T)]
//! Q_B = K_v [max(0, u - l) s(p_B - p_T) - max(0, -u - l) s(p_S - p_B)]
//! ```
//!
//! With overlap no edge is open for `|u| <= l` and the flow at `u = 1` is
//! `(1 - l)` times the rated flow; with underlap all four edges are open by
//! `|l|` around `u = 0` (the centre flow). Zero lap is the two branches
//! above exactly, and is computed in that form.
//!
//! Optional spool dynamics, second order from the command `u_c` to the spool:
//! `u'' = w_v^2 (u_c - u) - 2 zeta_v w_v u'`. The spool saturates at
//! `|u| <= 1`: the flow law only ever sees the clamped position.

use crate::error::{SimError, require_positive};
pub use crate::plant::supply::Supply;

/// Parameters of the servo valve's flow law.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ValveParams {
    /// Rated flow Q_N \[m^3/s\] at full opening and the rated drop per land.
    pub rated_flow: f64,
    /// Rated pressure drop per land dp_N \[Pa\]. 35 bar for most servo valves.
    pub rated_drop: f64,
    /// Laminar transition pressure dp_tr \[Pa\]. Reference robot: 1 bar.
    pub transition_pressure: f64,
    /// Lap l as a fraction of spool travel, in (-0.5, 0.5): > 0 overlap,
    /// < 0 underlap, 0 the critically centred valve of Eq. 2.
    pub lap: f64,
    /// Spool dynamics; `None` makes the spool follow its command instantly.
    pub spool: Option<SpoolParams>,
}

/// Second-order spool dynamics.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpoolParams {
    /// Natural frequency w_v \[rad/s\]. Laboratory: 2 pi 100 Hz.
    pub natural_frequency: f64,
    /// Damping ratio zeta_v \[-\]. Laboratory: 0.7.
    pub damping: f64,
}

/// Flow per unit spool opening on the branch that `u` selects:
/// `Q_A = u * into_a`, `Q_B = u * out_of_b`. In the normal pressure range
/// (`p_T < p_A, p_B < p_S`) both are positive: they are the paper's `H` and `I`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlowGains {
    /// `Q_A / u` \[m^3/s\].
    pub into_a: f64,
    /// `Q_B / u` \[m^3/s\].
    pub out_of_b: f64,
}

use hydroservo_control::valve::ValveModel;
/// Signed square root with a linear laminar region below `dp_tr`:
/// `dp / sqrt(dp_tr)` for `|dp| < dp_tr`, `sign(dp) sqrt(|dp|)` above. The
/// one definition, shared with the controllers' model of the valve
/// ([`ValveModel`]), so that the law inverts exactly this root.
pub use hydroservo_control::valve::signed_sqrt;

impl ValveParams {
    /// Checks the parameters: rated flow, drop and transition > 0, lap in
    /// (-0.5, 0.5), a spool with a positive frequency and damping.
    pub fn validate(&self) -> Result<(), SimError> {
        require_positive("rated_flow", self.rated_flow, "m^3/s")?;
        require_positive("rated_drop", self.rated_drop, "Pa")?;
        require_positive("transition_pressure", self.transition_pressure, "Pa")?;
        if !(self.lap.is_finite() && self.lap > -0.5 && self.lap < 0.5) {
            return Err(SimError::invalid("lap", self.lap, "in (-0.5, 0.5)"));
        }
        if let Some(sp) = &self.spool {
            require_positive("spool.natural_frequency", sp.natural_frequency, "rad/s")?;
            require_positive("spool.damping", sp.damping, "")?;
        }
        Ok(())
    }

    /// Discharge coefficient `K_v = Q_N / sqrt(dp_N)` \[m^3/(s sqrt(Pa))\].
    pub fn k_v(&self) -> f64 {
        self.rated_flow / self.rated_drop.sqrt()
    }
}

/// A valve with the constants of its flow law computed once (`K_v`,
/// `sqrt(dp_tr)`), for the right-hand side.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Valve {
    /// The valve's parameters.
    pub params: ValveParams,
    k_v: f64,
    sqrt_dp_tr: f64,
}

impl Valve {
    /// Precomputes the constants of `params`.
    pub fn new(params: ValveParams) -> Self {
        Valve { params, k_v: params.k_v(), sqrt_dp_tr: params.transition_pressure.sqrt() }
    }

    /// Discharge coefficient `K_v` \[m^3/(s sqrt(Pa))\].
    #[inline]
    pub fn k_v(&self) -> f64 {
        self.k_v
    }

    /// The valve as a control law sees it: its flow law's constants and lap.
    #[inline]
    pub fn controller_model(&self) -> ValveModel {
        ValveModel {
            k_v: self.k_v,
            lap: self.params.lap,
            transition_pressure: self.params.transition_pressure,
            sqrt_transition_pressure: self.sqrt_dp_tr,
        }
    }

    /// `Q_A / u` and `Q_B / u` on the branch of `sign(u)` (`u = 0` takes the
    /// `u >= 0` branch; the flows are zero there either way).
    #[inline]
    pub fn flow_gains(&self, extending: bool, p_a: f64, p_b: f64, supply: &Supply) -> FlowGains {
        let (h, i) = self.edge_roots(extending, p_a, p_b, supply);
        FlowGains { into_a: self.k_v * h, out_of_b: self.k_v * i }
    }

    /// The signed roots `s(dp)` across the two metering edges that the
    /// branch `extending` (`u >= 0`) opens: `(s(p_S - p_A), s(p_B - p_T))`
    /// extending, `(s(p_A - p_T), s(p_S - p_B))` retracting (erratum 1).
    /// [`Valve::flow_gains`] is `K_v` times these.
    #[inline]
    pub fn edge_roots(&self, extending: bool, p_a: f64, p_b: f64, supply: &Supply) -> (f64, f64) {
        // The controllers' model computes them: the law inverts these roots.
        self.controller_model().edge_roots(extending, p_a, p_b, &(*supply).into())
    }

    /// Flows `(Q_A, Q_B)` \[m^3/s\] at spool position `u` (clamped to [-1, 1]).
    #[inline]
    pub fn flows(&self, u: f64, p_a: f64, p_b: f64, supply: &Supply) -> (f64, f64) {
        let u = u.clamp(-1.0, 1.0);
        let lap = self.params.lap;
        if lap == 0.0 {
            let g = self.flow_gains(u >= 0.0, p_a, p_b, supply);
            return (u * g.into_a, u * g.out_of_b);
        }
        let (extend, retract) = ((u - lap).max(0.0), (-u - lap).max(0.0));
        // Only the open edges' roots: both pairs only inside an underlap.
        let (mut q_a, mut q_b) = (0.0, 0.0);
        if extend > 0.0 {
            let (s_pa, s_bt) = self.edge_roots(true, p_a, p_b, supply);
            (q_a, q_b) = (extend * s_pa, extend * s_bt);
        }
        if retract > 0.0 {
            let (s_at, s_pb) = self.edge_roots(false, p_a, p_b, supply);
            (q_a, q_b) = (q_a - retract * s_at, q_b - retract * s_pb);
        }
        (self.k_v * q_a, self.k_v * q_b)
    }

    /// Flows `(Q_A, Q_B, Q_P)` \[m^3/s\] at spool position `u`: those of
    /// [`Valve::flows`] and the flow `Q_P` drawn from the supply port (into
    /// A when extending, into B when retracting, both inside an underlap).
    #[inline]
    pub fn flows_drawn(&self, u: f64, p_a: f64, p_b: f64, supply: &Supply) -> (f64, f64, f64) {
        let u = u.clamp(-1.0, 1.0);
        let lap = self.params.lap;
        if lap == 0.0 {
            let g = self.flow_gains(u >= 0.0, p_a, p_b, supply);
            let (q_a, q_b) = (u * g.into_a, u * g.out_of_b);
            return (q_a, q_b, if u >= 0.0 { q_a } else { -q_b });
        }
        let (extend, retract) = ((u - lap).max(0.0), (-u - lap).max(0.0));
        let (mut q_a, mut q_b, mut q_p) = (0.0, 0.0, 0.0);
        if extend > 0.0 {
            let (s_pa, s_bt) = self.edge_roots(true, p_a, p_b, supply);
            (q_a, q_b, q_p) = (extend * s_pa, extend * s_bt, extend * s_pa);
        }
        if retract > 0.0 {
            let (s_at, s_pb) = self.edge_roots(false, p_a, p_b, supply);
            (q_a, q_b, q_p) = (q_a - retract * s_at, q_b - retract * s_pb, q_p + retract * s_pb);
        }
        (self.k_v * q_a, self.k_v * q_b, self.k_v * q_p)
    }

    /// The spool command that opens the metering edges by `opening` (the
    /// `u` a zero-lap valve would need): `opening + l sign(opening)` for an
    /// overlapped valve, so that a law's command crosses the dead band;
    /// `opening` itself for zero lap or underlap (the centre flow of an
    /// underlapped valve is left to the feedback).
    #[inline]
    pub fn command_for_opening(&self, opening: f64) -> f64 {
        self.controller_model().command_for_opening(opening)
    }

    /// The opening of the metering edges at command `u`, the inverse of
    /// [`Valve::command_for_opening`]: `u - l sign(u)` beyond an overlap, 0
    /// inside it; `u` itself for zero lap or underlap.
    #[inline]
    pub fn opening_of_command(&self, u: f64) -> f64 {
        self.controller_model().opening_of_command(u)
    }
}

impl SpoolParams {
    /// Rates `(u', u'')` of the spool state `(u, u')` under command `u_c`.
    #[inline]
    pub fn derivatives(&self, u: f64, u_dot: f64, u_cmd: f64) -> (f64, f64) {
        let w = self.natural_frequency;
        (u_dot, w * w * (u_cmd - u) - 2.0 * self.damping * w * u_dot)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::{BAR, LITRE_PER_MINUTE};

    fn valve() -> (Valve, Supply) {
        (
            Valve::new(ValveParams {
                rated_flow: 40.0 * LITRE_PER_MINUTE,
                rated_drop: 35.0 * BAR,
                transition_pressure: BAR,
                lap: 0.0,
                spool: None,
            }),
            Supply { supply_pressure: 120.0 * BAR, tank_pressure: BAR },
        )
    }

    #[test]
    fn zero_opening_gives_zero_flow() {
        let (v, s) = valve();
        for &(pa, pb) in &[(60.0 * BAR, 60.0 * BAR), (0.0, 130.0 * BAR), (1.0 * BAR, 119.5 * BAR)] {
            assert_eq!(v.flows(0.0, pa, pb, &s), (0.0, 0.0));
        }
    }

    #[test]
    fn rated_flow_at_rated_drop() {
        let (v, s) = valve();
        // Full opening with 35 bar across the supply land gives Q_N.
        let p_a = s.supply_pressure - 35.0 * BAR;
        let (qa, _) = v.flows(1.0, p_a, 50.0 * BAR, &s);
        assert!((qa - v.params.rated_flow).abs() < 1e-12 * v.params.rated_flow);
    }

    #[test]
    fn signed_sqrt_is_continuous_at_the_transition() {
        let dp_tr = BAR;
        let sq = dp_tr.sqrt();
        for sign in [1.0, -1.0] {
            let below = signed_sqrt(sign * dp_tr * (1.0 - 1e-12), dp_tr, sq);
            let above = signed_sqrt(sign * dp_tr * (1.0 + 1e-12), dp_tr, sq);
            assert!((below - above).abs() < 1e-6 * sq, "{below} vs {above}");
            assert!((above - sign * sq).abs() < 1e-6 * sq);
        }
        assert_eq!(signed_sqrt(0.0, dp_tr, sq), 0.0);
    }

    #[test]
    fn flow_is_odd_in_u_at_symmetric_pressures() {
        // Symmetric: p_A and p_B mirrored about the mean of supply and tank.
        let (v, s) = valve();
        let mean = 0.5 * (s.supply_pressure + s.tank_pressure);
        for &dp in &[0.0, 5.0 * BAR, 30.0 * BAR] {
            let (pa, pb) = (mean + dp, mean - dp);
            for &u in &[0.01, 0.3, 1.0] {
                // Mirroring the spool and the chambers maps Q_A(u) to -Q_B(-u).
                let (qa, qb) = v.flows(u, pa, pb, &s);
                let (qa_m, qb_m) = v.flows(-u, pb, pa, &s);
                assert!((qa + qb_m).abs() < 1e-15 && (qb + qa_m).abs() < 1e-15);
                // At equal chamber pressures the flows are odd in u.
                let (qa0, qb0) = v.flows(u, mean, mean, &s);
                let (qa1, qb1) = v.flows(-u, mean, mean, &s);
                assert!((qa0 + qa1).abs() < 1e-15 && (qb0 + qb1).abs() < 1e-15);
            }
        }
    }

    #[test]
    fn corrected_negative_branch_drains_a_to_tank() {
        let (v, s) = valve();
        let (qa, qb) = v.flows(-0.5, 50.0 * BAR, 50.0 * BAR, &s);
        // A empties (Q_A < 0), B fills (Q_B < 0 means flow into B).
        assert!(qa < 0.0 && qb < 0.0);
        let k = v.k_v();
        assert!((qa + 0.5 * k * (49.0 * BAR).sqrt()).abs() < 1e-15);
        assert!((qb + 0.5 * k * (70.0 * BAR).sqrt()).abs() < 1e-15);
    }

    #[test]
    fn zero_lap_is_the_branch_form_and_overlap_closes_the_centre() {
        let (v, s) = valve();
        let mut lapped = v;
        lapped.params.lap = 0.1;
        let (pa, pb) = (70.0 * BAR, 40.0 * BAR);
        // Inside the overlap no edge is open.
        for u in [-0.1, -0.05, 0.0, 0.03, 0.1] {
            assert_eq!(lapped.flows(u, pa, pb, &s), (0.0, 0.0), "u = {u}");
        }
        // Beyond it the valve passes what a zero-lap valve passes at u - l.
        for u in [0.3, -0.6, 1.0] {
            let (qa, qb) = lapped.flows(u, pa, pb, &s);
            let (za, zb) = v.flows(u - 0.1f64.copysign(u), pa, pb, &s);
            assert!((qa - za).abs() < 1e-15 && (qb - zb).abs() < 1e-15);
        }
        // The lap inverse maps an opening back to the command that gives it.
        for o in [0.2, -0.5] {
            let (qa, _) = lapped.flows(lapped.command_for_opening(o), pa, pb, &s);
            assert!((qa - v.flows(o, pa, pb, &s).0).abs() < 1e-15);
        }
    }

    #[test]
    fn underlap_passes_the_centre_flow_at_null() {
        // All four edges open by |l| at u = 0: Q_A = K_v |l| (s(p_S - p_A) - s(p_A - p_T)).
        let (mut v, s) = valve();
        v.params.lap = -0.05;
        let (pa, pb) = (80.0 * BAR, 30.0 * BAR);
        let (qa, qb) = v.flows(0.0, pa, pb, &s);
        let k = v.k_v();
        let qa_hand = k * 0.05 * ((120.0e5f64 - 80.0e5).sqrt() - (80.0e5f64 - 1.0e5).sqrt());
        let qb_hand = k * 0.05 * ((30.0e5f64 - 1.0e5).sqrt() - (120.0e5f64 - 30.0e5).sqrt());
        assert!((qa - qa_hand).abs() < 1e-15 && (qb - qb_hand).abs() < 1e-15, "{qa} {qb}");
        // p_A above mid drains more than it fills; p_B below mid fills (Q_B < 0 means into B).
        assert!(qa < 0.0 && qb < 0.0);
    }

    #[test]
    fn only_an_overlap_shifts_the_command() {
        // Zero lap and underlap: the law's opening is the spool command itself.
        let (v, _) = valve();
        for lap in [0.0, -0.05] {
            let mut w = v;
            w.params.lap = lap;
            for o in [0.3, -0.3, 0.0] {
                assert_eq!(w.command_for_opening(o), o, "lap {lap}, opening {o}");
            }
        }
        // Overlap 0.1: 0.3 -> 0.4, -0.3 -> -0.4; no opening asked, the spool stays at null.
        let mut w = v;
        w.params.lap = 0.1;
        assert!((w.command_for_opening(0.3) - 0.4).abs() < 1e-15);
        assert!((w.command_for_opening(-0.3) + 0.4).abs() < 1e-15);
        assert_eq!(w.command_for_opening(0.0), 0.0);
    }

    #[test]
    fn spool_rates_by_hand() {
        // w_v = 2 pi 100 Hz = 628.3185 rad/s, zeta_v = 0.7; at u = 0.2, u' = 10 1/s, u_c = 0.5:
        // u'' = w^2 (u_c - u) - 2 zeta w u' = 394784.176 * 0.3 - 2 * 0.7 * 628.3185 * 10
        //     = 118435.253 - 8796.459 = 109638.793 1/s^2.
        let sp = SpoolParams { natural_frequency: std::f64::consts::TAU * 100.0, damping: 0.7 };
        let (du, ddu) = sp.derivatives(0.2, 10.0, 0.5);
        assert_eq!(du, 10.0);
        assert!((ddu - 109_638.793).abs() < 1e-3, "u'' = {ddu} 1/s^2");
        // At the command and at rest nothing moves.
        assert_eq!(sp.derivatives(0.5, 0.0, 0.5), (0.0, 0.0));
    }

    #[test]
    fn spool_is_clamped() {
        let (v, s) = valve();
        assert_eq!(v.flows(3.0, 50.0 * BAR, 50.0 * BAR, &s), v.flows(1.0, 50.0 * BAR, 50.0 * BAR, &s));
    }
}
