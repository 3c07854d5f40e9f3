//! Monte-Carlo and grid studies of a scenario.
//!
//! - [`spec`]: the sweep file (keys, distributions, limits);
//! - [`plan`]: the base scenario and every varied key checked up front;
//! - [`draw`]: sample `i`'s values and noise seed, functions of `(seed, i)`;
//! - [`sample`]: one sample built through the scenario module and run;
//! - [`run`]: the samples on worker threads, and the whole `sweep`;
//! - [`results`]: `sweep.json`, `samples.csv`, `summary.json`;
//! - [`outputs`]: the sweep directory, all or none, with its pages;
//! - [`merge`]: shards back into one sweep;
//! - [`one`]: one sample run alone, its files as `run` writes them;
//! - [`presets`]: the built-in sweeps.
//!
//! Samples run on a rayon pool; each keeps only its row (its values and
//! metrics), so memory does not grow with the trajectories: the runs in
//! flight hold the only trajectories unless `--keep-trajectories` writes
//! them out.

pub mod draw;
pub mod merge;
pub mod one;
pub mod outputs;
pub mod plan;
pub mod presets;
pub mod results;
pub mod run;
pub mod sample;
pub mod spec;

pub use outputs::{NoPages, SweepPages, write_outputs};
pub use run::{Options, Outcome, none_ran, run_samples, sweep};
