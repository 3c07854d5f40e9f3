//! `hydroservo integrator`: each fixed-step method's integration error on a
//! scenario (`hydroservo_study::run::accuracy`), the fewest steps per
//! sample within a target, and what each costs in right-hand sides.

use std::path::PathBuf;

use anyhow::anyhow;

use hydroservo_study::Error;
use hydroservo_study::run::accuracy::{Target, accuracy, cheapest};
use hydroservo_study::scenario;

/// Prints the scenario's own method's error and the cheapest choices.
pub fn report(file: Option<PathBuf>, preset: Option<String>, position_um: f64, pressure_bar: f64) -> Result<(), Error> {
    for (key, v) in [("--position-um", position_um), ("--pressure-bar", pressure_bar)] {
        if !(v.is_finite() && v > 0.0) {
            return Err(Error::Input(anyhow!("{key} = {v}: allowed is a number > 0")));
        }
    }
    let target = Target { position: position_um * 1e-6, pressure: pressure_bar * 1e5 };
    let s = scenario::load(file.as_deref(), preset.as_deref())?;
    let own = s.config.integrator;
    let fs = s.config.sample_rate;
    let line = |a: &hydroservo_study::run::accuracy::Accuracy, per_sample: usize| {
        format!(
            "{:<7} {:>5} {:>10.3} us {:>11.3} bar   {:>5}   {}",
            a.method.name(),
            a.method.substeps().unwrap_or(0),
            a.position * 1e6,
            a.pressure * 1e-5,
            per_sample,
            if a.meets(target) { "within" } else { "outside" }
        )
    };
    println!(
        "{}: {} samples/s; errors against RK4 with ten times the steps, the run's commands replayed; \
         target {} um, {} bar",
        s.name, fs, position_um, pressure_bar
    );
    println!("method  steps   position    pressure     rhs/sample");
    if own.substeps().is_some() {
        let a = accuracy(&s, own).map_err(|e| Error::Run(anyhow!("scenario {}: {e:#}", s.name)))?;
        println!("{}   (the scenario's own)", line(&a, own.evaluations_per_sample().unwrap_or(0)));
    }
    let choices = cheapest(&s, target).map_err(|e| Error::Run(anyhow!("scenario {}: {e:#}", s.name)))?;
    for c in &choices {
        println!("{}", line(&c.accuracy, c.evaluations_per_sample));
    }
    match choices.first() {
        Some(c) => println!(
            "cheapest within the target: [integrator] method = \"{}\", substeps = {} ({} right-hand sides per sample)",
            c.accuracy.method.name(),
            c.accuracy.method.substeps().unwrap_or(0),
            c.evaluations_per_sample
        ),
        None => println!("no fixed-step method meets the target with up to 1000 steps per sample"),
    }
    Ok(())
}
