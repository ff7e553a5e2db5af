//! The FMI 3.0 C boundary, beside [`super::export`]'s FMI 2.0 one: [`export_fmu3!`](crate::export_fmu3) emits
//! the 75 `fmi3*` functions for the same model. An FMI 3.0 instance is the same [`Instance`] as an FMI 2.0 one
//! (it logs FMI 3.0 function names, and addresses its variables through an [`crate::fmi3::Layout`]: arrays,
//! `time`, the event indicators), so every function whose meaning did not change between the standards is the
//! FMI 2.0 helper; what is new here is instantiation, typed and array-sized Get/Set, the variable dependencies,
//! the directional derivative of arrays, the discrete-state update and the step with its event outputs.

use std::ffi::{c_char, CString};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::PathBuf;
use std::sync::Arc;

pub use fmi3_sys as sys;
use sys::{
    fmi3Boolean, fmi3Float64, fmi3Instance, fmi3InstanceEnvironment, fmi3Status, fmi3String, fmi3ValueReference,
};

use super::export::{c_str, guard, guard_for, null_array, null_arrays, slice, slice_mut};
use super::fmi3::{Holds, Layout, Variable3};
use super::instance::{states::*, Instance, Interface, LogFn, Status, Version};
use super::variables::{Causality, Value, VarType};
use super::Model;

/// Get in FMI 3.0 is allowed in every state but error and fatal, as in the Reference FMUs.
pub const GET: State = super::instance::states::GET | INSTANTIATED;

/// The FMI 3.0 code of an FMI 2.0 status (the two standards number them alike).
pub fn status3(code: sys_two::fmi2Status) -> fmi3Status {
    code as fmi3Status
}

use fmi2_sys as sys_two;

pub fn version() -> *const c_char {
    c"3.0".as_ptr()
}

/// # Safety
/// The arguments of `fmi3InstantiateModelExchange` or `fmi3InstantiateCoSimulation`.
#[allow(clippy::too_many_arguments)]
pub unsafe fn instantiate<M: Model>(
    interface: Interface,
    instance_name: fmi3String,
    token: fmi3String,
    resource_path: fmi3String,
    logging_on: fmi3Boolean,
    environment: fmi3InstanceEnvironment,
    logger: sys::fmi3LogMessageCallback,
    refusal: Option<&str>,
) -> fmi3Instance {
    catch_unwind(AssertUnwindSafe(|| {
        let function = match interface {
            Interface::ModelExchange => "fmi3InstantiateModelExchange",
            Interface::CoSimulation => "fmi3InstantiateCoSimulation",
        };
        let log: LogFn = Box::new(move |status: Status, category: &str, message: &str| {
            let Some(logger) = logger else { return };
            let category = CString::new(category).unwrap_or_default();
            let message = CString::new(message.replace('\0', " ")).unwrap_or_default();
            // SAFETY: the master's logger, with NUL-terminated strings that live through the call.
            unsafe { logger(environment, status3(super::export::code(status)), category.as_ptr(), message.as_ptr()) }
        });
        let refuse = |message: String| {
            log(Status::Error, "logStatusError", &format!("{function}: {message}"));
            std::ptr::null_mut()
        };
        if let Some(why) = refusal {
            return refuse(why.into());
        }
        let name = unsafe { c_str(instance_name) }.unwrap_or("").to_owned();
        if name.is_empty() {
            return refuse("instanceName is NULL or empty".into());
        }
        // FMI 3.0 passes the resource folder as a path, not a URI.
        let resources = unsafe { c_str(resource_path) }.filter(|p| !p.is_empty()).map(PathBuf::from);
        if let Err(why) = M::configure(resources.as_deref()) {
            return refuse(why);
        }
        let definition = super::Definition::<M>::shared();
        let expected = definition.instantiation_token();
        match unsafe { c_str(token) } {
            Some(t) if t == expected => {}
            Some(t) => {
                return refuse(format!(
                "instantiationToken {t} does not match this FMU's {expected} (modelDescription.xml and binary differ)"
            ))
            }
            None => return refuse("instantiationToken is NULL".into()),
        }
        let instance = Instance::<M>::new(definition, &name, interface, Version::Fmi3, logging_on, resources, log);
        Box::into_raw(Box::new(instance)) as fmi3Instance
    }))
    .unwrap_or(std::ptr::null_mut())
}

/// Why `fmi3InstantiateCoSimulation` refuses these arguments, if it does.
pub fn co_simulation_refusal(event_mode_used: bool, n_required_intermediate: usize) -> Option<&'static str> {
    if event_mode_used {
        Some("eventModeUsed = true, but this FMU has no co-simulation event mode (hasEventMode=\"false\")")
    } else if n_required_intermediate > 0 {
        Some("requiredIntermediateVariables given, but this FMU offers no intermediate update")
    } else {
        None
    }
}

/// # Safety
/// The arguments of `fmi3InstantiateScheduledExecution`: refused (and logged), no such interface here.
pub unsafe fn instantiate_scheduled_execution<M: Model>(
    environment: fmi3InstanceEnvironment,
    logger: sys::fmi3LogMessageCallback,
) -> fmi3Instance {
    if let Some(logger) = logger {
        let message = c"fmi3InstantiateScheduledExecution: this FMU has no scheduled-execution interface";
        // SAFETY: the master's logger, with static strings.
        let _ = catch_unwind(|| unsafe {
            logger(environment, sys::fmi3Error, c"logStatusError".as_ptr(), message.as_ptr())
        });
    }
    std::ptr::null_mut()
}

/// # Safety
/// `c` from `instantiate::<M>`.
pub unsafe fn enter_initialization_mode<M: Model>(
    c: fmi3Instance,
    _tolerance_defined: fmi3Boolean,
    _tolerance: fmi3Float64,
    start: fmi3Float64,
    stop_defined: fmi3Boolean,
    stop: fmi3Float64,
) -> fmi3Status {
    status3(unsafe {
        guard::<M>(c, "fmi3EnterInitializationMode", INSTANTIATED, |i| {
            match i.setup_experiment(start, stop_defined.then_some(stop)) {
                Status::Ok => i.enter_initialization_mode(),
                refused => refused,
            }
        })
    })
}

/// The instance's layout (an FMI 3.0 instance always has one).
fn layout_of<M: Model>(inst: &Instance<M>) -> Arc<Layout> {
    inst.layout.clone().expect("an FMI 3.0 instance has a layout")
}

/// Checks the value references of a typed Get or Set of `ty` (None: a type no variable here has) and that they
/// hold `n_values` values; the error says why not.
fn check<M: Model>(
    inst: &Instance<M>,
    layout: &Layout,
    refs: &[u32],
    ty: Option<VarType>,
    ty_name: &str,
    n_values: usize,
) -> Result<(), String> {
    let table = &inst.definition.table;
    let mut total = 0;
    for &vr in refs {
        let Some(v) = layout.variable(vr) else { return Err(format!("unknown value reference {vr}")) };
        let own = match &v.holds {
            Holds::Scalars { elements, .. } => table[elements.start].var_type(),
            Holds::Time | Holds::EventIndicators(_) => VarType::Real,
        };
        if Some(own) != ty {
            return Err(format!("value reference {vr} ({}) is {}, not {ty_name}", v.name, own.fmi3_name()));
        }
        total += v.len();
    }
    if total != n_values {
        return Err(format!("nValues = {n_values}, but the {} value references hold {total} values", refs.len()));
    }
    Ok(())
}

/// A list of value references of one type found valid for the fast path, and the table's scalars it stands for
/// (`None`: the list itself, as for scalar variables, whose value references are their scalars').
#[derive(Debug, Clone)]
pub struct Validated {
    refs: Vec<u32>,
    ty: VarType,
    values: usize,
    scalars: Option<Vec<u32>>,
}

/// How many lists an instance remembers (a master's connections and recorded columns of one FMU are a few).
const REMEMBERED: usize = 8;

/// The list `refs` as the fast path takes it: every reference a variable of the table of type `ty` (not time,
/// not the event indicators), their values counted, an array's scalars listed; `None` where it is not.
fn validate(layout: &Layout, refs: &[u32], ty: VarType) -> Option<Validated> {
    let (mut values, mut arrays) = (0, false);
    for &r in refs {
        let (own, elements) = layout.scalars(r)?;
        if *own != ty {
            return None;
        }
        values += elements.len();
        arrays |= elements.len() != 1;
    }
    let scalars = arrays.then(|| refs.iter().flat_map(|&r| layout.scalars(r).expect("checked").1.clone()).collect());
    Some(Validated { refs: refs.to_vec(), ty, values, scalars })
}

/// The fast path of a Get or Set whose value references are all variables of the table of type `ty` holding
/// `n_values` values in all (the step loop's case): their scalars moved by `call` at once, as fmi2GetReal and
/// fmi2SetReal move any list (one check of the state and the references, one refresh of the outputs). A list
/// is checked once and remembered (the last [`REMEMBERED`] lists), so that a master's repeated calls cost a
/// comparison. `None` where any
/// reference is not such a variable (time, the event indicators, another type) or the count is wrong: the
/// general path then handles and reports it.
fn in_one_call<M: Model>(
    inst: &mut Instance<M>,
    refs: &[u32],
    ty: VarType,
    n_values: usize,
    call: impl FnOnce(&mut Instance<M>, &[u32]) -> Status,
) -> Option<Status> {
    let layout = inst.layout.as_deref().expect("an FMI 3.0 instance has a layout");
    if let [one] = refs {
        // One scalar (a recorded column, a value by name): checked at once, cheaper than remembered.
        if let Some((own, elements)) = layout.scalars(*one) {
            if *own == ty && elements.len() == 1 {
                return (n_values == 1).then(|| call(inst, refs));
            }
        }
    }
    match inst.validated.iter().position(|v| v.ty == ty && v.refs == refs) {
        // Found lists move to the front: a step loop's few lists are found first.
        Some(k) => inst.validated.swap(0, k),
        None => {
            let v = validate(layout, refs, ty)?;
            // The least recently used list makes room: a master's step loop keeps its own lists.
            inst.validated.truncate(REMEMBERED - 1);
            inst.validated.insert(0, v);
        }
    }
    if inst.validated[0].values != n_values {
        return None;
    }
    match inst.validated[0].scalars.take() {
        None => Some(call(inst, refs)),
        Some(scalars) => {
            let status = call(inst, &scalars);
            inst.validated[0].scalars = Some(scalars);
            Some(status)
        }
    }
}

/// Shared body of fmi3GetFloat64, GetInt32, GetBoolean and GetString: each variable's values, in order, to
/// `write` (value, slot, the string cache). Allocates nothing for numbers.
///
/// # Safety
/// The arguments of the typed Get: `nvr` references and room for `n_values` values.
#[allow(clippy::too_many_arguments)]
pub unsafe fn get<M: Model, T>(
    c: fmi3Instance,
    function: &str,
    vr: *const fmi3ValueReference,
    nvr: usize,
    out: *mut T,
    n_values: usize,
    ty: VarType,
    write: impl Fn(&Value, &mut T, &mut Vec<CString>),
) -> fmi3Status {
    unsafe { get_with::<M, T>(c, function, vr, nvr, out, n_values, ty, write, None) }
}

/// fmi3GetFloat64: [`get`] with each variable's values read straight into the caller's array, as fmi2GetReal
/// reads them ([`Instance::get_reals`]).
///
/// # Safety
/// The arguments of fmi3GetFloat64.
pub unsafe fn get_float64<M: Model>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    out: *mut f64,
    n_values: usize,
) -> fmi3Status {
    let write = |v: &Value, o: &mut f64, _: &mut Vec<CString>| {
        if let Value::Real(x) = v {
            *o = *x
        }
    };
    let fast: FastGet<M, f64> = Instance::get_reals;
    unsafe { get_with::<M, f64>(c, "fmi3GetFloat64", vr, nvr, out, n_values, VarType::Real, write, Some(fast)) }
}

/// An instance's own Get of a list of scalars of one type into a slice as long (for Float64: fmi2GetReal's).
type FastGet<M, T> = fn(&mut Instance<M>, &str, &[u32], &mut [T]) -> Status;
/// An instance's own Set of a list of scalars of one type from a slice as long (for Float64: fmi2SetReal's).
type FastSet<M, T> = fn(&mut Instance<M>, &str, &[u32], &[T]) -> Status;

/// [`get`], with `fast` reading the scalars of each variable where given.
#[allow(clippy::too_many_arguments)]
unsafe fn get_with<M: Model, T>(
    c: fmi3Instance,
    function: &str,
    vr: *const fmi3ValueReference,
    nvr: usize,
    out: *mut T,
    n_values: usize,
    ty: VarType,
    write: impl Fn(&Value, &mut T, &mut Vec<CString>),
    fast: Option<FastGet<M, T>>,
) -> fmi3Status {
    status3(unsafe {
        guard::<M>(c, function, GET, |inst| {
            let (Some(refs), Some(out)) = (slice(vr, nvr), slice_mut(out, n_values)) else {
                return null_arrays(inst, function, nvr);
            };
            if let Some(fast) = fast {
                if let Some(status) =
                    in_one_call(inst, refs, ty, n_values, |inst, scalars| fast(inst, function, scalars, out))
                {
                    return status;
                }
            }
            let layout = layout_of(inst);
            if let Err(message) = check(inst, &layout, refs, Some(ty), ty.fmi3_name(), n_values) {
                return inst.fail(function, &message);
            }
            let mut cache = if ty == VarType::String { std::mem::take(&mut inst.string_cache) } else { Vec::new() };
            cache.clear();
            let mut status = Status::Ok;
            let mut offset = 0;
            for &r in refs {
                let v = layout.variable(r).expect("checked above");
                let slots = &mut out[offset..offset + v.len()];
                offset += v.len();
                status = match &v.holds {
                    Holds::Time => {
                        write(&Value::Real(inst.time()), &mut slots[0], &mut cache);
                        Status::Ok
                    }
                    Holds::EventIndicators(n) => {
                        let mut z = vec![0.0; *n];
                        let got = inst.get_event_indicators(&mut z);
                        for (slot, zi) in slots.iter_mut().zip(z) {
                            write(&Value::Real(zi), slot, &mut cache);
                        }
                        got
                    }
                    Holds::Scalars { .. } => match fast {
                        Some(fast) => fast(inst, function, layout.scalar_refs(v), slots),
                        None => inst.get_each(function, layout.scalar_refs(v), ty, |k, value| {
                            write(value, &mut slots[k], &mut cache)
                        }),
                    },
                };
                if status != Status::Ok {
                    break;
                }
            }
            if ty == VarType::String {
                inst.string_cache = cache;
            }
            status
        })
    })
}

/// Shared body of fmi3SetFloat64, SetInt32, SetBoolean and SetString: `read` converts one C value.
///
/// # Safety
/// The arguments of the typed Set: `nvr` references and `n_values` values.
#[allow(clippy::too_many_arguments)]
pub unsafe fn set<M: Model, T: Copy>(
    c: fmi3Instance,
    function: &str,
    mask: State,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *const T,
    n_values: usize,
    ty: VarType,
    read: impl Fn(T) -> Result<Value, String>,
) -> fmi3Status {
    unsafe { set_with::<M, T>(c, function, mask, vr, nvr, values, n_values, ty, read, None) }
}

/// fmi3SetFloat64: [`set`] with each variable's values taken straight from the caller's array, as fmi2SetReal
/// takes them ([`Instance::set_reals`], which checks each value as the general path does).
///
/// # Safety
/// The arguments of fmi3SetFloat64.
pub unsafe fn set_float64<M: Model>(
    c: fmi3Instance,
    mask: State,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *const f64,
    n_values: usize,
) -> fmi3Status {
    let fast: FastSet<M, f64> = Instance::set_reals;
    unsafe {
        set_with::<M, f64>(
            c,
            "fmi3SetFloat64",
            mask,
            vr,
            nvr,
            values,
            n_values,
            VarType::Real,
            |x| Ok(Value::Real(x)),
            Some(fast),
        )
    }
}

/// [`set`], with `fast` setting the scalars of each variable where given.
#[allow(clippy::too_many_arguments)]
unsafe fn set_with<M: Model, T: Copy>(
    c: fmi3Instance,
    function: &str,
    mask: State,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *const T,
    n_values: usize,
    ty: VarType,
    read: impl Fn(T) -> Result<Value, String>,
    fast: Option<FastSet<M, T>>,
) -> fmi3Status {
    status3(unsafe {
        guard::<M>(c, function, mask, |inst| {
            let (Some(refs), Some(vals)) = (slice(vr, nvr), slice(values, n_values)) else {
                return null_arrays(inst, function, nvr);
            };
            if let Some(fast) = fast {
                if let Some(status) =
                    in_one_call(inst, refs, ty, n_values, |inst, scalars| fast(inst, function, scalars, vals))
                {
                    return status;
                }
            }
            let layout = layout_of(inst);
            if let Err(message) = check(inst, &layout, refs, Some(ty), ty.fmi3_name(), n_values) {
                return inst.fail(function, &message);
            }
            if let Some(message) = vals.iter().find_map(|&v| read(v).err()) {
                return inst.fail(function, &message);
            }
            let mut offset = 0;
            for &r in refs {
                let v = layout.variable(r).expect("checked above");
                let mine = &vals[offset..offset + v.len()];
                offset += v.len();
                let status = match &v.holds {
                    Holds::Time => inst.fail(
                        function,
                        "time is the independent variable: the master sets it with fmi3SetTime or a step",
                    ),
                    Holds::EventIndicators(_) => {
                        inst.fail(function, "eventIndicators are calculated by the model and cannot be set")
                    }
                    Holds::Scalars { .. } => match fast {
                        Some(fast) => fast(inst, function, layout.scalar_refs(v), mine),
                        None => inst.set_each(
                            function,
                            layout.scalar_refs(v),
                            mine.iter().map(|&x| read(x).expect("converted above")),
                        ),
                    },
                };
                if status != Status::Ok {
                    return status;
                }
            }
            Status::Ok
        })
    })
}

/// # Safety
/// The arguments of a typed Get or Set of a type no variable of this FMU has (Float32, Int8, …, Binary): with
/// value references it is an error naming the first and its type, without it does nothing.
pub unsafe fn no_variables_of<M: Model>(
    c: fmi3Instance,
    function: &str,
    mask: State,
    vr: *const fmi3ValueReference,
    nvr: usize,
    ty_name: &str,
) -> fmi3Status {
    status3(unsafe {
        guard::<M>(c, function, mask, |inst| {
            let Some(refs) = slice(vr, nvr) else { return null_arrays(inst, function, nvr) };
            if refs.is_empty() {
                return Status::Ok;
            }
            let layout = layout_of(inst);
            match check(inst, &layout, &refs[..1], None, ty_name, 0) {
                Err(message) => inst.fail(function, &message),
                Ok(()) => unreachable!("no variable has type {ty_name}"),
            }
        })
    })
}

/// Each (element of the dependent, independent variable, element of it) that output or state derivative
/// `dependent` depends on directly; elements are numbered from 1, 0 for a scalar.
fn dependencies_of<M: Model>(inst: &Instance<M>, dependent: u32) -> Result<Vec<(usize, u32, usize)>, String> {
    let layout = layout_of(inst);
    let table = &inst.definition.table;
    let Some(v) = layout.variable(dependent) else { return Err(format!("unknown value reference {dependent}")) };
    let unknown = v
        .elements()
        .next()
        .is_some_and(|s| table[s].causality == Causality::Output || table[s].derivative_of.is_some());
    if !unknown {
        return Err(format!("{} is neither an output nor a state derivative, whose dependencies are declared", v.name));
    }
    let element =
        |of: &Variable3, e: usize| if matches!(of.holds, Holds::Scalars { array: true, .. }) { e + 1 } else { 0 };
    let mut found = vec![];
    for (e, scalar) in v.elements().enumerate() {
        for &d in &table[scalar].dependencies {
            let (independent, k) = layout.owner(d);
            found.push((element(v, e), independent.value_reference, element(independent, k)));
        }
    }
    Ok(found)
}

/// # Safety
/// The arguments of `fmi3GetNumberOfVariableDependencies`.
pub unsafe fn number_of_variable_dependencies<M: Model>(c: fmi3Instance, dependent: u32, n: *mut usize) -> fmi3Status {
    const F: &str = "fmi3GetNumberOfVariableDependencies";
    status3(unsafe {
        guard::<M>(c, F, ANY_BUT_FATAL, |inst| {
            if n.is_null() {
                return null_array(inst, F, "nDependencies", 1);
            }
            match dependencies_of(inst, dependent) {
                Ok(found) => {
                    *n = found.len();
                    Status::Ok
                }
                Err(message) => inst.fail(F, &message),
            }
        })
    })
}

/// # Safety
/// The arguments of `fmi3GetVariableDependencies`: four arrays of `n` elements.
pub unsafe fn variable_dependencies<M: Model>(
    c: fmi3Instance,
    dependent: u32,
    element_of_dependent: *mut usize,
    independents: *mut u32,
    element_of_independent: *mut usize,
    kinds: *mut sys::fmi3DependencyKind,
    n: usize,
) -> fmi3Status {
    const F: &str = "fmi3GetVariableDependencies";
    status3(unsafe {
        guard::<M>(c, F, ANY_BUT_FATAL, |inst| {
            let arrays = (
                slice_mut(element_of_dependent, n),
                slice_mut(independents, n),
                slice_mut(element_of_independent, n),
                slice_mut(kinds, n),
            );
            let (Some(ed), Some(ind), Some(ei), Some(kind)) = arrays else {
                return null_array(inst, F, "one of the four result arrays", n);
            };
            let found = match dependencies_of(inst, dependent) {
                Ok(found) => found,
                Err(message) => return inst.fail(F, &message),
            };
            if found.len() != n {
                let message =
                    format!("nDependencies = {n}, but there are {} (fmi3GetNumberOfVariableDependencies)", found.len());
                return inst.fail(F, &message);
            }
            for (k, (e, independent, i)) in found.into_iter().enumerate() {
                ed[k] = e;
                ind[k] = independent;
                ei[k] = i;
                kind[k] = sys::fmi3Dependent;
            }
            Status::Ok
        })
    })
}

/// The table's scalars of the variables `refs`, for the directional derivative.
fn scalars_of<M: Model>(inst: &Instance<M>, what: &str, refs: &[u32]) -> Result<Vec<u32>, String> {
    let layout = layout_of(inst);
    let mut scalars = vec![];
    for &vr in refs {
        match layout.variable(vr) {
            Some(v @ Variable3 { holds: Holds::Scalars { .. }, .. }) => {
                scalars.extend_from_slice(layout.scalar_refs(v))
            }
            Some(v) => return Err(format!("{what} {vr} ({}) has no directional derivative", v.name)),
            None => return Err(format!("{what}: unknown value reference {vr}")),
        }
    }
    Ok(scalars)
}

/// # Safety
/// The arguments of `fmi3GetDirectionalDerivative`.
#[allow(clippy::too_many_arguments)]
pub unsafe fn get_directional_derivative<M: Model>(
    c: fmi3Instance,
    unknowns: *const u32,
    n_unknowns: usize,
    knowns: *const u32,
    n_knowns: usize,
    seed: *const f64,
    n_seed: usize,
    sensitivity: *mut f64,
    n_sensitivity: usize,
) -> fmi3Status {
    const F: &str = "fmi3GetDirectionalDerivative";
    if !M::PROVIDES_DIRECTIONAL_DERIVATIVE {
        return status3(unsafe { super::export::unsupported::<M>(c, F, "providesDirectionalDerivatives") });
    }
    status3(unsafe {
        guard::<M>(c, F, GET_DIRECTIONAL_DERIVATIVE, |inst| {
            let arrays = (slice(unknowns, n_unknowns), slice(knowns, n_knowns), slice(seed, n_seed));
            let (Some(unknowns), Some(knowns), Some(seed)) = arrays else {
                return null_array(inst, F, "unknowns, knowns or seed", n_unknowns.max(n_knowns));
            };
            let Some(out) = slice_mut(sensitivity, n_sensitivity) else {
                return null_array(inst, F, "sensitivity", n_sensitivity);
            };
            let (unknown_scalars, known_scalars) =
                match (scalars_of(inst, "unknown", unknowns), scalars_of(inst, "known", knowns)) {
                    (Ok(u), Ok(k)) => (u, k),
                    (Err(message), _) | (_, Err(message)) => return inst.fail(F, &message),
                };
            if known_scalars.len() != n_seed || unknown_scalars.len() != n_sensitivity {
                let message = format!(
                    "nSeed = {n_seed} and nSensitivity = {n_sensitivity}, but the knowns hold {} values and the unknowns {}",
                    known_scalars.len(),
                    unknown_scalars.len()
                );
                return inst.fail(F, &message);
            }
            inst.get_directional_derivative(&unknown_scalars, &known_scalars, seed, out)
        })
    })
}

/// # Safety
/// `c` from `instantiate::<M>`: a function of something this FMU does not have (clocks, configuration mode,
/// adjoint derivatives…), refused and logged.
pub unsafe fn unsupported<M: Model>(c: fmi3Instance, function: &str, why: &str) -> fmi3Status {
    status3(unsafe { guard::<M>(c, function, ANY_BUT_FATAL, |i| i.reject(function, why)) })
}

/// Writes `value` through `p` if the master passed a pointer.
unsafe fn put<T>(p: *mut T, value: T) {
    if !p.is_null() {
        // SAFETY: a non-NULL output pointer of the master's.
        unsafe { *p = value }
    }
}

/// # Safety
/// The arguments of `fmi3UpdateDiscreteStates`: six output pointers.
#[allow(clippy::too_many_arguments)]
pub unsafe fn update_discrete_states<M: Model>(
    c: fmi3Instance,
    needs_update: *mut fmi3Boolean,
    terminate: *mut fmi3Boolean,
    nominals_changed: *mut fmi3Boolean,
    values_changed: *mut fmi3Boolean,
    next_time_defined: *mut fmi3Boolean,
    next_time: *mut fmi3Float64,
) -> fmi3Status {
    const F: &str = "fmi3UpdateDiscreteStates";
    status3(unsafe {
        guard_for::<M>(c, F, NEW_DISCRETE_STATES, Interface::ModelExchange, |inst| {
            match inst.new_discrete_states() {
                Ok(update) => {
                    // Each model's event handling is complete in one iteration.
                    put(needs_update, false);
                    put(terminate, update.terminate);
                    put(nominals_changed, false);
                    put(values_changed, update.states_changed);
                    put(next_time_defined, update.next_event_time.is_some());
                    put(next_time, update.next_event_time.unwrap_or(0.0));
                    Status::Ok
                }
                Err(status) => status,
            }
        })
    })
}

/// # Safety
/// The arguments of `fmi3CompletedIntegratorStep`.
pub unsafe fn completed_integrator_step<M: Model>(
    c: fmi3Instance,
    enter_event_mode: *mut fmi3Boolean,
    terminate: *mut fmi3Boolean,
) -> fmi3Status {
    status3(unsafe {
        guard_for::<M>(c, "fmi3CompletedIntegratorStep", COMPLETED_INTEGRATOR_STEP, Interface::ModelExchange, |_| {
            // No model here has step events (needsCompletedIntegratorStep="false").
            put(enter_event_mode, false);
            put(terminate, false);
            Status::Ok
        })
    })
}

/// # Safety
/// `n` a valid pointer; `count` reads the number from the model's table.
pub unsafe fn number_of<M: Model>(
    c: fmi3Instance,
    function: &str,
    n: *mut usize,
    count: fn(&Instance<M>) -> usize,
) -> fmi3Status {
    status3(unsafe {
        guard::<M>(c, function, ANY_BUT_FATAL, |inst| {
            if n.is_null() {
                return null_array(inst, function, "the count", 1);
            }
            *n = count(inst);
            Status::Ok
        })
    })
}

/// # Safety
/// The arguments of `fmi3DoStep`.
#[allow(clippy::too_many_arguments)]
pub unsafe fn do_step<M: Model>(
    c: fmi3Instance,
    current: fmi3Float64,
    h: fmi3Float64,
    event_handling_needed: *mut fmi3Boolean,
    terminate: *mut fmi3Boolean,
    early_return: *mut fmi3Boolean,
    last_successful_time: *mut fmi3Float64,
) -> fmi3Status {
    status3(unsafe {
        guard_for::<M>(c, "fmi3DoStep", STEP_COMPLETE, Interface::CoSimulation, |inst| {
            let status = inst.do_step(current, h);
            put(event_handling_needed, false);
            put(terminate, inst.end_requested);
            put(early_return, false);
            put(last_successful_time, inst.core.last_successful_time);
            // FMI 3.0 ends a step that reached the model's end normally, saying terminateSimulation.
            if inst.end_requested && status == Status::Discard {
                Status::Ok
            } else {
                status
            }
        })
    })
}

/// # Safety
/// `c` from `instantiate::<M>`. Co-simulation event mode is not offered (hasEventMode="false"), so no state
/// allows it.
pub unsafe fn enter_step_mode<M: Model>(c: fmi3Instance) -> fmi3Status {
    status3(unsafe {
        guard_for::<M>(c, "fmi3EnterStepMode", EVENT_MODE, Interface::CoSimulation, |i| {
            i.reject("fmi3EnterStepMode", "this FMU has no co-simulation event mode")
        })
    })
}

/// # Safety
/// `p` NULL or a NUL-terminated string: the value fmi3SetString sets.
pub unsafe fn string_value(p: fmi3String) -> Result<Value, String> {
    match unsafe { c_str(p) } {
        Some(s) => Ok(Value::String(s.to_owned())),
        None => Err("a string value is NULL or not UTF-8".into()),
    }
}
/// Checks each stamped function against the standard's function type (for [`export_fmu3!`]).
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi3_signatures {
    ($($ty:ident = $f:ident),* $(,)?) => {
        const _: () = {
            $(let _: $crate::export3::sys::$ty = $f;)*
        };
    };
}

/// Stamps an FMI 3.0 typed Get or Set of a type no variable of model `$m` has (for [`export_fmu3!`]).
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi3_no_such_type {
    ($m:ty, $name:ident, $values:ty, $mask:expr, $ty:literal) => {
        #[unsafe(no_mangle)]
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn $name(
            instance: $crate::export3::sys::fmi3Instance,
            valueReferences: *const $crate::export3::sys::fmi3ValueReference,
            nValueReferences: usize,
            _values: $values,
            _nValues: usize,
        ) -> $crate::export3::sys::fmi3Status {
            unsafe {
                $crate::export3::no_variables_of::<$m>(
                    instance,
                    stringify!($name),
                    $mask,
                    valueReferences,
                    nValueReferences,
                    $ty,
                )
            }
        }
    };
}

/// Stamps the FMI 3.0 Get or Set of an integer type whose C values are the table's own (`$ty` names both the
/// [`VarType`] and the [`Value`] variant): Int32, Int64, UInt64 (for [`export_fmu3!`]).
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi3_integers {
    ($m:ty, get, $name:ident, $values:ty, $ty:ident) => {
        #[unsafe(no_mangle)]
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn $name(
            instance: $crate::export3::sys::fmi3Instance,
            valueReferences: *const $crate::export3::sys::fmi3ValueReference,
            nValueReferences: usize,
            values: $values,
            nValues: usize,
        ) -> $crate::export3::sys::fmi3Status {
            unsafe {
                $crate::export3::get::<$m, _>(
                    instance,
                    stringify!($name),
                    valueReferences,
                    nValueReferences,
                    values,
                    nValues,
                    $crate::variables::VarType::$ty,
                    |v, o, _| {
                        if let $crate::variables::Value::$ty(x) = v {
                            *o = *x
                        }
                    },
                )
            }
        }
    };
    ($m:ty, set, $name:ident, $values:ty, $ty:ident) => {
        #[unsafe(no_mangle)]
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn $name(
            instance: $crate::export3::sys::fmi3Instance,
            valueReferences: *const $crate::export3::sys::fmi3ValueReference,
            nValueReferences: usize,
            values: $values,
            nValues: usize,
        ) -> $crate::export3::sys::fmi3Status {
            unsafe {
                $crate::export3::set::<$m, _>(
                    instance,
                    stringify!($name),
                    $crate::instance::states::SET_DISCRETE,
                    valueReferences,
                    nValueReferences,
                    values,
                    nValues,
                    $crate::variables::VarType::$ty,
                    |x| Ok($crate::variables::Value::$ty(x)),
                )
            }
        }
    };
}

/// Stamps an FMI 3.0 function of the instance alone, the FMI 2.0 helper `$helper` (for [`export_fmu3!`]).
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi3_instance_only {
    ($m:ty, $name:ident, $helper:ident) => {
        #[unsafe(no_mangle)]
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn $name(
            instance: $crate::export3::sys::fmi3Instance,
        ) -> $crate::export3::sys::fmi3Status {
            $crate::export3::status3(unsafe { $crate::export::$helper::<$m>(instance) })
        }
    };
}

/// Stamps an FMI 3.0 clock function, refused: the FMU has no clocks (for [`export_fmu3!`]).
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi3_no_clocks {
    ($m:ty, $name:ident($($t:ty),* $(,)?)) => {
        #[unsafe(no_mangle)]
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn $name(instance: $crate::export3::sys::fmi3Instance, $(_: $t),*) -> $crate::export3::sys::fmi3Status {
            unsafe { $crate::export3::unsupported::<$m>(instance, stringify!($name), "this FMU has no clocks") }
        }
    };
}

/// Exports the 75 FMI 3.0 functions (common, co-simulation, model exchange and, refused, scheduled execution)
/// for model type `$model` from a cdylib, beside the FMI 2.0 ones of [`export_fmu!`](crate::export_fmu).
#[macro_export]
macro_rules! export_fmu3 {
    ($model:ty) => {
        const _: () = {
            use ::std::ffi::c_char;
            use $crate::export as x2;
            use $crate::export3 as x;
            use $crate::export3::sys as s;
            use $crate::instance::states as m;
            use $crate::instance::Interface as I;
            $crate::release_at_unload!();
            use $crate::variables::{Value as V, VarType as T};
            type M = $model;
            fn st(code: $crate::fmi2_sys::fmi2Status) -> s::fmi3Status {
                x::status3(code)
            }

            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub extern "C" fn fmi3GetVersion() -> *const c_char {
                x::version()
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi3SetDebugLogging(
                instance: s::fmi3Instance,
                loggingOn: s::fmi3Boolean,
                nCategories: usize,
                categories: *const s::fmi3String,
            ) -> s::fmi3Status {
                st(unsafe { x2::set_debug_logging::<M>(instance, loggingOn as _, nCategories, categories as *const _) })
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi3InstantiateModelExchange(
                instanceName: s::fmi3String,
                instantiationToken: s::fmi3String,
                resourcePath: s::fmi3String,
                _visible: s::fmi3Boolean,
                loggingOn: s::fmi3Boolean,
                instanceEnvironment: s::fmi3InstanceEnvironment,
                logMessage: s::fmi3LogMessageCallback,
            ) -> s::fmi3Instance {
                unsafe {
                    x::instantiate::<M>(
                        I::ModelExchange,
                        instanceName,
                        instantiationToken,
                        resourcePath,
                        loggingOn,
                        instanceEnvironment,
                        logMessage,
                        None,
                    )
                }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi3InstantiateCoSimulation(
                instanceName: s::fmi3String,
                instantiationToken: s::fmi3String,
                resourcePath: s::fmi3String,
                _visible: s::fmi3Boolean,
                loggingOn: s::fmi3Boolean,
                eventModeUsed: s::fmi3Boolean,
                _earlyReturnAllowed: s::fmi3Boolean,
                _requiredIntermediateVariables: *const s::fmi3ValueReference,
                nRequiredIntermediateVariables: usize,
                instanceEnvironment: s::fmi3InstanceEnvironment,
                logMessage: s::fmi3LogMessageCallback,
                _intermediateUpdate: s::fmi3IntermediateUpdateCallback,
            ) -> s::fmi3Instance {
                unsafe {
                    x::instantiate::<M>(
                        I::CoSimulation,
                        instanceName,
                        instantiationToken,
                        resourcePath,
                        loggingOn,
                        instanceEnvironment,
                        logMessage,
                        x::co_simulation_refusal(eventModeUsed, nRequiredIntermediateVariables),
                    )
                }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi3InstantiateScheduledExecution(
                _instanceName: s::fmi3String,
                _instantiationToken: s::fmi3String,
                _resourcePath: s::fmi3String,
                _visible: s::fmi3Boolean,
                _loggingOn: s::fmi3Boolean,
                instanceEnvironment: s::fmi3InstanceEnvironment,
                logMessage: s::fmi3LogMessageCallback,
                _clockUpdate: s::fmi3ClockUpdateCallback,
                _lockPreemption: s::fmi3LockPreemptionCallback,
                _unlockPreemption: s::fmi3UnlockPreemptionCallback,
            ) -> s::fmi3Instance {
                unsafe { x::instantiate_scheduled_execution::<M>(instanceEnvironment, logMessage) }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi3FreeInstance(instance: s::fmi3Instance) {
                unsafe { x2::free_instance::<M>(instance) }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi3EnterInitializationMode(
                instance: s::fmi3Instance,
                toleranceDefined: s::fmi3Boolean,
                tolerance: s::fmi3Float64,
                startTime: s::fmi3Float64,
                stopTimeDefined: s::fmi3Boolean,
                stopTime: s::fmi3Float64,
            ) -> s::fmi3Status {
                unsafe {
                    x::enter_initialization_mode::<M>(
                        instance,
                        toleranceDefined,
                        tolerance,
                        startTime,
                        stopTimeDefined,
                        stopTime,
                    )
                }
            }
            $crate::__fmi3_instance_only!(M, fmi3ExitInitializationMode, exit_initialization_mode);
            $crate::__fmi3_instance_only!(M, fmi3EnterEventMode, enter_event_mode);
            $crate::__fmi3_instance_only!(M, fmi3Terminate, terminate);
            $crate::__fmi3_instance_only!(M, fmi3Reset, reset);
            $crate::__fmi3_no_such_type!(M, fmi3GetFloat32, *mut s::fmi3Float32, $crate::export3::GET, "Float32");
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi3GetFloat64(
                instance: s::fmi3Instance,
                valueReferences: *const s::fmi3ValueReference,
                nValueReferences: usize,
                values: *mut s::fmi3Float64,
                nValues: usize,
            ) -> s::fmi3Status {
                unsafe { x::get_float64::<M>(instance, valueReferences, nValueReferences, values, nValues) }
            }
            $crate::__fmi3_no_such_type!(M, fmi3GetInt8, *mut s::fmi3Int8, $crate::export3::GET, "Int8");
            $crate::__fmi3_no_such_type!(M, fmi3GetUInt8, *mut s::fmi3UInt8, $crate::export3::GET, "UInt8");
            $crate::__fmi3_no_such_type!(M, fmi3GetInt16, *mut s::fmi3Int16, $crate::export3::GET, "Int16");
            $crate::__fmi3_no_such_type!(M, fmi3GetUInt16, *mut s::fmi3UInt16, $crate::export3::GET, "UInt16");
            $crate::__fmi3_integers!(M, get, fmi3GetInt32, *mut s::fmi3Int32, Integer);
            $crate::__fmi3_no_such_type!(M, fmi3GetUInt32, *mut s::fmi3UInt32, $crate::export3::GET, "UInt32");
            $crate::__fmi3_integers!(M, get, fmi3GetInt64, *mut s::fmi3Int64, Int64);
            $crate::__fmi3_integers!(M, get, fmi3GetUInt64, *mut s::fmi3UInt64, UInt64);
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi3GetBoolean(
                instance: s::fmi3Instance,
                valueReferences: *const s::fmi3ValueReference,
                nValueReferences: usize,
                values: *mut s::fmi3Boolean,
                nValues: usize,
            ) -> s::fmi3Status {
                unsafe {
                    x::get::<M, _>(
                        instance,
                        "fmi3GetBoolean",
                        valueReferences,
                        nValueReferences,
                        values,
                        nValues,
                        T::Boolean,
                        |v, o, _| {
                            if let V::Boolean(x) = v {
                                *o = *x
                            }
                        },
                    )
                }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi3GetString(
                instance: s::fmi3Instance,
                valueReferences: *const s::fmi3ValueReference,
                nValueReferences: usize,
                values: *mut s::fmi3String,
                nValues: usize,
            ) -> s::fmi3Status {
                unsafe {
                    x::get::<M, _>(
                        instance,
                        "fmi3GetString",
                        valueReferences,
                        nValueReferences,
                        values,
                        nValues,
                        T::String,
                        |v, o, cache| {
                            if let V::String(t) = v {
                                cache.push(::std::ffi::CString::new(t.as_str()).unwrap_or_default());
                                *o = cache.last().expect("just pushed").as_ptr();
                            }
                        },
                    )
                }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi3GetBinary(
                instance: s::fmi3Instance,
                valueReferences: *const s::fmi3ValueReference,
                nValueReferences: usize,
                _valueSizes: *mut usize,
                _values: *mut s::fmi3Binary,
                _nValues: usize,
            ) -> s::fmi3Status {
                unsafe {
                    x::no_variables_of::<M>(
                        instance,
                        "fmi3GetBinary",
                        x::GET,
                        valueReferences,
                        nValueReferences,
                        "Binary",
                    )
                }
            }
            $crate::__fmi3_no_clocks!(M, fmi3GetClock(*const s::fmi3ValueReference, usize, *mut s::fmi3Clock));
            $crate::__fmi3_no_such_type!(
                M,
                fmi3SetFloat32,
                *const s::fmi3Float32,
                $crate::instance::states::SET_DISCRETE,
                "Float32"
            );
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi3SetFloat64(
                instance: s::fmi3Instance,
                valueReferences: *const s::fmi3ValueReference,
                nValueReferences: usize,
                values: *const s::fmi3Float64,
                nValues: usize,
            ) -> s::fmi3Status {
                unsafe { x::set_float64::<M>(instance, m::SET, valueReferences, nValueReferences, values, nValues) }
            }
            $crate::__fmi3_no_such_type!(
                M,
                fmi3SetInt8,
                *const s::fmi3Int8,
                $crate::instance::states::SET_DISCRETE,
                "Int8"
            );
            $crate::__fmi3_no_such_type!(
                M,
                fmi3SetUInt8,
                *const s::fmi3UInt8,
                $crate::instance::states::SET_DISCRETE,
                "UInt8"
            );
            $crate::__fmi3_no_such_type!(
                M,
                fmi3SetInt16,
                *const s::fmi3Int16,
                $crate::instance::states::SET_DISCRETE,
                "Int16"
            );
            $crate::__fmi3_no_such_type!(
                M,
                fmi3SetUInt16,
                *const s::fmi3UInt16,
                $crate::instance::states::SET_DISCRETE,
                "UInt16"
            );
            $crate::__fmi3_integers!(M, set, fmi3SetInt32, *const s::fmi3Int32, Integer);
            $crate::__fmi3_no_such_type!(
                M,
                fmi3SetUInt32,
                *const s::fmi3UInt32,
                $crate::instance::states::SET_DISCRETE,
                "UInt32"
            );
            $crate::__fmi3_integers!(M, set, fmi3SetInt64, *const s::fmi3Int64, Int64);
            $crate::__fmi3_integers!(M, set, fmi3SetUInt64, *const s::fmi3UInt64, UInt64);
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi3SetBoolean(
                instance: s::fmi3Instance,
                valueReferences: *const s::fmi3ValueReference,
                nValueReferences: usize,
                values: *const s::fmi3Boolean,
                nValues: usize,
            ) -> s::fmi3Status {
                unsafe {
                    x::set::<M, _>(
                        instance,
                        "fmi3SetBoolean",
                        m::SET_DISCRETE,
                        valueReferences,
                        nValueReferences,
                        values,
                        nValues,
                        T::Boolean,
                        |x| Ok(V::Boolean(x)),
                    )
                }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi3SetString(
                instance: s::fmi3Instance,
                valueReferences: *const s::fmi3ValueReference,
                nValueReferences: usize,
                values: *const s::fmi3String,
                nValues: usize,
            ) -> s::fmi3Status {
                unsafe {
                    x::set::<M, _>(
                        instance,
                        "fmi3SetString",
                        m::SET_DISCRETE,
                        valueReferences,
                        nValueReferences,
                        values,
                        nValues,
                        T::String,
                        |x| unsafe { x::string_value(x) },
                    )
                }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi3SetBinary(
                instance: s::fmi3Instance,
                valueReferences: *const s::fmi3ValueReference,
                nValueReferences: usize,
                _valueSizes: *const usize,
                _values: *const s::fmi3Binary,
                _nValues: usize,
            ) -> s::fmi3Status {
                unsafe {
                    x::no_variables_of::<M>(
                        instance,
                        "fmi3SetBinary",
                        m::SET_DISCRETE,
                        valueReferences,
                        nValueReferences,
                        "Binary",
                    )
                }
            }
            $crate::__fmi3_no_clocks!(M, fmi3SetClock(*const s::fmi3ValueReference, usize, *const s::fmi3Clock));
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi3GetNumberOfVariableDependencies(
                instance: s::fmi3Instance,
                valueReference: s::fmi3ValueReference,
                nDependencies: *mut usize,
            ) -> s::fmi3Status {
                unsafe { x::number_of_variable_dependencies::<M>(instance, valueReference, nDependencies) }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi3GetVariableDependencies(
                instance: s::fmi3Instance,
                dependent: s::fmi3ValueReference,
                elementIndicesOfDependent: *mut usize,
                independents: *mut s::fmi3ValueReference,
                elementIndicesOfIndependents: *mut usize,
                dependencyKinds: *mut s::fmi3DependencyKind,
                nDependencies: usize,
            ) -> s::fmi3Status {
                unsafe {
                    x::variable_dependencies::<M>(
                        instance,
                        dependent,
                        elementIndicesOfDependent,
                        independents,
                        elementIndicesOfIndependents,
                        dependencyKinds,
                        nDependencies,
                    )
                }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi3GetFMUState(
                instance: s::fmi3Instance,
                FMUState: *mut s::fmi3FMUState,
            ) -> s::fmi3Status {
                st(unsafe { x2::get_fmu_state::<M>(instance, FMUState) })
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi3SetFMUState(
                instance: s::fmi3Instance,
                FMUState: s::fmi3FMUState,
            ) -> s::fmi3Status {
                st(unsafe { x2::set_fmu_state::<M>(instance, FMUState) })
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi3FreeFMUState(
                instance: s::fmi3Instance,
                FMUState: *mut s::fmi3FMUState,
            ) -> s::fmi3Status {
                st(unsafe { x2::free_fmu_state::<M>(instance, FMUState) })
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi3SerializedFMUStateSize(
                instance: s::fmi3Instance,
                FMUState: s::fmi3FMUState,
                size: *mut usize,
            ) -> s::fmi3Status {
                st(unsafe { x2::serialized_fmu_state_size::<M>(instance, FMUState, size) })
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi3SerializeFMUState(
                instance: s::fmi3Instance,
                FMUState: s::fmi3FMUState,
                serializedState: *mut s::fmi3Byte,
                size: usize,
            ) -> s::fmi3Status {
                st(unsafe { x2::serialize_fmu_state::<M>(instance, FMUState, serializedState as *mut _, size) })
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi3DeserializeFMUState(
                instance: s::fmi3Instance,
                serializedState: *const s::fmi3Byte,
                size: usize,
                FMUState: *mut s::fmi3FMUState,
            ) -> s::fmi3Status {
                st(unsafe { x2::de_serialize_fmu_state::<M>(instance, serializedState as *const _, size, FMUState) })
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi3GetDirectionalDerivative(
                instance: s::fmi3Instance,
                unknowns: *const s::fmi3ValueReference,
                nUnknowns: usize,
                knowns: *const s::fmi3ValueReference,
                nKnowns: usize,
                seed: *const s::fmi3Float64,
                nSeed: usize,
                sensitivity: *mut s::fmi3Float64,
                nSensitivity: usize,
            ) -> s::fmi3Status {
                unsafe {
                    x::get_directional_derivative::<M>(
                        instance,
                        unknowns,
                        nUnknowns,
                        knowns,
                        nKnowns,
                        seed,
                        nSeed,
                        sensitivity,
                        nSensitivity,
                    )
                }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi3GetAdjointDerivative(
                instance: s::fmi3Instance,
                _unknowns: *const s::fmi3ValueReference,
                _nUnknowns: usize,
                _knowns: *const s::fmi3ValueReference,
                _nKnowns: usize,
                _seed: *const s::fmi3Float64,
                _nSeed: usize,
                _sensitivity: *mut s::fmi3Float64,
                _nSensitivity: usize,
            ) -> s::fmi3Status {
                unsafe {
                    x::unsupported::<M>(
                        instance,
                        "fmi3GetAdjointDerivative",
                        "not supported (providesAdjointDerivatives is not declared in modelDescription.xml)",
                    )
                }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi3EnterConfigurationMode(instance: s::fmi3Instance) -> s::fmi3Status {
                unsafe {
                    x::unsupported::<M>(
                        instance,
                        "fmi3EnterConfigurationMode",
                        "this FMU has no structural parameters, so no configuration mode",
                    )
                }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi3ExitConfigurationMode(instance: s::fmi3Instance) -> s::fmi3Status {
                unsafe {
                    x::unsupported::<M>(
                        instance,
                        "fmi3ExitConfigurationMode",
                        "this FMU has no structural parameters, so no configuration mode",
                    )
                }
            }
            $crate::__fmi3_no_clocks!(
                M,
                fmi3GetIntervalDecimal(
                    *const s::fmi3ValueReference,
                    usize,
                    *mut s::fmi3Float64,
                    *mut s::fmi3IntervalQualifier,
                )
            );
            $crate::__fmi3_no_clocks!(
                M,
                fmi3GetIntervalFraction(
                    *const s::fmi3ValueReference,
                    usize,
                    *mut s::fmi3UInt64,
                    *mut s::fmi3UInt64,
                    *mut s::fmi3IntervalQualifier,
                )
            );
            $crate::__fmi3_no_clocks!(M, fmi3GetShiftDecimal(*const s::fmi3ValueReference, usize, *mut s::fmi3Float64));
            $crate::__fmi3_no_clocks!(
                M,
                fmi3GetShiftFraction(*const s::fmi3ValueReference, usize, *mut s::fmi3UInt64, *mut s::fmi3UInt64)
            );
            $crate::__fmi3_no_clocks!(
                M,
                fmi3SetIntervalDecimal(*const s::fmi3ValueReference, usize, *const s::fmi3Float64)
            );
            $crate::__fmi3_no_clocks!(
                M,
                fmi3SetIntervalFraction(
                    *const s::fmi3ValueReference,
                    usize,
                    *const s::fmi3UInt64,
                    *const s::fmi3UInt64,
                )
            );
            $crate::__fmi3_no_clocks!(
                M,
                fmi3SetShiftDecimal(*const s::fmi3ValueReference, usize, *const s::fmi3Float64)
            );
            $crate::__fmi3_no_clocks!(
                M,
                fmi3SetShiftFraction(*const s::fmi3ValueReference, usize, *const s::fmi3UInt64, *const s::fmi3UInt64)
            );
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi3EvaluateDiscreteStates(instance: s::fmi3Instance) -> s::fmi3Status {
                unsafe {
                    x::unsupported::<M>(
                        instance,
                        "fmi3EvaluateDiscreteStates",
                        "not supported (providesEvaluateDiscreteStates is not declared in modelDescription.xml)",
                    )
                }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi3UpdateDiscreteStates(
                instance: s::fmi3Instance,
                discreteStatesNeedUpdate: *mut s::fmi3Boolean,
                terminateSimulation: *mut s::fmi3Boolean,
                nominalsOfContinuousStatesChanged: *mut s::fmi3Boolean,
                valuesOfContinuousStatesChanged: *mut s::fmi3Boolean,
                nextEventTimeDefined: *mut s::fmi3Boolean,
                nextEventTime: *mut s::fmi3Float64,
            ) -> s::fmi3Status {
                unsafe {
                    x::update_discrete_states::<M>(
                        instance,
                        discreteStatesNeedUpdate,
                        terminateSimulation,
                        nominalsOfContinuousStatesChanged,
                        valuesOfContinuousStatesChanged,
                        nextEventTimeDefined,
                        nextEventTime,
                    )
                }
            }
            $crate::__fmi3_instance_only!(M, fmi3EnterContinuousTimeMode, enter_continuous_time_mode);
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi3CompletedIntegratorStep(
                instance: s::fmi3Instance,
                _noSetFMUStatePriorToCurrentPoint: s::fmi3Boolean,
                enterEventMode: *mut s::fmi3Boolean,
                terminateSimulation: *mut s::fmi3Boolean,
            ) -> s::fmi3Status {
                unsafe { x::completed_integrator_step::<M>(instance, enterEventMode, terminateSimulation) }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi3SetTime(instance: s::fmi3Instance, time: s::fmi3Float64) -> s::fmi3Status {
                st(unsafe { x2::set_time::<M>(instance, time) })
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi3SetContinuousStates(
                instance: s::fmi3Instance,
                continuousStates: *const s::fmi3Float64,
                nContinuousStates: usize,
            ) -> s::fmi3Status {
                st(unsafe { x2::set_continuous_states::<M>(instance, continuousStates, nContinuousStates) })
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi3GetContinuousStateDerivatives(
                instance: s::fmi3Instance,
                derivatives: *mut s::fmi3Float64,
                nContinuousStates: usize,
            ) -> s::fmi3Status {
                st(unsafe { x2::get_derivatives::<M>(instance, derivatives, nContinuousStates) })
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi3GetEventIndicators(
                instance: s::fmi3Instance,
                eventIndicators: *mut s::fmi3Float64,
                nEventIndicators: usize,
            ) -> s::fmi3Status {
                st(unsafe { x2::get_event_indicators::<M>(instance, eventIndicators, nEventIndicators) })
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi3GetContinuousStates(
                instance: s::fmi3Instance,
                continuousStates: *mut s::fmi3Float64,
                nContinuousStates: usize,
            ) -> s::fmi3Status {
                st(unsafe { x2::get_continuous_states::<M>(instance, continuousStates, nContinuousStates) })
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi3GetNominalsOfContinuousStates(
                instance: s::fmi3Instance,
                nominals: *mut s::fmi3Float64,
                nContinuousStates: usize,
            ) -> s::fmi3Status {
                st(unsafe { x2::get_nominals::<M>(instance, nominals, nContinuousStates) })
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi3GetNumberOfEventIndicators(
                instance: s::fmi3Instance,
                nEventIndicators: *mut usize,
            ) -> s::fmi3Status {
                unsafe {
                    x::number_of::<M>(instance, "fmi3GetNumberOfEventIndicators", nEventIndicators, |i| {
                        i.definition().table.event_indicators
                    })
                }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi3GetNumberOfContinuousStates(
                instance: s::fmi3Instance,
                nContinuousStates: *mut usize,
            ) -> s::fmi3Status {
                unsafe {
                    x::number_of::<M>(instance, "fmi3GetNumberOfContinuousStates", nContinuousStates, |i| {
                        i.definition().table.states.len()
                    })
                }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi3EnterStepMode(instance: s::fmi3Instance) -> s::fmi3Status {
                unsafe { x::enter_step_mode::<M>(instance) }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi3GetOutputDerivatives(
                instance: s::fmi3Instance,
                _valueReferences: *const s::fmi3ValueReference,
                _nValueReferences: usize,
                _orders: *const s::fmi3Int32,
                _values: *mut s::fmi3Float64,
                _nValues: usize,
            ) -> s::fmi3Status {
                unsafe {
                    x::unsupported::<M>(
                        instance,
                        "fmi3GetOutputDerivatives",
                        "not supported (maxOutputDerivativeOrder is not declared in modelDescription.xml)",
                    )
                }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi3DoStep(
                instance: s::fmi3Instance,
                currentCommunicationPoint: s::fmi3Float64,
                communicationStepSize: s::fmi3Float64,
                _noSetFMUStatePriorToCurrentPoint: s::fmi3Boolean,
                eventHandlingNeeded: *mut s::fmi3Boolean,
                terminateSimulation: *mut s::fmi3Boolean,
                earlyReturn: *mut s::fmi3Boolean,
                lastSuccessfulTime: *mut s::fmi3Float64,
            ) -> s::fmi3Status {
                unsafe {
                    x::do_step::<M>(
                        instance,
                        currentCommunicationPoint,
                        communicationStepSize,
                        eventHandlingNeeded,
                        terminateSimulation,
                        earlyReturn,
                        lastSuccessfulTime,
                    )
                }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi3ActivateModelPartition(
                instance: s::fmi3Instance,
                _clockReference: s::fmi3ValueReference,
                _activationTime: s::fmi3Float64,
            ) -> s::fmi3Status {
                unsafe {
                    x::unsupported::<M>(
                        instance,
                        "fmi3ActivateModelPartition",
                        "this FMU has no clocks and no scheduled-execution interface",
                    )
                }
            }

            // Each function against the standard's typedef: a signature drift is a compile error.
            $crate::__fmi3_signatures!(
                fmi3GetVersionTYPE = fmi3GetVersion,
                fmi3SetDebugLoggingTYPE = fmi3SetDebugLogging,
                fmi3InstantiateModelExchangeTYPE = fmi3InstantiateModelExchange,
                fmi3InstantiateCoSimulationTYPE = fmi3InstantiateCoSimulation,
                fmi3InstantiateScheduledExecutionTYPE = fmi3InstantiateScheduledExecution,
                fmi3FreeInstanceTYPE = fmi3FreeInstance,
                fmi3EnterInitializationModeTYPE = fmi3EnterInitializationMode,
                fmi3ExitInitializationModeTYPE = fmi3ExitInitializationMode,
                fmi3EnterEventModeTYPE = fmi3EnterEventMode,
                fmi3TerminateTYPE = fmi3Terminate,
                fmi3ResetTYPE = fmi3Reset,
                fmi3GetFloat32TYPE = fmi3GetFloat32,
                fmi3GetFloat64TYPE = fmi3GetFloat64,
                fmi3GetInt8TYPE = fmi3GetInt8,
                fmi3GetUInt8TYPE = fmi3GetUInt8,
                fmi3GetInt16TYPE = fmi3GetInt16,
                fmi3GetUInt16TYPE = fmi3GetUInt16,
                fmi3GetInt32TYPE = fmi3GetInt32,
                fmi3GetUInt32TYPE = fmi3GetUInt32,
                fmi3GetInt64TYPE = fmi3GetInt64,
                fmi3GetUInt64TYPE = fmi3GetUInt64,
                fmi3GetBooleanTYPE = fmi3GetBoolean,
                fmi3GetStringTYPE = fmi3GetString,
                fmi3GetBinaryTYPE = fmi3GetBinary,
                fmi3GetClockTYPE = fmi3GetClock,
                fmi3SetFloat32TYPE = fmi3SetFloat32,
                fmi3SetFloat64TYPE = fmi3SetFloat64,
                fmi3SetInt8TYPE = fmi3SetInt8,
                fmi3SetUInt8TYPE = fmi3SetUInt8,
                fmi3SetInt16TYPE = fmi3SetInt16,
                fmi3SetUInt16TYPE = fmi3SetUInt16,
                fmi3SetInt32TYPE = fmi3SetInt32,
                fmi3SetUInt32TYPE = fmi3SetUInt32,
                fmi3SetInt64TYPE = fmi3SetInt64,
                fmi3SetUInt64TYPE = fmi3SetUInt64,
                fmi3SetBooleanTYPE = fmi3SetBoolean,
                fmi3SetStringTYPE = fmi3SetString,
                fmi3SetBinaryTYPE = fmi3SetBinary,
                fmi3SetClockTYPE = fmi3SetClock,
                fmi3GetNumberOfVariableDependenciesTYPE = fmi3GetNumberOfVariableDependencies,
                fmi3GetVariableDependenciesTYPE = fmi3GetVariableDependencies,
                fmi3GetFMUStateTYPE = fmi3GetFMUState,
                fmi3SetFMUStateTYPE = fmi3SetFMUState,
                fmi3FreeFMUStateTYPE = fmi3FreeFMUState,
                fmi3SerializedFMUStateSizeTYPE = fmi3SerializedFMUStateSize,
                fmi3SerializeFMUStateTYPE = fmi3SerializeFMUState,
                fmi3DeserializeFMUStateTYPE = fmi3DeserializeFMUState,
                fmi3GetDirectionalDerivativeTYPE = fmi3GetDirectionalDerivative,
                fmi3GetAdjointDerivativeTYPE = fmi3GetAdjointDerivative,
                fmi3EnterConfigurationModeTYPE = fmi3EnterConfigurationMode,
                fmi3ExitConfigurationModeTYPE = fmi3ExitConfigurationMode,
                fmi3GetIntervalDecimalTYPE = fmi3GetIntervalDecimal,
                fmi3GetIntervalFractionTYPE = fmi3GetIntervalFraction,
                fmi3GetShiftDecimalTYPE = fmi3GetShiftDecimal,
                fmi3GetShiftFractionTYPE = fmi3GetShiftFraction,
                fmi3SetIntervalDecimalTYPE = fmi3SetIntervalDecimal,
                fmi3SetIntervalFractionTYPE = fmi3SetIntervalFraction,
                fmi3SetShiftDecimalTYPE = fmi3SetShiftDecimal,
                fmi3SetShiftFractionTYPE = fmi3SetShiftFraction,
                fmi3EvaluateDiscreteStatesTYPE = fmi3EvaluateDiscreteStates,
                fmi3UpdateDiscreteStatesTYPE = fmi3UpdateDiscreteStates,
                fmi3EnterContinuousTimeModeTYPE = fmi3EnterContinuousTimeMode,
                fmi3CompletedIntegratorStepTYPE = fmi3CompletedIntegratorStep,
                fmi3SetTimeTYPE = fmi3SetTime,
                fmi3SetContinuousStatesTYPE = fmi3SetContinuousStates,
                fmi3GetContinuousStateDerivativesTYPE = fmi3GetContinuousStateDerivatives,
                fmi3GetEventIndicatorsTYPE = fmi3GetEventIndicators,
                fmi3GetContinuousStatesTYPE = fmi3GetContinuousStates,
                fmi3GetNominalsOfContinuousStatesTYPE = fmi3GetNominalsOfContinuousStates,
                fmi3GetNumberOfEventIndicatorsTYPE = fmi3GetNumberOfEventIndicators,
                fmi3GetNumberOfContinuousStatesTYPE = fmi3GetNumberOfContinuousStates,
                fmi3EnterStepModeTYPE = fmi3EnterStepMode,
                fmi3GetOutputDerivativesTYPE = fmi3GetOutputDerivatives,
                fmi3DoStepTYPE = fmi3DoStep,
                fmi3ActivateModelPartitionTYPE = fmi3ActivateModelPartition,
            );
        };
    };
}
