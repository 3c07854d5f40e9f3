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
//! `L(z) = C(z) G(z)` up to the Nyquist frequency `pi / T`; the margins are
//! read where `|L| = 1` (gain crossover, phase margin) and where the phase
//! of `L` passes -180 deg (phase crossover, gain margin), or reaches it at
//! Nyquist itself, where `z = -1` and `L` is real (an axis sampled below its
//! resonance); the bandwidth is where the closed loop `L / (1 + L)` falls
//! to -3 dB.

use nalgebra::{Complex, Matrix4, Matrix5, Vector4};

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

    /// The law's name.
    pub fn name(&self) -> &'static str {
        match self {
            LoopLaw::Proportional(_) => "linear P",
            LoopLaw::Pid(p) => p.name(),
        }
    }
}

/// Margins and bandwidth of one loop.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Margins {
    /// Gain margin \[-\] (a factor), infinite without a phase crossover up to Nyquist.
    pub gain_margin: f64,
    /// Phase margin \[deg\], `None` without a gain crossover.
    pub phase_margin_deg: Option<f64>,
    /// Gain crossover frequency \[rad/s\].
    pub gain_crossover: Option<f64>,
    /// Phase crossover frequency \[rad/s\].
    pub phase_crossover: Option<f64>,
    /// Closed-loop -3 dB bandwidth \[rad/s\].
    pub bandwidth: Option<f64>,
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
        let z = Complex::from_polar(1.0, w * self.period);
        let lhs = Matrix4::from_fn(|r, k| Complex::new(if r == k { 1.0 } else { 0.0 }, 0.0) * z - self.phi[(r, k)]);
        let rhs = self.gamma.map(|g| Complex::new(g, 0.0));
        lhs.lu().solve(&rhs).map_or(Complex::new(f64::NAN, f64::NAN), |x| x[0])
    }

    /// The open loop `L = C(z) G(z)` at `w` \[rad/s\].
    pub fn open_loop(&self, law: &LoopLaw, w: f64) -> Complex<f64> {
        law.response(Complex::from_polar(1.0, w * self.period), self.period) * self.response(w)
    }

    /// The Nyquist frequency pi / T \[rad/s\].
    pub fn nyquist(&self) -> f64 {
        std::f64::consts::PI / self.period
    }

    /// Margins and bandwidth of `law` around this axis; `w_low` \[rad/s\] is
    /// where the search starts (well below every crossover).
    pub fn margins(&self, law: &LoopLaw, w_low: f64) -> Margins {
        let points = 4000;
        let w_hi = 0.999 * self.nyquist();
        let grid: Vec<f64> = (0..=points).map(|k| w_low * (w_hi / w_low).powf(k as f64 / points as f64)).collect();
        // Unwrapped phase along the grid.
        let mut phase = Vec::with_capacity(grid.len());
        let mut last = 0.0;
        for (k, &w) in grid.iter().enumerate() {
            let p = self.open_loop(law, w).arg();
            let mut unwrapped = p;
            if k > 0 {
                while unwrapped - last > std::f64::consts::PI {
                    unwrapped -= std::f64::consts::TAU;
                }
                while unwrapped - last < -std::f64::consts::PI {
                    unwrapped += std::f64::consts::TAU;
                }
            }
            phase.push(unwrapped);
            last = unwrapped;
        }
        let magnitude = |w: f64| self.open_loop(law, w).norm();
        let closed = |w: f64| {
            let l = self.open_loop(law, w);
            (l / (l + 1.0)).norm()
        };
        let crossing = |f: &dyn Fn(usize) -> f64| (1..grid.len()).find(|&k| f(k - 1) > 0.0 && f(k) <= 0.0);
        let refine = |lo: f64, hi: f64, f: &dyn Fn(f64) -> f64| {
            let (mut a, mut b) = (lo, hi);
            for _ in 0..100 {
                let m = (a * b).sqrt();
                if f(m) > 0.0 { a = m } else { b = m }
            }
            (a * b).sqrt()
        };
        let gain_crossover =
            crossing(&|k| magnitude(grid[k]) - 1.0).map(|k| refine(grid[k - 1], grid[k], &|w| magnitude(w) - 1.0));
        let phase_at = |w: f64, near: f64| {
            // Unwrap the phase at w against the grid's phase nearby.
            let p = self.open_loop(law, w).arg();
            p + std::f64::consts::TAU * ((near - p) / std::f64::consts::TAU).round()
        };
        let pi = std::f64::consts::PI;
        let phase_crossover = crossing(&|k| phase[k] + pi)
            .map(|k| {
                let near = phase[k];
                refine(grid[k - 1], grid[k], &|w| phase_at(w, near) + pi)
            })
            .or_else(|| {
                // At Nyquist `z = -1` and the loop is real: a loop whose phase
                // reaches -180 deg only there crosses the negative real axis
                // at `z = -1` (an axis sampled below its resonance).
                let l = self.open_loop(law, self.nyquist());
                (l.re < 0.0).then(|| self.nyquist())
            });
        let bandwidth = crossing(&|k| closed(grid[k]) - std::f64::consts::FRAC_1_SQRT_2)
            .map(|k| refine(grid[k - 1], grid[k], &|w| closed(w) - std::f64::consts::FRAC_1_SQRT_2));
        let phase_margin_deg = gain_crossover.map(|w| {
            let k = grid.partition_point(|&g| g < w).min(grid.len() - 1);
            (phase_at(w, phase[k]) + pi).to_degrees()
        });
        Margins {
            gain_margin: phase_crossover.map_or(f64::INFINITY, |w| 1.0 / magnitude(w)),
            phase_margin_deg,
            gain_crossover,
            phase_crossover,
            bandwidth,
        }
    }

    /// Position response to a unit reference step at `t = 0`, `samples`
    /// samples, through the discrete loop `u_k = C(z) (1 - x_k)`; the
    /// feed-forward of a step is zero. Returns `(t_k, x_k)`.
    pub fn step_response(&self, law: &LoopLaw, samples: usize) -> Vec<(f64, f64)> {
        let t = self.period;
        let mut x = Vector4::zeros();
        let (mut integral, mut derivative, mut last) = (0.0, 0.0, 1.0);
        let mut out = Vec::with_capacity(samples);
        for k in 0..samples {
            out.push((k as f64 * t, x[0]));
            let e = 1.0 - x[0];
            let u = match law {
                LoopLaw::Proportional(k_p) => k_p * e,
                LoopLaw::Pid(p) => {
                    integral += p.k_i * e * t;
                    derivative = (p.derivative_filter * derivative + p.k_d * (e - last)) / (p.derivative_filter + t);
                    last = e;
                    p.k_p * e + integral + derivative
                }
            };
            x = self.phi * x + self.gamma * u;
        }
        out
    }
}
