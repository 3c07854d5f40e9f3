//! The linearised drive against what it must equal: the analytic axis
//! model, the textbook hydraulic frequency, the two-mass modes of the arm,
//! the continuous-time gain margin, and the nonlinear plant itself.

use nalgebra::{Matrix2, Vector2};

use hydroservo::analysis::linear_model::{OUTPUTS_PER_AXIS, linearise};
use hydroservo::analysis::loop_response::{LoopLaw, SampledAxis};
use hydroservo::analysis::operating_point::operating_point;
use hydroservo::analysis::sine_dwell::{DwellSettings, velocity_response};
use hydroservo::control::AxisModel;
use hydroservo::control::linearised::LinearisedAxis;
use hydroservo::plant::Plant;
use hydroservo::plant::arm::ArmTrig;
use hydroservo::plant::assembly::ActuatorOnMass;
use hydroservo::reference;

fn actuator() -> ActuatorOnMass {
    ActuatorOnMass::new(reference::actuator(0), 680.0, 1500.0)
}

/// The same without load: the holding command is 0.
fn unloaded_actuator() -> ActuatorOnMass {
    ActuatorOnMass::new(reference::actuator(0), 680.0, 0.0)
}

/// The central-difference Jacobian of the single actuator's right-hand side
/// in `(v, p_A, p_B)` is the analytic matrix of `LinearisedAxis`. Without
/// load the holding command is 0 and so is the valve's flow-pressure
/// coefficient, which the analytic model neglects (under load it is
/// `u* K_v / (2 sqrt(dp))`, 7 % of the leakage's here).
#[test]
fn the_jacobian_is_the_analytic_axis_model() {
    let p = unloaded_actuator();
    for x in [0.05, 0.125, 0.2] {
        let op = operating_point(&p, &[x]).unwrap();
        let model = linearise(&p, &op);
        let lin = LinearisedAxis::at(&AxisModel::nominal(&p.axes[0], p.supply.0, p.axis_loads(0.0, &[x])[0]), x);
        // Both in the same coordinates: (x, v, p_A / s, p_B / s) against the
        // model's states scaled by their typical magnitudes.
        let (a4, _) = lin.state_space();
        // Both in SI: the analytic model's pressures are in units of sc, the
        // linearisation's states in units of their typical magnitudes.
        let sc = a4[(1, 2)] * p.body().mass / p.axes[0].cylinder.area_a;
        let d = |k: usize| if k >= 2 { sc } else { 1.0 };
        let s = &model.scales;
        for r in 0..4 {
            for c in 0..4 {
                let analytic = a4[(r, c)] * d(r) / d(c);
                let numeric = model.a[(r, c)] * s[r] / s[c];
                let tol = 1e-6 * analytic.abs() + 1e-9;
                assert!((numeric - analytic).abs() <= tol, "x = {x}: A[{r},{c}] {numeric} vs {analytic}");
            }
        }
    }
}

#[test]
fn the_single_actuator_mode_is_the_textbook_frequency() {
    let p = actuator();
    for x in [0.03, 0.125, 0.22] {
        let op = operating_point(&p, &[x]).unwrap();
        let modes = linearise(&p, &op).modes();
        assert_eq!(modes.len(), 1);
        let c = &p.axes[0].cylinder;
        let (v_a, v_b) = c.volumes(x);
        let formula = (c.bulk_modulus * c.area_a.powi(2) * (1.0 / v_a + 1.0 / v_b) / p.body().mass).sqrt();
        let w = modes[0].natural_frequency;
        assert!((w - formula).abs() < 5e-3 * formula, "x = {x}: {w} vs {formula} rad/s");
        assert!(modes[0].damping > 0.0 && modes[0].damping < 0.05);
    }
}

/// The robot's coupled modes: with the hydraulics as joint springs
/// `K = diag(r_i^2 k_h,i)` on the arm's mass matrix, the undamped modes are
/// `sqrt(eig(M^-1 K))`; the linearisation's agree within 1 %.
#[test]
fn the_robots_coupled_modes_are_the_two_mass_modes() {
    let robot = reference::robot();
    let x = [0.125, 0.06];
    let op = operating_point(&robot, &x).unwrap();
    let modes = linearise(&robot, &op).modes();
    assert_eq!(modes.len(), 2);
    let poses = [0, 1].map(|i| robot.mechanism.mounts[i].pose_from_piston(x[i]));
    let trig = ArmTrig { c1: poses[0].cos_q, s1: poses[0].sin_q, c2: poses[1].cos_q, s2: poses[1].sin_q };
    let m = robot.mechanism.arm.mass_matrix(&trig, robot.mechanism.payload.mass(0.0));
    let k = Matrix2::from_diagonal(&Vector2::from_fn(|i, _| {
        poses[i].moment_arm.powi(2) * robot.axes[i].cylinder.hydraulic_stiffness(x[i])
    }));
    let mut expected: Vec<f64> =
        (m.try_inverse().unwrap() * k).complex_eigenvalues().iter().map(|l| l.re.sqrt()).collect();
    expected.sort_by(f64::total_cmp);
    for (mode, w) in modes.iter().zip(&expected) {
        assert!((mode.natural_frequency - w).abs() < 0.01 * w, "{} vs {w} rad/s", mode.natural_frequency);
    }
    // The coupling splits them far from the per-axis values (other axis locked).
    let loads = robot.axis_loads(0.0, &x);
    let locked =
        LinearisedAxis::at(&AxisModel::nominal(&robot.axes[0], robot.supply.0, loads[0]), x[0]).natural_frequency();
    assert!(modes[0].natural_frequency < 0.9 * locked);
}

/// At a high sample rate the hold's lag vanishes and the discrete margin is
/// the continuous one the baseline was designed for; at 1 kHz the half
/// sample's lag moves the phase crossover a little below the sharp
/// resonance, where the loop gain is a little lower (the margin rises by
/// about 0.5 %).
#[test]
fn the_sampled_margin_tends_to_the_continuous_design() {
    let model = AxisModel::nominal_models(&reference::robot())[0];
    let lin = LinearisedAxis::at(&model, 0.125);
    let k_p = lin.gain_for_margin(2.0);
    let law = LoopLaw::Proportional(k_p);
    let fast = SampledAxis::new(&lin, 1e6).margins(&law, 0.1);
    assert!((fast.gain_margin - 2.0).abs() < 1e-4, "{}", fast.gain_margin);
    let slow = SampledAxis::new(&lin, 1e3).margins(&law, 0.1);
    assert!(slow.gain_margin > 2.001 && slow.gain_margin < 2.02, "{}", slow.gain_margin);
    assert!(slow.phase_crossover.unwrap() < fast.phase_crossover.unwrap());
    // The integrator loop: crossover at K_p K_q / A_p with 90 deg of phase.
    let w_gc = k_p * lin.flow_gain_a / lin.area_a;
    assert!((fast.gain_crossover.unwrap() - w_gc).abs() < 1e-3 * w_gc);
    assert!((fast.phase_margin_deg.unwrap() - 90.0).abs() < 0.5);
    // The closed loop follows a unit step without overshoot, at that rate.
    let step = SampledAxis::new(&lin, 1e3).step_response(&law, 3000);
    let at_tau = step.iter().find(|(t, _)| *t >= 1.0 / w_gc).unwrap().1;
    assert!((at_tau - (1.0 - (-1.0f64).exp())).abs() < 0.02, "{at_tau}");
    assert!(step.iter().all(|(_, x)| *x < 1.0 + 1e-6));
}

/// The nonlinear robot, driven by a small valve sine about its holding
/// command, moves as the linearisation says: within 1 dB and 5 degrees at
/// eight frequencies below the first mode, on both axes.
#[test]
fn a_sine_dwell_on_the_nonlinear_robot_agrees_with_the_linearisation() {
    let robot = reference::robot();
    let op = operating_point(&robot, &[0.125, 0.06]).unwrap();
    let model = linearise(&robot, &op);
    let first = model.modes()[0].natural_frequency;
    for axis in 0..2 {
        for k in 0..8 {
            let w = first / 20.0 * 10f64.powf(k as f64 / 7.0);
            let sim = velocity_response(&robot, &op, axis, w, &DwellSettings::default()).unwrap();
            let lin = model.response(OUTPUTS_PER_AXIS * axis + 1, axis, w);
            let db = 20.0 * (sim.norm() / lin.norm()).log10();
            let deg = (sim / lin).arg().to_degrees();
            assert!(db.abs() < 1.0 && deg.abs() < 5.0, "axis {axis} at {w:.1} rad/s: {db:.3} dB, {deg:.2} deg");
        }
    }
}

/// `C(z)` of the PID is the z-transform of the command sequence the law
/// itself produces after an error impulse: `sum_k u_k z^-k / e_0`, summed
/// where it converges (`|z| > 1`, the integral's steps never decay) over
/// 4000 samples, `|z|^-4000 = 1e-85`. The law has started (one sample at
/// zero error) so the impulse sees no start-up without a derivative kick.
#[test]
fn the_pid_loop_law_is_the_z_transform_of_the_pid_it_runs() {
    use hydroservo::control::pid::Pid;
    use hydroservo::control::{ControlInput, ControlLaw, Controller};
    use hydroservo::signals::{Measurement, RefSample};
    use nalgebra::Complex;

    let pid = Pid { k_p: 10.0, k_i: 50.0, k_d: 0.2, derivative_filter: 4e-3, anti_windup: true };
    let t = 1e-3;
    let error = 1e-4;
    let input = |e: f64| ControlInput {
        t: 0.0,
        dt: t,
        reference: Some(RefSample { position: e, ..Default::default() }),
        measured: Measurement { position: 0.0, ..Default::default() },
    };
    let (mut state, _) = pid.step(&pid.initial_state(), &input(0.0));
    let mut commands = Vec::new();
    for k in 0..4000 {
        let (next, out) = pid.step(&state, &input(if k == 0 { error } else { 0.0 }));
        assert!(out.u.abs() < 0.5, "no saturation: u = {}", out.u);
        commands.push(out.u / error);
        state = next;
    }
    let law = LoopLaw::of(&Controller::Pid(pid)).expect("a PID is a linear law");
    assert_eq!(law.name(), "PID");
    for z in [Complex::from_polar(1.05, 0.3), Complex::from_polar(1.2, 2.0), Complex::new(1.01, 0.0)] {
        let series: Complex<f64> = commands.iter().rev().fold(Complex::new(0.0, 0.0), |acc, &h| acc * z.inv() + h);
        let formula = law.response(z, t);
        assert!((formula - series).norm() < 1e-9 * series.norm(), "z = {z}: C(z) = {formula}, series {series}");
    }
}

/// The linear baseline's loop part is its proportional gain; the laws that
/// are not linear have none.
#[test]
fn the_linear_baselines_loop_law_is_its_gain() {
    use hydroservo::control::linear::{Linear, ProportionalGain};
    use hydroservo::control::open_loop::OpenLoop;
    use hydroservo::control::{AxisModel, Controller};
    use hydroservo::time_signal::Signal;
    use nalgebra::Complex;

    let model =
        AxisModel::nominal(&reference::actuator(0), reference::supply(), actuator().axis_loads(0.0, &[0.125])[0]);
    let linear = Linear::design(&model, ProportionalGain::Fixed(3.5), true).unwrap();
    let law = LoopLaw::of(&Controller::Linear(linear)).expect("the baseline is linear");
    assert_eq!(law, LoopLaw::Proportional(3.5));
    assert_eq!(law.name(), "linear P");
    assert_eq!(law.response(Complex::from_polar(1.0, 0.7), 1e-3), Complex::new(3.5, 0.0));
    assert_eq!(
        LoopLaw::of(&Controller::OpenLoop(OpenLoop { lap_compensation: 0.0, signal: Signal::Constant { value: 0.0 } })),
        None
    );
}

/// Equal areas, at mid stroke without load: the linearised model's
/// `x_p / u` is the textbook
/// `A k K_q / (s (M s^2 + (B + M k C_L) s + k (A^2 + B C_L)))`
/// with `k = 2 beta / V` and `K_q = K_v sqrt((p_S - p_T) / 2)`, here within
/// the central differences' 1e-6.
#[test]
fn the_linear_models_response_is_the_textbook_transfer_function() {
    let p = unloaded_actuator();
    let op = operating_point(&p, &[0.125]).unwrap();
    let model = linearise(&p, &op);
    let c = &p.axes[0].cylinder;
    let (v, _) = c.volumes(0.125);
    let (a, k, m, b, c_l) = (c.area_a, 2.0 * c.bulk_modulus / v, p.body().mass, p.axes[0].friction.viscous, c.leakage);
    let k_q = p.axes[0].valve.k_v() * (0.5 * (120.0e5 - 1.0e5f64)).sqrt();
    for w in [20.0, 150.0, 900.0] {
        let s = nalgebra::Complex::new(0.0, w);
        let textbook = a * k * k_q / (s * (s * s * m + s * (b + m * k * c_l) + k * (a * a + b * c_l)));
        let ours = model.response(0, 0, w);
        assert!((ours - textbook).norm() < 1e-5 * textbook.norm(), "w = {w}: {ours} against {textbook} m");
    }
}

/// A valve with spool dynamics adds the spool's own pair to the model: the
/// spool is driven by the command alone, so its mode is exactly the
/// laboratory spool's 100 Hz at damping 0.7, beside the hydraulic one.
#[test]
fn a_spool_adds_its_own_mode() {
    use hydroservo::plant::valve::{Valve, ValveParams};
    let mut p = actuator();
    p.axes[0].valve = Valve::new(ValveParams { spool: Some(reference::lab_spool()), ..p.axes[0].valve.params });
    let op = operating_point(&p, &[0.125]).unwrap();
    let model = linearise(&p, &op);
    assert_eq!(model.states.len(), 6);
    let modes = model.modes();
    let w = std::f64::consts::TAU * 100.0;
    assert!(
        modes.iter().any(|m| (m.natural_frequency - w).abs() < 1e-6 * w && (m.damping - 0.7).abs() < 1e-6),
        "{modes:?}"
    );
    assert_eq!(modes.len(), 2);
}

/// The PID loop of the sampled HSS 1 at 1 kHz: `K_p` for a gain margin of
/// 3 on the continuous model, `K_i = 5 K_p`, a little derivative action.
fn sampled_pid_loop() -> (SampledAxis, hydroservo::control::pid::Pid) {
    let model = AxisModel::nominal_models(&reference::robot())[0];
    let lin = LinearisedAxis::at(&model, 0.125);
    let k_p = lin.gain_for_margin(3.0);
    let pid =
        hydroservo::control::pid::Pid { k_p, k_i: 5.0 * k_p, k_d: 0.002, derivative_filter: 2e-3, anti_windup: false };
    (SampledAxis::new(&lin, 1e3), pid)
}

/// The discrete closed loop run sample by sample, `x_{k+1} = Phi x_k +
/// Gamma u_k` with the PID's recursion on `e_k = r_k - x_k`, the previous
/// error starting at `last`: the position `x_k[0]` of each of `samples`
/// samples for the reference `r(t_k)`.
fn closed_loop_positions(
    axis: &SampledAxis,
    pid: &hydroservo::control::pid::Pid,
    samples: usize,
    mut last: f64,
    reference: impl Fn(f64) -> f64,
) -> Vec<f64> {
    let t = axis.period;
    let (mut x, mut integral, mut derivative) = (nalgebra::Vector4::<f64>::zeros(), 0.0, 0.0);
    let mut positions = Vec::with_capacity(samples);
    for k in 0..samples {
        positions.push(x[0]);
        let e = reference(k as f64 * t) - x[0];
        integral += pid.k_i * e * t;
        derivative = (pid.derivative_filter * derivative + pid.k_d * (e - last)) / (pid.derivative_filter + t);
        last = e;
        x = axis.phi * x + axis.gamma * (pid.k_p * e + integral + derivative);
    }
    positions
}

/// The closed loop of [`closed_loop_positions`] on a cosine reference at
/// about `w` [rad/s], its period rounded to whole samples: the frequency run
/// and the settled position's complex amplitude against the reference's,
/// over whole periods (at least 2000 samples) after 30 s.
fn closed_loop_amplitude(
    axis: &SampledAxis,
    pid: &hydroservo::control::pid::Pid,
    w: f64,
) -> (f64, nalgebra::Complex<f64>) {
    let t = axis.period;
    let period = (std::f64::consts::TAU / (w * t)).round() as usize;
    let w = std::f64::consts::TAU / (period as f64 * t);
    let window = period * 2000usize.div_ceil(period);
    let settled = 30_000;
    let positions = closed_loop_positions(axis, pid, settled + window, 0.0, |t| (w * t).cos());
    let correlation = (settled..settled + window)
        .map(|k| nalgebra::Complex::from_polar(2.0 * positions[k] / window as f64, -w * k as f64 * t))
        .sum();
    (w, correlation)
}

/// The sampled PID loop behaves as `L(z) = C(z) G(z)` says: run sample by
/// sample it settles on a 5 Hz cosine reference to the amplitude and phase
/// of `L / (1 + L)` at that frequency.
#[test]
fn the_sampled_pid_loop_follows_its_closed_loop_response() {
    let (axis, pid) = sampled_pid_loop();
    let law = LoopLaw::Pid(pid);
    let w = std::f64::consts::TAU * 5.0;
    let (w_run, run) = closed_loop_amplitude(&axis, &pid, w);
    assert_eq!(w_run, w, "200 samples a period");
    let l = axis.open_loop(&law, w);
    let closed = l / (l + 1.0);
    assert!((run - closed).norm() < 1e-6 * closed.norm(), "run {run}, L / (1 + L) = {closed}");
    assert!((closed.norm() - 1.0).abs() > 1e-3, "the loop is not transparent at 5 Hz: {}", closed.norm());
}

/// The PID loop's margins, each against what defines it, found another way:
/// `|L| = 1` at the gain crossover and the phase margin `180 + arg L` there;
/// the gain margin is the factor on all three gains at which a pole of the
/// closed loop's own state-space matrix (plant, integral, filtered
/// derivative, last error) reaches the unit circle; at the bandwidth the
/// loop run sample by sample follows a sine at 3 dB below its amplitude
/// (`10^(-3/20)`, the loop of type 1 following at `z = 1` exactly). Its phase starts near -180 deg (two integrators) and rises
/// before it falls through -180 deg at the resonance.
#[test]
fn the_sampled_pid_loops_margins_are_what_defines_them() {
    let (axis, pid) = sampled_pid_loop();
    let law = LoopLaw::Pid(pid);
    let m = axis.margins(&law, 0.1);
    let w_gc = m.gain_crossover.unwrap();
    let l = axis.open_loop(&law, w_gc);
    assert!((l.norm() - 1.0).abs() < 1e-9, "|L| = {} at the gain crossover", l.norm());
    let pm = m.phase_margin_deg.unwrap();
    assert!((pm - (180.0 + l.arg().to_degrees())).abs() < 1e-6 && pm > 10.0 && pm < 90.0, "phase margin {pm} deg");

    let t = axis.period;
    let poles = |g: f64| {
        let (kp, ki, kd, tf) = (g * pid.k_p, g * pid.k_i, g * pid.k_d, pid.derivative_filter);
        // s_k = [x_k (4), I_{k-1}, D_{k-1}, e_{k-1}], e_k = -x_k[0].
        let mut a = nalgebra::DMatrix::<f64>::zeros(7, 7);
        let e_row = |r: &mut nalgebra::DMatrix<f64>, row: usize, scale: f64| r[(row, 0)] += -scale;
        // I_k = I_{k-1} + K_i T e_k
        a[(4, 4)] = 1.0;
        e_row(&mut a, 4, ki * t);
        // D_k = (T_f D_{k-1} + K_d (e_k - e_{k-1})) / (T_f + T)
        a[(5, 5)] = tf / (tf + t);
        e_row(&mut a, 5, kd / (tf + t));
        a[(5, 6)] = -kd / (tf + t);
        // e_k
        e_row(&mut a, 6, 1.0);
        // u_k = K_p e_k + I_k + D_k, x_{k+1} = Phi x_k + Gamma u_k
        let mut u = nalgebra::DVector::<f64>::zeros(7);
        u[0] = -kp;
        for k in 0..7 {
            u[k] += a[(4, k)] + a[(5, k)];
        }
        for r in 0..4 {
            for k in 0..7 {
                a[(r, k)] = if k < 4 { axis.phi[(r, k)] } else { 0.0 } + axis.gamma[r] * u[k];
            }
        }
        hydroservo::math::eigenvalues(a)
    };
    // The chambers' mean pressure is an integrator neither the valve nor the
    // position reaches (equal areas, leakage across the piston only): a pole
    // at z = 1 for every gain, left out.
    let spectral_radius =
        |g: f64| poles(g).iter().filter(|z| (*z - 1.0).norm() > 1e-7).map(|z| z.norm()).fold(0.0, f64::max);
    assert_eq!(poles(1.0).iter().filter(|z| (*z - 1.0).norm() <= 1e-7).count(), 1);
    let gm = m.gain_margin;
    assert!(gm > 1.5 && gm < 10.0, "gain margin {gm}");
    assert!((spectral_radius(gm) - 1.0).abs() < 1e-6, "at the margin: {}", spectral_radius(gm));
    assert!(spectral_radius(0.99 * gm) < 1.0 && spectral_radius(1.01 * gm) > 1.0);
    // The poles that reach the circle there turn at the phase crossover.
    let w_pc = m.phase_crossover.unwrap();
    assert!(
        poles(gm).iter().any(|z| (z.norm() - 1.0).abs() < 1e-6 && (z.arg().abs() - w_pc * t).abs() < 1e-6 * w_pc * t)
    );
    let l = axis.open_loop(&law, w_pc);
    assert!(l.im.abs() < 1e-9 * l.norm() && l.re < 0.0, "L = {l} at the phase crossover");

    let w_bw = m.bandwidth.unwrap();
    let (w_run, amplitude) = closed_loop_amplitude(&axis, &pid, w_bw);
    // The period rounded to whole samples moves the frequency by < 0.05 %.
    assert!((w_run / w_bw - 1.0).abs() < 5e-4);
    let amplitude = amplitude.norm();
    assert!((amplitude - 10f64.powf(-3.0 / 20.0)).abs() < 1e-3, "{amplitude} at {w_run} rad/s");
}

/// The PID's step response: the loop's own recursion, sample by sample,
/// from rest (the previous error 0, so the derivative kicks at the step as
/// at a reference step during a run), and no error left at the end (the
/// integral).
#[test]
fn the_sampled_pid_step_response_is_the_loop_run_sample_by_sample() {
    let (axis, pid) = sampled_pid_loop();
    let step = axis.step_response(&LoopLaw::Pid(pid), 30_000);
    let t = axis.period;
    let by_hand = closed_loop_positions(&axis, &pid, step.len(), 0.0, |_| 1.0);
    for (k, (&(t_k, x_k), x)) in step.iter().zip(&by_hand).enumerate() {
        assert_eq!(t_k, k as f64 * t);
        assert!((x_k - x).abs() < 1e-12, "sample {k}: {x_k} against {x}");
    }
    assert!((step.last().unwrap().1 - 1.0).abs() < 1e-4, "settled at {}", step.last().unwrap().1);
}

/// A small sine dwell on the single actuator (0.2 % of full command)
/// measures the linearisation's `x_p' / u`: here within 0.001 dB, and with a
/// lag of 0.004, 0.016 and 0.039 deg at 10, 40 and 100 rad/s, the same at
/// 5 and 20 kHz (so not the sampling: the plant's own small nonlinearity).
/// The half-sample lag of the held command, which the dwell takes out,
/// would be 0.29 deg at 100 rad/s; a dwell measured over part of a period,
/// or from the start-up transient, misses by more.
#[test]
fn a_small_sine_dwell_measures_the_linear_response() {
    let p = unloaded_actuator();
    let op = operating_point(&p, &[0.125]).unwrap();
    let model = linearise(&p, &op);
    let settings = DwellSettings { amplitude: 0.002, ..DwellSettings::default() };
    for w in [10.0, 40.0, 100.0] {
        let sim = velocity_response(&p, &op, 0, w, &settings).unwrap();
        let lin = model.response(1, 0, w);
        let db = 20.0 * (sim.norm() / lin.norm()).log10();
        let deg = (sim / lin).arg().to_degrees();
        assert!(db.abs() < 0.01 && deg.abs() < 0.1, "at {w} rad/s: {db:.4} dB, {deg:.4} deg");
    }
}

/// Sampled slowly (50 Hz, Nyquist 157 rad/s below the 198 rad/s resonance),
/// the P loop's phase reaches -180 deg only at Nyquist, where `z = -1` and
/// the loop is real and negative: the loop crosses the negative real axis
/// there, and the gain that puts a closed-loop pole at `z = -1` (`Phi -
/// Gamma g K_p C`) is the gain margin, not infinity.
#[test]
fn a_loop_sampled_below_its_resonance_has_its_phase_crossover_at_nyquist() {
    let model = AxisModel::nominal_models(&reference::robot())[0];
    let lin = LinearisedAxis::at(&model, 0.125);
    let k_p = lin.gain_for_margin(2.0);
    let axis = SampledAxis::new(&lin, 50.0);
    let law = LoopLaw::Proportional(k_p);
    let m = axis.margins(&law, 0.1);
    assert_eq!(m.phase_crossover, Some(axis.nyquist()));
    let l = axis.open_loop(&law, axis.nyquist());
    assert!(l.re < 0.0 && (m.gain_margin - 1.0 / l.norm()).abs() < 1e-12 * m.gain_margin, "{m:?}");
    let closed = |g: f64| {
        let a = axis.phi - axis.gamma * (g * k_p) * nalgebra::RowVector4::new(1.0, 0.0, 0.0, 0.0);
        hydroservo::math::eigenvalues(nalgebra::DMatrix::from_iterator(4, 4, a.iter().copied()))
    };
    let gm = m.gain_margin;
    assert!(gm > 20.0 && gm < 30.0, "{gm}");
    assert!(closed(gm).iter().any(|z| (z - nalgebra::Complex::new(-1.0, 0.0)).norm() < 1e-9), "{:?}", closed(gm));
    assert!(closed(1.01 * gm).iter().any(|z| z.norm() > 1.0));
    assert!(closed(0.99 * gm).iter().filter(|z| (*z - 1.0).norm() > 1e-7).all(|z| z.norm() < 1.0));
}
