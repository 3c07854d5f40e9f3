//! Physics identities of the plant models: energy, power balance, static
//! balance, the hydraulic natural frequency, and the pressure floor.

use hydroservo::control::Controller;
use hydroservo::control::open_loop::OpenLoop;
use hydroservo::math::{StateVec, Vec2};
use hydroservo::plant::Plant;
use hydroservo::plant::arm::ArmTrig;
use hydroservo::plant::assembly::ActuatorOnMass;
use hydroservo::plant::assembly::Robot;
use hydroservo::reference;
use hydroservo::sensing::SensorModel;
use hydroservo::sim::closed_loop::{Axis, SimConfig, simulate};
use hydroservo::sim::integrator::{Integrator, rk4_step};
use hydroservo::time_signal::Signal;

/// The arm alone, no hydraulics, no friction: `M q'' + c + g = 0` conserves
/// kinetic plus potential energy. RK4 at 0.1 ms over 10 s of a swinging
/// double pendulum.
#[test]
fn free_arm_conserves_energy() {
    let arm = reference::arm();
    let m_p = reference::PAYLOAD;
    // Links start horizontal and swing down through the hanging pose.
    let mut q = Vec2::new(0.0, 0.3);
    let mut qd = Vec2::new(0.5, -1.0);
    let energy = |q: Vec2, qd: Vec2| arm.energy(&ArmTrig::from_angles(q), qd, m_p);
    // Energy above the lowest pose (both links hanging), so the scale is the swing's.
    let hanging = Vec2::new(-std::f64::consts::FRAC_PI_2, 0.0);
    let e_low = energy(hanging, Vec2::zeros());
    let e0 = energy(q, qd);
    let accel = |q: Vec2, qd: Vec2| arm.acceleration(&ArmTrig::from_angles(q), qd, Vec2::zeros(), m_p);
    let h = 1e-4;
    let mut worst: f64 = 0.0;
    for _ in 0..100_000 {
        let (a1, v1) = (accel(q, qd), qd);
        let (a2, v2) = (accel(q + v1 * (h / 2.0), qd + a1 * (h / 2.0)), qd + a1 * (h / 2.0));
        let (a3, v3) = (accel(q + v2 * (h / 2.0), qd + a2 * (h / 2.0)), qd + a2 * (h / 2.0));
        let (a4, v4) = (accel(q + v3 * h, qd + a3 * h), qd + a3 * h);
        q += (v1 + (v2 + v3) * 2.0 + v4) * (h / 6.0);
        qd += (a1 + (a2 + a3) * 2.0 + a4) * (h / 6.0);
        worst = worst.max((energy(q, qd) - e0).abs() / (e0 - e_low));
    }
    assert!(worst < 1e-6, "relative energy drift {worst:e}");
    // It really swung: the arm passed far from where it started.
    assert!(q[0] < -0.5 || q[0] > 0.5 || energy(q, Vec2::zeros()) < e0 - 1.0);
}

/// In the robot's own piston coordinates the arm's energy changes exactly by
/// the work of the piston forces: `d/dt E = sum F_i x_p,i'`. Checked along a
/// driven run (valves open, pistons moving, friction on).
#[test]
fn robot_energy_changes_by_the_work_of_the_piston_forces() {
    let robot = reference::robot();
    let mut x = robot.rest_state(0.0, &[0.125, 0.06]).unwrap();
    let u = [0.3, -0.2];
    let h = 2e-5;
    let e0 = robot.mechanical_energy(0.0, &x);
    let power = |x: &StateVec<12>| {
        let s = robot.signals(0.0, x, &u);
        (0..2)
            .map(|i| {
                robot.axes[i].piston_force(s[i].position, s[i].velocity, s[i].pressure_a, s[i].pressure_b)
                    * s[i].velocity
            })
            .sum::<f64>()
    };
    let mut work = 0.0;
    let mut p_prev = power(&x);
    let mut e_scale: f64 = 0.0;
    for _ in 0..10_000 {
        x = rk4_step(&robot, 0.0, &x, &u, h);
        let p = power(&x);
        work += 0.5 * (p + p_prev) * h; // trapezoidal, second order
        p_prev = p;
        e_scale = e_scale.max(work.abs());
    }
    let de = robot.mechanical_energy(0.0, &x) - e0;
    assert!(e_scale > 1.0, "the run did work: {e_scale} J");
    assert!((de - work).abs() < 1e-6 * e_scale, "dE = {de} J, work = {work} J");
}

/// At rest in static balance every rate vanishes: the pistons hold the arm.
/// With leakage, the only rates left are the leakage's `-/+ beta C_L p_L / V`.
#[test]
fn static_balance_gives_zero_rates() {
    let leaky = reference::robot();
    let mut tight = leaky.clone();
    for a in &mut tight.axes {
        a.cylinder.leakage = 0.0;
    }
    for pos in [[0.125, 0.06], [0.02, 0.11], [0.24, 0.01]] {
        let x = tight.rest_state(0.0, &pos).unwrap();
        let dx = tight.derivatives(0.0, &x, &[0.0, 0.0]);
        for (i, d) in dx.iter().enumerate() {
            // Accelerations: rounding of g / r against A_p p_L.
            assert!(d.abs() < 1e-9, "state {i} rate {d} at {pos:?}");
        }
        // The balance is A_p p_L = g_i / r_i.
        let f = tight.mechanism.static_forces(reference::PAYLOAD, pos);
        for i in 0..2 {
            let a = tight.axes[i].cylinder.area_a;
            let s = tight.axis_states(i);
            assert!((a * (x[s.pressure_a] - x[s.pressure_b]) - f[i]).abs() < 1e-9 * f[i].abs());
        }
        let dx = leaky.derivatives(0.0, &x, &[0.0, 0.0]);
        for i in 0..2 {
            let c = &leaky.axes[i].cylinder;
            let (v_a, v_b) = c.volumes(pos[i]);
            let s = leaky.axis_states(i);
            let leak = c.leakage * (x[s.pressure_a] - x[s.pressure_b]);
            let (ea, eb) = (-c.bulk_modulus * leak / v_a, c.bulk_modulus * leak / v_b);
            assert!((dx[s.pressure_a] - ea).abs() < 1e-9 * ea.abs() && (dx[s.pressure_b] - eb).abs() < 1e-9 * eb.abs());
        }
    }
}

/// The hydraulic spring: a load step on a single actuator with the valve
/// closed rings at `sqrt(beta A^2 (1/V_A + 1/V_B) / M)`.
#[test]
fn hydraulic_natural_frequency_of_the_single_actuator() {
    let mut plant = ActuatorOnMass::new(reference::actuator(0), 680.0, 0.0);
    let x_p = 0.125;
    let mut x0 = plant.rest_state(0.0, &[x_p]).unwrap();
    x0[1] = 0.0;
    plant.body_mut().load_force = 1000.0; // the step, at t = 0
    let axes = [Axis {
        controller: Controller::OpenLoop(OpenLoop { lap_compensation: 0.0, signal: Signal::Constant { value: 0.0 } }),
        reference: None,
    }];
    let config =
        SimConfig { sample_rate: 20_000.0, duration: 0.3, integrator: Integrator::Rk4 { substeps: 2 }, seed: 0 };
    let out = simulate(&plant, x0, &axes, &SensorModel::Ideal, &config).unwrap();
    // Zero crossings of the velocity, interpolated between samples.
    let mut crossings = Vec::new();
    for w in out.records.windows(2) {
        let (a, b) = (w[0].axes[0].truth.velocity, w[1].axes[0].truth.velocity);
        if a != 0.0 && a.signum() != b.signum() {
            crossings.push(w[0].t + (w[1].t - w[0].t) * a / (a - b));
        }
    }
    assert!(crossings.len() > 10, "{} crossings", crossings.len());
    let n = crossings.len() - 1;
    let period = 2.0 * (crossings[n] - crossings[0]) / n as f64;
    let measured = std::f64::consts::TAU / period;
    let c = &plant.axes[0].cylinder;
    let expected = c.hydraulic_stiffness(x_p) / plant.body().mass;
    let expected = expected.sqrt();
    let rel = (measured - expected).abs() / expected;
    assert!(rel < 0.02, "measured {measured} rad/s, expected {expected} rad/s");
}

/// Pressures never go below zero, even when a valve slams fully open and a
/// piston is driven into its end stop while the other chamber is sucked empty.
#[test]
fn pressures_stay_non_negative_under_cavitation() {
    let robot: Robot = reference::robot();
    for (u1, u2) in [(1.0, -1.0), (-1.0, 1.0)] {
        let x0 = robot.rest_state(0.0, &[0.125, 0.06]).unwrap();
        let axes = [
            Axis {
                controller: Controller::OpenLoop(OpenLoop {
                    lap_compensation: 0.0,
                    signal: Signal::Step { time: 0.0, initial: 0.0, final_value: u1 },
                }),
                reference: None,
            },
            Axis {
                controller: Controller::OpenLoop(OpenLoop {
                    lap_compensation: 0.0,
                    signal: Signal::Step { time: 0.5, initial: 0.0, final_value: u2 },
                }),
                reference: None,
            },
        ];
        let config =
            SimConfig { sample_rate: 1000.0, duration: 2.0, integrator: Integrator::Rk4 { substeps: 10 }, seed: 0 };
        let out = simulate(&robot, x0, &axes, &SensorModel::Ideal, &config).unwrap();
        let mut p_min = f64::INFINITY;
        let mut hit_stop = false;
        for r in &out.records {
            for (i, a) in r.axes.iter().enumerate() {
                p_min = p_min.min(a.truth.pressure_a).min(a.truth.pressure_b);
                hit_stop |= a.truth.position < 0.0 || a.truth.position > robot.strokes()[i];
            }
        }
        assert!(hit_stop, "the run should reach an end stop");
        assert!(p_min >= 0.0, "pressure fell to {p_min} Pa");
        assert!(p_min < 1.0e5, "the run should reach the cavitation region, p_min = {p_min} Pa");
    }
}
