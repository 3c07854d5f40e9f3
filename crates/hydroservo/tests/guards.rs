//! The control laws called directly, before the simulator's final clamp
//! (`sim::closed_loop::valve_command`) could hide a non-finite command: the
//! guards of FLPC (`L_g h` floor) and FLSC (radicand floor) saturate the
//! command with the sign of the demand, and FLSC and AFLSC against the
//! paper's Eqs. 27, 31 and 32-33 evaluated by hand in the test.

use hydroservo::control::aflsc::Aflsc;
use hydroservo::control::flpc::Flpc;
use hydroservo::control::flsc::{Flsc, FlscLaw};
use hydroservo::control::{AxisModel, ControlInput, ControlLaw};
use hydroservo::math::BAR;
use hydroservo::reference;
use hydroservo::signals::{Measurement, RefSample};

/// Axis 1 of the reference robot: double rod, A_p = 2e-3 m^2, 40 L/min at
/// 35 bar, supply 120 bar, tank 1 bar, zero lap.
fn model() -> AxisModel {
    AxisModel::nominal_models(&reference::robot())[0]
}

fn meas(position: f64, velocity: f64, pressure_a: f64, pressure_b: f64) -> Measurement {
    Measurement { position, velocity, acceleration: Some(0.0), pressure_a, pressure_b }
}

fn at(position: f64) -> RefSample {
    RefSample { position, ..Default::default() }
}

const PS: f64 = 120.0 * BAR;
const PT: f64 = BAR;

/// Pressure pairs `(p_A, p_B)` at which the law's division by the flow
/// gain has nothing to divide by, on the side that extending (first) or
/// retracting (second) needs: on supply and tank exactly, and measured a
/// little beyond them (noise on a sensor near the rails).
const EXTENDING_RAILS: [(f64, f64); 3] = [(PS, PT), (PS + 3.0 * BAR, PT - 0.5 * BAR), (PS + 20.0 * BAR, 0.0)];
const RETRACTING_RAILS: [(f64, f64); 3] = [(PT, PS), (PT - 0.5 * BAR, PS + 3.0 * BAR), (0.0, PS + 20.0 * BAR)];

/// At the rails `L_g h` is zero or negative (signed roots of the pressure
/// drops); floored, the command is the full opening in the direction of the
/// demand `nu - L_f h`, never NaN nor the opposite sign.
#[test]
fn flpc_saturates_with_the_demand_at_its_lgh_floor() {
    let flpc = Flpc::new(model(), [350.0, 41600.0, 1.74e6]);
    for (rails, position_error, sign) in [(EXTENDING_RAILS, -1e-3, 1.0), (RETRACTING_RAILS, 1e-3, -1.0)] {
        for (pa, pb) in rails {
            let m = meas(0.125 + position_error, 0.0, pa, pb);
            let (u, nu) = flpc.command(&m, &at(0.125));
            let lie = flpc.lie_derivatives(m.position, 0.0, pa, pb, sign > 0.0);
            assert!(lie.lg_h <= 0.0, "at the rail L_g h = {}", lie.lg_h);
            // nu = M^ (-k_p e) = -/+ 680 kg ... with e = +/-1 mm: the demand has the sign asked for.
            assert_eq!((nu - lie.lf_h).signum(), sign);
            assert_eq!(u, sign, "p_A = {pa}, p_B = {pb}: u = {u}");
        }
    }
    // A zero demand at the rail stays a closed valve, not 0/0.
    let (u, _) = flpc.command(&meas(0.125, 0.0, PS, PT), &RefSample { position: 0.125, ..Default::default() });
    assert!(u.is_finite());
}

/// FLSC's radicand `p_S - p_T -/+ p_L` is zero on the rails and negative
/// beyond them; floored, the command saturates with the sign of
/// `nu - lambda p_L` instead of `sqrt` of a negative number.
#[test]
fn flsc_saturates_with_the_demand_at_its_radicand_floor() {
    let law = FlscLaw { model: model(), gains: [200.0, 11600.0], lambda: 1e-8 };
    let flsc = Flsc::new(law);
    for (rails, position_error, sign) in [(EXTENDING_RAILS, -0.05, 1.0), (RETRACTING_RAILS, 0.05, -1.0)] {
        for (pa, pb) in rails {
            let m = meas(0.125 + position_error, 0.0, pa, pb);
            let (w, _) = law.regressor(&m, &at(0.125));
            let (u, nu) = law.command(&flsc.a_hat, &w, &m);
            let demand = nu - law.lambda * (pa - pb);
            assert_eq!(demand.signum(), sign, "demand {demand}");
            assert_eq!(u, sign, "p_A = {pa}, p_B = {pb}: u = {u}");
            // The same through the law's step, which the simulator calls.
            let input = ControlInput { t: 0.0, dt: 1e-3, reference: Some(at(0.125)), measured: m };
            assert_eq!(flsc.step(&(), &input).1.u, sign);
            let aflsc = Aflsc::new(law, [10.0, 1000.0, 1000.0], [1.0; 3]);
            let (next, out) = aflsc.step(&[0.0; 3], &input);
            assert_eq!(out.u, sign);
            assert!(next.iter().chain(&out.channels).all(|v| v.is_finite()));
        }
    }
}

/// The paper's FLSC for equal areas (Eq. 31) with the estimates of Eq. 27,
/// written out here from the model's parameters:
/// `u = sqrt(2) A_p (nu - lambda p_L) / (K_v sqrt(p_S - p_T - sign p_L))`,
/// `K_v = Q_rated / sqrt(dp_rated)`.
fn eq31(a_hat: [f64; 3], w: [f64; 3], pa: f64, pb: f64) -> f64 {
    let (area, lambda) = (2.0e-3, 1e-8);
    let k_v = 40.0 / 60_000.0 / (35.0 * BAR).sqrt();
    let p_l = pa - pb;
    let nu = a_hat[0] * w[0] + a_hat[1] * w[1] + a_hat[2] * w[2];
    let demand = nu - lambda * p_l;
    let drop = if demand >= 0.0 { PS - PT - p_l } else { PS - PT + p_l };
    (2.0f64.sqrt() * area * demand / (k_v * drop.sqrt())).clamp(-1.0, 1.0)
}

/// Eq. 27 by hand: `a1 = M lambda / A_p`, `a2 = (B lambda + A_p) / A_p`,
/// `a3 = (F_L lambda + C_L F_L / A_p) / A_p`, with the robot's axis-1 mass,
/// viscous friction 2000 N s/m and load from its static balance.
fn eq27(m: &AxisModel) -> [f64; 3] {
    let (area, lambda) = (2.0e-3, 1e-8);
    [
        m.mass * lambda / area,
        (2000.0 * lambda + area) / area,
        (m.load_force * lambda + 1e-13 * m.load_force / area) / area,
    ]
}

/// FLSC, and AFLSC without adaptation, give Eq. 31's command at states on
/// both branches and inside the linear range of the valve.
#[test]
fn flsc_and_unadapted_aflsc_are_the_papers_law() {
    let m = model();
    assert_eq!(m.viscous, 2000.0);
    let law = FlscLaw { model: m, gains: [200.0, 11600.0], lambda: 1e-8 };
    let a_hat = eq27(&m);
    let flsc = Flsc::new(law);
    for j in 0..3 {
        assert!(
            (flsc.a_hat[j] - a_hat[j]).abs() <= 1e-12 * a_hat[j].abs(),
            "a^{}: {:?} vs {a_hat:?}",
            j + 1,
            flsc.a_hat
        );
    }
    let aflsc = Aflsc::new(law, [0.0; 3], [0.0; 3]);
    let cases = [
        (0.1251, 0.0, 0.0, 60.0 * BAR, 55.0 * BAR),
        (0.1249, 0.02, 0.5, 80.0 * BAR, 30.0 * BAR),
        (0.13, -0.05, -2.0, 40.0 * BAR, 75.0 * BAR),
        (0.12, 0.01, 1.0, 100.0 * BAR, 10.0 * BAR),
    ];
    let mut branches = (false, false);
    for (x, v, xd_acc, pa, pb) in cases {
        let r = RefSample { position: 0.125, velocity: 0.0, acceleration: xd_acc, jerk: 0.0 };
        let e = x - 0.125;
        let w = [xd_acc - 200.0 * v - 11600.0 * e, v, 1.0];
        let expected = eq31(a_hat, w, pa, pb);
        assert!(expected.abs() < 1.0, "a case inside the valve's range: {expected}");
        branches = (branches.0 || expected > 0.0, branches.1 || expected < 0.0);
        let input = ControlInput { t: 0.0, dt: 1e-3, reference: Some(r), measured: meas(x, v, pa, pb) };
        let (_, f) = flsc.step(&(), &input);
        let (_, a) = aflsc.step(&[0.0; 3], &input);
        for (name, u) in [("FLSC", f.u), ("AFLSC", a.u)] {
            assert!((u - expected).abs() < 1e-9 * expected.abs(), "{name}: u = {u}, Eq. 31: {expected}");
        }
    }
    assert!(branches.0 && branches.1, "both branches tried");
}

/// Three samples of AFLSC integrated by hand (Eq. 32-33 in integrated
/// form): `I += e w dt`, `a^ = a^(0) - gamma I - alpha e w`, and the command
/// of Eq. 31 with those estimates.
#[test]
fn aflsc_three_adaptation_steps_by_hand() {
    let m = model();
    let law = FlscLaw { model: m, gains: [200.0, 11600.0], lambda: 1e-8 };
    let (gamma, alpha) = ([50.0, 5e3, 50.0], [0.5, 50.0, 0.5]);
    let aflsc = Aflsc::new(law, gamma, alpha);
    let a0 = eq27(&m);
    let dt = 2e-4;
    let samples = [
        (0.1252, 0.01, 60.0 * BAR, 50.0 * BAR),
        (0.1253, 0.004, 62.0 * BAR, 49.0 * BAR),
        (0.1251, -0.02, 58.0 * BAR, 52.0 * BAR),
    ];
    let mut state = aflsc.initial_state();
    let mut integral = [0.0; 3];
    for (x, v, pa, pb) in samples {
        let e = x - 0.125;
        let w = [-200.0 * v - 11600.0 * e, v, 1.0];
        for j in 0..3 {
            integral[j] += e * w[j] * dt;
        }
        let a_hat: [f64; 3] = std::array::from_fn(|j| a0[j] - gamma[j] * integral[j] - alpha[j] * e * w[j]);
        let input = ControlInput { t: 0.0, dt, reference: Some(at(0.125)), measured: meas(x, v, pa, pb) };
        let out;
        (state, out) = aflsc.step(&state, &input);
        for j in 0..3 {
            assert!((state[j] - integral[j]).abs() <= 1e-12 * integral[j].abs(), "integral {j}");
            let est = out.channels[j + 1];
            assert!((est - a_hat[j]).abs() <= 1e-12 * a_hat[j].abs(), "a^{}: {est} vs {}", j + 1, a_hat[j]);
        }
        let u = eq31(a_hat, w, pa, pb);
        assert!(u.abs() < 1.0 && (out.u - u).abs() < 1e-9 * u.abs(), "u = {} vs {u}", out.u);
        // The adaptation moved every estimate away from Eq. 27 by a visible amount.
        for j in 0..3 {
            assert!((a_hat[j] - a0[j]).abs() > 1e-5 * a0[j].abs(), "a^{} did not move", j + 1);
        }
    }
}
