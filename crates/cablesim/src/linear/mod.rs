//! `cablesim linearize`: a system of model-exchange FMUs linearized at an operating point into the closed loop's
//! A, B, C, D, its modes and a verdict, without a sweep of simulations.
//!
//! The operating point is the state the system reaches at `at` (simulated there with every component as model
//! exchange), or its start. Each component's matrices come from [`jacobian`]: the FMU's directional derivatives
//! where it provides them (checked against central differences), otherwise central differences. [`closed`]
//! couples them through the system's Real connections, refusing an algebraic loop, into the continuous loop, or
//! the sampled loop where some components run as co-simulation at a period (their update their own equations
//! with the inputs held, the rest discretised exactly under the zero-order hold). [`modes`] gives the
//! eigenvalues and what they mean; [`output`] writes the matrices, the modes and the plots.
//!
//! What it is not: the operating point of a sampled loop is the continuous loop's (the two share their
//! equilibria where each sampled component integrates its own equations exactly over a period, as a held
//! input makes an integrator do); one period for every sampled component; Integer and Boolean connections are
//! held, not linearized.

pub mod closed;
pub mod jacobian;
pub mod modes;
pub mod output;

use fmi_import::description::{Causality, ScalarVariable, VarType};
use fmi_import::instance::Interface;

use crate::cli::qualified;
use crate::error::{fail, Context, Error, Result};
use crate::names::matching_components;
use crate::run::RunOptions;
use crate::system::{open_fmus, System, SystemSpec};
use closed::{Block, LinearModel, Stack, Wire};
use fmi_import::fmu::Fmu;
use jacobian::Method;
use modes::{Mode, Verdict};
use std::rc::Rc;

/// What to linearize, beside the run's options.
#[derive(Debug, Clone, Default)]
pub struct LinearizeOptions {
    /// The operating point's time (None: the start).
    pub at: Option<f64>,
    /// External inputs (`component.variable`; an array's name takes every element): the columns of B and D.
    pub inputs: Vec<String>,
    /// Outputs: the rows of C and D.
    pub outputs: Vec<String>,
    /// Components (names or patterns) sampled at their communication step; the others continuous.
    pub sampled: Vec<String>,
}

/// How one component was linearized.
#[derive(Debug, Clone)]
pub struct ComponentReport {
    pub name: String,
    pub states: usize,
    pub inputs: usize,
    pub outputs: usize,
    pub method: Method,
    /// Its period where it is sampled.
    pub sampled: Option<f64>,
}

/// The linearized loop at an operating point.
#[derive(Debug, Clone)]
pub struct Linearization {
    pub at: f64,
    /// `component.variable` of every state, input (external) and output (chosen), in the matrices' order.
    pub states: Vec<String>,
    pub inputs: Vec<String>,
    pub outputs: Vec<String>,
    /// The states' values at the operating point.
    pub operating_point: Vec<f64>,
    pub model: LinearModel,
    pub components: Vec<ComponentReport>,
    pub modes: Vec<Mode>,
    pub verdict: Verdict,
}

/// One component's Real inputs and outputs in the stacked vectors.
#[derive(Debug, Default)]
struct Ports {
    inputs: Vec<ScalarVariable>,
    outputs: Vec<ScalarVariable>,
}

impl Ports {
    fn input(&mut self, v: &ScalarVariable) -> usize {
        index_of(&mut self.inputs, v)
    }
    fn output(&mut self, v: &ScalarVariable) -> usize {
        index_of(&mut self.outputs, v)
    }
}

fn index_of(list: &mut Vec<ScalarVariable>, v: &ScalarVariable) -> usize {
    match list.iter().position(|x| x.value_reference == v.value_reference) {
        Some(k) => k,
        None => {
            list.push(v.clone());
            list.len() - 1
        }
    }
}

/// Linearizes the system `run` describes as `options` say; `note` hears each default taken.
pub fn linearize(run: &RunOptions, options: &LinearizeOptions, note: &mut dyn FnMut(String)) -> Result<Linearization> {
    let mut run = run.clone();
    // The run goes to the operating point; a stop time given for it would be a question this does not answer.
    run.stop = Some(options.at.or(run.start).unwrap_or(0.0));
    let (spec, _ssp) = run.system_spec(note)?;
    if let Some(at) = options.at.filter(|at| !(*at >= spec.start && at.is_finite())) {
        let why = format!("the operating point must be at or after the start, t = {}", spec.start);
        return Err(Error::option("--at", &at.to_string(), why));
    }
    let fmus = open_fmus(&spec)?;
    linearize_spec(spec, &fmus, options)
}

/// [`linearize`] for a system spec whose FMUs are open (`fmus[i]` for `spec.components[i]`): a fresh instance of
/// each, as model exchange, simulated from the spec's start to the operating point.
pub fn linearize_spec(mut spec: SystemSpec, fmus: &[Rc<Fmu>], options: &LinearizeOptions) -> Result<Linearization> {
    let at = options.at.unwrap_or(spec.start);
    if !(at >= spec.start) || !at.is_finite() {
        return Err(fail!("the operating point t = {at} is not at or after the start, t = {}", spec.start));
    }
    spec.stop = at;
    for (c, fmu) in spec.components.iter_mut().zip(fmus) {
        if fmu.model_exchange.is_none() {
            return Err(fail!(
                "component {} ({}): linearize needs each component's states and derivatives, and this FMU has no model exchange",
                c.name,
                c.shown
            ));
        }
        c.interface = Interface::ModelExchange;
    }
    let names: Vec<String> = spec.components.iter().map(|c| c.name.clone()).collect();
    let sampled = sampled_components(&options.sampled, &names)?;
    // Each component's communication step (its own, else the base step) is its period where it is sampled; on
    // the way to the operating point every component is model exchange, which takes no step of its own.
    let steps: Vec<f64> = spec.components.iter_mut().map(|c| c.step.take().unwrap_or(spec.step)).collect();
    let period = sampled_period(&names, &steps, &sampled)?;
    let mut system = System::with_fmus(spec, fmus)?;
    system.run_open(&mut (), &mut |_| {}).context(|| format!("reaching the operating point at t = {at}"))?;
    Linearizer::new(&system, options)?.finish(at, &sampled, period)
}

/// The indices of the components the patterns name (each pattern must name one).
fn sampled_components(patterns: &[String], names: &[String]) -> Result<Vec<usize>> {
    let names: Vec<&str> = names.iter().map(String::as_str).collect();
    let mut chosen = vec![];
    for pattern in patterns {
        chosen.extend(
            matching_components(pattern.trim(), &names).map_err(|why| Error::option("--sampled", pattern, why))?,
        );
    }
    chosen.sort_unstable();
    chosen.dedup();
    Ok(chosen)
}

/// The one period of the sampled components: each one's communication step.
fn sampled_period(names: &[String], steps: &[f64], sampled: &[usize]) -> Result<Option<f64>> {
    let Some(&first) = sampled.first() else { return Ok(None) };
    let h = steps[first];
    if let Some(&other) = sampled.iter().find(|&&k| (steps[k] - h).abs() > 1e-12 * h) {
        return Err(Error::option(
            "--sampled",
            &names[other],
            format!(
                "{} steps every {h} s and {} every {} s: the sampled loop takes one period",
                names[first], names[other], steps[other]
            ),
        ));
    }
    if !(h > 0.0 && h.is_finite()) {
        return Err(Error::option("--sampled", &names[first], format!("its step {h} s is no period")));
    }
    Ok(Some(h))
}

/// A component's port: (component index, the index among its inputs or outputs).
type Port = (usize, usize);

/// A connection between ports: from an output, to an input, its factor, and as written.
struct PortWire {
    from: Port,
    to: Port,
    factor: f64,
    shown: String,
}

/// The stacked inputs and outputs of every component, the wires between them, and the chosen ones.
struct Linearizer<'a> {
    system: &'a System,
    ports: Vec<Ports>,
    wires: Vec<PortWire>,
    external: Vec<(Port, String)>,
    chosen: Vec<(Port, String)>,
}

impl<'a> Linearizer<'a> {
    fn new(system: &'a System, options: &LinearizeOptions) -> Result<Linearizer<'a>> {
        let slaves = system.slaves();
        let mut ports: Vec<Ports> = slaves.iter().map(|_| Ports::default()).collect();
        let mut wires = vec![];
        let connections = system.real_connections()?;
        for c in &connections {
            let output = ports[c.from.0].output(&c.from.1);
            let input = ports[c.to.0].input(&c.to.1);
            wires.push(PortWire {
                from: (c.from.0, output),
                to: (c.to.0, input),
                factor: c.factor,
                shown: c.shown.clone(),
            });
        }
        let names: Vec<&str> = slaves.iter().map(|s| s.name.as_str()).collect();
        let mut external = vec![];
        for text in &options.inputs {
            for (k, v) in resolve(system, &names, text, "--inputs", Causality::Input)? {
                if let Some(c) = connections.iter().find(|c| c.to.0 == k && c.to.1.value_reference == v.value_reference)
                {
                    return Err(Error::option(
                        "--inputs",
                        text,
                        format!(
                            "{}.{} is fed by the connection {}: an external input must be one no connection sets",
                            names[k], v.name, c.shown
                        ),
                    ));
                }
                let index = ports[k].input(&v);
                external.push(((k, index), format!("{}.{}", names[k], v.name)));
            }
        }
        let mut chosen = vec![];
        for text in &options.outputs {
            for (k, v) in resolve(system, &names, text, "--outputs", Causality::Output)? {
                let index = ports[k].output(&v);
                chosen.push(((k, index), format!("{}.{}", names[k], v.name)));
            }
        }
        Ok(Linearizer { system, ports, wires, external, chosen })
    }

    fn finish(self, at: f64, sampled: &[usize], period: Option<f64>) -> Result<Linearization> {
        let slaves = self.system.slaves();
        let (mut blocks, mut components, mut states, mut operating_point) = (vec![], vec![], vec![], vec![]);
        let (mut x0, mut u0, mut y0) = (0, 0, 0);
        for (k, (slave, ports)) in slaves.iter().zip(&self.ports).enumerate() {
            let jacobian = jacobian::linearize(slave, &ports.inputs, &ports.outputs)?;
            let d = &slave.fmu.description;
            states.extend(d.continuous_states().iter().map(|v| format!("{}.{}", slave.name, v.name)));
            let mut x = vec![0.0; jacobian.a.nrows()];
            if !x.is_empty() {
                slave.get_continuous_states(&mut x)?;
            }
            operating_point.extend(x);
            let is_sampled = sampled.contains(&k);
            components.push(ComponentReport {
                name: slave.name.clone(),
                states: jacobian.a.nrows(),
                inputs: ports.inputs.len(),
                outputs: ports.outputs.len(),
                method: jacobian.method,
                sampled: period.filter(|_| is_sampled),
            });
            let (n, m, p) = (jacobian.a.nrows(), jacobian.b.ncols(), jacobian.c.nrows());
            blocks.push(Block { jacobian, x0, u0, y0, sampled: is_sampled });
            (x0, u0, y0) = (x0 + n, u0 + m, y0 + p);
        }
        let stacked = |(k, i): Port, of: fn(&Block) -> usize| of(&blocks[k]) + i;
        let stack = Stack {
            wires: self
                .wires
                .iter()
                .map(|w| Wire {
                    output: stacked(w.from, |b| b.y0),
                    input: stacked(w.to, |b| b.u0),
                    factor: w.factor,
                    shown: w.shown.clone(),
                })
                .collect(),
            external_inputs: self.external.iter().map(|(at, _)| stacked(*at, |b| b.u0)).collect(),
            chosen_outputs: self.chosen.iter().map(|(at, _)| stacked(*at, |b| b.y0)).collect(),
            blocks,
        };
        stack.check_algebraic_loops()?;
        let model = match period {
            None => stack.continuous()?,
            Some(h) => stack.sampled(h)?,
        };
        let modes = modes::modes(&model);
        let verdict = modes::verdict(&model, &modes);
        Ok(Linearization {
            at,
            states,
            inputs: self.external.into_iter().map(|(_, n)| n).collect(),
            outputs: self.chosen.into_iter().map(|(_, n)| n).collect(),
            operating_point,
            model,
            components,
            modes,
            verdict,
        })
    }
}

/// The Real scalars `text` names (`component.variable`, an array taking every element) of this causality.
fn resolve(
    system: &System,
    names: &[&str],
    text: &str,
    option: &str,
    causality: Causality,
) -> Result<Vec<(usize, ScalarVariable)>> {
    let (component, variable) = qualified(text, names, option, text)?;
    let k = names.iter().position(|n| *n == component).expect("qualified names a component");
    let elements = system.slaves()[k].elements(&variable).map_err(|e| Error::option(option, text, e.to_string()))?;
    let word = match causality {
        Causality::Input => "input",
        _ => "output",
    };
    elements
        .iter()
        .map(|v| {
            if v.causality != causality || v.var_type != VarType::Real {
                Err(Error::option(
                    option,
                    text,
                    format!(
                        "{component}.{} is not a Real {word} (it is a {} {})",
                        v.name,
                        v.var_type.name(),
                        v.causality.word()
                    ),
                ))
            } else {
                Ok((k, v.clone()))
            }
        })
        .collect()
}
