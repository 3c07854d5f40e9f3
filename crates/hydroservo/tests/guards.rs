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
    Measurement { position, velocity, acceleration: Some(0.0), pressure_a, pressure_b, supply_pressure: None }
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
    // (x, x', x_d, x_d', x_d'', p_A, p_B)
    let cases = [
        (0.1251, 0.0, 0.125, 0.0, 0.0, 60.0 * BAR, 55.0 * BAR),
        (0.1249, 0.02, 0.125, 0.03, 0.5, 80.0 * BAR, 30.0 * BAR),
        (0.13, -0.05, 0.131, -0.04, -2.0, 40.0 * BAR, 75.0 * BAR),
        (0.12, 0.01, 0.119, 0.02, 1.0, 100.0 * BAR, 10.0 * BAR),
    ];
    let mut branches = (false, false);
    for (x, v, xd, vd, xd_acc, pa, pb) in cases {
        let r = RefSample { position: xd, velocity: vd, acceleration: xd_acc, jerk: 0.0 };
        let e = x - xd;
        let w = [xd_acc - 200.0 * (v - vd) - 11600.0 * e, v, 1.0];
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

/// What a report lists of each law: its gains, its estimates and what it
/// needs, with the values it was designed with.
#[test]
fn laws_report_their_design_and_needs() {
    let m = model();
    let law = FlscLaw { model: m, gains: [200.0, 11600.0], lambda: 1e-8 };
    let a0 = eq27(&m);
    let table = |p: Vec<hydroservo::control::Parameter>| {
        p.into_iter().map(|p| (p.name, p.value, p.unit)).collect::<Vec<(String, f64, &str)>>()
    };
    let flsc = table(Flsc::new(law).parameters());
    let names: Vec<&str> = flsc.iter().map(|p| p.0.as_str()).collect();
    assert_eq!(names, ["k_v", "k_p", "lambda", "a^1(0)", "a^2(0)", "a^3(0)"]);
    assert_eq!((flsc[0].1, flsc[1].1, flsc[2].1), (200.0, 11600.0, 1e-8));
    assert_eq!((flsc[0].2, flsc[1].2, flsc[2].2), ("1/s", "1/s^2", "m/(s Pa)"));
    for j in 0..3 {
        assert!((flsc[3 + j].1 - a0[j]).abs() <= 1e-12 * a0[j].abs());
    }
    let aflsc = Aflsc::new(law, [1.0, 2.0, 3.0], [4.0, 5.0, 6.0]);
    let p = table(aflsc.parameters());
    let tail: Vec<(&str, f64)> = p[6..].iter().map(|p| (p.0.as_str(), p.1)).collect();
    assert_eq!(
        tail,
        [("gamma_1", 1.0), ("gamma_2", 2.0), ("gamma_3", 3.0), ("alpha_1", 4.0), ("alpha_2", 5.0), ("alpha_3", 6.0)]
    );
    let bounded = aflsc.bounded([0.1, 0.2, 0.3], Some(([0.0, 0.0, -1.0], [1.0, 2.0, 1.0]))).unwrap();
    let p = table(bounded.parameters());
    assert_eq!(p.len(), 6 + 6 + 3 + 6);
    assert_eq!((p[12].0.as_str(), p[12].1, p[14].1), ("sigma_1", 0.1, 0.3));
    assert_eq!((p[15].0.as_str(), p[15].1, p[20].0.as_str(), p[20].1), ("a^1_min", 0.0, "a^3_max", 1.0));
    let flpc = Flpc::new(m, [350.0, 41600.0, 1.74e6]);
    let p = table(flpc.parameters());
    let got: Vec<(&str, f64)> = p.iter().map(|p| (p.0.as_str(), p.1)).collect();
    assert_eq!(
        got,
        [("k_a", 350.0), ("k_v", 41600.0), ("k_p", 1.74e6), ("M^_eq", m.mass), ("B^_t", 2000.0), ("beta^", 1.0e9)]
    );
    // What each law needs from the sensors, and what it is called.
    assert!(flpc.needs().signals.acceleration && flpc.needs().signals.pressures && flpc.needs().reference);
    let f = Flsc::new(law);
    assert!(!f.needs().signals.acceleration && f.needs().signals.pressures && f.needs().reference);
    assert!(!aflsc.needs().signals.acceleration && aflsc.needs().signals.pressures && aflsc.needs().reference);
    assert_eq!((flpc.name(), f.name(), aflsc.name()), ("FLPC", "FLSC", "AFLSC"));
    let channels = |c: &[hydroservo::control::Channel]| c.iter().map(|c| c.name).collect::<Vec<_>>();
    assert_eq!(channels(flpc.channels()), ["nu"]);
    assert_eq!(channels(f.channels()), ["nu"]);
    assert_eq!(channels(aflsc.channels()), ["nu", "a1", "a2", "a3"]);
}

/// FLPC at two states against Eq. 22 written out here for the double-rod
/// cylinder of axis 1 (A_p = 2e-3 m^2, stroke 0.25 m, dead volumes 5e-5 m^3,
/// beta 1e9 Pa, C_L 1e-13 m^3/(s Pa)):
/// `V_A = V_0 + A x`, `V_B = V_0 + A (S - x)`,
/// `L_f h = -beta A (1/V_A + 1/V_B) (A x' + C_L p_L)`,
/// `L_g h = beta A K_v (sqrt(p_S - p_A) / V_A + sqrt(p_B - p_T) / V_B)` extending
/// (`sqrt(p_A - p_T)`, `sqrt(p_S - p_B)` retracting),
/// `nu = M (x_d''' - k_a e'' - k_v e' - k_p e) + B x''`, `u = (nu - L_f h) / L_g h`.
#[test]
fn flpc_is_eq_22_by_hand() {
    let m = model();
    let gains = [350.0, 41600.0, 1.74e6];
    let flpc = Flpc::new(m, gains);
    let (area, beta, leak, v0, stroke, viscous) = (2.0e-3, 1.0e9, 1e-13, 5.0e-5, 0.25, 2000.0);
    let k_v = 40.0 / 60_000.0 / (35.0 * BAR).sqrt();
    let mut branches = (false, false);
    // (x, x', x'', x_d, x_d', x_d'', x_d''', p_A, p_B)
    for (x, v, a, xd, vd, ad, jd, pa, pb) in [
        (0.1, 0.05, 0.3, 0.10001, 0.052, 0.25, 1.0, 70.0 * BAR, 45.0 * BAR),
        (0.2, -0.03, -0.2, 0.19999, -0.035, -0.1, -2.0, 50.0 * BAR, 65.0 * BAR),
    ] {
        let (va, vb) = (v0 + area * x, v0 + area * (stroke - x));
        let p_l = pa - pb;
        let lf = -beta * area * (1.0 / va + 1.0 / vb) * (area * v + leak * p_l);
        let nu = m.mass * (jd - gains[0] * (a - ad) - gains[1] * (v - vd) - gains[2] * (x - xd)) + viscous * a;
        let extending = nu - lf >= 0.0;
        let lg = if extending {
            beta * area * k_v * ((PS - pa).sqrt() / va + (pb - PT).sqrt() / vb)
        } else {
            beta * area * k_v * ((pa - PT).sqrt() / va + (PS - pb).sqrt() / vb)
        };
        let u = (nu - lf) / lg;
        assert!(u.abs() < 1.0, "a case inside the valve's range: {u}");
        branches = (branches.0 || extending, branches.1 || !extending);
        let r = RefSample { position: xd, velocity: vd, acceleration: ad, jerk: jd };
        let measured = Measurement {
            position: x,
            velocity: v,
            acceleration: Some(a),
            pressure_a: pa,
            pressure_b: pb,
            supply_pressure: None,
        };
        let (got, got_nu) = flpc.command(&measured, &r);
        assert!((got_nu - nu).abs() < 1e-9 * nu.abs(), "nu {got_nu} vs {nu}");
        assert!((got - u).abs() < 1e-9 * u.abs(), "u {got} vs {u}");
        let input = ControlInput { t: 0.0, dt: 5e-5, reference: Some(r), measured };
        let (_, out) = flpc.step(&(), &input);
        assert_eq!((out.u, out.channels[0]), (got, got_nu));
        // A disturbance estimate K^ adds to nu.
        let mut with_k = flpc;
        with_k.k_hat = 250.0;
        assert!((with_k.command(&measured, &r).1 - (nu + 250.0)).abs() < 1e-9 * nu.abs());
    }
    assert!(branches.0 && branches.1, "both branches tried");
}

/// The floors' values, where a small demand meets them: FLSC's radicand at
/// 1e-3 (p_S - p_T) = 1.19e4 Pa, FLPC's `L_g h` at 1e-3 of its value at mid
/// stroke (`V_A = V_B = 5e-5 + 2e-3 * 0.125 = 3e-4 m^3`) with both chambers at
/// 60.5 bar: `beta A K_v 2 sqrt(59.5 bar) / 3e-4`.
#[test]
fn a_small_demand_at_the_rails_divides_by_the_floor() {
    let k_v = 40.0 / 60_000.0 / (35.0 * BAR).sqrt();
    let m = model();
    // FLSC: nu = 0.124 m/s against lambda p_L = 1e-8 * 119 bar = 0.119 m/s.
    let law = FlscLaw { model: m, gains: [200.0, 11600.0], lambda: 1e-8 };
    let (u, nu) = law.command(&[0.0, 0.0, 0.124], &[0.0, 0.0, 1.0], &meas(0.125, 0.0, PS, PT));
    assert_eq!(nu, 0.124);
    let expected = 2.0f64.sqrt() * 2.0e-3 * (0.124 - 0.119) / (k_v * (1e-3 * (PS - PT)).sqrt());
    assert!(expected > 0.1 && expected < 1.0);
    assert!((u - expected).abs() < 1e-9 * expected, "u {u} vs {expected}");
    // FLPC: at rest on target, nu = M^ x_d''' and L_f h = -beta A (2 / V) C_L p_L
    // (leakage only); x_d''' is chosen so that the demand nu - L_f h is 5000 N/s.
    let volume = 5e-5 + 2e-3 * 0.125;
    let lf = -1e9 * 2e-3 * (2.0 / volume) * 1e-13 * (PS - PT);
    let demand = 5000.0;
    let jerk = (demand + lf) / m.mass;
    let flpc = Flpc::new(m, [350.0, 41600.0, 1.74e6]);
    let (u, nu) = flpc.command(&meas(0.125, 0.0, PS, PT), &RefSample { position: 0.125, jerk, ..Default::default() });
    assert!((nu - m.mass * jerk).abs() < 1e-9 * nu.abs());
    let floor = 1e-3 * 1e9 * 2e-3 * k_v * 2.0 * (PS - 0.5 * (PS + PT)).sqrt() / volume;
    let expected = demand / floor;
    assert!(expected > 1e-4 && expected < 1.0);
    assert!((u - expected).abs() < 1e-9 * expected, "u {u} vs {expected}");
}

/// AFLSC's bounds must be finite and hold the initial estimates, each
/// condition on its own; gains must be finite and non-negative.
#[test]
fn aflsc_refuses_bounds_that_do_not_hold_the_start() {
    let law = FlscLaw { model: model(), gains: [200.0, 11600.0], lambda: 1e-8 };
    let a = Aflsc::new(law, [1.0; 3], [0.0; 3]);
    let a0 = a.a_hat0;
    let lo = a0.map(|v| v - 1.0);
    let hi = a0.map(|v| v + 1.0);
    assert!(a.bounded([0.0; 3], Some((lo, hi))).is_ok());
    let with = |j: usize, v: f64, upper: bool| {
        let (mut l, mut h) = (lo, hi);
        if upper {
            h[j] = v
        } else {
            l[j] = v
        }
        a.bounded([0.0; 3], Some((l, h))).is_err()
    };
    for j in 0..3 {
        assert!(with(j, f64::NEG_INFINITY, false) && with(j, f64::NAN, false), "a^{} lower bound", j + 1);
        assert!(with(j, f64::INFINITY, true) && with(j, f64::NAN, true), "a^{} upper bound", j + 1);
        assert!(with(j, a0[j] + 0.5, false) && with(j, a0[j] - 0.5, true), "a^{} outside", j + 1);
    }
    assert!(a.bounded([0.0, -0.1, 0.0], None).is_err());
    assert!(Aflsc::design(law, [1.0, -1.0, 0.0], [0.0; 3]).is_err());
    assert!(Aflsc::design(law, [0.0; 3], [0.0, 0.0, f64::NAN]).is_err());
    assert_eq!(Aflsc::design(law, [1.0, 2.0, 3.0], [0.0; 3]).unwrap().gamma, [1.0, 2.0, 3.0]);
}

/// The projection onto the bounds: inside them it changes nothing (the
/// estimate is `a^(0) - gamma I` by hand), a persistent positive error
/// drives `a^3 = a^3(0) - gamma_3 int e dt` down onto its lower bound, and an
/// estimate without adaptation (gamma 0) keeps its initial value.
#[test]
fn aflsc_projection_by_hand() {
    let law = FlscLaw { model: model(), gains: [200.0, 11600.0], lambda: 1e-8 };
    let gamma = [0.0, 1000.0, 1000.0];
    let a0 = Aflsc::new(law, gamma, [0.0; 3]).a_hat0;
    let (lo, hi) = (a0.map(|v| v - 0.01), a0.map(|v| v + 0.01));
    let a = Aflsc::new(law, gamma, [0.0; 3]).bounded([0.0; 3], Some((lo, hi))).unwrap();
    // e = 1 mm, x' = 0.1 m/s: w = [-200 * 0.1 - 11600 * 1e-3, 0.1, 1].
    let (e, dt) = (1e-3, 1e-3);
    let w = [-200.0 * 0.1 - 11600.0 * e, 0.1, 1.0];
    let input =
        ControlInput { t: 0.0, dt, reference: Some(at(0.125)), measured: meas(0.125 + e, 0.1, 60.0 * BAR, 55.0 * BAR) };
    let i0 = [0.0, 1e-6, 2e-6];
    let (next, out) = a.step(&i0, &input);
    for j in 0..3 {
        assert!((next[j] - (i0[j] + e * w[j] * dt)).abs() < 1e-18, "integral {j}");
        let by_hand = a0[j] - gamma[j] * (i0[j] + e * w[j] * dt);
        assert!((out.channels[j + 1] - by_hand).abs() < 1e-15, "a^{}: {} vs {by_hand}", j + 1, out.channels[j + 1]);
    }
    assert_eq!(out.channels[1], a0[0]);
    // 1 mm for 20 s: gamma_3 int e dt = 20 >> 0.01, so a^3 sits on its lower bound.
    let mut s = [0.0; 3];
    let mut last = out;
    for _ in 0..20_000 {
        (s, last) = a.step(&s, &input);
    }
    assert!((last.channels[3] - lo[2]).abs() < 1e-15, "a^3 = {}", last.channels[3]);
    assert!(s.iter().all(|v| v.is_finite()) && last.channels[1] == a0[0]);
}
