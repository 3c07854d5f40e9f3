//! Levenberg-Marquardt with bounds, for residuals that a simulation makes.
//!
//! Minimises `S(theta) = r(theta)^T r(theta)` (the residuals already
//! weighted) over the box `lo <= theta <= hi`. At each iteration, with the
//! Jacobian `J = dr/dtheta` by forward differences (its columns evaluated
//! in parallel), the step solves Marquardt's scaled normal equations
//!
//! ```text
//! (J^T J + mu diag(J^T J)) delta = -J^T r
//! ```
//!
//! and `theta + delta` is projected onto the box. A step that lowers `S`
//! is taken and `mu` shrinks tenfold; one that does not (or whose
//! simulation fails) is refused and `mu` grows tenfold. The fit ends when
//! a step moves no coordinate by more than `x_tolerance`, when `S` falls
//! by less than `f_tolerance` of itself, or after `max_iterations`.
//!
//! Written here rather than taken from the `levenberg-marquardt` crate:
//! its 0.15 depends on nalgebra 0.34 (this workspace is on 0.35), it has no
//! bounds, and its Jacobian is the caller's, evaluated serially.

use nalgebra::{DMatrix, DVector};
use rayon::prelude::*;

/// When the iteration stops.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Options {
    /// Most Jacobians evaluated.
    pub max_iterations: usize,
    /// A step moving no coordinate by more than this ends the fit.
    pub x_tolerance: f64,
    /// A relative fall of `S` below this ends the fit.
    pub f_tolerance: f64,
    /// Forward-difference step in each coordinate.
    pub difference_step: f64,
}

impl Default for Options {
    fn default() -> Self {
        Options { max_iterations: 50, x_tolerance: 1e-9, f_tolerance: 1e-12, difference_step: 1e-6 }
    }
}

/// The end of a fit.
#[derive(Debug, Clone)]
pub struct Fit {
    /// The parameters at the end.
    pub theta: Vec<f64>,
    /// The residuals there.
    pub residuals: Vec<f64>,
    /// The Jacobian there (rows: residuals, columns: parameters).
    pub jacobian: DMatrix<f64>,
    /// Jacobians evaluated.
    pub iterations: usize,
    /// Residual evaluations, the Jacobians' included.
    pub evaluations: usize,
    /// Whether a tolerance ended it (not the iteration limit or a stuck `mu`).
    pub converged: bool,
}

/// Largest damping before the fit gives up: no step in any direction lowers `S`.
const MAX_DAMPING: f64 = 1e16;

fn cost(r: &[f64]) -> f64 {
    r.iter().map(|x| x * x).sum()
}

/// The Jacobian at `theta` (residuals `r` there) by forward differences,
/// one column per worker. A failed evaluation fails the Jacobian.
pub fn jacobian<E>(
    residuals: &(impl Fn(&[f64]) -> Result<Vec<f64>, E> + Sync),
    theta: &[f64],
    r: &[f64],
    step: f64,
) -> Result<DMatrix<f64>, E>
where
    E: Send,
{
    let columns: Vec<Vec<f64>> = (0..theta.len())
        .into_par_iter()
        .map(|j| {
            let mut t = theta.to_vec();
            t[j] += step;
            let rj = residuals(&t)?;
            Ok(rj.iter().zip(r).map(|(a, b)| (a - b) / step).collect())
        })
        .collect::<Result<_, E>>()?;
    Ok(DMatrix::from_fn(r.len(), theta.len(), |i, j| columns[j][i]))
}

/// Minimises the sum of squares of `residuals` from `theta0` inside
/// `[lo, hi]`; `iteration(k, S)` is told after each Jacobian. The first
/// evaluation's error, or a Jacobian's, is returned; a trial step's error
/// only refuses that step.
pub fn minimise<E>(
    residuals: impl Fn(&[f64]) -> Result<Vec<f64>, E> + Sync,
    theta0: &[f64],
    lo: &[f64],
    hi: &[f64],
    options: &Options,
    mut iteration: impl FnMut(usize, f64),
) -> Result<Fit, E>
where
    E: Send,
{
    let p = theta0.len();
    let mut theta: Vec<f64> = theta0.iter().zip(lo.iter().zip(hi)).map(|(t, (l, h))| t.clamp(*l, *h)).collect();
    let mut r = residuals(&theta)?;
    let mut s = cost(&r);
    let mut evaluations = 1;
    let mut mu = 1e-3;
    let mut converged = false;
    let mut iterations = 0;
    let mut j = jacobian(&residuals, &theta, &r, options.difference_step)?;
    evaluations += p;
    while iterations < options.max_iterations {
        iterations += 1;
        iteration(iterations, s);
        let jt = j.transpose();
        let a = &jt * &j;
        let g = &jt * DVector::from_column_slice(&r);
        let mut stepped = false;
        while mu < MAX_DAMPING {
            let mut m = a.clone();
            for k in 0..p {
                m[(k, k)] += mu * a[(k, k)].max(f64::MIN_POSITIVE);
            }
            let Some(delta) = m.cholesky().map(|c| c.solve(&(-&g))) else {
                mu *= 10.0;
                continue;
            };
            let trial: Vec<f64> = (0..p).map(|k| (theta[k] + delta[k]).clamp(lo[k], hi[k])).collect();
            let moved = trial.iter().zip(&theta).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
            evaluations += 1;
            match residuals(&trial) {
                Ok(rt) if cost(&rt) < s => {
                    let st = cost(&rt);
                    let fall = (s - st) / s.max(f64::MIN_POSITIVE);
                    theta = trial;
                    r = rt;
                    s = st;
                    mu = (mu / 10.0).max(1e-12);
                    stepped = true;
                    if moved <= options.x_tolerance || fall <= options.f_tolerance {
                        converged = true;
                    }
                    break;
                }
                _ => {
                    if moved <= options.x_tolerance {
                        // Even the smallest step changes nothing: a minimum.
                        converged = true;
                        break;
                    }
                    mu *= 10.0;
                }
            }
        }
        if !stepped || converged {
            converged = converged || s == 0.0;
            break;
        }
        j = jacobian(&residuals, &theta, &r, options.difference_step)?;
        evaluations += p;
    }
    if iterations == 0 {
        iteration(0, s);
    }
    Ok(Fit { theta, residuals: r, jacobian: j, iterations, evaluations, converged })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Rosenbrock's valley as residuals: the minimum (1, 1) from (-1.2, 1).
    #[test]
    fn finds_rosenbrocks_minimum() {
        let r = |t: &[f64]| Ok::<_, ()>(vec![10.0 * (t[1] - t[0] * t[0]), 1.0 - t[0]]);
        let fit = minimise(r, &[-1.2, 1.0], &[-5.0, -5.0], &[5.0, 5.0], &Options::default(), |_, _| {}).unwrap();
        assert!(fit.converged);
        assert!((fit.theta[0] - 1.0).abs() < 1e-6 && (fit.theta[1] - 1.0).abs() < 1e-6, "{:?}", fit.theta);
    }

    /// A bound that excludes the minimum holds, and the fit ends on it.
    #[test]
    fn bounds_hold() {
        let r = |t: &[f64]| Ok::<_, ()>(vec![t[0] - 3.0, t[1] + 1.0]);
        let fit = minimise(r, &[0.0, 0.0], &[-1.0, -0.5], &[2.0, 1.0], &Options::default(), |_, _| {}).unwrap();
        assert_eq!(fit.theta, vec![2.0, -0.5]);
    }

    /// The forward-difference Jacobian of a linear map is its matrix.
    #[test]
    fn the_jacobian_of_a_linear_map_is_its_matrix() {
        let r = |t: &[f64]| Ok::<_, ()>(vec![2.0 * t[0] - t[1], 3.0 * t[1]]);
        let j = jacobian(&r, &[0.5, 0.25], &r(&[0.5, 0.25]).unwrap(), 1e-6).unwrap();
        let expected = DMatrix::from_row_slice(2, 2, &[2.0, -1.0, 0.0, 3.0]);
        assert!((j - expected).abs().max() < 1e-8);
    }
}
