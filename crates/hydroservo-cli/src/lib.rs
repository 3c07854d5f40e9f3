//! The `hydroservo` command: scenario files, runs, outputs, plots and the
//! paper's reproduction. The physics lives in the `hydroservo` library; this
//! crate reads files and arguments and writes results.

pub mod cli;
pub mod output;
pub mod presets;
pub mod run;
pub mod scenario;
