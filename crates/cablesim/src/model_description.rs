//! Reads the parts of an FMI 2.0 modelDescription.xml a co-simulation master needs, leniently: anything it
//! does not use (Annotations, units, display units, type definitions, vendor annotations) is skipped.

use serde::Deserialize;

use super::error::{fail, Result};
use super::xml::{from_xml, root_element};
pub use fmi2_sys::scalar::{Causality, VarType, Variability};

#[derive(Debug, Clone, PartialEq)]
pub struct ScalarVariable {
    pub name: String,
    pub value_reference: u32,
    pub causality: Causality,
    pub variability: Variability,
    pub initial: Option<String>,
    /// Enumerations are Integers on the C interface.
    pub var_type: VarType,
    pub start: Option<String>,
    /// The unit: the variable's own, or its declared type's.
    pub unit: Option<String>,
    pub description: Option<String>,
}

#[derive(Debug, Clone, PartialEq, Default)]
pub struct CoSimulation {
    pub model_identifier: String,
    pub can_handle_variable_communication_step_size: bool,
    pub can_get_and_set_fmu_state: bool,
}

#[derive(Debug, Clone, PartialEq, Default)]
pub struct DefaultExperiment {
    pub start_time: Option<f64>,
    pub stop_time: Option<f64>,
    pub step_size: Option<f64>,
}

#[derive(Debug, Clone, PartialEq, Default)]
pub struct ModelDescription {
    pub fmi_version: String,
    pub model_name: String,
    pub guid: String,
    pub co_simulation: Option<CoSimulation>,
    pub model_exchange: bool,
    pub default_experiment: DefaultExperiment,
    pub variables: Vec<ScalarVariable>,
}

impl ModelDescription {
    pub fn variable(&self, name: &str) -> Option<&ScalarVariable> {
        self.variables.iter().find(|v| v.name == name)
    }

    pub fn outputs(&self) -> impl Iterator<Item = &ScalarVariable> {
        self.variables.iter().filter(|v| v.causality == Causality::Output)
    }
}

/// `modelDescription.xml` as serde reads it: every attribute as text (converted with named errors below),
/// every element this master does not use (units, type definitions, annotations, model structure) ignored,
/// namespace prefixes ignored (quick-xml matches local names).
#[derive(Deserialize)]
struct RawDescription {
    #[serde(rename = "@fmiVersion", default)]
    fmi_version: String,
    #[serde(rename = "@modelName", default)]
    model_name: String,
    #[serde(rename = "@guid", default)]
    guid: String,
    #[serde(rename = "CoSimulation")]
    co_simulation: Option<RawCoSimulation>,
    #[serde(rename = "ModelExchange")]
    model_exchange: Option<serde::de::IgnoredAny>,
    #[serde(rename = "DefaultExperiment")]
    default_experiment: Option<RawDefaultExperiment>,
    #[serde(rename = "TypeDefinitions")]
    type_definitions: Option<RawTypeDefinitions>,
    #[serde(rename = "ModelVariables")]
    model_variables: Option<RawModelVariables>,
}

#[derive(Deserialize)]
struct RawTypeDefinitions {
    #[serde(rename = "SimpleType", default)]
    types: Vec<RawSimpleType>,
}

#[derive(Deserialize)]
struct RawSimpleType {
    #[serde(rename = "@name")]
    name: Option<String>,
    #[serde(rename = "Real")]
    real: Option<RawTypeElement>,
}

#[derive(Deserialize)]
struct RawCoSimulation {
    #[serde(rename = "@modelIdentifier", default)]
    model_identifier: String,
    #[serde(rename = "@canHandleVariableCommunicationStepSize")]
    can_handle_variable_communication_step_size: Option<String>,
    #[serde(rename = "@canGetAndSetFMUstate")]
    can_get_and_set_fmu_state: Option<String>,
}

#[derive(Deserialize)]
struct RawDefaultExperiment {
    #[serde(rename = "@startTime")]
    start_time: Option<String>,
    #[serde(rename = "@stopTime")]
    stop_time: Option<String>,
    #[serde(rename = "@stepSize")]
    step_size: Option<String>,
}

#[derive(Deserialize)]
struct RawModelVariables {
    #[serde(rename = "ScalarVariable", default)]
    variables: Vec<RawScalarVariable>,
}

#[derive(Deserialize)]
struct RawScalarVariable {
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
    #[serde(rename = "Real")]
    real: Option<RawTypeElement>,
    #[serde(rename = "Integer")]
    integer: Option<RawTypeElement>,
    #[serde(rename = "Boolean")]
    boolean: Option<RawTypeElement>,
    #[serde(rename = "String")]
    string: Option<RawTypeElement>,
    #[serde(rename = "Enumeration")]
    enumeration: Option<RawTypeElement>,
}

#[derive(Deserialize)]
struct RawTypeElement {
    #[serde(rename = "@start")]
    start: Option<String>,
    #[serde(rename = "@unit")]
    unit: Option<String>,
    #[serde(rename = "@declaredType")]
    declared_type: Option<String>,
}

fn flag(value: &Option<String>) -> bool {
    matches!(value.as_deref().map(str::trim), Some("true") | Some("1"))
}

fn real(key: &str, value: &Option<String>) -> Result<Option<f64>> {
    value.as_deref().map(|v| v.trim().parse::<f64>().map_err(|_| fail!("{key}=\"{v}\" is not a number"))).transpose()
}

/// Parses modelDescription.xml text. Errors name the line of malformed XML.
pub fn parse(xml: &str) -> Result<ModelDescription> {
    match root_element(xml)?.as_deref() {
        Some("fmiModelDescription") => {}
        _ => return Err(fail!("no <fmiModelDescription> element")),
    }
    let raw: RawDescription = from_xml(xml)?;
    // The units of declared Real types, for variables that take theirs from the type.
    let type_units: Vec<(String, String)> = raw
        .type_definitions
        .map(|t| t.types)
        .unwrap_or_default()
        .into_iter()
        .filter_map(|t| Some((t.name?, t.real?.unit?)))
        .collect();
    let variables = raw
        .model_variables
        .map(|m| m.variables)
        .unwrap_or_default()
        .into_iter()
        .map(|v| variable(v, &type_units))
        .collect::<Result<_>>()?;
    let experiment = raw.default_experiment;
    let field = |get: fn(&RawDefaultExperiment) -> &Option<String>, key: &str| {
        experiment.as_ref().map(|e| real(key, get(e))).transpose().map(Option::flatten)
    };
    Ok(ModelDescription {
        fmi_version: raw.fmi_version,
        model_name: raw.model_name,
        guid: raw.guid,
        co_simulation: raw.co_simulation.map(|c| CoSimulation {
            model_identifier: c.model_identifier,
            can_handle_variable_communication_step_size: flag(&c.can_handle_variable_communication_step_size),
            can_get_and_set_fmu_state: flag(&c.can_get_and_set_fmu_state),
        }),
        model_exchange: raw.model_exchange.is_some(),
        default_experiment: DefaultExperiment {
            start_time: field(|e| &e.start_time, "startTime")?,
            stop_time: field(|e| &e.stop_time, "stopTime")?,
            step_size: field(|e| &e.step_size, "stepSize")?,
        },
        variables,
    })
}

fn variable(raw: RawScalarVariable, type_units: &[(String, String)]) -> Result<ScalarVariable> {
    let name = raw.name.ok_or_else(|| fail!("a ScalarVariable has no name"))?;
    let vr = raw.value_reference.ok_or_else(|| fail!("variable {name} has no valueReference"))?;
    let value_reference =
        vr.trim().parse().map_err(|_| fail!("variable {name}: valueReference=\"{vr}\" is not an unsigned integer"))?;
    // Enumerations are Integers on the C interface.
    let (var_type, element) = [
        (VarType::Real, raw.real),
        (VarType::Integer, raw.integer),
        (VarType::Boolean, raw.boolean),
        (VarType::String, raw.string),
        (VarType::Integer, raw.enumeration),
    ]
    .into_iter()
    .find_map(|(t, e)| e.map(|e| (t, e)))
    .ok_or_else(|| fail!("variable {name} has no type element (Real, Integer, Boolean, String or Enumeration)"))?;
    let causality = match raw.causality.as_deref().map(str::trim) {
        None => Causality::Local,
        Some(word) => Causality::from_word(word).ok_or_else(|| {
            fail!("variable {name}: causality=\"{word}\" is none of the standard's (parameter, calculatedParameter, input, output, local, independent)")
        })?,
    };
    let variability = match raw.variability.as_deref().map(str::trim) {
        None => Variability::Continuous,
        Some(word) => Variability::from_word(word).ok_or_else(|| {
            fail!("variable {name}: variability=\"{word}\" is none of the standard's (constant, fixed, tunable, discrete, continuous)")
        })?,
    };
    let declared_unit = || {
        let declared = element.declared_type.as_deref()?;
        type_units.iter().find(|(t, _)| t == declared).map(|(_, u)| u.clone())
    };
    let unit = element.unit.clone().or_else(declared_unit);
    Ok(ScalarVariable {
        name,
        value_reference,
        causality,
        variability,
        initial: raw.initial,
        var_type,
        start: element.start,
        unit,
        description: raw.description,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_legal_files_with_annotations_units_and_enumerations() {
        let xml = r#"<?xml version="1.0"?>
<fmiModelDescription fmiVersion="2.0" modelName="m" guid="{1}">
  <CoSimulation modelIdentifier="m" canHandleVariableCommunicationStepSize="true" canHandleMultipleSetPerTimeInstant="false">
    <SourceFiles><File name="a.c"/></SourceFiles>
  </CoSimulation>
  <UnitDefinitions><Unit name="m"><BaseUnit m="1"/><DisplayUnit name="mm" factor="1000"/></Unit></UnitDefinitions>
  <TypeDefinitions><SimpleType name="E"><Enumeration><Item name="a" value="1"/></Enumeration></SimpleType></TypeDefinitions>
  <VendorAnnotations><Tool name="t"><Real foo="1"/></Tool></VendorAnnotations>
  <ModelVariables>
    <ScalarVariable name="x" valueReference="3" causality="output">
      <Real unit="m" displayUnit="mm" min="0" max="1" nominal="1"/>
      <Annotations><Tool name="t"><Integer start="9"/></Tool></Annotations>
    </ScalarVariable>
    <ScalarVariable name="e" valueReference="4" causality="parameter" variability="fixed"><Enumeration declaredType="E" start="1"/></ScalarVariable>
  </ModelVariables>
  <ModelStructure/>
</fmiModelDescription>"#;
        let md = parse(xml).unwrap();
        assert_eq!(md.variables.len(), 2);
        assert_eq!(md.variables[0].var_type, VarType::Real);
        assert_eq!(md.variables[0].start, None);
        assert_eq!(md.variables[1].var_type, VarType::Integer);
        assert_eq!(md.variables[1].start.as_deref(), Some("1"));
        assert!(md.co_simulation.unwrap().can_handle_variable_communication_step_size);
    }

    #[test]
    fn malformed_xml_names_the_line() {
        let err =
            parse("<fmiModelDescription fmiVersion=\"2.0\">\n<ModelVariables>\n</fmiModelDescription>").unwrap_err();
        assert!(err.to_string().contains("malformed XML near line"), "{err}");
    }

    #[test]
    fn prefixes_are_ignored_and_bad_attributes_are_named() {
        let prefixed = r#"<fmi:fmiModelDescription xmlns:fmi="urn:x" fmiVersion="2.0" modelName="m" guid="g"><fmi:ModelVariables><fmi:ScalarVariable name="x" valueReference="1"><fmi:Boolean start="true"/></fmi:ScalarVariable></fmi:ModelVariables></fmi:fmiModelDescription>"#;
        let md = parse(prefixed).unwrap();
        assert_eq!((md.variables[0].var_type, md.variables[0].causality), (VarType::Boolean, Causality::Local));
        let bad_vr = r#"<fmiModelDescription><ModelVariables><ScalarVariable name="x" valueReference="-1"><Real/></ScalarVariable></ModelVariables></fmiModelDescription>"#;
        assert!(parse(bad_vr)
            .unwrap_err()
            .to_string()
            .contains("variable x: valueReference=\"-1\" is not an unsigned integer"));
        let no_type = r#"<fmiModelDescription><ModelVariables><ScalarVariable name="x" valueReference="1"/></ModelVariables></fmiModelDescription>"#;
        assert!(parse(no_type).unwrap_err().to_string().contains("variable x has no type element"));
        let bad_step = r#"<fmiModelDescription><DefaultExperiment stepSize="fast"/></fmiModelDescription>"#;
        assert!(parse(bad_step).unwrap_err().to_string().contains("stepSize=\"fast\" is not a number"));
        assert!(parse("<other/>").unwrap_err().to_string().contains("no <fmiModelDescription> element"));
        assert!(parse("").unwrap_err().to_string().contains("no <fmiModelDescription> element"));
    }
}
