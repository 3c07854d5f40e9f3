//! `identify` against a truth it does not see: synthetic logs of the
//! reference robot and of the single-rod drive (examples/identify/), made
//! by running the "true" scenario, fitted from guesses 20-30 % off.
//! Short logs keep the tests fast; docs/identify.md has the 8 s runs.

use std::path::{Path, PathBuf};

use hydroservo_study::csv::csv_bytes;
use hydroservo_study::identify::experiment::{Experiment, Weights};
use hydroservo_study::identify::log::read_log;
use hydroservo_study::identify::{self, Outcome, Request, synthetic};
use hydroservo_study::progress::Silent;
use hydroservo_study::run;
use hydroservo_study::scenario::{self, Scenario};
use hydroservo_study::sweep::draw::get_key;

const ROBOT_KEYS: &str = "hss1.cylinder.bulk_modulus,hss1.valve.rated_flow_lpm,hss1.cylinder.viscous_friction,\
                          hss2.cylinder.bulk_modulus,hss2.valve.rated_flow_lpm,hss2.cylinder.viscous_friction";

fn example(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/identify").join(name)
}

/// The truth scenario, `seconds` long.
fn truth(name: &str, seconds: f64) -> Scenario {
    let mut s = scenario::load_file(&example(name)).unwrap();
    s.config.duration = seconds;
    for (_, w) in &mut s.windows {
        w.end = w.end.min(seconds);
    }
    s
}

/// A log in `dir`: the laboratory's sensors on the truth's run, or (`seed`
/// `None`) the run's own exact trajectory.csv.
fn write_log(dir: &Path, s: &Scenario, seed: Option<u64>) -> PathBuf {
    let table = match seed {
        Some(seed) => synthetic::lab_log(s, seed).unwrap(),
        None => {
            let mut ideal = s.clone();
            ideal.sensors = hydroservo::sensing::SensorModel::Ideal;
            run::run(&ideal).unwrap().table
        }
    };
    let path = dir.join(format!("log-{}.csv", seed.map_or("exact".into(), |s| s.to_string())));
    std::fs::write(&path, csv_bytes(&table).unwrap()).unwrap();
    path
}

fn fit(base: &str, logs: Vec<PathBuf>, keys: &str, exact: bool) -> Outcome {
    let mut request = Request { base: example(base), data: logs, fit: vec![keys.into()], ..Request::default() };
    if exact {
        request.position_sigma = Some(1e-6);
        request.pressure_sigma = Some(1e4);
        request.start_half_width = Some(0);
    }
    identify::identify(&request, &Silent).unwrap()
}

fn true_value(s: &Scenario, key: &str) -> f64 {
    match get_key(&s.resolved, key) {
        Some(toml::Value::Float(x)) => *x,
        other => panic!("{key}: {other:?}"),
    }
}

/// The replay of a run's own trajectory.csv with the true parameters gives
/// its positions and pressures again, to rounding: the identity the output
/// error rests on.
#[test]
fn a_runs_own_log_replays_to_rounding() {
    let dir = tempfile::tempdir().unwrap();
    let s = truth("robot-chirp-truth.toml", 1.0);
    let log = read_log(&write_log(dir.path(), &s, None), 2, s.config.sample_rate).unwrap();
    let exp = Experiment::new(vec![log], 250, Weights::of(&s), 2, 0);
    let sim = exp.simulate(&s, &[]).unwrap();
    for i in 0..2 {
        let (m, y) = (&exp.logs[0].axes[i], &sim[0][i]);
        let dx = m.position.iter().zip(&y.position).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
        let pa = m.pressure_a.as_ref().unwrap();
        let dp = pa.iter().zip(&y.pressure_a).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
        assert!(dx < 1e-12 && dp < 1e-4, "axis {}: {dx} m, {dp} Pa", i + 1);
    }
    assert!(exp.rms(&sim).iter().all(|r| *r < 1e-4), "{:?}", exp.rms(&sim));
}

/// Without noise the six parameters of the robot come back to 1e-4 (in
/// fact to about 1e-9) from guesses 20-30 % off.
#[test]
fn the_robots_six_parameters_from_an_exact_log() {
    let dir = tempfile::tempdir().unwrap();
    let s = truth("robot-chirp-truth.toml", 1.5);
    let out = fit("robot-chirp-guess.toml", vec![write_log(dir.path(), &s, None)], ROBOT_KEYS, true);
    assert_eq!(out.result.parameters.len(), 6);
    for p in &out.result.parameters {
        let t = true_value(&s, &p.key);
        assert!((p.initial / t - 1.0).abs() >= 0.2, "{}: the guess is not 20 % off", p.key);
        assert!((p.estimate / t - 1.0).abs() < 1e-4, "{}: {} against {t}", p.key, p.estimate);
    }
    assert!(out.result.converged);
}

/// With the laboratory's noise and quantisation every estimate is within
/// 5 % of the truth, and the truth is inside its 95 % interval.
#[test]
fn the_robots_six_parameters_from_a_noisy_log() {
    let dir = tempfile::tempdir().unwrap();
    let s = truth("robot-chirp-truth.toml", 3.0);
    let out = fit("robot-chirp-guess.toml", vec![write_log(dir.path(), &s, Some(1))], ROBOT_KEYS, false);
    let r = &out.result;
    for p in &r.parameters {
        let t = true_value(&s, &p.key);
        assert!((p.estimate / t - 1.0).abs() < 0.05, "{}: {} against {t}", p.key, p.estimate);
        assert!(p.ci95_low <= t && t <= p.ci95_high, "{}: {t} outside [{}, {}]", p.key, p.ci95_low, p.ci95_high);
        assert!(p.identified, "{}: {:?}", p.key, r.not_identifiable);
    }
    // The weights are the noise: the residual variance is about 1.
    assert!((r.residual_variance - 1.0).abs() < 0.1, "s^2 = {}", r.residual_variance);
    for sig in &r.signals {
        assert!(sig.rms_fitted < 0.1 * sig.rms_initial || sig.signal.starts_with('p'), "{sig:?}");
    }
}

/// The single-rod drive: bulk modulus, rated flow and viscous friction,
/// and the Coulomb friction and leakage reported as identified (the truth
/// inside the interval) or not identifiable with the reason.
#[test]
fn the_single_rods_parameters_with_coulomb_friction_and_leakage() {
    let dir = tempfile::tempdir().unwrap();
    let s = truth("single-rod-chirp-truth.toml", 3.0);
    let keys = "hss1.cylinder.bulk_modulus,hss1.valve.rated_flow_lpm,hss1.cylinder.viscous_friction,\
                hss1.cylinder.coulomb_friction,hss1.cylinder.leakage";
    let held_out = write_log(dir.path(), &s, Some(8));
    let mut request = Request {
        base: example("single-rod-chirp-guess.toml"),
        data: vec![write_log(dir.path(), &s, Some(7))],
        fit: vec![keys.into()],
        validate: Some(held_out),
        ..Request::default()
    };
    request.max_iterations = Some(40);
    let out = identify::identify(&request, &Silent).unwrap();
    let r = &out.result;
    for p in &r.parameters {
        let t = true_value(&s, &p.key);
        let reported = r.not_identifiable.iter().find(|f| f.key == p.key);
        if p.key.ends_with("coulomb_friction") || p.key.ends_with("leakage") {
            match reported {
                Some(f) => assert!(!p.identified && !f.reason.is_empty()),
                None => assert!(p.identified && p.ci95_low <= t && t <= p.ci95_high, "{p:?}"),
            }
        } else {
            assert!((p.estimate / t - 1.0).abs() < 0.05, "{}: {} against {t}", p.key, p.estimate);
            assert!(p.ci95_low <= t && t <= p.ci95_high, "{}: {t} outside [{}, {}]", p.key, p.ci95_low, p.ci95_high);
        }
    }
    // The held-out log is predicted to its noise: 5 um and 0.3 bar.
    let v = r.validation.as_ref().unwrap();
    let x = v.signals.iter().find(|s| s.signal == "x1").unwrap();
    assert!(x.rms_fitted < 8e-6 && x.rms_initial > 1e-4, "{x:?}");
}

/// A key the experiment does not move (the end stops are never reached)
/// is reported as not identifiable, with the reason.
#[test]
fn a_key_without_effect_is_reported_not_identifiable() {
    let dir = tempfile::tempdir().unwrap();
    let s = truth("single-rod-chirp-truth.toml", 1.0);
    let out = fit(
        "single-rod-chirp-truth.toml",
        vec![write_log(dir.path(), &s, Some(2))],
        "hss1.valve.rated_flow_lpm,hss1.cylinder.end_stop_stiffness",
        false,
    );
    let r = &out.result;
    let stop = r.parameters.iter().find(|p| p.key.ends_with("end_stop_stiffness")).unwrap();
    assert!(!stop.identified);
    assert!(r.not_identifiable.iter().any(|f| f.key == stop.key), "{:?}", r.not_identifiable);
    let flow = r.parameters.iter().find(|p| p.key.ends_with("rated_flow_lpm")).unwrap();
    assert!(flow.identified && (flow.estimate / 40.0 - 1.0).abs() < 1e-3, "{flow:?}");
}

/// The laboratory runs of docs/identify.md, cut to 4 s: FLSC and AFLSC
/// designed on the identified model track the rig better than designed on
/// the nominal one, in RMS and at their worst, on both axes.
#[test]
fn laws_designed_on_the_identified_model_track_better_in_the_laboratory() {
    for law in ["flsc", "aflsc"] {
        let metrics = |model: &str| {
            let s = truth(&format!("robot-{law}-lab-{model}.toml"), 4.0);
            let m = run::run_metrics(&s).unwrap();
            let settled = m.windows.iter().find(|w| w.name == "settled").unwrap();
            settled.axes.iter().map(|a| (a.rms_mm.unwrap(), a.max_abs_mm.unwrap())).collect::<Vec<_>>()
        };
        let (nominal, identified) = (metrics("nominal"), metrics("identified"));
        for (i, (n, f)) in nominal.iter().zip(&identified).enumerate() {
            assert!(f.0 < n.0 && f.1 < n.1, "{law}, axis {}: identified {f:?} against nominal {n:?}", i + 1);
        }
    }
}
