//! Gains from closed-loop poles: the design that is cheap enough to run on
//! the target.
//!
//! ```text
//! e^(n) + k_{n-1} e^(n-1) + ... + k_0 e = 0,   s^n + k_{n-1} s^(n-1) + ... + k_0 = prod_i (s - p_i)
//! ```
//!
//! The pair `-100 +- 40i` gives `s^2 + 200 s + 11600` (`k_v = 200`,
//! `k_p = 11600`); adding `-150` gives `s^3 + 350 s^2 + 41600 s + 1740000`.
//! The product is multiplied out in complex arithmetic, one factor at a
//! time, and the real parts are the gains: with complete conjugate pairs
//! the imaginary parts cancel.

/// Highest order of an error equation: the laws here are of order 2 and 3.
pub const MAX_ORDER: usize = 8;

/// Largest imaginary part, relative to the pole's magnitude, still taken
/// as a real pole.
pub const REAL_POLE_TOLERANCE: f64 = 1e-12;

/// A pole `re + im i` \[rad/s\].
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Pole {
    /// Real part.
    pub re: f64,
    /// Imaginary part.
    pub im: f64,
}

/// Why a set of poles gives no gains.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PoleError {
    /// No poles, more than [`MAX_ORDER`], or not as many as gains asked for.
    Count,
    /// A pole is not finite or not strictly in the left half-plane.
    Unstable,
    /// A complex pole lacks its conjugate.
    Unpaired,
}

impl Pole {
    fn times(self, o: Pole) -> Pole {
        Pole { re: self.re * o.re - self.im * o.im, im: self.re * o.im + self.im * o.re }
    }

    fn norm(self) -> f64 {
        libm::hypot(self.re, self.im)
    }

    fn is_real(self) -> bool {
        self.im.abs() <= REAL_POLE_TOLERANCE * self.norm().max(1.0)
    }
}

/// Checks `poles`: between 1 and [`MAX_ORDER`], finite, strictly stable,
/// complex ones in conjugate pairs (to 1e-9 relative).
pub fn check(poles: &[Pole]) -> Result<(), PoleError> {
    if poles.is_empty() || poles.len() > MAX_ORDER {
        return Err(PoleError::Count);
    }
    if poles.iter().any(|p| !(p.re.is_finite() && p.im.is_finite()) || p.re >= 0.0) {
        return Err(PoleError::Unstable);
    }
    let mut paired = [false; MAX_ORDER];
    for (i, p) in poles.iter().enumerate() {
        if p.is_real() || paired[i] {
            continue;
        }
        let conj = Pole { re: p.re, im: -p.im };
        let close = |q: &Pole| Pole { re: q.re - conj.re, im: q.im - conj.im }.norm() <= 1e-9 * conj.norm().max(1.0);
        match (i + 1..poles.len()).find(|&j| !paired[j] && close(&poles[j])) {
            Some(j) => paired[j] = true,
            None => return Err(PoleError::Unpaired),
        }
        paired[i] = true;
    }
    Ok(())
}

/// The coefficients `[k_{n-1}, ..., k_0]` of `prod (s - p_i)` into
/// `gains` (as many as poles; the leading 1 omitted). The poles are
/// [`check`]ed first.
pub fn gains_from_poles(poles: &[Pole], gains: &mut [f64]) -> Result<(), PoleError> {
    check(poles)?;
    if gains.len() != poles.len() {
        return Err(PoleError::Count);
    }
    let zero = Pole { re: 0.0, im: 0.0 };
    let mut c = [zero; MAX_ORDER + 1];
    c[0] = Pole { re: 1.0, im: 0.0 };
    for (n, p) in poles.iter().enumerate() {
        // Multiply by (s - p): the coefficient of s^(k) gains c_k, that of
        // s^(k-1) loses c_k p.
        let mut next = [zero; MAX_ORDER + 1];
        for i in 0..=n {
            next[i] = Pole { re: next[i].re + c[i].re, im: next[i].im + c[i].im };
            let cp = c[i].times(*p);
            next[i + 1] = Pole { re: next[i + 1].re - cp.re, im: next[i + 1].im - cp.im };
        }
        c = next;
    }
    for (k, g) in gains.iter_mut().enumerate() {
        *g = c[k + 1].re;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p(re: f64, im: f64) -> Pole {
        Pole { re, im }
    }

    #[test]
    fn the_paper_poles_give_the_gains_by_hand() {
        let mut k2 = [0.0; 2];
        gains_from_poles(&[p(-100.0, 40.0), p(-100.0, -40.0)], &mut k2).unwrap();
        assert_eq!(k2, [200.0, 11600.0]);
        let mut k3 = [0.0; 3];
        gains_from_poles(&[p(-150.0, 0.0), p(-100.0, 40.0), p(-100.0, -40.0)], &mut k3).unwrap();
        assert_eq!(k3, [350.0, 41600.0, 1_740_000.0]);
    }

    #[test]
    fn unstable_unpaired_and_miscounted_poles_are_refused() {
        let mut k = [0.0; 2];
        assert_eq!(gains_from_poles(&[p(1.0, 0.0), p(-1.0, 0.0)], &mut k), Err(PoleError::Unstable));
        assert_eq!(gains_from_poles(&[p(-1.0, 2.0), p(-1.0, 3.0)], &mut k), Err(PoleError::Unpaired));
        assert_eq!(gains_from_poles(&[p(-1.0, 0.0)], &mut k), Err(PoleError::Count));
        assert_eq!(gains_from_poles(&[], &mut []), Err(PoleError::Count));
        assert_eq!(gains_from_poles(&[p(f64::NAN, 0.0), p(-1.0, 0.0)], &mut k), Err(PoleError::Unstable));
    }
}
