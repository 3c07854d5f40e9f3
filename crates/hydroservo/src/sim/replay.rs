//! Open-loop replay: logged valve commands through the plant, with no
//! controller and no sensors.
//!
//! From the state `x_0` at `t_0`, each logged command `u_k` is held over
//! `[t_k, t_k+1)` (zero-order hold, as the closed loop holds its law's
//! output) and the integrator advances the plant:
//!
//! ```text
//! x_{k+1} = Phi(x_k, u_k; t_k, t_k + T),    t_k = t_0 + k T
//! ```
//!
//! The plant's true signals at each `t_k` go to the caller, so that a model
//! can be compared with a measured log sample by sample (output error).
//! A run's own commands replayed from its own start state give its
//! trajectory again: the loop is the closed loop's with the law taken out.

use crate::error::SimError;
use crate::math::StateVec;
use crate::plant::Plant;
use crate::signals::CylinderSignals;
use crate::sim::closed_loop::check_finite;
use crate::sim::integrator::{Integrator, Stepper};

/// Replays `commands` (one per sample, held to the next) from `x0` at
/// `t0`, samples `period` \[s\] apart. `visit(k, signals)` sees the plant's
/// signals at `t0 + k period` for `k = 0..=commands.len()`, each under the
/// command held into that sample (the first under `commands[0]`). Returns
/// the state at the end; fails on a non-finite state with its time and
/// variable, or when the integrator gives up.
pub fn replay<P, const N: usize, const A: usize>(
    plant: &P,
    integrator: Integrator,
    t0: f64,
    period: f64,
    x0: StateVec<N>,
    commands: &[[f64; A]],
    mut visit: impl FnMut(usize, &[CylinderSignals; A]),
) -> Result<StateVec<N>, SimError>
where
    P: Plant<N, A>,
{
    let mut stepper = Stepper::new(integrator, plant.state_scales());
    let mut x = x0;
    check_finite(plant, t0, &x)?;
    let first = commands.first().copied().unwrap_or([0.0; A]);
    visit(0, &plant.signals(t0, &x, &first));
    for (k, u) in commands.iter().enumerate() {
        let t = t0 + k as f64 * period;
        let t_next = t + period;
        x = stepper.advance(plant, t, t_next, &x, u)?;
        check_finite(plant, t_next, &x)?;
        visit(k + 1, &plant.signals(t_next, &x, u));
    }
    Ok(x)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::control::open_loop::OpenLoop;
    use crate::prelude::*;
    use crate::sim::closed_loop::valve_command;

    /// The closed loop of an open-loop law, replayed from its start with its
    /// own commands, gives its positions and pressures bit for bit.
    #[test]
    fn a_runs_own_commands_replay_its_trajectory() {
        let robot = reference::robot();
        let law = |phase: f64| Axis {
            controller: Controller::from(OpenLoop {
                signal: Signal::Sine { amplitude: 0.2, frequency: 2.0, phase, offset: 0.0 },
                lap_compensation: 0.0,
            }),
            reference: None,
        };
        let axes = [law(0.0), law(1.0)];
        let x0 = robot.rest_state(0.0, &[0.125, 0.06]).unwrap();
        let config =
            SimConfig { sample_rate: 1000.0, duration: 0.5, integrator: Integrator::Rk4 { substeps: 4 }, seed: 0 };
        let out = simulate(&robot, x0, &axes, &SensorModel::Ideal, &config).unwrap();
        let commands: Vec<[f64; 2]> = out
            .records
            .iter()
            .take(out.records.len() - 1)
            .map(|r| r.axes.map(|a| valve_command(a.control.u)))
            .collect();
        let mut seen = 0;
        replay(&robot, config.integrator, 0.0, 1e-3, x0, &commands, |k, s| {
            for i in 0..2 {
                assert_eq!(s[i].position, out.records[k].axes[i].truth.position, "sample {k}");
                assert_eq!(s[i].pressure_a, out.records[k].axes[i].truth.pressure_a, "sample {k}");
            }
            seen += 1;
        })
        .unwrap();
        assert_eq!(seen, out.records.len());
    }
}
