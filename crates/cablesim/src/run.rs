//! One run's options, as `cablesim run` takes them and as the library's other faces (the Python module) give
//! them, turned into the [`SystemSpec`] a [`System`] runs: the system's components from an SSP or from FMUs, the
//! defaults of the start, stop and step (each default said through `note`), connections, values, the
//! components run as model exchange, the outputs. Every error names the option (or the argument) it comes from.

use std::path::PathBuf;

use fmi_import::fmu::{read_description, read_description_as};

use crate::cli::{check_component_name, component_name, finite_time, qualified, split_pair, step_of};
use crate::error::{Error, Result};
use crate::info::is_system;
use crate::input::InputTable;
use crate::names::matching_components;
use crate::ssp::SspSystem;
use crate::system::{ComponentSpec, ConnectionSpec, OnDiscard, Outputs, Schedule, System, SystemSpec};

/// How each option is named in errors: the command line's `--set`, or the Python keyword's `parameters`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct OptionNames {
    pub stop: &'static str,
    pub step: &'static str,
    pub step_of: &'static str,
    pub connect: &'static str,
    pub set: &'static str,
    pub outputs: &'static str,
    pub model_exchange: &'static str,
    pub tolerance: &'static str,
    pub name: &'static str,
}

/// The command line's option names.
pub const CLI_NAMES: OptionNames = OptionNames {
    stop: "--stop",
    step: "--step",
    step_of: "--step-of",
    connect: "--connect",
    set: "--set",
    outputs: "--outputs",
    model_exchange: "--model-exchange",
    tolerance: "--tolerance",
    name: "--name",
};

/// A run's options (see `cablesim run --help` for each).
#[derive(Debug, Clone)]
pub struct RunOptions {
    /// One SSP system (.ssp, .ssd, a folder), or FMUs.
    pub inputs: Vec<PathBuf>,
    pub start: Option<f64>,
    pub stop: Option<f64>,
    pub step: Option<f64>,
    /// `component=seconds`: a component's own communication step.
    pub step_of: Vec<String>,
    pub schedule: Schedule,
    /// `a.out=b.in`.
    pub connections: Vec<String>,
    /// `component.var=value` (or `var=value` with one FMU).
    pub values: Vec<String>,
    pub input: Option<InputTable>,
    /// Patterns of `component.var`; None: every output.
    pub outputs: Option<Vec<String>>,
    pub output_interval: u64,
    pub log_all: bool,
    /// Component names or patterns run as model exchange.
    pub model_exchange: Vec<String>,
    pub tolerance: Option<f64>,
    pub solver: crate::continuous::Solver,
    /// One name per FMU, in order (fewer: the rest from their files).
    pub names: Vec<String>,
    pub identifier_names: bool,
    pub on_discard: OnDiscard,
    pub allow_nonfinite: bool,
    pub event_rows: bool,
    pub option_names: OptionNames,
}

impl RunOptions {
    /// The options of a plain run of `inputs`: every default.
    pub fn new(inputs: Vec<PathBuf>) -> RunOptions {
        RunOptions {
            inputs,
            start: None,
            stop: None,
            step: None,
            step_of: vec![],
            schedule: Schedule::GaussSeidel,
            connections: vec![],
            values: vec![],
            input: None,
            outputs: None,
            output_interval: 1,
            log_all: false,
            model_exchange: vec![],
            tolerance: None,
            solver: crate::continuous::Solver::DormandPrince,
            names: vec![],
            identifier_names: false,
            on_discard: OnDiscard::EndRun,
            allow_nonfinite: false,
            event_rows: false,
            option_names: CLI_NAMES,
        }
    }

    /// The system these options run, its SSP kept open (its unpacked folder lives as long as it does); `note`
    /// hears each default that was taken for want of a value (no stop time, no step).
    pub fn system_spec(&self, note: &mut dyn FnMut(String)) -> Result<(SystemSpec, Option<SspSystem>)> {
        let o = self.option_names;
        let first = self.inputs.first().ok_or_else(|| Error::Invalid("no system or FMU given".into()))?;
        let (mut components, mut connections, system) = if is_system(first) {
            if self.inputs.len() > 1 {
                return Err(Error::Invalid("give one SSP system, or FMUs only".into()));
            }
            let system = SspSystem::open(first)?;
            (system.component_specs(), system.connection_specs(), Some(system))
        } else {
            (self.fmu_components()?, vec![], None)
        };
        let description = read_description_as(&components[0].fmu, &components[0].shown)?;
        let de = &description.default_experiment;
        let sys = system.as_ref();
        let start = self.start.or(sys.and_then(|s| s.start_time)).or(de.start_time).unwrap_or(0.0);
        let stop = match self.stop.or(sys.and_then(|s| s.stop_time)).or(de.stop_time) {
            Some(stop) => stop,
            None => {
                note(format!(
                    "no stop time given ({}, the SSP's or the DefaultExperiment's): stopping at start + 1 s = {}",
                    o.stop,
                    start + 1.0
                ));
                start + 1.0
            }
        };
        let (start, stop) = (finite_time("--start", start)?, finite_time(o.stop, stop)?);
        let step = match self.step.or(sys.and_then(|s| s.base_step)).or(de.step_size) {
            Some(step) => step,
            // A run that starts where it stops records its start alone, and one that stops before it starts is
            // refused as such by the system: neither takes a step.
            None if stop <= start => 1.0,
            None => {
                let step = (stop - start) / 500.0;
                note(format!(
                    "no step given ({}, the SSP's baseStepSize or the DefaultExperiment's stepSize): (stop - start) / 500 = {step} s",
                    o.step
                ));
                step
            }
        };
        if !(step > 0.0 && step.is_finite()) {
            return Err(Error::option(o.step, &step.to_string(), "the step must be a number of seconds > 0"));
        }
        let names: Vec<String> = components.iter().map(|c| c.name.clone()).collect();
        let names: Vec<&str> = names.iter().map(String::as_str).collect();
        for text in &self.step_of {
            let (name, seconds) = step_of(text)?;
            let component = components.iter_mut().find(|c| c.name == name).ok_or_else(|| {
                Error::option(
                    o.step_of,
                    text,
                    format!("no component is named {name}{}", crate::names::did_you_mean(&name, names.iter().copied())),
                )
            })?;
            component.step = Some(seconds);
        }
        for c in &self.connections {
            let (from, to) = split_pair(c, o.connect)?;
            let (a, b) = (qualified(&from, &names, o.connect, c)?, qualified(&to, &names, o.connect, c)?);
            connections.push(ConnectionSpec::new((&a.0, &a.1), (&b.0, &b.1), &format!("{} {c}", o.connect)));
        }
        for v in &self.values {
            let (target, value) = split_pair(v, o.set)?;
            let (c, var) = qualified(&target, &names, o.set, v)?;
            let component = components.iter_mut().find(|x| x.name == c).expect("qualified names a component");
            component.set(&var, &value, &format!("{} {v}", o.set));
        }
        for pattern in &self.model_exchange {
            let pattern = pattern.trim();
            let found =
                matching_components(pattern, &names).map_err(|why| Error::option(o.model_exchange, pattern, why))?;
            for k in found {
                components[k].interface = fmi_import::instance::Interface::ModelExchange;
            }
        }
        if let Some(t) = self.tolerance.filter(|t| !(*t > 0.0 && *t < 1.0)) {
            return Err(Error::option(o.tolerance, &t.to_string(), "the tolerance must be in (0, 1)"));
        }
        let outputs = match &self.outputs {
            None => None,
            Some(list) => {
                let qualify = |n: &String| qualified(n, &names, o.outputs, n.trim()).map(|(c, v)| format!("{c}.{v}"));
                Some(Outputs { names: list.iter().map(qualify).collect::<Result<_>>()?, origin: o.outputs.into() })
            }
        };
        let spec = SystemSpec {
            components,
            connections,
            start,
            stop,
            step,
            schedule: self.schedule,
            outputs,
            log_all: self.log_all,
            output_interval: self.output_interval,
            on_discard: self.on_discard,
            tolerance: self.tolerance,
            solver: self.solver,
            input: self.input.clone(),
            allow_nonfinite: self.allow_nonfinite,
            event_rows: self.event_rows,
        };
        Ok((spec, system))
    }

    /// The system, ready to run (see [`RunOptions::system_spec`]).
    pub fn system(&self, note: &mut dyn FnMut(String)) -> Result<(System, Option<SspSystem>)> {
        let (spec, ssp) = self.system_spec(note)?;
        Ok((System::new(spec)?, ssp))
    }

    /// The components of a run of FMUs, one per FMU.
    fn fmu_components(&self) -> Result<Vec<ComponentSpec>> {
        if self.names.len() > self.inputs.len() {
            return Err(Error::Invalid(format!(
                "{} {} options for {} FMUs: give at most one per FMU, in the order of the FMUs",
                self.names.len(),
                self.option_names.name,
                self.inputs.len()
            )));
        }
        let mut components: Vec<ComponentSpec> = vec![];
        for (k, path) in self.inputs.iter().enumerate() {
            if is_system(path) {
                return Err(Error::Invalid(format!("{}: give one SSP system, or FMUs only", path.display())));
            }
            let name = match self.names.get(k) {
                Some(name) => name.clone(),
                None if self.identifier_names => {
                    let d = read_description(path)?;
                    let me = d.model_exchange.map(|m| m.model_identifier);
                    d.co_simulation.map(|c| c.model_identifier).or(me).unwrap_or(d.model_name)
                }
                None => component_name(path)?,
            };
            check_component_name(&name, &path.display().to_string())?;
            if let Some(other) = components.iter().find(|c| c.name == name) {
                return Err(Error::Invalid(format!(
                    "{} and {} would both be component \"{name}\": name each FMU with --name, in the order of the FMUs (e.g. --name {name} --name {name}2)",
                    other.fmu.display(),
                    path.display()
                )));
            }
            components.push(ComponentSpec::new(&name, path));
        }
        Ok(components)
    }
}
