//! The C ABI (feature `capi`): a controller in caller-owned memory, stepped
//! sample by sample, with error codes; the header is
//! `include/hydroservo_control.h` (cbindgen).
//!
//! ```text
//! hs_controller_init(&c, &law, T)          -> HS_STATUS_OK | HS_STATUS_INVALID_PARAMETER | HS_STATUS_NULL_POINTER
//! hs_controller_step(&c, &meas, &ref, &out, &u)   u = valve_command(law's u), state advanced
//! hs_controller_reset(&c), hs_controller_get_state(&c, &s), hs_controller_set_state(&c, &s)
//! ```
//!
//! Nothing allocates: the caller owns the [`HsController`] (its size is in
//! the header), so the library runs on a target without a heap. A NULL
//! reference holds the measured position (an axis without a trajectory).
//!
//! **No panic crosses the boundary.** Every pointer is checked and every
//! error is a [`HsStatus`]; the laws index only fixed-size arrays with
//! constant bounds. Should a panic happen regardless, the panic handler
//! calls the C library's `abort()` (the library is built with
//! `-C panic=abort`): it never unwinds into C.

#![cfg(feature = "capi")]

use crate::law::{Law, LawState};
use crate::poles::{self, Pole};
use crate::signals::{MAX_CHANNELS, Measurement, Output, Reference, valve_command};

/// What a call returns.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum HsStatus {
    /// Done.
    Ok = 0,
    /// A pointer that must not be NULL was NULL.
    NullPointer = 1,
    /// A parameter is NaN, infinite or out of its range (the sample period
    /// must be finite and > 0).
    InvalidParameter = 2,
    /// The law's command or a channel came out NaN or infinite: the command
    /// is 0 (the valve's null) and the state is left as it was.
    NonFinite = 3,
    /// The poles are not 1 to 8 finite, strictly stable poles in conjugate
    /// pairs, or not as many as gains.
    InvalidPoles = 4,
}

/// A controller: its law, its state and its sample period.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HsController {
    /// The law.
    pub law: Law,
    /// Its memory.
    pub state: LawState,
    /// The sample period T \[s\].
    pub sample_period: f64,
}

/// Sets up `*controller` with `*law` at sample period `sample_period` \[s\],
/// in its initial state.
///
/// # Safety
/// `controller` and `law` are NULL or valid pointers.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn hs_controller_init(
    controller: *mut HsController,
    law: *const Law,
    sample_period: f64,
) -> HsStatus {
    // SAFETY: NULL or valid, as the caller promises.
    let (Some(c), Some(law)) = (unsafe { controller.as_mut() }, unsafe { law.as_ref() }) else {
        return HsStatus::NullPointer;
    };
    if !(sample_period.is_finite() && sample_period > 0.0) || law.validate().is_err() {
        return HsStatus::InvalidParameter;
    }
    *c = HsController { law: *law, state: law.initial_state(), sample_period };
    HsStatus::Ok
}

/// One sample: the valve command into `*u` (the law's command saturated to
/// [-1, 1]) and, where `out` is not NULL, the law's output with its channels.
///
/// # Safety
/// Every pointer is NULL or valid; `reference` may be NULL (hold the
/// measured position), `out` may be NULL.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn hs_controller_step(
    controller: *mut HsController,
    measurement: *const Measurement,
    reference: *const Reference,
    out: *mut Output,
    u: *mut f64,
) -> HsStatus {
    // SAFETY: NULL or valid, as the caller promises.
    let (Some(c), Some(m), Some(u)) =
        (unsafe { controller.as_mut() }, unsafe { measurement.as_ref() }, unsafe { u.as_mut() })
    else {
        return HsStatus::NullPointer;
    };
    // SAFETY: as above.
    let r = unsafe { reference.as_ref() }.copied().unwrap_or(Reference::hold(m.position));
    let (next, law_out) = c.law.step(&c.state, m, &r, c.sample_period);
    let channels = &law_out.channels[..c.law.channel_count().min(MAX_CHANNELS)];
    if !law_out.u.is_finite() || channels.iter().any(|v| !v.is_finite()) {
        *u = 0.0;
        return HsStatus::NonFinite;
    }
    c.state = next;
    *u = valve_command(law_out.u);
    // SAFETY: as above.
    if let Some(o) = unsafe { out.as_mut() } {
        *o = law_out;
    }
    HsStatus::Ok
}

/// Puts `*controller` back in its law's initial state.
///
/// # Safety
/// `controller` is NULL or valid.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn hs_controller_reset(controller: *mut HsController) -> HsStatus {
    // SAFETY: NULL or valid, as the caller promises.
    let Some(c) = (unsafe { controller.as_mut() }) else {
        return HsStatus::NullPointer;
    };
    c.state = c.law.initial_state();
    HsStatus::Ok
}

/// Copies the controller's state into `*state`.
///
/// # Safety
/// Both pointers are NULL or valid.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn hs_controller_get_state(controller: *const HsController, state: *mut LawState) -> HsStatus {
    // SAFETY: NULL or valid, as the caller promises.
    let (Some(c), Some(s)) = (unsafe { controller.as_ref() }, unsafe { state.as_mut() }) else {
        return HsStatus::NullPointer;
    };
    *s = c.state;
    HsStatus::Ok
}

/// Sets the controller's state from `*state` (one taken with
/// [`hs_controller_get_state`], for a rollback or a bumpless restart).
///
/// # Safety
/// Both pointers are NULL or valid.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn hs_controller_set_state(controller: *mut HsController, state: *const LawState) -> HsStatus {
    // SAFETY: NULL or valid, as the caller promises.
    let (Some(c), Some(s)) = (unsafe { controller.as_mut() }, unsafe { state.as_ref() }) else {
        return HsStatus::NullPointer;
    };
    if s.integral.iter().chain([s.pid.integral, s.pid.derivative, s.pid.last_error].iter()).any(|v| !v.is_finite()) {
        return HsStatus::InvalidParameter;
    }
    c.state = *s;
    HsStatus::Ok
}

/// The gains `[k_{n-1}, ..., k_0]` of `prod (s - p_i)` for `count` poles
/// into `gains` (room for `count`): the design a target can redo when an
/// operator moves the poles.
///
/// # Safety
/// `poles` and `gains` are NULL or point to `count` elements.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn hs_gains_from_poles(poles: *const Pole, count: usize, gains: *mut f64) -> HsStatus {
    if poles.is_null() || gains.is_null() {
        return HsStatus::NullPointer;
    }
    if count == 0 || count > poles::MAX_ORDER {
        return HsStatus::InvalidPoles;
    }
    // SAFETY: non-NULL and `count` long, as the caller promises.
    let (p, g) = unsafe { (core::slice::from_raw_parts(poles, count), core::slice::from_raw_parts_mut(gains, count)) };
    match poles::gains_from_poles(p, g) {
        Ok(()) => HsStatus::Ok,
        Err(_) => HsStatus::InvalidPoles,
    }
}

/// One sample of a biquad: filters `x` and advances `*state`.
///
/// # Safety
/// Both pointers are valid (a NULL gives NaN).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn hs_biquad_step(
    filter: *const crate::filter::Biquad,
    state: *mut crate::filter::BiquadState,
    x: f64,
) -> f64 {
    // SAFETY: NULL or valid, as the caller promises.
    match (unsafe { filter.as_ref() }, unsafe { state.as_mut() }) {
        (Some(f), Some(s)) => f.step(s, x),
        _ => f64::NAN,
    }
}

/// Puts `*state` at rest on input `x`: the filter then outputs `x` for a
/// constant `x` (a filter of unit DC gain), without a start transient.
///
/// # Safety
/// Both pointers are NULL or valid.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn hs_biquad_settle(
    filter: *const crate::filter::Biquad,
    state: *mut crate::filter::BiquadState,
    x: f64,
) -> HsStatus {
    // SAFETY: NULL or valid, as the caller promises.
    let (Some(f), Some(s)) = (unsafe { filter.as_ref() }, unsafe { state.as_mut() }) else {
        return HsStatus::NullPointer;
    };
    *s = f.settled(x);
    HsStatus::Ok
}

/// Puts `*state` at rest at position `x` \[m\] moving at `v` \[m/s\].
///
/// # Safety
/// Both pointers are NULL or valid.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn hs_chain_settle(
    chain: *const crate::filter::ButterworthChain,
    state: *mut crate::filter::ChainState,
    x: f64,
    v: f64,
) -> HsStatus {
    // SAFETY: NULL or valid, as the caller promises.
    let (Some(c), Some(s)) = (unsafe { chain.as_ref() }, unsafe { state.as_mut() }) else {
        return HsStatus::NullPointer;
    };
    *s = c.settled(x, v);
    HsStatus::Ok
}

/// One position sample `x` \[m\] through the Butterworth chain, `dt` \[s\]
/// after the previous one: the estimated position into `*position`, the
/// velocity into `*velocity`.
///
/// # Safety
/// Every pointer is NULL or valid.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn hs_chain_step(
    chain: *const crate::filter::ButterworthChain,
    state: *mut crate::filter::ChainState,
    x: f64,
    dt: f64,
    position: *mut f64,
    velocity: *mut f64,
) -> HsStatus {
    // SAFETY: NULL or valid, as the caller promises.
    let refs = unsafe { (chain.as_ref(), state.as_mut(), position.as_mut(), velocity.as_mut()) };
    let (Some(c), Some(s), Some(p), Some(v)) = refs else {
        return HsStatus::NullPointer;
    };
    (*p, *v) = c.step(s, x, dt);
    HsStatus::Ok
}

/// One sample of the steady-state Kalman filter: corrects `state[0..3]`
/// (`x, v, a`) with the position sample `z`.
///
/// # Safety
/// `filter` is NULL or valid, `state` NULL or three doubles.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn hs_kalman_step(
    filter: *const crate::kalman::Kalman,
    state: *mut [f64; 3],
    z: f64,
) -> HsStatus {
    // SAFETY: NULL or valid, as the caller promises.
    match (unsafe { filter.as_ref() }, unsafe { state.as_mut() }) {
        (Some(k), Some(s)) => {
            k.step(s, z);
            HsStatus::Ok
        }
        _ => HsStatus::NullPointer,
    }
}

#[cfg(not(test))]
#[panic_handler]
fn panic(_: &core::panic::PanicInfo) -> ! {
    unsafe extern "C" {
        fn abort() -> !;
    }
    // SAFETY: the C library's abort takes no arguments and never returns.
    unsafe { abort() }
}
