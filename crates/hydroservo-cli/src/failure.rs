//! Why a command failed, and the exit code that says so: 0 success, 1 a run
//! that failed (diverged, or its outputs could not be written, or with
//! `--check` a claim that failed), 2 bad input.

use std::process::ExitCode;

use crate::scenario::InputError;

/// A failed command.
#[derive(Debug)]
pub enum Failure {
    /// Bad input: exit code 2.
    Input(anyhow::Error),
    /// A run that failed: exit code 1.
    Run(anyhow::Error),
}

impl From<InputError> for Failure {
    fn from(e: InputError) -> Self {
        Failure::Input(e.into())
    }
}

impl Failure {
    /// Prints the message and returns the exit code.
    pub fn report(self) -> ExitCode {
        let (e, code) = match self {
            Failure::Input(e) => (e, 2),
            Failure::Run(e) => (e, 1),
        };
        eprintln!("error: {e:#}");
        ExitCode::from(code)
    }
}
