//! The operating point of a plant at rest: piston positions given, rates
//! zero, the chamber pressures in static balance ([`Plant::rest_state`]:
//! the force balance and model.md section 9's pressure level), and each
//! valve at the command that holds its piston's force:
//!
//! ```text
//! d/dt (A_A p_A - A_B p_B) = 0   at v = 0
//! ```
//!
//! With leakage the valve must feed `C_L p_L` into the high-pressure side,
//! so the holding command is small but not zero. The force rate is linear
//! in `u` on each branch of the valve, so it is solved on the branch that
//! opposes the leakage. An overlapped valve passes no flow inside its
//! overlap `|u| <= l`: its branch starts at the flow edge `u = +-l`, and the
//! slope is read there, beyond the edge (read at null it would be 0, and
//! the command `-g0 / 0`). A critically centred valve does not fix the mean
//! chamber pressure at null (any level holds), which is why the level comes
//! from the static balance rather than from `p_A' = p_B' = 0`; for a
//! single-rod cylinder the holding command leaves the mean pressure a slow
//! drift of order `(1 - alpha) C_L p_L`, which the analysis neglects. A
//! supply with a state of its own then rests where it makes up what the
//! holding commands draw; the holding commands are solved at the supply's
//! null-flow rest, a difference of the order of the leakage over the
//! relief's gradient (hundredths of a bar).

use crate::error::SimError;
use crate::math::StateVec;
use crate::plant::Plant;

/// A plant's state at rest and the commands that hold it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OperatingPoint<const N: usize, const A: usize> {
    /// Piston positions \[m\].
    pub positions: [f64; A],
    /// The state at rest.
    pub state: StateVec<N>,
    /// The valve commands that hold it \[-\].
    pub commands: [f64; A],
}

/// Command step used to read the valve's gain on each branch \[-\].
const BRANCH_STEP: f64 = 1e-3;

/// The operating point at `positions` \[m\]. Fails when the supply cannot
/// hold the load there, naming the axis and the load.
pub fn operating_point<P: Plant<N, A>, const N: usize, const A: usize>(
    plant: &P,
    positions: &[f64; A],
) -> Result<OperatingPoint<N, A>, SimError> {
    for (i, &x) in positions.iter().enumerate() {
        let stroke = plant.actuator(i).cylinder.stroke;
        crate::error::require_in(&format!("axis {} operating position", i + 1), x, 0.0, stroke, "m (the stroke)")?;
    }
    let mut state = plant.rest_state(0.0, positions)?;
    let mut commands = [0.0; A];
    // A supply with a state of its own rests where it makes up what the
    // holding commands draw (the leakage), which moves p_S and with it the
    // commands a little: a few rounds settle both.
    let rounds = if plant.supply_states().is_empty() { 1 } else { 4 };
    for _ in 0..rounds {
        commands = holding_commands(plant, positions, &mut state)?;
        plant.rest_supply(&mut state, &commands)?;
    }
    Ok(OperatingPoint { positions: *positions, state, commands })
}

/// Each valve's command that holds its piston's force at `state` (the
/// spools set to it, where they have dynamics), axis by axis.
fn holding_commands<P: Plant<N, A>, const N: usize, const A: usize>(
    plant: &P,
    positions: &[f64; A],
    state: &mut StateVec<N>,
) -> Result<[f64; A], SimError> {
    let mut commands = [0.0; A];
    for i in 0..A {
        let s = plant.axis_states(i);
        let c = plant.actuator(i).cylinder;
        let force_rate = |u: f64| {
            let mut cmd = commands;
            cmd[i] = u;
            let mut x = *state;
            if plant.actuator(i).valve.params.spool.is_some() {
                x[s.spool] = u;
            }
            let dx = plant.derivatives(0.0, &x, &cmd);
            c.area_a * dx[s.pressure_a] - c.area_b * dx[s.pressure_b]
        };
        let g0 = force_rate(0.0);
        // The branch that opposes the leakage starts at its flow edge.
        let lap = plant.actuator(i).valve.params.lap.max(0.0);
        let (edge, step) = if g0 <= 0.0 { (lap, BRANCH_STEP) } else { (-lap, -BRANCH_STEP) };
        let g_edge = force_rate(edge);
        let slope = (force_rate(edge + step) - g_edge) / step;
        let u = if g0 == 0.0 { 0.0 } else { edge - g_edge / slope };
        if !(u.is_finite() && u.abs() <= 1.0) {
            return Err(SimError::invalid(
                format!("axis {} holding command at x = {} m", i + 1, positions[i]),
                u,
                "in [-1, 1]: the valve cannot make up the leakage there",
            ));
        }
        commands[i] = u;
        if plant.actuator(i).valve.params.spool.is_some() {
            state[s.spool] = u;
        }
    }
    Ok(commands)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::reference;

    #[test]
    fn the_holding_command_cancels_the_leakage() {
        let robot = reference::robot();
        let op = operating_point(&robot, &[0.125, 0.06]).unwrap();
        let dx = robot.derivatives(0.0, &op.state, &op.commands);
        for i in 0..2 {
            let c = robot.axes[i].cylinder;
            let s = robot.axis_states(i);
            // Without the command the force would drift at C_L p_L * beta A (1/V_A + 1/V_B).
            let p_l = op.state[s.pressure_a] - op.state[s.pressure_b];
            let (v_a, v_b) = c.volumes(op.positions[i]);
            let drift = c.bulk_modulus * c.area_a * c.leakage * p_l * (1.0 / v_a + 1.0 / v_b);
            let rate = c.area_a * (dx[s.pressure_a] - dx[s.pressure_b]);
            assert!(rate.abs() < 1e-9 * drift.abs(), "hss{}: {rate} N/s left of {drift} N/s", i + 1);
            assert!(op.commands[i] > 0.0 && op.commands[i] < 1e-3, "u = {}", op.commands[i]);
            assert!(dx[s.rate].abs() < 1e-9);
        }
        assert!(operating_point(&robot, &[0.3, 0.06]).is_err());
    }

    /// A load that pulls the piston out puts the high pressure in chamber
    /// B: the leakage then runs from B to A, and the holding command is
    /// negative, on the valve's other branch.
    #[test]
    fn a_pulling_load_is_held_on_the_other_branch() {
        use crate::plant::assembly::ActuatorOnMass;
        let plant = ActuatorOnMass::new(reference::actuator(0), 680.0, -5000.0);
        let op = operating_point(&plant, &[0.1]).unwrap();
        let c = plant.axes[0].cylinder;
        let p_l = op.state[2] - op.state[3];
        assert!(p_l < 0.0 && (c.area_a * p_l + 5000.0).abs() < 1e-6, "p_L = {p_l} Pa");
        let dx = plant.derivatives(0.0, &op.state, &op.commands);
        let (v_a, v_b) = c.volumes(0.1);
        let drift = c.bulk_modulus * c.area_a * c.leakage * p_l * (1.0 / v_a + 1.0 / v_b);
        let rate = c.area_a * (dx[2] - dx[3]);
        assert!(rate.abs() < 1e-9 * drift.abs(), "{rate} N/s left of {drift} N/s");
        assert!(op.commands[0] < 0.0 && op.commands[0] > -1e-3, "u = {}", op.commands[0]);
    }

    /// An overlapped valve holds a leaking piston on its flow edge: the
    /// command lies just beyond the overlap, on the branch that opposes the
    /// leakage, and cancels the force drift there.
    #[test]
    fn an_overlapped_valve_holds_on_its_flow_edge() {
        use crate::plant::assembly::ActuatorOnMass;
        for (load, side) in [(5000.0, 1.0), (-5000.0, -1.0)] {
            let mut actuator = reference::actuator(0);
            actuator.valve = crate::plant::valve::Valve::new(crate::plant::valve::ValveParams {
                lap: 0.02,
                ..actuator.valve.params
            });
            let plant = ActuatorOnMass::new(actuator, 500.0, load);
            let op = operating_point(&plant, &[0.1]).unwrap();
            let u = op.commands[0];
            assert!(side * u > 0.02 && side * u < 0.021, "load {load} N: u = {u}");
            let c = plant.axes[0].cylinder;
            let dx = plant.derivatives(0.0, &op.state, &op.commands);
            let p_l = op.state[2] - op.state[3];
            let (v_a, v_b) = c.volumes(0.1);
            let drift = c.bulk_modulus * c.area_a * c.leakage * p_l * (1.0 / v_a + 1.0 / v_b);
            let rate = c.area_a * dx[2] - c.area_b * dx[3];
            assert!(rate.abs() < 1e-9 * drift.abs(), "load {load} N: {rate} N/s left of {drift} N/s");
        }
    }

    /// A leakage the valve cannot make up at full opening is refused, and
    /// the holding command is named.
    #[test]
    fn a_leakage_beyond_the_valve_is_refused() {
        use crate::plant::assembly::ActuatorOnMass;
        let mut actuator = reference::actuator(0);
        actuator.cylinder.leakage = 1e-8;
        let plant = ActuatorOnMass::new(actuator, 680.0, 20_000.0);
        let e = operating_point(&plant, &[0.1]).unwrap_err().to_string();
        assert!(e.contains("axis 1 holding command") && e.contains("cannot make up the leakage"), "{e}");
    }
}
