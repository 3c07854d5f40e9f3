//! `hydroservo`: parse, run, write, exit code.

fn main() -> std::process::ExitCode {
    hydroservo_cli::cli::main()
}
