//! A single-input, single-output system in discrete time, the form every
//! loop of `analyze` is reduced to before its margins, poles and step are
//! read:
//!
//! ```text
//! x_{k+1} = A x_k + B u_k,   y_k = C x_k + D u_k,   t_k = k T
//! H(z) = C (z I - A)^-1 B + D,   z = exp(j w T)
//! ```
//!
//! One form for all of them so that an independent tool given the same four
//! matrices (python-control's `ss(A, B, C, D, dt)`) computes the same
//! numbers: the step response from rest with `u_k = 1` for `k >= 0`, and its
//! characteristics defined as python-control's `step_info` defines them
//! (rise from 10 % to 90 % of the final value, settling into a 2 % band,
//! overshoot in percent of the final value, all read on the samples).

use nalgebra::{Complex, DMatrix, DVector};

/// `x_{k+1} = A x_k + B u_k`, `y_k = C x_k + D u_k`, sampled at `period`.
#[derive(Debug, Clone, PartialEq)]
pub struct StateSpace {
    /// A, n x n.
    pub a: DMatrix<f64>,
    /// B, n x 1.
    pub b: DVector<f64>,
    /// C, as a column of n.
    pub c: DVector<f64>,
    /// D.
    pub d: f64,
    /// Sample period T \[s\].
    pub period: f64,
}

/// The characteristics of a step response, python-control's `step_info`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepInfo {
    /// From the first sample at 10 % of the final value to the first at 90 % \[s\].
    pub rise_time: f64,
    /// The sample after the last one outside 2 % of the final value \[s\].
    pub settling_time: f64,
    /// `100 (max y - y_final) / y_final`, or 0 without overshoot \[%\].
    pub overshoot_percent: f64,
    /// The largest |y| \[-\].
    pub peak: f64,
    /// Where it is reached \[s\].
    pub peak_time: f64,
    /// The final value, the closed loop's gain at `z = 1` \[-\].
    pub steady_state: f64,
}

impl StateSpace {
    /// `H(exp(j w T))` at `w` \[rad/s\].
    pub fn response(&self, w: f64) -> Complex<f64> {
        self.at(Complex::from_polar(1.0, w * self.period))
    }

    /// `H(z)`: NaN where `z I - A` is singular (a pole on the circle).
    pub fn at(&self, z: Complex<f64>) -> Complex<f64> {
        let n = self.a.nrows();
        let lhs = DMatrix::from_fn(n, n, |r, k| if r == k { z } else { Complex::new(0.0, 0.0) } - self.a[(r, k)]);
        let rhs = self.b.map(|v| Complex::new(v, 0.0));
        match lhs.lu().solve(&rhs) {
            Some(x) => (0..n).map(|k| x[k] * self.c[k]).sum::<Complex<f64>>() + self.d,
            None => Complex::new(f64::NAN, f64::NAN),
        }
    }

    /// The poles, eigenvalues of `A`.
    pub fn poles(&self) -> Vec<Complex<f64>> {
        if self.a.nrows() == 0 {
            return Vec::new();
        }
        crate::math::eigenvalues(self.a.clone())
    }

    /// The largest |z| of the poles: the system is stable below 1.
    pub fn spectral_radius(&self) -> f64 {
        self.poles().iter().map(|z| z.norm()).fold(0.0, |a, b| if b.is_nan() { f64::NAN } else { a.max(b) })
    }

    /// The gain at `z = 1`, `C (I - A)^-1 B + D`; infinite with a pole at 1.
    pub fn dc_gain(&self) -> f64 {
        let g = self.at(Complex::new(1.0, 0.0));
        if g.re.is_finite() { g.re } else { f64::INFINITY }
    }

    /// Unity negative feedback around this loop, `H / (1 + H)` (the loop
    /// strictly proper, `D = 0`, as every sampled plant is).
    pub fn closed(&self) -> StateSpace {
        let n = self.a.nrows();
        let a = DMatrix::from_fn(n, n, |r, k| self.a[(r, k)] - self.b[r] * self.c[k]);
        StateSpace { a, b: self.b.clone(), c: self.c.clone(), d: 0.0, period: self.period }
    }

    /// The response from rest to `u_k = 1`, `samples` samples: `(t_k, y_k)`.
    pub fn step(&self, samples: usize) -> Vec<(f64, f64)> {
        // Two state buffers swapped each sample: a slow loop's step is tens
        // of thousands of samples, and a new vector for each was most of
        // its time. `A x` by gemv into the spare buffer, then `+ b`: the same
        // operations, in the same order, as `&A * &x + &b`.
        let mut x = DVector::zeros(self.a.nrows());
        let mut next = DVector::zeros(self.a.nrows());
        let mut out = Vec::with_capacity(samples);
        for k in 0..samples {
            out.push((k as f64 * self.period, self.c.dot(&x) + self.d));
            next.gemv(1.0, &self.a, &x, 0.0);
            next += &self.b;
            std::mem::swap(&mut x, &mut next);
        }
        out
    }

    /// Samples that cover five time constants of the slowest pole, `5 / (-ln
    /// |z|_max)` (the step then settles to within e^-5 of that mode), at
    /// least `least` and at most `most`; `most` when a pole is on or outside
    /// the circle.
    pub fn settling_samples(&self, least: usize, most: usize) -> usize {
        let rho = self.spectral_radius();
        if rho.is_nan() || rho >= 1.0 {
            return most;
        }
        let tau = if rho > 0.0 { -1.0 / rho.ln() } else { 1.0 };
        ((5.0 * tau).ceil() as usize).clamp(least, most)
    }
}

/// The characteristics of `step`, whose final value is `steady_state`;
/// `None` when that is not finite and non-zero (an unstable loop, or one
/// that does not reach the reference) or the response never rises to 90 %.
pub fn step_info(step: &[(f64, f64)], steady_state: f64) -> Option<StepInfo> {
    if !(steady_state.is_finite() && steady_state != 0.0) || step.is_empty() {
        return None;
    }
    let sign = steady_state.signum();
    let first = |level: f64| step.iter().position(|&(_, y)| sign * (y - level * steady_state) >= 0.0);
    let (lower, upper) = (first(0.1)?, first(0.9)?);
    let outside = step.iter().rposition(|&(_, y)| (y / steady_state - 1.0).abs() >= 0.02);
    let settled = outside.map_or(0, |k| k + 1);
    let settling_time = step.get(settled).map_or(f64::NAN, |p| p.0);
    let y_max = step.iter().map(|&(_, y)| sign * y).fold(f64::NEG_INFINITY, f64::max);
    let excess = y_max.abs() - steady_state.abs();
    let overshoot_percent = if excess > 0.0 { (100.0 * excess / steady_state).abs() } else { 0.0 };
    let (peak_k, peak) = step
        .iter()
        .enumerate()
        .map(|(k, &(_, y))| (k, y.abs()))
        .fold((0, f64::NEG_INFINITY), |best, (k, y)| if y > best.1 { (k, y) } else { best });
    Some(StepInfo {
        rise_time: step[upper].0 - step[lower].0,
        settling_time,
        overshoot_percent,
        peak,
        peak_time: step[peak_k].0,
        steady_state,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `y_{k+1} = a y_k + (1 - a) u_k`: a first-order lag of unit gain; by
    /// hand `y_k = 1 - a^k`, so 10 % is first reached at `k = ceil(ln 0.9 /
    /// ln a)`, 90 % at `ceil(ln 0.1 / ln a)`, and 2 % at `ceil(ln 0.02 / ln a)`.
    #[test]
    fn a_first_order_lag_by_hand() {
        let a = 0.8;
        let sys = StateSpace {
            a: DMatrix::from_element(1, 1, a),
            b: DVector::from_element(1, 1.0 - a),
            c: DVector::from_element(1, 1.0),
            d: 0.0,
            period: 0.01,
        };
        assert!((sys.dc_gain() - 1.0).abs() < 1e-12);
        let step = sys.step(200);
        for (k, &(t, y)) in step.iter().enumerate().take(50) {
            assert!((y - (1.0 - a.powi(k as i32))).abs() < 1e-12 && (t - 0.01 * k as f64).abs() < 1e-15);
        }
        let info = step_info(&step, 1.0).unwrap();
        let k = |f: f64| (f.ln() / a.ln()).ceil();
        assert!((info.rise_time - 0.01 * (k(0.1) - k(0.9))).abs() < 1e-12, "{info:?}");
        // The last sample outside 2 % is k(0.02) - 1, so the settling time is at k(0.02).
        assert!((info.settling_time - 0.01 * k(0.02)).abs() < 1e-12, "{info:?}");
        assert_eq!(info.overshoot_percent, 0.0);
        // Five time constants of -1 / ln 0.8 = 4.48 samples: 23 samples.
        assert_eq!(sys.settling_samples(1, 1000), 23);
        // Fed back around itself as a loop: H / (1 + H) has its pole at a - (1 - a).
        let closed = sys.closed();
        assert!((closed.poles()[0].re - (2.0 * a - 1.0)).abs() < 1e-12);
        assert!((closed.dc_gain() - 0.5).abs() < 1e-12);
    }

    /// An unstable system has no step characteristics and is run for the
    /// longest time asked.
    #[test]
    fn an_unstable_system_has_no_step_info() {
        let sys = StateSpace {
            a: DMatrix::from_element(1, 1, 1.1),
            b: DVector::from_element(1, 1.0),
            c: DVector::from_element(1, 1.0),
            d: 0.0,
            period: 1.0,
        };
        assert!(sys.spectral_radius() > 1.0);
        assert_eq!(sys.settling_samples(10, 500), 500);
        assert!(step_info(&sys.step(10), sys.dc_gain()).is_none());
    }
}
