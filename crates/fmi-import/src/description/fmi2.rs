//! Reads an FMI 2.0 modelDescription.xml into the one model of a description ([`ModelDescription`]).

use serde::Deserialize;

use super::{
    causality_of, default_experiment, flag, variability_of, Array, CoSimulation, ModelDescription, ModelExchange,
    ModelStructure, RawDefaultExperiment, ScalarVariable, Unknown, VarType, Variability,
};
use crate::error::{fail, Result};
use crate::xml::from_xml;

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
    model_exchange: Option<RawModelExchange>,
    #[serde(rename = "@numberOfEventIndicators")]
    number_of_event_indicators: Option<String>,
    #[serde(rename = "ModelStructure")]
    model_structure: Option<RawModelStructure>,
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
    #[serde(rename = "@canBeInstantiatedOnlyOncePerProcess")]
    once_per_process: Option<String>,
    #[serde(rename = "@providesDirectionalDerivative")]
    provides_directional_derivative: Option<String>,
}

#[derive(Deserialize)]
struct RawModelExchange {
    #[serde(rename = "@modelIdentifier", default)]
    model_identifier: String,
    #[serde(rename = "@completedIntegratorStepNotNeeded")]
    completed_integrator_step_not_needed: Option<String>,
    #[serde(rename = "@providesDirectionalDerivative")]
    provides_directional_derivative: Option<String>,
    #[serde(rename = "@canGetAndSetFMUstate")]
    can_get_and_set_fmu_state: Option<String>,
    #[serde(rename = "@canBeInstantiatedOnlyOncePerProcess")]
    once_per_process: Option<String>,
}

#[derive(Deserialize, Default)]
struct RawModelStructure {
    #[serde(rename = "Outputs")]
    outputs: Option<RawUnknowns>,
    #[serde(rename = "Derivatives")]
    derivatives: Option<RawUnknowns>,
    #[serde(rename = "InitialUnknowns")]
    initial_unknowns: Option<RawUnknowns>,
}

#[derive(Deserialize, Default)]
struct RawUnknowns {
    #[serde(rename = "Unknown", default)]
    unknowns: Vec<RawUnknown>,
}

#[derive(Deserialize)]
struct RawUnknown {
    #[serde(rename = "@index")]
    index: Option<String>,
    #[serde(rename = "@dependencies")]
    dependencies: Option<String>,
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
    #[serde(rename = "@derivative")]
    derivative: Option<String>,
}

/// Parses FMI 2.0 modelDescription.xml text ([`super::parse`] checked its root element).
pub fn parse(xml: &str) -> Result<ModelDescription> {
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
        .map(|v| {
            let derivative = v.real.as_ref().and_then(|r| r.derivative.clone());
            variable(v, &type_units).map(|var| (var, derivative))
        })
        .collect::<Result<Vec<_>>>()?;
    let count = variables.len();
    let variables: Vec<ScalarVariable> = variables
        .into_iter()
        .map(|(mut var, derivative)| {
            if let Some(d) = derivative {
                var.derivative_of = Some(index_of(&d, count, &format!("variable {}: derivative", var.name))?);
            }
            Ok(var)
        })
        .collect::<Result<_>>()?;
    Ok(ModelDescription {
        scheduled_execution: false,
        fmi_version: raw.fmi_version,
        model_name: raw.model_name,
        guid: raw.guid,
        co_simulation: raw.co_simulation.map(|c| CoSimulation {
            model_identifier: c.model_identifier,
            can_handle_variable_communication_step_size: flag(&c.can_handle_variable_communication_step_size),
            can_get_and_set_fmu_state: flag(&c.can_get_and_set_fmu_state),
            can_be_instantiated_only_once_per_process: flag(&c.once_per_process),
            provides_directional_derivative: flag(&c.provides_directional_derivative),
        }),
        model_exchange: raw.model_exchange.map(|m| ModelExchange {
            model_identifier: m.model_identifier,
            completed_integrator_step_not_needed: flag(&m.completed_integrator_step_not_needed),
            provides_directional_derivative: flag(&m.provides_directional_derivative),
            can_get_and_set_fmu_state: flag(&m.can_get_and_set_fmu_state),
            can_be_instantiated_only_once_per_process: flag(&m.once_per_process),
        }),
        number_of_event_indicators: match raw.number_of_event_indicators {
            None => 0,
            Some(n) => {
                n.trim().parse().map_err(|_| fail!("numberOfEventIndicators=\"{n}\" is not an unsigned integer"))?
            }
        },
        default_experiment: default_experiment(raw.default_experiment)?,
        model_structure: structure(raw.model_structure.unwrap_or_default(), &variables)?,
        arrays: structured_arrays(&variables),
        variables,
    })
}

/// The arrays of FMI 2.0's structured names: each run of variables named `a[1]`, `a[2]`, … `a[n]`, one after
/// another, so that `a` names them all as it names an FMI 3.0 array.
fn structured_arrays(variables: &[ScalarVariable]) -> Vec<Array> {
    fn element(v: &ScalarVariable, k: usize) -> Option<&str> {
        let base = v.name.strip_suffix(&format!("[{k}]"))?;
        (!base.is_empty()).then_some(base)
    }
    // Once for all runs: every name, and how many names start with `prefix[` for each prefix that a '[' ends.
    let names: std::collections::HashSet<&str> = variables.iter().map(|v| v.name.as_str()).collect();
    let mut bracketed: std::collections::HashMap<&str, usize> = std::collections::HashMap::new();
    for v in variables {
        for (at, _) in v.name.match_indices('[') {
            *bracketed.entry(&v.name[..at]).or_default() += 1;
        }
    }
    let mut arrays = vec![];
    let mut i = 0;
    while i < variables.len() {
        let Some(base) = element(&variables[i], 1) else {
            i += 1;
            continue;
        };
        let len = (1..).take_while(|&k| variables.get(i + k).and_then(|v| element(v, k + 1)) == Some(base)).count() + 1;
        // Not an array if its name is a variable's, or a name of the same kind lies outside the run.
        if !names.contains(base) && bracketed.get(base) == Some(&len) {
            arrays.push(Array { name: base.to_owned(), first: i, len });
        }
        i += len;
    }
    arrays
}

/// An index of `<ModelStructure>` or of a `derivative` attribute: 1-based in the file, a variable that exists.
fn index_of(text: &str, variables: usize, what: &str) -> Result<usize> {
    match text.trim().parse::<usize>() {
        Ok(k) if (1..=variables).contains(&k) => Ok(k - 1),
        _ => Err(fail!("{what}: \"{text}\" is not the index of one of the {variables} variables (1 to {variables})")),
    }
}

fn unknowns(raw: Option<RawUnknowns>, variables: usize, what: &str) -> Result<Vec<Unknown>> {
    raw.unwrap_or_default()
        .unknowns
        .into_iter()
        .map(|u| {
            let index = u.index.ok_or_else(|| fail!("ModelStructure/{what}: an Unknown has no index"))?;
            let variable = index_of(&index, variables, &format!("ModelStructure/{what}: Unknown index"))?;
            let dependencies = u
                .dependencies
                .map(|d| {
                    let at = format!("ModelStructure/{what}: the dependencies of Unknown {index}");
                    d.split_whitespace().map(|k| index_of(k, variables, &at)).collect::<Result<Vec<usize>>>()
                })
                .transpose()?;
            Ok(Unknown { variable, dependencies })
        })
        .collect()
}

/// `<ModelStructure>`, checked: every index names a variable, and every derivative is a Real variable whose
/// `derivative` attribute names its state.
fn structure(raw: RawModelStructure, variables: &[ScalarVariable]) -> Result<ModelStructure> {
    let n = variables.len();
    let structure = ModelStructure {
        outputs: unknowns(raw.outputs, n, "Outputs")?,
        derivatives: unknowns(raw.derivatives, n, "Derivatives")?,
        initial_unknowns: unknowns(raw.initial_unknowns, n, "InitialUnknowns")?,
    };
    for d in &structure.derivatives {
        let v = &variables[d.variable];
        if v.var_type != VarType::Real || v.derivative_of.is_none() {
            return Err(fail!(
                "ModelStructure/Derivatives names {}, which is not a Real variable with a derivative attribute",
                v.name
            ));
        }
    }
    Ok(structure)
}

fn variable(raw: RawScalarVariable, type_units: &[(String, String)]) -> Result<ScalarVariable> {
    let name = raw.name.ok_or_else(|| fail!("a ScalarVariable has no name"))?;
    let vr = raw.value_reference.ok_or_else(|| fail!("variable {name} has no valueReference"))?;
    let value_reference =
        vr.trim().parse().map_err(|_| fail!("variable {name}: valueReference=\"{vr}\" is not an unsigned integer"))?;
    // Enumerations are Integers on the C interface.
    let enumeration = raw.enumeration.is_some();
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
    let causality = causality_of(&name, raw.causality.as_deref(), "")?;
    let variability = variability_of(&name, raw.variability.as_deref(), Variability::Continuous)?;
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
        derivative_of: None,
        description: raw.description,
        fmi3: None,
        enumeration,
        declared_type: element.declared_type.clone(),
        structural: false,
    })
}

#[cfg(test)]
mod tests {
    use super::super::{parse, Causality};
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
        assert!(md.variables[1].enumeration && !md.variables[0].enumeration);
        assert_eq!(md.variables[1].declared_type.as_deref(), Some("E"));
        assert!(md.co_simulation.unwrap().can_handle_variable_communication_step_size);
        assert!(md.arrays.is_empty());
    }

    #[test]
    fn runs_of_structured_names_are_arrays() {
        let v = |name: &str| format!(r#"<ScalarVariable name="{name}" valueReference="1"><Real/></ScalarVariable>"#);
        let names = ["u[1]", "u[2]", "u[3]", "x", "w[2]", "w[1]", "a[1].x", "a[2].x", "q[1]", "z[1]", "z[2]", "z"];
        let xml = format!(
            "<fmiModelDescription fmiVersion=\"2.0\"><ModelVariables>{}</ModelVariables></fmiModelDescription>",
            names.map(v).concat()
        );
        let md = parse(&xml).unwrap();
        let arrays: Vec<(&str, usize, usize)> = md.arrays.iter().map(|a| (a.name.as_str(), a.first, a.len)).collect();
        // Out of order, structured records, and an array whose name is also a variable's are no arrays.
        assert_eq!(arrays, [("u", 0, 3), ("q", 8, 1)]);
        assert_eq!(md.elements("u").unwrap().len(), 3);
        assert_eq!(md.elements("z").unwrap()[0].name, "z");
    }

    /// A ball falling under gravity (h' = v, v' = -g), written for this test in the standard's Model Exchange form.
    const BALL: &str = r#"<fmiModelDescription fmiVersion="2.0" modelName="Ball" guid="{b}" numberOfEventIndicators="1">
  <ModelExchange modelIdentifier="Ball" completedIntegratorStepNotNeeded="true" providesDirectionalDerivative="false"/>
  <CoSimulation modelIdentifier="Ball"/>
  <ModelVariables>
    <ScalarVariable name="time" valueReference="0" causality="independent"><Real/></ScalarVariable>
    <ScalarVariable name="h" valueReference="1" causality="output" initial="exact"><Real start="1"/></ScalarVariable>
    <ScalarVariable name="der(h)" valueReference="2"><Real derivative="2"/></ScalarVariable>
    <ScalarVariable name="v" valueReference="3" causality="output" initial="exact"><Real start="0"/></ScalarVariable>
    <ScalarVariable name="der(v)" valueReference="4"><Real derivative="4"/></ScalarVariable>
    <ScalarVariable name="g" valueReference="5" causality="parameter" variability="fixed"><Real start="9.81"/></ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs><Unknown index="2"/><Unknown index="4"/></Outputs>
    <Derivatives><Unknown index="3" dependencies="4"/><Unknown index="5" dependencies="6"/></Derivatives>
    <InitialUnknowns><Unknown index="2"/></InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>"#;

    #[test]
    fn model_exchange_its_states_derivatives_and_event_indicators_are_read() {
        let md = parse(BALL).unwrap();
        let me = md.model_exchange.as_ref().unwrap();
        assert_eq!(me.model_identifier, "Ball");
        assert!(me.completed_integrator_step_not_needed && !me.provides_directional_derivative);
        assert_eq!(md.number_of_event_indicators, 1);
        assert_eq!(md.variables[0].causality, Causality::Independent);
        let states: Vec<&str> = md.continuous_states().iter().map(|v| v.name.as_str()).collect();
        assert_eq!(states, ["h", "v"], "in the order of the derivatives");
        let s = &md.model_structure;
        assert_eq!(s.outputs.iter().map(|u| u.variable).collect::<Vec<_>>(), [1, 3]);
        assert_eq!(s.derivatives[0], Unknown { variable: 2, dependencies: Some(vec![3]) });
        assert_eq!(s.initial_unknowns[0].dependencies, None, "no attribute: depends on everything");
        // Indices out of range, a derivative that is not one, and bad counts are refused, named.
        for (from, to, expected) in [
            (
                "dependencies=\"6\"",
                "dependencies=\"9\"",
                "the dependencies of Unknown 5: \"9\" is not the index of one of the 6 variables",
            ),
            (
                "<Unknown index=\"4\"/></Outputs>",
                "<Unknown index=\"0\"/></Outputs>",
                "ModelStructure/Outputs: Unknown index: \"0\" is not the index",
            ),
            ("derivative=\"4\"", "derivative=\"x\"", "variable der(v): derivative: \"x\" is not the index"),
            (
                "<Unknown index=\"5\" dependencies=\"6\"/>",
                "<Unknown index=\"6\"/>",
                "ModelStructure/Derivatives names g, which is not a Real variable with a derivative attribute",
            ),
            (
                "numberOfEventIndicators=\"1\"",
                "numberOfEventIndicators=\"-1\"",
                "numberOfEventIndicators=\"-1\" is not an unsigned integer",
            ),
        ] {
            let err = parse(&BALL.replace(from, to)).unwrap_err().to_string();
            assert!(err.contains(expected), "{to}: {err}");
        }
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
