//! Every built-in law steps its target form: `ControlLaw::step` and the
//! `hydroservo_control::Law` that `ControlLaw::target` gives (what codegen
//! writes for a rig) return the same command and channels, bit for bit,
//! over random measurements, references and states, for every kind.

use nalgebra::Complex;
use proptest::prelude::*;

use hydroservo::control::aflsc::Aflsc;
use hydroservo::control::flpc::Flpc;
use hydroservo::control::flsc::{Flsc, FlscLaw};
use hydroservo::control::linear::{Linear, ProportionalGain};
use hydroservo::control::pid::{Pid, PidState};
use hydroservo::control::{AxisModel, ControlInput, ControlLaw, Controller, ControllerState};
use hydroservo::reference;
use hydroservo::signals::{Measurement, RefSample};
use hydroservo_control::LawState;

fn laws() -> Vec<Controller> {
    let model: AxisModel = AxisModel::nominal_models(&reference::robot())[0];
    let pair = [Complex::new(-100.0, 40.0), Complex::new(-100.0, -40.0)];
    let triple = [Complex::new(-150.0, 0.0), pair[0], pair[1]];
    let flsc = FlscLaw::design(model, &pair, 1e-8).unwrap();
    let a0 = Aflsc::new(flsc, [10.0, 1000.0, 1000.0], [0.5, 0.0, 0.0]).a_hat0;
    let bounds = ([0.5 * a0[0], 0.9 * a0[1], a0[2] - 1e-3], [1.5 * a0[0], 1.1 * a0[1], a0[2] + 1e-3]);
    vec![
        Linear::design(&model, ProportionalGain::GainMargin(2.0), true).unwrap().into(),
        Flpc::design(model, &triple).unwrap().into(),
        Flsc::new(flsc).into(),
        Aflsc::new(flsc, [10.0, 1000.0, 1000.0], [0.5, 0.0, 0.0]).into(),
        Aflsc::new(flsc, [10.0, 1000.0, 1000.0], [0.0; 3]).bounded([0.0, 0.2, 0.0], Some(bounds)).unwrap().into(),
        Pid::design(10.0, 50.0, 0.2, 4e-3, true).unwrap().into(),
    ]
}

/// The law's state as the target holds it.
fn target_state(s: &ControllerState) -> LawState {
    match s {
        ControllerState::Aflsc(integral) => LawState { integral: *integral, ..Default::default() },
        ControllerState::Pid(pid) => LawState { pid: *pid, ..Default::default() },
        _ => LawState::default(),
    }
}

proptest! {
    #[test]
    fn each_law_steps_its_target_form_bit_for_bit(
        x in 0.0..0.25f64, v in -0.3..0.3f64, acc in -5.0..5.0f64,
        pa in 2e5..118e5f64, pb in 2e5..118e5f64, ps in prop::option::of(90e5..125e5f64),
        xd in 0.0..0.25f64, vd in -0.3..0.3f64, ad in -5.0..5.0f64, jd in -50.0..50.0f64,
        held in any::<bool>(), i1 in -1e-3..1e-3f64, i2 in -1e-3..1e-3f64, e0 in -0.01..0.01f64,
    ) {
        let measured = Measurement {
            position: x, velocity: v, acceleration: Some(acc), pressure_a: pa, pressure_b: pb, supply_pressure: ps,
        };
        let reference = (!held).then_some(RefSample { position: xd, velocity: vd, acceleration: ad, jerk: jd });
        let input = ControlInput { t: 0.5, dt: 1e-3, reference, measured };
        for law in laws() {
            let state = match law.initial_state() {
                ControllerState::Aflsc(_) => ControllerState::Aflsc([i1, i2, -i1]),
                ControllerState::Pid(_) => ControllerState::Pid(PidState {
                    integral: i1 * 100.0, derivative: i2, last_error: e0, started: true,
                }),
                s => s,
            };
            let (next, out) = law.step(&state, &input);
            let target = law.target().expect("every built-in closed-loop law has a target form");
            let (m, r) = input.target();
            let (target_next, target_out) = target.step(&target_state(&state), &m, &r, input.dt);
            prop_assert_eq!(out.u.to_bits(), target_out.u.to_bits(), "{}: u", law.name());
            for j in 0..out.channels.len() {
                prop_assert_eq!(out.channels[j].to_bits(), target_out.channels[j].to_bits(), "{}: channel {}", law.name(), j);
            }
            prop_assert_eq!(target_state(&next), target_next, "{}: state", law.name());
            prop_assert_eq!(target.channel_count(), law.channels().len(), "{}", law.name());
        }
    }
}
