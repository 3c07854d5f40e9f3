//! The integrators: the fixed-step methods' orders of convergence (Heun 2,
//! SSPRK3 and AB3 3, RK4 4), their stability polynomials and AB3's roots,
//! their times inside a step, and RK4's agreement with the adaptive
//! Dormand-Prince method.

use hydroservo::control::Controller;
use hydroservo::control::open_loop::OpenLoop;
use hydroservo::math::StateVec;
use hydroservo::plant::Plant;
use hydroservo::reference;
use hydroservo::sensing::SensorModel;
use hydroservo::sim::closed_loop::{Axis, SimConfig, simulate};
use hydroservo::sim::integrator::Integrator;
use hydroservo::time_signal::Signal;

fn open_loop_axes() -> [Axis; 2] {
    let sine = |phase| Axis {
        controller: Controller::OpenLoop(OpenLoop {
            lap_compensation: 0.0,
            signal: Signal::Sine { amplitude: 0.2, frequency: 0.5, phase, offset: 0.0 },
        }),
        reference: None,
    };
    [sine(0.0), sine(std::f64::consts::FRAC_PI_2)]
}

fn final_state(integrator: Integrator, sample_rate: f64, duration: f64) -> StateVec<12> {
    let robot = reference::robot();
    let x0 = robot.rest_state(0.0, &[0.125, 0.06]).unwrap();
    let config = SimConfig { sample_rate, duration, integrator, seed: 0 };
    simulate(&robot, x0, &open_loop_axes(), &SensorModel::Ideal, &config).unwrap().final_state
}

/// Halving the step divides RK4's error by 2^4 = 16 on the full robot: the
/// chamber pressures, whose error dominates, converge with order 4. Positions
/// and joint rates converge at least as fast (here some faster: their error
/// is dominated by the oscillations' amplitude, which RK4 gets right to fifth
/// order).
#[test]
fn rk4_converges_with_fourth_order() {
    let (rate, duration) = (1000.0, 0.4);
    let reference = final_state(Integrator::Rk4 { substeps: 64 }, rate, duration);
    let runs: Vec<StateVec<12>> =
        [2, 4, 8].iter().map(|&n| final_state(Integrator::Rk4 { substeps: n }, rate, duration)).collect();
    let robot = reference::robot();
    // Positions, joint rates and pressures (the spools have no dynamics here).
    for i in [0, 1, 2, 3, 4, 5, 8, 9] {
        let errors: Vec<f64> = runs.iter().map(|x| (x[i] - reference[i]).abs()).collect();
        for w in errors.windows(2) {
            let order = (w[0] / w[1]).log2();
            let pressure = i >= 4;
            let ok = if pressure { (3.6..4.4).contains(&order) } else { order >= 3.6 };
            assert!(ok, "{}: observed order {order} from errors {errors:?}", robot.state_name(i));
        }
    }
}

/// Halving the step divides Heun's error by 4 and SSPRK3's and AB3's by 8
/// on the full robot's first axis's chamber pressures: orders 2 and 3
/// (SSPRK3's position error is at rounding already).
/// The reference is RK4 with 256 substeps, far more accurate than either;
/// from 16 substeps (62.5 us) on, both are in their asymptotic range (at 4
/// and 8 the second axis's pressures still show errors cancelling at the
/// final time, which proves nothing about the order).
#[test]
fn heun_ssprk3_and_ab3_converge_with_orders_two_three_and_three() {
    let (rate, duration) = (1000.0, 0.4);
    let reference = final_state(Integrator::Rk4 { substeps: 256 }, rate, duration);
    let robot = reference::robot();
    for (make, order) in [
        ((|n| Integrator::Heun { substeps: n }) as fn(usize) -> Integrator, 2.0),
        (|n| Integrator::Ssprk3 { substeps: n }, 3.0),
        (|n| Integrator::Ab3 { substeps: n }, 3.0),
    ] {
        let runs: Vec<StateVec<12>> = [16, 32, 64].iter().map(|&n| final_state(make(n), rate, duration)).collect();
        for i in [4, 5] {
            let errors: Vec<f64> = runs.iter().map(|x| (x[i] - reference[i]).abs()).collect();
            for w in errors.windows(2) {
                let observed = (w[0] / w[1]).log2();
                assert!(
                    (observed - order).abs() < 0.4,
                    "{:?} {}: observed order {observed} from errors {errors:?}, expected {order}",
                    make(1),
                    robot.state_name(i)
                );
            }
        }
    }
}

/// The stability polynomials by hand: Heun's `1 + z + z^2/2` is 1 at
/// `z = -2` (the end of its real interval), 1/2 at `z = -1` and
/// `sqrt(1 + y^4/4)` on the imaginary axis; SSPRK3's adds `z^3/6` and is 1
/// at `z = i sqrt(3)`; RK4's is 1 at `z = 2 sqrt(2) i`.
#[test]
fn the_stability_polynomials_are_those_of_the_methods() {
    use nalgebra::Complex;
    let heun = Integrator::Heun { substeps: 1 };
    let ssprk3 = Integrator::Ssprk3 { substeps: 1 };
    let rk4 = Integrator::Rk4 { substeps: 1 };
    let g = |m: Integrator, re: f64, im: f64| m.amplification(Complex::new(re, im)).unwrap();
    assert!((g(heun, -2.0, 0.0) - 1.0).abs() < 1e-15);
    assert!((g(heun, -1.0, 0.0) - 0.5).abs() < 1e-15);
    assert!((g(heun, 0.0, 0.5) - (1.0 + 0.5f64.powi(4) / 4.0).sqrt()).abs() < 1e-15);
    assert!((g(ssprk3, 0.0, 3f64.sqrt()) - 1.0).abs() < 1e-14);
    assert!((g(ssprk3, -1.0, 0.0) - (0.5 - 1.0 / 6.0)).abs() < 1e-15);
    assert!((g(rk4, 0.0, 2.0 * 2f64.sqrt()) - 1.0).abs() < 1e-14);
    assert_eq!(Integrator::Dopri5 { rtol: 1e-6 }.amplification(Complex::new(-1.0, 0.0)), None);
    let per_sample = [heun, ssprk3, rk4, Integrator::Ab3 { substeps: 1 }].map(|m| m.evaluations_per_sample());
    assert_eq!(per_sample, [Some(2), Some(3), Some(4), Some(3)]);
    assert_eq!(Integrator::Ab3 { substeps: 10 }.evaluations_per_sample(), Some(14));
}

/// AB3's characteristic polynomial `r^3 - (1 + 23 z/12) r^2 + 4 z/3 r -
/// 5 z/12` by hand: at `z = 0` its roots are 1, 0, 0; at `z = -6/11` it
/// has the root -1 (`-2 - 11 z / 3 = 0`), the end of the real interval, so
/// the growth is 1 there, below 1 inside and above 1 beyond. Along the
/// boundary locus `z = 12 (r^3 - r^2) / (23 r^2 - 16 r + 5)`, `r = e^(i
/// theta)`, the polynomial has a root on the unit circle by construction,
/// so the growth found is at least 1. The method's amplification is also
/// at least its SSPRK3 start's.
#[test]
fn ab3s_growth_is_the_largest_root_of_its_polynomial() {
    use hydroservo::sim::integrator::ab3_growth;
    use nalgebra::Complex;
    let g = |re: f64, im: f64| ab3_growth(Complex::new(re, im));
    assert!((g(0.0, 0.0) - 1.0).abs() < 1e-12, "{}", g(0.0, 0.0));
    assert!((g(-6.0 / 11.0, 0.0) - 1.0).abs() < 1e-12, "{}", g(-6.0 / 11.0, 0.0));
    assert!(g(-0.5, 0.0) < 1.0 && g(-0.6, 0.0) > 1.0 && g(-0.1, 0.0) < 1.0);
    assert!(g(0.0, 0.7) < 1.0 && g(0.0, 0.75) > 1.0, "imaginary axis: {} {}", g(0.0, 0.7), g(0.0, 0.75));
    for k in 1..360 {
        let r = Complex::from_polar(1.0, k as f64 * std::f64::consts::PI / 180.0);
        let z = (r * r * r - r * r) * 12.0 / (r * r * 23.0 - r * 16.0 + 5.0);
        assert!(ab3_growth(z) > 1.0 - 1e-9, "theta {k} deg: z {z}, growth {}", ab3_growth(z));
    }
    let ab3 = Integrator::Ab3 { substeps: 1 };
    let ssprk3 = Integrator::Ssprk3 { substeps: 1 };
    for z in [Complex::new(-0.3, 0.2), Complex::new(-1.0, 0.0), Complex::new(-2.6, 0.0)] {
        let (a, s) = (ab3.amplification(z).unwrap(), ssprk3.amplification(z).unwrap());
        assert!(a >= s && a >= ab3_growth(z) && (a == s || a == ab3_growth(z)), "{z}: {a} {s}");
    }
    // Far out the start's cubic outgrows the recurrence's roots (about 19
    // at z = -10): there the amplification is SSPRK3's
    // |1 - 10 + 50 - 1000/6| = 125.67.
    let far = Complex::new(-10.0, 0.0);
    assert!(ab3_growth(far) < 20.0, "{}", ab3_growth(far));
    assert!((ab3.amplification(far).unwrap() - (1000.0 / 6.0 - 41.0)).abs() < 1e-12);
}

/// On `x' = f(t)` a Runge-Kutta step is a quadrature rule: Heun's is the
/// trapezoid `h (f(t) + f(t + h)) / 2`, SSPRK3's is Simpson's
/// `h (f(t) + 4 f(t + h/2) + f(t + h)) / 6` (its weights 1/6, 1/6, 2/3 at
/// `t`, `t + h`, `t + h/2`). Checked on `f = 4 t^3`, where a stage taken at
/// a wrong time misses; Simpson's rule is exact for the cubic over any
/// number of substeps, the trapezoid not. Each counts its evaluations.
#[test]
fn heun_and_ssprk3_take_their_stages_at_the_right_times() {
    use hydroservo::sim::integrator::{Stepper, heun_step, ssprk3_step};
    let clock = clock(false);
    let (t0, h) = (0.3, 0.4);
    let f = |t: f64| 4.0 * t * t * t;
    let heun = heun_step(&clock, t0, &StateVec::<1>::zeros(), &[0.0], h)[0];
    assert!((heun - h * (f(t0) + f(t0 + h)) / 2.0).abs() < 1e-15, "Heun is the trapezoid rule: {heun}");
    let ssp = ssprk3_step(&clock, t0, &StateVec::<1>::zeros(), &[0.0], h)[0];
    let simpson = h * (f(t0) + 4.0 * f(t0 + h / 2.0) + f(t0 + h)) / 6.0;
    assert!((ssp - simpson).abs() < 1e-15, "SSPRK3 is Simpson's rule on x' = f(t): {ssp} against {simpson}");
    let exact = 0.7f64.powi(4) - 0.3f64.powi(4);
    for (integrator, per_step) in [(Integrator::Heun { substeps: 3 }, 2), (Integrator::Ssprk3 { substeps: 3 }, 3)] {
        let mut stepper = Stepper::new(integrator, clock.state_scales());
        let x = stepper.advance(&clock, 0.3, 0.7, &StateVec::<1>::zeros(), &[0.0]).unwrap();
        assert_eq!(stepper.evaluations, 3 * per_step, "{integrator:?}");
        let error = (x[0] - exact).abs();
        assert!(if per_step == 3 { error < 1e-15 } else { error > 1e-4 }, "{integrator:?}: error {error}");
    }
}

/// AB3 on `x' = 4 t^3` from 0.3 s to 0.7 s in five steps: its two SSPRK3
/// start steps are Simpson's rule, exact on the cubic; each of the three
/// AB3 steps after misses by its local error `3/8 h^4 x''''` exactly, since
/// `x'''' = f''' = 24` is constant and every higher derivative is zero:
/// `9 h^4` a step, `27 h^4` in all (1.10592e-3 at h = 0.08) under the
/// exact value. A history value taken at a wrong time, or in the wrong
/// order, misses by another amount. Nine evaluations: 3 + 3 + 1 + 1 + 1.
#[test]
fn ab3_misses_a_quartic_by_its_error_constant_after_an_exact_start() {
    use hydroservo::sim::integrator::Stepper;
    let clock = clock(false);
    let mut stepper = Stepper::new(Integrator::Ab3 { substeps: 5 }, clock.state_scales());
    let x = stepper.advance(&clock, 0.3, 0.7, &StateVec::<1>::zeros(), &[0.0]).unwrap();
    assert_eq!((stepper.evaluations, clock.calls.get()), (9, 9));
    let h: f64 = 0.08;
    let exact = 0.7f64.powi(4) - 0.3f64.powi(4);
    let expected = exact - 27.0 * h.powi(4);
    assert!((x[0] - expected).abs() < 1e-15, "{} against {expected} (exact {exact})", x[0]);
    // Two steps are the SSPRK3 start alone, and exact.
    let mut two = Stepper::new(Integrator::Ab3 { substeps: 2 }, clock.state_scales());
    let x = two.advance(&clock, 0.3, 0.7, &StateVec::<1>::zeros(), &[0.0]).unwrap();
    assert!((x[0] - exact).abs() < 1e-15 && two.evaluations == 6, "{} after {}", x[0], two.evaluations);
}

/// RK4 (10 substeps at 1 kHz) and Dopri5 agree on open-loop-sine within 1 um.
#[test]
fn rk4_and_dopri5_agree_on_open_loop_sine() {
    let rk4 = final_state(Integrator::Rk4 { substeps: 10 }, 1000.0, 4.0);
    for rtol in [1e-6, 1e-8] {
        let dp = final_state(Integrator::Dopri5 { rtol }, 1000.0, 4.0);
        for i in 0..2 {
            assert!((rk4[i] - dp[i]).abs() < 1e-6, "rtol {rtol}: x{} differs by {} m", i + 1, (rk4[i] - dp[i]).abs());
        }
    }
}

/// A plant whose one state obeys `x' = 4 t^3` (or `x' = x` with `growth`):
/// time enters the right-hand side, which no hydraulic plant does between
/// payload steps, so a wrong time inside a step shows.
struct Clock {
    actuator: hydroservo::plant::actuator::Actuator,
    growth: bool,
    /// Right-hand sides evaluated, counted by the plant itself.
    calls: std::cell::Cell<usize>,
}

fn clock(growth: bool) -> Clock {
    Clock { actuator: reference::actuator(0), growth, calls: std::cell::Cell::new(0) }
}

impl Plant<1, 1> for Clock {
    fn derivatives(&self, t: f64, x: &StateVec<1>, _u: &[f64; 1]) -> StateVec<1> {
        self.calls.set(self.calls.get() + 1);
        StateVec::<1>::new(if self.growth { x[0] } else { 4.0 * t * t * t })
    }
    fn signals(&self, _t: f64, x: &StateVec<1>, _u: &[f64; 1]) -> [hydroservo::signals::CylinderSignals; 1] {
        [hydroservo::signals::CylinderSignals { position: x[0], ..Default::default() }]
    }
    fn state_name(&self, _k: usize) -> String {
        "x [m]".into()
    }
    fn state_scales(&self) -> [f64; 1] {
        [1.0]
    }
    fn start_state(
        &self,
        _t: f64,
        _starts: &[hydroservo::plant::AxisStart; 1],
    ) -> Result<StateVec<1>, hydroservo::error::SimError> {
        Ok(StateVec::<1>::zeros())
    }
    fn nominal_supply(&self) -> hydroservo::plant::supply::Supply {
        hydroservo::reference::supply()
    }
    fn axis_states(&self, _axis: usize) -> hydroservo::plant::AxisStates {
        hydroservo::plant::AxisStates { position: 0, rate: 0, pressure_a: 0, pressure_b: 0, spool: 0 }
    }
    fn actuator(&self, _axis: usize) -> &hydroservo::plant::actuator::Actuator {
        &self.actuator
    }
    fn axis_loads(&self, _t: f64, _positions: &[f64; 1]) -> [hydroservo::plant::AxisLoad; 1] {
        [hydroservo::plant::AxisLoad { mass: 1.0, force: 0.0 }]
    }
}

/// RK4 weighs `f` at `t`, `t + h/2` (twice) and `t + h` as Simpson's rule
/// does, which is exact for a cubic: `x' = 4 t^3` from 0.3 s to 0.7 s in
/// any number of substeps lands on `0.7^4 - 0.3^4` to rounding, four
/// evaluations per substep. A time off by half a step misses by O(h).
#[test]
fn rk4_is_exact_for_a_cubic_in_time_and_counts_its_evaluations() {
    use hydroservo::sim::integrator::Stepper;
    let clock = clock(false);
    for substeps in [1, 3, 10] {
        let mut stepper = Stepper::new(Integrator::Rk4 { substeps }, clock.state_scales());
        let x = stepper.advance(&clock, 0.3, 0.7, &StateVec::<1>::zeros(), &[0.0]).unwrap();
        let exact = 0.7f64.powi(4) - 0.3f64.powi(4);
        assert!((x[0] - exact).abs() < 1e-15, "{substeps} substeps: {} against {exact}", x[0]);
        assert_eq!(stepper.evaluations, 4 * substeps);
    }
    // The adaptive method spends evaluations too, and lands on the same number.
    let mut dopri = Stepper::new(Integrator::Dopri5 { rtol: 1e-10 }, clock.state_scales());
    let x = dopri.advance(&clock, 0.3, 0.7, &StateVec::<1>::zeros(), &[0.0]).unwrap();
    assert!((x[0] - (0.7f64.powi(4) - 0.3f64.powi(4))).abs() < 1e-12, "{}", x[0]);
    // Its count is the plant's own count of calls, init included.
    clock.calls.set(0);
    let mut dopri = Stepper::new(Integrator::Dopri5 { rtol: 1e-10 }, clock.state_scales());
    dopri.advance(&clock, 0.3, 0.7, &StateVec::<1>::zeros(), &[0.0]).unwrap();
    dopri.advance(&clock, 0.7, 0.9, &x, &[0.0]).unwrap();
    assert!(
        dopri.evaluations > 6 && dopri.evaluations == clock.calls.get(),
        "{} against {}",
        dopri.evaluations,
        clock.calls.get()
    );
}

/// A streamed run hands over every sample and says how many; a run that
/// diverges names the time of the sample it could not reach.
#[test]
fn a_streamed_run_counts_its_samples_and_dates_its_divergence() {
    use hydroservo::sim::closed_loop::simulate_into;
    let clock = clock(false);
    let axes = [Axis {
        controller: Controller::OpenLoop(OpenLoop { lap_compensation: 0.0, signal: Signal::Constant { value: 0.0 } }),
        reference: None,
    }];
    let config = SimConfig { sample_rate: 10.0, duration: 1.0, integrator: Integrator::Rk4 { substeps: 2 }, seed: 0 };
    let mut records = Vec::new();
    let end = simulate_into(&clock, StateVec::<1>::zeros(), &axes, &SensorModel::Ideal, &config, &mut records).unwrap();
    assert_eq!((end.samples, records.len()), (11, 11));
    assert_eq!(end.evaluations, 10 * 2 * 4);
    assert!((end.final_state[0] - 1.0).abs() < 1e-15, "x(1) = 1^4 = {}", end.final_state[0]);
    // x' = x from 1e300 overflows in the first interval: the error is at t = 0.1 s.
    let growth = self::clock(true);
    let err = simulate(&growth, StateVec::<1>::new(1e308), &axes, &SensorModel::Ideal, &config).unwrap_err();
    match err {
        hydroservo::error::SimError::NonFinite { t_s, variable, .. } => {
            assert_eq!((t_s, variable.as_str()), (0.1, "x [m]"));
        }
        other => panic!("{other}"),
    }
}
