//! One instantiated FMU and its calls, as safe methods that turn every non-OK status into a message that
//! names the instance and the function, with the FMU's own log attached. FMI 2.0 here; the same methods of an
//! FMI 3.0 instance are in [`fmi3`].

use std::ffi::{c_char, c_uint, c_void, CStr, CString};
use std::rc::Rc;
use std::sync::Mutex;

use fmi2_sys as s;

use crate::description::{ScalarVariable, VarType};
use crate::error::{fail, Error, Result, Status, LOG_LINES_SHOWN};
use crate::fmu::{Api, Fmu};
use crate::suggest::did_you_mean;

pub mod fmi3;

unsafe extern "C" {
    /// logger.c: formats the printf-style message and calls [`fmi_import_log_message`].
    fn fmi_import_logger(
        environment: *mut c_void,
        instance: *const c_char,
        status: c_uint,
        category: *const c_char,
        message: *const c_char,
        ...
    );
    /// The C library's allocator, handed to FMUs as their memory callbacks.
    fn calloc(n: usize, size: usize) -> *mut c_void;
    fn free(p: *mut c_void);
}

/// Where one instance's log goes: kept, and printed as it comes (warnings, or everything with `--log`).
#[derive(Debug, Default)]
pub struct LogSink {
    /// Print every message as it comes, not only warnings and errors.
    pub echo_all: bool,
    /// Every message so far, as `[status] category: text` lines.
    pub lines: Mutex<Vec<String>>,
    /// The instance's name, for FMI 3.0 (whose logger is not told it).
    pub instance: String,
    /// How many messages came with status Error or Fatal.
    pub errors: std::sync::atomic::AtomicUsize,
}

impl LogSink {
    /// The last `n` lines.
    pub fn tail(&self, n: usize) -> Vec<String> {
        let lines = self.lines.lock().map(|l| l.clone()).unwrap_or_default();
        lines[lines.len().saturating_sub(n)..].to_vec()
    }
}

/// Called by logger.c with the message already formatted; `environment` is the instance's [`LogSink`].
#[unsafe(no_mangle)]
pub extern "C" fn fmi_import_log_message(
    environment: *mut c_void,
    instance: *const c_char,
    status: c_uint,
    category: *const c_char,
    message: *const c_char,
) {
    let text = |p| unsafe { c_text(p) };
    let _ = std::panic::catch_unwind(|| {
        let instance = text(instance);
        if environment.is_null() {
            eprintln!("[{instance}] {} ({}): {}", Status::from_raw(status), text(category), text(message));
            return;
        }
        // SAFETY: the environment is the Box<LogSink> owned by the Slave that instantiated this FMU.
        let sink = unsafe { &*(environment as *const LogSink) };
        sink.push(&instance, status, &text(category), &text(message));
    });
}

/// An FMU's C string as text ("" for NULL).
///
/// # Safety
/// `p` is NULL or NUL-terminated.
pub(crate) unsafe fn c_text(p: *const c_char) -> String {
    if p.is_null() {
        String::new()
    } else {
        // SAFETY: the caller's promise.
        unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
    }
}

impl LogSink {
    /// Keeps one message, and prints it if it is a warning or `--log` asked for everything. Errors are not
    /// echoed: they come back in the error (or the discard) that reports the failed call.
    pub fn push(&self, instance: &str, status: c_uint, category: &str, message: &str) {
        let line = format!("[{instance}] {} ({category}): {message}", Status::from_raw(status));
        if status >= s::fmi2Error {
            self.errors.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        }
        if self.echo_all || status == s::fmi2Warning {
            eprintln!("{line}");
        }
        if let Ok(mut lines) = self.lines.lock() {
            lines.push(line);
        }
    }
}

use crate::value::Kind;
pub use crate::value::Value;

/// Parses `text` as a value of `var`'s exact type (command-line and SSP values): an integer within its type's
/// range, a Boolean `0`/`1`/`true`/`false`/`True`/`False`, a Binary's hex digits; refused naming the variable.
pub fn parse_value(var: &ScalarVariable, text: &str) -> Result<Value> {
    let kind = Kind::of(var);
    kind.parse(text).ok_or_else(|| fail!("{} is {}: cannot use \"{text}\"", var.name, kind.described()))
}

/// A list of Real scalars that a step loop gets or sets again and again (a connection's sources or targets, the
/// recorded columns of one component): built with [`Reals::push`], then [`Slave::prepare`]d once.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Reals {
    refs: Vec<u32>,
    /// FMI 3.0, where the list is whole Float64 variables in order: those variables' value references.
    whole: Option<Vec<u32>>,
}

impl Reals {
    /// Adds the scalar `value_reference` ([`ScalarVariable::value_reference`]); the list must be prepared again.
    pub fn push(&mut self, value_reference: u32) {
        self.refs.push(value_reference);
        self.whole = None;
    }

    /// The scalars, in order.
    pub fn refs(&self) -> &[u32] {
        &self.refs
    }
}

/// The outcome of a DoStep that did not fail.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum StepOutcome {
    /// The step was taken to its end.
    Completed,
    /// The FMU could not take the step; it stays at `last_successful_time`.
    Discarded {
        /// The time the instance reached.
        last_successful_time: f64,
    },
    /// The FMU asked the master to end the simulation (FMI 2.0: a Discard with fmi2Terminated; FMI 3.0:
    /// terminateSimulation), having reached `at`: a normal end, not a failure.
    Terminated {
        /// The time at which it asked.
        at: f64,
    },
}

/// What a master tells an instance of the run before initializing it.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Experiment {
    /// The start time, s.
    pub start: f64,
    /// The stop time, s, if the master promises one.
    pub stop: Option<f64>,
    /// The relative tolerance the FMU's own solver (co-simulation) or its algebraic solvers are to keep.
    pub tolerance: Option<f64>,
}

/// Which interface an instance serves.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Interface {
    /// The FMU integrates itself over each communication step (its DoStep).
    #[default]
    CoSimulation,
    /// The master integrates the instance's continuous states itself.
    ModelExchange,
}

/// What one model-exchange event iteration (fmi2NewDiscreteStates) reported.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EventInfo {
    /// Another event iteration is needed.
    pub new_discrete_states_needed: bool,
    /// The model asks to end the simulation.
    pub terminate: bool,
    /// The continuous states changed (the master reads them again).
    pub states_changed: bool,
    /// The time of the next time event, if the model knows one.
    pub next_event_time: Option<f64>,
}

/// One instance of an FMU, FMI 2.0 or 3.0, co-simulation or model exchange: each FMI call a safe method whose
/// error names the instance and the function and carries the FMU's log. Freed (and terminated if need be) on drop.
pub struct Slave {
    /// The instance's name, as instantiation was given it.
    pub name: String,
    /// The interface it was instantiated for.
    pub interface: Interface,
    /// Shared by every instance of this FMU in one thread (a sweep opens each FMU once per worker).
    pub fmu: Rc<Fmu>,
    pub(crate) component: *mut c_void,
    pub(crate) log: Box<LogSink>,
    /// FMI 3.0: the experiment, given to fmi3EnterInitializationMode.
    pub(crate) experiment: std::cell::Cell<Experiment>,
    /// FMI 3.0: room for a whole array when only some of its elements are read or written.
    pub(crate) scratch: std::cell::RefCell<Vec<f64>>,
    /// FMI 3.0: the value references of a batch of variables moved in one call (kept to allocate once).
    pub(crate) batch: std::cell::RefCell<Vec<u32>>,
    // Kept alive for the instance's lifetime: some FMUs keep the pointer although they should copy it.
    _callbacks: Box<s::fmi2CallbackFunctions>,
    _name_c: CString,
}

/// The callbacks a master hands to an FMU: the printf-style logger, whose messages land in `sink`, and the C
/// library's allocator. `sink` must outlive every instance created with them.
pub fn callbacks(sink: &LogSink) -> s::fmi2CallbackFunctions {
    s::fmi2CallbackFunctions {
        logger: Some(fmi_import_logger),
        allocateMemory: Some(calloc),
        freeMemory: Some(free),
        stepFinished: None,
        componentEnvironment: sink as *const LogSink as *mut c_void,
    }
}

impl Slave {
    /// fmi2Instantiate (or fmi3InstantiateCoSimulation / fmi3InstantiateModelExchange) of `fmu` as `name`;
    /// `logging_on` turns on the FMU's debug logging and prints every message.
    pub fn instantiate(fmu: Rc<Fmu>, name: &str, logging_on: bool, interface: Interface) -> Result<Slave> {
        let Some(binary) = fmu.binary(interface) else {
            let (declared, word) = match interface {
                Interface::CoSimulation => (fmu.description.co_simulation.is_some(), "co-simulation"),
                Interface::ModelExchange => (fmu.description.model_exchange.is_some(), "model exchange"),
            };
            let why =
                if declared { "it ships no binary of it for this platform" } else { "the FMU does not declare it" };
            return Err(fail!("{name} ({}): cannot run as {word}: {why}", fmu.shown));
        };
        let log = Box::new(LogSink {
            echo_all: logging_on,
            lines: Mutex::default(),
            instance: name.to_owned(),
            errors: Default::default(),
        });
        let callbacks = Box::new(callbacks(&log));
        let name_c = CString::new(name).map_err(|_| fail!("instance name {name:?} contains a NUL byte"))?;
        let guid = CString::new(fmu.description.guid.clone())
            .map_err(|_| fail!("{}: the GUID contains a NUL byte", fmu.path.display()))?;
        let resources = match binary.api {
            Api::Fmi2 { .. } => fmu.resource_uri(),
            Api::Fmi3(_) => fmu.resource_path(),
        };
        let resources = CString::new(resources).map_err(|_| fail!("resource path contains a NUL byte"))?;
        // One instantiation at a time in the process: an FMU may set up process-wide state on its first
        // instantiation without a lock of its own (pythonfmu's initialize CPython so, and two sweep workers
        // doing it at once abort the process). It costs nothing beside a run.
        static INSTANTIATING: Mutex<()> = Mutex::new(());
        let guard = INSTANTIATING.lock().unwrap_or_else(|poisoned| poisoned.into_inner());
        let component = match &binary.api {
            // SAFETY: all strings are NUL-terminated and outlive the call; callbacks outlives the instance.
            Api::Fmi2 { functions, .. } => unsafe {
                (functions.fmi2Instantiate)(
                    name_c.as_ptr(),
                    match interface {
                        Interface::CoSimulation => s::fmi2CoSimulation,
                        Interface::ModelExchange => s::fmi2ModelExchange,
                    },
                    guid.as_ptr(),
                    resources.as_ptr(),
                    &*callbacks,
                    0,
                    logging_on as s::fmi2Boolean,
                )
            },
            Api::Fmi3(functions) => unsafe {
                fmi3::instantiate(functions, interface, &name_c, &guid, &resources, logging_on, &log)
            },
        };
        drop(guard);
        if component.is_null() {
            return Err(Error::NotInstantiated {
                instance: name.to_owned(),
                fmu: fmu.path.clone(),
                log: log.tail(LOG_LINES_SHOWN),
            });
        }
        Ok(Slave {
            name: name.to_owned(),
            interface,
            fmu,
            component,
            log,
            experiment: std::cell::Cell::new(Experiment::default()),
            scratch: std::cell::RefCell::default(),
            batch: std::cell::RefCell::default(),
            _callbacks: callbacks,
            _name_c: name_c,
        })
    }

    /// The scalar named `name`; the error offers the nearest names.
    pub fn variable(&self, name: &str) -> Result<&ScalarVariable> {
        self.fmu.description.variable(name).ok_or_else(|| {
            let names = self.fmu.description.variables.iter().map(|v| v.name.as_str());
            fail!("{} ({}) has no variable {name}{}", self.name, self.fmu.shown, did_you_mean(name, names))
        })
    }

    /// The scalars `name` stands for: one variable, or every element of an FMI 3.0 array.
    pub fn elements(&self, name: &str) -> Result<&[ScalarVariable]> {
        match self.fmu.description.elements(name) {
            Some(found) => Ok(found),
            None => self.variable(name).map(std::slice::from_ref),
        }
    }

    /// Whether the instance can take a step of another length (model exchange: cablesim's solver takes any).
    pub fn can_handle_variable_step(&self) -> bool {
        self.interface == Interface::ModelExchange
            || self
                .fmu
                .description
                .co_simulation
                .as_ref()
                .is_some_and(|c| c.can_handle_variable_communication_step_size)
    }

    /// The functions of the binary this instance came from ([`Slave::instantiate`] checked it exists).
    fn api(&self) -> &Api {
        &self.fmu.binary(self.interface).expect("instantiated from this binary").api
    }

    pub(crate) fn check(&self, function: &str, status: s::fmi2Status) -> Result<()> {
        if status <= s::fmi2Warning {
            Ok(())
        } else {
            Err(Error::Fmi {
                instance: self.name.clone(),
                function: function.to_owned(),
                status: Status::from_raw(status),
                log: self.log.tail(LOG_LINES_SHOWN),
            })
        }
    }

    /// The FMI 2.0 functions (an FMI 2.0 instance), or the FMI 3.0 ones.
    fn fmi2(&self) -> Option<&s::Fmi2Functions> {
        match self.api() {
            Api::Fmi2 { functions, .. } => Some(functions),
            Api::Fmi3(_) => None,
        }
    }

    pub(crate) fn fmi3(&self) -> Option<&fmi3_sys::Fmi3Functions> {
        match self.api() {
            Api::Fmi2 { .. } => None,
            Api::Fmi3(functions) => Some(functions),
        }
    }

    /// fmi2SetupExperiment (FMI 3.0: kept for fmi3EnterInitializationMode).
    pub fn setup_experiment(&self, experiment: Experiment) -> Result<()> {
        let Some(f) = self.fmi2() else {
            self.experiment.set(experiment);
            return Ok(());
        };
        let Experiment { start, stop, tolerance } = experiment;
        let st = unsafe {
            (f.fmi2SetupExperiment)(
                self.component,
                tolerance.is_some() as s::fmi2Boolean,
                tolerance.unwrap_or(0.0),
                start,
                stop.is_some() as s::fmi2Boolean,
                stop.unwrap_or(0.0),
            )
        };
        self.check("fmi2SetupExperiment", st)
    }

    /// fmi2EnterInitializationMode (FMI 3.0: with the experiment given to [`Slave::setup_experiment`]).
    pub fn enter_initialization_mode(&self) -> Result<()> {
        let Some(f) = self.fmi2() else { return self.enter_initialization_mode3() };
        let st = unsafe { (f.fmi2EnterInitializationMode)(self.component) };
        self.check("fmi2EnterInitializationMode", st)
    }

    /// fmi2ExitInitializationMode: an ME instance is then in event mode, a CS instance in step mode.
    pub fn exit_initialization_mode(&self) -> Result<()> {
        let Some(f) = self.fmi2() else {
            return self.call3("fmi3ExitInitializationMode", |f| f.fmi3ExitInitializationMode);
        };
        let st = unsafe { (f.fmi2ExitInitializationMode)(self.component) };
        self.check("fmi2ExitInitializationMode", st)
    }

    /// fmi2Terminate.
    pub fn terminate(&self) -> Result<()> {
        let Some(f) = self.fmi2() else { return self.call3("fmi3Terminate", |f| f.fmi3Terminate) };
        let st = unsafe { (f.fmi2Terminate)(self.component) };
        self.check("fmi2Terminate", st)
    }

    /// Prepares `reals` for [`Slave::get_reals`] and [`Slave::set_reals`] on this instance (or another of its
    /// FMU): FMI 3.0 moves a list that is whole Float64 variables, in order, in one call on their own value
    /// references, found here once instead of at every call.
    pub fn prepare(&self, reals: &mut Reals) {
        reals.whole = if self.fmi2().is_some() { None } else { self.whole_float64s(&reals.refs) };
    }

    /// The Reals of a prepared list, as [`Slave::get_real`] reads them.
    pub fn get_reals(&self, reals: &Reals, out: &mut [f64]) -> Result<()> {
        match &reals.whole {
            Some(vrs) => self.read_float64s(vrs, out),
            None => self.get_real(&reals.refs, out),
        }
    }

    /// Sets the Reals of a prepared list, as [`Slave::set_real`] sets them.
    pub fn set_reals(&self, reals: &Reals, values: &[f64]) -> Result<()> {
        match &reals.whole {
            Some(vrs) => self.write_float64s(vrs, values),
            None => self.set_real(&reals.refs, values),
        }
    }

    /// The Reals `refs` (value references; for FMI 3.0 the scalars' positions in the description).
    pub fn get_real(&self, refs: &[u32], out: &mut [f64]) -> Result<()> {
        let Some(f) = self.fmi2() else { return self.get_real3(refs, out) };
        let st = unsafe { (f.fmi2GetReal)(self.component, refs.as_ptr(), refs.len(), out.as_mut_ptr()) };
        self.check("fmi2GetReal", st)
    }

    /// Sets the Real (Float64) scalars `refs` ([`ScalarVariable::value_reference`]) to `values`.
    pub fn set_real(&self, refs: &[u32], values: &[f64]) -> Result<()> {
        let Some(f) = self.fmi2() else { return self.set_real3(refs, values) };
        let st = unsafe { (f.fmi2SetReal)(self.component, refs.as_ptr(), refs.len(), values.as_ptr()) };
        self.check("fmi2SetReal", st)
    }

    /// The directional derivative of the Real `unknowns` with respect to the Real `knowns` along `seed` (one
    /// value per known) into `sensitivity` (one per unknown): sensitivity = (d unknowns / d knowns) seed, at the
    /// instance's current state (fmi2GetDirectionalDerivative, fmi3GetDirectionalDerivative). Errors when the FMU
    /// does not declare that it provides them, or a variable is not a Real.
    pub fn directional_derivative(
        &self,
        unknowns: &[&ScalarVariable],
        knowns: &[&ScalarVariable],
        seed: &[f64],
        sensitivity: &mut [f64],
    ) -> Result<()> {
        let d = &self.fmu.description;
        let provided = match self.interface {
            Interface::CoSimulation => d.co_simulation.as_ref().is_some_and(|c| c.provides_directional_derivative),
            Interface::ModelExchange => d.model_exchange.as_ref().is_some_and(|m| m.provides_directional_derivative),
        };
        if !provided {
            return Err(fail!("{} ({}) does not provide directional derivatives", self.name, self.fmu.shown));
        }
        if seed.len() != knowns.len() || sensitivity.len() != unknowns.len() {
            return Err(fail!(
                "{}: a directional derivative takes one seed per known ({} for {}) and one sensitivity per unknown ({} for {})",
                self.name,
                seed.len(),
                knowns.len(),
                sensitivity.len(),
                unknowns.len()
            ));
        }
        if let Some(v) = unknowns.iter().chain(knowns).find(|v| v.var_type != VarType::Real) {
            return Err(fail!("{}.{} is no Real: directional derivatives are of Reals", self.name, v.name));
        }
        let Some(f) = self.fmi2() else { return self.directional_derivative3(unknowns, knowns, seed, sensitivity) };
        let refs = |vars: &[&ScalarVariable]| vars.iter().map(|v| v.value_reference).collect::<Vec<u32>>();
        let (unknown_refs, known_refs) = (refs(unknowns), refs(knowns));
        // SAFETY: the arrays have the lengths passed.
        let st = unsafe {
            (f.fmi2GetDirectionalDerivative)(
                self.component,
                unknown_refs.as_ptr(),
                unknown_refs.len(),
                known_refs.as_ptr(),
                known_refs.len(),
                seed.as_ptr(),
                sensitivity.as_mut_ptr(),
            )
        };
        self.check("fmi2GetDirectionalDerivative", st)
    }

    /// The value of one scalar, by its type.
    pub fn get(&self, var: &ScalarVariable) -> Result<Value> {
        let Some(f) = self.fmi2() else { return self.get3(var) };
        let vr = [var.value_reference];
        Ok(match var.var_type {
            VarType::Real => {
                let mut v = [0.0];
                self.get_real(&vr, &mut v)?;
                Value::Real(v[0])
            }
            VarType::Integer => {
                let mut v = [0];
                let st = unsafe { (f.fmi2GetInteger)(self.component, vr.as_ptr(), 1, v.as_mut_ptr()) };
                self.check("fmi2GetInteger", st)?;
                Value::Integer(v[0].into())
            }
            VarType::Boolean => {
                let mut v = [0];
                let st = unsafe { (f.fmi2GetBoolean)(self.component, vr.as_ptr(), 1, v.as_mut_ptr()) };
                self.check("fmi2GetBoolean", st)?;
                Value::Boolean(v[0] != 0)
            }
            VarType::String => {
                let mut v: [s::fmi2String; 1] = [std::ptr::null()];
                let st = unsafe { (f.fmi2GetString)(self.component, vr.as_ptr(), 1, v.as_mut_ptr()) };
                self.check("fmi2GetString", st)?;
                Value::String(if v[0].is_null() {
                    String::new()
                } else {
                    unsafe { CStr::from_ptr(v[0]) }.to_string_lossy().into_owned()
                })
            }
        })
    }

    /// Sets one scalar to `value`, which must be of its type.
    pub fn set(&self, var: &ScalarVariable, value: &Value) -> Result<()> {
        let kind = Kind::of(var);
        if !kind.holds(value) {
            let mut shown = String::new();
            value.write_cell(&mut shown);
            return Err(fail!("{}.{} is {}: cannot set it to {shown}", self.name, var.name, kind.described()));
        }
        let Some(b) = self.fmi2() else { return self.set3(var, value) };
        let vr = [var.value_reference];
        let st = unsafe {
            match value {
                Value::Real(x) => (b.fmi2SetReal)(self.component, vr.as_ptr(), 1, x),
                // In range: Kind::holds checked it against the Integer's 32 bits.
                Value::Integer(i) => (b.fmi2SetInteger)(self.component, vr.as_ptr(), 1, &(*i as i32)),
                Value::Boolean(v) => (b.fmi2SetBoolean)(self.component, vr.as_ptr(), 1, &(*v as s::fmi2Boolean)),
                Value::String(text) => {
                    let c =
                        CString::new(text.as_str()).map_err(|_| fail!("{}: string contains a NUL byte", var.name))?;
                    (b.fmi2SetString)(self.component, vr.as_ptr(), 1, &c.as_ptr())
                }
                Value::Binary(_) => unreachable!("Kind::holds refuses a Binary for an FMI 2.0 variable"),
            }
        };
        self.check(&format!("fmi2Set{} of {}", value.var_type().name(), var.name), st)
    }

    /// One communication step. A request to end that comes with an error logged during the step is a discard,
    /// not an end: pythonfmu answers every failed step with a Discard and fmi2Terminated.
    pub fn do_step(&self, t: f64, h: f64) -> Result<StepOutcome> {
        use std::sync::atomic::Ordering;
        let errors = self.log.errors.load(Ordering::Relaxed);
        let outcome = self.step_once(t, h)?;
        Ok(match outcome {
            StepOutcome::Terminated { at } if self.log.errors.load(Ordering::Relaxed) > errors => {
                StepOutcome::Discarded { last_successful_time: at }
            }
            other => other,
        })
    }

    fn step_once(&self, t: f64, h: f64) -> Result<StepOutcome> {
        let f = match self.api() {
            Api::Fmi2 { cs, .. } => {
                cs.as_deref().ok_or_else(|| fail!("{}: a model-exchange instance takes no step", self.name))?
            }
            Api::Fmi3(_) => return self.do_step3(t, h),
        };
        let st = unsafe { (f.fmi2DoStep)(self.component, t, h, 1) };
        if st == s::fmi2Discard {
            let mut last = f64::NAN;
            let qs = unsafe { (f.fmi2GetRealStatus)(self.component, s::fmi2LastSuccessfulTime, &mut last) };
            if qs != s::fmi2OK {
                last = t;
            }
            let mut terminated: s::fmi2Boolean = 0;
            let ts = unsafe { (f.fmi2GetBooleanStatus)(self.component, s::fmi2Terminated, &mut terminated) };
            return Ok(if ts == s::fmi2OK && terminated != 0 {
                StepOutcome::Terminated { at: last }
            } else {
                StepOutcome::Discarded { last_successful_time: last }
            });
        }
        if st <= s::fmi2Warning {
            return Ok(StepOutcome::Completed);
        }
        // The message is built only on failure: formatting t on every step would cost more than a cheap FMU's step.
        self.check(&format!("fmi2DoStep at t = {t}"), st).map(|_| StepOutcome::Completed)
    }

    /// The FMI 2.0 model-exchange functions, or None for an FMI 3.0 instance (only an ME instance calls them:
    /// [`Slave::instantiate`] checked they exist).
    fn me(&self) -> Option<&s::Fmi2MeFunctions> {
        match self.api() {
            Api::Fmi2 { me, .. } => Some(me.as_deref().expect("an ME instance has the ME functions")),
            Api::Fmi3(_) => None,
        }
    }

    /// fmi2EnterEventMode (model exchange).
    pub fn enter_event_mode(&self) -> Result<()> {
        let Some(me) = self.me() else { return self.call3("fmi3EnterEventMode", |f| f.fmi3EnterEventMode) };
        let st = unsafe { (me.fmi2EnterEventMode)(self.component) };
        self.check("fmi2EnterEventMode", st)
    }

    /// One event iteration, fmi2NewDiscreteStates (FMI 3.0: fmi3UpdateDiscreteStates), and what it reported.
    pub fn new_discrete_states(&self) -> Result<EventInfo> {
        let Some(me) = self.me() else { return self.update_discrete_states3() };
        let mut info = s::fmi2EventInfo {
            newDiscreteStatesNeeded: 0,
            terminateSimulation: 0,
            nominalsOfContinuousStatesChanged: 0,
            valuesOfContinuousStatesChanged: 0,
            nextEventTimeDefined: 0,
            nextEventTime: 0.0,
        };
        let st = unsafe { (me.fmi2NewDiscreteStates)(self.component, &mut info) };
        self.check("fmi2NewDiscreteStates", st)?;
        Ok(EventInfo {
            new_discrete_states_needed: info.newDiscreteStatesNeeded != 0,
            terminate: info.terminateSimulation != 0,
            states_changed: info.valuesOfContinuousStatesChanged != 0,
            next_event_time: (info.nextEventTimeDefined != 0).then_some(info.nextEventTime),
        })
    }

    /// fmi2EnterContinuousTimeMode (model exchange).
    pub fn enter_continuous_time_mode(&self) -> Result<()> {
        let Some(me) = self.me() else {
            return self.call3("fmi3EnterContinuousTimeMode", |f| f.fmi3EnterContinuousTimeMode);
        };
        let st = unsafe { (me.fmi2EnterContinuousTimeMode)(self.component) };
        self.check("fmi2EnterContinuousTimeMode", st)
    }

    /// (enterEventMode, terminateSimulation) after an accepted integrator step.
    pub fn completed_integrator_step(&self) -> Result<(bool, bool)> {
        let Some(me) = self.me() else { return self.completed_integrator_step3() };
        let (mut event, mut terminate) = (0, 0);
        let st = unsafe { (me.fmi2CompletedIntegratorStep)(self.component, 1, &mut event, &mut terminate) };
        self.check("fmi2CompletedIntegratorStep", st)?;
        Ok((event != 0, terminate != 0))
    }

    /// fmi2SetTime (model exchange).
    pub fn set_time(&self, t: f64) -> Result<()> {
        let Some(me) = self.me() else { return self.set_time3(t) };
        let st = unsafe { (me.fmi2SetTime)(self.component, t) };
        self.check("fmi2SetTime", st)
    }

    /// Sets the continuous states (nothing is called for a model without states: some FMUs refuse nx = 0).
    pub fn set_continuous_states(&self, x: &[f64]) -> Result<()> {
        if x.is_empty() {
            return Ok(());
        }
        let Some(me) = self.me() else { return self.set_continuous_states3(x) };
        let st = unsafe { (me.fmi2SetContinuousStates)(self.component, x.as_ptr(), x.len()) };
        self.check("fmi2SetContinuousStates", st)
    }

    /// One of the four model-exchange getters of arrays (they share their C signature in both standards). An
    /// empty array is not asked for: OpenModelica's FMUs answer nx = 0 with an error ("Invalid argument").
    pub(crate) fn get_array(&self, function: &str, get: s::fmi2GetDerivativesTYPE, out: &mut [f64]) -> Result<()> {
        if out.is_empty() {
            return Ok(());
        }
        let st = unsafe { get(self.component, out.as_mut_ptr(), out.len()) };
        self.check(function, st)
    }

    /// The state derivatives, fmi2GetDerivatives, into `dx` (nothing is called when it is empty).
    pub fn get_derivatives(&self, dx: &mut [f64]) -> Result<()> {
        match self.me() {
            Some(me) => self.get_array("fmi2GetDerivatives", me.fmi2GetDerivatives, dx),
            None => self.get_array3("fmi3GetContinuousStateDerivatives", |f| f.fmi3GetContinuousStateDerivatives, dx),
        }
    }

    /// The event indicators, fmi2GetEventIndicators, into `z` (nothing is called when it is empty).
    pub fn get_event_indicators(&self, z: &mut [f64]) -> Result<()> {
        match self.me() {
            Some(me) => self.get_array("fmi2GetEventIndicators", me.fmi2GetEventIndicators, z),
            None => self.get_array3("fmi3GetEventIndicators", |f| f.fmi3GetEventIndicators, z),
        }
    }

    /// The continuous states, fmi2GetContinuousStates, into `x` (nothing is called when it is empty).
    pub fn get_continuous_states(&self, x: &mut [f64]) -> Result<()> {
        match self.me() {
            Some(me) => self.get_array("fmi2GetContinuousStates", me.fmi2GetContinuousStates, x),
            None => self.get_array3("fmi3GetContinuousStates", |f| f.fmi3GetContinuousStates, x),
        }
    }

    /// The states' nominal values, fmi2GetNominalsOfContinuousStates, into `x` (nothing is called when it is
    /// empty).
    pub fn get_nominals(&self, x: &mut [f64]) -> Result<()> {
        match self.me() {
            Some(me) => self.get_array("fmi2GetNominalsOfContinuousStates", me.fmi2GetNominalsOfContinuousStates, x),
            None => self.get_array3("fmi3GetNominalsOfContinuousStates", |f| f.fmi3GetNominalsOfContinuousStates, x),
        }
    }

    /// The last `n` lines of the instance's log.
    pub fn log_tail(&self, n: usize) -> Vec<String> {
        self.log.tail(n)
    }
}

impl Drop for Slave {
    fn drop(&mut self) {
        // SAFETY: the component came from this binding and is freed exactly once.
        match self.api() {
            Api::Fmi2 { functions, .. } => unsafe { (functions.fmi2FreeInstance)(self.component) },
            Api::Fmi3(functions) => {
                if let Some(free) = functions.fmi3FreeInstance {
                    unsafe { free(self.component) }
                }
            }
        }
    }
}
