//! `cargo xtask robot-figures [FILE...]`: the paper's claim on a robot file, drawn as the paper draws its own
//! robot. Its scenario (its trajectory from rest at home, its step and stop time) in the core alone (no FMU,
//! `cablerobot_robots::scenario`), under the rigid law alone (Fig. 2's analogue) and the composite law
//! (Figs. 3-4): the pose errors and the cable tensions against time, a CSV of each run, and the robot drawn in 3-D
//! over the run (a GIF, and six snapshots): the frame's anchors, the platform as the box of its attachment points
//! (and, dashed, where the reference puts it), each cable coloured by its tension, grey and dashed while slack.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use cablerobot::spatial::SpatialPose;
use cablerobot_robots::scenario::{run, RobotSample, RobotSummary, RUNAWAY};
use cablerobot_robots::{robot_pose, Kind, Robot};
use cablesim::error::{write_atomically, Error, Result};
use cablesim::plot::{drawing_error, register_font, viridis, COLORS};
use nalgebra::Vector3;
use plotters::coord::Shift;
use plotters::prelude::*;

use crate::paper::{draw, Marks, Panel, Series};
use crate::robot::{animate, Layout, Scale};

/// The shipped spatial robots, drawn when no file is given.
pub const DEFAULT_ROBOTS: [&str; 2] = ["robots/ipanema1.toml", "robots/cogiro.toml"];

/// One law's run of a robot's scenario.
struct LawRun {
    /// `rigid` or `composite`, in file names.
    stem: &'static str,
    title: &'static str,
    samples: Vec<RobotSample>,
    summary: RobotSummary,
}

/// Draws each robot's figures into `out/<robot>/`; returns the files written and one line per run.
pub fn figures(files: &[PathBuf], out: &Path) -> std::result::Result<(Vec<PathBuf>, Vec<String>), String> {
    let robots: Vec<Robot> =
        files.iter().map(|f| Robot::load(f).map_err(|e| e.to_string())).collect::<std::result::Result<_, _>>()?;
    let (mut written, mut lines) = (vec![], vec![]);
    for robot in &robots {
        let dir = out.join(&robot.name);
        std::fs::create_dir_all(&dir).map_err(|e| format!("{}: {e}", dir.display()))?;
        for (stem, title, corrective) in [
            ("rigid", "the rigid law alone (Fig. 2's analogue)", false),
            ("composite", "the composite law u_r + Kd (L1dot - L2dot) (Figs. 3-4's analogue)", true),
        ] {
            let mut samples = vec![];
            let summary = run(robot, corrective, robot.stop, |s| samples.push(s))?;
            let law = LawRun { stem, title, samples, summary };
            lines.push(summary_line(robot, &law));
            written.extend(draw_run(robot, &law, &dir).map_err(|e| e.to_string())?);
        }
    }
    Ok((written, lines))
}

fn summary_line(robot: &Robot, law: &LawRun) -> String {
    let s = &law.summary;
    let end = match s.diverged_at {
        Some(t) => format!("diverged at {t:.2} s (|e| > {RUNAWAY})"),
        None => format!("to {:.1} s", s.end_time),
    };
    format!(
        "{} under {}: {end}; max |e| {:.4} m, {:.4} rad; tension {:.2} to {:.2} N",
        robot.name, law.title, s.max_position_error, s.max_angle_error, s.min_tension, s.max_tension
    )
}

fn draw_run(robot: &Robot, law: &LawRun, dir: &Path) -> Result<Vec<PathBuf>> {
    let stem = format!("{}_{}", robot.name, law.stem);
    let csv = dir.join(format!("{stem}.csv"));
    write_atomically(&csv, csv_text(robot, &law.samples).as_bytes())?;
    let times: Vec<f64> = law.samples.iter().map(|s| s.time).collect();
    let column = |pick: &dyn Fn(&RobotSample) -> f64| law.samples.iter().map(pick).collect::<Vec<f64>>();
    let coordinates = robot.kind.coordinates();
    let translations = if robot.kind == Kind::Planar { 2 } else { 3 };
    let errors: Vec<Vec<f64>> = (0..robot.dof()).map(|k| column(&|s| s.error[k])).collect();
    let tensions: Vec<Vec<f64>> = (0..robot.cables.len()).map(|i| column(&|s| s.tensions[i])).collect();
    fn series<'a>(
        range: std::ops::Range<usize>,
        values: &'a [Vec<f64>],
        label: &dyn Fn(usize) -> String,
    ) -> Vec<Series<'a>> {
        range
            .map(|k| Series { label: label(k), values: &values[k], color: COLORS[k % COLORS.len()], dashed: false })
            .collect()
    }
    let marks = Marks { bound: Some(RUNAWAY), diverged_at: law.summary.diverged_at };
    // The orientation error is the rotation vector of R_d R^T (for a planar robot, phi_d - phi).
    let error_label = |k: usize| match (robot.kind, k) {
        (Kind::Spatial, 3..) => format!("e_r{}", ["x", "y", "z"][k - 3]),
        _ => format!("e_{}", coordinates[k]),
    };
    let panels = vec![
        (Panel { y_label: "position error [m]".into(), series: series(0..translations, &errors, &error_label) }, marks),
        (
            Panel {
                y_label: "orientation error [rad]".into(),
                series: series(translations..robot.dof(), &errors, &error_label),
            },
            marks,
        ),
    ];
    let title = format!("{}: {}", robot.name, law.title);
    let errors_png = draw(&dir.join(format!("{stem}_errors.png")), &title, &times, &panels)?;
    let tension_panel = Panel {
        y_label: "cable tension [N]".into(),
        series: series(0..robot.cables.len(), &tensions, &|i| format!("tension[{}]", i + 1)),
    };
    let tensions_png =
        draw(&dir.join(format!("{stem}_tensions.png")), &title, &times, &[(tension_panel, Marks::default())])?;
    let mut files = vec![csv, errors_png, tensions_png];
    files.extend(draw_robot(robot, law, dir, &stem, &title)?);
    Ok(files)
}

/// time, the pose coordinates, their errors and the tensions: one row per sampling instant.
fn csv_text(robot: &Robot, samples: &[RobotSample]) -> String {
    let coordinates = robot.kind.coordinates();
    let mut header = vec!["\"time\"".to_string()];
    header.extend(coordinates.iter().map(|c| format!("\"{c}\"")));
    header.extend(coordinates.iter().map(|c| format!("\"e_{c}\"")));
    header.extend((1..=robot.cables.len()).map(|i| format!("\"tension[{i}]\"")));
    let mut text = header.join(",") + "\n";
    for s in samples {
        let cells: Vec<String> = std::iter::once(&s.time)
            .chain(&s.pose)
            .chain(&s.error)
            .chain(&s.tensions)
            .map(|v| format!("{v:?}"))
            .collect();
        let _ = writeln!(text, "{}", cells.join(","));
    }
    text
}

/// The axis-aligned box of `points`: (lower corner, upper corner).
fn bounding_box<'a>(points: impl Iterator<Item = &'a Vector3<f64>>) -> (Vector3<f64>, Vector3<f64>) {
    points.fold((Vector3::repeat(f64::INFINITY), Vector3::repeat(f64::NEG_INFINITY)), |(lo, hi), p| {
        (lo.inf(p), hi.sup(p))
    })
}

/// The 12 edges of the box from `lo` to `hi`, each mapped by `to_world`.
fn box_edges(
    lo: &Vector3<f64>,
    hi: &Vector3<f64>,
    to_world: impl Fn(Vector3<f64>) -> Vector3<f64>,
) -> Vec<[Vector3<f64>; 2]> {
    let corner = |k: usize| {
        to_world(Vector3::new(
            if k & 1 == 0 { lo.x } else { hi.x },
            if k & 2 == 0 { lo.y } else { hi.y },
            if k & 4 == 0 { lo.z } else { hi.z },
        ))
    };
    let mut edges = vec![];
    for k in 0..8 {
        for bit in [1, 2, 4] {
            if k & bit == 0 {
                edges.push([corner(k), corner(k | bit)]);
            }
        }
    }
    edges
}

/// The platform's box (its attachment points' box in its own frame, at least 4 cm thick) at `pose`.
fn platform_edges(robot: &Robot, pose: &SpatialPose) -> Vec<[Vector3<f64>; 2]> {
    let (mut lo, mut hi) = bounding_box(robot.cables.iter().map(|c| &c.attachment));
    for k in 0..3 {
        if hi[k] - lo[k] < 0.04 {
            let mid = 0.5 * (hi[k] + lo[k]);
            (lo[k], hi[k]) = (mid - 0.02, mid + 0.02);
        }
    }
    box_edges(&lo, &hi, |b| pose.position + pose.orientation * b)
}

/// One instant of the robot in 3-D in `area`.
fn draw_instant(
    area: &DrawingArea<BitMapBackend, Shift>,
    robot: &Robot,
    sample: &RobotSample,
    (scale, lo, hi): (&Scale, &Vector3<f64>, &Vector3<f64>),
    path: &Path,
) -> Result<()> {
    let err = |e: &dyn std::fmt::Display| drawing_error(path, e);
    let pad = 0.1 * (hi - lo).amax().max(0.5);
    let range = |k: usize| (lo[k] - pad)..(hi[k] + pad);
    let mut chart = ChartBuilder::on(area)
        .caption(format!("t = {:.2} s", sample.time), ("sans-serif", 16))
        .margin(6)
        .build_cartesian_3d(range(0), range(2), range(1))
        .map_err(|e| err(&e))?;
    // Plotters' 3-D y is up: the world's z is drawn up, its y into the picture.
    chart.with_projection(|mut p| {
        p.yaw = 0.55;
        p.pitch = 0.25;
        p.scale = 0.8;
        p.into_matrix()
    });
    chart.configure_axes().label_style(("sans-serif", 10)).max_light_lines(2).draw().map_err(|e| err(&e))?;
    let up = |p: &Vector3<f64>| (p.x, p.z, p.y);
    let line = |chart: &mut ChartContext<_, _>, a: &Vector3<f64>, b: &Vector3<f64>, style: ShapeStyle| {
        chart.draw_series(std::iter::once(PathElement::new(vec![up(a), up(b)], style))).map(drop).map_err(|e| err(&e))
    };
    let (lo, hi) = bounding_box(robot.cables.iter().map(|c| &c.anchor));
    for [a, b] in box_edges(&lo, &hi, |p| p) {
        line(&mut chart, &a, &b, BLACK.mix(0.15).stroke_width(1))?;
    }
    let pose = robot_pose(robot.kind, &sample.pose);
    for (i, cable) in robot.cables.iter().enumerate() {
        let end = pose.position + pose.orientation * cable.attachment;
        let tension = sample.tensions[i];
        if tension > 0.0 {
            line(&mut chart, &cable.anchor, &end, viridis(scale.fraction(tension)).stroke_width(2))?;
        } else {
            let slack =
                DashedLineSeries::new(vec![up(&cable.anchor), up(&end)], 5, 4, RGBColor(150, 150, 150).stroke_width(2));
            chart.draw_series(slack).map_err(|e| err(&e))?;
        }
    }
    for [a, b] in platform_edges(robot, &pose) {
        line(&mut chart, &a, &b, RGBColor(214, 39, 40).stroke_width(2))?;
    }
    let (reference, _) = robot.reference(sample.time);
    for [a, b] in platform_edges(robot, &reference) {
        chart
            .draw_series(DashedLineSeries::new(vec![up(&a), up(&b)], 4, 3, BLACK.stroke_width(1)))
            .map_err(|e| err(&e))?;
    }
    Ok(())
}

/// `<stem>_robot.gif` (a frame every 0.2 s) and `<stem>_robot.png` (six snapshots over the run).
fn draw_robot(robot: &Robot, law: &LawRun, dir: &Path, stem: &str, title: &str) -> Result<Vec<PathBuf>> {
    register_font();
    let every = (0.2 / robot.step).round().max(1.0) as usize;
    let frames: Vec<&RobotSample> = law.samples.iter().step_by(every).chain(law.samples.last()).collect();
    if frames.is_empty() {
        return Err(Error::Invalid(format!("{}: the run has no samples to draw", robot.name)));
    }
    let columns: Vec<Vec<f64>> =
        (0..robot.cables.len()).map(|i| law.samples.iter().map(|s| s.tensions[i]).collect()).collect();
    let scale = Scale::of(&columns.iter().map(Vec::as_slice).collect::<Vec<_>>());
    // What the pictures show: the anchors and the platform's attachment points at every frame.
    let attachments: Vec<Vector3<f64>> = frames
        .iter()
        .flat_map(|f| {
            let pose = robot_pose(robot.kind, &f.pose);
            robot.cables.iter().map(move |c| pose.position + pose.orientation * c.attachment)
        })
        .collect();
    let (lo, hi) = bounding_box(robot.cables.iter().map(|c| &c.anchor).chain(&attachments));
    let view = (&scale, &lo, &hi);
    let layout = Layout { title_font: 13, strip_height: 460 };
    animate(dir, stem, title, &frames, &scale, layout, |area, f, path| draw_instant(area, robot, f, view, path))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// IPAnema 1's file cut to 0.6 s: both laws' figures are written, and each CSV holds the scenario's samples.
    #[test]
    fn a_robots_figures_are_its_scenarios_runs_drawn() {
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
        let text =
            std::fs::read_to_string(root.join("robots/ipanema1.toml")).unwrap().replace("stop = 12.0", "stop = 0.6");
        let dir = std::env::temp_dir().join(format!("robot-figures-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let file = dir.join("ipanema1.toml");
        std::fs::write(&file, text).unwrap();
        let (written, lines) = figures(std::slice::from_ref(&file), &dir.join("out")).unwrap();
        let names: Vec<String> =
            written.iter().map(|p| p.file_name().unwrap().to_string_lossy().into_owned()).collect();
        for law in ["rigid", "composite"] {
            for suffix in [".csv", "_errors.png", "_tensions.png", "_robot.gif", "_robot.png"] {
                let name = format!("ipanema1_{law}{suffix}");
                assert!(names.contains(&name), "{name} not in {names:?}");
                assert!(dir.join("out/ipanema1").join(&name).metadata().unwrap().len() > 1000, "{name}");
            }
        }
        assert!(lines[1].starts_with("ipanema1 under the composite law") && lines[1].contains("to 0.6 s"), "{lines:?}");
        let robot = Robot::load(&file).unwrap();
        let mut samples = vec![];
        run(&robot, true, robot.stop, |s| samples.push(s)).unwrap();
        let csv = std::fs::read_to_string(dir.join("out/ipanema1/ipanema1_composite.csv")).unwrap();
        let rows: Vec<&str> = csv.lines().collect();
        assert!(rows[0].starts_with("\"time\",\"x\",\"y\",\"z\",\"alpha\"") && rows[0].ends_with("\"tension[8]\""));
        assert_eq!(rows.len(), 1 + samples.len());
        let last: Vec<f64> = rows.last().unwrap().split(',').map(|c| c.parse().unwrap()).collect();
        assert_eq!(last[3], samples.last().unwrap().pose[2], "z at the end, to the bit");
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn a_box_has_twelve_edges_each_one_unit_long_along_one_axis() {
        let edges = box_edges(&Vector3::zeros(), &Vector3::repeat(1.0), |p| p);
        assert_eq!(edges.len(), 12);
        for [a, b] in &edges {
            let d = b - a;
            assert_eq!(d.iter().filter(|c| **c != 0.0).count(), 1, "{d}");
            assert!((d.norm() - 1.0).abs() < 1e-15);
        }
    }
}
