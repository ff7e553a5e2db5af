//! Reads an SSP 1.0 system (`SystemStructure.ssd`, inside an `.ssp` zip or in a folder): components with
//! their sources, component-to-component connections, inline or `.ssv` parameter values, and the default
//! experiment. Namespace prefixes are ignored; elements this master does not use are skipped.

use std::path::{Path, PathBuf};

use quick_xml::events::{BytesStart, Event};
use quick_xml::Reader;

use super::error::{fail, Context, Result};
use super::fmu::{extract_zip, TempDir};
use super::system::{ComponentSpec, ConnectionSpec};

#[derive(Debug, Clone, PartialEq)]
pub struct SspComponent {
    pub name: String,
    /// The FMU, resolved against the system's folder.
    pub source: PathBuf,
    /// (variable name, value as text) from the component's parameter bindings.
    pub parameters: Vec<(String, String)>,
}

#[derive(Debug, Clone, PartialEq)]
pub struct SspConnection {
    pub start_element: String,
    pub start_connector: String,
    pub end_element: String,
    pub end_connector: String,
}

#[derive(Debug)]
pub struct SspSystem {
    pub name: String,
    pub components: Vec<SspComponent>,
    pub connections: Vec<SspConnection>,
    pub start_time: Option<f64>,
    pub stop_time: Option<f64>,
    /// The folder the components' sources are relative to (an extracted `.ssp` is removed on drop).
    pub root: PathBuf,
    _extracted: Option<TempDir>,
}

fn attrs(e: &BytesStart) -> Result<Vec<(String, String)>> {
    e.attributes()
        .map(|a| {
            let a = a.map_err(|err| fail!("bad attribute: {err}"))?;
            let k = a.key.local_name().as_ref().to_owned();
            let v = a.normalized_value(quick_xml::XmlVersion::default()).map_err(|err| fail!("bad attribute value: {err}"))?.into_owned();
            Ok((k, v))
        })
        .collect()
}

fn attr(a: &[(String, String)], key: &str) -> Option<String> {
    a.iter().find(|(k, _)| k == key).map(|(_, v)| v.clone())
}

/// Parameters of an SSV document (or the inline ParameterValues of an SSD), as (name, value text).
fn parameters(xml: &str, what: &str) -> Result<Vec<(String, String)>> {
    let mut reader = Reader::from_str(xml);
    let mut out = vec![];
    let mut current: Option<String> = None;
    loop {
        let event = reader.read_event().map_err(|e| fail!("{what}: malformed XML: {e}"))?;
        match &event {
            Event::Start(e) | Event::Empty(e) => {
                let name = e.local_name().as_ref().to_owned();
                let a = attrs(e)?;
                match name.as_str() {
                    "Parameter" => current = attr(&a, "name"),
                    "Real" | "Integer" | "Boolean" | "String" | "Enumeration" => {
                        if let (Some(p), Some(v)) = (current.take(), attr(&a, "value")) {
                            out.push((p, v));
                        }
                    }
                    _ => {}
                }
            }
            Event::Eof => break,
            _ => {}
        }
    }
    Ok(out)
}

impl SspSystem {
    /// The components as the master runs them: each FMU with its bound parameter values as start values.
    pub fn component_specs(&self) -> Vec<ComponentSpec> {
        self.components.iter().map(|c| ComponentSpec { name: c.name.clone(), fmu: c.source.clone(), values: c.parameters.clone() }).collect()
    }

    pub fn connection_specs(&self) -> Vec<ConnectionSpec> {
        self.connections
            .iter()
            .map(|c| ConnectionSpec { from: (c.start_element.clone(), c.start_connector.clone()), to: (c.end_element.clone(), c.end_connector.clone()) })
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
            let dir = TempDir::new("ssp")?;
            extract_zip(path, &dir.0)?;
            (dir.0.clone(), dir.0.join("SystemStructure.ssd"), Some(dir))
        };
        let xml = std::fs::read_to_string(&ssd).map_err(|_| fail!("{}: no SystemStructure.ssd", path.display()))?;
        let what = format!("{}: SystemStructure.ssd", path.display());
        let mut reader = Reader::from_str(&xml);
        let mut system = SspSystem { name: String::new(), components: vec![], connections: vec![], start_time: None, stop_time: None, root: root.clone(), _extracted: extracted };
        let mut in_component: Option<usize> = None;
        let mut inline_start: Option<usize> = None;
        loop {
            let before = reader.buffer_position() as usize;
            let event = reader.read_event().map_err(|e| fail!("{what}: malformed XML: {e}"))?;
            match &event {
                Event::Start(e) | Event::Empty(e) => {
                    let empty = matches!(event, Event::Empty(_));
                    let name = e.local_name().as_ref().to_owned();
                    let a = attrs(e)?;
                    match name.as_str() {
                        "SystemStructureDescription" => system.name = attr(&a, "name").unwrap_or_default(),
                        "DefaultExperiment" => {
                            let num = |k: &str| attr(&a, k).map(|v| v.parse::<f64>().map_err(|_| fail!("{what}: {k}=\"{v}\" is not a number"))).transpose();
                            system.start_time = num("startTime")?;
                            system.stop_time = num("stopTime")?;
                        }
                        "Component" => {
                            let cname = attr(&a, "name").ok_or_else(|| fail!("{what}: a Component has no name"))?;
                            let source = attr(&a, "source").ok_or_else(|| fail!("{what}: component {cname} has no source"))?;
                            let source = source.strip_prefix("file:").map(|s| s.trim_start_matches("//")).unwrap_or(&source).to_owned();
                            system.components.push(SspComponent { name: cname, source: root.join(source), parameters: vec![] });
                            if !empty {
                                in_component = Some(system.components.len() - 1);
                            }
                        }
                        "ParameterBinding" => {
                            if let (Some(c), Some(src)) = (in_component, attr(&a, "source")) {
                                let file = root.join(&src);
                                let text = std::fs::read_to_string(&file).context(|| format!("{what}: parameter file {src}"))?;
                                system.components[c].parameters.extend(parameters(&text, &src)?);
                            }
                        }
                        "ParameterValues" if !empty => inline_start = Some(before),
                        "Connection" => {
                            let get = |k: &str| attr(&a, k).ok_or_else(|| fail!("{what}: a Connection has no {k} (only connections between components are supported)"));
                            system.connections.push(SspConnection {
                                start_element: get("startElement")?,
                                start_connector: get("startConnector")?,
                                end_element: get("endElement")?,
                                end_connector: get("endConnector")?,
                            });
                        }
                        _ => {}
                    }
                }
                Event::End(e) => {
                    let name = e.local_name().as_ref().to_owned();
                    match name.as_str() {
                        "Component" => in_component = None,
                        "ParameterValues" => {
                            if let (Some(c), Some(start)) = (in_component, inline_start.take()) {
                                let end = reader.buffer_position() as usize;
                                system.components[c].parameters.extend(parameters(&xml[start..end], &what)?);
                            }
                        }
                        _ => {}
                    }
                }
                Event::Eof => break,
                _ => {}
            }
        }
        if system.components.is_empty() {
            return Err(fail!("{what}: the system has no components"));
        }
        Ok(system)
    }
}
