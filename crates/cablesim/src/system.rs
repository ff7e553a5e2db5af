//! A system of connected FMUs stepped at a fixed communication step.
//!
//! Gauss-Seidel (the default): components step one after the other in their order; just before a component
//! steps, its inputs are set from its sources' current outputs, so it sees the outputs of the components that
//! stepped before it in this round. Jacobi: at each communication point every connection is propagated
//! (as many passes as there are components, so chains of direct feedthrough settle), then all step.

use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::time::Instant;

use super::error::{fail, Context, Result};
use super::fmu::Fmu;
use super::model_description::{ScalarVariable, VarType};
use super::slave::{parse_value, Slave, StepOutcome, Value};

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Schedule {
    GaussSeidel,
    Jacobi,
}

#[derive(Debug, Clone)]
pub struct ComponentSpec {
    pub name: String,
    pub fmu: PathBuf,
    /// (variable, value text): start values and parameter overrides, set before initialization.
    pub values: Vec<(String, String)>,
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
    pub step: f64,
    pub schedule: Schedule,
    /// `component.variable` names to record; `None`: every output of every component.
    pub outputs: Option<Vec<String>>,
    /// Print every log message of the FMUs (not just warnings and errors).
    pub log_all: bool,
    /// Show a progress bar when stderr is a terminal and the run takes over a second.
    pub progress: bool,
}

/// Recorded results: one row of values per communication point.
#[derive(Debug, Clone, Default)]
pub struct Results {
    pub names: Vec<String>,
    pub times: Vec<f64>,
    pub rows: Vec<Vec<f64>>,
    /// Components that discarded a step: (name, last successful time, message).
    pub discarded: Vec<(String, f64, String)>,
}

impl Results {
    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        let i = self.names.iter().position(|n| n == name)?;
        Some(self.rows.iter().map(|r| r[i]).collect())
    }

    /// Writes the FMI cross-check CSV (quoted names, `time` first) via a temporary file, so a failed
    /// write leaves nothing half-written.
    pub fn write_csv(&self, path: &Path) -> Result<()> {
        use std::io::Write;
        let partial = path.with_extension("csv.partial");
        let result = (|| -> std::io::Result<()> {
            let mut w = std::io::BufWriter::new(std::fs::File::create(&partial)?);
            let header: Vec<String> = std::iter::once("time".to_owned()).chain(self.names.iter().cloned()).map(|n| format!("\"{}\"", n.replace('"', "\"\""))).collect();
            writeln!(w, "{}", header.join(","))?;
            for (t, row) in self.times.iter().zip(&self.rows) {
                write!(w, "{t:?}")?;
                for v in row {
                    write!(w, ",{v:?}")?;
                }
                writeln!(w)?;
            }
            w.flush()
        })();
        match result.and_then(|_| std::fs::rename(&partial, path)) {
            Ok(()) => Ok(()),
            Err(e) => {
                let _ = std::fs::remove_file(&partial);
                Err(fail!("writing {}: {e}", path.display()))
            }
        }
    }
}

struct Link {
    src: usize,
    src_var: ScalarVariable,
    dst: usize,
    dst_var: ScalarVariable,
}

/// Real links between one pair of components, moved with one fmi2GetReal and one fmi2SetReal.
struct RealGroup {
    src: usize,
    dst: usize,
    src_refs: Vec<u32>,
    dst_refs: Vec<u32>,
    buffer: Vec<f64>,
}

struct Recorder {
    /// Per component: value references of recorded Reals and the column of each.
    reals: Vec<(usize, Vec<u32>, Vec<usize>)>,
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
    links: Vec<Link>,
    groups: Vec<RealGroup>,
    spec: SystemSpec,
}

impl System {
    /// Opens and instantiates every component and checks every connection and value name.
    pub fn new(spec: SystemSpec) -> Result<System> {
        if !(spec.step > 0.0 && spec.step.is_finite()) {
            return Err(fail!("the communication step must be > 0, got {}", spec.step));
        }
        if !(spec.stop >= spec.start) {
            return Err(fail!("the stop time {} is before the start time {}", spec.stop, spec.start));
        }
        let mut slaves = vec![];
        for c in &spec.components {
            if slaves.iter().any(|s: &Slave| s.name == c.name) {
                return Err(fail!("two components are named {}", c.name));
            }
            let fmu = Fmu::open(&c.fmu).context(|| format!("component {}", c.name))?;
            slaves.push(Slave::instantiate(fmu, &c.name, spec.log_all)?);
        }
        let index = |name: &str| slaves.iter().position(|s| s.name == name).ok_or_else(|| fail!("connection names an unknown component {name}"));
        let mut links = vec![];
        for c in &spec.connections {
            let (src, dst) = (index(&c.from.0)?, index(&c.to.0)?);
            let src_var = slaves[src].variable(&c.from.1).context(|| format!("connection {}.{} -> {}.{}", c.from.0, c.from.1, c.to.0, c.to.1))?.clone();
            let dst_var = slaves[dst].variable(&c.to.1).context(|| format!("connection {}.{} -> {}.{}", c.from.0, c.from.1, c.to.0, c.to.1))?.clone();
            let name = format!("{}.{} -> {}.{}", c.from.0, c.from.1, c.to.0, c.to.1);
            if src_var.var_type != dst_var.var_type {
                return Err(fail!("connection {name}: types differ ({} to {})", src_var.var_type.name(), dst_var.var_type.name()));
            }
            if src_var.causality != "output" {
                return Err(fail!("connection {name}: {}.{} is not an output (causality {})", c.from.0, c.from.1, src_var.causality));
            }
            if dst_var.causality != "input" {
                return Err(fail!("connection {name}: {}.{} is not an input (causality {})", c.to.0, c.to.1, dst_var.causality));
            }
            links.push(Link { src, src_var, dst, dst_var });
        }
        let mut groups: Vec<RealGroup> = vec![];
        for l in links.iter().filter(|l| l.src_var.var_type == VarType::Real) {
            match groups.iter_mut().find(|g| g.src == l.src && g.dst == l.dst) {
                Some(g) => {
                    g.src_refs.push(l.src_var.value_reference);
                    g.dst_refs.push(l.dst_var.value_reference);
                    g.buffer.push(0.0);
                }
                None => groups.push(RealGroup { src: l.src, dst: l.dst, src_refs: vec![l.src_var.value_reference], dst_refs: vec![l.dst_var.value_reference], buffer: vec![0.0] }),
            }
        }
        links.retain(|l| l.src_var.var_type != VarType::Real);
        let system = System { slaves, links, groups, spec };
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
                .flat_map(|(i, s)| s.fmu.description.outputs().filter(|v| v.var_type != VarType::String).map(move |v| (i, v.clone())))
                .collect(),
            Some(names) => names
                .iter()
                .map(|n| {
                    let (c, v) = n.split_once('.').ok_or_else(|| fail!("output {n}: write component.variable"))?;
                    let i = self.slaves.iter().position(|s| s.name == c).ok_or_else(|| fail!("output {n}: unknown component {c}"))?;
                    let var = self.slaves[i].variable(v)?.clone();
                    if var.var_type == VarType::String {
                        return Err(fail!("output {n}: String variables cannot be written to the CSV"));
                    }
                    Ok((i, var))
                })
                .collect::<Result<_>>()?,
        };
        let single = self.slaves.len() == 1;
        let names = wanted.iter().map(|(i, v)| if single { v.name.clone() } else { format!("{}.{}", self.slaves[*i].name, v.name) }).collect();
        let mut rec = Recorder { reals: vec![], others: vec![], width: wanted.len() };
        for (col, (i, v)) in wanted.into_iter().enumerate() {
            if v.var_type == VarType::Real {
                match rec.reals.iter_mut().find(|r| r.0 == i) {
                    Some(r) => {
                        r.1.push(v.value_reference);
                        r.2.push(col);
                    }
                    None => rec.reals.push((i, vec![v.value_reference], vec![col])),
                }
            } else {
                rec.others.push((i, v, col));
            }
        }
        Ok((rec, names))
    }

    fn record(&self, rec: &Recorder) -> Result<Vec<f64>> {
        let mut row = vec![0.0; rec.width];
        for (i, refs, cols) in &rec.reals {
            let mut values = vec![0.0; refs.len()];
            self.slaves[*i].get_real(refs, &mut values)?;
            for (c, v) in cols.iter().zip(values) {
                row[*c] = v;
            }
        }
        for (i, var, col) in &rec.others {
            row[*col] = as_number(&self.slaves[*i].get(var)?);
        }
        Ok(row)
    }

    /// Sets the inputs of `dst` (or of every component, for `None`) from their sources' current outputs.
    fn propagate(&mut self, dst: Option<usize>) -> Result<()> {
        for g in self.groups.iter_mut().filter(|g| dst.is_none_or(|d| g.dst == d)) {
            self.slaves[g.src].get_real(&g.src_refs, &mut g.buffer)?;
            self.slaves[g.dst].set_real(&g.dst_refs, &g.buffer)?;
        }
        for l in self.links.iter().filter(|l| dst.is_none_or(|d| l.dst == d)) {
            let v = self.slaves[l.src].get(&l.src_var)?;
            self.slaves[l.dst].set(&l.dst_var, &v)?;
        }
        Ok(())
    }

    fn propagate_all(&mut self) -> Result<()> {
        for _ in 0..self.slaves.len().max(1) {
            self.propagate(None)?;
        }
        Ok(())
    }

    /// Initializes, steps to the stop time, terminates. `observe` sees each recorded row and may end the
    /// run early by returning false (the run then terminates normally at that time).
    pub fn run(&mut self, mut observe: impl FnMut(f64, &[f64]) -> bool) -> Result<Results> {
        let (rec, names) = self.recorder()?;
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
        self.propagate_all()?;
        for s in &self.slaves {
            s.exit_initialization_mode()?;
        }
        let span = stop - start;
        let full_steps = ((span / step) * (1.0 + 1e-12)).floor() as u64;
        let remainder = span - full_steps as f64 * step;
        let variable = self.slaves.iter().all(Slave::can_handle_variable_step);
        let last_short = remainder > 1e-9 * step && variable;
        if remainder > 1e-9 * step && !variable {
            eprintln!("cablesim: stopping at t = {}: not every FMU can take the shorter last step to {stop}", start + full_steps as f64 * step);
        }
        let total = full_steps + last_short as u64;
        let mut results = Results { names, ..Results::default() };
        let mut stopped = vec![false; self.slaves.len()];
        let began = Instant::now();
        let show_progress = self.spec.progress && std::io::stderr().is_terminal();
        let mut last_draw = began;
        for k in 0..=total {
            let t = if k == total && last_short { stop } else { start + k as f64 * step };
            if self.spec.schedule == Schedule::Jacobi {
                self.propagate_all()?;
            }
            let row = self.record(&rec)?;
            let go_on = observe(t, &row);
            results.times.push(t);
            results.rows.push(row);
            // Once no component is left stepping there is nothing more to record.
            if k == total || !go_on || stopped.iter().all(|&s| s) {
                break;
            }
            let h = if k + 1 == total && last_short { stop - t } else { step };
            for i in 0..self.slaves.len() {
                if stopped[i] {
                    continue;
                }
                if self.spec.schedule == Schedule::GaussSeidel {
                    self.propagate(Some(i))?;
                }
                if let StepOutcome::Discarded { last_successful_time, terminated } = self.slaves[i].do_step(t, h)? {
                    stopped[i] = true;
                    let name = &self.slaves[i].name;
                    let message = if terminated {
                        format!("{name} asked to end the simulation at t = {last_successful_time} and is no longer stepped")
                    } else {
                        format!("{name} discarded the step from t = {t} and is no longer stepped (last successful time {last_successful_time})")
                    };
                    eprintln!("cablesim: {message}");
                    results.discarded.push((self.slaves[i].name.clone(), last_successful_time, message));
                }
            }
            if show_progress && began.elapsed().as_secs_f64() > 1.0 && last_draw.elapsed().as_millis() >= 100 {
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
        Ok(results)
    }
}
