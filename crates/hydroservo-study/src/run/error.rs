//! Why a run stopped: the simulation, or writing its rows.

use hydroservo::error::SimError;

/// Why a streamed run stopped: the simulation, or writing its rows.
#[derive(Debug)]
pub enum RunError {
    /// The run failed (diverged, integrator, a missing signal).
    Sim(SimError),
    /// The rows could not be written.
    Write(anyhow::Error),
}

impl From<SimError> for RunError {
    fn from(e: SimError) -> Self {
        RunError::Sim(e)
    }
}

impl RunError {
    /// The simulation's error of a run that writes nothing.
    pub(crate) fn into_sim(self) -> SimError {
        match self {
            RunError::Sim(e) => e,
            RunError::Write(e) => unreachable!("a run into memory writes nothing: {e}"),
        }
    }
}

impl std::fmt::Display for RunError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            RunError::Sim(e) => write!(f, "{e}"),
            RunError::Write(e) => write!(f, "{e:#}"),
        }
    }
}
