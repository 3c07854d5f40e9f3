//! An FMU's model: a part of a scenario, its variables (outputs, inputs,
//! parameters; a variable's value reference is its index), their values,
//! and the communication step `doStep` makes, `m` samples of the scenario's
//! period `dt = 1 / f_s` at a time. What the C interface of an FMU calls,
//! for FMI 2 and 3 alike; errors are messages for the importer's logger.

use std::any::Any;
use std::path::{Path, PathBuf};

use super::columns::{InputSlot, axis_is_open_loop};
use super::parameters::{Parameter, parameters, with_values};
use super::part::{Causality, Part, VarType, Variable};
use super::state::{ErasedState, Start, Started, Step};
use crate::scenario::Scenario;

/// A communication point within this fraction of a sample is that sample.
const TIME_TOLERANCE: f64 = 1e-6;

/// The name of the controller's flag that chooses its reference.
pub const REFERENCE_FROM_SCENARIO: &str = "reference_from_scenario";

/// The name of the closed loop's command delay in samples (0 or 1).
pub const COMMAND_DELAY: &str = "command_delay_samples";

/// A part of a scenario, stepped one communication step at a time.
pub struct Model {
    part: Part,
    /// The scenario as exported; parameters set by the importer apply to it.
    base: Scenario,
    base_dir: PathBuf,
    /// The scenario with the importer's parameters.
    scenario: Scenario,
    variables: Vec<Variable>,
    values: Vec<f64>,
    outputs: usize,
    slots: Vec<InputSlot>,
    /// Index of the controller's reference flag.
    reference_flag: Option<usize>,
    /// Index of the closed loop's command delay.
    delay: Option<usize>,
    /// Index of the first scenario parameter, and the parameters.
    first_parameter: usize,
    parameters: Vec<Parameter>,
    state: Box<dyn ErasedState>,
    initialised: bool,
}

/// A copy of a model's changing state: values and the part's state.
pub struct Snapshot {
    values: Vec<f64>,
    state: Box<dyn Any + Send>,
    initialised: bool,
}

impl Model {
    /// The `part` of `scenario`, at `t = 0`; `base_dir` anchors relative
    /// paths when a parameter makes the scenario resolve again. Fails when
    /// the scenario cannot start, or (controller) when an axis runs open
    /// loop.
    pub fn new(scenario: Scenario, part: Part, base_dir: &Path) -> Result<Model, String> {
        if part == Part::Controller
            && let Some(a) = scenario.axes.iter().find(|a| axis_is_open_loop(&a.axis))
        {
            return Err(format!(
                "part = \"controller\" needs a control law on every axis: [{}.control] kind = \"open-loop\"; \
                 allowed are the feedback laws (flsc, aflsc, flpc, linear, pid), or part = \"plant\" or \"closed-loop\"",
                a.key
            ));
        }
        let started = start(&scenario, part)?;
        let mut variables = Vec::new();
        for (name, unit) in &started.outputs {
            variables.push(Variable {
                name: name.clone(),
                kind: VarType::Real,
                causality: Causality::Output,
                unit: (*unit).to_string(),
                description: String::new(),
                start: 0.0,
            });
        }
        let outputs = variables.len();
        let mut slots = Vec::new();
        for (name, unit, slot) in &started.inputs {
            variables.push(Variable {
                name: name.clone(),
                kind: VarType::Real,
                causality: Causality::Input,
                unit: (*unit).to_string(),
                description: String::new(),
                start: 0.0,
            });
            slots.push(*slot);
        }
        let reference_flag = (part == Part::Controller && scenario.axes.iter().any(|a| a.axis.reference.is_some()))
            .then(|| {
                variables.push(Variable {
                    name: REFERENCE_FROM_SCENARIO.into(),
                    kind: VarType::Boolean,
                    causality: Causality::Parameter,
                    unit: String::new(),
                    description: "true: the laws track the scenario's references; false: the reference inputs".into(),
                    start: 1.0,
                });
                variables.len() - 1
            });
        let delay = (part == Part::ClosedLoop).then(|| {
            variables.push(Variable {
                name: COMMAND_DELAY.into(),
                kind: VarType::Integer,
                causality: Causality::Parameter,
                unit: String::new(),
                description: "Samples each command waits before it reaches the valve: 0 as in run, or 1".into(),
                start: 0.0,
            });
            variables.len() - 1
        });
        let first_parameter = variables.len();
        let (parameters, vars): (Vec<_>, Vec<_>) = parameters(&scenario).into_iter().unzip();
        variables.extend(vars);
        let values = variables.iter().map(|v| v.start).collect();
        let mut model = Model {
            part,
            base: scenario.clone(),
            base_dir: base_dir.to_path_buf(),
            scenario,
            variables,
            values,
            outputs,
            slots,
            reference_flag,
            delay,
            first_parameter,
            parameters,
            state: started.state,
            initialised: false,
        };
        model.state.outputs(&mut model.values[..outputs]);
        Ok(model)
    }

    /// The part.
    pub fn part(&self) -> Part {
        self.part
    }

    /// The scenario with the importer's parameters.
    pub fn scenario(&self) -> &Scenario {
        &self.scenario
    }

    /// The variables; a value reference is an index.
    pub fn variables(&self) -> &[Variable] {
        &self.variables
    }

    /// The sample period `dt` \[s\], the internal step.
    pub fn sample_period(&self) -> f64 {
        1.0 / self.scenario.config.sample_rate
    }

    /// Whether a state can be saved and restored: the fixed-step integrators
    /// keep nothing between samples, the adaptive one its step size.
    pub fn can_roll_back(&self) -> bool {
        self.base.config.integrator.substeps().is_some()
    }

    /// The part's time `t_k` \[s\].
    pub fn time(&self) -> f64 {
        self.state.sample_index() as f64 * self.sample_period()
    }

    fn variable(&self, vr: usize) -> Result<&Variable, String> {
        self.variables.get(vr).ok_or_else(|| {
            format!("value reference {vr} is not a variable: allowed are 0 to {}", self.variables.len() - 1)
        })
    }

    /// The value of variable `vr` (a flag is 0 or 1).
    pub fn get(&self, vr: usize) -> Result<f64, String> {
        self.variable(vr)?;
        Ok(self.values[vr])
    }

    /// Sets variable `vr`: an input at any time, a parameter before
    /// initialisation ends.
    pub fn set(&mut self, vr: usize, value: f64) -> Result<(), String> {
        let v = self.variable(vr)?;
        match v.causality {
            Causality::Output => return Err(format!("{} is an output: the FMU sets it", v.name)),
            Causality::Parameter if self.initialised => {
                return Err(format!("{} is a fixed parameter: set it before initialisation ends", v.name));
            }
            Causality::Parameter | Causality::Input => {}
        }
        if !value.is_finite() {
            return Err(format!("{} = {value} is not a finite number", v.name));
        }
        if Some(vr) == self.delay && !(value == 0.0 || value == 1.0) {
            return Err(format!("{COMMAND_DELAY} = {value}: allowed are 0 and 1"));
        }
        self.values[vr] = value;
        Ok(())
    }

    /// Ends initialisation: a parameter that differs from its start makes
    /// the scenario resolve again with it, and the part start over. The
    /// error names the key, the value and the allowed range.
    pub fn initialise(&mut self) -> Result<(), String> {
        let changed: Vec<(&Parameter, f64)> = self
            .parameters
            .iter()
            .enumerate()
            .map(|(j, p)| (p, self.first_parameter + j))
            .filter(|&(_, vr)| self.values[vr] != self.variables[vr].start)
            .map(|(p, vr)| (p, self.values[vr]))
            .collect();
        if !changed.is_empty() {
            let scenario = with_values(&self.base, &changed, &self.base_dir)?;
            let started = start(&scenario, self.part)?;
            let names: Vec<&str> = self.variables[..self.outputs].iter().map(|v| v.name.as_str()).collect();
            if started.outputs.iter().map(|(n, _)| n.as_str()).ne(names.iter().copied())
                || started.inputs.iter().map(|(_, _, s)| *s).ne(self.slots.iter().copied())
            {
                return Err("these parameters change the FMU's inputs or outputs: export the FMU again".into());
            }
            self.scenario = scenario;
            self.state = started.state;
            self.state.outputs(&mut self.values[..self.outputs]);
        }
        self.initialised = true;
        Ok(())
    }

    /// Back to the exported scenario at `t = 0`, every variable at its start.
    pub fn reset(&mut self) -> Result<(), String> {
        let started = start(&self.base, self.part)?;
        self.scenario = self.base.clone();
        self.state = started.state;
        for (value, v) in self.values.iter_mut().zip(&self.variables) {
            *value = v.start;
        }
        self.state.outputs(&mut self.values[..self.outputs]);
        self.initialised = false;
        Ok(())
    }

    /// One communication step from `t` (the part's time) of `h`, a whole
    /// number of sample periods. Allocation-free.
    pub fn step(&mut self, t: f64, h: f64) -> Result<(), String> {
        let dt = self.sample_period();
        let now = self.time();
        if (t - now).abs() > TIME_TOLERANCE * dt {
            return Err(format!("communication point t = {t} s is not the FMU's time {now} s"));
        }
        let samples = (h / dt).round();
        if !(samples >= 1.0 && (h / dt - samples).abs() <= TIME_TOLERANCE) {
            return Err(format!(
                "communication step = {h} s is not a whole multiple of the internal step {dt} s \
                 (1 / sample_rate): allowed are n * {dt} s, n = 1, 2, ..."
            ));
        }
        let reference_from_scenario = self.reference_flag.is_none_or(|vr| self.values[vr] != 0.0);
        let step = Step {
            s: &self.scenario,
            part: self.part,
            state: &mut *self.state,
            inputs: &self.values[self.outputs..self.outputs + self.slots.len()],
            slots: &self.slots,
            samples: samples as usize,
            reference_from_scenario,
            delay_commands: self.delay.is_some_and(|vr| self.values[vr] != 0.0),
        };
        self.scenario.plant.visit(step).map_err(|e| e.to_string())?;
        self.state.outputs(&mut self.values[..self.outputs]);
        Ok(())
    }

    /// A copy of everything that changes; fails with the adaptive
    /// integrator (see [`Model::can_roll_back`]).
    pub fn snapshot(&self) -> Result<Snapshot, String> {
        if !self.can_roll_back() {
            return Err("the FMU state cannot be saved with integrator.method = \"dopri5\": allowed are \"heun\", \"ssprk3\" and \"rk4\"".into());
        }
        Ok(Snapshot { values: self.values.clone(), state: self.state.snapshot(), initialised: self.initialised })
    }

    /// Back to `snapshot`.
    pub fn restore(&mut self, snapshot: &Snapshot) -> Result<(), String> {
        if !self.state.restore(&*snapshot.state) || snapshot.values.len() != self.values.len() {
            return Err("the FMU state is not one of this FMU's".into());
        }
        self.values.copy_from_slice(&snapshot.values);
        self.initialised = snapshot.initialised;
        Ok(())
    }
}

fn start(s: &Scenario, part: Part) -> Result<Started, String> {
    s.plant.visit(Start { s, part }).map_err(|e| e.to_string())
}
