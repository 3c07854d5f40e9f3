//! The closed loop in discrete time: sample, measure, control, hold, integrate.
//!
//! At each sample `t_k = k / f_s`:
//! 1. the plant's true signals at `x(t_k)` go through the sensor model;
//! 2. each axis's controller maps measurement and reference to `u_k`,
//!    saturated to [-1, 1] ([`valve_command`]);
//! 3. `u_k` is held over `[t_k, t_k+1)` (zero-order hold) while the
//!    integrator advances the plant;
//! 4. a non-finite state stops the run with the time and the variable.
//!
//! One [`Record`] per sample goes to a [`RecordSink`]: [`simulate`] keeps
//! them all in a buffer reserved up front, [`simulate_into`] hands each to
//! the caller's sink as it is made (a file writer, running metrics), so that
//! memory need not grow with the duration. The loop itself allocates nothing.
//!
//! Both step [`ClosedLoop`], the loop one sample at a time over a
//! [`LoopState`] (a value: a copy rolls it back): [`ClosedLoop::measure`]
//! (1), [`ClosedLoop::control`] (2), [`ClosedLoop::advance`] (3, 4), and
//! [`ClosedLoop::sample`] for 1 and 2 on every axis. A co-simulation
//! master steps the same functions, the whole loop or its plant or laws
//! alone.

use crate::control::{ControlInput, ControlLaw, ControlOutput, Controller, check_pairing};
use crate::error::{SimError, require_non_negative, require_positive};
use crate::math::StateVec;
use crate::plant::Plant;
use crate::sensing::{SensorModel, SensorState};
use crate::signals::{CylinderSignals, Measurement, RefSample};
use crate::sim::integrator::{Integrator, Stepper};
use crate::time_signal::Signal;

/// Timing and numerics of a run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SimConfig {
    /// Control sample rate f_s \[Hz\].
    pub sample_rate: f64,
    /// Duration \[s\]; the run logs `round(duration f_s) + 1` samples.
    pub duration: f64,
    /// Integration method between samples.
    pub integrator: Integrator,
    /// Seed of the sensor noise.
    pub seed: u64,
}

/// One controlled cylinder: its law and its reference.
#[derive(Debug, Clone, PartialEq)]
pub struct Axis<C = Controller> {
    /// Control law.
    pub controller: C,
    /// The position the axis tracks; `None` for an axis that runs open loop.
    pub reference: Option<Signal>,
}

/// One axis at one sample.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct AxisRecord {
    /// The plant's true signals.
    pub truth: CylinderSignals,
    /// What the controller saw.
    pub measured: Measurement,
    /// The reference, when the axis has one.
    pub reference: Option<RefSample>,
    /// Tracking error `e = x_p - x_d` of the true position \[m\].
    pub error: Option<f64>,
    /// The controller's output at this sample (held until the next), its
    /// command saturated.
    pub control: ControlOutput,
}

/// Everything logged at one sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Record<const A: usize> {
    /// Sample time \[s\].
    pub t: f64,
    /// Per-axis data.
    pub axes: [AxisRecord; A],
    /// The true supply pressure p_S \[Pa\], where the supply has a state
    /// (each axis's measurement holds what its sensor read).
    pub supply_pressure: Option<f64>,
}

/// The result of a run.
#[derive(Debug, Clone)]
pub struct SimOutput<const N: usize, const A: usize> {
    /// One record per sample, t = 0 to the duration.
    pub records: Vec<Record<A>>,
    /// Plant state at the last sample.
    pub final_state: StateVec<N>,
    /// Right-hand-side evaluations spent.
    pub evaluations: usize,
}

/// Where [`simulate_into`] puts each record, as it is made.
pub trait RecordSink<const A: usize> {
    /// What can stop the run besides the simulation itself (a failed write).
    type Error: From<SimError>;

    /// Takes the record of one sample, `t = 0` first; an error stops the run.
    fn record(&mut self, record: &Record<A>) -> Result<(), Self::Error>;
}

/// Keeps every record; reserve the capacity before the run to keep the loop
/// free of allocation.
impl<const A: usize> RecordSink<A> for Vec<Record<A>> {
    type Error = SimError;

    #[inline]
    fn record(&mut self, record: &Record<A>) -> Result<(), SimError> {
        self.push(*record);
        Ok(())
    }
}

/// What a streamed run leaves besides its records.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunEnd<const N: usize> {
    /// Plant state at the last sample.
    pub final_state: StateVec<N>,
    /// Right-hand-side evaluations spent.
    pub evaluations: usize,
    /// Records handed to the sink.
    pub samples: usize,
}

impl SimConfig {
    /// Number of sample intervals.
    pub fn intervals(&self) -> usize {
        (self.duration * self.sample_rate).round() as usize
    }

    /// Checks what a caller built: a sample rate > 0, a duration >= 0 that
    /// makes at most 1e9 samples, an integrator that can step. Errors name
    /// the field.
    pub fn validate(&self) -> Result<(), SimError> {
        require_positive("sample_rate", self.sample_rate, "Hz")?;
        require_non_negative("duration", self.duration, "s")?;
        let samples = self.duration * self.sample_rate;
        if samples > MAX_SAMPLES {
            return Err(SimError::invalid(
                "duration",
                self.duration,
                format!("at most {MAX_SAMPLES:e} samples at sample_rate"),
            ));
        }
        self.integrator.validate().map_err(|e| e.within("integrator"))
    }
}

/// Most samples a run makes: each is a record, and the count is a `usize`.
const MAX_SAMPLES: f64 = 1e9;

/// The command the valve gets: `u` saturated to [-1, 1]; a non-finite
/// command becomes 0, the valve's safe null. The simulator never hands one
/// on: a non-finite law output ends the run first (`simulate_into`).
#[inline]
pub fn valve_command(u: f64) -> f64 {
    if u.is_finite() { u.clamp(-1.0, 1.0) } else { 0.0 }
}

/// Checks a law's output at time `t`: a NaN or infinite channel or command
/// means that the law's internals have diverged (a derivative gain of
/// 1e308, an adaptation whose discrete update is unstable). Holding the
/// valve at its null from then on would make a run that looks fine and
/// is not; the run ends instead, naming the law, the channel and the time.
#[inline]
fn law_output_finite<C: ControlLaw>(law: &C, axis: usize, t: f64, out: &ControlOutput) -> Result<(), SimError> {
    let channels = law.channels();
    let bad = channels
        .iter()
        .zip(&out.channels)
        .find(|(_, v)| !v.is_finite())
        .map(|(c, v)| (c.name, *v))
        .or_else(|| (!out.u.is_finite()).then_some(("command u", out.u)));
    match bad {
        None => Ok(()),
        Some((channel, value)) => {
            Err(SimError::ControlNonFinite { t_s: t, axis: axis + 1, law: law.name(), channel, value })
        }
    }
}

/// Runs the closed loop from `x0`.
///
/// Fails with [`SimError::InvalidParameter`] when a law lacks a reference or
/// a signal it needs, with [`SimError::NonFinite`] when the state diverges
/// and with [`SimError::Integrator`] when the adaptive integrator gives up.
pub fn simulate<P, C, const N: usize, const A: usize>(
    plant: &P,
    x0: StateVec<N>,
    axes: &[Axis<C>; A],
    sensors: &SensorModel,
    config: &SimConfig,
) -> Result<SimOutput<N, A>, SimError>
where
    P: Plant<N, A>,
    C: ControlLaw,
{
    let mut records = Vec::with_capacity(config.intervals() + 1);
    let end = simulate_into(plant, x0, axes, sensors, config, &mut records)?;
    Ok(SimOutput { records, final_state: end.final_state, evaluations: end.evaluations })
}

/// Runs the closed loop from `x0`, handing each record to `sink` as it is
/// made; fails as [`simulate`] does, or with the sink's error. It is
/// [`ClosedLoop`] stepped sample by sample to the end.
pub fn simulate_into<P, C, S, const N: usize, const A: usize>(
    plant: &P,
    x0: StateVec<N>,
    axes: &[Axis<C>; A],
    sensors: &SensorModel,
    config: &SimConfig,
    sink: &mut S,
) -> Result<RunEnd<N>, S::Error>
where
    P: Plant<N, A>,
    C: ControlLaw,
    S: RecordSink<A>,
{
    let cl = ClosedLoop::new(plant, axes, sensors, config)?;
    let mut state = cl.start(x0)?;
    let mut stepper = cl.stepper();
    let n = config.intervals();
    loop {
        sink.record(&cl.sample(&mut state)?)?;
        if state.k == n {
            break;
        }
        cl.advance(&mut stepper, &mut state)?;
    }
    Ok(RunEnd { final_state: state.x, evaluations: stepper.evaluations, samples: n + 1 })
}

/// What changes as the closed loop runs: the sample index, the plant's
/// state, the commands held since the last sample, the sensors' and the
/// laws' memories. A value: copy it to roll the loop back.
#[derive(Debug, Clone)]
pub struct LoopState<S, const N: usize, const A: usize> {
    /// Index k of the sample at `t_k = k / f_s` the state is at.
    pub k: usize,
    /// Plant state x(t_k).
    pub x: StateVec<N>,
    /// Valve commands held over the interval that ends at `t_k` (0 before
    /// the first sample), then over the next once [`ClosedLoop::sample`] ran.
    pub u: [f64; A],
    /// Filter states and noise generator of the sensors.
    pub sensors: SensorState<A>,
    /// Each axis's law memory.
    pub controllers: [S; A],
}

/// The closed loop one sample at a time: the model (plant, axes, sensors,
/// sample period), checked once, and the steps that advance a [`LoopState`].
/// [`simulate_into`] is this stepped to the end; a co-simulation master
/// steps it, or only its plant or its laws, one communication step at a
/// time. No step allocates.
#[derive(Debug, Clone, Copy)]
pub struct ClosedLoop<'a, P, C, const N: usize, const A: usize> {
    /// The plant.
    pub plant: &'a P,
    /// Each axis's law and reference.
    pub axes: &'a [Axis<C>; A],
    /// The sensor model.
    pub sensors: &'a SensorModel,
    /// Timing and numerics.
    pub config: &'a SimConfig,
    /// Sample period `1 / f_s` \[s\].
    pub dt: f64,
}

impl<'a, P, C, const N: usize, const A: usize> ClosedLoop<'a, P, C, N, A>
where
    P: Plant<N, A>,
    C: ControlLaw,
{
    /// Checks the configuration, the plant, each reference and law; errors
    /// name the field.
    pub fn new(
        plant: &'a P,
        axes: &'a [Axis<C>; A],
        sensors: &'a SensorModel,
        config: &'a SimConfig,
    ) -> Result<Self, SimError> {
        config.validate()?;
        plant.validate()?;
        for (i, axis) in axes.iter().enumerate() {
            if let Some(r) = &axis.reference {
                r.validate().map_err(|e| e.within(&format!("axes[{i}].reference")))?;
            }
            axis.controller.validate().map_err(|e| e.within(&format!("axes[{i}].controller")))?;
        }
        Ok(ClosedLoop { plant, axes, sensors, config, dt: 1.0 / config.sample_rate })
    }

    /// The integrator between samples, with no evaluation spent yet.
    pub fn stepper(&self) -> Stepper<N> {
        Stepper::new(self.config.integrator, self.plant.state_scales())
    }

    /// The loop at `t = 0` from `x0`: sensors settled on the plant's
    /// signals, laws at their initial state, commands 0. Fails when `x0` is
    /// not finite, a filter cannot be designed at the sample rate or a law
    /// lacks a reference or a signal it needs.
    pub fn start(&self, x0: StateVec<N>) -> Result<LoopState<C::State, N, A>, SimError> {
        check_finite(self.plant, 0.0, &x0)?;
        let u = [0.0; A];
        let sensors = self.sensors.initial_state(
            &self.plant.signals(0.0, &x0, &u),
            self.plant.supply_pressure(&x0),
            self.config.seed,
            self.config.sample_rate,
        )?;
        for (i, axis) in self.axes.iter().enumerate() {
            let key = format!("axis {} controller", i + 1);
            check_pairing(&key, &axis.controller, axis.reference.is_some(), self.sensors.provides())?;
        }
        let controllers = std::array::from_fn(|i| self.axes[i].controller.initial_state());
        Ok(LoopState { k: 0, x: x0, u, sensors, controllers })
    }

    /// Sample time `t_k` \[s\] of sample `k`.
    #[inline]
    pub fn time(&self, k: usize) -> f64 {
        k as f64 * self.dt
    }

    /// The plant's true signals at `t_k`, its supply pressure, and what the
    /// sensors read (which advances their filters and noise).
    #[inline]
    pub fn measure(&self, state: &mut LoopState<C::State, N, A>) -> Measured<A> {
        let t = self.time(state.k);
        // Acceleration depends on the state only, so the held command of the
        // previous interval gives the right signals here.
        let truth = self.plant.signals(t, &state.x, &state.u);
        let supply = self.plant.supply_pressure(&state.x);
        let measured = self.sensors.measure(&mut state.sensors, &truth, supply, self.dt);
        Measured { truth, supply, measured }
    }

    /// One law's sample at `t_k`: its output, command saturated
    /// ([`valve_command`]), and its next memory in `law`. Fails when an
    /// output is not finite.
    #[inline]
    pub fn control(
        &self,
        axis: usize,
        law: &mut C::State,
        k: usize,
        reference: Option<RefSample>,
        measured: Measurement,
    ) -> Result<ControlOutput, SimError> {
        let t = self.time(k);
        let controller = &self.axes[axis].controller;
        let input = ControlInput { t, dt: self.dt, reference, measured };
        let (next, mut out) = controller.step(law, &input);
        law_output_finite(controller, axis, t, &out)?;
        out.u = valve_command(out.u);
        *law = next;
        Ok(out)
    }

    /// Sample `k` of the loop: measure, run each law on its reference and
    /// the measurement, hold its command in `state.u`; the record of it.
    #[inline]
    pub fn sample(&self, state: &mut LoopState<C::State, N, A>) -> Result<Record<A>, SimError> {
        let t = self.time(state.k);
        let Measured { truth, supply, measured } = self.measure(state);
        let mut axes = [AxisRecord::default(); A];
        for i in 0..A {
            let reference = self.axes[i].reference.as_ref().map(|r| r.sample(t));
            let out = self.control(i, &mut state.controllers[i], state.k, reference, measured[i])?;
            state.u[i] = out.u;
            axes[i] = AxisRecord {
                truth: truth[i],
                measured: measured[i],
                reference,
                error: reference.map(|r| truth[i].position - r.position),
                control: out,
            };
        }
        Ok(Record { t, axes, supply_pressure: supply })
    }

    /// The plant from `t_k` to `t_k+1` with `state.u` held; fails when the
    /// state there is not finite or the adaptive integrator gives up.
    #[inline]
    pub fn advance(&self, stepper: &mut Stepper<N>, state: &mut LoopState<C::State, N, A>) -> Result<(), SimError> {
        let t = self.time(state.k);
        state.x = stepper.advance(self.plant, t, t + self.dt, &state.x, &state.u)?;
        check_finite(self.plant, t + self.dt, &state.x)?;
        state.k += 1;
        Ok(())
    }
}

/// What the plant and its sensors give at one sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Measured<const A: usize> {
    /// The plant's true signals.
    pub truth: [CylinderSignals; A],
    /// The true supply pressure p_S \[Pa\], where the supply has a state.
    pub supply: Option<f64>,
    /// What each axis's controller sees.
    pub measured: [Measurement; A],
}

/// Fails with [`SimError::NonFinite`], naming the first state variable of
/// `x` that is not finite at time `t`.
pub(crate) fn check_finite<P, const N: usize, const A: usize>(
    plant: &P,
    t: f64,
    x: &StateVec<N>,
) -> Result<(), SimError>
where
    P: Plant<N, A>,
{
    match x.iter().position(|v| !v.is_finite()) {
        None => Ok(()),
        Some(i) => Err(SimError::NonFinite { t_s: t, variable: plant.state_name(i), value: x[i] }),
    }
}
