//! A plant assembled from its parts: a mechanism, `A` hydraulic axes (each
//! a valve's ports A and B into a cylinder's chambers) and the supply they
//! all draw from.
//!
//! ```text
//! state x = [mechanism | axis 1: p_A, p_B, u, u' | ... | axis A | supply]
//! for each axis i:  (x_p, x_p') from the mechanism's pose
//!                   (Q_A, Q_B, Q_P) = valve(u_i, p_A, p_B; p_S, p_T)
//!                   (p_A', p_B')    = chambers(x_p, x_p', Q_A, Q_B)     Eqs. 3-4, cavitation floor
//!                   F_i             = A_A p_A - A_B p_B - friction + end stops
//! mechanism:        its state's rates and the pistons' accelerations from F
//! supply:           p_S' from the pump, the relief and sum_i Q_P,i
//! ```
//!
//! The layout is laid out once here, and so are the state names; this is
//! the one loop over the axes. Everything is static: the mechanism and the
//! supply are type parameters, the state a fixed-size vector, and a
//! constant supply compiles to the loop without the supply-port flows.

use crate::error::SimError;
use crate::math::StateVec;
use crate::plant::actuator::Actuator;
use crate::plant::masses::{Body, Masses};
use crate::plant::mechanism::Mechanism;
use crate::plant::supply::{ConstantSupply, Supply, SupplyModel};
use crate::plant::three_link::ThreeLinkArm;
use crate::plant::traits::{AxisLoad, AxisStart, AxisStates, Plant};
use crate::plant::two_link::TwoLinkArm;
use crate::signals::CylinderSignals;

/// States of one hydraulic axis: `p_A`, `p_B`, the spool and its rate.
pub const AXIS_STATES: usize = 4;

/// A mechanism, `A` axes and a supply, with `N` states in all.
#[derive(Debug, Clone, PartialEq)]
pub struct Assembly<M, S, const A: usize, const N: usize> {
    /// What the cylinders move.
    pub mechanism: M,
    /// The valve-controlled cylinders, in the axes' order.
    pub axes: [Actuator; A],
    /// What feeds them.
    pub supply: S,
}

/// One cylinder on a mass, fed at constant pressure.
pub type ActuatorOnMass = Assembly<Masses<1>, ConstantSupply, 1, 6>;

/// The paper's two-link robot, fed at constant pressure.
pub type Robot = Assembly<TwoLinkArm, ConstantSupply, 2, 12>;

/// The three-link arm, fed at constant pressure.
pub type ThreeLinkRobot = Assembly<ThreeLinkArm, ConstantSupply, 3, 18>;

impl<M: Mechanism<A>, S: SupplyModel, const A: usize, const N: usize> Assembly<M, S, A, N> {
    /// The state count the parts need, checked when the type is used.
    const LAYOUT: () = assert!(
        N == M::STATES + AXIS_STATES * A + S::STATES,
        "an assembly's N must be the mechanism's states + 4 per axis + the supply's"
    );

    /// Where the supply's states start.
    const SUPPLY_AT: usize = M::STATES + AXIS_STATES * A;

    /// The plant from its parts, checked ([`Plant::validate`]).
    pub fn of(mechanism: M, axes: [Actuator; A], supply: S) -> Result<Self, SimError> {
        let () = Self::LAYOUT;
        let plant = Assembly { mechanism, axes, supply };
        plant.validate()?;
        Ok(plant)
    }

    /// Where axis `i`'s hydraulic states start.
    #[inline(always)]
    const fn axis_at(i: usize) -> usize {
        M::STATES + AXIS_STATES * i
    }

    /// The supply's pressures at state `x`.
    #[inline]
    pub fn supply_at(&self, x: &StateVec<N>) -> Supply {
        self.supply.pressures(&x.as_slice()[Self::SUPPLY_AT..])
    }

    /// What the valves draw from the supply port at state `x` under
    /// `u_cmd`, in all \[m^3/s\].
    pub fn supply_draw(&self, x: &StateVec<N>, u_cmd: &[f64; A]) -> f64 {
        let xs = x.as_slice();
        let supply = self.supply_at(x);
        (0..A)
            .map(|i| {
                let a = &self.axes[i];
                let b = Self::axis_at(i);
                let (u, _, _) = a.spool(xs[b + 2], xs[b + 3], u_cmd[i]);
                let (p_a, p_b) = a.cylinder.seen_pressures(xs[b], xs[b + 1]);
                a.valve.flows_drawn(u, p_a, p_b, &supply).2
            })
            .sum()
    }

    /// Each chamber's deficit volume `(D_A, D_B)` \[m^3\] at state `x`.
    pub fn deficits(&self, t: f64, x: &StateVec<N>) -> [(f64, f64); A] {
        let xs = x.as_slice();
        let pose = self.mechanism.pose(t, xs);
        std::array::from_fn(|i| {
            let c = &self.axes[i].cylinder;
            let (x_p, _) = self.mechanism.piston(xs, &pose, i);
            let (v_a, v_b) = c.volumes(x_p);
            let b = Self::axis_at(i);
            (c.cavitation.deficit(xs[b], v_a, c.bulk_modulus), c.cavitation.deficit(xs[b + 1], v_b, c.bulk_modulus))
        })
    }

    #[inline(always)]
    fn evaluate(&self, t: f64, x: &StateVec<N>, u_cmd: &[f64; A]) -> (StateVec<N>, [CylinderSignals; A]) {
        let xs = x.as_slice();
        let supply = self.supply.pressures(&xs[Self::SUPPLY_AT..]);
        let pose = self.mechanism.pose(t, xs);
        let mut dx = StateVec::<N>::zeros();
        let mut force = [0.0; A];
        let mut sig = [CylinderSignals::default(); A];
        let mut draw = 0.0;
        for i in 0..A {
            let a = &self.axes[i];
            let b = Self::axis_at(i);
            let (x_p, v) = self.mechanism.piston(xs, &pose, i);
            let (p_a, p_b) = (xs[b], xs[b + 1]);
            let (u, ds, dds) = a.spool(xs[b + 2], xs[b + 3], u_cmd[i]);
            let (seen_a, seen_b) = a.cylinder.seen_pressures(p_a, p_b);
            let (q_a, q_b) = if S::DRAWN {
                let (q_a, q_b, q_p) = a.valve.flows_drawn(u, seen_a, seen_b, &supply);
                draw += q_p;
                (q_a, q_b)
            } else {
                a.valve.flows(u, seen_a, seen_b, &supply)
            };
            let (dpa, dpb) = a.cylinder.pressure_rates(x_p, v, p_a, p_b, q_a, q_b);
            force[i] = a.piston_force(x_p, v, seen_a, seen_b);
            dx[b] = dpa;
            dx[b + 1] = dpb;
            dx[b + 2] = ds;
            dx[b + 3] = dds;
            let c = &a.cylinder;
            let (v_a, v_b) = c.volumes(x_p);
            sig[i] = CylinderSignals {
                position: x_p,
                velocity: v,
                acceleration: 0.0,
                pressure_a: seen_a,
                pressure_b: seen_b,
                spool: u,
                deficit_a: c.cavitation.deficit(p_a, v_a, c.bulk_modulus),
                deficit_b: c.cavitation.deficit(p_b, v_b, c.bulk_modulus),
            };
        }
        let acc = self.mechanism.rates(t, xs, &pose, &force, &mut dx.as_mut_slice()[..M::STATES]);
        self.supply.rates(&xs[Self::SUPPLY_AT..], draw, &mut dx.as_mut_slice()[Self::SUPPLY_AT..]);
        for i in 0..A {
            sig[i].acceleration = acc[i];
        }
        (dx, sig)
    }
}

impl<M: Mechanism<A>, S: SupplyModel, const A: usize, const N: usize> Plant<N, A> for Assembly<M, S, A, N> {
    fn validate(&self) -> Result<(), SimError> {
        self.supply.validate().map_err(|e| e.within("supply"))?;
        let supply = self.supply.nominal();
        for (i, a) in self.axes.iter().enumerate() {
            a.validate(&supply).map_err(|e| e.within(&format!("axes[{i}]")))?;
        }
        self.mechanism.validate(&self.strokes())
    }

    // Inlined into the integrators' stages: 10 % of a whole run.
    #[inline(always)]
    fn derivatives(&self, t: f64, x: &StateVec<N>, u_cmd: &[f64; A]) -> StateVec<N> {
        self.evaluate(t, x, u_cmd).0
    }

    fn signals(&self, t: f64, x: &StateVec<N>, u_cmd: &[f64; A]) -> [CylinderSignals; A] {
        self.evaluate(t, x, u_cmd).1
    }

    fn supply_pressure(&self, x: &StateVec<N>) -> Option<f64> {
        (S::STATES > 0).then(|| self.supply_at(x).supply_pressure)
    }

    fn state_name(&self, k: usize) -> String {
        if k < M::STATES {
            return self.mechanism.state_name(k);
        }
        if k >= Self::SUPPLY_AT {
            return self.supply.state_name(k - Self::SUPPLY_AT);
        }
        let (i, j) = ((k - M::STATES) / AXIS_STATES, (k - M::STATES) % AXIS_STATES);
        let n = i + 1;
        match j {
            0 => format!("pA{n} [Pa]"),
            1 => format!("pB{n} [Pa]"),
            2 => format!("spool{n} [-]"),
            _ => format!("spool_rate{n} [1/s]"),
        }
    }

    fn state_scales(&self) -> [f64; N] {
        let strokes = self.strokes();
        let p = self.supply.nominal().supply_pressure;
        std::array::from_fn(|k| {
            if k < M::STATES {
                self.mechanism.state_scale(k, &strokes)
            } else if k >= Self::SUPPLY_AT {
                self.supply.state_scale(k - Self::SUPPLY_AT)
            } else if (k - M::STATES) % AXIS_STATES < 2 {
                p
            } else {
                1.0
            }
        })
    }

    fn start_state(&self, t: f64, starts: &[AxisStart; A]) -> Result<StateVec<N>, SimError> {
        let mut x = StateVec::<N>::zeros();
        let positions = starts.map(|s| s.position);
        let velocities = starts.map(|s| s.velocity);
        let forces = self.mechanism.start(t, &positions, &velocities, &mut x.as_mut_slice()[..M::STATES]);
        // The valves sit at null: a zero-lap valve draws nothing there.
        self.supply.start(0.0, &mut x.as_mut_slice()[Self::SUPPLY_AT..])?;
        let supply = self.supply_at(&x);
        for i in 0..A {
            let b = Self::axis_at(i);
            (x[b], x[b + 1]) = match (starts[i].pressure_a, starts[i].pressure_b) {
                (Some(p_a), Some(p_b)) => (p_a, p_b),
                (given_a, given_b) => {
                    let key = self.mechanism.load_name(i, positions[i]);
                    let (p_a, p_b) = self.axes[i].balanced_pressures(&key, forces[i], &supply)?;
                    (given_a.unwrap_or(p_a), given_b.unwrap_or(p_b))
                }
            };
        }
        Ok(x)
    }

    fn rest_supply(&self, x: &mut StateVec<N>, u_cmd: &[f64; A]) -> Result<(), SimError> {
        let draw = self.supply_draw(x, u_cmd);
        self.supply.rest(draw, &mut x.as_mut_slice()[Self::SUPPLY_AT..])
    }

    fn axis_states(&self, axis: usize) -> AxisStates {
        let (position, rate) = self.mechanism.axis_states(axis);
        let b = Self::axis_at(axis);
        AxisStates { position, rate, pressure_a: b, pressure_b: b + 1, spool: b + 2 }
    }

    fn supply_states(&self) -> std::ops::Range<usize> {
        Self::SUPPLY_AT..N
    }

    fn actuator(&self, axis: usize) -> &Actuator {
        &self.axes[axis]
    }

    fn nominal_supply(&self) -> Supply {
        self.supply.nominal()
    }

    fn axis_loads(&self, t: f64, positions: &[f64; A]) -> [AxisLoad; A] {
        self.mechanism.loads(t, positions)
    }

    fn payload_steps(&self) -> &[(f64, f64)] {
        self.mechanism.payload_steps()
    }
}

impl<S: SupplyModel, const N: usize> Assembly<TwoLinkArm, S, 2, N> {
    /// Kinetic plus potential energy of the arm \[J\] in state `x`.
    pub fn mechanical_energy(&self, t: f64, x: &StateVec<N>) -> f64 {
        self.mechanism.mechanical_energy(t, x.as_slice())
    }

    /// Joint angles `[q1, q2]` \[rad\] of state `x`.
    pub fn joint_angles(&self, x: &StateVec<N>) -> [f64; 2] {
        self.mechanism.joint_angles(x.as_slice())
    }
}

impl<S: SupplyModel, const N: usize> Assembly<Masses<1>, S, 1, N> {
    /// The one body.
    pub fn body(&self) -> &Body {
        &self.mechanism.bodies[0]
    }

    /// The one body, to change.
    pub fn body_mut(&mut self) -> &mut Body {
        &mut self.mechanism.bodies[0]
    }
}
