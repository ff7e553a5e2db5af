//! `cablesim sweep`: many runs of one SSP system with parameters varied over a grid or drawn at random, spread
//! over all cores, each FMU opened once per worker and each run a fresh instance. The figures of merit of each
//! run are the paper's ([`crate::paper::Metrics`]); everything else here knows no cable robot.
//!
//! A run's random values depend only on the seed and the run's grid point and sample (not on the variant, the
//! thread count or the order in which runs finish), so a spec and a seed give bit-identical results anywhere.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::rc::Rc;
use std::sync::atomic::{AtomicU64, Ordering};

use rand::{RngExt, SeedableRng};
use rand_distr::Distribution;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::error::{fail, Context, Result};
use super::fmu::{read_description, Fmu};
use super::model_description::ScalarVariable;
use super::paper::{self, Metrics};
use super::slave::parse_value;
use super::ssp::SspSystem;
use super::system::{ComponentSpec, Schedule, SystemSpec};

/// A sweep as written in its TOML file. Unknown keys are errors, so a misspelt field is named, not ignored.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepSpec {
    /// The SSP system (default: the CableRobot system the packaging writes).
    pub system: Option<PathBuf>,
    #[serde(default = "default_stop")]
    pub stop: f64,
    /// The base step (default: the system's `osp:FixedStepAlgorithm baseStepSize`, else 1 ms); components with
    /// an `osp:StepSizeHint` step at their own multiple of it.
    pub step: Option<f64>,
    /// From here on the errors count for the metrics.
    #[serde(default = "default_settle")]
    pub settle: f64,
    #[serde(default)]
    pub seed: u64,
    /// Draws per grid point; required when a parameter is random.
    pub samples: Option<u64>,
    /// `"component.variable" = value` set in every run.
    #[serde(default)]
    pub fixed: BTreeMap<String, toml::Value>,
    /// Named sets of fixed values, each run for every sample (for example the composite and the rigid law).
    #[serde(default, rename = "variant")]
    pub variants: Vec<Variant>,
    #[serde(default, rename = "parameter")]
    pub parameters: Vec<ParameterSpec>,
    /// The metric the heatmap of a two-parameter grid shows.
    #[serde(default = "default_plot_metric")]
    pub plot_metric: String,
    /// End a run as soon as it counts as diverged (|e| > 0.1), instead of when the platform leaves the
    /// workspace (|e| > 1): a diverging run can otherwise take a hundred times a stable one's time.
    #[serde(default = "default_true")]
    pub stop_at_divergence: bool,
}

fn default_true() -> bool {
    true
}

fn default_stop() -> f64 {
    20.0
}
fn default_settle() -> f64 {
    5.0
}
fn default_plot_metric() -> String {
    "max_e_y".into()
}
fn default_components() -> Vec<String> {
    vec!["plant".into()]
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Variant {
    pub name: String,
    #[serde(default)]
    pub fixed: BTreeMap<String, toml::Value>,
}

/// One varied parameter: a grid (`values`, or `start`, `stop`, `count` and `log`) or a `distribution`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ParameterSpec {
    /// The variable's name in each of `components`.
    pub name: String,
    /// Where the value is set: the plant alone by default (the controller keeps its nominal model: that is what
    /// uncertainty means here), or the plant and the controller.
    #[serde(default = "default_components")]
    pub components: Vec<String>,
    /// Values are factors of the variable's nominal start value.
    #[serde(default)]
    pub relative: bool,
    pub values: Option<Vec<f64>>,
    pub start: Option<f64>,
    pub stop: Option<f64>,
    pub count: Option<u64>,
    #[serde(default)]
    pub log: bool,
    /// `uniform` (low, high), `normal` (mean, std) or `lognormal` (mu, sigma of the logarithm), optionally
    /// truncated to [low, high].
    pub distribution: Option<String>,
    pub low: Option<f64>,
    pub high: Option<f64>,
    pub mean: Option<f64>,
    pub std: Option<f64>,
    pub mu: Option<f64>,
    pub sigma: Option<f64>,
}

/// How a parameter takes its values, checked.
#[derive(Debug, Clone)]
enum Values {
    Grid(Vec<f64>),
    Uniform { low: f64, high: f64 },
    Normal { mean: f64, std: f64, low: f64, high: f64 },
    LogNormal { mu: f64, sigma: f64, low: f64, high: f64 },
}

/// A parameter ready to use: its label in the outputs, where it goes, its nominal value and its values.
#[derive(Debug, Clone)]
struct Parameter {
    label: String,
    targets: Vec<(String, String)>,
    scale: f64,
    values: Values,
    /// An Integer variable: its grid values are whole numbers, set as such.
    integer: bool,
}

/// A checked sweep: everything a run needs, nothing left to fail for a spec reason once runs start.
#[derive(Debug)]
pub struct Plan {
    pub ssp: PathBuf,
    spec: SweepSpec,
    parameters: Vec<Parameter>,
    variants: Vec<Variant>,
    grid_points: u64,
    samples: u64,
    components: Vec<ComponentSpec>,
    connections: Vec<super::system::ConnectionSpec>,
    /// The base step.
    step: f64,
    /// Kept open: an extracted `.ssp` holds the components' FMUs.
    _system: SspSystem,
}

/// One finished (or failed) run.
#[derive(Debug, Clone, Serialize)]
pub struct RunRow {
    pub index: u64,
    pub variant: String,
    pub values: Vec<f64>,
    pub metrics: Option<Metrics>,
    pub meets: bool,
    pub status: String,
}

fn finite(field: &str, v: f64) -> Result<f64> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(fail!("{field} = {v} is not a finite number"))
    }
}

fn need(field: &str, v: Option<f64>) -> Result<f64> {
    finite(field, v.ok_or_else(|| fail!("{field} is missing"))?)
}

/// The most values one parameter's grid may have (each is kept in memory).
pub const MAX_GRID: u64 = 1_000_000;

impl ParameterSpec {
    fn checked(&self, at: &str) -> Result<Values> {
        let grid = self.values.is_some() || self.start.is_some() || self.stop.is_some() || self.count.is_some();
        match (&self.distribution, grid) {
            (Some(_), true) => {
                Err(fail!("{at}: give either a grid (values, or start/stop/count) or a distribution, not both"))
            }
            (None, false) => Err(fail!("{at}: give a grid (values, or start, stop and count) or a distribution")),
            (None, true) => {
                let values = match &self.values {
                    Some(v) => {
                        for (k, x) in v.iter().enumerate() {
                            finite(&format!("{at}.values[{k}]"), *x)?;
                        }
                        v.clone()
                    }
                    None => {
                        let (a, b) =
                            (need(&format!("{at}.start"), self.start)?, need(&format!("{at}.stop"), self.stop)?);
                        let n = self.count.ok_or_else(|| fail!("{at}.count is missing"))?;
                        if n == 0 {
                            return Err(fail!("{at}.count is 0: the range is empty"));
                        }
                        if n > MAX_GRID {
                            return Err(fail!("{at}.count = {n}: a grid has at most {MAX_GRID} values"));
                        }
                        if self.log && !(a > 0.0 && b > 0.0) {
                            return Err(fail!("{at}: a log grid needs start and stop > 0, got {a} and {b}"));
                        }
                        (0..n)
                            .map(|k| {
                                let f = if n == 1 { 0.0 } else { k as f64 / (n - 1) as f64 };
                                if self.log {
                                    (a.ln() + f * (b.ln() - a.ln())).exp()
                                } else {
                                    a + f * (b - a)
                                }
                            })
                            .collect()
                    }
                };
                if values.is_empty() {
                    return Err(fail!("{at}.values is empty"));
                }
                Ok(Values::Grid(values))
            }
            (Some(d), false) => {
                let bound = |f: &str, v: Option<f64>, default: f64| {
                    v.map(|x| finite(&format!("{at}.{f}"), x)).transpose().map(|x| x.unwrap_or(default))
                };
                let (low, high) =
                    (bound("low", self.low, f64::NEG_INFINITY)?, bound("high", self.high, f64::INFINITY)?);
                if !(low < high) {
                    return Err(fail!("{at}: low = {low} must be below high = {high}"));
                }
                match d.as_str() {
                    "uniform" => {
                        if !(low.is_finite() && high.is_finite()) {
                            return Err(fail!("{at}: a uniform distribution needs low and high"));
                        }
                        Ok(Values::Uniform { low, high })
                    }
                    "normal" => {
                        let (mean, std) =
                            (need(&format!("{at}.mean"), self.mean)?, need(&format!("{at}.std"), self.std)?);
                        if !(std > 0.0) {
                            return Err(fail!("{at}.std = {std} must be > 0"));
                        }
                        check_truncation(
                            at,
                            rand_distr::Normal::new(mean, std).map_err(|e| fail!("{at}: {e}"))?,
                            low,
                            high,
                        )?;
                        Ok(Values::Normal { mean, std, low, high })
                    }
                    "lognormal" => {
                        let (mu, sigma) =
                            (need(&format!("{at}.mu"), self.mu)?, need(&format!("{at}.sigma"), self.sigma)?);
                        if !(sigma > 0.0) {
                            return Err(fail!("{at}.sigma = {sigma} must be > 0"));
                        }
                        check_truncation(
                            at,
                            rand_distr::LogNormal::new(mu, sigma).map_err(|e| fail!("{at}: {e}"))?,
                            low,
                            high,
                        )?;
                        Ok(Values::LogNormal { mu, sigma, low, high })
                    }
                    other => Err(fail!("{at}.distribution = \"{other}\": use uniform, normal or lognormal")),
                }
            }
        }
    }
}

/// The value text of a TOML value for `var` (checked against the variable's type).
fn value_text(var: &ScalarVariable, value: &toml::Value, at: &str) -> Result<String> {
    let text = toml_text(value, at)?;
    parse_value(var, &text).context(|| at.to_owned())?;
    Ok(text)
}

/// A scalar TOML value as the text cablesim sets variables from.
fn toml_text(value: &toml::Value, at: &str) -> Result<String> {
    Ok(match value {
        toml::Value::String(s) => s.clone(),
        toml::Value::Integer(i) => i.to_string(),
        toml::Value::Float(f) => format!("{f:?}"),
        toml::Value::Boolean(b) => b.to_string(),
        other => return Err(fail!("{at} = {other:?}: give a number, a Boolean or a string")),
    })
}

fn split_target(name: &str, at: &str) -> Result<(String, String)> {
    name.split_once('.')
        .map(|(c, v)| (c.to_owned(), v.to_owned()))
        .ok_or_else(|| fail!("{at}: \"{name}\" is not component.variable"))
}

impl Plan {
    /// Reads and checks a spec file: every error names the field, before any run starts.
    pub fn from_file(path: &Path, default_system: PathBuf) -> Result<Plan> {
        let text = std::fs::read_to_string(path).map_err(|e| fail!("{}: {e}", path.display()))?;
        let spec: SweepSpec = toml::from_str(&text).map_err(|e| fail!("{}: {e}", path.display()))?;
        Plan::new(spec, default_system).context(|| path.display().to_string())
    }

    pub fn new(spec: SweepSpec, default_system: PathBuf) -> Result<Plan> {
        finite("stop", spec.stop)?;
        if !(spec.stop > 0.0) {
            return Err(fail!("stop = {} must be > 0", spec.stop));
        }
        let ssp = spec.system.clone().unwrap_or(default_system);
        let system = SspSystem::open(&ssp)?;
        let step = spec.step.or(system.base_step).unwrap_or(1e-3);
        if !(step > 0.0 && step.is_finite()) {
            return Err(fail!("step = {step} must be > 0"));
        }
        let components = system.component_specs();
        let descriptions: BTreeMap<String, Vec<ScalarVariable>> = components
            .iter()
            .map(|c| read_description(&c.fmu).map(|d| (c.name.clone(), d.variables)))
            .collect::<Result<_>>()?;
        let variable = |component: &str, name: &str, at: &str| -> Result<ScalarVariable> {
            let vars =
                descriptions.get(component).ok_or_else(|| fail!("{at}: the system has no component {component}"))?;
            vars.iter()
                .find(|v| v.name == name)
                .cloned()
                .ok_or_else(|| fail!("{at}: {component} has no variable {name}"))
        };
        let check_fixed = |fixed: &BTreeMap<String, toml::Value>, at: &str| -> Result<()> {
            for (name, value) in fixed {
                let field = format!("{at}.\"{name}\"");
                let (c, v) = split_target(name, &field)?;
                value_text(&variable(&c, &v, &field)?, value, &field)?;
            }
            Ok(())
        };
        check_fixed(&spec.fixed, "fixed")?;
        let variants = if spec.variants.is_empty() {
            vec![Variant { name: "nominal".into(), fixed: BTreeMap::new() }]
        } else {
            spec.variants.clone()
        };
        for (k, v) in variants.iter().enumerate() {
            check_fixed(&v.fixed, &format!("variant[{k}] ({}).fixed", v.name))?;
        }
        let mut parameters = vec![];
        for (k, p) in spec.parameters.iter().enumerate() {
            let at = format!("parameter[{k}] ({})", p.name);
            let values = p.checked(&at)?;
            if p.components.is_empty() {
                return Err(fail!("{at}.components is empty"));
            }
            let mut scale = 1.0;
            let mut integer = false;
            for c in &p.components {
                let var = variable(c, &p.name, &at)?;
                match var.var_type {
                    fmi2_sys::scalar::VarType::Real => {}
                    fmi2_sys::scalar::VarType::Integer => {
                        integer = true;
                        let whole = match &values {
                            Values::Grid(v) => v.iter().all(|x| x.fract() == 0.0 && x.abs() <= i32::MAX as f64),
                            _ => false,
                        };
                        if !whole || p.relative {
                            return Err(fail!("{at}: {c}.{} is Integer: give it a grid of whole numbers (not relative, not drawn at random)", p.name));
                        }
                    }
                    other => {
                        return Err(fail!(
                            "{at}: {c}.{} is {}; only Real and Integer parameters can be varied",
                            p.name,
                            other.name()
                        ))
                    }
                }
                if p.relative {
                    let nominal: f64 =
                        var.start.as_deref().and_then(|s| s.trim().parse().ok()).ok_or_else(|| {
                            fail!("{at}: {c}.{} has no nominal start value to be relative to", p.name)
                        })?;
                    scale = nominal;
                }
            }
            parameters.push(Parameter {
                label: format!("{}.{}", p.components.join("+"), p.name),
                targets: p.components.iter().map(|c| (c.clone(), p.name.clone())).collect(),
                scale,
                values,
                integer,
            });
        }
        let random = parameters.iter().any(|p| !matches!(p.values, Values::Grid(_)));
        let samples = match (random, spec.samples) {
            (true, None) => return Err(fail!("samples is missing: a parameter is drawn at random")),
            (_, Some(0)) => return Err(fail!("samples = 0: no runs")),
            (_, Some(n)) => n,
            (false, None) => 1,
        };
        let grid_points = parameters
            .iter()
            .map(|p| if let Values::Grid(v) = &p.values { v.len() as u64 } else { 1 })
            .try_fold(1u64, |a, b| a.checked_mul(b))
            .ok_or_else(|| fail!("the grids multiply to more than 2^64 points"))?;
        if (variants.len() as u64).checked_mul(grid_points).and_then(|r| r.checked_mul(samples)).is_none() {
            return Err(fail!(
                "{} variants x {grid_points} grid points x {samples} samples is more than 2^64 runs",
                variants.len()
            ));
        }
        Ok(Plan {
            ssp,
            components,
            connections: system.connection_specs(),
            step,
            spec,
            parameters,
            variants,
            grid_points,
            samples,
            _system: system,
        })
    }

    pub fn runs(&self) -> u64 {
        self.variants.len() as u64 * self.grid_points * self.samples
    }

    /// The column names of runs.csv.
    pub fn header(&self) -> Vec<String> {
        let mut h: Vec<String> = ["index", "variant"].map(String::from).to_vec();
        h.extend(self.parameters.iter().map(|p| p.label.clone()));
        h.extend(METRICS.iter().map(|m| m.to_string()));
        h.extend(["meets_paper_thresholds", "status"].map(String::from));
        h
    }

    /// The varied values of run `index`: grid points in order (the first parameter slowest), then the draws.
    fn values(&self, index: u64) -> (usize, Vec<f64>) {
        let per_variant = self.grid_points * self.samples;
        let (variant, rest) = ((index / per_variant) as usize, index % per_variant);
        let mut point = rest / self.samples;
        // The draws depend on the grid point and the sample, not on the variant, so variants see the same plants.
        let mut rng = rand::rngs::StdRng::seed_from_u64(splitmix(self.spec.seed ^ splitmix(rest.wrapping_add(1))));
        let sizes: Vec<u64> =
            self.parameters.iter().map(|p| if let Values::Grid(v) = &p.values { v.len() as u64 } else { 1 }).collect();
        let mut digits = vec![0u64; sizes.len()];
        for k in (0..sizes.len()).rev() {
            digits[k] = point % sizes[k];
            point /= sizes[k];
        }
        let values = self
            .parameters
            .iter()
            .zip(&digits)
            .map(|(p, &d)| {
                let v = match &p.values {
                    Values::Grid(v) => v[d as usize],
                    Values::Uniform { low, high } => low + (high - low) * rng.random::<f64>(),
                    Values::Normal { mean, std, low, high } => {
                        truncated(&mut rng, rand_distr::Normal::new(*mean, *std).expect("std > 0"), *low, *high)
                    }
                    Values::LogNormal { mu, sigma, low, high } => {
                        truncated(&mut rng, rand_distr::LogNormal::new(*mu, *sigma).expect("sigma > 0"), *low, *high)
                    }
                };
                v * p.scale
            })
            .collect();
        (variant, values)
    }

    /// The system spec of run `index`.
    fn system_spec(&self, variant: usize, values: &[f64]) -> Result<SystemSpec> {
        let mut components = self.components.clone();
        let mut set = |component: &str, variable: &str, text: String| -> Result<()> {
            let c =
                components.iter_mut().find(|c| c.name == component).ok_or_else(|| fail!("no component {component}"))?;
            c.values.push((variable.to_owned(), text));
            Ok(())
        };
        for (name, value) in self.spec.fixed.iter().chain(&self.variants[variant].fixed) {
            let (c, v) = split_target(name, "fixed")?;
            set(&c, &v, toml_text(value, name)?)?;
        }
        for (p, &x) in self.parameters.iter().zip(values) {
            for (c, v) in &p.targets {
                set(c, v, if p.integer { format!("{}", x as i64) } else { format!("{x:?}") })?;
            }
        }
        Ok(SystemSpec {
            components,
            connections: self.connections.clone(),
            start: 0.0,
            stop: self.spec.stop,
            step: self.step,
            schedule: Schedule::GaussSeidel,
            outputs: Some(paper::recorded()),
            log_all: false,
            progress: false,
            output_interval: 1,
        })
    }
}

/// SplitMix64: spreads a seed and a run's position into a well-mixed 64-bit seed.
fn splitmix(mut x: u64) -> u64 {
    x = x.wrapping_add(0x9E37_79B9_7F4A_7C15);
    x = (x ^ (x >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    x = (x ^ (x >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    x ^ (x >> 31)
}

/// Draws of a truncated distribution tried before giving up: [`Plan::new`] refuses bounds that accept less than
/// one draw in a thousand, so exhausting them is practically impossible.
const DRAWS: usize = 100_000;

/// A draw of `d` within [low, high], by rejection; NaN if none of [`DRAWS`] falls inside, which the run then
/// refuses with an error row (a non-finite parameter), rather than a made-up value.
fn truncated(rng: &mut rand::rngs::StdRng, d: impl Distribution<f64>, low: f64, high: f64) -> f64 {
    (0..DRAWS).map(|_| d.sample(rng)).find(|x| *x >= low && *x <= high).unwrap_or(f64::NAN)
}

/// Refuses bounds that a distribution almost never falls within (fewer than 1 in 1000 of 10 000 trial draws).
fn check_truncation(at: &str, d: impl Distribution<f64>, low: f64, high: f64) -> Result<()> {
    let mut rng = rand::rngs::StdRng::seed_from_u64(0);
    let inside = (0..10_000).filter(|_| (low..=high).contains(&d.sample(&mut rng))).count();
    if inside < 10 {
        return Err(fail!("{at}: the distribution falls within [low, high] = [{low}, {high}] in {inside} of 10000 draws: widen the bounds or move the distribution"));
    }
    Ok(())
}

/// The metric columns of runs.csv, in order.
pub const METRICS: [&str; 11] = [
    "diverged",
    "diverged_at",
    "end_time",
    "max_e_x",
    "max_e_y",
    "max_e_phi",
    "rms_e_x",
    "rms_e_y",
    "rms_e_phi",
    "min_tension",
    "max_tension",
];

fn metric_values(m: &Metrics) -> [f64; 11] {
    [
        m.diverged_at.is_some() as u8 as f64,
        m.diverged_at.unwrap_or(f64::NAN),
        m.end_time,
        m.max_error[0],
        m.max_error[1],
        m.max_error[2],
        m.rms_error[0],
        m.rms_error[1],
        m.rms_error[2],
        m.min_tension,
        m.max_tension,
    ]
}

/// Set by Ctrl-C (SIGINT) or SIGTERM: runs not yet started are skipped, finished ones are written, and the runs
/// under way stop without a row.
pub use super::interrupt::INTERRUPTED;

/// One worker's FMUs, opened (extracted and loaded) on its first run and reused for every run after.
struct Worker {
    fmus: Option<Vec<Rc<Fmu>>>,
}

impl Plan {
    fn run_one(&self, worker: &mut Worker, index: u64) -> RunRow {
        let (variant, values) = self.values(index);
        let mut row = RunRow {
            index,
            variant: self.variants[variant].name.clone(),
            values,
            metrics: None,
            meets: false,
            status: String::new(),
        };
        let outcome = (|| -> Result<(Metrics, super::system::Discarded)> {
            let spec = self.system_spec(variant, &row.values)?;
            if worker.fmus.is_none() {
                worker.fmus = Some(super::system::open_fmus(&spec)?);
            }
            let fmus = worker.fmus.as_ref().expect("opened above");
            let mut system = super::system::System::with_fmus(spec, fmus)?;
            let end_at =
                if self.spec.stop_at_divergence { paper::DIVERGENCE_THRESHOLD } else { paper::RUNAWAY_THRESHOLD };
            let (report, metrics) = paper::run_with(&mut system, Metrics::new(self.spec.settle), end_at)?;
            Ok((metrics, report.discarded))
        })();
        match outcome {
            Ok((metrics, discarded)) => {
                row.meets = discarded.is_empty() && metrics.meets_paper_thresholds(self.spec.stop);
                row.status = match discarded.first() {
                    Some((_, _, message)) => format!("discarded: {message}"),
                    None if metrics.diverged_at.is_some() => "diverged".into(),
                    None => "ok".into(),
                };
                row.metrics = Some(metrics);
            }
            Err(e) => {
                // The first line says what failed; the FMU's last log line, if any, says why.
                let lines: Vec<&str> = e.0.lines().filter(|l| !l.trim().is_empty() && *l != "the FMU's log:").collect();
                row.status = match (lines.first(), lines.last()) {
                    (Some(first), Some(last)) if lines.len() > 1 => format!("error: {first}; {last}"),
                    (Some(first), _) => format!("error: {first}"),
                    _ => "error".into(),
                };
            }
        }
        row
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
            .map_err(|e| fail!("starting {threads} threads: {e}"))?;
        let done = AtomicU64::new(0);
        let rows: Vec<Option<RunRow>> = pool.install(|| {
            range
                .into_par_iter()
                .map_init(
                    || Worker { fmus: None },
                    |worker, index| {
                        if INTERRUPTED.load(Ordering::Relaxed) {
                            return None;
                        }
                        let row = self.run_one(worker, index);
                        if row.status.ends_with(super::interrupt::MESSAGE) {
                            return None;
                        }
                        progress(done.fetch_add(1, Ordering::Relaxed) + 1);
                        Some(row)
                    },
                )
                .collect()
        });
        Ok(rows.into_iter().flatten().collect())
    }
}

/// Writes runs.csv (one row per run, in index order) via a temporary file.
pub fn write_runs(path: &Path, plan: &Plan, rows: &[RunRow]) -> Result<()> {
    let mut text = plan.header().iter().map(|h| format!("\"{h}\"")).collect::<Vec<_>>().join(",") + "\n";
    let mut digits = zmij::Buffer::new();
    for r in rows {
        text += &format!("{},\"{}\"", r.index, r.variant);
        let metrics = r.metrics.as_ref().map(metric_values).unwrap_or([f64::NAN; 11]);
        for v in r.values.iter().chain(&metrics) {
            text.push(',');
            text.push_str(digits.format(*v));
        }
        text += &format!(",{},\"{}\"\n", r.meets as u8, r.status.replace('"', "\"\""));
    }
    write_atomically(path, text.as_bytes())
}

fn write_atomically(path: &Path, bytes: &[u8]) -> Result<()> {
    let partial = path.with_extension("partial");
    std::fs::write(&partial, bytes).and_then(|_| std::fs::rename(&partial, path)).map_err(|e| {
        let _ = std::fs::remove_file(&partial);
        fail!("writing {}: {e}", path.display())
    })
}

#[derive(Serialize)]
struct MetricSummary {
    finite: usize,
    min: f64,
    p5: f64,
    p25: f64,
    median: f64,
    p75: f64,
    p95: f64,
    max: f64,
}

#[derive(Serialize)]
struct VariantSummary {
    runs: usize,
    ok: usize,
    diverged: usize,
    failed: usize,
    meets_paper_thresholds: usize,
    fraction_meeting_paper_thresholds: f64,
    metrics: BTreeMap<String, Option<MetricSummary>>,
}

/// The `q`-quantile of sorted values, linearly interpolated.
fn quantile(sorted: &[f64], q: f64) -> f64 {
    let x = q * (sorted.len() - 1) as f64;
    let (i, f) = (x.floor() as usize, x - x.floor());
    if i + 1 < sorted.len() {
        sorted[i] + f * (sorted[i + 1] - sorted[i])
    } else {
        sorted[i]
    }
}

/// Writes summary.json: per variant the counts, each metric's quantiles and the fraction meeting the paper's
/// thresholds.
pub fn write_summary(path: &Path, plan: &Plan, rows: &[RunRow], interrupted: bool) -> Result<()> {
    let mut variants = BTreeMap::new();
    for v in &plan.variants {
        let mine: Vec<&RunRow> = rows.iter().filter(|r| r.variant == v.name).collect();
        let metrics = METRICS
            .iter()
            .enumerate()
            .map(|(k, name)| {
                let mut values: Vec<f64> = mine
                    .iter()
                    .filter_map(|r| r.metrics.as_ref())
                    .map(|m| metric_values(m)[k])
                    .filter(|x| x.is_finite())
                    .collect();
                values.sort_by(f64::total_cmp);
                let summary = (!values.is_empty()).then(|| MetricSummary {
                    finite: values.len(),
                    min: values[0],
                    p5: quantile(&values, 0.05),
                    p25: quantile(&values, 0.25),
                    median: quantile(&values, 0.5),
                    p75: quantile(&values, 0.75),
                    p95: quantile(&values, 0.95),
                    max: values[values.len() - 1],
                });
                (name.to_string(), summary)
            })
            .collect();
        let meets = mine.iter().filter(|r| r.meets).count();
        variants.insert(
            v.name.clone(),
            VariantSummary {
                runs: mine.len(),
                ok: mine.iter().filter(|r| r.status == "ok").count(),
                diverged: mine.iter().filter(|r| r.status == "diverged").count(),
                failed: mine.iter().filter(|r| r.metrics.is_none() || r.status.starts_with("discarded")).count(),
                meets_paper_thresholds: meets,
                fraction_meeting_paper_thresholds: if mine.is_empty() {
                    f64::NAN
                } else {
                    meets as f64 / mine.len() as f64
                },
                metrics,
            },
        );
    }
    #[derive(Serialize)]
    struct Summary<'a> {
        system: &'a Path,
        runs_planned: u64,
        runs_finished: usize,
        interrupted: bool,
        seed: u64,
        variants: BTreeMap<String, VariantSummary>,
    }
    let summary = Summary {
        system: &plan.ssp,
        runs_planned: plan.runs(),
        runs_finished: rows.len(),
        interrupted,
        seed: plan.spec.seed,
        variants,
    };
    let text = serde_json::to_string_pretty(&summary).map_err(|e| fail!("{}: {e}", path.display()))? + "\n";
    write_atomically(path, text.as_bytes())
}

/// Parses `A..B` (half-open run indices).
pub fn parse_range(text: &str, runs: u64) -> Result<std::ops::Range<u64>> {
    let (a, b) = text.split_once("..").ok_or_else(|| fail!("--runs {text}: write A..B"))?;
    let (a, b): (u64, u64) = (
        a.trim().parse().map_err(|_| fail!("--runs {text}: {a} is not a run index"))?,
        b.trim().parse().map_err(|_| fail!("--runs {text}: {b} is not a run index"))?,
    );
    if a > b || b > runs {
        return Err(fail!("--runs {text}: the sweep has runs 0..{runs}"));
    }
    Ok(a..b)
}

/// Viridis, from its five anchor colours, for `f` in [0, 1].
fn viridis(f: f64) -> plotters::style::RGBColor {
    const ANCHORS: [(f64, f64, f64); 5] =
        [(68.0, 1.0, 84.0), (59.0, 82.0, 139.0), (33.0, 145.0, 140.0), (94.0, 201.0, 98.0), (253.0, 231.0, 37.0)];
    let x = f.clamp(0.0, 1.0) * (ANCHORS.len() - 1) as f64;
    let (i, t) = ((x.floor() as usize).min(ANCHORS.len() - 2), x - x.floor().min((ANCHORS.len() - 2) as f64));
    let (a, b) = (ANCHORS[i], ANCHORS[i + 1]);
    let mix = |p: f64, q: f64| (p + t * (q - p)).round() as u8;
    plotters::style::RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// The plots of a sweep, into `out`: for a grid over two parameters (and no random one), a heatmap per variant
/// of the plan's `plot_metric` (log10) with the stability boundary (between cells that diverged and cells that
/// did not) drawn in black; for random sampling, a histogram of each error and tension metric with the variants
/// side by side. Returns the files written.
/// An axis label: three significant digits, without an exponent between 0.01 and 10 000.
fn short_number(x: f64) -> String {
    // Six significant digits first, so that 0.00999999 reads 0.01 and a rounding residue reads 0.
    let x: f64 = if x.abs() < 1e-12 { 0.0 } else { format!("{x:.5e}").parse().expect("a formatted number") };
    if x == 0.0 || (0.01..1e4).contains(&x.abs()) {
        let digits = (2 - x.abs().log10().floor() as i32).clamp(0, 4) as usize;
        let text = format!("{x:.digits$}");
        if text.contains('.') {
            text.trim_end_matches('0').trim_end_matches('.').to_owned()
        } else {
            text
        }
    } else {
        format!("{x:.2e}")
    }
}

pub fn write_plots(out: &Path, plan: &Plan, rows: &[RunRow]) -> Result<Vec<PathBuf>> {
    use plotters::prelude::*;
    super::paper::register_font();
    let grids: Vec<(usize, &Vec<f64>)> = plan
        .parameters
        .iter()
        .enumerate()
        .filter_map(|(k, p)| if let Values::Grid(v) = &p.values { Some((k, v)) } else { None })
        .collect();
    let random = grids.len() < plan.parameters.len();
    let err = |path: &Path, e: &dyn std::fmt::Display| fail!("drawing {}: {e}", path.display());
    let metric = METRICS
        .iter()
        .position(|m| *m == plan.spec.plot_metric)
        .ok_or_else(|| fail!("plot_metric = \"{}\": use one of {}", plan.spec.plot_metric, METRICS.join(", ")))?;
    let mut files = vec![];
    if !random && grids.len() == 2 && plan.samples == 1 {
        let ((px, xs), (py, ys)) = (grids[0], grids[1]);
        let log = |k: usize| plan.spec.parameters[k].log;
        // Cell edges halfway between grid values (in log space for log grids).
        let edges = |v: &[f64], log: bool| -> Vec<f64> {
            let t: Vec<f64> = v.iter().map(|&x| if log { x.ln() } else { x }).collect();
            let mut e = vec![];
            for k in 0..=t.len() {
                let x = if t.len() == 1 {
                    t[0] + if k == 0 { -0.5 } else { 0.5 }
                } else if k == 0 {
                    t[0] - (t[1] - t[0]) / 2.0
                } else if k == t.len() {
                    t[k - 1] + (t[k - 1] - t[k - 2]) / 2.0
                } else {
                    (t[k - 1] + t[k]) / 2.0
                };
                e.push(x);
            }
            e
        };
        let (ex, ey) = (edges(xs, log(px)), edges(ys, log(py)));
        for (vi, variant) in plan.variants.iter().enumerate() {
            let path = out.join(format!("heatmap_{}_{}.png", variant.name, plan.spec.plot_metric));
            let partial = path.with_extension("partial.png");
            let cell = |i: usize, j: usize| {
                rows.iter().find(|r| r.index == (vi as u64 * plan.grid_points) + (i * ys.len() + j) as u64)
            };
            let value = |r: &RunRow| {
                r.metrics
                    .as_ref()
                    .map(|m| metric_values(m)[metric])
                    .filter(|v| v.is_finite() && *v > 0.0)
                    .map(f64::log10)
            };
            let stable = |r: &RunRow| r.metrics.as_ref().is_some_and(|m| m.diverged_at.is_none()) && r.status == "ok";
            let logs: Vec<f64> =
                rows.iter().filter(|r| r.variant == variant.name && stable(r)).filter_map(value).collect();
            let (lo, hi) = logs.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| (a.min(v), b.max(v)));
            let (lo, hi) = if hi > lo { (lo, hi) } else { (lo - 1.0, lo + 1.0) };
            {
                let root = BitMapBackend::new(&partial, (900, 760)).into_drawing_area();
                root.fill(&WHITE).map_err(|e| err(&path, &e))?;
                let title = format!(
                    "{}: log10 {} (grey: diverged or failed; black: stability boundary; white: paper's thresholds met)",
                    variant.name, plan.spec.plot_metric
                );
                let mut chart = ChartBuilder::on(&root)
                    .caption(title, ("sans-serif", 18))
                    .margin(15)
                    .x_label_area_size(50)
                    .y_label_area_size(70)
                    .build_cartesian_2d(ex[0]..ex[ex.len() - 1], ey[0]..ey[ey.len() - 1])
                    .map_err(|e| err(&path, &e))?;
                let label = |log: bool| move |v: &f64| short_number(if log { v.exp() } else { *v });
                chart
                    .configure_mesh()
                    .disable_mesh()
                    .x_desc(plan.parameters[px].label.as_str())
                    .y_desc(plan.parameters[py].label.as_str())
                    .x_label_formatter(&label(log(px)))
                    .y_label_formatter(&label(log(py)))
                    .label_style(("sans-serif", 14))
                    .draw()
                    .map_err(|e| err(&path, &e))?;
                for i in 0..xs.len() {
                    for j in 0..ys.len() {
                        let color = match cell(i, j) {
                            Some(r) if stable(r) => match value(r) {
                                Some(v) => viridis((v - lo) / (hi - lo)),
                                None => RGBColor(200, 200, 200),
                            },
                            _ => RGBColor(120, 120, 120),
                        };
                        chart
                            .draw_series(std::iter::once(Rectangle::new(
                                [(ex[i], ey[j]), (ex[i + 1], ey[j + 1])],
                                color.filled(),
                            )))
                            .map_err(|e| err(&path, &e))?;
                    }
                }
                // Boundaries: every cell edge between neighbours that differ in stability (black), and in meeting
                // the paper's thresholds (white).
                let is_stable = |i: usize, j: usize| cell(i, j).is_some_and(stable);
                let meets = |i: usize, j: usize| cell(i, j).is_some_and(|r| r.meets);
                for (inside, colour, width) in
                    [(&is_stable as &dyn Fn(usize, usize) -> bool, BLACK, 3), (&meets, WHITE, 2)]
                {
                    let mut segments = vec![];
                    for i in 0..xs.len() {
                        for j in 0..ys.len() {
                            if i + 1 < xs.len() && inside(i, j) != inside(i + 1, j) {
                                segments.push([(ex[i + 1], ey[j]), (ex[i + 1], ey[j + 1])]);
                            }
                            if j + 1 < ys.len() && inside(i, j) != inside(i, j + 1) {
                                segments.push([(ex[i], ey[j + 1]), (ex[i + 1], ey[j + 1])]);
                            }
                        }
                    }
                    chart
                        .draw_series(
                            segments.into_iter().map(|s| PathElement::new(s.to_vec(), colour.stroke_width(width))),
                        )
                        .map_err(|e| err(&path, &e))?;
                }
                root.present().map_err(|e| err(&path, &e))?;
            }
            std::fs::rename(&partial, &path).map_err(|e| fail!("{}: {e}", path.display()))?;
            files.push(path);
        }
    } else if random {
        const COLORS: [RGBColor; 4] =
            [RGBColor(31, 119, 180), RGBColor(214, 39, 40), RGBColor(44, 160, 44), RGBColor(148, 103, 189)];
        for name in ["max_e_x", "max_e_y", "max_e_phi", "rms_e_y", "min_tension", "max_tension"] {
            let k = METRICS.iter().position(|m| *m == name).expect("a metric");
            let path = out.join(format!("histogram_{name}.png"));
            let partial = path.with_extension("partial.png");
            let series: Vec<(String, Vec<f64>)> = plan
                .variants
                .iter()
                .map(|v| {
                    (
                        v.name.clone(),
                        rows.iter()
                            .filter(|r| r.variant == v.name)
                            .filter_map(|r| r.metrics.as_ref())
                            .map(|m| metric_values(m)[k])
                            .filter(|x| x.is_finite() && *x > 0.0)
                            .map(f64::log10)
                            .collect(),
                    )
                })
                .collect();
            let all: Vec<f64> = series.iter().flat_map(|(_, v)| v.iter().copied()).collect();
            if all.is_empty() {
                continue;
            }
            let (lo, hi) = all.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| (a.min(v), b.max(v)));
            let (lo, hi) = if hi > lo { (lo, hi) } else { (lo - 0.5, lo + 0.5) };
            let bins = 30usize;
            let width = (hi - lo) / bins as f64;
            let counts: Vec<Vec<usize>> = series
                .iter()
                .map(|(_, v)| {
                    let mut c = vec![0; bins];
                    for &x in v {
                        c[(((x - lo) / width) as usize).min(bins - 1)] += 1;
                    }
                    c
                })
                .collect();
            let top = counts.iter().flatten().copied().max().unwrap_or(1).max(1);
            {
                let root = BitMapBackend::new(&partial, (900, 500)).into_drawing_area();
                root.fill(&WHITE).map_err(|e| err(&path, &e))?;
                let mut chart = ChartBuilder::on(&root)
                    .caption(
                        format!("{name} over {} runs (log10; runs that failed are left out)", rows.len()),
                        ("sans-serif", 18),
                    )
                    .margin(15)
                    .x_label_area_size(45)
                    .y_label_area_size(60)
                    .build_cartesian_2d(lo..hi, 0..top + top / 10 + 1)
                    .map_err(|e| err(&path, &e))?;
                chart
                    .configure_mesh()
                    .x_desc(format!("log10 {name}"))
                    .y_desc("runs")
                    .label_style(("sans-serif", 14))
                    .draw()
                    .map_err(|e| err(&path, &e))?;
                let n = series.len() as f64;
                for (s, ((label, _), c)) in series.iter().zip(&counts).enumerate() {
                    let color = COLORS[s % COLORS.len()];
                    chart
                        .draw_series(c.iter().enumerate().map(|(b, &count)| {
                            let x0 = lo + b as f64 * width + s as f64 * width / n;
                            Rectangle::new([(x0, 0), (x0 + width / n, count)], color.filled())
                        }))
                        .map_err(|e| err(&path, &e))?
                        .label(label.as_str())
                        .legend(move |(x, y)| Rectangle::new([(x, y - 5), (x + 14, y + 5)], color.filled()));
                }
                chart
                    .configure_series_labels()
                    .position(SeriesLabelPosition::UpperRight)
                    .label_font(("sans-serif", 15))
                    .background_style(WHITE.mix(0.85))
                    .border_style(BLACK)
                    .draw()
                    .map_err(|e| err(&path, &e))?;
                root.present().map_err(|e| err(&path, &e))?;
            }
            std::fs::rename(&partial, &path).map_err(|e| fail!("{}: {e}", path.display()))?;
            files.push(path);
        }
    }
    Ok(files)
}
