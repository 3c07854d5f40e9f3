//! What can go wrong, as a value that crosses the released GIL, and its
//! Python exception (the classes of `hydroservo._errors`).

use std::any::Any;
use std::panic::{AssertUnwindSafe, catch_unwind};

use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::PyType;

use hydroservo::error::SimError;
use hydroservo_study::interrupt;
use hydroservo_study::run::RunError;
use hydroservo_study::{Error as StudyError, InputError};

/// A failed call, before it becomes a Python exception.
#[derive(Debug)]
pub enum Error {
    /// Bad input, as the command line reports it with exit code 2.
    Input(InputError),
    /// Bad input that the command line reports in other words (a wrong
    /// argument, an output path that is not a directory).
    Message(String),
    /// An argument of the wrong Python type.
    Type(String),
    /// A run of scenario `name` that failed.
    Sim { name: String, error: SimError },
    /// A command that failed for another reason (writing its files).
    Failed(String),
    /// A panic, caught at the boundary.
    Panic(String),
    /// Stopped by an interruption (Ctrl-C on another thread of the process).
    Interrupted,
}

impl From<InputError> for Error {
    fn from(e: InputError) -> Self {
        Error::Input(e)
    }
}

impl From<StudyError> for Error {
    fn from(f: StudyError) -> Self {
        match f {
            StudyError::Input(e) => match e.downcast::<InputError>() {
                Ok(input) => Error::Input(input),
                Err(e) => Error::Message(format!("{e:#}")),
            },
            StudyError::Run(e) if interrupt::is_interrupted(&e) => Error::Interrupted,
            StudyError::Run(e) => Error::Failed(format!("{e:#}")),
        }
    }
}

impl Error {
    /// A run of `name` that returned `error`.
    pub fn sim(name: &str, error: SimError) -> Self {
        Error::Sim { name: name.to_string(), error }
    }

    /// A run of `name` that stopped with `error`.
    pub fn run(name: &str, error: RunError) -> Self {
        match error {
            RunError::Sim(e) => Error::sim(name, e),
            RunError::Write(e) => Error::Failed(format!("scenario {name}: {e:#}")),
            RunError::Interrupted => Error::Interrupted,
        }
    }

    /// The exception: `ScenarioError`, `SimulationDiverged`,
    /// `HydroservoError`, `InternalError` or `TypeError`.
    pub fn into_py(self, py: Python<'_>) -> PyErr {
        match self.exception(py) {
            Ok(e) => e,
            Err(e) => e,
        }
    }

    fn exception(self, py: Python<'_>) -> PyResult<PyErr> {
        let instance = match self {
            Error::Input(e) => {
                let (key, value, allowed) =
                    e.parameter().map_or((None, None, None), |(k, v, a)| (Some(k), Some(v), Some(a)));
                class(py, "ScenarioError")?.call1((e.to_string(), key, value, allowed))?
            }
            Error::Message(m) => class(py, "ScenarioError")?.call1((m,))?,
            Error::Type(m) => return Ok(pyo3::exceptions::PyTypeError::new_err(m)),
            Error::Sim { name, error } => {
                let message = format!("scenario {name}: {error}");
                match error {
                    SimError::InvalidParameter { key, value, allowed } => {
                        class(py, "ScenarioError")?.call1((message, key, value, allowed))?
                    }
                    SimError::NonFinite { t_s, variable, .. } => {
                        class(py, "SimulationDiverged")?.call1((message, t_s, variable))?
                    }
                    SimError::ControlNonFinite { t_s, channel, .. } => {
                        class(py, "SimulationDiverged")?.call1((message, t_s, channel))?
                    }
                    SimError::Integrator { t_s, .. } => {
                        class(py, "SimulationDiverged")?.call1((message, t_s, None::<&str>))?
                    }
                }
            }
            Error::Failed(m) => class(py, "HydroservoError")?.call1((m,))?,
            Error::Panic(m) => class(py, "InternalError")?.call1((format!("hydroservo panicked: {m}"),))?,
            Error::Interrupted => return Ok(pyo3::exceptions::PyKeyboardInterrupt::new_err("interrupted")),
        };
        Ok(PyErr::from_value(instance))
    }
}

/// An exception class of `hydroservo._errors`.
pub fn class<'py>(py: Python<'py>, name: &str) -> PyResult<Bound<'py, PyType>> {
    static MODULE: PyOnceLock<Py<PyModule>> = PyOnceLock::new();
    let module = MODULE.get_or_try_init(py, || py.import("hydroservo._errors").map(Bound::unbind))?;
    module.bind(py).getattr(name)?.cast_into::<PyType>().map_err(PyErr::from)
}

/// `f()`, with a panic turned into [`Error::Panic`]: no panic unwinds into
/// the interpreter.
pub fn guarded<T>(f: impl FnOnce() -> Result<T, Error>) -> Result<T, Error> {
    catch_unwind(AssertUnwindSafe(f)).unwrap_or_else(|payload| Err(Error::Panic(panic_message(payload.as_ref()))))
}

/// `f()` with the GIL held (building the results' arrays and dicts), a
/// panic turned into `InternalError` rather than pyo3's `PanicException`.
pub fn guarded_py<'py, T>(py: Python<'py>, f: impl FnOnce() -> PyResult<T>) -> PyResult<T> {
    catch_unwind(AssertUnwindSafe(f))
        .unwrap_or_else(|payload| Err(Error::Panic(panic_message(payload.as_ref())).into_py(py)))
}

fn panic_message(payload: &(dyn Any + Send)) -> String {
    if let Some(s) = payload.downcast_ref::<&str>() {
        (*s).to_string()
    } else if let Some(s) = payload.downcast_ref::<String>() {
        s.clone()
    } else {
        "a panic without a message".to_string()
    }
}
