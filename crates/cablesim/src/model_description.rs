//! Reads the parts of an FMI 2.0 modelDescription.xml a co-simulation master needs, leniently: anything it
//! does not use (Annotations, units, display units, type definitions, vendor annotations) is skipped.

use quick_xml::events::{BytesStart, Event};
use quick_xml::Reader;

use super::error::{fail, Result};
pub use fmi2_sys::scalar::VarType;

#[derive(Debug, Clone, PartialEq)]
pub struct ScalarVariable {
    pub name: String,
    pub value_reference: u32,
    pub causality: String,
    pub variability: String,
    pub initial: Option<String>,
    /// Enumerations are Integers on the C interface.
    pub var_type: VarType,
    pub start: Option<String>,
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
        self.variables.iter().filter(|v| v.causality == "output")
    }
}

/// Attributes by local name, unescaped.
type Attributes = Vec<(String, String)>;
/// A ScalarVariable being read: its attributes, then its type element's type and start.
type OpenVariable = (Attributes, Option<(VarType, Option<String>)>);

fn attributes(e: &BytesStart) -> Result<Attributes> {
    let mut out = vec![];
    for a in e.attributes() {
        let a = a.map_err(|err| fail!("bad attribute: {err}"))?;
        let key = a.key.local_name().as_ref().to_owned();
        let value = a.normalized_value(quick_xml::XmlVersion::default()).map_err(|err| fail!("bad value of attribute {key}: {err}"))?.into_owned();
        out.push((key, value));
    }
    Ok(out)
}

fn get<'a>(attrs: &'a [(String, String)], key: &str) -> Option<&'a str> {
    attrs.iter().find(|(k, _)| k == key).map(|(_, v)| v.as_str())
}

fn boolean(attrs: &[(String, String)], key: &str) -> bool {
    matches!(get(attrs, key), Some("true") | Some("1"))
}

fn real(attrs: &[(String, String)], key: &str) -> Result<Option<f64>> {
    get(attrs, key)
        .map(|v| v.trim().parse::<f64>().map_err(|_| fail!("{key}=\"{v}\" is not a number")))
        .transpose()
}

/// Parses modelDescription.xml text. Errors name the line of malformed XML.
pub fn parse(xml: &str) -> Result<ModelDescription> {
    let mut reader = Reader::from_str(xml);
    let mut md = ModelDescription::default();
    let mut saw_root = false;
    // Names of the open elements, to know where a Real/Integer/... type element belongs.
    let mut stack: Vec<String> = vec![];
    let mut current: Option<OpenVariable> = None;
    loop {
        let position = reader.buffer_position();
        let line = || xml[..(position as usize).min(xml.len())].lines().count().max(1);
        let event = reader.read_event().map_err(|e| fail!("malformed XML near line {}: {e}", line()))?;
        let (e, empty) = match &event {
            Event::Start(e) => (e, false),
            Event::Empty(e) => (e, true),
            Event::End(_) => {
                let name = stack.pop().unwrap_or_default();
                if name == "ScalarVariable" {
                    finish_variable(&mut md, current.take())?;
                }
                continue;
            }
            Event::Eof => break,
            _ => continue,
        };
        let name = e.local_name().as_ref().to_owned();
        let parent = stack.last().map(String::as_str);
        match (name.as_str(), parent) {
            ("fmiModelDescription", None) => {
                saw_root = true;
                let a = attributes(e)?;
                md.fmi_version = get(&a, "fmiVersion").unwrap_or("").into();
                md.model_name = get(&a, "modelName").unwrap_or("").into();
                md.guid = get(&a, "guid").unwrap_or("").into();
            }
            ("CoSimulation", Some("fmiModelDescription")) => {
                let a = attributes(e)?;
                md.co_simulation = Some(CoSimulation {
                    model_identifier: get(&a, "modelIdentifier").unwrap_or("").into(),
                    can_handle_variable_communication_step_size: boolean(&a, "canHandleVariableCommunicationStepSize"),
                    can_get_and_set_fmu_state: boolean(&a, "canGetAndSetFMUstate"),
                });
            }
            ("ModelExchange", Some("fmiModelDescription")) => md.model_exchange = true,
            ("DefaultExperiment", Some("fmiModelDescription")) => {
                let a = attributes(e)?;
                md.default_experiment = DefaultExperiment {
                    start_time: real(&a, "startTime")?,
                    stop_time: real(&a, "stopTime")?,
                    step_size: real(&a, "stepSize")?,
                };
            }
            ("ScalarVariable", Some("ModelVariables")) => {
                current = Some((attributes(e)?, None));
                if empty {
                    finish_variable(&mut md, current.take())?;
                }
            }
            (ty @ ("Real" | "Integer" | "Boolean" | "String" | "Enumeration"), Some("ScalarVariable")) => {
                if let Some((_, slot @ None)) = current.as_mut() {
                    let var_type = match ty {
                        "Real" => VarType::Real,
                        "Boolean" => VarType::Boolean,
                        "String" => VarType::String,
                        _ => VarType::Integer,
                    };
                    *slot = Some((var_type, get(&attributes(e)?, "start").map(str::to_owned)));
                }
            }
            _ => {}
        }
        if !empty {
            stack.push(name);
        }
    }
    if !saw_root {
        return Err(fail!("no <fmiModelDescription> element"));
    }
    Ok(md)
}

fn finish_variable(md: &mut ModelDescription, current: Option<OpenVariable>) -> Result<()> {
    let Some((a, ty)) = current else { return Ok(()) };
    let name = get(&a, "name").ok_or_else(|| fail!("a ScalarVariable has no name"))?.to_owned();
    let vr = get(&a, "valueReference").ok_or_else(|| fail!("variable {name} has no valueReference"))?;
    let value_reference = vr.trim().parse().map_err(|_| fail!("variable {name}: valueReference=\"{vr}\" is not an unsigned integer"))?;
    let (var_type, start) = ty.ok_or_else(|| fail!("variable {name} has no type element (Real, Integer, Boolean, String or Enumeration)"))?;
    md.variables.push(ScalarVariable {
        name,
        value_reference,
        causality: get(&a, "causality").unwrap_or("local").into(),
        variability: get(&a, "variability").unwrap_or("continuous").into(),
        initial: get(&a, "initial").map(str::to_owned),
        var_type,
        start,
    });
    Ok(())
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
        let err = parse("<fmiModelDescription fmiVersion=\"2.0\">\n<ModelVariables>\n</fmiModelDescription>").unwrap_err();
        assert!(err.0.contains("malformed XML near line"), "{err}");
    }
}
