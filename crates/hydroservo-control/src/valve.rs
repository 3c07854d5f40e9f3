//! The controller's model of the servo valve: the flow law it inverts and
//! the lap it compensates (the plant's law, `hydroservo::plant::valve`).
//!
//! ```text
//! u >= 0:  Q_A = K_v u s(p_S - p_A)     Q_B = K_v u s(p_B - p_T)
//! u <  0:  Q_A = K_v u s(p_A - p_T)     Q_B = K_v u s(p_S - p_B)
//! s(dp) = dp / sqrt(dp_tr)  for |dp| < dp_tr,   sign(dp) sqrt(|dp|)  above
//! u_cmd = opening + l sign(opening)   (overlap l > 0; opening itself otherwise)
//! ```
//!
//! `s` is the signed square root made linear below the transition pressure
//! `dp_tr`, so that its slope stays finite at zero drop; the two pieces meet
//! at `|dp| = dp_tr`. A law computes the edge *opening* that gives the flow
//! it wants; an overlapped valve passes nothing for `|u| <= l`, so the lap
//! is added in the direction of the opening and the command crosses the
//! dead band at once. An underlap's centre flow is left to the feedback.

use crate::signals::Supply;

/// Signed square root with a linear laminar region below `dp_tr`:
/// `dp / sqrt(dp_tr)` for `|dp| < dp_tr`, `sign(dp) sqrt(|dp|)` above.
/// `sqrt_dp_tr` is `sqrt(dp_tr)`, passed in so the caller computes it once.
#[inline]
pub fn signed_sqrt(dp: f64, dp_tr: f64, sqrt_dp_tr: f64) -> f64 {
    let a = dp.abs();
    if a < dp_tr { dp / sqrt_dp_tr } else { libm::sqrt(a).copysign(dp) }
}

/// The valve as a law sees it.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ValveModel {
    /// Discharge coefficient `K_v = Q_N / sqrt(dp_N)` \[m^3/(s sqrt(Pa))\].
    pub k_v: f64,
    /// Lap l as a fraction of spool travel: > 0 overlap, < 0 underlap.
    pub lap: f64,
    /// Laminar transition pressure dp_tr \[Pa\].
    pub transition_pressure: f64,
    /// `sqrt(dp_tr)` \[sqrt(Pa)\].
    pub sqrt_transition_pressure: f64,
}

impl ValveModel {
    /// The model of a valve with discharge coefficient `k_v`, lap `lap` and
    /// transition pressure `transition_pressure` \[Pa\].
    pub fn new(k_v: f64, lap: f64, transition_pressure: f64) -> Self {
        ValveModel { k_v, lap, transition_pressure, sqrt_transition_pressure: libm::sqrt(transition_pressure) }
    }

    /// The signed roots `s(dp)` across the two metering edges that the
    /// branch `extending` (`u >= 0`) opens: `(s(p_S - p_A), s(p_B - p_T))`
    /// extending, `(s(p_A - p_T), s(p_S - p_B))` retracting.
    #[inline]
    pub fn edge_roots(&self, extending: bool, p_a: f64, p_b: f64, supply: &Supply) -> (f64, f64) {
        let (dp_tr, sq) = (self.transition_pressure, self.sqrt_transition_pressure);
        let (ps, pt) = (supply.supply_pressure, supply.tank_pressure);
        if extending {
            (signed_sqrt(ps - p_a, dp_tr, sq), signed_sqrt(p_b - pt, dp_tr, sq))
        } else {
            (signed_sqrt(p_a - pt, dp_tr, sq), signed_sqrt(ps - p_b, dp_tr, sq))
        }
    }

    /// The spool command that opens the metering edges by `opening`:
    /// `opening + l sign(opening)` for an overlapped valve, `opening`
    /// itself for zero lap or underlap.
    #[inline]
    pub fn command_for_opening(&self, opening: f64) -> f64 {
        let lap = self.lap;
        if lap > 0.0 && opening != 0.0 { opening + lap.copysign(opening) } else { opening }
    }

    /// The opening of the metering edges at command `u`, the inverse of
    /// [`ValveModel::command_for_opening`]: `u - l sign(u)` beyond an
    /// overlap, 0 inside it; `u` itself for zero lap or underlap.
    #[inline]
    pub fn opening_of_command(&self, u: f64) -> f64 {
        let lap = self.lap;
        if lap > 0.0 { (u.abs() - lap).max(0.0).copysign(u) } else { u }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// By hand: dp_tr = 1 bar, sqrt = 316.227766...; at 4 bar s = 632.455...,
    /// at 0.5 bar the laminar piece 5e4 / 316.2... = 158.11..., and the two
    /// pieces meet at dp_tr.
    #[test]
    fn the_signed_root_is_linear_below_the_transition_and_meets_the_root_there() {
        let (dp_tr, sq) = (1e5, libm::sqrt(1e5));
        assert_eq!(signed_sqrt(4e5, dp_tr, sq), libm::sqrt(4e5));
        assert_eq!(signed_sqrt(-4e5, dp_tr, sq), -libm::sqrt(4e5));
        assert!((signed_sqrt(0.5e5, dp_tr, sq) - 0.5e5 / sq).abs() < 1e-12);
        assert!((signed_sqrt(dp_tr * (1.0 - 1e-12), dp_tr, sq) - sq).abs() < 1e-6);
    }

    #[test]
    fn lap_is_added_across_an_overlap_and_removed_by_its_inverse() {
        let overlap = ValveModel::new(1e-7, 0.05, 1e5);
        assert_eq!(overlap.command_for_opening(0.2), 0.25);
        assert_eq!(overlap.command_for_opening(-0.2), -0.25);
        assert_eq!(overlap.command_for_opening(0.0), 0.0);
        assert_eq!(overlap.opening_of_command(0.25), 0.2);
        assert_eq!(overlap.opening_of_command(0.03), 0.0);
        let underlap = ValveModel::new(1e-7, -0.05, 1e5);
        assert_eq!(underlap.command_for_opening(0.2), 0.2);
    }
}
