//! Single-rod cylinders, valve lap, springs and PID (model.md section 9)
//! against the identities they must satisfy: the chamber mass balance, the
//! closed centre of an overlapped valve, the force rate split by FLPC's Lie
//! derivatives for unequal areas, FLPC's exact error dynamics and FLSC's
//! reduced model on a single-rod actuator, and what anti-windup buys.

use nalgebra::{Matrix2, Matrix3, Vector2, Vector3};
use proptest::prelude::*;

use hydroservo::control::flpc::Flpc;
use hydroservo::control::flsc::{Flsc, FlscLaw};
use hydroservo::control::pid::Pid;
use hydroservo::control::{AxisModel, Controller};
use hydroservo::math::{BAR, StateVec};
use hydroservo::plant::Plant;
use hydroservo::plant::assembly::ActuatorOnMass;
use hydroservo::plant::supply::{ConstantSupply, Supply};
use hydroservo::reference;
use hydroservo::sensing::SensorModel;
use hydroservo::sim::closed_loop::{Axis, SimConfig, SimOutput, simulate};
use hydroservo::sim::integrator::{Integrator, rk4_step};
use hydroservo::time_signal::Signal;

/// model.md section 9's single-rod actuator: bore 63 mm, rod 36 mm, 500 kg, 5 kN.
fn single_rod() -> ActuatorOnMass {
    let mut a = reference::actuator(0);
    let (d, r) = (0.063f64, 0.036f64);
    a.cylinder.area_a = std::f64::consts::PI * d * d / 4.0;
    a.cylinder.area_b = std::f64::consts::PI * (d * d - r * r) / 4.0;
    (a.cylinder.stroke, a.cylinder.dead_volume_a, a.cylinder.dead_volume_b) = (0.5, 1e-4, 1e-4);
    let mut p = ActuatorOnMass::new(a, 500.0, 5000.0);
    p.supply = ConstantSupply(Supply { supply_pressure: 160.0 * BAR, tank_pressure: BAR });
    p
}

fn exact_model(p: &ActuatorOnMass) -> AxisModel {
    AxisModel::nominal_models(p)[0]
}

fn hold(centre: f64) -> Option<Signal> {
    Some(Signal::Cosine { centre, amplitude: 0.0, period: 1.0 })
}

#[test]
fn areas_volumes_and_force_are_consistent() {
    let c = single_rod().axes[0].cylinder;
    assert!((c.area_ratio() - 0.673_469_387_755_102).abs() < 1e-12);
    let (v_a, v_b) = c.volumes(0.2);
    assert!((v_a - (1e-4 + c.area_a * 0.2)).abs() < 1e-18 && (v_b - (1e-4 + c.area_b * 0.3)).abs() < 1e-18);
    // Moving the piston by dx changes V_A by A_A dx and V_B by -A_B dx.
    let (w_a, w_b) = c.volumes(0.2 + 1e-3);
    assert!((w_a - v_a - c.area_a * 1e-3).abs() < 1e-15 && (w_b - v_b + c.area_b * 1e-3).abs() < 1e-15);
    assert!((c.hydraulic_force(80e5, 30e5) - (c.area_a * 80e5 - c.area_b * 30e5)).abs() < 1e-9);
}

#[test]
fn the_rest_state_is_at_rest() {
    let mut p = single_rod();
    p.body_mut().spring_stiffness = 2e4;
    p.body_mut().spring_preload = -800.0;
    let x0 = p.rest_state(0.0, &[0.3]).unwrap();
    let dx = p.derivatives(0.0, &x0, &[0.0]);
    // Force balance A_A p_A - A_B p_B = F_L + k_s x + F_s0: no acceleration.
    assert!(dx[1].abs() < 1e-9, "acceleration {}", dx[1]);
    let c = p.axes[0].cylinder;
    assert!((c.hydraulic_force(x0[2], x0[3]) - (5000.0 + 2e4 * 0.3 - 800.0)).abs() < 1e-6);
}

/// Chamber A's mass balance over an open-loop run: the valve's inflow minus
/// the leakage equals the growth of V_A plus the compressed volume,
/// `int (Q_A - C_L p_L) dt = dV_A + int V_A p_A' / beta dt`, integrated
/// along the RK4 trajectory by the trapezoidal rule.
#[test]
fn chamber_a_balances_its_mass_over_an_open_loop_run() {
    let p = single_rod();
    let a = &p.axes[0];
    let supply = p.supply.0;
    let c = a.cylinder;
    let mut x = p.rest_state(0.0, &[0.25]).unwrap();
    let h = 2e-5;
    let integrand = |x: &StateVec<6>, u: f64| {
        let (q_a, _) = a.valve.flows(u, x[2], x[3], &supply);
        let dp_a = p.derivatives(0.0, x, &[u])[2];
        let (v_a, _) = c.volumes(x[0]);
        (q_a - c.leakage * (x[2] - x[3]), v_a * dp_a / c.bulk_modulus)
    };
    let (mut net_in, mut compressed) = (0.0, 0.0);
    let v_a0 = c.volumes(x[0]).0;
    let u_of = |t: f64| 0.15 * (std::f64::consts::PI * t).sin();
    let mut last = integrand(&x, u_of(0.0));
    for k in 0..50_000 {
        let t = k as f64 * h;
        x = rk4_step(&p, t, &x, &[u_of(t + 0.5 * h)], h);
        let now = integrand(&x, u_of(t + h));
        net_in += 0.5 * h * (last.0 + now.0);
        compressed += 0.5 * h * (last.1 + now.1);
        last = now;
    }
    let grown = c.volumes(x[0]).0 - v_a0;
    assert!(grown.abs() > 1e-5, "the piston moved: dV_A = {grown:e} m^3");
    let residual = net_in - grown - compressed;
    assert!(residual.abs() < 1e-6 * net_in.abs().max(grown.abs()), "residual {residual:e} m^3 of {grown:e} m^3");
}

#[test]
fn an_overlapped_valve_moves_oil_only_by_leakage_inside_its_lap() {
    let mut p = single_rod();
    p.axes[0].valve.params.lap = 0.08;
    let a = &p.axes[0];
    for u in [-0.08, -0.05, 0.0, 0.02, 0.079] {
        for &(x, v, pa, pb) in &[(0.1, 0.0, 60e5, 40e5), (0.4, 0.02, 90e5, 110e5)] {
            let with_valve = a.pressure_rates(x, v, pa, pb, u, &p.supply.0);
            let leakage_only = a.cylinder.pressure_rates(x, v, pa, pb, 0.0, 0.0);
            assert_eq!(with_valve, leakage_only, "u = {u}");
        }
    }
    // Past the lap it passes flow.
    assert_ne!(
        a.pressure_rates(0.1, 0.0, 60e5, 40e5, 0.2, &p.supply.0),
        a.cylinder.pressure_rates(0.1, 0.0, 60e5, 40e5, 0.0, 0.0)
    );
}

#[test]
fn zero_lap_is_the_lapped_formula_at_l_0() {
    // The general four-edge formula of section 9 evaluated at l = 0 by hand.
    let p = single_rod();
    let (a, supply) = (p.axes[0], p.supply.0);
    let v = a.valve;
    let root = |dp: f64| if dp.abs() < BAR { dp / BAR.sqrt() } else { dp.abs().sqrt().copysign(dp) };
    let (ps, pt) = (supply.supply_pressure, supply.tank_pressure);
    for u in [-1.0, -0.37, -1e-3, 0.0, 2e-4, 0.5, 1.0] {
        for &(pa, pb) in &[(60e5, 40e5), (150e5, 5e5), (1.5e5, 159e5), (80.3e5, 80.0e5)] {
            let (o_ext, o_ret) = (f64::max(0.0, u), f64::max(0.0, -u));
            let q_a = v.k_v() * (o_ext * root(ps - pa) - o_ret * root(pa - pt));
            let q_b = v.k_v() * (o_ext * root(pb - pt) - o_ret * root(ps - pb));
            let (qa, qb) = v.flows(u, pa, pb, &supply);
            assert!((qa - q_a).abs() <= 1e-12 * q_a.abs().max(1e-12), "{u} {pa} {pb}: {qa} vs {q_a}");
            assert!((qb - q_b).abs() <= 1e-12 * q_b.abs().max(1e-12));
        }
    }
}

proptest! {
    /// `L_f h + L_g h u = A_A p_A' - A_B p_B'` of the plant for unequal
    /// areas, on both branches.
    #[test]
    fn lie_derivatives_split_the_single_rod_force_rate(
        x in 0.0..0.5f64, v in -0.5..0.5f64,
        pa in 10.0 * BAR..150.0 * BAR, pb in 10.0 * BAR..150.0 * BAR,
        u in -1.0..1.0f64,
    ) {
        let p = single_rod();
        let flpc = Flpc::new(exact_model(&p), [350.0, 41600.0, 1.74e6]);
        let a = &p.axes[0];
        let (dpa, dpb) = a.pressure_rates(x, v, pa, pb, u, &p.supply.0);
        let force_rate = a.cylinder.area_a * dpa - a.cylinder.area_b * dpb;
        let lie = flpc.lie_derivatives(x, v, pa, pb, u >= 0.0);
        let split = lie.lf_h + lie.lg_h * u;
        let scale = lie.lf_h.abs() + (lie.lg_h * u).abs();
        prop_assert!((force_rate - split).abs() <= 1e-9 * scale, "{force_rate} vs {split}");
        prop_assert!(lie.lg_h > 0.0);
    }
}

fn third_order_error(k: [f64; 3], e0: f64, t: f64) -> f64 {
    let a = Matrix3::new(0.0, 1.0, 0.0, 0.0, 0.0, 1.0, -k[2], -k[1], -k[0]);
    ((a * t).exp() * Vector3::new(e0, 0.0, 0.0))[0]
}

/// FLPC with exact estimates on the single-rod actuator follows
/// `e''' + k_a e'' + k_v e' + k_p e = 0` from a 1 mm offset, within 1 % of
/// the offset (the double-rod test's tolerance).
#[test]
fn flpc_on_a_single_rod_follows_the_linearised_dynamics() {
    let p = single_rod();
    let gains = [350.0, 41600.0, 1_740_000.0];
    for offset in [1e-3, -1e-3] {
        let axes = [Axis { controller: Controller::Flpc(Flpc::new(exact_model(&p), gains)), reference: hold(0.25) }];
        let x0 = p.rest_state(0.0, &[0.25 + offset]).unwrap();
        let config =
            SimConfig { sample_rate: 20_000.0, duration: 0.1, integrator: Integrator::Rk4 { substeps: 2 }, seed: 0 };
        let out = simulate(&p, x0, &axes, &SensorModel::Ideal, &config).unwrap();
        let worst = out
            .records
            .iter()
            .map(|r| (r.axes[0].error.unwrap() - third_order_error(gains, offset, r.t)).abs())
            .fold(0.0, f64::max);
        assert!(worst < 0.01 * offset.abs(), "offset {offset}: largest deviation {worst:e} m");
    }
}

/// FLSC for unequal areas neglects the pressure dynamics; as the oil gets
/// stiffer its error approaches `e'' + k_v e' + k_p e = 0`, on both branches.
#[test]
fn single_rod_flsc_approaches_the_reduced_model_as_beta_grows() {
    let gains = [200.0, 11600.0];
    for offset in [1e-3, -1e-3] {
        let deviation = |beta: f64| {
            let mut p = single_rod();
            p.axes[0].cylinder.bulk_modulus = beta;
            p.axes[0].cylinder.leakage = 0.0;
            let law = FlscLaw { model: exact_model(&p), gains, lambda: 1e-8 };
            let axes = [Axis { controller: Controller::Flsc(Flsc::new(law)), reference: hold(0.25) }];
            let x0 = p.rest_state(0.0, &[0.25 + offset]).unwrap();
            let config = SimConfig {
                sample_rate: 20_000.0,
                duration: 0.15,
                integrator: Integrator::Rk4 { substeps: 4 },
                seed: 0,
            };
            let out = simulate(&p, x0, &axes, &SensorModel::Ideal, &config).unwrap();
            let a = Matrix2::new(0.0, 1.0, -gains[1], -gains[0]);
            out.records
                .iter()
                .map(|r| (r.axes[0].error.unwrap() - ((a * r.t).exp() * Vector2::new(offset, 0.0))[0]).abs())
                .fold(0.0, f64::max)
        };
        let devs: Vec<f64> = [1e9, 1e10, 1e11].iter().map(|&b| deviation(b)).collect();
        assert!(devs[0] > devs[1] && devs[1] > devs[2], "offset {offset}: deviations {devs:?} should shrink");
        assert!(devs[2] < 0.03 * offset.abs(), "offset {offset}: at beta = 1e11 Pa: {:e} m", devs[2]);
    }
}

fn pid_step(anti_windup: bool) -> SimOutput<6, 1> {
    let p = single_rod();
    let pid = Pid { k_p: 40.0, k_i: 100.0, k_d: 0.0, derivative_filter: 0.0, anti_windup };
    let reference = Signal::Step { time: 0.5, initial: 0.2, final_value: 0.3 };
    let axes = [Axis { controller: Controller::Pid(pid), reference: Some(reference) }];
    let x0 = p.rest_state(0.0, &[0.2]).unwrap();
    let config = SimConfig { sample_rate: 1000.0, duration: 3.0, integrator: Integrator::Rk4 { substeps: 5 }, seed: 0 };
    simulate(&p, x0, &axes, &SensorModel::Ideal, &config).unwrap()
}

/// A 100 mm step saturates the valve for about 0.3 s. Without anti-windup
/// the integral winds up meanwhile and the piston overshoots by what it
/// wound; with conditional integration the overshoot stays that of the
/// proportional loop.
#[test]
fn anti_windup_keeps_the_overshoot_of_a_saturating_step_small() {
    let overshoot = |out: &SimOutput<6, 1>| out.records.iter().map(|r| r.axes[0].error.unwrap()).fold(0.0, f64::max);
    let saturated = |out: &SimOutput<6, 1>| out.records.iter().filter(|r| r.axes[0].control.u.abs() >= 1.0).count();
    let (with, without) = (pid_step(true), pid_step(false));
    assert!(saturated(&with) > 100, "the valve saturates: {} samples", saturated(&with));
    let (o_with, o_without) = (overshoot(&with), overshoot(&without));
    assert!(o_with < 0.2 * o_without, "overshoot {o_with:e} m with anti-windup, {o_without:e} m without");
    assert!(o_with < 5e-3, "{o_with:e} m");
}
