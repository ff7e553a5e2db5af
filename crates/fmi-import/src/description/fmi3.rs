//! Reads an FMI 3.0 modelDescription.xml into the master's one model of a description ([`ModelDescription`]),
//! leniently as for FMI 2.0. Arrays become their scalars, named as FMI 2.0 names them (`u[1]`..`u[4]`, row-major
//! `A[1,2]` for a matrix), so that every name, connection, pattern and CSV column works alike for both standards;
//! [`ModelDescription::arrays`] keeps each array, so that `body.force` can name all of it.
//!
//! For an FMI 3.0 scalar, [`ScalarVariable::value_reference`] is its position in [`ModelDescription::variables`]
//! (what the master's calls pass), and [`ScalarVariable::fmi3`] holds the FMU's own value reference, the
//! element's index and the variable's exact type.

use serde::Deserialize;

use super::{
    causality_of, default_experiment, flag, variability_of, Array, Causality, CoSimulation, Fmi3Scalar, Fmi3Type,
    ModelDescription, ModelExchange, ModelStructure, RawDefaultExperiment, ScalarVariable, Unknown, VarType,
    Variability,
};
use crate::error::{fail, Result};
use crate::xml::from_xml;

#[derive(Deserialize)]
struct Raw {
    #[serde(rename = "@fmiVersion", default)]
    fmi_version: String,
    #[serde(rename = "@modelName", default)]
    model_name: String,
    #[serde(rename = "@instantiationToken", default)]
    instantiation_token: String,
    #[serde(rename = "CoSimulation")]
    co_simulation: Option<RawInterface>,
    #[serde(rename = "ModelExchange")]
    model_exchange: Option<RawInterface>,
    #[serde(rename = "ScheduledExecution")]
    scheduled_execution: Option<RawInterface>,
    #[serde(rename = "TypeDefinitions")]
    type_definitions: Option<RawTypes>,
    #[serde(rename = "DefaultExperiment")]
    default_experiment: Option<RawDefaultExperiment>,
    #[serde(rename = "ModelVariables")]
    model_variables: Option<RawVariables>,
    #[serde(rename = "ModelStructure")]
    model_structure: Option<RawStructure>,
}

#[derive(Deserialize)]
struct RawInterface {
    #[serde(rename = "@modelIdentifier", default)]
    model_identifier: String,
    #[serde(rename = "@canHandleVariableCommunicationStepSize")]
    variable_step: Option<String>,
    #[serde(rename = "@canGetAndSetFMUState")]
    fmu_state: Option<String>,
    #[serde(rename = "@canBeInstantiatedOnlyOncePerProcess")]
    once_per_process: Option<String>,
    #[serde(rename = "@needsCompletedIntegratorStep")]
    needs_completed_integrator_step: Option<String>,
    #[serde(rename = "@providesDirectionalDerivatives")]
    directional_derivatives: Option<String>,
}

#[derive(Deserialize)]
struct RawTypes {
    #[serde(rename = "$value", default)]
    types: Vec<RawTypeDefinition>,
}

#[derive(Deserialize)]
struct RawTypeDefinition {
    #[serde(rename = "@name")]
    name: Option<String>,
    #[serde(rename = "@unit")]
    unit: Option<String>,
}

#[derive(Deserialize)]
struct RawVariables {
    #[serde(rename = "$value", default)]
    variables: Vec<RawVariable>,
}

/// A variable element: its name is its type.
#[derive(Deserialize)]
enum RawVariable {
    Float32(RawAttributes),
    Float64(RawAttributes),
    Int8(RawAttributes),
    UInt8(RawAttributes),
    Int16(RawAttributes),
    UInt16(RawAttributes),
    Int32(RawAttributes),
    UInt32(RawAttributes),
    Int64(RawAttributes),
    UInt64(RawAttributes),
    Boolean(RawAttributes),
    String(RawAttributes),
    Binary(RawAttributes),
    Enumeration(RawAttributes),
    Clock(RawAttributes),
}

#[derive(Deserialize)]
struct RawAttributes {
    #[serde(rename = "@name")]
    name: Option<String>,
    #[serde(rename = "@valueReference")]
    value_reference: Option<String>,
    #[serde(rename = "@causality")]
    causality: Option<String>,
    #[serde(rename = "@variability")]
    variability: Option<String>,
    #[serde(rename = "@initial")]
    initial: Option<String>,
    #[serde(rename = "@description")]
    description: Option<String>,
    #[serde(rename = "@start")]
    start: Option<String>,
    #[serde(rename = "@unit")]
    unit: Option<String>,
    #[serde(rename = "@declaredType")]
    declared_type: Option<String>,
    #[serde(rename = "@derivative")]
    derivative: Option<String>,
    #[serde(rename = "Dimension", default)]
    dimensions: Vec<RawDimension>,
    #[serde(rename = "Start", default)]
    starts: Vec<RawStart>,
    #[serde(rename = "Alias", default)]
    aliases: Vec<RawAlias>,
}

/// Another name of the same variable (FMI 3.0 `<Alias>`), with its own description.
#[derive(Deserialize)]
struct RawAlias {
    #[serde(rename = "@name")]
    name: Option<String>,
    #[serde(rename = "@description")]
    description: Option<String>,
}

#[derive(Deserialize)]
struct RawDimension {
    #[serde(rename = "@start")]
    start: Option<String>,
    #[serde(rename = "@valueReference")]
    value_reference: Option<String>,
}

#[derive(Deserialize)]
struct RawStart {
    #[serde(rename = "@value")]
    value: Option<String>,
}

#[derive(Deserialize, Default)]
struct RawStructure {
    #[serde(rename = "Output", default)]
    outputs: Vec<RawUnknown>,
    #[serde(rename = "ContinuousStateDerivative", default)]
    derivatives: Vec<RawUnknown>,
    #[serde(rename = "InitialUnknown", default)]
    initial_unknowns: Vec<RawUnknown>,
    #[serde(rename = "EventIndicator", default)]
    event_indicators: Vec<RawUnknown>,
}

#[derive(Deserialize)]
struct RawUnknown {
    #[serde(rename = "@valueReference")]
    value_reference: Option<String>,
    #[serde(rename = "@dependencies")]
    dependencies: Option<String>,
}

fn unsigned(what: &str, text: &str) -> Result<u32> {
    text.trim().parse().map_err(|_| fail!("{what}=\"{text}\" is not an unsigned integer"))
}

impl RawVariable {
    fn split(self) -> (Fmi3Type, RawAttributes) {
        use RawVariable as R;
        match self {
            R::Float32(a) => (Fmi3Type::Float32, a),
            R::Float64(a) => (Fmi3Type::Float64, a),
            R::Int8(a) => (Fmi3Type::Int8, a),
            R::UInt8(a) => (Fmi3Type::UInt8, a),
            R::Int16(a) => (Fmi3Type::Int16, a),
            R::UInt16(a) => (Fmi3Type::UInt16, a),
            R::Int32(a) => (Fmi3Type::Int32, a),
            R::UInt32(a) => (Fmi3Type::UInt32, a),
            R::Int64(a) => (Fmi3Type::Int64, a),
            R::UInt64(a) => (Fmi3Type::UInt64, a),
            R::Boolean(a) => (Fmi3Type::Boolean, a),
            R::String(a) => (Fmi3Type::String, a),
            R::Binary(a) => (Fmi3Type::Binary, a),
            R::Enumeration(a) => (Fmi3Type::Enumeration, a),
            R::Clock(a) => (Fmi3Type::Clock, a),
        }
    }
}

/// The most scalars a description may expand to: arrays are read element by element, so their size, not the
/// file's, sets the memory a description takes.
pub const MAX_SCALARS: usize = 100_000;

/// One FMI 3.0 variable before its expansion into scalars.
struct Declared {
    ty: Fmi3Type,
    raw: RawAttributes,
    name: String,
    value_reference: u32,
}

/// Parses FMI 3.0 modelDescription.xml text (the caller has checked the root element).
pub fn parse(xml: &str) -> Result<ModelDescription> {
    let raw: Raw = from_xml(xml)?;
    let type_units: Vec<(String, String)> = raw
        .type_definitions
        .map(|t| t.types)
        .unwrap_or_default()
        .into_iter()
        .filter_map(|t| Some((t.name?, t.unit?)))
        .collect();
    let declared = raw
        .model_variables
        .map(|m| m.variables)
        .unwrap_or_default()
        .into_iter()
        .map(|v| {
            let (ty, raw) = v.split();
            let name = raw.name.clone().ok_or_else(|| fail!("a {} variable has no name", ty.name()))?;
            let vr = raw.value_reference.as_deref().ok_or_else(|| fail!("variable {name} has no valueReference"))?;
            let value_reference = unsigned(&format!("variable {name}: valueReference"), vr)?;
            Ok(Declared { ty, raw, name, value_reference })
        })
        .collect::<Result<Vec<_>>>()?;
    // Each value reference's declared variable (the first, should a file repeat one), looked up once per use.
    let mut index = std::collections::HashMap::with_capacity(declared.len());
    for (k, d) in declared.iter().enumerate() {
        index.entry(d.value_reference).or_insert(k);
    }
    let by_vr = |vr: u32| index.get(&vr).copied();
    let mut variables = vec![];
    let mut arrays = vec![];
    // The first scalar of each declared variable, and its number of scalars, in declaration order.
    let mut first = vec![];
    for d in &declared {
        let shape = shape(d, &declared, &by_vr)?;
        let count = shape.iter().try_fold(1usize, |n, &k| n.checked_mul(k)).unwrap_or(usize::MAX);
        if count > MAX_SCALARS || variables.len() + count > MAX_SCALARS {
            return Err(fail!(
                "variable {}: more than {MAX_SCALARS} scalars in all (cablesim reads every array element as a scalar)",
                d.name
            ));
        }
        first.push((variables.len(), count));
        if !shape.is_empty() {
            arrays.push(Array { name: d.name.clone(), first: variables.len(), len: count });
        }
        let starts = starts(d, count)?;
        for (element, start) in starts.iter().cloned().enumerate() {
            variables.push(scalar(d, &shape, element, count, start, &type_units, variables.len())?);
        }
        // An alias reads and writes the same values under its own name (after the variable's own scalars, so
        // that `first` still finds those).
        for alias in &d.raw.aliases {
            let name = alias.name.clone().ok_or_else(|| fail!("variable {}: an Alias has no name", d.name))?;
            if !shape.is_empty() {
                arrays.push(Array { name: name.clone(), first: variables.len(), len: count });
            }
            for (element, start) in starts.iter().cloned().enumerate() {
                let mut v = scalar(d, &shape, element, count, start, &type_units, variables.len())?;
                v.name = element_name(&name, &shape, element);
                v.description = alias.description.clone().or(v.description);
                variables.push(v);
            }
        }
    }
    // A state derivative's state, element by element.
    for (k, d) in declared.iter().enumerate() {
        if let Some(text) = &d.raw.derivative {
            let what = format!("variable {}: derivative", d.name);
            let state = by_vr(unsigned(&what, text)?)
                .ok_or_else(|| fail!("{what}=\"{text}\" is the value reference of no variable"))?;
            let ((mine, n), (theirs, m)) = (first[k], first[state]);
            if n != m {
                return Err(fail!("{what}: {} has {m} elements, its derivative {n}", declared[state].name));
            }
            for e in 0..n {
                variables[mine + e].derivative_of = Some(theirs + e);
            }
        }
    }
    let structure = raw.model_structure.unwrap_or_default();
    let elements = |vr: &str, what: &str| -> Result<Vec<usize>> {
        let k =
            by_vr(unsigned(what, vr)?).ok_or_else(|| fail!("{what}=\"{vr}\" is the value reference of no variable"))?;
        Ok((first[k].0..first[k].0 + first[k].1).collect())
    };
    let unknowns = |list: &[RawUnknown], what: &str| -> Result<Vec<Unknown>> {
        let mut found = vec![];
        for u in list {
            let vr =
                u.value_reference.as_deref().ok_or_else(|| fail!("ModelStructure/{what} has no valueReference"))?;
            let dependencies = u
                .dependencies
                .as_deref()
                .map(|text| {
                    let at = format!("ModelStructure/{what} {vr}: dependencies");
                    let mut all = vec![];
                    for d in text.split_whitespace() {
                        all.extend(elements(d, &at)?);
                    }
                    Ok::<_, crate::error::Error>(all)
                })
                .transpose()?;
            for variable in elements(vr, &format!("ModelStructure/{what}: valueReference"))? {
                found.push(Unknown { variable, dependencies: dependencies.clone() });
            }
        }
        Ok(found)
    };
    let model_structure = ModelStructure {
        outputs: unknowns(&structure.outputs, "Output")?,
        derivatives: unknowns(&structure.derivatives, "ContinuousStateDerivative")?,
        initial_unknowns: unknowns(&structure.initial_unknowns, "InitialUnknown")?,
    };
    for d in &model_structure.derivatives {
        let v = &variables[d.variable];
        if v.var_type != VarType::Real || v.derivative_of.is_none() {
            return Err(fail!(
                "ModelStructure/ContinuousStateDerivative names {}, which is not a Float variable with a derivative attribute",
                v.name
            ));
        }
    }
    let number_of_event_indicators = unknowns(&structure.event_indicators, "EventIndicator")?.len() as u32;
    Ok(ModelDescription {
        scheduled_execution: raw.scheduled_execution.is_some(),
        fmi_version: raw.fmi_version,
        model_name: raw.model_name,
        guid: raw.instantiation_token,
        co_simulation: raw.co_simulation.map(|c| CoSimulation {
            model_identifier: c.model_identifier,
            can_handle_variable_communication_step_size: flag(&c.variable_step),
            can_get_and_set_fmu_state: flag(&c.fmu_state),
            can_be_instantiated_only_once_per_process: flag(&c.once_per_process),
            provides_directional_derivative: flag(&c.directional_derivatives),
        }),
        model_exchange: raw.model_exchange.map(|m| ModelExchange {
            model_identifier: m.model_identifier,
            completed_integrator_step_not_needed: !flag(&m.needs_completed_integrator_step),
            provides_directional_derivative: flag(&m.directional_derivatives),
            can_get_and_set_fmu_state: flag(&m.fmu_state),
            can_be_instantiated_only_once_per_process: flag(&m.once_per_process),
        }),
        number_of_event_indicators,
        default_experiment: default_experiment(raw.default_experiment)?,
        variables,
        arrays,
        model_structure,
    })
}

/// The extent of each dimension (none for a scalar): a number, or the start of a structural parameter.
fn shape(d: &Declared, declared: &[Declared], by_vr: &impl Fn(u32) -> Option<usize>) -> Result<Vec<usize>> {
    d.raw
        .dimensions
        .iter()
        .map(|dim| {
            let what = format!("variable {}: Dimension", d.name);
            let text = match (&dim.start, &dim.value_reference) {
                (Some(start), _) => start.clone(),
                (None, Some(vr)) => {
                    let vr = unsigned(&format!("{what} valueReference"), vr)?;
                    let parameter =
                        &declared[by_vr(vr).ok_or_else(|| fail!("{what}: valueReference {vr} is no variable's"))?];
                    parameter
                        .raw
                        .start
                        .clone()
                        .ok_or_else(|| fail!("{what}: its structural parameter {} has no start", parameter.name))?
                }
                (None, None) => return Err(fail!("{what} has neither start nor valueReference")),
            };
            let n = unsigned(&format!("{what} start"), &text)? as usize;
            if n == 0 {
                return Err(fail!("{what} has no elements"));
            }
            Ok(n)
        })
        .collect()
}

/// The start value of each of `count` scalars (None where there is none).
fn starts(d: &Declared, count: usize) -> Result<Vec<Option<String>>> {
    let listed: Vec<String> = if matches!(d.ty, Fmi3Type::String | Fmi3Type::Binary) {
        d.raw.starts.iter().filter_map(|s| s.value.clone()).collect()
    } else {
        d.raw.start.as_deref().map(|s| s.split_whitespace().map(str::to_owned).collect()).unwrap_or_default()
    };
    match listed.len() {
        0 => Ok(vec![None; count]),
        // One start value for a whole array is that of every element.
        1 => Ok(vec![Some(listed[0].clone()); count]),
        n if n == count => Ok(listed.into_iter().map(Some).collect()),
        n => Err(fail!("variable {}: {n} start values for {count} elements", d.name)),
    }
}

/// The name of element `element` (row-major) of an array of `shape`: `u[2]`, `A[1,3]`.
fn element_name(name: &str, shape: &[usize], element: usize) -> String {
    if shape.is_empty() {
        return name.to_owned();
    }
    let mut rest = element;
    let mut indices = vec![0; shape.len()];
    for (k, &n) in shape.iter().enumerate().rev() {
        indices[k] = rest % n + 1;
        rest /= n;
    }
    let indices: Vec<String> = indices.iter().map(usize::to_string).collect();
    format!("{name}[{}]", indices.join(","))
}

fn scalar(
    d: &Declared,
    shape: &[usize],
    element: usize,
    count: usize,
    start: Option<String>,
    type_units: &[(String, String)],
    position: usize,
) -> Result<ScalarVariable> {
    // A structural parameter is a parameter here (this master never enters configuration mode).
    let causality = match d.raw.causality.as_deref().map(str::trim) {
        Some("structuralParameter") => Causality::Parameter,
        word => causality_of(&d.name, word, ", structuralParameter")?,
    };
    let default = if d.ty.var_type() == VarType::Real { Variability::Continuous } else { Variability::Discrete };
    let variability = variability_of(&d.name, d.raw.variability.as_deref(), default)?;
    let declared_unit = || {
        let declared = d.raw.declared_type.as_deref()?;
        type_units.iter().find(|(t, _)| t == declared).map(|(_, u)| u.clone())
    };
    Ok(ScalarVariable {
        name: element_name(&d.name, shape, element),
        value_reference: position as u32,
        causality,
        variability,
        initial: d.raw.initial.clone(),
        var_type: d.ty.var_type(),
        start,
        unit: d.raw.unit.clone().or_else(declared_unit),
        derivative_of: None,
        description: d.raw.description.clone(),
        fmi3: Some(Fmi3Scalar { value_reference: d.value_reference, element, len: count, ty: d.ty }),
        enumeration: false,
        declared_type: d.raw.declared_type.clone(),
        structural: d.raw.causality.as_deref().map(str::trim) == Some("structuralParameter"),
    })
}

#[cfg(test)]
mod tests {
    use super::super::parse;
    use super::*;

    /// An FMI 3.0 description written for this test: a matrix sized by a structural parameter, a vector state
    /// with its derivative, String starts and one event indicator.
    const XML: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="m" instantiationToken="{t}">
  <ModelExchange modelIdentifier="m" needsCompletedIntegratorStep="false" providesDirectionalDerivatives="true"/>
  <CoSimulation modelIdentifier="m" canHandleVariableCommunicationStepSize="true" canGetAndSetFMUState="true"/>
  <TypeDefinitions><Float64Type name="Length" unit="m"/></TypeDefinitions>
  <DefaultExperiment stopTime="2" stepSize="0.1"/>
  <ModelVariables>
    <Float64 name="time" valueReference="0" causality="independent" variability="continuous"/>
    <UInt64 name="n" valueReference="1" causality="structuralParameter" variability="fixed" start="2"/>
    <Float64 name="A" valueReference="2" causality="parameter" variability="tunable" start="1 2 3 4">
      <Dimension valueReference="1"/><Dimension start="2"/>
    </Float64>
    <Float64 name="x" valueReference="3" causality="output" declaredType="Length" start="0.5">
      <Dimension start="2"/>
    </Float64>
    <Float64 name="der(x)" valueReference="4" derivative="3"><Dimension start="2"/></Float64>
    <String name="label" valueReference="5" causality="parameter" variability="fixed"><Start value="a b"/></String>
    <Boolean name="on" valueReference="6" causality="input" start="true"><Alias name="enabled"/></Boolean>
    <Float64 name="z" valueReference="7"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="3"/>
    <ContinuousStateDerivative valueReference="4" dependencies="3 2"/>
    <InitialUnknown valueReference="3"/>
    <EventIndicator valueReference="7"/>
  </ModelStructure>
</fmiModelDescription>"#;

    #[test]
    fn arrays_become_their_scalars_named_as_fmi2_names_them() {
        let md = parse(XML).unwrap();
        assert!(md.is_fmi3() && md.guid == "{t}");
        let names: Vec<&str> = md.variables.iter().map(|v| v.name.as_str()).collect();
        assert_eq!(
            names,
            [
                "time",
                "n",
                "A[1,1]",
                "A[1,2]",
                "A[2,1]",
                "A[2,2]",
                "x[1]",
                "x[2]",
                "der(x)[1]",
                "der(x)[2]",
                "label",
                "on",
                "enabled",
                "z"
            ]
        );
        let a21 = md.variable("A[2,1]").unwrap();
        assert_eq!(
            (a21.start.as_deref(), a21.var_type, a21.causality),
            (Some("3"), VarType::Real, Causality::Parameter)
        );
        assert_eq!(a21.fmi3, Some(Fmi3Scalar { value_reference: 2, element: 2, len: 4, ty: Fmi3Type::Float64 }));
        assert_eq!(md.variable("x[2]").unwrap().unit.as_deref(), Some("m"), "the declared type's unit");
        assert_eq!(md.variable("x[2]").unwrap().start.as_deref(), Some("0.5"), "one start for every element");
        assert_eq!(md.variable("label").unwrap().start.as_deref(), Some("a b"));
        assert_eq!(md.variable("n").unwrap().var_type, VarType::Integer);
        assert_eq!(md.elements("x").unwrap().len(), 2);
        assert_eq!(md.elements("on").unwrap()[0].name, "on");
        assert_eq!(
            md.variable("enabled").unwrap().fmi3,
            md.variable("on").unwrap().fmi3,
            "an alias is the same variable"
        );
        let states: Vec<&str> = md.continuous_states().iter().map(|v| v.name.as_str()).collect();
        assert_eq!(states, ["x[1]", "x[2]"]);
        assert_eq!(md.model_structure.outputs.len(), 2);
        assert_eq!(md.model_structure.derivatives[1].dependencies, Some(vec![6, 7, 2, 3, 4, 5]));
        assert_eq!(md.number_of_event_indicators, 1);
        let me = md.model_exchange.unwrap();
        assert!(me.completed_integrator_step_not_needed && me.provides_directional_derivative);
        assert_eq!(md.default_experiment.step_size, Some(0.1));
    }

    #[test]
    fn a_scheduled_execution_only_fmu_says_so() {
        let start = XML.find("  <ModelExchange").unwrap();
        let end = XML.find("  <TypeDefinitions").unwrap();
        let xml = format!("{}  <ScheduledExecution modelIdentifier=\"m\"/>\n{}", &XML[..start], &XML[end..]);
        let md = parse(&xml).unwrap();
        assert!(md.scheduled_execution && md.co_simulation.is_none() && md.model_exchange.is_none());
        assert!(!parse(XML).unwrap().scheduled_execution);
    }

    #[test]
    fn bad_descriptions_are_refused_naming_what_is_wrong() {
        for (from, to, expected) in [
            (
                "derivative=\"3\"><Dimension start=\"2\"/>",
                "derivative=\"3\"><Dimension start=\"3\"/>",
                "variable der(x): derivative: x has 2 elements, its derivative 3",
            ),
            ("start=\"1 2 3 4\"", "start=\"1 2 3\"", "variable A: 3 start values for 4 elements"),
            (
                "<Dimension valueReference=\"1\"/>",
                "<Dimension valueReference=\"9\"/>",
                "variable A: Dimension: valueReference 9 is no variable's",
            ),
            (
                "dependencies=\"3 2\"",
                "dependencies=\"3 12\"",
                "dependencies=\"12\" is the value reference of no variable",
            ),
            ("derivative=\"3\"", "derivative=\"x\"", "variable der(x): derivative=\"x\" is not an unsigned integer"),
            (
                "start=\"0.5\">\n      <Dimension start=\"2\"/>",
                "start=\"0.5\">\n      <Dimension start=\"0\"/>",
                "variable x: Dimension has no elements",
            ),
        ] {
            assert!(XML.contains(from), "{from}");
            let err = parse(&XML.replace(from, to)).unwrap_err().to_string();
            assert!(err.contains(expected), "{to}: {err}");
        }
    }

    #[test]
    fn the_project_fmi3_descriptions_are_read_with_their_cable_vectors_as_arrays() {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../modelDescription/fmi3");
        let xml = std::fs::read_to_string(dir.join("CableRobotPlant.xml")).unwrap();
        let md = parse(&xml).unwrap();
        let two = parse(&std::fs::read_to_string(dir.join("../CableRobotPlant.xml")).unwrap()).unwrap();
        // The same scalars under the same names, plus time and the event indicators; the derivatives of an array
        // are named as the elements of the array der(q): der(q)[1], not der(q[1]).
        for v in two.variables.iter().filter(|v| v.derivative_of.is_none()) {
            let w = md.variable(&v.name).unwrap_or_else(|| panic!("{}", v.name));
            assert_eq!(
                (w.causality, w.variability, w.var_type, &w.start),
                (v.causality, v.variability, v.var_type, &v.start)
            );
        }
        assert_eq!(md.variables.len(), two.variables.len() + 1 + 4);
        assert_eq!(md.elements("u").unwrap().len(), 4);
        assert_eq!(md.number_of_event_indicators, 4);
        let states: Vec<&str> = md.continuous_states().iter().map(|v| v.name.as_str()).collect();
        let states2: Vec<&str> = two.continuous_states().iter().map(|v| v.name.as_str()).collect();
        assert_eq!(states, states2);
    }
}
