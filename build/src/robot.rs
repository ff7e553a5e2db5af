//! The robot drawn from a run: the frame's anchors, the platform at its pose, and each cable coloured by its
//! tension (grey and dashed while slack), as an animated GIF over the run and a strip of snapshots.

use std::path::{Path, PathBuf};

use cablesim::error::{write_via_partial, Error, Result};
use cablesim::plot::{drawing_error, png, register_font, viridis};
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

/// One instant of a run: the pose and the tensions.
struct Frame {
    time: f64,
    pose: (f64, f64, f64),
    tensions: [f64; 4],
}

fn frames(r: &Results, every: f64) -> Result<Vec<Frame>> {
    let col = |n: &str| r.column(n).ok_or_else(|| Error::Invalid(format!("the robot drawing needs {n}")));
    let (x, y, phi) = (col("plant.x")?, col("plant.y")?, col("plant.phi")?);
    let t: Vec<&[f64]> = (1..=4).map(|i| col(&format!("plant.tension[{i}]"))).collect::<Result<_>>()?;
    let mut out: Vec<Frame> = vec![];
    for (k, &time) in r.times.iter().enumerate() {
        let due = out.last().is_none_or(|f| time >= f.time + every - 1e-9) || k + 1 == r.times.len();
        if due {
            out.push(Frame { time, pose: (x[k], y[k], phi[k]), tensions: [t[0][k], t[1][k], t[2][k], t[3][k]] });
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
fn draw_frame(area: &DrawingArea<BitMapBackend, Shift>, g: &Geometry, f: &Frame, top: f64, path: &Path) -> Result<()> {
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
    let mut chart = ChartBuilder::on(area)
        .caption(format!("t = {:.2} s", f.time), ("sans-serif", 16))
        .margin(8)
        .x_label_area_size(30)
        .y_label_area_size(40)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(|e| err(&e))?;
    chart
        .configure_mesh()
        .x_desc("x [m]")
        .y_desc("y [m]")
        .x_labels(5)
        .y_labels(5)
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
            let colour = viridis(tension / top);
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
    let corners: Vec<(f64, f64)> =
        [(lo, -0.03), (hi, -0.03), (hi, 0.03), (lo, 0.03)].iter().map(|&b| world(f.pose, b)).collect();
    chart.draw_series(std::iter::once(Polygon::new(corners, RGBColor(214, 39, 40).filled()))).map_err(|e| err(&e))?;
    Ok(())
}

/// The tension scale's legend along the bottom of `area`.
fn legend(area: &DrawingArea<BitMapBackend, Shift>, top: f64, path: &Path) -> Result<()> {
    let err = |e: &dyn std::fmt::Display| drawing_error(path, e);
    let (w, h) = area.dim_in_pixel();
    let (x0, y) = (20i32, h as i32 - 22);
    let width = (w as i32 - 260).max(100);
    for k in 0..width {
        let c = viridis(k as f64 / width as f64);
        area.draw(&Rectangle::new([(x0 + k, y), (x0 + k + 1, y + 12)], c.filled())).map_err(|e| err(&e))?;
    }
    let text = format!("cable tension 0 .. {top:.0} N; grey dashed: slack");
    area.draw(&Text::new(text, (x0 + width + 10, y - 2), ("sans-serif", 14).into_font())).map_err(|e| err(&e))?;
    Ok(())
}

/// Writes `<stem>_robot.gif` (a frame every 0.2 s of the run) and `<stem>_robot.png` (six snapshots);
/// returns their paths.
pub fn draw(out: &Path, stem: &str, title: &str, g: &Geometry, r: &Results) -> Result<Vec<PathBuf>> {
    register_font();
    let all = frames(r, 0.2)?;
    let top = all.iter().flat_map(|f| f.tensions).filter(|t| t.is_finite()).fold(1.0f64, f64::max);
    let gif = write_via_partial(&out.join(format!("{stem}_robot.gif")), |partial| {
        let fail = |e: &dyn std::fmt::Display| drawing_error(partial, e);
        let root = BitMapBackend::gif(partial, (640, 600), 100).map_err(|e| fail(&e))?.into_drawing_area();
        for f in &all {
            root.fill(&WHITE).map_err(|e| fail(&e))?;
            let (main, bottom) = root.split_vertically(560);
            let main = main.titled(title, ("sans-serif", 15)).map_err(|e| fail(&e))?;
            draw_frame(&main, g, f, top, partial)?;
            legend(&bottom, top, partial)?;
            root.present().map_err(|e| fail(&e))?;
        }
        Ok(())
    })?;
    // Six snapshots spread over the run, the last at its end.
    let picks: Vec<&Frame> = (0..6).map(|k| &all[(k * (all.len() - 1)) / 5]).collect();
    let strip = out.join(format!("{stem}_robot.png"));
    png(&strip, (1800, 420), |root| {
        let root = root.titled(title, ("sans-serif", 18)).map_err(|e| drawing_error(&strip, &e))?;
        let (panels, bottom) = root.split_vertically(350);
        for (area, f) in panels.split_evenly((1, 6)).iter().zip(picks) {
            draw_frame(area, g, f, top, &strip)?;
        }
        legend(&bottom, top, &strip)
    })?;
    Ok(vec![gif, strip])
}
