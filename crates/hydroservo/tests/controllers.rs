//! The control laws against the identities they must satisfy: the Lie
//! derivatives against the plant's own force rate, the exactly linearised
//! error dynamics of FLPC, FLSC's reduced model in the stiff-oil limit, and
//! AFLSC's adaptation to an unmodelled load. The laws against the paper's
//! equations evaluated by hand, and their guards, are in `guards.rs`.

use nalgebra::{Matrix2, Matrix3, Vector2, Vector3};
use proptest::prelude::*;

use hydroservo::control::aflsc::Aflsc;
use hydroservo::control::flpc::Flpc;
use hydroservo::control::flsc::{Flsc, FlscLaw};
use hydroservo::control::linear::{Linear, LinearGains};
use hydroservo::control::linearised::LinearisedAxis;
use hydroservo::control::{AxisModel, ControlInput, ControlLaw, Controller, ControllerState};
use hydroservo::math::BAR;
use hydroservo::plant::assembly::ActuatorOnMass;
use hydroservo::plant::{AxisLoad, Plant};
use hydroservo::reference;
use hydroservo::sensing::SensorModel;
use hydroservo::signals::{Measurement, RefSample};
use hydroservo::sim::closed_loop::{Axis, SimConfig, simulate};
use hydroservo::sim::integrator::Integrator;
use hydroservo::time_signal::Signal;

const MASS: f64 = 680.0;
const LOAD: f64 = 1500.0;
const OFFSET: f64 = 1e-3;
/// Measured deviations of the two FLPC runs below [m].
const WORST_REF: f64 = 4.81e-7;
const WORST_REF_DAMPED: f64 = 4.08e-7;

fn plant() -> ActuatorOnMass {
    ActuatorOnMass::new(reference::actuator(0), MASS, LOAD)
}

fn exact_model(p: &ActuatorOnMass) -> AxisModel {
    AxisModel::nominal(&p.axes[0], p.supply.0, AxisLoad { mass: p.body().mass, force: p.body().load_force })
}

/// A constant reference at mid stroke (a cosine of zero amplitude).
fn hold(centre: f64) -> Option<Signal> {
    Some(Signal::Cosine { centre, amplitude: 0.0, period: 1.0 })
}

proptest! {
    /// `L_f h + L_g h u = A_p (p_A' - p_B')` of the plant, on both branches.
    #[test]
    fn lie_derivatives_split_the_plants_force_rate(
        x in 0.0..0.25f64, v in -0.5..0.5f64,
        pa in 10.0 * BAR..120.0 * BAR, pb in 10.0 * BAR..120.0 * BAR,
        u in -1.0..1.0f64,
    ) {
        let p = plant();
        let flpc = Flpc::new(exact_model(&p), [350.0, 41600.0, 1.74e6]);
        let a = &p.axes[0];
        let (dpa, dpb) = a.pressure_rates(x, v, pa, pb, u, &p.supply.0);
        let force_rate = a.cylinder.area_a * (dpa - dpb);
        let lie = flpc.lie_derivatives(x, v, pa, pb, u >= 0.0);
        let split = lie.lf_h + lie.lg_h * u;
        let scale = lie.lf_h.abs() + (lie.lg_h * u).abs();
        prop_assert!((force_rate - split).abs() <= 1e-9 * scale, "{force_rate} vs {split}");
        // The drift alone is the force rate at u = 0.
        let (dpa0, dpb0) = a.pressure_rates(x, v, pa, pb, 0.0, &p.supply.0);
        prop_assert!((a.cylinder.area_a * (dpa0 - dpb0) - lie.lf_h).abs() <= 1e-9 * lie.lf_h.abs().max(1.0));
        // L_g h > 0 on both branches inside (p_T, p_S).
        prop_assert!(lie.lg_h > 0.0);
    }
}

/// `e(t) = [1 0 0] exp(A t) e(0)` for the companion matrix of
/// `s^3 + k_a s^2 + k_v s + k_p` (model.md erratum 4).
fn third_order_error(k: [f64; 3], e0: Vector3<f64>, t: f64) -> f64 {
    let a = Matrix3::new(0.0, 1.0, 0.0, 0.0, 0.0, 1.0, -k[2], -k[1], -k[0]);
    ((a * t).exp() * e0)[0]
}

fn second_order_error(k: [f64; 2], e0: Vector2<f64>, t: f64) -> f64 {
    let a = Matrix2::new(0.0, 1.0, -k[1], -k[0]);
    ((a * t).exp() * e0)[0]
}

/// Largest deviation [m] of FLPC's error from `e''' + k_a e'' + k_v e' + k_p e = 0`
/// (poles -150, -100 ± 40i) after a 1 mm offset, on the single actuator
/// with viscous friction `viscous` [N s/m] and exact estimates; and the
/// largest |u|.
fn flpc_deviation(viscous: f64) -> (f64, f64) {
    let mut p = plant();
    p.axes[0].friction.viscous = viscous;
    let gains = [350.0, 41600.0, 1_740_000.0];
    let centre = 0.125;
    let axes = [Axis { controller: Controller::Flpc(Flpc::new(exact_model(&p), gains)), reference: hold(centre) }];
    let x0 = p.rest_state(0.0, &[centre + OFFSET]).unwrap();
    let config =
        SimConfig { sample_rate: 20_000.0, duration: 0.1, integrator: Integrator::Rk4 { substeps: 2 }, seed: 0 };
    let out = simulate(&p, x0, &axes, &SensorModel::Ideal, &config).unwrap();
    let mut worst: f64 = 0.0;
    for r in &out.records {
        let analytic = third_order_error(gains, Vector3::new(OFFSET, 0.0, 0.0), r.t);
        worst = worst.max((r.axes[0].error.unwrap() - analytic).abs());
    }
    let u_max = out.records.iter().map(|r| r.axes[0].control.u.abs()).fold(0.0, f64::max);
    (worst, u_max)
}

/// With exact estimates FLPC's error follows the linearised dynamics. The
/// deviation left, WORST_REF, comes from holding `u` over the 50 us sample
/// (the force rate changes within it); the limit is three times it.
#[test]
fn flpc_error_follows_the_linearised_dynamics() {
    let (worst, u_max) = flpc_deviation(2000.0);
    assert!(worst < 3.0 * WORST_REF, "largest deviation {worst:e} m from the analytic error");
    // And the law really worked the valve, unsaturated.
    assert!(u_max > 0.01 && u_max < 1.0, "u_max = {u_max}");
}

/// The same with a viscous friction of 40 kN s/m, where `B^_t x_p''` is a
/// large part of `nu`: leaving any term out of `nu` moves the error far off.
#[test]
fn flpc_error_follows_the_linearised_dynamics_under_heavy_damping() {
    let (worst, u_max) = flpc_deviation(40_000.0);
    assert!(worst < 3.0 * WORST_REF_DAMPED, "largest deviation {worst:e} m from the analytic error");
    assert!(u_max > 0.01 && u_max < 1.0, "u_max = {u_max}");
}

/// FLSC neglects the pressure dynamics; as the oil gets stiffer its error
/// approaches `e'' + k_v e' + k_p e = 0`.
#[test]
fn flsc_error_approaches_the_reduced_model_as_beta_grows() {
    let gains = [200.0, 11600.0];
    let centre = 0.125;
    let deviation = |beta: f64| {
        let mut p = plant();
        p.axes[0].cylinder.bulk_modulus = beta;
        p.axes[0].cylinder.leakage = 0.0;
        let law = FlscLaw { model: exact_model(&p), gains, lambda: 1e-8 };
        let axes = [Axis { controller: Controller::Flsc(Flsc::new(law)), reference: hold(centre) }];
        let x0 = p.rest_state(0.0, &[centre + OFFSET]).unwrap();
        let config =
            SimConfig { sample_rate: 20_000.0, duration: 0.15, integrator: Integrator::Rk4 { substeps: 4 }, seed: 0 };
        let out = simulate(&p, x0, &axes, &SensorModel::Ideal, &config).unwrap();
        out.records
            .iter()
            .map(|r| (r.axes[0].error.unwrap() - second_order_error(gains, Vector2::new(OFFSET, 0.0), r.t)).abs())
            .fold(0.0, f64::max)
    };
    let devs: Vec<f64> = [1e9, 1e10, 1e11].iter().map(|&b| deviation(b)).collect();
    assert!(devs[0] > devs[1] && devs[1] > devs[2], "deviations {devs:?} should shrink with beta");
    assert!(devs[2] < 0.03 * OFFSET, "at beta = 1e11 Pa: {:e} m", devs[2]);
}

/// Adaptation moves the estimates, in the direction that reduces a
/// persistent error: an under-estimated load makes a^3 grow.
#[test]
fn aflsc_adapts_a3_to_an_unmodelled_load() {
    let p = plant();
    let mut model = exact_model(&p);
    model.load_force = 0.0; // the controller does not know the 1500 N load
    let law = FlscLaw { model, gains: [200.0, 11600.0], lambda: 1e-8 };
    let run = |gamma3: f64| {
        let axes = [Axis {
            controller: Controller::Aflsc(Aflsc::new(law, [0.0, 0.0, gamma3], [0.0; 3])),
            reference: hold(0.125),
        }];
        let x0 = p.rest_state(0.0, &[0.125]).unwrap();
        let config =
            SimConfig { sample_rate: 5000.0, duration: 2.0, integrator: Integrator::Rk4 { substeps: 2 }, seed: 0 };
        simulate(&p, x0, &axes, &SensorModel::Ideal, &config).unwrap()
    };
    let fixed = run(0.0);
    let adapted = run(1000.0);
    let last = |o: &hydroservo::sim::closed_loop::SimOutput<6, 1>| o.records.last().unwrap().axes[0];
    assert!(
        last(&adapted).control.channels[3] > 0.5 * LOAD * 1e-8 / model.cylinder.area_a,
        "a3 = {}",
        last(&adapted).control.channels[3]
    );
    assert!(last(&adapted).error.unwrap().abs() < 0.1 * last(&fixed).error.unwrap().abs());
}

fn controllers() -> Vec<Controller> {
    let robot = reference::robot();
    let m = AxisModel::nominal_models(&robot)[0];
    let law = FlscLaw { model: m, gains: [40.0, 800.0], lambda: 1e-8 };
    let plant = LinearisedAxis::at(&m, 0.125);
    vec![
        Controller::Linear(Linear { gains: LinearGains { k_p: 4.0, k_ff: 2.3 }, plant, design_gain_margin: None }),
        Controller::Flpc(Flpc::new(m, [350.0, 41600.0, 1.74e6])),
        Controller::Flsc(Flsc::new(law)),
        Controller::Aflsc(Aflsc::new(law, [10.0, 1000.0, 1000.0], [1.0, 1.0, 1.0])),
    ]
}

proptest! {
    /// Any finite measurement in the physical range gives a finite command in
    /// [-1, 1], for every controller, with or without an acceleration.
    #[test]
    fn commands_are_finite_and_saturated(
        x in -0.01..0.26f64, v in -2.0..2.0f64, acc in -200.0..200.0f64, has_acc in any::<bool>(),
        pa in 0.0..180.0 * BAR, pb in 0.0..180.0 * BAR,
        xd in 0.0..0.25f64, vd in -1.0..1.0f64, ad in -20.0..20.0f64, jd in -200.0..200.0f64,
        integral in proptest::array::uniform3(-1.0..1.0f64),
        t in 0.0..12.0f64,
    ) {
        let input = ControlInput {
            t,
            dt: 1e-3,
            reference: Some(RefSample { position: xd, velocity: vd, acceleration: ad, jerk: jd }),
            measured: Measurement { position: x, velocity: v, acceleration: has_acc.then_some(acc), pressure_a: pa, pressure_b: pb, supply_pressure: None },
        };
        for c in controllers() {
            let state = match &c {
                Controller::Aflsc(_) => ControllerState::Aflsc(integral),
                _ => c.initial_state(),
            };
            let (next, out) = c.step(&state, &input);
            prop_assert!(out.u.is_finite() && out.u.abs() <= 1.0, "{}: u = {}", c.name(), out.u);
            prop_assert!(out.channels.iter().all(|v| v.is_finite()), "{}: {:?}", c.name(), out.channels);
            if let ControllerState::Aflsc(next) = next {
                prop_assert!(next.iter().all(|v| v.is_finite()));
            }
        }
    }
}
