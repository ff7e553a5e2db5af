//! A study's plots, as its spec declares them: a heatmap of a metric over two grid parameters (per variant,
//! with a colour bar, the runs that did not reach the stop time in grey with their boundary in black, and the
//! passing runs dotted and outlined in white), a line of a metric against one grid parameter (one line per variant, the
//! pass bounds dashed), and a histogram of a metric over random draws (the variants side by side, the pass
//! bounds drawn).

use std::path::{Path, PathBuf};

use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::error::Result;
use crate::plot::{colour_bar, drawing_error, label, legend_row, png, viridis, Axis, Swatch, Ticked, COLORS};

use super::output::bound_text;
use super::spec::{PlotKind, PlotSpec};
use super::{Plan, RunRow, RunStatus};

/// What a plot says in words: everything a person reads on it, as drawn (so that tests can read it too).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct PlotText {
    pub title: String,
    pub x_axis: String,
    pub y_axis: String,
    pub x_ticks: Vec<String>,
    pub y_ticks: Vec<String>,
    /// The colour bar's label and ticks (heatmaps).
    pub colour_bar: Option<(String, Vec<String>)>,
    /// The legend's entries, and the note under a heatmap.
    pub legend: Vec<String>,
}

/// A plot written: its file and its words.
#[derive(Debug, Clone)]
pub struct Plotted {
    pub path: PathBuf,
    pub text: PlotText,
}

fn ticks(axis: &Axis) -> Vec<String> {
    axis.ticks.iter().filter(|t| **t >= axis.lo - 1e-9 && **t <= axis.hi + 1e-9).map(|t| axis.tick_label(t)).collect()
}

/// Draws every plot of the plan into `out`; returns the plots written. An `interrupted` study's plots say so in
/// their titles, with how many of its runs they show.
pub fn write_plots(out: &Path, plan: &Plan, rows: &[RunRow], interrupted: bool) -> Result<Vec<Plotted>> {
    let mut files = vec![];
    let status =
        if interrupted { format!(" (interrupted: {} of {} runs)", rows.len(), plan.runs()) } else { String::new() };
    for p in &plan.plots {
        let metric = plan.metrics.iter().position(|m| m.name == p.metric).expect("checked by Plan::new");
        match p.kind {
            PlotKind::Heatmap => {
                for variant in 0..plan.variants.len() {
                    files.push(heatmap(out, plan, rows, p, metric, variant, &status)?);
                }
            }
            PlotKind::Line => files.push(line(out, plan, rows, p, metric, &status)?),
            PlotKind::Histogram => files.extend(histogram(out, plan, rows, p, metric, &status)?),
        }
    }
    Ok(files)
}

/// The median of `values` (sorted here), `None` for none.
fn median(mut values: Vec<f64>) -> Option<f64> {
    values.sort_by(f64::total_cmp);
    let n = values.len();
    (n > 0).then(|| if n % 2 == 1 { values[n / 2] } else { (values[n / 2 - 1] + values[n / 2]) / 2.0 })
}

/// The runs of variant `variant` at grid point `point`: one, or a study's draws there.
fn runs_at<'a>(plan: &Plan, rows: &'a [RunRow], variant: usize, point: u64) -> Vec<&'a RunRow> {
    let first = (variant as u64 * plan.grid_points + point) * plan.samples;
    rows.iter().filter(|r| (first..first + plan.samples).contains(&r.index)).collect()
}

fn file_name(p: &PlotSpec, default: String) -> String {
    p.file.clone().unwrap_or(default)
}

/// The metric's values of the runs that measured it (positive ones only on a log axis), and their range.
fn value_range(values: impl Iterator<Item = f64>, log: bool) -> Option<(f64, f64)> {
    values
        .filter(|v| v.is_finite() && (!log || *v > 0.0))
        .fold(None, |r, v| Some(r.map_or((v, v), |(a, b): (f64, f64)| (a.min(v), b.max(v)))))
}

/// Cell edges halfway between grid values (in display space).
fn edges(values: &[f64]) -> Vec<f64> {
    let n = values.len();
    (0..=n)
        .map(|k| match (n, k) {
            (1, 0) => values[0] - 0.5,
            (1, _) => values[0] + 0.5,
            (_, 0) => values[0] - (values[1] - values[0]) / 2.0,
            (_, k) if k == n => values[n - 1] + (values[n - 1] - values[n - 2]) / 2.0,
            (_, k) => (values[k - 1] + values[k]) / 2.0,
        })
        .collect()
}

/// A grid parameter's axis: ticks at its own values when there are few, else round ones.
fn grid_axis(plan: &Plan, parameter: usize) -> (Axis, Vec<f64>) {
    let p = &plan.parameters[parameter];
    let values = p.values.grid().expect("a grid parameter");
    let display: Vec<f64> = values.iter().map(|&v| if p.log { v.log10() } else { v }).collect();
    let e = edges(&display);
    let axis = if values.len() <= 13 {
        Axis::at_values(e[0], e[e.len() - 1], values, p.log)
    } else {
        let round = Axis::new(values[0].min(values[values.len() - 1]), values[0].max(values[values.len() - 1]), p.log);
        Axis { lo: e[0], hi: e[e.len() - 1], ..round }
    };
    (axis, e)
}

fn parameter_label(plan: &Plan, k: usize) -> String {
    let p = &plan.parameters[k];
    let unit = if p.scale != 1.0 { "" } else { p.unit.as_deref().unwrap_or("") };
    label(&p.label, unit)
}

fn grid_parameters(plan: &Plan) -> Vec<usize> {
    (0..plan.parameters.len()).filter(|&k| plan.parameters[k].values.grid().is_some()).collect()
}

fn heatmap(
    out: &Path,
    plan: &Plan,
    rows: &[RunRow],
    p: &PlotSpec,
    metric: usize,
    variant: usize,
    status: &str,
) -> Result<Plotted> {
    let m = &plan.metrics[metric];
    let name = &plan.variants[variant].name;
    let path = out.join(file_name(p, format!("heatmap_{name}_{}.png", m.name)));
    let grids = grid_parameters(plan);
    let (px, py) = (grids[0], grids[1]);
    let ((x_axis, ex), (y_axis, ey)) = (grid_axis(plan, px), grid_axis(plan, py));
    let (nx, ny) = (ex.len() - 1, ey.len() - 1);
    // A cell's runs: one, or the draws at its grid point (then its colour is their median).
    let cell_runs: Vec<Vec<Vec<&RunRow>>> =
        (0..nx).map(|i| (0..ny).map(|j| runs_at(plan, rows, variant, (i * ny + j) as u64)).collect()).collect();
    let reached = |r: &RunRow| r.status == RunStatus::Ok;
    let keep = |v: &f64| v.is_finite() && (!p.log || *v > 0.0);
    let value = |i: usize, j: usize| {
        median(cell_runs[i][j].iter().filter(|r| reached(r)).filter_map(|r| r.metric(metric)).filter(keep).collect())
    };
    let range = value_range((0..nx).flat_map(|i| (0..ny).filter_map(move |j| value(i, j))), p.log);
    let (lo, hi) = range.unwrap_or((1.0, 10.0));
    // Values of one sign that span more than a factor of 100 get a log colour scale, said on the colour bar: on
    // a linear one all but the largest cells look alike.
    let wide = !p.log && lo > 0.0 && hi > 100.0 * lo;
    let colours = Axis::new(lo, hi, p.log || wide);
    let sampled = plan.samples > 1;
    let note = if sampled {
        format!("cells: the median of {0} draws, k/{0} of them pass; white edge: all pass; grey: none reached the stop time (black edge: all did)", plan.samples)
    } else {
        "white dot: the run passes (white edge around them); grey: it did not reach the stop time (black edge)".into()
    };
    // The linear picture: the cells whose every run's linearized loop is stable, outlined.
    let linear_edge = p.linear_boundary.as_ref().map(|name| {
        let k = plan.metrics.iter().position(|m| &m.name == name).expect("checked by Plan::new");
        let limit = if plan.spec.linear.as_ref().is_some_and(|l| !l.sampled.is_empty()) { 1.0 } else { 0.0 };
        let stable = |i: usize, j: usize| {
            !cell_runs[i][j].is_empty() && cell_runs[i][j].iter().all(|r| r.metric(k).is_some_and(|v| v < limit))
        };
        boundary(&ex, &ey, &stable)
    });
    let linear_note = p.linear_boundary.as_ref().map(|name| {
        let limit = if plan.spec.linear.as_ref().is_some_and(|l| !l.sampled.is_empty()) { 1 } else { 0 };
        format!("red edge: the linearized loop is stable inside ({name} < {limit})")
    });
    let bar = if sampled { format!("median {}", label(&m.name, &m.unit)) } else { label(&m.name, &m.unit) };
    let bar = if wide { format!("{bar}, log scale") } else { bar };
    let text = PlotText {
        title: format!("{name}: {}{status}", m.explain()),
        x_axis: parameter_label(plan, px),
        y_axis: parameter_label(plan, py),
        x_ticks: ticks(&x_axis),
        y_ticks: ticks(&y_axis),
        colour_bar: Some((bar, ticks(&colours))),
        legend: std::iter::once(note).chain(linear_note).collect(),
    };
    let err = |e: &dyn std::fmt::Display| drawing_error(&path, e);
    let path = png(&path, (1000, 800), |root| {
        // A line of words below the chart for each legend note.
        let (top, bottom) = root.split_vertically(800 - 12 - 18 * text.legend.len() as u32);
        let (plot_area, bar_area) = top.split_horizontally(860);
        let mut chart = axes_chart(&plot_area, &text, (&x_axis, &y_axis), false, &path)?;
        let colour_of = |i: usize, j: usize| {
            let any_reached = cell_runs[i][j].iter().any(|r| reached(r));
            match (any_reached, value(i, j)) {
                (true, Some(v)) => viridis((colours.to_display(v) - colours.lo) / (colours.hi - colours.lo)),
                (true, None) => RGBColor(200, 200, 200),
                (false, _) => RGBColor(120, 120, 120),
            }
        };
        for i in 0..nx {
            for j in 0..ny {
                let rect = Rectangle::new([(ex[i], ey[j]), (ex[i + 1], ey[j + 1])], colour_of(i, j).filled());
                chart.draw_series(std::iter::once(rect)).map_err(|e| err(&e))?;
            }
        }
        let is_reached = |i: usize, j: usize| !cell_runs[i][j].is_empty() && cell_runs[i][j].iter().all(|r| reached(r));
        let passes = |i: usize, j: usize| !cell_runs[i][j].is_empty() && cell_runs[i][j].iter().all(|r| r.passes);
        for (inside, colour, width) in [(&is_reached as &dyn Fn(usize, usize) -> bool, BLACK, 3), (&passes, WHITE, 2)] {
            let segments = boundary(&ex, &ey, inside);
            chart
                .draw_series(segments.into_iter().map(|s| PathElement::new(s, colour.stroke_width(width))))
                .map_err(|e| err(&e))?;
        }
        if let Some(edge) = &linear_edge {
            chart
                .draw_series(edge.iter().map(|s| PathElement::new(s.clone(), COLORS[1].stroke_width(3))))
                .map_err(|e| err(&e))?;
        }
        // With draws, each cell's count of passing runs says it (a dot would cover it).
        let dots = (0..nx).flat_map(|i| (0..ny).map(move |j| (i, j))).filter(|&(i, j)| !sampled && passes(i, j));
        let centre = |i: usize, j: usize| ((ex[i] + ex[i + 1]) / 2.0, (ey[j] + ey[j + 1]) / 2.0);
        chart.draw_series(dots.map(|(i, j)| Circle::new(centre(i, j), 5, WHITE.filled()))).map_err(|e| err(&e))?;
        if sampled {
            let counts = (0..nx).flat_map(|i| (0..ny).map(move |j| (i, j))).map(|(i, j)| {
                let passing = cell_runs[i][j].iter().filter(|r| r.passes).count();
                let (x, y) = centre(i, j);
                // Dark words on the light end of the colour map, light ones on the dark end.
                let RGBColor(r, g, b) = colour_of(i, j);
                let ink = if 0.299 * r as f64 + 0.587 * g as f64 + 0.114 * b as f64 > 140.0 { BLACK } else { WHITE };
                let style = ("sans-serif", 14).into_font().color(&ink).pos(Pos::new(HPos::Center, VPos::Center));
                Text::new(format!("{passing}/{}", cell_runs[i][j].len()), (x, y), style)
            });
            chart.draw_series(counts).map_err(|e| err(&e))?;
        }
        for (k, line) in text.legend.iter().enumerate() {
            let at = (100, 5 + 18 * k as i32);
            bottom.draw(&Text::new(line.as_str(), at, ("sans-serif", 14).into_font())).map_err(|e| err(&e))?;
        }
        colour_bar(&bar_area, &colours, &text.colour_bar.as_ref().expect("a heatmap's").0, &path)
    })?;
    Ok(Plotted { path, text })
}

/// A chart on `area` with both axes on round ticks, titled and labelled with `text`'s words (and light mesh
/// lines at the ticks when `mesh`).
fn axes_chart<'a, 'b>(
    area: &'a DrawingArea<BitMapBackend<'b>, plotters::coord::Shift>,
    text: &PlotText,
    (x, y): (&Axis, &Axis),
    mesh: bool,
    path: &Path,
) -> Result<ChartContext<'a, BitMapBackend<'b>, Cartesian2d<Ticked, Ticked>>> {
    let err = |e: &dyn std::fmt::Display| drawing_error(path, e);
    let mut chart = ChartBuilder::on(area)
        .caption(&text.title, ("sans-serif", 18))
        .margin(15)
        .x_label_area_size(50)
        .y_label_area_size(80)
        .build_cartesian_2d(x.range(), y.range())
        .map_err(|e| err(&e))?;
    let mut style = chart.configure_mesh();
    if !mesh {
        style.disable_mesh();
    }
    style
        .x_desc(&text.x_axis)
        .y_desc(&text.y_axis)
        .x_label_formatter(&|v| x.tick_label(v))
        .y_label_formatter(&|v| y.tick_label(v))
        .label_style(("sans-serif", 14))
        .axis_desc_style(("sans-serif", 15))
        .draw()
        .map_err(|e| err(&e))?;
    Ok(chart)
}

/// The cell edges (between `ex`, `ey`) that separate a cell `inside` says yes to from a neighbour it says no to.
fn boundary(ex: &[f64], ey: &[f64], inside: &dyn Fn(usize, usize) -> bool) -> Vec<Vec<(f64, f64)>> {
    let (nx, ny) = (ex.len() - 1, ey.len() - 1);
    let mut segments = vec![];
    for i in 0..nx {
        for j in 0..ny {
            if i + 1 < nx && inside(i, j) != inside(i + 1, j) {
                segments.push(vec![(ex[i + 1], ey[j]), (ex[i + 1], ey[j + 1])]);
            }
            if j + 1 < ny && inside(i, j) != inside(i, j + 1) {
                segments.push(vec![(ex[i], ey[j + 1]), (ex[i + 1], ey[j + 1])]);
            }
        }
    }
    segments
}

/// The pass bounds on metric `metric`, as (value, words).
fn bounds_of(plan: &Plan, metric: usize) -> Vec<(f64, String)> {
    let unit = &plan.metrics[metric].unit;
    plan.criteria
        .iter()
        .filter(|c| c.metric == metric)
        .filter_map(|c| Some((c.bound.value()?, format!("pass: {}", bound_text(c.bound, unit)))))
        .collect()
}

fn line(out: &Path, plan: &Plan, rows: &[RunRow], p: &PlotSpec, metric: usize, status: &str) -> Result<Plotted> {
    let m = &plan.metrics[metric];
    let path = out.join(file_name(p, format!("line_{}.png", m.name)));
    let px = grid_parameters(plan)[0];
    let param = &plan.parameters[px];
    let xs = param.values.grid().expect("a grid parameter");
    let (x_lo, x_hi) = value_range(xs.iter().copied(), param.log).unwrap_or((1.0, 10.0));
    let round = Axis::new(x_lo, x_hi, param.log);
    // Ticked at the grid's own values where there are few (every point labelled, the ends too, as a heatmap's
    // axes are), else at round ones; the end points a little inside the frame, not on it.
    let room = 0.03 * (round.hi - round.lo);
    let (lo, hi) = (round.lo - room, round.hi + room);
    let x_axis = if xs.len() <= 13 { Axis::at_values(lo, hi, xs, param.log) } else { Axis { lo, hi, ..round } };
    let bounds = bounds_of(plan, metric);
    let values = rows.iter().filter_map(|r| r.metric(metric)).chain(bounds.iter().map(|b| b.0));
    let (lo, hi) = value_range(values, p.log).unwrap_or((1.0, 10.0));
    let y_axis = Axis::new(lo, hi, p.log);
    let sampled = plan.samples > 1;
    let entry =
        |v: &str| if sampled { format!("{v}: median of {} draws, 10-90 % band", plan.samples) } else { v.to_owned() };
    let text = PlotText {
        title: format!("{}{status}", m.explain()),
        x_axis: parameter_label(plan, px),
        y_axis: label(&m.name, &m.unit),
        x_ticks: ticks(&x_axis),
        y_ticks: ticks(&y_axis),
        colour_bar: None,
        legend: plan.variants.iter().map(|v| entry(&v.name)).chain(bounds.iter().map(|b| b.1.clone())).collect(),
    };
    let err = |e: &dyn std::fmt::Display| drawing_error(&path, e);
    let path = png(&path, (1000, 630), |root| {
        let (chart_area, strip) = root.split_vertically(600);
        let mut chart = axes_chart(&chart_area, &text, (&x_axis, &y_axis), true, &path)?;
        let mut swatches = vec![];
        for (vi, _) in plan.variants.iter().enumerate() {
            let colour = COLORS[vi % COLORS.len()];
            // Per grid value: the median of its runs (one, or the draws), and the 10 % and 90 % quantiles.
            let mut points = vec![];
            let mut band = (vec![], vec![]);
            for (k, &x) in xs.iter().enumerate() {
                let mut ys: Vec<f64> = runs_at(plan, rows, vi, k as u64)
                    .iter()
                    .filter_map(|r| r.metric(metric))
                    .filter(|v| v.is_finite() && (!p.log || *v > 0.0))
                    .collect();
                ys.sort_by(f64::total_cmp);
                let Some(mid) = median(ys.clone()) else { continue };
                let quantile = |q: f64| ys[((ys.len() - 1) as f64 * q).round() as usize];
                let x = x_axis.to_display(x);
                points.push((x, y_axis.to_display(mid)));
                band.0.push((x, y_axis.to_display(quantile(0.1))));
                band.1.push((x, y_axis.to_display(quantile(0.9))));
            }
            if sampled {
                let outline: Vec<(f64, f64)> = band.0.iter().copied().chain(band.1.iter().rev().copied()).collect();
                chart
                    .draw_series(std::iter::once(Polygon::new(outline, colour.mix(0.2).filled())))
                    .map_err(|e| err(&e))?;
            }
            chart.draw_series(LineSeries::new(points.clone(), colour.stroke_width(2))).map_err(|e| err(&e))?;
            chart.draw_series(points.into_iter().map(|pt| Circle::new(pt, 4, colour.filled()))).map_err(|e| err(&e))?;
            swatches.push(Swatch::Line(colour));
        }
        for (b, words) in &bounds {
            let y = y_axis.to_display(*b);
            let series = DashedLineSeries::new(vec![(x_axis.lo, y), (x_axis.hi, y)], 8, 5, BLACK.stroke_width(1));
            chart.draw_series(series).map_err(|e| err(&e))?;
            debug_assert!(text.legend.contains(words));
            swatches.push(Swatch::Dashed(BLACK));
        }
        let entries: Vec<(Swatch, &str)> = swatches.into_iter().zip(text.legend.iter().map(String::as_str)).collect();
        legend_row(&strip, &entries, &path)
    })?;
    Ok(Plotted { path, text })
}

/// Per variant, its name and the metric's values of its runs that measured it (positive ones only on a log axis).
fn per_variant(plan: &Plan, rows: &[RunRow], metric: usize, log: bool) -> Vec<(String, Vec<f64>)> {
    let keep = |v: &f64| v.is_finite() && (!log || *v > 0.0);
    let of =
        |vi: usize| rows.iter().filter(|r| r.variant == vi).filter_map(|r| r.metric(metric)).filter(keep).collect();
    plan.variants.iter().enumerate().map(|(vi, v)| (v.name.clone(), of(vi))).collect()
}

/// How many of `values` fall in each of `bins` equal bins across `axis` (in display space).
fn binned(values: &[f64], axis: &Axis, bins: usize) -> Vec<usize> {
    let width = (axis.hi - axis.lo) / bins as f64;
    let mut counts = vec![0; bins];
    for &x in values {
        counts[(((axis.to_display(x) - axis.lo) / width) as usize).min(bins - 1)] += 1;
    }
    counts
}

fn histogram(
    out: &Path,
    plan: &Plan,
    rows: &[RunRow],
    p: &PlotSpec,
    metric: usize,
    status: &str,
) -> Result<Option<Plotted>> {
    let m = &plan.metrics[metric];
    let path = out.join(file_name(p, format!("histogram_{}.png", m.name)));
    let series = per_variant(plan, rows, metric, p.log);
    let bounds = bounds_of(plan, metric);
    let all = series.iter().flat_map(|(_, v)| v.iter().copied());
    let Some((lo, hi)) = value_range(all.chain(bounds.iter().map(|b| b.0)), p.log) else { return Ok(None) };
    let x_axis = Axis::new(lo, hi, p.log);
    let bins = 30usize;
    let width = (x_axis.hi - x_axis.lo) / bins as f64;
    // The frame half a bin beyond the first and the last bin, so that neither is cut by it.
    let frame = Axis { lo: x_axis.lo - width / 2.0, hi: x_axis.hi + width / 2.0, ..x_axis.clone() };
    let counts: Vec<Vec<usize>> = series.iter().map(|(_, v)| binned(v, &x_axis, bins)).collect();
    let top = counts.iter().flatten().copied().max().unwrap_or(1).max(1);
    let shown: usize = series.iter().map(|(_, v)| v.len()).sum();
    let left_out = rows.len() - shown;
    let counts_shown =
        if left_out > 0 { format!(" ({left_out} that did not measure it left out)") } else { String::new() };
    let text = PlotText {
        title: format!("{}: {shown} runs{counts_shown}{status}", m.explain()),
        x_axis: label(&m.name, &m.unit),
        y_axis: "runs".into(),
        x_ticks: ticks(&x_axis),
        y_ticks: vec![],
        colour_bar: None,
        legend: series
            .iter()
            .map(|(name, values)| format!("{name} ({} runs)", values.len()))
            .chain(bounds.iter().map(|b| b.1.clone()))
            .collect(),
    };
    let err = |e: &dyn std::fmt::Display| drawing_error(&path, e);
    let drawn = png(&path, (1000, 550), |root| {
        let (chart_area, strip) = root.split_vertically(520);
        let mut swatches = vec![];
        let mut chart = ChartBuilder::on(&chart_area)
            .caption(&text.title, ("sans-serif", 17))
            .margin(15)
            .x_label_area_size(50)
            .y_label_area_size(60)
            .build_cartesian_2d(frame.range(), 0..top + top / 10 + 1)
            .map_err(|e| err(&e))?;
        chart
            .configure_mesh()
            .x_desc(&text.x_axis)
            .y_desc(&text.y_axis)
            .x_label_formatter(&|v| frame.tick_label(v))
            .label_style(("sans-serif", 14))
            .axis_desc_style(("sans-serif", 15))
            .draw()
            .map_err(|e| err(&e))?;
        // The variants that measured it share each bin side by side; one that measured nothing takes no room.
        let n = series.iter().filter(|(_, v)| !v.is_empty()).count().max(1) as f64;
        let mut slot = 0.0;
        for (s, ((_, values), c)) in series.iter().zip(&counts).enumerate() {
            let colour = COLORS[s % COLORS.len()];
            let at = slot;
            slot += if values.is_empty() { 0.0 } else { 1.0 };
            chart
                .draw_series(c.iter().enumerate().map(|(b, &count)| {
                    let x0 = x_axis.lo + b as f64 * width + at * width / n;
                    Rectangle::new([(x0, 0), (x0 + width / n, count)], colour.filled())
                }))
                .map_err(|e| err(&e))?;
            swatches.push(Swatch::Block(colour));
        }
        for (b, _) in &bounds {
            let x = x_axis.to_display(*b);
            chart
                .draw_series(DashedLineSeries::new(vec![(x, 0), (x, top + top / 10 + 1)], 8, 5, BLACK.stroke_width(2)))
                .map_err(|e| err(&e))?;
            swatches.push(Swatch::Dashed(BLACK));
        }
        // The legend in a strip under the chart: it hides no bar and no bound.
        let entries: Vec<(Swatch, &str)> = swatches.into_iter().zip(text.legend.iter().map(String::as_str)).collect();
        legend_row(&strip, &entries, &path)
    })?;
    Ok(Some(Plotted { path: drawn, text }))
}
