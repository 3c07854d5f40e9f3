//! A part's state on its concrete plant, behind a type-erased box: the
//! closed loop's [`LoopState`] with the integrator and the record of the
//! last sample. Each communication step visits the plant (one `match`)
//! and finds its state by type; a step allocates nothing.
//!
//! With `t_k = k dt`, `dt = 1 / f_s` and a communication step of `m dt`:
//! - closed loop: `m` times advance the plant to `t_k+1`, then sample
//!   (measure, control): the outputs are the loop's at `t_k+m`; with
//!   `command_delay_samples = 1` the plant gets each command one sample
//!   late, what a master's exchange at every sample does to a plant and a
//!   controller run as two FMUs;
//! - plant: `m` times hold the input commands over `[t_k, t_k+1)`, advance,
//!   measure: the outputs are the plant's at `t_k+m`;
//! - controller: `m` times run each law at `t_k` on the inputs (held over
//!   the step): the outputs are the commands of the step's last sample,
//!   held until the next step. A master that exchanges values at each
//!   communication point delays the command by one step.

use std::any::Any;

use hydroservo::control::{ControlOutput, ControllerState};
use hydroservo::error::SimError;
use hydroservo::plant::cylinder::CavitationModel;
use hydroservo::plant::{AxisStart, Plant, PlantVisitor};
use hydroservo::signals::{Measurement, RefSample};
use hydroservo::sim::closed_loop::{Axis, AxisRecord, ClosedLoop, LoopState, Record, valve_command};
use hydroservo::sim::integrator::Stepper;

use super::columns::{InputSlot, MeasuredSignal, Output, ReferenceSignal, inputs, outputs};
use super::part::Part;
use crate::run::layout::PlantColumns;
use crate::scenario::Scenario;

/// A part's state, its plant's type erased.
pub(crate) trait ErasedState: Send {
    fn as_any_mut(&mut self) -> &mut dyn Any;
    /// Index k of the sample the part is at.
    fn sample_index(&self) -> usize;
    /// The outputs at the last sample, in order.
    fn outputs(&self, out: &mut [f64]);
    /// A copy of what changes as the part runs.
    fn snapshot(&self) -> Box<dyn Any + Send>;
    /// Back to `snapshot`; false when it is not one of this state's.
    fn restore(&mut self, snapshot: &(dyn Any + Send)) -> bool;
}

/// What changes as a part runs.
#[derive(Debug, Clone)]
struct Run<const N: usize, const A: usize> {
    state: LoopState<ControllerState, N, A>,
    last: Record<A>,
    /// The laws' commands of the last sample, held back one sample when
    /// the closed loop delays its commands.
    pending: [f64; A],
}

/// A part on a plant with `N` states and `A` axes.
struct PartState<const N: usize, const A: usize> {
    axes: [Axis; A],
    outputs: Vec<Output<A>>,
    stepper: Stepper<N>,
    run: Run<N, A>,
}

impl<const N: usize, const A: usize> ErasedState for PartState<N, A> {
    fn as_any_mut(&mut self) -> &mut dyn Any {
        self
    }

    fn sample_index(&self) -> usize {
        self.run.state.k
    }

    fn outputs(&self, out: &mut [f64]) {
        for (o, c) in out.iter_mut().zip(&self.outputs) {
            *o = (c.read)(&self.run.last);
        }
    }

    fn snapshot(&self) -> Box<dyn Any + Send> {
        Box::new(self.run.clone())
    }

    fn restore(&mut self, snapshot: &(dyn Any + Send)) -> bool {
        match snapshot.downcast_ref::<Run<N, A>>() {
            Some(run) => {
                self.run = run.clone();
                true
            }
            None => false,
        }
    }
}

/// A started part: its state, its outputs' names and units, its inputs.
pub(crate) struct Started {
    pub(crate) state: Box<dyn ErasedState>,
    pub(crate) outputs: Vec<(String, &'static str)>,
    pub(crate) inputs: Vec<(String, &'static str, InputSlot)>,
}

/// Builds a part of `s` on its concrete plant, at `t = 0`.
pub(crate) struct Start<'a> {
    pub(crate) s: &'a Scenario,
    pub(crate) part: Part,
}

impl PlantVisitor for Start<'_> {
    type Output = Result<Started, SimError>;

    fn visit<P: Plant<N, A>, const N: usize, const A: usize>(self, plant: &P) -> Self::Output {
        let s = self.s;
        let axes: [Axis; A] = std::array::from_fn(|i| s.axes[i].axis.clone());
        let starts: [AxisStart; A] = std::array::from_fn(|i| s.axes[i].start);
        let x0 = plant.start_state(0.0, &starts)?;
        let cl = ClosedLoop::new(plant, &axes, &s.sensors, &s.config)?;
        let mut state = cl.start(x0)?;
        let last = match self.part {
            Part::ClosedLoop => cl.sample(&mut state)?,
            Part::Plant => plant_record(&cl, &mut state),
            Part::Controller => controller_record(&axes),
        };
        let supply_state = !plant.supply_states().is_empty();
        let columns = PlantColumns {
            supply_state,
            deficits: std::array::from_fn(|i| plant.actuator(i).cylinder.cavitation.model == CavitationModel::Deficit),
        };
        let outputs = outputs(self.part, &axes, &s.sensors, columns);
        let inputs = inputs(self.part, &axes, &s.sensors, supply_state);
        let names = outputs.iter().map(|o| (o.name.clone(), o.unit)).collect();
        let stepper = cl.stepper();
        let part = PartState { axes, outputs, stepper, run: Run { state, last, pending: [0.0; A] } };
        Ok(Started { state: Box::new(part), outputs: names, inputs })
    }
}

/// The plant's record at the state's sample: its true signals, what the
/// sensors read (advancing them), the commands held.
fn plant_record<P: Plant<N, A>, const N: usize, const A: usize>(
    cl: &ClosedLoop<'_, P, hydroservo::control::Controller, N, A>,
    state: &mut LoopState<ControllerState, N, A>,
) -> Record<A> {
    let m = cl.measure(state);
    let axes = std::array::from_fn(|i| AxisRecord {
        truth: m.truth[i],
        measured: m.measured[i],
        reference: None,
        error: None,
        control: ControlOutput { u: state.u[i], ..Default::default() },
    });
    Record { t: cl.time(state.k), axes, supply_pressure: m.supply }
}

/// The controller's record before its first step, at `t = 0`: commands 0.
fn controller_record<const A: usize>(axes: &[Axis; A]) -> Record<A> {
    let t = 0.0;
    let axes = std::array::from_fn(|i| AxisRecord {
        reference: axes[i].reference.as_ref().map(|r| r.sample(t)),
        ..Default::default()
    });
    Record { t, axes, supply_pressure: None }
}

/// One communication step of `samples` samples of a part of `s`.
pub(crate) struct Step<'a> {
    pub(crate) s: &'a Scenario,
    pub(crate) part: Part,
    pub(crate) state: &'a mut dyn ErasedState,
    /// The inputs' values, in the order of `slots`.
    pub(crate) inputs: &'a [f64],
    pub(crate) slots: &'a [InputSlot],
    pub(crate) samples: usize,
    /// Whether the controller follows the scenario's references rather
    /// than its reference inputs.
    pub(crate) reference_from_scenario: bool,
    /// Whether the closed loop holds each command one sample longer: the
    /// plant gets `u_k-1` over `[t_k, t_k+1)`, as when a co-simulation
    /// master exchanges the controller's output at communication points.
    pub(crate) delay_commands: bool,
}

impl PlantVisitor for Step<'_> {
    type Output = Result<(), SimError>;

    fn visit<P: Plant<N, A>, const N: usize, const A: usize>(self, plant: &P) -> Self::Output {
        let Some(part) = self.state.as_any_mut().downcast_mut::<PartState<N, A>>() else {
            return Err(SimError::invalid("state", f64::NAN, "the state of the plant it was started on"));
        };
        let PartState { axes, stepper, run, .. } = part;
        let s = self.s;
        let cl =
            ClosedLoop { plant, axes: &*axes, sensors: &s.sensors, config: &s.config, dt: 1.0 / s.config.sample_rate };
        match self.part {
            Part::ClosedLoop => {
                for _ in 0..self.samples {
                    if self.delay_commands {
                        std::mem::swap(&mut run.state.u, &mut run.pending);
                    }
                    cl.advance(stepper, &mut run.state)?;
                    run.last = cl.sample(&mut run.state)?;
                }
            }
            Part::Plant => {
                let mut u = run.state.u;
                for (slot, v) in self.slots.iter().zip(self.inputs) {
                    if let InputSlot::Command(i) = *slot {
                        u[i] = valve_command(*v);
                    }
                }
                for _ in 0..self.samples {
                    run.state.u = u;
                    cl.advance(stepper, &mut run.state)?;
                    run.last = plant_record(&cl, &mut run.state);
                }
            }
            Part::Controller => {
                let (measured, references) = controller_inputs::<A>(self.slots, self.inputs);
                for _ in 0..self.samples {
                    let k = run.state.k;
                    let t = cl.time(k);
                    for i in 0..A {
                        let reference = match (&axes[i].reference, self.reference_from_scenario) {
                            (None, _) => None,
                            (Some(r), true) => Some(r.sample(t)),
                            (Some(_), false) => Some(references[i]),
                        };
                        let control = cl.control(i, &mut run.state.controllers[i], k, reference, measured[i])?;
                        run.state.u[i] = control.u;
                        run.last.axes[i] =
                            AxisRecord { measured: measured[i], reference, control, ..Default::default() };
                    }
                    run.state.k += 1;
                }
                run.last.t = cl.time(run.state.k);
            }
        }
        Ok(())
    }
}

/// The controller's inputs as each axis's measurement and reference: an
/// acceleration or supply pressure is there when it has an input.
fn controller_inputs<const A: usize>(slots: &[InputSlot], values: &[f64]) -> ([Measurement; A], [RefSample; A]) {
    let mut measured = [Measurement::default(); A];
    let mut references = [RefSample::default(); A];
    let mut supply = None;
    for (slot, &v) in slots.iter().zip(values) {
        match *slot {
            InputSlot::Measured(i, signal) => match signal {
                MeasuredSignal::Position => measured[i].position = v,
                MeasuredSignal::Velocity => measured[i].velocity = v,
                MeasuredSignal::Acceleration => measured[i].acceleration = Some(v),
                MeasuredSignal::PressureA => measured[i].pressure_a = v,
                MeasuredSignal::PressureB => measured[i].pressure_b = v,
            },
            InputSlot::MeasuredSupply => supply = Some(v),
            InputSlot::Reference(i, signal) => match signal {
                ReferenceSignal::Position => references[i].position = v,
                ReferenceSignal::Velocity => references[i].velocity = v,
                ReferenceSignal::Acceleration => references[i].acceleration = v,
                ReferenceSignal::Jerk => references[i].jerk = v,
            },
            InputSlot::Command(_) => {}
        }
    }
    for m in &mut measured {
        m.supply_pressure = supply;
    }
    (measured, references)
}
