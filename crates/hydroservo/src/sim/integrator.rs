//! Integration of the plant between two control samples, with the valve
//! commands held (zero-order hold).
//!
//! Two methods:
//! - [`Integrator::Rk4`]: classical fourth-order Runge-Kutta with a fixed
//!   number of substeps per sample; reproducible cost, fourth-order
//!   convergence.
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

impl Integrator {
    /// Checks the method's parameter: at least one RK4 step per sample, a
    /// relative tolerance in (0, 1).
    pub fn validate(&self) -> Result<(), SimError> {
        match *self {
            Integrator::Rk4 { substeps: 0 } => Err(SimError::invalid("substeps", 0, ">= 1")),
            Integrator::Rk4 { .. } => Ok(()),
            Integrator::Dopri5 { rtol } if !(rtol > 0.0 && rtol < 1.0) => {
                Err(SimError::invalid("rtol", rtol, "in (0, 1)"))
            }
            Integrator::Dopri5 { .. } => Ok(()),
        }
    }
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

/// Advances a plant's state from sample to sample.
pub struct Stepper<const N: usize> {
    method: Method<N>,
    /// Right-hand-side evaluations so far.
    pub evaluations: usize,
}

enum Method<const N: usize> {
    Rk4 { substeps: usize },
    Dopri5 { solver: Box<Dopri5Solver<N>>, h: f64 },
}

impl<const N: usize> Stepper<N> {
    /// A stepper for `integrator`; `scales` are the typical magnitudes of the
    /// states (for the adaptive method's absolute tolerances).
    pub fn new(integrator: Integrator, scales: [f64; N]) -> Self {
        let method = match integrator {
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
            Method::Rk4 { substeps } => {
                let h = (t1 - t0) / *substeps as f64;
                let mut y = *x;
                for i in 0..*substeps {
                    y = rk4_step(plant, t0 + i as f64 * h, &y, u, h);
                }
                self.evaluations += 4 * *substeps;
                Ok(y)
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
