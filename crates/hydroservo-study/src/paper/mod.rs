//! The paper: its scenarios and the windows its claims are measured over
//! ([`scenarios`]), the claims of model.md section 7 ([`claims`]) and
//! hydroservo's own beyond it ([`beyond`]), and the runs they are checked
//! on, in parallel ([`runs`]).

pub mod beyond;
pub mod claims;
pub mod runs;
pub mod scenarios;

pub use claims::{Claim, ClaimsFile};
pub use scenarios::{CLAIM_WINDOWS, ClaimWindow, SCENARIOS, Stat};
