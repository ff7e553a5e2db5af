//! Studies: many runs of one SSP system from a spec ([`spec::StudySpec`]), with parameters varied over a grid
//! or drawn at random and named variants, spread over all cores (each FMU opened once per worker, each run a
//! fresh instance). Each run is measured ([`metrics`]), judged against the spec's pass criteria, and written
//! as a row of runs.csv with a summary and plots ([`output`], [`plots`]). Nothing here knows any model: what is
//! recorded, measured and passed is the spec's.
//!
//! A run's random values depend only on the seed and the run's grid point and sample (not on the variant, the
//! thread count or the order in which runs finish), so a spec and a seed give bit-identical results anywhere.

pub mod metrics;
pub mod output;
pub mod plots;
pub mod spec;
pub mod values;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::rc::Rc;
use std::sync::atomic::{AtomicU64, Ordering};

use rand::SeedableRng;

use crate::error::{spec_error, Error, Result};
use crate::interrupt;
use crate::names::select;
use crate::sinks::Sink;
use crate::ssp::SspSystem;
use crate::system::{open_fmus, ComponentSpec, ConnectionSpec, Outputs, RunReport, Schedule, System, SystemSpec};
use fmi_import::description::{ModelDescription, ScalarVariable, VarType};
use fmi_import::fmu::{read_description_as, Fmu};
use fmi_import::instance::parse_value;

use metrics::{Measure, Measured, Metric};
use spec::{CriterionSpec, PlotSpec, Reduction, StudySpec, VariantSpec};
use values::{splitmix, Values};

/// A parameter ready to use: its label in the outputs, where it goes, its nominal value and its values.
#[derive(Debug, Clone)]
pub struct Parameter {
    pub label: String,
    pub targets: Vec<(String, String)>,
    pub scale: f64,
    pub values: Values,
    /// An Integer variable: its grid values are whole numbers, set as such.
    pub integer: bool,
    /// The variable's unit (for the plots' axes), unless the values are relative.
    pub unit: Option<String>,
    pub log: bool,
}

/// A bound on a metric, checked.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Bound {
    Min(f64),
    Max(f64),
    Above(f64),
    Below(f64),
    /// The metric must not be measured.
    Never,
}

impl Bound {
    /// Whether a run's value meets the bound; a metric not measured meets only [`Bound::Never`].
    pub fn holds(self, value: Option<f64>) -> bool {
        match (self, value) {
            (Bound::Never, v) => v.is_none(),
            (_, None) => false,
            (Bound::Min(b), Some(v)) => v >= b,
            (Bound::Max(b), Some(v)) => v <= b,
            (Bound::Above(b), Some(v)) => v > b,
            (Bound::Below(b), Some(v)) => v < b,
        }
    }

    /// The bound as a value to draw on a plot.
    pub fn value(self) -> Option<f64> {
        match self {
            Bound::Min(b) | Bound::Max(b) | Bound::Above(b) | Bound::Below(b) => Some(b),
            Bound::Never => None,
        }
    }
}

#[derive(Debug, Clone)]
pub struct Criterion {
    /// Index into the plan's metrics.
    pub metric: usize,
    pub bound: Bound,
    pub source: Option<String>,
}

/// How a run ended: a stable word in runs.csv.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum RunStatus {
    /// It ran to the stop time.
    Ok,
    /// The spec's stop condition ended it (`stop_when`), or a component asked to end the simulation (its
    /// reason in the row).
    Stopped,
    /// A component discarded a step, which ended it.
    Discarded,
    /// An error ended it (its reason is in the row).
    Failed,
}

impl RunStatus {
    pub const ALL: [RunStatus; 4] = [RunStatus::Ok, RunStatus::Stopped, RunStatus::Discarded, RunStatus::Failed];

    pub fn word(self) -> &'static str {
        match self {
            RunStatus::Ok => "ok",
            RunStatus::Stopped => "stopped",
            RunStatus::Discarded => "discarded",
            RunStatus::Failed => "failed",
        }
    }
}

/// One finished run.
#[derive(Debug, Clone)]
pub struct RunRow {
    pub index: u64,
    pub variant: usize,
    pub values: Vec<f64>,
    /// What the run measured; `None` when it failed before measuring anything.
    pub measured: Option<Measured>,
    pub passes: bool,
    pub status: RunStatus,
    /// Why it was discarded or failed.
    pub reason: String,
}

impl RunRow {
    pub fn metric(&self, k: usize) -> Option<f64> {
        self.measured.as_ref().and_then(|m| m.values[k])
    }
}

/// A checked study: everything a run needs, nothing left to fail for a spec reason once runs start.
pub struct Plan {
    /// The spec file, as given.
    pub file: PathBuf,
    /// The system as the summary names it: its path, or that the spec writes it.
    pub system: String,
    pub spec: StudySpec,
    pub parameters: Vec<Parameter>,
    pub variants: Vec<VariantSpec>,
    pub grid_points: u64,
    pub samples: u64,
    pub metrics: Vec<Metric>,
    pub stop_when: Option<usize>,
    pub criteria: Vec<Criterion>,
    pub plots: Vec<PlotSpec>,
    /// The recorded variables, `component.variable`, in column order.
    pub recorded: Vec<String>,
    /// For each metric, the recorded columns it reads.
    metric_columns: Vec<Vec<usize>>,
    /// How the system is stepped (Gauss-Seidel unless the caller says otherwise).
    pub schedule: Schedule,
    components: Vec<ComponentSpec>,
    descriptions: Vec<ModelDescription>,
    connections: Vec<ConnectionSpec>,
    start: f64,
    pub stop: f64,
    step: f64,
    /// Kept open: an extracted `.ssp` holds the components' FMUs.
    _system: Option<SspSystem>,
}

/// A study's system, from wherever the spec gives it.
struct SystemSource {
    shown: String,
    components: Vec<ComponentSpec>,
    connections: Vec<ConnectionSpec>,
    /// The system's own start, stop and base step, where it has them (an SSP's DefaultExperiment).
    experiment: (Option<f64>, Option<f64>, Option<f64>),
    ssp: Option<SspSystem>,
}

/// `n thing` or `n things`.
fn plural(n: usize, thing: &str) -> String {
    if n == 1 {
        format!("1 {thing}")
    } else {
        format!("{n} {thing}s")
    }
}

/// The value text of a TOML value for `var` (checked against the variable's type).
fn value_text(var: &ScalarVariable, value: &toml::Value, field: &str) -> Result<String> {
    let text = toml_text(value, field)?;
    parse_value(var, &text).map_err(|e| spec_error!(field, "{e}"))?;
    Ok(text)
}

/// A scalar TOML value as the text cablesim sets variables from.
fn toml_text(value: &toml::Value, field: &str) -> Result<String> {
    Ok(match value {
        toml::Value::String(s) => s.clone(),
        toml::Value::Integer(i) => i.to_string(),
        toml::Value::Float(f) => format!("{f:?}"),
        toml::Value::Boolean(b) => b.to_string(),
        other => return Err(spec_error!(field, "{other:?} is not a number, a Boolean or a string")),
    })
}

/// The system's components and their descriptions, for checking names against.
struct Components {
    names: Vec<String>,
    descriptions: Vec<ModelDescription>,
}

impl Components {
    fn as_pairs(&self) -> Vec<(&str, &ModelDescription)> {
        self.names.iter().map(String::as_str).zip(&self.descriptions).collect()
    }

    /// The one variable `text` (`component.variable`) names.
    fn variable(&self, text: &str, field: &str) -> Result<(usize, ScalarVariable)> {
        let mut found = select(text, &self.as_pairs()).map_err(|e| spec_error!(field, "{e}"))?;
        if found.len() != 1 {
            return Err(spec_error!(field, "\"{text}\" names {} variables; name one", found.len()));
        }
        Ok(found.remove(0))
    }

    /// Every variable `text` names, as `component.variable`.
    fn expand(&self, text: &str, field: &str) -> Result<Vec<(String, ScalarVariable)>> {
        let found = select(text, &self.as_pairs()).map_err(|e| spec_error!(field, "{e}"))?;
        Ok(found.into_iter().map(|(i, v)| (format!("{}.{}", self.names[i], v.name), v)).collect())
    }
}

impl Plan {
    /// Reads and checks a spec file and what it includes; `system` (if given) replaces the spec's system. Every
    /// error names the file and the field, before any run starts.
    pub fn from_file(path: &Path, system: Option<&Path>) -> Result<Plan> {
        let mut spec = StudySpec::from_file(path)?;
        if let Some(s) = system {
            spec.system = Some(s.to_path_buf());
            spec.components.clear();
            spec.connections.clear();
        }
        Plan::new(spec, path).map_err(|e| e.in_spec(path))
    }

    pub fn new(spec: StudySpec, file: &Path) -> Result<Plan> {
        let source = Self::system(&spec)?;
        let mut components = source.components;
        Self::model_exchange(&spec, &mut components)?;
        let known = Components {
            names: components.iter().map(|c| c.name.clone()).collect(),
            descriptions: components
                .iter()
                .map(|c| Ok(read_description_as(&c.fmu, &c.shown)?))
                .collect::<Result<_>>()?,
        };
        let (start, stop, step) = Self::times(&spec, source.experiment, &known)?;
        Self::check_fixed(&known, &spec.fixed, "fixed")?;
        let variants = if spec.variants.is_empty() {
            vec![VariantSpec { name: "nominal".into(), fixed: BTreeMap::new() }]
        } else {
            spec.variants.clone()
        };
        for (k, v) in variants.iter().enumerate() {
            if let Some(j) = variants[..k].iter().position(|w| w.name == v.name) {
                return Err(spec_error!(
                    format!("variant[{k}] ({})", v.name),
                    "the name is variant[{j}]'s already: the runs of both would carry one label"
                ));
            }
            Self::check_fixed(&known, &v.fixed, &format!("variant[{k}] ({}).fixed", v.name))?;
        }
        let parameters = Self::parameters(&spec, &known)?;
        Self::check_varied_once(&spec, &variants, &known, &parameters)?;
        let (metrics, mut recorded) = Self::metrics(&spec, &known, start, stop)?;
        for (k, r) in spec.record.iter().enumerate() {
            for (name, _) in known.expand(r, &format!("record[{k}]"))? {
                if !recorded.contains(&name) {
                    recorded.push(name);
                }
            }
        }
        // The explicitly recorded columns first, in the order given, then what only the metrics read.
        recorded.sort_by_key(|n| spec.record.iter().position(|r| crate::names::matches(r, n)).unwrap_or(usize::MAX));
        let stop_when = Self::stop_when(&spec, &metrics)?;
        let criteria = Self::criteria(&spec.pass, &metrics)?;
        let plots = Self::plots(&spec, &metrics, &parameters)?;
        let random = parameters.iter().any(|p| p.values.grid().is_none());
        let samples = match (random, spec.samples) {
            (true, None) => return Err(spec_error!("samples", "is missing: a parameter is drawn at random")),
            (_, Some(0)) => return Err(spec_error!("samples", "is 0: no runs")),
            (false, Some(n)) if n > 1 => {
                return Err(spec_error!(
                    "samples",
                    "is {n}, but no parameter is drawn at random: the runs would be equal"
                ))
            }
            (_, Some(n)) => n,
            (false, None) => 1,
        };
        let grid_points = parameters
            .iter()
            .map(|p| p.values.grid().map_or(1, |v| v.len() as u64))
            .try_fold(1u64, |a, b| a.checked_mul(b))
            .ok_or_else(|| spec_error!("parameter", "the grids multiply to more than 2^64 points"))?;
        if (variants.len() as u64).checked_mul(grid_points).and_then(|r| r.checked_mul(samples)).is_none() {
            return Err(spec_error!(
                "samples",
                "{} variants x {grid_points} grid points x {samples} samples is more than 2^64 runs",
                variants.len()
            ));
        }
        let connections = source.connections;
        Self::check_connections(&known, &connections)?;
        let metric_columns = metrics
            .iter()
            .map(|m| m.variables.iter().map(|v| recorded.iter().position(|r| r == v).expect("recorded")).collect())
            .collect();
        Ok(Plan {
            file: file.to_path_buf(),
            system: source.shown,
            spec,
            parameters,
            variants,
            grid_points,
            samples,
            metrics,
            stop_when,
            criteria,
            plots,
            recorded,
            metric_columns,
            schedule: Schedule::GaussSeidel,
            components,
            descriptions: known.descriptions,
            connections,
            start,
            stop,
            step,
            _system: source.ssp,
        })
    }

    /// Each connection's ends name variables of their components, an output and an input: refused here, before
    /// any run, rather than in every run.
    fn check_connections(known: &Components, connections: &[ConnectionSpec]) -> Result<()> {
        for c in connections {
            use fmi_import::description::Causality;
            for ((component, variable), causality) in [(&c.from, Causality::Output), (&c.to, Causality::Input)] {
                let field = || format!("{} ({c})", c.origin);
                let k = known.names.iter().position(|n| n == component).ok_or_else(|| {
                    let hint = crate::names::did_you_mean(component, known.names.iter().map(String::as_str));
                    spec_error!(field(), "no component is named {component}{hint}")
                })?;
                let d = &known.descriptions[k];
                let v = d.elements(variable).and_then(|e| e.first()).ok_or_else(|| {
                    let hint = crate::names::did_you_mean(variable, d.variables.iter().map(|v| v.name.as_str()));
                    spec_error!(field(), "{component} has no variable {variable}{hint}")
                })?;
                if v.causality != causality {
                    return Err(spec_error!(
                        field(),
                        "{component}.{variable} is not an {} (causality {})",
                        causality.word(),
                        v.causality.word()
                    ));
                }
            }
        }
        Ok(())
    }

    /// The spec's system: an SSP, one FMU, or the components and connections the spec writes; each is checked
    /// (names, connections' ends) before any run.
    fn system(spec: &StudySpec) -> Result<SystemSource> {
        let missing = "is missing: name the system (an SSP or an FMU, relative to the spec), give --system, or write [[component]]s";
        match (&spec.system, spec.components.is_empty()) {
            (Some(_), false) => {
                Err(spec_error!("component", "and system are both given: a study runs one system; give one of them"))
            }
            (None, true) if spec.connections.is_empty() => Err(spec_error!("system", "{missing}")),
            (None, true) => Err(spec_error!("connection", "is given, but no [[component]] to connect")),
            (Some(path), true) if crate::info::is_system(path) => {
                let system = SspSystem::open(path).map_err(|e| spec_error!("system", "{e}"))?;
                if !spec.connections.is_empty() {
                    return Err(spec_error!("connection", "is given beside an SSP system, which has its own"));
                }
                let experiment = (system.start_time, system.stop_time, system.base_step);
                Ok(SystemSource {
                    shown: path.display().to_string(),
                    components: system.component_specs(),
                    connections: system.connection_specs(),
                    experiment,
                    ssp: Some(system),
                })
            }
            (Some(path), true) => {
                if !spec.connections.is_empty() {
                    return Err(spec_error!("connection", "is given, but the system is one FMU"));
                }
                let name = crate::cli::component_name(path).map_err(|e| spec_error!("system", "{e}"))?;
                Ok(SystemSource {
                    shown: path.display().to_string(),
                    components: vec![ComponentSpec::new(&name, path)],
                    connections: vec![],
                    experiment: (None, None, None),
                    ssp: None,
                })
            }
            (None, false) => {
                let mut components: Vec<ComponentSpec> = vec![];
                for (k, c) in spec.components.iter().enumerate() {
                    let field = format!("component[{k}] ({})", c.name);
                    crate::cli::check_component_name(&c.name, &c.fmu.display().to_string())
                        .map_err(|e| spec_error!(field.clone(), "{e}"))?;
                    if let Some(j) = components.iter().position(|d| d.name == c.name) {
                        return Err(spec_error!(field, "the name is component[{j}]'s already"));
                    }
                    components.push(ComponentSpec::new(&c.name, &c.fmu));
                }
                let names: Vec<&str> = components.iter().map(|c| c.name.as_str()).collect();
                let mut connections = vec![];
                for (k, c) in spec.connections.iter().enumerate() {
                    let end = |text: &str, side: &str| match crate::names::split_qualified(text, names.iter().copied())
                    {
                        Some((component, variable)) => Ok((component.to_owned(), variable.to_owned())),
                        None => {
                            let first = text.split('.').next().unwrap_or(text);
                            let hint = crate::names::did_you_mean(first, names.iter().copied());
                            Err(spec_error!(
                                format!("connection[{k}].{side}"),
                                "\"{text}\" names no component{hint}: write component.variable"
                            ))
                        }
                    };
                    let (from, to) = (end(&c.from, "from")?, end(&c.to, "to")?);
                    connections.push(ConnectionSpec::new(
                        (&from.0, &from.1),
                        (&to.0, &to.1),
                        &format!("connection[{k}]"),
                    ));
                }
                Ok(SystemSource {
                    shown: "the spec's [[component]]s".into(),
                    components,
                    connections,
                    experiment: (None, None, None),
                    ssp: None,
                })
            }
        }
    }

    /// Marks the components `model_exchange` names (each name or pattern must match one) and checks `tolerance`.
    fn model_exchange(spec: &StudySpec, components: &mut [ComponentSpec]) -> Result<()> {
        let names: Vec<String> = components.iter().map(|c| c.name.clone()).collect();
        let names: Vec<&str> = names.iter().map(String::as_str).collect();
        for (k, pattern) in spec.model_exchange.iter().enumerate() {
            let found = crate::names::matching_components(pattern, &names)
                .map_err(|why| spec_error!(format!("model_exchange[{k}]"), "{why}"))?;
            for c in found {
                components[c].interface = fmi_import::instance::Interface::ModelExchange;
            }
        }
        if let Some(t) = spec.tolerance {
            if !(t > 0.0 && t < 1.0) {
                return Err(spec_error!("tolerance", "must be in (0, 1), got {t}"));
            }
        }
        Ok(())
    }

    /// Start, stop and base step: the spec's, else the system's, else its first FMU's default experiment.
    fn times(
        spec: &StudySpec,
        (system_start, system_stop, base_step): (Option<f64>, Option<f64>, Option<f64>),
        known: &Components,
    ) -> Result<(f64, f64, f64)> {
        let experiment = &known.descriptions[0].default_experiment;
        let start = spec.start.or(system_start).or(experiment.start_time).unwrap_or(0.0);
        let stop = spec.stop.or(system_stop).or(experiment.stop_time).ok_or_else(|| {
            spec_error!("stop", "is missing, and neither the system nor its first FMU gives a stop time")
        })?;
        let step =
            spec.step.or(base_step).or(experiment.step_size).ok_or_else(|| {
                spec_error!("step", "is missing, and neither the system nor its first FMU gives a step")
            })?;
        for (field, v) in [("start", start), ("stop", stop)] {
            if !v.is_finite() {
                return Err(spec_error!(field, "{v} is not a finite time"));
            }
        }
        if !(stop > start) {
            return Err(spec_error!("stop", "{stop} must be after the start time {start}"));
        }
        if !(step > 0.0 && step.is_finite()) {
            return Err(spec_error!("step", "{step} must be > 0 and finite"));
        }
        Ok((start, stop, step))
    }

    fn check_fixed(known: &Components, fixed: &BTreeMap<String, toml::Value>, at: &str) -> Result<()> {
        for (name, value) in fixed {
            let field = format!("{at}.\"{name}\"");
            let (_, var) = known.variable(name, &field)?;
            value_text(&var, value, &field)?;
        }
        Ok(())
    }

    /// Refuses a variable that two parameters vary, or that a parameter varies and a `fixed` table (the spec's or
    /// a variant's) also sets: only one value would be applied, while runs.csv would show both.
    fn check_varied_once(
        spec: &StudySpec,
        variants: &[VariantSpec],
        known: &Components,
        parameters: &[Parameter],
    ) -> Result<()> {
        let at = |k: usize| format!("parameter[{k}] ({})", spec.parameters[k].name);
        // Every fixed value's variable, once: (component, variable) and the field that fixes it.
        let tables = std::iter::once(("fixed".to_owned(), &spec.fixed))
            .chain(variants.iter().enumerate().map(|(j, v)| (format!("variant[{j}] ({}).fixed", v.name), &v.fixed)));
        let mut fixed: Vec<((String, String), String)> = vec![];
        for (table, values) in tables {
            for name in values.keys() {
                let field = format!("{table}.\"{name}\"");
                let (i, var) = known.variable(name, &field)?;
                fixed.push(((known.names[i].clone(), var.name.clone()), field));
            }
        }
        for (k, p) in parameters.iter().enumerate() {
            for target in &p.targets {
                let shown = format!("{}.{}", target.0, target.1);
                if let Some(j) = parameters[..k].iter().position(|q| q.targets.contains(target)) {
                    return Err(spec_error!(at(k), "{shown} is varied by {} already", at(j)));
                }
                if let Some((_, field)) = fixed.iter().find(|(variable, _)| variable == target) {
                    return Err(spec_error!(at(k), "{shown} is also fixed in {field}: vary it or fix it, not both"));
                }
            }
        }
        Ok(())
    }

    fn parameters(spec: &StudySpec, known: &Components) -> Result<Vec<Parameter>> {
        let mut parameters = vec![];
        for (k, p) in spec.parameters.iter().enumerate() {
            let at = format!("parameter[{k}] ({})", p.name);
            let values = Values::of(p, &at)?;
            // `components` with a variable's name, or `component.variable` alone.
            let targets: Vec<String> = if p.components.is_empty() {
                vec![p.name.clone()]
            } else {
                p.components.iter().map(|c| format!("{c}.{}", p.name)).collect()
            };
            // A pattern (`body.k[*]`) varies every variable it matches, together.
            let mut expanded: Vec<(usize, ScalarVariable)> = vec![];
            for target in &targets {
                if target.contains(['*', '?']) {
                    for (name, _) in known.expand(target, &at)? {
                        expanded.push(known.variable(&name, &at)?);
                    }
                } else {
                    expanded.push(known.variable(target, &at)?);
                }
            }
            let (mut scale, mut integer, mut unit, mut resolved) = (None::<f64>, false, None, vec![]);
            for (i, var) in &expanded {
                let (i, var) = (*i, var);
                let target = &format!("{}.{}", known.names[i], var.name);
                match var.var_type {
                    VarType::Real => {}
                    VarType::Integer => {
                        integer = true;
                        let whole = values
                            .grid()
                            .is_some_and(|v| v.iter().all(|x| x.fract() == 0.0 && x.abs() <= i32::MAX as f64));
                        if !whole || p.relative {
                            return Err(spec_error!(
                                at,
                                "{target} is Integer: give it a grid of whole numbers (not relative, not drawn at random)"
                            ));
                        }
                    }
                    other => {
                        return Err(spec_error!(
                            at,
                            "{target} is {}; only Real and Integer parameters can be varied",
                            other.name()
                        ))
                    }
                }
                if p.relative {
                    let nominal: f64 = var
                        .start
                        .as_deref()
                        .and_then(|s| s.trim().parse().ok())
                        .ok_or_else(|| spec_error!(at, "{target} has no nominal start value to be relative to"))?;
                    if nominal == 0.0 {
                        return Err(spec_error!(
                            at,
                            "{target}'s start value is 0: relative values would all be 0; give absolute values"
                        ));
                    }
                    // One value goes to every target: relative to one nominal, so they must share it.
                    if let Some(first) = scale.filter(|&first| first != nominal) {
                        return Err(spec_error!(
                            at,
                            "relative values need one nominal start value, but {target} starts at {nominal} and {} at {first}: give absolute values",
                            resolved.first().map(|(c, v): &(String, String)| format!("{c}.{v}")).unwrap_or_default()
                        ));
                    }
                    scale = Some(nominal);
                } else {
                    unit = unit.or(var.unit.clone());
                }
                resolved.push((known.names[i].clone(), var.name.clone()));
            }
            let label =
                if p.components.is_empty() { p.name.clone() } else { format!("{}.{}", p.components.join("+"), p.name) };
            let scale = scale.unwrap_or(1.0);
            parameters.push(Parameter { label, targets: resolved, scale, values, integer, unit, log: p.log });
        }
        Ok(parameters)
    }

    /// The metrics, checked, and the variables they read (the first recorded columns).
    fn metrics(spec: &StudySpec, known: &Components, start: f64, stop: f64) -> Result<(Vec<Metric>, Vec<String>)> {
        let mut metrics: Vec<Metric> = vec![];
        let mut recorded: Vec<String> = vec![];
        for (k, m) in spec.metrics.iter().enumerate() {
            let at = format!("metric[{k}] ({})", m.name);
            if metrics.iter().any(|other| other.name == m.name) || ["index", "variant"].contains(&m.name.as_str()) {
                return Err(spec_error!(at, "the name {} is taken", m.name));
            }
            if m.reduce.is_linear() {
                metrics.push(Self::linear_metric(spec, m, &at)?);
                continue;
            }
            if m.variables.is_empty() {
                return Err(spec_error!(format!("{at}.variables"), "is empty"));
            }
            let mut variables = vec![];
            let mut units = vec![];
            for (j, v) in m.variables.iter().enumerate() {
                for (name, var) in known.expand(v, &format!("{at}.variables[{j}]"))? {
                    units.push(var.unit.clone());
                    if !recorded.contains(&name) {
                        recorded.push(name.clone());
                    }
                    variables.push(name);
                }
            }
            match (m.reduce, m.bound) {
                (Reduction::FirstTimePast, None) => {
                    return Err(spec_error!(at, "first_time_past needs a bound (|value| > bound)"))
                }
                (Reduction::FirstTimePast, Some(b)) if !(b >= 0.0 && b.is_finite()) => {
                    return Err(spec_error!(format!("{at}.bound"), "{b} must be a finite number >= 0"))
                }
                (Reduction::FirstTimePast, _) => {}
                (r, Some(_)) => {
                    return Err(spec_error!(format!("{at}.bound"), "is only for first_time_past, not {}", r.word()))
                }
                (Reduction::Final, None) if variables.len() > 1 => {
                    return Err(spec_error!(at, "final takes one variable, not {}", variables.len()))
                }
                (_, None) => {}
            }
            Self::check_window(&at, m.after, m.before, start, stop)?;
            let unit = match (&m.unit, m.reduce) {
                (Some(u), _) => u.clone(),
                (None, Reduction::FirstTimePast) => "s".into(),
                (None, _) => {
                    let first = units.first().cloned().flatten();
                    if units.iter().any(|u| *u != first) {
                        return Err(spec_error!(at, "its variables have different units; give the metric a unit"));
                    }
                    first.unwrap_or_default()
                }
            };
            metrics.push(Metric {
                name: m.name.clone(),
                reduce: m.reduce,
                variables,
                bound: m.bound,
                after: m.after,
                before: m.before,
                unit,
                description: m.description.clone(),
            });
        }
        Ok((metrics, recorded))
    }

    /// A metric of the linearization: it reads no variables and has no window or bound.
    fn linear_metric(spec: &StudySpec, m: &spec::MetricSpec, at: &str) -> Result<Metric> {
        let word = m.reduce.word();
        if !m.variables.is_empty() {
            return Err(spec_error!(
                format!("{at}.variables"),
                "{word} reads no variables: it is the linearized loop's"
            ));
        }
        if m.bound.is_some() || m.after.is_some() || m.before.is_some() {
            return Err(spec_error!(at, "{word} takes no bound, after or before (the operating point is [linear] at)"));
        }
        let sampled = spec.linear.as_ref().is_some_and(|l| !l.sampled.is_empty());
        let unit = match m.reduce {
            Reduction::LinearAbscissa if !sampled => "1/s",
            _ => "",
        };
        Ok(Metric {
            name: m.name.clone(),
            reduce: m.reduce,
            variables: vec![],
            bound: None,
            after: None,
            before: None,
            unit: m.unit.clone().unwrap_or_else(|| unit.into()),
            description: m.description.clone(),
        })
    }

    /// A window must lie within the run: a metric over times the run never reaches would always be empty.
    fn check_window(at: &str, after: Option<f64>, before: Option<f64>, start: f64, stop: f64) -> Result<()> {
        if let Some(a) = after {
            if !(a.is_finite() && a < stop) {
                return Err(spec_error!(
                    format!("{at}.after"),
                    "{a} is not before the stop time {stop}: the window is outside the run"
                ));
            }
        }
        if let Some(b) = before {
            if !(b.is_finite() && b >= start) {
                return Err(spec_error!(
                    format!("{at}.before"),
                    "{b} is before the start time {start}: the window is outside the run"
                ));
            }
        }
        if let (Some(a), Some(b)) = (after, before) {
            if !(a <= b) {
                return Err(spec_error!(at, "after = {a} is later than before = {b}: the window is empty"));
            }
        }
        Ok(())
    }

    fn metric_index(metrics: &[Metric], name: &str, field: &str) -> Result<usize> {
        metrics.iter().position(|m| m.name == name).ok_or_else(|| {
            spec_error!(
                field,
                "\"{name}\" is no metric of the spec{}",
                crate::names::did_you_mean(name, metrics.iter().map(|m| m.name.as_str()))
            )
        })
    }

    fn stop_when(spec: &StudySpec, metrics: &[Metric]) -> Result<Option<usize>> {
        let Some(name) = &spec.stop_when else { return Ok(None) };
        let k = Self::metric_index(metrics, name, "stop_when")?;
        if metrics[k].reduce != Reduction::FirstTimePast {
            return Err(spec_error!(
                "stop_when",
                "{name} is a {} metric; a run can stop on first_time_past only",
                metrics[k].reduce.word()
            ));
        }
        Ok(Some(k))
    }

    fn criteria(pass: &[CriterionSpec], metrics: &[Metric]) -> Result<Vec<Criterion>> {
        let mut criteria = vec![];
        for (k, c) in pass.iter().enumerate() {
            let at = format!("pass[{k}] ({})", c.metric);
            let metric = Self::metric_index(metrics, &c.metric, &format!("pass[{k}].metric"))?;
            let given: Vec<Bound> =
                [c.min.map(Bound::Min), c.max.map(Bound::Max), c.above.map(Bound::Above), c.below.map(Bound::Below)]
                    .into_iter()
                    .flatten()
                    .chain(c.never.then_some(Bound::Never))
                    .collect();
            if given.is_empty() {
                return Err(spec_error!(at, "give a bound: min, max, above, below or never = true"));
            }
            for bound in given {
                if bound.value().is_some_and(|b| !b.is_finite()) {
                    return Err(spec_error!(at, "a bound must be a finite number"));
                }
                criteria.push(Criterion { metric, bound, source: c.source.clone() });
            }
        }
        Ok(criteria)
    }

    fn plots(spec: &StudySpec, metrics: &[Metric], parameters: &[Parameter]) -> Result<Vec<PlotSpec>> {
        let grids = parameters.iter().filter(|p| p.values.grid().is_some()).count();
        let random = grids < parameters.len();
        for (k, p) in spec.plots.iter().enumerate() {
            let at = format!("plot[{k}] ({:?} of {})", p.kind, p.metric);
            Self::metric_index(metrics, &p.metric, &format!("plot[{k}].metric"))?;
            let fits = match p.kind {
                spec::PlotKind::Heatmap => grids == 2,
                spec::PlotKind::Line => grids == 1,
                spec::PlotKind::Histogram => random,
            };
            if let Some(name) = &p.linear_boundary {
                let field = format!("plot[{k}].linear_boundary");
                let m = Self::metric_index(metrics, name, &field)?;
                if metrics[m].reduce != Reduction::LinearAbscissa || p.kind != spec::PlotKind::Heatmap {
                    return Err(spec_error!(
                        field,
                        "outlines a linear_abscissa metric on a heatmap; {name} is {}",
                        metrics[m].reduce.word()
                    ));
                }
            }
            if !fits {
                let random = parameters.len() - grids;
                let (g, r) = (plural(grids, "grid parameter"), plural(random, "random one"));
                return Err(spec_error!(
                    at,
                    "does not fit this study ({g}, {r}): a heatmap needs exactly two grid parameters, a line one (either with random draws at each grid point, shown as their median), a histogram random draws"
                ));
            }
        }
        Ok(spec.plots.clone())
    }

    /// A Real variable's value in every run before the study's own settings: the system's parameter binding,
    /// else the FMU's start value.
    pub fn start_value(&self, component: &str, variable: &str) -> Option<f64> {
        let k = self.components.iter().position(|c| c.name == component)?;
        let bound = self.components[k].values.iter().rev().find(|s| s.variable == variable).map(|s| s.value.clone());
        let text = bound.or_else(|| self.descriptions[k].variable(variable)?.start.clone())?;
        text.trim().parse().ok()
    }

    pub fn runs(&self) -> u64 {
        self.variants.len() as u64 * self.grid_points * self.samples
    }

    /// Each grid parameter's values, by parameter index (`None` for a random one).
    pub fn grid_sizes(&self) -> Vec<u64> {
        self.parameters.iter().map(|p| p.values.grid().map_or(1, |v| v.len() as u64)).collect()
    }

    /// The variant and the varied values of run `index`: grid points in order (the first parameter slowest),
    /// then the draws.
    pub fn values(&self, index: u64) -> (usize, Vec<f64>) {
        let per_variant = self.grid_points * self.samples;
        let (variant, rest) = ((index / per_variant) as usize, index % per_variant);
        let mut point = rest / self.samples;
        // The draws depend on the grid point and the sample, not on the variant, so every variant sees the same draws.
        let seed = self.spec.seed.unwrap_or(0);
        let mut rng = rand::rngs::StdRng::seed_from_u64(splitmix(seed ^ splitmix(rest.wrapping_add(1))));
        let sizes = self.grid_sizes();
        let mut digits = vec![0u64; sizes.len()];
        for k in (0..sizes.len()).rev() {
            digits[k] = point % sizes[k];
            point /= sizes[k];
        }
        let values = self.parameters.iter().zip(&digits).map(|(p, &d)| p.values.pick(d, &mut rng) * p.scale).collect();
        (variant, values)
    }

    /// The system spec of one run: the variant's and the parameters' values set, the recorded columns named.
    pub fn system_spec(&self, variant: usize, values: &[f64]) -> Result<SystemSpec> {
        let mut components = self.components.clone();
        let mut set = |component: &str, variable: &str, text: String, origin: &str| {
            if let Some(c) = components.iter_mut().find(|c| c.name == component) {
                c.set(variable, &text, origin);
            }
        };
        let fixed = self
            .spec
            .fixed
            .iter()
            .map(|f| ("fixed", f))
            .chain(self.variants[variant].fixed.iter().map(|f| ("variant", f)));
        for (at, (name, value)) in fixed {
            let (c, v) = crate::names::split_qualified(name, self.components.iter().map(|c| c.name.as_str()))
                .expect("checked by Plan::new");
            set(c, v, toml_text(value, name)?, &format!("{}: {at}.\"{name}\"", self.file.display()));
        }
        for (p, &x) in self.parameters.iter().zip(values) {
            for (c, v) in &p.targets {
                let text = if p.integer { format!("{}", x as i64) } else { format!("{x:?}") };
                set(c, v, text, &format!("{}: parameter {}", self.file.display(), p.label));
            }
        }
        Ok(SystemSpec {
            components,
            connections: self.connections.clone(),
            start: self.start,
            stop: self.stop,
            step: self.step,
            schedule: self.schedule,
            outputs: Some(Outputs { names: self.recorded.clone(), origin: format!("{}: record", self.file.display()) }),
            tolerance: self.spec.tolerance,
            solver: self.spec.solver.unwrap_or_default(),
            ..SystemSpec::default()
        })
    }

    /// Runs run `index` on `fmus` (opened from [`Plan::system_spec`]'s components), its rows going to `sink` too;
    /// returns the report and what was measured.
    pub fn run_into(&self, fmus: &[Rc<Fmu>], index: u64, sink: &mut impl Sink) -> Result<(RunReport, Measured)> {
        let (variant, values) = self.values(index);
        self.run_with(fmus, variant, &values, sink)
    }

    /// [`Plan::run_into`] for a run whose variant and values are known.
    fn run_with(
        &self,
        fmus: &[Rc<Fmu>],
        variant: usize,
        values: &[f64],
        sink: &mut impl Sink,
    ) -> Result<(RunReport, Measured)> {
        let spec = self.system_spec(variant, values)?;
        let linear = match self.metrics.iter().any(|m| m.reduce.is_linear()) {
            true => Some(self.linearization(spec.clone(), fmus)?),
            false => None,
        };
        // A study of linear metrics alone runs nothing but the linearizations.
        let simulated = self.stop_when.is_some() || self.metrics.iter().any(|m| !m.reduce.is_linear());
        let (report, mut measured) = if simulated {
            let mut system = System::with_fmus(spec, fmus)?;
            let mut both = (Measure::new(&self.metrics, &self.metric_columns, self.stop_when), sink);
            let report = system.run(&mut both, &mut |_| {})?;
            (report, both.0.finish())
        } else {
            let at = self.spec.linear.as_ref().and_then(|l| l.at).unwrap_or(self.start);
            let report = RunReport { complete: true, end_time: at, ..RunReport::default() };
            (report, Measured { values: vec![None; self.metrics.len()], end_time: at, stopped_at: None })
        };
        if let Some(l) = &linear {
            for (m, value) in self.metrics.iter().zip(&mut measured.values) {
                *value = match m.reduce {
                    Reduction::LinearAbscissa => Some(l.verdict.abscissa),
                    Reduction::LinearDamping => l.modes.iter().map(|m| m.damping).reduce(f64::min),
                    _ => *value,
                };
            }
        }
        Ok((report, measured))
    }

    /// This run's system linearized as `[linear]` says.
    fn linearization(&self, spec: SystemSpec, fmus: &[Rc<Fmu>]) -> Result<crate::linear::Linearization> {
        let linear = self.spec.linear.clone().unwrap_or_default();
        let options = crate::linear::LinearizeOptions { at: linear.at, sampled: linear.sampled, ..Default::default() };
        crate::linear::linearize_spec(spec, fmus, &options)
            .map_err(|e| e.within(format!("{}: the linearization of the linear metrics", self.file.display())))
    }

    /// Whether a run that ended so, having measured `measured`, passes.
    pub fn passes(&self, status: RunStatus, measured: &Measured) -> bool {
        status == RunStatus::Ok && self.criteria.iter().all(|c| c.bound.holds(measured.values[c.metric]))
    }

    /// Runs run `index` on a worker's FMUs (opened on its first run); `None` when interrupted.
    fn run_one(&self, worker: &mut Option<Vec<Rc<Fmu>>>, index: u64) -> Option<RunRow> {
        let (variant, values) = self.values(index);
        let outcome = (|| {
            if worker.is_none() {
                *worker = Some(open_fmus(&self.system_spec(variant, &values)?)?);
            }
            self.run_with(worker.as_ref().expect("opened above"), variant, &values, &mut ())
        })();
        let mut row = RunRow {
            index,
            variant,
            values,
            measured: None,
            passes: false,
            status: RunStatus::Ok,
            reason: String::new(),
        };
        match outcome {
            Ok((report, measured)) => {
                row.status = match (report.discarded.first(), &report.ended_by, measured.stopped_at) {
                    (Some(d), _, _) => {
                        row.reason = d.to_string();
                        RunStatus::Discarded
                    }
                    (None, Some(end), _) => {
                        row.reason = end.to_string();
                        RunStatus::Stopped
                    }
                    (None, None, Some(_)) => RunStatus::Stopped,
                    (None, None, None) => RunStatus::Ok,
                };
                row.passes = self.passes(row.status, &measured);
                row.measured = Some(measured);
            }
            Err(e) if e.is_interrupted() => return None,
            Err(e) => {
                row.status = RunStatus::Failed;
                row.reason = failure_reason(&e);
            }
        }
        Some(row)
    }

    /// Runs `range` of the plan's runs on `threads` threads (0: all cores); returns the finished rows in index
    /// order (fewer than asked if interrupted). `progress` is called with the number of finished runs.
    pub fn execute(
        &self,
        range: std::ops::Range<u64>,
        threads: usize,
        progress: &(dyn Fn(u64) + Sync),
    ) -> Result<Vec<RunRow>> {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .map_err(|e| crate::error::fail!("starting {threads} threads: {e}"))?;
        let done = AtomicU64::new(0);
        // One worker per thread, each taking the next run index as it finishes one, so that each opens the
        // system's FMUs once (rayon's splitting of a range would open them again for every piece it steals).
        let next = AtomicU64::new(range.start);
        let per_thread: Vec<Vec<RunRow>> = pool.broadcast(|_| {
            let mut worker = None;
            let mut rows = vec![];
            loop {
                let index = next.fetch_add(1, Ordering::Relaxed);
                if index >= range.end || interrupt::is_set() {
                    break;
                }
                let Some(row) = self.run_one(&mut worker, index) else { break };
                progress(done.fetch_add(1, Ordering::Relaxed) + 1);
                rows.push(row);
            }
            rows
        });
        let mut rows: Vec<RunRow> = per_thread.into_iter().flatten().collect();
        rows.sort_by_key(|r| r.index);
        Ok(rows)
    }
}

/// A failed run's reason in one line: what failed (with its context), and the FMU's last log line if any.
pub fn failure_reason(e: &Error) -> String {
    let headline = e.headline();
    match e.fmi_failure().and_then(|f| f.3.last()) {
        Some(last) => format!("{headline}; {last}"),
        None => headline,
    }
}

/// Parses `A..B` (half-open run indices).
pub fn parse_range(text: &str, runs: u64) -> Result<std::ops::Range<u64>> {
    let bad = |why: String| Error::option("--runs", text, why);
    let (a, b) = text.split_once("..").ok_or_else(|| bad("write A..B".into()))?;
    let index = |s: &str| s.trim().parse::<u64>().map_err(|_| bad(format!("{s} is not a run index")));
    let (a, b) = (index(a)?, index(b)?);
    if a > b {
        return Err(bad(format!("{a} is after {b}: write the first run, then the end (the study has runs 0..{runs})")));
    }
    if a == b {
        return Err(bad(format!("{a}..{b} holds no run (the end is not included; the study has runs 0..{runs})")));
    }
    if b > runs {
        return Err(bad(format!("the study has runs 0..{runs}")));
    }
    Ok(a..b)
}

#[cfg(test)]
mod tests {
    use super::parse_range;

    #[test]
    fn a_range_of_runs_that_is_reversed_empty_or_beyond_the_study_is_refused_saying_which() {
        assert_eq!(parse_range("3..6", 26).unwrap(), 3..6);
        for (text, says) in [
            ("6..3", "--runs 6..3: 6 is after 3: write the first run, then the end (the study has runs 0..26)"),
            ("4..4", "--runs 4..4: 4..4 holds no run (the end is not included; the study has runs 0..26)"),
            ("20..30", "--runs 20..30: the study has runs 0..26"),
            ("3", "--runs 3: write A..B"),
        ] {
            let err = parse_range(text, 26).unwrap_err().to_string();
            assert!(err.contains(says), "{text}: {err}");
        }
    }
}
