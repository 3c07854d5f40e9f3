//! Integration of the plant between two control samples, with the valve
//! commands held (zero-order hold).
//!
//! Five methods, four of them explicit with a fixed number of substeps per
//! sample (reproducible cost) and one adaptive:
//! - [`Integrator::Heun`]: the explicit trapezoidal rule, two evaluations
//!   per step, second order: `k1 = f(t, x)`, `k2 = f(t + h, x + h k1)`,
//!   `x + h (k1 + k2) / 2`. Stable on a real mode for `|lambda| h <= 2`; on
//!   an undamped oscillation it gains `(omega h)^4 / 8` of amplitude per
//!   step, which a hydraulic mode's own damping outweighs by orders of
//!   magnitude at the steps it is used with.
//! - [`Integrator::Ssprk3`]: the strong-stability-preserving three-stage
//!   third-order method of Shu and Osher, three evaluations per step:
//!   `x1 = x + h f(t, x)`, `x2 = 3/4 x + 1/4 (x1 + h f(t + h, x1))`,
//!   `x + ... = 1/3 x + 2/3 (x2 + h f(t + h/2, x2))`. Stable on the
//!   imaginary axis up to `omega h = sqrt(3)`, on the real one to 2.51.
//! - [`Integrator::Ab3`]: the third-order Adams-Bashforth method, one
//!   evaluation per step once it has a history:
//!   `x_{n+1} = x_n + h (23 f_n - 16 f_{n-1} + 5 f_{n-2}) / 12`. The
//!   command is held within a sample and jumps at the next, so the history
//!   never reaches across a sample: each sample starts afresh with two
//!   SSPRK3 steps, whose first stages are the history's first two values
//!   (`6 + (n - 2)` evaluations for `n >= 2` steps, 14 for 10 against
//!   SSPRK3's 30). Its region is small, stable on a real mode for
//!   `|lambda| h <= 6/11` and on the imaginary axis to about 0.72, and its
//!   error constant is 3/8 (SSPRK3's 1/24), so it pays where the step is
//!   short for accuracy or for the input's own time scale rather than for
//!   the plant's fastest mode.
//! - [`Integrator::Rk4`]: classical fourth-order Runge-Kutta, four
//!   evaluations per step, fourth-order convergence.
//! - [`Integrator::Dopri5`]: the Dormand-Prince 5(4) pair of the
//!   `differential-equations` crate with error control. The absolute
//!   tolerance of each state is `rtol` times its typical magnitude
//!   ([`Plant::state_scales`]), so positions (0.1 m) and pressures (1e7 Pa)
//!   are held to the same relative accuracy. The solver is re-initialised at
//!   each sample (the held input changes there, so the first stage must be
//!   re-evaluated) with the step size it had reached, and the last step of
//!   each interval is shortened to land exactly on the sample time.
//!
//! Both advance a fixed-size state in place: no allocation per sample.

use differential_equations::methods::{DormandPrince, ExplicitRungeKutta, Ordinary};
use differential_equations::ode::{ODE, OrdinaryNumericalMethod};

use crate::error::SimError;
use crate::math::StateVec;
use crate::plant::Plant;

/// How the plant is integrated between control samples.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Integrator {
    /// Fixed-step Heun (explicit trapezoid) with `substeps` steps per sample.
    Heun {
        /// Steps per sample, >= 1.
        substeps: usize,
    },
    /// Fixed-step SSPRK3 (Shu-Osher) with `substeps` steps per sample.
    Ssprk3 {
        /// Steps per sample, >= 1.
        substeps: usize,
    },
    /// Fixed-step AB3 with `substeps` steps per sample, started afresh at
    /// each sample by two SSPRK3 steps.
    Ab3 {
        /// Steps per sample, >= 1.
        substeps: usize,
    },
    /// Fixed-step RK4 with `substeps` steps per control sample.
    Rk4 {
        /// Steps per sample, >= 1.
        substeps: usize,
    },
    /// Adaptive Dormand-Prince 5(4).
    Dopri5 {
        /// Relative tolerance, in (0, 1); absolute tolerances follow from it.
        rtol: f64,
    },
}

/// Steps per sample beyond which the adaptive method is declared stuck.
const MAX_ADAPTIVE_STEPS_PER_SAMPLE: usize = 100_000;

/// One RK4 step of length `h` from `(t, x)` with the command held.
#[inline]
pub fn rk4_step<P, const N: usize, const A: usize>(
    plant: &P,
    t: f64,
    x: &StateVec<N>,
    u: &[f64; A],
    h: f64,
) -> StateVec<N>
where
    P: Plant<N, A>,
{
    let k1 = plant.derivatives(t, x, u);
    let k2 = plant.derivatives(t + 0.5 * h, &(x + k1 * (0.5 * h)), u);
    let k3 = plant.derivatives(t + 0.5 * h, &(x + k2 * (0.5 * h)), u);
    let k4 = plant.derivatives(t + h, &(x + k3 * h), u);
    x + (k1 + (k2 + k3) * 2.0 + k4) * (h / 6.0)
}

/// One Heun step of length `h` from `(t, x)` with the command held.
#[inline]
pub fn heun_step<P, const N: usize, const A: usize>(
    plant: &P,
    t: f64,
    x: &StateVec<N>,
    u: &[f64; A],
    h: f64,
) -> StateVec<N>
where
    P: Plant<N, A>,
{
    let k1 = plant.derivatives(t, x, u);
    let k2 = plant.derivatives(t + h, &(x + k1 * h), u);
    x + (k1 + k2) * (0.5 * h)
}

/// One SSPRK3 step of length `h` from `(t, x)` with the command held, in
/// the Shu-Osher form (each stage a convex combination of Euler steps).
#[inline]
pub fn ssprk3_step<P, const N: usize, const A: usize>(
    plant: &P,
    t: f64,
    x: &StateVec<N>,
    u: &[f64; A],
    h: f64,
) -> StateVec<N>
where
    P: Plant<N, A>,
{
    ssprk3_from(plant, t, x, &plant.derivatives(t, x, u), u, h)
}

/// The SSPRK3 step of [`ssprk3_step`] with its first stage `f = f(t, x)`
/// given: the two evaluations after it.
#[inline(always)]
fn ssprk3_from<P, const N: usize, const A: usize>(
    plant: &P,
    t: f64,
    x: &StateVec<N>,
    f: &StateVec<N>,
    u: &[f64; A],
    h: f64,
) -> StateVec<N>
where
    P: Plant<N, A>,
{
    let x1 = x + f * h;
    let x2 = x * 0.75 + (x1 + plant.derivatives(t + h, &x1, u) * h) * 0.25;
    x * (1.0 / 3.0) + (x2 + plant.derivatives(t + 0.5 * h, &x2, u) * h) * (2.0 / 3.0)
}

impl Integrator {
    /// Right-hand-side evaluations per sample of a fixed-step method (the
    /// cost), `None` for the adaptive one.
    pub fn evaluations_per_sample(&self) -> Option<usize> {
        let substeps = self.substeps()?;
        Some(match self {
            Integrator::Heun { .. } => 2 * substeps,
            Integrator::Ssprk3 { .. } => 3 * substeps,
            Integrator::Ab3 { .. } => ab3_evaluations(substeps),
            _ => 4 * substeps,
        })
    }

    /// Steps per sample of a fixed-step method, `None` for the adaptive one.
    pub fn substeps(&self) -> Option<usize> {
        match *self {
            Integrator::Heun { substeps }
            | Integrator::Ssprk3 { substeps }
            | Integrator::Ab3 { substeps }
            | Integrator::Rk4 { substeps } => Some(substeps),
            Integrator::Dopri5 { .. } => None,
        }
    }

    /// The same fixed-step method with `substeps` steps per sample, `None`
    /// for the adaptive one.
    pub fn with_substeps(&self, substeps: usize) -> Option<Integrator> {
        match self {
            Integrator::Heun { .. } => Some(Integrator::Heun { substeps }),
            Integrator::Ssprk3 { .. } => Some(Integrator::Ssprk3 { substeps }),
            Integrator::Ab3 { .. } => Some(Integrator::Ab3 { substeps }),
            Integrator::Rk4 { .. } => Some(Integrator::Rk4 { substeps }),
            Integrator::Dopri5 { .. } => None,
        }
    }

    /// The growth per step of a fixed-step method on the linear mode
    /// `x' = lambda x` with `z = lambda h`; the step is stable on the mode
    /// when it is at most 1. `None` for the adaptive method.
    /// - The Runge-Kutta methods: `|R(z)|`, the stability polynomial
    ///   `R(z) = sum_{j <= s} z^j / j!` of an explicit `s`-stage method of
    ///   order `s` (all three are).
    /// - AB3: the larger of its start's (SSPRK3's `|R(z)|`) and the largest
    ///   root modulus of its recurrence, `r^3 - (1 + 23 z/12) r^2 + 4 z/3 r
    ///   - 5 z/12` (see [`ab3_growth`]).
    pub fn amplification(&self, z: nalgebra::Complex<f64>) -> Option<f64> {
        let stages = match self {
            Integrator::Heun { .. } => 2,
            Integrator::Ssprk3 { .. } | Integrator::Ab3 { .. } => 3,
            Integrator::Rk4 { .. } => 4,
            Integrator::Dopri5 { .. } => return None,
        };
        let (mut term, mut sum) = (nalgebra::Complex::new(1.0, 0.0), nalgebra::Complex::new(1.0, 0.0));
        for j in 1..=stages {
            term = term * z / j as f64;
            sum += term;
        }
        Some(match self {
            Integrator::Ab3 { .. } => sum.norm().max(ab3_growth(z)),
            _ => sum.norm(),
        })
    }

    /// The method's name as the scenario file spells it.
    pub fn name(&self) -> &'static str {
        match self {
            Integrator::Heun { .. } => "heun",
            Integrator::Ssprk3 { .. } => "ssprk3",
            Integrator::Ab3 { .. } => "ab3",
            Integrator::Rk4 { .. } => "rk4",
            Integrator::Dopri5 { .. } => "dopri5",
        }
    }

    /// Checks the method's parameter: at least one step per sample, a
    /// relative tolerance in (0, 1).
    pub fn validate(&self) -> Result<(), SimError> {
        match *self {
            _ if self.substeps() == Some(0) => Err(SimError::invalid("substeps", 0, ">= 1")),
            Integrator::Dopri5 { rtol } if !(rtol > 0.0 && rtol < 1.0) => {
                Err(SimError::invalid("rtol", rtol, "in (0, 1)"))
            }
            _ => Ok(()),
        }
    }
}

/// Evaluations per sample of AB3 with `substeps` steps: three for each of
/// the (at most two) SSPRK3 steps that start it, one for each step after.
pub fn ab3_evaluations(substeps: usize) -> usize {
    let start = substeps.min(2);
    3 * start + (substeps - start)
}

/// The largest modulus of the roots of AB3's characteristic polynomial
/// `r^3 - (1 + 23 z/12) r^2 + 4 z/3 r - 5 z/12` on `x' = lambda x`,
/// `z = lambda h`: how much the recurrence grows per step once its start
/// has died out; 1 at `z = 0` (the roots 1, 0, 0) and at `z = -6/11`
/// (the root -1). The three roots come from the Durand-Kerner
/// (Weierstrass) iteration from the usual starting points `(0.4 + 0.9i)^k`;
/// a cubic needs a few tens of its sweeps, and it makes 100 (the tests
/// check the roots by hand and along the region's boundary locus).
pub fn ab3_growth(z: nalgebra::Complex<f64>) -> f64 {
    use nalgebra::Complex;
    let one = Complex::new(1.0, 0.0);
    let (c2, c1, c0) = (one + z * (23.0 / 12.0), z * (4.0 / 3.0), z * (5.0 / 12.0));
    let p = |r: Complex<f64>| ((r - c2) * r + c1) * r - c0;
    let seed = Complex::new(0.4, 0.9);
    let mut roots = [one, seed, seed * seed];
    for _ in 0..100 {
        for i in 0..3 {
            let d = (0..3).filter(|&j| j != i).fold(one, |d, j| d * (roots[i] - roots[j]));
            if d != Complex::new(0.0, 0.0) {
                roots[i] -= p(roots[i]) / d;
            }
        }
    }
    roots.iter().map(|r| r.norm()).fold(0.0, f64::max)
}

/// `substeps` AB3 steps from `x` at `t0` to `t1`: the first two by SSPRK3
/// ([`ssprk3_step`]), whose first stages are kept as the history
/// `f_{n-1}`, `f_{n-2}`; each step after costs one evaluation, `f_n` at
/// its own start (computed from `t0`, as in [`fixed_steps`]).
#[inline]
fn ab3_steps<P, const N: usize, const A: usize>(
    plant: &P,
    substeps: usize,
    t0: f64,
    t1: f64,
    x: &StateVec<N>,
    u: &[f64; A],
) -> StateVec<N>
where
    P: Plant<N, A>,
{
    let h = (t1 - t0) / substeps as f64;
    let mut y = *x;
    let (mut f_2, mut f_1) = (StateVec::<N>::zeros(), StateVec::<N>::zeros());
    for i in 0..substeps {
        let t = t0 + i as f64 * h;
        let f = plant.derivatives(t, &y, u);
        if i < 2 {
            y = ssprk3_from(plant, t, &y, &f, u, h);
        } else {
            y += (f * 23.0 - f_1 * 16.0 + f_2 * 5.0) * (h / 12.0);
        }
        (f_2, f_1) = (f_1, f);
    }
    y
}

/// The plant with its command frozen: the ODE the adaptive solver sees.
struct Held<'a, P, const A: usize> {
    plant: &'a P,
    u: [f64; A],
}

impl<P, const N: usize, const A: usize> ODE<f64, StateVec<N>> for Held<'_, P, A>
where
    P: Plant<N, A>,
{
    #[inline]
    fn diff(&self, t: f64, y: &StateVec<N>, dydt: &mut StateVec<N>) {
        *dydt = self.plant.derivatives(t, y, &self.u);
    }
}

type Dopri5Solver<const N: usize> = ExplicitRungeKutta<Ordinary, DormandPrince, f64, StateVec<N>, 5, 7, 7>;

/// `substeps` equal steps of `step` from `x` at `t0` to `t1`; the step's
/// start time is computed from `t0` each time, not accumulated, so that it
/// does not drift.
#[inline]
fn fixed_steps<const N: usize>(
    substeps: usize,
    t0: f64,
    t1: f64,
    x: &StateVec<N>,
    step: impl Fn(f64, &StateVec<N>, f64) -> StateVec<N>,
) -> StateVec<N> {
    let h = (t1 - t0) / substeps as f64;
    let mut y = *x;
    for i in 0..substeps {
        y = step(t0 + i as f64 * h, &y, h);
    }
    y
}

/// Advances a plant's state from sample to sample.
pub struct Stepper<const N: usize> {
    method: Method<N>,
    /// Right-hand-side evaluations so far.
    pub evaluations: usize,
}

enum Method<const N: usize> {
    Heun { substeps: usize },
    Ssprk3 { substeps: usize },
    Ab3 { substeps: usize },
    Rk4 { substeps: usize },
    Dopri5 { solver: Box<Dopri5Solver<N>>, h: f64 },
}

impl<const N: usize> Stepper<N> {
    /// A stepper for `integrator`; `scales` are the typical magnitudes of the
    /// states (for the adaptive method's absolute tolerances).
    pub fn new(integrator: Integrator, scales: [f64; N]) -> Self {
        let method = match integrator {
            Integrator::Heun { substeps } => Method::Heun { substeps: substeps.max(1) },
            Integrator::Ssprk3 { substeps } => Method::Ssprk3 { substeps: substeps.max(1) },
            Integrator::Ab3 { substeps } => Method::Ab3 { substeps: substeps.max(1) },
            Integrator::Rk4 { substeps } => Method::Rk4 { substeps: substeps.max(1) },
            Integrator::Dopri5 { rtol } => {
                let atol: Vec<f64> = scales.iter().map(|s| rtol * s).collect();
                let mut solver = Dopri5Solver::<N>::dopri5().rtol(rtol).atol(atol);
                // The step counter is not reset by `init`; our own limit applies per sample.
                solver.max_steps = usize::MAX;
                Method::Dopri5 { solver: Box::new(solver), h: 0.0 }
            }
        };
        Stepper { method, evaluations: 0 }
    }

    /// The state at `t1` from `x` at `t0` with commands `u` held.
    pub fn advance<P, const A: usize>(
        &mut self,
        plant: &P,
        t0: f64,
        t1: f64,
        x: &StateVec<N>,
        u: &[f64; A],
    ) -> Result<StateVec<N>, SimError>
    where
        P: Plant<N, A>,
    {
        match &mut self.method {
            Method::Heun { substeps } => {
                self.evaluations += 2 * *substeps;
                Ok(fixed_steps(*substeps, t0, t1, x, |t, y, h| heun_step(plant, t, y, u, h)))
            }
            Method::Ssprk3 { substeps } => {
                self.evaluations += 3 * *substeps;
                Ok(fixed_steps(*substeps, t0, t1, x, |t, y, h| ssprk3_step(plant, t, y, u, h)))
            }
            Method::Ab3 { substeps } => {
                self.evaluations += ab3_evaluations(*substeps);
                Ok(ab3_steps(plant, *substeps, t0, t1, x, u))
            }
            Method::Rk4 { substeps } => {
                self.evaluations += 4 * *substeps;
                Ok(fixed_steps(*substeps, t0, t1, x, |t, y, h| rk4_step(plant, t, y, u, h)))
            }
            Method::Dopri5 { solver, h } => {
                let ode = Held { plant, u: *u };
                let span = t1 - t0;
                // 0 lets the solver choose the first step itself.
                solver.h0 = if *h > 0.0 { h.min(span) } else { 0.0 };
                let fail = |t: f64, e: &dyn std::fmt::Debug| SimError::Integrator { t_s: t, reason: format!("{e:?}") };
                let evals = solver.init(&ode, t0, t1, x).map_err(|e| fail(t0, &e))?;
                self.evaluations += evals.function;
                // Landing within this fraction of the interval counts as on the sample.
                let eps = 1e-12 * span;
                for _ in 0..MAX_ADAPTIVE_STEPS_PER_SAMPLE {
                    let t = solver.t();
                    if t1 - t <= eps {
                        let natural = solver.h();
                        *h = if natural > 0.0 { natural.max(*h) } else { *h };
                        return Ok(*solver.y());
                    }
                    let proposal = solver.h();
                    if t + proposal > t1 {
                        solver.set_h(t1 - t);
                    } else {
                        *h = proposal;
                    }
                    let evals = solver.step(&ode).map_err(|e| fail(t, &e))?;
                    self.evaluations += evals.function;
                    if !solver.y().iter().all(|v| v.is_finite()) {
                        // The caller names the variable; hand the state over.
                        return Ok(*solver.y());
                    }
                }
                Err(SimError::Integrator {
                    t_s: solver.t(),
                    reason: format!("more than {MAX_ADAPTIVE_STEPS_PER_SAMPLE} steps in one sample interval"),
                })
            }
        }
    }
}
