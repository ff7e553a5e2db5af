//! Export a Rust model as an FMI 2.0 and an FMI 3.0 FMU for model exchange and co-simulation, all from one
//! binary.
//!
//! What it is: the export side of FMI 2.0 and FMI 3.0, in the style of rust-fmi's fmi-export (which is FMI 3.0
//! only). A
//! model implements [`Model`]: it declares its variables once in a [`TableBuilder`] (with its continuous
//! states, their derivatives and its event indicators), builds itself from parameter values, computes its
//! outputs, its derivatives and event indicators, handles its events and steps (for co-simulation, usually
//! with the crate's own integrator over its derivatives, [`integrate::rk4`]). [`instance::Instance`] owns everything the
//! standard asks of an FMU around that: the state machine with a per-function allowed-state mask
//! ("Illegal call sequence" errors, as modelica/Reference-FMUs do), the Set/Get rules of causality and
//! variability, logging, FMU states and their serialization. [`description`] writes `modelDescription.xml`
//! from the same variable table, with a GUID that is a fingerprint of the description; [`documentation`]
//! writes the FMU's `documentation/index.html`. [`export_fmu!`] stamps the 44 `fmi2*` functions of a
//! model-exchange and co-simulation FMU into a `cdylib`, each checked at compile time against the standard's
//! function type ([`fmi2_sys`]); [`export`] is the only `unsafe extern "C"` code beside [`export3`], and no
//! panic crosses either. For FMI 3.0, [`fmi3`] sees the same table as FMI 3.0 does (the arrays a model declares
//! with [`TableBuilder::array`], `time`, the event indicators) and writes its description with an
//! instantiationToken that is its fingerprint; [`export_fmu3!`] stamps the 75 `fmi3*` functions, checked against
//! [`fmi3_sys`], on the same [`instance::Instance`] (which then logs FMI 3.0 names).
//!
//! A model may be configured by a file in its FMU's resources ([`Model::configure`], called first at
//! instantiation): one binary then serves many FMUs, each archive with its own file and the description made
//! from it ([`Model::info`] names it, [`TableBuilder::array_of`] sizes its arrays at run time).
//!
//! Types: FMI 2.0's Real, Integer, Boolean and String (FMI 3.0's Float64, Int32, Boolean, String), and FMI 3.0's
//! Int64 and UInt64 ([`VarType`]); a model that declares one of these two is an FMI 3.0 FMU only
//! ([`Definition::model_description`] and fmi2Instantiate refuse it, naming the variable). No Float32, 8-, 16- or
//! unsigned 32-bit integers, Binary or Clocks (their functions exist and refuse any value reference).
//!
//! What it is not: no input interpolation (those functions exist and return `fmi2Error`; directional
//! derivatives are a model's choice, [`Model::directional_derivative`]), no asynchronous steps, no zip packaging (a build tool zips the binary, the description and the
//! documentation), and nothing about any particular model.
//!
//! [`example::MassSpring`] is a complete model and the template for a new one; `examples/mass_spring.rs`
//! exports it as an FMU:
//!
//! ```ignore
//! fmi_export::export_fmu!(fmi_export::example::MassSpring);
//! fmi_export::export_fmu3!(fmi_export::example::MassSpring);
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
pub mod export3;
pub mod fmi3;
pub mod instance;
pub mod integrate;
pub mod state;
pub mod testing;
pub mod variables;

pub use variables::{Array, Causality, Table, TableBuilder, Value, Values, VarType, Variability, Variable};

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
    /// The model asks the master to end the simulation at this time, which it has reached (its state is the
    /// state there, and the step ends there): FMI 2.0's Discard with fmi2Terminated, FMI 3.0's
    /// terminateSimulation.
    Terminate(f64),
}

/// What a model reports after handling an event ([`Model::event`]): the fields of fmi2EventInfo that a model
/// decides (a model here never needs another event iteration, and its nominals never change).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct EventUpdate {
    /// The event changed the continuous states (the master must read them again).
    pub states_changed: bool,
    /// The time of the next time event, if there is one.
    pub next_event_time: Option<f64>,
    /// The model asks the master to end the simulation.
    pub terminate: bool,
}

/// A model: its variables, how to build it from parameter values, its outputs, its continuous-time equations
/// (states, derivatives, event indicators, events) for model exchange and its step for co-simulation. The model
/// never sees a raw pointer; [`instance::Instance`] does all the FMI bookkeeping. A model without continuous
/// states keeps the defaults of the model-exchange methods.
pub trait Model: Sized + Clone + 'static {
    /// Value references of the model's variables, as returned by the [`TableBuilder`].
    type Vars: Clone + Send + Sync;
    const INFO: ModelInfo;

    fn declare(table: &mut TableBuilder) -> Self::Vars;

    /// The model's name, identifier and experiment: [`Model::INFO`] unless a configured model says otherwise.
    fn info() -> ModelInfo {
        Self::INFO
    }

    /// A model configured by a file in its FMU's resources (one binary serving many FMUs, each archive with
    /// its own file) reads it here: instantiation calls this before anything else with the resource folder
    /// (None where the master gave none), and an Err refuses the instantiation with its reason. What it reads
    /// may shape [`Model::declare`] and [`Model::info`], so the description, GUID and instantiation token are
    /// those of the configuration. Nothing by default.
    fn configure(_resources: Option<&std::path::Path>) -> Result<(), String> {
        Ok(())
    }

    /// Builds the model from the current parameter values (the start state of the simulation).
    fn build(values: &Values, vars: &Self::Vars) -> Result<Self, String>;

    /// Writes the outputs for the current state and inputs into `values`.
    fn update_outputs(&mut self, values: &mut Values, vars: &Self::Vars, time: f64) -> Result<(), String>;

    /// Co-simulation: advances from `time` to `time + h` with the inputs in `values` held. The outputs in
    /// `values` may be stale here (they are recomputed with [`Model::update_outputs`] after the step): read
    /// inputs and parameters only. A model with continuous states usually calls [`integrate::rk4`].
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

    /// Model exchange: writes the continuous states into `x`, in the order their derivatives were declared with
    /// [`TableBuilder::state_derivative`] (`x` has exactly that many elements).
    fn continuous_states(&self, _x: &mut [f64]) {}

    /// Model exchange: takes the continuous states `x` (finite, in the same order).
    fn set_continuous_states(&mut self, _x: &[f64]) {}

    /// Model exchange: d/dt of the continuous states at `time` for the inputs and parameters in `values`.
    fn derivatives(&self, _values: &Values, _vars: &Self::Vars, _time: f64, _dx: &mut [f64]) -> Result<(), String> {
        Ok(())
    }

    /// Model exchange: the event indicators (as many as [`TableBuilder::event_indicators`] declared); an event
    /// happens where one changes sign.
    fn event_indicators(&self, _values: &Values, _vars: &Self::Vars, _time: f64, _z: &mut [f64]) -> Result<(), String> {
        Ok(())
    }

    /// Whether [`Model::exit_initialization`] makes the start state follow the inputs: then every initial
    /// unknown depends on every input (`<InitialUnknowns>` says so); otherwise only on the inputs each output
    /// declares, and on the parameters.
    const INITIALIZATION_READS_INPUTS: bool = false;

    /// Whether the model provides [`Model::directional_derivative`] (`providesDirectionalDerivative`).
    const PROVIDES_DIRECTIONAL_DERIVATIVE: bool = false;

    /// The directional derivative of every state derivative and every Real output along a direction of the
    /// continuous states and Real inputs (fmi2GetDirectionalDerivative): `seed[vr]` is the direction's component
    /// for each state and input, 0 for every other variable; the result goes into `out[vr]` of every derivative
    /// and output (both indexed by value reference).
    fn directional_derivative(
        &self,
        _values: &Values,
        _vars: &Self::Vars,
        _time: f64,
        _seed: &[f64],
        _out: &mut [f64],
    ) -> Result<(), String> {
        Err("this model provides no directional derivatives".into())
    }

    /// Model exchange: the nominal magnitude of each continuous state (for an importing solver's error norm).
    fn nominals(&self, x: &mut [f64]) {
        x.fill(1.0);
    }

    /// What happens at an event (fmi2NewDiscreteStates, and [`integrate::rk4`] where it locates one): the model
    /// updates its discrete state, may change its continuous states, and says so. Called at every event
    /// iteration, so it must change nothing where no event happened. Nothing by default.
    fn event(&mut self, _values: &Values, _vars: &Self::Vars, _time: f64) -> Result<EventUpdate, String> {
        Ok(EventUpdate::default())
    }
}

/// A model's table, value references and GUID. Built once per process and shared by its instances
/// ([`Definition::shared`]): the GUID is a fingerprint of the whole description, which takes writing it.
#[derive(Debug, Clone)]
pub struct Definition<M: Model> {
    pub table: Table,
    pub vars: M::Vars,
    guid: String,
    /// Each variable as Get and Set check it (see [`variables::Access`]).
    pub(crate) access: Vec<variables::Access>,
    /// The FMI 3.0 view of the table and its instantiationToken, made when first asked for.
    layout3: std::sync::OnceLock<std::sync::Arc<fmi3::Layout>>,
    token: std::sync::OnceLock<String>,
}

/// One shared definition per model type in this process (a generic function cannot own a static).
static SHARED: std::sync::Mutex<Vec<(std::any::TypeId, Box<dyn std::any::Any + Send + Sync>)>> =
    std::sync::Mutex::new(Vec::new());

impl<M: Model> Definition<M> {
    pub fn new() -> Self {
        let mut builder = TableBuilder::default();
        let vars = M::declare(&mut builder);
        let table = builder.finish();
        // A model of FMI 3.0 types only has no FMI 2.0 description: its FMI 3.0 one identifies it then (its
        // serialized FMU states carry this GUID).
        let guid = description::fingerprint(&match table.fmi3_only() {
            None => description::write::<M>(&table, ""),
            Some(_) => fmi3::write::<M>(&table, &fmi3::Layout::of(&table), ""),
        });
        let access = variables::Access::of_table(&table);
        Definition { table, vars, guid, access, layout3: Default::default(), token: Default::default() }
    }

    /// This process's definition of `M`, built by the first caller.
    pub fn shared() -> std::sync::Arc<Self> {
        let mut shared = SHARED.lock().unwrap_or_else(|e| e.into_inner());
        let id = std::any::TypeId::of::<M>();
        if let Some(found) = shared.iter().find(|(t, _)| *t == id) {
            if let Some(definition) = found.1.downcast_ref::<std::sync::Arc<Self>>() {
                return definition.clone();
            }
        }
        let definition = std::sync::Arc::new(Self::new());
        shared.push((id, Box::new(definition.clone())));
        definition
    }

    /// The GUID: a fingerprint of the description written with an empty guid.
    pub fn guid(&self) -> &str {
        &self.guid
    }

    /// The complete FMI 2.0 modelDescription.xml, or why the model has none (a variable of a type only FMI 3.0
    /// has).
    pub fn model_description(&self) -> Result<String, String> {
        match self.fmi2_refusal() {
            Some(why) => Err(why),
            None => Ok(description::write::<M>(&self.table, &self.guid)),
        }
    }

    /// Why the model cannot be an FMI 2.0 FMU, naming the first variable of a type FMI 2.0 does not have.
    pub fn fmi2_refusal(&self) -> Option<String> {
        self.table.fmi3_only().map(|v| {
            format!(
                "{} is of type {}, which FMI 2.0 does not have: {} is an FMI 3.0 FMU only",
                v.name,
                v.var_type().fmi3_name(),
                M::info().model_name
            )
        })
    }

    /// The variables as FMI 3.0 addresses them.
    pub fn fmi3_layout(&self) -> std::sync::Arc<fmi3::Layout> {
        self.layout3.get_or_init(|| std::sync::Arc::new(fmi3::Layout::of(&self.table))).clone()
    }

    /// The FMI 3.0 instantiationToken: a fingerprint of the FMI 3.0 description written with an empty token.
    pub fn instantiation_token(&self) -> String {
        self.token
            .get_or_init(|| description::fingerprint(&fmi3::write::<M>(&self.table, &self.fmi3_layout(), "")))
            .clone()
    }

    /// The complete FMI 3.0 modelDescription.xml.
    pub fn model_description_fmi3(&self) -> String {
        fmi3::write::<M>(&self.table, &self.fmi3_layout(), &self.instantiation_token())
    }
}

/// Drops this library's shared definitions. The export macros run it when the FMU's shared library is unloaded,
/// so that a master that loads and unloads an FMU again and again (fmpy's `FMU2Slave` with `freeLibrary`, a
/// tool that opens the FMU per run) does not keep one more copy per load: Rust never drops a static. An instance
/// still alive keeps its own reference; a later instantiation builds the definition again.
#[doc(hidden)]
pub extern "C" fn release_definitions() {
    let taken = std::mem::take(&mut *SHARED.lock().unwrap_or_else(|e| e.into_inner()));
    drop(taken);
}

/// Registers [`release_definitions`] as a destructor of the shared library (ELF `.fini_array`, Mach-O
/// `__mod_term_func`), which the dynamic loader runs at dlclose. Used by the export macros; on other platforms
/// nothing is registered (the definition lives until the process ends).
#[doc(hidden)]
#[macro_export]
macro_rules! release_at_unload {
    () => {
        #[cfg(any(target_os = "linux", target_os = "android", target_os = "freebsd"))]
        #[used]
        #[unsafe(link_section = ".fini_array")]
        static RELEASE_DEFINITIONS: extern "C" fn() = $crate::release_definitions;
        #[cfg(target_vendor = "apple")]
        #[used]
        #[unsafe(link_section = "__DATA,__mod_term_func")]
        static RELEASE_DEFINITIONS: extern "C" fn() = $crate::release_definitions;
    };
}

impl<M: Model> Default for Definition<M> {
    fn default() -> Self {
        Self::new()
    }
}

pub use fmi2_sys;
pub use fmi3_sys;

/// The log categories declared in modelDescription.xml, in this order.
pub const LOG_CATEGORIES: [(&str, &str); 4] = [
    ("logEvents", "Instantiation, initialization, termination and other events"),
    ("logStatusWarning", "Calls that return Warning or Discard"),
    ("logStatusError", "Calls that return Error or Fatal"),
    ("logAll", "Everything, including every call"),
];
