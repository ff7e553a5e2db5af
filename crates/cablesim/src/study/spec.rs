//! A study as written in its TOML file: the system and the run, what varies (a grid, random draws, named
//! variants), what is measured (metrics as reductions of recorded variables over a time window), when a run
//! ends early (a metric measured), what passes (bounds on metrics), and what is plotted. Unknown keys are
//! errors, so a misspelt field is named, not ignored. A spec may `include` another (a shared scenario and its
//! metrics): the including file's values win, its lists are added after the included file's.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::error::{spec_error, Error, IoContext, Result};

/// A component of a system written in a spec.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ComponentTable {
    pub name: String,
    /// The FMU (`.fmu` or an extracted folder), relative to the spec file.
    pub fmu: PathBuf,
}

/// A connection of a system written in a spec: `from` an output to an input, each `component.variable`.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ConnectionTable {
    pub from: String,
    pub to: String,
}

#[derive(Debug, Clone, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct StudySpec {
    /// Another spec (relative to this file) whose fields this one starts from.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub include: Option<PathBuf>,
    /// The system, relative to the spec file: an SSP (`.ssp`, `.ssd` or a folder with `SystemStructure.ssd`), or
    /// one FMU (`.fmu` or an extracted folder). Or give `[[component]]`s instead.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub system: Option<PathBuf>,
    /// A system written in the spec: its components (a name and an FMU, relative to the spec file)...
    #[serde(default, rename = "component", skip_serializing_if = "Vec::is_empty")]
    pub components: Vec<ComponentTable>,
    /// ... and the connections between them.
    #[serde(default, rename = "connection", skip_serializing_if = "Vec::is_empty")]
    pub connections: Vec<ConnectionTable>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub start: Option<f64>,
    /// The stop time (default: the system's).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub stop: Option<f64>,
    /// The base step (default: the system's `osp:FixedStepAlgorithm baseStepSize`, else its first FMU's step).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub step: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub seed: Option<u64>,
    /// Draws per grid point; required when a parameter is random.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub samples: Option<u64>,
    /// Components run as model exchange (names or patterns): cablesim integrates them together as one ODE.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub model_exchange: Vec<String>,
    /// The relative tolerance: the model-exchange solver's (default 1e-8) and each co-simulation FMU's (default its
    /// DefaultExperiment tolerance).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub tolerance: Option<f64>,
    /// The model-exchange solver: `"dormand-prince"` (default) or `"bdf"` (for stiff models).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub solver: Option<crate::continuous::Solver>,
    /// `"component.variable" = value` set in every run.
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub fixed: BTreeMap<String, toml::Value>,
    /// Named sets of fixed values, each run on the same draws.
    #[serde(default, rename = "variant", skip_serializing_if = "Vec::is_empty")]
    pub variants: Vec<VariantSpec>,
    #[serde(default, rename = "parameter", skip_serializing_if = "Vec::is_empty")]
    pub parameters: Vec<ParameterSpec>,
    /// More variables to record beside those the metrics read (patterns such as `body.force[*]`).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub record: Vec<String>,
    #[serde(default, rename = "metric", skip_serializing_if = "Vec::is_empty")]
    pub metrics: Vec<MetricSpec>,
    /// A `first_time_past` metric: the run ends as soon as it is measured (e.g. once the run has diverged).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub stop_when: Option<String>,
    /// Bounds on metrics that a run must meet to pass (it must also run to the stop time, nothing discarded).
    #[serde(default, rename = "pass", skip_serializing_if = "Vec::is_empty")]
    pub pass: Vec<CriterionSpec>,
    #[serde(default, rename = "plot", skip_serializing_if = "Vec::is_empty")]
    pub plots: Vec<PlotSpec>,
    /// Where `linear_abscissa` metrics linearize each run's system.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub linear: Option<LinearSpec>,
}

/// The linearization of `linear_abscissa` metrics: at the state reached at `at` (default: the start), the
/// components `sampled` (names or patterns) sampled at their step, the others continuous.
#[derive(Debug, Clone, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct LinearSpec {
    #[serde(skip_serializing_if = "Option::is_none")]
    pub at: Option<f64>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub sampled: Vec<String>,
}

#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct VariantSpec {
    pub name: String,
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub fixed: BTreeMap<String, toml::Value>,
}

/// One varied parameter: a grid (`values`, or `start`, `stop`, `count` and `log`) or a `distribution`.
#[derive(Debug, Clone, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ParameterSpec {
    /// The variable's name in each of `components`, or `component.variable` alone.
    pub name: String,
    /// The components it is set in, when `name` is a variable's name alone.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub components: Vec<String>,
    /// Values are factors of the variable's nominal start value.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub relative: bool,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub values: Option<Vec<f64>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub start: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub stop: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub count: Option<u64>,
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub log: bool,
    /// `uniform` (low, high), `normal` (mean, std) or `lognormal` (mu, sigma of the logarithm), optionally
    /// truncated to [low, high].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub distribution: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub low: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub high: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mean: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub std: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mu: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sigma: Option<f64>,
}

/// How a metric reduces its variables' recorded values over its window.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Reduction {
    /// The largest |value|.
    MaxAbs,
    Min,
    Max,
    /// The root mean square over every sample of every variable.
    Rms,
    Mean,
    /// The value at the window's last recorded time (one variable).
    Final,
    /// The first time some |value| exceeds `bound`; not measured if none ever does.
    FirstTimePast,
    /// Not of a run: the system linearized at `[linear] at` (`cablesim linearize`), the largest real part of its
    /// eigenvalues (1/s; below 0: stable), or for a sampled loop the largest modulus (below 1: stable).
    LinearAbscissa,
    /// Not of a run either: the smallest damping ratio among the linearized loop's modes (below 0: a growing
    /// oscillation; small: a ringing one).
    LinearDamping,
}

impl Reduction {
    /// Of the linearization, not of a run's rows.
    pub fn is_linear(self) -> bool {
        matches!(self, Reduction::LinearAbscissa | Reduction::LinearDamping)
    }
}

impl Reduction {
    pub fn word(self) -> &'static str {
        match self {
            Reduction::MaxAbs => "max_abs",
            Reduction::Min => "min",
            Reduction::Max => "max",
            Reduction::Rms => "rms",
            Reduction::Mean => "mean",
            Reduction::Final => "final",
            Reduction::FirstTimePast => "first_time_past",
            Reduction::LinearAbscissa => "linear_abscissa",
            Reduction::LinearDamping => "linear_damping",
        }
    }
}

#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct MetricSpec {
    /// Its column in runs.csv.
    pub name: String,
    /// `component.variable` names or patterns (`*` any run of characters, `?` one); none for `linear_abscissa`.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub variables: Vec<String>,
    pub reduce: Reduction,
    /// For `first_time_past`: the bound on |value|.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub bound: Option<f64>,
    /// The window: samples at or after this time (s).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub after: Option<f64>,
    /// The window: samples at or before this time (s).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub before: Option<f64>,
    /// The unit (default: the variables' unit in their FMU, seconds for `first_time_past`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub unit: Option<String>,
    /// Said in the plots and the summary.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub description: Option<String>,
}

/// A bound a metric must meet: `min`/`max` inclusive, `above`/`below` strict; `never`: the metric must not be
/// measured (a `first_time_past` that never happens). A metric a run did not measure fails every bound.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct CriterionSpec {
    pub metric: String,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub min: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub above: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub below: Option<f64>,
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub never: bool,
    /// Where the bound comes from, said in the summary and the README (e.g. "our reading of Figs. 3-4").
    #[serde(skip_serializing_if = "Option::is_none")]
    pub source: Option<String>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum PlotKind {
    /// A metric over a grid of two parameters, one cell per grid point, per variant.
    Heatmap,
    /// A metric against one grid parameter, one line per variant.
    Line,
    /// The distribution of a metric over the runs, the variants side by side.
    Histogram,
}

#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct PlotSpec {
    pub kind: PlotKind,
    pub metric: String,
    /// A logarithmic metric axis (colour bar, y axis or x axis).
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub log: bool,
    /// The file name (default: `<kind>_<metric>.png`, with the variant for heatmaps).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub file: Option<String>,
    /// Heatmaps: a `linear_abscissa` metric whose stable region (below 0, or below 1 for a sampled loop) is
    /// outlined over the map, the linear picture beside the simulated one.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub linear_boundary: Option<String>,
}

impl StudySpec {
    /// Reads `path` and every file it includes, resolved into one spec whose paths are absolute or relative
    /// to the current folder. Errors name the file and the field.
    pub fn from_file(path: &Path) -> Result<StudySpec> {
        Self::read(path, &mut vec![])
    }

    fn read(path: &Path, seen: &mut Vec<PathBuf>) -> Result<StudySpec> {
        let text = std::fs::read_to_string(path).at(path)?;
        let mut spec: StudySpec = toml::from_str(&text).map_err(|e| Error::Spec {
            file: path.to_path_buf(),
            field: e.span().map(|s| format!("line {}", line_of(&text, s.start))).unwrap_or_else(|| "the file".into()),
            message: e.message().to_owned(),
        })?;
        let folder = path.parent().unwrap_or(Path::new(""));
        spec.system = spec.system.map(|s| folder.join(s));
        for c in &mut spec.components {
            c.fmu = folder.join(&c.fmu);
        }
        let Some(include) = spec.include.take() else { return Ok(spec) };
        let included = folder.join(&include);
        let canonical =
            included.canonicalize().at(&included).map_err(|e| e.within(format!("{}: include", path.display())))?;
        if seen.contains(&canonical) {
            return Err(Error::Spec {
                file: path.to_path_buf(),
                field: "include".into(),
                message: format!("{} includes itself", include.display()),
            });
        }
        seen.push(canonical);
        // The included file's own errors name it; that it was included, and from where, is said here.
        let base = Self::read(&included, seen).map_err(|e| e.within(format!("{}: include", path.display())))?;
        Ok(base.overlaid_by(spec))
    }

    /// `base` (self) with `own`'s values where it gives them, and `own`'s list entries after the base's; a metric,
    /// variant or fixed value of the same name replaces the base's.
    fn overlaid_by(mut self, own: StudySpec) -> StudySpec {
        fn replace_named<T>(base: &mut Vec<T>, own: Vec<T>, name: impl Fn(&T) -> &str) {
            for item in own {
                match base.iter().position(|b| name(b) == name(&item)) {
                    Some(k) => base[k] = item,
                    None => base.push(item),
                }
            }
        }
        // A system is the including file's where it gives one (a path, or components), else the included file's.
        if own.system.is_some() || !own.components.is_empty() {
            self.system = own.system;
            self.components = own.components;
            self.connections = own.connections;
        } else {
            self.connections.extend(own.connections);
        }
        self.start = own.start.or(self.start);
        self.stop = own.stop.or(self.stop);
        self.step = own.step.or(self.step);
        self.seed = own.seed.or(self.seed);
        self.samples = own.samples.or(self.samples);
        self.fixed.extend(own.fixed);
        replace_named(&mut self.variants, own.variants, |v| &v.name);
        self.parameters.extend(own.parameters);
        for r in own.record {
            if !self.record.contains(&r) {
                self.record.push(r);
            }
        }
        replace_named(&mut self.metrics, own.metrics, |m| &m.name);
        self.stop_when = own.stop_when.or(self.stop_when);
        self.pass.extend(own.pass);
        if !own.plots.is_empty() {
            self.plots = own.plots;
        }
        if !own.model_exchange.is_empty() {
            self.model_exchange = own.model_exchange;
        }
        self.tolerance = own.tolerance.or(self.tolerance);
        self.solver = own.solver.or(self.solver);
        self.linear = own.linear.or(self.linear);
        self
    }

    /// The spec as TOML, includes resolved (what a cluster's workers are sent).
    pub fn to_toml(&self) -> Result<String> {
        let mut resolved = self.clone();
        resolved.system = resolved.system.map(|s| std::path::absolute(&s).unwrap_or(s));
        for c in &mut resolved.components {
            c.fmu = std::path::absolute(&c.fmu).unwrap_or_else(|_| c.fmu.clone());
        }
        toml::to_string(&resolved).map_err(|e| spec_error!("the spec", "cannot be written as TOML: {e}"))
    }
}

fn line_of(text: &str, offset: usize) -> usize {
    text.as_bytes()[..offset.min(text.len())].iter().filter(|&&b| b == b'\n').count() + 1
}
