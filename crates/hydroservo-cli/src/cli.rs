//! Arguments and commands. Exit codes: 0 success, 1 a run that failed
//! (diverged, or its outputs could not be written), 2 bad input.

use std::fs;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{Context, anyhow};
use clap::{Parser, Subcommand};

use crate::output::{Staged, csv_bytes};
use crate::presets;
use crate::run::{self, RunOutput};
use crate::scenario::{self, InputError, Scenario};

/// Electro-hydraulic servo simulation and feedback-linearisation control.
#[derive(Debug, Parser)]
#[command(name = "hydroservo", version, about)]
pub struct Args {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Run one scenario and write trajectory.csv, metrics.json and scenario.toml.
    Run {
        /// Scenario file (TOML).
        file: Option<PathBuf>,
        /// Run a built-in scenario instead of a file (see `list`).
        #[arg(long, conflicts_with = "file")]
        preset: Option<String>,
        /// Output directory, created if missing.
        #[arg(long, default_value = "out")]
        out: PathBuf,
        /// Print nothing but errors.
        #[arg(long)]
        quiet: bool,
    },
    /// Rerun every figure of the paper and check its claims: per-scenario
    /// outputs and figures, comparison figures, claims.json and report.html.
    Reproduce {
        /// Output directory, created if missing.
        #[arg(long, default_value = "reproduce-out")]
        out: PathBuf,
        /// Exit with code 1 when any claim fails.
        #[arg(long)]
        check: bool,
        /// Worker threads (default: one per core).
        #[arg(long, value_parser = clap::value_parser!(u64).range(1..=1024))]
        jobs: Option<u64>,
        /// No progress bar, no table.
        #[arg(long)]
        quiet: bool,
    },
    /// List the built-in scenarios.
    List,
    /// Print a built-in scenario's TOML (a starting point for your own).
    Show {
        /// Preset name (see `list`).
        name: String,
    },
}

/// Why a command failed, which decides the exit code.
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

/// Parses the arguments, runs the command, maps failures to exit codes.
pub fn main() -> ExitCode {
    let args = Args::parse();
    match dispatch(args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(Failure::Input(e)) => {
            eprintln!("error: {e:#}");
            ExitCode::from(2)
        }
        Err(Failure::Run(e)) => {
            eprintln!("error: {e:#}");
            ExitCode::from(1)
        }
    }
}

fn dispatch(args: Args) -> Result<(), Failure> {
    match args.command {
        Command::List => {
            for (name, text) in presets::PRESETS {
                let raw = scenario::parse(text, name)?;
                println!("{name:<16} {}", raw.description.unwrap_or_default());
            }
            Ok(())
        }
        Command::Show { name } => {
            let text = presets::get(&name)
                .ok_or_else(|| InputError(format!("no preset named {name:?} (presets: {})", presets::names())))?;
            print!("{text}");
            Ok(())
        }
        Command::Reproduce { out, check, jobs, quiet } => crate::reproduce::reproduce(&crate::reproduce::Options {
            out,
            check,
            jobs: jobs.map(|j| j as usize),
            quiet,
        }),
        Command::Run { file, preset, out, quiet } => {
            let scenario = load(file.as_deref(), preset.as_deref())?;
            prepare_out_dir(&out)?;
            let result = run::run(&scenario).map_err(|e| Failure::Run(anyhow!("scenario {}: {e}", scenario.name)))?;
            write_run(&out, &scenario, &result).map_err(Failure::Run)?;
            if !quiet {
                print_summary(&scenario, &result, &out);
            }
            Ok(())
        }
    }
}

/// Reads and validates a scenario from a file or a preset.
pub fn load(file: Option<&Path>, preset: Option<&str>) -> Result<Scenario, InputError> {
    match (file, preset) {
        (Some(path), None) => {
            let text = fs::read_to_string(path)
                .map_err(|e| InputError(format!("cannot read scenario file {}: {e}", path.display())))?;
            let raw = scenario::parse(&text, &path.display().to_string())?;
            let stem = path.file_stem().and_then(|s| s.to_str()).unwrap_or("scenario");
            let base = path.parent().unwrap_or(Path::new("."));
            scenario::resolve(raw, stem, base).map_err(|e| InputError(format!("{}: {e}", path.display())))
        }
        (None, Some(name)) => load_preset(name),
        _ => Err(InputError("give a scenario file or --preset NAME (see `hydroservo list`)".into())),
    }
}

/// Reads and validates a built-in scenario.
pub fn load_preset(name: &str) -> Result<Scenario, InputError> {
    let text = presets::get(name)
        .ok_or_else(|| InputError(format!("no preset named {name:?} (presets: {})", presets::names())))?;
    let raw = scenario::parse(text, &format!("preset {name}"))?;
    scenario::resolve(raw, name, Path::new(".")).map_err(|e| InputError(format!("preset {name}: {e}")))
}

/// Creates `dir` if needed; a path that exists and is not a directory is bad input.
pub fn prepare_out_dir(dir: &Path) -> Result<(), Failure> {
    if dir.exists() && !dir.is_dir() {
        return Err(Failure::Input(anyhow!("--out {}: exists and is not a directory", dir.display())));
    }
    fs::create_dir_all(dir)
        .with_context(|| format!("--out {}: cannot create the directory", dir.display()))
        .map_err(Failure::Input)
}

/// Writes `trajectory.csv`, `metrics.json` and `scenario.toml` into `dir`.
pub fn write_run(dir: &Path, scenario: &Scenario, result: &RunOutput) -> anyhow::Result<()> {
    let mut staged = Staged::default();
    stage_run(&mut staged, dir, scenario, result)?;
    staged.commit()
}

/// Stages the three files of a run (renamed into place on commit).
pub fn stage_run(staged: &mut Staged, dir: &Path, scenario: &Scenario, result: &RunOutput) -> anyhow::Result<()> {
    staged.write(&dir.join("trajectory.csv"), &csv_bytes(&result.table))?;
    let json = serde_json::to_string_pretty(&result.metrics).context("serialising metrics")?;
    staged.write(&dir.join("metrics.json"), format!("{json}\n").as_bytes())?;
    staged.write(&dir.join("scenario.toml"), scenario::to_toml(&scenario.resolved).as_bytes())?;
    Ok(())
}

fn fmt_mm(v: Option<f64>) -> String {
    v.map_or_else(|| "-".to_string(), |x| format!("{x:.4}"))
}

fn print_summary(s: &Scenario, r: &RunOutput, out: &Path) {
    let secs = r.elapsed.as_secs_f64();
    println!(
        "{}: {} samples, {:.1} s simulated in {:.1} ms ({:.0}x real time), {} right-hand sides",
        s.name,
        r.metrics.samples,
        s.config.duration,
        secs * 1e3,
        s.config.duration / secs.max(1e-12),
        r.metrics.rhs_evaluations
    );
    println!("{:<6} {:<12} {:<14} {:>12} {:>14}", "axis", "controller", "window", "RMS e [mm]", "max |e| [mm]");
    for w in &r.metrics.windows {
        for (i, a) in w.axes.iter().enumerate() {
            println!(
                "{:<6} {:<12} {:<14} {:>12} {:>14}",
                a.axis,
                r.metrics.axes[i].controller,
                w.name,
                fmt_mm(a.rms_mm),
                fmt_mm(a.max_abs_mm)
            );
        }
    }
    println!("wrote {}/trajectory.csv, metrics.json, scenario.toml", out.display());
}
