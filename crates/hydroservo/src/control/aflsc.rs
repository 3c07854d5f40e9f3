//! AFLSC: FLSC whose estimates adapt (paper Eqs. 32-33, corrected by
//! model.md erratum 5), in integrated form:
//!
//! ```text
//! a^(t) = a^(0) - gamma * integral_0^t e w dt - alpha * e w      (element-wise)
//! w     = [x_d'' - k_v e' - k_p e, x_p', 1],   sign(1/a1) = +1
//! ```
//!
//! The paper's `d/dt a^ = -gamma e w - alpha d/dt (e w)` integrates to this,
//! so no derivative of `e w` is taken. The integral is the controller's
//! state ([`ControllerState::integral`](crate::control::ControllerState)),
//! advanced by the rectangle rule at each sample; with `gamma = alpha = 0`
//! AFLSC is FLSC exactly.

use crate::control::flsc::FlscLaw;

/// AFLSC: the FLSC law, initial estimates and adaptation gains.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Aflsc {
    /// The law.
    pub law: FlscLaw,
    /// Initial estimates `a^(0)` [s, -, m/s].
    pub a_hat0: [f64; 3],
    /// Integral gains gamma, one per element of `w` (`gamma_j e w_j` has the
    /// unit of `a^j` per second).
    pub gamma: [f64; 3],
    /// Proportional gains alpha, one per element of `w`.
    pub alpha: [f64; 3],
}

impl Aflsc {
    /// AFLSC starting from FLSC's nominal estimates.
    pub fn new(law: FlscLaw, gamma: [f64; 3], alpha: [f64; 3]) -> Self {
        Aflsc { a_hat0: law.nominal_estimates(), law, gamma, alpha }
    }

    /// The estimates for integral `integral` (including this sample) and the
    /// current `e w`.
    #[inline]
    pub fn estimates(&self, integral: &[f64; 3], e: f64, w: &[f64; 3]) -> [f64; 3] {
        std::array::from_fn(|j| self.a_hat0[j] - self.gamma[j] * integral[j] - self.alpha[j] * e * w[j])
    }
}
