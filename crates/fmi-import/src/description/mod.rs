//! The parts of a modelDescription.xml a master needs, in one model for both standards ([`ModelDescription`]),
//! read leniently: anything a master does not use (Annotations, units, display units, most type definitions,
//! vendor annotations) is skipped. [`parse`] reads either standard by its fmiVersion: FMI 2.0 in [`fmi2`], FMI 3.0
//! in [`fmi3`], each reader a leaf that knows only this model and the helpers here.

use serde::Deserialize;

use crate::error::{fail, Result};
use crate::xml::{from_xml, root_element};

pub mod fmi2;
pub mod fmi3;

pub use fmi2_sys::scalar::{Causality, VarType, Variability};

/// One scalar variable: an FMI 2.0 ScalarVariable, or an FMI 3.0 scalar variable or one element of an array.
#[derive(Debug, Clone, PartialEq)]
pub struct ScalarVariable {
    /// Its name (an FMI 3.0 array's element: `u[2]`, `A[1,2]`).
    pub name: String,
    /// What the instance's calls pass: the value reference (FMI 2.0), the position in
    /// [`ModelDescription::variables`] (FMI 3.0; the FMU's own is in [`ScalarVariable::fmi3`]).
    pub value_reference: u32,
    /// Its causality (`local` when the file says none).
    pub causality: Causality,
    /// Its variability (`continuous` when the file says none, as FMI 2.0 defaults).
    pub variability: Variability,
    /// The `initial` attribute as written, if any.
    pub initial: Option<String>,
    /// Enumerations are Integers on the C interface.
    pub var_type: VarType,
    /// The start value as written (an FMI 3.0 array's: this element's).
    pub start: Option<String>,
    /// The unit: the variable's own, or its declared type's.
    pub unit: Option<String>,
    /// A state derivative's state: the `derivative` attribute (an index into the variables, from 0).
    pub derivative_of: Option<usize>,
    /// The `description` attribute, if any.
    pub description: Option<String>,
    /// An FMI 3.0 scalar: the FMU's variable it is (an element of); None in FMI 2.0.
    pub fmi3: Option<Fmi3Scalar>,
    /// An FMI 2.0 Enumeration (an Integer on the C interface; FMI 3.0's say so in their type).
    pub enumeration: bool,
    /// Its declared type (the `declaredType` attribute), if any.
    pub declared_type: Option<String>,
    /// An FMI 3.0 structural parameter (a parameter to an importer that never enters configuration mode).
    pub structural: bool,
}

/// The types of FMI 3.0 variables, named as the standard names them.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[allow(missing_docs)]
pub enum Fmi3Type {
    Float32,
    Float64,
    Int8,
    UInt8,
    Int16,
    UInt16,
    Int32,
    UInt32,
    Int64,
    UInt64,
    Boolean,
    String,
    Binary,
    Enumeration,
    Clock,
}

impl Fmi3Type {
    /// The type's name as the standard writes it (`Float64`).
    pub fn name(self) -> &'static str {
        use Fmi3Type as T;
        match self {
            T::Float32 => "Float32",
            T::Float64 => "Float64",
            T::Int8 => "Int8",
            T::UInt8 => "UInt8",
            T::Int16 => "Int16",
            T::UInt16 => "UInt16",
            T::Int32 => "Int32",
            T::UInt32 => "UInt32",
            T::Int64 => "Int64",
            T::UInt64 => "UInt64",
            T::Boolean => "Boolean",
            T::String => "String",
            T::Binary => "Binary",
            T::Enumeration => "Enumeration",
            T::Clock => "Clock",
        }
    }

    /// The master's value type: Floats are Reals, every integer type (and an Enumeration) an Integer; a Binary
    /// or a Clock counts as a String, which is never recorded, connected by type, or set from text.
    pub fn var_type(self) -> VarType {
        use Fmi3Type as T;
        match self {
            T::Float32 | T::Float64 => VarType::Real,
            T::Boolean => VarType::Boolean,
            T::String | T::Binary | T::Clock => VarType::String,
            _ => VarType::Integer,
        }
    }
}

/// What an FMI 3.0 scalar is in its FMU: the variable's value reference, the element's index (row-major, from 0)
/// among the variable's `len` (1 for a scalar variable), and the exact type.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Fmi3Scalar {
    /// The FMU's value reference of the variable.
    pub value_reference: u32,
    /// The element's index in the variable, row-major, from 0.
    pub element: usize,
    /// How many elements the variable has (1 for a scalar variable).
    pub len: usize,
    /// The variable's exact type.
    pub ty: Fmi3Type,
}

/// An array: its scalars are `variables[first..first + len]`.
#[derive(Debug, Clone, PartialEq)]
pub struct Array {
    /// The array's name (`u`), which names all its elements.
    pub name: String,
    /// The index of its first element in [`ModelDescription::variables`].
    pub first: usize,
    /// How many elements it has.
    pub len: usize,
}

/// The `<CoSimulation>` element: what an importer that lets the FMU integrate itself needs to know.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct CoSimulation {
    /// The binary's name (`binaries/<platform>/<modelIdentifier>.so`).
    pub model_identifier: String,
    /// Whether a step may differ in length from the one before.
    pub can_handle_variable_communication_step_size: bool,
    /// Whether the FMU's state can be saved and restored.
    pub can_get_and_set_fmu_state: bool,
    /// The binary keeps state of its own across instances: each instance needs its own copy of it.
    pub can_be_instantiated_only_once_per_process: bool,
    /// Whether the FMU gives directional derivatives.
    pub provides_directional_derivative: bool,
}

/// The `<ModelExchange>` element: what an importer that integrates the FMU itself needs to know.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ModelExchange {
    /// The binary's name (`binaries/<platform>/<modelIdentifier>.so`), which may differ from co-simulation's.
    pub model_identifier: String,
    /// Whether the importer may skip fmi2CompletedIntegratorStep.
    pub completed_integrator_step_not_needed: bool,
    /// Whether the FMU gives directional derivatives.
    pub provides_directional_derivative: bool,
    /// Whether the FMU's state can be saved and restored.
    pub can_get_and_set_fmu_state: bool,
    /// The binary keeps state of its own across instances: each instance needs its own copy of it.
    pub can_be_instantiated_only_once_per_process: bool,
}

/// An unknown of `<ModelStructure>`: its variable (an index into [`ModelDescription::variables`], from 0) and the
/// variables it depends on (`None`: on all of them, as the standard says when the attribute is absent).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Unknown {
    /// The unknown's variable, an index into [`ModelDescription::variables`].
    pub variable: usize,
    /// The variables it depends on, indices like `variable`; `None`: all of them.
    pub dependencies: Option<Vec<usize>>,
}

/// `<ModelStructure>`: the outputs, the state derivatives and the initial unknowns.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ModelStructure {
    /// The outputs, in the file's order.
    pub outputs: Vec<Unknown>,
    /// The state derivatives, in the order of the continuous-state vector.
    pub derivatives: Vec<Unknown>,
    /// What initialization computes (FMI 2.0's `<InitialUnknowns>`).
    pub initial_unknowns: Vec<Unknown>,
}

/// The `<DefaultExperiment>` element: the run the model was made for, each attribute if given.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct DefaultExperiment {
    /// The start time, s.
    pub start_time: Option<f64>,
    /// The stop time, s.
    pub stop_time: Option<f64>,
    /// The communication step the model was made for, s.
    pub step_size: Option<f64>,
    /// The relative tolerance the model was made for (a master passes it to fmi2SetupExperiment).
    pub tolerance: Option<f64>,
}

/// What a master needs of a modelDescription.xml, FMI 2.0 or 3.0.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ModelDescription {
    /// The `fmiVersion` attribute (`2.0`, `3.0`).
    pub fmi_version: String,
    /// The `modelName` attribute.
    pub model_name: String,
    /// FMI 2.0's `guid`, FMI 3.0's `instantiationToken`: what instantiation passes back.
    pub guid: String,
    /// The `<CoSimulation>` element, if declared.
    pub co_simulation: Option<CoSimulation>,
    /// The `<ModelExchange>` element, if declared.
    pub model_exchange: Option<ModelExchange>,
    /// FMI 3.0's `<ScheduledExecution>` is declared (which this import does not run).
    pub scheduled_execution: bool,
    /// How many event indicators model exchange reports.
    pub number_of_event_indicators: u32,
    /// The `<DefaultExperiment>` (every field `None` when absent).
    pub default_experiment: DefaultExperiment,
    /// Every scalar, in the file's order (an FMI 3.0 array's elements in a row).
    pub variables: Vec<ScalarVariable>,
    /// FMI 3.0 arrays, and FMI 2.0's runs of `a[1]`..`a[n]` (see `structured_arrays`).
    pub arrays: Vec<Array>,
    /// The `<ModelStructure>`, its indices checked.
    pub model_structure: ModelStructure,
}

impl ModelDescription {
    /// The scalar named `name`.
    pub fn variable(&self, name: &str) -> Option<&ScalarVariable> {
        self.variables.iter().find(|v| v.name == name)
    }

    /// The scalars `name` stands for: the variable of that name, or every element of the FMI 3.0 array.
    pub fn elements(&self, name: &str) -> Option<&[ScalarVariable]> {
        match self.variables.iter().position(|v| v.name == name) {
            Some(k) => Some(&self.variables[k..k + 1]),
            None => self.arrays.iter().find(|a| a.name == name).map(|a| &self.variables[a.first..a.first + a.len]),
        }
    }

    /// Whether this is an FMI 3.0 description.
    pub fn is_fmi3(&self) -> bool {
        self.fmi_version.starts_with('3')
    }

    /// The variables of causality output, in the file's order.
    pub fn outputs(&self) -> impl Iterator<Item = &ScalarVariable> {
        self.variables.iter().filter(|v| v.causality == Causality::Output)
    }

    /// The continuous states, in the order of their derivatives in `<ModelStructure><Derivatives>` (the order of
    /// fmi2GetContinuousStates): for each derivative, the variable its `derivative` attribute names.
    pub fn continuous_states(&self) -> Vec<&ScalarVariable> {
        let state_of = |d: &Unknown| self.variables[d.variable].derivative_of.map(|s| &self.variables[s]);
        self.model_structure.derivatives.iter().filter_map(state_of).collect()
    }
}

/// `<DefaultExperiment>` as serde reads it (the same element in FMI 2.0 and 3.0).
#[derive(Deserialize)]
pub(crate) struct RawDefaultExperiment {
    #[serde(rename = "@startTime")]
    start_time: Option<String>,
    #[serde(rename = "@stopTime")]
    stop_time: Option<String>,
    #[serde(rename = "@stepSize")]
    step_size: Option<String>,
    #[serde(rename = "@tolerance")]
    tolerance: Option<String>,
}

pub(crate) fn flag(value: &Option<String>) -> bool {
    matches!(value.as_deref().map(str::trim), Some("true") | Some("1"))
}

fn real(key: &str, value: &Option<String>) -> Result<Option<f64>> {
    value.as_deref().map(|v| v.trim().parse::<f64>().map_err(|_| fail!("{key}=\"{v}\" is not a number"))).transpose()
}

/// `<DefaultExperiment>`, its numbers checked (the same element in FMI 2.0 and 3.0).
pub(crate) fn default_experiment(raw: Option<RawDefaultExperiment>) -> Result<DefaultExperiment> {
    let field = |get: fn(&RawDefaultExperiment) -> &Option<String>, key: &str| {
        raw.as_ref().map(|e| real(key, get(e))).transpose().map(Option::flatten)
    };
    Ok(DefaultExperiment {
        start_time: field(|e| &e.start_time, "startTime")?,
        stop_time: field(|e| &e.stop_time, "stopTime")?,
        step_size: field(|e| &e.step_size, "stepSize")?,
        tolerance: field(|e| &e.tolerance, "tolerance")?,
    })
}

/// A variable's causality attribute (`local` when there is none); `more` lists what the standard adds to FMI
/// 2.0's, for the message.
pub(crate) fn causality_of(name: &str, word: Option<&str>, more: &str) -> Result<Causality> {
    match word.map(str::trim) {
        None => Ok(Causality::Local),
        Some(word) => Causality::from_word(word).ok_or_else(|| {
            fail!("variable {name}: causality=\"{word}\" is none of the standard's (parameter, calculatedParameter, input, output, local, independent{more})")
        }),
    }
}

/// A variable's variability attribute (`default` when there is none).
pub(crate) fn variability_of(name: &str, word: Option<&str>, default: Variability) -> Result<Variability> {
    match word.map(str::trim) {
        None => Ok(default),
        Some(word) => Variability::from_word(word).ok_or_else(|| {
            fail!("variable {name}: variability=\"{word}\" is none of the standard's (constant, fixed, tunable, discrete, continuous)")
        }),
    }
}

#[derive(Deserialize)]
struct RawVersion {
    #[serde(rename = "@fmiVersion", default)]
    fmi_version: String,
}

/// Parses modelDescription.xml text, FMI 2.0 or 3.0 by its fmiVersion. Errors name the line of malformed XML.
pub fn parse(xml: &str) -> Result<ModelDescription> {
    match root_element(xml)?.as_deref() {
        Some("fmiModelDescription") => {}
        _ => return Err(fail!("no <fmiModelDescription> element")),
    }
    let version: RawVersion = from_xml(xml)?;
    if version.fmi_version.trim().starts_with('3') {
        fmi3::parse(xml)
    } else {
        fmi2::parse(xml)
    }
}
