//! Stability of one sampled position loop `L(z) = C(z) G(z)`
//! ([`loop_response`](crate::analysis::loop_response)): margins, bandwidth
//! and the closed loop's poles, defined as a control engineer (and
//! python-control's `stability_margins`) defines them:
//!
//! ```text
//! gain crossover w_gc:   |L(exp(j w T))| = 1     PM = 180 + arg L, in (-180, 180] deg
//! phase crossover w_pc:  Im L = 0, Re L < 0      GM = 1 / |L|
//! bandwidth w_bw:        |T| = |T(1)| 10^(-3/20),   T = L / (1 + L)
//! stable:                every pole of T inside |z| < 1
//! ```
//!
//! Every crossing up to Nyquist is found (a log grid of 4000 frequencies,
//! then bisection); where there are several, the margin reported is the
//! worst: the phase margin nearest 0, the gain margin nearest 1 in ratio
//! (`|ln GM|` least). The phase crossover is found where `Im L` changes sign
//! with `Re L < 0`, so no unwrapping of the phase can slip by 360 deg at a
//! sharp resonance. At Nyquist `z = -1` and `L` is real: a loop whose phase
//! reaches -180 deg only there crosses the negative real axis there (an
//! axis sampled below its resonance).
//!
//! **An undamped resonance** (a plant pole on the unit circle: no friction,
//! no leakage) makes `|L|` infinite at its frequency, and the Nyquist plot
//! sweeps a half circle of infinite radius there: it passes the critical
//! point at any gain, so the gain margin is 1 at that frequency, reported
//! as such rather than read from a crossing next to the pole.
//!
//! **Stability** is read from the closed loop's poles, the eigenvalues of
//! `A_L - B_L C_L`, not from the margins, which a loop with several
//! crossings can pass while its closed loop is unstable. A mode neither the
//! valve nor the position reaches (the mean chamber pressure of an
//! equal-area cylinder whose oil leaks only across the piston) is a pole at
//! `z = 1` for any gain; such poles, as many as the plant has at `z = 1`
//! beyond its position integrator, are left out of the test.

use nalgebra::Complex;

use crate::analysis::loop_response::{LoopLaw, SampledAxis};
use crate::analysis::state_space::StateSpace;

/// Frequencies of the search grid, log-spaced from `w_low` to 0.999 Nyquist.
const GRID_POINTS: usize = 4000;

/// Bisection steps on log frequency: far below 1e-12 relative.
const BISECTIONS: usize = 100;

/// The closed loop's drop that defines the bandwidth \[dB\] (python-control's `bandwidth`).
pub const BANDWIDTH_DROP_DB: f64 = -3.0;

/// Margins, bandwidth and stability of one loop.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Margins {
    /// Gain margin \[-\] (a factor), infinite without a phase crossover up to
    /// Nyquist, 1 at an undamped resonance.
    pub gain_margin: f64,
    /// Phase margin \[deg\] in (-180, 180], `None` without a gain crossover.
    pub phase_margin_deg: Option<f64>,
    /// Gain crossover frequency of the phase margin \[rad/s\].
    pub gain_crossover: Option<f64>,
    /// Phase crossover frequency of the gain margin \[rad/s\].
    pub phase_crossover: Option<f64>,
    /// Closed-loop bandwidth \[rad/s\], `None` when the closed loop does not
    /// fall 3 dB below its gain at `z = 1` up to Nyquist.
    pub bandwidth: Option<f64>,
    /// The lowest undamped resonance of the plant \[rad/s\], if it has one.
    pub undamped_resonance: Option<f64>,
    /// The largest |z| of the closed loop's poles (the hidden ones at `z = 1` left out).
    pub spectral_radius: f64,
    /// Every closed-loop pole inside the unit circle.
    pub stable: bool,
}

/// Wraps degrees into (-180, 180].
pub fn wrap_deg(d: f64) -> f64 {
    let w = d - 360.0 * ((d + 180.0) / 360.0).floor();
    if w == -180.0 { 180.0 } else { w }
}

/// Bisection on log frequency for the sign change of `f` in `[lo, hi]`.
/// A step that leaves the bracket as it was (its ends a float apart, some
/// 45 steps in) would leave it so at every step after: the search stops
/// there, with the answer all [`BISECTIONS`] steps give.
fn refine(lo: f64, hi: f64, f: &dyn Fn(f64) -> f64) -> f64 {
    let (mut a, mut b) = (lo, hi);
    let low_sign = f(a) > 0.0;
    for _ in 0..BISECTIONS {
        let m = (a * b).sqrt();
        let (was_a, was_b) = (a, b);
        if (f(m) > 0.0) == low_sign {
            a = m
        } else {
            b = m
        }
        if (a, b) == (was_a, was_b) {
            break;
        }
    }
    (a * b).sqrt()
}

/// Indices `k` where `f` changes sign between grid points `k - 1` and `k`.
fn sign_changes(values: &[f64]) -> impl Iterator<Item = usize> + '_ {
    (1..values.len()).filter(move |&k| (values[k - 1] > 0.0) != (values[k] > 0.0))
}

impl SampledAxis {
    /// Margins, bandwidth and stability of `law` around this axis; `w_low`
    /// \[rad/s\] is where the search starts (well below every crossover).
    pub fn margins(&self, law: &LoopLaw, w_low: f64) -> Margins {
        let w_hi = 0.999 * self.nyquist();
        let grid: Vec<f64> =
            (0..=GRID_POINTS).map(|k| w_low * (w_hi / w_low).powf(k as f64 / GRID_POINTS as f64)).collect();
        let l = |w: f64| self.open_loop(law, w);
        let values: Vec<Complex<f64>> = grid.iter().map(|&w| l(w)).collect();

        // Gain crossovers: the phase margin nearest zero.
        let magnitude: Vec<f64> = values.iter().map(|z| z.norm() - 1.0).collect();
        let (gain_crossover, phase_margin_deg) = sign_changes(&magnitude)
            .map(|k| {
                let w = refine(grid[k - 1], grid[k], &|w| l(w).norm() - 1.0);
                (w, wrap_deg(l(w).arg().to_degrees() + 180.0))
            })
            .filter(|(_, pm)| pm.is_finite())
            .min_by(|a, b| a.1.abs().total_cmp(&b.1.abs()))
            .map_or((None, None), |(w, pm)| (Some(w), Some(pm)));

        // Phase crossovers: Im L through zero on the negative real axis.
        let undamped_resonance = self.undamped_resonances().first().copied();
        let imaginary: Vec<f64> = values.iter().map(|z| z.im).collect();
        let mut crossings: Vec<(f64, f64)> = sign_changes(&imaginary)
            .filter_map(|k| {
                let w = refine(grid[k - 1], grid[k], &|w| l(w).im);
                let z = l(w);
                // A sign change through a pole (Im L through infinity) is no crossing.
                (z.re < 0.0 && z.norm().is_finite() && z.im.abs() <= 1e-6 * z.norm()).then(|| (w, 1.0 / z.norm()))
            })
            .collect();
        let at_nyquist = l(self.nyquist());
        if at_nyquist.re < 0.0 {
            crossings.push((self.nyquist(), 1.0 / at_nyquist.norm()));
        }
        if let Some(w) = undamped_resonance {
            crossings = vec![(w, 1.0)];
        }
        let worst = crossings.iter().copied().min_by(|a, b| a.1.ln().abs().total_cmp(&b.1.ln().abs()));

        // Bandwidth and poles from the closed loop's state space.
        let open = self.open_loop_state_space(law);
        let closed = open.closed();
        let dc = closed.dc_gain().abs();
        let threshold = dc * 10f64.powf(BANDWIDTH_DROP_DB / 20.0);
        let closed_magnitude = |z: Complex<f64>| (z / (z + 1.0)).norm() - threshold;
        let t_mag = |w: f64| closed_magnitude(l(w));
        // On the grid from the open loop's values already computed.
        let below: Vec<f64> = values.iter().map(|&z| closed_magnitude(z)).collect();
        let bandwidth = (dc.is_finite() && below[0] > 0.0)
            .then(|| below.iter().position(|v| *v <= 0.0).map(|k| refine(grid[k - 1], grid[k], &t_mag)))
            .flatten();
        let spectral_radius = closed_loop_radius(self, &closed);
        Margins {
            gain_margin: worst.map_or(f64::INFINITY, |c| c.1),
            phase_margin_deg,
            gain_crossover,
            phase_crossover: worst.map(|c| c.0),
            bandwidth,
            undamped_resonance,
            spectral_radius,
            stable: spectral_radius < 1.0,
        }
    }
}

/// The closed loop's spectral radius without the hidden poles at `z = 1`:
/// as many as the plant has there beyond its position integrator.
fn closed_loop_radius(axis: &SampledAxis, closed: &StateSpace) -> f64 {
    let near_one = |z: &Complex<f64>| (z - 1.0).norm() < 1e-7;
    let phi = nalgebra::DMatrix::from_iterator(4, 4, axis.phi.iter().copied());
    let hidden = crate::math::eigenvalues(phi).iter().filter(|z| near_one(z)).count().saturating_sub(1);
    let mut poles = closed.poles();
    poles.sort_by(|a, b| (a - 1.0).norm().total_cmp(&(b - 1.0).norm()));
    let skip = poles.iter().take(hidden).filter(|z| near_one(z)).count();
    poles[skip..].iter().map(|z| z.norm()).fold(0.0, |a, b| if b.is_nan() { f64::NAN } else { a.max(b) })
}

#[cfg(test)]
mod tests {
    use super::{BISECTIONS, refine, wrap_deg};

    /// A bracket and the function whose sign change it holds.
    type Case<'a> = (f64, f64, &'a dyn Fn(f64) -> f64);

    /// Stopping where the bracket stops moving gives the root all
    /// `BISECTIONS` steps give, bit for bit, in fewer evaluations of `f`;
    /// here `w^2 = 2`, `w^3 = 10` and a crossover at 123.456 rad/s between
    /// grid points 0.2 % apart.
    #[test]
    fn the_bisection_stops_at_its_fixed_point_with_the_same_root() {
        let every_step = |lo: f64, hi: f64, f: &dyn Fn(f64) -> f64| {
            let (mut a, mut b) = (lo, hi);
            let low_sign = f(a) > 0.0;
            for _ in 0..BISECTIONS {
                let m = (a * b).sqrt();
                if (f(m) > 0.0) == low_sign { a = m } else { b = m }
            }
            (a * b).sqrt()
        };
        let cases: [Case; 3] = [
            (1.0, 2.0, &|w| w * w - 2.0),
            (1.0, 3.0, &|w| 10.0 - w * w * w),
            (123.3, 123.3 * 1.002, &|w| 1.0 - w / 123.456),
        ];
        for (lo, hi, f) in cases {
            let calls = std::cell::Cell::new(0);
            let counted = |w: f64| {
                calls.set(calls.get() + 1);
                f(w)
            };
            let w = refine(lo, hi, &counted);
            assert_eq!(w.to_bits(), every_step(lo, hi, f).to_bits(), "[{lo}, {hi}]");
            assert!(calls.get() < BISECTIONS, "{} evaluations", calls.get());
        }
        assert!((refine(1.0, 2.0, &|w| w * w - 2.0) - 2f64.sqrt()).abs() < 4e-16);
    }

    #[test]
    fn phases_wrap_into_the_half_open_circle() {
        for (d, w) in [(269.0, -91.0), (-180.0, 180.0), (180.0, 180.0), (-181.0, 179.0), (540.0, 180.0), (45.0, 45.0)] {
            assert!((wrap_deg(d) - w).abs() < 1e-12, "{d} -> {} not {w}", wrap_deg(d));
        }
    }
}
