//! Why a run stopped: the simulation, or writing its rows.

use hydroservo::error::SimError;

/// Why a streamed run stopped: the simulation, or writing its rows.
#[derive(Debug)]
pub enum RunError {
    /// The run failed (diverged, integrator, a missing signal).
    Sim(SimError),
    /// The rows could not be written.
    Write(anyhow::Error),
    /// A host asked the run to stop ([`crate::interrupt`]).
    Interrupted,
}

impl From<SimError> for RunError {
    fn from(e: SimError) -> Self {
        RunError::Sim(e)
    }
}

impl From<RunError> for anyhow::Error {
    fn from(e: RunError) -> Self {
        match e {
            RunError::Sim(e) => e.into(),
            RunError::Write(e) => e,
            RunError::Interrupted => crate::interrupt::Interrupted.into(),
        }
    }
}

impl std::fmt::Display for RunError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            RunError::Sim(e) => write!(f, "{e}"),
            RunError::Write(e) => write!(f, "{e:#}"),
            RunError::Interrupted => write!(f, "{}", crate::interrupt::Interrupted),
        }
    }
}
