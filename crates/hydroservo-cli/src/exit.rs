//! Exit codes: 0 success, 1 a run that failed (diverged, or its outputs
//! could not be written, or with `--check` a claim that failed), 2 bad input;
//! 130 and 143 after SIGINT and SIGTERM ([`crate::signals`]).

use std::process::ExitCode;

use hydroservo_study::Error;

/// Prints the message of `e` and returns its exit code.
pub fn report(e: Error) -> ExitCode {
    let code = match e {
        Error::Input(_) => 2,
        Error::Run(_) => 1,
    };
    eprintln!("error: {e}");
    ExitCode::from(code)
}
