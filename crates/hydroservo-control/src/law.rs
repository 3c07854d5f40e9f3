//! One axis's law of any kind with its state: the form a rig runs, the C
//! ABI exposes and `hydroservo codegen` writes as C initialisers.
//!
//! ```text
//! (law, state_k, measurement_k, reference_k, T) -> (state_k+1, u_k = valve_command(u), channels_k)
//! ```
//!
//! Every kind's state fits one [`LawState`]: the adaptive integral of
//! AFLSC, the memory of PID; the other laws have none.

use crate::aflsc::Aflsc;
use crate::flpc::Flpc;
use crate::flsc::Flsc;
use crate::linear::LinearGains;
use crate::pid::{Pid, PidState};
use crate::signals::{Measurement, Output, Reference};

/// A control law of one of the kinds here.
#[repr(C, u32)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Law {
    /// The linear baseline.
    Linear(LinearGains),
    /// FLPC.
    Flpc(Flpc),
    /// FLSC.
    Flsc(Flsc),
    /// AFLSC.
    Aflsc(Aflsc),
    /// PID.
    Pid(Pid),
}

/// The memory of any [`Law`] between samples.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct LawState {
    /// AFLSC: the integral of `e w dt`.
    pub integral: [f64; 3],
    /// PID: its memory.
    pub pid: PidState,
}

/// Why a law's parameters are refused.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LawError {
    /// A parameter is NaN or infinite where it must be finite.
    NonFinite,
    /// A parameter lies outside its range (a gain or a coefficient < 0, an area <= 0).
    OutOfRange,
}

fn finite(values: &[f64]) -> Result<(), LawError> {
    if values.iter().all(|v| v.is_finite()) { Ok(()) } else { Err(LawError::NonFinite) }
}

fn positive(values: &[f64]) -> Result<(), LawError> {
    if values.iter().all(|v| *v > 0.0) { Ok(()) } else { Err(LawError::OutOfRange) }
}

fn non_negative(values: &[f64]) -> Result<(), LawError> {
    if values.iter().all(|v| *v >= 0.0) { Ok(()) } else { Err(LawError::OutOfRange) }
}

impl Law {
    /// The number of channels the law publishes in [`Output::channels`].
    pub fn channel_count(&self) -> usize {
        match self {
            Law::Linear(_) => 0,
            Law::Flpc(_) | Law::Flsc(_) => 1,
            Law::Aflsc(_) => 4,
            Law::Pid(_) => 2,
        }
    }

    /// Checks what a caller built: the numbers a step divides by or takes
    /// roots of are positive, gains are finite and not negative.
    pub fn validate(&self) -> Result<(), LawError> {
        match self {
            Law::Linear(g) => finite(&[g.k_p, g.k_ff]),
            Law::Flsc(f) => validate_flsc(&f.law).and(finite(&f.a_hat)),
            Law::Aflsc(a) => {
                validate_flsc(&a.law)?;
                for v in [&a.a_hat0, &a.gamma, &a.alpha, &a.sigma] {
                    finite(v)?;
                }
                non_negative(&a.gamma)?;
                non_negative(&a.alpha)?;
                non_negative(&a.sigma)
            }
            Law::Flpc(f) => {
                let c = &f.cylinder;
                finite(&f.gains)?;
                finite(&[f.k_hat, f.lgh_floor, f.mass, f.viscous, c.leakage, f.valve.lap])?;
                positive(&[c.area_a, c.area_b, c.stroke, c.dead_volume_a, c.dead_volume_b, c.bulk_modulus])?;
                positive(&[f.valve.k_v, f.valve.transition_pressure, f.lgh_floor])?;
                finite(&[f.supply.supply_pressure, f.supply.tank_pressure])
            }
            Law::Pid(p) => {
                let v = [p.k_p, p.k_i, p.k_d, p.derivative_filter];
                finite(&v)?;
                non_negative(&v)
            }
        }
    }

    /// The state a run starts from.
    pub fn initial_state(&self) -> LawState {
        LawState::default()
    }

    /// One sample of period `dt` \[s\]: the next state and the law's output
    /// (its command before [`valve_command`](crate::signals::valve_command)).
    #[inline]
    pub fn step(&self, state: &LawState, meas: &Measurement, r: &Reference, dt: f64) -> (LawState, Output) {
        match self {
            Law::Linear(g) => (*state, g.step(meas, r)),
            Law::Flpc(f) => (*state, f.step(meas, r)),
            Law::Flsc(f) => (*state, f.step(meas, r)),
            Law::Aflsc(a) => {
                let (integral, out) = a.step(&state.integral, meas, r, dt);
                (LawState { integral, ..*state }, out)
            }
            Law::Pid(p) => {
                let (pid, out) = p.step(&state.pid, meas, r, dt);
                (LawState { pid, ..*state }, out)
            }
        }
    }
}

fn validate_flsc(l: &crate::flsc::FlscLaw) -> Result<(), LawError> {
    finite(&l.gains)?;
    finite(&[l.lambda, l.valve.lap, l.supply.supply_pressure, l.supply.tank_pressure])?;
    non_negative(&[l.lambda])?;
    positive(&[l.area_a, l.area_ratio, l.valve.k_v])?;
    if l.supply.supply_pressure > l.supply.tank_pressure { Ok(()) } else { Err(LawError::OutOfRange) }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::flsc::tests::law;

    #[test]
    fn a_law_is_stepped_with_its_own_state() {
        let pid = Law::Pid(Pid { k_p: 10.0, k_i: 50.0, k_d: 0.0, derivative_filter: 0.0, anti_windup: true });
        let m = Measurement::new(0.10, 0.0, 0.0, 0.0);
        let (s, out) = pid.step(&pid.initial_state(), &m, &Reference::hold(0.11), 1e-3);
        assert!(s.pid.started && (s.pid.integral - 5e-4).abs() < 1e-18);
        assert_eq!(out.channels[0], s.pid.integral);
        assert_eq!(pid.channel_count(), 2);
    }

    #[test]
    fn non_finite_or_negative_parameters_are_refused() {
        let mut f = Flsc { law: law(), a_hat: [1e-4, 1.0, 0.0] };
        assert_eq!(Law::Flsc(f).validate(), Ok(()));
        f.law.lambda = -1.0;
        assert_eq!(Law::Flsc(f).validate(), Err(LawError::OutOfRange));
        f.law.lambda = f64::NAN;
        assert_eq!(Law::Flsc(f).validate(), Err(LawError::NonFinite));
        let pid = Pid { k_p: f64::INFINITY, k_i: 0.0, k_d: 0.0, derivative_filter: 0.0, anti_windup: false };
        assert_eq!(Law::Pid(pid).validate(), Err(LawError::NonFinite));
    }
}
