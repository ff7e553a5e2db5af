//! What a study writes: runs.csv (one row per run; a metric a run did not measure is an empty cell) and
//! summary.json (per variant: counts by status, how many pass, and each metric's quantiles).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::Serialize;

use crate::error::{write_atomically, Error, Result};

use super::{Bound, Plan, RunRow, RunStatus};

/// The column names of runs.csv.
pub fn header(plan: &Plan) -> Vec<String> {
    let mut h: Vec<String> = ["index", "variant"].map(String::from).to_vec();
    h.extend(plan.parameters.iter().map(|p| p.label.clone()));
    h.extend(plan.metrics.iter().map(|m| m.name.clone()));
    h.extend(["end_time", "passes", "status", "reason"].map(String::from));
    h
}

fn quoted(text: &str) -> String {
    format!("\"{}\"", text.replace('"', "\"\""))
}

/// Writes runs.csv (one row per run, in index order) via a temporary file.
pub fn write_runs(path: &Path, plan: &Plan, rows: &[RunRow]) -> Result<()> {
    write_atomically(path, runs_text(plan, rows).as_bytes())
}

/// The text of runs.csv.
pub fn runs_text(plan: &Plan, rows: &[RunRow]) -> String {
    let mut text = header(plan).iter().map(|h| quoted(h)).collect::<Vec<_>>().join(",") + "\n";
    let mut digits = zmij::Buffer::new();
    for r in rows {
        text += &format!("{},{}", r.index, quoted(&plan.variants[r.variant].name));
        for v in &r.values {
            text.push(',');
            text.push_str(digits.format(*v));
        }
        for k in 0..plan.metrics.len() {
            text.push(',');
            if let Some(v) = r.metric(k) {
                text.push_str(digits.format(v));
            }
        }
        text.push(',');
        if let Some(m) = &r.measured {
            text.push_str(digits.format(m.end_time));
        }
        text += &format!(",{},{},{}\n", r.passes as u8, r.status.word(), quoted(&r.reason));
    }
    text
}

#[derive(Serialize)]
struct MetricSummary {
    /// Runs that measured it.
    measured: usize,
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
    /// Runs per status word.
    status: BTreeMap<&'static str, usize>,
    passing: usize,
    fraction_passing: Option<f64>,
    metrics: BTreeMap<String, Option<MetricSummary>>,
}

#[derive(Serialize)]
struct MetricInfo<'a> {
    name: &'a str,
    unit: &'a str,
    means: String,
}

#[derive(Serialize)]
struct CriterionInfo<'a> {
    metric: &'a str,
    bound: String,
    #[serde(skip_serializing_if = "Option::is_none")]
    source: Option<&'a str>,
}

#[derive(Serialize)]
struct Summary<'a> {
    spec: &'a Path,
    system: &'a str,
    runs_planned: u64,
    runs_finished: usize,
    interrupted: bool,
    seed: u64,
    metrics: Vec<MetricInfo<'a>>,
    pass: Vec<CriterionInfo<'a>>,
    variants: BTreeMap<String, VariantSummary>,
    /// The plots written beside it (file names in the folder), so that a later run of the study replaces them.
    plots: Vec<String>,
}

/// The `q`-quantile of sorted values, linearly interpolated.
pub fn quantile(sorted: &[f64], q: f64) -> f64 {
    let x = q * (sorted.len() - 1) as f64;
    let (i, f) = (x.floor() as usize, x - x.floor());
    if i + 1 < sorted.len() {
        sorted[i] + f * (sorted[i + 1] - sorted[i])
    } else {
        sorted[i]
    }
}

fn metric_summary(mut values: Vec<f64>) -> Option<MetricSummary> {
    values.retain(|x| x.is_finite());
    values.sort_by(f64::total_cmp);
    (!values.is_empty()).then(|| MetricSummary {
        measured: values.len(),
        min: values[0],
        p5: quantile(&values, 0.05),
        p25: quantile(&values, 0.25),
        median: quantile(&values, 0.5),
        p75: quantile(&values, 0.75),
        p95: quantile(&values, 0.95),
        max: values[values.len() - 1],
    })
}

/// A bound in words: "<= 0.002 m".
pub fn bound_text(bound: Bound, unit: &str) -> String {
    let unit = if unit.is_empty() { String::new() } else { format!(" {unit}") };
    match bound {
        Bound::Min(b) => format!(">= {b}{unit}"),
        Bound::Max(b) => format!("<= {b}{unit}"),
        Bound::Above(b) => format!("> {b}{unit}"),
        Bound::Below(b) => format!("< {b}{unit}"),
        Bound::Never => "never measured".into(),
    }
}

/// Writes summary.json: what was run, the metrics and criteria, and per variant the counts, the passing runs
/// and each metric's quantiles.
pub fn write_summary(path: &Path, plan: &Plan, rows: &[RunRow], interrupted: bool, plots: &[PathBuf]) -> Result<()> {
    write_atomically(path, summary_text(plan, rows, interrupted, plots).as_bytes())
}

/// The text of summary.json.
pub fn summary_text(plan: &Plan, rows: &[RunRow], interrupted: bool, plots: &[PathBuf]) -> String {
    let mut variants = BTreeMap::new();
    for (vi, v) in plan.variants.iter().enumerate() {
        let mine: Vec<&RunRow> = rows.iter().filter(|r| r.variant == vi).collect();
        let metrics = plan
            .metrics
            .iter()
            .enumerate()
            .map(|(k, m)| (m.name.clone(), metric_summary(mine.iter().filter_map(|r| r.metric(k)).collect())))
            .collect();
        let status =
            RunStatus::ALL.iter().map(|s| (s.word(), mine.iter().filter(|r| r.status == *s).count())).collect();
        let passing = mine.iter().filter(|r| r.passes).count();
        variants.insert(
            v.name.clone(),
            VariantSummary {
                runs: mine.len(),
                status,
                passing,
                fraction_passing: (!mine.is_empty()).then(|| passing as f64 / mine.len() as f64),
                metrics,
            },
        );
    }
    let summary = Summary {
        spec: &plan.file,
        system: &plan.system,
        runs_planned: plan.runs(),
        runs_finished: rows.len(),
        interrupted,
        seed: plan.spec.seed.unwrap_or(0),
        metrics: plan.metrics.iter().map(|m| MetricInfo { name: &m.name, unit: &m.unit, means: m.explain() }).collect(),
        pass: plan
            .criteria
            .iter()
            .map(|c| {
                let m = &plan.metrics[c.metric];
                CriterionInfo { metric: &m.name, bound: bound_text(c.bound, &m.unit), source: c.source.as_deref() }
            })
            .collect(),
        variants,
        plots: plots.iter().filter_map(|p| p.file_name()).map(|n| n.to_string_lossy().into_owned()).collect(),
    };
    serde_json::to_string_pretty(&summary).expect("a summary is plain data") + "\n"
}

/// Makes `out` ready for the study of `spec`: created where missing; where it holds a study's results already
/// (runs.csv, summary.json), those and the plots its summary lists are removed first, when they are this
/// spec's own (run again) or `force` says so; another study's results are refused, named, so that nothing of
/// one study is left beside another's. A file where the folder should be is refused too.
pub fn prepare_out(out: &Path, spec: &Path, force: bool) -> Result<()> {
    let shown = || out.display().to_string();
    if out.exists() && !out.is_dir() {
        return Err(Error::option("--out", &shown(), "is a file, not a folder"));
    }
    if !out.exists() {
        return std::fs::create_dir_all(out).map_err(|e| Error::io(out, e));
    }
    let (runs, summary) = (out.join("runs.csv"), out.join("summary.json"));
    if !runs.exists() && !summary.exists() {
        return Ok(());
    }
    let earlier: Option<serde_json::Value> =
        std::fs::read_to_string(&summary).ok().and_then(|t| serde_json::from_str(&t).ok());
    let earlier_spec = earlier.as_ref().and_then(|e| e["spec"].as_str()).map(PathBuf::from);
    let same = |a: &Path, b: &Path| match (a.canonicalize(), b.canonicalize()) {
        (Ok(a), Ok(b)) => a == b,
        _ => false,
    };
    if !force && !earlier_spec.as_deref().is_some_and(|e| same(e, spec)) {
        let whose = earlier_spec.map_or("another study".to_owned(), |e| format!("the study {}", e.display()));
        return Err(Error::option(
            "--out",
            &shown(),
            format!("holds the results of {whose}: give another folder, or --force to replace them"),
        ));
    }
    let plots = earlier.as_ref().and_then(|e| e["plots"].as_array().cloned()).unwrap_or_default();
    let written = plots.iter().filter_map(|p| p.as_str()).map(|name| out.join(name));
    for file in [runs, summary].into_iter().chain(written) {
        match std::fs::remove_file(&file) {
            Err(e) if e.kind() != std::io::ErrorKind::NotFound => return Err(Error::io(&file, e)),
            _ => {}
        }
    }
    Ok(())
}

/// Runs per status, in words: "12 ok, 3 stopped, 1 failed".
pub fn status_counts(rows: &[RunRow]) -> String {
    let parts: Vec<String> = RunStatus::ALL
        .iter()
        .map(|s| (s, rows.iter().filter(|r| r.status == *s).count()))
        .filter(|(_, n)| *n > 0)
        .map(|(s, n)| format!("{n} {}", s.word()))
        .collect();
    if parts.is_empty() {
        "no runs".into()
    } else {
        parts.join(", ")
    }
}
