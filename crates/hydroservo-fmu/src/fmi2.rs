//! The FMI 2.0 co-simulation C interface (`fmi2Functions.h`), over
//! `hydroservo_study::fmu::Model`. The few C types are declared here: an
//! instance is a `Box<Instance>` behind `fmi2Component`, a saved state a
//! `Box<Snapshot>` behind `fmi2FMUstate`. Every function runs inside
//! `catch_unwind`, so that no panic crosses into the importer (one becomes
//! `fmi2Fatal`), and every error reaches the importer's logger with its
//! message. Model exchange, directional derivatives and serialised states
//! are refused with a message.

use std::ffi::{CStr, CString, c_char, c_int, c_void};
use std::panic::{AssertUnwindSafe, catch_unwind};

use hydroservo_study::fmu::{Model, Snapshot, VarType};

use crate::resources::{load, uri_to_path};

type Fmi2Status = c_int;
const OK: Fmi2Status = 0;
const ERROR: Fmi2Status = 3;
const FATAL: Fmi2Status = 4;
const DISCARD: Fmi2Status = 2;
const CO_SIMULATION: c_int = 1;
const LAST_SUCCESSFUL_TIME: c_int = 2;

type Logger = Option<unsafe extern "C" fn(*mut c_void, *const c_char, Fmi2Status, *const c_char, *const c_char, ...)>;

/// `fmi2CallbackFunctions`.
#[repr(C)]
pub struct CallbackFunctions {
    logger: Logger,
    allocate_memory: Option<unsafe extern "C" fn(usize, usize) -> *mut c_void>,
    free_memory: Option<unsafe extern "C" fn(*mut c_void)>,
    step_finished: Option<unsafe extern "C" fn(*mut c_void, Fmi2Status)>,
    component_environment: *mut c_void,
}

/// One FMU instance.
struct Instance {
    name: CString,
    logger: Logger,
    environment: *mut c_void,
    model: Model,
}

impl Instance {
    fn log(&self, status: Fmi2Status, message: &str) {
        log(self.logger, self.environment, &self.name, status, message);
    }
}

fn log(logger: Logger, env: *mut c_void, name: &CStr, status: Fmi2Status, message: &str) {
    let Some(logger) = logger else { return };
    let category: &CStr = if status == OK { c"logAll" } else { c"logStatusError" };
    let text = CString::new(message.replace('\0', " ")).unwrap_or_default();
    // SAFETY: the importer's logger, with a "%s" format and one C string.
    unsafe { logger(env, name.as_ptr(), status, category.as_ptr(), c"%s".as_ptr(), text.as_ptr()) };
}

/// Runs `f` on the instance `c`, logging its error and catching a panic.
fn with(c: *mut c_void, f: impl FnOnce(&mut Instance) -> Result<Fmi2Status, String>) -> Fmi2Status {
    if c.is_null() {
        return ERROR;
    }
    // SAFETY: `c` is an instance of `fmi2Instantiate`, not yet freed.
    let instance = unsafe { &mut *(c as *mut Instance) };
    match catch_unwind(AssertUnwindSafe(|| f(instance))) {
        Ok(Ok(status)) => status,
        Ok(Err(message)) => {
            instance.log(ERROR, &message);
            ERROR
        }
        Err(_) => {
            instance.log(FATAL, "internal error (a panic): the instance cannot be used further");
            FATAL
        }
    }
}

/// A C string argument, `""` for null.
unsafe fn text<'a>(s: *const c_char) -> &'a str {
    if s.is_null() { "" } else { unsafe { CStr::from_ptr(s) }.to_str().unwrap_or("") }
}

/// The `n` elements at `p` (none for null or 0).
unsafe fn slice<'a, T>(p: *const T, n: usize) -> &'a [T] {
    if p.is_null() || n == 0 { &[] } else { unsafe { std::slice::from_raw_parts(p, n) } }
}

unsafe fn slice_mut<'a, T>(p: *mut T, n: usize) -> &'a mut [T] {
    if p.is_null() || n == 0 { &mut [] } else { unsafe { std::slice::from_raw_parts_mut(p, n) } }
}

fn check_type(model: &Model, vr: u32, kind: VarType) -> Result<usize, String> {
    let i = vr as usize;
    let v = model.variables().get(i).ok_or_else(|| format!("value reference {vr} is not a variable"))?;
    if v.kind != kind {
        return Err(format!("{} (value reference {vr}) is {:?}, not {kind:?}", v.name, v.kind));
    }
    Ok(i)
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
    c"default".as_ptr()
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetVersion() -> *const c_char {
    c"2.0".as_ptr()
}

/// # Safety
/// The FMI 2 calling convention.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2Instantiate(
    instance_name: *const c_char,
    fmu_type: c_int,
    guid: *const c_char,
    resource_location: *const c_char,
    functions: *const CallbackFunctions,
    _visible: c_int,
    _logging_on: c_int,
) -> *mut c_void {
    let (logger, env) = if functions.is_null() {
        (None, std::ptr::null_mut())
    } else {
        // SAFETY: the importer's callbacks, valid for the instance's life.
        let f = unsafe { &*functions };
        (f.logger, f.component_environment)
    };
    let name = CString::new(unsafe { text(instance_name) }).unwrap_or_default();
    let made = catch_unwind(AssertUnwindSafe(|| -> Result<Model, String> {
        if fmu_type != CO_SIMULATION {
            return Err(format!("fmuType = {fmu_type}: allowed is fmi2CoSimulation ({CO_SIMULATION})"));
        }
        let dir = uri_to_path(unsafe { text(resource_location) })?;
        load(&dir, Some(unsafe { text(guid) }))
    }));
    match made {
        Ok(Ok(model)) => Box::into_raw(Box::new(Instance { name, logger, environment: env, model })) as *mut c_void,
        Ok(Err(message)) => {
            log(logger, env, &name, ERROR, &message);
            std::ptr::null_mut()
        }
        Err(_) => {
            log(logger, env, &name, FATAL, "internal error (a panic) while instantiating");
            std::ptr::null_mut()
        }
    }
}

/// # Safety
/// `c` from `fmi2Instantiate`, not used after.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2FreeInstance(c: *mut c_void) {
    if !c.is_null() {
        let _ = catch_unwind(|| drop(unsafe { Box::from_raw(c as *mut Instance) }));
    }
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2SetDebugLogging(
    c: *mut c_void,
    _on: c_int,
    _n: usize,
    _categories: *const *const c_char,
) -> Fmi2Status {
    with(c, |_| Ok(OK))
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2SetupExperiment(
    c: *mut c_void,
    _tolerance_defined: c_int,
    _tolerance: f64,
    start_time: f64,
    _stop_time_defined: c_int,
    _stop_time: f64,
) -> Fmi2Status {
    with(c, |_| {
        if start_time != 0.0 {
            return Err(format!("startTime = {start_time} s: allowed is 0 (the scenario starts at t = 0)"));
        }
        Ok(OK)
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2EnterInitializationMode(c: *mut c_void) -> Fmi2Status {
    with(c, |_| Ok(OK))
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2ExitInitializationMode(c: *mut c_void) -> Fmi2Status {
    with(c, |i| i.model.initialise().map(|()| OK))
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2Terminate(c: *mut c_void) -> Fmi2Status {
    with(c, |_| Ok(OK))
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2Reset(c: *mut c_void) -> Fmi2Status {
    with(c, |i| i.model.reset().map(|()| OK))
}

/// # Safety
/// `vr` and `value` hold `n` elements.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetReal(c: *mut c_void, vr: *const u32, n: usize, value: *mut f64) -> Fmi2Status {
    let (vr, value) = unsafe { (slice(vr, n), slice_mut(value, n)) };
    with(c, |i| {
        for (r, v) in vr.iter().zip(value.iter_mut()) {
            *v = i.model.get(check_type(&i.model, *r, VarType::Real)?)?;
        }
        Ok(OK)
    })
}

/// # Safety
/// `vr` and `value` hold `n` elements.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetInteger(c: *mut c_void, vr: *const u32, n: usize, value: *mut c_int) -> Fmi2Status {
    let (vr, value) = unsafe { (slice(vr, n), slice_mut(value, n)) };
    with(c, |i| {
        for (r, v) in vr.iter().zip(value.iter_mut()) {
            *v = i.model.get(check_type(&i.model, *r, VarType::Integer)?)? as c_int;
        }
        Ok(OK)
    })
}

/// # Safety
/// `vr` and `value` hold `n` elements.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetBoolean(c: *mut c_void, vr: *const u32, n: usize, value: *mut c_int) -> Fmi2Status {
    let (vr, value) = unsafe { (slice(vr, n), slice_mut(value, n)) };
    with(c, |i| {
        for (r, v) in vr.iter().zip(value.iter_mut()) {
            *v = c_int::from(i.model.get(check_type(&i.model, *r, VarType::Boolean)?)? != 0.0);
        }
        Ok(OK)
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetString(c: *mut c_void, _vr: *const u32, n: usize, _value: *mut *const c_char) -> Fmi2Status {
    with(c, |_| if n == 0 { Ok(OK) } else { Err("the FMU has no String variable".into()) })
}

/// # Safety
/// `vr` and `value` hold `n` elements.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetReal(c: *mut c_void, vr: *const u32, n: usize, value: *const f64) -> Fmi2Status {
    let (vr, value) = unsafe { (slice(vr, n), slice(value, n)) };
    with(c, |i| {
        for (r, v) in vr.iter().zip(value) {
            let k = check_type(&i.model, *r, VarType::Real)?;
            i.model.set(k, *v)?;
        }
        Ok(OK)
    })
}

/// # Safety
/// `vr` and `value` hold `n` elements.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetInteger(c: *mut c_void, vr: *const u32, n: usize, value: *const c_int) -> Fmi2Status {
    let (vr, value) = unsafe { (slice(vr, n), slice(value, n)) };
    with(c, |i| {
        for (r, v) in vr.iter().zip(value) {
            let k = check_type(&i.model, *r, VarType::Integer)?;
            i.model.set(k, f64::from(*v))?;
        }
        Ok(OK)
    })
}

/// # Safety
/// `vr` and `value` hold `n` elements.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetBoolean(c: *mut c_void, vr: *const u32, n: usize, value: *const c_int) -> Fmi2Status {
    let (vr, value) = unsafe { (slice(vr, n), slice(value, n)) };
    with(c, |i| {
        for (r, v) in vr.iter().zip(value) {
            let k = check_type(&i.model, *r, VarType::Boolean)?;
            i.model.set(k, f64::from(u8::from(*v != 0)))?;
        }
        Ok(OK)
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2SetString(c: *mut c_void, _vr: *const u32, n: usize, _value: *const *const c_char) -> Fmi2Status {
    with(c, |_| if n == 0 { Ok(OK) } else { Err("the FMU has no String variable".into()) })
}

/// # Safety
/// `state` points to an `fmi2FMUstate`, null or one of this FMU's.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetFMUstate(c: *mut c_void, state: *mut *mut c_void) -> Fmi2Status {
    with(c, |i| {
        if state.is_null() {
            return Err("fmi2GetFMUstate: FMUstate is null".into());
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
pub unsafe extern "C" fn fmi2SetFMUstate(c: *mut c_void, state: *mut c_void) -> Fmi2Status {
    with(c, |i| {
        if state.is_null() {
            return Err("fmi2SetFMUstate: FMUstate is null".into());
        }
        // SAFETY: a snapshot this FMU made.
        i.model.restore(unsafe { &*(state as *const Snapshot) }).map(|()| OK)
    })
}

/// # Safety
/// `state` points to null or one of this FMU's states.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2FreeFMUstate(c: *mut c_void, state: *mut *mut c_void) -> Fmi2Status {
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

const NO_SERIALISATION: &str = "canSerializeFMUstate is false: use fmi2GetFMUstate and fmi2SetFMUstate";

#[unsafe(no_mangle)]
pub extern "C" fn fmi2SerializedFMUstateSize(c: *mut c_void, _state: *mut c_void, _size: *mut usize) -> Fmi2Status {
    with(c, |_| Err(NO_SERIALISATION.into()))
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2SerializeFMUstate(c: *mut c_void, _s: *mut c_void, _b: *mut c_char, _n: usize) -> Fmi2Status {
    with(c, |_| Err(NO_SERIALISATION.into()))
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2DeSerializeFMUstate(
    c: *mut c_void,
    _b: *const c_char,
    _n: usize,
    _s: *mut *mut c_void,
) -> Fmi2Status {
    with(c, |_| Err(NO_SERIALISATION.into()))
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetDirectionalDerivative(
    c: *mut c_void,
    _unknown: *const u32,
    _n_unknown: usize,
    _known: *const u32,
    _n_known: usize,
    _dv_known: *const f64,
    _dv_unknown: *mut f64,
) -> Fmi2Status {
    with(c, |_| Err("providesDirectionalDerivative is false".into()))
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2SetRealInputDerivatives(
    c: *mut c_void,
    _vr: *const u32,
    _n: usize,
    _order: *const c_int,
    _value: *const f64,
) -> Fmi2Status {
    with(c, |_| Err("canInterpolateInputs is false: inputs are held over a communication step".into()))
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetRealOutputDerivatives(
    c: *mut c_void,
    _vr: *const u32,
    _n: usize,
    _order: *const c_int,
    _value: *mut f64,
) -> Fmi2Status {
    with(c, |_| Err("maxOutputDerivativeOrder is 0".into()))
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2DoStep(c: *mut c_void, t: f64, h: f64, _no_set_state_prior: c_int) -> Fmi2Status {
    with(c, |i| i.model.step(t, h).map(|()| OK))
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2CancelStep(c: *mut c_void) -> Fmi2Status {
    with(c, |_| Err("fmi2DoStep never returns fmi2Pending: no step to cancel".into()))
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetStatus(c: *mut c_void, _kind: c_int, _value: *mut Fmi2Status) -> Fmi2Status {
    with(c, |_| Ok(DISCARD))
}

/// # Safety
/// `value` points to a double.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetRealStatus(c: *mut c_void, kind: c_int, value: *mut f64) -> Fmi2Status {
    with(c, |i| {
        if kind == LAST_SUCCESSFUL_TIME && !value.is_null() {
            // SAFETY: the importer's double.
            unsafe { *value = i.model.time() };
            Ok(OK)
        } else {
            Ok(DISCARD)
        }
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetIntegerStatus(c: *mut c_void, _kind: c_int, _value: *mut c_int) -> Fmi2Status {
    with(c, |_| Ok(DISCARD))
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetBooleanStatus(c: *mut c_void, _kind: c_int, _value: *mut c_int) -> Fmi2Status {
    with(c, |_| Ok(DISCARD))
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetStringStatus(c: *mut c_void, _kind: c_int, _value: *mut *const c_char) -> Fmi2Status {
    with(c, |_| Ok(DISCARD))
}
