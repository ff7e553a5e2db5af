//! Export a Rust model as an FMI 2.0 co-simulation FMU.
//!
//! What it is: the export side of FMI 2.0 for co-simulation, in the style of rust-fmi's fmi-export (which is
//! FMI 3.0 only). A model implements [`Model`]: it declares its variables once in a [`TableBuilder`], builds
//! itself from parameter values, computes its outputs and steps. [`instance::Instance`] owns everything the
//! standard asks of an FMU around that: the state machine with a per-function allowed-state mask
//! ("Illegal call sequence" errors, as modelica/Reference-FMUs do), the Set/Get rules of causality and
//! variability, logging, FMU states and their serialization. [`description`] writes `modelDescription.xml`
//! from the same variable table, with a GUID that is a fingerprint of the description; [`documentation`]
//! writes the FMU's `documentation/index.html`. [`export_fmu!`] stamps the 34 `fmi2*` functions of a
//! co-simulation FMU into a `cdylib`, each checked at compile time against the standard's function type
//! ([`fmi2_sys`]); [`export`] is the only `unsafe extern "C"` code, and no panic crosses it.
//!
//! What it is not: no model exchange, no directional derivatives or input interpolation (those functions
//! exist and return `fmi2Error`), no asynchronous steps, no zip packaging (a build tool zips the binary,
//! the description and the documentation), and nothing about any particular model.
//!
//! [`example::MassSpring`] is a complete model and the template for a new one; `examples/mass_spring.rs`
//! exports it as an FMU:
//!
//! ```ignore
//! fmi2_export::export_fmu!(fmi2_export::example::MassSpring);
//! ```
//!
//! Behaviour where masters are sloppy follows `shared/fmi2-conformance.md`: Set of inputs and parameters
//! while instantiated, Get of any variable in initialization mode and after Terminate, direct-feedthrough
//! outputs recomputed on Get after Set, a NULL resource location and an undefined stop time accepted.

// `!(x > 0.0)` is deliberate throughout: unlike `x <= 0.0` it also rejects NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod description;
pub mod documentation;
pub mod example;
pub mod export;
pub mod instance;
pub mod state;
pub mod testing;
pub mod variables;

pub use variables::{Causality, TableBuilder, Value, Values, VarType, Variability, Variable};

/// The fixed facts of a model that go into modelDescription.xml.
#[derive(Debug, Clone, Copy)]
pub struct ModelInfo {
    pub model_name: &'static str,
    pub model_identifier: &'static str,
    pub description: &'static str,
    /// The model's `version` attribute.
    pub version: &'static str,
    /// The `generationTool` attribute: what made the FMU.
    pub generation_tool: &'static str,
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

    /// Advances from `time` to `time + h` with the inputs in `values` held. The outputs in `values` may be
    /// stale here (they are recomputed with [`Model::update_outputs`] after the step): read inputs and
    /// parameters only.
    fn do_step(&mut self, values: &Values, vars: &Self::Vars, time: f64, h: f64) -> Result<(), StepError>;

    /// Called once in fmi2ExitInitializationMode, after [`Model::build`], with the inputs the master set during
    /// initialization: for a model whose start state follows its inputs (a drive that starts holding its first
    /// command). Nothing by default.
    fn exit_initialization(&mut self, _values: &Values, _vars: &Self::Vars) -> Result<(), String> {
        Ok(())
    }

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

pub use fmi2_sys;

/// The log categories declared in modelDescription.xml, in this order.
pub const LOG_CATEGORIES: [(&str, &str); 4] = [
    ("logEvents", "Instantiation, initialization, termination and other events"),
    ("logStatusWarning", "Calls that return fmi2Warning or fmi2Discard"),
    ("logStatusError", "Calls that return fmi2Error or fmi2Fatal"),
    ("logAll", "Everything, including every call"),
];
