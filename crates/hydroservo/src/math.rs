//! Short names for the fixed-size linear algebra used throughout, and the
//! few non-SI units that appear at the edges (bar, L/min, mm).
//!
//! Everything inside the library is SI: m, s, kg, N, Pa, m^3/s.

/// A 2-vector of `f64` (joint angles, torques, one value per cylinder).
pub type Vec2 = nalgebra::Vector2<f64>;
/// A 2×2 matrix of `f64` (the arm's mass matrix).
pub type Mat2 = nalgebra::Matrix2<f64>;
/// A fixed-size state vector of `N` entries; never allocates.
pub type StateVec<const N: usize> = nalgebra::SVector<f64, N>;

/// One bar in pascal.
pub const BAR: f64 = 1.0e5;
/// One litre per minute in m^3/s.
pub const LITRE_PER_MINUTE: f64 = 1.0e-3 / 60.0;
/// One millimetre in metres.
pub const MM: f64 = 1.0e-3;
/// One micrometre in metres.
pub const UM: f64 = 1.0e-6;
/// Standard gravity \[m/s^2\].
pub const STANDARD_GRAVITY: f64 = 9.81;

/// Sign of `x` with `sign(0) = +1`, the convention of the valve law
/// (`u >= 0` selects the extending branch).
#[inline]
pub fn sign_nonneg(x: f64) -> f64 {
    if x >= 0.0 { 1.0 } else { -1.0 }
}

/// The eigenvalues of a square matrix; NaN when it has a non-finite entry
/// or the QR iteration has not converged in 10,000 steps (nalgebra's
/// `complex_eigenvalues` iterates without bound and never returns on such a
/// matrix).
pub fn eigenvalues(m: nalgebra::DMatrix<f64>) -> Vec<nalgebra::Complex<f64>> {
    let n = m.nrows();
    let nan = || vec![nalgebra::Complex::new(f64::NAN, f64::NAN); n];
    if m.iter().any(|x| !x.is_finite()) {
        return nan();
    }
    nalgebra::linalg::Schur::try_new(m, f64::EPSILON, 10_000)
        .map_or_else(nan, |s| s.complex_eigenvalues().iter().copied().collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn eigenvalues_of_known_matrices_and_of_non_finite_ones() {
        // [[0, 1], [-4, 0]]: +-2i.
        let mut l = eigenvalues(nalgebra::DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -4.0, 0.0]));
        l.sort_by(|a, b| a.im.total_cmp(&b.im));
        assert!((l[0].im + 2.0).abs() < 1e-12 && (l[1].im - 2.0).abs() < 1e-12 && l[0].re.abs() < 1e-12);
        // A NaN entry returns at once, as NaN.
        let l = eigenvalues(nalgebra::DMatrix::from_row_slice(2, 2, &[f64::NAN, 1.0, 0.0, 1.0]));
        assert!(l.iter().all(|x| x.re.is_nan()));
    }
}
