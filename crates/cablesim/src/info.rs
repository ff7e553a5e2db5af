//! `cablesim info`: what an FMU or an SSP system offers, variable by variable, so that a user can write
//! `--set`, `--outputs`, `--connect` and study specs without opening modelDescription.xml.

use std::path::Path;

use crate::error::Result;
use crate::fmu::{read_description, read_description_as};
use crate::model_description::{ModelDescription, ScalarVariable};
use crate::ssp::SspSystem;

/// One component's description, as listed.
pub struct Listing {
    /// The component's name in the system (`None` for a lone FMU).
    pub component: Option<String>,
    pub shown: String,
    pub description: ModelDescription,
}

/// Whether `path` is an SSP system (an `.ssp`, an `.ssd`, or a folder with `SystemStructure.ssd`).
pub fn is_system(path: &Path) -> bool {
    path.extension().is_some_and(|e| e == "ssp" || e == "ssd") || path.join("SystemStructure.ssd").exists()
}

/// The descriptions of the FMU at `path`, or of every component of the system at `path`.
pub fn listings(path: &Path) -> Result<Vec<Listing>> {
    if !is_system(path) {
        let description = read_description(path)?;
        return Ok(vec![Listing { component: None, shown: path.display().to_string(), description }]);
    }
    let system = SspSystem::open(path)?;
    system
        .component_specs()
        .into_iter()
        .map(|c| {
            let description = read_description_as(&c.fmu, &c.shown)?;
            Ok(Listing { component: Some(c.name), shown: c.shown, description })
        })
        .collect()
}

fn cells(v: &ScalarVariable, prefix: &str) -> [String; 7] {
    [
        format!("{prefix}{}", v.name),
        v.causality.word().to_owned(),
        v.variability.word().to_owned(),
        v.fmi3.map_or(v.var_type.name(), |e| e.ty.name()).to_owned(),
        v.unit.clone().unwrap_or_default(),
        v.start.clone().unwrap_or_default(),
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
        text += &format!(
            "{name}{} (FMI {}, {}; model {}, {} variables)\n",
            l.shown,
            d.fmi_version,
            kinds.join(" and "),
            d.model_name,
            d.variables.len()
        );
        let prefix = l.component.as_ref().map(|c| format!("{c}.")).unwrap_or_default();
        let rows: Vec<[String; 7]> = d.variables.iter().map(|v| cells(v, &prefix)).collect();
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
