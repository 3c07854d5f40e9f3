//! The control laws of hydroservo as they run on a rig: `no_std`, no
//! allocation, the same code the simulator steps.
//!
//! ```text
//! (state_k, measurement_k, reference_k) -> (state_k+1, u_k, channels_k),   u_k in [-1, 1]
//! ```
//!
//! Each law here is its *target form*: the numbers one sample needs,
//! nothing else. The simulator (`hydroservo`) designs a law on its model of
//! the axis (poles, estimates, the Lie-derivative floor, filter
//! coefficients, the Kalman gain), turns the design into the target form
//! here, and steps that: what is simulated is what runs on the rig. The
//! designs that are cheap enough for a target, poles to gains, are here too
//! ([`poles`]).
//!
//! - [`flpc`], [`flsc`], [`aflsc`]: the feedback-linearising laws of the paper;
//! - [`linear`], [`pid`]: the linear baselines;
//! - [`valve`], [`cylinder`]: the controller's model of the valve (its
//!   inverse and lap compensation) and of the chambers;
//! - [`filter`], [`kalman`]: the estimators (Butterworth biquad, steady-state
//!   Kalman filter);
//! - [`law`]: one law of any kind with its state, the form the C ABI and
//!   generated code use; `capi` (feature `capi`): that C ABI.
//!
//! Floating point is IEEE 754 double throughout; square roots are
//! [`libm::sqrt`], correctly rounded like the hardware instruction, so the
//! same inputs give the same bits here, in the simulator and from C.

#![no_std]

pub mod aflsc;
pub mod cylinder;
pub mod filter;
pub mod flpc;
pub mod flsc;
pub mod kalman;
pub mod law;
pub mod linear;
pub mod pid;
pub mod poles;
pub mod signals;
pub mod valve;

pub mod capi;

pub use law::{Law, LawState};
pub use signals::{MAX_CHANNELS, Measurement, Output, Reference, Supply, SupplySource, valve_command};
