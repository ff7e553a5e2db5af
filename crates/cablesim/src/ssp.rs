//! Reads an SSP 1.0 system (`SystemStructure.ssd`, inside an `.ssp` zip or in a folder): components with
//! their sources and declared connectors, component-to-component connections with their linear transformations,
//! inline or `.ssv` parameter values through their parameter mappings (`.ssm` or inline: renamed, linearly
//! transformed), and the default experiment. Namespace prefixes are ignored; elements this master does not use
//! are skipped, and the parts of SSP it would otherwise ignore (map transformations, a binding's `prefix`) are
//! refused, named.

use std::path::{Path, PathBuf};

use super::error::{fail, Context, Result};
use super::system::{ComponentSpec, ConnectionSpec, Connector, Linear};
use fmi_import::archive::Checked;
use fmi_import::fmu::{unpack, Unpacked};
use fmi_import::xml::from_xml;

#[derive(Debug, Clone, PartialEq)]
pub struct SspComponent {
    pub name: String,
    /// The FMU, resolved against the system's folder.
    pub source: PathBuf,
    /// The source as the SSD writes it (`resources/model.fmu`).
    pub entry: String,
    /// (variable name, value as text) from the component's parameter bindings.
    pub parameters: Vec<(String, String)>,
    /// Its declared `<ssd:Connectors>` (empty where it declares none).
    pub connectors: Vec<Connector>,
    /// Whether it has a `<ssd:Connectors>` element: then a connection may use only those connectors.
    pub declares_connectors: bool,
    /// Its communication step: `osp:StepSizeHint` in a `com.opensimulationplatform` annotation, as libcosim
    /// reads it.
    pub step_size_hint: Option<f64>,
}

#[derive(Debug, Clone, PartialEq)]
pub struct SspConnection {
    pub start_element: String,
    pub start_connector: String,
    pub end_element: String,
    pub end_connector: String,
    /// Its `ssc:LinearTransformation`.
    pub linear: Option<Linear>,
}

#[derive(Debug)]
pub struct SspSystem {
    /// The system as the user named it (its file or folder).
    pub path: PathBuf,
    pub name: String,
    pub components: Vec<SspComponent>,
    pub connections: Vec<SspConnection>,
    pub start_time: Option<f64>,
    pub stop_time: Option<f64>,
    /// The base step: `osp:FixedStepAlgorithm baseStepSize` in the DefaultExperiment's OSP annotation.
    pub base_step: Option<f64>,
    /// The folder the components' sources are relative to (an extracted `.ssp` is removed on drop).
    pub root: PathBuf,
    _extracted: Option<Unpacked>,
}

/// The SSD and SSV documents as serde reads them: only what the master uses, attributes as text, prefixes
/// (`ssd:`, `ssc:`, `ssv:` or any other) ignored.
mod raw {
    use serde::Deserialize;

    #[derive(Deserialize)]
    pub struct Ssd {
        #[serde(rename = "@name")]
        pub name: Option<String>,
        #[serde(rename = "System")]
        pub system: Option<System>,
        #[serde(rename = "DefaultExperiment")]
        pub default_experiment: Option<DefaultExperiment>,
    }

    #[derive(Deserialize, Default)]
    pub struct DefaultExperiment {
        #[serde(rename = "@startTime")]
        pub start_time: Option<String>,
        #[serde(rename = "@stopTime")]
        pub stop_time: Option<String>,
        #[serde(rename = "Annotations")]
        pub annotations: Option<Annotations>,
    }

    #[derive(Deserialize, Default)]
    pub struct Annotations {
        #[serde(rename = "Annotation", default)]
        pub annotations: Vec<Annotation>,
    }

    /// An `ssc:Annotation`; only the OSP one (`type="com.opensimulationplatform"`) is read.
    #[derive(Deserialize)]
    pub struct Annotation {
        #[serde(rename = "@type")]
        pub kind: Option<String>,
        #[serde(rename = "StepSizeHint")]
        pub step_size_hint: Option<StepSizeHint>,
        #[serde(rename = "Algorithm")]
        pub algorithm: Option<Algorithm>,
    }

    #[derive(Deserialize)]
    pub struct StepSizeHint {
        #[serde(rename = "@value")]
        pub value: Option<String>,
    }

    /// `osp:Algorithm`: its one child names the algorithm.
    #[derive(Deserialize)]
    pub struct Algorithm {
        #[serde(rename = "$value", default)]
        pub choices: Vec<AlgorithmChoice>,
    }

    #[derive(Deserialize)]
    pub enum AlgorithmChoice {
        FixedStepAlgorithm {
            #[serde(rename = "@baseStepSize")]
            base_step_size: Option<String>,
        },
        #[serde(other)]
        Other,
    }

    #[derive(Deserialize, Default)]
    pub struct System {
        #[serde(rename = "Elements")]
        pub elements: Option<Elements>,
        #[serde(rename = "Connections")]
        pub connections: Option<Connections>,
    }

    #[derive(Deserialize, Default)]
    pub struct Elements {
        #[serde(rename = "Component", default)]
        pub components: Vec<Component>,
        /// Nested systems: their components and connections are read as the top level's.
        #[serde(rename = "System", default)]
        pub systems: Vec<System>,
    }

    #[derive(Deserialize)]
    pub struct Component {
        #[serde(rename = "@name")]
        pub name: Option<String>,
        #[serde(rename = "@source")]
        pub source: Option<String>,
        #[serde(rename = "Connectors")]
        pub connectors: Option<Connectors>,
        #[serde(rename = "ParameterBindings")]
        pub bindings: Option<ParameterBindings>,
        #[serde(rename = "Annotations")]
        pub annotations: Option<Annotations>,
    }

    #[derive(Deserialize)]
    pub struct Connectors {
        #[serde(rename = "Connector", default)]
        pub connectors: Vec<Connector>,
    }

    /// A connector: its name, kind and type (one child of `ssc:Real`, `ssc:Integer`, … ).
    #[derive(Deserialize)]
    pub struct Connector {
        #[serde(rename = "@name")]
        pub name: Option<String>,
        #[serde(rename = "@kind")]
        pub kind: Option<String>,
        #[serde(rename = "Real")]
        pub real: Option<serde::de::IgnoredAny>,
        #[serde(rename = "Integer")]
        pub integer: Option<serde::de::IgnoredAny>,
        #[serde(rename = "Boolean")]
        pub boolean: Option<serde::de::IgnoredAny>,
        #[serde(rename = "String")]
        pub string: Option<serde::de::IgnoredAny>,
        #[serde(rename = "Enumeration")]
        pub enumeration: Option<serde::de::IgnoredAny>,
        #[serde(rename = "Binary")]
        pub binary: Option<serde::de::IgnoredAny>,
    }

    impl Connector {
        /// The type its child declares, if any.
        pub fn ty(&self) -> Option<&'static str> {
            [
                (self.real.is_some(), "Real"),
                (self.integer.is_some(), "Integer"),
                (self.boolean.is_some(), "Boolean"),
                (self.string.is_some(), "String"),
                (self.enumeration.is_some(), "Enumeration"),
                (self.binary.is_some(), "Binary"),
            ]
            .into_iter()
            .find_map(|(present, name)| present.then_some(name))
        }
    }

    /// `ssc:LinearTransformation`: factor 1 and offset 0 unless given.
    #[derive(Deserialize)]
    pub struct LinearTransformation {
        #[serde(rename = "@factor")]
        pub factor: Option<String>,
        #[serde(rename = "@offset")]
        pub offset: Option<String>,
    }

    /// The transformations SSP 1.0 offers on a connection or a mapping entry.
    #[derive(Deserialize, Default)]
    pub struct Transformations {
        #[serde(rename = "LinearTransformation")]
        pub linear: Option<LinearTransformation>,
        #[serde(rename = "BooleanMappingTransformation")]
        pub boolean_map: Option<serde::de::IgnoredAny>,
        #[serde(rename = "IntegerMappingTransformation")]
        pub integer_map: Option<serde::de::IgnoredAny>,
        #[serde(rename = "EnumerationMappingTransformation")]
        pub enumeration_map: Option<serde::de::IgnoredAny>,
    }

    /// `ssd:ParameterMapping`: an `.ssm` file, or one inline.
    #[derive(Deserialize)]
    pub struct ParameterMappingRef {
        #[serde(rename = "@source")]
        pub source: Option<String>,
        #[serde(rename = "ParameterMapping")]
        pub mapping: Option<ParameterMapping>,
    }

    /// The root of an `.ssm` file.
    #[derive(Deserialize)]
    pub struct ParameterMapping {
        #[serde(rename = "MappingEntry", default)]
        pub entries: Vec<MappingEntry>,
    }

    #[derive(Deserialize)]
    pub struct MappingEntry {
        #[serde(rename = "@source")]
        pub source: Option<String>,
        #[serde(rename = "@target")]
        pub target: Option<String>,
        #[serde(flatten)]
        pub transformations: Transformations,
    }

    #[derive(Deserialize)]
    pub struct ParameterBindings {
        #[serde(rename = "ParameterBinding", default)]
        pub bindings: Vec<ParameterBinding>,
    }

    #[derive(Deserialize)]
    pub struct ParameterBinding {
        #[serde(rename = "@source")]
        pub source: Option<String>,
        #[serde(rename = "@prefix")]
        pub prefix: Option<String>,
        #[serde(rename = "ParameterValues")]
        pub values: Option<ParameterValues>,
        #[serde(rename = "ParameterMapping")]
        pub mapping: Option<ParameterMappingRef>,
    }

    #[derive(Deserialize)]
    pub struct ParameterValues {
        #[serde(rename = "ParameterSet")]
        pub set: Option<ParameterSet>,
    }

    /// The root of an `.ssv` file, or inline in a binding's ParameterValues.
    #[derive(Deserialize)]
    pub struct ParameterSet {
        #[serde(rename = "Parameters")]
        pub parameters: Option<Parameters>,
    }

    #[derive(Deserialize)]
    pub struct Parameters {
        #[serde(rename = "Parameter", default)]
        pub parameters: Vec<Parameter>,
    }

    #[derive(Deserialize)]
    pub struct Parameter {
        #[serde(rename = "@name")]
        pub name: Option<String>,
        #[serde(rename = "Real")]
        pub real: Option<Value>,
        #[serde(rename = "Integer")]
        pub integer: Option<Value>,
        #[serde(rename = "Boolean")]
        pub boolean: Option<Value>,
        #[serde(rename = "String")]
        pub string: Option<Value>,
        #[serde(rename = "Enumeration")]
        pub enumeration: Option<Value>,
    }

    #[derive(Deserialize)]
    pub struct Value {
        #[serde(rename = "@value")]
        pub value: Option<String>,
    }

    #[derive(Deserialize)]
    pub struct Connections {
        #[serde(rename = "Connection", default)]
        pub connections: Vec<Connection>,
    }

    #[derive(Deserialize)]
    pub struct Connection {
        #[serde(rename = "@startElement")]
        pub start_element: Option<String>,
        #[serde(rename = "@startConnector")]
        pub start_connector: Option<String>,
        #[serde(rename = "@endElement")]
        pub end_element: Option<String>,
        #[serde(rename = "@endConnector")]
        pub end_connector: Option<String>,
        #[serde(flatten)]
        pub transformations: Transformations,
    }

    impl Parameter {
        /// (name, value text) when the parameter has both.
        pub fn pair(self) -> Option<(String, String)> {
            let value = [self.real, self.integer, self.boolean, self.string, self.enumeration]
                .into_iter()
                .flatten()
                .next()?
                .value?;
            Some((self.name?, value))
        }
    }

    impl ParameterSet {
        pub fn pairs(self) -> Vec<(String, String)> {
            self.parameters.map(|p| p.parameters.into_iter().filter_map(Parameter::pair).collect()).unwrap_or_default()
        }
    }
}

/// The annotations of type `com.opensimulationplatform` (the others are another tool's business).
fn osp_annotations(annotations: Option<raw::Annotations>) -> impl Iterator<Item = raw::Annotation> {
    annotations
        .map(|a| a.annotations)
        .unwrap_or_default()
        .into_iter()
        .filter(|a| a.kind.as_deref() == Some("com.opensimulationplatform"))
}

/// A step in seconds: a number > 0 and finite; otherwise why not.
fn positive_seconds(text: &str) -> std::result::Result<f64, &'static str> {
    match text.trim().parse::<f64>() {
        Ok(x) if x > 0.0 && x.is_finite() => Ok(x),
        Ok(_) => Err("must be > 0 and finite"),
        Err(_) => Err("is not a number"),
    }
}

/// Every component and connection of `system` and its nested systems, in document order.
fn flatten(system: raw::System, components: &mut Vec<raw::Component>, connections: &mut Vec<raw::Connection>) {
    if let Some(elements) = system.elements {
        components.extend(elements.components);
        for nested in elements.systems {
            flatten(nested, components, connections);
        }
    }
    if let Some(c) = system.connections {
        connections.extend(c.connections);
    }
}

/// The base step of the DefaultExperiment's OSP annotation (`osp:FixedStepAlgorithm baseStepSize`), if any;
/// another OSP algorithm is refused. `what` names the SSD in errors.
fn base_step(annotations: Option<raw::Annotations>, what: &str) -> Result<Option<f64>> {
    let mut base_step = None;
    for a in osp_annotations(annotations) {
        for choice in a.algorithm.map(|a| a.choices).unwrap_or_default() {
            match choice {
                raw::AlgorithmChoice::FixedStepAlgorithm { base_step_size } => {
                    let text =
                        base_step_size.ok_or_else(|| fail!("{what}: osp:FixedStepAlgorithm has no baseStepSize"))?;
                    let step = positive_seconds(&text)
                        .map_err(|why| fail!("{what}: osp:FixedStepAlgorithm baseStepSize=\"{text}\" {why}"))?;
                    base_step = Some(step);
                }
                raw::AlgorithmChoice::Other => {
                    return Err(fail!("{what}: the DefaultExperiment asks for an OSP algorithm other than osp:FixedStepAlgorithm, which is the only one cablesim runs"))
                }
            }
        }
    }
    Ok(base_step)
}

/// A component with its FMU resolved against `root`, its bound parameter values (inline or from `.ssv` files)
/// and its OSP step size hint.
fn component(c: raw::Component, root: &Path, what: &str) -> Result<SspComponent> {
    let name = c.name.ok_or_else(|| fail!("{what}: a Component has no name"))?;
    let source = c.source.ok_or_else(|| fail!("{what}: component {name} has no source"))?;
    let entry = source.strip_prefix("file:").map(|s| s.trim_start_matches("//")).unwrap_or(&source).to_owned();
    let mut parameters = vec![];
    for binding in c.bindings.map(|b| b.bindings).unwrap_or_default() {
        if let Some(prefix) = binding.prefix.filter(|p| !p.is_empty()) {
            return Err(fail!(
                "{what}: component {name}: a ParameterBinding with prefix=\"{prefix}\", which cablesim does not apply"
            ));
        }
        let mut bound = vec![];
        if let Some(src) = binding.source {
            let text =
                std::fs::read_to_string(root.join(&src)).map_err(|e| fail!("{what}: parameter file {src}: {e}"))?;
            bound.extend(from_xml::<raw::ParameterSet>(&text).context(|| src.clone())?.pairs());
        }
        if let Some(set) = binding.values.and_then(|v| v.set) {
            bound.extend(set.pairs());
        }
        if let Some(mapping) = binding.mapping {
            let at = format!("{what}: component {name}: the parameter mapping");
            bound = mapped(bound, mapping_entries(mapping, root, &at)?, &at)?;
        }
        parameters.extend(bound);
    }
    let declares_connectors = c.connectors.is_some();
    let connectors = c
        .connectors
        .map(|c| c.connectors)
        .unwrap_or_default()
        .into_iter()
        .map(|k| {
            let connector = k.name.clone().ok_or_else(|| fail!("{what}: component {name}: a Connector has no name"))?;
            let kind =
                k.kind.clone().ok_or_else(|| fail!("{what}: component {name}: connector {connector} has no kind"))?;
            Ok(Connector { name: connector, kind, ty: k.ty(), origin: format!("{what}: component {name}") })
        })
        .collect::<Result<Vec<Connector>>>()?;
    let mut step_size_hint = None;
    for a in osp_annotations(c.annotations) {
        if let Some(hint) = a.step_size_hint {
            let text = hint.value.ok_or_else(|| fail!("{what}: component {name}: osp:StepSizeHint has no value"))?;
            let step = positive_seconds(&text)
                .map_err(|why| fail!("{what}: component {name}: osp:StepSizeHint value=\"{text}\" {why}"))?;
            step_size_hint = Some(step);
        }
    }
    let source = root.join(&entry);
    Ok(SspComponent { name, source, entry, parameters, connectors, declares_connectors, step_size_hint })
}

/// The transformation SSP gives a connection or a mapping entry: a linear one, read; a map transformation is
/// refused (`what` names the connection or the entry).
fn transformation(t: raw::Transformations, what: &str) -> Result<Option<Linear>> {
    for (present, kind) in [
        (t.boolean_map.is_some(), "BooleanMappingTransformation"),
        (t.integer_map.is_some(), "IntegerMappingTransformation"),
        (t.enumeration_map.is_some(), "EnumerationMappingTransformation"),
    ] {
        if present {
            return Err(fail!("{what}: an ssc:{kind}, which cablesim does not apply (only ssc:LinearTransformation)"));
        }
    }
    let Some(linear) = t.linear else { return Ok(None) };
    let number = |key: &str, text: Option<String>, default: f64| match text {
        None => Ok(default),
        Some(v) => v
            .trim()
            .parse::<f64>()
            .ok()
            .filter(|x| x.is_finite())
            .ok_or_else(|| fail!("{what}: ssc:LinearTransformation {key}=\"{v}\" is not a finite number")),
    };
    Ok(Some(Linear { factor: number("factor", linear.factor, 1.0)?, offset: number("offset", linear.offset, 0.0)? }))
}

/// The entries of a binding's parameter mapping (inline, or its `.ssm` file): (source name, target name,
/// transformation).
fn mapping_entries(
    m: raw::ParameterMappingRef,
    root: &Path,
    at: &str,
) -> Result<Vec<(String, String, Option<Linear>)>> {
    let mut entries = vec![];
    if let Some(src) = m.source {
        let text = std::fs::read_to_string(root.join(&src)).map_err(|e| fail!("{at} {src}: {e}"))?;
        entries.extend(from_xml::<raw::ParameterMapping>(&text).context(|| src.clone())?.entries);
    }
    entries.extend(m.mapping.map(|m| m.entries).unwrap_or_default());
    entries
        .into_iter()
        .map(|e| {
            let source = e.source.ok_or_else(|| fail!("{at}: a MappingEntry has no source"))?;
            let target = e.target.ok_or_else(|| fail!("{at}: the MappingEntry of {source} has no target"))?;
            let linear = transformation(e.transformations, &format!("{at}: the MappingEntry {source} -> {target}"))?;
            Ok((source, target, linear))
        })
        .collect()
}

/// The bound values through the mapping: a parameter an entry names goes to its target, transformed; the others
/// keep their names (as SSP says).
fn mapped(
    bound: Vec<(String, String)>,
    entries: Vec<(String, String, Option<Linear>)>,
    at: &str,
) -> Result<Vec<(String, String)>> {
    bound
        .into_iter()
        .map(|(name, value)| match entries.iter().find(|(source, _, _)| *source == name) {
            None => Ok((name, value)),
            Some((_, target, None)) => Ok((target.clone(), value)),
            Some((_, target, Some(l))) => {
                let x = value.trim().parse::<f64>().map_err(|_| {
                    fail!("{at}: the MappingEntry {name} -> {target} transforms \"{value}\", which is not a number")
                })?;
                Ok((target.clone(), (l.factor * x + l.offset).to_string()))
            }
        })
        .collect()
}

/// A connection between two components' connectors (a connection to the system's own connectors is refused).
fn connection(c: raw::Connection, what: &str) -> Result<SspConnection> {
    let get = |k: &str, v: Option<String>| {
        v.ok_or_else(|| fail!("{what}: a Connection has no {k} (only connections between components are supported)"))
    };
    let (start_element, start_connector) =
        (get("startElement", c.start_element)?, get("startConnector", c.start_connector)?);
    let (end_element, end_connector) = (get("endElement", c.end_element)?, get("endConnector", c.end_connector)?);
    let shown = format!("{what}: connection {start_element}.{start_connector} -> {end_element}.{end_connector}");
    Ok(SspConnection {
        linear: transformation(c.transformations, &shown)?,
        start_element,
        start_connector,
        end_element,
        end_connector,
    })
}

impl SspSystem {
    /// The components as the master runs them: each FMU with its bound parameter values as start values.
    pub fn component_specs(&self) -> Vec<ComponentSpec> {
        self.components
            .iter()
            .map(|c| {
                let mut spec = ComponentSpec {
                    name: c.name.clone(),
                    fmu: c.source.clone(),
                    shown: format!("{}: {}", self.path.display(), c.entry),
                    step: c.step_size_hint,
                    connectors: c.connectors.clone(),
                    ..ComponentSpec::default()
                };
                let origin = format!("{}: the parameter binding of {}", self.path.display(), c.name);
                for (variable, value) in &c.parameters {
                    spec.set(variable, value, &format!("{origin}.{variable}"));
                }
                spec
            })
            .collect()
    }

    pub fn connection_specs(&self) -> Vec<ConnectionSpec> {
        self.connections
            .iter()
            .map(|c| {
                let mut spec = ConnectionSpec::new(
                    (&c.start_element, &c.start_connector),
                    (&c.end_element, &c.end_connector),
                    &self.path.display().to_string(),
                );
                spec.linear = c.linear;
                spec
            })
            .collect()
    }

    /// Opens an `.ssp` archive, a folder holding `SystemStructure.ssd`, or an `.ssd` file.
    pub fn open(path: &Path) -> Result<SspSystem> {
        if !path.exists() {
            return Err(fail!("{}: no such file", path.display()));
        }
        let (root, ssd, extracted) = if path.is_dir() {
            (path.to_path_buf(), path.join("SystemStructure.ssd"), None)
        } else if path.extension().is_some_and(|e| e == "ssd") {
            (path.parent().unwrap_or(Path::new(".")).to_path_buf(), path.to_path_buf(), None)
        } else {
            let unpacked = unpack(&mut Checked::open(path)?, "ssp", false, &|_| true)?;
            let root = unpacked.path().to_path_buf();
            (root.clone(), root.join("SystemStructure.ssd"), Some(unpacked))
        };
        let bytes = std::fs::read(&ssd).map_err(|_| fail!("{}: no SystemStructure.ssd", path.display()))?;
        let xml = String::from_utf8(bytes)
            .map_err(|e| fail!("{}: SystemStructure.ssd is not UTF-8 ({e})", path.display()))?;
        let what = format!("{}: SystemStructure.ssd", path.display());
        let document: raw::Ssd = from_xml(&xml).context(|| what.clone())?;
        let number = |key: &str, value: Option<String>| {
            value
                .map(|v| v.trim().parse::<f64>().map_err(|_| fail!("{what}: {key}=\"{v}\" is not a number")))
                .transpose()
        };
        let experiment = document.default_experiment.unwrap_or_default();
        let base_step = base_step(experiment.annotations, &what)?;
        let mut system = SspSystem {
            path: path.to_path_buf(),
            name: document.name.unwrap_or_default(),
            components: vec![],
            connections: vec![],
            start_time: number("startTime", experiment.start_time)?,
            stop_time: number("stopTime", experiment.stop_time)?,
            base_step,
            root: root.clone(),
            _extracted: extracted,
        };
        let (mut components, mut connections) = (vec![], vec![]);
        flatten(document.system.unwrap_or_default(), &mut components, &mut connections);
        for c in components {
            system.components.push(component(c, &root, &what)?);
        }
        for c in connections {
            let c = connection(c, &what)?;
            for (element, connector) in [(&c.start_element, &c.start_connector), (&c.end_element, &c.end_connector)] {
                let Some(component) = system.components.iter().find(|k| k.name == *element) else { continue };
                let declared = component.connectors.iter().map(|k| k.name.as_str());
                if component.declares_connectors && !declared.clone().any(|k| k == connector) {
                    return Err(fail!(
                        "{what}: connection {}.{} -> {}.{}: component {element} declares no connector {connector}{}",
                        c.start_element,
                        c.start_connector,
                        c.end_element,
                        c.end_connector,
                        crate::names::did_you_mean(connector, declared)
                    ));
                }
            }
            system.connections.push(c);
        }
        if system.components.is_empty() {
            return Err(fail!("{what}: the system has no components"));
        }
        Ok(system)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn system(ssd: &str, files: &[(&str, &str)]) -> Result<SspSystem> {
        let dir = fmi_import::fmu::TempDir::new("ssp-test").unwrap();
        std::fs::write(dir.0.join("SystemStructure.ssd"), ssd).unwrap();
        for (name, text) in files {
            std::fs::create_dir_all(dir.0.join(name).parent().unwrap()).unwrap();
            std::fs::write(dir.0.join(name), text).unwrap();
        }
        let s = SspSystem::open(&dir.0);
        drop(dir);
        s
    }

    #[test]
    fn reads_any_prefix_inline_and_file_parameters_nested_systems_and_skips_the_unknown() {
        let ssd = r#"<?xml version="1.0" encoding="UTF-8"?>
<s:SystemStructureDescription xmlns:s="http://ssp-standard.org/SSP1/SystemStructureDescription" xmlns:v="http://ssp-standard.org/SSP1/SystemStructureParameterValues" version="1.0" name="sys" vendorAttribute="x">
  <s:System name="top">
    <s:Annotations><s:Annotation type="vendor"><anything deep="1"><Component name="not-a-component"/></anything></s:Annotation></s:Annotations>
    <s:Elements>
      <s:Component name="a" type="application/x-fmu-sharedlibrary" source="resources/a.fmu">
        <s:Connectors><s:Connector name="y" kind="output"><Real/></s:Connector><s:Connector name="u" kind="input"><Real/></s:Connector></s:Connectors>
        <s:ParameterBindings>
          <s:ParameterBinding source="resources/p.ssv"/>
          <s:ParameterBinding>
            <s:ParameterValues><v:ParameterSet version="1.0" name="inline"><v:Parameters>
              <v:Parameter name="k"><v:Real value="2.5"/></v:Parameter>
              <v:Parameter name="mode"><v:Enumeration value="3"/></v:Parameter>
            </v:Parameters></v:ParameterSet></s:ParameterValues>
          </s:ParameterBinding>
        </s:ParameterBindings>
      </s:Component>
      <s:System name="inner"><s:Elements><s:Component name="b" source="file://resources/b.fmu"/></s:Elements>
        <s:Connections><s:Connection startElement="b" startConnector="y" endElement="a" endConnector="u"/></s:Connections>
      </s:System>
    </s:Elements>
    <s:Connections><s:Connection startElement="a" startConnector="y" endElement="b" endConnector="u" suppressUnitConversion="true"/></s:Connections>
  </s:System>
  <s:DefaultExperiment startTime="0.5" stopTime="3"/>
</s:SystemStructureDescription>"#;
        let ssv = r#"<ssv:ParameterSet xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues" version="1.0" name="p"><ssv:Parameters><ssv:Parameter name="on"><ssv:Boolean value="true"/></ssv:Parameter></ssv:Parameters></ssv:ParameterSet>"#;
        let s = system(ssd, &[("resources/p.ssv", ssv)]).unwrap();
        assert_eq!(s.name, "sys");
        assert_eq!((s.start_time, s.stop_time), (Some(0.5), Some(3.0)));
        let names: Vec<&str> = s.components.iter().map(|c| c.name.as_str()).collect();
        assert_eq!(names, ["a", "b"]);
        assert_eq!(
            s.components[0].parameters,
            [("on".into(), "true".into()), ("k".into(), "2.5".into()), ("mode".into(), "3".into())]
        );
        assert!(s.components[1].source.ends_with("resources/b.fmu"));
        assert_eq!(s.connections.len(), 2);
        assert_eq!(s.connections[0].start_element, "b", "nested systems' connections are read where they stand");
    }

    #[test]
    fn errors_name_the_file_the_line_and_what_is_missing() {
        let err = system(
            "<ssd:SystemStructureDescription xmlns:ssd=\"x\">\n<ssd:System>\n</ssd:SystemStructureDescription>",
            &[],
        )
        .unwrap_err();
        assert!(
            err.to_string().contains("SystemStructure.ssd") && err.to_string().contains("malformed XML near line 3"),
            "{err}"
        );
        let no_source = "<SystemStructureDescription><System><Elements><Component name=\"a\"/></Elements></System></SystemStructureDescription>";
        assert!(system(no_source, &[]).unwrap_err().to_string().contains("component a has no source"));
        let half = "<SystemStructureDescription><System><Elements><Component name=\"a\" source=\"a.fmu\"/></Elements><Connections><Connection startElement=\"a\" startConnector=\"y\" endConnector=\"u\"/></Connections></System></SystemStructureDescription>";
        assert!(system(half, &[]).unwrap_err().to_string().contains("a Connection has no endElement"));
        let empty = "<SystemStructureDescription><System/></SystemStructureDescription>";
        assert!(system(empty, &[]).unwrap_err().to_string().contains("the system has no components"));
        let time = "<SystemStructureDescription><System><Elements><Component name=\"a\" source=\"a.fmu\"/></Elements></System><DefaultExperiment stopTime=\"soon\"/></SystemStructureDescription>";
        assert!(system(time, &[]).unwrap_err().to_string().contains("stopTime=\"soon\" is not a number"));
        let bad_ssv = "<SystemStructureDescription><System><Elements><Component name=\"a\" source=\"a.fmu\"><ParameterBindings><ParameterBinding source=\"p.ssv\"/></ParameterBindings></Component></Elements></System></SystemStructureDescription>";
        let err = system(bad_ssv, &[("p.ssv", "<ParameterSet>\n<Parameters>\n</ParameterSet>")]).unwrap_err();
        assert!(err.to_string().contains("p.ssv") && err.to_string().contains("near line 3"), "{err}");
    }

    #[test]
    fn reads_the_osp_step_annotations_and_refuses_what_it_cannot_honour() {
        let ssd = |component_annotation: &str, algorithm: &str| {
            format!(
                r#"<ssd:SystemStructureDescription xmlns:ssd="d" xmlns:ssc="c" xmlns:osp="o" version="1.0" name="s">
  <ssd:System name="s"><ssd:Elements>
    <ssd:Component name="fast" source="f.fmu"/>
    <ssd:Component name="slow" source="s.fmu">
      <ssd:Annotations>{component_annotation}<ssc:Annotation type="other.tool"><osp:StepSizeHint value="7"/></ssc:Annotation></ssd:Annotations>
    </ssd:Component>
  </ssd:Elements></ssd:System>
  <ssd:DefaultExperiment startTime="0" stopTime="1">
    <ssd:Annotations><ssc:Annotation type="com.opensimulationplatform"><osp:Algorithm>{algorithm}</osp:Algorithm></ssc:Annotation></ssd:Annotations>
  </ssd:DefaultExperiment>
</ssd:SystemStructureDescription>"#
            )
        };
        let hint = |v: &str| {
            format!(
                r#"<ssc:Annotation type="com.opensimulationplatform"><osp:StepSizeHint value="{v}"/></ssc:Annotation>"#
            )
        };
        let fixed = r#"<osp:FixedStepAlgorithm baseStepSize="1e-4" numWorkerThreads="2"/>"#;
        let s = system(&ssd(&hint("0.001"), fixed), &[]).unwrap();
        assert_eq!(s.base_step, Some(1e-4));
        assert_eq!(
            s.components.iter().map(|c| c.step_size_hint).collect::<Vec<_>>(),
            [None, Some(1e-3)],
            "another tool's annotation is not read"
        );
        assert_eq!(s.component_specs()[1].step, Some(1e-3));
        let err = system(&ssd(&hint("soon"), fixed), &[]).unwrap_err();
        assert!(err.to_string().contains("component slow: osp:StepSizeHint value=\"soon\" is not a number"), "{err}");
        let err = system(&ssd(&hint("-1"), fixed), &[]).unwrap_err();
        assert!(err.to_string().contains("component slow") && err.to_string().contains("must be > 0"), "{err}");
        let err = system(&ssd("", r#"<osp:EccoAlgorithm stepSize="1e-3"/>"#), &[]).unwrap_err();
        assert!(err.to_string().contains("only one cablesim runs"), "{err}");
        let err = system(&ssd("", "<osp:FixedStepAlgorithm/>"), &[]).unwrap_err();
        assert!(err.to_string().contains("osp:FixedStepAlgorithm has no baseStepSize"), "{err}");
    }
}
