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
/// Standard gravity [m/s^2].
pub const STANDARD_GRAVITY: f64 = 9.81;

/// Sign of `x` with `sign(0) = +1`, the convention of the valve law
/// (`u >= 0` selects the extending branch).
#[inline]
pub fn sign_nonneg(x: f64) -> f64 {
    if x >= 0.0 { 1.0 } else { -1.0 }
}
