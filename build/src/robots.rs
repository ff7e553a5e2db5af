//! `cargo xtask fmu --robot FILE...`: a robot file's FMUs without Rust written for it. A spatial robot's plant
//! and controller are the one SpatialPlant and SpatialController binaries, a planar robot's the paper's
//! CableRobotPlant and CableRobotController (its drives, one per cable, the CableRobotDrives binary), described by
//! their describe examples
//! for this robot and packaged with the robot file as `resources/robot.toml` (which the binary reads when it is
//! instantiated), as FMI 2.0 and FMI 3.0 archives, and a `<robot>.ssp` that connects them. Every file is checked
//! before anything is written, so a bad one leaves nothing behind.

use std::path::{Path, PathBuf};

use cablerobot_robots::{Kind, Robot};

use crate::{shared_parameters, Element, Packaged, SystemPackage, ROBOT_FMUS};

/// The plant outputs the controller reads, under the same names on both sides.
fn measurements(kind: Kind, cables: usize) -> Vec<String> {
    let pose: &[&str] = match kind {
        Kind::Planar => &["x", "y", "phi", "vx", "vy", "omega"],
        Kind::Spatial => &["x", "y", "z", "qw", "qx", "qy", "qz", "vx", "vy", "vz", "wx", "wy", "wz"],
    };
    let mut names: Vec<String> = pose.iter().map(|s| s.to_string()).collect();
    for rate in ["L1dot", "L2dot"] {
        names.extend((1..=cables).map(|i| format!("{rate}[{i}]")));
    }
    names
}

/// Writes target/fmu/<robot>/ for each robot file; returns what was written.
pub fn package(files: &[PathBuf], release: &Path, out_dir: &Path) -> Result<Vec<PathBuf>, String> {
    let robots: Vec<Robot> =
        files.iter().map(|f| Robot::load(f).map_err(|e| e.to_string())).collect::<Result<_, _>>()?;
    for r in robots.iter().filter(|r| r.kind == Kind::Planar) {
        cablerobot_fmu_common::robot::check_planar(r)?;
    }
    let mut written = vec![];
    for (robot, file) in robots.iter().zip(files) {
        written.extend(package_one(robot, file, release, &out_dir.join(&robot.name))?);
    }
    Ok(written)
}

fn package_one(robot: &Robot, file: &Path, release: &Path, dir: &Path) -> Result<Vec<PathBuf>, String> {
    let ids = [format!("{}_plant", robot.name), format!("{}_controller", robot.name), format!("{}_drives", robot.name)];
    // The drives binary is the paper's, which takes one drive per cable of a robot file it is given; a planar
    // robot's plant and controller are the paper's binaries, a spatial robot's the spatial ones.
    let binaries = match robot.kind {
        Kind::Planar => ["CableRobotPlant", "CableRobotController"],
        Kind::Spatial => ROBOT_FMUS,
    };
    let packaged: Vec<Packaged> = binaries
        .iter()
        .chain(["CableRobotDrives"].iter())
        .zip(&ids)
        .map(|(crate_id, id)| Packaged::of_robot(crate_id, id, file, release))
        .collect::<Result<_, String>>()?;
    let fmus: Vec<PathBuf> = packaged.iter().filter_map(|p| p.write(dir).transpose()).collect::<Result<_, _>>()?;
    let fmus3: Vec<PathBuf> = packaged.iter().map(|p| p.write3(&dir.join("fmi3"))).collect::<Result<_, _>>()?;
    let shared = shared_parameters(&packaged[0].read()?, &packaged[1].read()?);
    let n = robot.cables.len();
    let mut connections = vec![];
    for m in measurements(robot.kind, n) {
        connections.push(("plant", m.clone(), "controller", m));
    }
    for i in 1..=n {
        connections.push(("controller", format!("u[{i}]"), "plant", format!("u[{i}]")));
    }
    let description = format!("{} under the composite controller; the plant is stepped first", robot.description);
    let system = SystemPackage {
        name: &robot.name,
        description: &description,
        elements: vec![
            Element { name: "plant", id: &ids[0], shared: true, step: None },
            Element { name: "controller", id: &ids[1], shared: true, step: None },
        ],
        connections,
        base_step: None,
        stop: robot.stop,
    };
    let ssp = system.write(&fmus, &shared, dir)?;
    let mut specs = vec![];
    for (file, text) in [
        (format!("{}.toml", robot.name), scenario_spec(robot, &format!("{}.ssp", robot.name))),
        (format!("{}_figures.toml", robot.name), figures_spec(robot)),
    ] {
        let path = dir.join(file);
        cablesim::error::write_atomically(&path, text.as_bytes()).map_err(|e| e.to_string())?;
        specs.push(path);
    }
    Ok(fmus.into_iter().chain(fmus3).chain([ssp]).chain(specs).collect())
}

/// The robot's scenario as a cablesim spec (its system at `system`, relative to the spec): what a run of it
/// measures, as the paper's own spec does. `examples/robots/<robot>.toml` are these, for the shipped robots.
pub fn scenario_spec(robot: &Robot, system: &str) -> String {
    let (errors, positions, angles): (&str, Vec<String>, Vec<String>) = match robot.kind {
        Kind::Planar => ("controller.e_*", names("controller.e_", &["x", "y"]), names("controller.e_", &["phi"])),
        Kind::Spatial => (
            "controller.e[*]",
            names("controller.e", &["[1]", "[2]", "[3]"]),
            names("controller.e", &["[4]", "[5]", "[6]"]),
        ),
    };
    let list = |v: &[String]| v.iter().map(|n| format!("{n:?}")).collect::<Vec<_>>().join(", ");
    format!(
        r#"# The {name} robot's own scenario (robots/{name}.toml: its trajectory from rest at home, {step} ms sampling) through its
# FMUs, built by `cargo xtask fmu` from the robot file, and what it measures: when a run diverges (some pose
# error above 0.1 m or 0.1 rad, the paper's divergence), the largest position and orientation errors after the
# first second, and the cable tensions.
system = "{system}"

[[metric]]
name = "diverged_at"
variables = ["{errors}"]
reduce = "first_time_past"
bound = 0.1
description = "first time some |e| > 0.1 (m or rad)"

[[metric]]
name = "max_e_position"
variables = [{positions}]
reduce = "max_abs"
after = 1.0

[[metric]]
name = "max_e_angle"
variables = [{angles}]
reduce = "max_abs"
after = 1.0

[[metric]]
name = "min_tension"
variables = ["plant.tension[*]"]
reduce = "min"
description = "smallest cable tension"

[[metric]]
name = "max_tension"
variables = ["plant.tension[*]"]
reduce = "max"
description = "largest cable tension"
"#,
        name = robot.name,
        step = robot.step * 1e3,
        positions = list(&positions),
        angles = list(&angles),
    )
}

fn names(prefix: &str, suffixes: &[&str]) -> Vec<String> {
    suffixes.iter().map(|s| format!("{prefix}{s}")).collect()
}

/// The robot's two runs as the paper's figures spec has them: the rigid law alone and the composite law, each
/// ended once it diverges; `cablesim sweep <robot>_figures.toml --out DIR` runs both.
pub fn figures_spec(robot: &Robot) -> String {
    format!(
        r#"# The {name} robot's two runs, as the paper's (examples/paper/figures.toml): the rigid law alone (Fig. 2) and the
# composite law (Figs. 3-4), each ended once it diverges.
include = "{name}.toml"
stop_when = "diverged_at"

[[variant]]
name = "rigid"
fixed = {{ "controller.corrective" = false }}

[[variant]]
name = "composite"
fixed = {{ "controller.corrective" = true }}
"#,
        name = robot.name
    )
}

/// `cargo xtask robot-from-caspr BODIES CABLES --rest FILE [--name NAME] --out FILE`: CASPR's model files as a
/// robot file. What CASPR does not describe comes from the rest file (drums, `[cables]` stiffness, controller,
/// trajectory, simulation). The result is checked as any robot file before it is written; a bad one writes
/// nothing.
pub fn from_caspr(args: &[String]) -> Result<PathBuf, String> {
    const USAGE: &str = "robot-from-caspr BODIES.xml CABLES.xml --rest REST.toml [--name NAME] --out ROBOT.toml";
    let mut positional = vec![];
    let (mut rest, mut name, mut out) = (None, None, None);
    let mut it = args.iter();
    while let Some(a) = it.next() {
        let mut value = || it.next().cloned().ok_or_else(|| format!("{a} needs a value: {USAGE}"));
        match a.as_str() {
            "--rest" => rest = Some(PathBuf::from(value()?)),
            "--name" => name = Some(value()?),
            "--out" => out = Some(PathBuf::from(value()?)),
            other if other.starts_with("--") => return Err(format!("unknown option {other}: {USAGE}")),
            other => positional.push(PathBuf::from(other)),
        }
    }
    let ([bodies, cables], Some(rest), Some(out)) =
        (<[PathBuf; 2]>::try_from(positional).map_err(|_| USAGE.to_string())?, rest, out)
    else {
        return Err(USAGE.into());
    };
    let read = |p: &Path| std::fs::read_to_string(p).map_err(|e| format!("{}: {e}", p.display()));
    let model = cablerobot_robots::caspr::read(&read(&bodies)?, &bodies, &read(&cables)?, &cables)
        .map_err(|e| e.to_string())?;
    let name = name.unwrap_or_else(|| {
        let stem = bodies.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
        stem.trim_end_matches("_bodies").to_lowercase().replace(|c: char| !c.is_ascii_alphanumeric(), "_")
    });
    let source = format!(
        "CASPR model files {} and {} (cable set {}); what CASPR does not give, from {}",
        bodies.display(),
        cables.display(),
        model.cable_set,
        rest.display()
    );
    let text = model.to_robot_file(&name, &source, &read(&rest)?);
    Robot::from_text(&text, &out)
        .map_err(|e| format!("{e} (in the file written from CASPR's and {})", rest.display()))?;
    let partial = out.with_extension("toml.partial");
    std::fs::write(&partial, &text).map_err(|e| format!("{}: {e}", partial.display()))?;
    std::fs::rename(&partial, &out).map_err(|e| format!("{}: {e}", out.display()))?;
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// examples/robots/<robot>.toml are what `fmu --robot` writes beside each shipped robot's system.
    #[test]
    fn the_shipped_scenario_specs_are_the_generated_ones() {
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
        for name in ["kntu_planar", "ipanema1", "cogiro"] {
            let robot = Robot::load(&root.join(format!("robots/{name}.toml"))).unwrap();
            let shipped = std::fs::read_to_string(root.join(format!("examples/robots/{name}.toml"))).unwrap();
            assert_eq!(scenario_spec(&robot, &format!("../../target/fmu/{name}/{name}.ssp")), shipped, "{name}");
        }
    }
}
