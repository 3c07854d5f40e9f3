//! The laboratory's sensors (model.md section 5) against independent
//! numbers: the noise's standard deviation, the quantisation step, the
//! Butterworth's group delay, the differentiated velocity of a ramp and the
//! seed's determinism.

use hydroservo::math::BAR;
use hydroservo::sensing::{Estimator, LabSensors, SensorModel, SensorState};
use hydroservo::signals::{CylinderSignals, Measurement};

const FS: f64 = 1000.0;
const DT: f64 = 1.0 / FS;

/// The paper's sensors with every effect off; tests switch on one at a time.
fn quiet() -> LabSensors {
    LabSensors { position_noise: 0.0, position_resolution: 0.0, pressure_noise: 0.0, ..LabSensors::paper() }
}

fn truth(position: f64, velocity: f64) -> CylinderSignals {
    CylinderSignals {
        position,
        velocity,
        acceleration: 3.0,
        pressure_a: 70.0 * BAR,
        pressure_b: 40.0 * BAR,
        spool: 0.0,
        deficit_a: 0.0,
        deficit_b: 0.0,
    }
}

fn start(model: &SensorModel, s: CylinderSignals, seed: u64) -> SensorState<1> {
    model.initial_state(&[s], None, seed, FS).unwrap()
}

fn std_dev(v: &[f64]) -> (f64, f64) {
    let n = v.len() as f64;
    let mean = v.iter().sum::<f64>() / n;
    (mean, (v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n).sqrt())
}

/// Raw pressures (cut-off 0): the noise is Gaussian with the configured
/// sigma, 0.3 bar, independent between the chambers. Over 1e5 samples the
/// sample sigma is within 0.5 % of the true one (1/sqrt(2n) = 0.2 %).
#[test]
fn pressure_noise_has_the_configured_standard_deviation() {
    let lab = LabSensors { pressure_noise: 0.3 * BAR, pressure_filter_cutoff: 0.0, ..quiet() };
    let model = SensorModel::Laboratory(lab);
    let s = truth(0.1, 0.0);
    let mut st = start(&model, s, 7);
    let n = 100_000;
    let (mut ea, mut eb) = (Vec::with_capacity(n), Vec::with_capacity(n));
    for _ in 0..n {
        let [m] = model.measure(&mut st, &[s], None, DT);
        ea.push(m.pressure_a - s.pressure_a);
        eb.push(m.pressure_b - s.pressure_b);
    }
    for e in [&ea, &eb] {
        let (mean, sigma) = std_dev(e);
        assert!((sigma / (0.3 * BAR) - 1.0).abs() < 0.05, "sigma {sigma} Pa");
        // Zero mean: 4 standard errors.
        assert!(mean.abs() < 4.0 * 0.3 * BAR / (n as f64).sqrt(), "mean {mean} Pa");
    }
    let corr = ea.iter().zip(&eb).map(|(a, b)| a * b).sum::<f64>() / (n as f64 * (0.3 * BAR).powi(2));
    assert!(corr.abs() < 0.02, "correlation of the two chambers' noise {corr}");
}

/// Position noise through the 100 Hz Butterworth at 1 kHz: the output's
/// variance is `sigma^2 sum h_k^2`, with `sum h_k^2 = 0.214255` for the
/// impulse response of `scipy.signal.butter(2, 0.2)` (b = [0.067455,
/// 0.134911, 0.067455], a = [1, -1.142981, 0.412802]), so sigma_out =
/// 0.462877 sigma. The samples are correlated over a few steps, so 1e5 of
/// them give the sigma to about 1 %.
#[test]
fn filtered_position_noise_has_the_butterworths_noise_gain() {
    let sigma = 5e-6;
    let model = SensorModel::Laboratory(LabSensors { position_noise: sigma, ..quiet() });
    let s = truth(0.1, 0.0);
    let mut st = start(&model, s, 11);
    let errors: Vec<f64> = (0..100_000)
        .map(|_| {
            let [m] = model.measure(&mut st, &[s], None, DT);
            m.position - s.position
        })
        .collect();
    let (_, out) = std_dev(&errors);
    let expected = 0.462877 * sigma;
    assert!((out / expected - 1.0).abs() < 0.05, "sigma_out {out:e} m, expected {expected:e} m");
}

/// Quantisation rounds to the nearest multiple of the step: a piston held at
/// 100.0004 mm reads 100.000 mm, at 100.0006 mm reads 100.001 mm.
#[test]
fn position_is_quantised_to_the_resolution() {
    let model = SensorModel::Laboratory(LabSensors { position_resolution: 1e-6, ..quiet() });
    for (x, reads) in [(0.1000004, 0.1), (0.1000006, 0.100001), (-0.0000026, -0.000003)] {
        let s = truth(x, 0.0);
        // Filters settle on the true position; the quantised samples pull them over.
        let mut st = start(&model, s, 0);
        let mut m = Measurement::default();
        for _ in 0..300 {
            [m] = model.measure(&mut st, &[s], None, DT);
        }
        assert!((m.position - reads).abs() < 1e-12, "{x} m reads {} m, expected {reads} m", m.position);
    }
    // The variance the Kalman filter is designed for: sigma^2 + Delta^2 / 12.
    let lab = LabSensors::paper();
    assert!((lab.position_variance() - (25e-12 + 1e-12 / 12.0)).abs() < 1e-24);
}

/// A ramp `x = x0 + r t` through the Butterworth chain: in steady state the
/// filtered position lags by the filter's group delay at DC and the
/// differentiated velocity is `r`. Bilinear transform with pre-warping maps
/// the analog `s` to `w_c (1 - z^-1) / (K (1 + z^-1))`, `K = tan(pi f_c / f_s)`,
/// so the analog delay `sqrt(2) / w_c` of a second-order Butterworth becomes
/// `sqrt(2) T / (2 K) = T / (sqrt(2) K)` = 2.176251 samples at 100 Hz, 1 kHz.
#[test]
fn a_ramp_lags_by_the_group_delay_and_differentiates_to_its_slope() {
    let model = SensorModel::Laboratory(quiet());
    let (x0, rate) = (0.05, 0.2);
    let mut st = start(&model, truth(x0, rate), 0);
    let delay = DT / (std::f64::consts::SQRT_2 * (std::f64::consts::PI * 100.0 / FS).tan());
    assert!((delay / DT - 2.176251).abs() < 1e-6);
    for k in 0..400 {
        let t = k as f64 * DT;
        let s = truth(x0 + rate * t, rate);
        let [m] = model.measure(&mut st, &[s], None, DT);
        assert_eq!(m.acceleration, None, "the Butterworth chain gives no acceleration");
        if k >= 200 {
            assert!(
                (m.position - (x0 + rate * (t - delay))).abs() < 1e-10,
                "t = {t}: lag {}",
                x0 + rate * t - m.position
            );
            assert!((m.velocity - rate).abs() < 1e-9, "t = {t}: velocity {}", m.velocity);
        }
    }
}

/// The ideal model passes the truth through, acceleration included.
#[test]
fn ideal_sensors_are_the_truth() {
    let model = SensorModel::Ideal;
    let s = truth(0.07, -0.3);
    let mut st = start(&model, s, 0);
    let [m] = model.measure(&mut st, &[s], None, DT);
    assert_eq!(
        m,
        Measurement {
            position: 0.07,
            velocity: -0.3,
            acceleration: Some(3.0),
            pressure_a: 70.0 * BAR,
            pressure_b: 40.0 * BAR,
            supply_pressure: None
        }
    );
    assert!(model.provides().acceleration && model.provides().pressures && !model.estimates_state());
    let lab = SensorModel::Laboratory(LabSensors::paper());
    assert!(!lab.provides().acceleration && lab.provides().pressures && !lab.estimates_state());
    let kalman = SensorModel::Laboratory(LabSensors { estimator: Estimator::Kalman { process_noise: 1.0 }, ..quiet() });
    assert!(kalman.provides().acceleration && kalman.estimates_state());
}

/// The same seed gives the same measurements; another seed other noise; the
/// two axes of one sensor state draw different noise.
#[test]
fn the_seed_determines_the_noise() {
    let model = SensorModel::Laboratory(LabSensors::paper());
    let s = [truth(0.1, 0.0), truth(0.1, 0.0)];
    let run = |seed: u64| {
        let mut st = model.initial_state(&s, None, seed, FS).unwrap();
        (0..50).map(|_| model.measure(&mut st, &s, None, DT)).collect::<Vec<[Measurement; 2]>>()
    };
    let (a, b, c) = (run(42), run(42), run(43));
    assert_eq!(a, b);
    assert!(a.iter().zip(&c).all(|(x, y)| x[0].pressure_a != y[0].pressure_a));
    assert!(a.iter().all(|m| m[0].pressure_a != m[1].pressure_a && m[0].pressure_a != m[0].pressure_b));
}

/// A cut-off at or above the Nyquist frequency is refused.
#[test]
fn filters_above_nyquist_are_refused() {
    let model = SensorModel::Laboratory(LabSensors { filter_cutoff: 600.0, ..quiet() });
    assert!(model.initial_state(&[truth(0.1, 0.0)], None, 0, FS).is_err());
    let model = SensorModel::Laboratory(LabSensors { pressure_filter_cutoff: 500.0, ..quiet() });
    assert!(model.initial_state(&[truth(0.1, 0.0)], None, 0, FS).is_err());
}

/// The Kalman estimator propagates a constant acceleration exactly: on
/// `x = x0 + v0 t + a t^2 / 2` it settles on the true position, velocity and
/// acceleration, without the Butterworth's lag. The measurement noise is
/// 1 nm, so the estimates scatter by far less than the tolerances.
#[test]
fn the_kalman_estimator_tracks_a_parabola_without_lag() {
    let lab = LabSensors { position_noise: 1e-9, estimator: Estimator::Kalman { process_noise: 1.0 }, ..quiet() };
    let model = SensorModel::Laboratory(lab);
    let (x0, v0, a) = (0.05, 0.2, 2.0);
    let mut st = start(&model, truth(x0, v0), 3);
    for k in 0..1000 {
        let t = k as f64 * DT;
        let s = truth(x0 + v0 * t + 0.5 * a * t * t, v0 + a * t);
        let [m] = model.measure(&mut st, &[s], None, DT);
        if k >= 500 {
            assert!((m.position - s.position).abs() < 1e-7, "t = {t}: x error {}", m.position - s.position);
            assert!((m.velocity - s.velocity).abs() < 1e-4, "t = {t}: v error {}", m.velocity - s.velocity);
            let acc = m.acceleration.expect("the Kalman filter estimates the acceleration");
            assert!((acc - a).abs() < 0.05, "t = {t}: acceleration {acc}");
        }
    }
}
