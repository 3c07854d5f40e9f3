//! The valve-cylinder-mass plant of one axis linearised about rest at a
//! piston position, with the valve at null: the model the linear designs
//! and margins are computed on.
//!
//! ```text
//! M v'   = A_A p_A - A_B p_B - B_t v
//! p_A'   = k_A (K_qA u - A_A v - C_L (p_A - p_B))        k_A = beta / V_A
//! p_B'   = k_B (A_B v - K_qB u + C_L (p_A - p_B))        k_B = beta / V_B
//! x_p'   = v
//! ```
//!
//! `K_qA`, `K_qB` are the flow gains at null and no load: the balance of
//! model.md section 9 gives `p_S - p_A = (p_S - alpha p_T) / (1 + alpha^3)`
//! and `K_qB = alpha K_qA`, so `K_qA = K_v sqrt((p_S - alpha p_T) / (1 + alpha^3))`
//! (`K_v sqrt((p_S - p_T) / 2)` for equal areas). An underlapped valve has
//! both edges of each port open at null and twice that slope near it; an
//! overlapped one is taken with its lap inverted by the law.
//!
//! For equal areas the pressures enter through `p_L` alone and the
//! response is the textbook
//! `x_p / u = A k K_q / (s (M s^2 + (B_t + M k C_L) s + k (A^2 + B_t C_L)))`,
//! `k = k_A + k_B`; for unequal areas the mean pressure couples in and the
//! response is computed from the three equations at each frequency. The
//! hydraulic natural frequency is that of the oscillatory eigenvalue pair;
//! the textbook value `omega_h^2 = (k_A A_A^2 + k_B A_B^2) / M` neglects
//! friction and leakage.

use nalgebra::{Complex, Matrix3, Matrix4, Vector3, Vector4};

use crate::control::AxisModel;

/// The linearised axis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinearisedAxis {
    /// Piston areas A_A, A_B \[m^2\].
    pub area_a: f64,
    /// \[m^2\]
    pub area_b: f64,
    /// Moving mass M \[kg\].
    pub mass: f64,
    /// Viscous friction B_t \[N s/m\].
    pub viscous: f64,
    /// Flow gains at null K_qA, K_qB \[m^3/s per unit u\].
    pub flow_gain_a: f64,
    /// \[m^3/s per unit u\]
    pub flow_gain_b: f64,
    /// Leakage C_L \[m^3/(s Pa)\].
    pub leakage: f64,
    /// Chamber stiffnesses k_A = beta / V_A, k_B = beta / V_B \[Pa/m^3\].
    pub stiffness_a: f64,
    /// \[Pa/m^3\]
    pub stiffness_b: f64,
}

impl LinearisedAxis {
    /// The model's axis linearised at the valve null and piston position `x_p`.
    pub fn at(model: &AxisModel, x_p: f64) -> Self {
        let c = &model.cylinder;
        let (v_a, v_b) = c.volumes(x_p);
        let (ps, pt) = (model.supply.supply_pressure, model.supply.tank_pressure);
        let alpha = c.area_ratio();
        let k_v = model.valve.k_v();
        let mut q_a = k_v * ((ps - alpha * pt) / (1.0 + alpha.powi(3))).sqrt();
        let mut q_b = alpha * q_a;
        if model.valve.params.lap < 0.0 {
            // Both edges of each port open at null: the slopes add.
            let (p_a, p_b) = c.balanced_pressures(0.0, ps, pt);
            q_a = k_v * ((ps - p_a).sqrt() + (p_a - pt).sqrt());
            q_b = k_v * ((p_b - pt).sqrt() + (ps - p_b).sqrt());
        }
        LinearisedAxis {
            area_a: c.area_a,
            area_b: c.area_b,
            mass: model.mass,
            viscous: model.viscous,
            flow_gain_a: q_a,
            flow_gain_b: q_b,
            leakage: c.leakage,
            stiffness_a: c.bulk_modulus / v_a,
            stiffness_b: c.bulk_modulus / v_b,
        }
    }

    /// The system matrix of `(v, p_A, p_B)` and its input vector.
    fn system(&self) -> (Matrix3<f64>, Vector3<f64>) {
        let (m, b, c) = (self.mass, self.viscous, self.leakage);
        let (ka, kb) = (self.stiffness_a, self.stiffness_b);
        let a = Matrix3::new(
            -b / m,
            self.area_a / m,
            -self.area_b / m,
            -ka * self.area_a,
            -ka * c,
            ka * c,
            kb * self.area_b,
            kb * c,
            -kb * c,
        );
        (a, Vector3::new(0.0, ka * self.flow_gain_a, -kb * self.flow_gain_b))
    }

    /// The pressure unit \[Pa per m/s\] that balances the model: the raw
    /// entries span 1e-6 to 1e13.
    fn pressure_scale(&self) -> f64 {
        (0.5 * (self.stiffness_a + self.stiffness_b) * self.mass).sqrt()
    }

    /// The state-space model `x' = A x + B u` of the states
    /// `(x_p, v, p_A / s, p_B / s)`, `s` a pressure scale that balances the
    /// matrix; the output `x_p` is the first state.
    pub fn state_space(&self) -> (Matrix4<f64>, Vector4<f64>) {
        let (a3, b3) = self.system();
        let scale = self.pressure_scale();
        let mut a = Matrix4::zeros();
        a[(0, 1)] = 1.0;
        for r in 0..3 {
            for k in 0..3 {
                let factor = match (r, k) {
                    (0, 1) | (0, 2) => scale,
                    (1, 0) | (2, 0) => 1.0 / scale,
                    _ => 1.0,
                };
                a[(r + 1, k + 1)] = a3[(r, k)] * factor;
            }
        }
        (a, Vector4::new(0.0, b3[0], b3[1] / scale, b3[2] / scale))
    }

    /// The eigenvalues of the velocity-pressure dynamics (the position's
    /// integrator aside), balanced first (a similarity, same eigenvalues).
    pub fn eigenvalues(&self) -> Vec<Complex<f64>> {
        let (mut a, _) = self.system();
        let scale = self.pressure_scale();
        for j in 1..3 {
            a[(0, j)] *= scale;
            a[(j, 0)] /= scale;
        }
        crate::math::eigenvalues(nalgebra::DMatrix::from_iterator(3, 3, a.iter().copied()))
    }

    /// The fastest rate of the linearised dynamics, `max |lambda|` \[1/s\]: an
    /// explicit integrator's step must stay well below its inverse. With
    /// little mass and much friction the modes are real, and this is `B / M`
    /// rather than `w_h`.
    pub fn fastest_rate(&self) -> f64 {
        // NaN (a non-finite model) stays NaN rather than being skipped by max.
        self.eigenvalues()
            .iter()
            .map(|l| l.norm())
            .fold(0.0, |a, b| if a.is_nan() || b.is_nan() { f64::NAN } else { a.max(b) })
    }

    /// The oscillatory eigenvalue pair's `(natural frequency [rad/s], damping [-])`.
    fn hydraulic_mode(&self) -> (f64, f64) {
        let eig = self.eigenvalues();
        let pair = eig.iter().copied().max_by(|x, y| x.im.abs().total_cmp(&y.im.abs())).unwrap_or_default();
        let w = pair.norm();
        (w, if w > 0.0 { -pair.re / w } else { 0.0 })
    }

    /// Hydraulic natural frequency w_h \[rad/s\], friction and leakage included.
    pub fn natural_frequency(&self) -> f64 {
        self.hydraulic_mode().0
    }

    /// Damping ratio of the hydraulic resonance \[-\].
    pub fn damping_ratio(&self) -> f64 {
        self.hydraulic_mode().1
    }

    /// The textbook `omega_h = sqrt(beta (A_A^2 / V_A + A_B^2 / V_B) / M)` \[rad/s\].
    pub fn textbook_frequency(&self) -> f64 {
        ((self.stiffness_a * self.area_a.powi(2) + self.stiffness_b * self.area_b.powi(2)) / self.mass).sqrt()
    }

    /// Open-loop frequency response `x_p / u` at `w` \[rad/s\] as `(re, im)`.
    pub fn response(&self, w: f64) -> (f64, f64) {
        let (a, b) = self.system();
        let jw = Complex::new(0.0, w);
        let lhs = Matrix3::from_diagonal_element(jw) - a.map(|x| Complex::new(x, 0.0));
        let rhs = b.map(|x| Complex::new(x, 0.0));
        let v = lhs.lu().solve(&rhs).map_or(Complex::new(f64::NAN, f64::NAN), |s| s[0]);
        let x = v / jw;
        (x.re, x.im)
    }

    /// The phase crossover (-180 deg) of `x_p / u` \[rad/s\]: the first
    /// frequency above the integrator's -90 deg where the response turns
    /// real and negative. `None` when there is none below `1e3 w_h`.
    pub fn phase_crossover(&self) -> Option<f64> {
        let w0 = self.textbook_frequency();
        let below = |w: f64| self.response(w).1 < 0.0;
        // Log scan for the sign change of the imaginary part, then bisection.
        let mut lo = 1e-3 * w0;
        let step = 10f64.powf(1.0 / 200.0);
        while lo < 1e3 * w0 {
            let hi = lo * step;
            if below(lo) && !below(hi) {
                let (mut a, mut b) = (lo, hi);
                for _ in 0..200 {
                    let mid = 0.5 * (a + b);
                    if below(mid) { a = mid } else { b = mid }
                }
                return (self.response(a).0 < 0.0).then_some(a);
            }
            lo = hi;
        }
        None
    }

    /// Gain margin \[-\] (a factor, not dB) of the loop under `K_p` \[1/m\];
    /// infinite without a phase crossover.
    pub fn gain_margin(&self, k_p: f64) -> f64 {
        match self.phase_crossover() {
            None => f64::INFINITY,
            Some(w) => {
                let (re, im) = self.response(w);
                1.0 / (k_p * re.hypot(im))
            }
        }
    }

    /// The `K_p` \[1/m\] that leaves gain margin `margin` (a factor > 1).
    pub fn gain_for_margin(&self, margin: f64) -> f64 {
        self.gain_margin(1.0) / margin
    }

    /// Feed-forward gain `A_A / K_qA` \[s/m\].
    pub fn feedforward_gain(&self) -> f64 {
        self.area_a / self.flow_gain_a
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::reference;

    fn hss1() -> LinearisedAxis {
        let model = AxisModel::nominal_models(&reference::robot())[0];
        LinearisedAxis::at(&model, 0.5 * model.cylinder.stroke)
    }

    #[test]
    fn hand_computed_gain_for_hss1() {
        // Mid stroke: V_A = V_B = 5e-5 + 2e-3 * 0.125 = 3e-4 m^3, k = 1e9 * 2 / 3e-4.
        // Double rod: x/u = A k K_q / (s (M s^2 + c1 s + c0)), phase crossover at
        // sqrt(c0 / M), where the loop gain is K_p A k K_q / (c1 c0 / M).
        let k = 1.0e9 * 2.0 / 3.0e-4;
        let k_q = (40.0 / 60_000.0) / (35.0e5f64).sqrt() * (0.5 * 119.0e5f64).sqrt();
        let (b, m, a, k_ce) = (2000.0, hss1().mass, 2.0e-3, 1.0e-13);
        let c1 = b + m * k * k_ce;
        let c0 = k * (a * a + b * k_ce);
        let w2 = c0 / m;
        let k_p = c1 * w2 / (2.0 * a * k * k_q);
        let lin = hss1();
        assert!((lin.stiffness_a + lin.stiffness_b - k).abs() < 1e-9 * k);
        assert!((lin.flow_gain_a - k_q).abs() < 1e-12 * k_q);
        assert!((lin.gain_for_margin(2.0) - k_p).abs() < 1e-9 * k_p, "{} vs {k_p}", lin.gain_for_margin(2.0));
        // About 4.2 /m: the conservative gain of the paper's premise.
        assert!((4.0..4.3).contains(&k_p), "{k_p}");
        assert!((lin.feedforward_gain() - a / k_q).abs() < 1e-12);
        // The eigenvalue pair is that of M s^2 + c1 s + c0.
        assert!((lin.natural_frequency() - w2.sqrt()).abs() < 1e-9 * w2.sqrt());
        assert!((lin.damping_ratio() - c1 / (2.0 * (c0 * m).sqrt())).abs() < 1e-9);
    }

    #[test]
    fn the_frequency_response_has_the_stated_gain_margin() {
        let lin = hss1();
        let k_p = lin.gain_for_margin(2.0);
        let w = lin.phase_crossover().unwrap();
        let (re, im) = lin.response(w);
        assert!(im.abs() < 1e-9 * re.abs() && re < 0.0);
        assert!((k_p * re.hypot(im) - 0.5).abs() < 1e-9);
        assert!((w - lin.natural_frequency()).abs() < 1e-6 * w);
    }

    #[test]
    fn single_rod_frequency_follows_the_textbook_formula() {
        // Bore 63 mm, rod 36 mm on 500 kg: omega_h^2 = beta (A_A^2 / V_A + A_B^2 / V_B) / M,
        // friction and leakage shift it by far less than 0.5 %.
        let mut model = AxisModel::nominal_models(&reference::robot())[0];
        let (d, r) = (0.063f64, 0.036f64);
        model.cylinder.area_a = std::f64::consts::PI * d * d / 4.0;
        model.cylinder.area_b = std::f64::consts::PI * (d * d - r * r) / 4.0;
        (model.cylinder.stroke, model.cylinder.dead_volume_a, model.cylinder.dead_volume_b) = (0.5, 1e-4, 1e-4);
        model.mass = 500.0;
        let lin = LinearisedAxis::at(&model, 0.2);
        let (v_a, v_b) = (1e-4 + model.cylinder.area_a * 0.2, 1e-4 + model.cylinder.area_b * 0.3);
        let hand = (1e9 * (model.cylinder.area_a.powi(2) / v_a + model.cylinder.area_b.powi(2) / v_b) / 500.0).sqrt();
        assert!((lin.textbook_frequency() - hand).abs() < 1e-12 * hand);
        assert!((lin.natural_frequency() - hand).abs() < 5e-3 * hand, "{} vs {hand}", lin.natural_frequency());
        // The loop still has a phase crossover near it, and a finite margin.
        let w = lin.phase_crossover().unwrap();
        assert!((w / hand - 1.0).abs() < 0.05, "{w} vs {hand}");
        assert!(lin.gain_margin(1.0).is_finite());
    }

    /// At null a zero-lapped valve's flow gain is `K_v sqrt((p_S - p_T) / 2)`
    /// (equal areas); an underlapped one has both edges of each port open
    /// at the mid pressure, `2 K_v sqrt((p_S - p_T) / 2)`; an overlapped one
    /// is taken at its zero-lap slope.
    #[test]
    fn an_underlap_doubles_the_flow_gain_at_null_and_an_overlap_keeps_it() {
        let k_v = (40.0 / 60_000.0) / 35.0e5f64.sqrt();
        let zero_lap = k_v * (0.5 * 119.0e5f64).sqrt();
        let mut model = AxisModel::nominal_models(&reference::robot())[0];
        for (lap, gain) in [(0.0, zero_lap), (-0.02, 2.0 * zero_lap), (0.02, zero_lap)] {
            model.valve =
                crate::plant::valve::Valve::new(crate::plant::valve::ValveParams { lap, ..model.valve.params });
            let lin = LinearisedAxis::at(&model, 0.1);
            assert!(
                (lin.flow_gain_a - gain).abs() < 1e-12 * gain,
                "lap {lap}: K_qA {} against {gain}",
                lin.flow_gain_a
            );
            assert!(
                (lin.flow_gain_b - gain).abs() < 1e-12 * gain,
                "lap {lap}: K_qB {} against {gain}",
                lin.flow_gain_b
            );
        }
    }

    /// The pressure unit balances the model: with equal chambers the
    /// velocity-to-pressure and pressure-to-velocity couplings of the scaled
    /// state space are equal in size, `A s / M = k_A A / s` at `s^2 = k_A M`.
    #[test]
    fn the_pressure_unit_balances_the_couplings() {
        let lin = hss1();
        let (a, b) = lin.state_space();
        let (forward, back) = (a[(1, 2)], a[(2, 1)]);
        assert!((forward + back).abs() < 1e-12 * forward.abs(), "A s / M = {forward}, -k_A A / s = {back}");
        // The input enters the pressures in the same unit: k_A K_qA / s.
        let s = (lin.stiffness_a * lin.mass).sqrt();
        assert!((b[2] - lin.stiffness_a * lin.flow_gain_a / s).abs() < 1e-12 * b[2].abs());
    }

    /// Without friction and leakage the modes are 0 and `+-j omega_h`, the
    /// textbook frequency; with a great deal of friction on a small mass the
    /// fastest mode is real, at about `B / M`; a non-finite model has no rate.
    #[test]
    fn the_fastest_rate_is_the_largest_mode() {
        let mut lossless = hss1();
        (lossless.viscous, lossless.leakage) = (0.0, 0.0);
        let w0 = lossless.textbook_frequency();
        assert!((lossless.fastest_rate() - w0).abs() < 1e-9 * w0, "{} against {w0}", lossless.fastest_rate());
        assert!((lossless.natural_frequency() - w0).abs() < 1e-9 * w0);
        assert!(lossless.damping_ratio().abs() < 1e-9);
        let mut sticky = hss1();
        (sticky.mass, sticky.viscous) = (1.0, 1.0e7);
        let rate = sticky.fastest_rate();
        assert!((rate / 1.0e7 - 1.0).abs() < 0.01, "{rate} 1/s");
        let mut broken = hss1();
        broken.mass = f64::NAN;
        assert!(broken.fastest_rate().is_nan());
    }

    /// A piston without area, no friction and no leakage: the oil springs
    /// nothing, every mode is at 0, there is no resonance, and its damping
    /// is reported as 0, not 0 / 0.
    #[test]
    fn without_a_hydraulic_spring_there_is_no_resonance() {
        let mut bare = hss1();
        (bare.area_a, bare.area_b, bare.viscous, bare.leakage) = (0.0, 0.0, 0.0, 0.0);
        assert_eq!(bare.natural_frequency(), 0.0);
        assert_eq!(bare.damping_ratio(), 0.0);
    }
}
