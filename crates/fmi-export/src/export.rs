//! The C boundary: the only `unsafe extern "C"` code in the project. [`export_fmu!`](crate::export_fmu)
//! emits the 44 FMI 2.0 functions (common, co-simulation and model exchange); each is a thin call into a generic helper here, which checks pointers,
//! converts arguments, runs the safe [`Instance`] method inside `catch_unwind`, and maps the status.

use std::ffi::{c_char, CStr, CString};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::PathBuf;

pub use fmi2_sys as sys;
use sys::{
    fmi2Boolean, fmi2Byte, fmi2CallbackFunctions, fmi2Component, fmi2EventInfo, fmi2FMUstate, fmi2Integer, fmi2Real,
    fmi2Status, fmi2StatusKind, fmi2String, fmi2Type, fmi2ValueReference,
};

use super::instance::{states::*, Instance, Interface, LogFn, Snapshot, Status, Version};
use super::variables::{Value, VarType};
use super::Model;

pub const OK: fmi2Status = sys::fmi2OK;
pub const ERROR: fmi2Status = sys::fmi2Error;

pub(crate) fn code(status: Status) -> fmi2Status {
    match status {
        Status::Ok => sys::fmi2OK,
        Status::Warning => sys::fmi2Warning,
        Status::Discard => sys::fmi2Discard,
        Status::Error => sys::fmi2Error,
        Status::Fatal => sys::fmi2Fatal,
    }
}

pub(crate) fn panic_text(payload: &(dyn std::any::Any + Send)) -> String {
    payload
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown panic".into())
}

/// Turns a `file:` URI (`file:///abs`, `file:/abs`, `file://localhost/abs`, percent-encoded) into a path.
pub fn resource_dir(uri: &str) -> Option<PathBuf> {
    let rest = uri.strip_prefix("file:")?;
    let path = if let Some(r) = rest.strip_prefix("//") {
        // An authority: empty or localhost.
        let slash = r.find('/')?;
        let host = &r[..slash];
        if !(host.is_empty() || host.eq_ignore_ascii_case("localhost")) {
            return None;
        }
        &r[slash..]
    } else {
        rest
    };
    if !path.starts_with('/') {
        return None;
    }
    let bytes = path.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' && i + 2 < bytes.len() {
            let hex = std::str::from_utf8(&bytes[i + 1..i + 3]).ok()?;
            out.push(u8::from_str_radix(hex, 16).ok()?);
            i += 3;
        } else {
            out.push(bytes[i]);
            i += 1;
        }
    }
    Some(PathBuf::from(String::from_utf8(out).ok()?))
}

pub(crate) unsafe fn c_str<'a>(p: fmi2String) -> Option<&'a str> {
    if p.is_null() {
        None
    } else {
        // SAFETY: the caller passes a NUL-terminated string (FMI 2.0, section 2.1.2).
        unsafe { CStr::from_ptr(p) }.to_str().ok()
    }
}

/// Runs `body` on the instance behind `c` if `function` is allowed in its state; no panic escapes.
pub(crate) unsafe fn guard<M: Model>(
    c: fmi2Component,
    function: &str,
    mask: State,
    body: impl FnOnce(&mut Instance<M>) -> Status,
) -> fmi2Status {
    if c.is_null() {
        return ERROR;
    }
    // SAFETY: `c` was returned by `instantiate::<M>` and not yet freed (the master's obligation).
    let instance = unsafe { &mut *(c as *mut Instance<M>) };
    let result = catch_unwind(AssertUnwindSafe(|| {
        if !instance.allowed(function, mask) {
            return Status::Error;
        }
        body(instance)
    }));
    match result {
        Ok(status) => code(status),
        Err(payload) => {
            let message = format!("internal error (please report): {}", panic_text(&*payload));
            let _ = catch_unwind(AssertUnwindSafe(|| instance.fail(function, &message)));
            ERROR
        }
    }
}

/// `nvr` elements at `p`, or `None` when `p` is NULL with `nvr > 0`.
pub(crate) unsafe fn slice<'a, T>(p: *const T, n: usize) -> Option<&'a [T]> {
    if n == 0 {
        Some(&[])
    } else if p.is_null() {
        None
    } else {
        // SAFETY: the master passes arrays of `n` elements.
        Some(unsafe { std::slice::from_raw_parts(p, n) })
    }
}

pub(crate) unsafe fn slice_mut<'a, T>(p: *mut T, n: usize) -> Option<&'a mut [T]> {
    if n == 0 {
        Some(&mut [])
    } else if p.is_null() {
        None
    } else {
        // SAFETY: as for `slice`.
        Some(unsafe { std::slice::from_raw_parts_mut(p, n) })
    }
}

pub(crate) fn null_arrays(instance: &mut Instance<impl Model>, function: &str, nvr: usize) -> Status {
    instance.fail(function, &format!("nvr = {nvr} but the value-reference or value array is NULL"))
}

pub fn types_platform() -> *const c_char {
    c"default".as_ptr()
}

pub fn version() -> *const c_char {
    c"2.0".as_ptr()
}

/// # Safety
/// The arguments of `fmi2Instantiate`.
pub unsafe fn instantiate<M: Model>(
    instance_name: fmi2String,
    fmu_type: fmi2Type,
    guid: fmi2String,
    resource_location: fmi2String,
    functions: *const fmi2CallbackFunctions,
    _visible: fmi2Boolean,
    logging_on: fmi2Boolean,
) -> fmi2Component {
    catch_unwind(AssertUnwindSafe(|| {
        if functions.is_null() {
            return std::ptr::null_mut();
        }
        // SAFETY: non-NULL, and valid for the duration of this call; it is copied, not kept.
        let callbacks = unsafe { *functions };
        let Some(logger) = callbacks.logger else { return std::ptr::null_mut() };
        let env = callbacks.componentEnvironment;
        let name = unsafe { c_str(instance_name) }.unwrap_or("").to_owned();
        let name_c = CString::new(name.clone()).unwrap_or_default();
        let log: LogFn = Box::new(move |status: Status, category: &str, message: &str| {
            let category = CString::new(category).unwrap_or_default();
            let message = CString::new(message.replace('\0', " ")).unwrap_or_default();
            // SAFETY: the master's logger, called with printf format "%s" so '%' in messages is harmless.
            unsafe { logger(env, name_c.as_ptr(), code(status), category.as_ptr(), c"%s".as_ptr(), message.as_ptr()) }
        });
        let refuse = |message: String| {
            log(Status::Error, "logStatusError", &format!("fmi2Instantiate: {message}"));
            std::ptr::null_mut()
        };
        if name.is_empty() {
            return refuse("instanceName is NULL or empty".into());
        }
        let resources = match unsafe { c_str(resource_location) } {
            None => None,
            Some(uri) => {
                let dir = resource_dir(uri);
                if dir.is_none() {
                    log(
                        Status::Warning,
                        "logStatusWarning",
                        &format!("fmi2Instantiate: ignoring resource location {uri}: not a file: URI"),
                    );
                }
                dir
            }
        };
        if let Err(why) = M::configure(resources.as_deref()) {
            return refuse(why);
        }
        let definition = super::Definition::<M>::shared();
        if let Some(why) = definition.fmi2_refusal() {
            return refuse(why);
        }
        match unsafe { c_str(guid) } {
            Some(g) if g == definition.guid() => {}
            Some(g) => {
                return refuse(format!(
                    "GUID {g} does not match this FMU's {} (modelDescription.xml and binary differ)",
                    definition.guid()
                ))
            }
            None => return refuse("fmuGUID is NULL".into()),
        }
        let interface = match fmu_type {
            sys::fmi2ModelExchange => Interface::ModelExchange,
            sys::fmi2CoSimulation => Interface::CoSimulation,
            other => {
                return refuse(format!("fmuType = {other} is neither fmi2ModelExchange (0) nor fmi2CoSimulation (1)"))
            }
        };
        let instance = Instance::<M>::new(definition, &name, interface, Version::Fmi2, logging_on != 0, resources, log);
        Box::into_raw(Box::new(instance)) as fmi2Component
    }))
    .unwrap_or(std::ptr::null_mut())
}

/// # Safety
/// `c` from `instantiate::<M>`, or NULL.
pub unsafe fn free_instance<M: Model>(c: fmi2Component) {
    if !c.is_null() {
        // SAFETY: created by Box::into_raw in `instantiate::<M>`.
        let _ = catch_unwind(AssertUnwindSafe(|| drop(unsafe { Box::from_raw(c as *mut Instance<M>) })));
    }
}

/// # Safety
/// The arguments of `fmi2SetDebugLogging`.
pub unsafe fn set_debug_logging<M: Model>(
    c: fmi2Component,
    on: fmi2Boolean,
    n: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    unsafe {
        guard::<M>(c, "fmi2SetDebugLogging", ANY_BUT_FATAL, |inst| {
            let Some(ptrs) = slice(categories, n) else { return null_arrays(inst, "fmi2SetDebugLogging", n) };
            let names: Vec<&str> = ptrs.iter().map(|&p| c_str(p).unwrap_or("")).collect();
            inst.set_debug_logging(on != 0, &names)
        })
    }
}

/// # Safety
/// `c` from `instantiate::<M>`.
pub unsafe fn setup_experiment<M: Model>(
    c: fmi2Component,
    _tol_defined: fmi2Boolean,
    _tol: fmi2Real,
    start: fmi2Real,
    stop_defined: fmi2Boolean,
    stop: fmi2Real,
) -> fmi2Status {
    unsafe {
        guard::<M>(c, "fmi2SetupExperiment", INSTANTIATED, |i| {
            i.setup_experiment(start, (stop_defined != 0).then_some(stop))
        })
    }
}

/// # Safety
/// `c` from `instantiate::<M>`.
pub unsafe fn enter_initialization_mode<M: Model>(c: fmi2Component) -> fmi2Status {
    unsafe { guard::<M>(c, "fmi2EnterInitializationMode", INSTANTIATED, |i| i.enter_initialization_mode()) }
}

/// # Safety
/// `c` from `instantiate::<M>`.
pub unsafe fn exit_initialization_mode<M: Model>(c: fmi2Component) -> fmi2Status {
    unsafe { guard::<M>(c, "fmi2ExitInitializationMode", INITIALIZATION_MODE, |i| i.exit_initialization_mode()) }
}

/// # Safety
/// `c` from `instantiate::<M>`.
pub unsafe fn terminate<M: Model>(c: fmi2Component) -> fmi2Status {
    unsafe { guard::<M>(c, "fmi2Terminate", TERMINATE, |i| i.terminate()) }
}

/// # Safety
/// `c` from `instantiate::<M>`.
pub unsafe fn reset<M: Model>(c: fmi2Component) -> fmi2Status {
    unsafe { guard::<M>(c, "fmi2Reset", ANY_BUT_FATAL, |i| i.reset()) }
}

/// Shared body of the four fmi2GetXxx functions: `write` stores one value into the output array.
unsafe fn get<M: Model, T>(
    c: fmi2Component,
    function: &str,
    vr: *const fmi2ValueReference,
    nvr: usize,
    out: *mut T,
    ty: VarType,
    write: impl Fn(&Value, &mut T, &mut Vec<CString>),
) -> fmi2Status {
    unsafe {
        guard::<M>(c, function, GET, |inst| {
            let (Some(refs), Some(out)) = (slice(vr, nvr), slice_mut(out, nvr)) else {
                return null_arrays(inst, function, nvr);
            };
            // Only strings need the cache that keeps them alive until the next call.
            let mut cache = if ty == VarType::String { std::mem::take(&mut inst.string_cache) } else { Vec::new() };
            cache.clear();
            let status = inst.get_each(function, refs, ty, |k, v| write(v, &mut out[k], &mut cache));
            if ty == VarType::String {
                inst.string_cache = cache;
            }
            status
        })
    }
}

/// Shared body of the four fmi2SetXxx functions: `read` converts one C value, or explains why it cannot.
unsafe fn set<M: Model, T: Copy>(
    c: fmi2Component,
    function: &str,
    mask: State,
    vr: *const fmi2ValueReference,
    nvr: usize,
    values: *const T,
    read: impl Fn(T) -> Result<Value, String>,
) -> fmi2Status {
    unsafe {
        guard::<M>(c, function, mask, |inst| {
            let (Some(refs), Some(vals)) = (slice(vr, nvr), slice(values, nvr)) else {
                return null_arrays(inst, function, nvr);
            };
            // Every value converts first (a NULL string is refused before anything is written); then the values
            // are converted again as they are checked and set, which for numbers allocates nothing.
            if let Some(message) = vals.iter().find_map(|&v| read(v).err()) {
                return inst.fail(function, &message);
            }
            inst.set_each(function, refs, vals.iter().map(|&v| read(v).expect("converted above")))
        })
    }
}

/// # Safety
/// The arguments of `fmi2GetReal`.
pub unsafe fn get_real<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    out: *mut fmi2Real,
) -> fmi2Status {
    unsafe {
        guard::<M>(c, "fmi2GetReal", GET, |inst| {
            let (Some(refs), Some(out)) = (slice(vr, nvr), slice_mut(out, nvr)) else {
                return null_arrays(inst, "fmi2GetReal", nvr);
            };
            inst.get_reals("fmi2GetReal", refs, out)
        })
    }
}

/// # Safety
/// The arguments of `fmi2GetInteger`.
pub unsafe fn get_integer<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    out: *mut fmi2Integer,
) -> fmi2Status {
    unsafe {
        get::<M, _>(c, "fmi2GetInteger", vr, nvr, out, VarType::Integer, |v, o, _| {
            if let Value::Integer(x) = v {
                *o = *x
            }
        })
    }
}

/// # Safety
/// The arguments of `fmi2GetBoolean`.
pub unsafe fn get_boolean<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    out: *mut fmi2Boolean,
) -> fmi2Status {
    unsafe {
        get::<M, _>(c, "fmi2GetBoolean", vr, nvr, out, VarType::Boolean, |v, o, _| {
            if let Value::Boolean(x) = v {
                *o = *x as fmi2Boolean
            }
        })
    }
}

/// # Safety
/// The arguments of `fmi2GetString`; the strings stay valid until the next call on this instance.
pub unsafe fn get_string<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    out: *mut fmi2String,
) -> fmi2Status {
    unsafe {
        get::<M, _>(c, "fmi2GetString", vr, nvr, out, VarType::String, |v, o, cache| {
            if let Value::String(s) = v {
                cache.push(CString::new(s.as_str()).unwrap_or_default());
                *o = cache.last().expect("just pushed").as_ptr();
            }
        })
    }
}

/// # Safety
/// The arguments of `fmi2SetReal`.
pub unsafe fn set_real<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    v: *const fmi2Real,
) -> fmi2Status {
    unsafe {
        guard::<M>(c, "fmi2SetReal", SET, |inst| {
            let (Some(refs), Some(vals)) = (slice(vr, nvr), slice(v, nvr)) else {
                return null_arrays(inst, "fmi2SetReal", nvr);
            };
            inst.set_reals("fmi2SetReal", refs, vals)
        })
    }
}

/// # Safety
/// The arguments of `fmi2SetInteger`.
pub unsafe fn set_integer<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    v: *const fmi2Integer,
) -> fmi2Status {
    unsafe { set::<M, _>(c, "fmi2SetInteger", SET_DISCRETE, vr, nvr, v, |x| Ok(Value::Integer(x))) }
}

/// # Safety
/// The arguments of `fmi2SetBoolean`.
pub unsafe fn set_boolean<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    v: *const fmi2Boolean,
) -> fmi2Status {
    unsafe { set::<M, _>(c, "fmi2SetBoolean", SET_DISCRETE, vr, nvr, v, |x| Ok(Value::Boolean(x != 0))) }
}

/// # Safety
/// The arguments of `fmi2SetString`.
pub unsafe fn set_string<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    v: *const fmi2String,
) -> fmi2Status {
    unsafe {
        set::<M, _>(c, "fmi2SetString", SET_DISCRETE, vr, nvr, v, |p| match c_str(p) {
            Some(s) => Ok(Value::String(s.to_owned())),
            None => Err("a string value is NULL or not UTF-8".into()),
        })
    }
}

/// # Safety
/// `c` from `instantiate::<M>`.
pub unsafe fn do_step<M: Model>(
    c: fmi2Component,
    current: fmi2Real,
    h: fmi2Real,
    _no_prior: fmi2Boolean,
) -> fmi2Status {
    unsafe { guard_for::<M>(c, "fmi2DoStep", STEP_COMPLETE, Interface::CoSimulation, |i| i.do_step(current, h)) }
}

/// # Safety
/// `c` from `instantiate::<M>`.
pub unsafe fn cancel_step<M: Model>(c: fmi2Component) -> fmi2Status {
    unsafe {
        guard::<M>(c, "fmi2CancelStep", STEP_COMPLETE, |i| {
            i.reject("fmi2CancelStep", "no asynchronous step is running (canRunAsynchronuously is false)")
        })
    }
}

/// Puts `snapshot` behind `*state`: into the master's earlier state if it passes one (the standard allows
/// reusing it), else into a new allocation.
///
/// # Safety
/// `state` is a valid pointer; `*state` is NULL or a state of this FMU.
pub(crate) unsafe fn store_snapshot<M: Model>(state: *mut fmi2FMUstate, snapshot: Snapshot<M>) {
    unsafe {
        if (*state).is_null() {
            *state = Box::into_raw(Box::new(snapshot)) as fmi2FMUstate;
        } else {
            *((*state) as *mut Snapshot<M>) = snapshot;
        }
    }
}

/// # Safety
/// `c` from `instantiate::<M>`; `state` a valid pointer.
pub unsafe fn get_fmu_state<M: Model>(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    unsafe {
        guard::<M>(c, "fmi2GetFMUstate", ANY_BUT_FATAL, |inst| {
            if state.is_null() {
                return inst.reject("fmi2GetFMUstate", "FMUstate pointer is NULL");
            }
            store_snapshot(state, inst.get_fmu_state());
            Status::Ok
        })
    }
}

/// # Safety
/// `state` from `get_fmu_state::<M>` or `de_serialize_fmu_state::<M>`.
pub unsafe fn set_fmu_state<M: Model>(c: fmi2Component, state: fmi2FMUstate) -> fmi2Status {
    unsafe {
        guard::<M>(c, "fmi2SetFMUstate", ANY_BUT_FATAL, |inst| {
            if state.is_null() {
                return inst.reject("fmi2SetFMUstate", "FMUstate is NULL");
            }
            match inst.set_fmu_state(&*(state as *const Snapshot<M>)) {
                Ok(()) => Status::Ok,
                Err(message) => inst.reject("fmi2SetFMUstate", &message),
            }
        })
    }
}

/// # Safety
/// `state` points to a state from this FMU, or to NULL.
pub unsafe fn free_fmu_state<M: Model>(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    unsafe {
        guard::<M>(c, "fmi2FreeFMUstate", ANY_BUT_FATAL, |_| {
            if !state.is_null() && !(*state).is_null() {
                drop(Box::from_raw((*state) as *mut Snapshot<M>));
                *state = std::ptr::null_mut();
            }
            Status::Ok
        })
    }
}

/// # Safety
/// `state` from this FMU; `size` a valid pointer.
pub unsafe fn serialized_fmu_state_size<M: Model>(
    c: fmi2Component,
    state: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    unsafe {
        guard::<M>(c, "fmi2SerializedFMUstateSize", ANY_BUT_FATAL, |inst| {
            if state.is_null() || size.is_null() {
                return inst.reject("fmi2SerializedFMUstateSize", "FMUstate or size is NULL");
            }
            *size = super::state::serialize(&inst.definition, &*(state as *const Snapshot<M>)).len();
            Status::Ok
        })
    }
}

/// # Safety
/// `state` from this FMU; `buffer` holds `size` bytes.
pub unsafe fn serialize_fmu_state<M: Model>(
    c: fmi2Component,
    state: fmi2FMUstate,
    buffer: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    unsafe {
        guard::<M>(c, "fmi2SerializeFMUstate", ANY_BUT_FATAL, |inst| {
            const F: &str = "fmi2SerializeFMUstate";
            if state.is_null() || buffer.is_null() {
                return inst.reject(F, "FMUstate or buffer is NULL");
            }
            let bytes = super::state::serialize(&inst.definition, &*(state as *const Snapshot<M>));
            if bytes.len() != size {
                return inst.reject(
                    F,
                    &format!(
                        "buffer has {size} bytes, the state needs {} (ask fmi2SerializedFMUstateSize)",
                        bytes.len()
                    ),
                );
            }
            std::ptr::copy_nonoverlapping(bytes.as_ptr(), buffer as *mut u8, size);
            Status::Ok
        })
    }
}

/// # Safety
/// `buffer` holds `size` bytes; `state` a valid pointer.
pub unsafe fn de_serialize_fmu_state<M: Model>(
    c: fmi2Component,
    buffer: *const fmi2Byte,
    size: usize,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    unsafe {
        guard::<M>(c, "fmi2DeSerializeFMUstate", ANY_BUT_FATAL, |inst| {
            const F: &str = "fmi2DeSerializeFMUstate";
            let Some(bytes) = slice(buffer as *const u8, size) else { return inst.reject(F, "buffer is NULL") };
            if state.is_null() {
                return inst.reject(F, "FMUstate pointer is NULL");
            }
            match super::state::deserialize(&inst.definition, bytes) {
                Ok(snapshot) => {
                    store_snapshot(state, snapshot);
                    Status::Ok
                }
                Err(message) => inst.reject(F, &message),
            }
        })
    }
}

/// # Safety
/// `c` from `instantiate::<M>`; `value` a valid pointer.
pub unsafe fn get_real_status<M: Model>(c: fmi2Component, kind: fmi2StatusKind, value: *mut fmi2Real) -> fmi2Status {
    unsafe {
        guard_for::<M>(c, "fmi2GetRealStatus", STATUS, Interface::CoSimulation, |inst| {
            if kind == sys::fmi2LastSuccessfulTime && !value.is_null() {
                *value = inst.core.last_successful_time;
                Status::Ok
            } else {
                Status::Discard
            }
        })
    }
}

/// # Safety
/// `c` from `instantiate::<M>`; `value` a valid pointer.
pub unsafe fn get_boolean_status<M: Model>(
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    unsafe {
        guard_for::<M>(c, "fmi2GetBooleanStatus", STATUS, Interface::CoSimulation, |inst| {
            if kind == sys::fmi2Terminated && !value.is_null() {
                *value = inst.end_requested as fmi2Boolean;
                Status::Ok
            } else {
                Status::Discard
            }
        })
    }
}

/// # Safety
/// `c` from `instantiate::<M>`. fmi2GetStatus, GetIntegerStatus and GetStringStatus: no such status here.
pub unsafe fn no_status<M: Model>(c: fmi2Component, function: &str) -> fmi2Status {
    unsafe { guard_for::<M>(c, function, STATUS, Interface::CoSimulation, |_| Status::Discard) }
}

/// # Safety
/// The arguments of `fmi2GetDirectionalDerivative`.
pub unsafe fn get_directional_derivative<M: Model>(
    c: fmi2Component,
    unknown: *const fmi2ValueReference,
    n_unknown: usize,
    known: *const fmi2ValueReference,
    n_known: usize,
    dv_known: *const fmi2Real,
    dv_unknown: *mut fmi2Real,
) -> fmi2Status {
    const F: &str = "fmi2GetDirectionalDerivative";
    if !M::PROVIDES_DIRECTIONAL_DERIVATIVE {
        return unsafe { unsupported::<M>(c, F, "providesDirectionalDerivative") };
    }
    unsafe {
        guard::<M>(c, F, GET_DIRECTIONAL_DERIVATIVE, |inst| {
            let arrays = (slice(unknown, n_unknown), slice(known, n_known), slice(dv_known, n_known));
            let (Some(unknowns), Some(knowns), Some(seed)) = arrays else {
                return null_array(inst, F, "vUnknown_ref, vKnown_ref or dvKnown", n_unknown.max(n_known));
            };
            let Some(out) = slice_mut(dv_unknown, n_unknown) else {
                return null_array(inst, F, "dvUnknown", n_unknown);
            };
            inst.get_directional_derivative(unknowns, knowns, seed, out)
        })
    }
}

/// # Safety
/// `c` from `instantiate::<M>`. A capability this FMU does not declare.
pub unsafe fn unsupported<M: Model>(c: fmi2Component, function: &str, capability: &str) -> fmi2Status {
    unsafe {
        guard::<M>(c, function, ANY_BUT_FATAL, |i| {
            i.reject(function, &format!("not supported ({capability} is not declared in modelDescription.xml)"))
        })
    }
}

/// [`guard`] for a function of one interface only: on an instance of the other it is refused, logged.
pub(crate) unsafe fn guard_for<M: Model>(
    c: fmi2Component,
    function: &str,
    mask: State,
    interface: Interface,
    body: impl FnOnce(&mut Instance<M>) -> Status,
) -> fmi2Status {
    unsafe {
        guard::<M>(c, function, mask, |inst| {
            if inst.interface() == interface {
                body(inst)
            } else {
                let message =
                    format!("a {} function, but this instance serves {}", interface.name(), inst.interface().name());
                inst.reject(function, &message)
            }
        })
    }
}

pub(crate) fn null_array(instance: &mut Instance<impl Model>, function: &str, name: &str, n: usize) -> Status {
    instance.fail(function, &format!("{name} is NULL (with {n} elements)"))
}

/// # Safety
/// `c` from `instantiate::<M>`.
pub unsafe fn enter_event_mode<M: Model>(c: fmi2Component) -> fmi2Status {
    unsafe {
        guard_for::<M>(c, "fmi2EnterEventMode", ENTER_EVENT_MODE, Interface::ModelExchange, |i| i.enter_event_mode())
    }
}

/// # Safety
/// `c` from `instantiate::<M>`; `info` a valid pointer.
pub unsafe fn new_discrete_states<M: Model>(c: fmi2Component, info: *mut fmi2EventInfo) -> fmi2Status {
    const F: &str = "fmi2NewDiscreteStates";
    unsafe {
        guard_for::<M>(c, F, NEW_DISCRETE_STATES, Interface::ModelExchange, |inst| {
            if info.is_null() {
                return null_array(inst, F, "eventInfo", 1);
            }
            match inst.new_discrete_states() {
                Ok(update) => {
                    *info = fmi2EventInfo {
                        // Each model's event handling is complete in one iteration.
                        newDiscreteStatesNeeded: sys::fmi2False,
                        terminateSimulation: update.terminate as fmi2Boolean,
                        nominalsOfContinuousStatesChanged: sys::fmi2False,
                        valuesOfContinuousStatesChanged: update.states_changed as fmi2Boolean,
                        nextEventTimeDefined: update.next_event_time.is_some() as fmi2Boolean,
                        nextEventTime: update.next_event_time.unwrap_or(0.0),
                    };
                    Status::Ok
                }
                Err(status) => status,
            }
        })
    }
}

/// # Safety
/// `c` from `instantiate::<M>`.
pub unsafe fn enter_continuous_time_mode<M: Model>(c: fmi2Component) -> fmi2Status {
    unsafe {
        guard_for::<M>(c, "fmi2EnterContinuousTimeMode", ENTER_CONTINUOUS_TIME_MODE, Interface::ModelExchange, |i| {
            i.enter_continuous_time_mode()
        })
    }
}

/// # Safety
/// `c` from `instantiate::<M>`; both flags valid pointers.
pub unsafe fn completed_integrator_step<M: Model>(
    c: fmi2Component,
    _no_prior: fmi2Boolean,
    enter_event_mode: *mut fmi2Boolean,
    terminate: *mut fmi2Boolean,
) -> fmi2Status {
    const F: &str = "fmi2CompletedIntegratorStep";
    unsafe {
        guard_for::<M>(c, F, COMPLETED_INTEGRATOR_STEP, Interface::ModelExchange, |inst| {
            if enter_event_mode.is_null() || terminate.is_null() {
                return null_array(inst, F, "enterEventMode or terminateSimulation", 1);
            }
            // No model here has step events (completedIntegratorStepNotNeeded="true").
            *enter_event_mode = sys::fmi2False;
            *terminate = sys::fmi2False;
            Status::Ok
        })
    }
}

/// # Safety
/// `c` from `instantiate::<M>`.
pub unsafe fn set_time<M: Model>(c: fmi2Component, time: fmi2Real) -> fmi2Status {
    unsafe { guard_for::<M>(c, "fmi2SetTime", SET_TIME, Interface::ModelExchange, |i| i.set_time(time)) }
}

/// # Safety
/// `x` holds `nx` values.
pub unsafe fn set_continuous_states<M: Model>(c: fmi2Component, x: *const fmi2Real, nx: usize) -> fmi2Status {
    const F: &str = "fmi2SetContinuousStates";
    unsafe {
        guard_for::<M>(c, F, SET_CONTINUOUS_STATES, Interface::ModelExchange, |inst| match slice(x, nx) {
            Some(x) => inst.set_continuous_states(x),
            None => null_array(inst, F, "x", nx),
        })
    }
}

/// Shared body of the four model-exchange getters of arrays.
unsafe fn get_array<M: Model>(
    c: fmi2Component,
    function: &str,
    mask: State,
    name: &str,
    out: *mut fmi2Real,
    n: usize,
    read: impl FnOnce(&mut Instance<M>, &mut [f64]) -> Status,
) -> fmi2Status {
    unsafe {
        guard_for::<M>(c, function, mask, Interface::ModelExchange, |inst| match slice_mut(out, n) {
            Some(out) => read(inst, out),
            None => null_array(inst, function, name, n),
        })
    }
}

/// # Safety
/// `dx` has room for `nx` values.
pub unsafe fn get_derivatives<M: Model>(c: fmi2Component, dx: *mut fmi2Real, nx: usize) -> fmi2Status {
    unsafe {
        get_array::<M>(c, "fmi2GetDerivatives", GET_DERIVATIVES, "derivatives", dx, nx, |i, out| i.get_derivatives(out))
    }
}

/// # Safety
/// `z` has room for `ni` values.
pub unsafe fn get_event_indicators<M: Model>(c: fmi2Component, z: *mut fmi2Real, ni: usize) -> fmi2Status {
    unsafe {
        get_array::<M>(c, "fmi2GetEventIndicators", GET_EVENT_INDICATORS, "eventIndicators", z, ni, |i, out| {
            i.get_event_indicators(out)
        })
    }
}

/// # Safety
/// `x` has room for `nx` values.
pub unsafe fn get_continuous_states<M: Model>(c: fmi2Component, x: *mut fmi2Real, nx: usize) -> fmi2Status {
    unsafe {
        get_array::<M>(c, "fmi2GetContinuousStates", GET_CONTINUOUS_STATES, "x", x, nx, |i, out| {
            i.get_continuous_states(out)
        })
    }
}

/// # Safety
/// `x` has room for `nx` values.
pub unsafe fn get_nominals<M: Model>(c: fmi2Component, x: *mut fmi2Real, nx: usize) -> fmi2Status {
    unsafe {
        get_array::<M>(c, "fmi2GetNominalsOfContinuousStates", GET_NOMINALS, "x_nominal", x, nx, |i, out| {
            i.get_nominals(out)
        })
    }
}

/// Exports the 44 FMI 2.0 functions (common, co-simulation and model exchange) for model type `$model` from a
/// cdylib.
#[macro_export]
macro_rules! export_fmu {
    ($model:ty) => {
        const _: () = {
            use ::std::ffi::c_char;
            use $crate::export as x;
            use $crate::export::sys as s;
            type M = $model;
            $crate::release_at_unload!();

            #[unsafe(no_mangle)]
            pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
                x::types_platform()
            }
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi2GetVersion() -> *const c_char {
                x::version()
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetDebugLogging(
                c: s::fmi2Component,
                on: s::fmi2Boolean,
                n: usize,
                cat: *const s::fmi2String,
            ) -> s::fmi2Status {
                unsafe { x::set_debug_logging::<M>(c, on, n, cat) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2Instantiate(
                name: s::fmi2String,
                ty: s::fmi2Type,
                guid: s::fmi2String,
                res: s::fmi2String,
                f: *const s::fmi2CallbackFunctions,
                visible: s::fmi2Boolean,
                log: s::fmi2Boolean,
            ) -> s::fmi2Component {
                unsafe { x::instantiate::<M>(name, ty, guid, res, f, visible, log) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2FreeInstance(c: s::fmi2Component) {
                unsafe { x::free_instance::<M>(c) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetupExperiment(
                c: s::fmi2Component,
                td: s::fmi2Boolean,
                tol: s::fmi2Real,
                start: s::fmi2Real,
                sd: s::fmi2Boolean,
                stop: s::fmi2Real,
            ) -> s::fmi2Status {
                unsafe { x::setup_experiment::<M>(c, td, tol, start, sd, stop) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2EnterInitializationMode(c: s::fmi2Component) -> s::fmi2Status {
                unsafe { x::enter_initialization_mode::<M>(c) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2ExitInitializationMode(c: s::fmi2Component) -> s::fmi2Status {
                unsafe { x::exit_initialization_mode::<M>(c) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2Terminate(c: s::fmi2Component) -> s::fmi2Status {
                unsafe { x::terminate::<M>(c) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2Reset(c: s::fmi2Component) -> s::fmi2Status {
                unsafe { x::reset::<M>(c) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetReal(
                c: s::fmi2Component,
                vr: *const s::fmi2ValueReference,
                n: usize,
                v: *mut s::fmi2Real,
            ) -> s::fmi2Status {
                unsafe { x::get_real::<M>(c, vr, n, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetInteger(
                c: s::fmi2Component,
                vr: *const s::fmi2ValueReference,
                n: usize,
                v: *mut s::fmi2Integer,
            ) -> s::fmi2Status {
                unsafe { x::get_integer::<M>(c, vr, n, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetBoolean(
                c: s::fmi2Component,
                vr: *const s::fmi2ValueReference,
                n: usize,
                v: *mut s::fmi2Boolean,
            ) -> s::fmi2Status {
                unsafe { x::get_boolean::<M>(c, vr, n, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetString(
                c: s::fmi2Component,
                vr: *const s::fmi2ValueReference,
                n: usize,
                v: *mut s::fmi2String,
            ) -> s::fmi2Status {
                unsafe { x::get_string::<M>(c, vr, n, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetReal(
                c: s::fmi2Component,
                vr: *const s::fmi2ValueReference,
                n: usize,
                v: *const s::fmi2Real,
            ) -> s::fmi2Status {
                unsafe { x::set_real::<M>(c, vr, n, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetInteger(
                c: s::fmi2Component,
                vr: *const s::fmi2ValueReference,
                n: usize,
                v: *const s::fmi2Integer,
            ) -> s::fmi2Status {
                unsafe { x::set_integer::<M>(c, vr, n, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetBoolean(
                c: s::fmi2Component,
                vr: *const s::fmi2ValueReference,
                n: usize,
                v: *const s::fmi2Boolean,
            ) -> s::fmi2Status {
                unsafe { x::set_boolean::<M>(c, vr, n, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetString(
                c: s::fmi2Component,
                vr: *const s::fmi2ValueReference,
                n: usize,
                v: *const s::fmi2String,
            ) -> s::fmi2Status {
                unsafe { x::set_string::<M>(c, vr, n, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetFMUstate(c: s::fmi2Component, st: *mut s::fmi2FMUstate) -> s::fmi2Status {
                unsafe { x::get_fmu_state::<M>(c, st) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetFMUstate(c: s::fmi2Component, st: s::fmi2FMUstate) -> s::fmi2Status {
                unsafe { x::set_fmu_state::<M>(c, st) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2FreeFMUstate(c: s::fmi2Component, st: *mut s::fmi2FMUstate) -> s::fmi2Status {
                unsafe { x::free_fmu_state::<M>(c, st) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
                c: s::fmi2Component,
                st: s::fmi2FMUstate,
                size: *mut usize,
            ) -> s::fmi2Status {
                unsafe { x::serialized_fmu_state_size::<M>(c, st, size) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SerializeFMUstate(
                c: s::fmi2Component,
                st: s::fmi2FMUstate,
                b: *mut s::fmi2Byte,
                size: usize,
            ) -> s::fmi2Status {
                unsafe { x::serialize_fmu_state::<M>(c, st, b, size) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
                c: s::fmi2Component,
                b: *const s::fmi2Byte,
                size: usize,
                st: *mut s::fmi2FMUstate,
            ) -> s::fmi2Status {
                unsafe { x::de_serialize_fmu_state::<M>(c, b, size, st) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
                c: s::fmi2Component,
                u: *const s::fmi2ValueReference,
                nu: usize,
                k: *const s::fmi2ValueReference,
                nk: usize,
                dk: *const s::fmi2Real,
                du: *mut s::fmi2Real,
            ) -> s::fmi2Status {
                unsafe { x::get_directional_derivative::<M>(c, u, nu, k, nk, dk, du) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
                c: s::fmi2Component,
                _vr: *const s::fmi2ValueReference,
                _n: usize,
                _o: *const s::fmi2Integer,
                _v: *const s::fmi2Real,
            ) -> s::fmi2Status {
                unsafe { x::unsupported::<M>(c, "fmi2SetRealInputDerivatives", "canInterpolateInputs") }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
                c: s::fmi2Component,
                _vr: *const s::fmi2ValueReference,
                _n: usize,
                _o: *const s::fmi2Integer,
                _v: *mut s::fmi2Real,
            ) -> s::fmi2Status {
                unsafe { x::unsupported::<M>(c, "fmi2GetRealOutputDerivatives", "maxOutputDerivativeOrder") }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2DoStep(
                c: s::fmi2Component,
                t: s::fmi2Real,
                h: s::fmi2Real,
                np: s::fmi2Boolean,
            ) -> s::fmi2Status {
                unsafe { x::do_step::<M>(c, t, h, np) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2CancelStep(c: s::fmi2Component) -> s::fmi2Status {
                unsafe { x::cancel_step::<M>(c) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetStatus(
                c: s::fmi2Component,
                _k: s::fmi2StatusKind,
                _v: *mut s::fmi2Status,
            ) -> s::fmi2Status {
                unsafe { x::no_status::<M>(c, "fmi2GetStatus") }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetRealStatus(
                c: s::fmi2Component,
                k: s::fmi2StatusKind,
                v: *mut s::fmi2Real,
            ) -> s::fmi2Status {
                unsafe { x::get_real_status::<M>(c, k, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetIntegerStatus(
                c: s::fmi2Component,
                _k: s::fmi2StatusKind,
                _v: *mut s::fmi2Integer,
            ) -> s::fmi2Status {
                unsafe { x::no_status::<M>(c, "fmi2GetIntegerStatus") }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetBooleanStatus(
                c: s::fmi2Component,
                k: s::fmi2StatusKind,
                v: *mut s::fmi2Boolean,
            ) -> s::fmi2Status {
                unsafe { x::get_boolean_status::<M>(c, k, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2EnterEventMode(c: s::fmi2Component) -> s::fmi2Status {
                unsafe { x::enter_event_mode::<M>(c) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2NewDiscreteStates(
                c: s::fmi2Component,
                info: *mut s::fmi2EventInfo,
            ) -> s::fmi2Status {
                unsafe { x::new_discrete_states::<M>(c, info) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2EnterContinuousTimeMode(c: s::fmi2Component) -> s::fmi2Status {
                unsafe { x::enter_continuous_time_mode::<M>(c) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2CompletedIntegratorStep(
                c: s::fmi2Component,
                np: s::fmi2Boolean,
                event: *mut s::fmi2Boolean,
                terminate: *mut s::fmi2Boolean,
            ) -> s::fmi2Status {
                unsafe { x::completed_integrator_step::<M>(c, np, event, terminate) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetTime(c: s::fmi2Component, t: s::fmi2Real) -> s::fmi2Status {
                unsafe { x::set_time::<M>(c, t) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetContinuousStates(
                c: s::fmi2Component,
                v: *const s::fmi2Real,
                n: usize,
            ) -> s::fmi2Status {
                unsafe { x::set_continuous_states::<M>(c, v, n) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetDerivatives(
                c: s::fmi2Component,
                v: *mut s::fmi2Real,
                n: usize,
            ) -> s::fmi2Status {
                unsafe { x::get_derivatives::<M>(c, v, n) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetEventIndicators(
                c: s::fmi2Component,
                v: *mut s::fmi2Real,
                n: usize,
            ) -> s::fmi2Status {
                unsafe { x::get_event_indicators::<M>(c, v, n) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetContinuousStates(
                c: s::fmi2Component,
                v: *mut s::fmi2Real,
                n: usize,
            ) -> s::fmi2Status {
                unsafe { x::get_continuous_states::<M>(c, v, n) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetNominalsOfContinuousStates(
                c: s::fmi2Component,
                v: *mut s::fmi2Real,
                n: usize,
            ) -> s::fmi2Status {
                unsafe { x::get_nominals::<M>(c, v, n) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetStringStatus(
                c: s::fmi2Component,
                _k: s::fmi2StatusKind,
                _v: *mut s::fmi2String,
            ) -> s::fmi2Status {
                unsafe { x::no_status::<M>(c, "fmi2GetStringStatus") }
            }

            // Each function against the standard's typedef: a signature drift is a compile error.
            const _: [(); 44] = [
                {
                    let _: s::fmi2GetTypesPlatformTYPE = fmi2GetTypesPlatform;
                },
                {
                    let _: s::fmi2GetVersionTYPE = fmi2GetVersion;
                },
                {
                    let _: s::fmi2SetDebugLoggingTYPE = fmi2SetDebugLogging;
                },
                {
                    let _: s::fmi2InstantiateTYPE = fmi2Instantiate;
                },
                {
                    let _: s::fmi2FreeInstanceTYPE = fmi2FreeInstance;
                },
                {
                    let _: s::fmi2SetupExperimentTYPE = fmi2SetupExperiment;
                },
                {
                    let _: s::fmi2EnterInitializationModeTYPE = fmi2EnterInitializationMode;
                },
                {
                    let _: s::fmi2ExitInitializationModeTYPE = fmi2ExitInitializationMode;
                },
                {
                    let _: s::fmi2TerminateTYPE = fmi2Terminate;
                },
                {
                    let _: s::fmi2ResetTYPE = fmi2Reset;
                },
                {
                    let _: s::fmi2GetRealTYPE = fmi2GetReal;
                },
                {
                    let _: s::fmi2GetIntegerTYPE = fmi2GetInteger;
                },
                {
                    let _: s::fmi2GetBooleanTYPE = fmi2GetBoolean;
                },
                {
                    let _: s::fmi2GetStringTYPE = fmi2GetString;
                },
                {
                    let _: s::fmi2SetRealTYPE = fmi2SetReal;
                },
                {
                    let _: s::fmi2SetIntegerTYPE = fmi2SetInteger;
                },
                {
                    let _: s::fmi2SetBooleanTYPE = fmi2SetBoolean;
                },
                {
                    let _: s::fmi2SetStringTYPE = fmi2SetString;
                },
                {
                    let _: s::fmi2GetFMUstateTYPE = fmi2GetFMUstate;
                },
                {
                    let _: s::fmi2SetFMUstateTYPE = fmi2SetFMUstate;
                },
                {
                    let _: s::fmi2FreeFMUstateTYPE = fmi2FreeFMUstate;
                },
                {
                    let _: s::fmi2SerializedFMUstateSizeTYPE = fmi2SerializedFMUstateSize;
                },
                {
                    let _: s::fmi2SerializeFMUstateTYPE = fmi2SerializeFMUstate;
                },
                {
                    let _: s::fmi2DeSerializeFMUstateTYPE = fmi2DeSerializeFMUstate;
                },
                {
                    let _: s::fmi2GetDirectionalDerivativeTYPE = fmi2GetDirectionalDerivative;
                },
                {
                    let _: s::fmi2SetRealInputDerivativesTYPE = fmi2SetRealInputDerivatives;
                },
                {
                    let _: s::fmi2GetRealOutputDerivativesTYPE = fmi2GetRealOutputDerivatives;
                },
                {
                    let _: s::fmi2DoStepTYPE = fmi2DoStep;
                },
                {
                    let _: s::fmi2CancelStepTYPE = fmi2CancelStep;
                },
                {
                    let _: s::fmi2GetStatusTYPE = fmi2GetStatus;
                },
                {
                    let _: s::fmi2GetRealStatusTYPE = fmi2GetRealStatus;
                },
                {
                    let _: s::fmi2GetIntegerStatusTYPE = fmi2GetIntegerStatus;
                },
                {
                    let _: s::fmi2GetBooleanStatusTYPE = fmi2GetBooleanStatus;
                },
                {
                    let _: s::fmi2GetStringStatusTYPE = fmi2GetStringStatus;
                },
                {
                    let _: s::fmi2EnterEventModeTYPE = fmi2EnterEventMode;
                },
                {
                    let _: s::fmi2NewDiscreteStatesTYPE = fmi2NewDiscreteStates;
                },
                {
                    let _: s::fmi2EnterContinuousTimeModeTYPE = fmi2EnterContinuousTimeMode;
                },
                {
                    let _: s::fmi2CompletedIntegratorStepTYPE = fmi2CompletedIntegratorStep;
                },
                {
                    let _: s::fmi2SetTimeTYPE = fmi2SetTime;
                },
                {
                    let _: s::fmi2SetContinuousStatesTYPE = fmi2SetContinuousStates;
                },
                {
                    let _: s::fmi2GetDerivativesTYPE = fmi2GetDerivatives;
                },
                {
                    let _: s::fmi2GetEventIndicatorsTYPE = fmi2GetEventIndicators;
                },
                {
                    let _: s::fmi2GetContinuousStatesTYPE = fmi2GetContinuousStates;
                },
                {
                    let _: s::fmi2GetNominalsOfContinuousStatesTYPE = fmi2GetNominalsOfContinuousStates;
                },
            ];
        };
    };
}

#[cfg(test)]
mod tests {
    use super::resource_dir;
    use std::path::PathBuf;

    #[test]
    fn resource_locations() {
        assert_eq!(resource_dir("file:///tmp/a%20b/resources"), Some(PathBuf::from("/tmp/a b/resources")));
        assert_eq!(resource_dir("file:/tmp/x"), Some(PathBuf::from("/tmp/x")));
        assert_eq!(resource_dir("file://localhost/tmp/x"), Some(PathBuf::from("/tmp/x")));
        assert_eq!(resource_dir("http://example/x"), None);
        assert_eq!(resource_dir("file:///tmp/bad%zz"), None);
    }
}
