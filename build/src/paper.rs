//! `cargo xtask paper`: the paper's two runs (`examples/paper/figures.toml`: the rigid law alone, Fig. 2, and the
//! composite law, Figs. 3-4) through cablesim's library, measured as the spec says, with the figures' layouts
//! (pose against reference, tracking errors, cable tensions), the robot drawn, and a summary. cablesim itself
//! knows none of this: the runs, metrics and bounds are the spec's, the drawings are here. Each run is made twice:
//! sampled, as co-simulation at the spec's step (1 ms), and in continuous time, the plant and the controller as
//! model exchange integrated together by cablesim, as the paper writes its law.

use std::fmt;
use std::path::{Path, PathBuf};

use cablesim::error::{write_atomically, Error, Result};
use cablesim::plot::{drawing_error, png, Axis, COLORS};
use cablesim::sinks::{CsvWriter, Results};
use cablesim::study::metrics::Measured;
use cablesim::study::spec::StudySpec;
use cablesim::study::Plan;
use cablesim::system::open_fmus;
use plotters::prelude::*;

use crate::robot;

const AXES: [(&str, &str); 3] = [("x", "m"), ("y", "m"), ("phi", "rad")];

/// One run as the main job prints it (and writes to `summary.json`, in SI units).
#[derive(Debug, Clone, serde::Serialize)]
pub struct RunSummary {
    pub label: String,
    pub corrective: bool,
    /// "co-simulation" (sampled at the communication step) or "model exchange" (continuous time).
    pub interface: &'static str,
    /// For a continuous-time run: the largest |x|, |y|, |phi| difference from the sampled run of the same
    /// variant, over the time both ran.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub gap_to_sampled: Option<[f64; 3]>,
    /// Why the run ended before its stop time when no metric ended it (a discarded step, a stuck solver).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub cut_short: Option<String>,
    pub diverged_at: Option<f64>,
    /// The run was ended because the platform left the workspace.
    pub ended_at: Option<f64>,
    pub max_error_after_settle: [f64; 3],
    pub min_tension: f64,
    pub max_tension: f64,
    pub files: Vec<PathBuf>,
    #[serde(skip)]
    settle: f64,
    #[serde(skip)]
    divergence: f64,
    #[serde(skip)]
    runaway: f64,
}

impl fmt::Display for RunSummary {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(f, "{} (corrective term {}):", self.label, if self.corrective { "on" } else { "off" })?;
        match self.diverged_at {
            Some(t) => writeln!(f, "  diverged: yes, |e| > {} at t = {t:.3} s", self.divergence)?,
            None => writeln!(f, "  diverged: no")?,
        }
        if let Some(t) = self.ended_at {
            writeln!(f, "  ended at t = {t:.3} s: the platform left the workspace (|e| > {})", self.runaway)?;
        }
        if let Some(why) = &self.cut_short {
            writeln!(f, "  ended early: {why}")?;
        }
        let [ex, ey, ep] = self.max_error_after_settle;
        writeln!(
            f,
            "  max |e| after {} s: x {:.3} mm, y {:.3} mm, phi {:.3} mrad",
            self.settle,
            ex * 1e3,
            ey * 1e3,
            ep * 1e3
        )?;
        writeln!(f, "  cable tension: min {:.2} N, max {:.2} N", self.min_tension, self.max_tension)?;
        if let Some([x, y, phi]) = self.gap_to_sampled {
            writeln!(f, "  vs the sampled run: max |difference| x {:.3e} m, y {:.3e} m, phi {:.3e} rad", x, y, phi)?;
        }
        for p in &self.files {
            writeln!(f, "  wrote {}", p.display())?;
        }
        Ok(())
    }
}

/// The value of the spec's metric `name` in a run, NaN when the run did not measure it.
fn metric(plan: &Plan, measured: &Measured, name: &str) -> Result<Option<f64>> {
    let k = plan
        .metrics
        .iter()
        .position(|m| m.name == name)
        .ok_or_else(|| Error::Invalid(format!("{}: the paper job needs the metric {name}", plan.file.display())))?;
    Ok(measured.values[k])
}

/// The bound of the spec's `first_time_past` metric `name`.
fn bound(plan: &Plan, name: &str) -> f64 {
    plan.metrics.iter().find(|m| m.name == name).and_then(|m| m.bound).unwrap_or(f64::NAN)
}

fn summarize(plan: &Plan, label: &str, corrective: bool, measured: &Measured) -> Result<RunSummary> {
    let m = |name: &str| metric(plan, measured, name);
    let settle = plan.metrics.iter().find(|m| m.name == "max_e_x").and_then(|m| m.after).unwrap_or(0.0);
    Ok(RunSummary {
        label: label.into(),
        corrective,
        interface: "co-simulation",
        gap_to_sampled: None,
        cut_short: None,
        diverged_at: m("diverged_at")?,
        ended_at: measured.stopped_at,
        max_error_after_settle: [m("max_e_x")?, m("max_e_y")?, m("max_e_phi")?].map(|v| v.unwrap_or(f64::NAN)),
        min_tension: m("min_tension")?.unwrap_or(f64::NAN),
        max_tension: m("max_tension")?.unwrap_or(f64::NAN),
        files: vec![],
        settle,
        divergence: bound(plan, "diverged_at"),
        runaway: bound(plan, "left_workspace_at"),
    })
}

pub(crate) struct Series<'a> {
    pub label: String,
    pub values: &'a [f64],
    pub color: RGBColor,
    pub dashed: bool,
}

pub(crate) struct Panel<'a> {
    pub y_label: String,
    pub series: Vec<Series<'a>>,
}

/// What an error panel marks beside its curve: the divergence bound (drawn at ±bound) and when the run passed it.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct Marks {
    pub bound: Option<f64>,
    pub diverged_at: Option<f64>,
}

/// The range a panel's vertical axis shows: its finite values and 8 % of their span either side.
fn shown_range(panel: &Panel) -> (f64, f64) {
    let (lo, hi) = panel
        .series
        .iter()
        .flat_map(|s| s.values.iter().copied())
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), v| (l.min(v), h.max(v)));
    let pad = if hi > lo { 0.08 * (hi - lo) } else { 0.0 };
    (lo - pad, hi + pad)
}

/// A panel's legend, in the order drawn: its series, then the marks.
fn legend_entries(panel: &Panel, marks: &Marks) -> Vec<String> {
    let mut entries: Vec<String> = panel.series.iter().map(|s| s.label.clone()).collect();
    if let Some(b) = marks.bound {
        let (lo, hi) = shown_range(panel);
        let beyond = if hi < b && lo > -b { " (beyond this range)" } else { "" };
        entries.push(format!("|e| = {}: divergence{beyond}", cablesim::plot::number(b)));
    }
    if let Some(t) = marks.diverged_at {
        entries.push(format!("diverged at {t:.3} s"));
    }
    entries
}

/// Draws stacked panels against time into a PNG: round ticks in one notation (no `-0.0`), each panel's legend
/// beside it rather than over its curves, and the marks on the panels that carry them.
pub(crate) fn draw(path: &Path, title: &str, times: &[f64], panels: &[(Panel, Marks)]) -> Result<PathBuf> {
    let err = |e: &dyn fmt::Display| drawing_error(path, e);
    png(path, (1100, 300 * panels.len() as u32 + 60), |root| {
        let root = root.titled(title, ("sans-serif", 26)).map_err(|e| err(&e))?;
        let t0 = times.first().copied().unwrap_or(0.0);
        let t1 = times.last().copied().unwrap_or(1.0).max(t0 + 1e-9);
        let t_axis = Axis::new(t0, t1, false);
        for (area, (panel, marks)) in root.split_evenly((panels.len(), 1)).iter().zip(panels) {
            let (plot_area, legend_area) = area.split_horizontally(860);
            let (lo, hi) = shown_range(panel);
            let y_axis = Axis::new(lo, hi, false);
            let mut chart = ChartBuilder::on(&plot_area)
                .margin(12)
                .x_label_area_size(40)
                .y_label_area_size(80)
                .build_cartesian_2d(Axis { lo: t0, hi: t1, ..t_axis.clone() }.range(), y_axis.range())
                .map_err(|e| err(&e))?;
            chart
                .configure_mesh()
                .x_desc("t [s]")
                .y_desc(panel.y_label.as_str())
                .x_label_formatter(&|v| t_axis.tick_label(v))
                .y_label_formatter(&|v| y_axis.tick_label(v))
                .label_style(("sans-serif", 15))
                .axis_desc_style(("sans-serif", 17))
                .draw()
                .map_err(|e| err(&e))?;
            let mut swatches: Vec<(RGBColor, bool)> = vec![];
            for s in &panel.series {
                let points = times.iter().copied().zip(s.values.iter().copied()).filter(|(_, v)| v.is_finite());
                let style = s.color.stroke_width(2);
                if s.dashed {
                    chart.draw_series(DashedLineSeries::new(points, 8, 5, style)).map_err(|e| err(&e))?;
                } else {
                    chart.draw_series(LineSeries::new(points, style)).map_err(|e| err(&e))?;
                }
                swatches.push((s.color, s.dashed));
            }
            let grey = RGBColor(110, 110, 110);
            if let Some(b) = marks.bound {
                // Drawn where the curve reaches it; a panel that stays far inside (the composite run's errors,
                // millimetres) keeps its own scale, and its legend says the bound is beyond it.
                for y in [b, -b].into_iter().filter(|y| (y_axis.lo..=y_axis.hi).contains(y)) {
                    let line = DashedLineSeries::new(vec![(t0, y), (t1, y)], 6, 6, grey.stroke_width(1));
                    chart.draw_series(line).map_err(|e| err(&e))?;
                }
                swatches.push((grey, true));
            }
            if let Some(t) = marks.diverged_at {
                let (y0, y1) = (y_axis.lo, y_axis.hi);
                chart
                    .draw_series(std::iter::once(PathElement::new(vec![(t, y0), (t, y1)], BLACK.stroke_width(2))))
                    .map_err(|e| err(&e))?;
                swatches.push((BLACK, false));
            }
            for (k, (entry, (colour, dashed))) in legend_entries(panel, marks).iter().zip(swatches).enumerate() {
                let y = 30 + 24 * k as i32;
                let line = if dashed {
                    vec![vec![(8, y), (14, y)], vec![(20, y), (26, y)]]
                } else {
                    vec![vec![(8, y), (32, y)]]
                };
                for segment in line {
                    legend_area.draw(&PathElement::new(segment, colour.stroke_width(2))).map_err(|e| err(&e))?;
                }
                legend_area
                    .draw(&Text::new(entry.as_str(), (40, y - 8), ("sans-serif", 14).into_font()))
                    .map_err(|e| err(&e))?;
            }
        }
        Ok(())
    })
}

/// The columns the plots and the drawing read.
fn plotted() -> Vec<String> {
    let mut v: Vec<String> = AXES
        .iter()
        .flat_map(|(a, _)| [format!("plant.{a}"), format!("controller.{a}_ref"), format!("controller.e_{a}")])
        .collect();
    v.extend((1..=4).map(|i| format!("plant.tension[{i}]")));
    v
}

/// Draws the pose, error and tension plots of one run into `out` (the errors marked with the divergence bound and,
/// where the run diverged, when); returns their paths.
pub fn write_plots(
    out: &Path,
    stem: &str,
    title: &str,
    r: &Results,
    marks: (Option<f64>, Option<f64>),
) -> Result<Vec<PathBuf>> {
    let marks = Marks { bound: marks.0, diverged_at: marks.1 };
    let col = |n: &str| r.column(n).ok_or_else(|| Error::Invalid(format!("the paper run does not record {n}")));
    let mut pose = vec![];
    let mut errors = vec![];
    for (a, unit) in AXES {
        pose.push((
            Panel {
                y_label: format!("{a} [{unit}]"),
                series: vec![
                    Series {
                        label: format!("{a} (plant)"),
                        values: col(&format!("plant.{a}"))?,
                        color: COLORS[0],
                        dashed: false,
                    },
                    Series {
                        label: format!("{a}_d (reference)"),
                        values: col(&format!("controller.{a}_ref"))?,
                        color: COLORS[1],
                        dashed: true,
                    },
                ],
            },
            Marks::default(),
        ));
        errors.push((
            Panel {
                y_label: format!("e_{a} [{unit}]"),
                series: vec![Series {
                    label: format!("e_{a} = {a}_d - {a}"),
                    values: col(&format!("controller.e_{a}"))?,
                    color: COLORS[0],
                    dashed: false,
                }],
            },
            marks,
        ));
    }
    let tension = [(
        Panel {
            y_label: "tension [N]".into(),
            series: (1..=4)
                .map(|i| {
                    let values = col(&format!("plant.tension[{i}]"))?;
                    Ok(Series { label: format!("cable {i}"), values, color: COLORS[i - 1], dashed: false })
                })
                .collect::<Result<_>>()?,
        },
        Marks { diverged_at: marks.diverged_at, ..Marks::default() },
    )];
    let mut files = vec![];
    for (suffix, what, panels) in [
        ("pose", "position and orientation", &pose[..]),
        ("errors", "tracking errors", &errors[..]),
        ("tensions", "cable tensions", &tension[..]),
    ] {
        files.push(draw(&out.join(format!("{stem}_{suffix}.png")), &format!("{title}: {what}"), &r.times, panels)?);
    }
    Ok(files)
}

/// The paper's runs, in the spec's variant order: (variant, file stem, label).
const RUNS: [(&str, &str, &str); 2] = [
    ("rigid", "fig2_rigid_law", "Fig. 2, rigid law u_r alone"),
    ("composite", "fig3_composite_law", "Figs. 3-4, composite law u_r + Kd (L1dot - L2dot)"),
];

/// The continuous-time runs' solver tolerance.
pub const CONTINUOUS_TOLERANCE: f64 = 1e-10;

/// The main job: both runs of `spec` on `system` (the spec's own if `None`), each sampled and in continuous time,
/// files into `out`; returns the summaries and the path of `summary.json`.
pub fn run_paper(spec: &Path, system: Option<&Path>, out: &Path, jacobi: bool) -> Result<(Vec<RunSummary>, PathBuf)> {
    let mut plan = Plan::from_file(spec, system)?;
    let mut continuous = StudySpec::from_file(spec)?;
    if let Some(s) = system {
        continuous.system = Some(s.to_path_buf());
    }
    continuous.model_exchange = vec!["plant".into(), "controller".into()];
    continuous.tolerance = Some(CONTINUOUS_TOLERANCE);
    let mut continuous = Plan::new(continuous, spec).map_err(|e| e.in_spec(spec))?;
    if jacobi {
        plan.schedule = cablesim::system::Schedule::Jacobi;
        continuous.schedule = cablesim::system::Schedule::Jacobi;
    }
    std::fs::create_dir_all(out).map_err(|e| Error::io(out, e))?;
    let geometry = robot::Geometry::of(&plan)?;
    let mut summaries = vec![];
    for (variant, stem, label) in RUNS {
        let index = plan.variants.iter().position(|v| v.name == variant).ok_or_else(|| {
            Error::Invalid(format!("{}: the paper job needs a variant named {variant}", spec.display()))
        })?;
        let (mut sampled, kept) = run_one(&plan, index, out, stem, label)?;
        sampled.files.extend(robot::draw(out, stem, label, &geometry, &kept)?);
        summaries.push(sampled);
        let label = format!(
            "{label}, continuous time (plant and controller as model exchange, tolerance {CONTINUOUS_TOLERANCE:e})"
        );
        let (mut ode, ode_kept) = run_one(&continuous, index, out, &format!("{stem}_continuous"), &label)?;
        ode.interface = "model exchange";
        ode.gap_to_sampled = Some(pose_gap(&kept, &ode_kept)?);
        summaries.push(ode);
    }
    let json = out.join("summary.json");
    write_summary(&json, &plan, &summaries)?;
    Ok((summaries, json))
}

/// One run of `plan`'s variant `index`: its CSV and plots in `out`, its summary, and its plotted columns.
fn run_one(plan: &Plan, index: usize, out: &Path, stem: &str, label: &str) -> Result<(RunSummary, Results)> {
    let (_, values) = plan.values(index as u64);
    let fmus = open_fmus(&plan.system_spec(index, &values)?)?;
    // Every recorded column streams to the CSV; only the plotted ones are kept in memory.
    let csv_path = out.join(format!("{stem}.csv"));
    let mut sinks = (Results::keeping(&plotted()), CsvWriter::create(&csv_path)?);
    let (report, measured) = plan.run_into(&fmus, index as u64, &mut sinks)?;
    let (kept, csv) = sinks;
    csv.finish()?;
    let corrective = plan.variants[index].fixed.get("controller.corrective").and_then(|v| v.as_bool()).unwrap_or(true);
    let mut s = summarize(plan, label, corrective, &measured)?;
    s.cut_short = report.discarded.first().map(|d| d.to_string());
    let marks = (s.divergence.is_finite().then_some(s.divergence), s.diverged_at);
    s.files = std::iter::once(csv_path).chain(write_plots(out, stem, label, &kept, marks)?).collect();
    Ok((s, kept))
}

/// The largest |x|, |y|, |phi| difference of two runs recorded at the same times, over the rows both have.
fn pose_gap(a: &Results, b: &Results) -> Result<[f64; 3]> {
    let mut gap = [0.0f64; 3];
    for (k, (axis, _)) in AXES.iter().enumerate() {
        let name = format!("plant.{axis}");
        let (p, q) = (a.column(&name), b.column(&name));
        let (Some(p), Some(q)) = (p, q) else {
            return Err(Error::Invalid(format!("the paper run does not record {name}")));
        };
        gap[k] = p.iter().zip(q).map(|(u, v)| (u - v).abs()).fold(0.0, f64::max);
    }
    Ok(gap)
}

/// `summary.json`: what was run and each run's figures.
fn write_summary(path: &Path, plan: &Plan, runs: &[RunSummary]) -> Result<()> {
    #[derive(serde::Serialize)]
    struct Summary<'a> {
        spec: &'a Path,
        ssp: &'a str,
        schedule: &'a str,
        divergence_threshold: f64,
        runaway_threshold: f64,
        settle_time: f64,
        runs: &'a [RunSummary],
    }
    let first = runs.first().expect("two runs");
    let summary = Summary {
        spec: &plan.file,
        ssp: &plan.system,
        schedule: plan.schedule.word(),
        divergence_threshold: first.divergence,
        runaway_threshold: first.runaway,
        settle_time: first.settle,
        runs,
    };
    let text = serde_json::to_string_pretty(&summary).expect("plain data") + "\n";
    write_atomically(path, text.as_bytes())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn panel(values: &[f64]) -> Panel<'_> {
        Panel {
            y_label: "e_x [m]".into(),
            series: vec![Series { label: "e_x = x_d - x".into(), values, color: COLORS[0], dashed: false }],
        }
    }

    #[test]
    fn an_error_panel_says_where_the_divergence_bound_is_and_when_the_run_passed_it() {
        let marks = Marks { bound: Some(0.1), diverged_at: Some(1.985) };
        let diverging = [0.0, 0.05, -0.75, 0.65];
        assert_eq!(
            legend_entries(&panel(&diverging), &marks),
            ["e_x = x_d - x", "|e| = 0.1: divergence", "diverged at 1.985 s"]
        );
        let tracking = [0.0, 0.002, -0.001];
        let calm = Marks { diverged_at: None, ..marks };
        assert_eq!(
            legend_entries(&panel(&tracking), &calm),
            ["e_x = x_d - x", "|e| = 0.1: divergence (beyond this range)"]
        );
        // The panels' ticks: one notation, 4 to 9 of them, never "-0".
        let axis = Axis::new(-0.75, 0.65, false);
        let labels: Vec<String> = axis.ticks.iter().map(|t| axis.tick_label(t)).collect();
        assert!(
            (4..=9).contains(&labels.len()) && !labels.iter().any(|l| l == "-0" || l.ends_with(".0")),
            "{labels:?}"
        );
    }
}
