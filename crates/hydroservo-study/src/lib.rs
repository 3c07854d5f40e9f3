//! hydroservo's studies: everything between a scenario file and its
//! results, for the command line and for Python alike.
//!
//! - [`scenario`]: scenario files read, defaults filled, ranges checked,
//!   controllers designed; [`presets`] the built-in ones;
//! - [`run`]: a scenario run into metrics and the trajectory's columns
//!   ([`table`]), kept in memory or streamed to `trajectory.csv` ([`csv`]);
//! - [`analyze`]: the plant linearised across the stroke, margins, design
//!   checks, the sine-dwell;
//! - [`paper`]: the paper's scenarios, their runs and the claims;
//! - [`codegen`]: C for a scenario's designed controllers, and its replay;
//! - [`sweep`]: Monte-Carlo and grid studies, sharded and merged;
//! - [`identify`]: a drive's parameters fitted to measured logs;
//! - [`staging`]: output files written all or none;
//! - [`error`], [`progress`], [`workers`]: what stops a study, how it
//!   reports its progress, its worker threads.
//!
//! Nothing here knows about arguments, terminals or signals: the command
//! line (`hydroservo-cli`) and the Python package (`hydroservo-py`) call
//! the same functions. Pages and figures are `hydroservo-report`'s.
//!
//! Modules import one way: `error`, `progress`, `workers`, `table`, `csv`,
//! `staging`, `presets` ← `scenario` ← `run` ← `analyze`, `paper`, `sweep` ← `identify`;
//! `codegen` uses `scenario` and `table`.

#![deny(missing_docs)]

pub mod analyze;
pub mod codegen;
pub mod csv;
pub mod error;
pub mod fmu;
pub mod identify;
pub mod interrupt;
pub mod paper;
pub mod presets;
pub mod progress;
pub mod run;
pub mod scenario;
pub mod staging;
pub mod sweep;
pub mod table;
pub mod workers;

pub use error::{Error, InputError};
