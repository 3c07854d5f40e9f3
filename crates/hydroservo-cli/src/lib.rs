//! The `hydroservo` command: scenario files, runs, outputs, plots and the
//! paper's reproduction. The physics lives in the `hydroservo` library; this
//! crate reads files and arguments and writes results.

pub mod analyze;
pub mod beyond;
pub mod claims;
pub mod cli;
pub mod evidence;
pub mod failure;
pub mod figures;
pub mod output;
pub mod paper;
pub mod plot;
pub mod plot_legend;
pub mod plot_style;
pub mod presets;
pub mod report;
pub mod reproduce;
pub mod run;
pub mod scenario;
pub mod schematic;
pub mod sweep;
pub mod table;
