//! The paper's figures from the FMUs: the CableRobot system run with the corrective term off (Fig. 2) and on
//! (Figs. 3 and 4), 20 s at 1 ms; CSVs, PNG plots, and a summary.

use std::fmt;
use std::path::{Path, PathBuf};

use plotters::prelude::*;

use super::error::{fail, Result};
use super::ssp::SspSystem;
use super::system::{CsvWriter, Results, RunReport, Schedule, Sink, System, SystemSpec};

/// |e| beyond which a run counts as diverged (m or rad): the paper's Fig. 2 criterion.
pub const DIVERGENCE_THRESHOLD: f64 = 0.1;
/// |e| beyond which the platform has left the workspace and a run is ended (m or rad).
pub const RUNAWAY_THRESHOLD: f64 = 1.0;

const SETTLE_TIME: f64 = 5.0;
const AXES: [(&str, &str); 3] = [("x", "m"), ("y", "m"), ("phi", "rad")];

/// The recorded variables of a paper run.
pub fn recorded() -> Vec<String> {
    let mut v: Vec<String> = AXES.iter().map(|(a, _)| format!("plant.{a}")).collect();
    v.extend((1..=4).map(|i| format!("plant.tension[{i}]")));
    v.extend(AXES.iter().map(|(a, _)| format!("controller.{a}_ref")));
    v.extend(AXES.iter().map(|(a, _)| format!("controller.e_{a}")));
    v.push("controller.lambda".into());
    v.extend((1..=4).map(|i| format!("controller.u[{i}]")));
    v
}

/// What the main job prints for one run (and writes to `summary.json`, in SI units).
#[derive(Debug, Clone, serde::Serialize)]
pub struct RunSummary {
    pub label: String,
    pub corrective: bool,
    pub diverged_at: Option<f64>,
    /// The run was ended because the platform left the workspace (|e| > 1).
    pub ended_at: Option<f64>,
    pub max_error_after_settle: [f64; 3],
    pub min_tension: f64,
    pub max_tension: f64,
    pub files: Vec<PathBuf>,
}

impl fmt::Display for RunSummary {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(f, "{} (corrective term {}):", self.label, if self.corrective { "on" } else { "off" })?;
        match self.diverged_at {
            Some(t) => writeln!(f, "  diverged: yes, |e| > {DIVERGENCE_THRESHOLD} at t = {t:.3} s")?,
            None => writeln!(f, "  diverged: no")?,
        }
        if let Some(t) = self.ended_at {
            writeln!(f, "  ended at t = {t:.3} s: the platform left the workspace (|e| > {RUNAWAY_THRESHOLD})")?;
        }
        let [ex, ey, ep] = self.max_error_after_settle;
        writeln!(
            f,
            "  max |e| after {SETTLE_TIME} s: x {:.3} mm, y {:.3} mm, phi {:.3} mrad",
            ex * 1e3,
            ey * 1e3,
            ep * 1e3
        )?;
        writeln!(f, "  cable tension: min {:.2} N, max {:.2} N", self.min_tension, self.max_tension)?;
        for p in &self.files {
            writeln!(f, "  wrote {}", p.display())?;
        }
        Ok(())
    }
}

/// The system of `ssp` as a spec (start values from its parameter bindings, steps from its OSP annotations),
/// 20 s at 1 ms unless the system says otherwise.
pub fn spec_from_ssp(system: &SspSystem, schedule: Schedule) -> SystemSpec {
    SystemSpec {
        components: system.component_specs(),
        connections: system.connection_specs(),
        start: system.start_time.unwrap_or(0.0),
        stop: system.stop_time.unwrap_or(20.0),
        step: system.base_step.unwrap_or(1e-3),
        schedule,
        outputs: Some(recorded()),
        log_all: false,
        progress: true,
        output_interval: 1,
    }
}

/// Runs the system once, with the controller's `corrective` parameter set as given, into `sink`; the run ends
/// early when the platform leaves the workspace (some |e| > [`RUNAWAY_THRESHOLD`]).
pub fn run_into<S: Sink>(system: &SspSystem, corrective: bool, schedule: Schedule, sink: S) -> Result<(RunReport, S)> {
    let mut spec = spec_from_ssp(system, schedule);
    let controller = spec
        .components
        .iter_mut()
        .find(|c| c.name == "controller")
        .ok_or_else(|| fail!("the system has no component named controller"))?;
    controller.values.push(("corrective".into(), corrective.to_string()));
    run_with(&mut System::new(spec)?, sink, RUNAWAY_THRESHOLD)
}

/// Runs `system` (which records the paper's columns) into `sink`, ending the run at the first row where some
/// |e| > `end_at` ([`RUNAWAY_THRESHOLD`]: the platform left the workspace; [`DIVERGENCE_THRESHOLD`]: as soon
/// as the run counts as diverged, which is all a sweep needs to know).
pub fn run_with<S: Sink>(system: &mut System, sink: S, end_at: f64) -> Result<(RunReport, S)> {
    let mut both = (sink, Runaway { end_at, columns: [0; 3] });
    let report = system.run(&mut both)?;
    Ok((report, both.0))
}

/// Ends a run at the first row where some |e| exceeds `end_at`; it finds the error columns by name as the run
/// begins, from the names the run hands every sink.
struct Runaway {
    end_at: f64,
    columns: [usize; 3],
}

impl Sink for Runaway {
    fn begin(&mut self, names: &[String]) -> Result<()> {
        for (column, (a, _)) in self.columns.iter_mut().zip(AXES) {
            *column = names
                .iter()
                .position(|n| *n == format!("controller.e_{a}"))
                .ok_or_else(|| fail!("the run does not record controller.e_{a}"))?;
        }
        Ok(())
    }

    fn row(&mut self, _: f64, values: &[f64]) -> Result<bool> {
        Ok(self.columns.iter().all(|&c| values[c].abs() <= self.end_at))
    }
}

/// [`run_into`] with every recorded column kept in memory.
pub fn run_once(system: &SspSystem, corrective: bool, schedule: Schedule) -> Result<Results> {
    let (_, results) = run_into(system, corrective, schedule, Results::default())?;
    Ok(results)
}

pub fn summarize(label: &str, corrective: bool, r: &Results, stop: f64) -> RunSummary {
    let mut metrics = Metrics::new(SETTLE_TIME);
    metrics.begin(&r.names).expect("the paper's columns are recorded");
    let mut row = vec![0.0; r.names.len()];
    for (k, &t) in r.times.iter().enumerate() {
        for (value, column) in row.iter_mut().zip(&r.columns) {
            *value = column[k];
        }
        metrics.row(t, &row).expect("metrics accept every row");
    }
    let end = *r.times.last().unwrap_or(&0.0);
    RunSummary {
        label: label.into(),
        corrective,
        diverged_at: metrics.diverged_at,
        ended_at: (end < stop - 1e-9).then_some(end),
        max_error_after_settle: metrics.max_error,
        min_tension: metrics.min_tension,
        max_tension: metrics.max_tension,
        files: vec![],
    }
}

/// The paper's figures of merit of one closed-loop run, accumulated as the run goes (nothing is kept per
/// step): the first time some |e| exceeds [`DIVERGENCE_THRESHOLD`], max and RMS |e| per axis from the settling
/// time on, and the smallest and largest cable tension.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Metrics {
    #[serde(skip)]
    settle: f64,
    #[serde(skip)]
    columns: Option<([usize; 3], [usize; 4])>,
    #[serde(skip)]
    squares: [f64; 3],
    #[serde(skip)]
    settled_samples: u64,
    pub diverged_at: Option<f64>,
    /// max |e_x|, |e_y|, |e_phi| (m, rad) for t >= the settling time.
    pub max_error: [f64; 3],
    /// RMS of e_x, e_y, e_phi for t >= the settling time.
    pub rms_error: [f64; 3],
    pub min_tension: f64,
    pub max_tension: f64,
    /// The last time recorded.
    pub end_time: f64,
}

impl Metrics {
    pub fn new(settle: f64) -> Metrics {
        Metrics {
            settle,
            columns: None,
            squares: [0.0; 3],
            settled_samples: 0,
            diverged_at: None,
            max_error: [0.0; 3],
            rms_error: [0.0; 3],
            min_tension: f64::INFINITY,
            max_tension: f64::NEG_INFINITY,
            end_time: 0.0,
        }
    }

    /// The paper's thresholds (Figs. 3-4, as the tests use them): no divergence, max |e| after settling within
    /// 2 mm, 5 mm and 5 mrad, and every cable above 1 N throughout.
    pub fn meets_paper_thresholds(&self, stop: f64) -> bool {
        self.diverged_at.is_none()
            && self.end_time >= stop - 1e-9
            && self.max_error[0] <= 2e-3
            && self.max_error[1] <= 5e-3
            && self.max_error[2] <= 5e-3
            && self.min_tension > 1.0
    }
}

impl Sink for Metrics {
    fn begin(&mut self, names: &[String]) -> Result<()> {
        let find = |n: String| {
            names
                .iter()
                .position(|m| *m == n)
                .ok_or_else(|| fail!("the run does not record {n}, which the paper's metrics need"))
        };
        let errors = [find("controller.e_x".into())?, find("controller.e_y".into())?, find("controller.e_phi".into())?];
        let tensions = [
            find("plant.tension[1]".into())?,
            find("plant.tension[2]".into())?,
            find("plant.tension[3]".into())?,
            find("plant.tension[4]".into())?,
        ];
        self.columns = Some((errors, tensions));
        Ok(())
    }

    fn row(&mut self, time: f64, values: &[f64]) -> Result<bool> {
        let (errors, tensions) = self.columns.expect("begin comes first");
        let e = errors.map(|c| values[c]);
        if self.diverged_at.is_none() && e.iter().any(|v| v.abs() > DIVERGENCE_THRESHOLD) {
            self.diverged_at = Some(time);
        }
        if time >= self.settle - 1e-12 {
            self.settled_samples += 1;
            for (a, &e) in e.iter().enumerate() {
                self.max_error[a] = self.max_error[a].max(e.abs());
                self.squares[a] += e * e;
                self.rms_error[a] = (self.squares[a] / self.settled_samples as f64).sqrt();
            }
        }
        for c in tensions {
            self.min_tension = self.min_tension.min(values[c]);
            self.max_tension = self.max_tension.max(values[c]);
        }
        self.end_time = time;
        Ok(true)
    }
}

struct Series<'a> {
    label: String,
    values: &'a [f64],
    color: RGBColor,
    dashed: bool,
}

struct Panel<'a> {
    y_label: String,
    series: Vec<Series<'a>>,
}

pub(crate) fn register_font() {
    // Embedded, so the plots have text on machines without system fonts.
    let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, dejavu::sans::regular());
}

/// Draws stacked panels against time into a PNG, via a temporary file.
fn draw(path: &Path, title: &str, times: &[f64], panels: &[Panel]) -> Result<()> {
    register_font();
    let partial = path.with_extension("partial.png");
    let err = |e: &dyn fmt::Display| fail!("drawing {}: {e}", path.display());
    {
        let root = BitMapBackend::new(&partial, (1100, 300 * panels.len() as u32 + 60)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| err(&e))?;
        let root = root.titled(title, ("sans-serif", 26)).map_err(|e| err(&e))?;
        let t0 = times.first().copied().unwrap_or(0.0);
        let t1 = times.last().copied().unwrap_or(1.0).max(t0 + 1e-9);
        for (area, panel) in root.split_evenly((panels.len(), 1)).iter().zip(panels) {
            let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
            for s in &panel.series {
                for &v in s.values.iter().filter(|v| v.is_finite()) {
                    lo = lo.min(v);
                    hi = hi.max(v);
                }
            }
            if !(hi > lo) {
                lo -= 1.0;
                hi += 1.0;
            }
            let pad = 0.08 * (hi - lo);
            let mut chart = ChartBuilder::on(area)
                .margin(12)
                .x_label_area_size(40)
                .y_label_area_size(80)
                .build_cartesian_2d(t0..t1, (lo - pad)..(hi + pad))
                .map_err(|e| err(&e))?;
            chart
                .configure_mesh()
                .x_desc("t [s]")
                .y_desc(panel.y_label.as_str())
                .label_style(("sans-serif", 15))
                .axis_desc_style(("sans-serif", 17))
                .draw()
                .map_err(|e| err(&e))?;
            for s in &panel.series {
                let color = s.color;
                let points = times.iter().copied().zip(s.values.iter().copied()).filter(|(_, v)| v.is_finite());
                let style = color.stroke_width(2);
                let drawn = if s.dashed {
                    chart.draw_series(DashedLineSeries::new(points, 8, 5, style)).map_err(|e| err(&e))?
                } else {
                    chart.draw_series(LineSeries::new(points, style)).map_err(|e| err(&e))?
                };
                drawn
                    .label(s.label.as_str())
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 24, y)], color.stroke_width(2)));
            }
            chart
                .configure_series_labels()
                .position(SeriesLabelPosition::UpperRight)
                .label_font(("sans-serif", 15))
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK)
                .draw()
                .map_err(|e| err(&e))?;
        }
        root.present().map_err(|e| err(&e))?;
    }
    std::fs::rename(&partial, path).map_err(|e| fail!("{}: {e}", path.display()))
}

const COLORS: [RGBColor; 4] =
    [RGBColor(31, 119, 180), RGBColor(214, 39, 40), RGBColor(44, 160, 44), RGBColor(148, 103, 189)];

/// The columns the summary and the plots read: the pose, its reference, the errors and the tensions.
fn plotted() -> Vec<String> {
    let mut v: Vec<String> = AXES
        .iter()
        .flat_map(|(a, _)| [format!("plant.{a}"), format!("controller.{a}_ref"), format!("controller.e_{a}")])
        .collect();
    v.extend((1..=4).map(|i| format!("plant.tension[{i}]")));
    v
}

/// Draws the pose, error and tension plots of one run into `out`; returns their paths.
pub fn write_plots(out: &Path, stem: &str, title: &str, r: &Results) -> Result<Vec<PathBuf>> {
    let mut files = vec![];
    let col = |n: &str| r.column(n).expect("plotted column");
    let pose: Vec<Panel> = AXES
        .iter()
        .map(|(a, unit)| Panel {
            y_label: format!("{a} [{unit}]"),
            series: vec![
                Series {
                    label: format!("{a} (plant)"),
                    values: col(&format!("plant.{a}")),
                    color: COLORS[0],
                    dashed: false,
                },
                Series {
                    label: format!("{a}_d (reference)"),
                    values: col(&format!("controller.{a}_ref")),
                    color: COLORS[1],
                    dashed: true,
                },
            ],
        })
        .collect();
    let errors: Vec<Panel> = AXES
        .iter()
        .map(|(a, unit)| Panel {
            y_label: format!("e_{a} [{unit}]"),
            series: vec![Series {
                label: format!("e_{a} = {a}_d - {a}"),
                values: col(&format!("controller.e_{a}")),
                color: COLORS[0],
                dashed: false,
            }],
        })
        .collect();
    let tension = [Panel {
        y_label: "tension [N]".into(),
        series: (1..=4)
            .map(|i| Series {
                label: format!("cable {i}"),
                values: col(&format!("plant.tension[{i}]")),
                color: COLORS[i - 1],
                dashed: false,
            })
            .collect(),
    }];
    for (suffix, what, panels) in [
        ("pose", "position and orientation", &pose[..]),
        ("errors", "tracking errors", &errors[..]),
        ("tensions", "cable tensions", &tension[..]),
    ] {
        let path = out.join(format!("{stem}_{suffix}.png"));
        draw(&path, &format!("{title}: {what}"), &r.times, panels)?;
        files.push(path);
    }
    Ok(files)
}

/// The main job: both runs on the system in `ssp`, files into `out`, summaries returned.
/// The paper's two runs: writes their CSVs and plots and `summary.json` into `out`; returns the summaries and
/// the path of `summary.json`.
pub fn run_paper(ssp: &Path, out: &Path, schedule: Schedule) -> Result<(Vec<RunSummary>, PathBuf)> {
    let system = SspSystem::open(ssp)?;
    std::fs::create_dir_all(out).map_err(|e| fail!("{}: {e}", out.display()))?;
    let stop = system.stop_time.unwrap_or(20.0);
    let mut summaries = vec![];
    for (corrective, stem, label) in [
        (false, "fig2_rigid_law", "Fig. 2, rigid law u_r alone"),
        (true, "fig3_composite_law", "Figs. 3-4, composite law u_r + Kd (L1dot - L2dot)"),
    ] {
        // Every recorded column streams to the CSV; only the plotted ones are kept in memory.
        let csv_path = out.join(format!("{stem}.csv"));
        let (_, (kept, csv)) =
            run_into(&system, corrective, schedule, (Results::keeping(&plotted()), CsvWriter::create(&csv_path)?))?;
        csv.finish()?;
        let mut s = summarize(label, corrective, &kept, stop);
        s.files = std::iter::once(csv_path).chain(write_plots(out, stem, label, &kept)?).collect();
        summaries.push(s);
    }
    let json = out.join("summary.json");
    write_summary(&json, ssp, schedule, &summaries)?;
    Ok((summaries, json))
}

/// `summary.json`: what was run and each run's figures, written via a temporary file.
fn write_summary(path: &Path, ssp: &Path, schedule: Schedule, runs: &[RunSummary]) -> Result<()> {
    #[derive(serde::Serialize)]
    struct Summary<'a> {
        ssp: &'a Path,
        schedule: &'a str,
        divergence_threshold: f64,
        runaway_threshold: f64,
        settle_time: f64,
        runs: &'a [RunSummary],
    }
    let summary = Summary {
        ssp,
        schedule: match schedule {
            Schedule::GaussSeidel => "gauss-seidel",
            Schedule::Jacobi => "jacobi",
            Schedule::Sampled => "sampled",
        },
        divergence_threshold: DIVERGENCE_THRESHOLD,
        runaway_threshold: RUNAWAY_THRESHOLD,
        settle_time: SETTLE_TIME,
        runs,
    };
    let text = serde_json::to_string_pretty(&summary).map_err(|e| fail!("{}: {e}", path.display()))?;
    let partial = path.with_extension("json.partial");
    std::fs::write(&partial, text + "\n").and_then(|_| std::fs::rename(&partial, path)).map_err(|e| {
        let _ = std::fs::remove_file(&partial);
        fail!("writing {}: {e}", path.display())
    })
}
