//! `hydroservo`: parse the arguments, run the command, exit with its code.
//! The work is done by `hydroservo-study` and `hydroservo-report`.

mod args;
mod commands;
mod exit;
mod fmu;
mod identify;
mod integrator;
mod progress;
mod signals;

use std::process::ExitCode;

use clap::Parser;

fn main() -> ExitCode {
    signals::install();
    match commands::dispatch(args::Args::parse().command) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => exit::report(e),
    }
}
