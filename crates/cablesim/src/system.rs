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

use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::rc::Rc;
use std::time::Instant;

use super::error::{fail, Context, Result};
use super::fmu::Fmu;
use super::model_description::{ScalarVariable, VarType};
use super::slave::{parse_value, Slave, StepOutcome, Value};

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Schedule {
    GaussSeidel,
    Jacobi,
    /// Jacobi as libcosim and fmpy's `simulate_ssp` do it: at each communication point every output is read
    /// before any input is set, so a direct-feedthrough output reaches its targets computed from its previous
    /// inputs (a one-step delay through it) instead of settling as in [`Schedule::Jacobi`].
    Sampled,
}

#[derive(Debug, Clone)]
pub struct ComponentSpec {
    pub name: String,
    pub fmu: PathBuf,
    /// (variable, value text): start values and parameter overrides, set before initialization.
    pub values: Vec<(String, String)>,
    /// The component's communication step, a multiple of the system's (base) step; `None`: the base step.
    pub step: Option<f64>,
}

#[derive(Debug, Clone, PartialEq)]
pub struct ConnectionSpec {
    pub from: (String, String),
    pub to: (String, String),
}

#[derive(Debug, Clone)]
pub struct SystemSpec {
    pub components: Vec<ComponentSpec>,
    pub connections: Vec<ConnectionSpec>,
    pub start: f64,
    pub stop: f64,
    /// The base step: every component's step is a multiple of it (see [`ComponentSpec::step`]).
    pub step: f64,
    pub schedule: Schedule,
    /// `component.variable` names to record; `None`: every output of every component.
    pub outputs: Option<Vec<String>>,
    /// Print every log message of the FMUs (not just warnings and errors).
    pub log_all: bool,
    /// Show a progress bar when stderr is a terminal and the run takes over a second.
    pub progress: bool,
    /// Record every k-th communication point (1: all of them); the first and the last are always recorded.
    pub output_interval: u64,
}

/// Opens the FMU of every component of `spec`, in order (names checked once, in [`System::with_fmus`]).
pub fn open_fmus(spec: &SystemSpec) -> Result<Vec<Rc<Fmu>>> {
    spec.components.iter().map(|c| Fmu::open(&c.fmu).context(|| format!("component {}", c.name)).map(Rc::new)).collect()
}

/// Where a run's recorded rows go, as the run goes.
pub trait Sink {
    /// The recorded columns' names (without `time`), once before the first row.
    fn begin(&mut self, names: &[String]) -> Result<()>;
    /// One recorded communication point. `Ok(false)` ends the run at this time (normally: the FMUs are
    /// terminated); an error ends it with that error.
    fn row(&mut self, time: f64, values: &[f64]) -> Result<bool>;
}

/// Both sinks get every row; the run goes on while both want it to.
impl<A: Sink, B: Sink> Sink for (A, B) {
    fn begin(&mut self, names: &[String]) -> Result<()> {
        self.0.begin(names)?;
        self.1.begin(names)
    }

    fn row(&mut self, time: f64, values: &[f64]) -> Result<bool> {
        let a = self.0.row(time, values)?;
        let b = self.1.row(time, values)?;
        Ok(a && b)
    }
}

/// Recorded rows in memory, one vector per column (so no allocation per row): all columns, or only those
/// named in [`Results::keeping`].
#[derive(Debug, Clone, Default)]
pub struct Results {
    pub names: Vec<String>,
    pub times: Vec<f64>,
    pub columns: Vec<Vec<f64>>,
    keep: Option<Vec<String>>,
    /// For each kept column, its index in the recorded row.
    indices: Vec<usize>,
}

impl Results {
    /// Keeps only the named columns (the others are still recorded, for the sinks beside this one).
    pub fn keeping(names: &[String]) -> Results {
        Results { keep: Some(names.to_vec()), ..Results::default() }
    }

    pub fn column(&self, name: &str) -> Option<&[f64]> {
        let i = self.names.iter().position(|n| n == name)?;
        Some(&self.columns[i])
    }
}

impl Sink for Results {
    fn begin(&mut self, names: &[String]) -> Result<()> {
        let wanted: Vec<String> = self.keep.clone().unwrap_or_else(|| names.to_vec());
        self.indices = wanted
            .iter()
            .map(|w| names.iter().position(|n| n == w).ok_or_else(|| fail!("{w} is not recorded")))
            .collect::<Result<_>>()?;
        self.columns = vec![vec![]; wanted.len()];
        self.names = wanted;
        self.times.clear();
        Ok(())
    }

    fn row(&mut self, time: f64, values: &[f64]) -> Result<bool> {
        self.times.push(time);
        for (column, &i) in self.columns.iter_mut().zip(&self.indices) {
            column.push(values[i]);
        }
        Ok(true)
    }
}

/// The FMI cross-check CSV (first column `time`, quoted names), streamed through a buffer into
/// `<path>.partial` and renamed to `path` only by [`CsvWriter::finish`]; dropped unfinished, it removes the
/// partial file, so a failed run leaves nothing half-written under either name.
pub struct CsvWriter {
    path: PathBuf,
    partial: PathBuf,
    out: Option<std::fs::File>,
    /// Rows not yet written: filled in place and written in 64 KiB pieces (one copy, not two).
    buffer: Vec<u8>,
    rows: u64,
    digits: zmij::Buffer,
}

const CSV_CHUNK: usize = 1 << 16;

impl CsvWriter {
    pub fn create(path: &Path) -> Result<CsvWriter> {
        let partial = path.with_extension("csv.partial");
        let file = std::fs::File::create(&partial).map_err(|e| fail!("writing {}: {e}", partial.display()))?;
        Ok(CsvWriter {
            path: path.to_path_buf(),
            partial,
            out: Some(file),
            buffer: Vec::with_capacity(2 * CSV_CHUNK),
            rows: 0,
            digits: zmij::Buffer::new(),
        })
    }

    /// Writes the buffered rows to the file.
    fn flush(&mut self) -> Result<()> {
        use std::io::Write;
        let out = self.out.as_mut().expect("open until finish or drop");
        out.write_all(&self.buffer).map_err(|e| fail!("writing {}: {e}", self.partial.display()))?;
        self.buffer.clear();
        Ok(())
    }

    /// Keeps the rows written so far as `kept` (when a run fails midway: its last row says where it stopped);
    /// returns their number. If even that cannot be written, nothing is kept.
    pub fn keep_incomplete(self, kept: &Path) -> Result<u64> {
        self.close_as(kept)
    }

    /// Flushes and renames the file into place; returns the number of rows written.
    pub fn finish(self) -> Result<u64> {
        let path = self.path.clone();
        self.close_as(&path)
    }

    /// Flushes, closes and renames the partial file to `target`; on any failure removes it instead.
    fn close_as(mut self, target: &Path) -> Result<u64> {
        let flushed = self.flush();
        let file = self.out.take().expect("open until closed");
        drop(file);
        let done = flushed.and_then(|_| {
            std::fs::rename(&self.partial, target).map_err(|e| fail!("writing {}: {e}", target.display()))
        });
        if done.is_err() {
            let _ = std::fs::remove_file(&self.partial);
        }
        done.map(|_| self.rows)
    }
}

impl Drop for CsvWriter {
    fn drop(&mut self) {
        if self.out.take().is_some() {
            let _ = std::fs::remove_file(&self.partial);
        }
    }
}

impl Sink for CsvWriter {
    fn begin(&mut self, names: &[String]) -> Result<()> {
        let header: Vec<String> = std::iter::once("time")
            .chain(names.iter().map(String::as_str))
            .map(|n| format!("\"{}\"", n.replace('"', "\"\"")))
            .collect();
        self.buffer.extend_from_slice(header.join(",").as_bytes());
        self.buffer.push(b'\n');
        Ok(())
    }

    fn row(&mut self, time: f64, values: &[f64]) -> Result<bool> {
        // zmij's shortest round-trip formatting (five times std's speed here), straight into the buffer: a row
        // costs no allocation and one copy.
        self.buffer.extend_from_slice(self.digits.format(time).as_bytes());
        for &v in values {
            self.buffer.push(b',');
            self.buffer.extend_from_slice(self.digits.format(v).as_bytes());
        }
        self.buffer.push(b'\n');
        self.rows += 1;
        if self.buffer.len() >= CSV_CHUNK {
            self.flush()?;
        }
        Ok(true)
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
    pub discarded: Discarded,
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

/// Components that discarded a step: (name, last successful time, message).
pub type Discarded = Vec<(String, f64, String)>;

struct Link {
    src: usize,
    src_var: ScalarVariable,
    dst: usize,
    dst_var: ScalarVariable,
    /// Propagated at the base points that are multiples of this: lcm of both ends' decimation factors.
    period: u64,
    /// The source's value read by the sampled exchange, until it is set into the target.
    sample: Option<Value>,
}

/// Real links between one pair of components, moved with one fmi2GetReal and one fmi2SetReal.
struct RealGroup {
    src: usize,
    dst: usize,
    period: u64,
    src_refs: Vec<u32>,
    dst_refs: Vec<u32>,
    buffer: Vec<f64>,
}

/// One component's recorded Reals: read with one fmi2GetReal into `values`, then put into their columns.
struct RecordedReals {
    slave: usize,
    refs: Vec<u32>,
    columns: Vec<usize>,
    values: Vec<f64>,
}

struct Recorder {
    reals: Vec<RecordedReals>,
    others: Vec<(usize, ScalarVariable, usize)>,
    width: usize,
}

fn as_number(v: &Value) -> f64 {
    match v {
        Value::Real(x) => *x,
        Value::Integer(i) => *i as f64,
        Value::Boolean(b) => *b as u8 as f64,
        Value::String(_) => f64::NAN,
    }
}

pub struct System {
    slaves: Vec<Slave>,
    /// Per component: its step in base steps.
    decimation: Vec<u64>,
    links: Vec<Link>,
    groups: Vec<RealGroup>,
    /// Per component: the Real groups and the other links that feed its inputs (decided once, used every step).
    inputs: Vec<(Vec<usize>, Vec<usize>)>,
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
        if !(spec.step > 0.0 && spec.step.is_finite()) {
            return Err(fail!("the communication step must be > 0, got {}", spec.step));
        }
        if !(spec.stop >= spec.start) {
            return Err(fail!("the stop time {} is before the start time {}", spec.stop, spec.start));
        }
        let mut slaves = vec![];
        for (c, fmu) in spec.components.iter().zip(fmus) {
            if slaves.iter().any(|s: &Slave| s.name == c.name) {
                return Err(fail!("two components are named {}", c.name));
            }
            slaves.push(Slave::instantiate(fmu.clone(), &c.name, spec.log_all)?);
        }
        let decimation =
            spec.components.iter().map(|c| decimation_factor(c, spec.step)).collect::<Result<Vec<u64>>>()?;
        let index = |name: &str| {
            slaves
                .iter()
                .position(|s| s.name == name)
                .ok_or_else(|| fail!("connection names an unknown component {name}"))
        };
        let mut links = vec![];
        for c in &spec.connections {
            let (src, dst) = (index(&c.from.0)?, index(&c.to.0)?);
            let src_var = slaves[src]
                .variable(&c.from.1)
                .context(|| format!("connection {}.{} -> {}.{}", c.from.0, c.from.1, c.to.0, c.to.1))?
                .clone();
            let dst_var = slaves[dst]
                .variable(&c.to.1)
                .context(|| format!("connection {}.{} -> {}.{}", c.from.0, c.from.1, c.to.0, c.to.1))?
                .clone();
            let name = format!("{}.{} -> {}.{}", c.from.0, c.from.1, c.to.0, c.to.1);
            if src_var.var_type != dst_var.var_type {
                return Err(fail!(
                    "connection {name}: types differ ({} to {})",
                    src_var.var_type.name(),
                    dst_var.var_type.name()
                ));
            }
            if src_var.causality != "output" {
                return Err(fail!(
                    "connection {name}: {}.{} is not an output (causality {})",
                    c.from.0,
                    c.from.1,
                    src_var.causality
                ));
            }
            if dst_var.causality != "input" {
                return Err(fail!(
                    "connection {name}: {}.{} is not an input (causality {})",
                    c.to.0,
                    c.to.1,
                    dst_var.causality
                ));
            }
            links.push(Link {
                src,
                src_var,
                dst,
                dst_var,
                period: lcm(decimation[src], decimation[dst]),
                sample: None,
            });
        }
        let mut groups: Vec<RealGroup> = vec![];
        for l in links.iter().filter(|l| l.src_var.var_type == VarType::Real) {
            match groups.iter_mut().find(|g| g.src == l.src && g.dst == l.dst) {
                Some(g) => {
                    g.src_refs.push(l.src_var.value_reference);
                    g.dst_refs.push(l.dst_var.value_reference);
                    g.buffer.push(0.0);
                }
                None => groups.push(RealGroup {
                    src: l.src,
                    dst: l.dst,
                    period: l.period,
                    src_refs: vec![l.src_var.value_reference],
                    dst_refs: vec![l.dst_var.value_reference],
                    buffer: vec![0.0],
                }),
            }
        }
        links.retain(|l| l.src_var.var_type != VarType::Real);
        let inputs = (0..slaves.len())
            .map(|i| {
                let groups = groups.iter().enumerate().filter(|(_, g)| g.dst == i).map(|(k, _)| k).collect();
                let others = links.iter().enumerate().filter(|(_, l)| l.dst == i).map(|(k, _)| k).collect();
                (groups, others)
            })
            .collect();
        let system = System { slaves, decimation, links, groups, inputs, spec };
        for (slave, c) in system.slaves.iter().zip(&system.spec.components) {
            for (var, text) in &c.values {
                let v = slave.variable(var).context(|| format!("value for {}.{var}", c.name))?;
                parse_value(v, text).context(|| format!("value for {}.{var}", c.name))?;
            }
        }
        Ok(system)
    }

    pub fn slaves(&self) -> &[Slave] {
        &self.slaves
    }

    fn recorder(&self) -> Result<(Recorder, Vec<String>)> {
        let wanted: Vec<(usize, ScalarVariable)> = match &self.spec.outputs {
            None => self
                .slaves
                .iter()
                .enumerate()
                .flat_map(|(i, s)| {
                    s.fmu.description.outputs().filter(|v| v.var_type != VarType::String).map(move |v| (i, v.clone()))
                })
                .collect(),
            Some(names) => names
                .iter()
                .map(|n| {
                    let (c, v) = n.split_once('.').ok_or_else(|| fail!("output {n}: write component.variable"))?;
                    let i = self
                        .slaves
                        .iter()
                        .position(|s| s.name == c)
                        .ok_or_else(|| fail!("output {n}: unknown component {c}"))?;
                    let var = self.slaves[i].variable(v)?.clone();
                    if var.var_type == VarType::String {
                        return Err(fail!("output {n}: String variables cannot be written to the CSV"));
                    }
                    Ok((i, var))
                })
                .collect::<Result<_>>()?,
        };
        let single = self.slaves.len() == 1;
        let names = wanted
            .iter()
            .map(|(i, v)| if single { v.name.clone() } else { format!("{}.{}", self.slaves[*i].name, v.name) })
            .collect();
        let mut rec = Recorder { reals: vec![], others: vec![], width: wanted.len() };
        for (col, (i, v)) in wanted.into_iter().enumerate() {
            if v.var_type == VarType::Real {
                match rec.reals.iter_mut().find(|r| r.slave == i) {
                    Some(r) => {
                        r.refs.push(v.value_reference);
                        r.columns.push(col);
                        r.values.push(0.0);
                    }
                    None => rec.reals.push(RecordedReals {
                        slave: i,
                        refs: vec![v.value_reference],
                        columns: vec![col],
                        values: vec![0.0],
                    }),
                }
            } else {
                rec.others.push((i, v, col));
            }
        }
        Ok((rec, names))
    }

    /// Reads the recorded variables into `row`: one fmi2GetReal per component, nothing allocated.
    fn record(&self, rec: &mut Recorder, row: &mut [f64]) -> Result<()> {
        for r in &mut rec.reals {
            self.slaves[r.slave].get_real(&r.refs, &mut r.values)?;
            for (&c, &v) in r.columns.iter().zip(&r.values) {
                row[c] = v;
            }
        }
        for (i, var, col) in &rec.others {
            row[*col] = as_number(&self.slaves[*i].get(var)?);
        }
        Ok(())
    }

    /// Sets the inputs of component `dst` from their sources' current outputs, for the connections due at base
    /// point `tick` (all of them at 0): one fmi2GetReal and one fmi2SetReal per connected pair.
    fn propagate(&mut self, dst: usize, tick: u64) -> Result<()> {
        let (groups, links) = &self.inputs[dst];
        for &k in groups {
            let g = &mut self.groups[k];
            if tick.is_multiple_of(g.period) {
                self.slaves[g.src].get_real(&g.src_refs, &mut g.buffer)?;
                self.slaves[g.dst].set_real(&g.dst_refs, &g.buffer)?;
            }
        }
        for &k in links {
            let l = &self.links[k];
            if tick.is_multiple_of(l.period) {
                let v = self.slaves[l.src].get(&l.src_var)?;
                self.slaves[l.dst].set(&l.dst_var, &v)?;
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
            self.slaves[g.src].get_real(&g.src_refs, &mut g.buffer)?;
        }
        for l in self.links.iter_mut().filter(|l| tick.is_multiple_of(l.period)) {
            l.sample = Some(self.slaves[l.src].get(&l.src_var)?);
        }
        for g in self.groups.iter().filter(|g| tick.is_multiple_of(g.period)) {
            self.slaves[g.dst].set_real(&g.dst_refs, &g.buffer)?;
        }
        for l in self.links.iter().filter(|l| tick.is_multiple_of(l.period)) {
            if let Some(v) = &l.sample {
                self.slaves[l.dst].set(&l.dst_var, v)?;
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
        Ok(self.recorder()?.1)
    }

    /// Initializes, steps to the stop time, terminates; every recorded row goes to `sink` as the run goes
    /// (every `output_interval`-th communication point, and the last). The step loop allocates nothing.
    pub fn run(&mut self, sink: &mut impl Sink) -> Result<RunReport> {
        let (mut rec, names) = self.recorder()?;
        sink.begin(&names)?;
        let (start, stop, step) = (self.spec.start, self.spec.stop, self.spec.step);
        for (slave, c) in self.slaves.iter().zip(&self.spec.components) {
            slave.setup_experiment(start, Some(stop))?;
            for (var, text) in &c.values {
                let v = slave.variable(var)?;
                slave.set(v, &parse_value(v, text)?)?;
            }
        }
        for s in &self.slaves {
            s.enter_initialization_mode()?;
        }
        self.propagate_all(0)?;
        for s in &self.slaves {
            s.exit_initialization_mode()?;
        }
        let span = stop - start;
        let full_steps = ((span / step) * (1.0 + 1e-12)).floor() as u64;
        let remainder = span - full_steps as f64 * step;
        let variable = self.slaves.iter().all(Slave::can_handle_variable_step);
        let multi_rate = self.decimation.iter().any(|&d| d > 1);
        if multi_rate {
            // A slow component's last step must end at the stop time, like everyone's.
            for (c, &d) in self.spec.components.iter().zip(&self.decimation) {
                if d > 1 && (remainder > 1e-9 * step || !full_steps.is_multiple_of(d)) {
                    return Err(fail!(
                        "component {}: the run from {start} to {stop} s is not a whole number of its steps ({} s); choose a stop time at a multiple of it",
                        c.name,
                        d as f64 * step
                    ));
                }
            }
        }
        let last_short = remainder > 1e-9 * step && variable;
        if remainder > 1e-9 * step && !variable {
            eprintln!(
                "cablesim: stopping at t = {}: not every FMU can take the shorter last step to {stop}",
                start + full_steps as f64 * step
            );
        }
        let total = full_steps + last_short as u64;
        let interval = self.spec.output_interval.max(1);
        let jacobi = self.spec.schedule == Schedule::Jacobi;
        let sampled = self.spec.schedule == Schedule::Sampled;
        let mut report = RunReport::default();
        let mut row = vec![0.0; rec.width];
        let mut stopped = vec![false; self.slaves.len()];
        let mut all_stopped = false;
        let began = Instant::now();
        let show_progress = self.spec.progress && std::io::stderr().is_terminal();
        let mut last_draw = began;
        for k in 0..=total {
            // Ctrl-C or SIGTERM (once `interrupt::install` has run): the error unwinds through every owner, which
            // removes the partial CSV and the extracted FMUs. An atomic load every 256 steps costs nothing.
            if k % 256 == 0 {
                super::interrupt::check()?;
            }
            let t = if k == total && last_short { stop } else { start + k as f64 * step };
            if jacobi {
                self.propagate_all(k)?;
            }
            // Once no component is left stepping there is nothing more to record: this row is the last.
            let last = k == total || all_stopped;
            if k % interval == 0 || last {
                self.record(&mut rec, &mut row)?;
                report.rows += 1;
                report.end_time = t;
                if !sink.row(t, &row)? {
                    break;
                }
            }
            if last {
                break;
            }
            if sampled {
                self.exchange_sampled(k)?;
            }
            let h = if k + 1 == total && last_short { stop - t } else { step };
            for i in 0..self.slaves.len() {
                let d = self.decimation[i];
                if stopped[i] || !k.is_multiple_of(d) {
                    continue;
                }
                if !jacobi && !sampled {
                    self.propagate(i, k)?;
                }
                let h = if d == 1 { h } else { d as f64 * step };
                if let StepOutcome::Discarded { last_successful_time, terminated } = self.slaves[i].do_step(t, h)? {
                    stopped[i] = true;
                    let name = &self.slaves[i].name;
                    let message = if terminated {
                        format!(
                            "{name} asked to end the simulation at t = {last_successful_time} and is no longer stepped"
                        )
                    } else {
                        format!("{name} discarded the step from t = {t} and is no longer stepped (last successful time {last_successful_time})")
                    };
                    eprintln!("cablesim: {message}");
                    report.discarded.push((self.slaves[i].name.clone(), last_successful_time, message));
                    all_stopped = stopped.iter().all(|&s| s);
                }
            }
            // The clock is read every 4096 steps only: it costs more than a step of cheap FMUs.
            if show_progress
                && k % 4096 == 0
                && began.elapsed().as_secs_f64() > 1.0
                && last_draw.elapsed().as_millis() >= 100
            {
                last_draw = Instant::now();
                let done = (k + 1) as f64 / total as f64;
                let bar = (done * 30.0) as usize;
                eprint!("\r[{}{}] {:5.1}%  t = {:.3} s", "#".repeat(bar), " ".repeat(30 - bar), done * 100.0, t + h);
            }
        }
        if show_progress && began.elapsed().as_secs_f64() > 1.0 {
            eprintln!("\r[{}] 100.0%  t = {stop:.3} s", "#".repeat(30));
        }
        for (s, stopped) in self.slaves.iter().zip(&stopped) {
            if !stopped {
                s.terminate()?;
            }
        }
        Ok(report)
    }
}
