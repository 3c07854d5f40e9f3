//! Inner-loop benchmarks: one right-hand side of the robot (also with
//! single-rod cylinders, lap, a pump supply) and of the three-link arm, one
//! Heun, SSPRK3 and RK4 step, one 1 ms sample of ten SSPRK3 and of ten AB3
//! steps, one step of each controller, one laboratory sensor sample.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use hydroservo::control::aflsc::Aflsc;
use hydroservo::control::flpc::Flpc;
use hydroservo::control::flsc::{Flsc, FlscLaw};
use hydroservo::control::linear::{Linear, ProportionalGain};
use hydroservo::control::{AxisModel, ControlInput, ControlLaw, Controller};
use hydroservo::math::{BAR, LITRE_PER_MINUTE};
use hydroservo::plant::Plant;
use hydroservo::plant::assembly::Assembly;
use hydroservo::plant::supply::{Accumulator, PumpParams, PumpSupply, ReliefValve};
use hydroservo::plant::two_link::TwoLinkArm;
use hydroservo::reference;
use hydroservo::sensing::{LabSensors, SensorModel};
use hydroservo::signals::{Measurement, RefSample};
use hydroservo::sim::integrator::{Integrator, Stepper, heun_step, rk4_step, ssprk3_step};

fn plant(c: &mut Criterion) {
    let robot = reference::robot();
    let mut x = robot.rest_state(0.0, &[0.125, 0.06]).expect("mid stroke is reachable");
    x[2] = 0.5;
    x[3] = -0.3;
    let u = [0.2, -0.1];
    c.bench_function("robot right-hand side", |b| {
        b.iter(|| robot.derivatives(black_box(0.5), black_box(&x), black_box(&u)))
    });
    c.bench_function("robot Heun step", |b| {
        b.iter(|| heun_step(&robot, black_box(0.5), black_box(&x), black_box(&u), 1e-4))
    });
    c.bench_function("robot SSPRK3 step", |b| {
        b.iter(|| ssprk3_step(&robot, black_box(0.5), black_box(&x), black_box(&u), 1e-4))
    });
    c.bench_function("robot RK4 step", |b| {
        b.iter(|| rk4_step(&robot, black_box(0.5), black_box(&x), black_box(&u), 1e-4))
    });
    // A whole sample at the peer's 1e-4 s step: 30 evaluations against 14.
    for (name, method) in [
        ("robot 1 ms sample, 10 SSPRK3 steps", Integrator::Ssprk3 { substeps: 10 }),
        ("robot 1 ms sample, 10 AB3 steps", Integrator::Ab3 { substeps: 10 }),
    ] {
        let mut stepper = Stepper::new(method, robot.state_scales());
        c.bench_function(name, |b| {
            b.iter(|| stepper.advance(&robot, black_box(0.5), black_box(0.501), black_box(&x), black_box(&u)))
        });
    }
    // The same robot with single-rod cylinders (alpha = 0.6), then also
    // with overlapped valves (four metering edges instead of two).
    let mut single_rod = robot.clone();
    for a in &mut single_rod.axes {
        a.cylinder.area_b = 0.6 * a.cylinder.area_a;
    }
    let xs = single_rod.rest_state(0.0, &[0.125, 0.06]).expect("mid stroke is reachable");
    c.bench_function("robot right-hand side, single-rod cylinders", |b| {
        b.iter(|| single_rod.derivatives(black_box(0.5), black_box(&xs), black_box(&u)))
    });
    let mut lapped = single_rod.clone();
    for a in &mut lapped.axes {
        a.valve.params.lap = 0.02;
    }
    c.bench_function("robot right-hand side, single-rod cylinders, lapped valves", |b| {
        b.iter(|| lapped.derivatives(black_box(0.5), black_box(&xs), black_box(&u)))
    });
    // The robot fed by a pump (p_S a state), and the three-link arm.
    let pump = PumpSupply::new(PumpParams {
        pump_flow: 30.0 * LITRE_PER_MINUTE,
        volume: 1e-3,
        bulk_modulus: 1e9,
        tank_pressure: BAR,
        relief: ReliefValve {
            cracking_pressure: 120.0 * BAR,
            full_flow_pressure: 130.0 * BAR,
            full_flow: 30.0 * LITRE_PER_MINUTE,
            time_constant: 0.0,
        },
        accumulator: Some(Accumulator { precharge: 60.0 * BAR, gas_volume: 1e-3, polytropic_exponent: 1.4 }),
        initial_pressure: None,
    });
    let pumped: Assembly<TwoLinkArm, PumpSupply, 2, 14> =
        Assembly::of(robot.mechanism.clone(), robot.axes, pump).expect("the robot on a pump");
    let xp = pumped.rest_state(0.0, &[0.125, 0.06]).expect("mid stroke is reachable");
    c.bench_function("robot right-hand side, pump supply", |b| {
        b.iter(|| pumped.derivatives(black_box(0.5), black_box(&xp), black_box(&u)))
    });
    let three = reference::three_link_robot();
    let x3 = three.rest_state(0.0, &three.mid_stroke()).expect("mid stroke is reachable");
    c.bench_function("three-link right-hand side", |b| {
        b.iter(|| three.derivatives(black_box(0.5), black_box(&x3), black_box(&[0.2, -0.1, 0.1])))
    });
}

fn controllers(c: &mut Criterion) {
    let model = AxisModel::nominal_models(&reference::robot())[0];
    let law = FlscLaw { model, gains: [40.0, 800.0], lambda: 1e-8 };
    let laws = [
        Controller::Linear(Linear::design(&model, ProportionalGain::GainMargin(2.0), true).expect("GM 2")),
        Controller::Flpc(Flpc::new(model, [350.0, 41600.0, 1.74e6])),
        Controller::Flsc(Flsc::new(law)),
        Controller::Aflsc(Aflsc::new(law, [10.0, 1000.0, 1000.0], [0.0; 3])),
    ];
    let input = ControlInput {
        t: 0.3,
        dt: 1e-3,
        reference: Some(RefSample { position: 0.1, velocity: 0.2, acceleration: 0.3, jerk: 1.0 }),
        measured: Measurement {
            position: 0.101,
            velocity: 0.19,
            acceleration: Some(0.2),
            pressure_a: 65e5,
            pressure_b: 55e5,
            supply_pressure: None,
        },
    };
    let mut g = c.benchmark_group("controller step");
    for law in &laws {
        let state = law.initial_state();
        g.bench_function(law.name(), |b| b.iter(|| law.step(black_box(&state), black_box(&input))));
    }
    g.finish();
}

fn sensors(c: &mut Criterion) {
    let robot = reference::robot();
    let x = robot.rest_state(0.0, &[0.125, 0.06]).expect("mid stroke is reachable");
    let truth = robot.signals(0.0, &x, &[0.0, 0.0]);
    let lab = SensorModel::Laboratory(LabSensors::paper());
    let mut state = lab.initial_state(&truth, None, 1, 1000.0).expect("100 Hz is below Nyquist");
    c.bench_function("laboratory sensors, both axes", |b| {
        b.iter(|| lab.measure(&mut state, black_box(&truth), None, 1e-3))
    });
}

criterion_group!(benches, plant, controllers, sensors);
criterion_main!(benches);
