//! What the data say about the estimates: covariance, intervals,
//! correlations, and the parameters the experiment cannot identify.
//!
//! With `J` the weighted residuals' Jacobian in the log-scale coordinates
//! `theta = ln(p / p_0)` at the optimum, `r` the weighted residuals, `n`
//! residuals and `q` free values (the fitted keys, the start corrections and the eliminated
//! segment offsets):
//!
//! ```text
//! s^2 = r^T r / (n - q)                 (residual variance; 1 when the weights are the noise)
//! C   = s^2 (J^T J)^-1                  (covariance of theta)
//! se(p_i)   = p_i sqrt(C_ii)            (first order: dp = p dtheta)
//! ci95(p_i) = p_i exp(+-1.96 sqrt(C_ii))
//! rho_ij    = C_ij / sqrt(C_ii C_jj)
//! ```
//!
//! The interval is symmetric in `ln p`, so it stays positive. A parameter
//! is reported as not identifiable from this experiment when the
//! information matrix `J^T J` is near-singular along it (its eigenvalue
//! under `1e-10` of the largest, the parameter taking part in that
//! direction), when it is correlated above 0.95 with another, or when its
//! 95 % interval spans more than a factor of 2 either side.

use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};

/// Two-sided 95 % quantile of the normal distribution.
pub const Z95: f64 = 1.959_963_984_540_054;

/// Correlation above which two parameters are not told apart.
pub const MAX_CORRELATION: f64 = 0.95;

/// Eigenvalue of `J^T J`, relative to the largest, below which its direction is not identified.
pub const MIN_RELATIVE_EIGENVALUE: f64 = 1e-10;

/// Largest `1.96 sqrt(C_ii)` (a factor `e^x` either side) of an identified parameter.
pub const MAX_LOG_HALF_WIDTH: f64 = std::f64::consts::LN_2;

/// Smallest component of a near-null direction that implicates a parameter.
const NULL_COMPONENT: f64 = 0.1;

/// A parameter the experiment does not identify, and why.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Finding {
    /// The key.
    pub key: String,
    /// Its place among the fitted values.
    #[serde(skip)]
    pub index: usize,
    /// Why, in words.
    pub reason: String,
}

/// The covariance of the log-scale estimates and what follows from it.
#[derive(Debug, Clone, PartialEq)]
pub struct Uncertainty {
    /// `sqrt(C_ii)`, per parameter (infinite where `J^T J` is singular).
    pub log_std: Vec<f64>,
    /// `rho_ij`.
    pub correlation: Vec<Vec<f64>>,
    /// `s^2`.
    pub residual_variance: f64,
    /// The parameters not identified, each with its reason.
    pub findings: Vec<Finding>,
}

impl Uncertainty {
    /// The first `p` parameters' part: their marginal deviations and
    /// correlations, and the findings about them.
    pub fn of_first(self, p: usize) -> Uncertainty {
        let n = self.log_std.len();
        let names_p = p.min(n);
        Uncertainty {
            log_std: self.log_std[..names_p].to_vec(),
            correlation: self.correlation.iter().take(names_p).map(|row| row[..names_p].to_vec()).collect(),
            residual_variance: self.residual_variance,
            findings: self.findings.into_iter().filter(|f| f.index < names_p).collect(),
        }
    }
}

/// The uncertainty of the estimates of `keys` from the Jacobian `j` and
/// the residuals `r` at the optimum, `eliminated` free values besides the keys.
pub fn uncertainty(keys: &[String], j: &DMatrix<f64>, r: &[f64], eliminated: usize) -> Uncertainty {
    let p = keys.len();
    let dof = r.len().saturating_sub(p + eliminated).max(1);
    let s2 = r.iter().map(|x| x * x).sum::<f64>() / dof as f64;
    let info = j.transpose() * j;
    let mut findings = Vec::new();
    let eig = info.clone().symmetric_eigen();
    let largest = eig.eigenvalues.iter().cloned().fold(0.0, f64::max);
    for (k, &lambda) in eig.eigenvalues.iter().enumerate() {
        if lambda <= MIN_RELATIVE_EIGENVALUE * largest {
            let v = eig.eigenvectors.column(k);
            let involved: Vec<&str> =
                (0..p).filter(|&i| v[i].abs() >= NULL_COMPONENT).map(|i| keys[i].as_str()).collect();
            for &i in &(0..p).filter(|&i| v[i].abs() >= NULL_COMPONENT).collect::<Vec<_>>() {
                findings.push(Finding {
                    key: keys[i].clone(),
                    index: i,
                    reason: format!(
                        "the information matrix is near-singular (eigenvalue {:.3e} of the largest) along a direction of {}: the log does not tell these values apart",
                        lambda / largest.max(f64::MIN_POSITIVE),
                        involved.join(", ")
                    ),
                });
            }
        }
    }
    let cov = info.clone().try_inverse().map(|inv| inv * s2);
    let (log_std, correlation) = match &cov {
        Some(c) => {
            let sd: Vec<f64> = (0..p).map(|i| c[(i, i)].max(0.0).sqrt()).collect();
            let rho = (0..p).map(|i| (0..p).map(|k| c[(i, k)] / (sd[i] * sd[k])).collect()).collect();
            (sd, rho)
        }
        None => (vec![f64::INFINITY; p], vec![vec![f64::NAN; p]; p]),
    };
    for i in 0..p {
        for k in 0..p {
            let rho: f64 = correlation[i][k];
            if i != k && rho.abs() > MAX_CORRELATION {
                findings.push(Finding {
                    key: keys[i].clone(),
                    index: i,
                    reason: format!(
                        "correlated {rho:.3} with {}: the log fixes a combination of the two, not each",
                        keys[k]
                    ),
                });
            }
        }
        let half = Z95 * log_std[i];
        if half > MAX_LOG_HALF_WIDTH && half.is_finite() {
            findings.push(Finding {
                key: keys[i].clone(),
                index: i,
                reason: format!(
                    "its 95 % interval spans a factor {:.3} either side of the estimate: the log hardly depends on it",
                    half.exp()
                ),
            });
        }
    }
    Uncertainty { log_std, correlation, residual_variance: s2, findings }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Independent parameters with unit-variance residuals: `C = (J^T J)^-1`
    /// exactly, no correlation; a column of zeros is reported as not identified.
    #[test]
    fn covariance_of_a_known_design() {
        let keys = vec!["a".to_string(), "b".to_string()];
        let j = DMatrix::from_row_slice(4, 2, &[2.0, 0.0, 0.0, 1.0, 2.0, 0.0, 0.0, 1.0]);
        let r = [1.0, -1.0, 1.0, -1.0];
        let u = uncertainty(&keys, &j, &r, 0);
        assert_eq!(u.residual_variance, 2.0);
        assert!((u.log_std[0] - (2.0f64 / 8.0).sqrt()).abs() < 1e-12);
        assert!((u.log_std[1] - 1.0).abs() < 1e-12);
        assert!(u.correlation[0][1].abs() < 1e-12);
        assert!(u.findings.iter().any(|f| f.key == "b" && f.reason.contains("factor")), "{:?}", u.findings);
        let flat = DMatrix::from_row_slice(3, 2, &[1.0, 0.0, 1.0, 0.0, 1.0, 0.0]);
        let u = uncertainty(&keys, &flat, &[0.1, 0.1, 0.1], 0);
        assert!(u.findings.iter().any(|f| f.key == "b" && f.reason.contains("near-singular")), "{:?}", u.findings);
        assert!(!u.findings.iter().any(|f| f.key == "a"), "{:?}", u.findings);
    }

    /// Two columns almost alike: correlated, both reported.
    #[test]
    fn correlated_parameters_are_reported() {
        let keys = vec!["a".to_string(), "b".to_string()];
        let j = DMatrix::from_row_slice(3, 2, &[1.0, 1.01, 1.0, 0.99, 1.0, 1.0]);
        let u = uncertainty(&keys, &j, &[1e-3, -1e-3, 1e-3], 0);
        assert!(u.correlation[0][1] < -0.95, "{:?}", u.correlation);
        assert!(u.findings.iter().any(|f| f.key == "a" && f.reason.contains("correlated")));
        assert!(u.findings.iter().any(|f| f.key == "b" && f.reason.contains("correlated")));
    }
}
