//! The assembled plants by hand: the single actuator (piston force, the
//! supply's holding limits, the spool's step response and clamp, a named
//! non-finite state) and the two-link robot (each axis's spool from its own
//! command, the piston acceleration as the rate of its velocity, joint
//! angles from the law of cosines, state names and scales from the layout).

use hydroservo::control::Controller;
use hydroservo::control::open_loop::OpenLoop;
use hydroservo::math::StateVec;
use hydroservo::plant::Plant;
use hydroservo::plant::assembly::{ActuatorOnMass, Robot};
use hydroservo::plant::two_link::Payload;
use hydroservo::plant::valve::{Valve, ValveParams};
use hydroservo::reference;
use hydroservo::sensing::SensorModel;
use hydroservo::sim::closed_loop::{Axis, SimConfig, simulate};
use hydroservo::sim::integrator::{Integrator, rk4_step};
use hydroservo::time_signal::Signal;

/// HSS 1 on 680 kg with the laboratory's spool (100 Hz, damping 0.7).
fn with_spool() -> ActuatorOnMass {
    let mut a = reference::actuator(0);
    a.valve = Valve::new(ValveParams { spool: Some(reference::lab_spool()), ..a.valve.params });
    ActuatorOnMass::new(a, 680.0, 0.0)
}

#[test]
fn piston_force_by_hand() {
    // HSS 1 (A_p = 2e-3 m^2, B_t = 2000 N s/m) with F_c0 = 200 N over v_s = 1 mm/s,
    // 0.1 mm into the low stop at v = 10 mm/s, p_A = 60 bar, p_B = 40 bar:
    // F_p = 2e-3 * 20e5 - 2000 * 0.01 - 200 tanh(10) + (1e8 * 1e-4 - 2e5 * 0.01)
    //     = 4000 - 20 - 199.9999992 + 8000 = 11780.0000008 N.
    let mut a = reference::actuator(0);
    a.friction.coulomb = 200.0;
    let f = a.piston_force(-1e-4, 0.01, 60e5, 40e5);
    assert!((f - 11_780.000_000_8).abs() < 1e-6, "F_p = {f} N");
}

#[test]
fn the_supply_holds_a_load_up_to_its_pressure_limits() {
    // Equal areas: A_p (p_S - p_T) = 2e-3 m^2 * 119 bar = 23800 N either way.
    let (a, supply) = (reference::actuator(0), reference::supply());
    for f in [23_700.0, -23_700.0] {
        let (pa, pb) = a.balanced_pressures("load", f, &supply).unwrap();
        assert!((1e5..=120e5).contains(&pa) && (1e5..=120e5).contains(&pb), "{f} N: {pa} {pb}");
    }
    for f in [23_900.0, -23_900.0] {
        let e = a.balanced_pressures("load", f, &supply).unwrap_err().to_string();
        assert!(e.contains("load") && e.contains("within ±23800 N"), "{e}");
    }
    // Single rod (bore 63 mm, rod 36 mm, alpha^2 = 0.453561): p_A reaches p_T at
    // F = A_A p_T - A_B (p_T + alpha^2 (p_S - p_T)) = 311.72 - 2.09937e-3 * 54.974e5 = -11229.3 N,
    // while p_B = 54.97 bar is still inside the supply: only p_A >= p_T refuses.
    let mut s = a;
    let (d, r) = (0.063f64, 0.036f64);
    s.cylinder.area_a = std::f64::consts::PI * d * d / 4.0;
    s.cylinder.area_b = std::f64::consts::PI * (d * d - r * r) / 4.0;
    let (pa, _) = s.balanced_pressures("load", -11_200.0, &supply).unwrap();
    assert!(pa > 1e5 && pa < 1.1e5, "p_A = {pa} Pa");
    let e = s.balanced_pressures("load", -11_300.0, &supply).unwrap_err().to_string();
    assert!(e.contains("the forces A_A p_A - A_B p_B"), "{e}");
}

#[test]
fn an_unholdable_rest_names_the_load_and_the_spring() {
    let mut p = ActuatorOnMass::new(reference::actuator(0), 680.0, 30_000.0);
    let e = p.rest_state(0.0, &[0.1]).unwrap_err().to_string();
    assert!(e.starts_with("bodies[0].load_force = ") && !e.contains("spring"), "{e}");
    // 1000 N of load and 1e5 N/m at 0.25 m: 26000 N, beyond the 23800 N the supply holds.
    (p.body_mut().load_force, p.body_mut().spring_stiffness) = (1000.0, 1e5);
    let e = p.rest_state(0.0, &[0.25]).unwrap_err().to_string();
    assert!(e.contains("load_force + spring (spring_stiffness, spring_preload) at x = 0.25 m"), "{e}");
    (p.body_mut().spring_stiffness, p.body_mut().spring_preload) = (0.0, 25_000.0);
    let e = p.rest_state(0.0, &[0.25]).unwrap_err().to_string();
    assert!(e.contains("spring"), "{e}");
}

#[test]
fn a_non_finite_state_is_named_with_its_unit() {
    // State [x_p, x_p', p_A, p_B, u, u']: an infinite fourth entry is chamber B's pressure.
    let p = ActuatorOnMass::new(reference::actuator(0), 680.0, 0.0);
    let mut x0 = p.rest_state(0.0, &[0.1]).unwrap();
    x0[3] = f64::INFINITY;
    let axes = [Axis {
        controller: Controller::OpenLoop(OpenLoop { lap_compensation: 0.0, signal: Signal::Constant { value: 0.0 } }),
        reference: None,
    }];
    let config =
        SimConfig { sample_rate: 1000.0, duration: 0.01, integrator: Integrator::Rk4 { substeps: 1 }, seed: 0 };
    let e = simulate(&p, x0, &axes, &SensorModel::Ideal, &config).unwrap_err().to_string();
    assert!(e.contains("pB1 [Pa] = inf"), "{e}");
}

#[test]
fn spool_follows_the_second_order_step_response() {
    // From rest under a 0.4 command:
    // u(t) = 0.4 [1 - e^(-zeta w t) (cos w_d t + zeta / sqrt(1 - zeta^2) sin w_d t)],
    // w = 2 pi 100 = 628.32 rad/s, w_d = w sqrt(1 - 0.49) = 448.71 rad/s:
    // u(2 ms) = 0.169321, u(5 ms) = 0.393635.
    let p = with_spool();
    let mut x = p.rest_state(0.0, &[0.125]).unwrap();
    let (h, mut t) = (1e-5, 0.0);
    for (steps, want) in [(200, 0.169_320_85), (300, 0.393_635_00)] {
        for _ in 0..steps {
            x = rk4_step(&p, t, &x, &[0.4], h);
            t += h;
        }
        assert!((x[4] - want).abs() < 1e-6, "u({t} s) = {}, want {want}", x[4]);
    }
    // The flow law sees the spool, not the command: it is still short of 0.4.
    assert!((p.signals(t, &x, &[0.4])[0].spool - x[4]).abs() < 1e-15);
}

#[test]
fn the_flow_law_sees_the_spool_clamped_at_its_stops() {
    let p = with_spool();
    let at = |s: f64| StateVec::<6>::from([0.125, 0.0, 70e5, 50e5, s, 0.0]);
    for (s, seen) in [(0.3, 0.3), (-0.3, -0.3), (1.3, 1.0), (-1.3, -1.0)] {
        assert_eq!(p.signals(0.0, &at(s), &[s])[0].spool, seen, "spool state {s}");
        // At its command and at rest the spool does not move.
        let dx = p.derivatives(0.0, &at(s), &[s]);
        assert_eq!((dx[4], dx[5]), (0.0, 0.0));
    }
    // Past the stop the chambers fill as at full opening: p_A' = beta K_v sqrt(50 bar) / V_A.
    let dx = p.derivatives(0.0, &at(1.3), &[1.3]);
    let k_v = 40.0 / 60_000.0 / (35e5f64).sqrt();
    let v_a = 5e-5 + 2e-3 * 0.125;
    let leak = 1e-13 * 20e5;
    let want = 1e9 * (k_v * (50e5f64).sqrt() - leak) / v_a;
    assert!((dx[2] - want).abs() < 1e-9 * want, "p_A' = {} Pa/s, want {want}", dx[2]);
}

/// The reference robot with the laboratory's 100 Hz spool on both valves.
fn robot_with_spools() -> Robot {
    let mut r = reference::robot();
    for a in &mut r.axes {
        a.valve = Valve::new(ValveParams { spool: Some(reference::lab_spool()), ..a.valve.params });
    }
    r
}

/// A moving state with different numbers on every axis: pistons off
/// centre, joints turning, pressures off balance, spools on their way.
fn moving_state(r: &Robot) -> StateVec<12> {
    let mut x = r.rest_state(0.0, &[0.07, 0.09]).unwrap();
    let (a1, a2) = (r.axis_states(0), r.axis_states(1));
    x[a1.rate] = 0.3;
    x[a2.rate] = -0.5;
    x[a1.pressure_a] += 4.0e5;
    x[a2.pressure_b] -= 2.5e5;
    x[a1.spool] = 0.2;
    x[a1.spool + 1] = -3.0;
    x[a2.spool] = -0.1;
    x[a2.spool + 1] = 5.0;
    x
}

#[test]
fn a_payload_step_adds_its_mass_from_its_time_on() {
    let p = Payload { initial_mass: 10.0, steps: vec![(1.0, 5.0), (2.0, -3.0)] };
    for (t, m) in [(0.0, 10.0), (0.999, 10.0), (1.0, 15.0), (1.5, 15.0), (2.0, 12.0), (9.0, 12.0)] {
        assert_eq!(p.mass(t), m, "t = {t}");
    }
}

/// Each axis's spool states follow `s'' = w^2 (u_c - s) - 2 zeta w s'`
/// from its own command, by hand: w = 2 pi 100 rad/s, zeta = 0.7.
#[test]
fn each_axis_spool_follows_its_own_command() {
    let r = robot_with_spools();
    let x = moving_state(&r);
    let u_cmd = [0.5, -0.3];
    let dx = r.derivatives(0.0, &x, &u_cmd);
    let w = std::f64::consts::TAU * 100.0;
    for i in 0..2 {
        let k = r.axis_states(i).spool;
        let (s, s_dot) = (x[k], x[k + 1]);
        let dds = w * w * (u_cmd[i] - s) - 2.0 * 0.7 * w * s_dot;
        assert_eq!(dx[k], s_dot, "axis {i}: s' is the spool rate state");
        assert!((dx[k + 1] - dds).abs() < 1e-9 * dds.abs(), "axis {i}: s'' = {} against {dds}", dx[k + 1]);
        // The flow sees the spool, not the command.
        assert_eq!(r.signals(0.0, &x, &u_cmd)[i].spool, s, "axis {i}");
    }
    // The chambers' rates follow each axis's own spool opening: the
    // same state with the spools swapped moves them differently.
    let mut swapped = x;
    swapped.swap_rows(r.axis_states(0).spool, r.axis_states(1).spool);
    let dx_swapped = r.derivatives(0.0, &swapped, &u_cmd);
    let pa1 = r.axis_states(0).pressure_a;
    assert!((dx_swapped[pa1] - dx[pa1]).abs() > 1e-3 * dx[pa1].abs());
}

/// `x_p'' = r q'' + r' q'^2` is the rate of the reported piston velocity
/// `r q'` along the motion: a central difference of the velocity over
/// +-1 us of the state's own flow.
#[test]
fn the_piston_acceleration_is_the_rate_of_its_velocity() {
    for r in [reference::robot(), robot_with_spools()] {
        let x = moving_state(&r);
        let u = [0.4, -0.2];
        let dx = r.derivatives(0.0, &x, &u);
        let h = 1e-6;
        let ahead = r.signals(0.0, &(x + dx * h), &u);
        let behind = r.signals(0.0, &(x - dx * h), &u);
        let now = r.signals(0.0, &x, &u);
        for i in 0..2 {
            let rate = (ahead[i].velocity - behind[i].velocity) / (2.0 * h);
            let a = now[i].acceleration;
            assert!((rate - a).abs() < 1e-6 * a.abs().max(1.0), "axis {i}: dv/dt = {rate}, x_p'' = {a} m/s^2");
            assert!(a.abs() > 0.1, "axis {i} accelerates: {a} m/s^2");
        }
    }
}

/// The joint angle from the law of cosines, by hand: `L = l_min + x_p`,
/// `cos psi = (a^2 + b^2 - L^2) / (2 a b)`, `q = psi - phi`.
#[test]
fn joint_angles_follow_the_law_of_cosines() {
    let r = reference::robot();
    let x = moving_state(&r);
    let q = r.joint_angles(&x);
    for i in 0..2 {
        let m = reference::mount(i);
        let l = m.l_min + x[i];
        let psi = ((m.a * m.a + m.b * m.b - l * l) / (2.0 * m.a * m.b)).acos();
        assert!((q[i] - (psi - m.phi)).abs() < 1e-12, "axis {i}: q = {} against {}", q[i], psi - m.phi);
    }
    assert!(q[0] != q[1]);
}

#[test]
fn state_names_units_and_axis_indices_agree() {
    let r = reference::robot();
    for axis in 0..2 {
        let s = r.axis_states(axis);
        let n = axis + 1;
        assert_eq!(r.state_name(s.position), format!("x{n} [m]"));
        assert_eq!(r.state_name(s.rate), format!("q{n}_rate [rad/s]"));
        assert_eq!(r.state_name(s.pressure_a), format!("pA{n} [Pa]"));
        assert_eq!(r.state_name(s.pressure_b), format!("pB{n} [Pa]"));
        assert_eq!(r.state_name(s.spool), format!("spool{n} [-]"));
        assert_eq!(r.state_name(s.spool + 1), format!("spool_rate{n} [1/s]"));
    }
    // The layout: the arm's four states, then each axis's four, no supply state.
    assert_eq!((r.axis_states(0).pressure_a, r.axis_states(1).pressure_a), (4, 8));
    assert!(r.supply_states().is_empty());
}

/// Positions scale with the stroke (0.25 and 0.12 m), pressures with the
/// supply (120 bar), joint rates and spool states with 1.
#[test]
fn state_scales_are_the_strokes_the_supply_and_ones() {
    let p = 120.0e5;
    assert_eq!(reference::robot().state_scales(), [0.25, 0.12, 1.0, 1.0, p, p, 1.0, 1.0, p, p, 1.0, 1.0]);
}
