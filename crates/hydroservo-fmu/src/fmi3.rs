//! The FMI 3.0 co-simulation C interface (`fmi3Functions.h`), over
//! `hydroservo_study::fmu::Model`, as `fmi2` does for FMI 2: an instance is
//! a `Box<Instance>`, a saved state a `Box<Snapshot>`, every call inside
//! `catch_unwind` with its error sent to the importer's `logMessage`. The
//! independent variable `time` has the value reference after the model's
//! variables. Model exchange, scheduled execution, clocks, event mode,
//! derivatives and serialised states are refused with a message.

use std::ffi::{CStr, CString, c_char, c_int, c_void};
use std::panic::{AssertUnwindSafe, catch_unwind};

use hydroservo_study::fmu::{Model, Snapshot, VarType};

use crate::resources::{load, uri_to_path};

type Status = c_int;
const OK: Status = 0;
const ERROR: Status = 3;
const FATAL: Status = 4;

type LogMessage = Option<unsafe extern "C" fn(*mut c_void, Status, *const c_char, *const c_char)>;

struct Instance {
    log: LogMessage,
    environment: *mut c_void,
    model: Model,
}

fn log(log: LogMessage, env: *mut c_void, status: Status, message: &str) {
    let Some(log) = log else { return };
    let category: &CStr = if status == OK { c"logAll" } else { c"logStatusError" };
    let text = CString::new(message.replace('\0', " ")).unwrap_or_default();
    // SAFETY: the importer's callback with two C strings.
    unsafe { log(env, status, category.as_ptr(), text.as_ptr()) };
}

/// Runs `f` on the instance `c`, logging its error and catching a panic.
fn with(c: *mut c_void, f: impl FnOnce(&mut Instance) -> Result<Status, String>) -> Status {
    if c.is_null() {
        return ERROR;
    }
    // SAFETY: `c` is an instance of `fmi3InstantiateCoSimulation`, not yet freed.
    let instance = unsafe { &mut *(c as *mut Instance) };
    match catch_unwind(AssertUnwindSafe(|| f(instance))) {
        Ok(Ok(status)) => status,
        Ok(Err(message)) => {
            log(instance.log, instance.environment, ERROR, &message);
            ERROR
        }
        Err(_) => {
            log(
                instance.log,
                instance.environment,
                FATAL,
                "internal error (a panic): the instance cannot be used further",
            );
            FATAL
        }
    }
}

unsafe fn text<'a>(s: *const c_char) -> &'a str {
    if s.is_null() { "" } else { unsafe { CStr::from_ptr(s) }.to_str().unwrap_or("") }
}

unsafe fn slice<'a, T>(p: *const T, n: usize) -> &'a [T] {
    if p.is_null() || n == 0 { &[] } else { unsafe { std::slice::from_raw_parts(p, n) } }
}

unsafe fn slice_mut<'a, T>(p: *mut T, n: usize) -> &'a mut [T] {
    if p.is_null() || n == 0 { &mut [] } else { unsafe { std::slice::from_raw_parts_mut(p, n) } }
}

/// The value of `vr` of type `kind`; `time` is the independent variable.
fn get(model: &Model, vr: u32, kind: VarType) -> Result<f64, String> {
    let i = vr as usize;
    if i == model.variables().len() && kind == VarType::Real {
        return Ok(model.time());
    }
    let v = model.variables().get(i).ok_or_else(|| format!("value reference {vr} is not a variable"))?;
    if v.kind != kind {
        return Err(format!("{} (value reference {vr}) is {:?}, not {kind:?}", v.name, v.kind));
    }
    model.get(i)
}

fn set(model: &mut Model, vr: u32, kind: VarType, value: f64) -> Result<(), String> {
    let i = vr as usize;
    if i == model.variables().len() {
        return Err("time is the independent variable: fmi3DoStep advances it".into());
    }
    let v = model.variables().get(i).ok_or_else(|| format!("value reference {vr} is not a variable"))?;
    if v.kind != kind {
        return Err(format!("{} (value reference {vr}) is {:?}, not {kind:?}", v.name, v.kind));
    }
    model.set(i, value)
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi3GetVersion() -> *const c_char {
    c"3.0".as_ptr()
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi3SetDebugLogging(
    c: *mut c_void,
    _on: bool,
    _n: usize,
    _categories: *const *const c_char,
) -> Status {
    with(c, |_| Ok(OK))
}

/// # Safety
/// The FMI 3 calling convention.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3InstantiateCoSimulation(
    _instance_name: *const c_char,
    token: *const c_char,
    resource_path: *const c_char,
    _visible: bool,
    _logging_on: bool,
    event_mode_used: bool,
    _early_return_allowed: bool,
    _required: *const u32,
    _n_required: usize,
    environment: *mut c_void,
    log_message: LogMessage,
    _intermediate_update: *const c_void,
) -> *mut c_void {
    let made = catch_unwind(AssertUnwindSafe(|| -> Result<Model, String> {
        if event_mode_used {
            return Err("eventModeUsed = true: allowed is false (hasEventMode is false)".into());
        }
        let dir = uri_to_path(unsafe { text(resource_path) })?;
        load(&dir, Some(unsafe { text(token) }))
    }));
    match made {
        Ok(Ok(model)) => Box::into_raw(Box::new(Instance { log: log_message, environment, model })) as *mut c_void,
        Ok(Err(message)) => {
            log(log_message, environment, ERROR, &message);
            std::ptr::null_mut()
        }
        Err(_) => {
            log(log_message, environment, FATAL, "internal error (a panic) while instantiating");
            std::ptr::null_mut()
        }
    }
}

/// # Safety
/// The FMI 3 calling convention.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3InstantiateModelExchange(
    _name: *const c_char,
    _token: *const c_char,
    _resource_path: *const c_char,
    _visible: bool,
    _logging_on: bool,
    environment: *mut c_void,
    log_message: LogMessage,
) -> *mut c_void {
    log(log_message, environment, ERROR, "this FMU is for co-simulation only: use fmi3InstantiateCoSimulation");
    std::ptr::null_mut()
}

/// # Safety
/// The FMI 3 calling convention.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3InstantiateScheduledExecution(
    _name: *const c_char,
    _token: *const c_char,
    _resource_path: *const c_char,
    _visible: bool,
    _logging_on: bool,
    environment: *mut c_void,
    log_message: LogMessage,
    _clock_update: *const c_void,
    _lock: *const c_void,
    _unlock: *const c_void,
) -> *mut c_void {
    log(log_message, environment, ERROR, "this FMU is for co-simulation only: use fmi3InstantiateCoSimulation");
    std::ptr::null_mut()
}

/// # Safety
/// `c` from `fmi3InstantiateCoSimulation`, not used after.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3FreeInstance(c: *mut c_void) {
    if !c.is_null() {
        let _ = catch_unwind(|| drop(unsafe { Box::from_raw(c as *mut Instance) }));
    }
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi3EnterInitializationMode(
    c: *mut c_void,
    _tolerance_defined: bool,
    _tolerance: f64,
    start_time: f64,
    _stop_time_defined: bool,
    _stop_time: f64,
) -> Status {
    with(c, |_| {
        if start_time != 0.0 {
            return Err(format!("startTime = {start_time} s: allowed is 0 (the scenario starts at t = 0)"));
        }
        Ok(OK)
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi3ExitInitializationMode(c: *mut c_void) -> Status {
    with(c, |i| i.model.initialise().map(|()| OK))
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi3EnterStepMode(c: *mut c_void) -> Status {
    with(c, |_| Ok(OK))
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi3Terminate(c: *mut c_void) -> Status {
    with(c, |_| Ok(OK))
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi3Reset(c: *mut c_void) -> Status {
    with(c, |i| i.model.reset().map(|()| OK))
}

/// `fmi3Get<T>` and `fmi3Set<T>` of a type the model holds as `f64`.
macro_rules! get_set {
    ($get:ident, $set:ident, $t:ty, $kind:expr, $from:expr, $to:expr) => {
        /// # Safety
        /// `vr` holds `nvr` elements and `value` `n`.
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $get(c: *mut c_void, vr: *const u32, nvr: usize, value: *mut $t, n: usize) -> Status {
            let (vr, value) = unsafe { (slice(vr, nvr), slice_mut(value, n)) };
            with(c, |i| {
                if vr.len() != value.len() {
                    return Err(format!(
                        "{} value references, {} values: arrays are not variables here",
                        vr.len(),
                        value.len()
                    ));
                }
                for (r, v) in vr.iter().zip(value.iter_mut()) {
                    *v = $to(get(&i.model, *r, $kind)?);
                }
                Ok(OK)
            })
        }

        /// # Safety
        /// `vr` holds `nvr` elements and `value` `n`.
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $set(
            c: *mut c_void,
            vr: *const u32,
            nvr: usize,
            value: *const $t,
            n: usize,
        ) -> Status {
            let (vr, value) = unsafe { (slice(vr, nvr), slice(value, n)) };
            with(c, |i| {
                if vr.len() != value.len() {
                    return Err(format!(
                        "{} value references, {} values: arrays are not variables here",
                        vr.len(),
                        value.len()
                    ));
                }
                for (r, v) in vr.iter().zip(value) {
                    set(&mut i.model, *r, $kind, $from(*v))?;
                }
                Ok(OK)
            })
        }
    };
}

get_set!(fmi3GetFloat64, fmi3SetFloat64, f64, VarType::Real, |v: f64| v, |v: f64| v);
get_set!(fmi3GetInt32, fmi3SetInt32, i32, VarType::Integer, f64::from, |v: f64| v as i32);
get_set!(fmi3GetBoolean, fmi3SetBoolean, bool, VarType::Boolean, |v: bool| f64::from(u8::from(v)), |v: f64| v != 0.0);

/// `fmi3Get<T>` and `fmi3Set<T>` of a type no variable has: fine for no
/// value reference, an error for any.
macro_rules! no_variable {
    ($get:ident, $set:ident, $t:ty, $name:literal) => {
        #[unsafe(no_mangle)]
        pub extern "C" fn $get(c: *mut c_void, _vr: *const u32, nvr: usize, _value: *mut $t, _n: usize) -> Status {
            with(c, |_| if nvr == 0 { Ok(OK) } else { Err(concat!("the FMU has no ", $name, " variable").into()) })
        }

        #[unsafe(no_mangle)]
        pub extern "C" fn $set(c: *mut c_void, _vr: *const u32, nvr: usize, _value: *const $t, _n: usize) -> Status {
            with(c, |_| if nvr == 0 { Ok(OK) } else { Err(concat!("the FMU has no ", $name, " variable").into()) })
        }
    };
}

no_variable!(fmi3GetFloat32, fmi3SetFloat32, f32, "Float32");
no_variable!(fmi3GetInt8, fmi3SetInt8, i8, "Int8");
no_variable!(fmi3GetUInt8, fmi3SetUInt8, u8, "UInt8");
no_variable!(fmi3GetInt16, fmi3SetInt16, i16, "Int16");
no_variable!(fmi3GetUInt16, fmi3SetUInt16, u16, "UInt16");
no_variable!(fmi3GetUInt32, fmi3SetUInt32, u32, "UInt32");
no_variable!(fmi3GetInt64, fmi3SetInt64, i64, "Int64");
no_variable!(fmi3GetUInt64, fmi3SetUInt64, u64, "UInt64");
no_variable!(fmi3GetString, fmi3SetString, *const c_char, "String");

#[unsafe(no_mangle)]
pub extern "C" fn fmi3GetBinary(
    c: *mut c_void,
    _vr: *const u32,
    nvr: usize,
    _sizes: *mut usize,
    _v: *mut *const u8,
    _n: usize,
) -> Status {
    with(c, |_| if nvr == 0 { Ok(OK) } else { Err("the FMU has no Binary variable".into()) })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi3SetBinary(
    c: *mut c_void,
    _vr: *const u32,
    nvr: usize,
    _sizes: *const usize,
    _v: *const *const u8,
    _n: usize,
) -> Status {
    with(c, |_| if nvr == 0 { Ok(OK) } else { Err("the FMU has no Binary variable".into()) })
}

/// # Safety
/// `state` points to null or one of this FMU's states.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetFMUState(c: *mut c_void, state: *mut *mut c_void) -> Status {
    with(c, |i| {
        if state.is_null() {
            return Err("fmi3GetFMUState: FMUState is null".into());
        }
        let snapshot = i.model.snapshot()?;
        // SAFETY: `*state` is null or a snapshot this FMU made.
        unsafe {
            if (*state).is_null() {
                *state = Box::into_raw(Box::new(snapshot)) as *mut c_void;
            } else {
                *(*state as *mut Snapshot) = snapshot;
            }
        }
        Ok(OK)
    })
}

/// # Safety
/// `state` is one of this FMU's states.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetFMUState(c: *mut c_void, state: *mut c_void) -> Status {
    with(c, |i| {
        if state.is_null() {
            return Err("fmi3SetFMUState: FMUState is null".into());
        }
        // SAFETY: a snapshot this FMU made.
        i.model.restore(unsafe { &*(state as *const Snapshot) }).map(|()| OK)
    })
}

/// # Safety
/// `state` points to null or one of this FMU's states.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3FreeFMUState(c: *mut c_void, state: *mut *mut c_void) -> Status {
    with(c, |_| {
        if !state.is_null() && unsafe { !(*state).is_null() } {
            // SAFETY: a snapshot this FMU made, freed once.
            unsafe {
                drop(Box::from_raw(*state as *mut Snapshot));
                *state = std::ptr::null_mut();
            }
        }
        Ok(OK)
    })
}

/// # Safety
/// The FMI 3 calling convention; `last_successful_time` and the flags may be null.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3DoStep(
    c: *mut c_void,
    t: f64,
    h: f64,
    _no_set_state_prior: bool,
    event_handling_needed: *mut bool,
    terminate_simulation: *mut bool,
    early_return: *mut bool,
    last_successful_time: *mut f64,
) -> Status {
    with(c, |i| {
        let result = i.model.step(t, h);
        // SAFETY: the importer's flags and time, where given.
        unsafe {
            for flag in [event_handling_needed, terminate_simulation, early_return] {
                if !flag.is_null() {
                    *flag = false;
                }
            }
            if !last_successful_time.is_null() {
                *last_successful_time = i.model.time();
            }
        }
        result.map(|()| OK)
    })
}

/// The functions of FMI 3 this FMU does not provide: each logs why and
/// returns `fmi3Error`.
macro_rules! refused {
    ($($name:ident($($arg:ident: $t:ty),*) => $why:literal;)*) => {$(
        #[unsafe(no_mangle)]
        pub extern "C" fn $name(c: *mut c_void $(, $arg: $t)*) -> Status {
            $(let _ = $arg;)*
            with(c, |_| Err(concat!(stringify!($name), ": ", $why).into()))
        }
    )*};
}

refused! {
    fmi3EnterEventMode() => "hasEventMode is false";
    fmi3EvaluateDiscreteStates() => "providesEvaluateDiscreteStates is false";
    fmi3UpdateDiscreteStates(a: *mut bool, b: *mut bool, d: *mut bool, e: *mut bool, f: *mut bool, g: *mut f64) => "hasEventMode is false";
    fmi3EnterConfigurationMode() => "the FMU has no structural parameter";
    fmi3ExitConfigurationMode() => "the FMU has no structural parameter";
    fmi3GetClock(vr: *const u32, n: usize, v: *mut bool) => "the FMU has no clock";
    fmi3SetClock(vr: *const u32, n: usize, v: *const bool) => "the FMU has no clock";
    fmi3GetIntervalDecimal(vr: *const u32, n: usize, v: *mut f64, q: *mut c_int) => "the FMU has no clock";
    fmi3GetIntervalFraction(vr: *const u32, n: usize, v: *mut u64, r: *mut u64, q: *mut c_int) => "the FMU has no clock";
    fmi3GetShiftDecimal(vr: *const u32, n: usize, v: *mut f64) => "the FMU has no clock";
    fmi3GetShiftFraction(vr: *const u32, n: usize, v: *mut u64, r: *mut u64) => "the FMU has no clock";
    fmi3SetIntervalDecimal(vr: *const u32, n: usize, v: *const f64) => "the FMU has no clock";
    fmi3SetIntervalFraction(vr: *const u32, n: usize, v: *const u64, r: *const u64) => "the FMU has no clock";
    fmi3SetShiftDecimal(vr: *const u32, n: usize, v: *const f64) => "the FMU has no clock";
    fmi3SetShiftFraction(vr: *const u32, n: usize, v: *const u64, r: *const u64) => "the FMU has no clock";
    fmi3ActivateModelPartition(vr: u32, t: f64) => "the FMU is for co-simulation only";
    fmi3GetNumberOfVariableDependencies(vr: u32, n: *mut usize) => "dependencies are those of modelDescription.xml";
    fmi3GetVariableDependencies(vr: u32, a: *mut usize, b: *mut u32, d: *mut usize, e: *mut c_int, n: usize) => "dependencies are those of modelDescription.xml";
    fmi3SerializedFMUStateSize(s: *mut c_void, n: *mut usize) => "canSerializeFMUState is false: use fmi3GetFMUState and fmi3SetFMUState";
    fmi3SerializeFMUState(s: *mut c_void, b: *mut u8, n: usize) => "canSerializeFMUState is false: use fmi3GetFMUState and fmi3SetFMUState";
    fmi3DeserializeFMUState(b: *const u8, n: usize, s: *mut *mut c_void) => "canSerializeFMUState is false: use fmi3GetFMUState and fmi3SetFMUState";
    fmi3GetDirectionalDerivative(u: *const u32, nu: usize, k: *const u32, nk: usize, s: *const f64, ns: usize, o: *mut f64, no: usize) => "providesDirectionalDerivatives is false";
    fmi3GetAdjointDerivative(u: *const u32, nu: usize, k: *const u32, nk: usize, s: *const f64, ns: usize, o: *mut f64, no: usize) => "providesAdjointDerivatives is false";
    fmi3GetOutputDerivatives(vr: *const u32, n: usize, o: *const i32, v: *mut f64, nv: usize) => "maxOutputDerivativeOrder is 0";
    fmi3EnterContinuousTimeMode() => "the FMU is for co-simulation only";
    fmi3CompletedIntegratorStep(a: bool, b: *mut bool, d: *mut bool) => "the FMU is for co-simulation only";
    fmi3SetTime(t: f64) => "the FMU is for co-simulation only: fmi3DoStep advances time";
    fmi3SetContinuousStates(x: *const f64, n: usize) => "the FMU is for co-simulation only";
    fmi3GetContinuousStateDerivatives(x: *mut f64, n: usize) => "the FMU is for co-simulation only";
    fmi3GetEventIndicators(x: *mut f64, n: usize) => "the FMU is for co-simulation only";
    fmi3GetContinuousStates(x: *mut f64, n: usize) => "the FMU is for co-simulation only";
    fmi3GetNominalsOfContinuousStates(x: *mut f64, n: usize) => "the FMU is for co-simulation only";
    fmi3GetNumberOfEventIndicators(n: *mut usize) => "the FMU is for co-simulation only";
    fmi3GetNumberOfContinuousStates(n: *mut usize) => "the FMU is for co-simulation only";
}
