//! The plant linearised about an operating point,
//!
//! ```text
//! dx' = A dx + B du,   dy = C dx          y = [x_p, x_p', p_A, p_B] per axis
//! ```
//!
//! by central differences of [`Plant::derivatives`] and [`Plant::signals`],
//! each state perturbed by `1e-6` of its typical magnitude. Spool states
//! are kept only where the valve has spool dynamics; the supply's states
//! where it has them (p_S of a pump, which couples every axis through the
//! flows they draw), except a state that neither moves nor moves anything
//! (the relief valve's flow when it follows its characteristic at once).
//! The valve's gain at
//! null differs between its branches under load (`sqrt(p_S - p_A)` against
//! `sqrt(p_A - p_T)`); `B` takes the mean of the two (a central difference
//! across null), which is the gain a small sine around null sees. An
//! overlapped valve has no gain inside its overlap; `B` is taken per unit
//! of the metering edges' opening, the command compensated for the lap as
//! the feedback-linearising laws compensate it
//! ([`Valve::command_for_opening`]), so the two edges' slopes are averaged
//! as a zero-lap valve's branches are. A law that does not compensate the
//! lap sees this gain only beyond the overlap, and none inside it.
//!
//! [`Valve::command_for_opening`]: crate::plant::valve::Valve::command_for_opening
//!
//! Modes are the eigenvalues of `A` computed on the states scaled by their
//! typical magnitudes (a similarity transform: the raw entries span twenty
//! orders of magnitude); each oscillatory pair is reported once as natural
//! frequency `|lambda|` and damping `-Re(lambda) / |lambda|`.

use nalgebra::{Complex, DMatrix, DVector};

use crate::analysis::operating_point::OperatingPoint;
use crate::plant::Plant;

/// Outputs per axis: position, velocity, chamber pressures.
pub const OUTPUTS_PER_AXIS: usize = 4;

/// Perturbation of the valve command for `B` \[-\], wide enough to straddle null.
const COMMAND_STEP: f64 = 1e-3;

/// The linearised plant on its kept states, scaled.
#[derive(Debug, Clone, PartialEq)]
pub struct LinearModel {
    /// Indices of the plant states kept (in the plant's order).
    pub states: Vec<usize>,
    /// Typical magnitude of each kept state: the model's state is `dx / scale`.
    pub scales: Vec<f64>,
    /// System matrix on the scaled states.
    pub a: DMatrix<f64>,
    /// Input matrix on the scaled states, one column per valve.
    pub b: DMatrix<f64>,
    /// Output matrix: `[x_p, x_p', p_A, p_B]` of each axis from the scaled states.
    pub c: DMatrix<f64>,
}

/// An oscillatory mode.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mode {
    /// Natural frequency \[rad/s\].
    pub natural_frequency: f64,
    /// Damping ratio \[-\].
    pub damping: f64,
}

/// The plant linearised at `op`.
pub fn linearise<P: Plant<N, A>, const N: usize, const A: usize>(plant: &P, op: &OperatingPoint<N, A>) -> LinearModel {
    let all_scales = plant.state_scales();
    let mut states = Vec::new();
    for i in 0..A {
        let s = plant.axis_states(i);
        states.extend([s.position, s.rate, s.pressure_a, s.pressure_b]);
        if plant.actuator(i).valve.params.spool.is_some() {
            states.extend([s.spool, s.spool + 1]);
        }
    }
    states.sort_unstable();
    states.extend(plant.supply_states());
    let scales: Vec<f64> = states.iter().map(|&k| all_scales[k]).collect();
    let n = states.len();
    let outputs = |x: &crate::math::StateVec<N>, u: &[f64; A]| {
        let sig = plant.signals(0.0, x, u);
        DVector::from_fn(OUTPUTS_PER_AXIS * A, |k, _| {
            let s = &sig[k / OUTPUTS_PER_AXIS];
            [s.position, s.velocity, s.pressure_a, s.pressure_b][k % OUTPUTS_PER_AXIS]
        })
    };
    let rates = |x: &crate::math::StateVec<N>, u: &[f64; A]| {
        let dx = plant.derivatives(0.0, x, u);
        DVector::from_fn(n, |r, _| dx[states[r]] / scales[r])
    };
    let (mut a, mut c) = (DMatrix::zeros(n, n), DMatrix::zeros(OUTPUTS_PER_AXIS * A, n));
    for (j, &k) in states.iter().enumerate() {
        let h = 1e-6 * scales[j];
        let (mut xp, mut xm) = (op.state, op.state);
        xp[k] += h;
        xm[k] -= h;
        // d(rate / scale) / d(x / scale_j) = scale_j / (2 h) * difference.
        a.set_column(j, &((rates(&xp, &op.commands) - rates(&xm, &op.commands)) * (scales[j] / (2.0 * h))));
        c.set_column(j, &((outputs(&xp, &op.commands) - outputs(&xm, &op.commands)) * (scales[j] / (2.0 * h))));
    }
    let mut b = DMatrix::zeros(n, A);
    for i in 0..A {
        let valve = &plant.actuator(i).valve;
        let opening = valve.opening_of_command(op.commands[i]);
        let (mut up, mut um) = (op.commands, op.commands);
        up[i] = valve.command_for_opening(opening + COMMAND_STEP);
        um[i] = valve.command_for_opening(opening - COMMAND_STEP);
        b.set_column(i, &((rates(&op.state, &up) - rates(&op.state, &um)) / (2.0 * COMMAND_STEP)));
    }
    let mut model = LinearModel { states, scales, a, b, c };
    // A supply state with no row, column or input is no dynamics: drop it.
    let supply = plant.supply_states();
    for j in (0..n).rev() {
        let dead = |m: &DMatrix<f64>, row: bool| {
            if row { m.row(j).iter().all(|v| *v == 0.0) } else { m.column(j).iter().all(|v| *v == 0.0) }
        };
        if supply.contains(&model.states[j]) && dead(&model.a, true) && dead(&model.a, false) && dead(&model.b, true) {
            model.a = model.a.remove_row(j).remove_column(j);
            model.b = model.b.remove_row(j);
            model.c = model.c.remove_column(j);
            model.states.remove(j);
            model.scales.remove(j);
        }
    }
    model
}

impl LinearModel {
    /// The oscillatory modes, slowest first.
    pub fn modes(&self) -> Vec<Mode> {
        let eig = crate::math::eigenvalues(self.a.clone());
        let mut modes: Vec<Mode> = eig
            .iter()
            .filter(|l| l.im > 1e-9 * l.norm())
            .map(|l| Mode { natural_frequency: l.norm(), damping: -l.re / l.norm() })
            .collect();
        modes.sort_by(|x, y| x.natural_frequency.total_cmp(&y.natural_frequency));
        modes
    }

    /// Frequency response of output `output` (an index into `[x_p, x_p',
    /// p_A, p_B]` of each axis, `OUTPUTS_PER_AXIS * axis + k`) to valve
    /// `input` at `w` \[rad/s\].
    pub fn response(&self, output: usize, input: usize, w: f64) -> Complex<f64> {
        let n = self.a.nrows();
        let lhs = DMatrix::from_fn(n, n, |r, k| Complex::new(-self.a[(r, k)], if r == k { w } else { 0.0 }));
        let rhs = DVector::from_fn(n, |r, _| Complex::new(self.b[(r, input)], 0.0));
        match lhs.lu().solve(&rhs) {
            Some(x) => (0..n).map(|k| x[k] * self.c[(output, k)]).sum(),
            None => Complex::new(f64::NAN, f64::NAN),
        }
    }
}
