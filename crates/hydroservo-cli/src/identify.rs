//! `hydroservo identify`: its arguments into an identification request,
//! the fit under a progress bar, its three files, and a table of the
//! estimates on the terminal.

use std::path::PathBuf;

use anyhow::anyhow;
use clap::Args;

use hydroservo_report::identify as page;
use hydroservo_study::Error;
use hydroservo_study::identify::{self, Request};
use hydroservo_study::staging::prepare_out_dir;
use hydroservo_study::workers;

use crate::progress::Bar;

/// The arguments of `identify`.
#[derive(Debug, Args)]
pub struct IdentifyArgs {
    /// The base scenario: the rig, the experiment, and the initial guesses.
    pub base: PathBuf,
    /// A measured log (CSV with trajectory.csv's columns); repeat for more.
    #[arg(long = "data", required = true)]
    pub data: Vec<PathBuf>,
    /// Keys to fit, comma-separated, each KEY or KEY=LOW..HIGH (in the key's unit).
    #[arg(long, required = true)]
    pub fit: Vec<String>,
    /// Output directory, created if missing.
    #[arg(long, default_value = "identify-out")]
    pub out: PathBuf,
    /// Worker threads (default: one per core).
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..=1024))]
    pub jobs: Option<u64>,
    /// A log held out from the fit: the fitted model's prediction error on it.
    #[arg(long)]
    pub validate: Option<PathBuf>,
    /// Segment length [s] (default: the longest whose replay with the guesses drifts < 5 % of the stroke).
    #[arg(long)]
    pub segment: Option<f64>,
    /// Position noise, 1 sigma [um], instead of the base's [measurement].
    #[arg(long)]
    pub position_noise_um: Option<f64>,
    /// Pressure noise, 1 sigma [bar], instead of the base's [measurement].
    #[arg(long)]
    pub pressure_noise_bar: Option<f64>,
    /// Samples either side of a segment's start its state is estimated from
    /// (default: 5 with laboratory sensors, 0 with ideal ones).
    #[arg(long, value_parser = clap::value_parser!(u64).range(0..=1000))]
    pub start_window: Option<u64>,
    /// Fit each segment's start state (velocity, pressures, position) too: yes or no
    /// (default: yes with laboratory sensors where the pressures are logged).
    #[arg(long)]
    pub free_starts: Option<bool>,
    /// Most Levenberg-Marquardt iterations.
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..=10000))]
    pub max_iterations: Option<u64>,
    /// No progress bar, no table.
    #[arg(long)]
    pub quiet: bool,
}

fn positive(name: &str, v: Option<f64>, scale: f64) -> Result<Option<f64>, Error> {
    match v {
        Some(x) if !(x > 0.0 && x.is_finite()) => Err(Error::Input(anyhow!("--{name} {x}: must be > 0"))),
        other => Ok(other.map(|x| x * scale)),
    }
}

/// `v` to `digits` significant digits, in exponent form when large or small.
fn number(v: f64, digits: usize) -> String {
    let a = v.abs();
    if a != 0.0 && !(1e-3..1e5).contains(&a) {
        format!("{v:.prec$e}", prec = digits - 1)
    } else {
        let decimals = (digits as i32 - 1 - a.max(1e-300).log10().floor() as i32).max(0) as usize;
        format!("{v:.decimals$}")
    }
}

/// Runs `identify` and writes its files, all or none.
pub fn identify(a: &IdentifyArgs) -> Result<(), Error> {
    let request = Request {
        base: a.base.clone(),
        data: a.data.clone(),
        fit: a.fit.clone(),
        validate: a.validate.clone(),
        segment_s: a.segment,
        position_sigma: positive("position-noise-um", a.position_noise_um, 1e-6)?,
        pressure_sigma: positive("pressure-noise-bar", a.pressure_noise_bar, 1e5)?,
        start_half_width: a.start_window.map(|w| w as usize),
        free_starts: a.free_starts,
        max_iterations: a.max_iterations.map(|m| m as usize),
    };
    let _lock = prepare_out_dir(&a.out)?;
    let pool = workers::pool(a.jobs.map(|j| j as usize))?;
    let bar = Bar::new(a.quiet);
    let outcome = pool.install(|| identify::identify(&request, &bar))?;
    page::write(&a.out, &outcome).map_err(Error::Run)?;
    if !a.quiet {
        let r = &outcome.result;
        println!(
            "{} parameters from {} log(s), {} segment(s) of {} s: {} iterations, {} evaluations, {:.2} s{}",
            r.parameters.len(),
            r.logs.len(),
            r.segments,
            r.segment_s,
            r.iterations,
            r.evaluations,
            r.wall_time_s,
            if r.converged { "" } else { " (not converged)" }
        );
        let w = r.parameters.iter().map(|p| p.key.len()).max().unwrap_or(3).max(3);
        println!("{:<w$} {:>12} {:>14} {:>10} {:>31}", "key", "initial", "estimate", "std error", "95 % interval");
        for p in &r.parameters {
            println!(
                "{:<w$} {:>12} {:>14} {:>10.3e} [{:>14}, {:>14}] {}{}",
                p.key,
                number(p.initial, 6),
                number(p.estimate, 9),
                p.std_error,
                number(p.ci95_low, 9),
                number(p.ci95_high, 9),
                p.unit,
                if p.identified { "" } else { "  (not identified)" }
            );
        }
        for f in &r.not_identifiable {
            println!("not identifiable: {}: {}", f.key, f.reason);
        }
        for s in &r.signals {
            println!("RMS {:<5} {:.4e} -> {:.4e} {}", s.signal, s.rms_initial, s.rms_fitted, s.unit);
        }
        if let Some(v) = &r.validation {
            for s in &v.signals {
                println!(
                    "held-out {} RMS {:<5} {:.4e} -> {:.4e} {}",
                    v.log, s.signal, s.rms_initial, s.rms_fitted, s.unit
                );
            }
        }
        println!("wrote {}/identify.json, fitted.toml, identify.html", a.out.display());
    }
    Ok(())
}
