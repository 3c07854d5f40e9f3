//! The command line's arguments: commands and their options.

use std::path::PathBuf;

use clap::{Parser, Subcommand, ValueEnum};

use hydroservo_study::sweep::results::Shard;
use hydroservo_study::sweep::sample::Keep as KeepFiles;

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
        /// Embed the figures in report.html, so that it works alone.
        #[arg(long)]
        single_file: bool,
    },
    /// A drive's parameters fitted to measured logs: identify.json,
    /// fitted.toml and identify.html (docs/identify.md).
    Identify(crate::identify::IdentifyArgs),
    /// Monte-Carlo and grid studies of a scenario: samples.csv, summary.json,
    /// figures and sweep.html.
    Sweep {
        /// Sweep file (TOML).
        file: Option<PathBuf>,
        /// Run a built-in sweep instead of a file (`fig7-robustness`).
        #[arg(long, conflicts_with = "file")]
        preset: Option<String>,
        /// Output directory, created if missing.
        #[arg(long, default_value = "sweep-out")]
        out: PathBuf,
        /// Worker threads (default: one per core).
        #[arg(long, value_parser = clap::value_parser!(u64).range(1..=1024))]
        jobs: Option<u64>,
        /// Run only part I of N (0 <= I < N); `sweep-merge` joins the parts.
        #[arg(long, value_parser = Shard::parse, default_value = "0/1")]
        shard: Shard,
        /// Samples whose files go to samples/NNNNNN/.
        #[arg(long, value_enum, default_value = "none")]
        keep_trajectories: Keep,
        /// Run sample I alone into --out, as `run` writes a scenario: its
        /// metrics are its row of samples.csv.
        #[arg(long, conflicts_with_all = ["shard", "keep_trajectories", "jobs"])]
        sample: Option<u64>,
        /// No progress bar, no summary.
        #[arg(long)]
        quiet: bool,
    },
    /// Merge the directories of `sweep --shard 0/N` ... `N-1/N` into one sweep.
    SweepMerge {
        /// The shard directories, each once.
        #[arg(required = true)]
        shards: Vec<PathBuf>,
        /// Output directory, created if missing.
        #[arg(long, default_value = "sweep-out")]
        out: PathBuf,
        /// Print nothing but errors.
        #[arg(long)]
        quiet: bool,
    },
    /// The scenario's plant linearised across the stroke: hydraulic modes,
    /// frequency responses, margins; analysis.json, figures, analysis.html.
    Analyze {
        /// Scenario file (TOML).
        file: Option<PathBuf>,
        /// Analyse a built-in scenario instead of a file (see `list`).
        #[arg(long, conflicts_with = "file")]
        preset: Option<String>,
        /// Operating points across the stroke besides mid stroke (5 % to 95 %).
        #[arg(long, default_value = "9", value_parser = clap::value_parser!(u64).range(1..=1000))]
        positions: u64,
        /// Analyse at these piston positions instead [m], one per axis, comma-separated.
        #[arg(long, value_delimiter = ',', conflicts_with = "positions")]
        at: Option<Vec<f64>>,
        /// Output directory, created if missing.
        #[arg(long, default_value = "analyze-out")]
        out: PathBuf,
        /// Print nothing but errors.
        #[arg(long)]
        quiet: bool,
    },
    /// How accurately each fixed-step method integrates the scenario's plant,
    /// and the cheapest steps per sample within an accuracy target.
    Integrator {
        /// Scenario file (TOML).
        file: Option<PathBuf>,
        /// Check a built-in scenario instead of a file (see `list`).
        #[arg(long, conflicts_with = "file")]
        preset: Option<String>,
        /// Largest position difference from RK4 with ten times the steps [um].
        #[arg(long, default_value = "1", allow_hyphen_values = true)]
        position_um: f64,
        /// Largest pressure difference from RK4 with ten times the steps [bar].
        #[arg(long, default_value = "0.01", allow_hyphen_values = true)]
        pressure_bar: f64,
    },
    /// C for the scenario's designed controllers, as a rig runs them:
    /// hydroservo_control.h, params.h, replay.c (replays a trajectory.csv,
    /// every command bit-identical) and a Makefile.
    Codegen {
        /// Scenario file (TOML).
        file: Option<PathBuf>,
        /// Generate for a built-in scenario instead of a file (see `list`).
        #[arg(long, conflicts_with = "file")]
        preset: Option<String>,
        /// Output directory, created if missing.
        #[arg(long, default_value = "codegen-out")]
        out: PathBuf,
        /// Print nothing but errors.
        #[arg(long)]
        quiet: bool,
    },
    /// An FMI co-simulation FMU of the scenario for Simulink, Modelica tools
    /// and any FMI master: the closed loop, the plant or the controller.
    Fmu {
        /// Scenario file (TOML).
        file: Option<PathBuf>,
        /// Export a built-in scenario instead of a file (see `list`).
        #[arg(long, conflicts_with = "file")]
        preset: Option<String>,
        /// The .fmu to write.
        #[arg(long)]
        out: PathBuf,
        /// FMI version: 2 or 3.
        #[arg(long, default_value = "2")]
        fmi: String,
        /// What the FMU holds: closed-loop, plant or controller.
        #[arg(long, default_value = "closed-loop")]
        part: String,
        /// Print nothing but errors.
        #[arg(long)]
        quiet: bool,
    },
    /// List the built-in scenarios, then, after a blank line, the built-in sweeps.
    List,
    /// Print every scenario key (unit, allowed values, default) as Markdown:
    /// docs/scenario-reference.md.
    ScenarioReference,
    /// Print a built-in scenario's TOML (a starting point for your own).
    Show {
        /// Preset name (see `list`).
        name: String,
    },
}

/// Which samples of a sweep keep their files under `samples/`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Keep {
    /// Only the rows of `samples.csv`.
    None,
    /// Diverged and invalid samples, and those that ran but broke a limit.
    Failed,
    /// Every sample.
    All,
}

impl From<Keep> for KeepFiles {
    fn from(k: Keep) -> Self {
        match k {
            Keep::None => KeepFiles::None,
            Keep::Failed => KeepFiles::Failed,
            Keep::All => KeepFiles::All,
        }
    }
}
