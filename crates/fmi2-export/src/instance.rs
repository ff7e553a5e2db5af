//! The generic instance: owns the FMI 2.0 state machine, the values, the model and the log. All of it is
//! safe Rust; [`super::export`] converts raw C arguments into calls of these methods.

use std::ffi::CString;
use std::path::PathBuf;

use super::variables::{Causality, Value, Values, VarType, Variability};
use super::{Definition, Model, StepError, LOG_CATEGORIES};

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Status {
    Ok,
    Warning,
    Discard,
    Error,
    Fatal,
}

/// The states of the co-simulation state machine, as bits so a function's allowed states are one mask.
pub mod states {
    pub const INSTANTIATED: u8 = 1 << 0;
    pub const INITIALIZATION_MODE: u8 = 1 << 1;
    pub const STEP_COMPLETE: u8 = 1 << 2;
    pub const STEP_FAILED: u8 = 1 << 3;
    pub const TERMINATED: u8 = 1 << 4;
    pub const ERROR: u8 = 1 << 5;
    pub const FATAL: u8 = 1 << 6;
    pub const ANY_BUT_FATAL: u8 = INSTANTIATED | INITIALIZATION_MODE | STEP_COMPLETE | STEP_FAILED | TERMINATED | ERROR;
    pub const GET: u8 = INITIALIZATION_MODE | STEP_COMPLETE | STEP_FAILED | TERMINATED | ERROR;
    pub const SET: u8 = INSTANTIATED | INITIALIZATION_MODE | STEP_COMPLETE;
    pub const STATUS: u8 = STEP_COMPLETE | STEP_FAILED | TERMINATED;
}
use states::*;

/// The function an FMU calls to log: (status, category, message).
pub type LogFn = Box<dyn Fn(Status, &str, &str)>;

/// How far to trust a master's currentCommunicationPoint: masters accumulate t += h in floating point.
fn time_tolerance(t: f64) -> f64 {
    1e-9 * t.abs().max(1.0)
}

/// Everything an FMU state snapshot holds (fmi2GetFMUstate copies it, fmi2SetFMUstate restores it).
#[derive(Debug, Clone)]
pub struct Snapshot<M: Model> {
    pub state: u8,
    pub values: Values,
    pub model: Option<M>,
    pub outputs_stale: bool,
    pub model_stale: bool,
    pub time: f64,
    pub start_time: f64,
    pub stop_time: Option<f64>,
    pub last_successful_time: f64,
}

pub struct Instance<M: Model> {
    pub(crate) definition: Definition<M>,
    pub(crate) core: Snapshot<M>,
    log: LogFn,
    /// Enabled log categories, in the order of [`LOG_CATEGORIES`].
    categories: [bool; 4],
    /// Strings handed out by fmi2GetString stay valid until the next call.
    pub(crate) string_cache: Vec<CString>,
    pub resource_dir: Option<PathBuf>,
}

impl<M: Model> Snapshot<M> {
    /// Just instantiated: start values, no model yet.
    fn instantiated(definition: &Definition<M>) -> Self {
        Snapshot {
            state: INSTANTIATED,
            values: Values::from_starts(&definition.table),
            model: None,
            outputs_stale: true,
            model_stale: true,
            time: M::INFO.start_time,
            start_time: M::INFO.start_time,
            stop_time: None,
            last_successful_time: M::INFO.start_time,
        }
    }
}

impl<M: Model> Instance<M> {
    pub fn new(
        definition: Definition<M>,
        name: &str,
        logging_on: bool,
        resource_dir: Option<PathBuf>,
        log: LogFn,
    ) -> Self {
        let instance = Instance {
            core: Snapshot::instantiated(&definition),
            definition,
            log,
            // Status messages are always worth showing; events and call traces only when asked for.
            categories: [logging_on, true, true, logging_on],
            string_cache: vec![],
            resource_dir,
        };
        instance.event(&format!("fmi2Instantiate: instance {name} of {}", M::INFO.model_identifier));
        instance
    }

    pub fn state(&self) -> u8 {
        self.core.state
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
            (self.log)(status, category, message);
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
    pub fn allowed(&self, function: &str, mask: u8) -> bool {
        if self.core.state & mask != 0 {
            if self.categories[3] {
                (self.log)(Status::Ok, "logAll", function);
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

    pub fn exit_initialization_mode(&mut self) -> Status {
        let started = self.ensure_model().and_then(|_| {
            let core = &mut self.core;
            core.outputs_stale = true;
            core.model.as_mut().expect("built above").exit_initialization(&core.values, &self.definition.vars)
        });
        if let Err(message) = started.and_then(|_| self.refresh()) {
            return self.fail("fmi2ExitInitializationMode", &message);
        }
        self.core.state = STEP_COMPLETE;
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
        self.event("fmi2Reset");
        Status::Ok
    }

    /// Checks value references and their type; returns the table index of each.
    fn check_refs(&mut self, function: &str, refs: &[u32], ty: VarType) -> Result<(), Status> {
        for &vr in refs {
            match self.definition.table.get(vr as usize) {
                None => {
                    return Err(self.fail(
                        function,
                        &format!("unknown value reference {vr} (this FMU has 0..{})", self.definition.table.len() - 1),
                    ))
                }
                Some(v) if v.var_type() != ty => {
                    let message =
                        format!("value reference {vr} ({}) is {}, not {}", v.name, v.var_type().name(), ty.name());
                    return Err(self.fail(function, &message));
                }
                Some(_) => {}
            }
        }
        Ok(())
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
        if let Err(status) = self.check_refs(function, refs, ty) {
            return status;
        }
        if self.core.state & (INITIALIZATION_MODE | STEP_COMPLETE) != 0 {
            if let Err(message) = self.refresh() {
                return self.fail(function, &message);
            }
        }
        let values = self.core.values.all();
        for (k, &vr) in refs.iter().enumerate() {
            write(k, &values[vr as usize]);
        }
        Status::Ok
    }

    /// The current values of `refs`, as [`Instance::get_each`] reads them (for tests and tools; it allocates).
    pub fn get(&mut self, function: &str, refs: &[u32], ty: VarType) -> Result<Vec<&Value>, Status> {
        match self.get_each(function, refs, ty, |_, _| {}) {
            Status::Ok => Ok(refs.iter().map(|&vr| &self.core.values.all()[vr as usize]).collect()),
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
        let initialized = self.core.state == STEP_COMPLETE;
        for (&vr, value) in refs.iter().zip(values.clone()) {
            let value = &value;
            let v = &self.definition.table[vr as usize];
            let refusal = match (v.causality, v.variability) {
                (Causality::Output, _) => Some(format!("{} is a calculated output and cannot be set", v.name)),
                (Causality::Parameter, Variability::Fixed) if initialized => {
                    Some(format!("{} is a fixed parameter and cannot be set after initialization", v.name))
                }
                _ => None,
            }
            .or_else(|| match value {
                Value::Real(x) if !x.is_finite() => Some(format!("{} = {x} is not finite", v.name)),
                Value::Real(x) if v.min.is_some_and(|m| *x < m) || v.max.is_some_and(|m| *x > m) => {
                    Some(format!("{} = {x} is outside {}", v.name, range_text(v.min, v.max)))
                }
                Value::Integer(i)
                    if v.min.is_some_and(|m| (*i as f64) < m) || v.max.is_some_and(|m| (*i as f64) > m) =>
                {
                    Some(format!("{} = {i} is outside {}", v.name, range_text(v.min, v.max)))
                }
                _ => None,
            });
            if let Some(message) = refusal {
                return self.fail(function, &message);
            }
        }
        for (&vr, value) in refs.iter().zip(values) {
            let causality = self.definition.table[vr as usize].causality;
            *self.core.values.slot(vr as usize) = value;
            if causality == Causality::Parameter {
                self.core.model_stale = true;
            }
            self.core.outputs_stale = true;
        }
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
                core.outputs_stale = true;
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
        }
    }

    pub fn get_fmu_state(&self) -> Snapshot<M> {
        self.core.clone()
    }

    pub fn set_fmu_state(&mut self, snapshot: &Snapshot<M>) {
        self.core = snapshot.clone();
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
