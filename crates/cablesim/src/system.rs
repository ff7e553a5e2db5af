//! A system of connected FMUs stepped at a fixed communication step.
//!
//! Gauss-Seidel (the default): components step one after the other in their order; just before a component
//! steps, its inputs are set from its sources' current outputs, so it sees the outputs of the components that
//! stepped before it in this round. Jacobi: at each communication point every connection is propagated
//! (as many passes as there are components, so chains of direct feedthrough settle), then all step. Sampled:
//! Jacobi as libcosim and fmpy do it, every output read before any input is set, without settling.
//!
//! Multi-rate, as libcosim's fixed-step algorithm does it: the system advances by a base step; each component
//! has its own communication step, an integer multiple d of the base step (its decimation factor), and steps
//! at the base points k with k % d = 0. A connection is propagated only at the points where both of its ends
//! are (k % lcm(d_source, d_target) = 0), so a slow component's inputs are sampled where it steps and its
//! outputs are held in between. With every d = 1 this is the single-rate schedule above.
//!
//! Model exchange: components marked [`Interface::ModelExchange`] take no step of their own. At each base step
//! they are integrated together, in the place of the first of them, by [`super::continuous`]: one ODE of all their
//! states, their connections to each other passed at every evaluation, their inputs from co-simulation components
//! held over the step, and their continuous inputs from an input file interpolated at every evaluation.

use std::path::{Path, PathBuf};
use std::rc::Rc;

use nalgebra::DMatrix;

use super::cli::qualified;
use super::continuous::{resolution, Continuous, EventOutcome, Member, Rhs, Stop};
use super::error::{fail, Context, Error, Result};
use super::input::InputTable;
use super::names::{did_you_mean, is_clock, is_pattern, matches, select, split_qualified};
use super::sinks::Sink;
use fmi_import::description::{Causality, ModelDescription, ScalarVariable, VarType, Variability};
use fmi_import::fmu::Fmu;
use fmi_import::instance::{parse_value, Experiment, Interface, Reals, Slave, StepOutcome, Value};
use fmi_import::value::Kind;

#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Schedule {
    #[default]
    GaussSeidel,
    Jacobi,
    /// Jacobi as libcosim and fmpy's `simulate_ssp` do it: at each communication point every output is read
    /// before any input is set, so a direct-feedthrough output reaches its targets computed from its previous
    /// inputs (a one-step delay through it) instead of settling as in [`Schedule::Jacobi`].
    Sampled,
}

impl Schedule {
    pub fn word(self) -> &'static str {
        match self {
            Schedule::GaussSeidel => "gauss-seidel",
            Schedule::Jacobi => "jacobi",
            Schedule::Sampled => "sampled",
        }
    }
}

/// A start value or parameter override, set before initialization, with where it came from (an option, a
/// parameter binding, a spec field) so that an error can say which.
#[derive(Debug, Clone, PartialEq)]
pub struct Setting {
    pub variable: String,
    pub value: String,
    pub origin: String,
}

#[derive(Debug, Clone, Default)]
pub struct ComponentSpec {
    pub name: String,
    pub fmu: PathBuf,
    /// The FMU as errors show it: the user's file (`CableRobot.ssp: resources/CableRobotPlant.fmu`), never a
    /// temporary folder.
    pub shown: String,
    pub values: Vec<Setting>,
    /// The component's communication step, a multiple of the system's (base) step; `None`: the base step.
    pub step: Option<f64>,
    /// Co-simulation (the FMU steps itself), or model exchange (cablesim integrates it, with the system's
    /// other model-exchange components, at the base step's communication points).
    pub interface: Interface,
    /// The connectors a system declares for it (SSP's `<ssd:Connectors>`), checked against the FMU's variables.
    pub connectors: Vec<Connector>,
}

/// A connector a system declares for a component: a variable of its FMU, with the causality `kind` (SSP's words:
/// input, output, inout, parameter, calculatedParameter) and the type `ty` (Real, Integer, Boolean, String,
/// Enumeration, Binary) it must have.
#[derive(Debug, Clone, PartialEq)]
pub struct Connector {
    pub name: String,
    pub kind: String,
    pub ty: Option<&'static str>,
    /// Where it was declared.
    pub origin: String,
}

impl ComponentSpec {
    /// A component of the FMU at `fmu`, shown as that path.
    pub fn new(name: &str, fmu: &Path) -> ComponentSpec {
        ComponentSpec { name: name.into(), fmu: fmu.into(), shown: fmu.display().to_string(), ..Default::default() }
    }

    /// Adds a setting; `origin` says where it came from.
    pub fn set(&mut self, variable: &str, value: &str, origin: &str) {
        self.values.push(Setting { variable: variable.into(), value: value.into(), origin: origin.into() });
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct ConnectionSpec {
    pub from: (String, String),
    pub to: (String, String),
    /// Where it was declared (`--connect a.y=b.u`, `CableRobot.ssp`).
    pub origin: String,
    /// The target takes `factor * source + offset` (an SSP `ssc:LinearTransformation`; Reals only).
    pub linear: Option<Linear>,
}

/// `y = factor x + offset`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Linear {
    pub factor: f64,
    pub offset: f64,
}

impl ConnectionSpec {
    pub fn new(from: (&str, &str), to: (&str, &str), origin: &str) -> ConnectionSpec {
        ConnectionSpec {
            from: (from.0.into(), from.1.into()),
            to: (to.0.into(), to.1.into()),
            origin: origin.into(),
            linear: None,
        }
    }
}

impl std::fmt::Display for ConnectionSpec {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}.{} -> {}.{}", self.from.0, self.from.1, self.to.0, self.to.1)
    }
}

/// A system's declared connector against the FMU: its variable exists, with the causality its kind says and the
/// type it declares.
fn check_connector(slave: &Slave, connector: &Connector) -> Result<()> {
    let at = || format!("{}: connector {}.{}", connector.origin, slave.name, connector.name);
    let variable = &slave.elements(&connector.name).context(at)?[0];
    let causalities: &[Causality] = match connector.kind.as_str() {
        "input" => &[Causality::Input],
        "output" => &[Causality::Output],
        "inout" => &[Causality::Input, Causality::Output],
        "parameter" => &[Causality::Parameter],
        "calculatedParameter" => &[Causality::CalculatedParameter],
        other => {
            return Err(fail!(
                "{}: kind \"{other}\" is none of SSP's (input, output, inout, parameter, calculatedParameter)",
                at()
            ))
        }
    };
    if !causalities.contains(&variable.causality) {
        return Err(fail!(
            "{}: declared of kind {}, but the FMU's {} is {}",
            at(),
            connector.kind,
            variable.name,
            if variable.structural { "structuralParameter" } else { variable.causality.word() }
        ));
    }
    let ty = ssp_type(variable);
    if let Some(declared) = connector.ty.filter(|&declared| Some(declared) != ty) {
        return Err(fail!(
            "{}: declared {declared}, but the FMU's {} is {}",
            at(),
            variable.name,
            ty.unwrap_or("a Clock")
        ));
    }
    Ok(())
}

/// A variable's type in SSP's words: Real (FMI 3.0's Float32 and Float64), Integer (every integer width),
/// Boolean, String, Enumeration, Binary; none for a Clock.
fn ssp_type(v: &ScalarVariable) -> Option<&'static str> {
    use fmi_import::description::Fmi3Type as T;
    if v.enumeration {
        return Some("Enumeration");
    }
    Some(match v.fmi3.map(|f| f.ty) {
        Some(T::Float32 | T::Float64) => "Real",
        Some(T::Int8 | T::UInt8 | T::Int16 | T::UInt16 | T::Int32 | T::UInt32 | T::Int64 | T::UInt64) => "Integer",
        Some(T::Boolean) => "Boolean",
        Some(T::String) => "String",
        Some(T::Binary) => "Binary",
        Some(T::Enumeration) => "Enumeration",
        Some(T::Clock) => return None,
        None => v.var_type.name(),
    })
}

/// What a run does when a component discards a step.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum OnDiscard {
    /// The run ends at the last time every component reached (the run is incomplete).
    #[default]
    EndRun,
    /// That component is no longer stepped and holds its outputs; the others go on.
    HoldComponent,
}

/// The variables to record: names or patterns (`body.force[*]`), and where they were asked for (for errors).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Outputs {
    pub names: Vec<String>,
    pub origin: String,
}

#[derive(Debug, Clone, Default)]
pub struct SystemSpec {
    pub components: Vec<ComponentSpec>,
    pub connections: Vec<ConnectionSpec>,
    pub start: f64,
    pub stop: f64,
    /// The base step: every component's step is a multiple of it (see [`ComponentSpec::step`]).
    pub step: f64,
    pub schedule: Schedule,
    /// What to record; `None`: every output of every component.
    pub outputs: Option<Outputs>,
    /// Print every log message of the FMUs (not just warnings and errors).
    pub log_all: bool,
    /// Record every k-th communication point (0 or 1: all of them); the first and the last are always recorded.
    pub output_interval: u64,
    pub on_discard: OnDiscard,
    /// The relative tolerance: the model-exchange solver's (absolute: it times each state's nominal; `None`: the
    /// strictest DefaultExperiment tolerance of the model-exchange components, else 1e-8), and the one every
    /// co-simulation FMU is given (`None`: its DefaultExperiment's, if it has one).
    pub tolerance: Option<f64>,
    /// The model-exchange solver.
    pub solver: super::continuous::Solver,
    /// Input signals over time (`--input`), set at every communication point before the components step.
    pub input: Option<InputTable>,
    /// Record Reals that are NaN or infinite and go on (by default such a value ends the run with an error).
    pub allow_nonfinite: bool,
    /// Also record a row just before and just after each event of the model-exchange members, at the event's
    /// time (fmpy's `record_events`): where the event falls on a recorded communication point, that point's
    /// row is one of the two.
    pub event_rows: bool,
}

/// The model-exchange solver's tolerance when neither the run nor any member's DefaultExperiment gives one.
pub const DEFAULT_TOLERANCE: f64 = 1e-8;

/// Whether an output of `d` may depend directly on an input: its `<Outputs>` dependencies name an input, or say
/// nothing (which the standard reads as every known), or the output is not listed there.
fn feeds_through(d: &ModelDescription) -> bool {
    let outputs = d.variables.iter().enumerate().filter(|(_, v)| v.causality == Causality::Output);
    outputs.into_iter().any(|(k, _)| match d.model_structure.outputs.iter().find(|u| u.variable == k) {
        Some(u) => u
            .dependencies
            .as_ref()
            .is_none_or(|deps| deps.iter().any(|&j| d.variables[j].causality == Causality::Input)),
        None => true,
    })
}

/// An order of the model-exchange `members` in which one pass of feeding each its inputs settles them all,
/// where at most one feeds through: that one first (its sources' outputs depend on their states alone, which
/// are set), then the others (whose sources are now all current). None where two or more feed through.
fn one_pass_order(slaves: &[Slave], members: &[Member]) -> Option<Vec<usize>> {
    let through: Vec<usize> =
        (0..members.len()).filter(|&k| feeds_through(&slaves[members[k].slave].fmu.description)).collect();
    match through[..] {
        [] => Some((0..members.len()).collect()),
        [first] => Some(std::iter::once(first).chain((0..members.len()).filter(|&k| k != first)).collect()),
        _ => None,
    }
}

/// The model-exchange solver's relative tolerance: the run's, else the strictest DefaultExperiment tolerance of
/// the `members` (the one each was made for, as fmpy takes it), else [`DEFAULT_TOLERANCE`].
fn model_exchange_tolerance<'a>(run: Option<f64>, members: impl Iterator<Item = &'a Slave>) -> f64 {
    let declared =
        members.filter_map(|s| s.fmu.description.default_experiment.tolerance).filter(|t| *t > 0.0 && *t < 1.0);
    run.or_else(|| declared.reduce(f64::min)).unwrap_or(DEFAULT_TOLERANCE)
}

/// Opens the FMU of every component of `spec` (names checked once, in [`System::with_fmus`]): each on a thread
/// of its own, as unpacking, reading the description and loading the binary of one FMU need nothing of another;
/// the first failure in component order is the one reported.
pub fn open_fmus(spec: &SystemSpec) -> Result<Vec<Rc<Fmu>>> {
    let open = |c: &ComponentSpec| Fmu::open_as(&c.fmu, &c.shown).context(|| format!("component {}", c.name));
    let opened: Vec<Result<Fmu>> = if spec.components.len() < 2 {
        spec.components.iter().map(open).collect()
    } else {
        std::thread::scope(|scope| {
            let handles: Vec<_> = spec.components.iter().map(|c| scope.spawn(move || open(c))).collect();
            handles
                .into_iter()
                .zip(&spec.components)
                .map(|(h, c)| h.join().unwrap_or_else(|_| Err(fail!("component {}: opening its FMU panicked", c.name))))
                .collect()
        })
    };
    opened.into_iter().map(|r| r.map(Rc::new)).collect()
}

/// What a run tells its observer as it goes.
#[derive(Debug, Clone, PartialEq)]
pub enum Event<'a> {
    /// A component discarded a step (see [`SystemSpec::on_discard`]).
    Discarded(&'a Discard),
    /// A component asked to end the simulation, which ends the run (normally) after the row at that time.
    Ended(&'a EndRequest),
    /// Not every FMU can take the shorter last step to the stop time: the run ends at `at`.
    EndsEarly { at: f64, stop: f64 },
    /// Every 4096 steps: the time reached and the fraction of the run done.
    Progress { time: f64, fraction: f64 },
    /// At the start: the FMI 3.0 Clock outputs among those asked for (every output, or a pattern's), which have
    /// no value between their ticks and the run leaves out, named as the columns would be.
    Unrecorded(&'a [String]),
}

/// A component that discarded a step.
#[derive(Debug, Clone, PartialEq)]
pub struct Discard {
    pub component: String,
    /// The start of the step it refused.
    pub time: f64,
    pub last_successful_time: f64,
    /// The last lines the FMU logged: why.
    pub log: Vec<String>,
}

impl std::fmt::Display for Discard {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{} discarded the step from t = {} (last successful time {})",
            self.component, self.time, self.last_successful_time
        )?;
        with_last_line(f, &self.log)
    }
}

/// A component that asked to end the simulation (FMI's terminateSimulation): the run's normal end, at `at`.
#[derive(Debug, Clone, PartialEq)]
pub struct EndRequest {
    pub component: String,
    pub at: f64,
    /// The last lines the FMU logged (its reason, if it gave one).
    pub log: Vec<String>,
}

impl std::fmt::Display for EndRequest {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{} ended the simulation at t = {}", self.component, self.at)?;
        with_last_line(f, &self.log)
    }
}

/// `: <the last line logged>`, if there is one.
fn with_last_line(f: &mut std::fmt::Formatter<'_>, log: &[String]) -> std::fmt::Result {
    match log.last() {
        Some(why) => write!(f, ": {why}"),
        None => Ok(()),
    }
}

/// What a run reports beside its rows.
#[derive(Debug, Clone, Default)]
pub struct RunReport {
    /// Recorded rows.
    pub rows: u64,
    /// The last recorded time.
    pub end_time: f64,
    /// Components that discarded a step.
    pub discarded: Vec<Discard>,
    /// The component that ended the run by asking to end the simulation (the run's last row is at that time).
    pub ended_by: Option<EndRequest>,
    /// The run reached its stop time, or a component ended it (no discard ended it, no sink stopped it).
    pub complete: bool,
}

/// The index of the component named `name`; the error offers the nearest names.
fn component_index(slaves: &[Slave], name: &str) -> Result<usize> {
    slaves.iter().position(|s| s.name == name).ok_or_else(|| {
        fail!("no component is named {name}{}", did_you_mean(name, slaves.iter().map(|s| s.name.as_str())))
    })
}

fn gcd(a: u64, b: u64) -> u64 {
    if b == 0 {
        a
    } else {
        gcd(b, a % b)
    }
}

fn lcm(a: u64, b: u64) -> u64 {
    a / gcd(a, b) * b
}

/// A component's step in base steps: its own step over the base step, which must be a whole number; the error
/// names the component and the nearest step that is.
fn decimation_factor(component: &ComponentSpec, base: f64) -> Result<u64> {
    let Some(step) = component.step else { return Ok(1) };
    let name = &component.name;
    if !(step > 0.0 && step.is_finite()) {
        return Err(fail!("component {name}: its step must be > 0 and finite, got {step}"));
    }
    let ratio = step / base;
    let nearest = ratio.round().max(1.0);
    if (ratio - nearest).abs() > 1e-9 * nearest || nearest > u32::MAX as f64 {
        // Twelve significant digits: 13 x 1e-4 is 0.0013, not 0.0013000000000000002.
        let valid: f64 = format!("{:.11e}", nearest * base).parse().expect("a formatted number");
        return Err(fail!("component {name}: its step {step} s is not a multiple of the base step {base} s; the nearest valid step is {valid} s"));
    }
    Ok(nearest as u64)
}

struct Link {
    src: usize,
    src_var: ScalarVariable,
    dst: usize,
    dst_var: ScalarVariable,
    /// Propagated at the base points that are multiples of this: lcm of both ends' decimation factors.
    period: u64,
    /// The source's value read by the sampled exchange, until it is set into the target.
    sample: Option<Value>,
    /// The value last set into a model-exchange target (see [`System::set_discrete`]).
    last_set: Option<Value>,
    linear: Option<Linear>,
}

/// How a discrete input (a link's target or an input file's column) is set: at once into a co-simulation
/// component; into a model-exchange member only where it changed since it was last set, and only while the
/// members may take discrete inputs (initialization, event mode), else the change is an input event that sets it
/// in event mode before the members go on ([`System::input_event`]). Strict FMUs (the Reference FMUs among them)
/// refuse fmi2SetInteger and the like in continuous-time mode.
struct DiscreteGate<'a> {
    slaves: &'a [Slave],
    settable: bool,
}

impl DiscreteGate<'_> {
    /// Sets `var` of `slave` to `value` (`last`: the value it last got) or defers it; whether it was deferred.
    fn set(&self, slave: usize, var: &ScalarVariable, value: &Value, last: &mut Option<Value>) -> Result<bool> {
        let s = &self.slaves[slave];
        if s.interface != Interface::ModelExchange {
            s.set(var, value)?;
            return Ok(false);
        }
        if last.as_ref() == Some(value) {
            return Ok(false);
        }
        if !self.settable {
            return Ok(true);
        }
        s.set(var, value)?;
        *last = Some(value.clone());
        Ok(false)
    }
}

/// The Real inputs of one component that the input table feeds, set with one fmi2SetReal.
#[derive(Default)]
struct RealFeed {
    slave: usize,
    refs: Reals,
    /// The table's column of each.
    columns: Vec<usize>,
    values: Vec<f64>,
}

/// What the input table feeds: the continuous Real inputs per component, and the discrete ones one by one (held).
#[derive(Default)]
struct Feeds {
    reals: Vec<RealFeed>,
    /// (component, input, column, the value last set into it where the component is model exchange).
    discrete: Vec<(usize, ScalarVariable, usize, Option<Value>)>,
}

/// Real links between one pair of components, moved with one fmi2GetReal and one fmi2SetReal.
#[derive(Default)]
struct RealGroup {
    src: usize,
    dst: usize,
    period: u64,
    src_refs: Reals,
    dst_refs: Reals,
    buffer: Vec<f64>,
    /// Where some connection of the group transforms its value: (factor, offset) per target, in order.
    linear: Option<Vec<Linear>>,
}

impl RealGroup {
    /// The sources' values, read into the buffer and transformed as the connections say.
    fn read(&mut self, slaves: &[Slave]) -> Result<()> {
        slaves[self.src].get_reals(&self.src_refs, &mut self.buffer)?;
        if let Some(linear) = &self.linear {
            for (v, l) in self.buffer.iter_mut().zip(linear) {
                *v = l.factor * *v + l.offset;
            }
        }
        Ok(())
    }
}

/// One component's recorded Reals: read with one fmi2GetReal into `values`, then put into their columns.
#[derive(Default)]
struct RecordedReals {
    slave: usize,
    refs: Reals,
    columns: Vec<usize>,
    values: Vec<f64>,
}

/// Which side of an event a row shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Side {
    Before,
    After,
}

/// The rows at the model-exchange members' events ([`SystemSpec::event_rows`]), recorded as the solver meets
/// them and written before the next communication point's row.
struct EventRows {
    recorder: Recorder,
    row: Vec<Value>,
    rows: Vec<(f64, Side, Vec<Value>)>,
}

struct Recorder {
    reals: Vec<RecordedReals>,
    others: Vec<(usize, ScalarVariable, usize)>,
    width: usize,
    /// The columns' names (the sink's header, and the error about a value that is not finite).
    names: Vec<String>,
}

pub struct System {
    slaves: Vec<Slave>,
    /// Per component: its step in base steps.
    decimation: Vec<u64>,
    links: Vec<Link>,
    groups: Vec<RealGroup>,
    /// Per component: the Real groups and the other links that feed its inputs (decided once, used every step).
    inputs: Vec<(Vec<usize>, Vec<usize>)>,
    /// The model-exchange components and their solver, if there are any.
    continuous: Option<Continuous>,
    /// The order in which one pass of [`System::pass_to_members`] settles every input of the model-exchange
    /// members (at most one of them feeds through), or None: as many passes as members.
    member_order: Option<Vec<usize>>,
    /// Whether the model-exchange members may take discrete inputs now (initialization and event mode: the
    /// standard allows Integer, Boolean and discrete Real inputs of model exchange only there), and whether one
    /// changed while they could not, so that an event is due before they go on.
    discrete_settable: bool,
    input_event: bool,
    feeds: Feeds,
    /// While a run records event rows: the rows so far since the last communication point.
    events: Option<EventRows>,
    spec: SystemSpec,
}

impl System {
    /// Opens and instantiates every component and checks every connection and value name.
    pub fn new(spec: SystemSpec) -> Result<System> {
        let fmus = open_fmus(&spec)?;
        System::with_fmus(spec, &fmus)
    }

    /// [`System::new`] with the components' FMUs already open (`fmus[i]` for `spec.components[i]`): a fresh
    /// instance of each, without extracting or loading anything again.
    pub fn with_fmus(spec: SystemSpec, fmus: &[Rc<Fmu>]) -> Result<System> {
        for (what, t) in [("start", spec.start), ("stop", spec.stop)] {
            if !t.is_finite() {
                return Err(fail!("the {what} time must be a finite number, got {t}"));
            }
        }
        if !(spec.step > 0.0 && spec.step.is_finite()) {
            return Err(fail!("the communication step must be > 0 and finite, got {}", spec.step));
        }
        if !(spec.stop >= spec.start) {
            return Err(fail!("the stop time {} is before the start time {}", spec.stop, spec.start));
        }
        let mut slaves = vec![];
        for (c, fmu) in spec.components.iter().zip(fmus) {
            if slaves.iter().any(|s: &Slave| s.name == c.name) {
                return Err(fail!("two components are named {}", c.name));
            }
            // An FMU that serves model exchange alone runs so without being asked.
            let interface = match (c.interface, &fmu.co_simulation, &fmu.model_exchange) {
                (Interface::CoSimulation, None, Some(_)) => Interface::ModelExchange,
                (interface, _, _) => interface,
            };
            let slave = Slave::instantiate(fmu.clone(), &c.name, spec.log_all, interface)?;
            for connector in &c.connectors {
                check_connector(&slave, connector)?;
            }
            slaves.push(slave);
        }
        let decimation =
            spec.components.iter().map(|c| decimation_factor(c, spec.step)).collect::<Result<Vec<u64>>>()?;
        let mut links = vec![];
        // Which connection feeds each input so far: a second source on one input is refused, naming both.
        let mut fed_by: Vec<((usize, u32), &ConnectionSpec)> = vec![];
        for c in &spec.connections {
            let made = Self::links(&slaves, c, &decimation).context(|| format!("{}: connection {c}", c.origin))?;
            for l in &made {
                let input = (l.dst, l.dst_var.value_reference);
                if let Some((_, first)) = fed_by.iter().find(|(i, _)| *i == input) {
                    return Err(fail!(
                        "{}: connection {c}: {}.{} is fed already by {first} ({}); an input takes one source",
                        c.origin,
                        c.to.0,
                        l.dst_var.name,
                        first.origin
                    ));
                }
                fed_by.push((input, c));
            }
            links.extend(made);
        }
        // A value given for an input a connection feeds would be overwritten at the first exchange.
        for (index, (slave, component)) in slaves.iter().zip(&spec.components).enumerate() {
            for setting in &component.values {
                let Ok(var) = slave.variable(&setting.variable) else { continue };
                let input = (index, var.value_reference);
                if let Some((_, c)) = fed_by.iter().find(|(i, _)| *i == input) {
                    return Err(fail!(
                        "{}: {}.{} is fed by the connection {c} ({}): a value set for it would be overwritten at the first exchange",
                        setting.origin,
                        component.name,
                        var.name,
                        c.origin
                    ));
                }
            }
        }
        let mut groups: Vec<RealGroup> = vec![];
        for l in links.iter().filter(|l| l.src_var.var_type == VarType::Real) {
            let k = match groups.iter().position(|g| g.src == l.src && g.dst == l.dst) {
                Some(k) => k,
                None => {
                    groups.push(RealGroup { src: l.src, dst: l.dst, period: l.period, ..RealGroup::default() });
                    groups.len() - 1
                }
            };
            let g = &mut groups[k];
            g.src_refs.push(l.src_var.value_reference);
            g.dst_refs.push(l.dst_var.value_reference);
            g.buffer.push(0.0);
            if let Some(linear) = l.linear {
                let identity = Linear { factor: 1.0, offset: 0.0 };
                let each = g.linear.get_or_insert_with(|| vec![identity; g.buffer.len() - 1]);
                each.push(linear);
            } else if let Some(each) = &mut g.linear {
                each.push(Linear { factor: 1.0, offset: 0.0 });
            }
        }
        for g in &mut groups {
            slaves[g.src].prepare(&mut g.src_refs);
            slaves[g.dst].prepare(&mut g.dst_refs);
        }
        links.retain(|l| l.src_var.var_type != VarType::Real);
        let inputs = (0..slaves.len())
            .map(|i| {
                let groups = groups.iter().enumerate().filter(|(_, g)| g.dst == i).map(|(k, _)| k).collect();
                let others = links.iter().enumerate().filter(|(_, l)| l.dst == i).map(|(k, _)| k).collect();
                (groups, others)
            })
            .collect();
        let continuous = Self::continuous(&slaves, &spec, &decimation)?;
        let member_order = continuous.as_ref().and_then(|c| one_pass_order(&slaves, c.members()));
        let connected: Vec<(usize, u32)> = fed_by.iter().map(|(input, _)| *input).collect();
        let feeds = match &spec.input {
            Some(table) => Self::feeds(&slaves, table, &connected)?,
            None => Feeds::default(),
        };
        let system = System {
            slaves,
            decimation,
            links,
            groups,
            inputs,
            continuous,
            member_order,
            discrete_settable: true,
            input_event: false,
            feeds,
            events: None,
            spec,
        };
        for (slave, c) in system.slaves.iter().zip(&system.spec.components) {
            for s in &c.values {
                slave.variable(&s.variable).and_then(|v| parse_value(v, &s.value)).context(|| s.origin.clone())?;
            }
        }
        system.recorder().map(drop)?;
        Ok(system)
    }

    /// What each column of the input table feeds: `component.variable` (or the variable alone with one
    /// component), which must be an input that no connection sets, and not a String.
    fn feeds(slaves: &[Slave], table: &InputTable, connected: &[(usize, u32)]) -> Result<Feeds> {
        let names: Vec<&str> = slaves.iter().map(|s| s.name.as_str()).collect();
        let mut feeds = Feeds::default();
        for (column, name) in table.columns.iter().enumerate() {
            // The file's own column: an array's, not the element's.
            let shown = table.elements[column].as_ref().map_or(name.as_str(), |(array, _)| array.as_str());
            let at = || format!("{}: column {} ({shown})", table.origin, table.file_columns[column]);
            let (component, variable) = qualified(name, &names, "--input", name).context(at)?;
            let slave = names.iter().position(|&n| n == component).expect("qualified names a component");
            let var = match &table.elements[column] {
                None => slaves[slave].variable(&variable).context(at)?.clone(),
                // An element of an array column (FMI 3.0's convention): the array's element in row-major order,
                // the array as long as the file's cells.
                Some((column_name, k)) => {
                    let (_, array) = qualified(column_name, &names, "--input", column_name).context(at)?;
                    let all = slaves[slave].elements(&array).context(at)?;
                    let given =
                        table.elements.iter().filter(|e| e.as_ref().is_some_and(|(a, _)| a == column_name)).count();
                    if all.len() != given {
                        return Err(fail!("{}: {array} has {} elements, the file gives {given}", at(), all.len()));
                    }
                    all[*k].clone()
                }
            };
            if var.causality != Causality::Input {
                return Err(fail!("{}: {name} is not an input (causality {})", at(), var.causality.word()));
            }
            if connected.contains(&(slave, var.value_reference)) {
                return Err(fail!("{}: {name} is set by a connection already", at()));
            }
            // A discrete Real is held as an Integer is, as fmpy does.
            let continuous = var.var_type == VarType::Real && var.variability == Variability::Continuous;
            match var.var_type {
                VarType::Real if continuous => match feeds.reals.iter_mut().find(|f| f.slave == slave) {
                    Some(f) => {
                        f.refs.push(var.value_reference);
                        f.columns.push(column);
                        f.values.push(0.0);
                    }
                    None => {
                        let mut f = RealFeed { slave, columns: vec![column], values: vec![0.0], ..Default::default() };
                        f.refs.push(var.value_reference);
                        feeds.reals.push(f);
                    }
                },
                VarType::String => {
                    let what = Kind::of(&var).described();
                    return Err(fail!("{}: {name} is {what}, which an input file cannot give", at()));
                }
                _ => {
                    Self::check_discrete_column(table, column, &var)?;
                    feeds.discrete.push((slave, var, column, None));
                }
            }
        }
        for f in &mut feeds.reals {
            slaves[f.slave].prepare(&mut f.refs);
        }
        Ok(feeds)
    }

    /// Refuses a value in column `column` that `var` (an integer, a Boolean or a discrete Real) cannot hold,
    /// naming the line, with the check every way into an FMU makes ([`Kind`]): a Boolean is 0 or 1 (`true`,
    /// `false`), an integer a whole number within its exact type's range.
    fn check_discrete_column(table: &InputTable, column: usize, var: &ScalarVariable) -> Result<()> {
        let kind = Kind::of(var);
        let Some(k) = (0..table.times.len()).find(|&k| table.exact(k, column, kind).is_none()) else { return Ok(()) };
        let (line, file_column, name) = (table.lines[k], table.file_columns[column], &table.columns[column]);
        Err(fail!(
            "{}: line {line}, column {file_column} ({name}): {} is {}, and {} is not one",
            table.origin,
            var.name,
            kind.described(),
            table.shown(k, column)
        ))
    }

    /// Sets every input the table feeds to its value at `t` (Reals interpolated, the others held). Allocates
    /// nothing.
    fn feed(&mut self, t: f64) -> Result<()> {
        self.feed_reals(t, false)?;
        self.feed_discrete(t, false)
    }

    /// Sets the discrete inputs the table feeds to their values held at `t`: all of them, or (`members_only`)
    /// those of the model-exchange members, in an event iteration.
    fn feed_discrete(&mut self, t: f64, members_only: bool) -> Result<()> {
        let Some(table) = self.spec.input.as_ref().filter(|_| !self.feeds.discrete.is_empty()) else { return Ok(()) };
        let row = table.row_at(t);
        let gate = DiscreteGate { slaves: &self.slaves, settable: self.discrete_settable };
        for (slave, var, column, last) in &mut self.feeds.discrete {
            if members_only && self.slaves[*slave].interface != Interface::ModelExchange {
                continue;
            }
            // Checked when the table was read (check_discrete_column).
            let Some(value) = table.exact(row, *column, Kind::of(var)) else {
                return Err(fail!("{}: {} at t = {t}: not a value of its type", table.origin, var.name));
            };
            self.input_event |=
                gate.set(*slave, var, &value, last).context(|| format!("{} at t = {t}", table.origin))?;
        }
        Ok(())
    }

    /// Sets the continuous Real inputs the table feeds to their values at `t`: all of them, or (`members_only`)
    /// those of the model-exchange members, which the solver evaluates between communication points, so that
    /// a continuous-time result does not depend on the output step. Allocates nothing.
    fn feed_reals(&mut self, t: f64, members_only: bool) -> Result<()> {
        let Some(table) = &self.spec.input else { return Ok(()) };
        let row = table.row_at(t);
        for f in &mut self.feeds.reals {
            let slave = &self.slaves[f.slave];
            if members_only && slave.interface != Interface::ModelExchange {
                continue;
            }
            for (v, &column) in f.values.iter_mut().zip(&f.columns) {
                *v = table.value_from(row, column, t, false);
            }
            slave.set_reals(&f.refs, &f.values)?;
        }
        Ok(())
    }

    /// The model-exchange components, each with its parts of the joint state and indicator vectors; they take
    /// no step of their own (the solver stops at every base communication point).
    fn continuous(slaves: &[Slave], spec: &SystemSpec, decimation: &[u64]) -> Result<Option<Continuous>> {
        let mut members = vec![];
        let (mut n, mut nz) = (0, 0);
        for (i, s) in slaves.iter().enumerate().filter(|(_, s)| s.interface == Interface::ModelExchange) {
            if decimation[i] != 1 {
                return Err(fail!(
                    "component {}: a model-exchange component takes no step of its own (the solver's steps are its own)",
                    s.name
                ));
            }
            let d = &s.fmu.description;
            let (states, indicators) = (d.model_structure.derivatives.len(), d.number_of_event_indicators as usize);
            members.push(Member { slave: i, states: n..n + states, indicators: nz..nz + indicators });
            (n, nz) = (n + states, nz + indicators);
        }
        if members.is_empty() {
            return Ok(None);
        }
        let tolerance = model_exchange_tolerance(spec.tolerance, members.iter().map(|m| &slaves[m.slave]));
        Continuous::new(members, tolerance, spec.solver).map(Some)
    }

    /// The counters of the model-exchange solver (None without model-exchange components).
    pub fn solver_statistics(&self) -> Option<super::continuous::Statistics> {
        self.continuous.as_ref().map(|c| c.statistics)
    }

    /// Passes every connection into the model-exchange members: once, in [`one_pass_order`], where at most one
    /// member feeds through; else as many times as there are members, so that chains of direct feedthrough
    /// between them settle.
    fn pass_to_members(&mut self, members: &[Member]) -> Result<()> {
        if let Some(order) = self.member_order.take() {
            let passed = order.iter().try_for_each(|&k| self.propagate(members[k].slave, 0));
            self.member_order = Some(order);
            return passed;
        }
        for _ in 0..members.len() {
            for m in members {
                self.propagate(m.slave, 0)?;
            }
        }
        Ok(())
    }

    /// The links of connection `c`, checked: both ends exist, the source is an output, the target an input, and
    /// their types agree. An FMI 3.0 array connected to an array of the same size is a link per element.
    fn links(slaves: &[Slave], c: &ConnectionSpec, decimation: &[u64]) -> Result<Vec<Link>> {
        let (src, dst) = (component_index(slaves, &c.from.0)?, component_index(slaves, &c.to.0)?);
        let sources = slaves[src].elements(&c.from.1)?;
        let targets = slaves[dst].elements(&c.to.1)?;
        if sources.len() != targets.len() {
            return Err(fail!(
                "{}.{} has {} elements, {}.{} {}",
                c.from.0,
                c.from.1,
                sources.len(),
                c.to.0,
                c.to.1,
                targets.len()
            ));
        }
        let period = lcm(decimation[src], decimation[dst]);
        let mut links = vec![];
        for (src_var, dst_var) in sources.iter().zip(targets) {
            if src_var.var_type != dst_var.var_type {
                return Err(fail!("types differ ({} to {})", src_var.var_type.name(), dst_var.var_type.name()));
            }
            if c.linear.is_some() && src_var.var_type != VarType::Real {
                return Err(fail!(
                    "a linear transformation applies to Reals, and {}.{} is {}",
                    c.from.0,
                    src_var.name,
                    src_var.var_type.name()
                ));
            }
            if src_var.causality != Causality::Output {
                return Err(fail!(
                    "{}.{} is not an output (causality {})",
                    c.from.0,
                    src_var.name,
                    src_var.causality.word()
                ));
            }
            if dst_var.causality != Causality::Input {
                return Err(fail!(
                    "{}.{} is not an input (causality {})",
                    c.to.0,
                    dst_var.name,
                    dst_var.causality.word()
                ));
            }
            links.push(Link {
                src,
                src_var: src_var.clone(),
                dst,
                dst_var: dst_var.clone(),
                period,
                sample: None,
                last_set: None,
                linear: c.linear,
            });
        }
        Ok(links)
    }

    pub fn slaves(&self) -> &[Slave] {
        &self.slaves
    }

    /// The variables `text` names (see [`select`]), as (component index, variable).
    pub fn select(&self, text: &str) -> Result<Vec<(usize, ScalarVariable)>> {
        let components: Vec<(&str, &ModelDescription)> =
            self.slaves.iter().map(|s| (s.name.as_str(), &s.fmu.description)).collect();
        select(text, &components)
    }

    /// Every output of every component, or what `outputs` names (patterns expanded, each variable once, in the
    /// order named, the independent variable left out: it is the `time` column).
    fn recorded(&self) -> Result<Vec<(usize, ScalarVariable)>> {
        let Some(outputs) = &self.spec.outputs else {
            return Ok(self
                .slaves
                .iter()
                .enumerate()
                .flat_map(|(i, s)| s.fmu.description.outputs().filter(|v| !is_clock(v)).map(move |v| (i, v.clone())))
                .collect());
        };
        let mut wanted: Vec<(usize, ScalarVariable)> = vec![];
        for name in &outputs.names {
            for found in self.select(name).context(|| format!("{} {name}", outputs.origin))? {
                // The independent variable (FMI 3.0's `time`) is the first column already.
                if found.1.causality == Causality::Independent {
                    continue;
                }
                if !wanted.iter().any(|w| w.0 == found.0 && w.1.name == found.1.name) {
                    wanted.push(found);
                }
            }
        }
        Ok(wanted)
    }

    /// The FMI 3.0 Clocks the outputs asked for would include and the recorder leaves out (they have no value
    /// between ticks): every such output when none are named, else those a pattern matches (a Clock named
    /// exactly is refused).
    fn unrecorded(&self) -> Vec<String> {
        let components: Vec<&str> = self.slaves.iter().map(|s| s.name.as_str()).collect();
        let mut left_out = vec![];
        for (i, s) in self.slaves.iter().enumerate() {
            for v in s.fmu.description.variables.iter().filter(|v| is_clock(v)) {
                let asked = match &self.spec.outputs {
                    None => v.causality == Causality::Output,
                    Some(outputs) => outputs.names.iter().any(|n| {
                        split_qualified(n, components.iter().copied())
                            .is_some_and(|(c, pattern)| c == s.name && is_pattern(pattern) && matches(pattern, &v.name))
                    }),
                };
                if asked {
                    left_out.push(self.column_name(i, v));
                }
            }
        }
        left_out
    }

    /// A recorded variable's column: its name alone with one component, else `component.variable`.
    fn column_name(&self, slave: usize, v: &ScalarVariable) -> String {
        if self.slaves.len() == 1 {
            v.name.clone()
        } else {
            format!("{}.{}", self.slaves[slave].name, v.name)
        }
    }

    fn recorder(&self) -> Result<Recorder> {
        let wanted = self.recorded()?;
        let names: Vec<String> = wanted.iter().map(|(i, v)| self.column_name(*i, v)).collect();
        let mut rec = Recorder { reals: vec![], others: vec![], width: wanted.len(), names };
        for (col, (i, v)) in wanted.into_iter().enumerate() {
            if v.var_type == VarType::Real {
                match rec.reals.iter_mut().find(|r| r.slave == i) {
                    Some(r) => {
                        r.refs.push(v.value_reference);
                        r.columns.push(col);
                        r.values.push(0.0);
                    }
                    None => {
                        let mut r =
                            RecordedReals { slave: i, columns: vec![col], values: vec![0.0], ..Default::default() };
                        r.refs.push(v.value_reference);
                        rec.reals.push(r);
                    }
                }
            } else {
                rec.others.push((i, v, col));
            }
        }
        for r in &mut rec.reals {
            self.slaves[r.slave].prepare(&mut r.refs);
        }
        Ok(rec)
    }

    /// Records the row at event time `t` on its `side`, where the run records event rows.
    fn record_event_row(&mut self, t: f64, side: Side) -> Result<()> {
        let Some(mut events) = self.events.take() else { return Ok(()) };
        let recorded = self.record(&mut events.recorder, &mut events.row, t);
        if recorded.is_ok() {
            events.rows.push((t, side, events.row.clone()));
        }
        self.events = Some(events);
        recorded
    }

    /// Writes the event rows met between the communication points `from` and `to` to `sink`, each counted in
    /// `report`, leaving out the ones a communication point's row shows: the row before an event at `from` where
    /// that point was recorded (its row was taken before the inputs at `from` were set), and the row after an
    /// event at `to` where that point will be (its row is taken after the event). Whether the sink wants more.
    fn write_event_rows(
        &mut self,
        (from, from_recorded): (f64, bool),
        (to, to_recorded): (f64, bool),
        report: &mut RunReport,
        sink: &mut impl Sink,
    ) -> Result<bool> {
        let Some(events) = self.events.as_mut() else { return Ok(true) };
        let at = |a: f64, b: f64| (a - b).abs() <= resolution(b);
        for (time, side, values) in events.rows.drain(..) {
            let shown = match side {
                Side::Before => from_recorded && at(time, from),
                Side::After => to_recorded && at(time, to),
            };
            if shown {
                continue;
            }
            report.rows += 1;
            if !sink.row(time, &values)? {
                return Ok(false);
            }
        }
        Ok(true)
    }

    /// Reads the recorded variables at time `t` into `row`: one fmi2GetReal per component, nothing allocated. A
    /// Real that is not finite is an error naming it, unless the spec allows them.
    fn record(&self, rec: &mut Recorder, row: &mut [Value], t: f64) -> Result<()> {
        for r in &mut rec.reals {
            self.slaves[r.slave].get_reals(&r.refs, &mut r.values)?;
            for (&c, &v) in r.columns.iter().zip(&r.values) {
                if !v.is_finite() && !self.spec.allow_nonfinite {
                    return Err(Error::Invalid(format!(
                        "{} is {v} at t = {t} (--allow-nonfinite records such values and goes on)",
                        rec.names[c]
                    )));
                }
                row[c] = Value::Real(v);
            }
        }
        for (i, var, col) in &rec.others {
            row[*col] = self.slaves[*i].get(var)?;
        }
        Ok(())
    }

    /// Records the row at `t` into `sink` and counts it in `report`; whether the sink wants more rows.
    fn emit(
        &self,
        rec: &mut Recorder,
        row: &mut [Value],
        t: f64,
        report: &mut RunReport,
        sink: &mut impl Sink,
    ) -> Result<bool> {
        self.record(rec, row, t)?;
        report.rows += 1;
        report.end_time = t;
        sink.row(t, row)
    }

    /// Sets the inputs of component `dst` from their sources' current outputs, for the connections due at base
    /// point `tick` (all of them at 0): one fmi2GetReal and one fmi2SetReal per connected pair.
    fn propagate(&mut self, dst: usize, tick: u64) -> Result<()> {
        let (groups, links) = &self.inputs[dst];
        for &k in groups {
            let g = &mut self.groups[k];
            if tick.is_multiple_of(g.period) {
                g.read(&self.slaves)?;
                self.slaves[g.dst].set_reals(&g.dst_refs, &g.buffer)?;
            }
        }
        let gate = DiscreteGate { slaves: &self.slaves, settable: self.discrete_settable };
        for &k in links {
            let l = &mut self.links[k];
            if tick.is_multiple_of(l.period) {
                let v = self.slaves[l.src].get(&l.src_var)?;
                self.input_event |= gate.set(l.dst, &l.dst_var, &v, &mut l.last_set)?;
            }
        }
        Ok(())
    }

    /// Every connection due at `tick`, as many passes as there are components, so that chains of direct
    /// feedthrough settle.
    fn propagate_all(&mut self, tick: u64) -> Result<()> {
        for _ in 0..self.slaves.len().max(1) {
            for dst in 0..self.slaves.len() {
                self.propagate(dst, tick)?;
            }
        }
        Ok(())
    }

    /// The sampled exchange at `tick`: every due connection's source is read first, then every target is set.
    fn exchange_sampled(&mut self, tick: u64) -> Result<()> {
        for g in self.groups.iter_mut().filter(|g| tick.is_multiple_of(g.period)) {
            g.read(&self.slaves)?;
        }
        for l in self.links.iter_mut().filter(|l| tick.is_multiple_of(l.period)) {
            l.sample = Some(self.slaves[l.src].get(&l.src_var)?);
        }
        for g in self.groups.iter().filter(|g| tick.is_multiple_of(g.period)) {
            self.slaves[g.dst].set_reals(&g.dst_refs, &g.buffer)?;
        }
        let gate = DiscreteGate { slaves: &self.slaves, settable: self.discrete_settable };
        for l in self.links.iter_mut().filter(|l| tick.is_multiple_of(l.period)) {
            if let Some(v) = &l.sample {
                self.input_event |= gate.set(l.dst, &l.dst_var, v, &mut l.last_set)?;
            }
        }
        Ok(())
    }

    /// Each component's communication step in base steps.
    pub fn decimation(&self) -> &[u64] {
        &self.decimation
    }

    /// The recorded columns' names (`component.variable`, or the variable alone with one component).
    pub fn recorded_names(&self) -> Result<Vec<String>> {
        Ok(self.recorder()?.names)
    }

    /// The whole FMI 3.0 arrays among the recorded columns: each run of columns that holds every element of one
    /// array in order, with the array's name as a column would carry it (for [`super::sinks::CsvWriter::join_arrays`]).
    pub fn recorded_arrays(&self) -> Result<Vec<super::sinks::ArrayColumns>> {
        let wanted = self.recorded()?;
        let mut arrays = vec![];
        let mut k = 0;
        while k < wanted.len() {
            let (slave, v) = &wanted[k];
            let whole = v.fmi3.as_ref().filter(|a| a.element == 0 && a.len > 1).and_then(|a| {
                let run = wanted.get(k..k + a.len)?;
                run.iter()
                    .enumerate()
                    .all(|(e, (s, w))| {
                        s == slave
                            && w.fmi3.as_ref().is_some_and(|b| b.value_reference == a.value_reference && b.element == e)
                    })
                    .then_some(a.len)
            });
            match whole {
                Some(len) => {
                    let column = self.column_name(*slave, v);
                    let name = column.rsplit_once('[').map_or(column.as_str(), |(base, _)| base).to_owned();
                    arrays.push(super::sinks::ArrayColumns { name, first: k, len });
                    k += len;
                }
                None => k += 1,
            }
        }
        Ok(arrays)
    }

    /// Sets every component's start values, initializes it, and settles the connections at the start time; a
    /// model-exchange component may ask to end the simulation right there.
    fn initialize(&mut self) -> Result<Option<EndRequest>> {
        let (start, stop) = (self.spec.start, self.spec.stop);
        for (slave, c) in self.slaves.iter().zip(&self.spec.components) {
            // The run's tolerance, else the one the FMU was made for (as fmpy passes it); model exchange gets
            // the solver's.
            let tolerance = match (slave.interface, &self.continuous) {
                (Interface::ModelExchange, Some(continuous)) => Some(continuous.tolerance()),
                _ => self.spec.tolerance.or(slave.fmu.description.default_experiment.tolerance),
            };
            slave.setup_experiment(Experiment { start, stop: Some(stop), tolerance })?;
            for s in &c.values {
                let v = slave.variable(&s.variable)?;
                slave.set(v, &parse_value(v, &s.value)?).context(|| s.origin.clone())?;
            }
        }
        for s in &self.slaves {
            s.enter_initialization_mode()?;
        }
        self.feed(start)?;
        self.propagate_all(0)?;
        for s in &self.slaves {
            s.exit_initialization_mode()?;
        }
        self.start_continuous(start)
    }

    /// Runs `f` on the model-exchange solver and the system (the solver is lent out meanwhile); `None` without
    /// model-exchange components.
    fn with_continuous<T>(&mut self, f: impl FnOnce(&mut Continuous, &mut System) -> Result<T>) -> Option<Result<T>> {
        let mut continuous = self.continuous.take()?;
        let result = f(&mut continuous, self);
        self.continuous = Some(continuous);
        Some(result)
    }

    /// The slave indices of the model-exchange members.
    fn members(&self) -> Vec<usize> {
        self.continuous.as_ref().map(|c| c.members.iter().map(|m| m.slave).collect()).unwrap_or_default()
    }

    /// The model-exchange members' first event iteration, their states and nominals read; a member may ask
    /// to end the simulation there.
    fn start_continuous(&mut self, start: f64) -> Result<Option<EndRequest>> {
        let started = self.with_continuous(|c, system| {
            let n = c.members.last().map_or(0, |m| m.states.end);
            let (mut x, mut nominal) = (vec![0.0; n], vec![1.0; n]);
            for m in &c.members {
                system.slaves[m.slave].get_continuous_states(&mut x[m.states.clone()])?;
                system.slaves[m.slave].get_nominals(&mut nominal[m.states.clone()])?;
            }
            c.start(system, start, x, nominal)
        });
        Ok(started.transpose()?.flatten().map(|slave| self.end_request(slave, start)))
    }

    /// What component `slave`'s request to end the simulation at `at` says.
    fn end_request(&self, slave: usize, at: f64) -> EndRequest {
        EndRequest { component: self.slaves[slave].name.clone(), at, log: self.slaves[slave].log_tail(3) }
    }

    /// Integrates the model-exchange members from `t` to `t + h` (their inputs from co-simulation components
    /// held). A member that asks to end the simulation ends the run there; a solver that cannot go on is a
    /// discard (as a co-simulation FMU that cannot take its step), and every member is held from then on.
    fn advance_continuous(&mut self, t: f64, h: f64, held: &mut [bool], report: &mut RunReport) -> Result<()> {
        if std::mem::take(&mut self.input_event) {
            // A discrete input of a member changed at this communication point: it is set in event mode.
            let ended = self.with_continuous(|c, system| c.input_event(system, t)).transpose()?.flatten();
            if let Some(slave) = ended {
                report.ended_by = Some(self.end_request(slave, t));
                return Ok(());
            }
        }
        let Some(advanced) = self.with_continuous(|c, system| c.advance(system, t, t + h)) else { return Ok(()) };
        let Some(stop) = advanced? else { return Ok(()) };
        match stop {
            Stop::Terminated { slave, at } => report.ended_by = Some(self.end_request(slave, at)),
            Stop::Stuck { at, reason } => {
                let members = self.members();
                for &i in &members {
                    held[i] = true;
                }
                let names: Vec<&str> = members.iter().map(|&i| self.slaves[i].name.as_str()).collect();
                let component = format!("the model-exchange components ({})", names.join(", "));
                report.discarded.push(Discard { component, time: t, last_successful_time: at, log: vec![reason] });
            }
        }
        Ok(())
    }

    /// The number of base steps to the stop time, and whether the last one is shortened to land on it.
    fn steps(&self) -> Result<(u64, bool)> {
        let (start, stop, step) = (self.spec.start, self.spec.stop, self.spec.step);
        let span = stop - start;
        let full_steps = ((span / step) * (1.0 + 1e-12)).floor() as u64;
        let remainder = span - full_steps as f64 * step;
        let uneven = remainder > 1e-9 * step;
        // A slow component's last step must end at the stop time, like everyone's.
        for (c, &d) in self.spec.components.iter().zip(&self.decimation) {
            if d > 1 && (uneven || !full_steps.is_multiple_of(d)) {
                return Err(fail!(
                    "component {}: the run from {start} to {stop} s is not a whole number of its steps ({} s); choose a stop time at a multiple of it",
                    c.name,
                    d as f64 * step
                ));
            }
        }
        let last_short = uneven && self.slaves.iter().all(Slave::can_handle_variable_step);
        Ok((full_steps + last_short as u64, last_short))
    }

    /// Steps every component due at base point `k` from `t` by `h` (a slow component by its own step); a
    /// component that discards is held from then on and added to the report's discards, and the first that asks
    /// to end the simulation is its `ended_by` (the components after it in this round still step). Whether any
    /// discarded.
    fn step_components(&mut self, k: u64, t: f64, h: f64, held: &mut [bool], report: &mut RunReport) -> Result<bool> {
        let gauss_seidel = self.spec.schedule == Schedule::GaussSeidel;
        let before = report.discarded.len();
        let first_member = self.continuous.as_ref().and_then(|c| c.members.first()).map(|m| m.slave);
        for i in 0..held.len() {
            let d = self.decimation[i];
            if held[i] || !k.is_multiple_of(d) {
                continue;
            }
            if self.slaves[i].interface == Interface::ModelExchange {
                // The model-exchange members advance together, in the place of the first of them.
                if Some(i) == first_member {
                    if gauss_seidel {
                        // By index: the step loop allocates nothing.
                        for j in 0..self.continuous.as_ref().map_or(0, |c| c.members.len()) {
                            let m = self.continuous.as_ref().expect("counted above").members[j].slave;
                            self.propagate(m, k)?;
                        }
                    }
                    self.advance_continuous(t, h, held, report)?;
                }
                continue;
            }
            if gauss_seidel {
                self.propagate(i, k)?;
            }
            let h = if d == 1 { h } else { d as f64 * self.spec.step };
            match self.slaves[i].do_step(t, h)? {
                StepOutcome::Completed => {}
                StepOutcome::Discarded { last_successful_time } => {
                    held[i] = true;
                    let (component, log) = (self.slaves[i].name.clone(), self.slaves[i].log_tail(3));
                    report.discarded.push(Discard { component, time: t, last_successful_time, log });
                }
                StepOutcome::Terminated { at } => {
                    if report.ended_by.is_none() {
                        report.ended_by = Some(self.end_request(i, at));
                    }
                }
            }
        }
        Ok(report.discarded.len() > before)
    }

    /// Initializes, steps to the stop time, terminates; every recorded row goes to `sink` as the run goes
    /// (every `output_interval`-th communication point, and the last), and `observer` hears of discards, of a
    /// component's request to end and of progress. A sink that returns `false` ends the run at that row; a
    /// component that asks to end the simulation ends it after a last row at the time it asked (the other
    /// components as that round of steps left them). The step loop allocates nothing.
    pub fn run(&mut self, sink: &mut impl Sink, observer: &mut dyn FnMut(&Event)) -> Result<RunReport> {
        let (report, held) = self.run_steps(sink, observer)?;
        for (s, held) in self.slaves.iter().zip(&held) {
            if !held {
                s.terminate()?;
            }
        }
        Ok(report)
    }

    /// [`System::run`] without terminating: every instance is left where the run ended (the model-exchange
    /// members at the stop time, in continuous-time mode, with their states and inputs there), for a caller
    /// that goes on with them, such as [`crate::linear`]. A run that did not reach the stop time (a discard,
    /// a component that asked to end) is an error naming why, since what is left is not the state at the stop.
    pub fn run_open(&mut self, sink: &mut impl Sink, observer: &mut dyn FnMut(&Event)) -> Result<RunReport> {
        let (report, _) = self.run_steps(sink, observer)?;
        if let Some(d) = report.discarded.first() {
            return Err(fail!("{d}: the run did not reach t = {}", self.spec.stop));
        }
        if let Some(e) = &report.ended_by {
            return Err(fail!("{e}: the run did not reach t = {}", self.spec.stop));
        }
        Ok(report)
    }

    /// The run's steps, the instances left as they are; which components were held (discarded).
    fn run_steps(&mut self, sink: &mut impl Sink, observer: &mut dyn FnMut(&Event)) -> Result<(RunReport, Vec<bool>)> {
        let mut rec = self.recorder()?;
        let left_out = self.unrecorded();
        if !left_out.is_empty() {
            observer(&Event::Unrecorded(&left_out));
        }
        sink.begin(&rec.names)?;
        let mut report = RunReport { complete: true, ended_by: self.initialize()?, ..RunReport::default() };
        let (start, stop, step) = (self.spec.start, self.spec.stop, self.spec.step);
        let (total, last_short) = self.steps()?;
        if !last_short && start + total as f64 * step < stop - 1e-9 * step {
            observer(&Event::EndsEarly { at: start + total as f64 * step, stop });
        }
        let interval = self.spec.output_interval.max(1);
        let mut row = vec![Value::Real(0.0); rec.width];
        if self.spec.event_rows && self.continuous.is_some() {
            let recorder = self.recorder()?;
            self.events = Some(EventRows { row: row.clone(), recorder, rows: vec![] });
        }
        let mut held = vec![false; self.slaves.len()];
        for k in 0..=total {
            // Ctrl-C or SIGTERM (once `interrupt::install` has run): the error unwinds through every owner, which
            // removes the partial CSV and the extracted FMUs. An atomic load every 256 steps costs nothing.
            if k % 256 == 0 {
                super::interrupt::check()?;
            }
            let t = if k == total && last_short { stop } else { start + k as f64 * step };
            if self.spec.schedule == Schedule::Jacobi {
                self.propagate_all(k)?;
            }
            // Once no component is left stepping, or one asked to end, there is nothing more to record: this row
            // is the last.
            let last = k == total || held.iter().all(|&h| h) || report.ended_by.is_some();
            if (k % interval == 0 || last) && !self.emit(&mut rec, &mut row, t, &mut report, sink)? {
                report.complete = false;
                break;
            }
            if last {
                break;
            }
            // The inputs at t, for the step from t (set after the row at t is recorded, as fmpy does).
            self.feed(t)?;
            if self.spec.schedule == Schedule::Sampled {
                self.exchange_sampled(k)?;
            }
            let h = if k + 1 == total && last_short { stop - t } else { step };
            let known = report.discarded.len();
            let discarded = self.step_components(k, t, h, &mut held, &mut report)?;
            let to = report.ended_by.as_ref().map_or(t + h, |e| e.at);
            let to_recorded = report.ended_by.is_some() || (k + 1) % interval == 0 || k + 1 == total;
            let from = (t, k % interval == 0);
            if !self.write_event_rows(from, (to, to_recorded), &mut report, sink)? {
                report.complete = false;
                break;
            }
            if discarded {
                for d in &report.discarded[known..] {
                    observer(&Event::Discarded(d));
                }
                report.complete = false;
                if self.spec.on_discard == OnDiscard::EndRun {
                    break;
                }
            }
            if let Some(at) = report.ended_by.as_ref().map(|e| e.at) {
                // The row at the time it asked to end (at t already recorded, if it went no further).
                if at > t {
                    self.emit(&mut rec, &mut row, at, &mut report, sink)?;
                }
                break;
            }
            if k % 4096 == 0 {
                observer(&Event::Progress { time: t + h, fraction: (k + 1) as f64 / total as f64 });
            }
        }
        if let Some(end) = &report.ended_by {
            observer(&Event::Ended(end));
        }
        Ok((report, held))
    }

    /// Every Real connection, one per connected pair of scalars (an array connection is one per element), in
    /// the order of the system's connections: what [`crate::linear`] couples the components' Jacobians with.
    pub fn real_connections(&self) -> Result<Vec<RealConnection>> {
        let mut out = vec![];
        for c in &self.spec.connections {
            for l in Self::links(&self.slaves, c, &self.decimation)? {
                if l.src_var.var_type == VarType::Real {
                    out.push(RealConnection {
                        from: (l.src, l.src_var),
                        to: (l.dst, l.dst_var),
                        factor: c.linear.map_or(1.0, |t| t.factor),
                        shown: format!("{c} ({})", c.origin),
                    });
                }
            }
        }
        Ok(out)
    }

    /// The spec the system was made from.
    pub fn spec(&self) -> &SystemSpec {
        &self.spec
    }
}

/// One Real scalar connection: `to = factor * from + offset` (1 and 0 without a linear transformation).
#[derive(Debug, Clone)]
pub struct RealConnection {
    /// The source's component index and variable.
    pub from: (usize, ScalarVariable),
    pub to: (usize, ScalarVariable),
    pub factor: f64,
    /// The connection as written and where (for errors).
    pub shown: String,
}

impl Rhs for System {
    fn derivatives(&mut self, members: &[Member], t: f64, x: &[f64], dx: &mut [f64]) -> Result<()> {
        for m in members {
            let s = &self.slaves[m.slave];
            s.set_time(t)?;
            s.set_continuous_states(&x[m.states.clone()])?;
        }
        self.feed_reals(t, true)?;
        self.pass_to_members(members)?;
        for m in members {
            self.slaves[m.slave].get_derivatives(&mut dx[m.states.clone()])?;
        }
        Ok(())
    }

    /// Exact for a single member that provides directional derivatives and feeds none of its own inputs: its
    /// inputs then come from co-simulation components and input files, which do not depend on its states, so
    /// d dx / d x is the FMU's own, a column per state. Otherwise none (a member's outputs feeding another's
    /// inputs add terms the FMUs' derivatives of states alone do not give).
    fn jacobian(&mut self, members: &[Member], _t: f64, x: &[f64], j: &mut DMatrix<f64>) -> Result<bool> {
        let [m] = members else { return Ok(false) };
        let s = &self.slaves[m.slave];
        let d = &s.fmu.description;
        let provides = d.model_exchange.as_ref().is_some_and(|me| me.provides_directional_derivative);
        // A connection from the member to itself (a Real one is in a group, any other a link) adds d inputs / d x.
        let feeds_itself = self.groups.iter().map(|g| (g.src, g.dst)).chain(self.links.iter().map(|l| (l.src, l.dst)));
        if !provides || feeds_itself.into_iter().any(|(src, dst)| src == m.slave && dst == m.slave) {
            return Ok(false);
        }
        debug_assert_eq!(x.len(), m.states.len());
        let derivatives: Vec<&ScalarVariable> =
            d.model_structure.derivatives.iter().map(|u| &d.variables[u.variable]).collect();
        let states = d.continuous_states();
        let (mut seed, mut column) = (vec![0.0; states.len()], vec![0.0; derivatives.len()]);
        for k in 0..states.len() {
            seed.fill(0.0);
            seed[k] = 1.0;
            s.directional_derivative(&derivatives, &states, &seed, &mut column)
                .context(|| format!("the Jacobian of {} for the BDF solver", s.name))?;
            for (i, c) in column.iter().enumerate() {
                j[(i, k)] = *c;
            }
        }
        Ok(true)
    }

    fn indicators(&mut self, members: &[Member], z: &mut [f64]) -> Result<()> {
        for m in members {
            self.slaves[m.slave].get_event_indicators(&mut z[m.indicators.clone()])?;
        }
        Ok(())
    }

    fn event_iteration(&mut self, members: &[Member], t: f64, enter: bool, x: &mut [f64]) -> Result<EventOutcome> {
        const ITERATIONS: usize = 100;
        if enter {
            // The time is set in continuous-time mode, before the event: after fmi2ExitInitializationMode the
            // members are in event mode at the start time already, and Dymola's FMUs refuse fmi2SetTime there.
            for m in members {
                self.slaves[m.slave].set_time(t)?;
            }
            self.record_event_row(t, Side::Before)?;
            for m in members {
                self.slaves[m.slave].enter_event_mode()?;
            }
        }
        // Discrete inputs are set in event mode: those that changed while the members were in continuous time.
        self.discrete_settable = true;
        self.feed_discrete(t, true)?;
        let mut outcome = EventOutcome::default();
        for iteration in 0.. {
            if iteration == ITERATIONS {
                return Err(fail!("the event iteration at t = {t} did not settle in {ITERATIONS} rounds"));
            }
            self.pass_to_members(members)?;
            let mut again = false;
            outcome.next_time_event = None;
            for m in members {
                let info = self.slaves[m.slave].new_discrete_states()?;
                again |= info.new_discrete_states_needed;
                if info.terminate {
                    outcome.terminate.get_or_insert(m.slave);
                }
                if info.states_changed {
                    self.slaves[m.slave].get_continuous_states(&mut x[m.states.clone()])?;
                }
                if let Some(te) = info.next_event_time {
                    outcome.next_time_event = Some(outcome.next_time_event.map_or(te, |e: f64| e.min(te)));
                }
            }
            if !again {
                break;
            }
        }
        self.discrete_settable = false;
        for m in members {
            self.slaves[m.slave].enter_continuous_time_mode()?;
        }
        if enter {
            self.record_event_row(t, Side::After)?;
        }
        Ok(outcome)
    }

    fn completed_step(&mut self, members: &[Member]) -> Result<(bool, Option<usize>)> {
        let (mut event, mut terminate) = (false, None);
        for m in members {
            let (e, t) = self.slaves[m.slave].completed_integrator_step()?;
            event |= e;
            if t {
                terminate.get_or_insert(m.slave);
            }
        }
        Ok((event, terminate))
    }
}
