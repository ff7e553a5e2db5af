//! Metrics measured as a run goes: each a reduction of some recorded columns over a time window, kept as a
//! running value (nothing is stored per step). A metric whose window the run never reached is not measured
//! (`None`), never a made-up zero.

use crate::error::{fail, Result};
use crate::sinks::Sink;
use fmi_import::instance::Value;

use super::spec::Reduction;

/// Window edges are compared with this slack, so that `after = 5` includes the sample at 5 s that a sum of
/// steps puts at 4.999999999999.
const WINDOW_SLACK: f64 = 1e-12;

/// A metric, checked: its recorded columns are named, its window and bound known.
#[derive(Debug, Clone)]
pub struct Metric {
    pub name: String,
    pub reduce: Reduction,
    /// The recorded variables it reduces (`component.variable`, patterns expanded).
    pub variables: Vec<String>,
    pub bound: Option<f64>,
    pub after: Option<f64>,
    pub before: Option<f64>,
    pub unit: String,
    pub description: Option<String>,
}

impl Metric {
    fn contains(&self, time: f64) -> bool {
        self.after.is_none_or(|a| time >= a - WINDOW_SLACK) && self.before.is_none_or(|b| time <= b + WINDOW_SLACK)
    }

    /// A word for people: "max |spring.x| after 5 s".
    pub fn explain(&self) -> String {
        if let Some(d) = &self.description {
            return d.clone();
        }
        let vars = self.variables.join(", ");
        let what = match self.reduce {
            Reduction::LinearAbscissa => {
                return "the largest real part of the linearized loop's eigenvalues (largest |z| where sampled)".into()
            }
            Reduction::LinearDamping => return "the smallest damping ratio of the linearized loop's modes".into(),
            Reduction::MaxAbs => format!("max |{vars}|"),
            Reduction::FirstTimePast => format!("first time |{vars}| > {}", self.bound.unwrap_or(f64::NAN)),
            other => format!("{} of {vars}", other.word()),
        };
        match (self.after, self.before) {
            (Some(a), Some(b)) => format!("{what} from {a} to {b} s"),
            (Some(a), None) => format!("{what} after {a} s"),
            (None, Some(b)) => format!("{what} before {b} s"),
            (None, None) => what,
        }
    }
}

/// One metric's running value.
#[derive(Debug, Clone, Copy, Default)]
struct Running {
    value: Option<f64>,
    sum: f64,
    samples: u64,
}

/// What a run measured: one value per metric (`None`: not measured), and the last recorded time.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Measured {
    pub values: Vec<Option<f64>>,
    pub end_time: f64,
    /// The run was ended by the study's stop condition at this time.
    pub stopped_at: Option<f64>,
}

/// A [`Sink`] that measures `metrics` over the rows of a run (metric k reads the recorded columns
/// `columns[k]`), and ends the run once the metric `stop_when` (an index into `metrics`) is measured.
pub struct Measure<'a> {
    metrics: &'a [Metric],
    columns: &'a [Vec<usize>],
    stop_when: Option<usize>,
    running: Vec<Running>,
    end_time: f64,
    stopped_at: Option<f64>,
}

impl<'a> Measure<'a> {
    pub fn new(metrics: &'a [Metric], columns: &'a [Vec<usize>], stop_when: Option<usize>) -> Measure<'a> {
        Measure {
            metrics,
            columns,
            stop_when,
            running: vec![Running::default(); metrics.len()],
            end_time: f64::NAN,
            stopped_at: None,
        }
    }

    pub fn finish(&self) -> Measured {
        let values = self
            .metrics
            .iter()
            .zip(&self.running)
            .map(|(m, r)| match m.reduce {
                Reduction::Rms => r.value.map(|_| (r.sum / r.samples as f64).sqrt()),
                Reduction::Mean => r.value.map(|_| r.sum / r.samples as f64),
                _ => r.value,
            })
            .collect();
        Measured { values, end_time: self.end_time, stopped_at: self.stopped_at }
    }
}

impl Sink for Measure<'_> {
    fn begin(&mut self, names: &[String]) -> Result<()> {
        for (m, columns) in self.metrics.iter().zip(self.columns) {
            if let Some(c) = columns.iter().find(|&&c| c >= names.len()) {
                return Err(fail!("metric {}: the run records {} columns, not column {c}", m.name, names.len()));
            }
        }
        self.running = vec![Running::default(); self.metrics.len()];
        Ok(())
    }

    fn row(&mut self, time: f64, values: &[Value]) -> Result<bool> {
        for ((m, columns), r) in self.metrics.iter().zip(self.columns).zip(&mut self.running) {
            if !m.contains(time) {
                continue;
            }
            let samples = columns.iter().map(|&c| values[c].as_f64());
            match m.reduce {
                Reduction::MaxAbs => r.value = Some(samples.fold(r.value.unwrap_or(0.0), |a, v| a.max(v.abs()))),
                Reduction::Min => r.value = Some(samples.fold(r.value.unwrap_or(f64::INFINITY), f64::min)),
                Reduction::Max => r.value = Some(samples.fold(r.value.unwrap_or(f64::NEG_INFINITY), f64::max)),
                Reduction::Rms | Reduction::Mean => {
                    for v in samples {
                        r.sum += if m.reduce == Reduction::Rms { v * v } else { v };
                        r.samples += 1;
                    }
                    r.value = Some(0.0);
                }
                Reduction::Final => r.value = columns.last().map(|&c| values[c].as_f64()),
                // Of the linearization, not of the rows (filled in by the plan).
                Reduction::LinearAbscissa | Reduction::LinearDamping => {}
                Reduction::FirstTimePast => {
                    let bound = m.bound.unwrap_or(f64::INFINITY);
                    if r.value.is_none() && columns.iter().any(|&c| values[c].as_f64().abs() > bound) {
                        r.value = Some(time);
                    }
                }
            }
        }
        self.end_time = time;
        if let Some(k) = self.stop_when {
            if self.running[k].value.is_some() {
                self.stopped_at = Some(time);
                return Ok(false);
            }
        }
        Ok(true)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn metric(reduce: Reduction, after: Option<f64>) -> Metric {
        Metric {
            name: "m".into(),
            reduce,
            variables: vec!["a".into(), "b".into()],
            bound: Some(1.5),
            after,
            before: None,
            unit: String::new(),
            description: None,
        }
    }

    fn measure(metrics: &[Metric], stop: Option<usize>, rows: &[(f64, [f64; 2])]) -> Measured {
        let columns = vec![vec![0, 1]; metrics.len()];
        let mut m = Measure::new(metrics, &columns, stop);
        m.begin(&["a".into(), "b".into()]).unwrap();
        for (t, v) in rows {
            if !m.row(*t, &v.map(Value::Real)).unwrap() {
                break;
            }
        }
        m.finish()
    }

    const ROWS: [(f64, [f64; 2]); 4] = [(0.0, [1.0, -3.0]), (1.0, [2.0, 0.5]), (2.0, [-1.0, 1.0]), (3.0, [0.0, 4.0])];

    #[test]
    fn each_reduction_over_every_sample_of_its_window() {
        let all: Vec<Metric> = [
            Reduction::MaxAbs,
            Reduction::Min,
            Reduction::Max,
            Reduction::Rms,
            Reduction::Mean,
            Reduction::Final,
            Reduction::FirstTimePast,
        ]
        .into_iter()
        .map(|r| metric(r, Some(1.0)))
        .collect();
        let got = measure(&all, None, &ROWS).values;
        let window = [2.0, 0.5, -1.0, 1.0, 0.0, 4.0];
        let rms = (window.iter().map(|v| v * v).sum::<f64>() / 6.0).sqrt();
        let mean = window.iter().sum::<f64>() / 6.0;
        assert_eq!(got, [Some(4.0), Some(-1.0), Some(4.0), Some(rms), Some(mean), Some(4.0), Some(1.0)]);
    }

    #[test]
    fn a_window_the_run_never_reached_is_not_measured_and_the_stop_metric_ends_the_run() {
        let late = [metric(Reduction::MaxAbs, Some(10.0)), metric(Reduction::FirstTimePast, None)];
        let got = measure(&late, Some(1), &ROWS);
        assert_eq!(got.values, [None, Some(0.0)]);
        assert_eq!((got.end_time, got.stopped_at), (0.0, Some(0.0)), "|b| = 3 > 1.5 at t = 0 ends the run there");
    }
}
