//! `cablesim info`: what an FMU or an SSP system offers, variable by variable, so that a user can write
//! `--set`, `--outputs`, `--connect` and study specs without opening modelDescription.xml.

use std::path::Path;

use crate::error::Result;
use crate::ssp::SspSystem;
use fmi_import::description::{ModelDescription, ScalarVariable};
use fmi_import::fmu::{read_description, read_description_as};

/// One component's description, as listed.
pub struct Listing {
    /// The component's name in the system (`None` for a lone FMU).
    pub component: Option<String>,
    pub shown: String,
    pub description: ModelDescription,
    /// The values the system binds to its variables (variable, value as the SSV writes it), which replace their
    /// start values in a run.
    pub bound: Vec<(String, String)>,
    /// Its own communication step in the system (`osp:StepSizeHint`).
    pub step: Option<f64>,
}

/// What an SSP system adds to its components: its experiment and its connections.
pub struct SystemListing {
    pub name: String,
    pub shown: String,
    pub start: Option<f64>,
    pub stop: Option<f64>,
    /// `osp:FixedStepAlgorithm baseStepSize`.
    pub base_step: Option<f64>,
    /// (from, to) as `component.connector`.
    pub connections: Vec<(String, String)>,
}

/// Whether `path` is an SSP system (an `.ssp`, an `.ssd`, or a folder with `SystemStructure.ssd`).
pub fn is_system(path: &Path) -> bool {
    path.extension().is_some_and(|e| e == "ssp" || e == "ssd") || path.join("SystemStructure.ssd").exists()
}

/// The descriptions of the FMU at `path`, or of every component of the system at `path` with the system's
/// experiment and connections.
pub fn listings(path: &Path) -> Result<(Vec<Listing>, Option<SystemListing>)> {
    if !is_system(path) {
        let description = read_description(path)?;
        let shown = path.display().to_string();
        return Ok((vec![Listing { component: None, shown, description, bound: vec![], step: None }], None));
    }
    let system = SspSystem::open(path)?;
    let components = system
        .components
        .iter()
        .zip(system.component_specs())
        .map(|(c, spec)| {
            let description = read_description_as(&spec.fmu, &spec.shown)?;
            let (bound, step) = (c.parameters.clone(), c.step_size_hint);
            Ok(Listing { component: Some(spec.name), shown: spec.shown, description, bound, step })
        })
        .collect::<Result<_>>()?;
    let end = |element: &str, connector: &str| format!("{element}.{connector}");
    let connections = system
        .connections
        .iter()
        .map(|c| (end(&c.start_element, &c.start_connector), end(&c.end_element, &c.end_connector)))
        .collect();
    let shown = system.path.display().to_string();
    let (start, stop, base_step) = (system.start_time, system.stop_time, system.base_step);
    Ok((components, Some(SystemListing { name: system.name, shown, start, stop, base_step, connections })))
}

/// The system's experiment and connections, after its components' tables.
pub fn system_table(s: &SystemListing) -> String {
    let said = |v: Option<f64>, unset: &str| v.map_or(unset.to_owned(), |v| format!("{v} s"));
    let mut text = format!(
        "system {} ({}): start {}, stop {}, base step {}\n",
        s.name,
        s.shown,
        said(s.start, "not given (the first FMU's, else 0)"),
        said(s.stop, "not given (the first FMU's)"),
        said(s.base_step, "not given (the first FMU's stepSize)"),
    );
    text += &format!("{} connections:\n", s.connections.len());
    let width = s.connections.iter().map(|(from, _)| from.chars().count()).max().unwrap_or(0);
    for (from, to) in &s.connections {
        text += &format!("  {from:<width$} -> {to}\n");
    }
    text
}

fn cells(v: &ScalarVariable, prefix: &str, bound: Option<&str>) -> [String; 7] {
    let ty = if v.enumeration { "Enumeration" } else { v.fmi3.map_or(v.var_type.name(), |e| e.ty.name()) };
    let ty = match &v.declared_type {
        Some(declared) if ty == "Enumeration" => format!("{ty} ({declared})"),
        _ => ty.to_owned(),
    };
    [
        format!("{prefix}{}", v.name),
        if v.structural { "structuralParameter" } else { v.causality.word() }.to_owned(),
        v.variability.word().to_owned(),
        ty,
        v.unit.clone().unwrap_or_default(),
        match (bound, &v.start) {
            (Some(value), Some(start)) => format!("{value} (bound; FMU: {start})"),
            (Some(value), None) => format!("{value} (bound)"),
            (None, start) => start.clone().unwrap_or_default(),
        },
        v.description.clone().unwrap_or_default(),
    ]
}

/// The listing as an aligned table, one variable a line, under a heading per component.
pub fn table(listings: &[Listing]) -> String {
    const HEAD: [&str; 7] = ["name", "causality", "variability", "type", "unit", "start", "description"];
    let mut text = String::new();
    for l in listings {
        let d = &l.description;
        let kinds = [
            d.co_simulation.as_ref().map(|_| "co-simulation"),
            d.model_exchange.as_ref().map(|_| "model exchange"),
            d.scheduled_execution.then_some("scheduled execution (which cablesim does not run)"),
        ];
        let kinds: Vec<&str> = kinds.into_iter().flatten().collect();
        let name = l.component.as_ref().map(|c| format!("component {c}: ")).unwrap_or_default();
        let step = l.step.map(|h| format!(", its own step {h} s")).unwrap_or_default();
        text += &format!(
            "{name}{} (FMI {}, {}; model {}, {} variables{step})\n",
            l.shown,
            d.fmi_version,
            kinds.join(" and "),
            d.model_name,
            d.variables.len()
        );
        let prefix = l.component.as_ref().map(|c| format!("{c}.")).unwrap_or_default();
        let bound =
            |v: &ScalarVariable| l.bound.iter().find(|(name, _)| *name == v.name).map(|(_, value)| value.as_str());
        let rows: Vec<[String; 7]> = d.variables.iter().map(|v| cells(v, &prefix, bound(v))).collect();
        let mut widths = HEAD.map(str::len);
        for r in &rows {
            for (w, c) in widths.iter_mut().zip(r) {
                *w = (*w).max(c.chars().count());
            }
        }
        let line = |r: &[String]| {
            let padded: Vec<String> = r.iter().zip(widths).map(|(c, w)| format!("{c:<w$}")).collect();
            padded.join("  ").trim_end().to_owned() + "\n"
        };
        text += &line(&HEAD.map(String::from));
        for r in &rows {
            text += &line(r);
        }
        text.push('\n');
    }
    text
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn enumerations_and_structural_parameters_are_shown_as_what_they_are() {
        let listing = |xml: &str| {
            let description = fmi_import::description::parse(xml).unwrap();
            table(&[Listing { component: None, shown: "m.fmu".into(), description, bound: vec![], step: None }])
        };
        let fmi2 = listing(
            r#"<fmiModelDescription fmiVersion="2.0" modelName="m" guid="{1}"><CoSimulation modelIdentifier="m"/>
  <TypeDefinitions><SimpleType name="Mode"><Enumeration><Item name="a" value="1"/></Enumeration></SimpleType></TypeDefinitions>
  <ModelVariables>
    <ScalarVariable name="mode" valueReference="1" causality="parameter" variability="fixed"><Enumeration declaredType="Mode" start="1"/></ScalarVariable>
    <ScalarVariable name="n" valueReference="2" causality="parameter" variability="fixed"><Integer start="3"/></ScalarVariable>
  </ModelVariables><ModelStructure/></fmiModelDescription>"#,
        );
        let line = |text: &str, name: &str| text.lines().find(|l| l.starts_with(name)).unwrap().to_owned();
        assert!(line(&fmi2, "mode ").contains("Enumeration (Mode)"), "{fmi2}");
        assert!(line(&fmi2, "n ").contains("Integer") && !line(&fmi2, "n ").contains("Enumeration"), "{fmi2}");
        let fmi3 = listing(
            r#"<fmiModelDescription fmiVersion="3.0" modelName="m" instantiationToken="{t}"><CoSimulation modelIdentifier="m"/>
  <ModelVariables>
    <UInt64 name="size" valueReference="1" causality="structuralParameter" variability="fixed" start="2"/>
    <Float64 name="u" valueReference="2" causality="input"><Dimension valueReference="1"/></Float64>
  </ModelVariables><ModelStructure/></fmiModelDescription>"#,
        );
        assert!(
            line(&fmi3, "size ").contains("structuralParameter") && line(&fmi3, "size ").contains("UInt64"),
            "{fmi3}"
        );
        assert!(line(&fmi3, "u[1] ").contains("input"), "{fmi3}");
    }
}
