//! The FMI 2.0 co-simulation export layer, in the style of rust-fmi's fmi-export (which is FMI 3.0 only):
//! a [`Model`] trait, a generic [`instance::Instance`] that owns the state machine, and the
//! [`export_fmu!`](crate::export_fmu) macro that stamps the 34 `fmi2*` functions into a cdylib.
//! Behaviour follows modelica/Reference-FMUs: a per-function allowed-state mask, "Illegal call sequence"
//! errors, and leniency where real masters are sloppy (see shared/fmi2-conformance.md).

pub mod description;
pub mod export;
pub mod instance;
pub mod state;
pub mod variables;

pub use variables::{Causality, TableBuilder, Value, Values, VarType, Variability, Variable};

/// The fixed facts of a model that go into modelDescription.xml.
#[derive(Debug, Clone, Copy)]
pub struct ModelInfo {
    pub model_name: &'static str,
    pub model_identifier: &'static str,
    pub description: &'static str,
    pub start_time: f64,
    pub stop_time: f64,
    pub step_size: f64,
}

/// Why a step did not complete.
#[derive(Debug, Clone, PartialEq)]
pub enum StepError {
    /// The step could not be taken (e.g. the state diverged); the model keeps its state from before the step.
    Discard(String),
    /// The model is unusable from here on.
    Error(String),
}

/// A co-simulation model: its variables, how to build it from parameter values, its outputs and its step.
/// The model never sees a raw pointer; [`instance::Instance`] does all the FMI bookkeeping.
pub trait Model: Sized + Clone + 'static {
    /// Value references of the model's variables, as returned by the [`TableBuilder`].
    type Vars: Clone;
    const INFO: ModelInfo;

    fn declare(table: &mut TableBuilder) -> Self::Vars;

    /// Builds the model from the current parameter values (the start state of the simulation).
    fn build(values: &Values, vars: &Self::Vars) -> Result<Self, String>;

    /// Writes the outputs for the current state and inputs into `values`.
    fn update_outputs(&mut self, values: &mut Values, vars: &Self::Vars, time: f64) -> Result<(), String>;

    /// Advances from `time` to `time + h` with the inputs in `values` held.
    fn do_step(&mut self, values: &Values, vars: &Self::Vars, time: f64, h: f64) -> Result<(), StepError>;

    /// The model's internal state (what [`Model::build`] does not recompute), for FMU-state serialization.
    fn save_state(&self, out: &mut Vec<f64>);
    fn load_state(&mut self, state: &[f64]) -> Result<(), String>;
}

/// A model's table, value references and GUID, built once per instance (cheap) so no global state is needed.
#[derive(Debug, Clone)]
pub struct Definition<M: Model> {
    pub table: Vec<Variable>,
    pub vars: M::Vars,
    guid: String,
}

impl<M: Model> Definition<M> {
    pub fn new() -> Self {
        let mut builder = TableBuilder::default();
        let vars = M::declare(&mut builder);
        let table = builder.finish();
        let guid = description::fingerprint(&description::write::<M>(&table, ""));
        Definition { table, vars, guid }
    }

    /// The GUID: a fingerprint of the description written with an empty guid.
    pub fn guid(&self) -> &str {
        &self.guid
    }

    /// The complete modelDescription.xml.
    pub fn model_description(&self) -> String {
        description::write::<M>(&self.table, &self.guid)
    }
}

impl<M: Model> Default for Definition<M> {
    fn default() -> Self {
        Self::new()
    }
}

/// The log categories declared in modelDescription.xml, in this order.
pub const LOG_CATEGORIES: [(&str, &str); 4] = [
    ("logEvents", "Instantiation, initialization, termination and other events"),
    ("logStatusWarning", "Calls that return fmi2Warning or fmi2Discard"),
    ("logStatusError", "Calls that return fmi2Error or fmi2Fatal"),
    ("logAll", "Everything, including every call"),
];
