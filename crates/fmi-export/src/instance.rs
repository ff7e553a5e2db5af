//! The generic instance: owns the FMI 2.0 state machine, the values, the model and the log. All of it is
//! safe Rust; [`super::export`] converts raw C arguments into calls of these methods.

use std::ffi::CString;
use std::path::PathBuf;

use super::variables::{Causality, Settable, Value, Values, VarType, Variability};
use super::{Definition, EventUpdate, Model, StepError, LOG_CATEGORIES};

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Status {
    Ok,
    Warning,
    Discard,
    Error,
    Fatal,
}

/// The states of both state machines (co-simulation and model exchange), as bits so a function's allowed
/// states are one mask. The masks follow the standard's tables (FMI 2.0.x, sections 3.2.3 and 4.2.4) as the
/// Reference FMUs' `fmi2Functions.c` does, lenient where noted.
pub mod states {
    pub type State = u16;
    pub const INSTANTIATED: State = 1 << 0;
    pub const INITIALIZATION_MODE: State = 1 << 1;
    pub const STEP_COMPLETE: State = 1 << 2;
    pub const STEP_FAILED: State = 1 << 3;
    pub const TERMINATED: State = 1 << 4;
    pub const ERROR: State = 1 << 5;
    pub const FATAL: State = 1 << 6;
    pub const EVENT_MODE: State = 1 << 7;
    pub const CONTINUOUS_TIME_MODE: State = 1 << 8;
    /// The states a co-simulation instance can be in, and those of a model-exchange instance.
    pub const CO_SIMULATION: State =
        INSTANTIATED | INITIALIZATION_MODE | STEP_COMPLETE | STEP_FAILED | TERMINATED | ERROR;
    pub const MODEL_EXCHANGE: State =
        INSTANTIATED | INITIALIZATION_MODE | EVENT_MODE | CONTINUOUS_TIME_MODE | TERMINATED | ERROR;
    pub const ANY_BUT_FATAL: State = CO_SIMULATION | MODEL_EXCHANGE;
    pub const GET: State =
        INITIALIZATION_MODE | EVENT_MODE | CONTINUOUS_TIME_MODE | STEP_COMPLETE | STEP_FAILED | TERMINATED | ERROR;
    /// fmi2SetReal; Integers, Booleans and Strings are discrete and not set in continuous-time mode.
    pub const SET: State = INSTANTIATED | INITIALIZATION_MODE | EVENT_MODE | CONTINUOUS_TIME_MODE | STEP_COMPLETE;
    pub const SET_DISCRETE: State = SET & !CONTINUOUS_TIME_MODE;
    pub const TERMINATE: State = EVENT_MODE | CONTINUOUS_TIME_MODE | STEP_COMPLETE | STEP_FAILED;
    pub const STATUS: State = STEP_COMPLETE | STEP_FAILED | TERMINATED;
    pub const ENTER_EVENT_MODE: State = EVENT_MODE | CONTINUOUS_TIME_MODE;
    pub const NEW_DISCRETE_STATES: State = EVENT_MODE;
    pub const ENTER_CONTINUOUS_TIME_MODE: State = EVENT_MODE;
    pub const COMPLETED_INTEGRATOR_STEP: State = CONTINUOUS_TIME_MODE;
    pub const SET_TIME: State = EVENT_MODE | CONTINUOUS_TIME_MODE;
    pub const SET_CONTINUOUS_STATES: State = CONTINUOUS_TIME_MODE;
    pub const GET_EVENT_INDICATORS: State = INITIALIZATION_MODE | EVENT_MODE | CONTINUOUS_TIME_MODE | TERMINATED;
    pub const GET_CONTINUOUS_STATES: State = GET_EVENT_INDICATORS;
    /// Lenient: also in initialization mode, where the derivatives are initial unknowns that GetReal returns.
    pub const GET_DERIVATIVES: State = INITIALIZATION_MODE | EVENT_MODE | CONTINUOUS_TIME_MODE | TERMINATED;
    pub const GET_DIRECTIONAL_DERIVATIVE: State =
        INITIALIZATION_MODE | EVENT_MODE | CONTINUOUS_TIME_MODE | STEP_COMPLETE | STEP_FAILED | TERMINATED;
    /// Lenient: also in initialization mode.
    pub const GET_NOMINALS: State = INSTANTIATED | INITIALIZATION_MODE | EVENT_MODE | CONTINUOUS_TIME_MODE | TERMINATED;
}
use states::*;

/// Which interface an instance serves: fmuType of fmi2Instantiate.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Interface {
    ModelExchange,
    CoSimulation,
}

impl Interface {
    /// The states an instance of this interface can be in.
    pub fn states(self) -> State {
        match self {
            Interface::ModelExchange => MODEL_EXCHANGE,
            Interface::CoSimulation => CO_SIMULATION,
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            Interface::ModelExchange => "model exchange",
            Interface::CoSimulation => "co-simulation",
        }
    }
}

/// Which standard an instance serves: the same instance serves both, and only the names of the functions in its
/// log differ.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Version {
    Fmi2,
    Fmi3,
}

/// The FMI 3.0 name of an FMI 2.0 function whose FMI 3.0 counterpart is not just `fmi3` + the same name.
const FMI3_NAMES: [(&str, &str); 8] = [
    ("fmi2GetFMUstate", "fmi3GetFMUState"),
    ("fmi2SetFMUstate", "fmi3SetFMUState"),
    ("fmi2FreeFMUstate", "fmi3FreeFMUState"),
    ("fmi2SerializedFMUstateSize", "fmi3SerializedFMUStateSize"),
    ("fmi2SerializeFMUstate", "fmi3SerializeFMUState"),
    ("fmi2DeSerializeFMUstate", "fmi3DeserializeFMUState"),
    ("fmi2NewDiscreteStates", "fmi3UpdateDiscreteStates"),
    ("fmi2GetDerivatives", "fmi3GetContinuousStateDerivatives"),
];

/// The function an FMU calls to log: (status, category, message).
pub type LogFn = Box<dyn Fn(Status, &str, &str)>;

/// How far to trust a master's currentCommunicationPoint: masters accumulate t += h in floating point.
fn time_tolerance(t: f64) -> f64 {
    1e-9 * t.abs().max(1.0)
}

/// Everything an FMU state snapshot holds (fmi2GetFMUstate copies it, fmi2SetFMUstate restores it).
#[derive(Debug, Clone)]
pub struct Snapshot<M: Model> {
    pub state: State,
    pub values: Values,
    pub model: Option<M>,
    pub outputs_stale: bool,
    /// The derivative variables' values are out of date (they are computed only when some Get asks for them).
    pub derivatives_stale: bool,
    pub model_stale: bool,
    pub time: f64,
    pub start_time: f64,
    pub stop_time: Option<f64>,
    pub last_successful_time: f64,
}

pub struct Instance<M: Model> {
    pub(crate) definition: std::sync::Arc<Definition<M>>,
    pub(crate) core: Snapshot<M>,
    interface: Interface,
    version: Version,
    log: LogFn,
    /// Enabled log categories, in the order of [`LOG_CATEGORIES`].
    categories: [bool; 4],
    /// Strings handed out by fmi2GetString stay valid until the next call.
    pub(crate) string_cache: Vec<CString>,
    /// FMI 3.0: the lists of value references a master gets or sets again and again, found valid (see
    /// [`crate::export3`]'s fast path), most recently used first.
    pub(crate) validated: Vec<crate::export3::Validated>,
    /// Room for the state derivatives (allocated once, so that a Get of them allocates nothing).
    derivatives: Vec<f64>,
    /// The seed and the result of a directional derivative, by value reference (allocated once, if provided).
    seed: Vec<f64>,
    sensitivity: Vec<f64>,
    pub resource_dir: Option<PathBuf>,
    /// The variables as FMI 3.0 addresses them (an FMI 3.0 instance only).
    pub(crate) layout: Option<std::sync::Arc<crate::fmi3::Layout>>,
    /// A co-simulation step ended where the model asked the master to end the simulation
    /// ([`StepError::Terminate`]): fmi2Terminated, FMI 3.0's terminateSimulation.
    pub(crate) end_requested: bool,
}

impl<M: Model> Snapshot<M> {
    /// Just instantiated: start values, no model yet.
    fn instantiated(definition: &Definition<M>) -> Self {
        Snapshot {
            state: INSTANTIATED,
            values: Values::from_starts(&definition.table),
            model: None,
            outputs_stale: true,
            derivatives_stale: true,
            model_stale: true,
            time: M::info().start_time,
            start_time: M::info().start_time,
            stop_time: None,
            last_successful_time: M::info().start_time,
        }
    }
}

impl<M: Model> Instance<M> {
    pub fn new(
        definition: impl Into<std::sync::Arc<Definition<M>>>,
        name: &str,
        interface: Interface,
        version: Version,
        logging_on: bool,
        resource_dir: Option<PathBuf>,
        log: LogFn,
    ) -> Self {
        let definition = definition.into();
        let definition_states = definition.table.states.len();
        let layout = (version == Version::Fmi3).then(|| definition.fmi3_layout());
        let definition_variables = definition.table.len();
        let instance = Instance {
            core: Snapshot::instantiated(&definition),
            definition,
            interface,
            version,
            log,
            // Status messages are always worth showing; events and call traces only when asked for.
            categories: [logging_on, true, true, logging_on],
            string_cache: vec![],
            validated: vec![],
            derivatives: vec![0.0; definition_states],
            seed: vec![0.0; if M::PROVIDES_DIRECTIONAL_DERIVATIVE { definition_variables } else { 0 }],
            sensitivity: vec![0.0; if M::PROVIDES_DIRECTIONAL_DERIVATIVE { definition_variables } else { 0 }],
            resource_dir,
            layout,
            end_requested: false,
        };
        instance.event(&format!(
            "fmi2Instantiate: instance {name} of {} for {}",
            M::info().model_identifier,
            interface.name()
        ));
        instance
    }

    pub fn definition(&self) -> &Definition<M> {
        &self.definition
    }

    pub fn version(&self) -> Version {
        self.version
    }

    /// `message` with its leading FMI 2.0 function name (the instance's own messages use those) in the words of
    /// the standard the instance serves.
    fn in_own_words<'a>(&self, message: &'a str) -> std::borrow::Cow<'a, str> {
        if self.version == Version::Fmi2 || !message.starts_with("fmi2") {
            return message.into();
        }
        let end = message.find(|c: char| !c.is_ascii_alphanumeric()).unwrap_or(message.len());
        let (function, rest) = message.split_at(end);
        let renamed = match function {
            "fmi2Instantiate" => match self.interface {
                Interface::ModelExchange => "fmi3InstantiateModelExchange".to_string(),
                Interface::CoSimulation => "fmi3InstantiateCoSimulation".to_string(),
            },
            "fmi2SetupExperiment" => "fmi3EnterInitializationMode".to_string(),
            other => match FMI3_NAMES.iter().find(|(two, _)| *two == other) {
                Some((_, three)) => three.to_string(),
                None => format!("fmi3{}", &other[4..]),
            },
        };
        (renamed + rest).into()
    }

    pub fn state(&self) -> State {
        self.core.state
    }

    pub fn interface(&self) -> Interface {
        self.interface
    }

    pub fn time(&self) -> f64 {
        self.core.time
    }

    fn category_enabled(&self, category: &str) -> bool {
        let all = self.categories[3];
        LOG_CATEGORIES.iter().zip(self.categories).any(|((name, _), on)| *name == category && (on || all))
    }

    pub fn log(&self, status: Status, category: &str, message: &str) {
        if self.category_enabled(category) {
            (self.log)(status, category, &self.in_own_words(message));
        }
    }

    fn event(&self, message: &str) {
        self.log(Status::Ok, "logEvents", message);
    }

    /// Logs `function: message` as an error and moves to the error state.
    pub fn fail(&mut self, function: &str, message: &str) -> Status {
        self.log(Status::Error, "logStatusError", &format!("{function}: {message}"));
        if self.core.state != FATAL {
            self.core.state = ERROR;
        }
        Status::Error
    }

    /// Logs an error without changing state: for calls that are rejected before they do anything.
    pub fn reject(&self, function: &str, message: &str) -> Status {
        self.log(Status::Error, "logStatusError", &format!("{function}: {message}"));
        Status::Error
    }

    /// The allowed-state check every function starts with.
    pub fn allowed(&self, function: &str, mask: State) -> bool {
        if self.core.state & mask != 0 {
            if self.categories[3] {
                (self.log)(Status::Ok, "logAll", &self.in_own_words(function));
            }
            true
        } else {
            self.reject(function, "Illegal call sequence.");
            false
        }
    }

    pub fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> Status {
        if categories.is_empty() {
            self.categories = [on; 4];
            return Status::Ok;
        }
        for c in categories {
            match LOG_CATEGORIES.iter().position(|(name, _)| name == c) {
                Some(i) => self.categories[i] = on,
                None => {
                    let known: Vec<&str> = LOG_CATEGORIES.iter().map(|c| c.0).collect();
                    return self.fail(
                        "fmi2SetDebugLogging",
                        &format!("unknown log category \"{c}\" (known: {})", known.join(", ")),
                    );
                }
            }
        }
        Status::Ok
    }

    pub fn setup_experiment(&mut self, start_time: f64, stop_time: Option<f64>) -> Status {
        const F: &str = "fmi2SetupExperiment";
        if !start_time.is_finite() {
            return self.fail(F, &format!("startTime = {start_time} is not finite"));
        }
        if let Some(stop) = stop_time {
            if !(stop >= start_time) {
                return self.fail(F, &format!("stopTime = {stop} is before startTime = {start_time}"));
            }
        }
        self.core.start_time = start_time;
        self.core.time = start_time;
        self.core.last_successful_time = start_time;
        self.core.stop_time = stop_time;
        Status::Ok
    }

    pub fn enter_initialization_mode(&mut self) -> Status {
        self.core.state = INITIALIZATION_MODE;
        self.event("fmi2EnterInitializationMode");
        Status::Ok
    }

    /// Builds the model from the parameters if they changed, then refreshes the outputs if inputs changed.
    /// Builds the model from the parameters if they changed (or it was never built).
    fn ensure_model(&mut self) -> Result<(), String> {
        let core = &mut self.core;
        if core.model_stale || core.model.is_none() {
            core.model = Some(M::build(&core.values, &self.definition.vars)?);
            core.model_stale = false;
            core.outputs_stale = true;
        }
        Ok(())
    }

    /// [`Instance::ensure_model`], then the outputs if inputs or the state changed since they were computed.
    fn refresh(&mut self) -> Result<(), String> {
        self.ensure_model()?;
        let core = &mut self.core;
        if core.outputs_stale {
            let model = core.model.as_mut().expect("built above");
            model.update_outputs(&mut core.values, &self.definition.vars, core.time)?;
            core.outputs_stale = false;
        }
        Ok(())
    }

    /// The derivative variables' values, if some Get needs them and they are out of date.
    fn refresh_derivatives(&mut self) -> Result<(), String> {
        self.ensure_model()?;
        let core = &mut self.core;
        if core.derivatives_stale {
            let dx = &mut self.derivatives;
            let model = core.model.as_ref().expect("built above");
            model.derivatives(&core.values, &self.definition.vars, core.time, dx)?;
            for (&vr, &d) in self.definition.table.derivatives.iter().zip(dx.iter()) {
                core.values.set_real(vr, d);
            }
            core.derivatives_stale = false;
        }
        Ok(())
    }

    /// Marks everything computed from the state, time and inputs out of date.
    fn invalidate(&mut self) {
        self.core.outputs_stale = true;
        self.core.derivatives_stale = true;
    }

    pub fn exit_initialization_mode(&mut self) -> Status {
        let started = self.ensure_model().and_then(|_| {
            self.invalidate();
            let core = &mut self.core;
            core.model.as_mut().expect("built above").exit_initialization(&core.values, &self.definition.vars)
        });
        if let Err(message) = started.and_then(|_| self.refresh()) {
            return self.fail("fmi2ExitInitializationMode", &message);
        }
        self.core.state = match self.interface {
            Interface::ModelExchange => EVENT_MODE,
            Interface::CoSimulation => STEP_COMPLETE,
        };
        self.event("fmi2ExitInitializationMode");
        Status::Ok
    }

    pub fn terminate(&mut self) -> Status {
        self.core.state = TERMINATED;
        self.event("fmi2Terminate");
        Status::Ok
    }

    pub fn reset(&mut self) -> Status {
        self.core = Snapshot::instantiated(&self.definition);
        self.end_requested = false;
        self.event("fmi2Reset");
        Status::Ok
    }

    /// Checks value references and their type; says whether any of them is a state derivative.
    fn check_refs(&mut self, function: &str, refs: &[u32], ty: VarType) -> Result<bool, Status> {
        let mut derivatives = false;
        for &vr in refs {
            match self.definition.access.get(vr as usize) {
                Some(a) if a.ty == ty => derivatives |= a.derivative,
                _ => return Err(self.refuse_ref(function, vr, ty)),
            }
        }
        Ok(derivatives)
    }

    /// Why `vr` cannot be read or written as a `ty`: unknown, or of another type.
    #[cold]
    fn refuse_ref(&mut self, function: &str, vr: u32, ty: VarType) -> Status {
        let message = match self.definition.table.get(vr as usize) {
            None => format!("unknown value reference {vr} (this FMU has 0..{})", self.definition.table.len() - 1),
            Some(v) => format!("value reference {vr} ({}) is {}, not {}", v.name, v.var_type().name(), ty.name()),
        };
        self.fail(function, &message)
    }

    /// Hands the current value of each of `refs` to `write` (index in `refs`, value), recomputing outputs first
    /// where inputs changed since the last step. Allocates nothing: the exported fmi2GetXxx functions use it.
    pub fn get_each(
        &mut self,
        function: &str,
        refs: &[u32],
        ty: VarType,
        mut write: impl FnMut(usize, &Value),
    ) -> Status {
        if let Err(status) = self.prepare_get(function, refs, ty) {
            return status;
        }
        let values = &self.core.values;
        for (k, &vr) in refs.iter().enumerate() {
            values.with_value(vr as usize, |v| write(k, v));
        }
        Status::Ok
    }

    /// [`Instance::get_each`] for Reals into a slice as long as `refs` (fmi2GetReal).
    pub fn get_reals(&mut self, function: &str, refs: &[u32], out: &mut [f64]) -> Status {
        if let Err(status) = self.prepare_get(function, refs, VarType::Real) {
            return status;
        }
        for (slot, &vr) in out.iter_mut().zip(refs) {
            *slot = self.core.values.real(vr as usize);
        }
        Status::Ok
    }

    /// What every Get does before it reads: the references checked, and the outputs (and the derivatives, if
    /// asked for) brought up to date where the state allows computing them.
    fn prepare_get(&mut self, function: &str, refs: &[u32], ty: VarType) -> Result<(), Status> {
        let derivatives = self.check_refs(function, refs, ty)?;
        if self.core.state & (INITIALIZATION_MODE | STEP_COMPLETE | EVENT_MODE | CONTINUOUS_TIME_MODE) != 0 {
            let refreshed = self.refresh().and_then(|_| if derivatives { self.refresh_derivatives() } else { Ok(()) });
            if let Err(message) = refreshed {
                return Err(self.fail(function, &message));
            }
        }
        Ok(())
    }

    /// The current values of `refs`, as [`Instance::get_each`] reads them (for tests and tools; it allocates).
    pub fn get(&mut self, function: &str, refs: &[u32], ty: VarType) -> Result<Vec<Value>, Status> {
        match self.get_each(function, refs, ty, |_, _| {}) {
            Status::Ok => Ok(refs.iter().map(|&vr| self.core.values.value(vr as usize)).collect()),
            status => Err(status),
        }
    }

    /// Sets `refs` to `values` after checking causality, state and range; nothing is written on error.
    pub fn set(&mut self, function: &str, refs: &[u32], values: Vec<Value>) -> Status {
        self.set_each(function, refs, values.into_iter())
    }

    /// [`Instance::set`] from an iterator that is read twice (checked first, then written), so that Reals,
    /// Integers and Booleans are set without allocating: the exported fmi2SetXxx functions use it.
    pub fn set_each(&mut self, function: &str, refs: &[u32], values: impl Iterator<Item = Value> + Clone) -> Status {
        let Some(first) = values.clone().next() else { return Status::Ok };
        let ty = first.var_type();
        if let Err(status) = self.check_refs(function, refs, ty) {
            return status;
        }
        if ty != VarType::Real && self.core.state == CONTINUOUS_TIME_MODE {
            return self.fail(
                function,
                &format!("{} variables are set in event mode, not in continuous-time mode", ty.name()),
            );
        }
        let initialized = self.core.state & (STEP_COMPLETE | EVENT_MODE | CONTINUOUS_TIME_MODE) != 0;
        let continuous_time = self.core.state == CONTINUOUS_TIME_MODE;
        for (&vr, value) in refs.iter().zip(values.clone()) {
            let a = self.definition.access[vr as usize];
            let allowed = match a.settable {
                Settable::Input => true,
                Settable::TunableParameter => !continuous_time,
                Settable::FixedParameter => !initialized,
                Settable::Calculated => false,
            };
            let valid = match value {
                Value::Real(x) => x.is_finite() && !a.ranged,
                Value::Integer(_) | Value::Int64(_) | Value::UInt64(_) => !a.ranged,
                Value::Boolean(_) | Value::String(_) => true,
            };
            if !(allowed && valid) {
                if let Some(message) = self.refusal(vr, &value, initialized, continuous_time) {
                    return self.fail(function, &message);
                }
            }
        }
        let mut feeds_outputs = false;
        for (&vr, value) in refs.iter().zip(values) {
            let a = self.definition.access[vr as usize];
            self.core.values.store(vr as usize, value);
            feeds_outputs |= a.feeds_outputs;
            if matches!(a.settable, Settable::FixedParameter | Settable::TunableParameter) {
                self.core.model_stale = true;
            }
        }
        // Outputs that depend on none of these values stay as they are (a plant's outputs after its torques are
        // set): they are computed again only when something they depend on changes.
        self.core.outputs_stale |= feeds_outputs;
        self.core.derivatives_stale = true;
        if self.core.model_stale && initialized {
            // A tunable parameter changed mid-run: rebuild but keep the model's state.
            let mut saved = vec![];
            if let Some(m) = &self.core.model {
                m.save_state(&mut saved);
            }
            match M::build(&self.core.values, &self.definition.vars).and_then(|mut m| m.load_state(&saved).map(|_| m)) {
                Ok(m) => {
                    self.core.model = Some(m);
                    self.core.model_stale = false;
                }
                Err(message) => return self.fail(function, &message),
            }
        }
        Status::Ok
    }

    /// [`Instance::set_each`] for Reals from a slice, with the common case, inputs with no range set to finite
    /// values, checked and written in one pass each without building a [`Value`] per number; anything else
    /// (a parameter, a refusal, a range) goes the general way, so messages and rules are the same.
    pub fn set_reals(&mut self, function: &str, refs: &[u32], values: &[f64]) -> Status {
        let access = &self.definition.access;
        let plain = refs.len() == values.len()
            && refs.iter().zip(values).all(|(&vr, x)| {
                access.get(vr as usize).is_some_and(|a| {
                    a.ty == VarType::Real && a.settable == Settable::Input && !a.ranged && x.is_finite()
                })
            });
        if !plain {
            return self.set_each(function, refs, values.iter().map(|&x| Value::Real(x)));
        }
        let mut feeds_outputs = false;
        for (&vr, &x) in refs.iter().zip(values) {
            self.core.values.set_real(vr as usize, x);
            feeds_outputs |= access[vr as usize].feeds_outputs;
        }
        self.core.outputs_stale |= feeds_outputs;
        self.core.derivatives_stale = true;
        Status::Ok
    }

    /// Why setting `vr` to `value` is refused, if it is: its causality and variability in this state, a Real
    /// that is not finite, or a value outside its range. Only called for a value the fast checks did not pass.
    #[cold]
    fn refusal(&self, vr: u32, value: &Value, initialized: bool, continuous_time: bool) -> Option<String> {
        let v = &self.definition.table[vr as usize];
        match (v.causality, v.variability) {
            (Causality::Output, _) => Some(format!("{} is a calculated output and cannot be set", v.name)),
            (Causality::Local, _) => {
                Some(format!("{} is a local variable the model calculates and cannot be set", v.name))
            }
            (Causality::Parameter, Variability::Tunable) if continuous_time => {
                Some(format!("{} is a tunable parameter: set it in event mode, not in continuous-time mode", v.name))
            }
            (Causality::Parameter, Variability::Fixed) if initialized => {
                Some(format!("{} is a fixed parameter and cannot be set after initialization", v.name))
            }
            _ => None,
        }
        .or_else(|| match value {
            Value::Real(x) if !x.is_finite() => Some(format!("{} = {x} is not finite", v.name)),
            Value::Real(x) if value.outside(v.min, v.max) => {
                Some(format!("{} = {x} is outside {}", v.name, range_text(v.min, v.max)))
            }
            Value::Integer(_) | Value::Int64(_) | Value::UInt64(_) if value.outside(v.min, v.max) => {
                Some(format!("{} = {} is outside {}", v.name, value.attribute(), range_text(v.min, v.max)))
            }
            _ => None,
        })
    }

    pub fn do_step(&mut self, current: f64, h: f64) -> Status {
        const F: &str = "fmi2DoStep";
        if !(h > 0.0 && h.is_finite()) {
            return self.fail(F, &format!("communicationStepSize = {h} must be > 0"));
        }
        let time = self.core.time;
        if !current.is_finite() || (current - time).abs() > time_tolerance(time) {
            return self
                .fail(F, &format!("currentCommunicationPoint = {current} does not match the FMU's time {time}"));
        }
        let end = current + h;
        if let Some(stop) = self.core.stop_time {
            if end > stop + time_tolerance(stop) {
                return self
                    .fail(F, &format!("the step to {end} passes the stop time {stop} given in fmi2SetupExperiment"));
            }
        }
        // The step needs the model, not its outputs: they are computed once, after the step.
        if let Err(message) = self.ensure_model() {
            return self.fail(F, &message);
        }
        let core = &mut self.core;
        let mut model = core.model.clone().expect("ensure_model builds the model");
        match model.do_step(&core.values, &self.definition.vars, current, h) {
            Ok(()) => {
                core.model = Some(model);
                core.time = end;
                core.last_successful_time = end;
                self.invalidate();
                if let Err(message) = self.refresh() {
                    return self.fail(F, &message);
                }
                Status::Ok
            }
            Err(StepError::Discard(message)) => {
                core.state = STEP_FAILED;
                self.log(
                    Status::Discard,
                    "logStatusWarning",
                    &format!("{F}: step from t = {current} discarded: {message}"),
                );
                Status::Discard
            }
            Err(StepError::Error(message)) => self.fail(F, &message),
            Err(StepError::Terminate(at)) => {
                // The step went as far as `at`: the state and outputs are there, and only Get, Terminate,
                // Reset and Free follow (FMI 2.0: a Discard with fmi2Terminated).
                core.model = Some(model);
                (core.time, core.last_successful_time, core.state) = (at, at, STEP_FAILED);
                self.end_requested = true;
                self.invalidate();
                if let Err(message) = self.refresh() {
                    return self.fail(F, &message);
                }
                self.event(&format!("{F}: the model ends the simulation at t = {at}"));
                Status::Discard
            }
        }
    }

    pub fn get_fmu_state(&self) -> Snapshot<M> {
        self.core.clone()
    }

    /// Restores `snapshot`, which must come from an instance of the same interface.
    pub fn set_fmu_state(&mut self, snapshot: &Snapshot<M>) -> Result<(), String> {
        if snapshot.state & self.interface.states() == 0 {
            return Err(format!(
                "the FMU state was taken from an instance in a state of the other interface, not {}",
                self.interface.name()
            ));
        }
        self.core = snapshot.clone();
        Ok(())
    }

    // ----- model exchange -------------------------------------------------------------------------------------

    pub fn enter_event_mode(&mut self) -> Status {
        self.core.state = EVENT_MODE;
        Status::Ok
    }

    /// One event iteration: the model handles the event at the current time and reports.
    pub fn new_discrete_states(&mut self) -> Result<EventUpdate, Status> {
        const F: &str = "fmi2NewDiscreteStates";
        if let Err(message) = self.ensure_model() {
            return Err(self.fail(F, &message));
        }
        let core = &mut self.core;
        let model = core.model.as_mut().expect("built above");
        match model.event(&core.values, &self.definition.vars, core.time) {
            Ok(update) => {
                self.invalidate();
                if update.states_changed || update.terminate {
                    self.event(&format!("{F}: event at t = {}: {update:?}", self.core.time));
                }
                Ok(update)
            }
            Err(message) => Err(self.fail(F, &message)),
        }
    }

    pub fn enter_continuous_time_mode(&mut self) -> Status {
        self.core.state = CONTINUOUS_TIME_MODE;
        Status::Ok
    }

    pub fn set_time(&mut self, time: f64) -> Status {
        if !time.is_finite() {
            return self.fail("fmi2SetTime", &format!("time = {time} is not finite"));
        }
        self.core.time = time;
        self.invalidate();
        Status::Ok
    }

    /// Checks that an array the master passes has the model's length.
    fn check_length(&mut self, function: &str, what: &str, n: usize, expected: usize) -> Result<(), Status> {
        if n == expected {
            Ok(())
        } else {
            Err(self.fail(function, &format!("{what} has {n} elements, this model has {expected}")))
        }
    }

    pub fn set_continuous_states(&mut self, x: &[f64]) -> Status {
        const F: &str = "fmi2SetContinuousStates";
        if let Err(status) = self.check_length(F, "x", x.len(), self.definition.table.states.len()) {
            return status;
        }
        if let Some(i) = x.iter().position(|v| !v.is_finite()) {
            let name = &self.definition.table[self.definition.table.states[i]].name;
            return self.fail(F, &format!("state {i} ({name}) = {} is not finite", x[i]));
        }
        if let Err(message) = self.ensure_model() {
            return self.fail(F, &message);
        }
        self.core.model.as_mut().expect("built above").set_continuous_states(x);
        self.invalidate();
        Status::Ok
    }

    /// Runs `read` on the built model (with the values, vars and time) into `out`, which must have `expected`
    /// elements: the body of the four ME getters.
    fn read_model(
        &mut self,
        function: &str,
        what: &str,
        out: &mut [f64],
        expected: usize,
        read: impl FnOnce(&M, &Values, &M::Vars, f64, &mut [f64]) -> Result<(), String>,
    ) -> Status {
        if let Err(status) = self.check_length(function, what, out.len(), expected) {
            return status;
        }
        if let Err(message) = self.ensure_model() {
            return self.fail(function, &message);
        }
        let core = &self.core;
        match read(core.model.as_ref().expect("built above"), &core.values, &self.definition.vars, core.time, out) {
            Ok(()) => match out.iter().position(|v| !v.is_finite()) {
                Some(i) => {
                    let message = format!("{what}[{i}] = {} is not finite at t = {}", out[i], core.time);
                    self.fail(function, &message)
                }
                None => Status::Ok,
            },
            Err(message) => self.fail(function, &message),
        }
    }

    /// fmi2GetDirectionalDerivative: the unknowns (state derivatives and Real outputs) along the direction
    /// `seed` of the knowns (continuous states and Real inputs).
    pub fn get_directional_derivative(
        &mut self,
        unknowns: &[u32],
        knowns: &[u32],
        seed: &[f64],
        out: &mut [f64],
    ) -> Status {
        const F: &str = "fmi2GetDirectionalDerivative";
        let table = &self.definition.table;
        let name = |vr: u32| table.get(vr as usize).map(|v| v.name.as_str());
        for &vr in knowns {
            let known = table.get(vr as usize).is_some_and(|v| {
                table.states.contains(&(vr as usize))
                    || (v.causality == Causality::Input && v.var_type() == VarType::Real)
            });
            if !known {
                let message = match name(vr) {
                    Some(n) => format!("vKnown_ref {vr} ({n}) is neither a continuous state nor a Real input"),
                    None => format!("vKnown_ref {vr} is no value reference of this FMU"),
                };
                return self.fail(F, &message);
            }
        }
        for &vr in unknowns {
            let unknown = table.get(vr as usize).is_some_and(|v| {
                v.derivative_of.is_some() || (v.causality == Causality::Output && v.var_type() == VarType::Real)
            });
            if !unknown {
                let message = match name(vr) {
                    Some(n) => format!("vUnknown_ref {vr} ({n}) is neither a state derivative nor a Real output"),
                    None => format!("vUnknown_ref {vr} is no value reference of this FMU"),
                };
                return self.fail(F, &message);
            }
        }
        if let Some(k) = seed.iter().position(|v| !v.is_finite()) {
            return self.fail(F, &format!("dvKnown[{k}] = {} is not finite", seed[k]));
        }
        if let Err(message) = self.ensure_model() {
            return self.fail(F, &message);
        }
        self.seed.fill(0.0);
        for (&vr, &d) in knowns.iter().zip(seed) {
            self.seed[vr as usize] += d;
        }
        let core = &self.core;
        let model = core.model.as_ref().expect("built above");
        if let Err(message) = model.directional_derivative(
            &core.values,
            &self.definition.vars,
            core.time,
            &self.seed,
            &mut self.sensitivity,
        ) {
            return self.fail(F, &message);
        }
        for (slot, &vr) in out.iter_mut().zip(unknowns) {
            *slot = self.sensitivity[vr as usize];
        }
        Status::Ok
    }

    pub fn get_derivatives(&mut self, dx: &mut [f64]) -> Status {
        let n = self.definition.table.states.len();
        self.read_model("fmi2GetDerivatives", "derivatives", dx, n, |m, values, vars, t, out| {
            m.derivatives(values, vars, t, out)
        })
    }

    pub fn get_event_indicators(&mut self, z: &mut [f64]) -> Status {
        let n = self.definition.table.event_indicators;
        self.read_model("fmi2GetEventIndicators", "eventIndicators", z, n, |m, values, vars, t, out| {
            m.event_indicators(values, vars, t, out)
        })
    }

    pub fn get_continuous_states(&mut self, x: &mut [f64]) -> Status {
        let n = self.definition.table.states.len();
        self.read_model("fmi2GetContinuousStates", "x", x, n, |m, _, _, _, out| {
            m.continuous_states(out);
            Ok(())
        })
    }

    pub fn get_nominals(&mut self, x: &mut [f64]) -> Status {
        let n = self.definition.table.states.len();
        self.read_model("fmi2GetNominalsOfContinuousStates", "x_nominal", x, n, |m, _, _, _, out| {
            m.nominals(out);
            Ok(())
        })
    }
}

/// A variable's allowed range in words: "[1, 2]", "[0, +inf)", "(-inf, 5]".
fn range_text(min: Option<f64>, max: Option<f64>) -> String {
    match (min, max) {
        (Some(a), Some(b)) => format!("[{a}, {b}]"),
        (Some(a), None) => format!("[{a}, +inf)"),
        (None, Some(b)) => format!("(-inf, {b}]"),
        (None, None) => "(-inf, +inf)".into(),
    }
}
