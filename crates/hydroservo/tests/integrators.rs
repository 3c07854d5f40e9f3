//! The integrators: RK4's order of convergence and its agreement with the
//! adaptive Dormand-Prince method.

use hydroservo::control::Controller;
use hydroservo::control::open_loop::OpenLoop;
use hydroservo::control::signal::Signal;
use hydroservo::math::StateVec;
use hydroservo::plant::Plant;
use hydroservo::reference;
use hydroservo::sensing::SensorModel;
use hydroservo::sim::closed_loop::{Axis, SimConfig, simulate};
use hydroservo::sim::integrator::Integrator;
use hydroservo::sim::trajectory::Reference;

fn open_loop_axes() -> [Axis; 2] {
    let sine = |phase| Axis {
        controller: Controller::OpenLoop(OpenLoop {
            signal: Signal::Sine { amplitude: 0.2, frequency: 0.5, phase, offset: 0.0 },
        }),
        reference: Reference::None,
    };
    [sine(0.0), sine(std::f64::consts::FRAC_PI_2)]
}

fn final_state(integrator: Integrator, sample_rate: f64, duration: f64) -> StateVec<12> {
    let robot = reference::robot();
    let x0 = robot.rest_state(0.0, &[0.125, 0.06]).unwrap();
    let config = SimConfig { sample_rate, duration, integrator, seed: 0 };
    simulate(&robot, x0, &open_loop_axes(), &SensorModel::Ideal, &config).unwrap().final_state
}

/// Halving the step divides RK4's error by 2^4 = 16 on the full robot: the
/// chamber pressures, whose error dominates, converge with order 4. Positions
/// and joint rates converge at least as fast (here some faster: their error
/// is dominated by the oscillations' amplitude, which RK4 gets right to fifth
/// order).
#[test]
fn rk4_converges_with_fourth_order() {
    let (rate, duration) = (1000.0, 0.4);
    let reference = final_state(Integrator::Rk4 { substeps: 64 }, rate, duration);
    let runs: Vec<StateVec<12>> =
        [2, 4, 8].iter().map(|&n| final_state(Integrator::Rk4 { substeps: n }, rate, duration)).collect();
    let names = reference::robot().state_names();
    for i in 0..8 {
        let errors: Vec<f64> = runs.iter().map(|x| (x[i] - reference[i]).abs()).collect();
        for w in errors.windows(2) {
            let order = (w[0] / w[1]).log2();
            let pressure = i >= 4;
            let ok = if pressure { (3.6..4.4).contains(&order) } else { order >= 3.6 };
            assert!(ok, "{}: observed order {order} from errors {errors:?}", names[i]);
        }
    }
}

/// RK4 (10 substeps at 1 kHz) and Dopri5 agree on open-loop-sine within 1 um.
#[test]
fn rk4_and_dopri5_agree_on_open_loop_sine() {
    let rk4 = final_state(Integrator::Rk4 { substeps: 10 }, 1000.0, 4.0);
    for rtol in [1e-6, 1e-8] {
        let dp = final_state(Integrator::Dopri5 { rtol }, 1000.0, 4.0);
        for i in 0..2 {
            assert!((rk4[i] - dp[i]).abs() < 1e-6, "rtol {rtol}: x{} differs by {} m", i + 1, (rk4[i] - dp[i]).abs());
        }
    }
}
