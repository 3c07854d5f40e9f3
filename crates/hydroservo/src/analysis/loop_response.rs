//! One axis's position loop in discrete time, as the simulator runs it:
//! the controller samples `x_p` at `T = 1 / f_s` and its command is held
//! until the next sample.
//!
//! The plant is the axis linearised at rest ([`LinearisedAxis`]),
//! `x' = A x + B u`, discretised exactly for the zero-order hold:
//!
//! ```text
//! x_{k+1} = Phi x_k + Gamma u_k,   exp([[A, B], [0, 0]] T) = [[Phi, Gamma], [0, 1]]
//! G(z) = C (z I - Phi)^-1 Gamma,   z = exp(j w T)
//! ```
//!
//! The law's part is `C(z)`: `K_p` for the linear baseline (its velocity
//! feed-forward acts on the reference only and does not change the loop),
//! and for PID `K_p + K_i T / (1 - z^-1) + K_d (1 - z^-1) / (T_f + T - T_f z^-1)`,
//! the discretisation [`Pid`] runs. The open loop is
//! `L(z) = C(z) G(z)` up to the Nyquist frequency `pi / T`, written as one
//! [`StateSpace`] from the error `e = r - x_p` to `x_p`: the plant's four
//! states and the law's own (the PID's integral `I_{k-1}`, filtered
//! derivative `D_{k-1}` and previous error `e_{k-1}`, each only where its
//! gain is not zero),
//!
//! ```text
//! u_k = C_c s_k + D_c e_k,   s_{k+1} = A_c s_k + B_c e_k
//! A_c = [[1, 0, 0], [0, T_f / (T_f + T), -K_d / (T_f + T)], [0, 0, 0]]
//! B_c = [K_i T, K_d / (T_f + T), 1],   C_c = [1, T_f / (T_f + T), -K_d / (T_f + T)]
//! D_c = K_p + K_i T + K_d / (T_f + T)
//! ```
//!
//! so that the closed loop's poles are the eigenvalues of `A_L - B_L C_L`
//! and the margins ([`margins`](crate::analysis::margins)) and step come
//! from the same four matrices `analysis.json` gives.

use nalgebra::{Complex, DMatrix, DVector, Matrix4, Matrix5, Vector4};

use crate::analysis::state_space::StateSpace;

use crate::control::linearised::LinearisedAxis;
use crate::control::pid::Pid;
use crate::control::{ControlLaw, Controller};

/// The axis sampled with a zero-order hold.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SampledAxis {
    /// Phi.
    pub phi: Matrix4<f64>,
    /// Gamma.
    pub gamma: Vector4<f64>,
    /// Sample period T \[s\].
    pub period: f64,
}

/// The part of a linear law that acts on the measured position.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LoopLaw {
    /// `u = K_p e` (+ reference feed-forward).
    Proportional(f64),
    /// The PID of [`Pid`].
    Pid(Pid),
}

impl LoopLaw {
    /// The loop part of `controller`, when it is linear.
    pub fn of(controller: &Controller) -> Option<Self> {
        match controller {
            Controller::Linear(l) => Some(LoopLaw::Proportional(l.gains.k_p)),
            Controller::Pid(p) => Some(LoopLaw::Pid(*p)),
            _ => None,
        }
    }

    /// `C(z)` at `z` for sample period `t` \[s\].
    pub fn response(&self, z: Complex<f64>, t: f64) -> Complex<f64> {
        match *self {
            LoopLaw::Proportional(k_p) => Complex::new(k_p, 0.0),
            LoopLaw::Pid(p) => {
                let zi = z.inv();
                let one = Complex::new(1.0, 0.0);
                let integral = (one - zi).inv() * (p.k_i * t);
                let derivative =
                    (one - zi) * p.k_d / (Complex::new(p.derivative_filter + t, 0.0) - zi * p.derivative_filter);
                Complex::new(p.k_p, 0.0) + integral + derivative
            }
        }
    }

    /// The law as a discrete state space from `e` to `u` at period `t`
    /// \[s\], `(A_c, B_c, C_c, D_c)`: the states whose gains are zero left out.
    pub fn state_space(&self, t: f64) -> (DMatrix<f64>, DVector<f64>, DVector<f64>, f64) {
        match *self {
            LoopLaw::Proportional(k_p) => (DMatrix::zeros(0, 0), DVector::zeros(0), DVector::zeros(0), k_p),
            LoopLaw::Pid(p) => {
                let (a_full, b_full, c_full) = {
                    let f = p.derivative_filter + t;
                    let a = DMatrix::from_row_slice(
                        3,
                        3,
                        &[1.0, 0.0, 0.0, 0.0, p.derivative_filter / f, -p.k_d / f, 0.0, 0.0, 0.0],
                    );
                    (
                        a,
                        DVector::from_vec(vec![p.k_i * t, p.k_d / f, 1.0]),
                        DVector::from_vec(vec![1.0, p.derivative_filter / f, -p.k_d / f]),
                    )
                };
                let d = p.k_p + p.k_i * t + p.k_d / (p.derivative_filter + t);
                // The integral where K_i acts; the derivative's two states where K_d does.
                let keep: Vec<usize> = [(0, p.k_i != 0.0), (1, p.k_d != 0.0), (2, p.k_d != 0.0)]
                    .iter()
                    .filter_map(|&(k, on)| on.then_some(k))
                    .collect();
                let n = keep.len();
                (
                    DMatrix::from_fn(n, n, |r, k| a_full[(keep[r], keep[k])]),
                    DVector::from_fn(n, |r, _| b_full[keep[r]]),
                    DVector::from_fn(n, |r, _| c_full[keep[r]]),
                    d,
                )
            }
        }
    }

    /// The law's name.
    pub fn name(&self) -> &'static str {
        match self {
            LoopLaw::Proportional(_) => "linear P",
            LoopLaw::Pid(p) => p.name(),
        }
    }
}

impl SampledAxis {
    /// `axis` sampled at `sample_rate` \[Hz\].
    pub fn new(axis: &LinearisedAxis, sample_rate: f64) -> Self {
        let t = 1.0 / sample_rate;
        let (a, b) = axis.state_space();
        let mut m = Matrix5::zeros();
        m.fixed_view_mut::<4, 4>(0, 0).copy_from(&(a * t));
        m.fixed_view_mut::<4, 1>(0, 4).copy_from(&(b * t));
        let e = m.exp();
        SampledAxis {
            phi: e.fixed_view::<4, 4>(0, 0).into_owned(),
            gamma: e.fixed_view::<4, 1>(0, 4).into_owned(),
            period: t,
        }
    }

    /// `x_p / u` at `w` \[rad/s\]: `G(exp(j w T))`.
    pub fn response(&self, w: f64) -> Complex<f64> {
        self.response_at(Complex::from_polar(1.0, w * self.period))
    }

    /// `G(z) = e_1^T (z I - Phi)^-1 Gamma`: the first unknown of
    /// `(z I - Phi) x = Gamma`, by Gaussian elimination with partial
    /// pivoting (the row of largest `|re| + |im|`, as LAPACK's `izamax`
    /// picks it) on the stack. The margins evaluate this at thousands of
    /// frequencies per operating point, and before every run of a linear
    /// or PID law; a general LU of a 4 x 4 complex matrix was most of a
    /// short run's time. NaN where the matrix is singular (`z` a pole).
    pub fn response_at(&self, z: Complex<f64>) -> Complex<f64> {
        let zero = Complex::new(0.0, 0.0);
        let mut m = [[zero; 5]; 4];
        for (r, row) in m.iter_mut().enumerate() {
            for (k, e) in row.iter_mut().take(4).enumerate() {
                *e = if r == k { z - self.phi[(r, k)] } else { Complex::new(-self.phi[(r, k)], 0.0) };
            }
            row[4] = Complex::new(self.gamma[r], 0.0);
        }
        let norm1 = |c: Complex<f64>| c.re.abs() + c.im.abs();
        for col in 0..4 {
            let mut p = col;
            for r in col + 1..4 {
                if norm1(m[r][col]) > norm1(m[p][col]) {
                    p = r;
                }
            }
            if norm1(m[p][col]) == 0.0 {
                return Complex::new(f64::NAN, f64::NAN);
            }
            m.swap(col, p);
            let inverse = m[col][col].inv();
            for r in col + 1..4 {
                let f = m[r][col] * inverse;
                for k in col + 1..5 {
                    let sub = f * m[col][k];
                    m[r][k] -= sub;
                }
            }
        }
        let mut x = [zero; 4];
        for r in (0..4).rev() {
            let mut sum = m[r][4];
            for k in r + 1..4 {
                sum -= m[r][k] * x[k];
            }
            x[r] = sum / m[r][r];
        }
        x[0]
    }

    /// The open loop `L = C(z) G(z)` at `w` \[rad/s\].
    pub fn open_loop(&self, law: &LoopLaw, w: f64) -> Complex<f64> {
        let z = Complex::from_polar(1.0, w * self.period);
        law.response(z, self.period) * self.response_at(z)
    }

    /// The open loop from `e` to `x_p` as one state space: the plant's
    /// states first, then the law's.
    pub fn open_loop_state_space(&self, law: &LoopLaw) -> StateSpace {
        let (ac, bc, cc, dc) = law.state_space(self.period);
        let m = ac.nrows();
        let n = 4 + m;
        let mut a = DMatrix::zeros(n, n);
        let mut b = DVector::zeros(n);
        for r in 0..4 {
            for k in 0..4 {
                a[(r, k)] = self.phi[(r, k)];
            }
            for k in 0..m {
                a[(r, 4 + k)] = self.gamma[r] * cc[k];
            }
            b[r] = self.gamma[r] * dc;
        }
        for r in 0..m {
            for k in 0..m {
                a[(4 + r, 4 + k)] = ac[(r, k)];
            }
            b[4 + r] = bc[r];
        }
        let mut c = DVector::zeros(n);
        c[0] = 1.0;
        StateSpace { a, b, c, d: 0.0, period: self.period }
    }

    /// The plant's undamped resonances: its poles on the unit circle other
    /// than the integrator's `z = 1`, as frequencies \[rad/s\]. At such a
    /// pole `|L|` is infinite, and the Nyquist plot passes through the
    /// critical point's neighbourhood at any gain.
    pub fn undamped_resonances(&self) -> Vec<f64> {
        let a = DMatrix::from_iterator(4, 4, self.phi.iter().copied());
        let mut w: Vec<f64> = crate::math::eigenvalues(a)
            .iter()
            .filter(|z| (z.norm() - 1.0).abs() < 1e-9 && z.im > 1e-9)
            .map(|z| z.arg() / self.period)
            .collect();
        w.sort_by(f64::total_cmp);
        w
    }

    /// The Nyquist frequency pi / T \[rad/s\].
    pub fn nyquist(&self) -> f64 {
        std::f64::consts::PI / self.period
    }

    /// Position response to a unit reference step at `t = 0`, `samples`
    /// samples: the closed loop from rest. A law with `K_d > 0` kicks at the
    /// step, as the simulator's PID does at a reference step during a run.
    /// Returns `(t_k, x_k)`.
    pub fn step_response(&self, law: &LoopLaw, samples: usize) -> Vec<(f64, f64)> {
        self.open_loop_state_space(law).closed().step(samples)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::control::AxisModel;
    use crate::plant::Plant;

    /// The elimination on the stack gives what a general LU solve gives, to
    /// rounding, from far below the resonance to Nyquist and at the
    /// resonance itself; and NaN where `z I - Phi` is singular.
    #[test]
    fn the_response_is_the_lu_solution() {
        let robot = crate::reference::robot();
        let model =
            AxisModel::nominal(robot.actuator(0), crate::reference::supply(), robot.axis_loads(0.0, &[0.125, 0.06])[0]);
        let lin = LinearisedAxis::at(&model, 0.125);
        let axis = SampledAxis::new(&lin, 1000.0);
        let w_h = lin.natural_frequency();
        for w in [1e-3 * w_h, 0.5 * w_h, w_h, 2.0 * w_h, std::f64::consts::PI * 1000.0] {
            let z = Complex::from_polar(1.0, w * axis.period);
            let lhs = Matrix4::from_fn(|r, k| Complex::new(if r == k { 1.0 } else { 0.0 }, 0.0) * z - axis.phi[(r, k)]);
            let lu = lhs.lu().solve(&axis.gamma.map(|g| Complex::new(g, 0.0))).unwrap()[0];
            let ours = axis.response(w);
            assert!((ours - lu).norm() <= 1e-12 * lu.norm(), "w = {w}: {ours} against {lu}");
        }
        // Phi = I: every z = 1 is a pole of all four states.
        let identity = SampledAxis { phi: Matrix4::identity(), gamma: Vector4::new(1.0, 0.0, 0.0, 0.0), period: 1e-3 };
        assert!(identity.response_at(Complex::new(1.0, 0.0)).re.is_nan());
        assert!((identity.response_at(Complex::new(3.0, 0.0)) - Complex::new(0.5, 0.0)).norm() < 1e-15);
    }
}
