//! FMI co-simulation FMUs of hydroservo's scenarios, from the simulator's
//! own code: the same closed loop, plant and laws `run` steps
//! (`hydroservo_study::fmu::Model`).
//!
//! - [`description`]: `modelDescription.xml` for FMI 2.0 and 3.0, and the
//!   GUID (instantiation token), a hash of the content;
//! - [`mod@export`]: the `.fmu` archive, written all or none;
//! - [`resources`]: what an instance reads from the FMU's `resources/`;
//! - `fmi2`, `fmi3`: the C interface an importer loads from
//!   `binaries/linux64/<modelIdentifier>.so` (this crate's cdylib), every
//!   call guarded so that no panic crosses it, errors through the
//!   importer's logger.

#![deny(missing_docs)]

pub mod description;
pub mod export;
mod fmi2;
mod fmi3;
pub mod resources;

pub use description::FmiVersion;
pub use export::{ExportError, LIBRARY_ENV, LIBRARY_FILE, export, find_library};
