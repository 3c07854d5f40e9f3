//! Running a validated scenario: its records become running metrics (from
//! every sample) and rows (every `record_every`-th sample and the last),
//! kept as columns in memory or streamed to `trajectory.csv` as they are
//! simulated.
//!
//! - [`runner`]: [`run`], [`run_metrics`], [`run_to_csv`] on the concrete plant;
//! - `recorder`: the sink that keeps the metrics and hands on the rows;
//! - `layout`, `rows`: the columns, and where the rows go (the CSV
//!   writer thread);
//! - [`metrics`]: `metrics.json` and the warnings of a finished run;
//! - [`files`]: the three files of a run, all or none;
//! - [`accuracy`]: a fixed-step method's integration error on a scenario,
//!   and the cheapest method within a target.

pub mod accuracy;
pub mod error;
pub mod files;
pub(crate) mod layout;
pub mod metrics;
mod recorder;
mod rows;
pub mod runner;

pub use error::RunError;
pub use files::{run_into, stage_run, write_run};
pub use metrics::{AxisInfo, AxisStats, ChannelInfo, Derived, Metrics, WindowStats, warnings};
pub use runner::{RunOutput, run, run_metrics, run_to_csv};
