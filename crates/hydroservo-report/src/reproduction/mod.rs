//! The paper's reproduction page, `report.html`: the claims with their
//! margins, the paper's words beside our runs, the parameters, modes and
//! gains, what lies beyond the paper, and where the numbers came from.
//!
//! - [`page`]: the page and its main sections; [`inputs`]: what it shows;
//! - [`verdict`]: each claim's standing, the verdict strip and the claims table;
//! - [`params`], [`modes`], [`paper_side`], [`beyond`]: its other sections;
//! - [`provenance`]: version, commit, date and command line.

pub mod beyond;
pub mod inputs;
pub mod modes;
pub mod page;
pub mod paper_side;
pub mod params;
pub mod provenance;
pub mod verdict;

pub use inputs::{Decimation, Inputs, THIN_MARGIN};
pub use page::render;
pub use provenance::Provenance;
