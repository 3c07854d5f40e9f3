//! A control law written outside the library, through the public
//! [`ControlLaw`] trait, runs in the simulator like a built-in one: a
//! bang-bang position controller with a dead band on the single actuator.

use hydroservo::control::{AxisModel, Channel, ControlInput, ControlLaw, ControlOutput, Needs};
use hydroservo::plant::Plant;
use hydroservo::plant::assembly::ActuatorOnMass;
use hydroservo::reference;
use hydroservo::sensing::SensorModel;
use hydroservo::signals::SignalSet;
use hydroservo::sim::closed_loop::{Axis, SimConfig, simulate};
use hydroservo::sim::integrator::Integrator;
use hydroservo::time_signal::Signal;

/// `u = -U sign(e)` outside the band |e| <= `band`, 0 inside; its state
/// counts the switchings, its channel publishes the error it acted on.
#[derive(Debug, Clone, Copy)]
struct BangBang {
    level: f64,
    band: f64,
}

const CHANNELS: [Channel; 1] = [Channel { name: "e_seen", unit: "m", description: "measured error" }];

impl ControlLaw for BangBang {
    type State = (f64, u32);

    fn name(&self) -> &'static str {
        "bang-bang"
    }

    fn needs(&self) -> Needs {
        Needs { reference: true, signals: SignalSet::default() }
    }

    fn channels(&self) -> &'static [Channel] {
        &CHANNELS
    }

    fn initial_state(&self) -> (f64, u32) {
        (0.0, 0)
    }

    fn step(&self, &(last_u, switches): &(f64, u32), input: &ControlInput) -> ((f64, u32), ControlOutput) {
        let e = input.measured.position - input.reference_or_hold().position;
        let u = if e.abs() <= self.band { 0.0 } else { -self.level * e.signum() };
        let switches = switches + u32::from(u != last_u);
        ((u, switches), ControlOutput::with_channels(u, &[e]))
    }
}

#[test]
fn a_law_defined_outside_the_library_runs_in_the_simulator() {
    let plant = ActuatorOnMass::new(reference::actuator(0), 680.0, 0.0);
    let target = 0.15;
    let law = BangBang { level: 0.2, band: 0.5e-3 };
    let axes =
        [Axis { controller: law, reference: Some(Signal::Cosine { centre: target, amplitude: 0.0, period: 1.0 }) }];
    let x0 = plant.rest_state(0.0, &[0.10]).unwrap();
    let config = SimConfig { sample_rate: 1000.0, duration: 2.0, integrator: Integrator::Rk4 { substeps: 5 }, seed: 0 };
    let out = simulate(&plant, x0, &axes, &SensorModel::Ideal, &config).unwrap();

    // The command is what the law said, held: +U while below the band.
    let first = out.records[0].axes[0];
    assert_eq!(first.control.u, 0.2);
    assert!((first.control.channels[0] - (0.10 - target)).abs() < 1e-15);
    // It drives the piston from 50 mm below the target into the dead band
    // (up to the overshoot of the last pulse) and stops there.
    let last = out.records.last().unwrap().axes[0];
    assert!(last.error.unwrap().abs() < 2e-3, "final error {} m", last.error.unwrap());
    assert!(out.records.iter().all(|r| r.axes[0].truth.position > 0.09 && r.axes[0].truth.position < 0.16));
    // The valve at 20 % opening moves the piston at K_q u / A_p (K_q at the
    // valve's null pressure drop, the load being zero); the 50 mm take that long.
    let model = AxisModel::nominal_models(&plant)[0];
    let speed = model.valve.k_v() * (0.5 * model.pressure_span()).sqrt() * 0.2 / model.cylinder.area_a;
    let arrival = out.records.iter().find(|r| r.axes[0].error.unwrap() > -0.5e-3).unwrap().t;
    assert!(
        (arrival - 0.05 / speed).abs() < 0.05 * 0.05 / speed,
        "arrived at {arrival} s, expected {} s",
        0.05 / speed
    );
}

#[test]
fn a_law_that_needs_the_acceleration_is_refused_with_laboratory_sensors() {
    struct NeedsAcceleration;
    impl ControlLaw for NeedsAcceleration {
        type State = ();
        fn name(&self) -> &'static str {
            "needs a''"
        }
        fn needs(&self) -> Needs {
            Needs { reference: false, signals: SignalSet { acceleration: true, pressures: false } }
        }
        fn initial_state(&self) {}
        fn step(&self, _: &(), _: &ControlInput) -> ((), ControlOutput) {
            ((), ControlOutput::command(0.0))
        }
    }
    let plant = ActuatorOnMass::new(reference::actuator(0), 680.0, 0.0);
    let x0 = plant.rest_state(0.0, &[0.1]).unwrap();
    let axes = [Axis { controller: NeedsAcceleration, reference: None }];
    let lab = SensorModel::Laboratory(hydroservo::sensing::LabSensors::paper());
    let config = SimConfig { sample_rate: 1000.0, duration: 0.1, integrator: Integrator::Rk4 { substeps: 1 }, seed: 0 };
    let err = simulate(&plant, x0, &axes, &lab, &config).unwrap_err();
    assert!(err.to_string().contains("acceleration"), "{err}");
    assert!(simulate(&plant, x0, &axes, &SensorModel::Ideal, &config).is_ok());
}

/// A law whose internals blow up (a derivative term that overflows at
/// t = 0.05 s, then its command) ends the run there, naming the law, the
/// channel and the time, instead of the valve's null being held for the
/// rest of a run that then looks fine.
#[test]
fn a_law_that_becomes_non_finite_ends_the_run_naming_it() {
    struct BlowsUp {
        channel: bool,
    }
    const TERM: [Channel; 1] = [Channel { name: "d_term", unit: "", description: "a derivative term" }];
    impl ControlLaw for BlowsUp {
        type State = ();
        fn name(&self) -> &'static str {
            "blows-up"
        }
        fn needs(&self) -> Needs {
            Needs::default()
        }
        fn channels(&self) -> &'static [Channel] {
            &TERM
        }
        fn initial_state(&self) {}
        fn step(&self, _: &(), input: &ControlInput) -> ((), ControlOutput) {
            let blown = input.t >= 0.05 - 1e-9;
            let d = if blown && self.channel { f64::INFINITY } else { 0.0 };
            let u = if !blown {
                0.1
            } else if self.channel {
                d - d
            } else {
                f64::NAN
            };
            ((), ControlOutput::with_channels(u, &[d]))
        }
    }
    let plant = ActuatorOnMass::new(reference::actuator(0), 680.0, 0.0);
    let x0 = plant.rest_state(0.0, &[0.1]).unwrap();
    let config = SimConfig { sample_rate: 1000.0, duration: 0.2, integrator: Integrator::Rk4 { substeps: 1 }, seed: 0 };
    for (channel, named, value) in [(true, "d_term", f64::INFINITY), (false, "command u", f64::NAN)] {
        let axes = [Axis { controller: BlowsUp { channel }, reference: None }];
        let err = simulate(&plant, x0, &axes, &SensorModel::Ideal, &config).unwrap_err();
        match &err {
            hydroservo::error::SimError::ControlNonFinite { t_s, axis, law, channel, value: v } => {
                assert_eq!((*axis, *law, *channel), (1, "blows-up", named));
                assert!((t_s - 0.05).abs() < 1e-12, "{t_s}");
                assert!(v.is_nan() == value.is_nan() && (v.is_nan() || *v == value));
            }
            other => panic!("{other}"),
        }
        assert!(err.to_string().contains(&format!("axis 1's blows-up law became non-finite at t = 0.05 s ({named} =")));
    }
}
