//! The robot drawn from a run: the frame's anchors, the platform at its pose (and, dashed, where the reference
//! puts it), and each cable coloured by its tension (grey and dashed while slack) on a colour bar with ticks, as
//! an animated GIF over the run and a strip of snapshots.

use std::path::{Path, PathBuf};

use cablesim::error::{write_via_partial, Error, Result};
use cablesim::plot::{drawing_error, number, png, register_font, viridis, Axis};
use cablesim::sinks::Results;
use cablesim::study::Plan;
use plotters::coord::Shift;
use plotters::prelude::*;

/// Where the cables leave the frame and meet the platform (the plant's parameters in the run's system).
pub struct Geometry {
    pub anchors: Vec<(f64, f64)>,
    pub attachments: Vec<(f64, f64)>,
}

impl Geometry {
    /// The plant's geometry parameters as the study's system sets them.
    pub fn of(plan: &Plan) -> Result<Geometry> {
        let value = |name: String| {
            plan.start_value("plant", &name)
                .ok_or_else(|| Error::Invalid(format!("the robot drawing needs plant.{name}, which has no value")))
        };
        let mut g = Geometry { anchors: vec![], attachments: vec![] };
        for i in 1..=4 {
            g.anchors.push((value(format!("anchor[{i}].x"))?, value(format!("anchor[{i}].y"))?));
            g.attachments.push((value(format!("attachment[{i}].x"))?, value(format!("attachment[{i}].y"))?));
        }
        Ok(g)
    }
}

/// One instant of a run: the pose, the reference pose and the tensions.
struct Frame {
    time: f64,
    pose: (f64, f64, f64),
    reference: (f64, f64, f64),
    tensions: [f64; 4],
}

/// The tensions' colour scale, 0 to `largest` N (the run's largest tension over every sample, the summary's); on a
/// log scale from `lowest` where the range is wide (the rigid run's tensions go from a few newtons to 410 kN, and
/// on a linear scale every cable looked alike for its first 6 s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Scale {
    pub largest: f64,
    /// The log scale's lower end (the 1st percentile of the taut samples), `None` for a linear scale from 0.
    pub lowest: Option<f64>,
}

impl Scale {
    pub fn of(tensions: &[&[f64]]) -> Scale {
        let mut taut: Vec<f64> =
            tensions.iter().flat_map(|t| t.iter().copied()).filter(|t| t.is_finite() && *t > 0.0).collect();
        taut.sort_by(f64::total_cmp);
        let largest = taut.last().copied().unwrap_or(1.0);
        let low = taut.get((taut.len().max(1) - 1) / 100).copied().unwrap_or(largest);
        Scale { largest, lowest: (largest > 100.0 * low).then_some(low) }
    }

    /// Where tension `t` falls on the colour bar, 0 to 1.
    pub fn fraction(&self, t: f64) -> f64 {
        match self.lowest {
            None => t / self.largest,
            Some(lo) => (t.max(lo).log10() - lo.log10()) / (self.largest.log10() - lo.log10()),
        }
    }

    fn axis(&self) -> Axis {
        match self.lowest {
            None => Axis::new(0.0, self.largest, false),
            Some(lo) => Axis::new(lo, self.largest, true),
        }
    }

    /// The caption over the colour bar.
    pub fn caption(&self) -> String {
        let scale = match self.lowest {
            None => String::new(),
            Some(lo) => format!(", log scale from {} N", number(lo)),
        };
        // The largest as the summary prints it (two decimals), so that the two agree.
        format!("cable tension [N], largest {:.2} N{scale}; grey dashed: slack", self.largest)
    }

    /// The colour bar's ticks: (place on the bar, 0 to 1; label).
    pub fn ticks(&self) -> Vec<(f64, String)> {
        let axis = self.axis();
        axis.ticks
            .iter()
            .filter(|t| (axis.lo - 1e-9..=axis.hi + 1e-9).contains(*t))
            .map(|t| ((t - axis.lo) / (axis.hi - axis.lo), axis.tick_label(t)))
            .collect()
    }
}

fn frames(r: &Results, every: f64) -> Result<Vec<Frame>> {
    let col = |n: &str| r.column(n).ok_or_else(|| Error::Invalid(format!("the robot drawing needs {n}")));
    let (x, y, phi) = (col("plant.x")?, col("plant.y")?, col("plant.phi")?);
    let (xd, yd, phid) = (col("controller.x_ref")?, col("controller.y_ref")?, col("controller.phi_ref")?);
    let t: Vec<&[f64]> = (1..=4).map(|i| col(&format!("plant.tension[{i}]"))).collect::<Result<_>>()?;
    let mut out: Vec<Frame> = vec![];
    for (k, &time) in r.times.iter().enumerate() {
        let due = out.last().is_none_or(|f| time >= f.time + every - 1e-9) || k + 1 == r.times.len();
        if due {
            out.push(Frame {
                time,
                pose: (x[k], y[k], phi[k]),
                reference: (xd[k], yd[k], phid[k]),
                tensions: [t[0][k], t[1][k], t[2][k], t[3][k]],
            });
        }
    }
    Ok(out)
}

/// The platform's attachment point `b` in the frame, at `pose`.
fn world(pose: (f64, f64, f64), b: (f64, f64)) -> (f64, f64) {
    let (s, c) = pose.2.sin_cos();
    (pose.0 + c * b.0 - s * b.1, pose.1 + s * b.0 + c * b.1)
}

/// Draws one frame into `area`; tensions are coloured on 0..`top` N.
fn draw_frame(
    area: &DrawingArea<BitMapBackend, Shift>,
    g: &Geometry,
    f: &Frame,
    top: &Scale,
    path: &Path,
) -> Result<()> {
    let err = |e: &dyn std::fmt::Display| drawing_error(path, e);
    let (xs, ys): (Vec<f64>, Vec<f64>) = g.anchors.iter().copied().unzip();
    let pad = 0.15;
    let (x0, x1) = (
        xs.iter().copied().fold(f64::INFINITY, f64::min) - pad,
        xs.iter().copied().fold(f64::NEG_INFINITY, f64::max) + pad,
    );
    let (y0, y1) = (
        ys.iter().copied().fold(f64::INFINITY, f64::min) - pad,
        ys.iter().copied().fold(f64::NEG_INFINITY, f64::max) + pad,
    );
    let (x_axis, y_axis) = (Axis::new(x0, x1, false), Axis::new(y0, y1, false));
    let mut chart = ChartBuilder::on(area)
        .caption(format!("t = {:.2} s", f.time), ("sans-serif", 16))
        .margin(8)
        .x_label_area_size(30)
        .y_label_area_size(40)
        .build_cartesian_2d(x_axis.range(), y_axis.range())
        .map_err(|e| err(&e))?;
    chart
        .configure_mesh()
        .x_desc("x [m]")
        .y_desc("y [m]")
        .x_label_formatter(&|v| x_axis.tick_label(v))
        .y_label_formatter(&|v| y_axis.tick_label(v))
        .label_style(("sans-serif", 11))
        .light_line_style(WHITE)
        .draw()
        .map_err(|e| err(&e))?;
    let frame: Vec<(f64, f64)> = [0, 1, 3, 2, 0].iter().map(|&i| g.anchors[i]).collect();
    chart.draw_series(std::iter::once(PathElement::new(frame, BLACK.mix(0.3).stroke_width(1)))).map_err(|e| err(&e))?;
    for (i, (&a, &b)) in g.anchors.iter().zip(&g.attachments).enumerate() {
        let end = world(f.pose, b);
        let tension = f.tensions[i];
        if tension > 0.0 {
            let colour = viridis(top.fraction(tension));
            chart
                .draw_series(std::iter::once(PathElement::new(vec![a, end], colour.stroke_width(3))))
                .map_err(|e| err(&e))?;
        } else {
            let slack = DashedLineSeries::new(vec![a, end], 6, 4, RGBColor(150, 150, 150).stroke_width(2));
            chart.draw_series(slack).map_err(|e| err(&e))?;
        }
        chart
            .draw_series(std::iter::once(Rectangle::new(
                [(a.0 - 0.03, a.1 - 0.03), (a.0 + 0.03, a.1 + 0.03)],
                BLACK.filled(),
            )))
            .map_err(|e| err(&e))?;
    }
    // The platform: a bar through its attachment points, 6 cm thick.
    let (lo, hi) = g.attachments.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), b| (l.min(b.0), h.max(b.0)));
    let outline = [(lo, -0.03), (hi, -0.03), (hi, 0.03), (lo, 0.03)];
    let corners: Vec<(f64, f64)> = outline.iter().map(|&b| world(f.pose, b)).collect();
    chart.draw_series(std::iter::once(Polygon::new(corners, RGBColor(214, 39, 40).filled()))).map_err(|e| err(&e))?;
    // Where the reference puts the platform: its outline, dashed.
    let mut wanted: Vec<(f64, f64)> = outline.iter().map(|&b| world(f.reference, b)).collect();
    wanted.push(wanted[0]);
    chart.draw_series(DashedLineSeries::new(wanted, 5, 4, BLACK.stroke_width(1))).map_err(|e| err(&e))?;
    Ok(())
}

/// The tension scale along the bottom of `area`: the caption above a colour bar with its ticks under it, all
/// inside the area (the caption was cut at the right edge, and the bar had no ticks).
fn legend(area: &DrawingArea<BitMapBackend, Shift>, scale: &Scale, path: &Path) -> Result<()> {
    let err = |e: &dyn std::fmt::Display| drawing_error(path, e);
    let (w, h) = area.dim_in_pixel();
    let (x0, width) = (20i32, (w as i32 - 40).max(100));
    let bar = h as i32 - 34;
    let caption = format!("{}; dashed outline: the reference pose", scale.caption());
    area.draw(&Text::new(caption, (x0, bar - 18), ("sans-serif", 13).into_font())).map_err(|e| err(&e))?;
    for k in 0..width {
        let c = viridis(k as f64 / width as f64);
        area.draw(&Rectangle::new([(x0 + k, bar), (x0 + k + 1, bar + 10)], c.filled())).map_err(|e| err(&e))?;
    }
    for (at, label) in scale.ticks() {
        let x = x0 + (at * width as f64).round() as i32;
        area.draw(&PathElement::new(vec![(x, bar + 10), (x, bar + 14)], BLACK.stroke_width(1))).map_err(|e| err(&e))?;
        let style = ("sans-serif", 11).into_font().color(&BLACK).pos(plotters::style::text_anchor::Pos::new(
            plotters::style::text_anchor::HPos::Center,
            plotters::style::text_anchor::VPos::Top,
        ));
        area.draw(&Text::new(label, (x, bar + 15), style)).map_err(|e| err(&e))?;
    }
    Ok(())
}

/// Writes `<stem>_robot.gif` (a frame every 0.2 s of the run) and `<stem>_robot.png` (six snapshots);
/// returns their paths.
pub fn draw(out: &Path, stem: &str, title: &str, g: &Geometry, r: &Results) -> Result<Vec<PathBuf>> {
    register_font();
    let all = frames(r, 0.2)?;
    let tensions: Vec<&[f64]> = (1..=4)
        .map(|i| {
            r.column(&format!("plant.tension[{i}]"))
                .ok_or_else(|| Error::Invalid("the robot drawing needs the tensions".into()))
        })
        .collect::<Result<_>>()?;
    let top = Scale::of(&tensions);
    let layout = Layout { title_font: 15, strip_height: 440 };
    animate(out, stem, title, &all, &top, layout, |area, f, path| draw_frame(area, g, f, &top, path))
}

/// The sizes [`animate`] draws at: the GIF title's font, and the strip's height (its panels take all but 90 px).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Layout {
    pub title_font: u32,
    pub strip_height: u32,
}

/// `<stem>_robot.gif`, a frame per item of `frames` (at least one), and `<stem>_robot.png`, six of them spread
/// over the run, the last at its end; each drawn by `draw` above the tension scale; returns their paths.
pub(crate) fn animate<F>(
    out: &Path,
    stem: &str,
    title: &str,
    frames: &[F],
    scale: &Scale,
    layout: Layout,
    draw: impl Fn(&DrawingArea<BitMapBackend, Shift>, &F, &Path) -> Result<()>,
) -> Result<Vec<PathBuf>> {
    let gif = write_via_partial(&out.join(format!("{stem}_robot.gif")), |partial| {
        let fail = |e: &dyn std::fmt::Display| drawing_error(partial, e);
        let root = BitMapBackend::gif(partial, (640, 600), 100).map_err(|e| fail(&e))?.into_drawing_area();
        for f in frames {
            root.fill(&WHITE).map_err(|e| fail(&e))?;
            let (main, bottom) = root.split_vertically(540);
            let main = main.titled(title, ("sans-serif", layout.title_font)).map_err(|e| fail(&e))?;
            draw(&main, f, partial)?;
            legend(&bottom, scale, partial)?;
            root.present().map_err(|e| fail(&e))?;
        }
        Ok(())
    })?;
    let picks: Vec<&F> = (0..6).map(|k| &frames[(k * (frames.len() - 1)) / 5]).collect();
    let strip = out.join(format!("{stem}_robot.png"));
    png(&strip, (1800, layout.strip_height), |root| {
        let root = root.titled(title, ("sans-serif", 18)).map_err(|e| drawing_error(&strip, &e))?;
        let (panels, bottom) = root.split_vertically(layout.strip_height - 90);
        for (area, f) in panels.split_evenly((1, 6)).iter().zip(picks) {
            draw(area, f, &strip)?;
        }
        legend(&bottom, scale, &strip)
    })?;
    Ok(vec![gif, strip])
}

#[cfg(test)]
mod tests {
    use super::Scale;

    #[test]
    fn a_wide_range_of_tensions_is_coloured_on_a_log_scale_and_the_caption_says_so() {
        // The composite run: tensions between 7 and 55 N, on a linear bar from 0 with round ticks.
        let calm: Vec<f64> = (0..1000).map(|k| 7.0 + 48.0 * (k as f64 / 999.0)).collect();
        let s = Scale::of(&[&calm]);
        assert_eq!((s.largest, s.lowest), (55.0, None));
        assert_eq!(s.caption(), "cable tension [N], largest 55.00 N; grey dashed: slack");
        let labels: Vec<String> = s.ticks().into_iter().map(|t| t.1).collect();
        assert_eq!(labels, ["0", "10", "20", "30", "40", "50"]);
        // The rigid run: from a few newtons to 410830.99 N, decades on a log bar.
        let wild: Vec<f64> = (0..1000).map(|k| 5.0 * 10f64.powf(4.9 * k as f64 / 999.0)).chain([410_830.99]).collect();
        let s = Scale::of(&[&wild]);
        assert_eq!(s.largest, 410_830.99);
        assert!(s.lowest.is_some_and(|lo| lo < 10.0), "{s:?}");
        assert!(s.caption().starts_with("cable tension [N], largest 410830.99 N, log scale from "), "{}", s.caption());
        let labels: Vec<String> = s.ticks().into_iter().map(|t| t.1).collect();
        assert_eq!(labels, ["1e1", "1e2", "1e3", "1e4", "1e5"], "decades, in one notation");
        assert!((s.fraction(410_830.99) - 1.0).abs() < 1e-12 && s.fraction(1000.0) > 0.4 && s.fraction(1000.0) < 0.6);
    }
}
