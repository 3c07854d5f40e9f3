//! AFLSC: FLSC whose estimates adapt (paper Eqs. 32-33, corrected by
//! model.md erratum 5), in integrated form, with the optional
//! sigma-modification and projection; its target form. The derivation is
//! the simulator's (`hydroservo::control::aflsc`).
//!
//! ```text
//! I_k   = I_{k-1} + (e w - sigma I_{k-1}) T                   (rectangle rule, element-wise)
//! I_k   <- (a^(0) - clamp(a^(0) - gamma I_k, a_min, a_max)) / gamma   (projection, where gamma > 0)
//! a^_k  = a^(0) - gamma I_k - alpha e w
//! ```
//!
//! With `gamma = alpha = 0` AFLSC is FLSC exactly; `sigma = 0` and no
//! bounds is the paper's law.

use crate::flsc::FlscLaw;
use crate::signals::{Measurement, Output, Reference};

/// AFLSC: the FLSC law, initial estimates and adaptation gains.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Aflsc {
    /// The law.
    pub law: FlscLaw,
    /// Initial estimates `a^(0)` \[s, -, m/s\].
    pub a_hat0: [f64; 3],
    /// Integral gains gamma, one per element of `w`.
    pub gamma: [f64; 3],
    /// Proportional gains alpha, one per element of `w`.
    pub alpha: [f64; 3],
    /// sigma-modification rates sigma \[1/s\]; 0 for the paper's law.
    pub sigma: [f64; 3],
    /// Whether the estimates are projected onto `[a_min, a_max]`.
    pub bounded: bool,
    /// Lower bounds of the estimates (used when `bounded`).
    pub a_min: [f64; 3],
    /// Upper bounds of the estimates (used when `bounded`).
    pub a_max: [f64; 3],
}

impl Aflsc {
    /// The estimates for integral `integral` (including this sample) and
    /// the current `e w`.
    #[inline]
    pub fn estimates(&self, integral: &[f64; 3], e: f64, w: &[f64; 3]) -> [f64; 3] {
        core::array::from_fn(|j| self.a_hat0[j] - self.gamma[j] * integral[j] - self.alpha[j] * e * w[j])
    }

    /// One sample of period `dt` \[s\] from the integral `integral` of
    /// `e w dt`: the next integral, the command and the channels `nu`,
    /// `a^1`, `a^2`, `a^3`.
    #[inline]
    pub fn step(&self, integral: &[f64; 3], meas: &Measurement, r: &Reference, dt: f64) -> ([f64; 3], Output) {
        let (w, e) = self.law.regressor(meas, r);
        let mut next = *integral;
        for j in 0..3 {
            next[j] += (e * w[j] - self.sigma[j] * integral[j]) * dt;
        }
        if self.bounded {
            for j in 0..3 {
                if self.gamma[j] > 0.0 {
                    let theta = (self.a_hat0[j] - self.gamma[j] * next[j]).clamp(self.a_min[j], self.a_max[j]);
                    next[j] = (self.a_hat0[j] - theta) / self.gamma[j];
                }
            }
        }
        let a_hat = self.estimates(&next, e, &w);
        let (u, nu) = self.law.command(&a_hat, &w, meas);
        (next, Output::with_channels(u, &[nu, a_hat[0], a_hat[1], a_hat[2]]))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::flsc::{Flsc, tests::law};

    fn aflsc(gamma: [f64; 3], alpha: [f64; 3]) -> Aflsc {
        Aflsc {
            law: law(),
            a_hat0: [1e-4, 1.01, 0.008],
            gamma,
            alpha,
            sigma: [0.0; 3],
            bounded: false,
            a_min: [0.0; 3],
            a_max: [0.0; 3],
        }
    }

    /// e = 2 mm, e' = 0.1 m/s: w = [-k_v e' - k_p e, v, 1], I = e w T.
    #[test]
    fn one_adaptation_step_by_hand() {
        let a = aflsc([10.0, 1000.0, 1000.0], [0.5, 0.0, 0.0]);
        let m = Measurement::new(0.102, 0.1, 60e5, 55e5);
        let r = Reference::hold(0.1);
        let (next, out) = a.step(&[0.0; 3], &m, &r, 1e-3);
        let e: f64 = 0.002;
        let w = [-40.0 * 0.1 - 800.0 * e, 0.1, 1.0];
        for j in 0..3 {
            assert!((next[j] - e * w[j] * 1e-3).abs() < 1e-18);
        }
        let a1 = 1e-4 - 10.0 * e * w[0] * 1e-3 - 0.5 * e * w[0];
        assert!((out.channels[1] - a1).abs() < 1e-15);
    }

    /// Without adaptation AFLSC is FLSC bit for bit.
    #[test]
    fn without_adaptation_it_is_flsc() {
        let a = aflsc([0.0; 3], [0.0; 3]);
        let f = Flsc { law: a.law, a_hat: a.a_hat0 };
        let m = Measurement::new(0.1023, -0.04, 61e5, 54e5);
        let r = Reference { position: 0.1, velocity: 0.02, acceleration: 0.3, jerk: 0.0 };
        assert_eq!(a.step(&[0.0; 3], &m, &r, 1e-3).1.u, f.step(&m, &r).u);
    }

    /// A persistent error drives a^3 to its bound and holds it there.
    #[test]
    fn projection_holds_an_estimate_on_its_bound() {
        let mut a = aflsc([0.0, 0.0, 1000.0], [0.0; 3]);
        a.bounded = true;
        a.a_min = [f64::NEG_INFINITY, f64::NEG_INFINITY, 0.008 - 1e-3];
        a.a_max = [f64::INFINITY, f64::INFINITY, 0.008 + 1e-3];
        let m = Measurement::new(0.11, 0.0, 60e5, 55e5);
        let mut s = [0.0; 3];
        let mut out = Output::default();
        for _ in 0..20_000 {
            (s, out) = a.step(&s, &m, &Reference::hold(0.1), 1e-3);
        }
        assert!((out.channels[3] - (0.008 - 1e-3)).abs() < 1e-15, "{}", out.channels[3]);
    }
}
